#include "granjam/protocol/pack_protocol.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>

#include <fmt/format.h>

#include "granjam/dynamics/observables.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/io/binary_stream.hpp"
#include "granjam/io/checksum.hpp"
#include "granjam/material/validate.hpp"
#include "granjam/protocol/jamming_stage_rule.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {
namespace {

// The checkpoint formats, newest first; each older one still resumes.
//   5: the rungs' step accounts (RungStepAccount) after the wall-clock seconds, and a SHA-256 of
//      every byte before it at the end, so that a changed or cut file is refused (format 4 and
//      older resume without that check, and with accounts marked incomplete);
//   4: the gas's origin (PackProtocolSettings::gas_origin) after the fingerprint;
//   3: the wall-clock seconds of the run so far (format 2 resumes with no earlier wall time);
//   2: the relaxation method and FIRE's state (format 1 resumes as damped relaxation state, FIRE
//      starting afresh if --relaxation fire is given).
constexpr int kCheckpointFormat = 5;
constexpr std::string_view kCheckpointMagicStem = "granjam pack checkpoint, format ";
constexpr std::size_t kCheckpointDigestBytes = 32;

std::string checkpoint_magic(int format) { return fmt::format("{}{}", kCheckpointMagicStem, format); }

/// The format of a checkpoint's bytes, from its magic string (a length, then the text), or 0 when
/// they do not begin as a granjam pack checkpoint of a known format.
int checkpoint_format(std::string_view bytes) {
  for (int format = 1; format <= kCheckpointFormat; ++format) {
    const std::string magic = checkpoint_magic(format);
    const std::uint64_t length = magic.size();
    if (bytes.size() >= sizeof(length) + magic.size() && std::memcmp(bytes.data(), &length, sizeof(length)) == 0 &&
        bytes.substr(sizeof(length), magic.size()) == magic)
      return format;
  }
  return 0;
}

/// A rung's step account field by field (no padding bytes in the checkpoint).
void put_step_account(io::BinaryWriter& out, const RungStepAccount& a) {
  out.put(a.compressing);
  out.put(a.at_rest);
  out.put(a.recompressions);
  out.put<std::uint8_t>(a.complete ? 1 : 0);
}

RungStepAccount get_step_account(io::BinaryReader& in) {
  RungStepAccount a;
  in.get(a.compressing);
  in.get(a.at_rest);
  in.get(a.recompressions);
  const auto complete = in.get<std::uint8_t>();
  if (complete > 1) throw std::runtime_error("a step account's flag is neither 0 nor 1");
  a.complete = complete == 1;
  return a;
}

/// The option of each fingerprint field, for the message of a refused resume. "max" (the step
/// budget, --max-steps) was a field before resumes could raise it: checkpoints written then still
/// hold it, and it is not compared.
struct FingerprintField {
  const char* key;
  const char* option;
};
constexpr FingerprintField kFingerprintFields[] = {
    {"E", "--youngs-modulus"}, {"nu", "--poisson"}, {"rho", "--density"}, {"mu", "--mu"}, {"e", "--restitution"},
    {"alpha", "--damping-coefficient"}, {"gt", "the tangential damping factor"}, {"skin", "--skin"},
    {"overlap", "the blow-up overlap"}, {"compression_only", "--jamming"}, {"I", "--inertial-number"},
    {"gain", "--controller-gain"}, {"floor", "--controller-floor"}, {"gamma_b", "--background-damping"},
    {"ftol", "--force-tolerance"}, {"ttol", "--torque-tolerance"}, {"ktol", "--kinetic-tolerance"},
    {"ptol", "--pressure-tolerance"}, {"eps", "--force-threshold"}, {"m", "--rattler-min-contacts"},
    {"control", "--control-interval"}, {"check", "--check-interval"}, {"max", "--max-steps"},
    {"pressures", "--pressure"}, {"dt", "--time-step"}, {"relaxation", "--relaxation"}};
constexpr const char* kBudgetKey = "max";

/// A fingerprint as key -> value ("pressures" holds every target); nothing if a word is neither a
/// known key nor follows one.
std::optional<std::map<std::string, std::string>> fingerprint_fields(const std::string& f) {
  std::map<std::string, std::string> out;
  std::istringstream words(f);
  std::string word, key;
  while (words >> word) {
    const bool is_key = std::any_of(std::begin(kFingerprintFields), std::end(kFingerprintFields),
                                    [&](const FingerprintField& k) { return word == k.key; });
    if (is_key) {
      key = word;
      out[key];
    } else if (key.empty()) {
      return std::nullopt;
    } else {
      std::string& value = out[key];
      if (!value.empty()) value += ' ';
      value += word;
    }
  }
  return out;
}

/// How the settings of a checkpoint's fingerprint differ from these, field by field, in the
/// options' names ("--inertial-number 0.001, not 0.002"); empty when they agree but for the budget.
std::string fingerprint_difference(const std::string& stored, const std::string& current, bool compression_only) {
  const auto a = fingerprint_fields(stored), b = fingerprint_fields(current);
  if (!a || !b) return "other settings";
  // Each number in its shortest round-trip form (0.3, not 0.29999999999999999).
  const auto readable = [](const std::string& value) {
    std::istringstream words(value);
    std::string word, out;
    while (words >> word) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(word, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (!out.empty()) out += ' ';
      out += used == word.size() ? fmt::format("{}", v) : word;
    }
    return out;
  };
  const auto shown = [&](const std::map<std::string, std::string>& m, const std::string& key) -> std::string {
    const auto it = m.find(key);
    if (it == m.end()) return "none";
    return it->second == "-1" ? "the default" : readable(it->second);  // -1: an optional setting left unset
  };
  for (const FingerprintField& k : kFingerprintFields) {
    if (std::string(k.key) == kBudgetKey) continue;  // a budget: a resume may change it
    const std::string was = shown(*a, k.key), now = shown(*b, k.key);
    if (was == now) continue;
    const std::string option = std::string(k.key) == "pressures" && compression_only ? "--ladder" : k.option;
    return fmt::format("{} {}, not {}", option, was, now);
  }
  return "";
}

EngineSettings engine_settings_for(const PackProtocolSettings& s, double first_time_step) {
  EngineSettings e = s.engine;
  e.time_step = first_time_step;
  return e;
}

}  // namespace

void PackProtocolSettings::validate() const {
  granjam::validate(engine_settings_for(*this, 1.0));
  // With --jamming the targets are the ladder's (--ladder, or its default): errors name it.
  const char* option = compression_only ? "--ladder" : "--pressure";
  if (pressures.empty()) throw InputError(option, "needs at least one target pressure");
  for (std::size_t k = 0; k < pressures.size(); ++k) {
    require_positive(option, pressures[k]);
    require_finite(option, pressures[k]);
    if (k > 0 && !(pressures[k] > pressures[k - 1]))
      throw InputError(option, fmt::format("the ladder of target pressures must increase ({:g} after {:g})",
                                           pressures[k], pressures[k - 1]));
  }
  require_positive("--inertial-number", inertial_number);
  if (!(inertial_number <= kMaxInertialNumber))
    throw InputError("--inertial-number",
                     fmt::format("must be at most {} (got {:g}): the compression is quasi-static only for I << 1, "
                                 "and above I ~ 0.1 dense flows turn collisional (GDR MiDi 2004)",
                                 kMaxInertialNumber, inertial_number));
  require_positive("--controller-gain", controller_gain);
  if (!(controller_floor >= 0.0 && controller_floor <= 1.0))
    throw InputError("--controller-floor", fmt::format("must lie in [0, 1] (got {})", controller_floor));
  if (background_damping) require_non_negative("--background-damping", *background_damping);
  require_positive("--force-tolerance", criteria.force_tolerance);
  require_positive("--torque-tolerance", criteria.torque_tolerance);
  require_positive("--kinetic-tolerance", criteria.kinetic_tolerance);
  require_positive("--pressure-tolerance", criteria.pressure_tolerance);
  if (!(criteria.pressure_tolerance < 1.0))
    throw InputError("--pressure-tolerance",
                     fmt::format("must be below 1: a relative error of the pressure (got {})", criteria.pressure_tolerance));
  require_non_negative("--force-threshold", criteria.force_bearing_threshold);
  // A grain in D dimensions touches at most its kissing number of equal grains (12 in 3D, 6 in
  // 2D); a bidisperse or polydisperse packing can give a large grain more, so the bound is loose.
  if (criteria.rattler_min_contacts < 1 || criteria.rattler_min_contacts > 64)
    throw InputError("--rattler-min-contacts",
                     fmt::format("must lie between 1 and 64 (got {})", criteria.rattler_min_contacts));
  if (control_interval < 1) throw InputError("--control-interval", "must be at least 1");
  if (check_interval < control_interval || check_interval % control_interval != 0)
    throw InputError("--check-interval", fmt::format("must be a positive multiple of --control-interval ({}; got {})",
                                                     control_interval, check_interval));
  if (max_steps < 1) throw InputError("--max-steps", "must be at least 1");
  if (time_step) {
    require_positive("--time-step", *time_step);
    require_finite("--time-step", *time_step);
  }
}

std::string PackProtocolSettings::fingerprint(bool with_relaxation) const {
  const Material& m = engine.material;
  std::string f = fmt::format(
      "E {:.17g} nu {:.17g} rho {:.17g} mu {:.17g} e {:.17g} alpha {:.17g} gt {:.17g} skin {:.17g} overlap {:.17g} "
      "compression_only {} I {:.17g} gain {:.17g} floor {:.17g} gamma_b {:.17g} ftol {:.17g} ttol {:.17g} ktol {:.17g} ptol {:.17g} "
      "eps {:.17g} m {} control {} check {} pressures",
      m.youngs_modulus, m.poisson_ratio, m.density, engine.friction, engine.restitution,
      engine.damping_coefficient.value_or(-1.0), engine.tangential_damping_factor.value_or(-1.0),
      engine.skin.value_or(-1.0), engine.max_overlap_fraction, compression_only, inertial_number, controller_gain, controller_floor,
      background_damping.value_or(-1.0), criteria.force_tolerance, criteria.torque_tolerance,
      criteria.kinetic_tolerance, criteria.pressure_tolerance, criteria.force_bearing_threshold,
      criteria.rattler_min_contacts, control_interval, check_interval);
  for (double p : pressures) f += fmt::format(" {:.17g}", p);
  if (time_step) f += fmt::format(" dt {:.17g}", *time_step);  // absent: the fingerprint of older checkpoints
  if (with_relaxation) f += relaxation == RelaxationMethod::fire ? " relaxation fire" : " relaxation damped";
  return f;
}

template <int D>
PackProtocol<D>::PackProtocol(const PackProtocolSettings& s, Engine<D> engine)
    : settings_(s), engine_(std::move(engine)) {
  const auto& r = engine_.particles().radius;
  r_min_ = *std::min_element(r.begin(), r.end());
  r_max_ = *std::max_element(r.begin(), r.end());
  double sum = 0.0;
  for (double x : r) sum += x;
  mean_diameter_ = 2.0 * sum / static_cast<double>(r.size());
  controller_.gain = s.controller_gain;
  controller_.floor = s.controller_floor;
  controller_.allow_expansion = !s.compression_only;
}

template <int D>
PackProtocol<D>::PackProtocol(const PackProtocolSettings& s, const GasState<D>& gas, double gas_max_overlap)
    : PackProtocol(s, Engine<D>(engine_settings_for(s, 1.0), gas.box, gas.particles)) {
  gas_max_overlap_ = gas_max_overlap;
  settings_.validate();
  time_at_start_ = engine_.time();
  start_rung();
  update_time_step();
}

template <int D>
void PackProtocol<D>::start_rung() {
  const double target = current_target();
  const double density = settings_.engine.material.density;
  const double target_stress = bulk_stress<D>(target, mean_diameter_);
  controller_.target = target;
  // Compression only: no dead band until p >= p_t, then the box rests (advance() switches the
  // band with the stage); otherwise half the tolerance on either side.
  controller_.dead_band = settings_.compression_only ? 0.0 : 0.5 * settings_.criteria.pressure_tolerance;
  controller_.max_strain_rate =
      PressureController::strain_rate_bound(settings_.inertial_number, target_stress, density, mean_diameter_);
  // Default damping: the inverse inertial time sqrt(p_t / rho) / d of the target pressure.
  rung_damping_ = settings_.background_damping.value_or(std::sqrt(target_stress / density) / mean_diameter_);
  fire_active_ = false;
  engine_.set_background_damping(rung_damping_);
  stage_ = PackStage::compression;
  steps_in_rung_ = 0;
  max_inertial_number_ = 0.0;
}

template <int D>
void PackProtocol<D>::update_time_step() {
  const Particles<D>& p = engine_.particles();
  double speed2 = 0.0;
  for (const auto& v : p.velocity) speed2 = std::fmax(speed2, dot(v, v));
  double edot = 0.0;
  for (int k = 0; k < D; ++k) edot = std::fmax(edot, std::fabs(engine_.box().strain_rate()[k]));
  const double approach = 2.0 * std::sqrt(speed2) + edot * 2.0 * r_max_;
  const TimeStepAdvice advice = advise_time_step(settings_.engine.material, r_min_, approach, max_overlap(engine_));
  interval_time_step_ = settings_.time_step.value_or(advice.time_step);
  if (settings_.time_step && advice.oscillation_time < kMinStepsPerOscillation * interval_time_step_)
    throw BlowUpError(fmt::format(
        "step {}: --time-step {:.4g} s resolves the stiffest contact's oscillation (t_k = {:.4g} s at the largest "
        "overlap) in {:.1f} steps, fewer than {:.0f}; give a smaller --time-step, or leave it out for the advisor's "
        "dt ({:.4g} s now)",
        steps_, interval_time_step_, advice.oscillation_time, advice.oscillation_time / interval_time_step_,
        kMinStepsPerOscillation, advice.time_step));
  fire_step_cap_ = settings_.time_step ? advice.oscillation_time / kMinStepsPerOscillation
                                       : std::numeric_limits<double>::infinity();
  engine_.set_time_step(interval_time_step_);
}

template <int D>
void PackProtocol<D>::set_fire_active(bool active) {
  if (active == fire_active_) return;
  fire_active_ = active;
  if (active) fire_.restart();
  engine_.set_background_damping(active ? 0.0 : rung_damping_);
}

template <int D>
void PackProtocol<D>::run_interval() {
  if (!fire_active_) {
    engine_.run(settings_.control_interval);
    return;
  }
  for (std::uint64_t k = 0; k < settings_.control_interval; ++k) {
    engine_.set_time_step(std::fmin(fire_.step_factor * interval_time_step_, fire_step_cap_));
    engine_.step();
    fire_.mix(engine_.particles());
  }
}

template <int D>
bool PackProtocol<D>::advance() {
  if (finished()) return false;
  const double target = current_target();
  const double pressure = stress(engine_).contact_pressure();
  last_pressure_ = pressure;
  const double error = controller_.relative_error(pressure);
  const double tolerance = settings_.criteria.pressure_tolerance;
  const PackStage stage_before = stage_;
  if (settings_.compression_only) {
    // Hysteresis with a settling gate (protocol/jamming_stage_rule.hpp). Recompressing on every
    // dip below (1 - tol) p_t made a frictionless packing near jamming chatter: each short burst
    // of compression fed the vibrations that made the next dip.
    stage_ = jamming_stage_after(stage_, error, tolerance, steps_in_rung_ % settings_.check_interval == 0, [&] {
      return settled_for_recompression(kinetic_energy(engine_.particles()).total(), elastic_energy(engine_).total(),
                                       tolerance);
    });
    controller_.dead_band = stage_ == PackStage::relaxation ? 1.0 : 0.0;  // at rest whatever p is
  } else if (std::fabs(error) < tolerance) {
    stage_ = PackStage::relaxation;
  }
  const double edot = controller_.strain_rate(pressure);
  engine_.box().set_isotropic_strain_rate(edot);
  if (stage_before == PackStage::relaxation && stage_ == PackStage::compression) ++rung_account_.recompressions;
  (edot != 0.0 ? rung_account_.compressing : rung_account_.at_rest) += settings_.control_interval;
  // FIRE only in a box at rest: it relaxes the packing at this volume.
  set_fire_active(settings_.relaxation == RelaxationMethod::fire && stage_ == PackStage::relaxation && edot == 0.0);
  if (pressure >= 0.5 * target)
    max_inertial_number_ = std::fmax(
        max_inertial_number_, inertial_number(edot, mean_diameter_, settings_.engine.material.density,
                                              bulk_stress<D>(pressure, mean_diameter_)));
  update_time_step();
  run_interval();
  steps_ += settings_.control_interval;
  steps_in_rung_ += settings_.control_interval;
  // Static only in a box at rest (inside the controller's dead band).
  if (steps_in_rung_ % settings_.check_interval != 0 || stage_ != PackStage::relaxation || edot != 0.0) return false;

  StaticCriteria criteria = settings_.criteria;
  criteria.pressure_at_least = settings_.compression_only;
  const StaticState state = measure_static_state(engine_, criteria, target);
  if (!state.satisfies(criteria)) return false;
  RungResult r;
  r.target_pressure = target;
  r.state = state;
  r.steps = steps_;
  r.simulated_time = engine_.time() - time_at_start_;
  r.max_inertial_number = max_inertial_number_;
  r.background_damping = rung_damping_;
  results_.push_back(r);
  step_accounts_.push_back(rung_account_);
  rung_account_ = RungStepAccount{};
  ++rung_;
  if (rung_ == settings_.pressures.size()) {
    stage_ = PackStage::done;
    engine_.box().set_isotropic_strain_rate(0.0);
  } else {
    start_rung();
  }
  return true;
}

template <int D>
PackProgress PackProtocol<D>::progress() const {
  PackProgress g;
  g.stage = stage_;
  g.rung = rung_;
  g.target_pressure = settings_.pressures[std::min(rung_, settings_.pressures.size() - 1)];
  g.pressure = last_pressure_;
  g.phi = volume_fraction(engine_.particles(), engine_.box());
  g.z_all = 2.0 * static_cast<double>(touching_pairs(engine_)) / static_cast<double>(engine_.particles().size());
  const double elastic = elastic_energy(engine_).total();
  g.kinetic_ratio = elastic > 0.0 ? kinetic_energy(engine_.particles()).total() / elastic : 0.0;
  g.time_step = engine_.time_step();
  g.strain_rate = engine_.box().strain_rate()[0];
  g.steps = steps_;
  return g;
}

template <int D>
std::string PackProtocol<D>::checkpoint(double wall_seconds) const {
  io::BinaryWriter out;
  out.put_string(checkpoint_magic(kCheckpointFormat));
  out.put<std::int32_t>(D);
  out.put_string(settings_.fingerprint());
  out.put_string(settings_.gas_origin);
  engine_.save_state(out);
  out.put(stage_);
  out.put<std::uint64_t>(rung_);
  out.put(steps_);
  out.put(steps_in_rung_);
  out.put(time_at_start_);
  out.put(max_inertial_number_);
  out.put(last_pressure_);
  out.put(gas_max_overlap_);
  out.put_vector(results_);
  out.put(fire_active_);
  fire_.save(out);
  out.put(wall_seconds);
  out.put<std::uint64_t>(step_accounts_.size());
  for (const RungStepAccount& a : step_accounts_) put_step_account(out, a);
  put_step_account(out, rung_account_);
  io::Sha256 digest;
  digest.update(out.bytes());
  const std::array<std::uint8_t, kCheckpointDigestBytes> sum = digest.digest();
  return out.bytes() + std::string(reinterpret_cast<const char*>(sum.data()), sum.size());
}

template <int D>
PackProtocol<D> PackProtocol<D>::resume(const PackProtocolSettings& s, const std::string& bytes) {
  s.validate();
  try {
    const int format = checkpoint_format(bytes);
    if (format == 0) throw InputError("--resume", "not a granjam pack checkpoint (it does not begin as one)");
    std::string_view body = bytes;
    if (format >= 5) {
      if (bytes.size() < kCheckpointDigestBytes) throw std::runtime_error("truncated data");
      body = body.substr(0, bytes.size() - kCheckpointDigestBytes);
      io::Sha256 digest;
      digest.update(body);
      const std::array<std::uint8_t, kCheckpointDigestBytes> sum = digest.digest();
      if (std::memcmp(sum.data(), bytes.data() + body.size(), sum.size()) != 0)
        throw std::runtime_error("its SHA-256 does not match its contents (the file was changed or cut short)");
    }
    const bool format1 = format == 1;
    const bool format2 = format == 2;
    const bool format3 = format == 3;
    io::BinaryReader in(body);
    (void)in.get_string();  // the magic, read above
    const auto dim = in.get<std::int32_t>();
    if (dim != D) throw InputError("--resume", fmt::format("the checkpoint is a {}D packing, not {}D", dim, D));
    const std::string difference = fingerprint_difference(in.get_string(), s.fingerprint(!format1), s.compression_only);
    if (!difference.empty())
      throw InputError("--resume", fmt::format("the checkpoint was written with {}; resume with the same options "
                                               "(--max-steps may change)",
                                               difference));
    // Formats 1-3 did not record the gas's options (--n, --seed, --phi-init, sizes): such a
    // checkpoint resumes as before, on the user's word that they are the same.
    if (!format1 && !format2 && !format3) {
      const std::string origin = in.get_string();
      if (origin != s.gas_origin)
        throw InputError("--resume", fmt::format("the checkpoint's gas was made with {}, not {}; resume with the same "
                                                 "options", origin.empty() ? "other options" : origin,
                                                 s.gas_origin.empty() ? "these" : s.gas_origin));
    }
    PackProtocol<D> p(s, Engine<D>::from_state(engine_settings_for(s, 1.0), in));
    in.get(p.stage_);
    p.rung_ = in.get<std::uint64_t>();
    in.get(p.steps_);
    in.get(p.steps_in_rung_);
    in.get(p.time_at_start_);
    in.get(p.max_inertial_number_);
    in.get(p.last_pressure_);
    in.get(p.gas_max_overlap_);
    in.get_vector(p.results_);
    bool fire_active = false;
    FireRelaxation fire;
    if (!format1) {
      in.get(fire_active);
      fire.load(in);
    }
    if (!format1 && !format2) in.get(p.wall_seconds_before_);
    if (format >= 5) {
      const auto finished_rungs = in.get<std::uint64_t>();
      if (finished_rungs != p.results_.size()) throw std::runtime_error("inconsistent step accounts");
      for (std::uint64_t k = 0; k < finished_rungs; ++k) p.step_accounts_.push_back(get_step_account(in));
      p.rung_account_ = get_step_account(in);
    } else {  // counted only from here on
      p.step_accounts_.assign(p.results_.size(), RungStepAccount{0, 0, 0, false});
      p.rung_account_ = RungStepAccount{0, 0, 0, false};
    }
    if (!in.at_end() || p.rung_ > s.pressures.size() || p.step_accounts_.size() != p.results_.size())
      throw std::runtime_error("trailing or inconsistent data");
    if (!(p.wall_seconds_before_ >= 0.0) || !std::isfinite(p.wall_seconds_before_))
      throw std::runtime_error(fmt::format("wall-clock seconds {} (must be finite and >= 0)", p.wall_seconds_before_));
    if (p.stage_ != PackStage::done) {
      // The controller's target and bound follow from the rung; the engine kept its damping.
      const PackStage stage = p.stage_;
      const std::uint64_t in_rung = p.steps_in_rung_;
      const double max_i = p.max_inertial_number_;
      const double damping = p.engine_.settings().background_damping;
      p.start_rung();
      p.engine_.set_background_damping(damping);
      p.fire_active_ = fire_active;
      p.fire_ = fire;
      p.stage_ = stage;
      p.steps_in_rung_ = in_rung;
      p.max_inertial_number_ = max_i;
    }
    return p;
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError("--resume", fmt::format("the checkpoint is damaged: {}; start the run again without --resume",
                                             e.what()));
  }
}

template class PackProtocol<2>;
template class PackProtocol<3>;

}  // namespace granjam
