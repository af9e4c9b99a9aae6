// The time-step advisor (dynamics/time_step_advisor.hpp) against closed forms: the Rayleigh time
// of glass, the Hertz collision time of the glass spheres (and the contact time the
// engine actually measures), and the rule dt = min(0.2 t_R, t_c / 50, t_k / 50).
#include <cmath>

#include <gtest/gtest.h>

#include "granjam/dynamics/impact.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"

namespace granjam {
namespace {

TEST(TimeStepAdvisor, RayleighTimeOfGlassBeads) {
  // pi R sqrt(rho / G) / (0.1631 nu + 0.8766), G = 29 GPa, nu = 0.2, rho = 2500, R = 50 um
  const double expected = M_PI * 50e-6 * std::sqrt(2500.0 / 29e9) / (0.1631 * 0.2 + 0.8766);
  EXPECT_NEAR(rayleigh_time(Material::glass(), 50e-6), expected, 1e-15 * expected);
  EXPECT_NEAR(rayleigh_time(Material::glass(), 50e-6), 50.7e-9, 0.05e-9);  // docs/models.md
}

TEST(TimeStepAdvisor, HertzTimeMatchesTheContactTheEngineResolves) {
  // Glass spheres R = 1 cm, E = 48 GPa, nu = 0.2, rho = 2800, 20 m/s relative: t_c = 40.34 us.
  const Material m{48e9, 0.2, 2800.0};
  const double mass_eff = 0.5 * sphere_mass(0.01, 2800.0);
  const double t_c = hertz_contact_time(mass_eff, 0.005, effective_moduli(m, m).youngs, 20.0);
  EXPECT_NEAR(t_c / 40.34e-6, 1.0, 1e-3);
  ImpactSetup s;
  s.material = m;
  s.radius1 = 0.01;
  s.radius2 = 0.01;
  s.normal_velocity = 20.0;
  EXPECT_NEAR(simulate_impact(s).contact_time / t_c, 1.0, 2e-3);
  EXPECT_TRUE(std::isinf(hertz_contact_time(mass_eff, 0.005, 1e9, 0.0)));
}

TEST(TimeStepAdvisor, TakesTheSmallestBound) {
  const Material glass = Material::glass();
  const double r = 50e-6;
  // At rest and unloaded only the Rayleigh bound is finite.
  const TimeStepAdvice at_rest = advise_time_step(glass, r, 0.0, 0.0);
  EXPECT_EQ(at_rest.time_step, 0.2 * at_rest.rayleigh_time);
  // Fast collisions: the Hertz time / 50 takes over.
  const TimeStepAdvice fast = advise_time_step(glass, r, 10.0, 0.0);
  EXPECT_LT(fast.collision_time / 50.0, 0.2 * fast.rayleigh_time);
  EXPECT_EQ(fast.time_step, fast.collision_time / 50.0);
  // A large overlap: the contact-oscillation time pi sqrt(m* / (2 E* sqrt(R* delta))) / 50.
  const double overlap = 0.05 * r;
  const TimeStepAdvice loaded = advise_time_step(glass, r, 0.0, overlap);
  const double mass_eff = 0.5 * sphere_mass(r, glass.density);
  const double k = 2.0 * effective_moduli(glass, glass).youngs * std::sqrt(0.5 * r * overlap);
  EXPECT_NEAR(loaded.oscillation_time, M_PI * std::sqrt(mass_eff / k), 1e-12 * loaded.oscillation_time);
  EXPECT_EQ(loaded.time_step, std::fmin(0.2 * loaded.rayleigh_time, loaded.oscillation_time / 50.0));
}

}  // namespace
}  // namespace granjam
