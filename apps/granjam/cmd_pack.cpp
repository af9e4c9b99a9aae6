// granjam pack: one jammed packing by the paper's protocol (docs/protocol.md): a frictionless
// gas at --phi-init, compressed with friction to --pressure (or up a ladder of pressures with
// --jamming, extrapolating the jamming point) and relaxed to static equilibrium; progress on
// stderr, checkpoints that --resume continues with the same bits, the packing as HDF5. The run
// itself (validation, gas, protocol loop, metadata) is protocol/pack_run, shared with the Python
// module's granjam.pack().
#include <algorithm>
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
#include "stop_signals.hpp"
#include "granjam/io/atomic_file.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/material/validate.hpp"
#include "granjam/protocol/pack_run.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

using Clock = std::chrono::steady_clock;

/// The options of granjam pack: the packing's (protocol/pack_run.hpp) and the command's own.
struct PackCommandOptions {
  MaterialOptions material;
  PackOptions pack;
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
  /// Where a run that reaches --max-steps writes its last state: never --output, which keeps
  /// what it held (a good packing of an earlier run is not lost to an unconverged one).
  std::string unconverged_path() const { return output + ".unconverged.h5"; }
  std::string rung_path(std::size_t k) const { return fmt::format("{}.rung{}.h5", output, k); }
};

/// Every check that can fail before work starts; returns the protocol settings.
PackProtocolSettings validated_settings(PackCommandOptions& o) {
  o.pack.material = o.material.material();
  const PackProtocolSettings s = validated_pack_settings(o.pack);
  require_positive("--checkpoint-every", o.checkpoint_every);
  require_writable_output("--output", o.output);
  require_writable_output("--checkpoint", o.checkpoint_path());
  // The checkpoint is removed once the packing is written: one path for both would lose the packing.
  std::error_code ec;
  const auto same_path = [&](const std::string& a, const std::string& b) {
    return std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec);
  };
  if (same_path(o.output, o.checkpoint_path()))
    throw InputError("--checkpoint", fmt::format("'{}' is also the --output file: give another path", o.checkpoint_path()));
  if (same_path(o.unconverged_path(), o.checkpoint_path()))
    throw InputError("--checkpoint", fmt::format("'{}' is where a run that reaches --max-steps writes its last state: "
                                                 "give another path", o.checkpoint_path()));
  if (o.keep_ladder) {
    if (!o.pack.jamming) throw InputError("--keep-ladder", "keeps the rungs of a --jamming ladder: give --jamming too");
    for (std::size_t k = 0; k < s.pressures.size(); ++k)
      if (same_path(o.rung_path(k), o.checkpoint_path()))
        throw InputError("--checkpoint", fmt::format("'{}' is also a --keep-ladder rung file", o.checkpoint_path()));
  }
  if (o.resume && !std::filesystem::exists(o.checkpoint_path()))
    throw InputError("--resume", fmt::format("no checkpoint at '{}'", o.checkpoint_path()));
  return s;
}

/// A --jamming run resumed past rung 0 ends by reading rung 0's file (its output is the lowest
/// rung), and --keep-ladder keeps every rung's: each must be readable now, before any work, not
/// only once the remaining rungs are computed (a missing rung0.h5 failed then with "cannot open").
template <int D>
void require_rung_files(const PackCommandOptions& o, std::size_t rungs_reached) {
  const std::size_t needed = o.keep_ladder ? rungs_reached : std::min<std::size_t>(rungs_reached, 1);
  for (std::size_t k = 0; k < needed; ++k) {
    std::string problem;
    try {
      const io::Packing<D> rung = io::read_packing<D>(o.rung_path(k));
      if (static_cast<long long>(rung.particles.size()) != o.pack.n)
        problem = fmt::format("it holds {} grains, not {}", rung.particles.size(), o.pack.n);
    } catch (const std::exception& e) {
      problem = e.what();
    }
    if (!problem.empty())
      throw InputError("--resume", fmt::format("the checkpoint is past rung {}, and its packing '{}' ({}) cannot be read: "
                                               "{}; rerun without --resume{}",
                                               k, o.rung_path(k), k == 0 ? "the output is the lowest rung" : "kept by --keep-ladder",
                                               problem, k == 0 ? "" : ", or resume without --keep-ladder"));
  }
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("--resume", fmt::format("cannot read '{}'", path));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A stage as the progress line and the checkpoint report name it.
const char* stage_name(PackStage stage) {
  if (stage == PackStage::done) return "done";
  return stage == PackStage::compression ? "compression" : "relaxation";
}

/// Progress on stderr every few seconds, with an estimate of the time left in the stage.
class ProgressReporter {
 public:
  explicit ProgressReporter(const PackCommandOptions& o) : o_(o), meter_(2.0) {}

  template <int D>
  void maybe_report(const PackProtocol<D>& p, std::size_t rungs) {
    if (o_.quiet) return;
    const std::optional<PackProgressLine> line = meter_.poll(p, rungs);
    if (!line) return;
    const PackProgress& g = line->at;
    std::string eta = "unknown";
    if (line->eta_seconds)
      eta = fmt::format("{:.0f} s", *line->eta_seconds);
    else if (g.stage == PackStage::relaxation)
      eta = "relaxing";
    std::cerr << fmt::format(
        "pack: rung {}/{} (target {:.4g} {}) {}: p {:.4g}, phi {:.5f}, z_all {:.3f}, KE/U {:.2g}, step {}, dt {:.3g} s, "
        "{:.0f} steps/s, elapsed {:.0f} s, ETA {}\n",
        g.rung + 1, rungs, g.target_pressure, o_.pack.pressure_unit(),
        stage_name(g.stage), g.pressure, g.phi, g.z_all, g.kinetic_ratio,
        g.steps, g.time_step, line->steps_per_second, line->elapsed, eta);
  }
  void say(const std::string& line) const {
    if (!o_.quiet) std::cerr << "pack: " << line << '\n';
  }
  /// Wall-clock seconds of the whole run: this process's, plus the earlier legs' of a resumed run.
  double elapsed() const { return meter_.elapsed(); }
  double elapsed_this_process() const { return meter_.elapsed_this_process(); }
  void resumed(double earlier_seconds, std::uint64_t steps) { meter_.resumed(earlier_seconds, steps); }

 private:
  const PackCommandOptions& o_;
  PackProgressMeter meter_;
};

nlohmann::json rung_json(const RungResult& r, const RungStepAccount& a) {
  const StaticState& s = r.state;
  return {{"target_pressure", r.target_pressure}, {"pressure", s.pressure},
          {"phi", s.phi},                         {"z", s.z},
          {"z_all", s.z_all},                     {"rattler_fraction", s.rattler_fraction},
          {"force_residual", s.force_residual},   {"torque_residual", s.torque_residual},
          {"kinetic_ratio", s.kinetic_ratio},     {"pressure_error", s.pressure_error},
          {"contacts", s.contacts},               {"sliding_contacts", s.sliding},
          {"steps", r.steps},                     {"inertial_number_max", r.max_inertial_number},
          {"steps_compressing", a.compressing},   {"steps_at_rest", a.at_rest},
          {"recompressions", a.recompressions},   {"step_account_complete", a.complete}};
}

/// The protocol resumed from --checkpoint; a refusal names the file.
template <int D>
PackProtocol<D> resume_from_checkpoint(const PackCommandOptions& o, const PackProtocolSettings& s) {
  const std::string path = o.checkpoint_path();
  const std::string bytes = read_whole_file(path);
  try {
    return PackProtocol<D>::resume(s, bytes);
  } catch (const InputError& e) {
    throw InputError(e.parameter(), fmt::format("'{}': {}", path, e.what()));
  }
}

/// Where a checkpoint stands (pack --check --resume): the state it resumes from, as the progress
/// line gives it, and the wall time so far; JSON with --json.
template <int D>
void report_checkpoint(const PackCommandOptions& o, const PackProtocol<D>& p, std::size_t rungs) {
  const PackProgress g = p.progress();
  const RungStepAccount& a = p.rung_account();
  const std::string account =
      a.compressing + a.at_rest == 0 && !a.complete
          ? std::string("no step account (a checkpoint of format 4 or older)")
          : fmt::format("this rung{}: {} steps compressing, {} at rest, {} recompression(s)",
                        a.complete ? "" : " since a resume from an older checkpoint", a.compressing, a.at_rest,
                        a.recompressions);
  const char* stage = stage_name(g.stage);
  if (o.json) {
    print_json({{"checkpoint", o.checkpoint_path()}, {"resumable", true}, {"stage", stage}, {"rung", g.rung + 1},
                {"rungs", rungs}, {"rungs_done", p.results().size()}, {"target_pressure", g.target_pressure},
                {"pressure", g.pressure}, {"phi", g.phi}, {"z_all", g.z_all}, {"kinetic_ratio", g.kinetic_ratio},
                {"steps", g.steps}, {"time_step", g.time_step}, {"wall_seconds", p.wall_seconds_before_resume()},
                {"rung_steps_compressing", a.compressing}, {"rung_steps_at_rest", a.at_rest},
                {"rung_recompressions", a.recompressions}, {"rung_step_account_complete", a.complete}});
    return;
  }
  std::cout << fmt::format("'{}' resumes with these options: rung {}/{} (target {:.4g} {}) {}, {} rung(s) done: p "
                           "{:.4g}, phi {:.5f}, z_all {:.3f}, KE/U {:.2g}, step {}, dt {:.3g} s, {:.0f} s of wall time "
                           "so far; {}\n",
                           o.checkpoint_path(), g.rung + 1, rungs, g.target_pressure, o.pack.pressure_unit(), stage,
                           p.results().size(), g.pressure, g.phi, g.z_all, g.kinetic_ratio, g.steps, g.time_step,
                           p.wall_seconds_before_resume(), account);
}

template <int D>
void run(PackCommandOptions& o) {
  const PackProtocolSettings s = validated_settings(o);
  if (o.check) {  // --check: every option is valid, nothing more; with --resume the checkpoint too
    if (o.resume) {
      const PackProtocol<D> p = resume_from_checkpoint<D>(o, s);
      if (o.pack.jamming) require_rung_files<D>(o, p.results().size());
      report_checkpoint(o, p, s.pressures.size());
    }
    return;
  }
  const PackOptions& po = o.pack;
  StopSignalScope stop_signals;  // SIGTERM, SIGINT: a checkpoint after this interval, then exit
  ProgressReporter report(o);
  const std::string checkpoint_path = o.checkpoint_path();
  const auto say = [&](const std::string& line) { report.say(line); };

  std::unique_ptr<PackProtocol<D>> protocol;
  if (o.resume) {
    protocol = std::make_unique<PackProtocol<D>>(resume_from_checkpoint<D>(o, s));
    if (po.jamming) require_rung_files<D>(o, protocol->results().size());
    report.resumed(protocol->wall_seconds_before_resume(), protocol->steps());
    report.say(fmt::format("resumed from '{}' at step {} ({:.0f} s of wall time before)", checkpoint_path,
                           protocol->steps(), protocol->wall_seconds_before_resume()));
  } else {
    protocol = start_pack<D>(po, s, say);
  }

  auto last_checkpoint = Clock::now();
  const std::size_t rungs = s.pressures.size();
  PackHooks<D> hooks;
  hooks.say = say;
  const auto write_checkpoint = [&](const PackProtocol<D>& p) {
    const std::string bytes = p.checkpoint(report.elapsed());
    io::write_file_atomically(checkpoint_path, [&](std::ostream& out) { out.write(bytes.data(), bytes.size()); });
    last_checkpoint = Clock::now();
  };
  hooks.after_interval = [&](const PackProtocol<D>& p) {
    report.maybe_report(p, rungs);
    if (!p.finished())
      if (const int signal = stop_signals.take()) {
        write_checkpoint(p);
        throw StoppedBySignal(signal, fmt::format("stopped by {} at step {}: the state is in the checkpoint '{}', and "
                                                  "nothing was written to '{}'; the same command with --resume goes "
                                                  "on from it, with the bits of a run never stopped",
                                                  signal_name(signal), p.steps(), checkpoint_path, o.output));
      }
    if (Clock::now() - last_checkpoint > std::chrono::duration<double>(o.checkpoint_every) && !p.finished())
      write_checkpoint(p);
  };
  hooks.rung_reached = [&](std::size_t k, const io::Packing<D>& rung) { io::write_packing<D>(o.rung_path(k), rung); };
  hooks.load_lowest_rung = [&] { return io::read_packing<D>(o.rung_path(0)); };
  const PackResult<D> result = run_pack(*protocol, po, s, hooks);
  if (!result.converged) {
    // Nothing lost, nothing half done: --output keeps what it held; the last state goes beside it,
    // and a checkpoint at the step cap lets --resume with a larger --max-steps go on from there.
    io::write_packing<D>(o.unconverged_path(), result.packing);
    write_checkpoint(*protocol);
    throw NotConvergedError(
        fmt::format("{}; nothing was written to '{}': the last state is in '{}' (static_reached = 0), and '{}' "
                    "goes on from it with --resume and a larger --max-steps{}",
                    result.failure, o.output, o.unconverged_path(), checkpoint_path,
                    po.jamming && !result.ladder.empty() ? fmt::format(" (with the rung files '{}.rungK.h5' beside it)", o.output)
                                                          : std::string()),
        report.elapsed());
  }
  io::write_packing<D>(o.output, result.packing);

  const auto& results = result.ladder;
  nlohmann::json summary = {{"dim", D},
                            {"n", po.n},
                            {"mu", friction_json(po.mu)},
                            {"seed", po.seed},
                            {"phi_init", po.initial_fraction()},
                            {"restitution", s.engine.collision_restitution()},
                            {"damping_coefficient", s.engine.normal_damping_coefficient()},
                            {"protocol", po.jamming ? "jamming" : "pressure"},
                            {"output", o.output},
                            {"steps", result.steps},
                            {"wall_seconds", report.elapsed()},
                            {"wall_seconds_this_process", report.elapsed_this_process()},
                            {"resumed", o.resume},
                            {"rattler_min_contacts", s.criteria.rattler_min_contacts},
                            {"inertial_number_bound", s.inertial_number},
                            {"time_step_fixed", s.time_step ? nlohmann::json(*s.time_step) : nlohmann::json(nullptr)}};
  for (std::size_t k = 0; k < results.size(); ++k) summary["ladder"].push_back(rung_json(results[k], result.step_accounts[k]));

  if (result.jamming_point) {
    if (!o.keep_ladder)
      for (std::size_t k = 0; k < results.size(); ++k) std::filesystem::remove(o.rung_path(k));
    const JammingPoint& jp = *result.jamming_point;
    summary["z_c"] = jp.z.intercept;
    summary["z_c_error"] = jp.z.intercept_error;
    summary["phi_c"] = jp.phi.intercept;
    summary["phi_c_error"] = jp.phi.intercept_error;
  }
  std::filesystem::remove(checkpoint_path);

  if (o.json) {
    print_json(summary);
    return;
  }
  std::cout << fmt::format("granjam pack: {}D, {} grains, mu = {}, phi_init {:.4g}, seed {}\n", D, po.n, po.mu,
                           po.initial_fraction(), po.seed);
  std::cout << fmt::format("  {:>12} {:>9} {:>8} {:>8} {:>9} {:>9} {:>9} {:>10}\n", "pressure", "phi", "z", "z_all",
                           "rattlers", "F resid", "KE/U", "steps");
  for (const RungResult& r : results)
    std::cout << fmt::format("  {:>12.4g} {:>9.5f} {:>8.4f} {:>8.4f} {:>9.4f} {:>9.2g} {:>9.2g} {:>10}\n",
                             r.state.pressure, r.state.phi, r.state.z, r.state.z_all, r.state.rattler_fraction,
                             r.state.force_residual, r.state.kinetic_ratio, r.steps);
  if (po.jamming)
    std::cout << fmt::format("  jamming point: z_c = {:.4f} +- {:.4f}, phi_c = {:.5f} +- {:.5f}\n",
                             summary["z_c"].get<double>(), summary["z_c_error"].get<double>(),
                             summary["phi_c"].get<double>(), summary["phi_c_error"].get<double>());
  std::cout << fmt::format("  wrote '{}' ({:.1f} s wall)\n", o.output, report.elapsed());
}

}  // namespace

void register_pack(CLI::App& app) {
  auto o = std::make_shared<PackCommandOptions>();
  auto* cmd = app.add_subcommand("pack", "Prepare a jammed packing: gas, compression with friction, static relaxation");
  o->material.add_to(*cmd);
  cmd->add_option("--dim", o->pack.dim, "dimension, 2 or 3")->capture_default_str();
  cmd->add_option("--n", o->pack.n, "number of grains")->capture_default_str();
  cmd->add_option("--radius", o->pack.sizes.radius, "grain radius R (the smaller one if bidisperse) [m]")->capture_default_str();
  cmd->add_option("--size-ratio", o->pack.sizes.size_ratio, "bidisperse 50:50 packing: radius ratio of large to small grains");
  cmd->add_option("--polydispersity", o->pack.sizes.polydispersity, "radii uniform in [R(1-w), R(1+w)]");
  add_friction_option(*cmd, o->pack.mu, "friction coefficient during compression (default 0.3)");
  auto* restitution =
      cmd->add_option("--restitution", o->pack.restitution, "coefficient of restitution e, in (0, 1]")->capture_default_str();
  cmd->add_option("--damping-coefficient", o->pack.damping_coefficient,
                  "Tsuji damping coefficient alpha instead of --restitution (to match another code)")
      ->excludes(restitution);
  cmd->add_option("--skin", o->pack.skin, "Verlet skin [m] (default 0.2 R_max)");
  cmd->add_option("--phi-init", o->pack.phi_init, "volume fraction of the frictionless gas (default 0.55 in 3D, 0.75 in 2D)");
  cmd->add_option("--seed", o->pack.seed, "random seed")->check(whole_number())->capture_default_str();
  cmd->add_option("--pressure", o->pack.pressure, "target pressure [Pa; N/m in 2D]");
  cmd->add_flag("--jamming", o->pack.jamming, "climb a ladder of pressures and extrapolate the jamming point");
  cmd->add_option("--ladder", o->pack.ladder, "pressures of the --jamming ladder, increasing [Pa; N/m in 2D] (default (3e-7, 1e-6, 3e-6, 1e-5) E*, times 2R in 2D)")
      ->delimiter(',');
  cmd->add_option("--inertial-number", o->pack.inertial_number, "bound on the inertial number at the target pressure")
      ->capture_default_str();
  cmd->add_option("--controller-gain", o->pack.gain, "gain of the pressure controller")->capture_default_str();
  cmd->add_option("--controller-floor", o->pack.floor,
                  "smallest compression rate outside the dead band, over its bound")
      ->capture_default_str();
  cmd->add_option("--background-damping", o->pack.background_damping,
                  "background damping rate [1/s] (default sqrt(p_t/rho)/d)");
  cmd->add_option("--relaxation", o->pack.relaxation,
                  "rest phase at fixed volume: auto (fire at mu = 0, else damped), fire or damped")
      ->capture_default_str();
  cmd->add_option("--force-tolerance", o->pack.criteria.force_tolerance, "largest net force on a non-rattler / <F_n>")
      ->capture_default_str();
  cmd->add_option("--torque-tolerance", o->pack.criteria.torque_tolerance, "largest net torque / (<F_n><R>)")
      ->capture_default_str();
  cmd->add_option("--kinetic-tolerance", o->pack.criteria.kinetic_tolerance,
                  "kinetic energy per non-rattler / elastic energy per grain")
      ->capture_default_str();
  cmd->add_option("--pressure-tolerance", o->pack.criteria.pressure_tolerance, "relative pressure error")
      ->capture_default_str();
  cmd->add_option("--force-threshold", o->pack.criteria.force_bearing_threshold,
                  "force-bearing contacts: F_n > eps <F_n>")
      ->capture_default_str();
  cmd->add_option("--rattler-min-contacts", o->pack.rattler_min_contacts,
                  "rattler rule m (default d+1 frictionless, 2 frictional)");
  cmd->add_option("--control-interval", o->pack.control_interval, "steps between controller updates")->check(whole_number())->capture_default_str();
  cmd->add_option("--check-interval", o->pack.check_interval, "steps between checks of the static criteria")
      ->check(whole_number())->capture_default_str();
  cmd->add_option("--max-steps", o->pack.max_steps, "cap on the steps after the gas")->check(whole_number())->capture_default_str();
  cmd->add_option("--time-step", o->pack.time_step,
                  "fixed time step [s] instead of the advisor's (e.g. another code's); stops if a contact oscillation "
                  "gets fewer than 10 steps");
  add_threads_option(*cmd, o->threads);
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->add_option("-o,--output", o->output, "packing file to write (HDF5, docs/file-format.md)")->required();
  cmd->add_option("--checkpoint", o->checkpoint, "checkpoint file (default OUTPUT.checkpoint)");
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "seconds of wall time between checkpoints")
      ->capture_default_str();
  cmd->add_flag("--resume", o->resume, "continue from the checkpoint (same options as the killed run)");
  cmd->add_flag("--keep-ladder", o->keep_ladder, "keep every static packing of the --jamming ladder (OUTPUT.rungK.h5)");
  cmd->add_flag("--check", o->check, "check every option and exit, nothing computed or written; with --resume, the checkpoint too (its digest, settings and rung files), and print where it stands");
  cmd->callback([o] {
    apply_threads(o->threads);
    with_dimension(o->pack.dim, [&](auto d) { run<d()>(*o); });
  });
}

}  // namespace granjam::cli
