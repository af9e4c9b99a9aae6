// Hertz–Mindlin–Coulomb contact law as a pure function: run-constant parameters and the
// per-contact kinematics and history in, the contact force and the updated history out.
// Every equation is in docs/models.md ("Contact law"); numbers (M1)...(M9) refer to it.
#pragma once

#include <cmath>

#include "granjam/geometry/vec.hpp"
#include "granjam/util/inline.hpp"
#include "granjam/material/material.hpp"

namespace granjam {

/// Run-constant parameters of one kind of contact (grain–grain or grain–wall).
struct ContactLawParams {
  double youngs_eff = 0.0;     ///< E* [Pa]
  double shear_eff = 0.0;      ///< G* [Pa]
  double damping_alpha = 0.0;  ///< Tsuji damping coefficient alpha(e), restitution_map.hpp
  double friction = 0.0;       ///< mu, in [0, inf]
  // Derived once:
  bool frictionless = true;       ///< mu == 0: no tangential force, no history
  bool coulomb_limited = false;   ///< mu finite: the Coulomb cap applies
  double tangential_damping_ratio = 0.0;  ///< sqrt(k_t / k_n) = sqrt(6 G* / E*)

  static ContactLawParams make(const EffectiveModuli& moduli, double damping_alpha, double friction) {
    ContactLawParams p;
    p.youngs_eff = moduli.youngs;
    p.shear_eff = moduli.shear;
    p.damping_alpha = damping_alpha;
    p.friction = friction;
    p.frictionless = friction == 0.0;
    p.coulomb_limited = std::isfinite(friction);
    p.tangential_damping_ratio = std::sqrt(6.0 * moduli.shear / moduli.youngs);
    return p;
  }
};

/// Geometry and relative motion of a contact at the current step.
template <int D>
struct ContactKinematics {
  Vec<D> normal{};             ///< unit vector from grain i to grain j (or to the wall)
  double overlap = 0.0;        ///< delta = R_i + R_j - |x_j - x_i| > 0
  double radius_eff = 0.0;     ///< R*
  double mass_eff = 0.0;       ///< m*
  Vec<D> relative_velocity{};  ///< velocity of j's surface relative to i's at the contact point
  double twist_rate = 0.0;     ///< (omega_i + omega_j)/2 . n, spin of the pair about n (3D)
};

/// Per-contact memory of the Mindlin spring: its elastic force and the contact radius
/// a = sqrt(R* delta) when it was set (k_t is proportional to a).
template <int D>
struct TangentialHistory {
  Vec<D> elastic_force{};       ///< elastic tangential force on i [N]
  double contact_radius = 0.0;  ///< sqrt(R* delta) of the previous step; 0 marks a new contact
};

template <int D>
struct ContactForce {
  double normal_force = 0.0;   ///< F_n >= 0, elastic plus damping, clamped (M3)
  Vec<D> tangential_force{};   ///< F_t on grain i, |F_t| <= mu F_n (M7)
  bool sliding = false;        ///< the Coulomb cap was active this step
};

/// (M1) Hertz elastic normal force (4/3) E* sqrt(R*) delta^(3/2)  (Johnson 1985, eq. 4.23).
inline double hertz_normal_force(double youngs_eff, double radius_eff, double overlap) {
  return 4.0 / 3.0 * youngs_eff * std::sqrt(radius_eff * overlap) * overlap;
}
/// Elastic energy of the Hertz contact, U = (8/15) E* sqrt(R*) delta^(5/2), so F = dU/d(delta).
inline double hertz_normal_energy(double youngs_eff, double radius_eff, double overlap) {
  return 8.0 / 15.0 * youngs_eff * std::sqrt(radius_eff * overlap) * overlap * overlap;
}
/// Energy stored in the Mindlin spring, |F_e|^2 / (2 k_t), with k_t = 8 G* a (M4).
template <int D>
double mindlin_tangential_energy(const TangentialHistory<D>& h, double shear_eff) {
  if (h.contact_radius <= 0.0) return 0.0;
  return 0.5 * dot(h.elastic_force, h.elastic_force) / (8.0 * shear_eff * h.contact_radius);
}

/// sin and cos of a small angle: Taylor series, exact to rounding for |x| < 1e-3 (the next terms
/// are below 1e-17 relative); libm otherwise. Twist angles per step are ~1e-6.
inline void small_angle_sincos(double x, double& s, double& c) {
  if (std::fabs(x) < 1e-3) {
    const double x2 = x * x;
    s = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0));
    c = 1.0 - 0.5 * x2 * (1.0 - x2 / 12.0);
  } else {
    s = std::sin(x);
    c = std::cos(x);
  }
}

/// (M5) Carries the stored elastic force onto the current tangent plane: projection onto the
/// plane normal to n with the magnitude kept (tilt), a twist about n by the pair's mean spin
/// (Rodrigues, 3D only), then the unloading rescale by k_t(delta)/k_t(delta_prev) = a/a_prev.
/// `contact_radius` is the current a = sqrt(R* delta).
template <int D>
GRANJAM_INLINE Vec<D> carry_tangential_history(const TangentialHistory<D>& h, const ContactKinematics<D>& k,
                                               double contact_radius, double dt) {
  Vec<D> f = h.elastic_force;
  const double magnitude2 = dot(f, f);
  if (magnitude2 == 0.0) return f;
  const double fn = dot(f, k.normal);
  f -= fn * k.normal;
  const double projected2 = magnitude2 - fn * fn;
  if (!(projected2 > 1e-30 * magnitude2)) return Vec<D>{};
  double scale = std::sqrt(magnitude2 / projected2);
  if (contact_radius < h.contact_radius) scale *= contact_radius / h.contact_radius;  // unloading
  f *= scale;
  if constexpr (D == 3) {
    const double angle = k.twist_rate * dt;
    if (angle != 0.0) {
      double sn, cs;
      small_angle_sincos(angle, sn, cs);
      f = f * cs + cross(k.normal, f) * sn;
    }
  }
  return f;
}

/// One evaluation of the contact law for a contact with overlap > 0. `history` is updated in
/// place; the caller resets it when the contact opens.
template <int D>
GRANJAM_INLINE ContactForce<D> hertz_mindlin_contact(const ContactLawParams& p, const ContactKinematics<D>& k, double dt,
                                                     TangentialHistory<D>& history) {
  ContactForce<D> out;
  const double contact_radius = std::sqrt(k.radius_eff * k.overlap);  // a = sqrt(R* delta)
  // (M1)-(M3) Hertz force plus Tsuji damping alpha sqrt(m* k_n) d(delta)/dt, k_n = (4/3) E* a.
  const double normal_stiffness = 4.0 / 3.0 * p.youngs_eff * contact_radius;
  const double normal_damping = p.damping_alpha * std::sqrt(k.mass_eff * normal_stiffness);
  const double normal_speed = dot(k.relative_velocity, k.normal);  // = -d(delta)/dt
  const double fn = normal_stiffness * k.overlap - normal_damping * normal_speed;
  out.normal_force = fn > 0.0 ? fn : 0.0;

  if (p.frictionless) {
    history = TangentialHistory<D>{};
    return out;
  }
  // (M4)-(M6) incremental Mindlin spring on the tangential slip velocity, plus damping.
  const Vec<D> slip_velocity = k.relative_velocity - normal_speed * k.normal;
  const double tangential_stiffness = 8.0 * p.shear_eff * contact_radius;  // (M4) k_t = 8 G* sqrt(R* delta)
  Vec<D> elastic = carry_tangential_history(history, k, contact_radius, dt) + (tangential_stiffness * dt) * slip_velocity;
  Vec<D> total = elastic + (normal_damping * p.tangential_damping_ratio) * slip_velocity;
  // (M7) Coulomb: |F_t| <= mu F_n on the total tangential force. When sliding, the total is
  // scaled onto the cap along the trial direction and the spring by the same factor, so the
  // spring never gains the damping part's share (setting F_e to the capped total would store
  // energy no work paid for). Without damping the spring is exactly the cap.
  if (p.coulomb_limited) {
    const double cap = p.friction * out.normal_force;
    const double trial2 = dot(total, total);
    if (trial2 > cap * cap) {
      const double scale = cap / std::sqrt(trial2);
      total *= scale;
      elastic *= scale;
      out.sliding = true;
    }
  }
  out.tangential_force = total;
  history.elastic_force = elastic;
  history.contact_radius = contact_radius;
  return out;
}

}  // namespace granjam
