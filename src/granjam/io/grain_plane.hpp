// The rule of a 2D state read from a file with z coordinates (a LAMMPS data file or dump, a YADE
// export): every grain lies in one plane z = const. Shared by granjam import (which picks or
// checks the dimension) and the 2D LAMMPS data reader of granjam export and bench, so that both
// refuse a 3D file read as 2D with the same words instead of dropping z.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "granjam/util/errors.hpp"

namespace granjam::io {

/// The index of the first grain whose z differs from grain 0's, or nothing when all `count`
/// grains share one z (or there are none). `z_of(i)` is grain i's z.
template <class ZOf>
std::optional<std::size_t> first_grain_off_plane(std::size_t count, ZOf z_of) {
  for (std::size_t i = 1; i < count; ++i)
    if (z_of(i) != z_of(0)) return i;
  return std::nullopt;
}

/// The error for grains read as 2D that are not in one plane: InputError("--dim") naming `file`,
/// the line and z of its first grain and of the first grain off that grain's plane.
inline InputError off_plane_error(const std::string& file, std::size_t first_line, double first_z,
                                  std::size_t off_line, double off_z) {
  return InputError("--dim", fmt::format("2D needs every grain at the same z, but {} line {} has z = {} and line {} "
                                         "z = {}",
                                         file, first_line, first_z, off_line, off_z));
}

}  // namespace granjam::io
