// The Love–Weber stress of a set of contacts, the one routine behind every stress granjam
// reports: the engine's observables (and so the pressure controller of the protocol) and the
// contact-network analysis of a packing file (docs/analysis.md, (A13)):
//   sigma_ab = (1/V) sum_contacts r_a F_b,
// r = x_j - x_i the minimum-image branch vector, F the force on j; positive in compression.
#pragma once

#include <array>
#include <cstddef>

#include "granjam/geometry/vec.hpp"

namespace granjam {

template <int D>
using Tensor = std::array<std::array<double, D>, D>;

/// Sums contacts c = 0..m-1 in order. `contact(c, r, f)` sets the branch vector r and the force
/// f on the second grain and returns false for a contact to skip (not touching).
template <int D, class ContactAt>
Tensor<D> love_weber_contact_stress(double volume, std::size_t m, ContactAt&& contact) {
  Tensor<D> s{};
  const double inv_volume = 1.0 / volume;
  for (std::size_t c = 0; c < m; ++c) {
    Vec<D> r{}, f{};
    if (!contact(c, r, f)) continue;
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) s[a][b] += r[a] * f[b] * inv_volume;
  }
  return s;
}

template <int D>
double trace_over_dim(const Tensor<D>& t) {
  double s = 0.0;
  for (int a = 0; a < D; ++a) s += t[a][a];
  return s / D;
}

}  // namespace granjam
