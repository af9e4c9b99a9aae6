// Statistics of a contact network beyond z and the stress (what `granjam info` reports): the
// fabric tensor, the sliding fraction and the mobilised contacts per grain, the margin of
// generalised isostaticity, the force ratio kappa and the coordination of every grain (the
// crystalline order is bond_order.hpp). Every function only reads the network. Definitions and
// equation numbers (A5)-(A10): docs/analysis.md.
#pragma once

#include <optional>
#include <vector>

#include <cmath>

#include "granjam/analysis/contact_network.hpp"

namespace granjam::analysis {

/// Default tolerances eps_s of a sliding contact, |F_t| >= (1 - eps_s) mu F_n; `granjam info`
/// uses the first for n_m and the isostatic margin and reports S for every one.
inline const std::vector<double> kDefaultSlidingTolerances = {1e-3, 1e-6, 1e-2};

/// z_all = 2 M / N over every contact and every grain, rattlers included (A5); 0 without grains.
template <int D>
double coordination_all(const ContactNetwork<D>& net);

/// Fabric tensor of the backbone, one unit weight per contact (A6):
///   phi_ab = (1/M') sum_{backbone c} n_a n_b,   tr phi = 1, phi = I/d when isotropic.
/// The per-grain fabric (1/N') sum_grains sum_contacts n n is z phi. Zero without a backbone.
template <int D>
Tensor<D> fabric_tensor(const ContactNetwork<D>& net, const RattlerAnalysis& r);

/// The sliding test of (A7), |F_t| >= (1 - eps_s) mu F_n, in one expression for `info` and
/// `analyze`: written with u = |F_t|/F_n instead, a contact exactly at the Coulomb cap rounds to
/// either side (at eps_s = 0 the two had counted 100 % and 99.1 % of the same contacts). False at
/// mu = inf (|F_t| is finite).
inline bool at_coulomb_limit(double tangential_norm, double normal_force, double mu, double eps_s) {
  return std::isfinite(mu) && tangential_norm >= (1.0 - eps_s) * mu * normal_force;
}

/// Number of backbone contacts with |F_t| >= (1 - eps_s) mu F_n (A7). None slides at mu = inf.
template <int D>
std::size_t sliding_contacts(const ContactNetwork<D>& net, const RattlerAnalysis& r, double mu, double eps_s);

/// S = sliding backbone contacts / backbone contacts (A7). Undefined (nullopt) at mu = 0, where
/// every contact sits on the (zero) Coulomb limit, and without backbone contacts.
template <int D>
std::optional<double> sliding_fraction(const ContactNetwork<D>& net, const RattlerAnalysis& r, double mu, double eps_s);

/// Fraction of the backbone contacts whose stored sliding flag is set (the engine's Coulomb cap
/// was active in the last evaluation); nullopt without backbone contacts.
template <int D>
std::optional<double> sliding_flag_fraction(const ContactNetwork<D>& net, const RattlerAnalysis& r);

/// n_m = mobilised (sliding) backbone contacts per non-rattler, N_s / N' = S z / 2 (A8;
/// Shundyak, van Hecke & van Saarloos 2007). Undefined where S is.
template <int D>
std::optional<double> mobilised_contacts_per_grain(const ContactNetwork<D>& net, const RattlerAnalysis& r, double mu,
                                                   double eps_s);

/// Generalised isostaticity bound z_iso = d + 1 + 2 n_m / d (A9); a stable frictional packing
/// has z >= z_iso, and the margin is z - z_iso.
double generalised_isostatic_bound(int dim, double n_m);

/// kappa = <F_n> / <|F_t|> over the backbone contacts (A10); nullopt when <|F_t|> = 0 (as at
/// mu = 0) or without backbone contacts.
template <int D>
std::optional<double> force_ratio_kappa(const ContactNetwork<D>& net, const RattlerAnalysis& r);

/// Unit branch vectors (minimum image, from i to j) of every contact of the network.
template <int D>
std::vector<Vec<D>> contact_normals(const ContactNetwork<D>& net);

}  // namespace granjam::analysis
