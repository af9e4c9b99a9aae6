// The map e <-> alpha of the clamped Tsuji damping (contact/restitution_map.hpp), checked against
// an independent integration of the dimensional collision with a different integrator.
#include <cmath>

#include <gtest/gtest.h>

#include "granjam/contact/hertz_mindlin.hpp"
#include "granjam/contact/restitution_map.hpp"
#include "granjam/material/material.hpp"

namespace granjam {
namespace {

TEST(RestitutionMap, UndampedCollisionIsElastic) {
  EXPECT_NEAR(restitution_from_damping(0.0), 1.0, 1e-7);
  EXPECT_EQ(damping_from_restitution(1.0), 0.0);
}

TEST(RestitutionMap, RestitutionFallsMonotonicallyWithDamping) {
  double previous = 1.0 + 1e-9;
  for (double alpha = 0.0; alpha < 4.0; alpha += 0.25) {
    const double e = restitution_from_damping(alpha);
    EXPECT_LT(e, previous) << "alpha " << alpha;
    EXPECT_GT(e, 0.0);
    previous = e;
  }
}

TEST(RestitutionMap, InverseRoundTrips) {
  for (double e : {0.05, 0.2, 0.5, 0.8, 0.98, 0.999}) {
    EXPECT_NEAR(restitution_from_damping(damping_from_restitution(e)), e, 1e-8) << "e " << e;
  }
}

TEST(RestitutionMap, RejectsOutOfRange) {
  EXPECT_THROW(damping_from_restitution(0.0), std::invalid_argument);
  EXPECT_THROW(damping_from_restitution(1.2), std::invalid_argument);
  EXPECT_THROW(restitution_from_damping(-1.0), std::invalid_argument);
}

// Dimensional collision m* d2(delta)/dt2 = -F_n(delta, d(delta)/dt) with the contact law's own
// normal force (clamped), integrated by velocity Verlet with 2e5 steps: e must match the map and
// must not depend on the impact speed (a property of the Tsuji form).
double collide(double e_target, double v0) {
  const EffectiveModuli moduli = effective_moduli(Material::glass(), Material::glass());
  const double alpha = damping_from_restitution(e_target);
  const auto params = ContactLawParams::make(moduli, alpha, 0.0);
  const double r_eff = 25e-6, m_eff = 0.5 * sphere_mass(50e-6, 2500.0);
  const double t_c = 2.868 * std::pow(m_eff * m_eff / (r_eff * moduli.youngs * moduli.youngs * v0), 0.2);
  const double dt = t_c / 2e5;
  double overlap = 0.0, rate = v0;  // rate = d(delta)/dt
  ContactKinematics<3> k;
  k.normal[0] = 1.0;
  k.radius_eff = r_eff;
  k.mass_eff = m_eff;
  TangentialHistory<3> h;
  auto force = [&](double d, double ddot) {
    if (d <= 0.0) return 0.0;
    k.overlap = d;
    k.relative_velocity[0] = -ddot;
    return hertz_mindlin_contact(params, k, dt, h).normal_force;
  };
  double f = 0.0;
  for (int s = 0; s < 2'000'000; ++s) {
    rate -= 0.5 * dt * f / m_eff;
    overlap += dt * rate;
    f = force(overlap, rate);
    rate -= 0.5 * dt * f / m_eff;
    if (overlap <= 0.0 && rate < 0.0) return -rate / v0;
  }
  return NAN;
}

TEST(RestitutionMap, MatchesAnIndependentDimensionalCollisionAtAnySpeed) {
  for (double e : {0.2, 0.5, 0.8}) {
    EXPECT_NEAR(collide(e, 0.01), e, 2e-4 * e) << "e " << e << " at 0.01 m/s";
    EXPECT_NEAR(collide(e, 5.0), e, 2e-4 * e) << "e " << e << " at 5 m/s";
  }
}

}  // namespace
}  // namespace granjam
