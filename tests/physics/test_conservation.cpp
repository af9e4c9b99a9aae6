// Conservation laws of the engine (dynamics/engine.hpp):
//   * Newton's third law: contact forces come in equal and opposite pairs, so the total linear
//     momentum of a periodic system stays constant to round-off, whatever the friction and
//     damping;
//   * the contact forces and torques of a pair have zero total moment (the tangential force acts
//     at the contact point, the torque arms add up to the centre distance), so an isolated
//     cluster conserves its total angular momentum sum m x x v + I omega to round-off;
//   * an undamped frictionless Hertz gas is a Hamiltonian system: velocity Verlet keeps its total
//     energy (kinetic + Hertz elastic) within an O(dt^2) band;
//   * with restitution < 1 and Coulomb friction the contact forces only dissipate: the total
//     energy (kinetic + Hertz + Mindlin spring) never increases.
#include <gtest/gtest.h>

#include "support/dimensions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <string>
#include <utility>

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/observables.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/setup/random_gas.hpp"

namespace granjam {
namespace {

constexpr double kRadius = kDefaultRadius;  // [m]

template <int D>
Angular<D> random_angular(double amplitude, std::mt19937_64& rng) {
  if constexpr (D == 2) {
    return amplitude * (2.0 * uniform01(rng) - 1.0);
  } else {
    Vec<3> w;
    for (int k = 0; k < 3; ++k) w[k] = amplitude * (2.0 * uniform01(rng) - 1.0);
    return w;
  }
}

double magnitude(double a) { return std::fabs(a); }
double magnitude(const Vec<3>& a) { return norm(a); }

struct GasSpec {
  std::size_t n = 1000;
  double phi = 0.3;
  double speed = 1.0;         ///< velocity components uniform in [-speed, speed] [m/s]
  double spin_speed = 0.0;    ///< spin components uniform in [-spin_speed / R, spin_speed / R]
  double friction = 0.5;
  double restitution = 0.5;
  double time_step_factor = 1.0;  ///< multiplies the advised time step
  std::uint64_t seed = 1;
};

/// The advised time step for the largest relative approach speed of the gas: two velocities with
/// components in [-s, s] approach at up to 2 sqrt(D) s (plus the same for the surface spin speed).
template <int D>
double advised_time_step(double speed, double spin_speed, double max_overlap = 0.0) {
  const double approach = 2.0 * std::sqrt(static_cast<double>(D)) * (speed + spin_speed);
  return advise_time_step(Material::glass(), kRadius, approach, max_overlap).time_step;
}

/// A random gas of glass grains (random_gas + randomize_velocities, optional random spins) in a
/// periodic box, with no background damping.
template <int D>
Engine<D> make_gas(const GasSpec& g) {
  const Material glass = Material::glass();
  GasState<D> gas = random_gas<D>(g.n, kRadius, glass.density, g.phi, g.seed);
  std::mt19937_64 rng(g.seed + 1000);
  randomize_velocities(gas.particles, g.speed, rng);
  if (g.spin_speed > 0.0)
    for (auto& w : gas.particles.angular_velocity) w = random_angular<D>(g.spin_speed / kRadius, rng);
  EngineSettings s;
  s.material = glass;
  s.friction = g.friction;
  s.restitution = g.restitution;
  s.time_step = g.time_step_factor * advised_time_step<D>(g.speed, g.spin_speed);
  return Engine<D>(s, gas.box, std::move(gas.particles));
}

template <int D>
double total_energy(const Engine<D>& e) {
  return kinetic_energy(e.particles()).total() + elastic_energy(e).total();
}

template <typename T>
class ConservationTest : public ::testing::Test {};
using testing_support::DimensionName;
using testing_support::Dimensions;
TYPED_TEST_SUITE(ConservationTest, Dimensions, DimensionName);

// Newton's third law: in a periodic box with frictional, damped collisions the total momentum
// changes only by round-off, |P(t) - P(0)| <= 1e-12 sum_i m_i |v_i|.
TYPED_TEST(ConservationTest, LinearMomentumInAPeriodicGas) {
  constexpr int D = TypeParam::value;
  GasSpec g;
  g.n = D == 3 ? 1000 : 800;
  g.phi = D == 3 ? 0.35 : 0.5;
  g.speed = 1.0;
  g.spin_speed = 0.5;
  g.friction = 0.5;
  g.restitution = 0.5;
  g.seed = 11;
  Engine<D> engine = make_gas<D>(g);
  const auto& p = engine.particles();
  const Vec<D> p0 = linear_momentum(p);
  double scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) scale += p.mass[i] * norm(p.velocity[i]);

  double max_change = 0.0;
  std::size_t contacts_seen = 0, sliding_seen = 0;
  for (int step = 0; step < 3000; ++step) {
    engine.step();
    max_change = std::max(max_change, norm(linear_momentum(p) - p0));
    contacts_seen += touching_pairs(engine);
    for (const auto& slot : engine.slots()) sliding_seen += slot.sliding ? 1 : 0;
  }
  std::cout << "[ info ] " << D << "D momentum: max |P(t) - P(0)| / sum m|v| = " << max_change / scale << " ("
            << contacts_seen << " contact-steps, " << sliding_seen << " sliding)\n";
  EXPECT_GT(contacts_seen, 1000u) << "the gas must collide for the test to mean anything";
  EXPECT_GT(sliding_seen, 0u) << "the Coulomb cap was never reached";
  EXPECT_LE(max_change, 1e-12 * scale);
}

/// An isolated cluster of grains on a jittered lattice (spacing 2.002 R, jitter +-0.003 R, so some
/// neighbours start slightly overlapping and the others a fraction of a micrometre apart) in the
/// middle of a periodic box 80 R wide, with random velocities pointing on average inwards and
/// random spins: they collide many times while nothing comes near the boundary.
template <int D>
Engine<D> make_cluster(double friction, double restitution, std::uint64_t seed) {
  const Material glass = Material::glass();
  const double length = 80.0 * kRadius, spacing = 2.002 * kRadius, jitter = 0.003 * kRadius;
  const int side[3] = {D == 3 ? 3 : 6, D == 3 ? 3 : 6, 4};
  Vec<D> centre;
  for (int k = 0; k < D; ++k) centre[k] = 0.5 * length;
  Particles<D> p;
  std::mt19937_64 rng(seed);
  int count = 1;
  for (int k = 0; k < D; ++k) count *= side[k];
  for (int c = 0; c < count; ++c) {
    Vec<D> x;
    int code = c;
    for (int k = 0; k < D; ++k) {
      x[k] = centre[k] + spacing * (code % side[k] - 0.5 * (side[k] - 1)) + jitter * (2.0 * uniform01(rng) - 1.0);
      code /= side[k];
    }
    p.add(x, kRadius, glass.density);
  }
  const double speed = 1.0, spin_speed = 1.0, inward = 0.5;  // [m/s]
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec<D> r = p.position[i] - centre;
    for (int k = 0; k < D; ++k) p.velocity[i][k] = speed * (2.0 * uniform01(rng) - 1.0);
    p.velocity[i] -= (inward / norm(r)) * r;
    p.angular_velocity[i] = random_angular<D>(spin_speed / kRadius, rng);
  }
  double max_overlap = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      max_overlap = std::max(max_overlap, 2.0 * kRadius - norm(p.position[j] - p.position[i]));
  EngineSettings s;
  s.material = glass;
  s.friction = friction;
  s.restitution = restitution;
  s.time_step = advised_time_step<D>(speed + inward, spin_speed, max_overlap);
  Vec<D> lengths;
  for (int k = 0; k < D; ++k) lengths[k] = length;
  return Engine<D>(s, PeriodicBox<D>(lengths), std::move(p));
}

// Conservation of angular momentum: for an isolated frictional cluster, sum m x x v + I omega
// about the origin changes by no more than 1e-10 of sum m |x||v| + I |omega|, per component.
TYPED_TEST(ConservationTest, AngularMomentumOfAnIsolatedCluster) {
  constexpr int D = TypeParam::value;
  Engine<D> engine = make_cluster<D>(0.5, 0.7, 21);
  const auto& p = engine.particles();
  const Angular<D> l0 = angular_momentum(p);
  double scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    scale += p.mass[i] * norm(p.position[i]) * norm(p.velocity[i]) + magnitude(p.angular_velocity[i]) / p.inverse_inertia[i];

  const double length = engine.box().min_length();
  double max_change = 0.0, max_tangential = 0.0;
  std::size_t contacts_seen = 0, sliding_seen = 0;
  for (int step = 0; step < 4000; ++step) {
    engine.step();
    const Angular<D> dl = angular_momentum(p) - l0;
    if constexpr (D == 2) {
      max_change = std::max(max_change, std::fabs(dl));
    } else {
      for (int k = 0; k < 3; ++k) max_change = std::max(max_change, std::fabs(dl[k]));
    }
    contacts_seen += touching_pairs(engine);
    for (const auto& slot : engine.slots()) {
      sliding_seen += slot.sliding ? 1 : 0;
      if (slot.overlap > 0.0) max_tangential = std::max(max_tangential, magnitude(slot.normal_cross_tangential));
    }
  }
  // The cluster stayed well inside the box: no grain wrapped, no interaction crossed a face.
  for (const auto& x : p.position)
    for (int k = 0; k < D; ++k) {
      ASSERT_GT(x[k], 0.25 * length);
      ASSERT_LT(x[k], 0.75 * length);
    }
  std::cout << "[ info ] " << D << "D angular momentum: max |L(t) - L(0)| / scale = " << max_change / scale << " ("
            << p.size() << " grains, " << contacts_seen << " contact-steps, " << sliding_seen
            << " sliding, max tangential force " << max_tangential << " N)\n";
  EXPECT_GT(contacts_seen, 1000u);
  EXPECT_GT(sliding_seen, 0u);
  EXPECT_GT(max_tangential, 0.0);
  EXPECT_LE(max_change, 1e-10 * scale);
}

/// max_t |E(t) - E(0)| / E(0) of the total energy over `steps` steps, sampled every step; also
/// counts the contact-steps.
template <int D>
double max_relative_energy_error(Engine<D>& engine, int steps, std::size_t& contacts_seen) {
  const double e0 = total_energy(engine);
  double worst = 0.0;
  contacts_seen = 0;
  for (int s = 0; s < steps; ++s) {
    engine.step();
    worst = std::max(worst, std::fabs(total_energy(engine) - e0) / e0);
    contacts_seen += touching_pairs(engine);
  }
  return worst;
}

// Energy conservation of the Hamiltonian case (friction 0, restitution 1, 1000 spheres): the
// total energy error stays below 1e-4 at the advised time step, and velocity Verlet being second
// order, halving the time step (over the same physical time) divides it by about 4.
TEST(EnergyConservation, UndampedFrictionlessGasIsSecondOrder) {
  GasSpec g;
  g.n = 1000;
  g.phi = 0.3;
  g.speed = 1.0;
  g.friction = 0.0;
  g.restitution = 1.0;
  g.seed = 31;
  const int steps = 10000;
  Engine<3> coarse = make_gas<3>(g);
  std::size_t contacts_coarse = 0, contacts_fine = 0;
  const double error_coarse = max_relative_energy_error(coarse, steps, contacts_coarse);
  g.time_step_factor = 0.5;
  Engine<3> fine = make_gas<3>(g);
  const double error_fine = max_relative_energy_error(fine, 2 * steps, contacts_fine);
  const double ratio = error_coarse / error_fine;
  std::cout << "[ info ] energy error: dt = " << coarse.time_step() << " s: " << error_coarse
            << "; dt/2: " << error_fine << "; ratio " << ratio << " (" << contacts_coarse << " contact-steps over "
            << coarse.time() << " s)\n";
  RecordProperty("energy_error_dt", std::to_string(error_coarse));
  RecordProperty("energy_error_half_dt", std::to_string(error_fine));
  EXPECT_NEAR(coarse.time(), fine.time(), 1e-9 * coarse.time());
  EXPECT_GT(contacts_coarse, 20000u) << "too few collisions for the test to mean anything";
  EXPECT_GT(error_coarse, 0.0);
  EXPECT_LT(error_coarse, 1e-4);
  EXPECT_GT(ratio, 2.5);
  EXPECT_LT(ratio, 6.0);
}

// Dissipation: with restitution 0.8 and Coulomb friction 0.5, every contact force does negative
// work (or stores it in the Mindlin spring), so the total energy kinetic + Hertz + Mindlin never
// rises from one step to the next by more than 1e-9 of itself, while it falls overall. (The
// O(dt^2) wobble of the measured Verlet energy, up to 4e-7 per step in the undamped frictionless gas,
// is outweighed by the dissipation: the same gas with friction alone or damping alone never
// shows a single rise.)
TEST(EnergyConservation, FrictionalDampedGasOnlyDissipates) {
  GasSpec g;
  g.n = 1000;
  g.phi = 0.3;
  g.speed = 1.0;
  g.spin_speed = 0.5;
  g.friction = 0.5;
  g.restitution = 0.8;
  g.seed = 41;
  Engine<3> engine = make_gas<3>(g);
  const double e0 = total_energy(engine);
  double previous = e0, max_rise = 0.0;
  std::uint64_t rise_step = 0;
  std::size_t contacts_seen = 0, sliding_seen = 0;
  for (int step = 0; step < 4000; ++step) {
    engine.step();
    const double e = total_energy(engine);
    if ((e - previous) / previous > max_rise) {
      max_rise = (e - previous) / previous;
      rise_step = engine.step_count();
    }
    previous = e;
    contacts_seen += touching_pairs(engine);
    for (const auto& slot : engine.slots()) sliding_seen += slot.sliding ? 1 : 0;
  }
  std::cout << "[ info ] dissipation: largest one-step rise " << max_rise << " of E (step " << rise_step
            << "), E(end)/E(0) = " << previous / e0 << " (" << contacts_seen << " contact-steps, " << sliding_seen
            << " sliding)\n";
  EXPECT_GT(sliding_seen, 0u);
  EXPECT_LT(previous, 0.99 * e0) << "the gas did not dissipate";
  EXPECT_LE(max_rise, 1e-9);
}

}  // namespace
}  // namespace granjam
