// Tests of the speed-sized static split of the OpenMP loops (util/balanced_split.hpp): the ranges
// partition the items exactly, the shares converge to the measured speeds (a closed form: speeds
// s_t give shares s_t / sum s), the floor keeps a slow thread measured, and a new team size starts
// from equal shares. That the results do not depend on the split is tested where the loops are
// (test_pair_force_batch.cpp, and 1 against 2 threads in test_determinism.cpp).
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "granjam/util/balanced_split.hpp"

namespace granjam {
namespace {

void expect_partition(const BalancedSplit& split, int threads, std::size_t items) {
  std::size_t expected_begin = 0;
  for (int t = 0; t < threads; ++t) {
    std::size_t begin = 0, end = 0;
    split.range(t, threads, items, begin, end);
    EXPECT_EQ(begin, expected_begin) << "thread " << t << " of " << threads << ", " << items << " items";
    EXPECT_LE(begin, end);
    expected_begin = end;
  }
  EXPECT_EQ(expected_begin, items) << threads << " threads, " << items << " items";
}

TEST(BalancedSplit, RangesCoverEveryItemOnceInOrder) {
  BalancedSplit equal;
  for (int threads : {1, 2, 3, 5, 16})
    for (std::size_t items : {0u, 1u, 7u, 1000u, 1000003u}) expect_partition(equal, threads, items);
  BalancedSplit skewed;
  skewed.set_shares({0.7, 0.01, 0.29});
  for (std::size_t items : {0u, 1u, 7u, 1000u, 1000003u}) expect_partition(skewed, 3, items);
  std::size_t begin = 0, end = 0;
  skewed.range(0, 3, 1000, begin, end);
  EXPECT_EQ(end, 700u);
  // Asked for another team size than its shares, it splits equally.
  expect_partition(skewed, 2, 1001);
  skewed.range(0, 2, 1000, begin, end);
  EXPECT_EQ(end, 500u);
}

TEST(BalancedSplit, SharesFollowTheMeasuredSpeeds) {
  BalancedSplit split;
  split.record(0, 2, 0, 0.0);
  split.update();  // learns the team of 2: equal shares
  EXPECT_DOUBLE_EQ(split.share(0, 2), 0.5);
  // Thread 1 runs 2x as fast as thread 0: the shares tend to 1/3 and 2/3, whatever items each did.
  for (int round = 0; round < 200; ++round) {
    std::size_t begin = 0, end = 0;
    split.range(0, 2, 100000, begin, end);
    const double items0 = static_cast<double>(end - begin), items1 = 100000.0 - items0;
    split.record(0, 2, end - begin, items0 / 1.0e6);
    split.record(1, 2, 100000 - (end - begin), items1 / 2.0e6);
    split.update();
  }
  EXPECT_NEAR(split.share(0, 2), 1.0 / 3.0, 1e-4);
  EXPECT_NEAR(split.share(1, 2), 2.0 / 3.0, 1e-4);
  // A thread 1000x slower keeps at least a tenth of its equal share.
  for (int round = 0; round < 200; ++round) {
    split.record(0, 2, 1000, 1.0);
    split.record(1, 2, 1000, 1e-3);
    split.update();
  }
  // (The floor 0.1 / 2 applies before the shares are normalised, so it ends a little below.)
  EXPECT_GT(split.share(0, 2), 0.045);
  EXPECT_LT(split.share(0, 2), 0.0501);
  // A loop with nothing measurable (no items, no time) leaves the shares alone.
  const double before = split.share(0, 2);
  split.record(0, 2, 0, 0.0);
  split.record(1, 2, 0, 0.0);
  split.update();
  EXPECT_EQ(split.share(0, 2), before);
}

TEST(BalancedSplit, ANewTeamSizeStartsFromEqualShares) {
  BalancedSplit split;
  split.set_shares({0.8, 0.2});
  for (int t = 0; t < 3; ++t) split.record(t, 3, 10, 1.0);
  split.update();
  for (int t = 0; t < 3; ++t) EXPECT_DOUBLE_EQ(split.share(t, 3), 1.0 / 3.0);
  expect_partition(split, 3, 12345);
}

}  // namespace
}  // namespace granjam
