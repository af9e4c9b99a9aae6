#include "granjam/material/validate.hpp"

#include <cmath>

#include <unistd.h>

#include <fmt/format.h>

#include "granjam/util/errors.hpp"

namespace granjam {

void require_finite(const std::string& parameter, double value) {
  if (!std::isfinite(value)) throw InputError(parameter, fmt::format("must be a finite number (got {})", value));
}

void require_positive(const std::string& parameter, double value) {
  require_finite(parameter, value);
  if (!(value > 0.0)) throw InputError(parameter, fmt::format("must be positive (got {})", value));
}

void require_non_negative(const std::string& parameter, double value) {
  require_finite(parameter, value);
  if (!(value >= 0.0)) throw InputError(parameter, fmt::format("must be zero or positive (got {})", value));
}

void require_in_range(const std::string& parameter, double value, double lo, double hi, const std::string& unit) {
  require_finite(parameter, value);
  if (!(value >= lo && value <= hi))
    throw InputError(parameter, fmt::format("must lie in [{:g}, {:g}] {} (got {:g}; granjam works in SI units)", lo, hi,
                                            unit, value));
}

void require_radius(const std::string& parameter, double value) {
  require_positive(parameter, value);
  require_in_range(parameter, value, kMinRadius, kMaxRadius, "m");
}

/// A modulus [Pa] or a density [kg/m^3]: positive, and within the SI range of validate.hpp.
void require_modulus(const std::string& parameter, double value) {
  require_positive(parameter, value);
  require_in_range(parameter, value, kMinModulus, kMaxModulus, "Pa");
}

void require_density(const std::string& parameter, double value) {
  require_positive(parameter, value);
  require_in_range(parameter, value, kMinDensity, kMaxDensity, "kg/m^3");
}

void require_grain_count(const std::string& parameter, double n) {
  constexpr double kMaxIndex = 2147483647.0;  // grain indices are int
  if (!(n <= kMaxIndex)) throw InputError(parameter, fmt::format("{:.0f} grains: at most {:.0f} (32-bit grain indices)", n, kMaxIndex));
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return;  // unknown: let the allocation decide
  const double memory = static_cast<double>(pages) * static_cast<double>(page), need = n * kBytesPerGrain;
  if (need > memory)
    throw InputError(parameter, fmt::format("{:.0f} grains need about {:.3g} GiB, more than this machine's {:.3g} GiB", n,
                                            need / 1073741824.0, memory / 1073741824.0));
}

void require_poisson_ratio(const std::string& parameter, double value) {
  if (!(value > -1.0 && value < 0.5))
    throw InputError(parameter, fmt::format("must lie in (-1, 0.5) (got {})", value));
}

void require_friction(const std::string& parameter, double value) {
  if (std::isnan(value) || !(value >= 0.0))
    throw InputError(parameter, fmt::format("must be zero, positive or inf (got {})", value));
}

void require_restitution(const std::string& parameter, double value) {
  if (!(value > 0.0 && value <= 1.0)) throw InputError(parameter, fmt::format("must lie in (0, 1] (got {})", value));
}

void validate_material(const Material& m, const std::string& youngs_name, const std::string& poisson_name,
                       const std::string& density_name) {
  require_modulus(youngs_name, m.youngs_modulus);
  require_poisson_ratio(poisson_name, m.poisson_ratio);
  require_density(density_name, m.density);
}

Material material_from_options(const std::optional<double>& youngs_modulus, const std::optional<double>& shear_modulus,
                               double poisson_ratio, double density) {
  if (youngs_modulus && shear_modulus)
    throw InputError("--shear-modulus", "give either --youngs-modulus or --shear-modulus, not both");
  require_poisson_ratio("--poisson", poisson_ratio);
  require_density("--density", density);
  if (youngs_modulus) {
    require_modulus("--youngs-modulus", *youngs_modulus);
    return Material{*youngs_modulus, poisson_ratio, density};
  }
  const double g = shear_modulus.value_or(29e9);
  require_modulus("--shear-modulus", g);
  return Material::from_shear_modulus(g, poisson_ratio, density);
}

}  // namespace granjam
