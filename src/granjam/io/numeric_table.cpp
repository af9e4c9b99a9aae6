#include "granjam/io/numeric_table.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "granjam/io/text_tokens.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::io {

std::optional<std::size_t> NumericTable::find(std::string_view name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return c;
  return std::nullopt;
}

void NumericTable::add_row(const std::string& path, std::size_t line, const std::vector<std::string_view>& tokens) {
  if (tokens.size() != columns.size())
    throw InputError(path, fmt::format("line {}: {} values, expected {} (the columns named on line {})", line,
                                       tokens.size(), columns.size(), header_line));
  if (max_digits.size() != columns.size()) max_digits.assign(columns.size(), 0);
  for (std::size_t c = 0; c < tokens.size(); ++c) {
    const auto v = to_double(tokens[c]);
    if (!v)
      throw InputError(path, fmt::format("line {}: column '{}': '{}' is not a finite number", line, columns[c],
                                         tokens[c]));
    values.push_back(*v);
    max_digits[c] = std::max(max_digits[c], significant_digits(tokens[c]));
  }
  row_line.push_back(line);
}

}  // namespace granjam::io
