#include "granjam/io/yade_text.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "granjam/io/text_tokens.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::io {
namespace {

/// Number of values of each directive key.
std::size_t directive_arity(std::string_view key) {
  if (key == "cell") return 3;
  if (key == "count" || key == "mu" || key == "youngs_modulus" || key == "poisson_ratio" || key == "density") return 1;
  return 0;
}

}  // namespace

TextTable read_text_table(const std::string& path, const std::string& what) {
  errno = 0;
  std::ifstream in(path);
  if (!in)
    throw InputError(path, fmt::format("cannot open for reading: {}", errno != 0 ? std::strerror(errno) : "unknown error"));
  auto fail = [&](std::size_t line, const std::string& message) {
    throw InputError(path, fmt::format("line {}: {}", line, message));
  };
  TextTable t;
  std::string raw;
  std::size_t line = 0;
  bool header = false;
  while (std::getline(in, raw)) {
    ++line;
    const std::string_view content = trim(raw);
    if (content.empty()) continue;
    if (content[0] == '#') {
      const auto tokens = split(content.substr(1));
      if (tokens.empty()) continue;
      const std::size_t arity = directive_arity(tokens[0]);
      if (arity == 0) continue;  // a comment
      std::vector<double> values;
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        const auto v = to_double(tokens[k]);
        if (!v) {
          values.clear();
          break;
        }
        values.push_back(*v);
      }
      if (values.empty()) continue;  // words after the key: a comment, not a directive
      if (values.size() != arity)
        fail(line, fmt::format("'# {}' needs {} number{} (got {})", tokens[0], arity, arity == 1 ? "" : "s",
                               values.size()));
      const std::string key(tokens[0]);
      if (const auto it = t.directives.find(key); it != t.directives.end())
        fail(line, fmt::format("second '# {}' line (first on line {})", key, it->second.line));
      t.directives[key] = {values, line};
      continue;
    }
    const auto tokens = split_fields(content);
    if (!header) {
      header = true;
      t.table.header_line = line;
      for (auto name : tokens) {
        if (name.empty()) fail(line, "empty column name in the header line");
        if (t.table.find(name)) fail(line, fmt::format("column '{}' appears twice", name));
        t.table.columns.emplace_back(name);
      }
      continue;
    }
    t.table.add_row(path, line, tokens);
  }
  if (in.bad()) throw read_failure(path, line);
  if (!header) fail(line + 1, fmt::format("no header line naming the columns of the {}", what));
  if (const auto it = t.directives.find("count"); it != t.directives.end()) {
    const double declared = it->second.values[0];
    if (declared != static_cast<double>(t.table.rows()))
      fail(line + 1, fmt::format("{}{} rows, but line {} declares {:g}",
                                 declared > static_cast<double>(t.table.rows()) ? "unexpected end of file: " : "",
                                 t.table.rows(), it->second.line, declared));
  }
  return t;
}

}  // namespace granjam::io
