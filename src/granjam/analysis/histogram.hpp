// Histograms of contact-force samples: bins (linear or logarithmic), counts, and the probability
// density with its Poisson error. Definitions (F1)-(F2): docs/force-statistics.md.
#pragma once

#include <cstddef>
#include <vector>

namespace granjam::analysis {

/// Contiguous bins given by their edges e_0 < e_1 < ... < e_K; bin k is [e_k, e_{k+1}).
struct Bins {
  std::vector<double> edges;
  bool logarithmic = false;  ///< the bin centre is the geometric mean of its edges

  std::size_t size() const { return edges.empty() ? 0 : edges.size() - 1; }
  double lower(std::size_t k) const { return edges[k]; }
  double upper(std::size_t k) const { return edges[k + 1]; }
  double width(std::size_t k) const { return edges[k + 1] - edges[k]; }
  /// Arithmetic centre, or geometric centre for logarithmic bins.
  double centre(std::size_t k) const;
  /// The bin holding x, or size() when x lies outside [e_0, e_K).
  std::size_t locate(double x) const;
};

/// `count` equal bins on [lo, hi).
Bins linear_bins(double lo, double hi, std::size_t count);
/// Bins equal in log10 on [lo, hi), `per_decade` of them per factor of 10 (lo > 0).
Bins logarithmic_bins(double lo, double hi, std::size_t per_decade);

/// Counts of a sample in bins. The density is normalised by the whole sample, values outside
/// the bins included (F1):  p_k = n_k / (N w_k),  error sqrt(n_k) / (N w_k).
struct Histogram {
  Bins bins;
  std::vector<double> counts;
  double total = 0.0;  ///< N, every value of the sample

  double density(std::size_t k) const;
  double density_error(std::size_t k) const;
};

Histogram histogram(const std::vector<double>& sample, const Bins& bins);

/// Two-dimensional counts on bins x (rows) and y (columns), density n_kl / (N w_k w_l) (F2).
struct Histogram2D {
  Bins x, y;
  std::vector<double> counts;  ///< row-major, x index first
  double total = 0.0;

  double count(std::size_t k, std::size_t l) const { return counts[k * y.size() + l]; }
  double density(std::size_t k, std::size_t l) const;
};

Histogram2D histogram2d(const std::vector<double>& x, const std::vector<double>& y, const Bins& bx, const Bins& by);

}  // namespace granjam::analysis
