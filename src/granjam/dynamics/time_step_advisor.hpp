// Default time step of the engine from the two time scales of an elastic contact
// (docs/models.md, "Time step"):
//   Rayleigh time  t_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766)        (Li et al. 2005)
//   Hertz time     t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5) at approach speed v (Johnson 1985, eq. 11.24)
//   oscillation    t_k = pi sqrt(m* / k_n(delta)), k_n = 2 E* sqrt(R* delta), at the largest overlap
// dt = min(0.2 t_R, t_c / 50, t_k / 50): at least 50 steps across any collision or contact
// oscillation, and a fifth of the Rayleigh time.
#pragma once

#include <string>

#include "granjam/material/material.hpp"

namespace granjam {

double rayleigh_time(const Material& m, double radius);
double hertz_contact_time(double mass_eff, double radius_eff, double youngs_eff, double approach_speed);

struct TimeStepAdvice {
  double time_step = 0.0;
  double rayleigh_time = 0.0;
  double collision_time = 0.0;    ///< Hertz time at the given speed; inf when speed = 0
  double oscillation_time = 0.0;  ///< inf when max_overlap = 0
};

inline constexpr double kRayleighFraction = 0.2;
inline constexpr double kStepsPerCollision = 50.0;
/// The fewest steps per contact time t_k that a fixed step (granjam pack --time-step) may give
/// before the run stops. t_k = pi / omega is half the period of the contact spring; velocity
/// Verlet is stable for omega dt < 2, i.e. dt < (2 / pi) t_k, and at dt = t_k / 10
/// (omega dt = 0.31) its energy error stays near (omega dt)^2 / 4 = 2.5 %.
inline constexpr double kMinStepsPerOscillation = 10.0;

/// A fixed time step given by the user (granjam pack and simulate --time-step) must not exceed
/// the Rayleigh time of the smallest grain, which bounds any DEM step (the advisor takes
/// kRayleighFraction of it). Throws InputError(option) naming both.
void require_step_within_rayleigh_time(const std::string& option, double time_step, const Material& m,
                                       double smallest_radius);

/// For equal grains of `radius` (the smallest radius of a polydisperse set), the largest relative
/// approach speed expected and the largest overlap present.
TimeStepAdvice advise_time_step(const Material& m, double radius, double max_approach_speed, double max_overlap);

}  // namespace granjam
