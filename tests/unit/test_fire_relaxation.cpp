// FIRE (dynamics/fire_relaxation.hpp): the update of Bitzek et al. (2006) in closed form (with
// unequal grains, spins and torques in mass-weighted coordinates), and its
// relaxation of a compressed periodic chain of frictionless grains to the one static state the
// chain has, equal spacings L / n with every overlap delta_0 = 2R - L / n and every contact force
// the Hertz force (4/3) E* sqrt(R / 2) delta_0^(3/2), computed here from the formula.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "support/dimensions.hpp"

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/fire_relaxation.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"

namespace granjam {
namespace {

template <int D>
Particles<D> two_grains_with(const Vec<D>& v, const Vec<D>& f) {
  Particles<D> p;
  p.add(Vec<D>{}, 1e-4, 2500.0);
  p.add(Vec<D>{}, 1e-4, 2500.0);
  p.velocity = {v, Vec<D>{}};
  p.force = {f, Vec<D>{}};
  return p;
}

TEST(fire_relaxation, downhill_step_turns_the_velocity_towards_the_force) {
  Particles<3> p = two_grains_with<3>(Vec<3>{1.0, 0.0, 0.0}, Vec<3>{1.0, 1.0, 0.0});
  FireRelaxation fire;
  fire.mix(p);
  // v <- (1 - alpha) v + alpha |v| F / |F|, alpha = 0.1, |v| = 1, |F| = sqrt 2
  const double s = 0.1 / std::sqrt(2.0);
  EXPECT_DOUBLE_EQ(p.velocity[0][0], 0.9 + s);
  EXPECT_DOUBLE_EQ(p.velocity[0][1], s);
  EXPECT_EQ(p.velocity[0][2], 0.0);
  EXPECT_EQ(fire.step_factor, 1.0);  // not before N_min downhill steps
  EXPECT_EQ(fire.downhill_steps, 1);
}

TEST(fire_relaxation, step_grows_after_the_delay_and_is_capped) {
  FireRelaxation fire;
  for (int k = 0; k < FireRelaxation::kDelaySteps + 1; ++k) {
    Particles<2> p = two_grains_with<2>(Vec<2>{1.0, 0.0}, Vec<2>{1.0, 0.0});
    fire.mix(p);
  }
  EXPECT_DOUBLE_EQ(fire.step_factor, 1.1);
  EXPECT_DOUBLE_EQ(fire.alpha, 0.1 * 0.99);
  for (int k = 0; k < 200; ++k) {
    Particles<2> p = two_grains_with<2>(Vec<2>{1.0, 0.0}, Vec<2>{1.0, 0.0});
    fire.mix(p);
  }
  EXPECT_EQ(fire.step_factor, FireRelaxation::kMaxStepFactor);
}

TEST(fire_relaxation, uphill_step_stops_every_grain_and_halves_the_step) {
  FireRelaxation fire;
  fire.step_factor = 3.0;
  fire.alpha = 0.05;
  fire.downhill_steps = 40;
  Particles<3> p = two_grains_with<3>(Vec<3>{-1.0, 0.5, 0.0}, Vec<3>{1.0, 0.0, 0.0});
  p.velocity[1] = Vec<3>{0.0, 7.0, 0.0};  // a grain without force stops too
  fire.mix(p);
  EXPECT_EQ(p.velocity[0], (Vec<3>{}));
  EXPECT_EQ(p.velocity[1], (Vec<3>{}));
  EXPECT_EQ(fire.step_factor, 1.5);
  EXPECT_EQ(fire.alpha, FireRelaxation::kAlphaStart);
  EXPECT_EQ(fire.downhill_steps, 0);
  EXPECT_EQ(fire.resets, 1u);
}

// Repeated uphill steps halve the step from 1 down to the floor dt_min = 0.02 dt and keep it there:
// 1, 0.5, ..., 0.03125 after five resets, then 0.02 (not 0.015625) and 0.02 ever after.
TEST(fire_relaxation, repeated_uphill_steps_end_at_the_minimum_step) {
  FireRelaxation fire;
  double expected = 1.0;
  for (int k = 1; k <= 12; ++k) {
    Particles<2> p = two_grains_with<2>(Vec<2>{-1.0, 0.0}, Vec<2>{1.0, 0.0});  // P = F.v < 0
    fire.mix(p);
    expected = std::max(0.5 * expected, 0.02);
    EXPECT_EQ(fire.step_factor, expected) << "after " << k << " uphill steps";
  }
  EXPECT_EQ(fire.step_factor, FireRelaxation::kMinStepFactor);
  EXPECT_EQ(fire.resets, 12u);
}

// Unequal grains with spins and torques: the update in mass-weighted coordinates, v' = sqrt(m) v,
// omega' = sqrt(I) omega, F' = F / sqrt(m), T' = T / sqrt(I), written out here from the masses
// and moments of inertia of the grains (m = 4/3 pi R^3 rho, I = 2/5 m R^2).
TEST(fire_relaxation, downhill_step_mixes_velocities_and_spins_in_mass_weighted_coordinates) {
  const double rho = 2500.0, r0 = 1e-4, r1 = 1.4e-4;
  Particles<3> p;
  p.add(Vec<3>{}, r0, rho);
  p.add(Vec<3>{}, r1, rho);
  p.velocity = {Vec<3>{1e-3, 0.0, 0.0}, Vec<3>{0.0, -2e-3, 0.0}};
  p.force = {Vec<3>{1e-4, 2e-4, 0.0}, Vec<3>{0.0, -1e-4, 3e-4}};
  p.angular_velocity = {Vec<3>{0.0, 0.0, 5.0}, Vec<3>{1.0, 0.0, 0.0}};
  p.torque = {Vec<3>{0.0, 0.0, 2e-8}, Vec<3>{-1e-8, 0.0, 0.0}};
  const double pi = std::acos(-1.0);
  const double m[2] = {4.0 / 3.0 * pi * r0 * r0 * r0 * rho, 4.0 / 3.0 * pi * r1 * r1 * r1 * rho};
  const double inertia[2] = {0.4 * m[0] * r0 * r0, 0.4 * m[1] * r1 * r1};
  double speed2 = 0.0, force2 = 0.0;
  for (int i = 0; i < 2; ++i) {
    speed2 += m[i] * dot(p.velocity[i], p.velocity[i]) +
              inertia[i] * dot(p.angular_velocity[i], p.angular_velocity[i]);
    force2 += dot(p.force[i], p.force[i]) / m[i] + dot(p.torque[i], p.torque[i]) / inertia[i];
  }
  const double c = 0.1 * std::sqrt(speed2 / force2);  // alpha |v'| / |F'|
  const Particles<3> before = p;
  FireRelaxation fire;
  fire.mix(p);
  EXPECT_EQ(fire.resets, 0u);
  for (int i = 0; i < 2; ++i)
    for (int a = 0; a < 3; ++a) {
      const double v = 0.9 * before.velocity[i][a] + c * before.force[i][a] / m[i];
      const double w = 0.9 * before.angular_velocity[i][a] + c * before.torque[i][a] / inertia[i];
      EXPECT_NEAR(p.velocity[i][a], v, 1e-12 * std::fabs(v) + 1e-300);
      EXPECT_NEAR(p.angular_velocity[i][a], w, 1e-12 * std::fabs(w) + 1e-300);
    }
}

// The power P = F.v + T.omega decides: spinning against the torque is uphill even when the
// grains move along their forces, and every spin stops with every velocity.
TEST(fire_relaxation, power_counts_the_torques_and_a_reset_stops_the_spins) {
  Particles<2> p = two_grains_with<2>(Vec<2>{1e-3, 0.0}, Vec<2>{1e-4, 0.0});  // F.v = 1e-7 W
  p.angular_velocity = {10.0, -3.0};
  p.torque = {-2e-8, 0.0};  // T.omega = -2e-7 W
  FireRelaxation fire;
  fire.mix(p);
  EXPECT_EQ(fire.resets, 1u);
  EXPECT_EQ(p.angular_velocity[0], 0.0);
  EXPECT_EQ(p.angular_velocity[1], 0.0);
  EXPECT_EQ(p.velocity[0], (Vec<2>{}));

  Particles<2> q = two_grains_with<2>(Vec<2>{1e-3, 0.0}, Vec<2>{-1e-4, 0.0});  // F.v = -1e-7 W
  q.angular_velocity = {10.0, 0.0};
  q.torque = {2e-8, 0.0};  // T.omega = +2e-7 W: downhill on the whole
  FireRelaxation downhill;
  downhill.mix(q);
  EXPECT_EQ(downhill.resets, 0u);
  EXPECT_EQ(downhill.downhill_steps, 1);
  EXPECT_GT(q.angular_velocity[0], 0.9 * 10.0);  // kept, and turned towards its torque
}

template <typename T>
class fire_chain : public ::testing::Test {};
TYPED_TEST_SUITE(fire_chain, testing_support::Dimensions, testing_support::DimensionName);

TYPED_TEST(fire_chain, compressed_chain_relaxes_to_equal_spacings_and_hertz_forces) {
  constexpr int D = TypeParam::value;
  constexpr int kGrains = 5;
  const double radius = 50e-6, overlap = 1e-3 * radius;
  const double spacing = 2.0 * radius - overlap;
  Vec<D> lengths;
  for (int k = 0; k < D; ++k) lengths[k] = 6.0 * radius;  // no contact across y (z)
  lengths[0] = kGrains * spacing;
  const Material glass = Material::glass();

  Particles<D> p;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> shift(-0.3 * overlap, 0.3 * overlap);
  for (int k = 0; k < kGrains; ++k) {
    Vec<D> x;
    for (int a = 0; a < D; ++a) x[a] = 3.0 * radius;
    x[0] = (k + 0.5) * spacing + shift(rng);  // along the chain only: it stays straight
    p.add(x, radius, glass.density);
  }
  EngineSettings s;
  s.material = glass;
  s.friction = 0.0;
  s.restitution = 1.0;  // no contact damping: FIRE alone removes the energy
  const double dt = advise_time_step(glass, radius, 0.0, 1.3 * overlap).time_step;
  s.time_step = dt;
  Engine<D> e(s, PeriodicBox<D>(lengths), std::move(p));

  FireRelaxation fire;
  const double f_hertz = 4.0 / 3.0 * effective_moduli(glass, glass).youngs * std::sqrt(0.5 * radius * overlap) * overlap;
  double residual = 1.0;
  int steps = 0;
  for (; steps < 100000 && residual > 1e-9; ++steps) {
    e.set_time_step(fire.step_factor * dt);
    e.step();
    fire.mix(e.particles());
    residual = 0.0;
    for (const auto& f : e.particles().force) residual = std::fmax(residual, norm(f) / f_hertz);
  }
  ASSERT_LE(residual, 1e-9) << "not relaxed after " << steps << " steps";
  EXPECT_GT(fire.resets, 0u);  // the chain overshoots at least once: the reset is exercised

  const auto& x = e.particles().position;
  std::vector<double> along;
  for (const auto& xi : x) along.push_back(xi[0]);
  std::sort(along.begin(), along.end());
  for (int k = 0; k < kGrains; ++k) {
    const double gap = k + 1 < kGrains ? along[k + 1] - along[k] : along[0] + lengths[0] - along[k];
    EXPECT_NEAR(gap, spacing, 1e-6 * overlap);
  }
  ASSERT_EQ(e.contacts().count, static_cast<std::size_t>(kGrains));
  for (std::size_t c = 0; c < e.contacts().count; ++c) {
    EXPECT_NEAR(e.contacts().overlap[c], overlap, 1e-6 * overlap);
    EXPECT_NEAR(e.contacts().normal_force_of(c), f_hertz, 1e-5 * f_hertz);
  }
}

}  // namespace
}  // namespace granjam
