// Fabric, sliding, kappa and coordination of every grain of a contact network (docs/analysis.md,
// Eqs. A5-A10; the bond order A11-A12b is bond_order.cpp).
#include "granjam/analysis/network_statistics.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>

#include "granjam/theory/maxwell_counting.hpp"

namespace granjam::analysis {
namespace {

template <int D>
void require_same_network(const ContactNetwork<D>& net, const RattlerAnalysis& r) {
  if (r.in_backbone.size() != net.contact_count() || r.rattler.size() != net.grain_count())
    throw std::invalid_argument("rattler analysis of another network");
}

template <int D>
Vec<D> unit_branch(const ContactNetwork<D>& net, std::size_t c) {
  const auto [i, j] = net.pairs[c];
  const Vec<D> r = net.box.minimum_image(net.position[j] - net.position[i]);
  return r * (1.0 / norm(r));
}

}  // namespace

template <int D>
double coordination_all(const ContactNetwork<D>& net) {
  if (net.grain_count() == 0) return 0.0;
  return 2.0 * static_cast<double>(net.contact_count()) / static_cast<double>(net.grain_count());
}

template <int D>
std::vector<Vec<D>> contact_normals(const ContactNetwork<D>& net) {
  std::vector<Vec<D>> n(net.contact_count());
  for (std::size_t c = 0; c < n.size(); ++c) n[c] = unit_branch(net, c);
  return n;
}

template <int D>
Tensor<D> fabric_tensor(const ContactNetwork<D>& net, const RattlerAnalysis& r) {
  require_same_network(net, r);
  Tensor<D> phi{};
  if (r.backbone_contacts == 0) return phi;
  const double weight = 1.0 / static_cast<double>(r.backbone_contacts);
  for (std::size_t c = 0; c < net.contact_count(); ++c) {
    if (!r.in_backbone[c]) continue;
    const Vec<D> n = unit_branch(net, c);
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) phi[a][b] += n[a] * n[b] * weight;
  }
  return phi;
}

template <int D>
std::size_t sliding_contacts(const ContactNetwork<D>& net, const RattlerAnalysis& r, double mu, double eps_s) {
  require_same_network(net, r);
  std::size_t count = 0;
  for (std::size_t c = 0; c < net.contact_count(); ++c)
    if (r.in_backbone[c] && at_coulomb_limit(norm(net.tangential_force[c]), net.normal_force[c], mu, eps_s)) ++count;
  return count;
}

template <int D>
std::optional<double> sliding_fraction(const ContactNetwork<D>& net, const RattlerAnalysis& r, double mu,
                                       double eps_s) {
  const std::size_t sliding = sliding_contacts(net, r, mu, eps_s);
  if (mu == 0.0 || r.backbone_contacts == 0) return std::nullopt;
  return static_cast<double>(sliding) / static_cast<double>(r.backbone_contacts);
}

template <int D>
std::optional<double> sliding_flag_fraction(const ContactNetwork<D>& net, const RattlerAnalysis& r) {
  require_same_network(net, r);
  if (r.backbone_contacts == 0 || net.sliding.size() != net.contact_count()) return std::nullopt;
  std::size_t flagged = 0;
  for (std::size_t c = 0; c < net.contact_count(); ++c) flagged += (r.in_backbone[c] && net.sliding[c]) ? 1 : 0;
  return static_cast<double>(flagged) / static_cast<double>(r.backbone_contacts);
}

template <int D>
std::optional<double> mobilised_contacts_per_grain(const ContactNetwork<D>& net, const RattlerAnalysis& r, double mu,
                                                   double eps_s) {
  const std::size_t sliding = sliding_contacts(net, r, mu, eps_s);
  const std::size_t kept = net.grain_count() - r.rattler_count;
  if (mu == 0.0 || r.backbone_contacts == 0 || kept == 0) return std::nullopt;
  return static_cast<double>(sliding) / static_cast<double>(kept);
}

// (A9) one formula for the measured and the theory side (theory/maxwell_counting.hpp).
double generalised_isostatic_bound(int dim, double n_m) { return theory::isostatic_bound(dim, n_m); }

template <int D>
std::optional<double> force_ratio_kappa(const ContactNetwork<D>& net, const RattlerAnalysis& r) {
  require_same_network(net, r);
  double sum_fn = 0.0, sum_ft = 0.0;
  for (std::size_t c = 0; c < net.contact_count(); ++c) {
    if (!r.in_backbone[c]) continue;
    sum_fn += net.normal_force[c];
    sum_ft += norm(net.tangential_force[c]);
  }
  if (r.backbone_contacts == 0 || !(sum_ft > 0.0)) return std::nullopt;
  return sum_fn / sum_ft;  // the counts of the two means cancel
}

#define GRANJAM_INSTANTIATE(D)                                                                                     \
  template double coordination_all<D>(const ContactNetwork<D>&);                                                  \
  template std::vector<Vec<D>> contact_normals<D>(const ContactNetwork<D>&);                                      \
  template Tensor<D> fabric_tensor<D>(const ContactNetwork<D>&, const RattlerAnalysis&);                          \
  template std::size_t sliding_contacts<D>(const ContactNetwork<D>&, const RattlerAnalysis&, double, double);     \
  template std::optional<double> sliding_fraction<D>(const ContactNetwork<D>&, const RattlerAnalysis&, double,    \
                                                     double);                                                     \
  template std::optional<double> sliding_flag_fraction<D>(const ContactNetwork<D>&, const RattlerAnalysis&);      \
  template std::optional<double> mobilised_contacts_per_grain<D>(const ContactNetwork<D>&, const RattlerAnalysis&, \
                                                                 double, double);                                 \
  template std::optional<double> force_ratio_kappa<D>(const ContactNetwork<D>&, const RattlerAnalysis&);
GRANJAM_INSTANTIATE(2)
GRANJAM_INSTANTIATE(3)
#undef GRANJAM_INSTANTIATE

}  // namespace granjam::analysis
