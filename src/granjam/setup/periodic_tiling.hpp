// Periodic tiling: K^D copies of a periodic packing side by side make a periodic packing K times
// larger on each axis with exactly the same local structure (every contact across the small
// box's boundary becomes a contact between neighbouring copies). The throughput benchmark builds
// its N = 10^6 packings this way (granjam bench --tile), since compressing a 10^6-grain gas costs
// about 4e10 particle-steps (docs/benchmarks.md).
#pragma once

#include "granjam/geometry/periodic_box.hpp"
#include "granjam/particles/particles.hpp"

namespace granjam {

template <int D>
struct TiledPacking {
  PeriodicBox<D> box;
  Particles<D> particles;
};

/// Copy c = (c_0, ..., c_{D-1}), 0 <= c_k < copies, holds grain i at x_i + c L (in the order
/// copy-major, grain-minor), with the grain's velocity, spin, radius and mass; ids run 0..N K^D-1
/// in that order. Forces and torques are zero. Throws InputError("--tile") for copies < 1.
template <int D>
TiledPacking<D> tile_periodic(const PeriodicBox<D>& box, const Particles<D>& grains, int copies);

}  // namespace granjam
