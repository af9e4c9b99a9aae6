// The shared network summary (network_summary.hpp).
#include "granjam/analysis/network_summary.hpp"

#include "granjam/analysis/network_statistics.hpp"

namespace granjam::analysis {

template <int D>
NetworkSummary<D> summarize_network(const ContactNetwork<D>& net, double mu, double eps,
                                    std::optional<int> min_contacts, double eps_s) {
  NetworkSummary<D> s;
  const int m = min_contacts.value_or(default_rattler_min_contacts(D, mu));
  s.rattlers = remove_rattlers(net.grain_count(), net.pairs, net.normal_force, eps, m);
  s.z_all = coordination_all(net);
  s.phi = volume_fraction(net);
  // The files hold static packings: the pressure is the contact part of the Love–Weber stress.
  s.stress = contact_stress(net);
  s.pressure = trace_over_dim<D>(s.stress);
  s.kappa = force_ratio_kappa(net, s.rattlers);
  s.sliding_tolerance = eps_s;
  s.sliding_fraction = sliding_fraction(net, s.rattlers, mu, eps_s);
  s.n_m = mobilised_contacts_per_grain(net, s.rattlers, mu, eps_s);
  if (s.n_m) {
    s.isostatic_bound = generalised_isostatic_bound(D, *s.n_m);
    s.isostatic_margin = s.rattlers.z - *s.isostatic_bound;
  }
  s.residuals = balance_residuals(net, s.rattlers);
  return s;
}

template NetworkSummary<2> summarize_network<2>(const ContactNetwork<2>&, double, double, std::optional<int>, double);
template NetworkSummary<3> summarize_network<3>(const ContactNetwork<3>&, double, double, std::optional<int>, double);

}  // namespace granjam::analysis
