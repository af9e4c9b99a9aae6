// A resolved two-body collision: grain 1 against grain 2 (initially at rest) or against a rigid
// flat wall, run through the full engine with a time step of t_c / steps_per_contact.
// Geometry: the normal n = e_x points from grain 1 to grain 2 (or the wall); the tangential
// velocity is along e_y; in 3D a single spin value is about e_z.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "granjam/material/material.hpp"

namespace granjam {

struct ImpactSetup {
  int dim = 3;
  Material material = Material::glass();
  double radius1 = kDefaultRadius;
  std::optional<double> radius2;  ///< none: a rigid flat wall
  double normal_velocity = 1.0;   ///< relative approach speed [m/s], > 0
  double tangential_velocity = 0.0;  ///< of grain 1's centre along e_y [m/s]
  std::vector<double> angular_velocity{0.0};  ///< grain 1's spin: one value (about e_z) or three
  double friction = 0.0;
  double restitution = 1.0;
  double steps_per_contact = 2000.0;
};

struct ImpactResult {
  double contact_time = 0.0;        ///< duration of geometric overlap, end interpolated [s]
  double max_overlap = 0.0;         ///< [m]
  double max_normal_force = 0.0;    ///< [N]
  double normal_restitution = 0.0;  ///< -(relative normal speed after) / (before)
  std::vector<double> velocity_after;          ///< grain 1: [v_n, v_t] (2D), [v_n, v_t1, v_t2] (3D)
  std::vector<double> angular_velocity_after;  ///< grain 1: one value (2D) or three (3D)
  double normal_impulse = 0.0;      ///< on grain 1, |J_n| [N s]
  double tangential_impulse = 0.0;  ///< on grain 1, |J_t| [N s]
  double sliding_fraction = 0.0;    ///< fraction of contact steps spent at the Coulomb cap
  double time_step = 0.0;
  std::uint64_t steps = 0;
  double predicted_contact_time = 0.0;  ///< elastic Hertz t_c at the approach speed
};

/// Throws InputError for out-of-range settings, BlowUpError if the contact runs away.
ImpactResult simulate_impact(const ImpactSetup& setup);

}  // namespace granjam
