// granjam.analysis: the contact-network and force-statistics routines of granjam info and
// granjam analyze (src/granjam/analysis) on Packing objects, results as numpy arrays and dicts:
// rattlers (masks, z), kappa, the backbone force sample, the superposed histograms P_mu(u),
// P(f_n), P(f_t), P(f_t, f_n) with every fit of granjam analyze, and histograms of any sample.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "granjam/analysis/contact_network.hpp"
#include "granjam/analysis/force_statistics.hpp"
#include "granjam/analysis/histogram.hpp"
#include "granjam/analysis/network_statistics.hpp"
#include "granjam/analysis/network_summary.hpp"
#include "granjam/util/errors.hpp"
#include "granjam_module.hpp"

namespace granjam::python {
namespace {

template <class T>
py::array_t<T> array_of(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::array_t<bool> mask_of(const std::vector<std::uint8_t>& v) {
  py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
  auto m = a.mutable_unchecked<1>();
  for (std::size_t k = 0; k < v.size(); ++k) m(static_cast<py::ssize_t>(k)) = v[k] != 0;
  return a;
}

/// The network of a packing with the summary granjam info reports.
template <int D>
struct Analysed {
  double mu;
  analysis::ContactNetwork<D> net;
  analysis::NetworkSummary<D> summary;
};

template <int D>
Analysed<D> analyse(const io::Packing<D>& p, const NetworkOptions& o, double sliding_tolerance) {
  o.check();
  Analysed<D> a{friction_of(p.metadata, o.mu), analysis::network_from_packing(p), {}};
  a.summary = analysis::summarize_network(a.net, a.mu, o.force_threshold, o.rattler_min_contacts, sliding_tolerance);
  return a;
}

const PyPacking& packing_arg(py::handle v) {
  try {
    return v.cast<const PyPacking&>();
  } catch (const py::cast_error&) {
    throw InputError("packing", fmt::format("must be a granjam.Packing (got {})", py::repr(v).cast<std::string>()));
  }
}

py::dict rattlers(py::handle packing, const NetworkOptions& o) {
  return packing_arg(packing).visit([&](const auto& p) {
    const auto a = analyse(p, o, analysis::kDefaultSlidingTolerances.front());
    const analysis::RattlerAnalysis& r = a.summary.rattlers;
    py::dict d;
    d["rattler"] = mask_of(r.rattler);
    d["force_bearing"] = mask_of(r.force_bearing);
    d["in_backbone"] = mask_of(r.in_backbone);
    d["contacts"] = array_of(r.contacts);
    d["z"] = r.z;
    d["z_all"] = a.summary.z_all;
    d["rattlers"] = r.rattler_count;
    d["rattler_fraction"] = r.rattler_fraction;
    d["backbone_contacts"] = r.backbone_contacts;
    d["rattler_min_contacts"] = r.min_contacts;
    d["force_threshold"] = r.force_threshold;
    d["mean_normal_force"] = r.mean_normal_force;
    return d;
  });
}

/// Sliding tolerances as granjam analyze's --sliding-tolerance: each in [0, 1).
std::vector<double> tolerances_of(py::handle v) {
  std::vector<double> t;
  try {
    if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v))
      t.push_back(v.cast<double>());
    else
      t = v.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw InputError("sliding_tolerance", "must be a number or a sequence of numbers in [0, 1)");
  }
  if (t.empty()) throw InputError("sliding_tolerance", "needs at least one tolerance");
  for (double x : t)
    if (!(x >= 0.0 && x < 1.0)) throw InputError("sliding_tolerance", fmt::format("each must lie in [0, 1) (got {})", x));
  return t;
}

std::vector<std::shared_ptr<PyPacking>> packings_arg(py::handle v) {
  std::vector<std::shared_ptr<PyPacking>> out;
  if (py::isinstance<PyPacking>(v)) {
    out.push_back(v.cast<std::shared_ptr<PyPacking>>());
    return out;
  }
  try {
    out = v.cast<std::vector<std::shared_ptr<PyPacking>>>();
  } catch (const py::cast_error&) {
    throw InputError("packings", "must be a granjam.Packing or a sequence of them");
  }
  if (out.empty()) throw InputError("packings", "give at least one packing");
  return out;
}

py::dict histogram_dict(const analysis::Histogram& h) {
  std::vector<double> lo, hi, centre, density, error;
  for (std::size_t k = 0; k < h.bins.size(); ++k) {
    lo.push_back(h.bins.lower(k));
    hi.push_back(h.bins.upper(k));
    centre.push_back(h.bins.centre(k));
    density.push_back(h.density(k));
    error.push_back(h.density_error(k));
  }
  py::dict d;
  d["lo"] = array_of(lo);
  d["hi"] = array_of(hi);
  d["centre"] = array_of(centre);
  d["count"] = array_of(h.counts);
  d["density"] = array_of(density);
  d["density_error"] = array_of(error);
  d["total"] = h.total;
  return d;
}

py::dict joint_dict(const analysis::Histogram2D& h) {
  const auto rows = static_cast<py::ssize_t>(h.x.size()), cols = static_cast<py::ssize_t>(h.y.size());
  py::array_t<double> count({rows, cols}), density({rows, cols});
  auto c = count.mutable_unchecked<2>();
  auto p = density.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < rows; ++k)
    for (py::ssize_t l = 0; l < cols; ++l) {
      c(k, l) = h.count(static_cast<std::size_t>(k), static_cast<std::size_t>(l));
      p(k, l) = h.density(static_cast<std::size_t>(k), static_cast<std::size_t>(l));
    }
  py::dict d;
  d["f_t_edges"] = array_of(h.x.edges);
  d["f_n_edges"] = array_of(h.y.edges);
  d["count"] = count;
  d["density"] = density;
  d["total"] = h.total;
  return d;
}

py::dict estimate_dict(const analysis::Estimate& e) {
  py::dict d;
  d["value"] = e.value;
  d["error"] = e.error;
  return d;
}

/// The fits under the names of granjam analyze's summary.json (NaN where JSON has null).
py::dict fits_dict(const analysis::ForceFits& f, const std::vector<double>& tolerances) {
  py::dict sliding;
  for (std::size_t k = 0; k < tolerances.size(); ++k)
    sliding[py::str(fmt::format("{:g}", tolerances[k]))] = estimate_dict(f.sliding_fraction[k]);
  py::dict d;
  d["kappa"] = estimate_dict(f.kappa);
  d["ratio_slope_small"] = estimate_dict(f.small_ratio_slope);
  d["ratio_slope_small_range"] = py::make_tuple(f.small_ratio_range_min, f.small_ratio_range_max);
  d["ratio_slope_large"] = estimate_dict(f.large_ratio_slope);
  d["ratio_slope_large_range"] = py::make_tuple(f.large_ratio_range_min, f.large_ratio_range_max);
  d["sliding_peak"] = estimate_dict(f.sliding_peak);
  d["tail_decay"] = estimate_dict(f.tail_decay);
  d["tail_a"] = estimate_dict(f.tail_a);
  d["tail_amplitude"] = estimate_dict(f.tail_amplitude);
  d["stretched_exponent"] = estimate_dict(f.stretched_beta);
  d["stretched_c"] = estimate_dict(f.stretched_c);
  d["stretched_amplitude"] = estimate_dict(f.stretched_amplitude);
  d["angle_ks_distance"] = estimate_dict(f.angle_ks_distance);
  d["sliding_fraction"] = sliding;
  return d;
}

struct StatisticsOptions {
  NetworkOptions network;
  py::object sliding_tolerance;
  int bootstrap = 100;
  std::uint64_t seed = 1;
  int angle_bins = 6;
  int ratio_bins = 10;
};

/// granjam analyze on one group (one dimension, one mu): every packing normalised by its own
/// <F_n> and <|F_t|>, superposed, fitted, with jackknife (several) or bootstrap (one) errors.
py::dict force_statistics(py::handle packings_in, const StatisticsOptions& o) {
  using namespace analysis;
  const auto packings = packings_arg(packings_in);
  const std::vector<double> tolerances = tolerances_of(o.sliding_tolerance);
  if (o.bootstrap < 0) throw InputError("bootstrap", fmt::format("must be >= 0 (got {})", o.bootstrap));
  if (o.angle_bins < 1 || o.angle_bins > 90)
    throw InputError("angle_bins", fmt::format("must be between 1 and 90 (got {})", o.angle_bins));
  if (o.ratio_bins < 1 || o.ratio_bins > 100)
    throw InputError("ratio_bins", fmt::format("must be between 1 and 100 (got {})", o.ratio_bins));
  const int dim = packings.front()->dim();
  std::vector<ForceSample> samples;
  std::optional<double> mu;
  for (const auto& pk : packings) {
    if (pk->dim() != dim) throw InputError("packings", "the packings must all have one dimension");
    pk->visit([&](const auto& p) {
      const auto a = analyse(p, o.network, tolerances.front());
      if (mu && *mu != a.mu)
        throw InputError("packings", fmt::format("the packings must share one mu (got {} and {}): one call per mu",
                                                 *mu, a.mu));
      mu = a.mu;
      samples.push_back(backbone_force_sample(a.net, a.summary.rattlers));
    });
  }
  ForceStatisticsSettings s;
  s.dim = dim;
  s.mu = *mu;
  s.sliding_tolerances = tolerances;
  s.bootstrap_resamples = static_cast<std::size_t>(o.bootstrap);
  s.bootstrap_seed = o.seed;
  s.angle_bins = static_cast<std::size_t>(o.angle_bins);
  s.ratio_bins_per_decade = static_cast<std::size_t>(o.ratio_bins);
  ForceStatistics st;
  {
    py::gil_scoped_release release;
    st = analysis::force_statistics(samples, s);
  }
  const ForceDistributions& d = st.distributions;
  py::dict out;
  out["dim"] = dim;
  out["mu"] = *mu;
  out["packings"] = st.packings;
  out["contacts"] = d.contacts;
  out["error_method"] = st.error_method;
  out["ratio"] = histogram_dict(d.ratio);
  out["normal"] = histogram_dict(d.normal);
  out["tangential"] = histogram_dict(d.tangential);
  out["joint"] = joint_dict(d.joint);
  out["angle_edges"] = array_of(d.angle.edges);
  out["angle_weight"] = array_of(d.angle_weight);
  out["theta"] = array_of(d.theta);
  out["fits"] = fits_dict(st.fits, tolerances);
  return out;
}

analysis::Bins checked_edges(const std::vector<double>& edges, bool logarithmic) {
  if (edges.size() < 2) throw InputError("edges", "needs at least two bin edges");
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (!std::isfinite(edges[k])) throw InputError("edges", "must be finite");
    if (k > 0 && !(edges[k] > edges[k - 1])) throw InputError("edges", "must increase strictly");
  }
  if (logarithmic && !(edges.front() > 0.0)) throw InputError("edges", "logarithmic bins need edges > 0");
  return analysis::Bins{edges, logarithmic};
}

}  // namespace

void define_analysis(py::module_& a) {
  a.doc() = "The network and force statistics of granjam info and granjam analyze on Packing objects "
            "(docs/analysis.md, docs/force-statistics.md).";
  a.def(
      "rattlers",
      [](py::object packing, std::optional<double> mu, double force_threshold, std::optional<int> rattler_min_contacts) {
        return rattlers(packing, {mu, force_threshold, rattler_min_contacts});
      },
      py::arg("packing"), py::kw_only(), py::arg("mu") = py::none(), py::arg("force_threshold") = 1e-6,
      py::arg("rattler_min_contacts") = py::none(),
      "Iterative rattler removal (A1-A2): masks rattler (N), force_bearing and in_backbone (M), the backbone "
      "contacts per grain, z, z_all, the rattler fraction, the rule m and the force threshold eps <F_n> [N].");
  a.def(
      "z",
      [](py::object packing, std::optional<double> mu, double force_threshold, std::optional<int> rattler_min_contacts) {
        const py::dict d = rattlers(packing, {mu, force_threshold, rattler_min_contacts});
        return py::object(d["z"]);
      },
      py::arg("packing"), py::kw_only(), py::arg("mu") = py::none(), py::arg("force_threshold") = 1e-6,
      py::arg("rattler_min_contacts") = py::none(), "The backbone coordination number z (rattlers removed).");
  a.def(
      "kappa",
      [](py::object packing, std::optional<double> mu, double force_threshold, std::optional<int> rattler_min_contacts) {
        return packing_arg(packing).visit([&](const auto& p) {
          return optional_float(analyse(p, {mu, force_threshold, rattler_min_contacts},
                                        analysis::kDefaultSlidingTolerances.front())
                                    .summary.kappa);
        });
      },
      py::arg("packing"), py::kw_only(), py::arg("mu") = py::none(), py::arg("force_threshold") = 1e-6,
      py::arg("rattler_min_contacts") = py::none(),
      "kappa = <F_n> / <|F_t|> over the backbone of one packing (A10); None where <|F_t|> = 0.");
  a.def(
      "backbone_forces",
      [](py::object packing, std::optional<double> mu, double force_threshold, std::optional<int> rattler_min_contacts) {
        return packing_arg(packing).visit([&](const auto& p) {
          const auto an = analyse(p, {mu, force_threshold, rattler_min_contacts},
                                  analysis::kDefaultSlidingTolerances.front());
          const analysis::ForceSample s = analysis::backbone_force_sample(an.net, an.summary.rattlers);
          return py::make_tuple(array_of(s.normal), array_of(s.tangential));
        });
      },
      py::arg("packing"), py::kw_only(), py::arg("mu") = py::none(), py::arg("force_threshold") = 1e-6,
      py::arg("rattler_min_contacts") = py::none(),
      "(F_n, |F_t|) of the backbone contacts [N], in contact order: the sample granjam analyze superposes.");
  a.def(
      "force_statistics",
      [](py::object packings, std::optional<double> mu, double force_threshold, std::optional<int> rattler_min_contacts,
         py::object sliding_tolerance, int bootstrap, std::uint64_t seed, int angle_bins, int ratio_bins) {
        return force_statistics(packings, {{mu, force_threshold, rattler_min_contacts},
                                           sliding_tolerance, bootstrap, seed, angle_bins, ratio_bins});
      },
      py::arg("packings"), py::kw_only(), py::arg("mu") = py::none(), py::arg("force_threshold") = 1e-6,
      py::arg("rattler_min_contacts") = py::none(),
      py::arg("sliding_tolerance") = analysis::kDefaultSlidingTolerances, py::arg("bootstrap") = 100,
      py::arg("seed") = 1, py::arg("angle_bins") = 6, py::arg("ratio_bins") = 10,
      "granjam analyze on one group of packings (one dimension, one mu): the superposed P_mu(u) ('ratio'), "
      "P(f_n), P(f_t), P(f_t, f_n) ('joint'), theta of every contact, and 'fits' under the names and with the "
      "values of summary.json (NaN for its null).");
  a.def(
      "force_ratio_histogram",
      [](py::object packings, std::optional<double> mu, int ratio_bins) {
        StatisticsOptions o{{mu, 1e-6, std::nullopt}, py::cast(analysis::kDefaultSlidingTolerances), 0, 1, 6, ratio_bins};
        const py::dict d = force_statistics(packings, o);
        return py::object(d["ratio"]);
      },
      py::arg("packings"), py::kw_only(), py::arg("mu") = py::none(), py::arg("ratio_bins") = 10,
      "P_mu(u), u = |F_t|/F_n over kappa-normalised forces: force_statistics(...)['ratio'] (lo, hi, centre, count, "
      "density, density_error).");
  a.def(
      "joint_histogram",
      [](py::object packings, std::optional<double> mu) {
        StatisticsOptions o{{mu, 1e-6, std::nullopt}, py::cast(analysis::kDefaultSlidingTolerances), 0, 1, 6, 10};
        const py::dict d = force_statistics(packings, o);
        return py::object(d["joint"]);
      },
      py::arg("packings"), py::kw_only(), py::arg("mu") = py::none(),
      "P(f_t, f_n): force_statistics(...)['joint'] (f_t rows, f_n columns).");
  a.def(
      "histogram",
      [](std::vector<double> sample, std::vector<double> edges, bool logarithmic) {
        return histogram_dict(analysis::histogram(sample, checked_edges(edges, logarithmic)));
      },
      py::arg("sample"), py::arg("edges"), py::kw_only(), py::arg("logarithmic") = false,
      "Counts and density n_k / (N w_k) of a sample, normalised by the whole sample (F1).");
  a.def(
      "logarithmic_bins",
      [](double lo, double hi, std::size_t per_decade) {
        if (!(lo > 0.0 && hi > lo && std::isfinite(hi))) throw InputError("lo", "needs 0 < lo < hi");
        if (per_decade < 1) throw InputError("per_decade", "must be at least 1");
        return array_of(analysis::logarithmic_bins(lo, hi, per_decade).edges);
      },
      py::arg("lo"), py::arg("hi"), py::arg("per_decade"), "Edges of bins equal in log10 (those of P_mu(u)).");
}

}  // namespace granjam::python
