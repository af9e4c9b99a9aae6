// Packing.from_arrays(...): a packing from the user's own numpy arrays (grains, box, contacts,
// metadata), checked as a packing file is checked on reading (docs/file-format.md), so that
// granjam.analysis and save() work on data made anywhere. Every error is an InputError naming
// the argument.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "granjam/material/material.hpp"
#include "granjam/util/errors.hpp"
#include "granjam_module.hpp"

namespace granjam::python {
namespace {

/// A C-contiguous float64 array of `rows` x `cols` (cols 0: one-dimensional) with finite values.
py::array_t<double> float_array(const char* name, py::handle v, std::size_t rows, std::size_t cols) {
  // ensure() converts what numpy can convert and returns null (error cleared) otherwise.
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
  if (!a) throw InputError(name, "must be an array of numbers");
  const std::string want = cols == 0 ? fmt::format("({},)", rows) : fmt::format("({}, {})", rows, cols);
  const bool shape_ok = cols == 0 ? (a.ndim() == 1 && static_cast<std::size_t>(a.shape(0)) == rows)
                                  : (a.ndim() == 2 && static_cast<std::size_t>(a.shape(0)) == rows &&
                                     static_cast<std::size_t>(a.shape(1)) == cols);
  if (!shape_ok) {
    std::string got = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) got += fmt::format("{}{}", k ? ", " : "", a.shape(k));
    got += a.ndim() == 1 ? ",)" : ")";
    throw InputError(name, fmt::format("must have shape {} (got {})", want, got));
  }
  const double* d = a.data();
  for (py::ssize_t k = 0; k < a.size(); ++k)
    if (!std::isfinite(d[k])) throw InputError(name, fmt::format("entry {} is not finite ({})", k, d[k]));
  return a;
}

/// A one- or two-dimensional integer array as int64 (a float array is refused, not rounded).
py::array_t<std::int64_t> integer_array(const char* name, py::handle v) {
  const py::array raw = py::array::ensure(v);
  if (!raw) throw InputError(name, "must be an array of integers");
  const char kind = raw.dtype().kind();
  if (raw.size() > 0 && kind != 'i' && kind != 'u') throw InputError(name, "must be an array of integers");
  return py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(raw);
}

std::size_t leading(const char* name, py::handle v) {
  const py::array a = py::array::ensure(v);
  if (!a || a.ndim() < 1) throw InputError(name, "must be an array with one row per item");
  return static_cast<std::size_t>(a.shape(0));
}

io::PackingMetadata metadata_of(const py::handle& v) {
  io::PackingMetadata md;
  if (v.is_none()) return md;
  if (!py::isinstance<py::dict>(v)) throw InputError("metadata", "must be a dict of str to float, int or str");
  for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(v)) {
    if (!py::isinstance<py::str>(key)) throw InputError("metadata", "keys must be strings");
    const std::string k = key.cast<std::string>();
    if (k == "dim" || k == "content_checksum")
      throw InputError("metadata", fmt::format("'{}' is set by granjam, not by the metadata", k));
    if (py::isinstance<py::bool_>(value))
      md.integers[k] = value.cast<bool>() ? 1 : 0;
    else if (py::isinstance<py::int_>(value))
      md.integers[k] = value.cast<std::int64_t>();
    else if (py::isinstance<py::float_>(value))
      md.numbers[k] = value.cast<double>();
    else if (py::isinstance<py::str>(value))
      md.strings[k] = value.cast<std::string>();
    else if (py::hasattr(value, "dtype") && py::hasattr(value, "item") && py::array::ensure(value).ndim() == 0) {
      const py::object item = py::reinterpret_borrow<py::object>(value).attr("item")();
      if (py::isinstance<py::float_>(item))
        md.numbers[k] = item.cast<double>();
      else if (py::isinstance<py::int_>(item) && !py::isinstance<py::bool_>(item))
        md.integers[k] = item.cast<std::int64_t>();
      else
        throw InputError("metadata", fmt::format("'{}': must be a float, int or str", k));
    } else {
      throw InputError("metadata", fmt::format("'{}': must be a float, int or str (got {})", k,
                                               py::repr(value).cast<std::string>()));
    }
  }
  return md;
}

template <int D>
std::shared_ptr<PyPacking> build(py::handle box_in, py::handle position_in, py::handle radius_in, const py::dict& a) {
  auto get = [&](const char* k) -> py::object { return a.contains(k) ? py::object(a[k]) : py::object(py::none()); };
  io::Packing<D> p;
  p.metadata = metadata_of(get("metadata"));

  const py::array_t<double> box = float_array("box", box_in, D, 0);
  Vec<D> l;
  for (int k = 0; k < D; ++k) {
    if (!(box.at(k) > 0.0)) throw InputError("box", fmt::format("lengths must be > 0 (got {})", box.at(k)));
    l[k] = box.at(k);
  }
  p.box = PeriodicBox<D>(l);

  const std::size_t n = leading("position", position_in);
  if (n < 1) throw InputError("position", "needs at least one grain");
  const py::array_t<double> x = float_array("position", position_in, n, D);
  const py::array_t<double> r = float_array("radius", radius_in, n, 0);
  Particles<D>& g = p.particles;
  g.position.resize(n);
  g.velocity.assign(n, Vec<D>{});
  g.angular_velocity.assign(n, Angular<D>{});
  g.force.assign(n, Vec<D>{});
  g.torque.assign(n, Angular<D>{});
  g.radius.assign(r.data(), r.data() + n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < D; ++k) g.position[i][k] = x.data()[i * D + k];
    if (!(g.radius[i] > 0.0)) throw InputError("radius", fmt::format("grain {} has radius {}", i, g.radius[i]));
  }
  if (!get("velocity").is_none()) {
    const py::array_t<double> v = float_array("velocity", get("velocity"), n, D);
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < D; ++k) g.velocity[i][k] = v.data()[i * D + k];
  }
  if (!get("angular_velocity").is_none()) {
    const py::array_t<double> w = float_array("angular_velocity", get("angular_velocity"), n, D == 3 ? 3 : 0);
    for (std::size_t i = 0; i < n; ++i) {
      if constexpr (D == 3)
        for (int k = 0; k < 3; ++k) g.angular_velocity[i][k] = w.data()[i * 3 + k];
      else
        g.angular_velocity[i] = w.data()[i];
    }
  }
  if (!get("mass").is_none()) {
    const py::array_t<double> m = float_array("mass", get("mass"), n, 0);
    g.mass.assign(m.data(), m.data() + n);
    for (std::size_t i = 0; i < n; ++i)
      if (!(g.mass[i] > 0.0)) throw InputError("mass", fmt::format("grain {} has mass {}", i, g.mass[i]));
  } else {
    // Sphere masses at the density given, else the metadata's density, else 2500 kg/m^3.
    double rho = 2500.0;
    if (auto it = p.metadata.numbers.find("density"); it != p.metadata.numbers.end()) rho = it->second;
    if (!get("density").is_none()) rho = get("density").template cast<double>();
    if (!(rho > 0.0) || !std::isfinite(rho)) throw InputError("density", fmt::format("must be > 0 (got {})", rho));
    for (double ri : g.radius) g.mass.push_back(sphere_mass(ri, rho));
  }
  g.inverse_mass.resize(n);
  g.inverse_inertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    g.inverse_mass[i] = 1.0 / g.mass[i];
    g.inverse_inertia[i] = 1.0 / sphere_moment_of_inertia(g.mass[i], g.radius[i]);
  }
  g.id.resize(n);
  if (!get("id").is_none()) {
    const py::array_t<std::int64_t> id = integer_array("id", get("id"));
    if (id.ndim() != 1 || static_cast<std::size_t>(id.shape(0)) != n)
      throw InputError("id", fmt::format("must have shape ({},)", n));
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t v = id.data()[i];
      if (v < 0 || v > 0xffffffffLL) throw InputError("id", fmt::format("id {} of grain {} is not a uint32", v, i));
      if (i > 0 && v <= id.data()[i - 1]) throw InputError("id", fmt::format("ids must increase strictly (row {})", i));
      g.id[i] = static_cast<std::uint32_t>(v);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) g.id[i] = static_cast<std::uint32_t>(i);
  }

  io::PackingContacts<D>& c = p.contacts;
  const py::object pairs_in = get("pairs");
  if (pairs_in.is_none()) {
    for (const char* k : {"normal_force", "tangential_force", "sliding"})
      if (!get(k).is_none()) throw InputError(k, "needs pairs");
  } else {
    const std::size_t m = leading("pairs", pairs_in);
    const py::array_t<std::int64_t> ij = integer_array("pairs", pairs_in);
    if (m > 0 && (ij.ndim() != 2 || ij.shape(1) != 2)) throw InputError("pairs", "must have shape (M, 2)");
    if (get("normal_force").is_none()) throw InputError("normal_force", "is needed with pairs (one F_n >= 0 per pair)");
    const py::array_t<double> fn = float_array("normal_force", get("normal_force"), m, 0);
    c.pairs.resize(m);
    c.normal_force.assign(fn.data(), fn.data() + m);
    c.tangential_force.assign(m, Vec<D>{});
    c.sliding.assign(m, 0);
    for (std::size_t k = 0; k < m; ++k) {
      const std::int64_t i = ij.data()[2 * k], j = ij.data()[2 * k + 1];
      if (i < 0 || j >= static_cast<std::int64_t>(n) || !(i < j))
        throw InputError("pairs", fmt::format("pair {} is ({}, {}): rows must satisfy 0 <= i < j < {}", k, i, j, n));
      if (k > 0 && !(std::pair(i, j) > std::pair<std::int64_t, std::int64_t>(c.pairs[k - 1][0], c.pairs[k - 1][1])))
        throw InputError("pairs", fmt::format("pairs must be sorted by (i, j) without repeats (pair {})", k));
      c.pairs[k] = {static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)};
      if (!(c.normal_force[k] >= 0.0))
        throw InputError("normal_force", fmt::format("contact {} has F_n = {} < 0", k, c.normal_force[k]));
    }
    if (!get("tangential_force").is_none()) {
      const py::array_t<double> ft = float_array("tangential_force", get("tangential_force"), m, D);
      for (std::size_t k = 0; k < m; ++k)
        for (int d = 0; d < D; ++d) c.tangential_force[k][d] = ft.data()[k * D + d];
    }
    if (!get("sliding").is_none()) {
      const py::array_t<std::int64_t> sl = integer_array("sliding", get("sliding"));
      if (sl.ndim() != 1 || static_cast<std::size_t>(sl.shape(0)) != m)
        throw InputError("sliding", fmt::format("must have shape ({},)", m));
      for (std::size_t k = 0; k < m; ++k) {
        if (sl.data()[k] != 0 && sl.data()[k] != 1) throw InputError("sliding", "entries must be 0 or 1");
        c.sliding[k] = static_cast<std::uint8_t>(sl.data()[k]);
      }
    }
  }
  auto out = std::make_shared<PyPacking>();
  out->p = std::move(p);
  return out;
}

}  // namespace

void define_from_arrays(PackingClass& c) {
  c.def_static(
      "from_arrays",
      [](py::object box, py::object position, py::object radius, py::kwargs kwargs) {
        static const std::vector<std::string> known = {"pairs",    "normal_force", "tangential_force",
                                                       "sliding",  "velocity",     "angular_velocity",
                                                       "mass",     "id",           "metadata",
                                                       "density"};
        py::dict a;
        for (const auto& [k, v] : kwargs) {
          const std::string name = k.cast<std::string>();
          if (std::find(known.begin(), known.end(), name) == known.end())
            throw py::type_error(fmt::format("from_arrays() got an unexpected keyword argument '{}'", name));
          a[k] = v;
        }
        const std::size_t dim = leading("box", box);
        if (dim != 2 && dim != 3) throw InputError("box", fmt::format("must hold 2 or 3 lengths (got {})", dim));
        if (dim == 2) return build<2>(box, position, radius, a);
        return build<3>(box, position, radius, a);
      },
      py::arg("box"), py::arg("position"), py::arg("radius"),
      R"(from_arrays(box, position, radius, *, pairs=None, normal_force=None, tangential_force=None,
            sliding=None, velocity=None, angular_velocity=None, mass=None, id=None,
            metadata=None, density=None) -> Packing

A packing from numpy arrays (copied): box (D,) lengths [m] (D = 2 or 3), position (N, D),
radius (N,); contacts as pairs (M, 2) of grain rows, 0 <= i < j < N, sorted, with normal_force
(M,) >= 0 [N], tangential_force (M, D) on grain i (default 0) and sliding (M,) 0/1 (default 0);
velocity (N, D) and angular_velocity ((N, 3) in 3D, (N,) in 2D) default 0; mass (N,) defaults
to sphere masses at density (else metadata['density'], else 2500 kg/m^3); id (N,) strictly
increasing (default 0..N-1); metadata a dict of str to float, int or str (e.g. {'mu': 0.3}).
Every problem raises InputError naming the argument.)");
}

}  // namespace granjam::python
