// Tests of the Verlet neighbour list (neighbor/verlet_list.hpp).
//
// The property under test is geometric completeness: a pair (i, j) of grains can only exert a
// force on each other if it is listed, so
//   * right after a build, the listed pairs must be exactly the pairs whose minimum-image
//     distance is below the cutoff 2 R_max + skin (the brute-force oracle all_pairs_within), on
//     both build paths (cell list for N >= 64 with >= 3 cells per axis, all pairs otherwise);
//   * while the engine runs in a deforming periodic box, every pair that touches
//     (|r_ij| < R_i + R_j) must be among the listed slots: the rebuild criterion has to account
//     for both the peculiar displacements and the affine shrinking of the box.
#include <gtest/gtest.h>

#include "support/dimensions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/observables.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/neighbor/verlet_list.hpp"
#include "granjam/setup/box_capacity.hpp"
#include "granjam/setup/random_gas.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {
namespace {

using Pairs = std::vector<std::pair<int, int>>;

constexpr double kRadius = kDefaultRadius;  // R_max of every cloud below [m]

/// Positions and radii handed to VerletList::build directly (no engine).
template <int D>
struct Cloud {
  PeriodicBox<D> box;
  std::vector<Vec<D>> position;
  std::vector<double> radius;
};

/// n grains, radii uniform in [r_min_fraction R, R] (grain 0 gets exactly R, so R_max is known),
/// positions uniform in a box of the given lengths. Overlaps are allowed: the list is pure geometry.
template <int D>
Cloud<D> make_cloud_in_box(std::size_t n, double r_min_fraction, const Vec<D>& lengths, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Cloud<D> c{PeriodicBox<D>(lengths), {}, {}};
  for (std::size_t i = 0; i < n; ++i) {
    c.radius.push_back(i == 0 ? kRadius : kRadius * (r_min_fraction + (1.0 - r_min_fraction) * uniform01(rng)));
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = uniform01(rng) * lengths[k];
    c.position.push_back(x);
  }
  return c;
}

/// Same, with the box sized for a volume fraction phi of the mean grain and shaped by `aspect`.
template <int D>
Cloud<D> make_cloud(std::size_t n, double r_min_fraction, double phi, const std::array<double, 3>& aspect,
                    std::uint64_t seed) {
  const double r_mean = 0.5 * (1.0 + r_min_fraction) * kRadius;
  double aspect_product = 1.0;
  for (int k = 0; k < D; ++k) aspect_product *= aspect[k];
  const double scale = std::pow(static_cast<double>(n) * grain_volume<D>(r_mean) / (phi * aspect_product), 1.0 / D);
  Vec<D> lengths;
  for (int k = 0; k < D; ++k) lengths[k] = aspect[k] * scale;
  return make_cloud_in_box<D>(n, r_min_fraction, lengths, seed);
}

template <int D>
Vec<D> uniform_lengths(double l) {
  Vec<D> v;
  for (int k = 0; k < D; ++k) v[k] = l;
  return v;
}

template <int D>
Pairs listed_pairs(const VerletList<D>& list) {
  Pairs p;
  for (std::size_t s = 0; s < list.pair_count(); ++s) p.emplace_back(list.first(s), list.second(s));
  return p;
}

std::string describe(const Pairs& pairs, std::size_t limit = 8) {
  std::ostringstream os;
  for (std::size_t k = 0; k < pairs.size() && k < limit; ++k) os << " (" << pairs[k].first << "," << pairs[k].second << ")";
  if (pairs.size() > limit) os << " ... (" << pairs.size() << " in all)";
  return os.str();
}

/// Whether the documented precondition of the cell-list path holds for this cloud.
template <int D>
bool takes_cell_path(const Cloud<D>& c, double cutoff) {
  bool cells = true;
  for (int k = 0; k < D; ++k) cells = cells && static_cast<int>(c.box.lengths()[k] / cutoff) >= 3;
  return cells && c.position.size() >= 64;
}

/// Builds the list and checks it against the brute-force oracle, plus the layout the engine
/// relies on: i < j in every slot, slots sorted by (i, j) without duplicates, rows contiguous,
/// and each slot incident to exactly its two grains, in increasing slot order.
template <int D>
VerletList<D> build_and_check(const Cloud<D>& c, double skin) {
  VerletList<D> list;
  list.build(c.position, c.radius, c.box, skin);
  const double r_max = *std::max_element(c.radius.begin(), c.radius.end());
  EXPECT_EQ(list.cutoff(), 2.0 * r_max + skin);
  EXPECT_EQ(list.particle_count(), c.position.size());

  const Pairs listed = listed_pairs(list);
  for (const auto& [i, j] : listed) EXPECT_LT(i, j);
  EXPECT_TRUE(std::adjacent_find(listed.begin(), listed.end(), [](const auto& a, const auto& b) { return !(a < b); }) ==
              listed.end())
      << "slots are not strictly sorted by (i, j)";

  Pairs oracle = all_pairs_within(c.position, c.box, list.cutoff());
  std::sort(oracle.begin(), oracle.end());
  Pairs sorted_listed = listed;
  std::sort(sorted_listed.begin(), sorted_listed.end());
  Pairs missing, extra;
  std::set_difference(oracle.begin(), oracle.end(), sorted_listed.begin(), sorted_listed.end(), std::back_inserter(missing));
  std::set_difference(sorted_listed.begin(), sorted_listed.end(), oracle.begin(), oracle.end(), std::back_inserter(extra));
  EXPECT_TRUE(missing.empty()) << "pairs within the cutoff but not listed:" << describe(missing);
  EXPECT_TRUE(extra.empty()) << "listed pairs beyond the cutoff:" << describe(extra);
  EXPECT_EQ(list.pair_count(), oracle.size());

  const std::size_t n = c.position.size();
  EXPECT_EQ(list.row_begin(0), 0u);
  EXPECT_EQ(list.row_begin(n), list.pair_count());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t s = list.row_begin(i); s < list.row_begin(i + 1); ++s) EXPECT_EQ(list.first(s), static_cast<int>(i));

  // Every slot once as a row entry of its first grain (above) and once in the second-slot list of
  // its second grain, in increasing order and before that grain's own row (the gather's order).
  std::vector<int> seen_first(list.pair_count(), 0), seen_second(list.pair_count(), 0);
  for (std::size_t p = 0; p < n; ++p) {
    for (std::size_t s = list.row_begin(p); s < list.row_begin(p + 1); ++s) ++seen_first[s];
    std::int64_t previous_slot = -1;
    for (std::size_t q = list.seconds_begin(p); q < list.seconds_end(p); ++q) {
      const std::size_t s = list.second_slot(q);
      if (s >= list.pair_count()) {
        ADD_FAILURE() << "grain " << p << " lists slot " << s << " beyond the " << list.pair_count() << " slots";
        return list;
      }
      EXPECT_GT(static_cast<std::int64_t>(s), previous_slot) << "second slots of grain " << p << " not in increasing order";
      EXPECT_LT(s, list.row_begin(p)) << "a second slot of grain " << p << " after its own row";
      previous_slot = static_cast<std::int64_t>(s);
      EXPECT_EQ(list.second(s), static_cast<int>(p));
      ++seen_second[s];
    }
  }
  for (std::size_t s = 0; s < list.pair_count(); ++s) {
    EXPECT_EQ(seen_first[s], 1) << "slot " << s;
    EXPECT_EQ(seen_second[s], 1) << "slot " << s;
  }
  return list;
}

bool contains(const Pairs& pairs, int i, int j) {
  return std::find(pairs.begin(), pairs.end(), std::make_pair(i, j)) != pairs.end();
}

template <typename T>
class NeighborListTest : public ::testing::Test {};

using testing_support::DimensionName;
using testing_support::Dimensions;
TYPED_TEST_SUITE(NeighborListTest, Dimensions, DimensionName);

// Cell-list path (N >= 64, >= 3 cells per axis): the listed pairs are exactly the pairs within
// 2 R_max + skin, for polydisperse random clouds, dense and dilute (cells wider than the cutoff),
// cubic and anisotropic boxes, small and large skins.
TYPED_TEST(NeighborListTest, CellPathMatchesBruteForce) {
  constexpr int D = TypeParam::value;
  struct Case {
    std::size_t n;
    double phi, r_min_fraction, skin_over_r;
    std::array<double, 3> aspect;
  };
  const Case cases[] = {
      {500, 0.30, 0.5, 0.2, {1.0, 1.0, 1.0}},
      {2000, 0.50, 0.3, 0.2, {1.0, 1.7, 0.8}},  // dense, anisotropic box, strong polydispersity
      {1000, 0.02, 1.0, 0.2, {1.0, 1.0, 1.0}},  // dilute: cells set by (V/N)^(1/D), wider than the cutoff
      {800, 0.20, 0.6, 1.0, {2.0, 1.0, 1.3}},   // large skin
  };
  std::uint64_t seed = 100;
  for (const Case& k : cases)
    for (int rep = 0; rep < 2; ++rep) {
      SCOPED_TRACE(::testing::Message() << "n=" << k.n << " phi=" << k.phi << " seed=" << seed);
      const Cloud<D> c = make_cloud<D>(k.n, k.r_min_fraction, k.phi, k.aspect, seed++);
      const double skin = k.skin_over_r * kRadius;
      ASSERT_TRUE(takes_cell_path(c, 2.0 * kRadius + skin));
      const VerletList<D> list = build_and_check(c, skin);
      EXPECT_GT(list.pair_count(), k.n / 40) << "too few pairs for a meaningful comparison";
    }
}

// Exactly three cells per axis, where the +-1 stencil covers every cell, and grains sitting on
// the box faces (x = 0, x just below L) and on cell boundaries.
TYPED_TEST(NeighborListTest, CellPathWithThreeCellsAndEdgeCoordinates) {
  constexpr int D = TypeParam::value;
  const double skin = 0.2 * kRadius;
  const double cutoff = 2.0 * kRadius + skin;
  Cloud<D> c = make_cloud_in_box<D>(D == 3 ? 200 : 100, 0.5, uniform_lengths<D>(3.01 * cutoff), 7);
  ASSERT_TRUE(takes_cell_path(c, cutoff));
  const double l = c.box.lengths()[0];
  const double special[] = {0.0, std::nextafter(l, 0.0), l / 3.0, 2.0 * l / 3.0, 0.5 * cutoff, l - 0.5 * cutoff};
  std::size_t g = 1;
  for (double a : special)
    for (double b : special) {
      c.position[g][0] = a;
      c.position[g][1] = b;
      ++g;
    }
  build_and_check(c, skin);

  // A larger cloud whose grains all sit on a coarse lattice that includes the faces.
  Cloud<D> lattice = make_cloud<D>(1000, 0.5, 0.3, {1.0, 1.0, 1.0}, 8);
  for (std::size_t i = 0; i < lattice.position.size(); ++i)
    for (int k = 0; k < D; ++k) {
      const double lk = lattice.box.lengths()[k];
      lattice.position[i][k] = std::min(std::floor(lattice.position[i][k] / lk * 12.0) / 12.0 * lk, std::nextafter(lk, 0.0));
    }
  ASSERT_TRUE(takes_cell_path(lattice, cutoff));
  build_and_check(lattice, skin);
}

// All-pairs path: small N (< 64), and N >= 64 in a box with fewer than three cells on an axis.
TYPED_TEST(NeighborListTest, AllPairsPathMatchesBruteForce) {
  constexpr int D = TypeParam::value;
  const double skin = 0.2 * kRadius;
  const double cutoff = 2.0 * kRadius + skin;
  struct Case {
    std::size_t n;
    double length_0, length_rest;  // in cutoffs
  };
  const Case cases[] = {{2, 2.1, 2.1}, {5, 2.5, 3.5}, {20, 4.0, 4.0}, {63, 10.0, 10.0}, {64, 2.9, 10.0}, {300, 2.5, 2.5}};
  std::uint64_t seed = 200;
  for (const Case& k : cases)
    for (int rep = 0; rep < 3; ++rep) {
      SCOPED_TRACE(::testing::Message() << "n=" << k.n << " seed=" << seed);
      Vec<D> lengths = uniform_lengths<D>(k.length_rest * cutoff);
      lengths[0] = k.length_0 * cutoff;
      const Cloud<D> c = make_cloud_in_box<D>(k.n, 0.5, lengths, seed++);
      ASSERT_FALSE(takes_cell_path(c, cutoff));
      build_and_check(c, skin);
    }
}

// A box not longer than twice the cutoff would let a pair interact through two images at once;
// the build refuses it.
TYPED_TEST(NeighborListTest, RejectsBoxShorterThanTwiceTheCutoff) {
  constexpr int D = TypeParam::value;
  const double skin = 0.2 * kRadius;
  const Cloud<D> c = make_cloud_in_box<D>(10, 0.5, uniform_lengths<D>(1.9 * (2.0 * kRadius + skin)), 1);
  VerletList<D> list;
  EXPECT_THROW(list.build(c.position, c.radius, c.box, skin), InputError);
  try {
    list.build(c.position, c.radius, c.box, skin);
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "--n");  // it named 'box', which no command has
  }
}

// The commands' check before any work (setup/box_capacity.hpp) passes exactly when the list's
// build accepts the box: over grain counts on both sides of the limit, and skins too large.
TYPED_TEST(NeighborListTest, BoxCapacityCheckAgreesWithTheBuild) {
  constexpr int D = TypeParam::value;
  const double phi = 0.3;
  for (const double skin : {0.2 * kRadius, 2.0 * kRadius})
    for (std::size_t n = 3; n < 120; ++n) {
      SCOPED_TRACE(::testing::Message() << "n=" << n << " skin=" << skin);
      const std::vector<double> radii(n, kRadius);
      const GasState<D> gas = random_gas<D>(radii, 2500.0, phi, 7);
      bool built = true;
      try {
        VerletList<D> list;
        list.build(gas.particles.position, gas.particles.radius, gas.box, skin);
      } catch (const InputError&) {
        built = false;
      }
      const auto admits = [&](const std::optional<double>& s) {
        try {
          require_box_holds_neighbour_list<D>(radii, phi, s);
          return std::string();
        } catch (const InputError& e) {
          return e.parameter();
        }
      };
      const std::string refused = admits(skin);
      const bool admitted = refused.empty();
      // --skin where the default skin would have fitted, --n where no skin would.
      if (!admitted) {
        EXPECT_EQ(refused, admits(std::nullopt).empty() ? "--skin" : "--n");
      }
      EXPECT_EQ(admitted, built);
    }
}

// The rule a --packing's box is judged by (granjam bench): at the largest admitted skin the list's
// build is on the edge, as written out from VerletList's condition L_min > 2 (2 R_max + skin); the
// given skin is blamed only where the default skin 0.2 R_max fits.
TYPED_TEST(NeighborListTest, NeighbourListFitNamesWhatIsToBlame) {
  constexpr int D = TypeParam::value;
  Vec<D> lengths = uniform_lengths<D>(1.0);
  lengths[0] = 6.0 * kRadius;  // the narrowest: the list holds skins below 3 R - 2 R = R
  const PeriodicBox<D> box(lengths);
  EXPECT_DOUBLE_EQ(largest_admitted_skin(box, kRadius), kRadius);
  EXPECT_EQ(neighbour_list_fit(box, kRadius, std::optional<double>(0.99 * kRadius)), NeighbourListFit::fits);
  EXPECT_EQ(neighbour_list_fit(box, kRadius, std::optional<double>(1.01 * kRadius)), NeighbourListFit::skin_too_large);
  EXPECT_EQ(neighbour_list_fit(box, kRadius, std::nullopt), NeighbourListFit::fits);  // 0.2 R
  // A box of 4.3 R: the default skin needs 4.4 R, so no skin of a useful size is to blame.
  lengths[0] = 4.3 * kRadius;
  const PeriodicBox<D> narrow(lengths);
  EXPECT_EQ(neighbour_list_fit(narrow, kRadius, std::optional<double>(0.1 * kRadius)), NeighbourListFit::fits);
  EXPECT_EQ(neighbour_list_fit(narrow, kRadius, std::optional<double>(0.5 * kRadius)), NeighbourListFit::box_too_small);
  EXPECT_EQ(neighbour_list_fit(narrow, kRadius, std::nullopt), NeighbourListFit::box_too_small);
}

// Pairs that are close only through the periodic images (across a face, and across the corner
// on every axis at once) are listed, on both build paths.
TYPED_TEST(NeighborListTest, FindsPairsAcrossThePeriodicBoundary) {
  constexpr int D = TypeParam::value;
  const double skin = 0.2 * kRadius;
  const double cutoff = 2.0 * kRadius + skin;
  for (std::size_t n : {std::size_t{4}, std::size_t{600}}) {
    SCOPED_TRACE(::testing::Message() << "n=" << n);
    Cloud<D> c = n < 64 ? make_cloud_in_box<D>(n, 0.5, uniform_lengths<D>(5.0 * cutoff), 11)
                        : make_cloud<D>(n, 0.5, 0.3, {1.0, 1.2, 0.9}, 11);
    ASSERT_EQ(takes_cell_path(c, cutoff), n >= 64);
    const Vec<D>& l = c.box.lengths();
    for (int k = 0; k < D; ++k) {
      c.position[0][k] = 0.1 * kRadius;         // near the lower corner
      c.position[1][k] = l[k] - 0.1 * kRadius;  // near the upper corner: touches grain 0 through the corner image
      c.position[2][k] = 0.5 * l[k];
      c.position[3][k] = 0.5 * l[k] + 0.3 * kRadius;
    }
    c.position[2][0] = std::nextafter(l[0], 0.0);  // on the upper face of axis 0 ...
    c.position[3][0] = 1.5 * kRadius;              // ... and 1.5 R past the lower face
    // Both pairs are far apart in raw coordinates and close only through an image.
    ASSERT_GT(norm(c.position[1] - c.position[0]), 0.5 * c.box.min_length());
    ASSERT_GT(norm(c.position[3] - c.position[2]), 0.5 * c.box.min_length());
    ASSERT_LT(norm(c.box.minimum_image(c.position[1] - c.position[0])), cutoff);
    ASSERT_LT(norm(c.box.minimum_image(c.position[3] - c.position[2])), cutoff);
    const VerletList<D> list = build_and_check(c, skin);
    const Pairs listed = listed_pairs(list);
    EXPECT_TRUE(contains(listed, 0, 1)) << "corner-crossing pair not listed";
    EXPECT_TRUE(contains(listed, 2, 3)) << "face-crossing pair not listed";
  }
}

// The rebuild criterion of the header: a rebuild is needed exactly when
// lambda (2 R_max + skin) - 2 d_max < 2 R_max, with lambda the smallest stretch of the box
// since the build and d_max the largest displacement relative to the affine flow.
TYPED_TEST(NeighborListTest, RebuildCriterion) {
  constexpr int D = TypeParam::value;
  const double skin = 0.2 * kRadius;
  const Cloud<D> c = make_cloud<D>(500, 0.5, 0.3, {1.0, 1.0, 1.0}, 21);
  VerletList<D> list;
  list.build(c.position, c.radius, c.box, skin);
  const double cutoff = list.cutoff(), range = 2.0 * kRadius;
  EXPECT_FALSE(list.needs_rebuild(c.position, c.box));

  // Peculiar displacement of one grain along the last axis (wrapped back into the box).
  auto displaced = [&](double d, const PeriodicBox<D>& box, std::vector<Vec<D>> x) {
    x[5][D - 1] += d;
    x[5] = box.wrap(x[5]);
    return x;
  };
  EXPECT_FALSE(list.needs_rebuild(displaced(0.49 * skin, c.box, c.position), c.box));
  EXPECT_TRUE(list.needs_rebuild(displaced(0.51 * skin, c.box, c.position), c.box));
  EXPECT_TRUE(list.needs_rebuild(displaced(-0.51 * skin, c.box, c.position), c.box));

  // Affine compression of one axis, positions carried with the flow (no peculiar displacement).
  auto compressed = [&](double lambda, int axis) {
    PeriodicBox<D> box = c.box;
    Vec<D> f = uniform_lengths<D>(1.0);
    f[axis] = lambda;
    box.scale_lengths(f);
    std::vector<Vec<D>> x = c.position;
    for (auto& xi : x) xi = box.wrap(hadamard(xi, f));
    return std::make_pair(box, x);
  };
  const double lambda_critical = range / cutoff;
  for (int axis = 0; axis < D; ++axis) {
    auto [b1, x1] = compressed(1.01 * lambda_critical, axis);
    EXPECT_FALSE(list.needs_rebuild(x1, b1)) << "axis " << axis;
    auto [b2, x2] = compressed(0.99 * lambda_critical, axis);
    EXPECT_TRUE(list.needs_rebuild(x2, b2)) << "compression alone must trigger a rebuild, axis " << axis;
  }
  // Both together: lambda = 0.95, threshold d = (lambda cutoff - 2 R_max) / 2.
  {
    auto [b, x] = compressed(0.95, 1);
    const double d_critical = 0.5 * (0.95 * cutoff - range);
    EXPECT_FALSE(list.needs_rebuild(displaced(0.9 * d_critical, b, x), b));
    EXPECT_TRUE(list.needs_rebuild(displaced(1.1 * d_critical, b, x), b));
  }
  // Expansion never brings an unlisted pair closer.
  {
    PeriodicBox<D> b = c.box;
    b.scale_lengths(uniform_lengths<D>(1.2));
    std::vector<Vec<D>> x = c.position;
    for (auto& xi : x) xi = xi * 1.2;
    EXPECT_FALSE(list.needs_rebuild(x, b));
  }
  std::vector<Vec<D>> bad = c.position;
  bad[3][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(list.needs_rebuild(bad, c.box), BlowUpError);
}

/// A frictional gas in an engine: random_gas + randomize_velocities, the time step advised for
/// the largest approach speed (thermal 2 sqrt(D) speed plus the affine rate across a contact).
template <int D>
Engine<D> make_gas(std::size_t n, double phi, double speed, double strain_rate_scale, std::uint64_t seed) {
  const Material glass = Material::glass();
  GasState<D> gas = random_gas<D>(n, kRadius, glass.density, phi, seed);
  std::mt19937_64 rng(seed + 1);
  randomize_velocities(gas.particles, speed, rng);
  EngineSettings s;
  s.material = glass;
  s.friction = 0.3;
  s.restitution = 0.5;
  const double approach = 2.0 * std::sqrt(static_cast<double>(D)) * speed + std::fabs(strain_rate_scale) * 2.0 * kRadius;
  s.time_step = advise_time_step(glass, kRadius, approach, 0.0).time_step;
  return Engine<D>(s, gas.box, std::move(gas.particles));
}

// In a box compressed anisotropically by 3-13 % per axis, every touching pair is in the
// engine's list at every checked moment (and carries a force: its slot has a positive overlap),
// the list was rebuilt along the way, and touching pairs across the periodic boundary occur
// and are listed. (Collisions set off by the compression move grains far enough to trigger
// rebuilds on their own here; EngineRebuildsOnCompressionAlone isolates the stretch term.)
TYPED_TEST(NeighborListTest, EngineListsEveryTouchingPairInADeformingBox) {
  constexpr int D = TypeParam::value;
  const double edot_max = 8e3;  // [1/s]
  Engine<D> engine = make_gas<D>(1000, 0.3, 0.1, edot_max, 31);
  Vec<D> edot;
  for (int k = 0; k < D; ++k) edot[k] = -edot_max / (1 << k);  // -8000, -4000, -2000 1/s
  engine.box().set_strain_rate(edot);
  const Vec<D> l0 = engine.box().lengths();
  const int steps = 3000, check_every = 25;
  std::size_t touching_seen = 0, crossing_seen = 0;
  for (int step = 0; step <= steps; step += check_every) {
    if (step > 0) engine.run(check_every);
    const auto& p = engine.particles();
    const auto& list = engine.neighbors();
    Pairs listed = listed_pairs(list);
    std::sort(listed.begin(), listed.end());
    const Pairs touching = all_pairs_within(p.position, engine.box(), 2.0 * p.max_radius());
    for (const auto& [i, j] : touching) {
      auto it = std::lower_bound(listed.begin(), listed.end(), std::make_pair(i, j));
      ASSERT_TRUE(it != listed.end() && *it == std::make_pair(i, j))
          << "touching pair (" << i << "," << j << ") missing from the list at step " << engine.step_count();
      const std::size_t slot = static_cast<std::size_t>(it - listed.begin());
      ASSERT_EQ(list.first(slot), i);
      EXPECT_GT(engine.slots()[slot].overlap, 0.0);
      const Vec<D> raw = p.position[j] - p.position[i];
      if (norm(raw) > 0.5 * engine.box().min_length()) ++crossing_seen;
    }
    EXPECT_EQ(touching_pairs(engine), touching.size()) << "step " << engine.step_count();
    touching_seen += touching.size();
  }
  EXPECT_GT(engine.neighbor_builds(), 1u);
  EXPECT_GT(touching_seen, 100u) << "too few contacts for the check to mean anything";
  EXPECT_GT(crossing_seen, 0u) << "no touching pair across the boundary was observed";
  for (int k = 0; k < D; ++k) EXPECT_LT(engine.box().lengths()[k], 0.975 * l0[k]) << "axis " << k;
  std::cout << "[ info ] " << D << "D: " << engine.neighbor_builds() << " builds, " << touching_seen
            << " touching pairs checked (" << crossing_seen << " across the boundary), box shrank to "
            << engine.box().lengths()[0] / l0[0] << " of L0 on axis 0\n";
}

/// Grains at rest on a simple cubic (square) lattice of spacing `spacing`, side^D of them.
template <int D>
Engine<D> make_lattice(int side, double spacing, double edot_max) {
  const Material glass = Material::glass();
  Particles<D> p;
  int count = 1;
  for (int k = 0; k < D; ++k) count *= side;
  for (int c = 0; c < count; ++c) {
    Vec<D> x;
    int code = c;
    for (int k = 0; k < D; ++k) {
      x[k] = spacing * (code % side + 0.5);
      code /= side;
    }
    p.add(x, kRadius, glass.density);
  }
  EngineSettings s;
  s.material = glass;
  s.time_step = advise_time_step(glass, kRadius, edot_max * spacing, 0.0).time_step;
  return Engine<D>(s, PeriodicBox<D>(uniform_lengths<D>(side * spacing)), std::move(p));
}

// Compression alone must trigger the rebuild: grains at rest on a lattice of spacing 2.3 R,
// beyond the cutoff 2.2 R, so no pair is listed at first and no grain moves relative to the
// affine flow. Axis 0 is compressed while axis 1 expands: the rebuild criterion must use the
// smallest stretch. The axis-0 neighbours touch once lambda_0 < 2/2.3; every touching pair
// has to be listed by then (the run stops at lambda_0 = 0.86, before the straight rows jam).
TYPED_TEST(NeighborListTest, EngineRebuildsOnCompressionAlone) {
  constexpr int D = TypeParam::value;
  const double edot = 8e3;
  Engine<D> engine = make_lattice<D>(D == 3 ? 10 : 20, 2.3 * kRadius, edot);
  ASSERT_EQ(engine.neighbors().pair_count(), 0u);
  Vec<D> rate{};
  rate[0] = -edot;
  rate[1] = 0.5 * edot;
  engine.box().set_strain_rate(rate);
  const double l0 = engine.box().lengths()[0];
  std::size_t touching_seen = 0;
  while (engine.box().lengths()[0] > 0.86 * l0) {  // contact at 2 / 2.3 = 0.87; the rows jam soon after
    engine.run(50);
    const auto& p = engine.particles();
    Pairs listed = listed_pairs(engine.neighbors());
    std::sort(listed.begin(), listed.end());
    const Pairs touching = all_pairs_within(p.position, engine.box(), 2.0 * kRadius);
    for (const auto& pair : touching)
      ASSERT_TRUE(std::binary_search(listed.begin(), listed.end(), pair))
          << "touching pair (" << pair.first << "," << pair.second << ") missing at lambda_0 = "
          << engine.box().lengths()[0] / l0;
    EXPECT_EQ(touching_pairs(engine), touching.size());
    touching_seen += touching.size();
  }
  EXPECT_GT(engine.neighbor_builds(), 1u);
  EXPECT_GT(touching_seen, 0u) << "the lattice was not compressed into contact";
}


// The drift's division-free wrap (PeriodicBox::wrap_after_step) against the general floor-based
// wrap: equal on positions up to one length outside the box, the edges and -0.0 included, and
// inside [0, L) always.
TEST(PeriodicBoxWrap, AfterStepEqualsTheGeneralWrap) {
  const PeriodicBox<3> box(Vec<3>{{1e-3, 2.5e-3, 7e-4}});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  auto check = [&](const Vec<3>& x) {
    const Vec<3> a = box.wrap_after_step(x), b = box.wrap(x);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(a[k], b[k]) << x[k] << " on axis " << k;
      EXPECT_TRUE(a[k] >= 0.0 && a[k] < box.lengths()[k]) << x[k];
    }
  };
  for (int trial = 0; trial < 100000; ++trial) {
    Vec<3> x;
    for (int k = 0; k < 3; ++k) x[k] = u(rng) * box.lengths()[k];
    check(x);
  }
  for (int k = 0; k < 3; ++k) {
    const double l = box.lengths()[k];
    for (double v : {0.0, -0.0, l, std::nextafter(l, 0.0), -std::numeric_limits<double>::denorm_min(), -1e-20, -l,
                     std::nextafter(2.0 * l, 0.0)}) {
      Vec<3> x{{0.5e-3, 0.5e-3, 0.5e-3}};
      x[k] = v;
      check(x);
    }
  }
}

}  // namespace
}  // namespace granjam
