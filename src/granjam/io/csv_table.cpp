// CSV tables (csv_table.hpp).
#include "granjam/io/csv_table.hpp"

#include <cmath>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "granjam/io/atomic_file.hpp"

namespace granjam::io {

void write_csv_table(const std::string& path, const CsvTable& table) {
  const std::size_t rows = table.empty() ? 0 : table.front().values.size();
  for (const CsvColumn& c : table)
    if (c.values.size() != rows)
      throw std::invalid_argument("write_csv_table: column '" + c.name + "' differs in length (" + path + ")");
  write_file_atomically(path, [&](std::ostream& out) {
    for (std::size_t c = 0; c < table.size(); ++c) out << (c ? "," : "") << table[c].name;
    out << '\n';
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t c = 0; c < table.size(); ++c) {
        const double v = table[c].values[r];
        out << (c ? "," : "");
        if (std::isnan(v))
          out << "nan";
        else if (std::isinf(v))
          out << (v > 0 ? "inf" : "-inf");
        else
          out << fmt::format("{:.17g}", v);
      }
      out << '\n';
    }
  });
}

}  // namespace granjam::io
