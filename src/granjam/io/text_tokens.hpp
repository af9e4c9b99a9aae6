// Tokens of the plain-text formats granjam reads (LAMMPS data files and dumps, YADE exports):
// trimming, splitting on white space (or commas), and locale-independent number parsing.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "granjam/util/errors.hpp"

namespace granjam::io {

/// `s` without leading and trailing white space (space, tab, CR, FF, VT).
std::string_view trim(std::string_view s);

/// The white-space separated tokens of `s`.
std::vector<std::string_view> split(std::string_view s);

/// The tokens of `s` separated by commas (each trimmed; an empty field is an empty token) when
/// `s` contains a comma, else split(s): one reader serves CSV and white-space separated tables.
std::vector<std::string_view> split_fields(std::string_view s);

/// tokens[from..] joined by single spaces.
std::string join(const std::vector<std::string_view>& tokens, std::size_t from);

/// `s` as it can be quoted in a one-line error message: bytes outside printable ASCII as '?',
/// cut to `max_chars` with "..." (a binary file's "line" is otherwise pages of raw bytes).
std::string printable_excerpt(std::string_view s, std::size_t max_chars = 60);

/// Whether a file's first bytes are a binary format's signature that granjam can name: "HDF5"
/// for an HDF5 file (a packing), else nothing.
std::optional<std::string> binary_format_of(std::string_view first_bytes);

/// The error of a text reader whose stream went bad after `line` lines: "is a directory" when
/// `path` is one (it opens, then fails on the first read), else a read error at that line.
InputError read_failure(const std::string& path, std::size_t line);

/// A finite double spelled as the whole token (a leading '+' allowed), or nothing.
std::optional<double> to_double(std::string_view token);

/// An integer spelled as the whole token (a leading '+' allowed), or nothing.
std::optional<long long> to_integer(std::string_view token);

/// Significant decimal digits of a number token ("1.2500e-3" -> 5, "0.000125" -> 3): how
/// precisely a text file wrote a value.
int significant_digits(std::string_view token);

}  // namespace granjam::io
