// Exports for visualisation and post-processing: extended XYZ (OVITO), legacy VTK polydata
// (ParaView) and a LAMMPS `dump custom` snapshot (OVITO, LAMMPS read_dump, LIGGGHTS tools), all
// with per-grain id, radius and velocity, written atomically. Positions are granjam's (box origin at 0;
// 2D grains get z = 0).
#pragma once

#include <string>

#include "granjam/geometry/periodic_box.hpp"
#include "granjam/particles/particles.hpp"

namespace granjam::io {

/// Extended XYZ: line 1 the grain count, line 2 `Lattice="Lx 0 0 0 Ly 0 0 0 Lz"
/// Properties=id:I:1:pos:R:3:radius:R:1:velocity:R:3 pbc="T T T"`, then one line per grain.
template <int D>
void write_extended_xyz(const std::string& path, const PeriodicBox<D>& box, const Particles<D>& p);

/// Legacy VTK (ASCII POLYDATA): the grain centres as points with one vertex each, point data
/// `radius`, `id` and `velocity` (ParaView: Glyph filter, scale by radius).
template <int D>
void write_vtk(const std::string& path, const PeriodicBox<D>& box, const Particles<D>& p);

/// LAMMPS text dump, one snapshot: `ITEM: TIMESTEP`, `ITEM: NUMBER OF ATOMS`, `ITEM: BOX BOUNDS pp pp pp`
/// (2D: pp pp ff with z in +-(largest radius)), `ITEM: ATOMS id type x y z radius vx vy vz omegax omegay
/// omegaz`, in id order with LAMMPS id = granjam id + 1.
template <int D>
void write_lammps_dump(const std::string& path, const PeriodicBox<D>& box, const Particles<D>& p, long long timestep);

}  // namespace granjam::io
