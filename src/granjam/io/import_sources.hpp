// The packings of other DEM codes as granjam reads them, before any check: grains and listed
// contact forces from LAMMPS (a data file or a `dump custom` of atoms, plus a `dump local` of
// compute pair/local), LIGGGHTS (the same with compute pair/gran/local) and YADE (the text or
// CSV tables of docs/import.md). Every record keeps its file and line, so that the checks of
// analysis/import_check.hpp can name FILE:LINE. Conventions: docs/import.md.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace granjam::io {

using Triple = std::array<double, 3>;

struct ImportedGrain {
  long long id = 0;
  Triple position{};  ///< image flags applied (unwrapped where the source gives them)
  double radius = 0.0;
  std::optional<double> mass;
  Triple velocity{}, angular_velocity{};
  std::size_t line = 0;
};

struct ImportedContact {
  long long id1 = 0, id2 = 0;
  Triple force_on_first{};           ///< total contact force on grain id1 [N]
  std::optional<Triple> normal_part; ///< its normal part, when the source lists it separately
  std::size_t line = 0;
};

struct ImportedState {
  std::string format;  ///< "lammps", "liggghts" or "yade"
  std::string grains_file, contacts_file;
  std::optional<long long> timestep;
  Triple lo{}, hi{};                  ///< the box [lo, hi) on each axis
  std::array<std::string, 3> boundary; ///< LAMMPS boundary flags per axis ("" when unknown)
  std::size_t box_line = 0;           ///< line of the box in grains_file (0: none)
  bool has_z = true;                  ///< the grains file gives z coordinates
  std::vector<ImportedGrain> grains;
  std::vector<ImportedContact> contacts;
  /// Material constants found in the source (YADE directives): mu, youngs_modulus, ...
  std::map<std::string, double> material;
  int position_digits = 17;  ///< significant digits the positions were written with
  int box_digits = 17;       ///< significant digits the box bounds were written with
  int force_digits = 17;     ///< significant digits the forces were written with
};

/// What each column of a `dump local` holds: id1, id2 (atom ids), fx fy fz (total force on id1),
/// fnx fny fnz (its normal part), ftx fty ftz (its tangential part), or "-" (ignored).
/// Parses a comma-separated list; throws InputError(option) for unknown or repeated names and
/// for a set without id1, id2 and either fx..fz or fnx..fnz (ftx..ftz optional with them).
std::vector<std::string> parse_local_columns(const std::string& option, const std::string& text);

/// The default meaning of the columns of a dump local for a format (docs/import.md recipes):
/// lammps: id1,id2,fnx,fny,fnz,ftx,fty,ftz; liggghts: id1,id2,-,fx,fy,fz.
std::string default_local_columns(const std::string& format);

struct LammpsSourceOptions {
  std::string format = "lammps";  ///< "lammps" or "liggghts" (only the default columns differ)
  std::string grains_file;        ///< a dump custom of atoms or a data file
  std::string contacts_file;      ///< a dump local
  std::optional<long long> step;  ///< the timestep (unset: the last frame of the atoms dump)
  std::optional<std::string> local_columns;  ///< --local-columns (unset: header names or default)
};

/// Reads the grains and the listed contacts of one timestep. Errors throw InputError naming
/// the file and line (or the option).
ImportedState read_lammps_source(const LammpsSourceOptions& o);

struct YadeSourceOptions {
  std::string bodies_file, interactions_file;
  std::optional<Triple> cell;  ///< --box, when the bodies file has no '# cell' line
};

/// Reads the bodies and interactions tables of a YADE export (io/yade_text.hpp).
ImportedState read_yade_source(const YadeSourceOptions& o);

}  // namespace granjam::io
