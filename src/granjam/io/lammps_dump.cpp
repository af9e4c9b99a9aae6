#include "granjam/io/lammps_dump.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include "granjam/io/text_tokens.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::io {
namespace {

class DumpReader {
 public:
  explicit DumpReader(const std::string& path) : path_(path) {
    errno = 0;
    in_.open(path);
    if (!in_)
      throw InputError(path, fmt::format("cannot open for reading: {}", errno != 0 ? std::strerror(errno) : "unknown error"));
  }

  DumpFrame read(std::optional<long long> step) {
    std::optional<DumpFrame> kept;
    std::vector<long long> seen;
    while (next_content_line()) {
      DumpFrame frame = read_frame();
      seen.push_back(frame.timestep);
      if (!step || frame.timestep == *step) kept = std::move(frame);
      if (step && kept) break;  // the asked frame is complete; later frames are not needed
    }
    if (in_.bad()) throw read_failure(path_, line_);
    if (seen.empty()) fail(line_ + 1, "empty file: no ITEM: TIMESTEP");
    if (!kept) {
      std::string list;
      for (std::size_t k = 0; k < seen.size() && k < 8; ++k) list += fmt::format("{}{}", k ? ", " : "", seen[k]);
      if (seen.size() > 8) list += fmt::format(", ... ({} frames)", seen.size());
      throw InputError(path_, fmt::format("no frame of timestep {} (the file has timestep{} {})", *step,
                                          seen.size() == 1 ? "" : "s", list));
    }
    return std::move(*kept);
  }

 private:
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InputError(path_, fmt::format("line {}: {}", line, what));
  }

  /// Moves to the next non-blank line (into current_); false at the end of the file.
  bool next_content_line() {
    std::string raw;
    while (std::getline(in_, raw)) {
      ++line_;
      current_ = std::string(trim(raw));
      if (!current_.empty()) return true;
    }
    current_.clear();
    return false;
  }

  /// The next non-blank line, which must exist; `what` says what was expected.
  void require_line(const std::string& what) {
    if (!next_content_line()) fail(line_ + 1, fmt::format("unexpected end of file: expected {}", what));
  }

  /// current_ is "ITEM: <name>..."; returns the text after "ITEM:".
  std::string item(const std::string& expected) const {
    if (current_.rfind("ITEM:", 0) != 0) fail(line_, fmt::format("expected 'ITEM: {}', found '{}'", expected, current_));
    return std::string(trim(std::string_view(current_).substr(5)));
  }

  long long integer_line(const std::string& what) {
    const auto tokens = split(current_);
    const auto v = tokens.size() == 1 ? to_integer(tokens[0]) : std::nullopt;
    if (!v) fail(line_, fmt::format("{} '{}' is not an integer", what, current_));
    return *v;
  }

  DumpFrame read_frame() {
    DumpFrame f;
    if (item("TIMESTEP") != "TIMESTEP") fail(line_, fmt::format("expected 'ITEM: TIMESTEP', found '{}'", current_));
    require_line("the timestep value");
    f.timestep_line = line_;
    f.timestep = integer_line("timestep");

    require_line("ITEM: NUMBER OF ATOMS");
    std::string name = item("NUMBER OF ATOMS");
    while (name == "TIME" || name == "UNITS") {  // dump_modify time / units
      require_line(fmt::format("the value of ITEM: {}", name));
      require_line("ITEM: NUMBER OF ATOMS");
      name = item("NUMBER OF ATOMS");
    }
    if (name == "NUMBER OF ATOMS")
      f.local = false;
    else if (name == "NUMBER OF ENTRIES")
      f.local = true;
    else
      fail(line_, fmt::format("expected 'ITEM: NUMBER OF ATOMS' or 'ITEM: NUMBER OF ENTRIES', found '{}'", current_));
    require_line("the number of rows");
    const std::size_t count_line = line_;
    const long long count = integer_line("row count");
    if (count < 0) fail(line_, fmt::format("negative row count {}", count));

    require_line("ITEM: BOX BOUNDS");
    const std::string bounds = item("BOX BOUNDS");
    if (bounds.rfind("BOX BOUNDS", 0) != 0) fail(line_, fmt::format("expected 'ITEM: BOX BOUNDS', found '{}'", current_));
    f.box_line = line_;
    auto flags = split(std::string_view(bounds).substr(10));
    const bool tilted = flags.size() >= 3 && flags[0] == "xy" && flags[1] == "xz" && flags[2] == "yz";
    if (tilted) flags.erase(flags.begin(), flags.begin() + 3);
    if (!flags.empty() && flags.size() != 3)
      fail(line_, fmt::format("BOX BOUNDS has {} boundary flags, expected 3 (e.g. 'pp pp pp')", flags.size()));
    for (std::size_t k = 0; k < flags.size(); ++k) f.boundary[k] = std::string(flags[k]);
    static const char* const axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      require_line(fmt::format("the {} bounds of the box", axes[k]));
      const auto t = split(current_);
      if (t.size() != (tilted ? 3u : 2u))
        fail(line_, fmt::format("box bounds line has {} values, expected {}", t.size(), tilted ? 3 : 2));
      const auto lo = to_double(t[0]), hi = to_double(t[1]);
      if (!lo || !hi) fail(line_, fmt::format("box bounds '{}' are not finite numbers", current_));
      if (!(*hi > *lo)) fail(line_, fmt::format("{}hi ({}) must exceed {}lo ({})", axes[k], *hi, axes[k], *lo));
      if (tilted) {
        const auto tilt = to_double(t[2]);
        if (!tilt || *tilt != 0.0)
          fail(line_, fmt::format("tilted (triclinic) box, tilt factor '{}': granjam reads orthogonal boxes", t[2]));
      }
      f.lo[k] = *lo;
      f.hi[k] = *hi;
      int digits = 0;  // a bound of 0, or an integer (exact), says nothing about the precision
      for (int b = 0; b < 2; ++b)
        if (to_double(t[b]) != 0.0 && t[b].find_first_of(".eE") != std::string_view::npos)
          digits = std::max(digits, significant_digits(t[b]));
      if (digits > 0) f.box_digits = std::min(f.box_digits, digits);
    }

    const char* section = f.local ? "ENTRIES" : "ATOMS";
    require_line(fmt::format("ITEM: {}", section));
    const std::string columns = item(section);
    const auto names = split(columns);
    if (names.empty() || names[0] != section)
      fail(line_, fmt::format("expected 'ITEM: {} <columns>', found '{}'", section, current_));
    if (names.size() < 2) fail(line_, fmt::format("ITEM: {} names no columns", section));
    f.table.header_line = line_;
    for (std::size_t k = 1; k < names.size(); ++k) {
      const std::string n(names[k]);
      if (f.table.find(n)) fail(line_, fmt::format("column '{}' appears twice", n));
      f.table.columns.push_back(n);
    }
    for (long long r = 0; r < count; ++r) {
      if (!next_content_line())
        fail(line_ + 1, fmt::format("unexpected end of file: timestep {} has {} of the {} rows declared on line {}",
                                    f.timestep, r, count, count_line));
      if (current_.rfind("ITEM:", 0) == 0)
        fail(line_, fmt::format("'{}' after {} of the {} rows declared on line {}", current_, r, count, count_line));
      f.table.add_row(path_, line_, split(current_));
    }
    return f;
  }

  const std::string& path_;
  std::ifstream in_;
  std::size_t line_ = 0;
  std::string current_;
};

}  // namespace

bool is_lammps_dump(const std::string& path) {
  std::ifstream in(path);
  std::string raw;
  while (std::getline(in, raw)) {
    const auto t = trim(raw);
    if (t.empty()) continue;
    return t.rfind("ITEM:", 0) == 0 && split(t.substr(5)) == std::vector<std::string_view>{"TIMESTEP"};
  }
  return false;
}

DumpFrame read_lammps_dump(const std::string& path, std::optional<long long> step) {
  return DumpReader(path).read(step);
}

}  // namespace granjam::io
