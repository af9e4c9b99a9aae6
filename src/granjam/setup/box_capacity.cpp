#include "granjam/setup/box_capacity.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granjam/geometry/periodic_box.hpp"
#include "granjam/material/material.hpp"
#include "granjam/neighbor/verlet_list.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {

template <int D>
NeighbourListFit neighbour_list_fit(const PeriodicBox<D>& box, double max_radius, const std::optional<double>& skin) {
  const auto admits = [&](double s) { return VerletList<D>::box_admits(box, VerletList<D>::cutoff_for(max_radius, s)); };
  if (admits(skin.value_or(default_skin(max_radius)))) return NeighbourListFit::fits;
  return skin && admits(default_skin(max_radius)) ? NeighbourListFit::skin_too_large : NeighbourListFit::box_too_small;
}

template <int D>
void require_box_holds_neighbour_list(const std::vector<double>& radii, double densest_phi,
                                      const std::optional<double>& skin, int tiles) {
  if (radii.empty()) return;
  double grains = 0.0;
  for (double r : radii) grains += grain_volume<D>(r);
  const double r_max = *std::max_element(radii.begin(), radii.end());
  const double length = tiles * std::pow(grains / densest_phi, 1.0 / D);
  Vec<D> lengths;
  for (int k = 0; k < D; ++k) lengths[k] = length;
  const PeriodicBox<D> box(lengths);
  const NeighbourListFit fit = neighbour_list_fit(box, r_max, skin);
  if (fit == NeighbourListFit::fits) return;
  const double cutoff = VerletList<D>::cutoff_for(r_max, skin.value_or(default_skin(r_max)));
  if (fit == NeighbourListFit::skin_too_large)
    throw InputError("--skin", fmt::format("a skin of {:.4g} m makes the neighbour cutoff 2 R_max + skin = {:.4g} m, "
                                           "more than half the box of {} grains at its densest ({:.4g} m); give a "
                                           "skin below {:.4g} m, or more grains (--n)",
                                           *skin, cutoff, radii.size(), length, largest_admitted_skin(box, r_max)));
  // The box length grows as n^(1/D): n (2 cutoff / L)^D grains make it exactly twice the cutoff.
  const double needed = std::floor(static_cast<double>(radii.size()) * std::pow(2.0 * cutoff / length, D)) + 1.0;
  throw InputError("--n", fmt::format("{} grains are too few for a periodic box: at its densest it is {:.4g} m "
                                      "wide, not more than twice the neighbour cutoff 2 R_max + skin = {:.4g} m "
                                      "(need about {:.0f} grains or more)",
                                      radii.size(), length, cutoff, needed));
}

template NeighbourListFit neighbour_list_fit<2>(const PeriodicBox<2>&, double, const std::optional<double>&);
template NeighbourListFit neighbour_list_fit<3>(const PeriodicBox<3>&, double, const std::optional<double>&);
template void require_box_holds_neighbour_list<2>(const std::vector<double>&, double, const std::optional<double>&, int);
template void require_box_holds_neighbour_list<3>(const std::vector<double>&, double, const std::optional<double>&, int);

}  // namespace granjam
