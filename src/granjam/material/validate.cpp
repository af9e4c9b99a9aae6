#include "granjam/material/validate.hpp"

#include <cmath>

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
  require_positive(youngs_name, m.youngs_modulus);
  require_poisson_ratio(poisson_name, m.poisson_ratio);
  require_positive(density_name, m.density);
}

Material material_from_options(const std::optional<double>& youngs_modulus, const std::optional<double>& shear_modulus,
                               double poisson_ratio, double density) {
  if (youngs_modulus && shear_modulus)
    throw InputError("--shear-modulus", "give either --youngs-modulus or --shear-modulus, not both");
  require_poisson_ratio("--poisson", poisson_ratio);
  require_positive("--density", density);
  if (youngs_modulus) {
    require_positive("--youngs-modulus", *youngs_modulus);
    return Material{*youngs_modulus, poisson_ratio, density};
  }
  const double g = shear_modulus.value_or(29e9);
  require_positive("--shear-modulus", g);
  return Material::from_shear_modulus(g, poisson_ratio, density);
}

}  // namespace granjam
