#include "granjam/dynamics/time_step_advisor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "granjam/util/errors.hpp"

namespace granjam {

double rayleigh_time(const Material& m, double radius) {
  return M_PI * radius * std::sqrt(m.density / m.shear_modulus()) / (0.1631 * m.poisson_ratio + 0.8766);
}

double hertz_contact_time(double mass_eff, double radius_eff, double youngs_eff, double approach_speed) {
  if (!(approach_speed > 0.0)) return std::numeric_limits<double>::infinity();
  return 2.868 * std::pow(mass_eff * mass_eff / (radius_eff * youngs_eff * youngs_eff * approach_speed), 0.2);
}

TimeStepAdvice advise_time_step(const Material& m, double radius, double max_approach_speed, double max_overlap) {
  TimeStepAdvice a;
  const double mass_eff = 0.5 * sphere_mass(radius, m.density);
  const double radius_eff = 0.5 * radius;
  const double youngs_eff = effective_moduli(m, m).youngs;
  a.rayleigh_time = rayleigh_time(m, radius);
  a.collision_time = hertz_contact_time(mass_eff, radius_eff, youngs_eff, max_approach_speed);
  a.oscillation_time = max_overlap > 0.0
                           ? M_PI * std::sqrt(mass_eff / (2.0 * youngs_eff * std::sqrt(radius_eff * max_overlap)))
                           : std::numeric_limits<double>::infinity();
  a.time_step = std::min({kRayleighFraction * a.rayleigh_time, a.collision_time / kStepsPerCollision,
                          a.oscillation_time / kStepsPerCollision});
  return a;
}

void require_step_within_rayleigh_time(const std::string& option, double time_step, const Material& m,
                                       double smallest_radius) {
  const double t_r = rayleigh_time(m, smallest_radius);
  if (!(time_step <= t_r))
    throw InputError(option, fmt::format("{:.4g} s exceeds the Rayleigh time of the smallest grain ({:.4g} s); "
                                         "the advisor uses {:.4g} s or less",
                                         time_step, t_r, kRayleighFraction * t_r));
}

}  // namespace granjam
