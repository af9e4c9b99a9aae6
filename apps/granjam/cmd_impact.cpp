// granjam impact: one resolved two-body collision (grain–grain or grain–wall).
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "granjam/dynamics/impact.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

struct ImpactOptions {
  MaterialOptions material;
  int dim = 3;
  double radius = kDefaultRadius;
  std::optional<double> radius2;
  bool wall = false;
  double normal_velocity = 1.0;
  double tangential_velocity = 0.0;
  std::vector<double> angular_velocity{0.0};
  double mu = 0.0;
  double restitution = 1.0;
  double steps_per_contact = 2000.0;
  bool json = false;
};

void print_text(const ImpactResult& r, const ImpactOptions& o) {
  std::cout << fmt::format("granjam impact ({}D, {})\n", o.dim, o.wall ? "grain on rigid wall" : "grain on grain");
  std::cout << fmt::format("  contact time        {:.6g} s (elastic Hertz prediction {:.6g} s)\n", r.contact_time,
                           r.predicted_contact_time);
  std::cout << fmt::format("  max overlap         {:.6g} m\n", r.max_overlap);
  std::cout << fmt::format("  max normal force    {:.6g} N\n", r.max_normal_force);
  std::cout << fmt::format("  normal restitution  {:.6g}\n", r.normal_restitution);
  std::cout << fmt::format("  velocity after      [{:.6g}] m/s (normal, tangential)\n", fmt::join(r.velocity_after, ", "));
  std::cout << fmt::format("  spin after          [{:.6g}] rad/s\n", fmt::join(r.angular_velocity_after, ", "));
  std::cout << fmt::format("  impulses            normal {:.6g} N s, tangential {:.6g} N s; sliding {:.3g} of the contact\n",
                           r.normal_impulse, r.tangential_impulse, r.sliding_fraction);
  std::cout << fmt::format("  time step           {:.6g} s, {} steps\n", r.time_step, r.steps);
}

nlohmann::json to_json(const ImpactResult& r, const ImpactOptions& o) {
  return {{"dim", o.dim},
          {"wall", o.wall},
          {"mu", friction_json(o.mu)},
          {"restitution", o.restitution},
          {"contact_time", r.contact_time},
          {"predicted_contact_time", r.predicted_contact_time},
          {"max_overlap", r.max_overlap},
          {"max_normal_force", r.max_normal_force},
          {"normal_restitution", r.normal_restitution},
          {"velocity_after", r.velocity_after},
          {"angular_velocity_after", o.dim == 2 ? nlohmann::json(r.angular_velocity_after[0])
                                                : nlohmann::json(r.angular_velocity_after)},
          {"normal_impulse", r.normal_impulse},
          {"tangential_impulse", r.tangential_impulse},
          {"sliding_fraction", r.sliding_fraction},
          {"time_step", r.time_step},
          {"steps", r.steps}};
}

}  // namespace

void register_impact(CLI::App& app) {
  auto o = std::make_shared<ImpactOptions>();
  auto* cmd = app.add_subcommand(
      "impact",
      "Resolve one two-body collision and report the contact. Grain 1 moves along +x towards grain 2 (at rest) or a "
      "wall; velocities are reported in that frame, normal component first");
  o->material.add_to(*cmd);
  cmd->add_option("--dim", o->dim, "dimension, 2 or 3")->capture_default_str();
  cmd->add_option("--radius", o->radius, "radius of grain 1 [m]")->capture_default_str();
  auto* r2 = cmd->add_option("--radius2", o->radius2, "radius of grain 2 [m] (default: equal to --radius)");
  cmd->add_flag("--wall", o->wall, "collide grain 1 with a rigid flat wall instead of a second grain")->excludes(r2);
  cmd->add_option("--normal-velocity", o->normal_velocity, "relative approach speed [m/s]")->capture_default_str();
  cmd->add_option("--tangential-velocity", o->tangential_velocity, "tangential velocity of grain 1's centre [m/s]");
  cmd->add_option("--angular-velocity", o->angular_velocity,
                  "initial spin of grain 1 [rad/s]: one value (about the axis normal to the plane of impact) or "
                  "three components (3D)")
      ->expected(1, 3);
  add_friction_option(*cmd, o->mu, "friction coefficient (default 0)");
  cmd->add_option("--restitution", o->restitution, "coefficient of restitution e, in (0, 1]")->capture_default_str();
  cmd->add_option("--steps-per-contact", o->steps_per_contact, "time steps across the Hertz contact time")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([o] {
    ImpactSetup s;
    s.dim = o->dim;
    s.material = o->material.material();
    s.radius1 = o->radius;
    if (!o->wall) s.radius2 = o->radius2.value_or(o->radius);
    s.normal_velocity = o->normal_velocity;
    s.tangential_velocity = o->tangential_velocity;
    s.angular_velocity = o->angular_velocity;
    s.friction = o->mu;
    s.restitution = o->restitution;
    s.steps_per_contact = o->steps_per_contact;
    const ImpactResult r = simulate_impact(s);
    if (o->json)
      print_json(to_json(r, *o));
    else
      print_text(r, *o);
  });
}

}  // namespace granjam::cli
