// Tests of periodic tiling (setup/periodic_tiling.hpp), the N = 10^6 benchmark packings.
//
// Oracles: a brute-force count of overlapping pairs (minimum image, R_i + R_j) in the small and
// in the tiled box, which must differ by exactly the number of copies K^D; the Love-Weber
// pressure, an intensive quantity, equal in both boxes; and the volume fraction, unchanged.
#include <gtest/gtest.h>

#include "support/dimensions.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/observables.hpp"
#include "granjam/setup/dense_packing.hpp"
#include "granjam/setup/periodic_tiling.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {
namespace {

template <int D>
std::size_t overlapping_pairs_brute_force(const PeriodicBox<D>& box, const Particles<D>& p) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const Vec<D> d = box.minimum_image(p.position[j] - p.position[i]);
      const double reach = p.radius[i] + p.radius[j];
      if (dot(d, d) < reach * reach) ++count;
    }
  return count;
}

template <int D>
GasState<D> small_dense_packing() {
  std::vector<double> radii(120, 50e-6);
  if constexpr (D == 2)
    for (std::size_t i = 1; i < radii.size(); i += 2) radii[i] = 70e-6;
  DenseCompression c;
  c.phi_target = D == 3 ? 0.64 : 0.85;
  c.compression_steps = 4000;
  c.relaxation_steps = 1000;
  return dense_frictionless_packing<D>(radii, Material{70e9, 0.2, 2500.0}, c, 7);
}

template <int D>
EngineSettings bench_like_settings() {
  EngineSettings s;
  s.material = Material{70e9, 0.2, 2500.0};
  s.friction = 0.3;
  s.time_step = 5e-9;
  s.skin = 1e-5;
  return s;
}

template <typename T>
class PeriodicTiling : public ::testing::Test {};
TYPED_TEST_SUITE(PeriodicTiling, testing_support::Dimensions, testing_support::DimensionName);

TYPED_TEST(PeriodicTiling, CopiesEveryContactAndKeepsTheIntensiveState) {
  constexpr int D = TypeParam::value;
  const GasState<D> small = small_dense_packing<D>();
  const std::size_t contacts = overlapping_pairs_brute_force(small.box, small.particles);
  ASSERT_GT(contacts, small.particles.size());  // dense: more than one contact per grain
  constexpr int K = 3;
  const TiledPacking<D> big = tile_periodic(small.box, small.particles, K);
  const std::size_t copies = D == 3 ? 27 : 9;
  ASSERT_EQ(big.particles.size(), copies * small.particles.size());
  for (int k = 0; k < D; ++k) EXPECT_DOUBLE_EQ(big.box.lengths()[k], K * small.box.lengths()[k]);
  EXPECT_EQ(overlapping_pairs_brute_force(big.box, big.particles), copies * contacts);
  EXPECT_NEAR(volume_fraction(big.particles, big.box), volume_fraction(small.particles, small.box), 1e-12);
  for (std::size_t i = 0; i < big.particles.size(); ++i) {
    ASSERT_EQ(big.particles.id[i], i);
    const std::size_t source = i % small.particles.size();
    ASSERT_EQ(big.particles.radius[i], small.particles.radius[source]);
    ASSERT_EQ(big.particles.mass[i], small.particles.mass[source]);
    for (int k = 0; k < D; ++k) {
      ASSERT_GE(big.particles.position[i][k], 0.0);
      ASSERT_LT(big.particles.position[i][k], big.box.lengths()[k]);
    }
  }
  Engine<D> one(bench_like_settings<D>(), small.box, small.particles);
  Engine<D> many(bench_like_settings<D>(), big.box, big.particles);
  EXPECT_EQ(touching_pairs(many), copies * touching_pairs(one));
  EXPECT_NEAR(stress(many).pressure(), stress(one).pressure(), 1e-10 * stress(one).pressure());
}

TYPED_TEST(PeriodicTiling, OneCopyIsTheSamePackingAndZeroIsRefused) {
  constexpr int D = TypeParam::value;
  const GasState<D> small = small_dense_packing<D>();
  const TiledPacking<D> same = tile_periodic(small.box, small.particles, 1);
  EXPECT_EQ(same.particles.position, small.particles.position);
  EXPECT_EQ(same.box.lengths(), small.box.lengths());
  try {
    tile_periodic(small.box, small.particles, 0);
    FAIL() << "0 copies accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "--tile");
  }
}

}  // namespace
}  // namespace granjam
