// Isotropic pressure controller of the packing protocol (docs/protocol.md, "Compression"):
// the box strain rate is proportional to the relative pressure error and bounded so that the
// inertial number measured at the target pressure stays below I_max:
//   edot = -edot_max clamp(g (p_t - p) / p_t, lo, 1),  edot_max = I_max sqrt(p_t / rho) / d,
// lo = -1 (the box may expand back onto the target) or 0 (compression only: every state lies on
// the compression path), and edot = 0 inside a dead band |p_t - p| < b p_t (b = half the
// pressure tolerance), so that a packing relaxes in a box at rest once it is near its target.
// p is the contact part of the Love–Weber stress (the kinetic part is left out: the target is
// the static pressure of the final packing). In 2D the pressure is a force per length and the
// grains are spheres of diameter d in a plane, so the stress in the inertial number is p / d.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace granjam {

struct PressureController {
  double target = 0.0;         ///< p_t [Pa; N/m in 2D]
  double max_strain_rate = 0.0;  ///< edot_max [1/s]
  double gain = 1.0;           ///< g
  bool allow_expansion = true;
  double dead_band = 0.0;      ///< b

  /// edot_max for inertial number `inertial_number` at the target: I_max sqrt(p_t / rho) / d,
  /// `target_stress` the target as a stress (bulk_stress()).
  static double strain_rate_bound(double inertial_number, double target_stress, double density, double diameter) {
    return inertial_number * std::sqrt(target_stress / density) / diameter;
  }

  double relative_error(double pressure) const { return (target - pressure) / target; }

  /// Per-axis strain rate of the box (negative: compression).
  double strain_rate(double pressure) const {
    const double lo = allow_expansion ? -1.0 : 0.0;
    if (std::fabs(relative_error(pressure)) < dead_band) return 0.0;
    return -max_strain_rate * std::clamp(gain * relative_error(pressure), lo, 1.0);
  }
};

/// The pressure as a stress [Pa]: p in 3D, p / d in 2D (a force per length over a layer of
/// grains of diameter d).
template <int D>
double bulk_stress(double pressure, double diameter) {
  return D == 3 ? pressure : pressure / diameter;
}

/// Inertial number I = |edot| d sqrt(rho / p) of a strain rate at stress p (inf for p <= 0).
inline double inertial_number(double strain_rate, double diameter, double density, double pressure) {
  if (!(pressure > 0.0)) return std::numeric_limits<double>::infinity();
  return std::fabs(strain_rate) * diameter * std::sqrt(density / pressure);
}

}  // namespace granjam
