// Elastic material of the grains (SI units) and the effective contact constants of a pair.
#pragma once

#include <cmath>
#include <limits>

namespace granjam {

struct Material {
  double youngs_modulus = 0.0;  ///< E [Pa]
  double poisson_ratio = 0.0;   ///< nu, in (-1, 0.5)
  double density = 0.0;         ///< rho [kg/m^3]

  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }

  /// Glass beads, the default of granjam: G = 29 GPa, nu = 0.2, rho = 2500 kg/m^3.
  static Material glass() { return from_shear_modulus(29e9, 0.2, 2500.0); }
  static Material from_shear_modulus(double G, double nu, double rho) {
    return Material{2.0 * G * (1.0 + nu), nu, rho};
  }
};

/// Default grain radius: 50 micrometres.
inline constexpr double kDefaultRadius = 50e-6;

/// Effective moduli of a contact (Johnson 1985, eqs. 4.22 and 7.33 with the Mindlin factor):
///   1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j,   1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j.
/// A rigid body (a wall) contributes nothing to either sum.
struct EffectiveModuli {
  double youngs = 0.0;  ///< E*
  double shear = 0.0;   ///< G*
};

inline EffectiveModuli effective_moduli(const Material& a, const Material& b) {
  const double inv_e = (1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                       (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus;
  const double inv_g = (2.0 - a.poisson_ratio) / a.shear_modulus() + (2.0 - b.poisson_ratio) / b.shear_modulus();
  return {1.0 / inv_e, 1.0 / inv_g};
}

inline EffectiveModuli effective_moduli_with_rigid_wall(const Material& a) {
  return {a.youngs_modulus / (1.0 - a.poisson_ratio * a.poisson_ratio), a.shear_modulus() / (2.0 - a.poisson_ratio)};
}

/// 1/R* = 1/R_i + 1/R_j, and the same for the effective mass.
inline double effective_harmonic(double a, double b) { return a * b / (a + b); }

/// Volume (area in 2D: the disk's cross-section) of a grain as counted in the volume fraction.
template <int D>
double grain_volume(double r) {
  if constexpr (D == 3) return 4.0 / 3.0 * M_PI * r * r * r;
  return M_PI * r * r;
}

inline double sphere_mass(double radius, double density) { return 4.0 / 3.0 * M_PI * radius * radius * radius * density; }
/// Moment of inertia of a solid sphere, 2/5 m R^2 (also used in 2D: disks are spheres in a plane).
inline double sphere_moment_of_inertia(double mass, double radius) { return 0.4 * mass * radius * radius; }

}  // namespace granjam
