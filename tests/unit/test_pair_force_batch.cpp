// The batched, vectorised grain–grain loop (dynamics/pair_force_batch.hpp) against the scalar
// contact law (contact/hertz_mindlin.hpp, itself tested against closed forms in
// test_contact_law.cpp), pair by pair: random pairs that touch and that do not, loaded springs,
// spins large enough to leave the twist series' range, every friction regime, 2D and 3D, block
// boundaries and padding. The two must agree to the last bit (-ffp-contract=off, sqrt and
// division correctly rounded in both).
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "granjam/contact/contact_kinematics.hpp"
#include "granjam/contact/hertz_mindlin.hpp"
#include "granjam/dynamics/pair_force_batch.hpp"
#include "granjam/material/material.hpp"

namespace granjam {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (a == 0.0 && b == 0.0); }

template <int D>
Angular<D> random_spin(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  if constexpr (D == 3) return Vec<3>{{u(rng), u(rng), u(rng)}};
  else return u(rng);
}

/// Grains and listed pairs of a test, and the loop's inputs pointing at them.
template <int D>
struct PairSystem {
  std::vector<Vec<D>> x, v;
  std::vector<Angular<D>> w;
  std::vector<double> radius, mass;
  std::vector<int> first, second;

  PairForceInputs<D> inputs(const PeriodicBox<D>& box, double mu, double alpha, double dt) const {
    PairForceInputs<D> in;
    in.position = x.data();
    in.velocity = v.data();
    in.angular_velocity = w.data();
    in.radius = radius.data();
    in.mass = mass.data();
    in.first = first.data();
    in.second = second.data();
    in.box = box;
    in.law = ContactLawParams::make(effective_moduli(Material::glass(), Material::glass()), alpha, mu);
    in.history_dt = dt;
    in.overlap_limit = 0.1;
    return in;
  }
  ContactArrays<D> zero_contacts() const {
    ContactArrays<D> c;
    c.assign_zero(first.size());
    c.set_pair_constants(first.data(), second.data(), radius.data(), mass.data());
    return c;
  }
};

/// `split`, if given, shares the blocks between the threads of the loop (util/balanced_split.hpp).
/// `equal_grains`: every grain of radius 50 um, so the pairs share one R* and m* row
/// (ContactArrays::uniform_pair_constants); otherwise radii from 35 to 65 um.
template <int D>
void batch_equals_scalar_law(double mu, std::size_t pairs, BalancedSplit* split = nullptr, bool equal_grains = false) {
  std::mt19937_64 rng(20261212 + D + pairs);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double box_length = 1e-3;
  const PeriodicBox<D> box = [&] {
    Vec<D> l;
    for (int k = 0; k < D; ++k) l[k] = box_length;
    PeriodicBox<D> b(l);
    Vec<D> rate;
    for (int k = 0; k < D; ++k) rate[k] = -50.0;  // a compressing box: affine image velocities
    b.set_strain_rate(rate);
    return b;
  }();
  // Two grains per pair, pair s = (2s, 2s+1), placed across the periodic boundary half the time.
  const std::size_t n = 2 * pairs;
  PairSystem<D> sys;
  sys.x.resize(n);
  sys.v.resize(n);
  sys.w.resize(n);
  sys.radius.resize(n);
  sys.mass.resize(n);
  sys.first.resize(pairs);
  sys.second.resize(pairs);
  auto& [x, v, w, radius, mass, first, second] = sys;
  for (std::size_t s = 0; s < pairs; ++s) {
    const int i = static_cast<int>(2 * s), j = i + 1;
    first[s] = i;
    second[s] = j;
    radius[i] = equal_grains ? 50e-6 : 50e-6 * (0.7 + 0.6 * unit(rng));
    radius[j] = equal_grains ? 50e-6 : 50e-6 * (0.7 + 0.6 * unit(rng));
    mass[i] = sphere_mass(radius[i], 2500.0);
    mass[j] = sphere_mass(radius[j], 2500.0);
    Vec<D> dir;
    double norm2 = 0.0;
    for (int k = 0; k < D; ++k) norm2 += (dir[k] = unit(rng) - 0.5) * dir[k];
    dir *= 1.0 / std::sqrt(norm2);
    // Overlaps from -2 % (open) to +2 % of the reach.
    const double dist = (radius[i] + radius[j]) * (1.0 + 0.02 * (2.0 * unit(rng) - 1.0));
    for (int k = 0; k < D; ++k) x[i][k] = (s % 2 == 0 ? 0.5 : 0.999) * box_length;
    x[j] = box.wrap(x[i] + dist * dir);
    for (int k = 0; k < D; ++k) {
      v[i][k] = 0.1 * (unit(rng) - 0.5);
      v[j][k] = 0.1 * (unit(rng) - 0.5);
    }
    // Most spins keep the twist angle in the series' range; one pair in 16 spins fast enough
    // (|omega dt| ~ 0.1, where the series is off by 1e-10) to need the libm path.
    const double spin = s % 16 == 5 ? 4e7 : 2e2;
    w[i] = random_spin<D>(rng, spin);
    w[j] = random_spin<D>(rng, spin);
  }
  const double dt = 5e-9;
  PairForceInputs<D> in = sys.inputs(box, mu, 0.3, dt);
  in.split = split;
  ContactArrays<D> c = sys.zero_contacts();
  EXPECT_EQ(c.uniform_pair_constants, equal_grains);
  // Loaded springs on two thirds of the pairs (a third of them beyond the Coulomb cap).
  std::vector<TangentialHistory<D>> before(pairs);
  for (std::size_t s = 0; s < pairs; ++s) {
    if (s % 3 == 2) continue;
    Vec<D> f;
    for (int k = 0; k < D; ++k) f[k] = 1e-3 * (unit(rng) - 0.5);
    before[s].elastic_force = f;
    before[s].contact_radius = 1e-6 * (0.5 + unit(rng));
    c.set_history(s, before[s]);
  }
  ASSERT_FALSE(evaluate_pair_forces<D>(in, c));

  std::size_t touching = 0, sliding = 0;
  for (std::size_t s = 0; s < pairs; ++s) {
    const int i = first[s], j = second[s];
    const Vec<D> r = box.minimum_image(x[j] - x[i]);
    const double reach = radius[i] + radius[j];
    if (!(dot(r, r) < reach * reach)) {
      EXPECT_EQ(c.overlap[s], 0.0) << s;
      EXPECT_EQ(c.normal_force_of(s), 0.0) << s;
      EXPECT_FALSE(c.sliding_of(s)) << s;  // +0, not -0
      EXPECT_EQ(c.history(s).contact_radius, 0.0) << s;
      for (int k = 0; k < D; ++k) EXPECT_EQ(c.force_on_first(s)[k], 0.0) << s;
      continue;
    }
    ++touching;
    PairArms arms;
    const ContactKinematics<D> k = pair_contact_kinematics<D>(
        r, box.affine_velocity(r), GrainView<D>{v[i], w[i], radius[i], mass[i]}, GrainView<D>{v[j], w[j], radius[j], mass[j]},
        arms);
    TangentialHistory<D> h = before[s];
    const ContactForce<D> f = hertz_mindlin_contact(in.law, k, dt, h);
    sliding += f.sliding ? 1 : 0;
    const Vec<D> expected_force = f.tangential_force - f.normal_force * k.normal;
    EXPECT_TRUE(same_bits(c.normal_force_of(s), f.normal_force)) << s << ": " << c.normal_force_of(s) << " vs " << f.normal_force;
    EXPECT_TRUE(same_bits(c.overlap[s], k.overlap)) << s;
    EXPECT_EQ(c.sliding_of(s), f.sliding) << s;
    for (int a = 0; a < D; ++a) {
      EXPECT_TRUE(same_bits(c.force_on_first(s)[a], expected_force[a])) << s << " component " << a;
      EXPECT_TRUE(same_bits(c.history(s).elastic_force[a], h.elastic_force[a])) << s << " component " << a;
    }
    EXPECT_TRUE(same_bits(c.history(s).contact_radius, h.contact_radius)) << s;
    const Angular<D> torque_direction = cross(k.normal, f.tangential_force);
    if constexpr (D == 3) {
      for (int a = 0; a < 3; ++a) {
        EXPECT_TRUE(same_bits(c.normal_cross_tangential_of(s)[a], torque_direction[a])) << s;
      }
    } else {
      EXPECT_TRUE(same_bits(c.normal_cross_tangential_of(s), torque_direction)) << s;
    }
  }
  // A large sample covers what it should: open and touching pairs, and sliding ones.
  if (pairs >= 500) {
    EXPECT_GT(touching, pairs / 4);
    EXPECT_LT(touching, pairs);
    if (std::isfinite(mu) && mu > 0.0) {
      EXPECT_GT(sliding, 0u);
    }
  }
}

TEST(PairForceBatch, MatchesTheScalarLawBitForBit3D) {
  for (double mu : {0.0, 0.3, std::numeric_limits<double>::infinity()}) batch_equals_scalar_law<3>(mu, 1000);
}
TEST(PairForceBatch, MatchesTheScalarLawBitForBit2D) {
  for (double mu : {0.0, 0.3, std::numeric_limits<double>::infinity()}) batch_equals_scalar_law<2>(mu, 1000);
}
TEST(PairForceBatch, PartialBlocksAndPadding) {
  for (std::size_t pairs : {1u, 7u, 9u, 127u, 129u}) {
    batch_equals_scalar_law<3>(0.3, pairs);
    batch_equals_scalar_law<2>(0.3, pairs);
  }
}

// Equal grains: every block reads the one row of R* and m*, with the scalar law's bits, in full
// and partial blocks.
TEST(PairForceBatch, EqualGrainsShareOneRowOfPairConstants) {
  for (std::size_t pairs : {7u, 129u, 1000u}) {
    for (double mu : {0.0, 0.3, std::numeric_limits<double>::infinity()}) {
      batch_equals_scalar_law<3>(mu, pairs, nullptr, true);
      batch_equals_scalar_law<2>(mu, pairs, nullptr, true);
    }
  }
}

// The blocks a thread takes do not change a bit: unequal shares on 2 and 3 threads, every lane
// still equal to the scalar law.
TEST(PairForceBatch, AnySplitBetweenThreadsGivesTheSameBits) {
#ifdef _OPENMP
  const int threads_before = omp_get_max_threads();
  for (const std::vector<double>& shares : std::vector<std::vector<double>>{{0.9, 0.1}, {0.02, 0.98}, {0.5, 0.2, 0.3}}) {
    omp_set_num_threads(static_cast<int>(shares.size()));
    BalancedSplit split;
    split.set_shares(shares);
    batch_equals_scalar_law<3>(0.3, 2000, &split);
    split.set_shares(shares);
    batch_equals_scalar_law<2>(0.3, 2000, &split);
  }
  omp_set_num_threads(threads_before);
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

TEST(PairForceBatch, ReportsARunawayOverlap) {
  const double r = 50e-6;
  PairSystem<3> sys;
  sys.x = {Vec<3>{{1e-4, 1e-4, 1e-4}}, Vec<3>{{1e-4 + 1.85 * r, 1e-4, 1e-4}}};  // overlap 0.15 R
  sys.v.resize(2);
  sys.w.resize(2);
  sys.radius = {r, r};
  sys.mass = {sphere_mass(r, 2500.0), sphere_mass(r, 2500.0)};
  sys.first = {0};
  sys.second = {1};
  PairForceInputs<3> in = sys.inputs(PeriodicBox<3>(Vec<3>{{1e-3, 1e-3, 1e-3}}), 0.3, 0.0, 0.0);
  ContactArrays<3> c = sys.zero_contacts();
  EXPECT_TRUE(evaluate_pair_forces<3>(in, c));
  in.overlap_limit = 0.2;
  EXPECT_FALSE(evaluate_pair_forces<3>(in, c));
  sys.x[1][0] = NAN;
  EXPECT_TRUE(evaluate_pair_forces<3>(in, c));
}

}  // namespace
}  // namespace granjam
