// The Python module granjam (docs/python.md): packing files in and out as numpy arrays, the contact
// network summary of `granjam info`, and the paper's theory as functions on arrays.
//
//   granjam.Packing.load(path) -> Packing; p.save(path); p.position, p.radius, ... (read-only
//   numpy views of the packing's own arrays); p.info() -> dict; Packing.from_arrays(...)
//   (packing_arrays.cpp)
//   granjam.pack(...) -> Packing (pack_binding.cpp), granjam.analysis (analysis_binding.cpp)
//   granjam.theory.z(mu), phi(z), ratio_density(u), sliding_fraction(mu), predict(mu)
//
// Errors: granjam::InputError becomes granjam.InputError, a subclass of ValueError whose message
// is "<parameter>: <what>" (as the CLI prints it) and whose attribute `parameter` names the
// parameter; every other std::runtime_error (BlowUpError, I/O errors) becomes RuntimeError.
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "granjam_module.hpp"

#include "granjam/analysis/contact_network.hpp"
#include "granjam/analysis/network_statistics.hpp"
#include "granjam/analysis/network_summary.hpp"
#include "granjam/dynamics/love_weber.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/theory/force_distributions.hpp"
#include "granjam/theory/maxwell_counting.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::python {

py::object optional_float(const std::optional<double>& v) {
  if (!v) return py::none();
  return py::float_(*v);
}

double friction_of(const io::PackingMetadata& metadata, const std::optional<double>& given) {
  if (given) {
    if (!(*given >= 0.0)) throw InputError("mu", fmt::format("must be >= 0 or inf (got {})", *given));
    return *given;
  }
  const auto it = metadata.numbers.find("mu");
  if (it == metadata.numbers.end())
    throw InputError("mu", "the packing has no float64 attribute 'mu'; give it with mu=...");
  if (!(it->second >= 0.0))
    throw InputError("mu", fmt::format("the packing's attribute mu must be >= 0 or inf (got {})", it->second));
  return it->second;
}

void NetworkOptions::check() const {
  if (!(force_threshold >= 0.0) || !std::isfinite(force_threshold))
    throw InputError("force_threshold", fmt::format("must be a finite number >= 0 (got {})", force_threshold));
  if (rattler_min_contacts && *rattler_min_contacts < 1)
    throw InputError("rattler_min_contacts", fmt::format("must be at least 1 (got {})", *rattler_min_contacts));
}

namespace {

PyObject* g_not_converged = nullptr;  // owned by the module (never freed: outlives every call)


/// A read-only numpy view of `count` rows of `cols` doubles (cols = 0: a 1-D array) starting at
/// `data`, kept alive by `owner` (the Python Packing object).
template <class T>
py::array view(const T* data, std::size_t count, std::size_t cols, py::handle owner) {
  std::vector<py::ssize_t> shape = {static_cast<py::ssize_t>(count)};
  std::vector<py::ssize_t> strides = {static_cast<py::ssize_t>(sizeof(T) * (cols == 0 ? 1 : cols))};
  if (cols > 0) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(static_cast<py::ssize_t>(sizeof(T)));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// A (N, D) view of a vector of Vec<D> (contiguous: Vec<D> holds exactly D doubles).
template <int D>
py::array vec_view(const std::vector<Vec<D>>& v, py::handle owner) {
  static_assert(sizeof(Vec<D>) == D * sizeof(double));
  return view<double>(v.empty() ? nullptr : v.front().c.data(), v.size(), D, owner);
}

template <class T>
py::array scalar_view(const std::vector<T>& v, py::handle owner) {
  return view<T>(v.data(), v.size(), 0, owner);
}

/// The info() options, validated as `granjam info` validates its flags.
struct InfoOptions {
  NetworkOptions network;
  double sliding_tolerance = analysis::kDefaultSlidingTolerances.front();
};

template <int D>
py::dict info(const io::Packing<D>& packing, const InfoOptions& io) {
  using namespace analysis;
  const NetworkOptions& o = io.network;
  o.check();
  if (!(io.sliding_tolerance >= 0.0 && io.sliding_tolerance < 1.0))
    throw InputError("sliding_tolerance", fmt::format("must lie in [0, 1) (got {})", io.sliding_tolerance));
  const double mu = friction_of(packing.metadata, o.mu);

  // The summary granjam info reports (analysis/network_summary.hpp).
  const ContactNetwork<D> net = network_from_packing(packing);
  const NetworkSummary<D> sum = summarize_network(net, mu, o.force_threshold, o.rattler_min_contacts, io.sliding_tolerance);
  const RattlerAnalysis& r = sum.rattlers;

  py::dict d;
  d["dim"] = D;
  d["n"] = net.grain_count();
  d["contacts"] = net.contact_count();
  d["mu"] = mu;
  d["phi"] = sum.phi;
  d["pressure"] = sum.pressure;
  d["force_threshold"] = o.force_threshold;
  d["rattler_min_contacts"] = r.min_contacts;
  d["z"] = r.z;
  d["rattlers"] = r.rattler_count;
  d["rattler_fraction"] = r.rattler_fraction;
  d["z_all"] = sum.z_all;
  d["sliding_tolerance"] = io.sliding_tolerance;
  d["sliding_fraction"] = optional_float(sum.sliding_fraction);
  d["n_m"] = optional_float(sum.n_m);
  d["isostatic_bound"] = optional_float(sum.isostatic_bound);
  d["isostatic_margin"] = optional_float(sum.isostatic_margin);
  d["kappa"] = optional_float(sum.kappa);
  d["force_residual"] = sum.residuals.force;
  d["torque_residual"] = sum.residuals.torque;
  return d;
}

py::dict metadata_dict(const io::PackingMetadata& m) {
  py::dict d;
  for (const auto& [k, v] : m.numbers) d[py::str(k)] = v;
  for (const auto& [k, v] : m.integers) d[py::str(k)] = v;
  for (const auto& [k, v] : m.strings) d[py::str(k)] = v;
  return d;
}

// ---- theory ----------------------------------------------------------------------------------

int checked_dim(int dim) {
  if (dim != 2 && dim != 3) throw InputError("dim", fmt::format("must be 2 or 3 (got {})", dim));
  return dim;
}

double checked_kappa(int dim, const std::optional<double>& kappa) {
  if (!kappa) return theory::paper_kappa(dim);
  if (!(*kappa > 0.0) || !std::isfinite(*kappa))
    throw InputError("kappa", fmt::format("must be a finite number > 0 (got {})", *kappa));
  return *kappa;
}

/// Applies f(x) element-wise to a float array (or a scalar: then a float comes back), turning the
/// theory's std::invalid_argument into an InputError naming `name`.
template <class F>
py::object map(const char* name, py::object x, F&& f) {
  auto g = [&](double v) {
    try {
      return f(v);
    } catch (const std::invalid_argument& e) {
      throw InputError(name, fmt::format("{} (got {})", e.what(), v));
    }
  };
  return py::vectorize(g)(py::array_t<double, py::array::forcecast>(x));
}

void check_nonnegative(const char* name, double v) {
  if (!(v >= 0.0)) throw InputError(name, fmt::format("must be >= 0 or inf (got {})", v));
}

void define_theory(py::module_& t) {
  t.doc() = "The paper's predictions (docs/theory.md) as functions on numpy arrays or floats.";
  t.def("paper_kappa", [](int dim) { return theory::paper_kappa(checked_dim(dim)); }, py::arg("dim") = 3,
        "The paper's kappa_inf: 3.43 in 3D, 3.80 in 2D.");
  t.def(
      "z",
      [](py::object mu, int dim, std::optional<double> kappa) {
        checked_dim(dim);
        const double k = checked_kappa(dim, kappa);
        return map("mu", mu, [&](double v) {
          check_nonnegative("mu", v);
          return theory::critical_coordination(dim, k, v);
        });
      },
      py::arg("mu"), py::kw_only(), py::arg("dim") = 3, py::arg("kappa") = py::none(),
      "z_c(mu) by the extended Maxwell counting (Eq. 7 in 3D, Eq. 8 in 2D); mu in [0, inf].");
  t.def(
      "phi",
      [](py::object z, int dim) {
        if (checked_dim(dim) != 3) throw InputError("dim", "phi(z) exists only in 3D (Song, Wang & Makse)");
        return map("z", z, [](double v) {
          if (!(v >= 0.0) || !std::isfinite(v)) throw InputError("z", fmt::format("must be finite and >= 0 (got {})", v));
          return theory::volume_fraction_3d(v);
        });
      },
      py::arg("z"), py::kw_only(), py::arg("dim") = 3, "3D volume fraction phi = z / (z + 2 sqrt 3).");
  t.def(
      "ratio_density",
      [](py::object u, int dim, std::optional<double> kappa) {
        checked_dim(dim);
        const double k = checked_kappa(dim, kappa);
        return map("u", u, [&](double v) { return theory::ratio_density(dim, k, v); });
      },
      py::arg("u"), py::kw_only(), py::arg("dim") = 3, py::arg("kappa") = py::none(),
      "P_inf(u), the force-ratio density at mu = inf (the paper's Fig. 1 caption).");
  t.def(
      "sliding_fraction",
      [](py::object mu, int dim, std::optional<double> kappa) {
        checked_dim(dim);
        const double k = checked_kappa(dim, kappa);
        return map("mu", mu, [&](double v) {
          check_nonnegative("mu", v);
          return theory::predict_coordination(dim, k, v).sliding_fraction;
        });
      },
      py::arg("mu"), py::kw_only(), py::arg("dim") = 3, py::arg("kappa") = py::none(),
      "S(mu), the sliding fraction of the theory (Eq. 6 at lambda(z_c(mu))).");
  t.def(
      "predict",
      [](double mu, int dim, std::optional<double> kappa) {
        checked_dim(dim);
        const double k = checked_kappa(dim, kappa);
        check_nonnegative("mu", mu);
        const theory::MaxwellPrediction p = theory::predict_coordination(dim, k, mu);
        py::dict d;
        d["dim"] = p.dim;
        d["kappa"] = p.kappa;
        d["mu"] = p.mu;
        d["z"] = p.z;
        d["phi"] = optional_float(p.phi);
        d["lambda"] = p.lambda;
        d["sliding_fraction"] = p.sliding_fraction;
        d["eta"] = p.eta;
        d["n_m"] = p.n_m;
        d["isostatic_bound"] = p.isostatic_bound;
        d["isostatic_margin"] = p.isostatic_margin;
        return d;
      },
      py::arg("mu"), py::kw_only(), py::arg("dim") = 3, py::arg("kappa") = py::none(),
      "Everything `granjam theory --mu MU` prints, as a dict.");
}

}  // namespace

py::handle not_converged_error() { return g_not_converged; }

}  // namespace granjam::python

PYBIND11_MODULE(granjam, m) {
  using namespace granjam;
  using namespace granjam::python;
  m.doc() = "granjam: jammed packings of frictional grains (docs/python.md).";
  m.attr("__version__") = GRANJAM_VERSION;

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr e) {
    try {
      if (e) std::rethrow_exception(e);
    } catch (const InputError& err) {
      py::object exc = py::reinterpret_borrow<py::object>(input_error)(py::str(fmt::format("{}: {}", err.parameter(), err.what())));
      exc.attr("parameter") = err.parameter();
      PyErr_SetObject(input_error.ptr(), exc.ptr());
    }
  });
  g_not_converged = PyErr_NewExceptionWithDoc("granjam.NotConvergedError",
                                "pack() reached max_steps before a static packing; the attribute packing holds the "
                                "last state (static_reached = 0).",
                                PyExc_RuntimeError, nullptr);
  if (!g_not_converged) throw py::error_already_set();
  m.attr("NotConvergedError") = py::handle(g_not_converged);

  PackingClass packing(m, "Packing", "One packing (docs/file-format.md): read-only numpy arrays, info().");
  packing.def_static(
      "load",
      [](const std::string& path) {
        auto out = std::make_shared<PyPacking>();
        const int dim = io::packing_dimension(path);
        if (dim == 2)
          out->p = io::read_packing<2>(path);
        else
          out->p = io::read_packing<3>(path);
        return out;
      },
      py::arg("path"), "Reads a granjam packing file (2D or 3D).");
  packing.def(
      "save", [](const PyPacking& self, const std::string& path) {
        self.visit([&](const auto& p) { io::write_packing(path, p); });
      },
      py::arg("path"), "Writes the packing atomically (a fresh content checksum).");
  packing.def_property_readonly("dim", &PyPacking::dim);
  packing.def_property_readonly("n", [](const PyPacking& s) {
    return s.visit([](const auto& p) { return p.particles.size(); });
  });
  packing.def_property_readonly("box", [](py::object self) {
    const auto& s = self.cast<const PyPacking&>();
    return s.visit([&](const auto& p) {
      const auto& l = p.box.lengths();
      return view<double>(l.c.data(), l.c.size(), 0, self);
    });
  });
  packing.def_property_readonly("position", [](py::object self) {
    return self.cast<const PyPacking&>().visit([&](const auto& p) { return vec_view(p.particles.position, self); });
  });
  packing.def_property_readonly("velocity", [](py::object self) {
    return self.cast<const PyPacking&>().visit([&](const auto& p) { return vec_view(p.particles.velocity, self); });
  });
  packing.def_property_readonly(
      "angular_velocity",
      [](py::object self) {
        const auto& s = self.cast<const PyPacking&>();
        if (s.dim() == 2) return scalar_view(std::get<0>(s.p).particles.angular_velocity, self);
        return vec_view(std::get<1>(s.p).particles.angular_velocity, self);
      },
      "(N, 3) in 3D, (N) in 2D (about the plane normal).");
  packing.def_property_readonly("radius", [](py::object self) {
    return self.cast<const PyPacking&>().visit([&](const auto& p) { return scalar_view(p.particles.radius, self); });
  });
  packing.def_property_readonly("mass", [](py::object self) {
    return self.cast<const PyPacking&>().visit([&](const auto& p) { return scalar_view(p.particles.mass, self); });
  });
  packing.def_property_readonly("id", [](py::object self) {
    return self.cast<const PyPacking&>().visit([&](const auto& p) { return scalar_view(p.particles.id, self); });
  });
  packing.def_property_readonly(
      "pairs",
      [](py::object self) {
        return self.cast<const PyPacking&>().visit([&](const auto& p) {
          const auto& v = p.contacts.pairs;
          return view<std::uint32_t>(v.empty() ? nullptr : v.front().data(), v.size(), 2, self);
        });
      },
      "(M, 2) uint32 grain rows i < j, sorted.");
  packing.def_property_readonly("normal_force", [](py::object self) {
    return self.cast<const PyPacking&>().visit([&](const auto& p) { return scalar_view(p.contacts.normal_force, self); });
  });
  packing.def_property_readonly("tangential_force", [](py::object self) {
    return self.cast<const PyPacking&>().visit([&](const auto& p) { return vec_view(p.contacts.tangential_force, self); });
  });
  packing.def_property_readonly("sliding", [](py::object self) {
    return self.cast<const PyPacking&>().visit([&](const auto& p) { return scalar_view(p.contacts.sliding, self); });
  });
  packing.def_property_readonly(
      "metadata",
      [](const PyPacking& s) { return s.visit([](const auto& p) { return metadata_dict(p.metadata); }); },
      "The file's root attributes (but dim and content_checksum) as a new dict.");
  packing.def_property_readonly(
      "protocol",
      [](const PyPacking& s) {
        return s.visit([](const auto& p) {
          py::dict d;
          for (const auto& [k, v] : p.metadata.series) d[py::str(k)] = py::array_t<double>(v.size(), v.data());
          return d;
        });
      },
      "The /protocol series (e.g. the jamming ladder) as a dict of new arrays.");
  packing.def_property_readonly(
      "stored_checksum", [](const PyPacking& s) { return s.visit([](const auto& p) { return p.stored_checksum; }); },
      "The checksum the file held (None for a packing not read from a file).");
  packing.def(
      "checksum", [](const PyPacking& s) { return s.visit([](const auto& p) { return io::packing_checksum(p); }); },
      "The content checksum its file would hold ('sha256:...'; docs/file-format.md).");
  packing.def(
      "info",
      [](const PyPacking& s, std::optional<double> mu, double force_threshold, std::optional<int> rattler_min_contacts,
         double sliding_tolerance) {
        InfoOptions o{{mu, force_threshold, rattler_min_contacts}, sliding_tolerance};
        return s.visit([&](const auto& p) { return info(p, o); });
      },
      py::kw_only(), py::arg("mu") = py::none(), py::arg("force_threshold") = analysis::kDefaultForceBearingThreshold,
      py::arg("rattler_min_contacts") = py::none(),
      py::arg("sliding_tolerance") = analysis::kDefaultSlidingTolerances.front(),
      "The contact network summary of `granjam info` (docs/analysis.md) as a dict.");
  packing.def("__repr__", [](const PyPacking& s) {
    return s.visit([&](const auto& p) {
      return fmt::format("<granjam.Packing {}D, {} grains, {} contacts>", s.dim(), p.particles.size(),
                         p.contacts.size());
    });
  });

  define_from_arrays(packing);
  define_pack(m);
  py::module_ a = m.def_submodule("analysis");
  define_analysis(a);
  py::module_ t = m.def_submodule("theory");
  define_theory(t);
}
