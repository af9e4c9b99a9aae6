// Least-squares fits of histogram densities: power laws (log-log slopes), exponential and
// stretched-exponential tails, and the Kolmogorov–Smirnov distance of a sample from a law.
// Definitions (F3)-(F6): docs/force-statistics.md.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "granjam/analysis/histogram.hpp"

namespace granjam::analysis {

/// y = intercept + slope x by weighted least squares, weights w_i = 1 / var(y_i) (F3). The
/// errors are the standard errors of that model; `points` is how many entered.
struct LineFit {
  double slope = 0.0, intercept = 0.0;
  double slope_error = 0.0, intercept_error = 0.0;
  std::size_t points = 0;
  bool ok() const { return points >= 3; }
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w);

/// Which bins of a histogram enter a fit: bins lying wholly inside [lo, hi] (both edges) with at
/// least `min_count` counts. (For densities given by centres only, the centre must lie inside.)
struct FitRange {
  double lo = 0.0, hi = 0.0;
  double min_count = 10.0;
  bool holds(const Bins& b, std::size_t k) const { return b.lower(k) >= lo && b.upper(k) <= hi; }
};

/// p ~ x^s on the bins of `range` (F4): ln p against ln x, each bin weighted by its count
/// (var ln p = 1 / n for Poisson counts). The slope is the exponent s.
LineFit fit_power_law(const Histogram& h, const FitRange& range);

/// p = A exp(-b x) on the bins of `range` (F5): ln p against x, weights n. slope = -b.
LineFit fit_exponential(const Histogram& h, const FitRange& range);
/// The same for densities given bin by bin (centres x, densities p, counts n).
LineFit fit_exponential(const std::vector<double>& x, const std::vector<double>& p, const std::vector<double>& n,
                        const FitRange& range);

/// p = A exp(-c x^beta) on the bins of `range` (F6): for every beta on a grid the fit is linear
/// in (ln A, c); the beta of least weighted squares is refined by golden-section search. A best
/// grid point on either end of [beta_min, beta_max] is no fit (points = 0).
struct StretchedExponentialFit {
  double beta = 0.0, c = 0.0, amplitude = 0.0;
  std::size_t points = 0;
  bool ok() const { return points >= 4; }
};
StretchedExponentialFit fit_stretched_exponential(const Histogram& h, const FitRange& range, double beta_min = 0.3,
                                                  double beta_max = 4.0);

/// sup_x |F_sample(x) - F(x)| over the sorted sample (both one-sided gaps at every point); NaN
/// for an empty sample.
double kolmogorov_smirnov_distance(std::vector<double> sample, const std::function<double(double)>& cdf);

}  // namespace granjam::analysis
