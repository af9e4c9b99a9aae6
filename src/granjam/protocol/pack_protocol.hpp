// The packing protocol of granjam pack (docs/protocol.md): a frictionless gas at phi_i,
// compressed with friction by the pressure controller to each target pressure of a ladder
// (one target for --pressure, several for --jamming), relaxed at each to static equilibrium.
// The protocol advances one control interval at a time, so that the caller can report
// progress, write checkpoints and write the packings of the ladder between intervals.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/fire_relaxation.hpp"
#include "granjam/protocol/pack_protocol_stage.hpp"
#include "granjam/protocol/pressure_controller.hpp"
#include "granjam/protocol/static_criteria.hpp"
#include "granjam/setup/random_gas.hpp"

namespace granjam {

/// How the box at rest relaxes to static equilibrium (docs/protocol.md, "Relaxation"): damped
/// dynamics (contact and background damping), or FIRE (the default at mu = 0, on request with
/// friction; dynamics/fire_relaxation.hpp).
enum class RelaxationMethod : std::uint8_t { damped = 0, fire = 1 };

/// Largest --inertial-number: the protocol compresses quasi-statically (I << 1; the default is
/// 1e-4); above about 0.1 a dense flow is no longer quasi-static (GDR MiDi, Eur. Phys. J. E 14,
/// 341 (2004)), and at N = 200 runs at I = 0.1 to 1 had not settled after 5 minutes (those at
/// 1e-3 in seconds). 1e300 had made the time step 0.
inline constexpr double kMaxInertialNumber = 0.1;

struct PackProtocolSettings {
  EngineSettings engine;                ///< material, mu, restitution (time step and damping are set by the protocol)
  std::vector<double> pressures;        ///< the ladder, increasing [Pa; N/m in 2D]
  bool compression_only = false;        ///< --jamming: the box never expands
  double inertial_number = 1e-4;        ///< I_max at the target pressure
  double controller_gain = 1.0;         ///< g of pressure_controller.hpp
  double controller_floor = 0.1;        ///< f of pressure_controller.hpp
  /// gamma_b [1/s]; default sqrt(p_t / rho) / d, the inverse inertial time at the target.
  std::optional<double> background_damping;
  StaticCriteria criteria;
  RelaxationMethod relaxation = RelaxationMethod::damped;
  std::uint64_t control_interval = 50;  ///< steps between controller and time-step updates
  std::uint64_t check_interval = 1000;  ///< steps between checks of the static criteria
  std::uint64_t max_steps = 200000000;  ///< cap on all steps after the gas (not in the fingerprint)
  /// A fixed time step [s] (--time-step) instead of the advisor's, e.g. to match another code's;
  /// the run stops (BlowUpError) if it resolves a contact oscillation in fewer than
  /// kMinStepsPerOscillation steps (dynamics/time_step_advisor.hpp).
  std::optional<double> time_step;
  /// The options that made the gas (--n, --seed, --phi-init, grain sizes; pack_run.cpp), which
  /// the engine state alone does not show: a format-4 checkpoint stores them and resumes only
  /// under the same. Empty where the caller built the gas itself (the tests).
  std::string gas_origin;

  /// Throws InputError naming the option (pressures, tolerances, intervals).
  void validate() const;
  /// Every setting that shapes the run, at full precision, as "key value" fields: a checkpoint
  /// resumes only under identical ones, and a refused resume names the first that differs. The
  /// step budget (max_steps) is left out, so that a run stopped at --max-steps resumes with a
  /// larger one, with the bits of a run given that budget from the start (checkpoints written
  /// before hold it as "max N", which is not compared). Without `with_relaxation`, the
  /// fingerprint of format-1 checkpoints, which predate it.
  std::string fingerprint(bool with_relaxation = true) const;
};

/// One static packing of the ladder.
struct RungResult {
  double target_pressure = 0.0;
  StaticState state;
  std::uint64_t steps = 0;             ///< protocol steps (after the gas) when it was reached
  double simulated_time = 0.0;         ///< [s] after the gas
  double max_inertial_number = 0.0;    ///< largest I at the current pressure while p >= p_t / 2
  double background_damping = 0.0;
};


/// Where a rung's steps went: intervals with the box compressing (edot != 0) and at rest, and
/// how often the protocol went back from rest to compression (jamming_stage_rule.hpp). Counted
/// from the end of the previous rung (the gas, for the first); not part of the dynamics.
struct RungStepAccount {
  std::uint64_t compressing = 0;
  std::uint64_t at_rest = 0;
  std::uint64_t recompressions = 0;
  /// False when the run resumed from a checkpoint of format 4 or older, which did not count:
  /// the numbers then hold only the steps since that resume.
  bool complete = true;
};

/// What a progress report shows.
struct PackProgress {
  PackStage stage = PackStage::compression;
  std::size_t rung = 0;
  double target_pressure = 0.0;
  double pressure = 0.0;
  double phi = 0.0;
  double z_all = 0.0;
  double kinetic_ratio = 0.0;   ///< kinetic energy over elastic energy (all grains)
  double time_step = 0.0;
  double strain_rate = 0.0;
  std::uint64_t steps = 0;
};

template <int D>
class PackProtocol {
 public:
  /// Starts from a gas at rest; `gas_max_overlap` (of frictionless_gas's report, over R_min)
  /// is kept for the output.
  PackProtocol(const PackProtocolSettings& s, const GasState<D>& gas, double gas_max_overlap = 0.0);
  /// Continues a checkpoint written by checkpoint(); throws InputError("--resume") when it was
  /// written under other settings or is not a checkpoint of this dimension.
  static PackProtocol resume(const PackProtocolSettings& s, const std::string& checkpoint_bytes);

  bool finished() const { return stage_ == PackStage::done; }
  /// One control interval; returns true when it completed a rung (then last_result() is new).
  bool advance();
  /// The whole state as bytes (engine, controller, stage, results so far), and `wall_seconds`,
  /// the wall-clock time the run has taken so far (carried for the report, not part of the state).
  std::string checkpoint(double wall_seconds = 0.0) const;
  /// The wall_seconds of the checkpoint this protocol resumed from (0 for a fresh run, or a
  /// checkpoint of format 1 or 2): the earlier legs' time, up to their last checkpoint.
  double wall_seconds_before_resume() const { return wall_seconds_before_; }

  const PackProtocolSettings& settings() const { return settings_; }
  const Engine<D>& engine() const { return engine_; }
  const std::vector<RungResult>& results() const { return results_; }
  const RungResult& last_result() const { return results_.back(); }
  /// One account per finished rung, in the order of results().
  const std::vector<RungStepAccount>& step_accounts() const { return step_accounts_; }
  /// The account of the rung under way.
  const RungStepAccount& rung_account() const { return rung_account_; }
  PackProgress progress() const;
  std::uint64_t steps() const { return steps_; }
  double gas_max_overlap() const { return gas_max_overlap_; }
  bool step_cap_reached() const { return steps_ >= settings_.max_steps; }

 private:
  PackProtocol(const PackProtocolSettings& s, Engine<D> engine);
  void start_rung();
  void update_time_step();
  /// Enters or leaves FIRE's rest phase: background damping off while FIRE runs, the rung's
  /// otherwise.
  void set_fire_active(bool active);
  /// One control interval of steps: velocity Verlet, followed by FIRE's update while it runs.
  void run_interval();
  double current_target() const { return settings_.pressures[rung_]; }

  PackProtocolSettings settings_;
  Engine<D> engine_;
  PressureController controller_;
  PackStage stage_ = PackStage::compression;
  std::size_t rung_ = 0;
  std::uint64_t steps_ = 0;          ///< steps after the gas
  std::uint64_t steps_in_rung_ = 0;
  double time_at_start_ = 0.0;       ///< engine time when the protocol began
  double max_inertial_number_ = 0.0;
  double last_pressure_ = 0.0;
  double gas_max_overlap_ = 0.0;
  double wall_seconds_before_ = 0.0;
  double r_min_ = 0.0, r_max_ = 0.0, mean_diameter_ = 0.0;
  double rung_damping_ = 0.0;        ///< gamma_b of this rung
  double interval_time_step_ = 0.0;  ///< dt of this control interval (the advisor's or --time-step), before FIRE's factor
  /// With --time-step, the largest step FIRE may take in this interval: t_k / kMinStepsPerOscillation
  /// of the interval's stiffest contact (the advisor's dt_a <= t_k / 50 keeps 5 dt_a below it
  /// already); infinite under the advisor, which leaves its steps as they were.
  double fire_step_cap_ = std::numeric_limits<double>::infinity();
  bool fire_active_ = false;
  FireRelaxation fire_;
  std::vector<RungResult> results_;
  std::vector<RungStepAccount> step_accounts_;
  RungStepAccount rung_account_;  ///< of the rung under way
};

extern template class PackProtocol<2>;
extern template class PackProtocol<3>;

}  // namespace granjam
