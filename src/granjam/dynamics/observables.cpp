#include "granjam/dynamics/observables.hpp"

#include <cmath>

namespace granjam {

template <int D>
KineticEnergy kinetic_energy(const Particles<D>& p) {
  KineticEnergy k;
  for (std::size_t i = 0; i < p.size(); ++i) {
    k.translational += 0.5 * p.mass[i] * dot(p.velocity[i], p.velocity[i]);
    k.rotational += 0.5 / p.inverse_inertia[i] * angular_dot(p.angular_velocity[i], p.angular_velocity[i]);
  }
  return k;
}

template <int D>
ElasticEnergy elastic_energy(const Engine<D>& e) {
  ElasticEnergy u;
  const auto& p = e.particles();
  const ContactArrays<D>& c = e.contacts();
  for (std::size_t s = 0; s < c.count; ++s) {
    if (!(c.overlap[s] > 0.0)) continue;
    const double r_eff = effective_harmonic(p.radius[e.neighbors().first(s)], p.radius[e.neighbors().second(s)]);
    u.normal += hertz_normal_energy(e.pair_law().youngs_eff, r_eff, c.overlap[s]);
    u.tangential += mindlin_tangential_energy(c.history(s), e.pair_law().shear_eff);
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t w = 0; w < e.walls().size(); ++w) {
      const WallContact<D>& c = e.wall_contact(i, w);
      if (!(c.overlap > 0.0)) continue;
      u.normal += hertz_normal_energy(e.wall_law().youngs_eff, p.radius[i], c.overlap);
      u.tangential += mindlin_tangential_energy(c.history, e.wall_law().shear_eff);
    }
  return u;
}

template <int D>
Vec<D> linear_momentum(const Particles<D>& p) {
  Vec<D> m{};
  for (std::size_t i = 0; i < p.size(); ++i) m += p.mass[i] * p.velocity[i];
  return m;
}

template <int D>
Angular<D> angular_momentum(const Particles<D>& p) {
  Angular<D> l{};
  for (std::size_t i = 0; i < p.size(); ++i)
    l += p.mass[i] * cross(p.position[i], p.velocity[i]) + (1.0 / p.inverse_inertia[i]) * p.angular_velocity[i];
  return l;
}

template <int D>
double Stress<D>::pressure() const {
  Tensor<D> total = contact;
  for (int a = 0; a < D; ++a) total[a][a] += kinetic[a][a];
  return trace_over_dim<D>(total);
}

template <int D>
double Stress<D>::contact_pressure() const {
  return trace_over_dim<D>(contact);
}

template <int D>
Stress<D> stress(const Engine<D>& e) {
  Stress<D> s;
  const auto& p = e.particles();
  const ContactArrays<D>& contacts = e.contacts();
  s.contact = love_weber_contact_stress<D>(e.box().volume(), contacts.count, [&](std::size_t c, Vec<D>& r, Vec<D>& f) {
    if (!(contacts.overlap[c] > 0.0)) return false;
    r = e.box().minimum_image(p.position[e.neighbors().second(c)] - p.position[e.neighbors().first(c)]);
    f = -contacts.force_on_first(c);
    return true;
  });
  const double inv_volume = 1.0 / e.box().volume();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) s.kinetic[a][b] += p.mass[i] * p.velocity[i][a] * p.velocity[i][b] * inv_volume;
  return s;
}

template <int D>
double volume_fraction(const Particles<D>& p, const PeriodicBox<D>& box) {
  double grains = 0.0;
  for (double r : p.radius) grains += grain_volume<D>(r);
  return grains / box.volume();
}

template <int D>
double max_overlap(const Engine<D>& e) {
  double m = 0.0;
  const ContactArrays<D>& c = e.contacts();
  for (std::size_t s = 0; s < c.count; ++s) m = std::fmax(m, c.overlap[s]);
  return m;
}

template <int D>
std::size_t touching_pairs(const Engine<D>& e) {
  std::size_t n = 0;
  const ContactArrays<D>& c = e.contacts();
  for (std::size_t s = 0; s < c.count; ++s) n += c.overlap[s] > 0.0 ? 1 : 0;
  for (std::size_t i = 0; i < e.particles().size(); ++i)
    for (std::size_t w = 0; w < e.walls().size(); ++w) n += e.wall_contact(i, w).overlap > 0.0 ? 1 : 0;
  return n;
}

#define GRANJAM_INSTANTIATE(D)                                       \
  template KineticEnergy kinetic_energy<D>(const Particles<D>&);     \
  template ElasticEnergy elastic_energy<D>(const Engine<D>&);        \
  template Vec<D> linear_momentum<D>(const Particles<D>&);           \
  template Angular<D> angular_momentum<D>(const Particles<D>&);      \
  template struct Stress<D>;                                         \
  template Stress<D> stress<D>(const Engine<D>&);                    \
  template std::size_t touching_pairs<D>(const Engine<D>&);          \
  template double max_overlap<D>(const Engine<D>&);         \
  template double volume_fraction<D>(const Particles<D>&, const PeriodicBox<D>&);
GRANJAM_INSTANTIATE(2)
GRANJAM_INSTANTIATE(3)
#undef GRANJAM_INSTANTIATE

}  // namespace granjam
