// The stage rule of pack --jamming (protocol/jamming_stage_rule.hpp, docs/protocol.md
// "Compression only"): hysteresis at the target, the settling gate on recompression, and the
// immediate recompression of a packing far below its target; every case of the rule.
#include <gtest/gtest.h>

#include "granjam/protocol/jamming_stage_rule.hpp"

namespace granjam {
namespace {

constexpr double kTol = 1e-2;

struct SettledProbe {
  bool answer = false;
  int calls = 0;
  bool operator()() {
    ++calls;
    return answer;
  }
};

PackStage after(PackStage stage, double error, bool at_check, SettledProbe& probe) {
  return jamming_stage_after(stage, error, kTol, at_check, [&] { return probe(); });
}

TEST(jamming_stage_rule, compression_runs_until_the_target_itself_then_rests) {
  SettledProbe probe;
  EXPECT_EQ(after(PackStage::compression, 0.5 * kTol, true, probe), PackStage::compression);  // inside the tolerance
  EXPECT_EQ(after(PackStage::compression, 1e-12, true, probe), PackStage::compression);
  EXPECT_EQ(after(PackStage::compression, 0.0, false, probe), PackStage::relaxation);
  EXPECT_EQ(after(PackStage::compression, -0.3, false, probe), PackStage::relaxation);
  EXPECT_EQ(probe.calls, 0);
}

TEST(jamming_stage_rule, resting_packing_within_tolerance_stays_at_rest) {
  SettledProbe probe{true};
  EXPECT_EQ(after(PackStage::relaxation, 0.99 * kTol, true, probe), PackStage::relaxation);
  EXPECT_EQ(after(PackStage::relaxation, -0.2, true, probe), PackStage::relaxation);
  EXPECT_EQ(probe.calls, 0);
}

TEST(jamming_stage_rule, dip_below_tolerance_recompresses_only_once_settled_at_a_check) {
  SettledProbe vibrating{false};
  EXPECT_EQ(after(PackStage::relaxation, 2.0 * kTol, true, vibrating), PackStage::relaxation);
  EXPECT_EQ(vibrating.calls, 1);
  SettledProbe settled{true};
  EXPECT_EQ(after(PackStage::relaxation, 2.0 * kTol, false, settled), PackStage::relaxation);  // between checks
  EXPECT_EQ(settled.calls, 0);
  EXPECT_EQ(after(PackStage::relaxation, 2.0 * kTol, true, settled), PackStage::compression);
  EXPECT_EQ(after(PackStage::relaxation, kTol, true, settled), PackStage::compression);  // the edge counts
}

TEST(jamming_stage_rule, far_below_the_target_recompresses_without_waiting) {
  SettledProbe vibrating{false};
  EXPECT_EQ(after(PackStage::relaxation, 10.0 * kTol, true, vibrating), PackStage::compression);
  EXPECT_EQ(after(PackStage::relaxation, 0.5, true, vibrating), PackStage::compression);
  EXPECT_EQ(vibrating.calls, 0);
  EXPECT_EQ(after(PackStage::relaxation, 0.5, false, vibrating), PackStage::relaxation);  // only at a check
}

TEST(jamming_stage_rule, settling_bound_is_a_hundredth_of_the_tolerance_squared) {
  // KE <= (tol / 10)^2 U
  EXPECT_TRUE(settled_for_recompression(1e-6, 1.0, 1e-2));
  EXPECT_FALSE(settled_for_recompression(1.01e-6, 1.0, 1e-2));
  EXPECT_TRUE(settled_for_recompression(0.0, 0.0, 1e-2));
  EXPECT_FALSE(settled_for_recompression(4e-8, 1e-2, 1e-2));
}

}  // namespace
}  // namespace granjam
