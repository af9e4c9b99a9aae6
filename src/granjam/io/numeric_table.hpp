// A table of numbers read from a text file (a LAMMPS dump frame, a YADE export): named columns,
// rows of doubles, and for each row the line it came from, so that every later error can name
// FILE:LINE. Shared by the readers of lammps_dump.hpp and yade_text.hpp.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace granjam::io {

struct NumericTable {
  std::vector<std::string> columns;
  std::size_t header_line = 0;         ///< line of the column names
  std::vector<double> values;          ///< row-major, rows() x columns.size()
  std::vector<std::size_t> row_line;   ///< 1-based line of each row
  std::vector<int> max_digits;         ///< per column: most significant digits of a value (the precision written)

  std::size_t rows() const { return row_line.size(); }
  double at(std::size_t row, std::size_t column) const { return values[row * columns.size() + column]; }
  /// Index of the column called `name`, if any.
  std::optional<std::size_t> find(std::string_view name) const;

  /// Appends one row parsed from `tokens` (exactly one finite number per column). Throws
  /// InputError(path, "line N: <what>") naming the column of a bad value.
  void add_row(const std::string& path, std::size_t line, const std::vector<std::string_view>& tokens);
};

}  // namespace granjam::io
