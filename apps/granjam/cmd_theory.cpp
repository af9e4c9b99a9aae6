// granjam theory: the paper's predictions at one (d, kappa, mu) — z_c from the extended Maxwell
// counting, phi (3D), the collapse factor lambda, the sliding fraction, eta, n_m and the margin of
// generalised isostaticity — or tables of them against mu, of the ratio distribution against u, and
// of the density of states against theta. Formulas: docs/theory.md.
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "granjam/io/csv_table.hpp"
#include "granjam/theory/force_distributions.hpp"
#include "granjam/theory/maxwell_counting.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

struct TheoryOptions {
  int dim = 3;
  std::optional<double> kappa;
  double mu = 0.0;
  bool has_mu = false;
  std::optional<std::string> table;
  std::optional<double> mu_min, mu_max, u_min, u_max;
  std::optional<int> points;
  std::optional<std::string> csv;
  bool json = false;
};

enum class TableKind { none, mu, u, theta };

/// The validated request.
struct TheorySettings {
  int dim = 3;
  double kappa = 0.0;
  bool kappa_from_paper = true;
  std::optional<double> mu;  ///< set without a table and for --table u
  TableKind table = TableKind::none;
  std::string table_name;
  double range_min = 0.0, range_max = 0.0;  ///< log-spaced mu or u range
  int points = 81;
  std::optional<std::string> csv;
};

constexpr int kDefaultPoints = 81;
constexpr int kMaxPoints = 1000000;

void require_positive_finite(const char* option, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError(option, fmt::format("must be a finite number > 0 (got {})", value));
}

/// Checks a log-spaced range given by two options (defaults lo, hi) that only `table` uses.
void validate_range(const char* min_name, const char* max_name, const std::optional<double>& given_min,
                    const std::optional<double>& given_max, bool used, const std::string& table, double lo, double hi,
                    TheorySettings& s) {
  if (!used) {
    if (given_min) throw InputError(min_name, fmt::format("only with --table {}", table));
    if (given_max) throw InputError(max_name, fmt::format("only with --table {}", table));
    return;
  }
  s.range_min = given_min.value_or(lo);
  s.range_max = given_max.value_or(hi);
  require_positive_finite(min_name, s.range_min);
  require_positive_finite(max_name, s.range_max);
  if (!(s.range_min < s.range_max))
    throw InputError(min_name, fmt::format("must be below {} (got {} and {})", max_name, s.range_min, s.range_max));
}

TheorySettings validate(const TheoryOptions& o) {
  TheorySettings s;
  if (o.dim != 2 && o.dim != 3) throw InputError("--dim", fmt::format("must be 2 or 3 (got {})", o.dim));
  s.dim = o.dim;
  if (o.table) {
    s.table_name = *o.table;
    if (s.table_name == "mu")
      s.table = TableKind::mu;
    else if (s.table_name == "u")
      s.table = TableKind::u;
    else if (s.table_name == "theta")
      s.table = TableKind::theta;
    else
      throw InputError("--table", fmt::format("must be mu, u or theta (got '{}')", s.table_name));
  }
  if (o.kappa) {
    if (s.table == TableKind::theta) throw InputError("--kappa", "not used by --table theta");
    require_positive_finite("--kappa", *o.kappa);
    s.kappa = *o.kappa;
    s.kappa_from_paper = false;
  } else {
    s.kappa = theory::paper_kappa(s.dim);
  }
  const bool needs_mu = s.table == TableKind::none || s.table == TableKind::u;
  if (needs_mu && !o.has_mu)
    throw InputError("--mu", "required (a number >= 0 or inf), except with --table mu or --table theta");
  if (!needs_mu && o.has_mu)
    throw InputError("--mu", fmt::format("not used by --table {}{}", s.table_name,
                                         s.table == TableKind::mu ? " (its range is --mu-min, --mu-max)" : ""));
  if (needs_mu) s.mu = o.mu;
  if (s.table == TableKind::u && s.dim == 3 && o.mu == 0.0)
    throw InputError("--mu", "--table u needs mu > 0 in 3D: the collapse factor lambda diverges at mu = 0");
  validate_range("--mu-min", "--mu-max", o.mu_min, o.mu_max, s.table == TableKind::mu, "mu", 1e-4, 1e4, s);
  validate_range("--u-min", "--u-max", o.u_min, o.u_max, s.table == TableKind::u, "u", 1e-3, 1e3, s);
  if (o.points) {
    if (s.table == TableKind::none) throw InputError("--points", "only with --table");
    if (*o.points < 2 || *o.points > kMaxPoints)
      throw InputError("--points", fmt::format("must lie in [2, {}] (got {})", kMaxPoints, *o.points));
  }
  s.points = o.points.value_or(kDefaultPoints);
  if (o.csv) {
    if (s.table == TableKind::none) throw InputError("--csv", "only with --table");
    require_writable_output("--csv", *o.csv);
    s.csv = o.csv;
  }
  return s;
}

/// n points from lo to hi, equally spaced in log (endpoints exact; decades exact where they fall on
/// the grid, as 10^(integer) is).
std::vector<double> log_spaced(double lo, double hi, int n) {
  std::vector<double> v(n);
  const double a = std::log10(lo), b = std::log10(hi);
  for (int k = 0; k < n; ++k) v[k] = std::pow(10.0, a + (b - a) * k / (n - 1));
  v.front() = lo;
  v.back() = hi;
  return v;
}

using Table = io::CsvTable;  // named columns of equal length

Table mu_table(const TheorySettings& s) {
  Table t = {{"mu", {}}, {"z", {}}};
  if (s.dim == 3) t.push_back({"phi", {}});
  for (const char* name : {"lambda", "sliding_fraction", "eta", "n_m", "isostatic_margin"}) t.push_back({name, {}});
  for (double mu : log_spaced(s.range_min, s.range_max, s.points)) {
    const theory::MaxwellPrediction p = theory::predict_coordination(s.dim, s.kappa, mu);
    std::size_t k = 0;
    t[k++].values.push_back(mu);
    t[k++].values.push_back(p.z);
    if (p.phi) t[k++].values.push_back(*p.phi);
    for (double v : {p.lambda, p.sliding_fraction, p.eta, p.n_m, p.isostatic_margin}) t[k++].values.push_back(v);
  }
  return t;
}

Table u_table(const TheorySettings& s, double lambda) {
  Table t = {{"u", {}}, {"p_inf", {}}, {"cdf_inf", {}}, {"collapse", {}}};
  for (double u : log_spaced(s.range_min, s.range_max, s.points)) {
    t[0].values.push_back(u);
    t[1].values.push_back(theory::ratio_density(s.dim, s.kappa, u));
    t[2].values.push_back(theory::ratio_cumulative(s.dim, s.kappa, u));
    t[3].values.push_back(theory::ratio_collapse_curve(s.dim, s.kappa, lambda, u));
  }
  return t;
}

Table theta_table(const TheorySettings& s) {
  Table t = {{"theta", {}}, {"g", {}}, {"p_less", {}}};
  for (int k = 0; k < s.points; ++k) {
    const double theta = k == s.points - 1 ? std::numbers::pi / 2.0 : std::numbers::pi / 2.0 * k / (s.points - 1);
    t[0].values.push_back(theta);
    t[1].values.push_back(theory::density_of_states(s.dim, theta));
    t[2].values.push_back(theory::angle_cumulative(s.dim, theta));
  }
  return t;
}

std::string number_text(double v) { return std::isinf(v) ? (v > 0 ? "inf" : "-inf") : fmt::format("{:.7g}", v); }

std::string kappa_note(const TheorySettings& s) {
  return s.kappa_from_paper ? "the paper's kappa_inf" : "given";
}

nlohmann::json inputs_json(const TheorySettings& s) {
  nlohmann::json j = {{"dim", s.dim}};
  if (s.table != TableKind::theta) {
    j["kappa"] = s.kappa;
    j["kappa_source"] = s.kappa_from_paper ? "paper" : "given";
  }
  if (s.mu) j["mu"] = friction_json(*s.mu);
  return j;
}

nlohmann::json prediction_json(const theory::MaxwellPrediction& p) {
  return {{"z", p.z},
          {"phi", p.phi ? nlohmann::json(*p.phi) : nlohmann::json(nullptr)},
          {"lambda", number_json(p.lambda)},
          {"sliding_fraction", p.sliding_fraction},
          {"eta", p.eta},
          {"n_m", p.n_m},
          {"isostatic_bound", p.isostatic_bound},
          {"isostatic_margin", p.isostatic_margin},
          {"z_frictionless", theory::frictionless_coordination(p.dim)},
          {"z_infinite_friction", theory::infinite_friction_coordination(p.dim)}};
}

void print_prediction(const TheorySettings& s, const theory::MaxwellPrediction& p) {
  std::cout << fmt::format("granjam theory: {}D, kappa = {:g} ({}), mu = {}\n", s.dim, s.kappa, kappa_note(s),
                           number_text(p.mu));
  std::cout << fmt::format("  z                   {:.6f}   (extended Maxwell counting, Eq. {}; z0 = {:g}, z_inf = {:g})\n",
                           p.z, s.dim == 3 ? 7 : 8, theory::frictionless_coordination(s.dim),
                           theory::infinite_friction_coordination(s.dim));
  if (p.phi)
    std::cout << fmt::format("  phi                 {:.6f}   (z / (z + 2 sqrt 3), Song, Wang & Makse 2008)\n", *p.phi);
  else
    std::cout << "  phi                 none       (no phi(z) relation in 2D)\n";
  const std::string lambda = std::isinf(p.lambda) ? "inf" : fmt::format("{:.6f}", p.lambda);
  std::cout << fmt::format("  lambda              {:<8}   (collapse factor, {})\n", lambda,
                           s.dim == 3 ? "2 / (6 - z)" : "1 in 2D");
  std::cout << fmt::format("  sliding fraction    {:.6f}   (S, Eq. 6)\n", p.sliding_fraction);
  std::cout << fmt::format("  eta                 {:.6f}   (1 - (1 - S) / lambda)\n", p.eta);
  std::cout << fmt::format("  n_m                 {:.6f}   (S z / 2 sliding contacts per grain)\n", p.n_m);
  std::cout << fmt::format("  isostatic bound     {:.6f}   (d + 1 + 2 n_m / d)\n", p.isostatic_bound);
  std::cout << fmt::format("  isostatic margin    {:.6f}   (z - bound; negative: the theory breaks generalised "
                           "isostaticity)\n",
                           p.isostatic_margin);
}

void print_table(const std::string& title, const Table& t) {
  std::cout << "# " << title << '\n';
  for (const io::CsvColumn& c : t) std::cout << fmt::format("{:>17}", c.name);
  std::cout << '\n';
  for (std::size_t r = 0; r < t.front().values.size(); ++r) {
    for (const io::CsvColumn& c : t) std::cout << fmt::format("{:>17}", number_text(c.values[r]));
    std::cout << '\n';
  }
}

void run(const TheoryOptions& o, const TheorySettings& s) {
  if (s.table == TableKind::none) {
    const theory::MaxwellPrediction p = theory::predict_coordination(s.dim, s.kappa, *s.mu);
    if (o.json) {
      nlohmann::json j = inputs_json(s);
      j.update(prediction_json(p));
      print_json(j);
    } else {
      print_prediction(s, p);
    }
    return;
  }

  Table t;
  std::string title;
  nlohmann::json j = inputs_json(s);
  if (s.table == TableKind::mu) {
    t = mu_table(s);
    title = fmt::format("granjam theory: {}D, kappa = {:g} ({}), z_c and S against mu ({} points, log-spaced)", s.dim,
                        s.kappa, kappa_note(s), s.points);
  } else if (s.table == TableKind::u) {
    const theory::MaxwellPrediction p = theory::predict_coordination(s.dim, s.kappa, *s.mu);
    t = u_table(s, p.lambda);
    title = fmt::format("granjam theory: {}D, kappa = {:g} ({}), P_inf(u), its cumulative and the collapse "
                        "lambda^2 P_inf(lambda u) at mu = {} (lambda = {:.7g}, S = {:.7g}; {} points, log-spaced)",
                        s.dim, s.kappa, kappa_note(s), number_text(*s.mu), p.lambda, p.sliding_fraction, s.points);
    j["lambda"] = number_json(p.lambda);
    j["sliding_fraction"] = p.sliding_fraction;
  } else {
    t = theta_table(s);
    title = fmt::format("granjam theory: {}D, density of states g(theta) and P_<(theta) ({} points on [0, pi/2])",
                        s.dim, s.points);
  }
  if (s.csv) io::write_csv_table(*s.csv, t);
  if (o.json) {
    j["table"] = s.table_name;
    j["points"] = s.points;
    nlohmann::json columns = nlohmann::json::array(), data = nlohmann::json::object();
    for (const io::CsvColumn& c : t) {
      columns.push_back(c.name);
      nlohmann::json values = nlohmann::json::array();
      for (double v : c.values) values.push_back(number_json(v));
      data[c.name] = values;
    }
    j["columns"] = columns;
    j["data"] = data;
    if (s.csv) j["csv"] = *s.csv;
    print_json(j);
  } else {
    print_table(title, t);
  }
}

}  // namespace

void register_theory(CLI::App& app) {
  auto o = std::make_shared<TheoryOptions>();
  auto* cmd = app.add_subcommand("theory", "The paper's predictions: z_c(mu) by extended Maxwell counting, phi, lambda, "
                                           "sliding fraction, eta, n_m, isostatic margin; tables against mu, u, theta");
  cmd->add_option("--dim", o->dim, "dimension, 2 or 3")->capture_default_str();
  cmd->add_option("--kappa", o->kappa, "kappa_inf = <F_n>/<F_t> at mu = inf (default: the paper's 3.43 in 3D, 3.80 in 2D)")
      ->type_name("KAPPA");
  auto* mu = add_friction_option(*cmd, o->mu, "friction coefficient (required without --table, and for --table u)");
  cmd->add_option("--table", o->table,
                  "print a table instead: mu (z_c, phi, lambda, S, eta, n_m, margin against log-spaced mu), u (P_inf(u), "
                  "its cumulative and the collapse curve at --mu), theta (g and P_<)")
      ->type_name("mu|u|theta");
  cmd->add_option("--mu-min", o->mu_min, "smallest mu of --table mu (default 1e-4)");
  cmd->add_option("--mu-max", o->mu_max, "largest mu of --table mu (default 1e4)");
  cmd->add_option("--u-min", o->u_min, "smallest u of --table u (default 1e-3)");
  cmd->add_option("--u-max", o->u_max, "largest u of --table u (default 1e3)");
  cmd->add_option("--points", o->points, "rows of the table (default 81)");
  cmd->add_option("--csv", o->csv, "also write the table as CSV to FILE (atomically)")->type_name("FILE");
  cmd->add_flag("--json", o->json, "print one JSON object (tables as arrays under \"data\")");
  cmd->callback([o, mu] {
    o->has_mu = mu->count() > 0;
    const TheorySettings settings = validate(*o);
    run(*o, settings);
  });
}

}  // namespace granjam::cli
