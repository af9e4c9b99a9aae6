// Isotropic pressure controller of the packing protocol (docs/protocol.md, "Compression"):
// the box strain rate is proportional to the relative pressure error and bounded so that the
// inertial number measured at the target pressure stays below I_max:
//   edot = -edot_max sign(e) clamp(g |e|, f, 1),  e = (p_t - p) / p_t,
//   edot_max = I_max sqrt(p_t / rho) / d,
// with edot = 0 inside a dead band |e| < b (b = half the pressure tolerance), so that a packing
// relaxes in a box at rest once it is near its target, and no expansion (e < 0 gives 0) in
// compression-only mode (every state lies on the compression path). The floor f (default 0.1)
// keeps the rate at a tenth of its bound outside the dead band: a purely proportional rate
// vanishes near the target, where a packing close to jamming creeps (its pressure relaxes as
// fast as the slow compression raises it), and the error would never enter the band.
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
  double floor = 0.1;          ///< f, the smallest rate outside the dead band over edot_max

  /// edot_max for inertial number `inertial_number` at the target: I_max sqrt(p_t / rho) / d,
  /// `target_stress` the target as a stress (bulk_stress()).
  static double strain_rate_bound(double inertial_number, double target_stress, double density, double diameter) {
    return inertial_number * std::sqrt(target_stress / density) / diameter;
  }

  double relative_error(double pressure) const { return (target - pressure) / target; }

  /// Per-axis strain rate of the box (negative: compression).
  double strain_rate(double pressure) const {
    const double e = relative_error(pressure);
    if (std::fabs(e) < dead_band || (e < 0.0 && !allow_expansion)) return 0.0;
    return -max_strain_rate * std::copysign(std::clamp(gain * std::fabs(e), floor, 1.0), e);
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
