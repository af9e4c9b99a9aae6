// Pieces shared by the files of the Python module granjam (docs/python.md): the Packing object,
// numpy views, and the options of the network analysis.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <variant>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "granjam/io/packing_file.hpp"

namespace granjam::python {

namespace py = pybind11;

/// A packing of either dimension (read from a file, made by pack() or from arrays).
struct PyPacking {
  std::variant<io::Packing<2>, io::Packing<3>> p;

  int dim() const { return p.index() == 0 ? 2 : 3; }
  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), p);
  }
};

using PackingClass = py::class_<PyPacking, std::shared_ptr<PyPacking>>;

py::object optional_float(const std::optional<double>& v);

/// The friction of an analysis: `given` (>= 0 or inf), else the packing's attribute mu. Throws
/// InputError("mu").
double friction_of(const io::PackingMetadata& metadata, const std::optional<double>& given);

/// The options every network analysis takes (info(), granjam.analysis), checked as granjam info
/// checks its flags; throws InputError naming the keyword.
struct NetworkOptions {
  std::optional<double> mu;
  double force_threshold = 1e-6;
  std::optional<int> rattler_min_contacts;
  void check() const;
};

/// The Python exception granjam.NotConvergedError (a RuntimeError), set up by the module.
py::handle not_converged_error();

void define_pack(py::module_& m);
void define_from_arrays(PackingClass& c);
void define_analysis(py::module_& a);

}  // namespace granjam::python
