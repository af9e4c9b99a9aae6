// Two-body collisions through the full engine against closed forms: Hertz head-on impact
// (Johnson 1985), restitution of the clamped Tsuji damping, the oblique frictional impact on a wall
// (Maw, Barber & Fawcett 1976; the benchmark of Chung & Ooi 2011, test 6), and the energy of
// collisions with friction and damping, grazing ones included.
#include <cmath>
#include <iostream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/impact.hpp"
#include "granjam/dynamics/observables.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {
namespace {

ImpactSetup glass_spheres_head_on(int dim) {
  ImpactSetup s;
  s.dim = dim;
  s.material = Material{48e9, 0.2, 2800.0};
  s.radius1 = 0.01;
  s.radius2 = 0.01;
  s.normal_velocity = 20.0;  // each sphere at 10 m/s towards the other
  return s;
}

TEST(HertzImpact, HeadOnGlassSpheresMatchTheClosedForm) {
  for (int dim : {2, 3}) {  // 2D grains are spheres moving in a plane: the same numbers
    const ImpactResult r = simulate_impact(glass_spheres_head_on(dim));
    EXPECT_NEAR(r.max_overlap / 274.1e-6, 1.0, 5e-3) << dim << "D";
    EXPECT_NEAR(r.max_normal_force / 10.70e3, 1.0, 5e-3) << dim << "D";
    EXPECT_NEAR(r.contact_time / 40.34e-6, 1.0, 5e-3) << dim << "D";
    EXPECT_NEAR(r.normal_restitution, 1.0, 1e-6);
  }
}

TEST(HertzImpact, ClosedFormsHoldForUnequalSpheresAndWalls) {
  // delta_max = (15 m* v^2 / (16 E* sqrt R*))^(2/5), F_max = 4/3 E* sqrt(R*) delta_max^(3/2).
  const Material m{70e9, 0.25, 2500.0};
  for (bool wall : {false, true}) {
    ImpactSetup s;
    s.material = m;
    s.radius1 = 1e-3;
    if (!wall) s.radius2 = 3e-3;
    s.normal_velocity = 0.7;
    const double m1 = sphere_mass(1e-3, 2500.0), m2 = sphere_mass(3e-3, 2500.0);
    const double m_eff = wall ? m1 : m1 * m2 / (m1 + m2);
    const double r_eff = wall ? 1e-3 : 0.75e-3;
    const double e_eff = wall ? 70e9 / (1 - 0.0625) : 70e9 / (2 * (1 - 0.0625));
    const double d_max = std::pow(15.0 * m_eff * 0.49 / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
    const double f_max = 4.0 / 3.0 * e_eff * std::sqrt(r_eff) * std::pow(d_max, 1.5);
    const double t_c = 2.868 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * 0.7), 0.2);
    const ImpactResult r = simulate_impact(s);
    EXPECT_NEAR(r.max_overlap / d_max, 1.0, 1e-3) << (wall ? "wall" : "pair");
    EXPECT_NEAR(r.max_normal_force / f_max, 1.0, 1e-3);
    EXPECT_NEAR(r.contact_time / t_c, 1.0, 2e-3);
  }
}

TEST(Restitution, MeasuredEqualsRequestedForPairsAndWalls) {
  for (double e : {0.2, 0.5, 0.8, 0.98}) {
    for (bool wall : {false, true}) {
      for (double v : {0.05, 2.0}) {
        ImpactSetup s;
        s.restitution = e;
        s.normal_velocity = v;
        if (!wall) s.radius2 = s.radius1;
        const ImpactResult r = simulate_impact(s);
        EXPECT_NEAR(r.normal_restitution / e, 1.0, 0.01) << "e " << e << (wall ? " wall" : " pair") << " v " << v;
      }
    }
  }
}

// Alumina sphere on a rigid wall, the parameters of Chung & Ooi (2011), test 6.
ImpactResult oblique(double degrees) {
  ImpactSetup s;
  s.material = Material{380e9, 0.23, 4000.0};
  s.radius1 = 2.5e-3;
  s.friction = 0.092;
  s.restitution = 0.98;
  const double a = degrees * M_PI / 180.0;
  s.normal_velocity = 3.9 * std::cos(a);
  s.tangential_velocity = 3.9 * std::sin(a);
  return simulate_impact(s);
}

TEST(ObliqueImpact, GrossSlidingFollowsTheRigidBodyImpulseLaw) {
  const double mu = 0.092, e = 0.98, r = 2.5e-3;
  int sliding_cases = 0;
  for (double deg = 5.0; deg <= 85.0; deg += 5.0) {
    const double a = deg * M_PI / 180.0;
    const double vn = 3.9 * std::cos(a), vt = 3.9 * std::sin(a);
    // Gross sliding throughout needs v_t / v_n > (7/2) mu (1 + e) (the slip never stops).
    if (vt / vn < 3.5 * mu * (1 + e) * 1.1) continue;
    ++sliding_cases;
    const ImpactResult res = oblique(deg);
    const double vt_expected = vt - mu * (1 + e) * vn;
    const double w_expected = 2.5 * mu * (1 + e) * vn / r;
    EXPECT_NEAR(res.velocity_after[1] / vt_expected, 1.0, 0.01) << deg << " degrees";
    // Spin about e_z: the friction on the grain points along -e_y at arm +e_x, so it is negative.
    EXPECT_NEAR(-res.angular_velocity_after[2] / w_expected, 1.0, 0.01) << deg << " degrees";
    EXPECT_NEAR(res.normal_restitution, e, 0.01 * e);
    EXPECT_GT(res.sliding_fraction, 0.99);
  }
  EXPECT_GE(sliding_cases, 10);
}

TEST(ObliqueImpact, SmallAnglesShowTheStickRegime) {
  const double mu = 0.092;
  for (double deg : {5.0, 10.0, 15.0, 20.0}) {
    const ImpactResult res = oblique(deg);
    // Part of the contact sticks, so the tangential impulse stays below mu times the normal one
    // and the rigid-body sliding formula over-predicts the spin.
    EXPECT_LT(res.sliding_fraction, 0.9) << deg << " degrees";
    EXPECT_LT(res.tangential_impulse, 0.95 * mu * res.normal_impulse) << deg << " degrees";
    const double vn = 3.9 * std::cos(deg * M_PI / 180.0);
    EXPECT_LT(-res.angular_velocity_after[2], 0.95 * 2.5 * mu * (1 + 0.98) * vn / 2.5e-3);
  }
}

// Two grains on a collision course with impact parameter b, random spins; energy compared before
// and after the contact (both moments contact-free) must not rise.
double energy_change(double b_over_d, double mu, double e, std::mt19937_64& rng) {
  const double r = 50e-6;
  EngineSettings s;
  s.friction = mu;
  s.restitution = e;
  s.time_step = 2e-9;
  Vec<3> lengths{{2e-3, 2e-3, 2e-3}};
  PeriodicBox<3> box(lengths);
  Particles<3> p;
  // Start 2 % of a diameter apart along the line of centres.
  const double dy = b_over_d * 2 * r, dx = std::sqrt(std::pow(2.04 * r, 2) - dy * dy);
  p.add(Vec<3>{{1e-3 - 0.5 * dx, 1e-3, 1e-3}}, r, 2500.0);
  p.add(Vec<3>{{1e-3 + 0.5 * dx, 1e-3 + dy, 1e-3}}, r, 2500.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Out-of-plane drift only, so that even the most grazing pair still meets.
  p.velocity[0] = Vec<3>{{0.5, 0.0, 0.05 * u(rng)}};
  p.velocity[1] = Vec<3>{{-0.5, 0.0, 0.05 * u(rng)}};
  for (auto& w : p.angular_velocity) w = Vec<3>{{2e4 * u(rng), 2e4 * u(rng), 2e4 * u(rng)}};
  Engine<3> engine(s, box, std::move(p));
  const double before = kinetic_energy(engine.particles()).total();
  bool touched = false;
  for (int step = 0; step < 40000; ++step) {
    engine.step();
    const bool touching = touching_pairs(engine) > 0;
    touched = touched || touching;
    if (touched && !touching) break;
  }
  EXPECT_TRUE(touched) << "b/d " << b_over_d;
  return (kinetic_energy(engine.particles()).total() - before) / before;
}

TEST(CollisionEnergy, NeverRisesWithFrictionOrDampingGrazingIncluded) {
  std::mt19937_64 rng(7);
  double worst = -1.0;
  for (double mu : {0.1, 0.5, std::numeric_limits<double>::infinity()})
    for (double e : {0.5, 1.0})
      for (double b : {0.0, 0.3, 0.7, 0.95, 0.995}) {
        const double change = energy_change(b, mu, e, rng);
        EXPECT_LE(change, 1e-9) << "mu " << mu << " e " << e << " b/d " << b;
        worst = std::max(worst, change);
      }
  RecordProperty("largest_relative_energy_change", std::to_string(worst));
  std::cout << "largest relative energy change over a collision: " << worst << "\n";
}

TEST(ImpactInput, RejectsBadParametersNamingThem) {
  auto expect_error = [](ImpactSetup s, const std::string& parameter) {
    try {
      simulate_impact(s);
      ADD_FAILURE() << "no error for " << parameter;
    } catch (const InputError& e) {
      EXPECT_EQ(e.parameter(), parameter);
    }
  };
  ImpactSetup s;
  s.radius1 = -1.0;
  expect_error(s, "--radius");
  s = ImpactSetup{};
  s.material.poisson_ratio = 0.5;
  expect_error(s, "--poisson");
  s = ImpactSetup{};
  s.friction = -0.1;
  expect_error(s, "--mu");
  s = ImpactSetup{};
  s.restitution = 0.0;
  expect_error(s, "--restitution");
  s = ImpactSetup{};
  s.normal_velocity = 0.0;
  expect_error(s, "--normal-velocity");
  s = ImpactSetup{};
  s.dim = 4;
  expect_error(s, "--dim");
}

}  // namespace
}  // namespace granjam
