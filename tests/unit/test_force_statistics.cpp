// The force-statistics analysis (analysis/force_statistics.hpp) against known answers: contact
// forces drawn from the paper's own P_inf(f, theta) = a g(theta) exp(-sqrt(a) f) by inverse-CDF
// sampling (theta = arcsin(U^(1/(d-1))), f ~ Gamma(2, 1/sqrt a)), with a known kappa. The analysis
// must recover kappa, the tail a, the slopes of P_inf(u) (+1 / -3 in 3D, 0 / -3 in 2D) and the
// cumulative sin^(d-1) theta within their statistical errors. THEORY.md: with sample-mean
// normalisation the 3D law is self-consistent only for a = 16/9 (and any a then reads as 16/9);
// in 2D <f_n>/<f_t> = pi/2 for every a, so 2D samples are normalised by the generator's scales.
// Also: the stretched exponential of a drawn exp(-c f^beta), the sliding fraction and peak of a
// sample capped at the Coulomb limit, the collapse distance of a sample drawn from the collapse,
// and the histogram and fit primitives on exact inputs.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "granjam/analysis/fits.hpp"
#include "granjam/analysis/force_statistics.hpp"
#include "granjam/analysis/histogram.hpp"
#include "granjam/theory/force_distributions.hpp"

namespace granjam::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

/// Normalised forces (f_n, f_t) drawn from P_inf(f, theta) of dimension `dim` and tail `a`.
struct Drawn {
  std::vector<double> fn, ft;
};
Drawn draw_paper_law(int dim, double a, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Drawn d;
  for (std::size_t i = 0; i < n; ++i) {
    // P_<(theta) = sin^(d-1) theta inverted; the radial marginal a f exp(-sqrt(a) f) is Gamma(2).
    const double theta = std::asin(std::pow(uniform(rng), 1.0 / (dim - 1)));
    const double f = -(std::log1p(-uniform(rng)) + std::log1p(-uniform(rng))) / std::sqrt(a);
    d.fn.push_back(f * std::cos(theta));
    d.ft.push_back(f * std::sin(theta));
  }
  return d;
}

/// Newtons: F_n = f_n F0 and |F_t| = f_t F0 / kappa0, split into `packings` samples.
std::vector<ForceSample> as_packings(const Drawn& d, double F0, double kappa0, std::size_t packings) {
  std::vector<ForceSample> out(packings);
  for (std::size_t i = 0; i < d.fn.size(); ++i) {
    out[i % packings].normal.push_back(d.fn[i] * F0);
    out[i % packings].tangential.push_back(d.ft[i] * F0 / kappa0);
  }
  return out;
}

/// |x - expected| within `sigmas` of the estimate's error (which must exist).
void expect_within(const Estimate& e, double expected, double sigmas, const char* what) {
  ASSERT_TRUE(e.defined()) << what;
  ASSERT_TRUE(e.error > 0.0) << what;
  EXPECT_LT(std::abs(e.value - expected), sigmas * e.error) << what << " = " << e.value << " +- " << e.error
                                                             << ", expected " << expected;
}

ForceStatisticsSettings infinite_friction(int dim) {
  ForceStatisticsSettings s;
  s.dim = dim;
  s.mu = INFINITY;
  // Fit ranges where the exact P_inf(u) is within 1 % of its asymptotes' slopes (THEORY.md):
  // local slope 1 - 4 k^2u^2/(1 + k^2u^2) in 3D, -3 k^2u^2/(1 + k^2u^2) in 2D.
  s.small_ratio_max = 0.05;
  s.large_ratio_min = 20.0;
  s.bootstrap_resamples = 40;
  return s;
}

TEST(ForceStatistics, RecoversThePaperLawIn3D) {
  // a = 16/9: the law with unit means, so sample-mean normalisation returns the generator's forces.
  const double a = 16.0 / 9.0, kappa0 = 3.43;
  const Drawn d = draw_paper_law(3, a, 400000, 11);
  const ForceStatistics st = force_statistics(as_packings(d, 2.0e-3, kappa0, 8), infinite_friction(3));
  EXPECT_EQ(st.error_method, "jackknife over 8 packings");
  expect_within(st.fits.kappa, kappa0, 4.0, "kappa");
  expect_within(st.fits.tail_a, a, 4.0, "a from the decay");
  expect_within(st.fits.tail_amplitude, a, 4.0, "a from the amplitude");
  // The log-log slopes, allowing the 1 % curvature left in the fit ranges.
  expect_within(st.fits.small_ratio_slope, 1.0, 4.0 + 0.02 / st.fits.small_ratio_slope.error, "small-u slope");
  expect_within(st.fits.large_ratio_slope, -3.0, 4.0 + 0.03 / st.fits.large_ratio_slope.error, "large-u slope");
  // Kolmogorov–Smirnov: below the 99.9 % critical value 1.95 / sqrt(N) of a true law.
  EXPECT_LT(st.fits.angle_ks_distance.value, 1.95 / std::sqrt(400000.0));
  // Nothing slides at mu = inf.
  ASSERT_EQ(st.fits.sliding_fraction.size(), 3u);
  EXPECT_EQ(st.fits.sliding_fraction[0].value, 0.0);
  EXPECT_FALSE(st.fits.sliding_peak.defined());
  // Read as if mu were 1: the continuum passes u = 1 but nothing piles up there, so no peak.
  ForceStatisticsSettings at_one = infinite_friction(3);
  at_one.mu = 1.0;
  EXPECT_FALSE(force_statistics(as_packings(d, 2.0e-3, kappa0, 8), at_one).fits.sliding_peak.defined());
  // P(f, theta)/g(theta) per theta bin against the bin mean of a exp(-sqrt(a) f), in 3D (g = 2 sin cos).
  const ForceDistributions& dist = st.distributions;
  for (std::size_t j = 0; j < dist.by_angle.size(); ++j)
    for (std::size_t k = 5; k < 20; ++k) {
      const double lo = dist.by_angle[j].bins.lower(k), hi = dist.by_angle[j].bins.upper(k), r = std::sqrt(a);
      auto prim = [&](double f) { return -a * std::exp(-r * f) * (f / r + 1.0 / a); };
      const double expected = (prim(hi) - prim(lo)) / (0.5 * (hi * hi - lo * lo));
      EXPECT_NEAR(force_angle_density_over_g(dist, j, k) / expected, 1.0, 5.0 / std::sqrt(dist.by_angle[j].counts[k]))
          << j << " " << k;
    }
}

TEST(ForceStatistics, SampleMeanNormalisationReadsEveryAAs16Over9In3D) {
  // THEORY.md: scaling both forces by their common mean 4/(3 sqrt a) turns any a into 16/9.
  const Drawn d = draw_paper_law(3, 0.8, 300000, 12);
  const ForceStatistics st = force_statistics(as_packings(d, 1.0, 3.43, 6), infinite_friction(3));
  expect_within(st.fits.tail_a, 16.0 / 9.0, 4.0, "a after normalisation");
}

TEST(ForceStatistics, RecoversThePaperLawIn2DWithTheGeneratorsScales) {
  // In 2D <f_n>/<f_t> = pi/2 for every a: normalise by the generator's scales, and expect the
  // measured kappa to be kappa0 pi/2.
  const double a = 0.8, kappa0 = 3.80, F0 = 1.0e3;
  const Drawn d = draw_paper_law(2, a, 400000, 13);
  const std::vector<ForceSample> packings = as_packings(d, F0, kappa0, 8);
  const std::vector<ForceScales> scales(8, ForceScales{F0, F0 / kappa0});
  const ForceStatistics st = force_statistics(packings, infinite_friction(2), scales);
  expect_within(st.fits.kappa, kappa0 * kPi / 2.0, 4.0, "kappa");
  expect_within(st.fits.tail_a, a, 4.0, "a from the decay");
  expect_within(st.fits.tail_amplitude, a, 4.0, "a from the amplitude");
  expect_within(st.fits.small_ratio_slope, 0.0, 4.0 + 0.01 / st.fits.small_ratio_slope.error, "small-u slope");
  expect_within(st.fits.large_ratio_slope, -3.0, 4.0 + 0.03 / st.fits.large_ratio_slope.error, "large-u slope");
  EXPECT_LT(st.fits.angle_ks_distance.value, 1.95 / std::sqrt(400000.0));
  // P(f, theta)/g(theta) is the same in every theta bin: each bin's value at f in [1, 2)
  // agrees with a exp(-sqrt(a) f) averaged over the bin's area element.
  const ForceDistributions& dist = st.distributions;
  for (std::size_t j = 0; j < dist.by_angle.size(); ++j)
    for (std::size_t k = 10; k < 20; ++k) {
      const double lo = dist.by_angle[j].bins.lower(k), hi = dist.by_angle[j].bins.upper(k);
      // integral of a exp(-sqrt a f) f df over [lo, hi] / ((hi^2 - lo^2) / 2)
      const double r = std::sqrt(a);
      auto prim = [&](double f) { return -a * std::exp(-r * f) * (f / r + 1.0 / a); };
      const double expected = (prim(hi) - prim(lo)) / (0.5 * (hi * hi - lo * lo));
      const double n = dist.by_angle[j].counts[k];
      EXPECT_NEAR(force_angle_density_over_g(dist, j, k) / expected, 1.0, 5.0 / std::sqrt(n)) << j << " " << k;
    }
}

TEST(ForceStatistics, BootstrapErrorsForFewPackingsAndTheyScaleWithTheSample) {
  const Drawn big = draw_paper_law(3, 16.0 / 9.0, 80000, 14), small = draw_paper_law(3, 16.0 / 9.0, 20000, 15);
  ForceStatisticsSettings s = infinite_friction(3);
  const ForceStatistics b = force_statistics(as_packings(big, 1.0, 3.43, 1), s);
  const ForceStatistics t = force_statistics(as_packings(small, 1.0, 3.43, 1), s);
  EXPECT_EQ(b.error_method, "bootstrap over contacts (40 resamples)");
  EXPECT_EQ(force_statistics(as_packings(small, 1.0, 3.43, 2), s).error_method, "jackknife over 2 packings");
  // Standard errors fall as 1/sqrt(N): a factor of 2 for 4x the contacts (within bootstrap noise).
  const double ratio = t.fits.kappa.error / b.fits.kappa.error;
  EXPECT_GT(ratio, 1.4);
  EXPECT_LT(ratio, 2.8);
  // The same inputs and seed give the same bits.
  const ForceStatistics again = force_statistics(as_packings(big, 1.0, 3.43, 1), s);
  EXPECT_EQ(again.fits.kappa.error, b.fits.kappa.error);
  EXPECT_EQ(again.fits.tail_a.value, b.fits.tail_a.value);
}

TEST(ForceStatistics, StretchedExponentialTailOfTheNormalForces) {
  // f_n with density proportional to exp(-c f^beta): f = (G / c)^(1/beta), G ~ Gamma(1/beta).
  const double beta = 1.65, c = 1.2;
  std::mt19937_64 rng(16);
  std::gamma_distribution<double> gamma(1.0 / beta, 1.0);
  ForceSample sample;
  for (int i = 0; i < 300000; ++i) {
    sample.normal.push_back(std::pow(gamma(rng) / c, 1.0 / beta));
    sample.tangential.push_back(0.0);  // mu = 0
  }
  std::vector<ForceSample> packings(6);
  for (std::size_t i = 0; i < sample.size(); ++i) {
    packings[i % 6].normal.push_back(sample.normal[i]);
    packings[i % 6].tangential.push_back(0.0);
  }
  ForceStatisticsSettings s;
  s.dim = 3;
  s.mu = 0.0;
  s.tail_min = 0.5;
  const ForceStatistics st = force_statistics(packings, s);
  // The exponent does not change when the forces are scaled by their mean.
  expect_within(st.fits.stretched_beta, beta, 4.0, "beta");
  // Nothing is defined that needs tangential forces, and S is undefined at mu = 0.
  EXPECT_FALSE(st.fits.kappa.defined());
  EXPECT_FALSE(st.fits.tail_a.defined());
  EXPECT_FALSE(st.fits.small_ratio_slope.defined());
  EXPECT_FALSE(st.fits.sliding_fraction[0].defined());
}

/// u drawn from the collapse lambda^2 P_inf(lambda u) on [0, mu), the rest (S) exactly at mu.
std::vector<ForceSample> collapse_sample(int dim, double kappa, double lambda, double mu, std::size_t n,
                                         std::uint64_t seed, std::size_t packings) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double below = lambda * theory::ratio_cumulative(dim, kappa, lambda * mu);  // 1 - S
  std::vector<ForceSample> out(packings);
  for (std::size_t i = 0; i < n; ++i) {
    double u = mu;
    if (uniform(rng) < below) {
      // v = lambda u from P_inf truncated to v < lambda mu: C(v) = (kv / sqrt(1 + k^2 v^2))^(d-1).
      const double s = std::pow(uniform(rng) * theory::ratio_cumulative(dim, kappa, lambda * mu), 1.0 / (dim - 1));
      u = s / std::sqrt(1.0 - s * s) / kappa / lambda;
    }
    const double Fn = 1.0 + uniform(rng);
    out[i % packings].normal.push_back(Fn);
    out[i % packings].tangential.push_back(u * Fn);
  }
  return out;
}

TEST(ForceStatistics, SlidingFractionPeakAndCollapseDistance) {
  const int dim = 3;
  const double kappa = 3.43, mu = 0.3, lambda = 1.4;
  const std::size_t n = 200000;
  ForceStatisticsSettings s;
  s.dim = dim;
  s.mu = mu;
  const auto packings = collapse_sample(dim, kappa, lambda, mu, n, 17, 5);
  const ForceStatistics st = force_statistics(packings, s);
  // S(eps_s) counts the contacts at mu and those of the continuum within eps_s of it.
  for (std::size_t k = 0; k < s.sliding_tolerances.size(); ++k) {
    const double S = 1.0 - lambda * theory::ratio_cumulative(dim, kappa, lambda * (1.0 - s.sliding_tolerances[k]) * mu);
    EXPECT_NEAR(st.fits.sliding_fraction[k].value, S, 4.0 * std::sqrt(S * (1.0 - S) / n)) << s.sliding_tolerances[k];
  }
  // The peak sits within a fine bin (1/100 decade) of u = mu.
  ASSERT_TRUE(st.fits.sliding_peak.defined());
  EXPECT_NEAR(std::log10(st.fits.sliding_peak.value / mu), 0.0, 0.01);
  // Drawn from the collapse, the measured P_mu(u) lies on it (statistical noise only); with the
  // wrong lambda it does not.
  const double right = collapse_distance(st.distributions.ratio, s, kappa, lambda);
  const double wrong = collapse_distance(st.distributions.ratio, s, kappa, 1.25 * lambda);
  EXPECT_LT(right, 0.05);
  EXPECT_GT(wrong, 4.0 * right);
}

TEST(ForceStatistics, ContactsAtTheCapSlideAsInTheNetworkCountAtZeroTolerance) {
  // Springs capped at the Coulomb limit store |F_t| = fl(mu F_n). `granjam info` counts them with
  // |F_t| >= (1 - eps_s) mu F_n (network_statistics.hpp); the force statistics must count the same
  // contacts: through u = |F_t|/F_n, 0.9 % of them rounded below mu and were lost at eps_s = 0.
  const double mu = 0.3;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> force(1e-3, 10.0);
  std::vector<ForceSample> packings(1);
  std::size_t rounded_below = 0;
  for (int c = 0; c < 20000; ++c) {
    const double Fn = force(rng);
    packings[0].normal.push_back(Fn);
    packings[0].tangential.push_back(mu * Fn);
    rounded_below += (mu * Fn) / Fn < mu ? 1 : 0;
  }
  ASSERT_GT(rounded_below, 0u) << "the sample must hold contacts whose ratio rounds below mu";
  ForceStatisticsSettings s;
  s.dim = 3;
  s.mu = mu;
  s.sliding_tolerances = {0.0};
  s.bootstrap_resamples = 2;
  const ForceStatistics st = force_statistics(packings, s);
  EXPECT_EQ(st.fits.sliding_fraction[0].value, 1.0);
  for (std::size_t c = 0; c < packings[0].size(); ++c)
    EXPECT_TRUE(at_coulomb_limit(packings[0].tangential[c], packings[0].normal[c], mu, 0.0));
}

TEST(Histogram, DensityIntegratesToTheFractionInsideAndBinsLocate) {
  const Bins lin = linear_bins(0.0, 2.0, 4);
  EXPECT_EQ(lin.locate(0.0), 0u);
  EXPECT_EQ(lin.locate(0.49999), 0u);
  EXPECT_EQ(lin.locate(0.5), 1u);
  EXPECT_EQ(lin.locate(2.0), 4u);  // outside
  EXPECT_EQ(lin.locate(-1e-12), 4u);
  const Histogram h = histogram({0.1, 0.2, 0.7, 1.9, 3.0}, lin);
  EXPECT_DOUBLE_EQ(h.density(0), 2.0 / (5 * 0.5));
  double integral = 0.0;
  for (std::size_t k = 0; k < h.bins.size(); ++k) integral += h.density(k) * h.bins.width(k);
  EXPECT_DOUBLE_EQ(integral, 4.0 / 5.0);
  const Bins log = logarithmic_bins(1e-2, 1e2, 5);
  EXPECT_EQ(log.size(), 20u);
  EXPECT_NEAR(log.centre(0), std::pow(10.0, -2.0 + 0.1), 1e-15);
  EXPECT_EQ(log.locate(0.0), log.size());
}

TEST(Fits, ExactLinesPowerLawsAndStretchedExponentials) {
  const LineFit line = fit_line({0, 1, 2, 3}, {1, 3, 5, 7}, {1, 1, 1, 1});
  EXPECT_NEAR(line.slope, 2.0, 1e-14);
  EXPECT_NEAR(line.intercept, 1.0, 1e-14);
  // A histogram whose counts follow x^-3 exactly on logarithmic bins (bin integrals).
  Histogram h;
  h.bins = logarithmic_bins(1.0, 100.0, 10);
  h.total = 1.0;
  for (std::size_t k = 0; k < h.bins.size(); ++k) {
    const double lo = h.bins.lower(k), hi = h.bins.upper(k);
    h.counts.push_back(1e6 * 0.5 * (1.0 / (lo * lo) - 1.0 / (hi * hi)));
  }
  EXPECT_NEAR(fit_power_law(h, FitRange{1.0, 100.0, 0.0}).slope, -3.0, 1e-12);
  // Exact exp(-c x^beta) at the bin centres.
  Histogram e;
  e.bins = linear_bins(0.0, 5.0, 50);
  e.total = 1.0;
  for (std::size_t k = 0; k < e.bins.size(); ++k)
    e.counts.push_back(1e6 * e.bins.width(k) * std::exp(-0.7 * std::pow(e.bins.centre(k), 1.65)));
  const StretchedExponentialFit se = fit_stretched_exponential(e, FitRange{0.5, 5.0, 0.0});
  EXPECT_NEAR(se.beta, 1.65, 1e-6);
  EXPECT_NEAR(se.c, 0.7, 1e-6);
  // An exponent beyond the grid [0.3, 4] is no fit, not the edge value.
  Histogram steep = e;
  for (std::size_t k = 0; k < steep.bins.size(); ++k)
    steep.counts[k] = 1e6 * steep.bins.width(k) * std::exp(-0.7 * std::pow(steep.bins.centre(k) / 2.0, 6.0));
  EXPECT_FALSE(fit_stretched_exponential(steep, FitRange{0.5, 5.0, 0.0}).ok());
  EXPECT_TRUE(std::isnan(kolmogorov_smirnov_distance({}, [](double x) { return x; })));
  // KS distance of a sample from its own law is small, from a shifted law large.
  std::vector<double> uniform;
  for (int i = 0; i < 1000; ++i) uniform.push_back((i + 0.5) / 1000.0);
  EXPECT_LT(kolmogorov_smirnov_distance(uniform, [](double x) { return x; }), 1e-3 + 1e-12);
  EXPECT_NEAR(kolmogorov_smirnov_distance(uniform, [](double x) { return x * x; }), 0.25, 1e-3);
}

}  // namespace
}  // namespace granjam::analysis
