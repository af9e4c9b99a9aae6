// granjam info: the contact network of a packing file — volume fraction, contact stress and
// pressure, coordination number with rattlers removed (and by other rules), fabric, sliding
// fraction, mobilised contacts and the margin of generalised isostaticity, kappa, crystalline
// order, force and torque balance. Definitions: docs/analysis.md. With --verify, the file's
// content checksum is recomputed and compared first (exit 5 on a mismatch or a missing one).
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "granjam/analysis/bond_order.hpp"
#include "granjam/analysis/contact_network.hpp"
#include "granjam/analysis/network_statistics.hpp"
#include "granjam/analysis/network_summary.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

struct InfoOptions {
  std::string input;
  bool json = false;
  bool verify = false;
  double force_threshold = analysis::kDefaultForceBearingThreshold;
  std::optional<int> rattler_min_contacts;
  std::optional<std::string> sliding_tolerances;  // comma-separated; unset: the defaults
  double mu_override = 0.0;
  bool has_mu_override = false;
};

/// The validated settings of one analysis.
struct InfoSettings {
  double force_threshold = 0.0;
  std::optional<int> rattler_min_contacts;
  std::vector<double> sliding_tolerances;  ///< the first one gives n_m and the margin
};

InfoSettings validate(const InfoOptions& o) {
  InfoSettings s;
  if (!(o.force_threshold >= 0.0) || !std::isfinite(o.force_threshold))
    throw InputError("--force-threshold", fmt::format("must be a finite number >= 0 (got {})", o.force_threshold));
  s.force_threshold = o.force_threshold;
  if (o.rattler_min_contacts && *o.rattler_min_contacts < 1)
    throw InputError("--rattler-min-contacts", fmt::format("must be at least 1 (got {})", *o.rattler_min_contacts));
  s.rattler_min_contacts = o.rattler_min_contacts;
  s.sliding_tolerances = parse_sliding_tolerances(o.sliding_tolerances);
  return s;
}

double friction_of(const InfoOptions& o, const io::PackingMetadata& metadata) {
  if (o.has_mu_override) return o.mu_override;
  return packing_friction(o.input, metadata);
}

std::string optional_text(const std::optional<double>& v) { return v ? fmt::format("{:.4g}", *v) : "undefined"; }

template <int D>
nlohmann::json tensor_json(const Tensor<D>& t) {
  nlohmann::json rows = nlohmann::json::array();
  for (int a = 0; a < D; ++a) {
    nlohmann::json row = nlohmann::json::array();
    for (int b = 0; b < D; ++b) row.push_back(t[a][b]);
    rows.push_back(row);
  }
  return rows;
}

template <int D>
std::string tensor_text(const Tensor<D>& t) {
  std::string s;
  for (int a = 0; a < D; ++a) {
    s += a == 0 ? "[" : " [";
    for (int b = 0; b < D; ++b) s += fmt::format("{}{:.4g}", b == 0 ? "" : ", ", t[a][b]);
    s += "]";
  }
  return s;
}

/// The one-line message of a failed --verify, naming the file.
std::string checksum_failure(const std::string& path, const io::ChecksumCheck& check) {
  if (!check.stored)
    return fmt::format("{}: content checksum missing (a file written before checksums, or not by granjam); "
                       "computed {}",
                       path, check.computed);
  return fmt::format("{}: content checksum mismatch: stored {}, computed {} (the file was changed or damaged)", path,
                     *check.stored, check.computed);
}

template <int D>
void run(const InfoOptions& o, const InfoSettings& s) {
  using namespace analysis;
  const io::Packing<D> packing = io::read_packing<D>(o.input);
  std::optional<io::ChecksumCheck> check;
  if (o.verify) {
    check = io::verify_checksum(packing);
    // Text: nothing on stdout for a file that fails; JSON: the object (with "ok": false) first.
    if (!check->ok && !o.json) throw IntegrityError(checksum_failure(o.input, *check));
  }
  const double mu = friction_of(o, packing.metadata);
  const ContactNetwork<D> net = network_from_packing(packing);
  const double primary_eps = s.sliding_tolerances.front();
  const NetworkSummary<D> sum = summarize_network(net, mu, s.force_threshold, s.rattler_min_contacts, primary_eps);
  const RattlerAnalysis& r = sum.rattlers;
  const int m = r.min_contacts;
  const Tensor<D>& sigma = sum.stress;
  const double pressure = sum.pressure, phi = sum.phi, z_all = sum.z_all;
  const BalanceResiduals& residuals = sum.residuals;
  const std::optional<double>&kappa = sum.kappa, &n_m = sum.n_m, &bound = sum.isostatic_bound,
                             &margin = sum.isostatic_margin;
  const Tensor<D> fabric = fabric_tensor(net, r);
  double bond_order = 0.0;  // Q6 in 3D, |<psi_6>| in 2D, over every contact
  if constexpr (D == 3)
    bond_order = steinhardt_q6(net);
  else
    bond_order = hexatic_psi6(net);
  const LocalBondOrder local_order = local_bond_order(net);

  std::vector<int> rules = {D + 1, 2, 1};
  std::vector<RattlerAnalysis> by_rule;
  for (int rule : rules) by_rule.push_back(remove_rattlers(net.grain_count(), net.pairs, net.normal_force,
                                                           s.force_threshold, rule));

  if (o.json) {
    nlohmann::json z_by_rule = nlohmann::json::object();
    for (std::size_t k = 0; k < rules.size(); ++k)
      z_by_rule[std::to_string(rules[k])] = {{"z", by_rule[k].z}, {"rattler_fraction", by_rule[k].rattler_fraction}};
    nlohmann::json sliding = nlohmann::json::object(), n_m_by = nlohmann::json::object(),
                   margin_by = nlohmann::json::object();
    for (double eps_s : s.sliding_tolerances) {
      sliding[tolerance_key(eps_s)] = optional_json(sliding_fraction(net, r, mu, eps_s));
      const auto n = mobilised_contacts_per_grain(net, r, mu, eps_s);
      n_m_by[tolerance_key(eps_s)] = optional_json(n);
      margin_by[tolerance_key(eps_s)] =
          n ? nlohmann::json(r.z - generalised_isostatic_bound(D, *n)) : nlohmann::json(nullptr);
    }
    nlohmann::json j = {{"file", o.input},
                        {"dim", D},
                        {"n", net.grain_count()},
                        {"contacts", net.contact_count()},
                        {"mu", friction_json(mu)},
                        {"phi", phi},
                        {"pressure", pressure},
                        {"stress", tensor_json<D>(sigma)},
                        {"stress_part", "contact"},
                        {"force_threshold", s.force_threshold},
                        {"force_threshold_newtons", r.force_threshold},
                        {"rattler_min_contacts", m},
                        {"z", r.z},
                        {"rattlers", r.rattler_count},
                        {"rattler_fraction", r.rattler_fraction},
                        {"backbone_contacts", r.backbone_contacts},
                        {"mean_normal_force", r.mean_normal_force},
                        {"z_all", z_all},
                        {"z_by_rule", z_by_rule},
                        {"fabric", tensor_json<D>(fabric)},
                        {"sliding_tolerance", primary_eps},
                        {"sliding_fraction", sliding},
                        {"sliding_flag_fraction", optional_json(sliding_flag_fraction(net, r))},
                        {"n_m", optional_json(n_m)},
                        {"n_m_by_tolerance", n_m_by},
                        {"isostatic_bound", optional_json(bound)},
                        {"isostatic_margin", optional_json(margin)},
                        {"isostatic_margin_by_tolerance", margin_by},
                        {"kappa", optional_json(kappa)},
                        {"force_residual", residuals.force},
                        {"torque_residual", residuals.torque}};
    const char* order_key = D == 3 ? "q6" : "psi6";
    j[order_key] = bond_order;
    j[std::string(order_key) + "_local"] = local_order.mean_order;
    j["local_order_grains"] = local_order.counted_grains;
    j["crystal_fraction"] = local_order.crystal_fraction;
    if (check) {
      j["checksum"] = {{"stored", check->stored ? nlohmann::json(*check->stored) : nlohmann::json(nullptr)},
                       {"computed", check->computed},
                       {"ok", check->ok}};
    }
    print_json(j);
    if (check && !check->ok) throw IntegrityError(checksum_failure(o.input, *check));
    return;
  }

  const char* unit = D == 3 ? "Pa" : "N/m";
  std::cout << fmt::format("granjam info: {} ({}D, {} grains, {} contacts, mu = {})\n", o.input, D, net.grain_count(),
                           net.contact_count(), mu);
  std::cout << fmt::format("  volume fraction     {:.5f}\n", phi);
  std::cout << fmt::format("  pressure            {:.5g} {} (contact part of the Love-Weber stress)\n", pressure, unit);
  std::cout << fmt::format("  stress              {} {}\n", tensor_text<D>(sigma), unit);
  std::cout << fmt::format("  force-bearing       F_n > {:g} <F_n> = {:.4g} N\n", s.force_threshold, r.force_threshold);
  std::cout << fmt::format("  z                   {:.4f} (rattlers: fewer than m = {} contacts, {} grains = {:.2f} %)\n",
                           r.z, m, r.rattler_count, 100.0 * r.rattler_fraction);
  std::cout << "  z by rule          ";
  for (std::size_t k = 0; k < rules.size(); ++k)
    std::cout << fmt::format(" m = {}: {:.4f} ({:.2f} % rattlers){}", rules[k], by_rule[k].z,
                             100.0 * by_rule[k].rattler_fraction, k + 1 < rules.size() ? ";" : "\n");
  std::cout << fmt::format("  z_all               {:.4f} (every contact, every grain)\n", z_all);
  std::cout << fmt::format("  fabric              {} (per contact, trace 1)\n", tensor_text<D>(fabric));
  std::cout << "  sliding fraction   ";
  for (std::size_t k = 0; k < s.sliding_tolerances.size(); ++k)
    std::cout << fmt::format(" eps_s = {:g}: {}{}", s.sliding_tolerances[k],
                             optional_text(sliding_fraction(net, r, mu, s.sliding_tolerances[k])),
                             k + 1 < s.sliding_tolerances.size() ? ";" : "\n");
  std::cout << fmt::format("  sliding flag        {} of the backbone contacts\n",
                           optional_text(sliding_flag_fraction(net, r)));
  std::cout << fmt::format("  n_m                 {} sliding contacts per non-rattler (eps_s = {:g})\n",
                           optional_text(n_m), primary_eps);
  std::cout << fmt::format("  isostatic margin    z - (d + 1 + 2 n_m / d) = {}\n", optional_text(margin));
  std::cout << fmt::format("  kappa               {} (<F_n> / <|F_t|>)\n", optional_text(kappa));
  if constexpr (D == 3)
    std::cout << fmt::format("  Q6                  {:.4f} (global, every contact); local <q6_i> {:.4f}\n", bond_order,
                             local_order.mean_order);
  else
    std::cout << fmt::format("  psi6                {:.4f} (global |<psi_6>|, every contact); local <|psi_6,i|> {:.4f}\n",
                             bond_order, local_order.mean_order);
  std::cout << fmt::format("  crystal-like        {:.4f} of the {} grains with >= {} neighbours within {} (R_i + R_j)\n",
                           local_order.crystal_fraction, local_order.counted_grains, D + 1,
                           1.0 + kDefaultNeighbourShell);
  std::cout << fmt::format("  force residual      {:.3g} <F_n> (largest on a non-rattler)\n", residuals.force);
  std::cout << fmt::format("  torque residual     {:.3g} <F_n><R>\n", residuals.torque);
  if (check) std::cout << fmt::format("  checksum ok ({})\n", check->computed);
}

}  // namespace

void register_info(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  auto* cmd = app.add_subcommand("info", "Contact network of a packing file: phi, stress, z, rattlers, fabric, sliding, "
                                         "isostaticity, kappa, crystalline order, force balance");
  cmd->add_option("packing", o->input, "granjam packing file (HDF5)")->required();
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_flag("--verify", o->verify,
                "recompute the file's content checksum and compare it with the stored one; exit 5 when it differs "
                "or is missing");
  cmd->add_option("--force-threshold", o->force_threshold,
                  "a contact bears force when F_n > EPS <F_n> (<F_n> over every contact)")
      ->type_name("EPS")
      ->capture_default_str();
  cmd->add_option("--rattler-min-contacts", o->rattler_min_contacts,
                  "rattlers have fewer than M force-bearing contacts, removed iteratively (default: d + 1 at mu = 0, "
                  "else 2)")
      ->type_name("M");
  cmd->add_option("--sliding-tolerance", o->sliding_tolerances,
                  "comma-separated eps_s: a contact slides when |F_t| >= (1 - eps_s) mu F_n; the first gives n_m "
                  "and the isostatic margin (default 1e-3,1e-6,1e-2)")
      ->type_name("LIST");
  auto* mu = add_friction_option(*cmd, o->mu_override, "friction coefficient, instead of the file's attribute mu");
  cmd->callback([o, mu] {
    o->has_mu_override = mu->count() > 0;
    const InfoSettings settings = validate(*o);
    const int dim = io::packing_dimension(o->input);
    with_dimension(dim, [&](auto d) { run<d()>(*o, settings); });
  });
}

}  // namespace granjam::cli
