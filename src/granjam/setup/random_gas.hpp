// Initial states: a random non-overlapping gas of grains in a periodic box.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "granjam/geometry/periodic_box.hpp"
#include "granjam/particles/particles.hpp"

namespace granjam {

/// Uniform double in [0, 1) from the top 53 bits of a std::mt19937_64 draw. mt19937_64's output
/// sequence is fixed by the C++ standard, so a seed gives the same gas on every platform.
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

template <int D>
struct GasState {
  PeriodicBox<D> box;
  Particles<D> particles;
};

/// N equal grains of `radius` placed by random sequential addition (no overlaps) in a cubic
/// (square) periodic box sized for volume fraction `phi` (volume of spheres, area of disks in
/// 2D). Throws InputError("--phi-init") when the fraction is beyond what random addition reaches
/// (about 0.38 in 3D, 0.54 in 2D).
template <int D>
GasState<D> random_gas(std::size_t n, double radius, double density, double phi, std::uint64_t seed);

/// The same for grains of the given radii (placed in the given order; polydisperse).
template <int D>
GasState<D> random_gas(const std::vector<double>& radii, double density, double phi, std::uint64_t seed);

/// Gives every grain a velocity with components uniform in [-speed, speed], then removes the
/// mean so that the total momentum is zero.
template <int D>
void randomize_velocities(Particles<D>& p, double speed, std::mt19937_64& rng);

}  // namespace granjam
