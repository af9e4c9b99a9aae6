// Whether a cubic periodic box of given grains can hold the neighbour list at its densest state:
// the check that a command makes before any work, with the condition the list's build() itself
// checks (VerletList::box_admits: every box length above twice the cutoff 2 R_max + skin), so
// that a run never fails on it after the gas is built.
#pragma once

#include <optional>
#include <vector>

#include "granjam/geometry/periodic_box.hpp"

namespace granjam {

/// The Verlet skin when none is given: a fifth of the largest radius (dynamics/engine.cpp).
inline double default_skin(double max_radius) { return 0.2 * max_radius; }

/// How a box holds the neighbour list of grains up to R_max with a skin (VerletList::box_admits).
enum class NeighbourListFit {
  fits,            ///< every box length exceeds twice the cutoff 2 R_max + skin
  skin_too_large,  ///< it does not, but it would with the default skin: the given skin is to blame
  box_too_small,   ///< not even the default skin fits: the box holds too few grains
};

/// Whether `box` holds the neighbour list of grains up to `max_radius` with `skin` (default
/// default_skin(max_radius)), and if not, what is to blame: the one rule of every command's check.
template <int D>
NeighbourListFit neighbour_list_fit(const PeriodicBox<D>& box, double max_radius, const std::optional<double>& skin);

/// The skin below which `box` holds the list: min L / 2 - 2 R_max (box_admits is strict).
template <int D>
double largest_admitted_skin(const PeriodicBox<D>& box, double max_radius) {
  return 0.5 * box.min_length() - 2.0 * max_radius;
}

/// Throws InputError unless `tiles`^D copies (tiles per axis, granjam bench --tile) of the cubic
/// periodic box of `radii` at volume fraction `densest_phi` hold the neighbour list of `skin`
/// (default default_skin(R_max)). The error names --skin when the given skin is what fails (the
/// default one would fit), else --n with the number of grains needed.
template <int D>
void require_box_holds_neighbour_list(const std::vector<double>& radii, double densest_phi,
                                      const std::optional<double>& skin, int tiles = 1);

}  // namespace granjam
