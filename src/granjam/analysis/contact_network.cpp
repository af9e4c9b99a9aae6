// The contact network of a packing: construction from an engine or a packing file, iterative
// rattler removal, force and torque balance, Love–Weber stress, volume fraction.
// Definitions and equation numbers (A1)-(A4), (A13), (A14): docs/analysis.md.
#include "granjam/analysis/contact_network.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "granjam/dynamics/engine.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/material/material.hpp"

namespace granjam::analysis {
namespace {

/// |T| of an angular quantity (a scalar about the plane normal in 2D, a vector in 3D).
double angular_magnitude(double t) { return std::fabs(t); }
double angular_magnitude(const Vec<3>& t) { return norm(t); }

void require_pairs_in_range(std::size_t grain_count, const std::vector<std::array<std::uint32_t, 2>>& pairs) {
  for (std::size_t c = 0; c < pairs.size(); ++c) {
    const auto [i, j] = pairs[c];
    if (i >= grain_count || j >= grain_count || i == j)
      throw std::invalid_argument("contact " + std::to_string(c) + " (" + std::to_string(i) + ", " + std::to_string(j) +
                                  ") is not a pair of distinct grains below " + std::to_string(grain_count));
  }
}

}  // namespace

template <int D>
ContactNetwork<D> network_from_engine(const Engine<D>& e) {
  const auto& p = e.particles();
  const ContactArrays<D>& c = e.contacts();
  const auto& nb = e.neighbors();
  ContactNetwork<D> net;
  net.box = e.box();
  net.position = p.position;
  net.radius = p.radius;
  for (std::size_t s = 0; s < c.count; ++s) {
    if (!(c.overlap[s] > 0.0)) continue;  // a listed pair that does not touch
    const auto i = static_cast<std::uint32_t>(nb.first(s));
    const auto j = static_cast<std::uint32_t>(nb.second(s));
    net.pairs.push_back({i, j});
    net.normal_force.push_back(c.normal_force_of(s));
    net.tangential_force.push_back(slot_tangential_force(e, s));
    net.sliding.push_back(c.sliding_of(s) ? 1 : 0);
  }
  return net;
}

template <int D>
ContactNetwork<D> network_from_packing(const io::Packing<D>& p) {
  ContactNetwork<D> net;
  net.box = p.box;
  net.position = p.particles.position;
  net.radius = p.particles.radius;
  net.pairs = p.contacts.pairs;
  net.normal_force = p.contacts.normal_force;
  net.tangential_force = p.contacts.tangential_force;
  net.sliding = p.contacts.sliding;
  return net;
}

int default_rattler_min_contacts(int dim, double mu) { return mu == 0.0 ? dim + 1 : 2; }

RattlerAnalysis remove_rattlers(std::size_t grain_count, const std::vector<std::array<std::uint32_t, 2>>& pairs,
                                const std::vector<double>& normal_force, double eps, int min_contacts) {
  if (normal_force.size() != pairs.size())
    throw std::invalid_argument("remove_rattlers: one normal force per contact is needed");
  if (!(eps >= 0.0) || !std::isfinite(eps)) throw std::invalid_argument("remove_rattlers: eps must be finite and >= 0");
  if (min_contacts < 0) throw std::invalid_argument("remove_rattlers: min_contacts must be >= 0");
  require_pairs_in_range(grain_count, pairs);
  const std::size_t m = pairs.size();

  RattlerAnalysis r;
  r.min_contacts = min_contacts;
  // Force-bearing: F_n > eps <F_n>, <F_n> over every contact (docs/analysis.md, Eq. A1).
  double sum_fn = 0.0;
  for (double f : normal_force) sum_fn += f;
  r.force_threshold = m > 0 ? eps * sum_fn / static_cast<double>(m) : 0.0;
  r.force_bearing.assign(m, 0);
  for (std::size_t c = 0; c < m; ++c) r.force_bearing[c] = normal_force[c] > r.force_threshold ? 1 : 0;

  // Force-bearing contacts of each grain, in compressed rows (counting sort on the grain).
  std::vector<std::size_t> row_start(grain_count + 1, 0);
  for (std::size_t c = 0; c < m; ++c)
    if (r.force_bearing[c]) {
      ++row_start[pairs[c][0] + 1];
      ++row_start[pairs[c][1] + 1];
    }
  for (std::size_t g = 0; g < grain_count; ++g) row_start[g + 1] += row_start[g];
  std::vector<std::uint32_t> neighbour(row_start[grain_count]);
  std::vector<std::size_t> fill(row_start.begin(), row_start.end() - 1);
  for (std::size_t c = 0; c < m; ++c)
    if (r.force_bearing[c]) {
      neighbour[fill[pairs[c][0]]++] = pairs[c][1];
      neighbour[fill[pairs[c][1]]++] = pairs[c][0];
    }

  // Peeling to the m-core: a grain with fewer than m force-bearing contacts to grains still in
  // the network is removed, and each of its remaining neighbours loses one contact. Every grain
  // enters the queue at most once and every contact is looked at twice: O(N + M). The grains
  // left are the largest set in which each has >= m contacts inside the set, which is unique,
  // so the result does not depend on the order of the contacts or of the removals.
  r.contacts.assign(grain_count, 0);
  for (std::size_t g = 0; g < grain_count; ++g) r.contacts[g] = static_cast<int>(row_start[g + 1] - row_start[g]);
  r.rattler.assign(grain_count, 0);
  std::vector<std::uint32_t> queue;
  queue.reserve(grain_count);
  for (std::size_t g = 0; g < grain_count; ++g)
    if (r.contacts[g] < min_contacts) {
      r.rattler[g] = 1;
      queue.push_back(static_cast<std::uint32_t>(g));
    }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t g = queue[head];
    for (std::size_t q = row_start[g]; q < row_start[g + 1]; ++q) {
      const std::uint32_t h = neighbour[q];
      if (r.rattler[h]) continue;
      if (--r.contacts[h] < min_contacts) {
        r.rattler[h] = 1;
        queue.push_back(h);
      }
    }
  }
  for (std::size_t g = 0; g < grain_count; ++g)
    if (r.rattler[g]) r.contacts[g] = 0;

  r.in_backbone.assign(m, 0);
  double backbone_fn = 0.0;
  for (std::size_t c = 0; c < m; ++c)
    if (r.force_bearing[c] && !r.rattler[pairs[c][0]] && !r.rattler[pairs[c][1]]) {
      r.in_backbone[c] = 1;
      ++r.backbone_contacts;
      backbone_fn += normal_force[c];
    }
  r.rattler_count = queue.size();
  const std::size_t kept = grain_count - r.rattler_count;
  // z = 2 M' / N' (Eq. A2).
  r.z = kept > 0 ? 2.0 * static_cast<double>(r.backbone_contacts) / static_cast<double>(kept) : 0.0;
  r.rattler_fraction = grain_count > 0 ? static_cast<double>(r.rattler_count) / static_cast<double>(grain_count) : 0.0;
  r.mean_normal_force = r.backbone_contacts > 0 ? backbone_fn / static_cast<double>(r.backbone_contacts) : 0.0;
  return r;
}

template <int D>
BalanceResiduals balance_residuals(const ContactNetwork<D>& net, const RattlerAnalysis& r) {
  const std::size_t n = net.grain_count();
  if (r.rattler.size() != n) throw std::invalid_argument("balance_residuals: rattler analysis of another network");
  require_pairs_in_range(n, net.pairs);
  // Net contact force and torque of every grain (Eqs. A3, A4): on i, -F_n n + F_t and
  // (R_i - delta/2) n x F_t; on j the opposite force and (R_j - delta/2) n x F_t (models.md, M8).
  std::vector<Vec<D>> force(n);
  std::vector<Angular<D>> torque(n);
  for (std::size_t c = 0; c < net.contact_count(); ++c) {
    const auto [i, j] = net.pairs[c];
    const Vec<D> rij = net.box.minimum_image(net.position[j] - net.position[i]);
    const double dist = norm(rij);
    const Vec<D> nrm = rij * (1.0 / dist);
    const double overlap = net.radius[i] + net.radius[j] - dist;
    const Vec<D> on_i = net.tangential_force[c] - net.normal_force[c] * nrm;
    const Angular<D> n_cross_ft = cross(nrm, net.tangential_force[c]);
    force[i] += on_i;
    force[j] -= on_i;
    torque[i] += (net.radius[i] - 0.5 * overlap) * n_cross_ft;
    torque[j] += (net.radius[j] - 0.5 * overlap) * n_cross_ft;
  }
  double max_force = 0.0, max_torque = 0.0, sum_radius = 0.0;
  std::size_t kept = 0;
  for (std::size_t g = 0; g < n; ++g) {
    if (r.rattler[g]) continue;
    ++kept;
    sum_radius += net.radius[g];
    max_force = std::fmax(max_force, norm(force[g]));
    max_torque = std::fmax(max_torque, angular_magnitude(torque[g]));
  }
  BalanceResiduals b;
  if (kept == 0 || !(r.mean_normal_force > 0.0)) return b;
  const double mean_radius = sum_radius / static_cast<double>(kept);
  b.force = max_force / r.mean_normal_force;
  b.torque = max_torque / (r.mean_normal_force * mean_radius);
  return b;
}

template <int D>
Tensor<D> contact_stress(const ContactNetwork<D>& net) {
  // (A13) sigma_ab = (1/V) sum r_a F_b, F = F_n n - F_t the force on j (love_weber.hpp).
  return love_weber_contact_stress<D>(net.box.volume(), net.contact_count(), [&](std::size_t c, Vec<D>& r, Vec<D>& f) {
    const auto [i, j] = net.pairs[c];
    r = net.box.minimum_image(net.position[j] - net.position[i]);
    f = net.normal_force[c] * (r * (1.0 / norm(r))) - net.tangential_force[c];
    return true;
  });
}

template <int D>
double volume_fraction(const ContactNetwork<D>& net) {
  // (A14) sum of grain volumes (disk areas in 2D) over the box volume.
  double grains = 0.0;
  for (double r : net.radius) grains += grain_volume<D>(r);
  return grains / net.box.volume();
}

#define GRANJAM_INSTANTIATE(D)                                                                         \
  template ContactNetwork<D> network_from_engine<D>(const Engine<D>&);                                 \
  template ContactNetwork<D> network_from_packing<D>(const io::Packing<D>&);                           \
  template BalanceResiduals balance_residuals<D>(const ContactNetwork<D>&, const RattlerAnalysis&);    \
  template Tensor<D> contact_stress<D>(const ContactNetwork<D>&);                                      \
  template double volume_fraction<D>(const ContactNetwork<D>&);
GRANJAM_INSTANTIATE(2)
GRANJAM_INSTANTIATE(3)
#undef GRANJAM_INSTANTIATE

}  // namespace granjam::analysis
