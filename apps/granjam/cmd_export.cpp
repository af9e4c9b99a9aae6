// granjam export: a packing to another code's or a viewer's format. Input for now: a LAMMPS data
// file (atom_style sphere), e.g. the benchmark's cached standard packing; granjam's own HDF5
// packing files come with the jamming protocol.
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "granjam/io/lammps_data.hpp"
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
void run(const ExportOptions& o) {
  const io::LammpsData<D> data = io::read_lammps_data<D>(o.input);
  if (o.format == "lammps-data")
    io::write_lammps_data<D>(o.output, data.box, data.particles, "granjam export of " + o.input);
  else if (o.format == "xyz")
    io::write_extended_xyz<D>(o.output, data.box, data.particles);
  else
    io::write_vtk<D>(o.output, data.box, data.particles);
}

}  // namespace

void register_export(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand("export", "Write a packing as a LAMMPS data file, extended XYZ (OVITO) or VTK (ParaView)");
  cmd->add_option("input", o->input, "packing: a LAMMPS data file (atom_style sphere)")->required();
  cmd->add_option("--format", o->format, "lammps-data, xyz or vtk")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "output file (written atomically)")->required();
  cmd->add_option("--dim", o->dim, "dimension of the packing, 2 or 3")->capture_default_str();
  cmd->callback([o] {
    if (o->format != "lammps-data" && o->format != "xyz" && o->format != "vtk")
      throw InputError("--format", fmt::format("must be lammps-data, xyz or vtk (got '{}')", o->format));
    if (o->dim == 2)
      run<2>(*o);
    else if (o->dim == 3)
      run<3>(*o);
    else
      throw InputError("--dim", fmt::format("must be 2 or 3 (got {})", o->dim));
  });
}

}  // namespace granjam::cli
