// Static equilibrium of a packing (docs/protocol.md, "Static equilibrium"): the criteria the protocol
// stops on, measured on the engine's current state with the contact-network routines of
// granjam info (analysis/contact_network.hpp), so that the file and the criteria agree.
#pragma once

#include <cstddef>

#include "granjam/dynamics/engine.hpp"

namespace granjam {

struct StaticCriteria {
  double force_tolerance = 1e-4;     ///< max |sum F| on a non-rattler < tol <F_n>
  double torque_tolerance = 1e-4;    ///< max |sum T| on a non-rattler < tol <F_n> <R>
  double kinetic_tolerance = 1e-12;  ///< KE (translation + rotation) per non-rattler < tol U_el / N
  double pressure_tolerance = 1e-2;  ///< |p - p_t| < tol p_t
  double force_bearing_threshold = 1e-6;  ///< eps of a force-bearing contact, F_n > eps <F_n>
  int rattler_min_contacts = 2;      ///< m of the rattler rule
  /// Compression only (--jamming): any pressure above p_t (1 - tol) counts, since the box
  /// never expands back onto a target it overshot.
  bool pressure_at_least = false;
};

/// Everything the criteria look at, and a summary of the network.
struct StaticState {
  double pressure = 0.0;          ///< contact part of the Love–Weber stress
  double pressure_error = 0.0;    ///< |p - p_t| / p_t
  double pressure_deviation = 0.0;  ///< (p - p_t) / p_t
  double force_residual = 0.0;    ///< relative to <F_n>
  double torque_residual = 0.0;   ///< relative to <F_n> <R>
  double kinetic_ratio = 0.0;     ///< KE per non-rattler over elastic energy per grain
  double phi = 0.0;
  double z = 0.0;                 ///< backbone coordination number (rattlers removed)
  double z_all = 0.0;             ///< 2 touching contacts / N
  double rattler_fraction = 0.0;
  std::size_t contacts = 0;       ///< touching grain pairs
  std::size_t sliding = 0;        ///< touching pairs at the Coulomb limit

  /// Every criterion holds (a packing without a backbone never does).
  bool satisfies(const StaticCriteria& c) const;
};

template <int D>
StaticState measure_static_state(const Engine<D>& e, const StaticCriteria& c, double target_pressure);

}  // namespace granjam
