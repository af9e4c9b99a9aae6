// Global observables of an engine state. Every sum runs in a fixed (grain or slot) order, so the
// results do not depend on the thread count. The stress routine is the one the protocol's
// pressure controller and every output use.
#pragma once

#include <array>
#include <cstddef>

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/love_weber.hpp"

namespace granjam {

struct KineticEnergy {
  double translational = 0.0;  ///< sum 1/2 m c^2 (peculiar velocities)
  double rotational = 0.0;     ///< sum 1/2 I omega^2
  double total() const { return translational + rotational; }
};

struct ElasticEnergy {
  double normal = 0.0;      ///< sum (8/15) E* sqrt(R*) delta^(5/2)
  double tangential = 0.0;  ///< sum |F_e|^2 / (2 k_t)
  double total() const { return normal + tangential; }
};

template <int D>
KineticEnergy kinetic_energy(const Particles<D>& p);

template <int D>
ElasticEnergy elastic_energy(const Engine<D>& e);

template <int D>
Vec<D> linear_momentum(const Particles<D>& p);

/// sum m x x v + I omega about the origin (use for isolated clusters away from the boundary).
template <int D>
Angular<D> angular_momentum(const Particles<D>& p);

/// Love–Weber stress, sigma_ab = (1/V) [ sum_contacts r_ij,a F_j,b + sum_i m c_a c_b ], positive in
/// compression (Pa; N/m in 2D). Grain–wall contacts are not included.
template <int D>
struct Stress {
  Tensor<D> contact{};
  Tensor<D> kinetic{};
  double pressure() const;          ///< tr(contact + kinetic) / D
  double contact_pressure() const;  ///< tr(contact) / D
};

template <int D>
Stress<D> stress(const Engine<D>& e);

/// Volume fraction: grain volumes (4/3 pi R^3; disk areas pi R^2 in 2D) over the box volume (area).
template <int D>
double volume_fraction(const Particles<D>& p, const PeriodicBox<D>& box);

/// Largest grain–grain overlap of the last force evaluation (0 when nothing touches).
template <int D>
double max_overlap(const Engine<D>& e);

/// Number of touching grain pairs (overlap > 0) and touching grain–wall pairs.
template <int D>
std::size_t touching_pairs(const Engine<D>& e);

}  // namespace granjam
