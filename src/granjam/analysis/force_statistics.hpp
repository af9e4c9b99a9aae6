// Force statistics of the paper (Wang, Song, Briscoe, Wang & Makse): kappa = <F_n>/<|F_t|>, the
// force ratio distribution P_mu(u) with its two power-law slopes and the sliding peak, the joint
// P(f_t, f_n), P(f, theta)/g(theta) and its exponential tail, P(f_n) and P(f_t) with the
// stretched-exponential tail, the angular cumulative against sin^(d-1), the sliding fraction,
// and the distance of P_mu(u) from the scaling collapse. Several packings are superposed; every
// fitted number carries an error from the spread between packings (jackknife) or, for a single
// packing, from a bootstrap over contacts. Definitions (F1)-(F14):
// docs/force-statistics.md.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "granjam/analysis/contact_network.hpp"
#include "granjam/analysis/fits.hpp"
#include "granjam/analysis/histogram.hpp"
#include "granjam/analysis/network_statistics.hpp"

namespace granjam::analysis {

/// Force magnitudes of the backbone contacts of one packing (rattlers and contacts that bear no
/// force left out): F_n and |F_t| [N].
struct ForceSample {
  std::vector<double> normal, tangential;
  std::size_t size() const { return normal.size(); }
};

template <int D>
ForceSample backbone_force_sample(const ContactNetwork<D>& net, const RattlerAnalysis& r);

/// Scales of the normalised forces f_n = F_n / s_n, f_t = |F_t| / s_t (F7).
struct ForceScales {
  double normal = 0.0, tangential = 0.0;
};
/// The sample means <F_n>, <|F_t|> (the paper's normalisation); tangential 0 when no contact
/// carries a tangential force (mu = 0).
ForceScales sample_mean_scales(const ForceSample& s);

struct ForceStatisticsSettings {
  int dim = 3;
  double mu = 0.0;  ///< inf allowed
  // P_mu(u) on logarithmic bins (F8)
  double ratio_min = 1e-4, ratio_max = 1e2;
  std::size_t ratio_bins_per_decade = 10;
  double small_ratio_max = 0.1;  ///< small-u slope: kappa u <= this
  double large_ratio_min = 10.0; ///< large-u slope: kappa u >= this ...
  double peak_exclusion = 0.1;   ///< ... and u <= (1 - this) mu
  double min_count = 10.0;       ///< bins with fewer counts stay out of every fit
  // P(f_n), P(f_t), P(f, theta) on linear bins (F10)-(F12)
  double force_max = 6.0;
  std::size_t force_bins = 60;
  std::size_t angle_bins = 6;    ///< theta bins on [0, pi/2]
  double tail_min = 1.0;         ///< tail fits use f > this
  std::vector<double> sliding_tolerances = kDefaultSlidingTolerances;  ///< as `granjam info`
  // errors
  std::size_t bootstrap_resamples = 100;
  std::uint64_t bootstrap_seed = 1;
};

/// The superposed distributions of a group of packings (same dimension and mu).
struct ForceDistributions {
  Histogram ratio;                 ///< P_mu(u), u = |F_t|/F_n, contacts with u > 0 (F8)
  Histogram normal, tangential;    ///< P(f_n), P(f_t) (F10)
  Histogram2D joint;               ///< P(f_t, f_n), f_t rows (F11)
  Bins angle;                      ///< theta bins
  std::vector<double> angle_weight;  ///< bin mean of g(theta) = Delta P_<(theta) / Delta theta
  std::vector<Histogram> by_angle;   ///< counts in f per theta bin, density per f df dtheta (F12)
  std::vector<double> theta;         ///< every contact's theta = arctan(f_t / f_n) (F7)
  double contacts = 0.0;
  bool has_tangential = false;       ///< some contact carries |F_t| > 0
};

/// P(f, theta) / g(theta) in theta bin j, f bin k: n_jk / (N Delta theta (f_hi^2 - f_lo^2)/2) / gbar_j (F12).
double force_angle_density_over_g(const ForceDistributions& d, std::size_t j, std::size_t k);

/// A fitted number with its error; NaN where it is not determined (the reason is in `note`).
struct Estimate {
  double value = NAN, error = NAN;
  bool defined() const { return value == value; }
};

/// The fitted numbers of one group.
struct ForceFits {
  Estimate kappa;                 ///< <f_n'> / <f_t'>, forces over each packing's <F_n> (F9)
  Estimate small_ratio_slope;     ///< d ln P / d ln u for kappa u <= small_ratio_max (F8)
  Estimate large_ratio_slope;     ///< for kappa u >= large_ratio_min, u <= (1 - excl) mu
  Estimate sliding_peak;          ///< u of the peak at the Coulomb limit (0 < mu < inf), if there is one
  Estimate tail_decay;            ///< b of P(f, theta)/g = A exp(-b f), f > tail_min (F12)
  Estimate tail_a;                ///< a = b^2 (the paper's a exp(-sqrt(a) f))
  Estimate tail_amplitude;        ///< A (= a if the law holds)
  Estimate stretched_beta, stretched_c, stretched_amplitude;  ///< P(f_n) = A exp(-c f_n^beta), f_n > tail_min (F13)
  Estimate angle_ks_distance;     ///< sup |P_<(theta) - sin^(d-1) theta| (F14)
  std::vector<Estimate> sliding_fraction;  ///< S for every sliding tolerance (F9)
  // fit ranges as used (u)
  double small_ratio_range_min = NAN, small_ratio_range_max = NAN, large_ratio_range_min = NAN,
         large_ratio_range_max = NAN;
};

struct ForceStatistics {
  ForceDistributions distributions;
  ForceFits fits;
  std::string error_method;  ///< "jackknife over N packings" (N >= 2) or "bootstrap over contacts (B resamples)"
  std::size_t packings = 0;
};

/// Superposes the packings' samples (each normalised by its own scales: `scales` one per
/// packing, or empty for the sample means) and fits everything, with errors: jackknife over
/// packings for two or more, bootstrap over contacts for one.
ForceStatistics force_statistics(const std::vector<ForceSample>& packings, const ForceStatisticsSettings& s,
                                 const std::vector<ForceScales>& scales = {});

/// Distance of a measured P_mu(u) from the collapse curve lambda^2 P_inf(lambda u) (F15): the
/// count-weighted root mean square of ln(P_measured / collapse) over the bins with at least
/// min_count counts and u <= (1 - peak_exclusion) mu. NaN without such bins.
double collapse_distance(const Histogram& ratio, const ForceStatisticsSettings& s, double kappa_inf, double lambda);

}  // namespace granjam::analysis
