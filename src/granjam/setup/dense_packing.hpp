// A dense, frictionless, relaxed packing made by compressing a random gas: the standard
// configuration of the throughput benchmark (the same recipe as ../shared/anchors/lammps/prep*.in:
// gas at phi 0.3, frictionless damped Hertz compression with an affine box deformation to the
// target fraction, relaxation at fixed volume).
#pragma once

#include <cstdint>
#include <functional>

#include "granjam/material/material.hpp"
#include "granjam/setup/random_gas.hpp"

namespace granjam {

struct DenseCompression {
  double phi_init = 0.3;
  double phi_target = 0.64;
  std::uint64_t compression_steps = 30000;
  std::uint64_t relaxation_steps = 10000;
  double time_step = 1e-8;            ///< [s]
  double restitution = 0.5;
  double background_damping = 2e5;    ///< [1/s], relative to the affine flow
};

/// Called every 1000 steps with (steps done, steps in all).
using ProgressCallback = std::function<void(std::uint64_t, std::uint64_t)>;

/// Compresses a random gas of grains with the given radii (frictionless) to c.phi_target and
/// relaxes it; returns the packing with velocities and spins set to zero.
template <int D>
GasState<D> dense_frictionless_packing(const std::vector<double>& radii, const Material& m, const DenseCompression& c,
                                       std::uint64_t seed, const ProgressCallback& progress = {});

}  // namespace granjam
