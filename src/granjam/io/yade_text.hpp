// Reading the plain-text (white-space separated) or CSV tables that the few lines of YADE
// Python in docs/import.md write: one table of bodies, one of interactions.
//
//   # cell 1.2e-3 1.2e-3 1.2e-3        <- directives: '#', a known key, numbers only
//   # mu 0.5
//   id x y z radius vx vy vz wx wy wz mass   <- the first other line names the columns
//   0 1.0e-4 ...                        <- one row per body (or interaction)
//
// Other '#' lines are comments; blank lines are skipped. Directive keys: cell (3 lengths),
// mu, youngs_modulus, poisson_ratio, density (one number each) and count (the number of rows,
// so that a file cut at a line break is caught).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "granjam/io/numeric_table.hpp"

namespace granjam::io {

struct TextTable {
  NumericTable table;
  /// Directive key -> its numbers and line.
  struct Directive {
    std::vector<double> values;
    std::size_t line = 0;
  };
  std::map<std::string, Directive> directives;
};

/// Reads a table; errors throw InputError(path, "line N: <what>"). A file without a header line
/// or with no rows after it is an error (`what` names the table, e.g. "bodies").
TextTable read_text_table(const std::string& path, const std::string& what);

}  // namespace granjam::io
