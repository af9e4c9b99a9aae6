// Global and per-grain bond-orientational order (docs/analysis.md, Eqs. A11, A12, A12a, A12b).
#include "granjam/analysis/bond_order.hpp"

#include <algorithm>
#include <cmath>

#include "granjam/analysis/network_statistics.hpp"
#include "granjam/neighbor/verlet_list.hpp"

namespace granjam::analysis {
namespace {

constexpr int kL = 6;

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

/// Weights of |S_m|^2 in 4 pi / 13 sum_{m=-6..6} |Y_6m|^2: |Y_6m|^2 = 13/(4 pi) (6-m)!/(6+m)!
/// |P_6^m e^{i m phi}|^2, and m and -m give the same term (factor 2 for m > 0).
std::array<double, kL + 1> harmonic_weights() {
  std::array<double, kL + 1> w{};
  double factorial_ratio = 1.0;  // (6-m)!/(6+m)!
  for (int m = 0; m <= kL; ++m) {
    if (m > 0) factorial_ratio /= static_cast<double>((kL + m) * (kL - m + 1));
    w[m] = (m == 0 ? 1.0 : 2.0) * factorial_ratio;
  }
  return w;
}

}  // namespace

template <int D>
void BondHarmonics<D>::add(const Vec<D>& b) {
  if constexpr (D == 3) {
    const double cos_theta = b[2] / norm(b);
    const double phi = std::atan2(b[1], b[0]);
    for (int m = 0; m <= kL; ++m) sum[m] += associated_legendre(kL, m, cos_theta) * std::polar(1.0, m * phi);
  } else {
    sum[0] += std::polar(1.0, kL * std::atan2(b[1], b[0]));
  }
  ++bonds;
}

template <int D>
double BondHarmonics<D>::overlap(const BondHarmonics& other) const {
  if (bonds == 0 || other.bonds == 0) return 0.0;
  double dot = 0.0;
  if constexpr (D == 3) {
    static const std::array<double, kL + 1> w = harmonic_weights();
    for (int m = 0; m <= kL; ++m) dot += w[m] * std::real(sum[m] * std::conj(other.sum[m]));
  } else {
    dot = std::real(sum[0] * std::conj(other.sum[0]));
  }
  return dot / (static_cast<double>(bonds) * static_cast<double>(other.bonds));
}

template <int D>
double BondHarmonics<D>::order() const {
  return std::sqrt(std::fmax(0.0, overlap(*this)));
}

namespace {
template <int D>
double global_order(const std::vector<Vec<D>>& bonds) {
  BondHarmonics<D> h;
  for (const Vec<D>& b : bonds) h.add(b);
  return h.order();
}
}  // namespace

double steinhardt_q6(const std::vector<Vec<3>>& bonds) { return global_order<3>(bonds); }
double steinhardt_q6(const ContactNetwork<3>& net) { return steinhardt_q6(contact_normals(net)); }
double hexatic_psi6(const std::vector<Vec<2>>& bonds) { return global_order<2>(bonds); }
double hexatic_psi6(const ContactNetwork<2>& net) { return hexatic_psi6(contact_normals(net)); }

template <int D>
std::vector<std::array<std::uint32_t, 2>> shell_neighbours(const ContactNetwork<D>& net, double shell) {
  std::vector<std::array<std::uint32_t, 2>> pairs;
  const std::size_t n = net.grain_count();
  if (n < 2) return pairs;
  double r_max = 0.0;
  for (double r : net.radius) r_max = std::fmax(r_max, r);
  const auto keep_if_within = [&](std::uint32_t i, std::uint32_t j) {
    const Vec<D> r = net.box.minimum_image(net.position[j] - net.position[i]);
    const double reach = (1.0 + shell) * (net.radius[i] + net.radius[j]);
    if (dot(r, r) < reach * reach) pairs.push_back({std::min(i, j), std::max(i, j)});
  };
  const double cutoff = 2.0 * r_max * (1.0 + shell);
  if (VerletList<D>::box_admits(net.box, cutoff)) {
    VerletList<D> list;  // every pair closer than 2 R_max (1 + shell), from its cell list
    list.build(net.position, net.radius, net.box, cutoff - 2.0 * r_max);
    for (std::size_t s = 0; s < list.pair_count(); ++s)
      keep_if_within(static_cast<std::uint32_t>(list.first(s)), static_cast<std::uint32_t>(list.second(s)));
  } else {
    // A box too narrow for the cell list (a few grains): every pair, nearest image.
    for (const auto& [i, j] : all_pairs_within(net.position, net.box, cutoff))
      keep_if_within(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
  }
  std::sort(pairs.begin(), pairs.end());  // an order that depends on nothing but the grains
  return pairs;
}

template <int D>
LocalBondOrder local_bond_order(const ContactNetwork<D>& net, double shell) {
  const std::size_t n = net.grain_count();
  LocalBondOrder out;
  out.neighbour_pairs = shell_neighbours(net, shell);
  std::vector<BondHarmonics<D>> h(n);
  for (const auto& [i, j] : out.neighbour_pairs) {
    const Vec<D> b = net.box.minimum_image(net.position[j] - net.position[i]);
    h[i].add(b);
    h[j].add(b);  // the opposite bond: the same harmonics, l even
  }
  out.grain_order.assign(n, 0.0);
  out.neighbours.assign(n, 0);
  out.crystal_like.assign(n, 0);
  const auto counted = [&](std::size_t i) { return h[i].bonds >= static_cast<std::size_t>(D + 1); };
  double order_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    out.neighbours[i] = static_cast<int>(h[i].bonds);
    if (!counted(i)) continue;
    out.grain_order[i] = h[i].order();
    order_sum += out.grain_order[i];
    ++out.counted_grains;
  }
  // (A12b) coherent neighbours, both counted, s_ij > kCoherentBondOverlap.
  std::vector<int> coherent(n, 0);
  for (const auto& [i, j] : out.neighbour_pairs) {
    if (!counted(i) || !counted(j)) continue;
    // An order below 1e-8 (rounding: the square lattice's psi_6) has no phase to compare.
    if (out.grain_order[i] < 1e-8 || out.grain_order[j] < 1e-8) continue;
    if (h[i].overlap(h[j]) > kCoherentBondOverlap * out.grain_order[i] * out.grain_order[j]) {
      ++coherent[i];
      ++coherent[j];
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (counted(i) && coherent[i] >= crystal_neighbours(D)) {
      out.crystal_like[i] = 1;
      ++out.crystal_like_grains;
    }
  if (out.counted_grains > 0) {
    out.mean_order = order_sum / static_cast<double>(out.counted_grains);
    out.crystal_fraction =
        static_cast<double>(out.crystal_like_grains) / static_cast<double>(out.counted_grains);
  }
  return out;
}

template struct BondHarmonics<2>;
template struct BondHarmonics<3>;
template LocalBondOrder local_bond_order<2>(const ContactNetwork<2>&, double);
template LocalBondOrder local_bond_order<3>(const ContactNetwork<3>&, double);
template std::vector<std::array<std::uint32_t, 2>> shell_neighbours<2>(const ContactNetwork<2>&, double);
template std::vector<std::array<std::uint32_t, 2>> shell_neighbours<3>(const ContactNetwork<3>&, double);

}  // namespace granjam::analysis
