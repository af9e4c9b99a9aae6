// granjam import: the packing of another DEM code (LAMMPS, LIGGGHTS, YADE) as a granjam packing
// file, checked as granjam checks its own: forces split along the branch vector, contacts
// recomputed from positions and radii and compared with the listed ones, z, phi, pressure and
// force and torque balance, so that the user learns whether the other code's packing was
// static. Formats, conventions and signs: docs/import.md.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "output_not_input.hpp"
#include "granjam/analysis/import_check.hpp"
#include "granjam/io/import_sources.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/material/validate.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

struct ImportOptions {
  std::string format;
  std::string grains;
  std::string contacts;
  std::string output;
  std::optional<long long> step;
  std::optional<std::string> local_columns;
  std::optional<std::string> box;
  std::string dim = "auto";
  double mu = 0.0;
  std::optional<double> youngs_modulus, shear_modulus, poisson_ratio, density, restitution;
  double force_threshold = analysis::kDefaultForceBearingThreshold;
  std::optional<int> rattler_min_contacts;
  std::optional<std::string> sliding_tolerance;
  double force_tolerance = 1e-4;
  double torque_tolerance = 1e-4;
  bool json = false;
};

/// --box LX,LY,LZ.
io::Triple parse_box(const std::string& text) {
  io::Triple l{};
  std::stringstream items(text);
  std::string item;
  int k = 0;
  while (std::getline(items, item, ',')) {
    const double v = parse_number(item).value_or(NAN);
    if (k >= 3 || !(v > 0.0) || !std::isfinite(v))
      throw InputError("--box", fmt::format("must be three positive lengths LX,LY,LZ (got '{}')", text));
    l[k++] = v;
  }
  if (k != 3) throw InputError("--box", fmt::format("must be three positive lengths LX,LY,LZ (got '{}')", text));
  return l;
}

std::optional<int> parse_dim(const std::string& text) {
  if (text == "auto") return std::nullopt;
  if (text == "2") return 2;
  if (text == "3") return 3;
  throw InputError("--dim", fmt::format("must be 2, 3 or auto (got '{}')", text));
}

/// A material constant: the command line's, else the source's (validated, naming the file).
std::optional<double> constant(const std::optional<double>& given, const io::ImportedState& s, const char* key) {
  if (given) return given;
  if (const auto it = s.material.find(key); it != s.material.end()) return it->second;
  return std::nullopt;
}

/// Material attributes (the names granjam pack writes), from the command line or the source.
io::PackingMetadata material_metadata(const ImportOptions& o, const io::ImportedState& s, double mu) {
  io::PackingMetadata md;
  md.numbers["mu"] = mu;
  const auto nu = constant(o.poisson_ratio, s, "poisson_ratio");
  const std::string from_file = s.grains_file;
  if (nu) require_poisson_ratio(o.poisson_ratio ? "--poisson" : from_file, *nu);
  std::optional<double> e = constant(o.youngs_modulus, s, "youngs_modulus");
  if (e) require_positive(o.youngs_modulus ? "--youngs-modulus" : from_file, *e);
  std::optional<double> g = o.shear_modulus;
  if (g) require_positive("--shear-modulus", *g);
  if (nu && e && !g) g = Material{*e, *nu, 1.0}.shear_modulus();
  if (nu && g && !e) e = Material::from_shear_modulus(*g, *nu, 1.0).youngs_modulus;
  if (e) md.numbers["youngs_modulus"] = *e;
  if (g) md.numbers["shear_modulus"] = *g;
  if (nu) md.numbers["poisson_ratio"] = *nu;
  if (const auto rho = constant(o.density, s, "density")) md.numbers["density"] = *rho;
  if (o.restitution) md.numbers["restitution"] = *o.restitution;
  md.strings["granjam_version"] = GRANJAM_VERSION;
  md.strings["source"] = "granjam import " + o.format;
  return md;
}

std::string optional_text(const std::optional<double>& v) { return v ? fmt::format("{:.3g}", *v) : "n/a"; }

template <int D>
void run(const ImportOptions& o, const io::ImportedState& state, double mu, const analysis::ImportSettings& settings) {
  analysis::ImportedPacking<D> imported = analysis::build_imported_packing<D>(state, settings);
  io::Packing<D>& packing = imported.packing;
  const io::PackingMetadata material = material_metadata(o, state, mu);
  for (const auto& [k, v] : material.numbers) packing.metadata.numbers[k] = v;
  for (const auto& [k, v] : material.strings) packing.metadata.strings[k] = v;
  io::write_packing<D>(o.output, packing);

  const analysis::ImportCheck& c = imported.check;
  const analysis::NetworkSummary<D>& sum = imported.summary;
  const std::size_t n = packing.particles.size();
  if (o.json) {
    nlohmann::json j = {{"output", o.output},
                        {"format", state.format},
                        {"grains_file", state.grains_file},
                        {"contacts_file", state.contacts_file},
                        {"timestep", state.timestep ? nlohmann::json(*state.timestep) : nlohmann::json(nullptr)},
                        {"dim", D},
                        {"n", n},
                        {"mu", friction_json(mu)},
                        {"contacts_listed", c.listed},
                        {"contacts", c.kept},
                        {"listed_not_touching", c.not_touching_without_force + c.not_touching_with_force},
                        {"listed_not_touching_with_force", c.not_touching_with_force},
                        {"max_force_not_touching", c.max_force_not_touching},
                        {"contacts_geometric", c.geometric},
                        {"contacts_missing", c.missing},
                        {"max_missing_overlap", c.max_missing_overlap},
                        {"attractive_contacts", c.attractive},
                        {"max_attractive", c.max_attractive},
                        {"normal_misalignment", optional_json(c.normal_misalignment)},
                        {"out_of_plane", optional_json(c.out_of_plane)},
                        {"sliding_contacts", c.sliding},
                        {"position_digits", state.position_digits},
                        {"force_digits", state.force_digits},
                        {"phi", sum.phi},
                        {"pressure", sum.pressure},
                        {"z", sum.rattlers.z},
                        {"z_all", sum.z_all},
                        {"rattler_min_contacts", sum.rattlers.min_contacts},
                        {"rattler_fraction", sum.rattlers.rattler_fraction},
                        {"force_residual", sum.residuals.force},
                        {"torque_residual", sum.residuals.torque},
                        {"force_tolerance", settings.force_tolerance},
                        {"torque_tolerance", settings.torque_tolerance},
                        {"static", c.static_reached},
                        {"warnings", c.warnings}};
    print_json(j);
    return;
  }
  const char* unit = D == 3 ? "Pa" : "N/m";
  std::cout << fmt::format("granjam import: {} {} + {}{} -> {}\n", state.format, state.grains_file, state.contacts_file,
                           state.timestep ? fmt::format(" (timestep {})", *state.timestep) : std::string(), o.output);
  std::cout << fmt::format("  grains              {} ({}D, mu = {})\n", n, D, mu);
  std::cout << fmt::format("  listed contacts     {}: {} touch (kept), {} do not touch ({} of them with a force)\n",
                           c.listed, c.kept, c.not_touching_without_force + c.not_touching_with_force,
                           c.not_touching_with_force);
  std::cout << fmt::format("  recomputed          {} touching pairs from positions and radii, {} of them not listed\n",
                           c.geometric, c.missing);
  std::cout << fmt::format("  normal parts        largest sine to the branch vector {}\n", optional_text(c.normal_misalignment));
  std::cout << fmt::format("  attractive          {} contacts with F_n < 0 (set to 0)\n", c.attractive);
  std::cout << fmt::format("  volume fraction     {:.5f}\n", sum.phi);
  std::cout << fmt::format("  pressure            {:.5g} {} (contact part of the Love-Weber stress)\n", sum.pressure, unit);
  std::cout << fmt::format("  z                   {:.4f} (rattlers: fewer than {} contacts, {:.2f} %); z_all {:.4f}\n",
                           sum.rattlers.z, sum.rattlers.min_contacts, 100.0 * sum.rattlers.rattler_fraction, sum.z_all);
  std::cout << fmt::format("  sliding             {} contacts at the Coulomb limit\n", c.sliding);
  std::cout << fmt::format("  force residual      {:.3g} <F_n> (largest on a non-rattler; tolerance {:g})\n",
                           sum.residuals.force, settings.force_tolerance);
  std::cout << fmt::format("  torque residual     {:.3g} <F_n><R> (tolerance {:g})\n", sum.residuals.torque,
                           settings.torque_tolerance);
  std::cout << fmt::format("  static              {}\n", c.static_reached ? "yes (force and torque balance within the tolerances)"
                                                                          : "no (force or torque balance outside the tolerances)");
  for (const std::string& w : c.warnings) std::cout << "  warning: " << w << '\n';
}

void execute(const ImportOptions& o, double mu, bool has_mu) {
  if (o.format != "lammps" && o.format != "liggghts" && o.format != "yade")
    throw InputError("format", fmt::format("must be lammps, liggghts or yade (got '{}')", o.format));
  const std::optional<int> dim = parse_dim(o.dim);
  require_writable_output("--output", o.output);
  require_output_not_input("--output", o.output, {{"the grains file", o.grains}, {"the contacts file", o.contacts}});
  if (!(o.force_threshold >= 0.0) || !std::isfinite(o.force_threshold))
    throw InputError("--force-threshold", fmt::format("must be a finite number >= 0 (got {})", o.force_threshold));
  if (o.rattler_min_contacts && *o.rattler_min_contacts < 1)
    throw InputError("--rattler-min-contacts", fmt::format("must be at least 1 (got {})", *o.rattler_min_contacts));
  require_positive("--force-tolerance", o.force_tolerance);
  require_positive("--torque-tolerance", o.torque_tolerance);
  if (o.density) require_positive("--density", *o.density);
  if (o.restitution) require_restitution("--restitution", *o.restitution);
  if (o.format == "yade" && o.local_columns) throw InputError("--local-columns", "is for LAMMPS and LIGGGHTS dumps");
  if (o.format == "yade" && o.step) throw InputError("--step", "is for LAMMPS and LIGGGHTS dumps (a YADE export is one state)");
  if (o.format != "yade" && o.box) throw InputError("--box", "is for YADE exports (LAMMPS dumps carry their box)");
  const std::optional<io::Triple> box = o.box ? std::optional<io::Triple>(parse_box(*o.box)) : std::nullopt;
  if (o.local_columns) io::parse_local_columns("--local-columns", *o.local_columns);

  io::ImportedState state;
  if (o.format == "yade") {
    state = io::read_yade_source({o.grains, o.contacts, box});
  } else {
    io::LammpsSourceOptions lo;
    lo.format = o.format;
    lo.grains_file = o.grains;
    lo.contacts_file = o.contacts;
    lo.step = o.step;
    lo.local_columns = o.local_columns;
    state = io::read_lammps_source(lo);
  }
  if (!has_mu) {
    const auto it = state.material.find("mu");
    if (it == state.material.end())
      throw InputError("--mu", fmt::format("{} does not give the friction coefficient; give it with --mu", o.grains));
    require_friction(o.grains, it->second);
    mu = it->second;
  }
  analysis::ImportSettings settings;
  settings.dim = dim;
  settings.mu = mu;
  settings.density = constant(o.density, state, "density");
  if (settings.density && !o.density) require_positive(o.grains, *settings.density);
  settings.force_threshold = o.force_threshold;
  settings.rattler_min_contacts = o.rattler_min_contacts;
  const std::vector<double> tolerances = parse_sliding_tolerances(o.sliding_tolerance);
  if (o.sliding_tolerance && tolerances.size() != 1)  // info takes a list; the imported file records one eps_s
    throw InputError("--sliding-tolerance", fmt::format("takes one eps_s here (got '{}')", *o.sliding_tolerance));
  settings.sliding_tolerance = tolerances.front();
  settings.force_tolerance = o.force_tolerance;
  settings.torque_tolerance = o.torque_tolerance;
  const int d = analysis::imported_dimension(state, dim);
  with_dimension(d, [&](auto dd) { run<dd()>(o, state, mu, settings); });
}

}  // namespace

void register_import(CLI::App& app) {
  auto o = std::make_shared<ImportOptions>();
  auto* cmd = app.add_subcommand("import",
                                 "Turn a LAMMPS, LIGGGHTS or YADE packing into a granjam packing file and check it: "
                                 "contacts recomputed from positions and radii, z, phi, pressure, force and torque "
                                 "balance (docs/import.md)");
  cmd->add_option("format", o->format, "lammps, liggghts or yade")->required();
  cmd->add_option("grains", o->grains,
                  "lammps/liggghts: a dump custom of atoms (id x y z radius|diameter ...) or a data file; yade: the "
                  "bodies table")
      ->required();
  cmd->add_option("contacts", o->contacts,
                  "lammps/liggghts: a dump local of the pair forces of the same step; yade: the interactions table")
      ->required();
  cmd->add_option("-o,--output", o->output, "packing file to write (HDF5, atomically)")->required();
  cmd->add_option("--step", o->step, "timestep to import (default: the last frame of the atoms dump)");
  cmd->add_option("--local-columns", o->local_columns,
                  "meaning of each column of the dump local, comma-separated: id1 id2 fx fy fz (total force on id1) "
                  "or fnx fny fnz [ftx fty ftz] (its normal and tangential parts), - to ignore (default: lammps "
                  "id1,id2,fnx,fny,fnz,ftx,fty,ftz; liggghts id1,id2,-,fx,fy,fz)")
      ->type_name("LIST");
  cmd->add_option("--box", o->box, "yade: periodic cell LX,LY,LZ [m] when the bodies file has no '# cell' line")
      ->type_name("LX,LY,LZ");
  cmd->add_option("--dim", o->dim, "2, 3 or auto (2 when every grain has the same z)")->capture_default_str();
  auto* mu = add_friction_option(*cmd, o->mu, "friction coefficient of the source's contact law (required unless the "
                                              "source gives it)");
  auto* e = cmd->add_option("--youngs-modulus", o->youngs_modulus, "Young's modulus E [Pa], recorded");
  auto* g = cmd->add_option("--shear-modulus", o->shear_modulus, "shear modulus G [Pa], recorded");
  e->excludes(g);
  cmd->add_option("--poisson", o->poisson_ratio, "Poisson ratio, recorded");
  cmd->add_option("--density", o->density, "grain density [kg/m^3]: masses of grains the source gives none for");
  cmd->add_option("--restitution", o->restitution, "coefficient of restitution of the source's contact law, recorded");
  cmd->add_option("--force-threshold", o->force_threshold,
                  "a contact bears force when F_n > EPS <F_n> (<F_n> over every contact)")
      ->type_name("EPS")
      ->capture_default_str();
  cmd->add_option("--rattler-min-contacts", o->rattler_min_contacts,
                  "rattlers have fewer than M force-bearing contacts (default: d + 1 at mu = 0, else 2)")
      ->type_name("M");
  cmd->add_option("--sliding-tolerance", o->sliding_tolerance, "eps_s of the sliding fraction (default 1e-3)")
      ->type_name("EPS_S");
  cmd->add_option("--force-tolerance", o->force_tolerance, "static when the force residual is below this")
      ->capture_default_str();
  cmd->add_option("--torque-tolerance", o->torque_tolerance, "static when the torque residual is below this")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o, mu] { execute(*o, o->mu, mu->count() > 0); });
}

}  // namespace granjam::cli
