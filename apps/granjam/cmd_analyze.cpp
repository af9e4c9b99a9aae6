// granjam analyze: the paper's force statistics of any number of packing files, superposed per
// friction mu, beside the theory (extended Maxwell counting and the empirical P_inf): CSV tables
// per mu and one summary.json. Definitions: docs/force-statistics.md.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "granjam/analysis/contact_network.hpp"
#include "granjam/analysis/force_statistics.hpp"
#include "granjam/analysis/network_statistics.hpp"
#include "granjam/analysis/network_summary.hpp"
#include "granjam/campaign/unit_index.hpp"
#include "granjam/io/atomic_file.hpp"
#include "granjam/io/csv_table.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/theory/force_distributions.hpp"
#include "granjam/theory/maxwell_counting.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

namespace fs = std::filesystem;

struct AnalyzeOptions {
  std::vector<std::string> inputs;
  std::string out;
  bool json = false;
  double force_threshold = analysis::kDefaultForceBearingThreshold;
  std::optional<int> rattler_min_contacts;
  std::optional<std::string> sliding_tolerances;
  std::optional<double> kappa_inf;
  int bootstrap = 100;
  std::uint64_t seed = 1;
  bool include_not_static = false;  ///< analyse packings whose static_reached is not 1
  int angle_bins = 6;
  int ratio_bins_per_decade = 10;
};

/// One packing's network numbers (the same routines as granjam info).
struct PackingSummary {
  std::string path;
  double mu = 0.0;
  std::size_t grains = 0, contacts = 0;
  double z = 0.0, z_all = 0.0, rattler_fraction = 0.0, phi = 0.0, pressure = 0.0;
  std::optional<double> kappa, n_m, isostatic_margin;
  double force_residual = 0.0;
  std::optional<double> z_c, phi_c;  ///< pack --jamming's extrapolation to p -> 0, when the file has it
};

/// Mean and standard error of the mean over packings (error NaN for one packing).
analysis::Estimate mean_over(const std::vector<double>& v) {
  analysis::Estimate e;
  if (v.empty()) return e;
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  e.value = m;
  if (v.size() >= 2) {
    double ss = 0.0;
    for (double x : v) ss += (x - m) * (x - m);
    e.error = std::sqrt(ss / (static_cast<double>(v.size()) - 1.0) / static_cast<double>(v.size()));
  }
  return e;
}

nlohmann::json estimate_json(const analysis::Estimate& e) {
  return {{"value", number_json(e.value)}, {"error", number_json(e.error)}};
}

// The shortest form that reads back as the same double ("mu_0.3", "mu_0.001"): groups are keyed by
// the exact mu, and six digits ({:g}) gave 0.3 and 0.3000001 one folder, the second group's tables
// overwriting the first's.
/// More resamples than this only cost time: the bootstrap error's own relative error is already
/// about 1/sqrt(2 B) = 0.7 %.
constexpr int kMaxBootstrap = 10000;

std::string group_name(double mu) { return std::isinf(mu) ? "mu_inf" : fmt::format("mu_{}", mu); }

void validate(const AnalyzeOptions& o) {
  if (o.inputs.empty()) throw InputError("packings", "give at least one packing file");
  if (!(o.force_threshold >= 0.0) || !std::isfinite(o.force_threshold))
    throw InputError("--force-threshold", fmt::format("must be a finite number >= 0 (got {})", o.force_threshold));
  if (o.rattler_min_contacts && *o.rattler_min_contacts < 1)
    throw InputError("--rattler-min-contacts", fmt::format("must be at least 1 (got {})", *o.rattler_min_contacts));
  parse_sliding_tolerances(o.sliding_tolerances);
  if (o.kappa_inf && !(*o.kappa_inf > 0.0 && std::isfinite(*o.kappa_inf)))
    throw InputError("--kappa-inf", fmt::format("must be a finite number > 0 (got {})", *o.kappa_inf));
  if (o.bootstrap < 0 || o.bootstrap > kMaxBootstrap)
    throw InputError("--bootstrap", fmt::format("must be between 0 and {} (got {})", kMaxBootstrap, o.bootstrap));
  if (o.angle_bins < 1 || o.angle_bins > 90)
    throw InputError("--angle-bins", fmt::format("must be between 1 and 90 (got {})", o.angle_bins));
  if (o.ratio_bins_per_decade < 1 || o.ratio_bins_per_decade > 100)
    throw InputError("--ratio-bins", fmt::format("must be between 1 and 100 (got {})", o.ratio_bins_per_decade));
  // The output directory: an existing directory, or a new one in an existing writable directory
  // (like mkdir, not mkdir -p: a mistyped path is an error, not a new tree).
  std::error_code ec;
  if (fs::exists(o.out, ec))
    require_creatable_directory("--out", o.out);  // a directory that takes files
  else
    require_writable_output("--out", o.out);  // its parent must exist (mkdir, not mkdir -p)
  std::vector<fs::path> seen;
  for (const std::string& path : o.inputs) {
    if (!fs::is_regular_file(path, ec)) throw InputError(path, fmt::format("packing file '{}' does not exist", path));
    // One file twice would count its contacts twice and halve the group's error bars.
    const fs::path canonical = fs::weakly_canonical(path, ec);
    for (std::size_t k = 0; k < seen.size(); ++k)
      if (seen[k] == canonical)
        throw InputError(path, fmt::format("packing file '{}' is given twice (also as '{}')", path, o.inputs[k]));
    seen.push_back(canonical);
  }
}

/// A packing is analysed only if the file says it is static (static_reached = 1, written by pack
/// and import): the last state of a pack run that hit --max-steps, or a file without the
/// attribute, would enter the force statistics as if jammed. --include-not-static lets them in.
void require_static(const std::string& path, const io::PackingMetadata& metadata, bool include_not_static) {
  if (include_not_static) return;
  const auto it = metadata.integers.find("static_reached");
  if (it == metadata.integers.end())
    throw InputError(path, fmt::format("packing file '{}' has no attribute static_reached, so it is not known to be "
                                       "static; pass --include-not-static to analyse it anyway", path));
  if (it->second != 1)
    throw InputError(path, fmt::format("packing file '{}' is not static (static_reached = {}); pass "
                                       "--include-not-static to analyse it anyway", path, it->second));
}

/// The packing files of the inputs: a file as given; a campaign directory of granjam sweep
/// (DIR/index.sqlite) as the packings of its done units, in campaign order.
std::vector<std::string> expand_campaigns(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& in : inputs) {
    const fs::path db = fs::path(in) / "index.sqlite";
    std::error_code ec;
    if (!fs::is_directory(in, ec)) {
      files.push_back(in);
      continue;
    }
    if (!fs::is_regular_file(db, ec))
      throw InputError(in, fmt::format("'{}' is a directory but not a campaign directory (no index.sqlite)", in));
    std::size_t done = 0;
    for (const campaign::UnitRecord& u : campaign::UnitIndex(db.string()).units())
      if (u.status == campaign::UnitStatus::done) {
        files.push_back((fs::path(in) / "units" / (u.name + ".h5")).string());
        ++done;
      }
    if (done == 0) throw InputError(in, fmt::format("campaign directory '{}' has no done units yet", in));
  }
  return files;
}

/// Packings sorted into groups of equal mu, in increasing mu (inf last).
std::map<double, std::vector<std::size_t>> groups_by_friction(const std::vector<PackingSummary>& packings) {
  std::map<double, std::vector<std::size_t>> groups;
  for (std::size_t p = 0; p < packings.size(); ++p) groups[packings[p].mu].push_back(p);
  return groups;
}

/// Bin means of the theory's ratio densities over a histogram's bins, from their cumulatives.
std::vector<double> bin_mean_of_collapse(const analysis::Histogram& h, int dim, double kappa, double lambda) {
  std::vector<double> v;
  for (std::size_t k = 0; k < h.bins.size(); ++k) {
    const double lo = h.bins.lower(k), hi = h.bins.upper(k);
    v.push_back(std::isfinite(lambda) ? lambda *
                                            (theory::ratio_cumulative(dim, kappa, lambda * hi) -
                                             theory::ratio_cumulative(dim, kappa, lambda * lo)) / (hi - lo)
                                      : NAN);
  }
  return v;
}

io::CsvTable histogram_table(const analysis::Histogram& h, const std::string& x) {
  io::CsvTable t = {{x + "_lo", {}}, {x + "_hi", {}}, {x, {}}, {"count", {}}, {"density", {}}, {"density_error", {}}};
  for (std::size_t k = 0; k < h.bins.size(); ++k) {
    t[0].values.push_back(h.bins.lower(k));
    t[1].values.push_back(h.bins.upper(k));
    t[2].values.push_back(h.bins.centre(k));
    t[3].values.push_back(h.counts[k]);
    t[4].values.push_back(h.density(k));
    t[5].values.push_back(h.density_error(k));
  }
  return t;
}

/// What one group's analysis wrote and found.
struct GroupResult {
  std::string name;
  double mu = 0.0;
  std::vector<std::size_t> members;
  analysis::ForceStatistics stats;
  analysis::Estimate z, z_all, phi, pressure, rattler_fraction, n_m, margin, z_c, phi_c;
  double lambda = NAN, collapse_distance = NAN;
  theory::MaxwellPrediction theory;
};

void write_group_tables(const fs::path& dir, int dim, const GroupResult& g, double kappa_inf) {
  const analysis::ForceDistributions& d = g.stats.distributions;
  // P_mu(u) beside P_inf(u) (kappa_inf) and the collapse curve lambda^2 P_inf(lambda u).
  io::CsvTable ratio = histogram_table(d.ratio, "u");
  ratio.push_back({"p_inf", bin_mean_of_collapse(d.ratio, dim, kappa_inf, 1.0)});
  ratio.push_back({"collapse", bin_mean_of_collapse(d.ratio, dim, kappa_inf, g.lambda)});
  io::write_csv_table((dir / "force_ratio.csv").string(), ratio);
  io::write_csv_table((dir / "normal_force.csv").string(), histogram_table(d.normal, "f_n"));
  io::write_csv_table((dir / "tangential_force.csv").string(), histogram_table(d.tangential, "f_t"));
  // P(f_t, f_n) beside the empirical formula a g(theta) exp(-sqrt(a) f) with the fitted a
  // (per df_t df_n = f df dtheta).
  const double a = g.stats.fits.tail_a.value;
  io::CsvTable joint = {{"f_t_lo", {}}, {"f_t_hi", {}}, {"f_n_lo", {}}, {"f_n_hi", {}},
                        {"count", {}},  {"density", {}}, {"formula", {}}};
  for (std::size_t k = 0; k < d.joint.x.size(); ++k)
    for (std::size_t l = 0; l < d.joint.y.size(); ++l) {
      const double ft = d.joint.x.centre(k), fn = d.joint.y.centre(l);
      joint[0].values.push_back(d.joint.x.lower(k));
      joint[1].values.push_back(d.joint.x.upper(k));
      joint[2].values.push_back(d.joint.y.lower(l));
      joint[3].values.push_back(d.joint.y.upper(l));
      joint[4].values.push_back(d.joint.count(k, l));
      joint[5].values.push_back(d.joint.density(k, l));
      joint[6].values.push_back(a == a ? theory::joint_force_density(dim, a, std::hypot(ft, fn), std::atan2(ft, fn))
                                       : NAN);
    }
  io::write_csv_table((dir / "joint_force.csv").string(), joint);
  // P(f, theta)/g(theta) per theta bin beside a exp(-sqrt(a) f).
  io::CsvTable angle = {{"theta_lo", {}}, {"theta_hi", {}}, {"f_lo", {}},           {"f_hi", {}},
                        {"f", {}},        {"count", {}},    {"density_over_g", {}}, {"density_over_g_error", {}},
                        {"formula", {}}};
  for (std::size_t j = 0; j < d.by_angle.size(); ++j)
    for (std::size_t k = 0; k < d.by_angle[j].bins.size(); ++k) {
      const analysis::Bins& b = d.by_angle[j].bins;
      angle[0].values.push_back(d.angle.lower(j));
      angle[1].values.push_back(std::min(d.angle.upper(j), 0.5 * std::numbers::pi));
      angle[2].values.push_back(b.lower(k));
      angle[3].values.push_back(b.upper(k));
      angle[4].values.push_back(b.centre(k));
      angle[5].values.push_back(d.by_angle[j].counts[k]);
      const double value = analysis::force_angle_density_over_g(d, j, k), count = d.by_angle[j].counts[k];
      angle[6].values.push_back(value);
      angle[7].values.push_back(count > 0.0 ? value / std::sqrt(count) : 0.0);  // Poisson
      angle[8].values.push_back(a == a ? theory::joint_force_density_over_g(a, b.centre(k)) : NAN);
    }
  io::write_csv_table((dir / "force_angle.csv").string(), angle);
  // The cumulative P_<(theta) against sin^(d-1) theta on 91 points.
  std::vector<double> theta = d.theta;
  std::sort(theta.begin(), theta.end());
  io::CsvTable cumulative = {{"theta", {}}, {"measured", {}}, {"sin_power", {}}};
  for (int k = 0; k <= 90; ++k) {
    const double t = 0.5 * std::numbers::pi * k / 90.0;
    const auto below = std::upper_bound(theta.begin(), theta.end(), t) - theta.begin();
    cumulative[0].values.push_back(t);
    cumulative[1].values.push_back(theta.empty() ? NAN : static_cast<double>(below) / theta.size());
    cumulative[2].values.push_back(theory::angle_cumulative(dim, t));
  }
  io::write_csv_table((dir / "angle_cumulative.csv").string(), cumulative);
}

nlohmann::json fits_json(const analysis::ForceFits& f, const std::vector<double>& tolerances) {
  nlohmann::json sliding = nlohmann::json::object();
  for (std::size_t k = 0; k < tolerances.size(); ++k) sliding[tolerance_key(tolerances[k])] = estimate_json(f.sliding_fraction[k]);
  return {{"kappa", estimate_json(f.kappa)},
          {"ratio_slope_small", estimate_json(f.small_ratio_slope)},
          {"ratio_slope_small_range", {number_json(f.small_ratio_range_min), number_json(f.small_ratio_range_max)}},
          {"ratio_slope_large", estimate_json(f.large_ratio_slope)},
          {"ratio_slope_large_range", {number_json(f.large_ratio_range_min), number_json(f.large_ratio_range_max)}},
          {"sliding_peak", estimate_json(f.sliding_peak)},
          {"tail_decay", estimate_json(f.tail_decay)},
          {"tail_a", estimate_json(f.tail_a)},
          {"tail_amplitude", estimate_json(f.tail_amplitude)},
          {"stretched_exponent", estimate_json(f.stretched_beta)},
          {"stretched_c", estimate_json(f.stretched_c)},
          {"stretched_amplitude", estimate_json(f.stretched_amplitude)},
          {"angle_ks_distance", estimate_json(f.angle_ks_distance)},
          {"sliding_fraction", sliding}};
}

template <int D>
void run(const AnalyzeOptions& o) {
  using namespace analysis;
  const std::vector<double> tolerances = parse_sliding_tolerances(o.sliding_tolerances);
  std::vector<PackingSummary> packings;
  std::vector<ForceSample> samples;
  for (const std::string& path : o.inputs) {
    const io::Packing<D> packing = io::read_packing<D>(path);
    require_static(path, packing.metadata, o.include_not_static);
    PackingSummary s;
    s.path = path;
    s.mu = packing_friction(path, packing.metadata);
    const ContactNetwork<D> net = network_from_packing(packing);
    const NetworkSummary<D> sum = summarize_network(net, s.mu, o.force_threshold, o.rattler_min_contacts,
                                                    tolerances.front());
    const RattlerAnalysis& r = sum.rattlers;
    s.grains = net.grain_count();
    s.contacts = net.contact_count();
    s.z = r.z;
    s.z_all = sum.z_all;
    s.rattler_fraction = r.rattler_fraction;
    s.phi = sum.phi;
    s.pressure = sum.pressure;
    s.kappa = sum.kappa;
    s.n_m = sum.n_m;
    s.isostatic_margin = sum.isostatic_margin;
    s.force_residual = sum.residuals.force;
    if (auto it = packing.metadata.numbers.find("z_c"); it != packing.metadata.numbers.end()) s.z_c = it->second;
    if (auto it = packing.metadata.numbers.find("phi_c"); it != packing.metadata.numbers.end()) s.phi_c = it->second;
    packings.push_back(s);
    samples.push_back(backbone_force_sample(net, r));
  }
  const auto groups = groups_by_friction(packings);

  ForceStatisticsSettings base;
  base.dim = D;
  base.sliding_tolerances = tolerances;
  base.bootstrap_resamples = static_cast<std::size_t>(o.bootstrap);
  base.bootstrap_seed = o.seed;
  base.angle_bins = static_cast<std::size_t>(o.angle_bins);
  base.ratio_bins_per_decade = static_cast<std::size_t>(o.ratio_bins_per_decade);

  std::vector<GroupResult> results;
  for (const auto& [mu, members] : groups) {
    GroupResult g;
    g.name = group_name(mu);
    g.mu = mu;
    g.members = members;
    ForceStatisticsSettings s = base;
    s.mu = mu;
    std::vector<ForceSample> group_samples;
    std::vector<double> z, z_all, phi, pressure, rattlers, n_m, margin, z_c, phi_c;
    for (std::size_t p : members) {
      group_samples.push_back(samples[p]);
      z.push_back(packings[p].z);
      z_all.push_back(packings[p].z_all);
      phi.push_back(packings[p].phi);
      pressure.push_back(packings[p].pressure);
      rattlers.push_back(packings[p].rattler_fraction);
      if (packings[p].n_m) n_m.push_back(*packings[p].n_m);
      if (packings[p].isostatic_margin) margin.push_back(*packings[p].isostatic_margin);
      if (packings[p].z_c) z_c.push_back(*packings[p].z_c);
      if (packings[p].phi_c) phi_c.push_back(*packings[p].phi_c);
    }
    g.stats = force_statistics(group_samples, s);
    g.z = mean_over(z);
    g.z_all = mean_over(z_all);
    g.phi = mean_over(phi);
    g.pressure = mean_over(pressure);
    g.rattler_fraction = mean_over(rattlers);
    g.n_m = mean_over(n_m);
    g.margin = mean_over(margin);
    g.z_c = mean_over(z_c);
    g.phi_c = mean_over(phi_c);
    results.push_back(std::move(g));
  }

  // kappa_inf of the theory: given, else measured at mu = inf, else the paper's value.
  double kappa_inf = theory::paper_kappa(D);
  std::string kappa_source = "paper";
  if (o.kappa_inf) {
    kappa_inf = *o.kappa_inf;
    kappa_source = "given";
  } else if (!results.empty() && std::isinf(results.back().mu) && results.back().stats.fits.kappa.defined()) {
    kappa_inf = results.back().stats.fits.kappa.value;
    kappa_source = "measured at mu = inf";
  }

  fs::create_directories(o.out);
  // An earlier summary goes first: while the tables are rewritten, no summary claims them complete.
  fs::remove(fs::path(o.out) / "summary.json");
  nlohmann::json groups_json = nlohmann::json::array();
  io::CsvTable coordination = {{"mu", {}},        {"packings", {}},       {"z", {}},         {"z_error", {}},
                               {"z_all", {}},     {"phi", {}},            {"phi_error", {}}, {"z_c", {}},
                               {"z_c_error", {}}, {"phi_c", {}},          {"phi_c_error", {}}, {"kappa", {}},
                               {"kappa_error", {}}, {"sliding_fraction", {}}, {"sliding_fraction_error", {}},
                               {"n_m", {}},       {"isostatic_margin", {}}, {"lambda", {}},  {"collapse_distance", {}},
                               {"z_theory", {}},  {"phi_theory", {}},     {"sliding_fraction_theory", {}},
                               {"isostatic_margin_theory", {}}};
  for (GroupResult& g : results) {
    ForceStatisticsSettings s = base;
    s.mu = g.mu;
    // The measured collapse factor lambda = 2/(6 - z) in 3D, 1 in 2D (THEORY.md).
    // Defined for frictional packings: lambda = 1 in 2D, and in 3D for 4 <= z < 6 (lambda >= 1).
    const bool collapses = g.mu > 0.0 && std::isfinite(g.mu) && (D == 2 || (g.z.value >= D + 1 && g.z.value < 2 * D));
    g.lambda = collapses ? theory::collapse_factor(D, g.z.value) : NAN;
    if (collapses)
      g.collapse_distance = collapse_distance(g.stats.distributions.ratio, s, kappa_inf, g.lambda);
    g.theory = theory::predict_coordination(D, kappa_inf, g.mu);
    const fs::path dir = fs::path(o.out) / g.name;
    fs::create_directories(dir);
    write_group_tables(dir, D, g, kappa_inf);

    const ForceFits& f = g.stats.fits;
    const std::vector<double> row = {g.mu,
                                     static_cast<double>(g.members.size()),
                                     g.z.value,
                                     g.z.error,
                                     g.z_all.value,
                                     g.phi.value,
                                     g.phi.error,
                                     g.z_c.value,
                                     g.z_c.error,
                                     g.phi_c.value,
                                     g.phi_c.error,
                                     f.kappa.value,
                                     f.kappa.error,
                                     f.sliding_fraction.front().value,
                                     f.sliding_fraction.front().error,
                                     g.n_m.value,
                                     g.margin.value,
                                     g.lambda,
                                     g.collapse_distance,
                                     g.theory.z,
                                     g.theory.phi.value_or(NAN),
                                     g.theory.sliding_fraction,
                                     g.theory.isostatic_margin};
    for (std::size_t c = 0; c < row.size(); ++c) coordination[c].values.push_back(row[c]);

    nlohmann::json members = nlohmann::json::array();
    for (std::size_t p : g.members) {
      const PackingSummary& ps = packings[p];
      members.push_back({{"file", ps.path},
                         {"grains", ps.grains},
                         {"contacts", ps.contacts},
                         {"backbone_contacts", samples[p].size()},
                         {"z", ps.z},
                         {"z_all", ps.z_all},
                         {"rattler_fraction", ps.rattler_fraction},
                         {"phi", ps.phi},
                         {"pressure", ps.pressure},
                         {"kappa", optional_json(ps.kappa)},
                         {"n_m", optional_json(ps.n_m)},
                         {"isostatic_margin", optional_json(ps.isostatic_margin)},
                         {"force_residual", ps.force_residual},
                         {"z_c", optional_json(ps.z_c)},
                         {"phi_c", optional_json(ps.phi_c)}});
    }
    groups_json.push_back({{"name", g.name},
                           {"mu", friction_json(g.mu)},
                           {"packings", members},
                           {"contacts", g.stats.distributions.contacts},
                           {"error_method", g.stats.error_method},
                           {"z", estimate_json(g.z)},
                           {"z_all", estimate_json(g.z_all)},
                           {"phi", estimate_json(g.phi)},
                           {"z_c", estimate_json(g.z_c)},
                           {"phi_c", estimate_json(g.phi_c)},
                           {"pressure", estimate_json(g.pressure)},
                           {"rattler_fraction", estimate_json(g.rattler_fraction)},
                           {"n_m", estimate_json(g.n_m)},
                           {"isostatic_margin", estimate_json(g.margin)},
                           {"fits", fits_json(f, tolerances)},
                           {"lambda", number_json(g.lambda)},
                           {"collapse_distance", number_json(g.collapse_distance)},
                           {"theory",
                            {{"z", g.theory.z},
                             {"phi", g.theory.phi ? nlohmann::json(*g.theory.phi) : nlohmann::json(nullptr)},
                             {"lambda", number_json(g.theory.lambda)},
                             {"sliding_fraction", g.theory.sliding_fraction},
                             {"n_m", g.theory.n_m},
                             {"isostatic_margin", g.theory.isostatic_margin}}},
                           {"directory", g.name}});
  }
  io::write_csv_table((fs::path(o.out) / "coordination.csv").string(), coordination);

  const ForceStatisticsSettings& s = base;
  nlohmann::json summary = {
      {"granjam_version", GRANJAM_VERSION},
      {"dim", D},
      {"kappa_inf", {{"value", kappa_inf}, {"source", kappa_source}}},
      {"settings",
       {{"force_threshold", o.force_threshold},
        {"rattler_min_contacts", o.rattler_min_contacts ? nlohmann::json(*o.rattler_min_contacts) : nlohmann::json("default")},
        {"sliding_tolerances", tolerances},
        {"normalisation", "each packing by its own <F_n> and <|F_t|>"},
        {"ratio_bins", {{"min", s.ratio_min}, {"max", s.ratio_max}, {"per_decade", s.ratio_bins_per_decade}}},
        {"ratio_slope_small_max_kappa_u", s.small_ratio_max},
        {"ratio_slope_large_min_kappa_u", s.large_ratio_min},
        {"peak_exclusion", s.peak_exclusion},
        {"min_count", s.min_count},
        {"force_bins", {{"max", s.force_max}, {"count", s.force_bins}}},
        {"angle_bins", s.angle_bins},
        {"tail_min", s.tail_min},
        {"bootstrap_resamples", s.bootstrap_resamples},
        {"bootstrap_seed", s.bootstrap_seed}}},
      {"groups", groups_json}};
  // summary.json last: its presence means every table of the run is complete.
  io::write_file_atomically((fs::path(o.out) / "summary.json").string(),
                            [&](std::ostream& out) { out << summary.dump(2) << '\n'; });

  if (o.json) {
    print_json(summary);
    return;
  }
  std::cout << fmt::format("granjam analyze: {} packings, {}D, kappa_inf = {:.4g} ({}); tables in {}\n",
                           packings.size(), D, kappa_inf, kappa_source, o.out);
  auto pm = [](const Estimate& e, int digits) {
    if (!e.defined()) return std::string("-");
    if (!(e.error == e.error)) return fmt::format("{:.{}f}", e.value, digits);
    return fmt::format("{:.{}f}+-{:.{}f}", e.value, digits, e.error, digits);
  };
  std::cout << fmt::format("{:>7} {:>4} {:>16} {:>16} {:>15} {:>14} {:>14} {:>14} {:>14} {:>8} {:>8}\n", "mu", "pack",
                           "z", "phi", "kappa", "slope small", "slope large", "a (tail)", "S", "z theory", "S theory");
  for (const GroupResult& g : results) {
    const ForceFits& f = g.stats.fits;
    std::cout << fmt::format("{:>7} {:>4} {:>16} {:>16} {:>15} {:>14} {:>14} {:>14} {:>14} {:>8.4f} {:>8.4f}\n",
                             std::isinf(g.mu) ? "inf" : fmt::format("{:g}", g.mu), g.members.size(), pm(g.z, 4),
                             pm(g.phi, 5), pm(f.kappa, 3), pm(f.small_ratio_slope, 2), pm(f.large_ratio_slope, 2),
                             pm(f.tail_a, 3), pm(f.sliding_fraction.front(), 4), g.theory.z, g.theory.sliding_fraction);
  }
}

}  // namespace

void register_analyze(CLI::App& app) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* cmd = app.add_subcommand("analyze", "Force statistics of packing files superposed per mu (kappa, P_mu(u), "
                                            "P(f_t, f_n), P(f, theta)/g, P(f_n), P(f_t), S) beside the theory");
  cmd->add_option("packings", o->inputs,
                  "granjam packing files (HDF5) or campaign directories of granjam sweep (their done units), one "
                  "dimension")
      ->required();
  cmd->add_option("--out", o->out, "directory for the CSV tables and summary.json (created)")->required();
  cmd->add_flag("--json", o->json, "print summary.json on stdout");
  cmd->add_option("--force-threshold", o->force_threshold, "a contact bears force when F_n > EPS <F_n>")
      ->type_name("EPS")
      ->capture_default_str();
  cmd->add_option("--rattler-min-contacts", o->rattler_min_contacts,
                  "rattlers have fewer than M force-bearing contacts (default: d + 1 at mu = 0, else 2)")
      ->type_name("M");
  cmd->add_option("--sliding-tolerance", o->sliding_tolerances,
                  "comma-separated eps_s: |F_t| >= (1 - eps_s) mu F_n slides (default 1e-3,1e-6,1e-2)")
      ->type_name("LIST");
  cmd->add_option("--kappa-inf", o->kappa_inf,
                  "kappa_inf of the theory (default: measured in the mu = inf packings, else the paper's 3.43 / 3.80)")
      ->type_name("K");
  cmd->add_option("--bootstrap", o->bootstrap, "bootstrap resamples for groups of one packing (0: no errors)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the bootstrap")->check(whole_number())->capture_default_str();
  cmd->add_option("--angle-bins", o->angle_bins, "theta bins of P(f, theta)/g(theta) on [0, pi/2]")->capture_default_str();
  cmd->add_option("--ratio-bins", o->ratio_bins_per_decade, "bins per decade of P_mu(u)")->capture_default_str();
  cmd->add_flag("--include-not-static", o->include_not_static,
                "also analyse packings whose file does not say static_reached = 1 (unfinished pack runs, imports "
                "that failed the force-balance check)");
  cmd->callback([o] {
    o->inputs = expand_campaigns(o->inputs);
    validate(*o);
    int dim = 0;
    for (const std::string& path : o->inputs) {
      const int d = io::packing_dimension(path);
      if (dim != 0 && d != dim)
        throw InputError(path, fmt::format("packing file '{}' is {}D, the first one {}D: analyse one dimension at a time",
                                           path, d, dim));
      dim = d;
    }
    with_dimension(dim, [&](auto d) { run<decltype(d)::value>(*o); });
  });
}

}  // namespace granjam::cli
