// The progress line's ETA (protocol/log_trend_eta.hpp): a least-squares line through ln(value)
// against steps, extrapolated to the stage's target, checked against closed forms: an exponential
// decay of KE/U, k0 exp(-lambda s), has ln(KE/U / tol) / lambda steps left to the tolerance; a
// pressure growing as p0 exp(lambda s) has ln(p_t / p) / lambda steps left to the target p_t.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "granjam/protocol/log_trend_eta.hpp"

namespace granjam {
namespace {

constexpr double kTolerance = 1e-12;

double decaying(double k0, double lambda, double steps) { return k0 * std::exp(-lambda * steps); }

TEST(log_trend_eta, an_exponential_decay_gives_the_closed_form_steps_left) {
  LogTrendEta eta(8);
  const double k0 = 2e-9, lambda = 5.6e-6;  // 8 % per 15,000 steps, the mu = 0.1 relaxation
  std::optional<double> left;
  for (int k = 0; k < 12; ++k) {
    const double s = 4.6e6 + 4000.0 * k;
    left = eta.add(static_cast<std::uint64_t>(s), decaying(k0, lambda, s - 4.6e6), kTolerance);
    if (k + 1 < static_cast<int>(LogTrendEta::kMinSamples)) {
      EXPECT_FALSE(left.has_value()) << k;
    }
  }
  ASSERT_TRUE(left.has_value());
  const double now = decaying(k0, lambda, 4000.0 * 11);
  EXPECT_NEAR(*left, std::log(now / kTolerance) / lambda, 1e-6 * *left);
}

// KE ripples as the packing breathes (5 % here, over a window whose trend falls by 0.3 in ln);
// the fit over the window follows the decay underneath.
TEST(log_trend_eta, an_oscillating_decay_is_followed_by_its_trend) {
  LogTrendEta eta(16);
  const double lambda = 1e-5;
  std::optional<double> left;
  double last_trend = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double s = 2000.0 * k;
    last_trend = decaying(1e-8, lambda, s);
    left = eta.add(static_cast<std::uint64_t>(s), last_trend * (1.0 + 0.05 * std::sin(0.9 * k)), kTolerance);
  }
  ASSERT_TRUE(left.has_value());
  const double exact = std::log(last_trend / kTolerance) / lambda;
  EXPECT_NEAR(*left, exact, 0.1 * exact);
}

TEST(log_trend_eta, no_estimate_without_decay_or_below_the_tolerance) {
  LogTrendEta growing(8);
  std::optional<double> left;
  for (int k = 0; k < 10; ++k) left = growing.add(1000u * k + 1000u, 1e-9 * (1.0 + 0.1 * k), kTolerance);
  EXPECT_FALSE(left.has_value());

  LogTrendEta below(8);
  for (int k = 0; k < 10; ++k) left = below.add(1000u * k + 1000u, 1e-13 * std::exp(-0.1 * k), kTolerance);
  EXPECT_FALSE(left.has_value());

  // A ratio that is not positive and finite starts the window afresh.
  LogTrendEta broken(8);
  for (int k = 0; k < 6; ++k) left = broken.add(1000u * k + 1000u, 1e-9 * std::exp(-0.1 * k), kTolerance);
  EXPECT_TRUE(left.has_value());
  for (const double bad : {0.0, -1e-9, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_FALSE(broken.add(7000u, bad, kTolerance).has_value()) << bad;
    EXPECT_FALSE(broken.add(8000u, 1e-9, kTolerance).has_value()) << bad;  // one sample after the reset
  }
}

// A compressing gas: its pressure grows exponentially in steps with a few per cent of noise (an
// N = 10,000 gas, docs/protocol.md section 7). The fit over the window stays within 10 % of the
// closed form at every line once the window is full; the rate of the last interval alone (what
// the progress line used before) is off by more than a factor 2 at some lines of the same series.
TEST(log_trend_eta, a_noisy_compression_is_extrapolated_to_its_target) {
  LogTrendEta eta(30);
  const double p0 = 3.0, lambda = 1e-6, target = 1.088e4, interval = 5500.0;
  double worst_fit = 0.0, worst_two_point = 0.0, last_noisy = 0.0;
  for (int k = 0; k < 60; ++k) {
    const double s = 70000.0 + interval * k;
    const double trend = p0 * std::exp(lambda * (s - 70000.0));
    const double noisy = trend * (1.0 + 0.02 * std::sin(2.3 * k) * std::cos(0.7 * k));
    const std::optional<double> left = eta.add(static_cast<std::uint64_t>(s), noisy, target);
    const double exact = std::log(target / trend) / lambda;
    if (k >= 30) {
      ASSERT_TRUE(left.has_value()) << k;
      worst_fit = std::max(worst_fit, std::fabs(*left / exact - 1.0));
      const double two_point_rate = std::log(noisy / last_noisy) / interval;
      const double two_point = two_point_rate > 0.0 ? std::log(target / noisy) / two_point_rate : 1e300;
      worst_two_point = std::max(worst_two_point, std::fabs(two_point / exact - 1.0));
    }
    last_noisy = noisy;
  }
  EXPECT_LT(worst_fit, 0.1);
  EXPECT_GT(worst_two_point, 1.0);  // the series is noisy enough to have shown the old swings

  // Past the target (the controller overshoots before the rung relaxes): no estimate.
  EXPECT_FALSE(eta.add(70000u + 5500u * 60u, 1.1 * target, target).has_value());
}

TEST(log_trend_eta, reset_and_a_step_count_that_goes_back_forget_the_samples) {
  LogTrendEta eta(8);
  std::optional<double> left;
  for (int k = 0; k < 6; ++k) left = eta.add(1000u * k + 1000u, 1e-9 * std::exp(-0.1 * k), kTolerance);
  EXPECT_TRUE(left.has_value());
  eta.reset();
  EXPECT_FALSE(eta.add(7000u, 1e-10, kTolerance).has_value());
  for (int k = 0; k < 3; ++k) left = eta.add(8000u + 1000u * k, 1e-10 * std::exp(-0.1 * k), kTolerance);
  EXPECT_TRUE(left.has_value());  // four samples since the reset
  EXPECT_FALSE(eta.add(500u, 1e-10, kTolerance).has_value());  // steps went back: a fresh window
}

}  // namespace
}  // namespace granjam
