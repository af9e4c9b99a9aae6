// The relaxation's ETA (protocol/relaxation_eta.hpp): a least-squares line through ln(KE/U)
// against steps, extrapolated to the kinetic tolerance, checked against the closed form of an
// exponential decay, KE/U = k0 exp(-lambda s), whose steps left to tol are ln(KE/U / tol) / lambda.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "granjam/protocol/relaxation_eta.hpp"

namespace granjam {
namespace {

constexpr double kTolerance = 1e-12;

double decaying(double k0, double lambda, double steps) { return k0 * std::exp(-lambda * steps); }

TEST(relaxation_eta, an_exponential_decay_gives_the_closed_form_steps_left) {
  KineticDecayEta eta(8);
  const double k0 = 2e-9, lambda = 5.6e-6;  // 8 % per 15,000 steps, the mu = 0.1 relaxation
  std::optional<double> left;
  for (int k = 0; k < 12; ++k) {
    const double s = 4.6e6 + 4000.0 * k;
    left = eta.add(static_cast<std::uint64_t>(s), decaying(k0, lambda, s - 4.6e6), kTolerance);
    if (k + 1 < static_cast<int>(KineticDecayEta::kMinSamples)) {
      EXPECT_FALSE(left.has_value()) << k;
    }
  }
  ASSERT_TRUE(left.has_value());
  const double now = decaying(k0, lambda, 4000.0 * 11);
  EXPECT_NEAR(*left, std::log(now / kTolerance) / lambda, 1e-6 * *left);
}

// KE ripples as the packing breathes (5 % here, over a window whose trend falls by 0.3 in ln);
// the fit over the window follows the decay underneath.
TEST(relaxation_eta, an_oscillating_decay_is_followed_by_its_trend) {
  KineticDecayEta eta(16);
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

TEST(relaxation_eta, no_estimate_without_decay_or_below_the_tolerance) {
  KineticDecayEta growing(8);
  std::optional<double> left;
  for (int k = 0; k < 10; ++k) left = growing.add(1000u * k + 1000u, 1e-9 * (1.0 + 0.1 * k), kTolerance);
  EXPECT_FALSE(left.has_value());

  KineticDecayEta below(8);
  for (int k = 0; k < 10; ++k) left = below.add(1000u * k + 1000u, 1e-13 * std::exp(-0.1 * k), kTolerance);
  EXPECT_FALSE(left.has_value());

  // A ratio that is not positive and finite starts the window afresh.
  KineticDecayEta broken(8);
  for (int k = 0; k < 6; ++k) left = broken.add(1000u * k + 1000u, 1e-9 * std::exp(-0.1 * k), kTolerance);
  EXPECT_TRUE(left.has_value());
  for (const double bad : {0.0, -1e-9, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_FALSE(broken.add(7000u, bad, kTolerance).has_value()) << bad;
    EXPECT_FALSE(broken.add(8000u, 1e-9, kTolerance).has_value()) << bad;  // one sample after the reset
  }
}

TEST(relaxation_eta, reset_and_a_step_count_that_goes_back_forget_the_samples) {
  KineticDecayEta eta(8);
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
