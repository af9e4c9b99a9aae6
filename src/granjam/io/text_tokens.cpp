#include "granjam/io/text_tokens.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

namespace granjam::io {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string_view without_plus(std::string_view t) {
  return t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+' ? t.substr(1) : t;
}

}  // namespace

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\f\v");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\f\v");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (i > start) tokens.push_back(s.substr(start, i - start));
  }
  return tokens;
}

std::vector<std::string_view> split_fields(std::string_view s) {
  if (s.find(',') == std::string_view::npos) return split(s);
  std::vector<std::string_view> tokens;
  std::size_t start = 0;
  while (true) {
    const auto comma = s.find(',', start);
    tokens.push_back(trim(s.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return tokens;
}

std::string printable_excerpt(std::string_view s, std::size_t max_chars) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < max_chars; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (s.size() > max_chars) out += "...";
  return out;
}

std::optional<std::string> binary_format_of(std::string_view first_bytes) {
  // The HDF5 superblock signature "\x89HDF\r\n\x1a\n", at offset 0 of every file h5py and granjam
  // write: its first five bytes are the whole first line that getline returns to a text reader,
  // the eight of them what io::is_hdf5_file reads.
  constexpr std::string_view kSignature("\x89HDF\r\n\x1a\n", 8);
  const std::size_t n = std::min<std::size_t>(first_bytes.size(), kSignature.size());
  if (n >= 5 && first_bytes.substr(0, n) == kSignature.substr(0, n)) return "HDF5";
  return std::nullopt;
}

InputError read_failure(const std::string& path, std::size_t line) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return InputError(path, "is a directory, not a file");
  return InputError(path, "read error after line " + std::to_string(line));
}

std::string join(const std::vector<std::string_view>& tokens, std::size_t from) {
  std::string s;
  for (std::size_t i = from; i < tokens.size(); ++i) {
    if (!s.empty()) s += ' ';
    s += tokens[i];
  }
  return s;
}

std::optional<double> to_double(std::string_view token) {
  const std::string_view t = without_plus(token);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> to_integer(std::string_view token) {
  const std::string_view t = without_plus(token);
  long long v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size()) return std::nullopt;
  return v;
}

int significant_digits(std::string_view token) {
  const auto e = token.find_first_of("eE");
  const std::string_view mantissa = token.substr(0, e);
  int digits = 0;
  bool leading = true;
  int trailing_zeros = 0;
  for (char c : mantissa) {
    if (c < '0' || c > '9') continue;
    if (leading && c == '0') continue;
    leading = false;
    ++digits;
    trailing_zeros = c == '0' ? trailing_zeros + 1 : 0;
  }
  // Trailing zeros after a decimal point are written digits ("1.2500"); in an integer they are not.
  if (mantissa.find('.') == std::string_view::npos) digits -= trailing_zeros;
  return digits;
}

}  // namespace granjam::io
