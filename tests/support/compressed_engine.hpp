// A frictional gas of glass grains (R = 50 um) under isotropic compression, shared by the tests
// that need a loaded state with many contacts: random_gas at phi 0.35 (3D) or 0.5 (2D), velocities
// uniform in [-0.5, 0.5] m/s (seed + 1), a strain rate of -2e4 1/s, restitution 0.5 and the
// advisor's step. The caller runs it to the state it needs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/setup/random_gas.hpp"

namespace granjam::testing_support {

inline constexpr double kCompressedGrainRadius = 50e-6;

template <int D>
Engine<D> compressed_frictional_engine(std::size_t n, double mu, std::uint64_t seed) {
  const Material glass = Material::glass();
  GasState<D> gas = random_gas<D>(n, kCompressedGrainRadius, glass.density, D == 3 ? 0.35 : 0.5, seed);
  std::mt19937_64 rng(seed + 1);
  randomize_velocities(gas.particles, 0.5, rng);
  gas.box.set_isotropic_strain_rate(-2e4);
  EngineSettings s;
  s.material = glass;
  s.friction = mu;
  s.restitution = 0.5;
  s.time_step = advise_time_step(glass, kCompressedGrainRadius, 2.0, 0.0).time_step;
  return Engine<D>(s, gas.box, std::move(gas.particles));
}

}  // namespace granjam::testing_support
