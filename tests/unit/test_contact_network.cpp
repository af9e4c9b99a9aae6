// Tests of the contact network (analysis/contact_network.hpp), against hand-built networks,
// closed forms and a brute-force oracle, never against the code's own earlier output:
//
//   * Rattlers: a chain (all rattle at m = 2), a triangle with a dangling grain, grains with
//     exactly m contacts (kept), a cascade (removing a rattler makes its neighbour one), the
//     force-bearing threshold F_n > eps <F_n> (strict), the default rule (d + 1 at mu = 0, else 2).
//   * Order independence: random networks against a brute-force sweep to a fixed point, with the
//     contacts permuted and the grains relabelled.
//   * Balance: a periodic ring of three grains pressed together (zero net force), an off-axis
//     push (net force sqrt 7 by hand), a tangential force (torques with arms R - delta/2), and a
//     rattler's contact counted on the non-rattler it touches.
//   * Stress: a contact across the periodic boundary with a tangential force, by hand.
//   * Volume fraction; network_from_engine: F_n is the Hertz force of the overlap, F_t is
//     perpendicular to n and within the Coulomb limit, and the network equals the packing file's
//     contacts and the engine's own stress.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "granjam/analysis/contact_network.hpp"
#include "granjam/contact/hertz_mindlin.hpp"
#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/observables.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/setup/random_gas.hpp"
#include "support/dimensions.hpp"

namespace granjam::analysis {
namespace {

using Pairs = std::vector<std::array<std::uint32_t, 2>>;

std::vector<double> unit_forces(const Pairs& pairs) { return std::vector<double>(pairs.size(), 1.0); }

std::vector<std::uint8_t> flags(std::size_t n, std::initializer_list<std::uint32_t> set) {
  std::vector<std::uint8_t> f(n, 0);
  for (auto k : set) f[k] = 1;
  return f;
}

TEST(contact_network_rattlers, chain_rattles_entirely_at_two_and_not_at_one) {
  const Pairs chain = {{0, 1}, {1, 2}};
  const RattlerAnalysis two = remove_rattlers(3, chain, unit_forces(chain), 1e-6, 2);
  EXPECT_EQ(two.rattler, flags(3, {0, 1, 2}));  // the ends go first, then the middle
  EXPECT_EQ(two.rattler_count, 3u);
  EXPECT_EQ(two.backbone_contacts, 0u);
  EXPECT_EQ(two.z, 0.0);
  EXPECT_EQ(two.rattler_fraction, 1.0);
  EXPECT_EQ(two.mean_normal_force, 0.0);

  const RattlerAnalysis one = remove_rattlers(3, chain, unit_forces(chain), 1e-6, 1);
  EXPECT_EQ(one.rattler_count, 0u);
  EXPECT_EQ(one.contacts, (std::vector<int>{1, 2, 1}));
  EXPECT_DOUBLE_EQ(one.z, 4.0 / 3.0);
}

TEST(contact_network_rattlers, triangle_keeps_and_dangling_grain_goes) {
  const Pairs pairs = {{0, 1}, {1, 2}, {0, 2}, {0, 3}};
  const std::vector<double> fn = {1.0, 2.0, 3.0, 10.0};
  const RattlerAnalysis r = remove_rattlers(4, pairs, fn, 1e-6, 2);
  EXPECT_EQ(r.rattler, flags(4, {3}));
  EXPECT_EQ(r.contacts, (std::vector<int>{2, 2, 2, 0}));
  EXPECT_EQ(r.in_backbone, flags(4, {0, 1, 2}));
  EXPECT_EQ(r.force_bearing, flags(4, {0, 1, 2, 3}));
  EXPECT_EQ(r.backbone_contacts, 3u);
  EXPECT_DOUBLE_EQ(r.z, 2.0);  // 2 * 3 contacts / 3 grains
  EXPECT_DOUBLE_EQ(r.rattler_fraction, 0.25);
  EXPECT_DOUBLE_EQ(r.mean_normal_force, 2.0);         // over the backbone only
  EXPECT_DOUBLE_EQ(r.force_threshold, 1e-6 * 4.0);    // eps <F_n> over every contact
}

TEST(contact_network_rattlers, grains_with_exactly_m_contacts_stay) {
  // K4: every grain has exactly 3 contacts; grain 4 touches 0 and 1 only.
  const Pairs pairs = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}, {0, 4}, {1, 4}};
  const RattlerAnalysis r = remove_rattlers(5, pairs, unit_forces(pairs), 1e-6, 3);
  EXPECT_EQ(r.rattler, flags(5, {4}));
  EXPECT_EQ(r.contacts, (std::vector<int>{3, 3, 3, 3, 0}));
  EXPECT_DOUBLE_EQ(r.z, 3.0);
}

TEST(contact_network_rattlers, removal_cascades_to_the_neighbour) {
  // Triangle 0-1-2 with the chain 2-3-4: grain 3 starts with 2 contacts (enough for m = 2) and
  // becomes a rattler once grain 4 is removed.
  const Pairs pairs = {{0, 1}, {1, 2}, {0, 2}, {2, 3}, {3, 4}};
  const RattlerAnalysis r = remove_rattlers(5, pairs, unit_forces(pairs), 1e-6, 2);
  EXPECT_EQ(r.rattler, flags(5, {3, 4}));
  EXPECT_EQ(r.contacts, (std::vector<int>{2, 2, 2, 0, 0}));
  EXPECT_DOUBLE_EQ(r.z, 2.0);
  EXPECT_DOUBLE_EQ(r.rattler_fraction, 0.4);
}

TEST(contact_network_rattlers, force_bearing_threshold_is_strict_and_relative_to_the_mean) {
  // Triangle with one weak contact: <F_n> = (1 + 1 + 1e-9) / 3.
  const Pairs pairs = {{0, 1}, {1, 2}, {0, 2}};
  const RattlerAnalysis weak = remove_rattlers(3, pairs, {1e-9, 1.0, 1.0}, 1e-6, 2);
  EXPECT_EQ(weak.force_bearing, flags(3, {1, 2}));
  EXPECT_EQ(weak.rattler_count, 3u);  // 0 and 1 keep one contact each, then 2 has none
  EXPECT_DOUBLE_EQ(weak.force_threshold, 1e-6 * (2.0 + 1e-9) / 3.0);
  // F_n equal to the threshold does not bear force; eps = 0 still excludes F_n = 0.
  const RattlerAnalysis equal = remove_rattlers(3, pairs, {0.5, 1.0, 1.5}, 0.5, 1);
  EXPECT_EQ(equal.force_bearing, flags(3, {1, 2}));
  const RattlerAnalysis zero = remove_rattlers(3, pairs, {0.0, 1.0, 1.0}, 0.0, 1);
  EXPECT_EQ(zero.force_bearing, flags(3, {1, 2}));
}

TEST(contact_network_rattlers, empty_network_and_bad_arguments) {
  const RattlerAnalysis none = remove_rattlers(4, {}, {}, 1e-6, 2);
  EXPECT_EQ(none.rattler_count, 4u);
  EXPECT_EQ(none.z, 0.0);
  EXPECT_EQ(none.force_threshold, 0.0);
  const RattlerAnalysis no_grains = remove_rattlers(0, {}, {}, 1e-6, 2);
  EXPECT_EQ(no_grains.rattler_fraction, 0.0);
  const RattlerAnalysis zero_rule = remove_rattlers(2, {}, {}, 1e-6, 0);
  EXPECT_EQ(zero_rule.rattler_count, 0u);
  EXPECT_THROW(remove_rattlers(2, {{0, 2}}, {1.0}, 1e-6, 2), std::invalid_argument);
  EXPECT_THROW(remove_rattlers(2, {{1, 1}}, {1.0}, 1e-6, 2), std::invalid_argument);
  EXPECT_THROW(remove_rattlers(2, {{0, 1}}, {}, 1e-6, 2), std::invalid_argument);
  EXPECT_THROW(remove_rattlers(2, {{0, 1}}, {1.0}, -1.0, 2), std::invalid_argument);
  EXPECT_THROW(remove_rattlers(2, {{0, 1}}, {1.0}, 1e-6, -1), std::invalid_argument);
}

TEST(contact_network_rattlers, default_rule) {
  EXPECT_EQ(default_rattler_min_contacts(3, 0.0), 4);
  EXPECT_EQ(default_rattler_min_contacts(2, 0.0), 3);
  EXPECT_EQ(default_rattler_min_contacts(3, 0.3), 2);
  EXPECT_EQ(default_rattler_min_contacts(2, INFINITY), 2);
  EXPECT_EQ(default_rattler_min_contacts(3, 1e-3), 2);
}

// Oracle: sweep over all grains, drop every grain with fewer than m force-bearing contacts to
// kept grains, until a sweep drops nothing.
std::vector<std::uint8_t> brute_force_rattlers(std::size_t n, const Pairs& pairs, const std::vector<double>& fn,
                                               double threshold, int m) {
  std::vector<std::uint8_t> rattler(n, 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t g = 0; g < n; ++g) {
      if (rattler[g]) continue;
      int count = 0;
      for (std::size_t c = 0; c < pairs.size(); ++c) {
        if (!(fn[c] > threshold)) continue;
        const auto [i, j] = pairs[c];
        if ((i == g && !rattler[j]) || (j == g && !rattler[i])) ++count;
      }
      if (count < m) {
        rattler[g] = 1;
        changed = true;
      }
    }
  }
  return rattler;
}

TEST(contact_network_rattlers, random_networks_match_the_oracle_in_any_order) {
  std::mt19937_64 rng(42);
  const std::size_t n = 150;
  for (int trial = 0; trial < 6; ++trial) {
    // Random contacts, mean degree about 4, some with tiny forces.
    Pairs pairs;
    std::vector<double> fn;
    std::uniform_int_distribution<std::uint32_t> grain(0, n - 1);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (std::size_t c = 0; c < 2 * n; ++c) {
      std::uint32_t i = grain(rng), j = grain(rng);
      if (i == j) continue;
      pairs.push_back({std::min(i, j), std::max(i, j)});
      fn.push_back(unit(rng) < 0.1 ? 1e-12 : unit(rng));
    }
    for (int m : {1, 2, 3, 4}) {
      const RattlerAnalysis r = remove_rattlers(n, pairs, fn, 1e-6, m);
      EXPECT_EQ(r.rattler, brute_force_rattlers(n, pairs, fn, r.force_threshold, m)) << "m " << m;
      std::size_t kept = 0;
      for (auto x : r.rattler) kept += x ? 0 : 1;
      for (std::size_t g = 0; g < n; ++g)
        if (!r.rattler[g]) {
          EXPECT_GE(r.contacts[g], m);
        }
      EXPECT_DOUBLE_EQ(r.z, kept ? 2.0 * r.backbone_contacts / kept : 0.0);

      // Permute the contacts and relabel the grains: the same grains rattle.
      std::vector<std::size_t> order(pairs.size());
      std::iota(order.begin(), order.end(), 0);
      std::shuffle(order.begin(), order.end(), rng);
      std::vector<std::uint32_t> label(n);
      std::iota(label.begin(), label.end(), 0u);
      std::shuffle(label.begin(), label.end(), rng);
      Pairs p2;
      std::vector<double> f2;
      for (std::size_t k : order) {
        p2.push_back({label[pairs[k][1]], label[pairs[k][0]]});  // also swapped within the pair
        f2.push_back(fn[k]);
      }
      const RattlerAnalysis r2 = remove_rattlers(n, p2, f2, 1e-6, m);
      for (std::size_t g = 0; g < n; ++g) {
        EXPECT_EQ(r2.rattler[label[g]], r.rattler[g]);
        EXPECT_EQ(r2.contacts[label[g]], r.contacts[g]);
      }
      for (std::size_t k = 0; k < order.size(); ++k) EXPECT_EQ(r2.in_backbone[k], r.in_backbone[order[k]]);
      EXPECT_EQ(r2.backbone_contacts, r.backbone_contacts);
      EXPECT_DOUBLE_EQ(r2.z, r.z);
    }
  }
}

// A network in a D-dimensional periodic box of side 10 (20 along x) with no tangential forces.
template <int D>
ContactNetwork<D> empty_network() {
  ContactNetwork<D> net;
  Vec<D> lengths;
  for (int k = 0; k < D; ++k) lengths[k] = 10.0;
  lengths[0] = 20.0;
  net.box = PeriodicBox<D>(lengths);
  return net;
}

template <int D>
Vec<D> at(double x, double y) {
  Vec<D> v;
  v[0] = x;
  v[1] = y;
  if constexpr (D == 3) v[2] = 5.0;
  return v;
}

template <int D>
void add_grain(ContactNetwork<D>& net, const Vec<D>& x, double r) {
  net.position.push_back(x);
  net.radius.push_back(r);
}

template <int D>
void add_contact(ContactNetwork<D>& net, std::uint32_t i, std::uint32_t j, double fn, Vec<D> ft = Vec<D>{}) {
  net.pairs.push_back({i, j});
  net.normal_force.push_back(fn);
  net.tangential_force.push_back(ft);
  net.sliding.push_back(0);
}

template <typename T>
class contact_network_balance : public ::testing::Test {};
TYPED_TEST_SUITE(contact_network_balance, testing_support::Dimensions, testing_support::DimensionName);

TYPED_TEST(contact_network_balance, ring_pressed_together_is_balanced) {
  constexpr int D = TypeParam::value;
  // Three grains of radius 1 on a periodic ring along x (L = 3 a, a = 1.9): each is pressed
  // from both sides, the third contact across the boundary.
  ContactNetwork<D> net = empty_network<D>();
  Vec<D> lengths = net.box.lengths();
  lengths[0] = 3 * 1.9;
  net.box = PeriodicBox<D>(lengths);
  for (int k = 0; k < 3; ++k) add_grain(net, at<D>(0.3 + 1.9 * k, 5.0), 1.0);
  add_contact(net, 0, 1, 2.0);
  add_contact(net, 1, 2, 2.0);
  add_contact(net, 0, 2, 2.0);
  const RattlerAnalysis r = remove_rattlers(3, net.pairs, net.normal_force, 1e-6, 2);
  ASSERT_EQ(r.rattler_count, 0u);
  const BalanceResiduals b = balance_residuals(net, r);
  EXPECT_NEAR(b.force, 0.0, 1e-14);
  EXPECT_EQ(b.torque, 0.0);
}

TYPED_TEST(contact_network_balance, off_axis_push_leaves_the_known_imbalance) {
  constexpr int D = TypeParam::value;
  // Grain 0 pushed by grain 1 along +x (F_n = 2) and by grain 2 at 60 degrees (F_n = 1): the
  // net force on 0 is -(2 + 1/2, sqrt(3)/2), of magnitude sqrt(7); grains 1 and 2 feel 2 and 1.
  ContactNetwork<D> net = empty_network<D>();
  add_grain(net, at<D>(5.0, 5.0), 1.0);
  add_grain(net, at<D>(6.9, 5.0), 1.0);
  add_grain(net, at<D>(5.0 + 1.9 * 0.5, 5.0 + 1.9 * std::sqrt(3.0) / 2), 1.0);
  add_contact(net, 0, 1, 2.0);
  add_contact(net, 0, 2, 1.0);
  const RattlerAnalysis r = remove_rattlers(3, net.pairs, net.normal_force, 1e-6, 1);
  EXPECT_DOUBLE_EQ(r.mean_normal_force, 1.5);
  const BalanceResiduals b = balance_residuals(net, r);
  EXPECT_NEAR(b.force, std::sqrt(7.0) / 1.5, 1e-14);
  EXPECT_EQ(b.torque, 0.0);
}

TYPED_TEST(contact_network_balance, torques_use_arms_r_minus_half_overlap_and_rattler_contacts_count) {
  constexpr int D = TypeParam::value;
  // Grain 0 (R = 1) and grain 1 (R = 0.5) at distance 1.3: delta = 0.2, arms 0.9 and 0.4;
  // F_n = 1, F_t on 0 = 0.5 e_y, so both torques are arm * 0.5 e_z. Grain 2 (R = 1) touches 0
  // from below with F_n = 0.2, under the threshold eps <F_n> = 0.5 * 0.6: it is a rattler, but
  // its push (0, 0.2) still acts on grain 0: net (-1, 0.7), |.| = sqrt(1.49).
  ContactNetwork<D> net = empty_network<D>();
  add_grain(net, at<D>(5.0, 5.0), 1.0);
  add_grain(net, at<D>(6.3, 5.0), 0.5);
  add_grain(net, at<D>(5.0, 3.1), 1.0);
  Vec<D> ft{};
  ft[1] = 0.5;
  add_contact(net, 0, 1, 1.0, ft);
  add_contact(net, 0, 2, 0.2);
  const RattlerAnalysis r = remove_rattlers(3, net.pairs, net.normal_force, 0.5, 1);
  ASSERT_EQ(r.rattler, flags(3, {2}));
  EXPECT_DOUBLE_EQ(r.mean_normal_force, 1.0);
  const BalanceResiduals b = balance_residuals(net, r);
  EXPECT_NEAR(b.force, std::sqrt(1.49), 1e-14);
  // <R> over the non-rattlers = 0.75; the larger torque is 0.9 * 0.5.
  EXPECT_NEAR(b.torque, 0.45 / 0.75, 1e-14);
}

TYPED_TEST(contact_network_balance, stress_of_a_contact_across_the_boundary) {
  constexpr int D = TypeParam::value;
  // Grain 0 at x = 0.4, grain 1 at x = L - 0.5: the branch vector is r = (-0.9, 0) through the
  // boundary, n = (-1, 0). F_n = 3, F_t on 0 = 2 e_y: the force on 1 is F_n n - F_t = (-3, -2).
  // sigma_ab = r_a f_b / V: sigma_xx = 2.7 / V, sigma_xy = 1.8 / V, the rest 0.
  ContactNetwork<D> net = empty_network<D>();
  const double length = net.box.lengths()[0];
  add_grain(net, at<D>(0.4, 5.0), 0.5);
  add_grain(net, at<D>(length - 0.5, 5.0), 0.5);
  Vec<D> ft{};
  ft[1] = 2.0;
  add_contact(net, 0, 1, 3.0, ft);
  const double volume = net.box.volume();
  const Tensor<D> s = contact_stress(net);
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) {
      const double expected = (a == 0 && b == 0) ? 2.7 / volume : (a == 0 && b == 1) ? 1.8 / volume : 0.0;
      EXPECT_NEAR(s[a][b], expected, 1e-13 / volume) << a << b;
    }
  EXPECT_NEAR(trace_over_dim<D>(s), 2.7 / (D * volume), 1e-13 / volume);
}

TYPED_TEST(contact_network_balance, volume_fraction_of_two_grains) {
  constexpr int D = TypeParam::value;
  ContactNetwork<D> net = empty_network<D>();
  add_grain(net, at<D>(1.0, 1.0), 1.0);
  add_grain(net, at<D>(5.0, 5.0), 2.0);
  const double grains = D == 3 ? 4.0 / 3.0 * M_PI * (1.0 + 8.0) : M_PI * (1.0 + 4.0);
  EXPECT_DOUBLE_EQ(volume_fraction(net), grains / (D == 3 ? 2000.0 : 200.0));
}

template <typename T>
class contact_network_engine : public ::testing::Test {};
TYPED_TEST_SUITE(contact_network_engine, testing_support::Dimensions, testing_support::DimensionName);

TYPED_TEST(contact_network_engine, two_grains_at_rest_carry_the_hertz_force) {
  constexpr int D = TypeParam::value;
  const double radius = 50e-6, overlap = 1e-6;
  Vec<D> lengths;
  for (int k = 0; k < D; ++k) lengths[k] = 20 * radius;
  Particles<D> grains;
  Vec<D> x0, x1;
  for (int k = 0; k < D; ++k) x0[k] = x1[k] = 10 * radius;
  x0[0] = 0.5 * radius;  // the pair touches across the boundary
  x1[0] = 20 * radius - (1.5 * radius - overlap);
  grains.add(x0, radius, 2500.0);
  grains.add(x1, radius, 2500.0);
  EngineSettings s;
  s.friction = 0.3;
  s.time_step = 1e-9;
  Engine<D> e(s, PeriodicBox<D>(lengths), grains);
  const ContactNetwork<D> net = network_from_engine(e);
  ASSERT_EQ(net.contact_count(), 1u);
  const Material glass = Material::glass();
  const double youngs_eff = effective_moduli(glass, glass).youngs;
  EXPECT_NEAR(net.normal_force[0], hertz_normal_force(youngs_eff, 0.5 * radius, overlap), 1e-9 * net.normal_force[0]);
  EXPECT_NEAR(norm(net.tangential_force[0]), 0.0, 1e-12 * net.normal_force[0]);
  EXPECT_EQ(net.grain_count(), 2u);
}

TYPED_TEST(contact_network_engine, compressed_gas_matches_the_file_contacts_and_the_stress) {
  constexpr int D = TypeParam::value;
  const double radius = 50e-6;
  GasState<D> gas = random_gas<D>(400, radius, 2500.0, D == 3 ? 0.35 : 0.5, 5);
  std::mt19937_64 rng(5);
  randomize_velocities(gas.particles, 0.5, rng);
  gas.box.set_isotropic_strain_rate(-1e4);
  EngineSettings s;
  s.friction = 0.3;
  s.time_step = advise_time_step(Material::glass(), radius, 2.0, 0.0).time_step;
  Engine<D> e(s, gas.box, std::move(gas.particles));
  e.run(D == 3 ? 1500 : 3000);
  const ContactNetwork<D> net = network_from_engine(e);
  ASSERT_GT(net.contact_count(), 100u);
  std::size_t sliding = 0;
  for (std::size_t c = 0; c < net.contact_count(); ++c) {
    const auto [i, j] = net.pairs[c];
    const Vec<D> r = e.box().minimum_image(net.position[j] - net.position[i]);
    EXPECT_LT(norm(r), net.radius[i] + net.radius[j]);  // touching
    const double scale = net.normal_force[c] + norm(net.tangential_force[c]);
    EXPECT_NEAR(dot(net.tangential_force[c], r * (1.0 / norm(r))), 0.0, 1e-12 * scale);
    EXPECT_LE(norm(net.tangential_force[c]), 0.3 * net.normal_force[c] * (1 + 1e-12) + 1e-300);
    sliding += net.sliding[c];
  }
  EXPECT_GT(sliding, 0u);

  // The packing file's contacts (a separate code path: stable-id rows, i < j, sorted) are the
  // same contacts: compare them as sets keyed by the stable ids.
  const io::PackingContacts<D> file = io::contacts_from_engine(e);
  ASSERT_EQ(file.size(), net.contact_count());
  const std::vector<std::size_t> by_id = e.particles().id_order();
  struct Key {
    std::uint32_t a, b;
    double fn;
    Vec<D> ft;
  };
  std::vector<Key> from_net, from_file;
  for (std::size_t c = 0; c < net.contact_count(); ++c) {
    std::uint32_t a = e.particles().id[net.pairs[c][0]], b = e.particles().id[net.pairs[c][1]];
    Vec<D> ft = net.tangential_force[c];
    if (a > b) {
      std::swap(a, b);
      ft = -ft;
    }
    from_net.push_back({a, b, net.normal_force[c], ft});
  }
  for (std::size_t c = 0; c < file.size(); ++c)
    from_file.push_back({e.particles().id[by_id[file.pairs[c][0]]], e.particles().id[by_id[file.pairs[c][1]]],
                         file.normal_force[c], file.tangential_force[c]});
  auto less = [](const Key& x, const Key& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; };
  std::sort(from_net.begin(), from_net.end(), less);
  std::sort(from_file.begin(), from_file.end(), less);
  for (std::size_t c = 0; c < from_net.size(); ++c) {
    EXPECT_EQ(from_net[c].a, from_file[c].a);
    EXPECT_EQ(from_net[c].b, from_file[c].b);
    EXPECT_EQ(from_net[c].fn, from_file[c].fn);
    for (int k = 0; k < D; ++k) EXPECT_EQ(from_net[c].ft[k], from_file[c].ft[k]);
  }

  // The engine's stress sums force_on_first directly; the network rebuilds it from F_n and F_t.
  const Tensor<D> engine_stress = stress(e).contact;
  const Tensor<D> network_stress = contact_stress(net);
  const double p = std::fabs(stress(e).contact_pressure());
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) EXPECT_NEAR(network_stress[a][b], engine_stress[a][b], 1e-12 * p);
  EXPECT_NEAR(volume_fraction(net), volume_fraction(e.particles(), e.box()), 1e-14);

  // network_from_packing keeps the file's arrays as they are.
  io::Packing<D> packing{e.box(), e.particles(), file, {}};
  const ContactNetwork<D> from_packing = network_from_packing(packing);
  EXPECT_EQ(from_packing.pairs, file.pairs);
  EXPECT_EQ(from_packing.normal_force, file.normal_force);
  EXPECT_EQ(from_packing.sliding, file.sliding);
  EXPECT_EQ(from_packing.radius, e.particles().radius);
}

}  // namespace
}  // namespace granjam::analysis
