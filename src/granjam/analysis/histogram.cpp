// Histograms of contact-force samples (histogram.hpp; docs/force-statistics.md, F1-F2).
#include "granjam/analysis/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granjam::analysis {

double Bins::centre(std::size_t k) const {
  return logarithmic ? std::sqrt(edges[k] * edges[k + 1]) : 0.5 * (edges[k] + edges[k + 1]);
}

std::size_t Bins::locate(double x) const {
  if (edges.size() < 2 || !(x >= edges.front()) || !(x < edges.back())) return size();
  // upper_bound finds the first edge > x; the bin is the one before it.
  const auto it = std::upper_bound(edges.begin(), edges.end(), x);
  return static_cast<std::size_t>(it - edges.begin()) - 1;
}

Bins linear_bins(double lo, double hi, std::size_t count) {
  if (!(hi > lo) || count == 0) throw std::invalid_argument("linear_bins: need lo < hi and at least one bin");
  Bins b;
  for (std::size_t k = 0; k <= count; ++k) b.edges.push_back(lo + (hi - lo) * static_cast<double>(k) / count);
  return b;
}

Bins logarithmic_bins(double lo, double hi, std::size_t per_decade) {
  if (!(lo > 0.0) || !(hi > lo) || per_decade == 0)
    throw std::invalid_argument("logarithmic_bins: need 0 < lo < hi and at least one bin per decade");
  Bins b;
  b.logarithmic = true;
  const double l0 = std::log10(lo), l1 = std::log10(hi);
  const auto count = static_cast<std::size_t>(std::ceil((l1 - l0) * per_decade - 1e-9));
  for (std::size_t k = 0; k <= count; ++k)
    b.edges.push_back(std::pow(10.0, l0 + static_cast<double>(k) / per_decade));
  b.edges.back() = std::max(b.edges.back(), hi);
  return b;
}

double Histogram::density(std::size_t k) const {
  return total > 0.0 ? counts[k] / (total * bins.width(k)) : 0.0;
}

double Histogram::density_error(std::size_t k) const {
  return total > 0.0 ? std::sqrt(counts[k]) / (total * bins.width(k)) : 0.0;
}

Histogram histogram(const std::vector<double>& sample, const Bins& bins) {
  Histogram h;
  h.bins = bins;
  h.counts.assign(bins.size(), 0.0);
  h.total = static_cast<double>(sample.size());
  for (double x : sample) {
    const std::size_t k = bins.locate(x);
    if (k < bins.size()) h.counts[k] += 1.0;
  }
  return h;
}

double Histogram2D::density(std::size_t k, std::size_t l) const {
  return total > 0.0 ? count(k, l) / (total * x.width(k) * y.width(l)) : 0.0;
}

Histogram2D histogram2d(const std::vector<double>& x, const std::vector<double>& y, const Bins& bx, const Bins& by) {
  if (x.size() != y.size()) throw std::invalid_argument("histogram2d: samples of different lengths");
  Histogram2D h;
  h.x = bx;
  h.y = by;
  h.counts.assign(bx.size() * by.size(), 0.0);
  h.total = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::size_t k = bx.locate(x[i]), l = by.locate(y[i]);
    if (k < bx.size() && l < by.size()) h.counts[k * by.size() + l] += 1.0;
  }
  return h;
}

}  // namespace granjam::analysis
