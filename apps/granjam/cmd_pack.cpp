// granjam pack: one jammed packing by the paper's protocol (docs/protocol.md): a frictionless
// gas at --phi-init, compressed with friction to --pressure (or up a ladder of pressures with
// --jamming, extrapolating the jamming point) and relaxed to static equilibrium; progress on
// stderr, checkpoints that --resume continues with the same bits, the packing as HDF5.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "granjam/analysis/contact_network.hpp"
#include "granjam/io/atomic_file.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/material/validate.hpp"
#include "granjam/protocol/frictionless_gas.hpp"
#include "granjam/protocol/jamming_extrapolation.hpp"
#include "granjam/protocol/pack_protocol.hpp"
#include "granjam/setup/grain_sizes.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

using Clock = std::chrono::steady_clock;

/// Default ladder of --jamming in units of E* (3D) or E* d (2D): p_t / E* = 3e-7 ... 1e-5.
const std::vector<double> kDefaultLadder = {3e-7, 1e-6, 3e-6, 1e-5};

struct PackOptions {
  MaterialOptions material;
  int dim = 3;
  long long n = 10000;
  GrainSizes sizes;
  double mu = 0.3;
  double restitution = 0.5;
  std::optional<double> damping_coefficient;
  std::optional<double> skin;
  std::optional<double> phi_init;
  std::uint64_t seed = 1;
  std::optional<double> pressure;
  bool jamming = false;
  std::vector<double> ladder;
  double inertial_number = 1e-4;
  double gain = 1.0;
  double floor = 0.1;
  std::optional<double> background_damping;
  StaticCriteria criteria;
  std::optional<int> rattler_min_contacts;
  std::uint64_t control_interval = 50;
  std::uint64_t check_interval = 1000;
  std::uint64_t max_steps = 200000000;
  std::optional<int> threads;
  bool json = false;
  bool quiet = false;
  std::string output;
  std::optional<std::string> checkpoint;
  double checkpoint_every = 300.0;
  bool resume = false;
  bool keep_ladder = false;
  bool check = false;

  std::string checkpoint_path() const { return checkpoint.value_or(output + ".checkpoint"); }
  std::string rung_path(std::size_t k) const { return fmt::format("{}.rung{}.h5", output, k); }
  const char* unit() const { return dim == 3 ? "Pa" : "N/m"; }
};

double default_phi_init(int dim) { return dim == 3 ? 0.55 : 0.75; }
double max_phi_init(int dim) { return dim == 3 ? 0.74 : 0.9; }

/// Every check that can fail before work starts; returns the protocol settings.
PackProtocolSettings validated_settings(const PackOptions& o, const Material& m) {
  if (o.dim != 2 && o.dim != 3) throw InputError("--dim", fmt::format("must be 2 or 3 (got {})", o.dim));
  if (o.n < 2) throw InputError("--n", fmt::format("must be at least 2 (got {})", o.n));
  validate(o.sizes);
  const double phi = o.phi_init.value_or(default_phi_init(o.dim));
  if (!(phi > 0.0 && phi < max_phi_init(o.dim)))
    throw InputError("--phi-init", fmt::format("must lie in (0, {}) in {}D (got {})", max_phi_init(o.dim), o.dim, phi));
  if (o.pressure && o.jamming) throw InputError("--jamming", "give either --pressure or --jamming, not both");
  if (!o.pressure && !o.jamming) throw InputError("--pressure", "give a target --pressure (Pa; N/m in 2D) or --jamming");
  if (!o.ladder.empty() && !o.jamming) throw InputError("--ladder", "needs --jamming");
  if (o.jamming && o.ladder.size() == 1)
    throw InputError("--ladder", "needs at least two pressures to extrapolate the jamming point");
  require_positive("--checkpoint-every", o.checkpoint_every);

  PackProtocolSettings s;
  s.engine.material = m;
  s.engine.friction = o.mu;
  s.engine.restitution = o.restitution;
  s.engine.damping_coefficient = o.damping_coefficient;
  s.engine.skin = o.skin;
  if (o.pressure) {
    require_positive("--pressure", *o.pressure);
    s.pressures = {*o.pressure};
  } else {
    const double scale = effective_moduli(m, m).youngs * (o.dim == 2 ? 2.0 * o.sizes.radius : 1.0);
    if (o.ladder.empty())
      for (double p : kDefaultLadder) s.pressures.push_back(p * scale);
    else
      s.pressures = o.ladder;
    s.compression_only = true;
  }
  s.inertial_number = o.inertial_number;
  s.controller_gain = o.gain;
  s.controller_floor = o.floor;
  s.background_damping = o.background_damping;
  s.criteria = o.criteria;
  s.criteria.rattler_min_contacts = o.rattler_min_contacts.value_or(analysis::default_rattler_min_contacts(o.dim, o.mu));
  s.control_interval = o.control_interval;
  s.check_interval = o.check_interval;
  s.max_steps = o.max_steps;
  s.validate();

  // The box must stay wider than two neighbour cutoffs (2.2 R_max each) up to the densest state.
  const double r_max = o.sizes.radius * std::max(o.sizes.size_ratio, 1.0 + o.sizes.polydispersity);
  const double grain = o.dim == 3 ? grain_volume<3>(r_max) : grain_volume<2>(r_max);
  const double densest_length = std::pow(static_cast<double>(o.n) * grain / max_phi_init(o.dim), 1.0 / o.dim);
  if (!(densest_length > 4.4 * r_max * 1.05))
    throw InputError("--n", fmt::format("{} grains are too few for a periodic box (need about {} or more)", o.n,
                                        o.dim == 3 ? 100 : 20));
  require_writable_output("--output", o.output);
  require_writable_output("--checkpoint", o.checkpoint_path());
  if (o.resume && !std::filesystem::exists(o.checkpoint_path()))
    throw InputError("--resume", fmt::format("no checkpoint at '{}'", o.checkpoint_path()));
  return s;
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("--resume", fmt::format("cannot read '{}'", path));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Root attributes common to every packing the command writes.
io::PackingMetadata common_metadata(const PackOptions& o, const Material& m, const PackProtocolSettings& s) {
  io::PackingMetadata md;
  md.numbers = {{"mu", o.mu},
                {"shear_modulus", m.shear_modulus()},
                {"youngs_modulus", m.youngs_modulus},
                {"poisson_ratio", m.poisson_ratio},
                {"density", m.density},
                {"restitution", o.restitution},
                {"phi_init", o.phi_init.value_or(default_phi_init(o.dim))},
                {"radius", o.sizes.radius},
                {"size_ratio", o.sizes.size_ratio},
                {"polydispersity", o.sizes.polydispersity},
                {"inertial_number_bound", s.inertial_number},
                {"controller_gain", s.controller_gain},
                {"controller_floor", s.controller_floor},
                {"force_tolerance", s.criteria.force_tolerance},
                {"torque_tolerance", s.criteria.torque_tolerance},
                {"kinetic_tolerance", s.criteria.kinetic_tolerance},
                {"pressure_tolerance", s.criteria.pressure_tolerance},
                {"force_bearing_threshold", s.criteria.force_bearing_threshold}};
  md.integers = {{"seed", static_cast<std::int64_t>(o.seed)},
                 {"n", o.n},
                 {"rattler_min_contacts", s.criteria.rattler_min_contacts},
                 {"control_interval", static_cast<std::int64_t>(s.control_interval)},
                 {"check_interval", static_cast<std::int64_t>(s.check_interval)}};
  md.strings = {{"granjam_version", GRANJAM_VERSION},
                {"source", "granjam pack"},
                {"protocol", o.jamming ? "jamming" : "pressure"},
                {"pressure_controller", "contact Love-Weber pressure (kinetic part excluded)"}};
  return md;
}

/// Attributes of one static packing of the ladder.
void add_rung_metadata(io::PackingMetadata& md, const RungResult& r, bool reached) {
  const StaticState& s = r.state;
  md.numbers["target_pressure"] = r.target_pressure;
  md.numbers["pressure"] = s.pressure;
  md.numbers["phi"] = s.phi;
  md.numbers["z"] = s.z;
  md.numbers["z_all"] = s.z_all;
  md.numbers["rattler_fraction"] = s.rattler_fraction;
  md.numbers["force_residual"] = s.force_residual;
  md.numbers["torque_residual"] = s.torque_residual;
  md.numbers["kinetic_ratio"] = s.kinetic_ratio;
  md.numbers["pressure_error"] = s.pressure_error;
  md.numbers["inertial_number_max"] = r.max_inertial_number;
  md.numbers["background_damping"] = r.background_damping;
  md.numbers["simulated_time"] = r.simulated_time;
  md.integers["steps"] = static_cast<std::int64_t>(r.steps);
  md.integers["static_reached"] = reached ? 1 : 0;
}

template <int D>
io::Packing<D> packing_of(const Engine<D>& e, io::PackingMetadata md) {
  md.numbers["time_step"] = e.time_step();
  return io::Packing<D>{e.box(), e.particles(), io::contacts_from_engine(e), std::move(md)};
}

/// Progress on stderr every few seconds, with an estimate of the time left in the stage.
class ProgressReporter {
 public:
  explicit ProgressReporter(const PackOptions& o) : o_(o), start_(Clock::now()), last_(start_) {}

  template <int D>
  void maybe_report(const PackProtocol<D>& p, std::size_t rungs) {
    const auto now = Clock::now();
    if (o_.quiet || now - last_ < std::chrono::seconds(2)) return;
    const double interval = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    const PackProgress g = p.progress();
    const double steps_per_second = static_cast<double>(g.steps - last_steps_) / interval;
    std::string eta = "unknown";
    if (g.stage == PackStage::compression && g.pressure > 0.0 && last_pressure_ > 0.0 && g.steps > last_steps_) {
      // ln p grows about linearly in steps while the packing loads: extrapolate to the target.
      const double rate = (std::log(g.pressure) - std::log(last_pressure_)) / static_cast<double>(g.steps - last_steps_);
      if (rate > 0.0)
        eta = fmt::format("{:.0f} s", (std::log(g.target_pressure) - std::log(g.pressure)) / rate / steps_per_second);
    } else if (g.stage == PackStage::relaxation) {
      eta = "relaxing";
    }
    last_steps_ = g.steps;
    last_pressure_ = g.pressure;
    std::cerr << fmt::format(
        "pack: rung {}/{} (target {:.4g} {}) {}: p {:.4g}, phi {:.5f}, z_all {:.3f}, KE/U {:.2g}, step {}, dt {:.3g} s, "
        "{:.0f} steps/s, elapsed {:.0f} s, ETA {}\n",
        g.rung + 1, rungs, g.target_pressure, o_.unit(), g.stage == PackStage::compression ? "compression" : "relaxation",
        g.pressure, g.phi, g.z_all, g.kinetic_ratio, g.steps, g.time_step, steps_per_second, elapsed(), eta);
  }
  void say(const std::string& line) const {
    if (!o_.quiet) std::cerr << "pack: " << line << '\n';
  }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  const PackOptions& o_;
  Clock::time_point start_, last_;
  std::uint64_t last_steps_ = 0;
  double last_pressure_ = 0.0;
};

nlohmann::json rung_json(const RungResult& r) {
  const StaticState& s = r.state;
  return {{"target_pressure", r.target_pressure}, {"pressure", s.pressure},
          {"phi", s.phi},                         {"z", s.z},
          {"z_all", s.z_all},                     {"rattler_fraction", s.rattler_fraction},
          {"force_residual", s.force_residual},   {"torque_residual", s.torque_residual},
          {"kinetic_ratio", s.kinetic_ratio},     {"pressure_error", s.pressure_error},
          {"contacts", s.contacts},               {"sliding_contacts", s.sliding},
          {"steps", r.steps},                     {"inertial_number_max", r.max_inertial_number}};
}

template <int D>
void run(const PackOptions& o) {
  const Material m = o.material.material();
  const PackProtocolSettings s = validated_settings(o, m);
  if (o.check) return;  // --check: every option is valid, nothing more
  ProgressReporter report(o);
  const std::string checkpoint_path = o.checkpoint_path();

  std::unique_ptr<PackProtocol<D>> protocol;
  GasReport gas_report;
  if (o.resume) {
    protocol = std::make_unique<PackProtocol<D>>(PackProtocol<D>::resume(s, read_whole_file(checkpoint_path)));
    report.say(fmt::format("resumed from '{}' at step {}", checkpoint_path, protocol->steps()));
  } else {
    report.say(fmt::format("{} grains, frictionless gas at phi {:.4g}", o.n, o.phi_init.value_or(default_phi_init(D))));
    const auto radii = grain_radii(static_cast<std::size_t>(o.n), o.sizes, o.seed);
    const GasState<D> gas =
        frictionless_gas<D>(radii, m, o.phi_init.value_or(default_phi_init(D)), o.seed, gas_report);
    if (!gas_report.overlaps_removed)
      report.say(fmt::format("warning: the gas keeps overlaps of {:.3g} R_min: phi_init is above frictionless jamming",
                             gas_report.max_overlap));
    protocol = std::make_unique<PackProtocol<D>>(s, gas, gas_report.max_overlap);
  }

  io::PackingMetadata md = common_metadata(o, m, s);
  md.numbers["gas_max_overlap"] = protocol->gas_max_overlap();
  auto last_checkpoint = Clock::now();
  const std::size_t rungs = s.pressures.size();
  while (!protocol->finished()) {
    if (protocol->step_cap_reached()) {
      io::PackingMetadata failed = md;
      RungResult partial;
      partial.target_pressure = s.pressures[protocol->results().size()];
      partial.state = measure_static_state(protocol->engine(), s.criteria, partial.target_pressure);
      partial.steps = protocol->steps();
      add_rung_metadata(failed, partial, false);
      io::write_packing<D>(o.output, packing_of(protocol->engine(), failed));
      throw NotConvergedError(fmt::format(
          "no static packing at {:.4g} {} within --max-steps {} (force residual {:.2g}, KE ratio {:.2g}, pressure "
          "error {:.2g}); the last state is in '{}' with static_reached = 0: raise --max-steps or the tolerances",
          partial.target_pressure, o.unit(), s.max_steps, partial.state.force_residual, partial.state.kinetic_ratio,
          partial.state.pressure_error, o.output));
    }
    if (protocol->advance()) {
      const RungResult& r = protocol->last_result();
      report.say(fmt::format("static at {:.4g} {}: phi {:.5f}, z {:.4f}, z_all {:.4f}, rattlers {:.3f}, step {}",
                             r.state.pressure, o.unit(), r.state.phi, r.state.z, r.state.z_all,
                             r.state.rattler_fraction, r.steps));
      if (o.jamming) {
        io::PackingMetadata rung_md = md;
        add_rung_metadata(rung_md, r, true);
        io::write_packing<D>(o.rung_path(protocol->results().size() - 1), packing_of(protocol->engine(), rung_md));
      }
    }
    report.maybe_report(*protocol, rungs);
    if (Clock::now() - last_checkpoint > std::chrono::duration<double>(o.checkpoint_every) && !protocol->finished()) {
      const std::string bytes = protocol->checkpoint();
      io::write_file_atomically(checkpoint_path, [&](std::ostream& out) { out.write(bytes.data(), bytes.size()); });
      last_checkpoint = Clock::now();
    }
  }

  const auto& results = protocol->results();
  nlohmann::json summary = {{"dim", D},
                            {"n", o.n},
                            {"mu", friction_json(o.mu)},
                            {"seed", o.seed},
                            {"phi_init", o.phi_init.value_or(default_phi_init(D))},
                            {"protocol", o.jamming ? "jamming" : "pressure"},
                            {"output", o.output},
                            {"steps", protocol->steps()},
                            {"wall_seconds", report.elapsed()},
                            {"resumed", o.resume},
                            {"rattler_min_contacts", s.criteria.rattler_min_contacts},
                            {"inertial_number_bound", s.inertial_number}};
  for (const RungResult& r : results) summary["ladder"].push_back(rung_json(r));

  if (o.jamming) {
    std::vector<double> p, z, phi;
    for (const RungResult& r : results) {
      p.push_back(r.state.pressure);
      z.push_back(r.state.z);
      phi.push_back(r.state.phi);
    }
    const JammingPoint jp = extrapolate_jamming_point(p, z, phi);
    io::Packing<D> lowest = io::read_packing<D>(o.rung_path(0));
    lowest.metadata.numbers["z_c"] = jp.z.intercept;
    lowest.metadata.numbers["z_c_error"] = jp.z.intercept_error;
    lowest.metadata.numbers["phi_c"] = jp.phi.intercept;
    lowest.metadata.numbers["phi_c_error"] = jp.phi.intercept_error;
    lowest.metadata.series["ladder_pressure"] = p;
    lowest.metadata.series["ladder_z"] = z;
    lowest.metadata.series["ladder_phi"] = phi;
    std::vector<double> z_all, rattlers;
    for (const RungResult& r : results) {
      z_all.push_back(r.state.z_all);
      rattlers.push_back(r.state.rattler_fraction);
    }
    lowest.metadata.series["ladder_z_all"] = z_all;
    lowest.metadata.series["ladder_rattler_fraction"] = rattlers;
    io::write_packing<D>(o.output, lowest);
    if (!o.keep_ladder)
      for (std::size_t k = 0; k < results.size(); ++k) std::filesystem::remove(o.rung_path(k));
    summary["z_c"] = jp.z.intercept;
    summary["z_c_error"] = jp.z.intercept_error;
    summary["phi_c"] = jp.phi.intercept;
    summary["phi_c_error"] = jp.phi.intercept_error;
  } else {
    add_rung_metadata(md, results.back(), true);
    io::write_packing<D>(o.output, packing_of(protocol->engine(), md));
  }
  std::filesystem::remove(checkpoint_path);

  if (o.json) {
    print_json(summary);
    return;
  }
  std::cout << fmt::format("granjam pack: {}D, {} grains, mu = {}, phi_init {:.4g}, seed {}\n", D, o.n, o.mu,
                           o.phi_init.value_or(default_phi_init(D)), o.seed);
  std::cout << fmt::format("  {:>12} {:>9} {:>8} {:>8} {:>9} {:>9} {:>9} {:>10}\n", "pressure", "phi", "z", "z_all",
                           "rattlers", "F resid", "KE/U", "steps");
  for (const RungResult& r : results)
    std::cout << fmt::format("  {:>12.4g} {:>9.5f} {:>8.4f} {:>8.4f} {:>9.4f} {:>9.2g} {:>9.2g} {:>10}\n",
                             r.state.pressure, r.state.phi, r.state.z, r.state.z_all, r.state.rattler_fraction,
                             r.state.force_residual, r.state.kinetic_ratio, r.steps);
  if (o.jamming)
    std::cout << fmt::format("  jamming point: z_c = {:.4f} +- {:.4f}, phi_c = {:.5f} +- {:.5f}\n",
                             summary["z_c"].get<double>(), summary["z_c_error"].get<double>(),
                             summary["phi_c"].get<double>(), summary["phi_c_error"].get<double>());
  std::cout << fmt::format("  wrote '{}' ({:.1f} s wall)\n", o.output, report.elapsed());
}

}  // namespace

void register_pack(CLI::App& app) {
  auto o = std::make_shared<PackOptions>();
  auto* cmd = app.add_subcommand("pack", "Prepare a jammed packing: gas, compression with friction, static relaxation");
  o->material.add_to(*cmd);
  cmd->add_option("--dim", o->dim, "dimension, 2 or 3")->capture_default_str();
  cmd->add_option("--n", o->n, "number of grains")->capture_default_str();
  cmd->add_option("--radius", o->sizes.radius, "grain radius R (the smaller one if bidisperse) [m]")->capture_default_str();
  cmd->add_option("--size-ratio", o->sizes.size_ratio, "bidisperse 50:50 packing: radius ratio of large to small grains");
  cmd->add_option("--polydispersity", o->sizes.polydispersity, "radii uniform in [R(1-w), R(1+w)]");
  add_friction_option(*cmd, o->mu, "friction coefficient during compression (default 0.3)");
  cmd->add_option("--restitution", o->restitution, "coefficient of restitution e, in (0, 1]")->capture_default_str();
  cmd->add_option("--damping-coefficient", o->damping_coefficient,
                  "Tsuji damping coefficient alpha instead of --restitution (to match another code)");
  cmd->add_option("--skin", o->skin, "Verlet skin [m] (default 0.2 R_max)");
  cmd->add_option("--phi-init", o->phi_init, "volume fraction of the frictionless gas (default 0.55 in 3D, 0.75 in 2D)");
  cmd->add_option("--seed", o->seed, "random seed")->capture_default_str();
  cmd->add_option("--pressure", o->pressure, "target pressure [Pa; N/m in 2D]");
  cmd->add_flag("--jamming", o->jamming, "climb a ladder of pressures and extrapolate the jamming point");
  cmd->add_option("--ladder", o->ladder, "pressures of the --jamming ladder, increasing (default (3e-7, 1e-6, 3e-6, 1e-5) E*)")
      ->delimiter(',');
  cmd->add_option("--inertial-number", o->inertial_number, "bound on the inertial number at the target pressure")
      ->capture_default_str();
  cmd->add_option("--controller-gain", o->gain, "gain of the pressure controller")->capture_default_str();
  cmd->add_option("--controller-floor", o->floor,
                  "smallest compression rate outside the dead band, over its bound")
      ->capture_default_str();
  cmd->add_option("--background-damping", o->background_damping,
                  "background damping rate [1/s] (default sqrt(p_t/rho)/d)");
  cmd->add_option("--force-tolerance", o->criteria.force_tolerance, "largest net force on a non-rattler / <F_n>")
      ->capture_default_str();
  cmd->add_option("--torque-tolerance", o->criteria.torque_tolerance, "largest net torque / (<F_n><R>)")
      ->capture_default_str();
  cmd->add_option("--kinetic-tolerance", o->criteria.kinetic_tolerance,
                  "kinetic energy per non-rattler / elastic energy per grain")
      ->capture_default_str();
  cmd->add_option("--pressure-tolerance", o->criteria.pressure_tolerance, "relative pressure error")
      ->capture_default_str();
  cmd->add_option("--force-threshold", o->criteria.force_bearing_threshold,
                  "force-bearing contacts: F_n > eps <F_n>")
      ->capture_default_str();
  cmd->add_option("--rattler-min-contacts", o->rattler_min_contacts,
                  "rattler rule m (default d+1 frictionless, 2 frictional)");
  cmd->add_option("--control-interval", o->control_interval, "steps between controller updates")->capture_default_str();
  cmd->add_option("--check-interval", o->check_interval, "steps between checks of the static criteria")
      ->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "cap on the steps after the gas")->capture_default_str();
  add_threads_option(*cmd, o->threads);
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->add_option("-o,--output", o->output, "packing file to write (HDF5, docs/file-format.md)")->required();
  cmd->add_option("--checkpoint", o->checkpoint, "checkpoint file (default OUTPUT.checkpoint)");
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "seconds of wall time between checkpoints")
      ->capture_default_str();
  cmd->add_flag("--resume", o->resume, "continue from the checkpoint (same options as the killed run)");
  cmd->add_flag("--keep-ladder", o->keep_ladder, "keep every static packing of the --jamming ladder (OUTPUT.rungK.h5)");
  cmd->add_flag("--check", o->check, "check every option and exit: nothing is computed or written");
  cmd->callback([o] {
    apply_threads(o->threads);
    with_dimension(o->dim, [&](auto d) { run<d()>(*o); });
  });
}

}  // namespace granjam::cli
