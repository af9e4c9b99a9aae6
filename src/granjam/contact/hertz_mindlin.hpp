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

/// Below this twist angle per step the Taylor series of small_angle_sincos_series is exact to
/// rounding (the next terms are below 1e-17 relative). Twist angles per step are ~1e-6.
inline constexpr double kSmallTwistAngle = 1e-3;

/// sin and cos of |x| < kSmallTwistAngle by their Taylor series: branch-free, so that the batched
/// contact loop (dynamics/pair_force_batch.hpp) vectorises it.
GRANJAM_INLINE void small_angle_sincos_series(double x, double& s, double& c) {
  const double x2 = x * x;
  s = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0));
  c = 1.0 - 0.5 * x2 * (1.0 - x2 / 12.0);
}

/// sin and cos of any angle: the series below kSmallTwistAngle, libm above.
inline void small_angle_sincos(double x, double& s, double& c) {
  if (std::fabs(x) < kSmallTwistAngle) {
    small_angle_sincos_series(x, s, c);
  } else {
    s = std::sin(x);
    c = std::cos(x);
  }
}

/// Rotation of the tangential spring about n during one step (3D): sin and cos of the twist
/// angle (omega_i + omega_j)/2 . n dt. In 2D it is unused (the identity).
struct TwistRotation {
  double sin = 0.0;
  double cos = 1.0;
};

/// Which tangential law applies: fixed for a run, so the contact loop is compiled once per case.
enum class FrictionRegime { frictionless, coulomb, unlimited };

inline FrictionRegime friction_regime(const ContactLawParams& p) {
  if (p.frictionless) return FrictionRegime::frictionless;
  return p.coulomb_limited ? FrictionRegime::coulomb : FrictionRegime::unlimited;
}

/// (M5) Carries the stored elastic force onto the current tangent plane: projection onto the
/// plane normal to n with the magnitude kept (tilt), a twist about n by the pair's mean spin
/// (Rodrigues, 3D only), then the unloading rescale by k_t(delta)/k_t(delta_prev) = a/a_prev.
/// `contact_radius` is the current a = sqrt(R* delta). Branch-free (selects, no jumps): a spring
/// that is zero, or whose projection vanishes, comes out zero; guarded divisions never divide by 0.
template <int D>
GRANJAM_INLINE Vec<D> carry_tangential_history(const TangentialHistory<D>& h, const ContactKinematics<D>& k,
                                               double contact_radius, const TwistRotation& twist) {
  Vec<D> f = h.elastic_force;
  const double magnitude2 = dot(f, f);
  const double fn = dot(f, k.normal);
  f -= fn * k.normal;
  const double projected2 = magnitude2 - fn * fn;
  const bool kept = projected2 > 1e-30 * magnitude2;  // false for a zero spring as well
  // scale = sqrt(|F|^2 / |F_projected|^2) times a/a_prev when unloading, as one square root of
  // one quotient (a division fewer in the vectorised loop).
  const bool unloading = contact_radius < h.contact_radius;
  const double numerator = unloading ? magnitude2 * (contact_radius * contact_radius) : magnitude2;
  const double denominator = (kept ? projected2 : 1.0) * (unloading ? h.contact_radius * h.contact_radius : 1.0);
  const double scale = std::sqrt(numerator / denominator);
  f *= kept ? scale : 0.0;
  if constexpr (D == 3) f = f * twist.cos + cross(k.normal, f) * twist.sin;
  return f;
}

/// One evaluation of the contact law for a contact with overlap > 0, in regime F, with the
/// twist of this step given. Branch-free, so that a loop over contacts vectorises; `history` is
/// updated in place (the caller resets it when the contact opens).
template <int D, FrictionRegime F>
GRANJAM_INLINE ContactForce<D> hertz_mindlin_law(const ContactLawParams& p, const ContactKinematics<D>& k, double dt,
                                                 const TwistRotation& twist, TangentialHistory<D>& history) {
  ContactForce<D> out;
  const double contact_radius = std::sqrt(k.radius_eff * k.overlap);  // a = sqrt(R* delta)
  // (M1)-(M3) Hertz force plus Tsuji damping alpha sqrt(m* k_n) d(delta)/dt, k_n = (4/3) E* a.
  const double normal_stiffness = 4.0 / 3.0 * p.youngs_eff * contact_radius;
  const double normal_damping = p.damping_alpha * std::sqrt(k.mass_eff * normal_stiffness);
  const double normal_speed = dot(k.relative_velocity, k.normal);  // = -d(delta)/dt
  const double fn = normal_stiffness * k.overlap - normal_damping * normal_speed;
  out.normal_force = fn > 0.0 ? fn : 0.0;

  if constexpr (F == FrictionRegime::frictionless) {
    history = TangentialHistory<D>{};
    return out;
  } else {
    // (M4)-(M6) incremental Mindlin spring on the tangential slip velocity, plus damping.
    const Vec<D> slip_velocity = k.relative_velocity - normal_speed * k.normal;
    const double tangential_stiffness = 8.0 * p.shear_eff * contact_radius;  // (M4) k_t = 8 G* sqrt(R* delta)
    Vec<D> elastic = carry_tangential_history(history, k, contact_radius, twist) + (tangential_stiffness * dt) * slip_velocity;
    Vec<D> total = elastic + (normal_damping * p.tangential_damping_ratio) * slip_velocity;
    // (M7) Coulomb: |F_t| <= mu F_n on the total tangential force. When sliding, the total is
    // scaled onto the cap along the trial direction and the spring by the same factor, so the
    // spring never gains the damping part's share (setting F_e to the capped total would store
    // energy no work paid for). Without damping the spring is exactly the cap.
    if constexpr (F == FrictionRegime::coulomb) {
      const double cap = p.friction * out.normal_force;
      const double trial2 = dot(total, total);
      out.sliding = trial2 > cap * cap;  // then trial2 > 0
      const double scale = out.sliding ? cap / std::sqrt(out.sliding ? trial2 : 1.0) : 1.0;
      total *= scale;
      elastic *= scale;
    }
    out.tangential_force = total;
    history.elastic_force = elastic;
    history.contact_radius = contact_radius;
    return out;
  }
}

/// The twist rotation of one step for a contact with kinematics k (any angle).
template <int D>
TwistRotation twist_rotation(const ContactKinematics<D>& k, double dt) {
  TwistRotation t;
  if constexpr (D == 3) small_angle_sincos(k.twist_rate * dt, t.sin, t.cos);
  return t;
}

/// One evaluation of the contact law for a contact with overlap > 0 (any regime, any twist).
/// `history` is updated in place; the caller resets it when the contact opens.
template <int D>
ContactForce<D> hertz_mindlin_contact(const ContactLawParams& p, const ContactKinematics<D>& k, double dt,
                                      TangentialHistory<D>& history) {
  const TwistRotation twist = twist_rotation(k, dt);
  switch (friction_regime(p)) {
    case FrictionRegime::frictionless:
      return hertz_mindlin_law<D, FrictionRegime::frictionless>(p, k, dt, twist, history);
    case FrictionRegime::coulomb:
      return hertz_mindlin_law<D, FrictionRegime::coulomb>(p, k, dt, twist, history);
    case FrictionRegime::unlimited:
      break;
  }
  return hertz_mindlin_law<D, FrictionRegime::unlimited>(p, k, dt, twist, history);
}

}  // namespace granjam
