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
/// mu in [0, inf]; +inf is allowed (contacts never slide), NaN is not.
void require_friction(const std::string& parameter, double value);
/// e in (0, 1].
void require_restitution(const std::string& parameter, double value);
/// Validates every field, naming it with `prefix` (e.g. "--" for CLI options).
void validate_material(const Material& m, const std::string& youngs_name, const std::string& poisson_name,
                       const std::string& density_name);

/// The material of the CLI's --youngs-modulus | --shear-modulus (default G = 29 GPa), --poisson and
/// --density options, validated, errors naming those options. Giving both moduli is an error.
Material material_from_options(const std::optional<double>& youngs_modulus, const std::optional<double>& shear_modulus,
                               double poisson_ratio, double density);

}  // namespace granjam
