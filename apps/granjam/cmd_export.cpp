// granjam export: a packing to another code's or a viewer's format. Input: a granjam packing file
// (HDF5, recognised by its signature; the dimension is read from it) or a LAMMPS data file
// (atom_style sphere; the dimension from --dim).
#include <fstream>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "granjam/io/lammps_data.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/io/visual_formats.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

struct ExportOptions {
  std::string input;
  std::string format = "lammps-data";
  std::string output;
  int dim = 3;
};

template <int D>
void write_as(const ExportOptions& o, const PeriodicBox<D>& box, const Particles<D>& grains) {
  if (o.format == "lammps-data")
    io::write_lammps_data<D>(o.output, box, grains, "granjam export of " + o.input);
  else if (o.format == "lammps-dump")
    io::write_lammps_dump<D>(o.output, box, grains, 0);
  else if (o.format == "xyz")
    io::write_extended_xyz<D>(o.output, box, grains);
  else
    io::write_vtk<D>(o.output, box, grains);
}

template <int D>
void run(const ExportOptions& o, bool hdf5) {
  if (hdf5) {
    const io::Packing<D> packing = io::read_packing<D>(o.input);
    write_as<D>(o, packing.box, packing.particles);
  } else {
    const io::LammpsData<D> data = io::read_lammps_data<D>(o.input);
    write_as<D>(o, data.box, data.particles);
  }
}

}  // namespace

void register_export(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand(
      "export", "Write a packing as a LAMMPS data file or dump, extended XYZ (OVITO) or VTK (ParaView)");
  cmd->add_option("input", o->input, "packing: a granjam packing file (HDF5) or a LAMMPS data file")->required();
  cmd->add_option("--format", o->format, "lammps-data, lammps-dump, xyz or vtk")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "output file (written atomically)")->required();
  auto* dim_option = cmd->add_option("--dim", o->dim, "dimension of a LAMMPS data file, 2 or 3 (packing files carry theirs)")
                         ->capture_default_str();
  cmd->callback([o, dim_option] {
    if (o->format != "lammps-data" && o->format != "lammps-dump" && o->format != "xyz" && o->format != "vtk")
      throw InputError("--format", fmt::format("must be lammps-data, lammps-dump, xyz or vtk (got '{}')", o->format));
    require_writable_output("--output", o->output);
    const bool hdf5 = io::is_hdf5_file(o->input);
    const int dim = hdf5 ? io::packing_dimension(o->input) : o->dim;
    if (hdf5 && dim_option->count() > 0 && o->dim != dim)
      throw InputError("--dim", fmt::format("'{}' is a {}D packing file (got --dim {}); a packing file carries its "
                                            "dimension, so --dim can be left out", o->input, dim, o->dim));
    with_dimension(dim, [&](auto d) { run<d()>(*o, hdf5); });
  });
}

}  // namespace granjam::cli
