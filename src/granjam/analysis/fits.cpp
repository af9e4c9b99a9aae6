// Least-squares fits of histogram densities (fits.hpp; docs/force-statistics.md, F3-F6).
#include "granjam/analysis/fits.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granjam::analysis {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w) {
  if (x.size() != y.size() || x.size() != w.size()) throw std::invalid_argument("fit_line: arrays of different lengths");
  // (F3) normal equations of sum w (y - a - b x)^2, centred on the weighted mean of x.
  LineFit fit;
  double sw = 0.0, swx = 0.0, swy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(w[i] > 0.0)) continue;
    sw += w[i];
    swx += w[i] * x[i];
    swy += w[i] * y[i];
    ++fit.points;
  }
  if (fit.points < 2) {
    fit.points = 0;
    return fit;
  }
  const double xm = swx / sw, ym = swy / sw;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(w[i] > 0.0)) continue;
    sxx += w[i] * (x[i] - xm) * (x[i] - xm);
    sxy += w[i] * (x[i] - xm) * (y[i] - ym);
  }
  if (!(sxx > 0.0)) {
    fit.points = 0;
    return fit;
  }
  fit.slope = sxy / sxx;
  fit.intercept = ym - fit.slope * xm;
  fit.slope_error = std::sqrt(1.0 / sxx);
  fit.intercept_error = std::sqrt(1.0 / sw + xm * xm / sxx);
  return fit;
}

namespace {

/// Bins of `h` inside `range`, as (centre transform, ln density, count).
template <class Transform>
LineFit fit_log_density(const Histogram& h, const FitRange& range, Transform t) {
  std::vector<double> x, y, w;
  for (std::size_t k = 0; k < h.bins.size(); ++k) {
    const double c = h.bins.centre(k);
    if (!range.holds(h.bins, k) || h.counts[k] < range.min_count || h.counts[k] <= 0.0) continue;
    x.push_back(t(c));
    y.push_back(std::log(h.density(k)));
    w.push_back(h.counts[k]);
  }
  return fit_line(x, y, w);
}

/// Weighted squares of ln p = ln A - c x^beta for one beta, with ln A and c from the linear fit.
double stretched_residual(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w,
                          double beta, LineFit* out) {
  std::vector<double> xb(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) xb[i] = std::pow(x[i], beta);
  const LineFit f = fit_line(xb, y, w);
  if (out) *out = f;
  if (f.points == 0) return INFINITY;
  double r = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = y[i] - f.intercept - f.slope * xb[i];
    r += w[i] * e * e;
  }
  return r;
}

}  // namespace

LineFit fit_power_law(const Histogram& h, const FitRange& range) {
  // (F4) ln p = ln A + s ln x.
  return fit_log_density(h, range, [](double c) { return std::log(c); });
}

LineFit fit_exponential(const Histogram& h, const FitRange& range) {
  // (F5) ln p = ln A - b x.
  return fit_log_density(h, range, [](double c) { return c; });
}

LineFit fit_exponential(const std::vector<double>& x, const std::vector<double>& p, const std::vector<double>& n,
                        const FitRange& range) {
  std::vector<double> xs, ys, ws;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] < range.lo || x[k] > range.hi || n[k] < range.min_count || !(p[k] > 0.0)) continue;  // centres given
    xs.push_back(x[k]);
    ys.push_back(std::log(p[k]));
    ws.push_back(n[k]);
  }
  return fit_line(xs, ys, ws);
}

StretchedExponentialFit fit_stretched_exponential(const Histogram& h, const FitRange& range, double beta_min,
                                                  double beta_max) {
  // (F6) ln p = ln A - c x^beta: a grid in beta, then golden-section refinement of the best cell.
  std::vector<double> x, y, w;
  for (std::size_t k = 0; k < h.bins.size(); ++k) {
    const double c = h.bins.centre(k);
    if (!range.holds(h.bins, k) || h.counts[k] < range.min_count || h.counts[k] <= 0.0 || !(c > 0.0)) continue;
    x.push_back(c);
    y.push_back(std::log(h.density(k)));
    w.push_back(h.counts[k]);
  }
  StretchedExponentialFit fit;
  if (x.size() < 4) return fit;
  const int grid = 200;
  const double step = (beta_max - beta_min) / grid;
  int best = 0;
  double best_r = INFINITY;
  for (int g = 0; g <= grid; ++g) {
    const double r = stretched_residual(x, y, w, beta_min + g * step, nullptr);
    if (r < best_r) best_r = r, best = g;
  }
  // A minimum on the edge of the grid is no fit: the exponent lies outside [beta_min, beta_max].
  if (best == 0 || best == grid) return fit;
  double a = beta_min + (best - 1) * step, b = beta_min + (best + 1) * step;
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  double c1 = b - golden * (b - a), c2 = a + golden * (b - a);
  double r1 = stretched_residual(x, y, w, c1, nullptr), r2 = stretched_residual(x, y, w, c2, nullptr);
  for (int it = 0; it < 60; ++it) {
    if (r1 < r2) {
      b = c2, c2 = c1, r2 = r1;
      c1 = b - golden * (b - a);
      r1 = stretched_residual(x, y, w, c1, nullptr);
    } else {
      a = c1, c1 = c2, r1 = r2;
      c2 = a + golden * (b - a);
      r2 = stretched_residual(x, y, w, c2, nullptr);
    }
  }
  LineFit line;
  fit.beta = 0.5 * (a + b);
  stretched_residual(x, y, w, fit.beta, &line);
  fit.c = -line.slope;
  fit.amplitude = std::exp(line.intercept);
  fit.points = x.size();
  return fit;
}

double kolmogorov_smirnov_distance(std::vector<double> sample, const std::function<double(double)>& cdf) {
  if (sample.empty()) return NAN;
  std::sort(sample.begin(), sample.end());
  const double n = static_cast<double>(sample.size());
  double d = 0.0;
  for (std::size_t i = 0; i < sample.size(); ++i) {
    const double f = cdf(sample[i]);
    d = std::max({d, (i + 1) / n - f, f - i / n});
  }
  return d;
}

}  // namespace granjam::analysis
