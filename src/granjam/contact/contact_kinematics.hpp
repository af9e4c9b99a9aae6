// Kinematics of a grain–grain or grain–wall contact from the grains' state: the input of the
// contact law (hertz_mindlin.hpp). One routine, used by the engine and by the tests.
#pragma once

#include "granjam/contact/hertz_mindlin.hpp"
#include "granjam/geometry/vec.hpp"
#include "granjam/util/inline.hpp"

namespace granjam {

/// Grain state needed for a contact.
template <int D>
struct GrainView {
  Vec<D> velocity{};
  Angular<D> angular_velocity{};
  double radius = 0.0;
  double mass = 0.0;
};

/// Lever arms of the grain–grain contact forces: R - delta/2 from each centre to the contact
/// point (the same point seen from both grains).
struct PairArms {
  double first = 0.0;
  double second = 0.0;
};

/// Pair (i, j) with minimum-image separation r = x_j - x_i (|r| < R_i + R_j) and the
/// translational relative velocity u = v_j - v_i + edot . r (edot . r: the affine image velocity
/// of the box flow), spins w, radii R and the pair's R* and m* (effective_harmonic of the radii
/// and of the masses). Relative surface velocity at the contact point:
///   v_rel = u - (a_i omega_i + a_j omega_j) x n,   a = R - delta/2.
/// Branch-free, so that the batched contact loop vectorises it.
template <int D>
GRANJAM_INLINE ContactKinematics<D> pair_contact_kinematics(const Vec<D>& r, const Vec<D>& translational_velocity,
                                                            const Angular<D>& spin_i, const Angular<D>& spin_j,
                                                            double radius_i, double radius_j, double radius_eff,
                                                            double mass_eff, PairArms& arms) {
  ContactKinematics<D> k;
  const double dist = std::sqrt(dot(r, r));
  k.overlap = radius_i + radius_j - dist;
  k.normal = r * (1.0 / dist);
  arms.first = radius_i - 0.5 * k.overlap;
  arms.second = radius_j - 0.5 * k.overlap;
  k.radius_eff = radius_eff;
  k.mass_eff = mass_eff;
  k.relative_velocity = translational_velocity - cross(arms.first * spin_i + arms.second * spin_j, k.normal);
  if constexpr (D == 3) k.twist_rate = 0.5 * dot(spin_i + spin_j, k.normal);
  return k;
}

/// The same from the two grains' state and the affine image velocity edot . r.
template <int D>
GRANJAM_INLINE ContactKinematics<D> pair_contact_kinematics(const Vec<D>& r, const Vec<D>& image_velocity, const GrainView<D>& i,
                                             const GrainView<D>& j, PairArms& arms) {
  return pair_contact_kinematics<D>(r, j.velocity - i.velocity + image_velocity, i.angular_velocity,
                                    j.angular_velocity, i.radius, j.radius, effective_harmonic(i.radius, j.radius),
                                    effective_harmonic(i.mass, j.mass), arms);
}

/// Grain on a static rigid wall: `normal` points from the grain to the wall, the lever arm is
/// R - delta (the contact point lies on the wall plane), R* = R, m* = m.
template <int D>
GRANJAM_INLINE ContactKinematics<D> wall_contact_kinematics(const Vec<D>& normal, double overlap, const GrainView<D>& g,
                                             double& arm) {
  ContactKinematics<D> k;
  k.overlap = overlap;
  k.normal = normal;
  arm = g.radius - overlap;
  k.radius_eff = g.radius;
  k.mass_eff = g.mass;
  k.relative_velocity = -g.velocity - cross(arm * g.angular_velocity, normal);
  if constexpr (D == 3) k.twist_rate = 0.5 * dot(g.angular_velocity, normal);
  return k;
}

}  // namespace granjam
