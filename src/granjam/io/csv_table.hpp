// Tables of numbers as CSV files: one header line of column names, then one line per row, every
// value with 17 significant digits (round-trips a double); NaN is written "nan", infinity "inf".
// Written atomically (atomic_file.hpp). numpy.genfromtxt(path, delimiter=",", names=True) reads them.
#pragma once

#include <string>
#include <vector>

namespace granjam::io {

struct CsvColumn {
  std::string name;
  std::vector<double> values;
};
using CsvTable = std::vector<CsvColumn>;

/// Throws std::invalid_argument when the columns differ in length, std::runtime_error (naming
/// `path`) on I/O errors; `path` is then untouched.
void write_csv_table(const std::string& path, const CsvTable& table);

}  // namespace granjam::io
