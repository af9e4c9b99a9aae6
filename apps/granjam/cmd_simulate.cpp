// granjam simulate: a small frictional DEM run (the README's main job for now): a random gas of
// grains at --phi-init with random velocities, compressed isotropically at a constant strain
// rate to --phi-final over --steps steps, then a summary of the state.
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/observables.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/material/validate.hpp"
#include "granjam/protocol/pack_run.hpp"
#include "granjam/setup/box_capacity.hpp"
#include "granjam/setup/random_gas.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

struct SimulateOptions {
  MaterialOptions material;
  int dim = 3;
  long long n = 1000;  // signed, so that a negative count is reported rather than wrapped
  double radius = kDefaultRadius;
  double mu = 0.3;
  double restitution = 0.5;
  double phi_init = 0.3;
  double phi_final = 0.5;
  double speed = 0.1;
  std::uint64_t steps = 20000;
  std::uint64_t seed = 1;
  std::optional<double> time_step;
  double background_damping = 0.0;
  std::optional<int> threads;
  bool json = false;
  bool quiet = false;
  std::optional<std::string> output;
};

template <int D>
void run(const SimulateOptions& o) {
  const Material material = o.material.material();
  require_radius("--radius", o.radius);
  require_non_negative("--speed", o.speed);
  // Below the densest packing of equal grains (FCC 0.7405 in 3D, hexagonal 0.9069 in 2D), as for
  // pack's --phi-init: beyond it the grains overlap by a runaway amount and the run blows up.
  const double densest = max_phi_init(D);
  if (!(o.phi_init > 0.0 && o.phi_init < densest))
    throw InputError("--phi-init", fmt::format("must lie in (0, {}) in {}D (got {})", densest, D, o.phi_init));
  if (!(o.phi_final > 0.0 && o.phi_final < densest))
    throw InputError("--phi-final", fmt::format("must lie in (0, {}) in {}D (got {})", densest, D, o.phi_final));
  if (o.steps < 1) throw InputError("--steps", "must be at least 1");
  if (o.n < 2) throw InputError("--n", fmt::format("must be at least 2 (got {})", o.n));
  require_grain_count("--n", static_cast<double>(o.n));
  if (o.time_step) require_step_within_rayleigh_time("--time-step", *o.time_step, material, o.radius);
  const auto n = static_cast<std::size_t>(o.n);
  // The box is narrowest at the denser end of the compression (or expansion).
  require_box_holds_neighbour_list<D>(std::vector<double>(n, o.radius), std::max(o.phi_init, o.phi_final), std::nullopt);
  GasState<D> gas = random_gas<D>(n, o.radius, material.density, o.phi_init, o.seed);
  std::mt19937_64 rng(o.seed ^ 0x9E3779B97F4A7C15ull);
  randomize_velocities(gas.particles, o.speed, rng);

  // Per-axis strain rate taking the volume fraction from phi_init to phi_final over the run,
  // the time step from the advisor unless given.
  const double max_approach = 2.0 * std::sqrt(static_cast<double>(D)) * o.speed;
  const TimeStepAdvice advice = advise_time_step(material, o.radius, std::fmax(max_approach, 1e-3), 0.0);
  const double dt = o.time_step.value_or(advice.time_step);
  require_positive("--time-step", dt);
  const double duration = dt * static_cast<double>(o.steps);
  const double strain_rate = std::log(o.phi_init / o.phi_final) / (D * duration);
  gas.box.set_isotropic_strain_rate(strain_rate);

  EngineSettings settings;
  settings.material = material;
  settings.friction = o.mu;
  settings.restitution = o.restitution;
  settings.time_step = dt;
  settings.background_damping = o.background_damping;
  settings.blow_up_advice = "give a smaller --time-step, a lower --speed or more --steps (a slower compression)";
  Engine<D> engine(settings, gas.box, std::move(gas.particles));

  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  const std::uint64_t chunk = 100;
  while (engine.step_count() < o.steps) {
    engine.run(std::min<std::uint64_t>(chunk, o.steps - engine.step_count()));
    const auto now = std::chrono::steady_clock::now();
    if (!o.quiet && now - last_report > std::chrono::seconds(2)) {
      last_report = now;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      const double done = static_cast<double>(engine.step_count()) / o.steps;
      std::cerr << fmt::format("simulate: step {}/{} ({:.0f}%), pressure {:.3g}, ETA {:.0f} s\n",
                               engine.step_count(), o.steps, 100 * done, stress(engine).pressure(),
                               elapsed * (1 - done) / done);
    }
  }
  const double wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const double phi = volume_fraction(engine.particles(), engine.box());
  const std::size_t contacts = touching_pairs(engine);
  std::size_t sliding = 0;
  const auto& pair_state = engine.contacts();
  for (std::size_t s = 0; s < pair_state.count; ++s)
    sliding += (pair_state.overlap[s] > 0.0 && pair_state.sliding_of(s)) ? 1 : 0;
  const double largest_overlap = max_overlap(engine);
  const Stress<D> sigma = stress(engine);
  const KineticEnergy kinetic = kinetic_energy(engine.particles());
  const ElasticEnergy elastic = elastic_energy(engine);
  const double throughput = static_cast<double>(n) * o.steps / wall_seconds;
  if (o.output) {
    io::Packing<D> packing{engine.box(), engine.particles(), io::contacts_from_engine(engine), {}};
    packing.metadata.numbers = {{"mu", o.mu},
                                {"shear_modulus", material.shear_modulus()},
                                {"youngs_modulus", material.youngs_modulus},
                                {"poisson_ratio", material.poisson_ratio},
                                {"density", material.density},
                                {"restitution", o.restitution},
                                {"phi_init", o.phi_init},
                                {"phi", phi},
                                {"pressure", sigma.pressure()},
                                {"time_step", dt},
                                {"simulated_time", engine.time()}};
    packing.metadata.integers = {{"seed", static_cast<std::int64_t>(o.seed)},
                                 {"steps", static_cast<std::int64_t>(o.steps)}};
    packing.metadata.strings = {{"granjam_version", GRANJAM_VERSION}, {"source", "granjam simulate"}};
    io::write_packing<D>(*o.output, packing);
  }
  const double contacts_per_grain = 2.0 * contacts / static_cast<double>(n);

  if (o.json) {
    print_json({{"dim", D},
                {"n", o.n},
                {"mu", friction_json(o.mu)},
                {"restitution", o.restitution},
                {"seed", o.seed},
                {"steps", o.steps},
                {"time_step", dt},
                {"simulated_time", engine.time()},
                {"phi_init", o.phi_init},
                {"phi", phi},
                {"pressure", sigma.pressure()},
                {"contact_pressure", sigma.contact_pressure()},
                {"contacts", contacts},
                {"contacts_per_grain", contacts_per_grain},
                {"sliding_contacts", sliding},
                {"max_overlap_over_radius", largest_overlap / o.radius},
                {"kinetic_energy", kinetic.total()},
                {"elastic_energy", elastic.total()},
                {"neighbor_rebuilds", engine.neighbor_builds()},
                {"wall_seconds", wall_seconds},
                {"particle_steps_per_second", throughput}});
    return;
  }
  const char* unit = D == 3 ? "Pa" : "N/m";
  std::cout << fmt::format("granjam simulate: {}D, {} grains, mu = {}, e = {}, seed {}\n", D, o.n, o.mu, o.restitution,
                           o.seed);
  std::cout << fmt::format("  steps               {} x {:.4g} s = {:.4g} s simulated\n", o.steps, dt, engine.time());
  std::cout << fmt::format("  volume fraction     {:.4f} -> {:.4f}\n", o.phi_init, phi);
  std::cout << fmt::format("  pressure            {:.4g} {} (contacts {:.4g}, kinetic {:.4g})\n", sigma.pressure(),
                           unit, sigma.contact_pressure(), sigma.pressure() - sigma.contact_pressure());
  std::cout << fmt::format("  contacts            {} ({:.3f} per grain), {} sliding\n", contacts, contacts_per_grain,
                           sliding);
  std::cout << fmt::format("  max overlap         {:.3g} R\n", largest_overlap / o.radius);
  std::cout << fmt::format("  energy              kinetic {:.4g} J, elastic {:.4g} J\n", kinetic.total(), elastic.total());
  std::cout << fmt::format("  neighbour rebuilds  {}\n", engine.neighbor_builds());
  std::cout << fmt::format("  wall time           {:.2f} s ({:.3g} particle-steps/s)\n", wall_seconds, throughput);
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  auto* cmd = app.add_subcommand("simulate", "Compress a random frictional gas and summarise the state");
  o->material.add_to(*cmd);
  cmd->add_option("--dim", o->dim, "dimension, 2 or 3")->capture_default_str();
  cmd->add_option("--n", o->n, "number of grains")->capture_default_str();
  cmd->add_option("--radius", o->radius, "grain radius [m]")->capture_default_str();
  add_friction_option(*cmd, o->mu, "friction coefficient (default 0.3)");
  cmd->add_option("--restitution", o->restitution, "coefficient of restitution e, in (0, 1]")->capture_default_str();
  cmd->add_option("--phi-init", o->phi_init, "initial volume fraction of the random gas")->capture_default_str();
  cmd->add_option("--phi-final", o->phi_final, "volume fraction at the end of the compression")->capture_default_str();
  cmd->add_option("--speed", o->speed, "initial velocity components uniform in [-speed, speed] [m/s]")
      ->capture_default_str();
  cmd->add_option("--steps", o->steps, "number of time steps")->check(whole_number())->capture_default_str();
  cmd->add_option("--seed", o->seed, "random seed")->check(whole_number())->capture_default_str();
  cmd->add_option("--time-step", o->time_step, "time step [s] (default: the advisor's)");
  cmd->add_option("--background-damping", o->background_damping, "background damping rate [1/s]")
      ->capture_default_str();
  add_threads_option(*cmd, o->threads);
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->add_option("-o,--output", o->output, "write the final state as a granjam packing file (HDF5, docs/file-format.md)");
  cmd->callback([o] {
    apply_threads(o->threads);
    if (o->output) require_writable_output("--output", *o->output);
    with_dimension(o->dim, [&](auto d) { run<d()>(*o); });
  });
}

}  // namespace granjam::cli
