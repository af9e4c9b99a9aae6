// Reading LAMMPS (and LIGGGHTS) text dumps: `dump custom` of atoms and `dump local` of pair
// entries (compute pair/local, property/local, LIGGGHTS pair/gran/local). One frame is kept:
// the one of a given timestep, or the last. Every frame is parsed, so a truncated or malformed
// file is rejected wherever it breaks. Conventions: docs/import.md.
//
// A frame is
//   ITEM: TIMESTEP            / its value
//   [ITEM: TIME, ITEM: UNITS  / their value (skipped)]
//   ITEM: NUMBER OF ATOMS     (or NUMBER OF ENTRIES) / the row count
//   ITEM: BOX BOUNDS [xy xz yz] [bx by bz]  / three lines "lo hi" (tilted boxes: a third value,
//                                            accepted only when zero)
//   ITEM: ATOMS col1 col2 ... (or ITEM: ENTRIES ...) / one line of numbers per row
#pragma once

#include <array>
#include <optional>
#include <string>

#include "granjam/io/numeric_table.hpp"

namespace granjam::io {

struct DumpFrame {
  long long timestep = 0;
  std::size_t timestep_line = 0;
  bool local = false;  ///< ENTRIES (dump local) rather than ATOMS
  std::array<double, 3> lo{}, hi{};
  /// The boundary flags of BOX BOUNDS per axis ("pp", "ff", "fs", ...); empty strings when the
  /// header names none (old LAMMPS versions).
  std::array<std::string, 3> boundary;
  std::size_t box_line = 0;
  int box_digits = 17;  ///< significant digits of the box bounds as written (LIGGGHTS writes 6)
  NumericTable table;
};

/// True when the first non-blank line of the file is "ITEM: TIMESTEP" (a dump, not a data file).
bool is_lammps_dump(const std::string& path);

/// The frame of timestep `step` (unset: the last frame) of a text dump. Errors throw
/// InputError(path, "line N: <what>") (N = the line after the last for a file that ends too
/// early); a `step` that no frame has throws InputError(path, "no frame of timestep ...").
DumpFrame read_lammps_dump(const std::string& path, std::optional<long long> step);

}  // namespace granjam::io
