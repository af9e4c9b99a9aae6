#include "granjam/protocol/pack_run.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "granjam/analysis/contact_network.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/material/validate.hpp"
#include "granjam/protocol/frictionless_gas.hpp"
#include "granjam/setup/box_capacity.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {

double default_phi_init(int dim) { return dim == 3 ? 0.55 : 0.75; }
double max_phi_init(int dim) { return dim == 3 ? 0.74 : 0.9; }

double PackOptions::initial_fraction() const { return phi_init.value_or(default_phi_init(dim)); }

double mean_hertz_overlap(double reduced_pressure) {
  return std::pow(3.0 * std::sqrt(2.0) * M_PI * reduced_pressure / kLoosestContactsTimesFraction, 2.0 / 3.0);
}

double pressure_scale(const PackOptions& o) {
  const double youngs = effective_moduli(o.material, o.material).youngs;
  return o.dim == 2 ? youngs * 2.0 * o.sizes.radius * (1.0 - o.sizes.polydispersity) : youngs;
}

double max_target_pressure(const PackOptions& o, double blow_up_overlap) {
  // mean_hertz_overlap inverted: p_hat = (delta / R)^(3/2) z phi / (3 sqrt(2) pi).
  const double overlap = kMeanOverlapShareOfBlowUp * blow_up_overlap;
  return std::pow(overlap, 1.5) * kLoosestContactsTimesFraction / (3.0 * std::sqrt(2.0) * M_PI) * pressure_scale(o);
}

namespace {

/// Every target within max_target_pressure: beyond it the contacts would overlap past the
/// engine's blow-up limit (docs/protocol.md, "Pressure bound"), and the run blew up after the gas.
void require_pressures_within_overlap_bound(const PackOptions& o, const PackProtocolSettings& s) {
  const double limit = s.engine.max_overlap_fraction;
  const double p_max = max_target_pressure(o, limit);
  for (double p : s.pressures)
    if (!(p <= p_max))
      throw InputError(o.jamming ? "--ladder" : "--pressure",
                       fmt::format("{:.4g} {} is more than the grains can bear: its mean Hertz overlap would be "
                                   "about {:.3g} R, above {} R, half the blow-up limit {} R (docs/protocol.md, "
                                   "\"Pressure bound\"); the largest target here is {:.4g} {}",
                                   p, o.pressure_unit(), mean_hertz_overlap(p / pressure_scale(o)),
                                   kMeanOverlapShareOfBlowUp * limit, limit, p_max, o.pressure_unit()));
}

/// The box must hold the neighbour list (with --skin) up to the densest state of the run: the
/// box at max_phi_init, and 5 % narrower still for the overlaps of a packing under pressure.
void require_pack_box_holds_neighbour_list(const PackOptions& o) {
  const std::vector<double> radii = grain_radii(static_cast<std::size_t>(o.n), o.sizes, o.seed);
  const double densest = max_phi_init(o.dim) * std::pow(1.05, o.dim);
  if (o.dim == 3)
    require_box_holds_neighbour_list<3>(radii, densest, o.skin);
  else
    require_box_holds_neighbour_list<2>(radii, densest, o.skin);
}

}  // namespace

PackProtocolSettings validated_pack_settings(const PackOptions& o) {
  if (o.dim != 2 && o.dim != 3) throw InputError("--dim", fmt::format("must be 2 or 3 (got {})", o.dim));
  if (o.n < 2) throw InputError("--n", fmt::format("must be at least 2 (got {})", o.n));
  require_grain_count("--n", static_cast<double>(o.n));
  require_friction("--mu", o.mu);
  validate(o.sizes);
  const double phi = o.initial_fraction();
  if (!(phi > 0.0 && phi < max_phi_init(o.dim)))
    throw InputError("--phi-init", fmt::format("must lie in (0, {}) in {}D (got {})", max_phi_init(o.dim), o.dim, phi));
  if (o.pressure && o.jamming) throw InputError("--jamming", "give either --pressure or --jamming, not both");
  if (!o.pressure && !o.jamming) throw InputError("--pressure", "give a target --pressure (Pa; N/m in 2D) or --jamming");
  if (!o.ladder.empty() && !o.jamming) throw InputError("--ladder", "needs --jamming");
  if (o.jamming && o.ladder.size() == 1)
    throw InputError("--ladder", "needs at least two pressures to extrapolate the jamming point");

  const Material& m = o.material;
  PackProtocolSettings s;
  s.engine.material = m;
  s.engine.friction = o.mu;
  s.engine.restitution = o.restitution;
  s.engine.damping_coefficient = o.damping_coefficient;
  s.engine.skin = o.skin;
  s.engine.blow_up_advice = "compress more gently (a lower --inertial-number) or give a smaller --time-step";
  if (o.pressure) {
    require_positive("--pressure", *o.pressure);
    s.pressures = {*o.pressure};
  } else {
    const double scale = effective_moduli(m, m).youngs * (o.dim == 2 ? 2.0 * o.sizes.radius : 1.0);
    if (o.ladder.empty())
      for (double p : kDefaultJammingLadder) s.pressures.push_back(p * scale);
    else
      s.pressures = o.ladder;
    s.compression_only = true;
  }
  s.inertial_number = o.inertial_number;
  s.controller_gain = o.gain;
  s.controller_floor = o.floor;
  s.background_damping = o.background_damping;
  if (o.relaxation == "auto")
    s.relaxation = o.mu == 0.0 ? RelaxationMethod::fire : RelaxationMethod::damped;
  else if (o.relaxation == "fire")
    s.relaxation = RelaxationMethod::fire;
  else if (o.relaxation == "damped")
    s.relaxation = RelaxationMethod::damped;
  else
    throw InputError("--relaxation", fmt::format("must be auto, fire or damped (got '{}')", o.relaxation));
  s.criteria = o.criteria;
  s.criteria.rattler_min_contacts = o.rattler_min_contacts.value_or(analysis::default_rattler_min_contacts(o.dim, o.mu));
  s.control_interval = o.control_interval;
  s.check_interval = o.check_interval;
  s.max_steps = o.max_steps;
  s.time_step = o.time_step;
  s.gas_origin = fmt::format("--n {} --seed {} --phi-init {:.17g} --radius {:.17g} --size-ratio {:.17g} --polydispersity {:.17g}",
                             o.n, o.seed, phi, o.sizes.radius, o.sizes.size_ratio, o.sizes.polydispersity);
  s.validate();
  require_pressures_within_overlap_bound(o, s);
  if (o.time_step)
    require_step_within_rayleigh_time("--time-step", *o.time_step, m, o.sizes.radius * (1.0 - o.sizes.polydispersity));

  require_pack_box_holds_neighbour_list(o);
  return s;
}

io::PackingMetadata pack_metadata(const PackOptions& o, const PackProtocolSettings& s) {
  const Material& m = o.material;
  io::PackingMetadata md;
  md.numbers = {{"mu", o.mu},
                {"shear_modulus", m.shear_modulus()},
                {"youngs_modulus", m.youngs_modulus},
                {"poisson_ratio", m.poisson_ratio},
                {"density", m.density},
                {"restitution", s.engine.collision_restitution()},
                {"damping_coefficient", s.engine.normal_damping_coefficient()},
                {"phi_init", o.initial_fraction()},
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
                {"pressure_controller", "contact Love-Weber pressure (kinetic part excluded)"},
                {"relaxation", s.relaxation == RelaxationMethod::fire ? "fire" : "damped"},
                {"time_step_rule", s.time_step ? "fixed (--time-step)" : "advisor (min(0.2 t_R, t_c / 50, t_k / 50))"}};
  return md;
}

void add_rung_metadata(io::PackingMetadata& md, const RungResult& r, const RungStepAccount& account, bool reached) {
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
  md.integers["steps_compressing"] = static_cast<std::int64_t>(account.compressing);
  md.integers["steps_at_rest"] = static_cast<std::int64_t>(account.at_rest);
  md.integers["recompressions"] = static_cast<std::int64_t>(account.recompressions);
  md.integers["step_account_complete"] = account.complete ? 1 : 0;
  md.integers["static_reached"] = reached ? 1 : 0;
}

template <int D>
io::Packing<D> packing_of(const Engine<D>& e, io::PackingMetadata md) {
  md.numbers["time_step"] = e.time_step();
  return io::Packing<D>{e.box(), e.particles(), io::contacts_from_engine(e), std::move(md)};
}

template <int D>
io::Packing<D> in_file_order(io::Packing<D> p) {
  const std::vector<std::size_t> order = p.particles.id_order();
  p.particles.permute(std::vector<std::uint32_t>(order.begin(), order.end()));
  std::fill(p.particles.force.begin(), p.particles.force.end(), Vec<D>{});
  std::fill(p.particles.torque.begin(), p.particles.torque.end(), Angular<D>{});
  p.box = PeriodicBox<D>(p.box.lengths());  // a file keeps no strain rate
  return p;
}

PackProgressMeter::PackProgressMeter(double interval_seconds)
    : interval_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval_seconds))),
      start_(Clock::now()),
      last_(start_) {}

void PackProgressMeter::resumed(double earlier_seconds, std::uint64_t steps) {
  earlier_seconds_ = earlier_seconds;
  last_steps_ = steps;
}

double PackProgressMeter::elapsed_this_process() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

double PackProgressMeter::elapsed() const { return earlier_seconds_ + elapsed_this_process(); }

template <int D>
std::optional<PackProgressLine> PackProgressMeter::poll(const PackProtocol<D>& p, std::size_t rungs) {
  const auto now = Clock::now();
  if (now - last_ < interval_) return std::nullopt;
  const double interval = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  PackProgressLine line;
  line.at = p.progress();
  line.rungs = rungs;
  const PackProgress& g = line.at;
  line.steps_per_second = interval > 0.0 ? static_cast<double>(g.steps - last_steps_) / interval : 0.0;
  // One windowed trend per stage of a rung (protocol/log_trend_eta.hpp): ln p rising to the
  // target while the packing loads, ln(KE/U) falling to the kinetic tolerance while it relaxes.
  if (g.stage != eta_stage_ || g.rung != eta_rung_) stage_eta_.reset();
  eta_stage_ = g.stage;
  eta_rung_ = g.rung;
  std::optional<double> steps_left;
  if (g.stage == PackStage::compression) {
    steps_left = stage_eta_.add(g.steps, g.pressure, g.target_pressure);
  } else if (g.stage == PackStage::relaxation) {
    steps_left = stage_eta_.add(g.steps, g.kinetic_ratio, p.settings().criteria.kinetic_tolerance);
  }
  if (steps_left && line.steps_per_second > 0.0) line.eta_seconds = *steps_left / line.steps_per_second;
  last_steps_ = g.steps;
  line.elapsed = elapsed();
  return line;
}

template <int D>
std::unique_ptr<PackProtocol<D>> start_pack(const PackOptions& o, const PackProtocolSettings& s,
                                            const std::function<void(const std::string&)>& say) {
  if (say) say(fmt::format("{} grains, frictionless gas at phi {:.4g}", o.n, o.initial_fraction()));
  const auto radii = grain_radii(static_cast<std::size_t>(o.n), o.sizes, o.seed);
  GasReport gas_report;
  GasState<D> gas;
  try {
    gas = frictionless_gas<D>(radii, o.material, o.initial_fraction(), o.seed, gas_report);
  } catch (const BlowUpError& e) {
    // Far above jamming the gas cannot be made (3D 0.7399 blew up in its relaxation): bad input,
    // as simulate's random addition says when it cannot place the grains. Nothing is written yet.
    throw InputError("--phi-init",
                     fmt::format("the frictionless gas at phi {} could not be made ({}); give a smaller --phi-init "
                                 "(frictionless jamming is near {} in {}D)",
                                 o.initial_fraction(), e.what(), o.dim == 3 ? 0.64 : 0.84, o.dim));
  }
  if (!gas_report.overlaps_removed && say)
    say(fmt::format("warning: the gas keeps overlaps of {:.3g} R_min: phi_init is above frictionless jamming",
                    gas_report.max_overlap));
  return std::make_unique<PackProtocol<D>>(s, gas, gas_report.max_overlap);
}

template <int D>
PackResult<D> run_pack(PackProtocol<D>& protocol, const PackOptions& o, const PackProtocolSettings& s,
                       const PackHooks<D>& hooks) {
  io::PackingMetadata md = pack_metadata(o, s);
  md.numbers["gas_max_overlap"] = protocol.gas_max_overlap();
  std::optional<io::Packing<D>> lowest;  // --jamming: rung 0, when it is reached in this run
  PackResult<D> out;
  while (!protocol.finished()) {
    if (protocol.step_cap_reached()) {
      io::PackingMetadata failed = md;
      RungResult partial;
      partial.target_pressure = s.pressures[protocol.results().size()];
      partial.state = measure_static_state(protocol.engine(), s.criteria, partial.target_pressure);
      partial.steps = protocol.steps();
      add_rung_metadata(failed, partial, protocol.rung_account(), false);
      out.packing = packing_of(protocol.engine(), failed);
      out.converged = false;
      out.failure = fmt::format(
          "no static packing at {:.4g} {} within --max-steps {} (force residual {:.2g}, KE ratio {:.2g}, pressure "
          "error {:.2g})",
          partial.target_pressure, o.pressure_unit(), s.max_steps, partial.state.force_residual,
          partial.state.kinetic_ratio, partial.state.pressure_error);
      out.ladder = protocol.results();
      out.step_accounts = protocol.step_accounts();
      out.steps = protocol.steps();
      return out;
    }
    if (protocol.advance()) {
      const RungResult& r = protocol.last_result();
      if (hooks.say)
        hooks.say(fmt::format("static at {:.4g} {}: phi {:.5f}, z {:.4f}, z_all {:.4f}, rattlers {:.3f}, step {}",
                              r.state.pressure, o.pressure_unit(), r.state.phi, r.state.z, r.state.z_all,
                              r.state.rattler_fraction, r.steps));
      if (o.jamming) {
        io::PackingMetadata rung_md = md;
        add_rung_metadata(rung_md, r, protocol.step_accounts().back(), true);
        io::Packing<D> rung = packing_of(protocol.engine(), std::move(rung_md));
        const std::size_t k = protocol.results().size() - 1;
        if (hooks.rung_reached) hooks.rung_reached(k, rung);
        if (k == 0) lowest = in_file_order(std::move(rung));
      }
    }
    if (hooks.after_interval) hooks.after_interval(protocol);
  }

  const std::vector<RungResult>& results = protocol.results();
  out.ladder = results;
  out.step_accounts = protocol.step_accounts();
  out.steps = protocol.steps();
  if (!o.jamming) {
    add_rung_metadata(md, results.back(), protocol.step_accounts().back(), true);
    out.packing = packing_of(protocol.engine(), std::move(md));
    return out;
  }
  std::vector<double> p, z, phi, z_all, rattlers;
  for (const RungResult& r : results) {
    p.push_back(r.state.pressure);
    z.push_back(r.state.z);
    phi.push_back(r.state.phi);
    z_all.push_back(r.state.z_all);
    rattlers.push_back(r.state.rattler_fraction);
  }
  const JammingPoint jp = extrapolate_jamming_point(p, z, phi);
  if (!lowest) {
    if (!hooks.load_lowest_rung) throw std::logic_error("run_pack: rung 0 was reached before a resume, and no loader");
    lowest = hooks.load_lowest_rung();
  }
  io::PackingMetadata& lm = lowest->metadata;
  lm.numbers["z_c"] = jp.z.intercept;
  lm.numbers["z_c_error"] = jp.z.intercept_error;
  lm.numbers["phi_c"] = jp.phi.intercept;
  lm.numbers["phi_c_error"] = jp.phi.intercept_error;
  lm.series["ladder_pressure"] = p;
  lm.series["ladder_z"] = z;
  lm.series["ladder_phi"] = phi;
  lm.series["ladder_z_all"] = z_all;
  lm.series["ladder_rattler_fraction"] = rattlers;
  out.packing = std::move(*lowest);
  out.jamming_point = jp;
  return out;
}

template io::Packing<2> packing_of<2>(const Engine<2>&, io::PackingMetadata);
template io::Packing<3> packing_of<3>(const Engine<3>&, io::PackingMetadata);
template io::Packing<2> in_file_order<2>(io::Packing<2>);
template io::Packing<3> in_file_order<3>(io::Packing<3>);
template std::optional<PackProgressLine> PackProgressMeter::poll<2>(const PackProtocol<2>&, std::size_t);
template std::optional<PackProgressLine> PackProgressMeter::poll<3>(const PackProtocol<3>&, std::size_t);
template std::unique_ptr<PackProtocol<2>> start_pack<2>(const PackOptions&, const PackProtocolSettings&,
                                                        const std::function<void(const std::string&)>&);
template std::unique_ptr<PackProtocol<3>> start_pack<3>(const PackOptions&, const PackProtocolSettings&,
                                                        const std::function<void(const std::string&)>&);
template PackResult<2> run_pack<2>(PackProtocol<2>&, const PackOptions&, const PackProtocolSettings&,
                                   const PackHooks<2>&);
template PackResult<3> run_pack<3>(PackProtocol<3>&, const PackOptions&, const PackProtocolSettings&,
                                   const PackHooks<3>&);

}  // namespace granjam
