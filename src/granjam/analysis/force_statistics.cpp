// Force statistics of superposed packings (force_statistics.hpp; docs/force-statistics.md,
// equations F7-F15).
#include "granjam/analysis/force_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "granjam/theory/force_distributions.hpp"

namespace granjam::analysis {

template <int D>
ForceSample backbone_force_sample(const ContactNetwork<D>& net, const RattlerAnalysis& r) {
  ForceSample s;
  for (std::size_t c = 0; c < net.contact_count(); ++c) {
    if (!r.in_backbone[c]) continue;
    s.normal.push_back(net.normal_force[c]);
    s.tangential.push_back(norm(net.tangential_force[c]));
  }
  return s;
}
template ForceSample backbone_force_sample<2>(const ContactNetwork<2>&, const RattlerAnalysis&);
template ForceSample backbone_force_sample<3>(const ContactNetwork<3>&, const RattlerAnalysis&);

ForceScales sample_mean_scales(const ForceSample& s) {
  ForceScales m;
  if (s.size() == 0) return m;
  for (std::size_t c = 0; c < s.size(); ++c) {
    m.normal += s.normal[c];
    m.tangential += s.tangential[c];
  }
  m.normal /= static_cast<double>(s.size());
  m.tangential /= static_cast<double>(s.size());
  return m;
}

double force_angle_density_over_g(const ForceDistributions& d, std::size_t j, std::size_t k) {
  // (F12) the area element of bin (j, k) is Delta theta (f_hi^2 - f_lo^2) / 2.
  const Histogram& h = d.by_angle[j];
  if (!(h.total > 0.0) || !(d.angle_weight[j] > 0.0)) return 0.0;
  const double flo = h.bins.lower(k), fhi = h.bins.upper(k);
  const double area = d.angle.width(j) * 0.5 * (fhi * fhi - flo * flo);
  return h.counts[k] / (h.total * area) / d.angle_weight[j];
}

namespace {

bool finite_friction(double mu) { return mu > 0.0 && std::isfinite(mu); }

/// The superposed distributions, plus what the fits need beyond them.
struct Superposition {
  ForceDistributions d;
  std::vector<double> ratio;  // every contact's u
  std::vector<double> normal, tangential;  // every contact's F_n and |F_t| [N], for the sliding test
  double kappa_numerator = 0.0, kappa_denominator = 0.0;  // (F9)
};

Superposition superpose(const std::vector<ForceSample>& packings, const std::vector<ForceScales>& scales,
                        const ForceStatisticsSettings& s) {
  Superposition out;
  std::vector<double> fn, ft;
  for (std::size_t p = 0; p < packings.size(); ++p) {
    const ForceSample& sample = packings[p];
    const ForceScales means = sample_mean_scales(sample);
    const ForceScales scale = scales.empty() ? means : scales[p];
    for (std::size_t c = 0; c < sample.size(); ++c) {
      const double Fn = sample.normal[c], Ft = sample.tangential[c];
      // (F7) normalised forces and the ratio u = |F_t| / F_n.
      fn.push_back(scale.normal > 0.0 ? Fn / scale.normal : 0.0);
      ft.push_back(scale.tangential > 0.0 ? Ft / scale.tangential : 0.0);
      out.ratio.push_back(Fn > 0.0 ? Ft / Fn : 0.0);
      out.normal.push_back(Fn);
      out.tangential.push_back(Ft);
      if (means.normal > 0.0) {
        // (F9) kappa from forces over each packing's own <F_n>, so packings at different
        // pressures weigh alike.
        out.kappa_numerator += Fn / means.normal;
        out.kappa_denominator += Ft / means.normal;
      }
      if (Ft > 0.0) out.d.has_tangential = true;
    }
  }
  ForceDistributions& d = out.d;
  d.contacts = static_cast<double>(fn.size());
  // (F8) P_mu(u): contacts with u = 0 fall below the first bin but count in N.
  d.ratio = histogram(out.ratio, logarithmic_bins(s.ratio_min, s.ratio_max, s.ratio_bins_per_decade));
  const Bins force_bins = linear_bins(0.0, s.force_max, s.force_bins);
  d.normal = histogram(fn, force_bins);
  d.tangential = histogram(ft, force_bins);
  d.joint = histogram2d(ft, fn, force_bins, force_bins);
  // (F12) polar coordinates in the (f_t, f_n) plane.
  d.angle = linear_bins(0.0, 0.5 * std::numbers::pi, s.angle_bins);
  d.angle.edges.back() = std::nextafter(0.5 * std::numbers::pi, 4.0);  // theta = pi/2 falls in the last bin
  d.angle_weight.resize(s.angle_bins);
  d.by_angle.assign(s.angle_bins, Histogram{});
  for (std::size_t j = 0; j < s.angle_bins; ++j) {
    d.angle_weight[j] = (theory::angle_cumulative(s.dim, d.angle.upper(j)) -
                         theory::angle_cumulative(s.dim, d.angle.lower(j))) / d.angle.width(j);
    d.by_angle[j].bins = force_bins;
    d.by_angle[j].counts.assign(force_bins.size(), 0.0);
    d.by_angle[j].total = d.contacts;
  }
  d.theta.resize(fn.size());
  for (std::size_t c = 0; c < fn.size(); ++c) {
    d.theta[c] = std::atan2(ft[c], fn[c]);
    const std::size_t j = d.angle.locate(d.theta[c]), k = force_bins.locate(std::hypot(ft[c], fn[c]));
    if (j < s.angle_bins && k < force_bins.size()) d.by_angle[j].counts[k] += 1.0;
  }
  return out;
}

Estimate value(double v) { return Estimate{v, NAN}; }

ForceFits fit(const Superposition& sp, const ForceStatisticsSettings& s) {
  const ForceDistributions& d = sp.d;
  ForceFits f;
  if (sp.kappa_denominator > 0.0) f.kappa = value(sp.kappa_numerator / sp.kappa_denominator);
  const double mu = s.mu;
  // (F8) the two power laws of P_mu(u), ranges in units of 1/kappa; the large-u range stays
  // below the sliding peak.
  if (f.kappa.defined()) {
    const double kappa = f.kappa.value;
    f.small_ratio_range_min = s.ratio_min;  // the histogram's first edge
    f.small_ratio_range_max = s.small_ratio_max / kappa;
    const LineFit small = fit_power_law(d.ratio, FitRange{f.small_ratio_range_min, f.small_ratio_range_max, s.min_count});
    if (small.ok()) f.small_ratio_slope = value(small.slope);
    f.large_ratio_range_min = s.large_ratio_min / kappa;
    f.large_ratio_range_max = std::isfinite(mu) ? (1.0 - s.peak_exclusion) * mu : s.ratio_max;
    if (f.large_ratio_range_max > f.large_ratio_range_min) {
      const LineFit large =
          fit_power_law(d.ratio, FitRange{f.large_ratio_range_min, f.large_ratio_range_max, s.min_count});
      if (large.ok()) f.large_ratio_slope = value(large.slope);
    }
  }
  if (finite_friction(mu)) {
    // (F8) the sliding peak: the densest of fine logarithmic bins (100 per decade) on
    // [mu/2, 3mu/2], fine enough that the contacts at u = mu stand out of the continuum.
    // It counts as a peak only within 3 fine bins of mu, with at least min_count contacts and
    // more than twice the window's mean density; otherwise nothing sits at the Coulomb limit.
    const Histogram fine = histogram(sp.ratio, logarithmic_bins(0.5 * mu, 1.5 * mu, 100));
    std::size_t best = 0;
    double mean = 0.0;
    for (std::size_t k = 0; k < fine.bins.size(); ++k) {
      mean += fine.density(k) / static_cast<double>(fine.bins.size());
      if (fine.density(k) > fine.density(best)) best = k;
    }
    const double u = fine.bins.centre(best);
    if (std::abs(std::log10(u / mu)) <= 0.03 && fine.counts[best] >= s.min_count && fine.density(best) > 2.0 * mean)
      f.sliding_peak = value(u);
  }
  if (d.has_tangential) {
    // (F12) one exponential through P(f, theta)/g of every theta bin, f > tail_min.
    std::vector<double> x, p, n;
    for (std::size_t j = 0; j < d.by_angle.size(); ++j)
      for (std::size_t k = 0; k < d.by_angle[j].bins.size(); ++k) {
        x.push_back(d.by_angle[j].bins.centre(k));
        p.push_back(force_angle_density_over_g(d, j, k));
        n.push_back(d.by_angle[j].counts[k]);
      }
    const LineFit tail = fit_exponential(x, p, n, FitRange{s.tail_min, s.force_max, s.min_count});
    if (tail.ok()) {
      f.tail_decay = value(-tail.slope);
      f.tail_a = value(tail.slope * tail.slope);
      f.tail_amplitude = value(std::exp(tail.intercept));
    }
    // (F14) the angular cumulative against sin^(d-1) theta.
    const int dim = s.dim;
    f.angle_ks_distance =
        value(kolmogorov_smirnov_distance(d.theta, [dim](double t) { return theory::angle_cumulative(dim, t); }));
  }
  // (F13) stretched exponential of the tail of P(f_n).
  const StretchedExponentialFit se = fit_stretched_exponential(d.normal, FitRange{s.tail_min, s.force_max, s.min_count});
  if (se.ok()) {
    f.stretched_beta = value(se.beta);
    f.stretched_c = value(se.c);
    f.stretched_amplitude = value(se.amplitude);
  }
  // (F9) sliding fraction: |F_t| >= (1 - eps_s) mu F_n; none at mu = inf, undefined at mu = 0.
  for (double eps : s.sliding_tolerances) {
    Estimate S;
    if (mu > 0.0 && !sp.ratio.empty()) {
      std::size_t sliding = 0;
      for (std::size_t c = 0; c < sp.normal.size(); ++c)
        sliding += at_coulomb_limit(sp.tangential[c], sp.normal[c], mu, eps) ? 1 : 0;
      S = value(static_cast<double>(sliding) / static_cast<double>(sp.ratio.size()));
    }
    f.sliding_fraction.push_back(S);
  }
  return f;
}

/// Every estimate of a ForceFits, in one order, for the error sums.
std::vector<Estimate*> estimates(ForceFits& f) {
  std::vector<Estimate*> e = {&f.kappa,     &f.small_ratio_slope, &f.large_ratio_slope, &f.sliding_peak,
                              &f.tail_decay, &f.tail_a,           &f.tail_amplitude,    &f.stretched_beta,
                              &f.stretched_c, &f.stretched_amplitude, &f.angle_ks_distance};
  for (auto& s : f.sliding_fraction) e.push_back(&s);
  return e;
}

/// Resampled fits: leave-one-packing-out (jackknife) or contacts drawn with replacement.
std::vector<ForceFits> replicates(const std::vector<ForceSample>& packings, const std::vector<ForceScales>& scales,
                                  const ForceStatisticsSettings& s, bool jackknife) {
  std::vector<ForceFits> out;
  if (jackknife) {
    for (std::size_t left = 0; left < packings.size(); ++left) {
      std::vector<ForceSample> rest;
      std::vector<ForceScales> rest_scales;
      for (std::size_t p = 0; p < packings.size(); ++p) {
        if (p == left) continue;
        rest.push_back(packings[p]);
        if (!scales.empty()) rest_scales.push_back(scales[p]);
      }
      out.push_back(fit(superpose(rest, rest_scales, s), s));
    }
    return out;
  }
  // Deterministic: one 64-bit Mersenne twister (its output sequence is fixed by the standard)
  // and an index by remainder, not std::uniform_int_distribution (library-dependent).
  std::mt19937_64 rng(s.bootstrap_seed);
  for (std::size_t b = 0; b < s.bootstrap_resamples; ++b) {
    std::vector<ForceSample> drawn(packings.size());
    for (std::size_t p = 0; p < packings.size(); ++p) {
      const std::size_t n = packings[p].size();
      for (std::size_t c = 0; c < n; ++c) {
        const std::size_t k = rng() % n;  // bias below n / 2^64
        drawn[p].normal.push_back(packings[p].normal[k]);
        drawn[p].tangential.push_back(packings[p].tangential[k]);
      }
    }
    out.push_back(fit(superpose(drawn, scales, s), s));
  }
  return out;
}

}  // namespace

ForceStatistics force_statistics(const std::vector<ForceSample>& packings, const ForceStatisticsSettings& s,
                                 const std::vector<ForceScales>& scales) {
  if (s.dim != 2 && s.dim != 3) throw std::invalid_argument("force_statistics: dim must be 2 or 3");
  if (!scales.empty() && scales.size() != packings.size())
    throw std::invalid_argument("force_statistics: one scale pair per packing");
  ForceStatistics out;
  out.packings = packings.size();
  const Superposition sp = superpose(packings, scales, s);
  out.distributions = sp.d;
  out.fits = fit(sp, s);
  const bool jackknife = packings.size() >= 2;
  if (!jackknife && s.bootstrap_resamples < 2) {
    out.error_method = "none";
    return out;
  }
  out.error_method = jackknife ? "jackknife over " + std::to_string(packings.size()) + " packings"
                               : "bootstrap over contacts (" + std::to_string(s.bootstrap_resamples) + " resamples)";
  std::vector<ForceFits> reps = replicates(packings, scales, s, jackknife);
  const std::vector<Estimate*> target = estimates(out.fits);
  for (std::size_t q = 0; q < target.size(); ++q) {
    if (!target[q]->defined()) continue;
    std::vector<double> v;
    for (ForceFits& r : reps)
      if (Estimate* e = estimates(r)[q]; e->defined()) v.push_back(e->value);
    if (v.size() < 2) continue;
    double mean = 0.0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    double ss = 0.0;
    for (double x : v) ss += (x - mean) * (x - mean);
    const double n = static_cast<double>(v.size());
    // Jackknife: sqrt((n-1)/n sum (x_i - mean)^2); bootstrap: the replicates' standard deviation.
    target[q]->error = jackknife ? std::sqrt((n - 1.0) / n * ss) : std::sqrt(ss / (n - 1.0));
  }
  // The peak's position is known no better than its fine bin: half a bin (0.005 decade) at least.
  if (out.fits.sliding_peak.defined())
    out.fits.sliding_peak.error = std::max(out.fits.sliding_peak.error == out.fits.sliding_peak.error
                                               ? out.fits.sliding_peak.error : 0.0,
                                           out.fits.sliding_peak.value * (std::pow(10.0, 0.005) - 1.0));
  return out;
}

double collapse_distance(const Histogram& ratio, const ForceStatisticsSettings& s, double kappa_inf, double lambda) {
  // (F15) the collapse curve's mean over each bin, lambda [C(lambda u_hi) - C(lambda u_lo)] / (u_hi - u_lo)
  // with C the cumulative of P_inf, against the measured bin density.
  const double u_max = std::isfinite(s.mu) ? (1.0 - s.peak_exclusion) * s.mu : INFINITY;
  double sw = 0.0, swe2 = 0.0;
  for (std::size_t k = 0; k < ratio.bins.size(); ++k) {
    if (ratio.counts[k] < s.min_count || ratio.bins.upper(k) > u_max) continue;
    const double lo = ratio.bins.lower(k), hi = ratio.bins.upper(k);
    const double curve = lambda *
                         (theory::ratio_cumulative(s.dim, kappa_inf, lambda * hi) -
                          theory::ratio_cumulative(s.dim, kappa_inf, lambda * lo)) / (hi - lo);
    if (!(curve > 0.0)) continue;
    const double e = std::log(ratio.density(k) / curve);
    sw += ratio.counts[k];
    swe2 += ratio.counts[k] * e * e;
  }
  return sw > 0.0 ? std::sqrt(swe2 / sw) : NAN;
}

}  // namespace granjam::analysis
