#include "granjam/protocol/frictionless_gas.hpp"

#include <algorithm>
#include <cmath>

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/observables.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"

namespace granjam {
template <int D>
GasState<D> frictionless_gas(const std::vector<double>& radii, const Material& m, double phi_init, std::uint64_t seed,
                             GasReport& report) {
  const double phi_addition = std::min(phi_init, kAdditionFraction<D>);
  GasState<D> gas = random_gas<D>(radii, m.density, phi_addition, seed);
  report = GasReport{};
  if (phi_init <= phi_addition) {
    report.overlaps_removed = true;
    return gas;
  }
  const double r_min = *std::min_element(radii.begin(), radii.end());
  // Affine approach of neighbours at about edot d: 1e-5 d per step keeps collisions gentle.
  const double dt = advise_time_step(m, r_min, 0.0, 0.0).time_step;
  const double edot = 1e-5 / dt;
  const double strain = std::log(phi_init / phi_addition) / D;  // per axis, phi ~ L^-D
  const auto compression_steps = static_cast<std::uint64_t>(std::ceil(strain / (edot * dt)));
  gas.box.set_isotropic_strain_rate(-strain / (static_cast<double>(compression_steps) * dt));

  EngineSettings s;
  s.material = m;
  s.friction = 0.0;
  s.restitution = 0.5;
  s.time_step = dt;
  s.background_damping = 0.01 / dt;  // overdamped: a push-off, not a collision dynamics
  // Overdamped and slow, the gas blows up only where phi_init leaves no room: far above
  // frictionless jamming the overlaps themselves pass the limit.
  s.blow_up_advice = "phi_init is too far above frictionless jamming for the grains' overlaps";
  Engine<D> engine(s, gas.box, std::move(gas.particles));
  engine.run(compression_steps);
  engine.box().set_strain_rate(Vec<D>{});
  // Relax at fixed volume; check every 100 steps, at most 100 times the compression.
  const std::uint64_t cap = 100 * compression_steps + 100000;
  std::uint64_t relaxed = 0;
  engine.refresh();
  double overlap = max_overlap(engine) / r_min;
  while (overlap > kGasOverlapTolerance && relaxed < cap) {
    engine.run(100);
    relaxed += 100;
    overlap = max_overlap(engine) / r_min;
  }
  report.max_overlap = overlap;
  report.steps = compression_steps + relaxed;
  report.overlaps_removed = overlap <= kGasOverlapTolerance;
  GasState<D> out{engine.box(), engine.particles()};
  out.box.set_strain_rate(Vec<D>{});
  out.particles.set_at_rest();
  return out;
}

template GasState<2> frictionless_gas<2>(const std::vector<double>&, const Material&, double, std::uint64_t, GasReport&);
template GasState<3> frictionless_gas<3>(const std::vector<double>&, const Material&, double, std::uint64_t, GasReport&);

}  // namespace granjam
