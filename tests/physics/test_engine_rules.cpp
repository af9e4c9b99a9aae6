// Engine-level rules with closed forms: the Coulomb limit in a dense frictional gas (mu = 0,
// finite, inf), the image shift and image velocity of a contact across the periodic boundary,
// background damping c(t) = c0 exp(-gamma t), affine motion in a deforming box, blow-up stops.
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "granjam/contact/restitution_map.hpp"
#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/observables.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/setup/random_gas.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {
namespace {

constexpr double kR = 50e-6;

template <int D>
Engine<D> compressed_gas(double mu, std::size_t n = 600, std::uint64_t seed = 3) {
  GasState<D> gas = random_gas<D>(n, kR, 2500.0, D == 3 ? 0.35 : 0.5, seed);
  std::mt19937_64 rng(seed);
  randomize_velocities(gas.particles, 0.5, rng);
  for (auto& w : gas.particles.angular_velocity) w = Angular<D>{};
  gas.box.set_isotropic_strain_rate(-1e4);
  EngineSettings s;
  s.friction = mu;
  s.restitution = 0.6;
  s.time_step = advise_time_step(Material::glass(), kR, 2.0, 0.0).time_step;
  return Engine<D>(s, gas.box, std::move(gas.particles));
}

// Splits each slot's force into the normal and tangential parts and checks the Coulomb limit.
template <int D>
void check_coulomb(const Engine<D>& e, double mu, std::size_t& sliding, std::size_t& touching) {
  const auto& p = e.particles();
  for (std::size_t s = 0; s < e.slots().size(); ++s) {
    const auto& slot = e.slots()[s];
    if (!(slot.overlap > 0.0)) continue;
    ++touching;
    const Vec<D> r = e.box().minimum_image(p.position[e.neighbors().second(s)] - p.position[e.neighbors().first(s)]);
    const Vec<D> n = r * (1.0 / norm(r));
    const double fn = -dot(slot.force_on_first, n);
    const Vec<D> ft = slot.force_on_first + fn * n;
    EXPECT_NEAR(fn, slot.normal_force, 1e-10 * norm(slot.force_on_first));
    // (the split of the stored force into n and t parts is exact only to round-off of |F|)
    if (std::isfinite(mu)) {
      EXPECT_LE(norm(ft), mu * fn + 1e-12 * norm(slot.force_on_first));
    }
    if (mu == 0.0) {  // no tangential force: the torques vanish exactly
      EXPECT_EQ(angular_dot(slot.normal_cross_tangential, slot.normal_cross_tangential), 0.0);
    }
    if (std::isinf(mu)) {
      EXPECT_FALSE(slot.sliding);
    }
    sliding += slot.sliding ? 1 : 0;
  }
}

template <int D>
void coulomb_limit_in_a_compressed_gas() {
  for (double mu : {0.0, 0.3, std::numeric_limits<double>::infinity()}) {
    Engine<D> e = compressed_gas<D>(mu);
    std::size_t sliding = 0, touching = 0;
    for (int chunk = 0; chunk < 30; ++chunk) {
      e.run(100);
      check_coulomb(e, mu, sliding, touching);
    }
    EXPECT_GT(touching, 100u) << "mu " << mu;
    if (mu == 0.3) {
      EXPECT_GT(sliding, 0u);
    }
    if (mu == 0.0) {
      // No tangential force ever: the spins stay exactly zero.
      for (const auto& w : e.particles().angular_velocity) EXPECT_EQ(angular_dot(w, w), 0.0);
    }
  }
}

TEST(CoulombLimit, HoldsInACompressedGas2D) { coulomb_limit_in_a_compressed_gas<2>(); }
TEST(CoulombLimit, HoldsInACompressedGas3D) { coulomb_limit_in_a_compressed_gas<3>(); }

// Two grains overlapping by delta at rest (peculiar velocities zero) in a box compressing at
// edot: the normal force is the Hertz force plus the damping of the affine closing speed
// v_n = edot |r|. The same pair across the periodic boundary must give the same force.
TEST(PeriodicBox, ContactAcrossTheBoundarySeesTheImageShiftAndVelocity) {
  const double edot = -5e3, overlap = 1e-7, l = 20 * kR;
  auto pair_force = [&](double x_first) {
    PeriodicBox<3> box(Vec<3>{{l, l, l}});
    box.set_isotropic_strain_rate(edot);
    Particles<3> p;
    p.add(Vec<3>{{x_first, 0.5 * l, 0.5 * l}}, kR, 2500.0);
    p.add(Vec<3>{{x_first + 2 * kR - overlap, 0.5 * l, 0.5 * l}}, kR, 2500.0);
    EngineSettings s;
    s.friction = 0.5;
    s.restitution = 0.5;
    s.time_step = 1e-9;
    Engine<3> e(s, box, std::move(p));
    return e.slots().at(0).force_on_first;
  };
  const Vec<3> inside = pair_force(0.4 * l);
  const Vec<3> across = pair_force(l - kR);  // the second grain wraps to x ~ kR
  const auto glass = effective_moduli(Material::glass(), Material::glass());
  const double r_eff = 0.5 * kR, m_eff = 0.5 * sphere_mass(kR, 2500.0);
  const double kn = 4.0 / 3.0 * glass.youngs * std::sqrt(r_eff * overlap);
  const double closing = -edot * (2 * kR - overlap);  // d(delta)/dt of the affine flow
  const double expected = kn * overlap + damping_from_restitution(0.5) * std::sqrt(m_eff * kn) * closing;
  // (positions near L = 1e-3 m carry the 1e-7 m overlap to about 1e-12 relative)
  EXPECT_NEAR(-inside[0] / expected, 1.0, 1e-9);
  EXPECT_NEAR(-across[0] / expected, 1.0, 1e-9);
  EXPECT_GT(closing * damping_from_restitution(0.5) * std::sqrt(m_eff * kn), 1e-3 * kn * overlap);  // damping visible
}

// Evaluating forces without a time step (construction, refresh) must not load the tangential
// springs: only step() advances them, by v_s dt.
TEST(TangentialHistory, OnlyTimeStepsAddSlip) {
  const double l = 40 * kR, overlap = 1e-7;
  PeriodicBox<3> box(Vec<3>{{l, l, l}});
  Particles<3> p;
  p.add(Vec<3>{{0.5 * l, 0.5 * l, 0.5 * l}}, kR, 2500.0);
  p.add(Vec<3>{{0.5 * l + 2 * kR - overlap, 0.5 * l, 0.5 * l}}, kR, 2500.0);
  p.velocity[1] = Vec<3>{{0.0, 1e-3, 0.0}};  // sliding past grain 0 along y
  EngineSettings s;
  s.friction = std::numeric_limits<double>::infinity();
  s.restitution = 1.0;
  s.time_step = 1e-9;
  Engine<3> e(s, box, std::move(p));
  EXPECT_EQ(norm(e.histories().at(0).elastic_force), 0.0) << "construction added slip";
  e.refresh();
  e.refresh();
  EXPECT_EQ(norm(e.histories().at(0).elastic_force), 0.0) << "refresh added slip";
  e.step();
  const double k_t = 8.0 * effective_moduli(Material::glass(), Material::glass()).shear *
                     std::sqrt(0.5 * kR * e.slots().at(0).overlap);
  // one step of relative slip 1e-3 m/s (half-step velocity, barely changed by the contact force)
  EXPECT_NEAR(e.histories().at(0).elastic_force[1] / (k_t * 1e-3 * 1e-9), 1.0, 1e-3);
}

TEST(BackgroundDamping, FreeGrainDecaysExponentially) {
  const double gamma = 2e4, dt = 1e-8;
  PeriodicBox<2> box(Vec<2>{{1e-3, 1e-3}});
  Particles<2> p;
  p.add(Vec<2>{{5e-4, 5e-4}}, kR, 2500.0);
  p.velocity[0] = Vec<2>{{0.3, -0.1}};
  p.angular_velocity[0] = 100.0;
  EngineSettings s;
  s.time_step = dt;
  s.background_damping = gamma;
  Engine<2> e(s, box, std::move(p));
  e.run(5000);
  const double decay = std::exp(-gamma * e.time());
  EXPECT_NEAR(e.particles().velocity[0][0] / (0.3 * decay), 1.0, 1e-4);
  EXPECT_NEAR(e.particles().angular_velocity[0] / (100.0 * decay), 1.0, 1e-4);
}

TEST(PeriodicBox, GrainsAtRestFollowTheAffineFlow) {
  // Zero peculiar velocity and no contacts: positions scale with the box, L(t) = L0 exp(edot t).
  PeriodicBox<3> box(Vec<3>{{1e-3, 2e-3, 1.5e-3}});
  box.set_strain_rate(Vec<3>{{-100.0, 50.0, 0.0}});
  Particles<3> p;
  p.add(Vec<3>{{2e-4, 1.2e-3, 7e-4}}, kR, 2500.0);
  EngineSettings s;
  s.time_step = 1e-7;
  Engine<3> e(s, box, std::move(p));
  e.run(1000);
  const double t = e.time();
  EXPECT_NEAR(e.box().lengths()[0], 1e-3 * std::exp(-100.0 * t), 1e-15);
  EXPECT_NEAR(e.box().lengths()[1], 2e-3 * std::exp(50.0 * t), 1e-15);
  EXPECT_NEAR(e.particles().position[0][0], 2e-4 * std::exp(-100.0 * t), 1e-15);
  EXPECT_NEAR(e.particles().position[0][1], 1.2e-3 * std::exp(50.0 * t), 1e-15);
  EXPECT_NEAR(e.particles().position[0][2], 7e-4, 1e-18);
}

TEST(BlowUp, RunawayOverlapStopsNamingTheStep) {
  GasState<3> gas = random_gas<3>(300, kR, 2500.0, 0.3, 1);
  std::mt19937_64 rng(1);
  randomize_velocities(gas.particles, 1.0, rng);
  EngineSettings s;
  s.time_step = 2e-6;  // far beyond the advisor's 1e-8
  // The advice is the caller's (granjam impact has no --time-step, and the message had told
  // every command to reduce it); without one, it names no option.
  for (const std::string advice : {"give a smaller --time-step", ""}) {
    EngineSettings with = s;
    if (!advice.empty()) with.blow_up_advice = advice;
    Engine<3> e(with, gas.box, gas.particles);
    try {
      e.run(1000);
      FAIL() << "no blow-up detected";
    } catch (const BlowUpError& err) {
      const std::string what = err.what();
      EXPECT_NE(what.find("step"), std::string::npos) << what;
      EXPECT_NE(what.find("time step 2e-06 s"), std::string::npos) << what;
      if (advice.empty())
        EXPECT_EQ(what.find("--"), std::string::npos) << what;
      else
        EXPECT_NE(what.find(advice), std::string::npos) << what;
    }
  }
}

TEST(EngineInput, RejectsBadSettingsNamingThem) {
  GasState<2> gas = random_gas<2>(10, kR, 2500.0, 0.1, 1);
  auto expect = [&](EngineSettings s, const std::string& name) {
    try {
      Engine<2> e(s, gas.box, gas.particles);
      ADD_FAILURE() << "accepted bad " << name;
    } catch (const InputError& err) {
      EXPECT_EQ(err.parameter(), name);
    }
  };
  EngineSettings ok;
  ok.time_step = 1e-9;
  EngineSettings s = ok;
  s.time_step = 0.0;
  expect(s, "--time-step");
  s = ok;
  s.friction = std::nan("");
  expect(s, "--mu");
  s = ok;
  s.restitution = 1.5;
  expect(s, "--restitution");
  s = ok;
  s.material.poisson_ratio = -1.0;
  expect(s, "--poisson");
  s = ok;
  s.skin = -1e-6;
  expect(s, "--skin");
  EXPECT_THROW(random_gas<3>(1, kR, 2500.0, 0.3, 1), InputError);
}

}  // namespace
}  // namespace granjam
