// Straight-line fits of the jamming point (protocol/jamming_extrapolation.hpp) against closed
// forms: exact lines give their intercepts with zero error; the standard error of the intercept
// of a three-point fit equals the textbook expression evaluated by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "granjam/protocol/jamming_extrapolation.hpp"

namespace granjam {
namespace {

TEST(jamming_extrapolation, hertz_scaling_laws_give_back_the_jamming_point) {
  // z = 6 + 20 (p / 1 MPa)^(1/3), phi = 0.64 + 0.3 (p / 1 MPa)^(2/3): exact power laws.
  std::vector<double> p, z, phi;
  for (double pk : {1e3, 3e3, 1e4, 3e4}) {
    p.push_back(pk);
    z.push_back(6.0 + 20.0 * std::cbrt(pk / 1e6));
    phi.push_back(0.64 + 0.3 * std::pow(pk / 1e6, 2.0 / 3.0));
  }
  const JammingPoint j = extrapolate_jamming_point(p, z, phi);
  EXPECT_NEAR(j.z.intercept, 6.0, 1e-12);
  EXPECT_NEAR(j.phi.intercept, 0.64, 1e-12);
  EXPECT_NEAR(j.z.slope, 20.0 / 100.0, 1e-12);  // per Pa^(1/3): 20 / (1e6)^(1/3)
  EXPECT_NEAR(j.phi.slope, 0.3 / 1e4, 1e-15);
  EXPECT_LT(j.z.intercept_error, 1e-12);
  EXPECT_EQ(j.z.points, 4);
}

TEST(jamming_extrapolation, intercept_error_matches_the_closed_form) {
  // x = 0, 1, 2; y = 1, 2, 4: b = 1.5, a = 5/6, residuals 1/6, -1/3, 1/6, SSR = 1/6,
  // s^2 = 1/6, Sxx = 2, xbar = 1: se(a) = sqrt(1/6 (1/3 + 1/2)) = sqrt(5/36).
  const LineFit f = fit_line({0.0, 1.0, 2.0}, {1.0, 2.0, 4.0});
  EXPECT_NEAR(f.slope, 1.5, 1e-15);
  EXPECT_NEAR(f.intercept, 5.0 / 6.0, 1e-15);
  EXPECT_NEAR(f.intercept_error, std::sqrt(5.0 / 36.0), 1e-15);
}

TEST(jamming_extrapolation, two_points_have_no_error_estimate_and_one_is_refused) {
  const LineFit f = fit_line({1.0, 2.0}, {3.0, 5.0});
  EXPECT_DOUBLE_EQ(f.intercept, 1.0);
  EXPECT_EQ(f.intercept_error, 0.0);
  EXPECT_THROW(fit_line({1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(fit_line({1.0, 1.0}, {1.0, 2.0}), std::invalid_argument);
}

}  // namespace
}  // namespace granjam
