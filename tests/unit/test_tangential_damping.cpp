// The tangential constants of the contact law against docs/models.md, written out here:
//
//   effective moduli (Johnson 1985; "Contact geometry"):
//     grain-grain  1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j,  1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j
//     grain-wall   E* = E/(1 - nu^2),  G* = G/(2 - nu)
//   (M1) F_n = (4/3) E* sqrt(R*) delta^(3/2), so dF_n/d(delta) = 2 E* a with a = sqrt(R* delta)
//   (M2) gamma_n = alpha sqrt(m* k_n), k_n = (4/3) E* a
//   (M4) k_t = 8 G* a
//   (M6) F_e <- F_e + k_t v_s dt;  F_t = F_e + gamma_t v_s,  gamma_t = alpha sqrt(m* k_t)
//        (= gamma_n sqrt(k_t / k_n)); --tangential-damping-factor f sets gamma_t = f gamma_n.
//
// For glass (G = 29 GPa, nu = 0.2, E = 2 G (1 + nu) = 69.6 GPa): grain-grain E* = 36.25 GPa and
// G* = 29/3.6 GPa = 8.0556 GPa; grain-wall E* = 72.5 GPa and G* = 16.111 GPa. The Mindlin ratio
// k_t / (dF_n/d delta) = 4 G*/E* is 2 (1 - nu)/(2 - nu) for equal grains of one material and for a
// grain on a rigid wall alike: 8/9 for glass.
//
// Engine checks use the force evaluation of the constructor: no time has passed (history_dt = 0),
// so a contact with tangential slip v_s and no normal motion carries exactly F_t = gamma_t v_s.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/dimensions.hpp"

#include "granjam/contact/hertz_mindlin.hpp"
#include "granjam/dynamics/engine.hpp"

namespace granjam {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// Glass, from its documented constants.
constexpr double kG = 29e9, kNu = 0.2, kRho = 2500.0;
constexpr double kE = 2.0 * kG * (1.0 + kNu);                             // 69.6 GPa
constexpr double kPairE = 1.0 / (2.0 * (1.0 - kNu * kNu) / kE);          // 36.25 GPa
constexpr double kPairG = 1.0 / (2.0 * (2.0 - kNu) / kG);                // 8.0556 GPa
constexpr double kWallE = kE / (1.0 - kNu * kNu);                         // 72.5 GPa
constexpr double kWallG = kG / (2.0 - kNu);                               // 16.111 GPa
constexpr double kMindlinRatio = 2.0 * (1.0 - kNu) / (2.0 - kNu);         // 8/9

double sphere_mass_of(double r) { return 4.0 / 3.0 * kPi * r * r * r * kRho; }

TEST(effective_moduli, glass_pair_and_wall_constants_have_the_documented_values) {
  EXPECT_NEAR(kPairE, 36.25e9, 1e3);
  EXPECT_NEAR(kPairG, 8.0556e9, 1e5);
  EXPECT_NEAR(kWallG, 16.111e9, 1e6);
  const Material glass = Material::glass();
  EXPECT_NEAR(glass.youngs_modulus / kE, 1.0, 1e-15);
  const EffectiveModuli pair = effective_moduli(glass, glass);
  EXPECT_NEAR(pair.youngs / kPairE, 1.0, 1e-14);
  EXPECT_NEAR(pair.shear / kPairG, 1.0, 1e-14);
  const EffectiveModuli wall = effective_moduli_with_rigid_wall(glass);
  EXPECT_NEAR(wall.youngs / kWallE, 1.0, 1e-14);
  EXPECT_NEAR(wall.shear / kWallG, 1.0, 1e-14);
}

TEST(effective_moduli, two_materials_follow_the_sums_of_compliances) {
  // Steel-like (E = 210 GPa, nu = 0.3) on glass: the sums written out term by term.
  const Material steel{210e9, 0.3, 7800.0};
  const Material glass = Material::glass();
  const double g_steel = 210e9 / (2.0 * 1.3);
  const double inv_e = (1.0 - 0.09) / 210e9 + (1.0 - 0.04) / kE;
  const double inv_g = (2.0 - 0.3) / g_steel + (2.0 - 0.2) / kG;
  const EffectiveModuli m = effective_moduli(steel, glass);
  EXPECT_NEAR(m.youngs * inv_e, 1.0, 1e-14);
  EXPECT_NEAR(m.shear * inv_g, 1.0, 1e-14);
  const EffectiveModuli swapped = effective_moduli(glass, steel);
  EXPECT_NEAR(swapped.shear * inv_g, 1.0, 1e-14);
}

/// A contact along x with overlap delta, tangential slip v along y and no normal motion.
ContactKinematics<3> sheared_contact(double overlap, double radius_eff, double mass_eff, double v) {
  ContactKinematics<3> k;
  k.normal[0] = 1.0;
  k.overlap = overlap;
  k.radius_eff = radius_eff;
  k.mass_eff = mass_eff;
  k.relative_velocity[1] = v;
  return k;
}

/// k_t / (dF_n/d delta) measured with the law: k_t from one undamped step of slip from a fresh
/// spring (F_t = k_t v dt at mu = inf), dF_n/d delta by a central difference of the normal force.
double measured_mindlin_ratio(ContactLawParams law, double radius_eff, double mass_eff) {
  law.damping_alpha = 0.0;
  const double overlap = 2e-7, dt = 1e-9, v = 1e-2, h = 1e-5 * overlap;
  TangentialHistory<3> fresh;
  const double kt = hertz_mindlin_contact(law, sheared_contact(overlap, radius_eff, mass_eff, v), dt, fresh)
                        .tangential_force[1] / (v * dt);
  auto fn = [&](double d) {
    TangentialHistory<3> none;
    return hertz_mindlin_contact(law, sheared_contact(d, radius_eff, mass_eff, 0.0), dt, none).normal_force;
  };
  const double dfn = (fn(overlap + h) - fn(overlap - h)) / (2.0 * h);
  return kt / dfn;
}

TEST(mindlin_stiffness, ratio_to_the_normal_tangent_stiffness_is_2_1_minus_nu_over_2_minus_nu) {
  const double r = 50e-6, m = sphere_mass_of(r);
  EngineSettings s;
  s.time_step = 1e-9;
  s.friction = kInf;
  Particles<3> one;
  one.add(Vec<3>{{1e-4, 1e-4, 1e-4}}, r, kRho);
  const Engine<3> e(s, PeriodicBox<3>(Vec<3>{{1e-3, 1e-3, 1e-3}}), std::move(one));
  EXPECT_NEAR(measured_mindlin_ratio(e.pair_law(), 0.5 * r, 0.5 * m), kMindlinRatio, 1e-8);
  EXPECT_NEAR(measured_mindlin_ratio(e.wall_law(), r, m), kMindlinRatio, 1e-8);
}

TEST(tangential_damping, one_step_at_infinite_friction_is_the_spring_increment_plus_the_damping) {
  const double r = 50e-6, alpha = 0.8, overlap = 1e-7, dt = 1e-9, v = 0.01;
  const double r_eff = 0.5 * r, m_eff = 0.5 * sphere_mass_of(r), a = std::sqrt(r_eff * overlap);
  const ContactLawParams law =
      ContactLawParams::make(effective_moduli(Material::glass(), Material::glass()), alpha, kInf);
  TangentialHistory<3> h;
  const ContactForce<3> f = hertz_mindlin_contact(law, sheared_contact(overlap, r_eff, m_eff, v), dt, h);
  const double kn = 4.0 / 3.0 * kPairE * a, kt = 8.0 * kPairG * a;
  const double gamma_t = alpha * std::sqrt(m_eff * kt);
  EXPECT_NEAR(f.normal_force / (kn * overlap), 1.0, 1e-13);
  EXPECT_NEAR(f.tangential_force[1] / (kt * dt * v + gamma_t * v), 1.0, 1e-12);
  EXPECT_EQ(f.tangential_force[0], 0.0);
  EXPECT_EQ(f.tangential_force[2], 0.0);
  EXPECT_FALSE(f.sliding);
  // The spring keeps the increment alone, not the damping part.
  EXPECT_NEAR(h.elastic_force[1] / (kt * dt * v), 1.0, 1e-12);
  // The damping part is a visible share of the force here, so a wrong coefficient shows.
  EXPECT_GT(gamma_t * v, 0.5 * kt * dt * v);
}

template <typename Dim>
class tangential_damping_engine : public ::testing::Test {};
TYPED_TEST_SUITE(tangential_damping_engine, testing_support::Dimensions, testing_support::DimensionName);

constexpr double kRadius = 50e-6, kOverlap = 2e-7, kSlip = 0.02, kAlpha = 0.7;

EngineSettings damped_settings(std::optional<double> tangential_factor) {
  EngineSettings s;
  s.friction = kInf;
  s.damping_coefficient = kAlpha;
  s.tangential_damping_factor = tangential_factor;
  s.time_step = 1e-9;
  return s;
}

/// Tangential force on grain 0 of two equal grains touching along x with overlap kOverlap, grain 1
/// sliding past along y at kSlip, as the engine's constructor evaluates it.
template <int D>
Vec<D> pair_tangential_force(std::optional<double> tangential_factor, double& normal_force) {
  Vec<D> lengths;
  for (int k = 0; k < D; ++k) lengths[k] = 20.0 * kRadius;
  Vec<D> x0, x1;
  for (int k = 0; k < D; ++k) x0[k] = x1[k] = 10.0 * kRadius;
  x1[0] += 2.0 * kRadius - kOverlap;
  Particles<D> p;
  p.add(x0, kRadius, kRho);
  p.add(x1, kRadius, kRho);
  p.velocity[1][1] = kSlip;
  const Engine<D> e(damped_settings(tangential_factor), PeriodicBox<D>(lengths), std::move(p));
  EXPECT_GE(e.contacts().count, 1u);
  EXPECT_NEAR(e.contacts().overlap[0] / kOverlap, 1.0, 1e-9);
  EXPECT_EQ(e.particles().id[e.neighbors().first(0)], 0u);
  normal_force = e.contacts().normal_force_of(0);
  return slot_tangential_force(e, 0);
}

/// Tangential force on one grain resting on a wall (y = 0 below it) with overlap kOverlap and
/// sliding along x at kSlip.
template <int D>
Vec<D> wall_tangential_force(std::optional<double> tangential_factor, double& normal_force) {
  Vec<D> lengths, x;
  for (int k = 0; k < D; ++k) {
    lengths[k] = 20.0 * kRadius;
    x[k] = 10.0 * kRadius;
  }
  x[1] = kRadius - kOverlap;
  Particles<D> p;
  p.add(x, kRadius, kRho);
  p.velocity[0][0] = kSlip;
  const Engine<D> e(damped_settings(tangential_factor), PeriodicBox<D>(lengths), std::move(p),
                    {Wall{1, 0.0, 1}});
  const WallContact<D>& c = e.wall_contact(0, 0);
  EXPECT_NEAR(c.overlap / kOverlap, 1.0, 1e-9);
  normal_force = c.normal_force;
  Vec<D> ft = c.force;
  ft[1] = 0.0;  // the normal part is along y
  return ft;
}

TYPED_TEST(tangential_damping_engine, pair_damping_is_alpha_sqrt_m_k_t) {
  constexpr int D = TypeParam::value;
  const double m_eff = 0.5 * sphere_mass_of(kRadius), a = std::sqrt(0.5 * kRadius * kOverlap);
  const double kn = 4.0 / 3.0 * kPairE * a, kt = 8.0 * kPairG * a;
  double fn = 0.0;
  const Vec<D> ft = pair_tangential_force<D>(std::nullopt, fn);
  EXPECT_NEAR(fn / (kn * kOverlap), 1.0, 1e-9);
  // On grain 0: along the slip of grain 1 relative to it, +y.
  EXPECT_NEAR(ft[1] / (kAlpha * std::sqrt(m_eff * kt) * kSlip), 1.0, 1e-9);
  EXPECT_NEAR(ft[0], 0.0, 1e-9 * std::fabs(ft[1]));

  // --tangential-damping-factor f: gamma_t = f gamma_n; 0 turns the tangential damping off.
  const Vec<D> ft_factor = pair_tangential_force<D>(0.35, fn);
  EXPECT_NEAR(ft_factor[1] / (0.35 * kAlpha * std::sqrt(m_eff * kn) * kSlip), 1.0, 1e-9);
  const Vec<D> ft_off = pair_tangential_force<D>(0.0, fn);
  EXPECT_NEAR(norm(ft_off), 0.0, 1e-12 * std::fabs(ft[1]));
}

TYPED_TEST(tangential_damping_engine, wall_damping_uses_the_wall_moduli) {
  constexpr int D = TypeParam::value;
  const double m = sphere_mass_of(kRadius), a = std::sqrt(kRadius * kOverlap);
  const double kn = 4.0 / 3.0 * kWallE * a, kt = 8.0 * kWallG * a;
  double fn = 0.0;
  const Vec<D> ft = wall_tangential_force<D>(std::nullopt, fn);
  EXPECT_NEAR(fn / (kn * kOverlap), 1.0, 1e-9);
  // The grain slides along +x over the resting wall: the force on it points along -x.
  EXPECT_NEAR(-ft[0] / (kAlpha * std::sqrt(m * kt) * kSlip), 1.0, 1e-9);

  const Vec<D> ft_factor = wall_tangential_force<D>(0.35, fn);
  EXPECT_NEAR(-ft_factor[0] / (0.35 * kAlpha * std::sqrt(m * kn) * kSlip), 1.0, 1e-9);
  const Vec<D> ft_off = wall_tangential_force<D>(0.0, fn);
  EXPECT_NEAR(norm(ft_off), 0.0, 1e-12 * std::fabs(ft[0]));
}

}  // namespace
}  // namespace granjam
