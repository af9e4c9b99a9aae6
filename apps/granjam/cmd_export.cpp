// granjam export: a packing to another code's or a viewer's format. Input: a granjam packing file
// (HDF5, recognised by its signature; the dimension is read from it) or a LAMMPS data file
// (atom_style sphere; the dimension from --dim). The viewer formats (xyz, vtk, lammps-dump) carry
// per-grain analysis columns unless --no-analysis: the contact count and the rattler flag
// (packing files, which hold the contacts; the flag needs the file's mu), and the shell's
// neighbour count, the local bond order and the crystal-like flag (docs/analysis.md, A2 and
// A12a-A12b), so that OVITO or ParaView can colour grains by them.
#include <fstream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "output_not_input.hpp"
#include "granjam/analysis/bond_order.hpp"
#include "granjam/analysis/contact_network.hpp"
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
  bool no_analysis = false;
};

std::vector<double> as_doubles(const std::vector<std::uint8_t>& flags) { return {flags.begin(), flags.end()}; }

/// The per-grain columns of a viewer export: `contacts` when the contacts are known, `rattler`
/// when the friction is known too (the default rule and force threshold of granjam info), then
/// `neighbours`, `local_order` and `crystal_like` from the positions.
template <int D>
io::GrainColumns analysis_columns(const analysis::ContactNetwork<D>& net, bool with_contacts,
                                  std::optional<double> mu) {
  io::GrainColumns columns;
  if (with_contacts) {
    std::vector<double> contacts(net.grain_count(), 0.0);
    for (const auto& [i, j] : net.pairs) contacts[i] += 1.0, contacts[j] += 1.0;
    columns.add("contacts", std::move(contacts));
    if (mu) {
      const analysis::RattlerAnalysis r =
          analysis::remove_rattlers(net.grain_count(), net.pairs, net.normal_force,
                                    analysis::kDefaultForceBearingThreshold, analysis::default_rattler_min_contacts(D, *mu));
      columns.add("rattler", as_doubles(r.rattler));
    }
  }
  const analysis::LocalBondOrder order = analysis::local_bond_order(net);
  columns.add("neighbours", std::vector<double>(order.neighbours.begin(), order.neighbours.end()));
  columns.add("local_order", order.grain_order);
  columns.add("crystal_like", as_doubles(order.crystal_like));
  return columns;
}

/// The file's mu, or nothing when it has none (the rattler rule then has no default).
std::optional<double> file_friction(const std::string& path, const io::PackingMetadata& metadata) {
  if (metadata.numbers.find("mu") == metadata.numbers.end()) return std::nullopt;
  return packing_friction(path, metadata);
}

template <int D>
void write_as(const ExportOptions& o, const PeriodicBox<D>& box, const Particles<D>& grains,
              const io::GrainColumns& columns) {
  if (o.format == "lammps-data")
    io::write_lammps_data<D>(o.output, box, grains, "granjam export of " + o.input);
  else if (o.format == "lammps-dump")
    io::write_lammps_dump<D>(o.output, box, grains, 0, columns);
  else if (o.format == "xyz")
    io::write_extended_xyz<D>(o.output, box, grains, columns);
  else
    io::write_vtk<D>(o.output, box, grains, columns);
}

template <int D>
void run(const ExportOptions& o, bool hdf5) {
  const bool columns_wanted = !o.no_analysis && o.format != "lammps-data";
  if (hdf5) {
    const io::Packing<D> packing = io::read_packing<D>(o.input);
    io::GrainColumns columns;
    if (columns_wanted)
      columns = analysis_columns<D>(analysis::network_from_packing(packing), true,
                                    file_friction(o.input, packing.metadata));
    write_as<D>(o, packing.box, packing.particles, columns);
  } else {
    const io::LammpsData<D> data = io::read_lammps_data<D>(o.input);
    io::GrainColumns columns;
    if (columns_wanted) {
      analysis::ContactNetwork<D> net;  // positions only: a data file holds no contacts
      net.box = data.box;
      net.position = data.particles.position;
      net.radius = data.particles.radius;
      columns = analysis_columns<D>(net, false, std::nullopt);
    }
    write_as<D>(o, data.box, data.particles, columns);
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
  cmd->add_flag("--no-analysis", o->no_analysis,
                 "xyz, vtk and lammps-dump without the per-grain columns contacts, rattler, neighbours, local_order, "
                 "crystal_like");
  cmd->callback([o, dim_option] {
    if (o->format != "lammps-data" && o->format != "lammps-dump" && o->format != "xyz" && o->format != "vtk")
      throw InputError("--format", fmt::format("must be lammps-data, lammps-dump, xyz or vtk (got '{}')", o->format));
    require_writable_output("--output", o->output);
    require_output_not_input("--output", o->output, {{"the input", o->input}});
    const bool hdf5 = io::is_hdf5_file(o->input);
    const int dim = hdf5 ? io::packing_dimension(o->input) : o->dim;
    if (hdf5 && dim_option->count() > 0 && o->dim != dim)
      throw InputError("--dim", fmt::format("'{}' is a {}D packing file (got --dim {}); a packing file carries its "
                                            "dimension, so --dim can be left out", o->input, dim, o->dim));
    with_dimension(dim, [&](auto d) { run<d()>(*o, hdf5); });
  });
}

}  // namespace granjam::cli
