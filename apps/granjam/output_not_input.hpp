// The output of a command must not be one of its inputs: the atomic writer would replace the
// file being read (granjam export p.h5 -o p.h5 had turned the packing into a LAMMPS data file).
#pragma once

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "granjam/util/errors.hpp"

namespace granjam::cli {

/// An input file of a command, with the words that name it for the user ("the grains file").
struct NamedInput {
  std::string role;
  std::string path;
};

/// True when `a` and `b` both exist and are the same file (std::filesystem::equivalent: the
/// same inode, so also through ./ spellings, symbolic links and hard links).
inline bool same_existing_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) && !ec;  // false, with ec set, when either is missing
}

/// Throws InputError(option) when `output` is the same file as one of `inputs`; call it before
/// any work. An output that does not exist yet is none of the (existing) inputs.
inline void require_output_not_input(const std::string& option, const std::string& output,
                                     const std::vector<NamedInput>& inputs) {
  for (const NamedInput& input : inputs)
    if (same_existing_file(output, input.path))
      throw InputError(option, fmt::format("'{}' is {} '{}'; writing it would replace the file being read (give "
                                           "another output path)",
                                           output, input.role, input.path));
}

}  // namespace granjam::cli
