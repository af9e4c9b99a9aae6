#include "granjam/protocol/static_criteria.hpp"

#include <cmath>
#include <limits>

#include "granjam/analysis/contact_network.hpp"
#include "granjam/dynamics/observables.hpp"

namespace granjam {

bool StaticState::satisfies(const StaticCriteria& c) const {
  const bool pressure_ok =
      c.pressure_at_least ? pressure_deviation > -c.pressure_tolerance : pressure_error < c.pressure_tolerance;
  return z > 0.0 && pressure_ok && force_residual < c.force_tolerance &&
         torque_residual < c.torque_tolerance && kinetic_ratio < c.kinetic_tolerance;
}

template <int D>
StaticState measure_static_state(const Engine<D>& e, const StaticCriteria& c, double target_pressure) {
  StaticState s;
  const analysis::ContactNetwork<D> net = analysis::network_from_engine(e);
  const analysis::RattlerAnalysis r = analysis::remove_rattlers(net.grain_count(), net.pairs, net.normal_force,
                                                                c.force_bearing_threshold, c.rattler_min_contacts);
  const analysis::BalanceResiduals b = analysis::balance_residuals(net, r);
  s.pressure = trace_over_dim<D>(analysis::contact_stress(net));
  s.pressure_deviation = (s.pressure - target_pressure) / target_pressure;
  s.pressure_error = std::fabs(s.pressure_deviation);
  s.force_residual = b.force;
  s.torque_residual = b.torque;
  s.phi = analysis::volume_fraction(net);
  s.z = r.z;
  s.rattler_fraction = r.rattler_fraction;
  s.contacts = net.contact_count();
  for (std::uint8_t slide : net.sliding) s.sliding += slide;
  const std::size_t n = net.grain_count();
  s.z_all = 2.0 * static_cast<double>(s.contacts) / static_cast<double>(n);

  // Kinetic energy of the non-rattlers (peculiar translation and rotation), per grain, over the
  // elastic energy per grain. Rattlers keep whatever they had: they are left out.
  const Particles<D>& p = e.particles();
  double kinetic = 0.0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (r.rattler[i]) continue;
    ++counted;
    kinetic += 0.5 * p.mass[i] * dot(p.velocity[i], p.velocity[i]) +
               0.5 / p.inverse_inertia[i] * angular_dot(p.angular_velocity[i], p.angular_velocity[i]);
  }
  const double elastic_per_grain = elastic_energy(e).total() / static_cast<double>(n);
  s.kinetic_ratio = counted == 0 || !(elastic_per_grain > 0.0)
                        ? std::numeric_limits<double>::infinity()
                        : kinetic / static_cast<double>(counted) / elastic_per_grain;
  return s;
}

template StaticState measure_static_state<2>(const Engine<2>&, const StaticCriteria&, double);
template StaticState measure_static_state<3>(const Engine<3>&, const StaticCriteria&, double);

}  // namespace granjam
