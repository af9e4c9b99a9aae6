// granjam.pack(**options) -> Packing: one run of granjam pack (protocol/pack_run.hpp, the same
// validation, protocol and metadata as the CLI) without the files. Keyword arguments are the
// CLI's options with dashes turned into underscores; errors name them in that spelling. The GIL
// is released while the protocol runs; progress= is called (with the GIL) with a dict of what
// the CLI's progress line shows; an exception from it, or Ctrl-C, stops the run and propagates.
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "granjam/material/validate.hpp"
#include "granjam/protocol/pack_run.hpp"
#include "granjam/util/errors.hpp"
#include "granjam_module.hpp"

namespace granjam::python {
namespace {

/// "--phi-init" -> "phi_init": the keyword of a CLI option.
std::string keyword_of(const std::string& option) {
  if (option.rfind("--", 0) != 0) return option;
  std::string k = option.substr(2);
  for (char& c : k)
    if (c == '-') c = '_';
  return k;
}

/// Every "--some-option" in a message spelled as its keyword "some_option".
std::string keywords_in(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 2, "--") == 0 && i + 2 < text.size() && std::islower(static_cast<unsigned char>(text[i + 2]))) {
      std::size_t j = i + 2;
      while (j < text.size() && (std::islower(static_cast<unsigned char>(text[j])) || text[j] == '-')) ++j;
      out += keyword_of(text.substr(i, j - i));
      i = j;
    } else {
      out += text[i++];
    }
  }
  return out;
}

/// What pack() was called with.
struct PackCall {
  PackOptions o;
  std::optional<double> youngs_modulus, shear_modulus;
  double poisson = 0.2, density = 2500.0;
  std::optional<bool> jamming;
  std::optional<int> threads;
  py::object progress = py::none();
  double progress_every = 2.0;
};

template <class T>
T cast_or_fail(const std::string& name, py::handle v, const char* what) {
  try {
    return v.cast<T>();
  } catch (const py::cast_error&) {
    throw InputError(name, fmt::format("must be {} (got {})", what, py::repr(v).cast<std::string>()));
  }
}

double as_float(const std::string& name, py::handle v) {
  if (py::isinstance<py::str>(v)) {
    const std::string s = v.cast<std::string>();
    if (s == "inf" || s == "infinity" || s == "Inf") return INFINITY;
  }
  if (py::isinstance<py::bool_>(v)) throw InputError(name, "must be a number (got a bool)");
  return cast_or_fail<double>(name, v, "a number");
}

std::optional<double> as_optional_float(const std::string& name, py::handle v) {
  if (v.is_none()) return std::nullopt;
  return as_float(name, v);
}

/// An int (or numpy integer), not a bool or a float.
template <class Int>
Int checked_int(const std::string& name, py::handle v) {
  if (py::isinstance<py::bool_>(v) || py::isinstance<py::float_>(v) || !py::hasattr(v, "__index__"))
    throw InputError(name, fmt::format("must be an integer (got {})", py::repr(v).cast<std::string>()));
  return cast_or_fail<Int>(name, v, std::is_unsigned_v<Int> ? "an integer >= 0" : "an integer");
}

using Setter = std::function<void(PackCall&, const std::string&, py::handle)>;

/// The keywords of pack(), each with what it sets (the CLI option of the same name).
const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = [] {
    std::map<std::string, Setter> t;
    auto number = [&](const char* name, auto field) {
      t[name] = [field](PackCall& c, const std::string& n, py::handle v) { field(c) = as_float(n, v); };
    };
    auto optional_number = [&](const char* name, auto field) {
      t[name] = [field](PackCall& c, const std::string& n, py::handle v) { field(c) = as_optional_float(n, v); };
    };
    number("radius", [](PackCall& c) -> double& { return c.o.sizes.radius; });
    number("size_ratio", [](PackCall& c) -> double& { return c.o.sizes.size_ratio; });
    number("polydispersity", [](PackCall& c) -> double& { return c.o.sizes.polydispersity; });
    number("mu", [](PackCall& c) -> double& { return c.o.mu; });
    number("restitution", [](PackCall& c) -> double& { return c.o.restitution; });
    number("inertial_number", [](PackCall& c) -> double& { return c.o.inertial_number; });
    number("controller_gain", [](PackCall& c) -> double& { return c.o.gain; });
    number("controller_floor", [](PackCall& c) -> double& { return c.o.floor; });
    number("force_tolerance", [](PackCall& c) -> double& { return c.o.criteria.force_tolerance; });
    number("torque_tolerance", [](PackCall& c) -> double& { return c.o.criteria.torque_tolerance; });
    number("kinetic_tolerance", [](PackCall& c) -> double& { return c.o.criteria.kinetic_tolerance; });
    number("pressure_tolerance", [](PackCall& c) -> double& { return c.o.criteria.pressure_tolerance; });
    number("force_threshold", [](PackCall& c) -> double& { return c.o.criteria.force_bearing_threshold; });
    number("poisson", [](PackCall& c) -> double& { return c.poisson; });
    number("density", [](PackCall& c) -> double& { return c.density; });
    number("progress_every", [](PackCall& c) -> double& { return c.progress_every; });
    optional_number("damping_coefficient", [](PackCall& c) -> std::optional<double>& { return c.o.damping_coefficient; });
    optional_number("skin", [](PackCall& c) -> std::optional<double>& { return c.o.skin; });
    optional_number("phi_init", [](PackCall& c) -> std::optional<double>& { return c.o.phi_init; });
    optional_number("pressure", [](PackCall& c) -> std::optional<double>& { return c.o.pressure; });
    optional_number("background_damping", [](PackCall& c) -> std::optional<double>& { return c.o.background_damping; });
    optional_number("time_step", [](PackCall& c) -> std::optional<double>& { return c.o.time_step; });
    optional_number("youngs_modulus", [](PackCall& c) -> std::optional<double>& { return c.youngs_modulus; });
    optional_number("shear_modulus", [](PackCall& c) -> std::optional<double>& { return c.shear_modulus; });
    t["dim"] = [](PackCall& c, const std::string& n, py::handle v) { c.o.dim = checked_int<int>(n, v); };
    t["relaxation"] = [](PackCall& c, const std::string& n, py::handle v) {
      if (!py::isinstance<py::str>(v))
        throw InputError(n, fmt::format("must be 'auto', 'fire' or 'damped' (got {})", py::repr(v).cast<std::string>()));
      c.o.relaxation = v.cast<std::string>();
    };
    t["n"] = [](PackCall& c, const std::string& n, py::handle v) { c.o.n = checked_int<long long>(n, v); };
    t["seed"] = [](PackCall& c, const std::string& n, py::handle v) { c.o.seed = checked_int<std::uint64_t>(n, v); };
    t["control_interval"] = [](PackCall& c, const std::string& n, py::handle v) {
      c.o.control_interval = checked_int<std::uint64_t>(n, v);
    };
    t["check_interval"] = [](PackCall& c, const std::string& n, py::handle v) {
      c.o.check_interval = checked_int<std::uint64_t>(n, v);
    };
    t["max_steps"] = [](PackCall& c, const std::string& n, py::handle v) {
      c.o.max_steps = checked_int<std::uint64_t>(n, v);
    };
    t["rattler_min_contacts"] = [](PackCall& c, const std::string& n, py::handle v) {
      if (v.is_none())
        c.o.rattler_min_contacts.reset();
      else
        c.o.rattler_min_contacts = checked_int<int>(n, v);
    };
    t["threads"] = [](PackCall& c, const std::string& n, py::handle v) {
      if (v.is_none())
        c.threads.reset();
      else
        c.threads = checked_int<int>(n, v);
    };
    t["jamming"] = [](PackCall& c, const std::string& n, py::handle v) {
      if (v.is_none())
        c.jamming.reset();
      else if (py::isinstance<py::bool_>(v))
        c.jamming = v.cast<bool>();
      else
        throw InputError(n, fmt::format("must be True, False or None (got {})", py::repr(v).cast<std::string>()));
    };
    t["ladder"] = [](PackCall& c, const std::string& n, py::handle v) {
      c.o.ladder.clear();
      if (v.is_none()) return;
      if (py::isinstance<py::str>(v) || !py::hasattr(v, "__iter__"))
        throw InputError(n, "must be a sequence of pressures");
      for (py::handle x : v) c.o.ladder.push_back(as_float(n, x));
    };
    t["progress"] = [](PackCall& c, const std::string& n, py::handle v) {
      if (!v.is_none() && !PyCallable_Check(v.ptr())) throw InputError(n, "must be callable (or None)");
      c.progress = py::reinterpret_borrow<py::object>(v);
    };
    return t;
  }();
  return table;
}

/// The material as granjam pack's --youngs-modulus/--shear-modulus, --poisson, --density.
Material material_of(const PackCall& c) {
  return material_from_options(c.youngs_modulus, c.shear_modulus, c.poisson, c.density);
}

const char* stage_name(PackStage s) {
  switch (s) {
    case PackStage::compression: return "compression";
    case PackStage::relaxation: return "relaxation";
    default: return "done";
  }
}

py::dict progress_dict(const PackProgressLine& line) {
  const PackProgress& g = line.at;
  py::dict d;
  d["stage"] = stage_name(g.stage);
  d["rung"] = g.rung + 1;
  d["rungs"] = line.rungs;
  d["target_pressure"] = g.target_pressure;
  d["pressure"] = g.pressure;
  d["phi"] = g.phi;
  d["z_all"] = g.z_all;
  d["kinetic_ratio"] = g.kinetic_ratio;
  d["step"] = g.steps;
  d["time_step"] = g.time_step;
  d["strain_rate"] = g.strain_rate;
  d["steps_per_second"] = line.steps_per_second;
  d["elapsed"] = line.elapsed;
  d["eta"] = optional_float(line.eta_seconds);
  return d;
}

/// Sets the OpenMP thread count for the lifetime of the object, then restores it.
class ThreadCount {
 public:
  explicit ThreadCount(const std::optional<int>& threads) {
#ifdef _OPENMP
    before_ = omp_get_max_threads();
    if (threads) omp_set_num_threads(*threads);
#else
    (void)threads;
#endif
  }
  ~ThreadCount() {
#ifdef _OPENMP
    omp_set_num_threads(before_);
#endif
  }
  ThreadCount(const ThreadCount&) = delete;
  ThreadCount& operator=(const ThreadCount&) = delete;

 private:
  int before_ = 1;
};

/// Thrown through the protocol when Python has an error pending (the callback raised, Ctrl-C).
struct PythonErrorPending {};

template <int D>
std::shared_ptr<PyPacking> run(const PackCall& c, const PackProtocolSettings& s) {
  using Clock = std::chrono::steady_clock;
  const bool report = !c.progress.is_none();
  PackProgressMeter meter(c.progress_every);
  auto last_signal_check = Clock::now();
  PackHooks<D> hooks;
  hooks.after_interval = [&](const PackProtocol<D>& p) {
    std::optional<PackProgressLine> line;
    if (report) line = meter.poll(p, s.pressures.size());
    const auto now = Clock::now();
    if (!line && now - last_signal_check < std::chrono::milliseconds(100)) return;
    last_signal_check = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw PythonErrorPending{};
    if (!line) return;
    try {
      c.progress(progress_dict(*line));
    } catch (py::error_already_set& e) {
      e.restore();
      throw PythonErrorPending{};
    }
  };

  std::optional<PackResult<D>> result;
  bool pending = false;
  {
    ThreadCount threads(c.threads);
    py::gil_scoped_release release;
    try {
      const auto protocol = start_pack<D>(c.o, s);
      result = run_pack(*protocol, c.o, s, hooks);
    } catch (const PythonErrorPending&) {
      pending = true;
    } catch (const InputError& e) {  // a gas that cannot be made at phi_init
      throw InputError(keyword_of(e.parameter()), keywords_in(e.what()));
    }
  }
  if (pending) throw py::error_already_set();
  auto out = std::make_shared<PyPacking>();
  out->p = in_file_order(std::move(result->packing));
  if (!result->converged) {
    py::object exc = py::reinterpret_borrow<py::object>(not_converged_error())(
        keywords_in(result->failure) + "; the last state is the exception's attribute packing (static_reached = 0): "
                                       "raise max_steps or the tolerances");
    exc.attr("packing") = py::cast(out);
    PyErr_SetObject(not_converged_error().ptr(), exc.ptr());
    throw py::error_already_set();
  }
  return out;
}

std::shared_ptr<PyPacking> pack(const py::kwargs& kwargs) {
  PackCall c;
  c.o.n = 2000;
  const auto& table = setters();
  for (const auto& [key, value] : kwargs) {
    const std::string name = key.cast<std::string>();
    const auto it = table.find(name);
    if (it == table.end()) throw py::type_error(fmt::format("pack() got an unexpected keyword argument '{}'", name));
    it->second(c, name, value);
  }
  PackProtocolSettings s;
  try {
    c.o.jamming = c.jamming.value_or(!c.o.pressure);
    if (c.threads && *c.threads < 1) throw InputError("--threads", fmt::format("must be at least 1 (got {})", *c.threads));
    if (!(c.progress_every >= 0.0) || !std::isfinite(c.progress_every))
      throw InputError("--progress-every", fmt::format("must be a finite number of seconds >= 0 (got {})", c.progress_every));
    c.o.material = material_of(c);
    s = validated_pack_settings(c.o);
  } catch (const InputError& e) {
    throw InputError(keyword_of(e.parameter()), keywords_in(e.what()));
  }
  if (c.o.dim == 2) return run<2>(c, s);
  return run<3>(c, s);
}

}  // namespace

void define_pack(py::module_& m) {
  m.def("pack", &pack,
        R"(pack(**options) -> Packing

One packing by the protocol of `granjam pack` (docs/protocol.md), returned rather than written.
Keywords are the CLI's options with dashes as underscores, with these defaults:
dim=3, n=2000, mu=0.3 (a float, float('inf') or 'inf'), phi_init=None (0.55 in 3D, 0.75 in 2D),
pressure=None, jamming=None (True when no pressure is given), ladder=None, seed=1, radius=50e-6,
size_ratio=1, polydispersity=0, restitution=0.5, damping_coefficient=None, skin=None,
youngs_modulus=None / shear_modulus=None (29e9), poisson=0.2, density=2500, inertial_number=1e-4,
controller_gain=1, controller_floor=0.1, background_damping=None, relaxation='auto', force_tolerance=1e-4,
torque_tolerance=1e-4, kinetic_tolerance=1e-12, pressure_tolerance=1e-2, force_threshold=1e-6,
rattler_min_contacts=None, control_interval=50, check_interval=1000, max_steps=200000000, time_step=None,
threads=None (OpenMP default; the result does not depend on it),
progress=None (called with a dict every progress_every=2.0 seconds of wall time).
A bad value raises InputError (a ValueError) naming the keyword; a run that reaches max_steps
raises NotConvergedError with the last state as its attribute packing. The same options and seed
give the same bits as `granjam pack` (the file's arrays and checksum).)");
}

}  // namespace granjam::python
