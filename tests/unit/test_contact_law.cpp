// Unit tests of the Hertz–Mindlin–Coulomb contact law (contact/hertz_mindlin.hpp), each against
// a closed form or an invariant: F = dU/d(delta), the Mindlin stiffness, the Coulomb cap, the
// unloading rescale, the energy of load–unload cycles, and frame indifference.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "granjam/contact/contact_kinematics.hpp"
#include "granjam/contact/hertz_mindlin.hpp"
#include "granjam/material/material.hpp"

namespace granjam {
namespace {

constexpr double kRadius = 50e-6;
const EffectiveModuli kGlass = effective_moduli(Material::glass(), Material::glass());
const double kRadiusEff = 0.5 * kRadius;
const double kMassEff = 0.5 * sphere_mass(kRadius, 2500.0);

ContactLawParams law(double mu, double alpha = 0.0) { return ContactLawParams::make(kGlass, alpha, mu); }

template <int D>
ContactKinematics<D> contact(double overlap, const Vec<D>& relative_velocity) {
  ContactKinematics<D> k;
  k.normal[0] = 1.0;
  k.overlap = overlap;
  k.radius_eff = kRadiusEff;
  k.mass_eff = kMassEff;
  k.relative_velocity = relative_velocity;
  return k;
}

Vec<3> slip(double vy, double vz = 0.0) { return Vec<3>{{0.0, vy, vz}}; }

TEST(HertzNormal, ForceIsTheDerivativeOfTheElasticEnergy) {
  for (double overlap : {1e-9, 1e-8, 3e-7, 2e-6}) {
    const double h = overlap * 1e-5;
    const double dudd = (hertz_normal_energy(kGlass.youngs, kRadiusEff, overlap + h) -
                         hertz_normal_energy(kGlass.youngs, kRadiusEff, overlap - h)) /
                        (2 * h);
    TangentialHistory<3> history;
    const auto f = hertz_mindlin_contact(law(0.0), contact<3>(overlap, Vec<3>{}), 1e-9, history);
    EXPECT_NEAR(f.normal_force / dudd, 1.0, 1e-8) << "overlap " << overlap;
    // and the closed form (4/3) E* sqrt(R*) delta^(3/2), written out independently
    EXPECT_NEAR(f.normal_force, 4.0 / 3.0 * kGlass.youngs * std::sqrt(kRadiusEff) * std::pow(overlap, 1.5),
                1e-12 * f.normal_force);
  }
}

TEST(HertzNormal, DampingNeverMakesTheForceAttractive) {
  TangentialHistory<3> history;
  // Separating fast (v_n > 0 along n from i to j) with strong damping: clamped at zero.
  const auto f = hertz_mindlin_contact(law(0.5, 2.0), contact<3>(1e-7, Vec<3>{{50.0, 0.0, 0.0}}), 1e-9, history);
  EXPECT_EQ(f.normal_force, 0.0);
  EXPECT_EQ(norm(f.tangential_force), 0.0);
  // Approaching: damping adds to the elastic force.
  TangentialHistory<3> h2;
  const auto g = hertz_mindlin_contact(law(0.5, 2.0), contact<3>(1e-7, Vec<3>{{-1.0, 0.0, 0.0}}), 1e-9, h2);
  EXPECT_GT(g.normal_force, hertz_normal_force(kGlass.youngs, kRadiusEff, 1e-7));
}

TEST(MindlinTangential, FrictionlessContactsCarryNoTangentialForce) {
  TangentialHistory<3> history;
  for (int step = 0; step < 100; ++step) {
    const auto f = hertz_mindlin_contact(law(0.0, 1.0), contact<3>(1e-7, slip(0.3, -0.2)), 1e-8, history);
    EXPECT_EQ(norm(f.tangential_force), 0.0);
    EXPECT_FALSE(f.sliding);
  }
  EXPECT_EQ(norm(history.elastic_force), 0.0);
}

TEST(MindlinTangential, StiffnessIsEightGStarSqrtRDelta) {
  const double overlap = 2e-7, dt = 1e-9, v = 1e-3;
  TangentialHistory<3> history;
  double displacement = 0.0;
  ContactForce<3> f;
  for (int step = 0; step < 10; ++step) {
    f = hertz_mindlin_contact(law(INFINITY), contact<3>(overlap, slip(v)), dt, history);
    displacement += v * dt;
  }
  const double k_t = 8.0 * kGlass.shear * std::sqrt(kRadiusEff * overlap);
  EXPECT_NEAR(f.tangential_force[1], k_t * displacement, 1e-12 * k_t * displacement);
  EXPECT_EQ(f.tangential_force[0], 0.0);
}

TEST(MindlinTangential, InfiniteFrictionNeverSlides) {
  TangentialHistory<3> history;
  for (int step = 0; step < 2000; ++step) {
    const auto f = hertz_mindlin_contact(law(INFINITY, 0.5), contact<3>(1e-8, slip(1.0)), 1e-8, history);
    EXPECT_FALSE(f.sliding);
  }
  // After a slip of 2e-5 m the spring force is far beyond any finite multiple of F_n.
  const double fn = hertz_normal_force(kGlass.youngs, kRadiusEff, 1e-8);
  EXPECT_GT(norm(history.elastic_force), 100.0 * fn);
}

TEST(MindlinTangential, CoulombCapBoundsTheTotalForce) {
  const double mu = 0.3, overlap = 1e-7, dt = 1e-8;
  TangentialHistory<3> history;
  ContactForce<3> f;
  for (int step = 0; step < 500; ++step) {
    f = hertz_mindlin_contact(law(mu, 0.4), contact<3>(overlap, slip(0.5, 0.1)), dt, history);
    EXPECT_LE(norm(f.tangential_force), mu * f.normal_force * (1 + 1e-14));
    // the spring carries at most the cap, along the same direction as the force
    EXPECT_LE(norm(history.elastic_force), norm(f.tangential_force) * (1 + 1e-14));
  }
  ASSERT_TRUE(f.sliding);
  EXPECT_NEAR(norm(f.tangential_force), mu * f.normal_force, 1e-12 * f.normal_force);
  EXPECT_NEAR(dot(history.elastic_force, f.tangential_force),
              norm(history.elastic_force) * norm(f.tangential_force), 1e-12 * mu * mu * f.normal_force * f.normal_force);
}

TEST(MindlinTangential, SlidingResetsTheSpringToTheCap) {
  // Undamped: after sliding the spring sits at the cap, so a small reversal lowers the force by
  // k_t dxi at once (no memory of the slip beyond the cap).
  const double mu = 0.3, overlap = 1e-7, dt = 1e-8;
  TangentialHistory<3> history;
  ContactForce<3> f;
  for (int step = 0; step < 500; ++step) f = hertz_mindlin_contact(law(mu), contact<3>(overlap, slip(0.5, 0.1)), dt, history);
  ASSERT_TRUE(f.sliding);
  const double fn = f.normal_force;
  EXPECT_NEAR(norm(history.elastic_force), mu * fn, 1e-12 * mu * fn);
  const Vec<3> before = f.tangential_force;
  const Vec<3> back = slip(-0.5e-3, -0.1e-3);
  const auto g = hertz_mindlin_contact(law(mu), contact<3>(overlap, back), dt, history);
  const double k_t = 8.0 * kGlass.shear * std::sqrt(kRadiusEff * overlap);
  const Vec<3> expected = before + (k_t * dt) * back;
  EXPECT_FALSE(g.sliding);
  EXPECT_NEAR(norm(g.tangential_force - expected), 0.0, 1e-12 * mu * fn);
}

TEST(MindlinTangential, UnloadingRescalesTheSpringAndLoadingKeepsIt) {
  const double dt = 1e-9;
  TangentialHistory<3> history;
  for (int step = 0; step < 20; ++step)
    hertz_mindlin_contact(law(INFINITY), contact<3>(4e-7, slip(1e-3)), dt, history);
  const double f0 = norm(history.elastic_force);
  // Unload to a quarter of the overlap: k_t halves, so does the force.
  auto f = hertz_mindlin_contact(law(INFINITY), contact<3>(1e-7, Vec<3>{}), dt, history);
  EXPECT_NEAR(norm(f.tangential_force), 0.5 * f0, 1e-12 * f0);
  // Reload: the force stays (incremental loading).
  f = hertz_mindlin_contact(law(INFINITY), contact<3>(9e-7, Vec<3>{}), dt, history);
  EXPECT_NEAR(norm(f.tangential_force), 0.5 * f0, 1e-12 * f0);
}

// Drives one contact kinematically through a path of (overlap, tangential displacement) with a
// fixed normal e_x and returns the work done on the contact, F_n d(delta) + F_t . d(xi)
// (trapezoidal rule), for 3D.
struct Driver {
  ContactLawParams params;
  double dt = 1e-9;
  TangentialHistory<3> history{};
  double overlap = 0.0;
  Vec<3> xi{};
  double fn = 0.0;
  Vec<3> ft{};
  double work = 0.0;
  double work_scale = 0.0;  // sum of |dW|

  void move_to(double new_overlap, const Vec<3>& new_xi, int steps) {
    const double d0 = overlap;
    const Vec<3> x0 = xi;
    for (int s = 1; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      const double d = d0 + t * (new_overlap - d0);
      const Vec<3> x = x0 + t * (new_xi - x0);
      const double dd = d - overlap;
      const Vec<3> dx = x - xi;
      double fn_new = 0.0;
      Vec<3> ft_new{};
      if (d > 0.0) {
        // relative velocity of j w.r.t. i: -d(delta)/dt along n plus the tangential rate
        const Vec<3> v = Vec<3>{{-dd / dt, 0.0, 0.0}} + dx * (1.0 / dt);
        const auto f = hertz_mindlin_contact(params, contact<3>(d, v), dt, history);
        fn_new = f.normal_force;
        ft_new = f.tangential_force;
      } else {
        history = TangentialHistory<3>{};
      }
      const double dw = 0.5 * (fn + fn_new) * dd + 0.5 * dot(ft + ft_new, dx);
      work += dw;
      work_scale += std::fabs(dw);
      fn = fn_new;
      ft = ft_new;
      overlap = d;
      xi = x;
    }
  }
};

TEST(MindlinTangential, LoadUnloadCycleDissipatesWhatTheRescaleRuleSays) {
  // Load normally to delta1, shear by xi1 (sticking), unload normally to delta1/4 holding xi,
  // shear back until the force vanishes, unload. With F ~ k_t on unloading the cycle keeps
  // W = F1^2 / (2 k1) (1 - k2/k1) with k2/k1 = 1/2; a rule that kept F would return more than it
  // took (W = F1^2/(2 k1) (1 - k1/k2) < 0).
  const double d1 = 4e-7;
  const double k1 = 8.0 * kGlass.shear * std::sqrt(kRadiusEff * d1);
  const double xi1 = 2e-9;
  Driver drv{law(INFINITY)};
  drv.move_to(d1, Vec<3>{}, 4000);
  drv.move_to(d1, slip(xi1), 4000);
  const double f1 = norm(drv.ft);
  EXPECT_NEAR(f1, k1 * xi1, 1e-9 * f1);
  drv.move_to(d1 / 4, slip(xi1), 4000);
  drv.move_to(d1 / 4, Vec<3>{}, 4000);  // F goes from F1/2 to 0 over the same xi1 at k1/2
  EXPECT_NEAR(norm(drv.ft), 0.0, 1e-9 * f1);
  drv.move_to(0.0, Vec<3>{}, 4000);
  const double expected = f1 * f1 / (2.0 * k1) * 0.5;
  EXPECT_NEAR(drv.work / expected, 1.0, 1e-3);
}

TEST(MindlinTangential, RandomLoadUnloadCyclesNeverCreateEnergy) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double mu : {0.1, 0.5, std::numeric_limits<double>::infinity()}) {
    for (int trial = 0; trial < 20; ++trial) {
      Driver drv{law(mu)};
      for (int leg = 0; leg < 12; ++leg) {
        const double d = 1e-7 * (0.05 + u(rng));
        const Vec<3> x = slip(4e-9 * (u(rng) - 0.5), 4e-9 * (u(rng) - 0.5));
        drv.move_to(d, x, 400);
      }
      drv.move_to(0.0, drv.xi, 400);
      EXPECT_GE(drv.work, -1e-6 * drv.work_scale) << "mu " << mu << " trial " << trial;
    }
  }
}

// Rigid rotation of a loaded pair: F_n is unchanged and F_t turns with the pair, including a
// spin about the normal (no spurious twist).
template <int D>
void rotate_rigidly(const Angular<D>& spin, double angle, int steps) {
  const double r = kRadius, overlap = 2e-7, preload_dt = 1e-7;
  const double m = sphere_mass(r, 2500.0);
  Vec<D> n0{};
  n0[0] = 1.0;
  const Vec<D> sep = (2 * r - overlap) * n0;
  TangentialHistory<D> history;
  // Preload the spring with a slip along e_1 (and e_2 in 3D).
  Vec<D> vslip{};
  vslip[1] = 1e-3;
  if constexpr (D == 3) vslip[2] = -0.5e-3;
  PairArms arms;
  auto evaluate = [&](const Vec<D>& rel, const Vec<D>& vi, const Vec<D>& vj, const Angular<D>& w, double dt) {
    const auto k = pair_contact_kinematics<D>(rel, Vec<D>{}, GrainView<D>{vi, w, r, m}, GrainView<D>{vj, w, r, m}, arms);
    return hertz_mindlin_contact(law(INFINITY), k, dt, history);
  };
  ContactForce<D> f0;
  for (int s = 0; s < 5; ++s) f0 = evaluate(sep, Vec<D>{}, vslip, Angular<D>{}, preload_dt);
  // Rotation by `phi` about the spin axis, applied to a vector.
  auto rotate = [&](const Vec<D>& a, double phi) {
    if constexpr (D == 2) {
      return Vec<2>{{std::cos(phi) * a[0] - std::sin(phi) * a[1], std::sin(phi) * a[0] + std::cos(phi) * a[1]}};
    } else {
      const Vec<3> e = spin * (1.0 / norm(spin));
      return a * std::cos(phi) + cross(e, a) * std::sin(phi) + e * (dot(e, a) * (1 - std::cos(phi)));
    }
  };
  double omega;
  if constexpr (D == 2) omega = spin;
  else omega = norm(spin);
  const double phi_step = angle / steps;
  const double step_dt = phi_step / std::fabs(omega);  // the spin turns the pair by phi_step per step
  ContactForce<D> f;
  for (int s = 1; s <= steps; ++s) {
    const Vec<D> rel = rotate(sep, s * phi_step * (omega > 0 ? 1 : -1));
    // rigid velocities about the pair's centre: v = Omega x (x - c)
    const Vec<D> vi = cross(spin, -0.5 * rel), vj = cross(spin, 0.5 * rel);
    f = evaluate(rel, vi, vj, spin, step_dt);
  }
  const Vec<D> expected = rotate(f0.tangential_force, angle * (omega > 0 ? 1 : -1));
  EXPECT_NEAR(f.normal_force, f0.normal_force, 1e-12 * f0.normal_force);
  EXPECT_LT(norm(f.tangential_force - expected), 2e-3 * norm(f0.tangential_force));
  EXPECT_NEAR(norm(f.tangential_force), norm(f0.tangential_force), 1e-9 * norm(f0.tangential_force));
}

TEST(MindlinTangential, ObjectiveUnderRigidRotation2D) { rotate_rigidly<2>(2.0e4, M_PI / 2, 2000); }

TEST(MindlinTangential, ObjectiveUnderRigidRotationAboutTheNormal3D) {
  rotate_rigidly<3>(Vec<3>{{2.0e4, 0.0, 0.0}}, M_PI / 2, 2000);
}

TEST(MindlinTangential, ObjectiveUnderRigidRotationAboutAnOddAxis3D) {
  rotate_rigidly<3>(Vec<3>{{1.2e4, -0.7e4, 1.6e4}}, 2.0, 4000);
}

}  // namespace
}  // namespace granjam
