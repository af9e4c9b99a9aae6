// Tests of the theory module (theory/maxwell_counting.hpp, theory/force_distributions.hpp) against
// independent computations, never against the library's own closed forms:
//
//   * z_c(mu) against bisection on the ORIGINAL counting equation (Eq. 5, with lambda, S and eta
//     computed from the trial z by Eq. 6, written out here), in 2D (the closed form Eq. 8) and 3D
//     (the cubic Eq. 7); exact end points z = 2d at mu = 0 and d + 1 at mu = inf; monotonic.
//   * The exponents alpha, beta from numerical log-log slopes at extreme mu (the library has none).
//   * Normalisations and means by adaptive Simpson quadrature written here.
//   * The 3D identity S = (z - 4)/(z - 3), S -> 2/3 (3D) and 1 (2D) as mu -> 0, the paper's 2D
//     numbers at mu = 0.3 (THEORY.md: z = 3.142, bound 3.390) and the 3D margin's sign change at
//     z = 4.5 (mu ~ 0.22).
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "granjam/theory/force_distributions.hpp"
#include "granjam/theory/maxwell_counting.hpp"

namespace granjam::theory {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

// ---- quadrature (independent of the library) ----

double simpson_step(const std::function<double(double)>& f, double a, double b, double fa, double fm, double fb,
                    double whole, double tol, int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double delta = left + right - whole;
  if (depth <= 0 || std::fabs(delta) <= 15.0 * tol) return left + right + delta / 15.0;
  return simpson_step(f, a, m, fa, flm, fm, left, tol / 2.0, depth - 1) +
         simpson_step(f, m, b, fm, frm, fb, right, tol / 2.0, depth - 1);
}

/// Adaptive Simpson on [a, b] (Richardson-corrected), absolute tolerance tol.
double integrate(const std::function<double(double)>& f, double a, double b, double tol = 1e-11) {
  const double fa = f(a), fb = f(b), fm = f(0.5 * (a + b));
  const double whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
  return simpson_step(f, a, b, fa, fm, fb, whole, tol, 50);
}

/// integral_0^inf f(x) dx with x = v / (1 - v), dx = dv / (1 - v)^2, v in [0, 1).
double integrate_half_line(const std::function<double(double)>& f, double tol = 1e-11) {
  return integrate(
      [&f](double v) {
        if (v >= 1.0) return 0.0;
        const double w = 1.0 - v;
        return f(v / w) / (w * w);
      },
      0.0, 1.0, tol);
}

// ---- the counting equation, written out from THEORY.md (not from the cubic) ----

/// F/N of Eq. 5 at a trial z: lambda from z (1 in 2D, 2/(6 - z) in 3D), S from Eq. 6,
/// eta = 1 - (1 - S)/lambda.
double counting_equation(int d, double kappa, double mu, double z) {
  const double lambda = d == 2 ? 1.0 : 2.0 / (6.0 - z);
  const double t = kappa * lambda * mu;
  const double q = t / std::sqrt(1.0 + t * t);
  const double S = 1.0 - lambda * std::pow(q, d - 1);
  const double eta = 1.0 - (1.0 - S) / lambda;
  return z * d / 2.0 - d * (d + 1.0) / 2.0 + (d * (d - 1.0) / 2.0 - z * (d - 1.0) / 2.0) * eta;
}

/// The root of counting_equation in (d + 1, 2d) by bisection (F < 0 at d + 1, F > 0 just below 2d).
double counting_root_by_bisection(int d, double kappa, double mu) {
  double lo = d + 1.0, hi = 2.0 * d * (1.0 - 1e-15);
  EXPECT_LT(counting_equation(d, kappa, mu, lo), 0.0);
  EXPECT_GT(counting_equation(d, kappa, mu, hi), 0.0);
  for (int it = 0; it < 200 && hi - lo > 0.0; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (counting_equation(d, kappa, mu, mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<double> log_grid(double lo, double hi, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(lo * std::pow(hi / lo, k / (n - 1.0)));
  return v;
}

/// d log y / d log mu between mu1 and mu2.
double log_slope(double mu1, double y1, double mu2, double y2) { return std::log(y2 / y1) / std::log(mu2 / mu1); }

// ---- Maxwell counting ----

TEST(MaxwellCounting, RootMatchesBisectionOnTheCountingEquation) {
  for (int d : {2, 3})
    for (double kappa : {paper_kappa(d), 1.0, 7.5})
      for (double mu : log_grid(1e-3, 1e3, 25)) {
        const double z = critical_coordination(d, kappa, mu);
        EXPECT_NEAR(z, counting_root_by_bisection(d, kappa, mu), 1e-12) << "d " << d << " kappa " << kappa << " mu " << mu;
        EXPECT_NEAR(counting_residual(d, kappa, mu, z), 0.0, 1e-12);
        EXPECT_NEAR(predict_coordination(d, kappa, mu).z, z, 1e-15);
      }
}

TEST(MaxwellCounting, TwoDimensionalClosedFormIsTheCounting) {
  const double kappa = 3.8;
  for (double mu : {0.01, 0.1, 0.3, 1.0, 10.0}) {
    const double s = kappa * mu / std::sqrt(1.0 + kappa * kappa * mu * mu);
    const double closed = (4.0 + 2.0 * s) / (1.0 + s);  // Eq. 8 written out
    EXPECT_NEAR(closed, counting_root_by_bisection(2, kappa, mu), 1e-12);
    EXPECT_NEAR(critical_coordination(2, kappa, mu), closed, 1e-14);
  }
}

TEST(MaxwellCounting, CubicRootSolvesTheCubicAtExtremeArguments) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double huge = std::numeric_limits<double>::max();
  for (double c : {tiny, 1e-310, 1e-300, 1e-100, 1e-20, 1e-8, 1e-3, 0.1, 1.0, 3.43, 10.0, 1e3, 1e8, 1e20, 1e150,
                   1e300, huge}) {
    const double x = maxwell_cubic_root(c);
    ASSERT_TRUE(x > 0.0 && x <= 1.0) << c;
    // residual of x^3/c^2 + 3x - 3 relative to its terms, in a form that never under- or overflows
    const double r = x / c;
    EXPECT_NEAR(x * r * r + 3.0 * x - 3.0, 0.0, 1e-14) << c;
  }
  // Asymptotics (THEORY.md): x ~ (3 c^2)^(1/3) as c -> 0 and x ~ 1 - 1/(3 c^2) as c -> inf
  EXPECT_NEAR(maxwell_cubic_root(1e-30) / std::cbrt(3e-60), 1.0, 1e-9);
  EXPECT_NEAR(maxwell_cubic_root(tiny) / (std::cbrt(3.0) * std::pow(tiny, 2.0 / 3.0)), 1.0, 1e-9);
  EXPECT_NEAR((1.0 - maxwell_cubic_root(1e4)) * 3e8, 1.0, 1e-6);
  EXPECT_EQ(maxwell_cubic_root(0.0), 0.0);
  EXPECT_EQ(maxwell_cubic_root(INFINITY), 1.0);
  EXPECT_EQ(maxwell_cubic_root(huge * 2.0), 1.0);
}

TEST(MaxwellCounting, ExactEndPointsAndLimits) {
  for (int d : {2, 3}) {
    const double kappa = paper_kappa(d);
    EXPECT_EQ(critical_coordination(d, kappa, 0.0), 2.0 * d);
    EXPECT_EQ(critical_coordination(d, kappa, INFINITY), d + 1.0);
    EXPECT_EQ(frictionless_coordination(d), 2.0 * d);
    EXPECT_EQ(infinite_friction_coordination(d), d + 1.0);
    EXPECT_NEAR(critical_coordination(d, kappa, 1e-12), 2.0 * d, 1e-6);
    EXPECT_NEAR(critical_coordination(d, kappa, 1e12), d + 1.0, 1e-12);
    const MaxwellPrediction inf = predict_coordination(d, kappa, INFINITY);
    EXPECT_EQ(inf.lambda, 1.0);
    EXPECT_EQ(inf.sliding_fraction, 0.0);
    EXPECT_EQ(inf.eta, 0.0);
    EXPECT_EQ(inf.n_m, 0.0);
    EXPECT_EQ(inf.isostatic_margin, 0.0);
    const MaxwellPrediction zero = predict_coordination(d, kappa, 0.0);
    EXPECT_EQ(zero.eta, 1.0);
  }
  const MaxwellPrediction zero3 = predict_coordination(3, 3.43, 0.0);
  EXPECT_TRUE(std::isinf(zero3.lambda));
  EXPECT_DOUBLE_EQ(zero3.sliding_fraction, 2.0 / 3.0);
  EXPECT_EQ(predict_coordination(2, 3.8, 0.0).sliding_fraction, 1.0);
  EXPECT_EQ(predict_coordination(2, 3.8, 0.0).lambda, 1.0);
}

TEST(MaxwellCounting, MonotonicDecreaseOfZ) {
  for (int d : {2, 3}) {
    double previous = critical_coordination(d, paper_kappa(d), 0.0);
    for (double mu : log_grid(1e-6, 1e6, 241)) {
      const double z = critical_coordination(d, paper_kappa(d), mu);
      EXPECT_LT(z, previous) << "d " << d << " mu " << mu;
      previous = z;
    }
    EXPECT_LT(critical_coordination(d, paper_kappa(d), INFINITY), previous);
  }
}

TEST(MaxwellCounting, ExponentsFromLogLogSlopes) {
  // alpha: z0 - z ~ mu^alpha as mu -> 0; beta: z - z_inf ~ mu^-beta as mu -> inf.
  // Expected (THEORY.md, from the asymptotics): 3D alpha = 2/3, beta = 2; 2D alpha = 1, beta = 2.
  struct Case {
    int d;
    double alpha, beta;
  };
  for (const Case& c : {Case{3, 2.0 / 3.0, 2.0}, Case{2, 1.0, 2.0}}) {
    const double kappa = paper_kappa(c.d), z0 = 2.0 * c.d, zi = c.d + 1.0;
    auto z = [&](double mu) { return critical_coordination(c.d, kappa, mu); };
    const double alpha = log_slope(1e-7, z0 - z(1e-7), 1e-6, z0 - z(1e-6));
    const double beta = -log_slope(1e3, z(1e3) - zi, 1e4, z(1e4) - zi);
    EXPECT_NEAR(alpha / c.alpha, 1.0, 0.01) << "d " << c.d << " alpha " << alpha;
    EXPECT_NEAR(beta / c.beta, 1.0, 0.01) << "d " << c.d << " beta " << beta;
  }
}

TEST(MaxwellCounting, ThreeDimensionalSlidingFractionIdentity) {
  for (double mu : log_grid(1e-6, 1e6, 61)) {
    const MaxwellPrediction p = predict_coordination(3, 3.43, mu);
    // S = (z - 4)/(z - 3) written with 6 - z = 2x, z - 4 = 2 (1 - x): no cancellation at either end
    const double x = (6.0 - p.z) / 2.0;
    EXPECT_NEAR(p.sliding_fraction, (p.z - 4.0) / (p.z - 3.0), 1e-12) << mu;
    EXPECT_NEAR(p.sliding_fraction, (2.0 - 2.0 * x) / (3.0 - 2.0 * x), 1e-12) << mu;
    // the definitions: eta = 1 - (1 - S)/lambda, n_m = S z/2, bound d + 1 + 2 n_m/d
    EXPECT_NEAR(p.eta, 1.0 - (1.0 - p.sliding_fraction) / p.lambda, 1e-15);
    EXPECT_NEAR(p.lambda, 2.0 / (6.0 - p.z), 1e-9 * p.lambda);
    EXPECT_NEAR(p.n_m, p.sliding_fraction * p.z / 2.0, 1e-15);
    EXPECT_NEAR(p.isostatic_margin, p.z - (4.0 + 2.0 * p.n_m / 3.0), 1e-14);
    EXPECT_NEAR(*p.phi, p.z / (p.z + 2.0 * std::sqrt(3.0)), 1e-15);
  }
  // THEORY.md: S -> 2/3 as mu -> 0 in 3D (not the S(0) = 1 the paper states)
  EXPECT_NEAR(predict_coordination(3, 3.43, 1e-10).sliding_fraction, 2.0 / 3.0, 1e-6);
  // 2D: S = 1 - s -> 1 as mu -> 0, lambda = 1, eta = S, no phi
  const MaxwellPrediction p2 = predict_coordination(2, 3.8, 1e-10);
  EXPECT_NEAR(p2.sliding_fraction, 1.0, 1e-9);
  EXPECT_EQ(p2.lambda, 1.0);
  EXPECT_DOUBLE_EQ(p2.eta, p2.sliding_fraction);
  EXPECT_FALSE(p2.phi.has_value());
}

TEST(MaxwellCounting, SmallSlidingFractionKeepsItsDigitsAtLargeMu) {
  // As mu -> inf, S, eta and z - z_inf vanish like 1/(kappa mu)^2, and 1 - lambda C_inf and
  // 1 - (1 - S)/lambda cancel to nothing (S had come out as -2e-16 at kappa mu = 4e9). Oracles
  // independent of the code's algebra:
  // - 3D: w = 1 - x solves (1 - w)^3 = 3 c^2 w (Eq. 7 with x = 1 - w), by fixed-point iteration
  //   from w = 1/(3 c^2) (error O(w^2) relative per step); then S = 2w/(1 + 2w), eta = 3w/(1 + 2w)
  //   (S = (z - 4)/(z - 3), eta = 1 - x (1 - S)) and the margin (z - 4)(2z - 9)/(3 (z - 3)).
  // - 2D: 1 - s = 1 - (1 + 1/c^2)^(-1/2) = 1/(2c^2) - 3/(8c^4) + 5/(16c^6) - ..., margin -S.
  for (double mu : log_grid(1e4, 1e150, 74)) {
    const double c3 = 3.43 * mu;
    double w = 1.0 / (3.0 * c3 * c3);
    for (int k = 0; k < 3; ++k) w = (1.0 - w) * (1.0 - w) * (1.0 - w) / (3.0 * c3 * c3);
    const MaxwellPrediction p3 = predict_coordination(3, 3.43, mu);
    EXPECT_NEAR(p3.sliding_fraction / (2.0 * w / (1.0 + 2.0 * w)), 1.0, 1e-13) << mu;
    EXPECT_NEAR(p3.eta / (3.0 * w / (1.0 + 2.0 * w)), 1.0, 1e-13) << mu;
    const double margin3 = 2.0 * w * (4.0 * w - 1.0) / (3.0 * (1.0 + 2.0 * w));
    EXPECT_NEAR(p3.isostatic_margin / margin3, 1.0, 1e-13) << mu;
    EXPECT_LT(p3.isostatic_margin, 0.0) << mu;

    const double c2 = 3.8 * mu, e = 1.0 / (c2 * c2);
    const double one_minus_s = e / 2.0 - 3.0 * e * e / 8.0 + 5.0 * e * e * e / 16.0;
    const MaxwellPrediction p2 = predict_coordination(2, 3.8, mu);
    EXPECT_NEAR(p2.sliding_fraction / one_minus_s, 1.0, 1e-13) << mu;
    EXPECT_EQ(p2.eta, p2.sliding_fraction) << mu;
    EXPECT_NEAR(p2.isostatic_margin / -one_minus_s, 1.0, 1e-13) << mu;
  }
  // At mu = inf every one of them is exactly 0.
  for (int d : {2, 3}) {
    const MaxwellPrediction p = predict_coordination(d, paper_kappa(d), INFINITY);
    EXPECT_EQ(p.sliding_fraction, 0.0);
    EXPECT_EQ(p.eta, 0.0);
    EXPECT_EQ(p.isostatic_margin, 0.0);
    EXPECT_EQ(p.z, d + 1.0);
  }
}

TEST(MaxwellCounting, EtaAndSlidingFractionFallMonotonically) {
  for (int d : {2, 3}) {
    double s_prev = 2.0, eta_prev = 2.0;
    for (double mu : log_grid(1e-5, 1e12, 171)) {
      const MaxwellPrediction p = predict_coordination(d, paper_kappa(d), mu);
      EXPECT_LT(p.sliding_fraction, s_prev);
      EXPECT_LT(p.eta, eta_prev);
      EXPECT_TRUE(p.eta >= 0.0 && p.eta <= 1.0 && p.sliding_fraction >= 0.0 && p.sliding_fraction <= 1.0);
      s_prev = p.sliding_fraction;
      eta_prev = p.eta;
    }
  }
}

TEST(MaxwellCounting, PaperNumbers) {
  // THEORY.md: 2D, kappa = 3.80, mu = 0.3: z = 3.142, generalised-isostatic bound 3.390.
  const MaxwellPrediction p = predict_coordination(2, 3.80, 0.3);
  EXPECT_NEAR(p.z, 3.142, 0.0005);
  EXPECT_NEAR(p.isostatic_bound, 3.390, 0.0005);
  EXPECT_LT(p.isostatic_margin, 0.0);
  // 2D breaks the bound at every 0 < mu < inf: with z = (4 + 2s)/(1 + s) and S = 1 - s the margin
  // z - 3 - S z/2 is exactly -S.
  for (double mu : log_grid(1e-4, 1e4, 41)) {
    const MaxwellPrediction q = predict_coordination(2, 3.8, mu);
    EXPECT_LT(q.isostatic_margin, 0.0) << mu;
    EXPECT_NEAR(q.isostatic_margin, -q.sliding_fraction, 1e-14) << mu;
  }
  // 3D breaks it for 4 < z < 4.5: the margin (z-4)(2z-9)/(3(z-3)) changes sign at z = 4.5, i.e.
  // x = 3/4, (kappa mu)^2 = x^3 / (3 - 3x) = 9/16, mu = 0.75/3.43 = 0.2187 ("mu > 0.22").
  const double mu_cross = 0.75 / 3.43;
  EXPECT_NEAR(critical_coordination(3, 3.43, mu_cross), 4.5, 1e-12);
  for (double mu : {0.01, 0.1, 0.2}) EXPECT_GT(predict_coordination(3, 3.43, mu).isostatic_margin, 0.0) << mu;
  for (double mu : {0.23, 1.0, 10.0, 1e3}) EXPECT_LT(predict_coordination(3, 3.43, mu).isostatic_margin, 0.0) << mu;
  // Song, Wang & Makse: phi = 0.634 at z = 6, 0.536 at z = 4
  EXPECT_NEAR(*predict_coordination(3, 3.43, 0.0).phi, 0.634, 0.0005);
  EXPECT_NEAR(*predict_coordination(3, 3.43, INFINITY).phi, 0.536, 0.0005);
  EXPECT_EQ(paper_kappa(2), 3.80);
  EXPECT_EQ(paper_kappa(3), 3.43);
}

TEST(MaxwellCounting, RejectsBadArguments) {
  EXPECT_THROW(critical_coordination(4, 3.43, 0.1), std::invalid_argument);
  EXPECT_THROW(critical_coordination(3, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(critical_coordination(3, INFINITY, 0.1), std::invalid_argument);
  EXPECT_THROW(critical_coordination(3, 3.43, -0.1), std::invalid_argument);
  EXPECT_THROW(critical_coordination(3, 3.43, NAN), std::invalid_argument);
  EXPECT_THROW(predict_coordination(1, 3.43, 0.1), std::invalid_argument);
  EXPECT_THROW(sliding_fraction(3, 3.43, 0.1, INFINITY), std::invalid_argument);
  EXPECT_THROW(collapse_factor(3, 6.5), std::invalid_argument);
}

// ---- force distributions ----

TEST(ForceDistributions, DensityOfStatesIsNormalisedAndIntegratesToTheCumulative) {
  for (int d : {2, 3}) {
    auto g = [d](double t) { return density_of_states(d, t); };
    EXPECT_NEAR(integrate(g, 0.0, kHalfPi), 1.0, 1e-10);
    for (double theta : {0.1, 0.5, 1.0, 1.4, kHalfPi}) {
      EXPECT_NEAR(angle_cumulative(d, theta), integrate(g, 0.0, theta), 1e-10) << d << " " << theta;
      EXPECT_NEAR(angle_cumulative(d, theta), std::pow(std::sin(theta), d - 1), 1e-15);
    }
    EXPECT_EQ(angle_cumulative(d, 0.0), 0.0);
    EXPECT_EQ(angle_cumulative(d, 2.0), 1.0);
    EXPECT_EQ(density_of_states(d, -0.1), 0.0);
    EXPECT_EQ(density_of_states(d, 1.6), 0.0);
  }
  EXPECT_NEAR(density_of_states(3, 0.7), 2.0 * std::sin(0.7) * std::cos(0.7), 1e-15);
  EXPECT_NEAR(density_of_states(2, 0.7), std::cos(0.7), 1e-15);
}

TEST(ForceDistributions, JointDensityIsNormalisedForEveryA) {
  for (int d : {2, 3})
    for (double a : {0.8, 16.0 / 9.0, 2.5}) {
      // integral over theta in [0, pi/2] and f in [0, inf) with the area element f df dtheta
      const double total = integrate(
          [&](double theta) {
            return integrate_half_line([&](double f) { return joint_force_density(d, a, f, theta) * f; }, 1e-12);
          },
          0.0, kHalfPi, 1e-10);
      EXPECT_NEAR(total, 1.0, 1e-8) << d << " " << a;
      for (double theta : {0.2, 0.9, 1.5})
        EXPECT_NEAR(joint_force_density(d, a, 1.3, theta) / density_of_states(d, theta),
                    joint_force_density_over_g(a, 1.3), 1e-14);
    }
  EXPECT_EQ(joint_force_density(3, 0.8, -1.0, 0.5), 0.0);
  EXPECT_THROW(joint_force_density(3, 0.0, 1.0, 0.5), std::invalid_argument);
}

TEST(ForceDistributions, MeanForcesByQuadrature) {
  for (int d : {2, 3})
    for (double a : {0.8, 16.0 / 9.0, std::numbers::pi * std::numbers::pi / 4.0}) {
      auto moment = [&](const std::function<double(double)>& weight) {
        return integrate(
            [&](double theta) {
              return integrate_half_line(
                  [&](double f) { return f * weight(theta) * joint_force_density(d, a, f, theta) * f; }, 1e-12);
            },
            0.0, kHalfPi, 1e-10);
      };
      const double fn = moment([](double t) { return std::cos(t); });
      const double ft = moment([](double t) { return std::sin(t); });
      EXPECT_NEAR(mean_normal_force(d, a), fn, 1e-8) << d << " " << a;
      EXPECT_NEAR(mean_tangential_force(d, a), ft, 1e-8) << d << " " << a;
      // the closed forms THEORY.md states
      if (d == 3) {
        EXPECT_NEAR(fn, 4.0 / (3.0 * std::sqrt(a)), 1e-8);
        EXPECT_NEAR(ft, 4.0 / (3.0 * std::sqrt(a)), 1e-8);
      } else {
        EXPECT_NEAR(fn, std::numbers::pi / (2.0 * std::sqrt(a)), 1e-8);
        EXPECT_NEAR(ft, 1.0 / std::sqrt(a), 1e-8);
        EXPECT_NEAR(fn / ft, std::numbers::pi / 2.0, 1e-8);
      }
    }
  EXPECT_NEAR(mean_normal_force(3, 16.0 / 9.0), 1.0, 1e-15);
  EXPECT_NEAR(mean_normal_force(2, std::numbers::pi * std::numbers::pi / 4.0), 1.0, 1e-15);
}

TEST(ForceDistributions, RatioDensityIsNormalisedWithItsCumulativeAndSlopes) {
  for (int d : {2, 3})
    for (double kappa : {3.43, 3.80, 1.0}) {
      auto p = [&](double u) { return ratio_density(d, kappa, u); };
      EXPECT_NEAR(integrate_half_line(p), 1.0, 1e-9) << d << " " << kappa;
      for (double u : {0.01, 0.1, 0.3, 1.0, 5.0}) {
        EXPECT_NEAR(ratio_cumulative(d, kappa, u), integrate(p, 0.0, u), 1e-10) << d << " " << u;
        const double ku = kappa * u;
        EXPECT_NEAR(ratio_cumulative(d, kappa, u), std::pow(ku / std::sqrt(1.0 + ku * ku), d - 1), 1e-15);
        // Eq. 1 with Eq. 2 (the change of variables theta = arctan(kappa u)):
        // P_inf(u) = kappa integral f_n P_inf(kappa u f_n, f_n) df_n, where in (f, theta) coordinates
        // f = f_n sqrt(1 + kappa^2 u^2) and P_inf(f_t, f_n) = P_inf(f, theta) (area element df_t df_n = f df dtheta)
        const double theta = std::atan(ku);
        const double via_eq1 = kappa * integrate_half_line([&](double fn) {
          return fn * joint_force_density(d, 0.8, fn * std::sqrt(1.0 + ku * ku), theta);
        });
        EXPECT_NEAR(ratio_density(d, kappa, u), via_eq1, 1e-8) << d << " " << u;
      }
      EXPECT_EQ(ratio_cumulative(d, kappa, INFINITY), 1.0);
      EXPECT_EQ(ratio_cumulative(d, kappa, 0.0), 0.0);
      EXPECT_EQ(ratio_density(d, kappa, INFINITY), 0.0);
      EXPECT_EQ(ratio_density(d, kappa, -1.0), 0.0);
      EXPECT_EQ(ratio_density(d, kappa, 1e300), 0.0);  // no overflow to NaN
      // log-log slopes (THEORY.md): 2D 0 / -3, 3D 1 / -3 at small / large u
      const double small = log_slope(1e-6, p(1e-6), 1e-5, p(1e-5));
      const double large = log_slope(1e5, p(1e5), 1e6, p(1e6));
      EXPECT_NEAR(small, d == 2 ? 0.0 : 1.0, 1e-6);
      EXPECT_NEAR(large, -3.0, 1e-6);
    }
}

TEST(ForceDistributions, CollapseCurveIntegratesToOneMinusS) {
  for (int d : {2, 3})
    for (double mu : {0.05, 0.3, 2.0}) {
      const MaxwellPrediction p = predict_coordination(d, paper_kappa(d), mu);
      const double inside = integrate([&](double u) { return ratio_collapse_curve(d, p.kappa, p.lambda, u); }, 0.0, mu);
      EXPECT_NEAR(inside, 1.0 - p.sliding_fraction, 1e-10) << d << " " << mu;
      EXPECT_NEAR(ratio_collapse_curve(d, p.kappa, p.lambda, 0.7),
                  p.lambda * p.lambda * ratio_density(d, p.kappa, p.lambda * 0.7), 1e-15);
    }
  EXPECT_THROW(ratio_collapse_curve(3, 3.43, 0.5, 1.0), std::invalid_argument);
  EXPECT_THROW(ratio_density(3, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(density_of_states(1, 0.5), std::invalid_argument);
}

TEST(ForceDistributions, SinArctanHasNoOverflow) {
  EXPECT_EQ(sin_arctan(0.0), 0.0);
  EXPECT_EQ(sin_arctan(INFINITY), 1.0);
  EXPECT_EQ(sin_arctan(1e300), 1.0);
  EXPECT_EQ(sin_arctan(1e-300), 1e-300);
  for (double x : {0.01, 0.5, 1.0, 2.0, 100.0}) EXPECT_NEAR(sin_arctan(x), std::sin(std::atan(x)), 1e-15);
}

}  // namespace
}  // namespace granjam::theory
