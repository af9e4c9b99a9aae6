// The numbers of a contact network that granjam info, granjam analyze, granjam sweep and the
// Python module all report, computed in one place (definitions: docs/analysis.md, A1-A10).
#pragma once

#include <cstddef>
#include <optional>

#include "granjam/analysis/contact_network.hpp"

namespace granjam::analysis {

template <int D>
struct NetworkSummary {
  RattlerAnalysis rattlers;             ///< force-bearing contacts, rattlers, z (A1-A2)
  double z_all = 0.0;                   ///< every contact, every grain (A5)
  double phi = 0.0;                     ///< volume fraction
  Tensor<D> stress{};                   ///< contact Love–Weber stress
  double pressure = 0.0;                ///< trace(stress) / D
  std::optional<double> kappa;          ///< <F_n> / <|F_t|> (A10)
  double sliding_tolerance = 0.0;       ///< eps_s of S, n_m and the margin
  std::optional<double> sliding_fraction, n_m, isostatic_bound, isostatic_margin;  // (A7)-(A9)
  BalanceResiduals residuals;
};

/// Rattlers removed with `min_contacts` (default: d + 1 at mu = 0, else 2) and force threshold
/// `eps`, then every summary number of the network at friction `mu` and sliding tolerance eps_s.
template <int D>
NetworkSummary<D> summarize_network(const ContactNetwork<D>& net, double mu, double eps,
                                    std::optional<int> min_contacts, double eps_s);

}  // namespace granjam::analysis
