// LAMMPS data files for `atom_style sphere`: export of granjam states to LAMMPS (read_data) and
// import of LAMMPS data files (write_data or hand-written) into granjam.
//
// Conventions:
//   - granjam boxes start at the origin; a file's box [lo, hi) becomes [0, hi - lo) and every
//     position is shifted by -lo and wrapped into the box. Image flags are accepted and ignored.
//   - Atoms lines are `id type diameter density x y z [ix iy iz]`, with density the mass over the
//     sphere volume 4/3 pi r^3 in 2D too: granjam grains carry sphere masses in both dimensions,
//     and LAMMPS read_data sets rmass = density * 4/3 pi r^3 for sphere atoms (LAMMPS 29 Sep 2021,
//     also with `dimension 2`).
//   - Velocities lines are `id vx vy vz wx wy wz`; in 2D vz, wx and wy are written as 0 and
//     ignored on reading, and wz is the scalar spin. granjam's velocities are peculiar velocities
//     (relative to the affine flow of a deforming box); the strain rate is not part of a LAMMPS
//     data file, so it is neither written nor read (a read box has strain rate 0).
//   - Numbers are written with 17 significant digits: a write/read round trip reproduces box
//     lengths, positions, velocities, spins, radii and masses bit for bit.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "granjam/geometry/periodic_box.hpp"
#include "granjam/particles/particles.hpp"

namespace granjam::io {

template <int D>
struct LammpsData {
  PeriodicBox<D> box;
  Particles<D> particles;     ///< sorted by atom id; forces and torques zero
  std::vector<long long> ids; ///< LAMMPS atom id of each grain, increasing
  std::array<double, 3> lo{}; ///< the file's lower box bounds (positions are shifted by -lo)
};

/// Writes `p` in `box` as a LAMMPS data file (atom_style sphere, one atom type, ids 1..N in
/// grain order), atomically (write_file_atomically). The box is [0, L_k) on each axis; in 2D the
/// z range is +-(largest radius) and every z is 0. `title` becomes the first line (line breaks
/// are replaced by spaces). Throws std::runtime_error naming `path` for a state LAMMPS cannot
/// represent (non-positive or non-finite box length, radius or mass, non-finite coordinate) and
/// for I/O errors; `path` is then untouched.
template <int D>
void write_lammps_data(const std::string& path, const PeriodicBox<D>& box, const Particles<D>& p,
                       const std::string& title);

/// Reads a LAMMPS data file of `atom_style sphere` in an orthogonal box.
///   Header: "N atoms", "N atom types", "lo hi xlo xhi", "ylo yhi", "zlo zhi" (z optional in 2D,
///   default -0.5 0.5 as in LAMMPS; x and y, and z in 3D, required); "xy xz yz" and any other
///   header line are accepted only when all their values are zero (triclinic boxes, bonds etc.
///   are rejected). '#' starts a comment; blank lines are ignored.
///   Sections: "Atoms" (an optional style comment must say "sphere"), "Velocities" (optional;
///   when present one line per atom; velocities and spins default to 0), and skipped sections
///   "Masses", "... Coeffs" and "... Type Labels". Any other section (Bonds, Ellipsoids, ...) is
///   rejected. In 2D, vz, wx and wy of the Velocities lines are ignored.
/// Atoms may come in any id order; grains are stored sorted by id. Radius = diameter / 2 and
/// the mass follows from Particles::add (sphere mass). In 2D every atom must have the same z
/// (io::first_grain_off_plane, the rule of granjam import), within [zlo, zhi]; z is then dropped.
/// Errors throw granjam::InputError(path, "line N: <what>"), with N the 1-based line number
/// (for a file that ends too early, the line after the last one); atoms off one z plane in 2D
/// throw io::off_plane_error (InputError("--dim"), naming the file and both lines).
template <int D>
LammpsData<D> read_lammps_data(const std::string& path);

extern template void write_lammps_data<2>(const std::string&, const PeriodicBox<2>&, const Particles<2>&,
                                          const std::string&);
extern template void write_lammps_data<3>(const std::string&, const PeriodicBox<3>&, const Particles<3>&,
                                          const std::string&);
extern template LammpsData<2> read_lammps_data<2>(const std::string&);
extern template LammpsData<3> read_lammps_data<3>(const std::string&);

}  // namespace granjam::io
