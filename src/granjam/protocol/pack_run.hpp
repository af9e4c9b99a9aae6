// One run of granjam pack from validated options to the packing it writes, shared by the CLI
// (apps/granjam/cmd_pack.cpp) and the Python module (granjam.pack): the options and their
// validation, the gas, the protocol loop with its hooks (progress, checkpoints, the rungs of the
// jamming ladder), the extrapolated jamming point, and the packing's metadata (docs/protocol.md,
// docs/file-format.md). Files, checkpoints and printing stay with the callers.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granjam/io/packing_file.hpp"
#include "granjam/material/material.hpp"
#include "granjam/protocol/jamming_extrapolation.hpp"
#include "granjam/protocol/pack_protocol.hpp"
#include "granjam/protocol/log_trend_eta.hpp"
#include "granjam/setup/grain_sizes.hpp"

namespace granjam {

/// The options of granjam pack that shape the packing (not the files, not the output format).
struct PackOptions {
  Material material;  ///< validated where it was read (the CLI's --youngs-modulus, --poisson, ...)
  int dim = 3;
  long long n = 10000;
  GrainSizes sizes;
  double mu = 0.3;
  double restitution = 0.5;
  std::optional<double> damping_coefficient;
  std::optional<double> skin;
  std::optional<double> phi_init;  ///< default: default_phi_init(dim)
  std::uint64_t seed = 1;
  std::optional<double> pressure;
  bool jamming = false;
  std::vector<double> ladder;      ///< empty: the default ladder (kDefaultJammingLadder E*)
  double inertial_number = 1e-4;
  double gain = 1.0;
  double floor = 0.1;
  std::optional<double> background_damping;
  /// "auto" (FIRE at mu = 0, damped otherwise), "fire" or "damped" (docs/protocol.md, "Relaxation").
  std::string relaxation = "auto";
  StaticCriteria criteria;
  std::optional<int> rattler_min_contacts;
  std::uint64_t control_interval = 50;
  std::uint64_t check_interval = 1000;
  std::uint64_t max_steps = 200000000;
  std::optional<double> time_step;  ///< fixed dt [s] instead of the advisor's (--time-step)

  double initial_fraction() const;
  /// "Pa" in 3D, "N/m" in 2D.
  const char* pressure_unit() const { return dim == 3 ? "Pa" : "N/m"; }
};

/// Default ladder of --jamming in units of E* (3D) or E* d (2D): p_t / E* = 3e-7 ... 1e-5.
inline const std::vector<double> kDefaultJammingLadder = {3e-7, 1e-6, 3e-6, 1e-5};

double default_phi_init(int dim);
double max_phi_init(int dim);

/// z phi of the loosest frictional packings the bound below assumes: z = D + 1 (isostatic with
/// friction) at phi = 0.55 in 3D (4 x 0.55) and 0.75 in 2D (3 x 0.75), rounded down.
inline constexpr double kLoosestContactsTimesFraction = 2.2;
/// The target pressures' mean Hertz overlap may be at most this fraction of the engine's blow-up
/// overlap (EngineSettings::max_overlap_fraction): the largest overlaps of a packing are about
/// twice the mean (docs/protocol.md, "Pressure bound").
inline constexpr double kMeanOverlapShareOfBlowUp = 0.5;

/// The mean Hertz overlap over R of equal grains at reduced pressure p_hat = p / E* (3D) or
/// p / (E* d) (2D) (docs/protocol.md, "Pressure bound"): from Love-Weber, p = z phi <F_n> / (pi d^2)
/// in 3D and z phi <F_n> / (pi d) in 2D, and Hertz, F = 4/3 E* sqrt(R/2) delta^(3/2),
///   delta / R = (3 sqrt(2) pi p_hat / (z phi))^(2/3),  at z phi = kLoosestContactsTimesFraction.
double mean_hertz_overlap(double reduced_pressure);
/// The scale of the reduced pressure: E* in 3D, E* d in 2D with d the smallest diameter [Pa; N/m].
double pressure_scale(const PackOptions& o);
/// The largest target pressure the options admit [Pa; N/m in 2D]: mean_hertz_overlap at
/// kMeanOverlapShareOfBlowUp of `blow_up_overlap`.
double max_target_pressure(const PackOptions& o, double blow_up_overlap);

/// Every check of the options that can fail before work starts (files aside); throws InputError
/// naming the option as the CLI spells it ("--phi-init"). Returns the protocol settings.
PackProtocolSettings validated_pack_settings(const PackOptions& o);

/// Root attributes common to every packing granjam pack writes.
io::PackingMetadata pack_metadata(const PackOptions& o, const PackProtocolSettings& s);
/// Attributes of one static packing of the ladder (reached = 0: the state at the step cap), with
/// where its steps went (steps_compressing, steps_at_rest, recompressions, step_account_complete).
void add_rung_metadata(io::PackingMetadata& md, const RungResult& r, const RungStepAccount& account, bool reached);

/// The engine's state as a packing (grains in the engine's order; writing sorts them by id).
template <int D>
io::Packing<D> packing_of(const Engine<D>& e, io::PackingMetadata md);
/// The packing as its file holds it and read_packing returns it: grains sorted by id, forces
/// and torques zero (nothing else changes: the file stores every number exactly).
template <int D>
io::Packing<D> in_file_order(io::Packing<D> p);

/// The numbers of one progress line of granjam pack, with an estimate of the time left.
struct PackProgressLine {
  PackProgress at;
  std::size_t rungs = 0;
  double steps_per_second = 0.0;
  double elapsed = 0.0;                ///< wall seconds of the run: earlier legs plus this process's
  /// Seconds left in the stage (LogTrendEta over the stage's lines): in compression ln p
  /// extrapolated to the target, in relaxation ln(KE/U) to the kinetic tolerance; nothing when
  /// the trend does not extrapolate.
  std::optional<double> eta_seconds;
};

/// Produces a progress line at most every `interval` seconds of wall time.
class PackProgressMeter {
 public:
  using Clock = std::chrono::steady_clock;
  explicit PackProgressMeter(double interval_seconds = 2.0);
  /// A line when the interval has passed since the last one (or since the start), else nothing.
  template <int D>
  std::optional<PackProgressLine> poll(const PackProtocol<D>& p, std::size_t rungs);
  /// A resumed run: its earlier legs took `earlier_seconds` of wall time and it goes on from
  /// step `steps` (the first line's steps/s counts only the steps of this process).
  void resumed(double earlier_seconds, std::uint64_t steps);
  /// Wall seconds of the whole run: the earlier legs' plus this process's.
  double elapsed() const;
  double elapsed_this_process() const;

 private:
  Clock::duration interval_;
  Clock::time_point start_, last_;
  double earlier_seconds_ = 0.0;
  std::uint64_t last_steps_ = 0;
  LogTrendEta stage_eta_;
  std::size_t eta_rung_ = 0;                   ///< the rung and stage stage_eta_'s samples belong to
  PackStage eta_stage_ = PackStage::compression;
};

/// What a caller does between control intervals. Every hook may be empty; an exception from a
/// hook ends the run (the protocol is left as it was after the interval).
template <int D>
struct PackHooks {
  std::function<void(const std::string&)> say;              ///< one event: the gas, a static rung
  std::function<void(const PackProtocol<D>&)> after_interval;  ///< progress, checkpoints
  /// --jamming: the static packing of rung k (with its rung metadata), as it is reached.
  std::function<void(std::size_t, const io::Packing<D>&)> rung_reached;
  /// --jamming after a resume past rung 0: the packing of rung 0 as rung_reached saw it.
  std::function<io::Packing<D>()> load_lowest_rung;
};

template <int D>
struct PackResult {
  /// The packing to write: the static packing (--pressure), the lowest rung with the jamming
  /// point (--jamming), or, when !converged, the last state with static_reached = 0.
  io::Packing<D> packing;
  bool converged = true;
  std::string failure;  ///< when !converged: what was reached and the option to change
  std::vector<RungResult> ladder;
  std::vector<RungStepAccount> step_accounts;  ///< one per rung of the ladder
  std::optional<JammingPoint> jamming_point;
  std::uint64_t steps = 0;
};

/// The frictionless gas of the options and a protocol that starts from it.
template <int D>
std::unique_ptr<PackProtocol<D>> start_pack(const PackOptions& o, const PackProtocolSettings& s,
                                            const std::function<void(const std::string&)>& say = {});

/// Advances the protocol to its end (or the step cap) and assembles the packing.
template <int D>
PackResult<D> run_pack(PackProtocol<D>& protocol, const PackOptions& o, const PackProtocolSettings& s,
                       const PackHooks<D>& hooks = {});

extern template io::Packing<2> packing_of<2>(const Engine<2>&, io::PackingMetadata);
extern template io::Packing<3> packing_of<3>(const Engine<3>&, io::PackingMetadata);
extern template io::Packing<2> in_file_order<2>(io::Packing<2>);
extern template io::Packing<3> in_file_order<3>(io::Packing<3>);
extern template std::optional<PackProgressLine> PackProgressMeter::poll<2>(const PackProtocol<2>&, std::size_t);
extern template std::optional<PackProgressLine> PackProgressMeter::poll<3>(const PackProtocol<3>&, std::size_t);
extern template std::unique_ptr<PackProtocol<2>> start_pack<2>(const PackOptions&, const PackProtocolSettings&,
                                                               const std::function<void(const std::string&)>&);
extern template std::unique_ptr<PackProtocol<3>> start_pack<3>(const PackOptions&, const PackProtocolSettings&,
                                                               const std::function<void(const std::string&)>&);
extern template PackResult<2> run_pack<2>(PackProtocol<2>&, const PackOptions&, const PackProtocolSettings&,
                                          const PackHooks<2>&);
extern template PackResult<3> run_pack<3>(PackProtocol<3>&, const PackOptions&, const PackProtocolSettings&,
                                          const PackHooks<3>&);

}  // namespace granjam
