#include "granjam/dynamics/impact.hpp"

#include <cmath>

#include <fmt/format.h>

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/material/validate.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {
namespace {

/// Peak overlaps outside [kMinResolvedOverlap, kMaxImpactOverlap] R* are refused (below).
constexpr double kMinResolvedOverlap = 1e-9;
constexpr double kMaxImpactOverlap = 0.5;

template <int D>
Angular<D> spin_from(const std::vector<double>& w) {
  if constexpr (D == 2) {
    if (w.size() != 1) throw InputError("--angular-velocity", "takes one value (about the plane normal) in 2D");
    return w[0];
  } else {
    if (w.size() == 1) return Vec<3>{{0.0, 0.0, w[0]}};
    if (w.size() == 3) return Vec<3>{{w[0], w[1], w[2]}};
    throw InputError("--angular-velocity", "takes one value (about e_z) or three in 3D");
  }
}

template <int D>
std::vector<double> spin_values(const Angular<D>& w) {
  if constexpr (D == 2)
    return {w};
  else
    return {w[0], w[1], w[2]};
}

/// The elastic Hertz collision's peak overlap, from (1/2) m* v^2 = (8/15) E* sqrt(R*) delta^(5/2):
///   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
/// Below 1e-9 R* the positions (about 80 R from the origin) cannot resolve it and the step,
/// t_c / steps-per-contact, grows without bound (v = 1e-300 m/s gave dt = 1.5e50 s and a blow-up);
/// above the engine's overlap bound (half the radius) the contact law no longer applies.
void require_resolvable_impact(double mass_eff, double radius_eff, double youngs_eff, double speed) {
  const double peak = std::pow(15.0 * mass_eff * speed * speed / (16.0 * youngs_eff * std::sqrt(radius_eff)), 0.4);
  if (!(peak >= kMinResolvedOverlap * radius_eff))
    throw InputError("--normal-velocity",
                     fmt::format("{} m/s is too slow to resolve: the Hertz peak overlap would be {:.3g} of the radius R*, "
                                 "below {:g}",
                                 speed, peak / radius_eff, kMinResolvedOverlap));
  if (!(peak <= kMaxImpactOverlap * radius_eff))
    throw InputError("--normal-velocity",
                     fmt::format("{} m/s is too fast: the Hertz peak overlap would be {:.3g} of the radius R*, above "
                                 "{:g}, where the Hertz law does not hold",
                                 speed, peak / radius_eff, kMaxImpactOverlap));
}

template <int D>
ImpactResult run_impact(const ImpactSetup& s) {
  const bool wall = !s.radius2.has_value();
  const double r1 = s.radius1, r2 = wall ? 0.0 : *s.radius2;
  const double m1 = sphere_mass(r1, s.material.density);
  const double mass_eff = wall ? m1 : effective_harmonic(m1, sphere_mass(r2, s.material.density));
  const double radius_eff = wall ? r1 : effective_harmonic(r1, r2);
  const double youngs_eff =
      wall ? effective_moduli_with_rigid_wall(s.material).youngs : effective_moduli(s.material, s.material).youngs;

  require_resolvable_impact(mass_eff, radius_eff, youngs_eff, s.normal_velocity);
  ImpactResult out;
  out.predicted_contact_time = hertz_contact_time(mass_eff, radius_eff, youngs_eff, s.normal_velocity);
  out.time_step = out.predicted_contact_time / s.steps_per_contact;

  // A box large enough that no periodic image comes near; grain 1 touches its partner at t = 0.
  const double span = 2.0 * (r1 + std::fmax(r1, r2));
  Vec<D> lengths;
  for (int k = 0; k < D; ++k) lengths[k] = 20.0 * span;
  PeriodicBox<D> box(lengths);
  Particles<D> p;
  Vec<D> x1;
  for (int k = 0; k < D; ++k) x1[k] = 0.5 * lengths[k];
  p.add(x1, r1, s.material.density);
  std::vector<Wall> walls;
  if (wall) {
    walls.push_back(Wall{0, x1[0] + r1, -1});
  } else {
    Vec<D> x2 = x1;
    x2[0] += r1 + r2;
    p.add(x2, r2, s.material.density);
  }
  p.velocity[0][0] = s.normal_velocity;
  p.velocity[0][1] = s.tangential_velocity;
  p.angular_velocity[0] = spin_from<D>(s.angular_velocity);
  const Vec<D> v_before = p.velocity[0];

  EngineSettings settings;
  settings.material = s.material;
  settings.friction = s.friction;
  settings.restitution = s.restitution;
  settings.time_step = out.time_step;
  settings.max_overlap_fraction = kMaxImpactOverlap;
  // The overlap of a resolved collision is Hertz's, delta_0 ~ v^(4/5) (models.md), whatever the
  // step: only the speed brings it back within the limit.
  settings.blow_up_advice = "lower --normal-velocity (the Hertz overlap grows as v^(4/5))";
  Engine<D> engine(settings, box, std::move(p), walls);

  auto overlap = [&] {
    const auto& x = engine.particles().position;
    return wall ? r1 - (walls[0].position - x[0][0]) : r1 + r2 - norm(engine.box().minimum_image(x[1] - x[0]));
  };
  auto normal_force = [&] {
    return wall ? engine.wall_contact(0, 0).normal_force : (engine.contacts().count == 0 ? 0.0 : engine.contacts().normal_force_of(0));
  };
  auto sliding = [&] {
    return wall ? engine.wall_contact(0, 0).sliding : (engine.contacts().count != 0 && engine.contacts().sliding_of(0));
  };
  auto relative_normal_velocity = [&] {
    const auto& v = engine.particles().velocity;
    return wall ? v[0][0] : v[0][0] - v[1][0];
  };

  const std::uint64_t max_steps = static_cast<std::uint64_t>(100.0 * s.steps_per_contact);
  double previous = 0.0;
  std::uint64_t contact_steps = 0, sliding_steps = 0;
  bool ended = false;
  while (engine.step_count() < max_steps) {
    engine.step();
    const double d = overlap();
    if (d > 0.0) {
      ++contact_steps;
      sliding_steps += sliding() ? 1 : 0;
      out.max_overlap = std::fmax(out.max_overlap, d);
      out.max_normal_force = std::fmax(out.max_normal_force, normal_force());
      previous = d;
      continue;
    }
    // Separated: interpolate the zero crossing of the overlap within the last step.
    out.contact_time = engine.time() - engine.time_step() * (1.0 - previous / (previous - d));
    ended = true;
    break;
  }
  if (!ended)
    throw BlowUpError(fmt::format("the contact did not end within {} steps; check --restitution", max_steps));
  // Two grains slide past each other when the tangential motion during the contact is not small
  // against their size: the contact then ends after a step or a few, not after about t_c, and no
  // collision was resolved (--tangential-velocity 1e8 had reported contact time 0, restitution -1).
  if (contact_steps < s.steps_per_contact / 10.0)
    throw InputError("--tangential-velocity",
                     fmt::format("the grains parted after {} of the about {:.0f} steps of a Hertz contact: the tangential "
                                 "velocity {} m/s carries them past each other; lower it",
                                 contact_steps, s.steps_per_contact, s.tangential_velocity));
  out.steps = engine.step_count();
  out.sliding_fraction = contact_steps ? static_cast<double>(sliding_steps) / contact_steps : 0.0;
  out.normal_restitution = -relative_normal_velocity() / s.normal_velocity;
  const Vec<D> v_after = engine.particles().velocity[0];
  for (int k = 0; k < D; ++k) out.velocity_after.push_back(v_after[k]);
  out.angular_velocity_after = spin_values<D>(engine.particles().angular_velocity[0]);
  const Vec<D> impulse = m1 * (v_after - v_before);
  out.normal_impulse = std::fabs(impulse[0]);
  double jt2 = 0.0;
  for (int k = 1; k < D; ++k) jt2 += impulse[k] * impulse[k];
  out.tangential_impulse = std::sqrt(jt2);
  return out;
}

}  // namespace

ImpactResult simulate_impact(const ImpactSetup& s) {
  if (s.dim != 2 && s.dim != 3) throw InputError("--dim", fmt::format("must be 2 or 3 (got {})", s.dim));
  validate_material(s.material, "--youngs-modulus", "--poisson", "--density");
  require_radius("--radius", s.radius1);
  if (s.radius2) require_radius("--radius2", *s.radius2);
  require_positive("--normal-velocity", s.normal_velocity);
  require_finite("--tangential-velocity", s.tangential_velocity);
  for (double w : s.angular_velocity) require_finite("--angular-velocity", w);
  require_friction("--mu", s.friction);
  require_restitution("--restitution", s.restitution);
  // At most 1e8: the run lasts up to 100 contact times, 1e10 steps (hours) at the bound.
  if (!(s.steps_per_contact >= 10.0 && s.steps_per_contact <= 1e8))
    throw InputError("--steps-per-contact", fmt::format("must lie in [10, 1e8] (got {})", s.steps_per_contact));
  return s.dim == 2 ? run_impact<2>(s) : run_impact<3>(s);
}

}  // namespace granjam
