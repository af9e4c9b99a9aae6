// Fabric, sliding, kappa, coordination of every grain and bond-orientational order of a contact
// network (docs/analysis.md, Eqs. A5-A12).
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

/// Associated Legendre function P_l^m(x), 0 <= m <= l, by the upward recurrence in l
/// (Numerical Recipes 3rd ed., Eq. 6.7.9): P_m^m = (-1)^m (2m-1)!! (1-x^2)^(m/2),
/// P_{m+1}^m = x (2m+1) P_m^m, (l-m) P_l^m = x (2l-1) P_{l-1}^m - (l+m-1) P_{l-2}^m.
double associated_legendre(int l, int m, double x) {
  double pmm = 1.0;
  const double s = std::sqrt(std::fmax(0.0, (1.0 - x) * (1.0 + x)));
  for (int k = 1; k <= m; ++k) pmm *= -(2.0 * k - 1.0) * s;
  if (l == m) return pmm;
  double pll_minus_1 = x * (2.0 * m + 1.0) * pmm, pll_minus_2 = pmm;
  for (int ll = m + 2; ll <= l; ++ll) {
    const double pll = (x * (2.0 * ll - 1.0) * pll_minus_1 - (ll + m - 1.0) * pll_minus_2) / (ll - m);
    pll_minus_2 = pll_minus_1;
    pll_minus_1 = pll;
  }
  return pll_minus_1;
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
  if (std::isinf(mu)) return 0;  // |F_t| is finite: no contact reaches an infinite limit
  std::size_t count = 0;
  for (std::size_t c = 0; c < net.contact_count(); ++c)
    if (r.in_backbone[c] && norm(net.tangential_force[c]) >= (1.0 - eps_s) * mu * net.normal_force[c]) ++count;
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

double steinhardt_q6(const std::vector<Vec<3>>& bonds) {
  if (bonds.empty()) return 0.0;
  constexpr int l = 6;
  // <Y_6m> for m = 0..6; Y_6,-m = (-1)^m conj(Y_6m) gives the same |.|^2 for -m.
  std::array<std::complex<double>, l + 1> sum{};
  for (const Vec<3>& b : bonds) {
    const double r = norm(b);
    const double cos_theta = b[2] / r;
    const double phi = std::atan2(b[1], b[0]);
    for (int m = 0; m <= l; ++m) sum[m] += associated_legendre(l, m, cos_theta) * std::polar(1.0, m * phi);
  }
  // Q_6^2 = 4 pi/13 sum_m |<Y_6m>|^2 with |Y_6m|^2 = 13/(4 pi) (6-m)!/(6+m)! |P_6^m e^{i m phi}|^2.
  double q2 = 0.0;
  double factorial_ratio = 1.0;  // (6-m)!/(6+m)!
  for (int m = 0; m <= l; ++m) {
    if (m > 0) factorial_ratio /= static_cast<double>((l + m) * (l - m + 1));
    const double mean2 = std::norm(sum[m]) / (static_cast<double>(bonds.size()) * static_cast<double>(bonds.size()));
    q2 += (m == 0 ? 1.0 : 2.0) * factorial_ratio * mean2;
  }
  return std::sqrt(q2);
}

double steinhardt_q6(const ContactNetwork<3>& net) { return steinhardt_q6(contact_normals(net)); }

double hexatic_psi6(const std::vector<Vec<2>>& bonds) {
  if (bonds.empty()) return 0.0;
  std::complex<double> sum{};
  for (const Vec<2>& b : bonds) sum += std::polar(1.0, 6.0 * std::atan2(b[1], b[0]));
  return std::abs(sum) / static_cast<double>(bonds.size());
}

double hexatic_psi6(const ContactNetwork<2>& net) { return hexatic_psi6(contact_normals(net)); }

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
