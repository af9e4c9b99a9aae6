// Range checks for parameters where they enter granjam; each throws InputError naming the
// parameter. Kernels never see unchecked values.
#pragma once

#include <optional>
#include <string>

#include "granjam/material/material.hpp"

namespace granjam {

void require_positive(const std::string& parameter, double value);
void require_non_negative(const std::string& parameter, double value);
void require_finite(const std::string& parameter, double value);
void require_poisson_ratio(const std::string& parameter, double value);
/// Finite and within [lo, hi]; the message gives the range with `unit` and says that granjam
/// works in SI units (the ranges below keep every derived scale a normal double).
void require_in_range(const std::string& parameter, double value, double lo, double hi, const std::string& unit);
/// Grain radii, in metres: [1e-12, 1e6]. A radius of 1e300 made the gas's box infinite (a crash).
inline constexpr double kMinRadius = 1e-12, kMaxRadius = 1e6;
void require_radius(const std::string& parameter, double value);
/// Moduli in Pa, [1e-6, 1e15]; densities in kg/m^3, [1e-6, 1e9]: R sqrt(rho / G), the scale of
/// the Rayleigh time, then lies between 3e-23 s and 3e13 s for any radius above.
inline constexpr double kMinModulus = 1e-6, kMaxModulus = 1e15, kMinDensity = 1e-6, kMaxDensity = 1e9;
void require_modulus(const std::string& parameter, double value);
void require_density(const std::string& parameter, double value);
/// mu in [0, inf]; +inf is allowed (contacts never slide), NaN is not.
void require_friction(const std::string& parameter, double value);
/// e in (0, 1].
void require_restitution(const std::string& parameter, double value);
/// A number of grains that the engine can index (32-bit grain indices) and that fits in this
/// machine's memory at about kBytesPerGrain each (the engine held 0.78 GiB for 10^6 dense
/// spheres, docs/benchmarks.md, "Memory and scale"; the estimate leaves room for a rebuild).
inline constexpr double kBytesPerGrain = 1000.0;
void require_grain_count(const std::string& parameter, double n);
/// Validates every field, naming it with `prefix` (e.g. "--" for CLI options).
void validate_material(const Material& m, const std::string& youngs_name, const std::string& poisson_name,
                       const std::string& density_name);

/// The material of the CLI's --youngs-modulus | --shear-modulus (default G = 29 GPa), --poisson and
/// --density options, validated, errors naming those options. Giving both moduli is an error.
Material material_from_options(const std::optional<double>& youngs_modulus, const std::optional<double>& shear_modulus,
                               double poisson_ratio, double density);

}  // namespace granjam
