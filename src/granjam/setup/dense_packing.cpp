#include "granjam/setup/dense_packing.hpp"

#include <cmath>

#include "granjam/dynamics/engine.hpp"

namespace granjam {

template <int D>
GasState<D> dense_frictionless_packing(const std::vector<double>& radii, const Material& m, const DenseCompression& c,
                                       std::uint64_t seed, const ProgressCallback& progress) {
  GasState<D> gas = random_gas<D>(radii, m.density, c.phi_init, seed);
  // Per-axis strain rate taking phi_init to phi_target in compression_steps: phi ~ L^-D.
  const double duration = c.time_step * static_cast<double>(c.compression_steps);
  gas.box.set_isotropic_strain_rate(std::log(c.phi_init / c.phi_target) / (D * duration));
  EngineSettings s;
  s.material = m;
  s.friction = 0.0;
  s.restitution = c.restitution;
  s.time_step = c.time_step;
  s.background_damping = c.background_damping;
  Engine<D> engine(s, gas.box, std::move(gas.particles));
  const std::uint64_t total = c.compression_steps + c.relaxation_steps;
  auto advance = [&](std::uint64_t steps) {
    for (std::uint64_t done = 0; done < steps;) {
      const std::uint64_t chunk = std::min<std::uint64_t>(1000, steps - done);
      engine.run(chunk);
      done += chunk;
      if (progress) progress(engine.step_count(), total);
    }
  };
  advance(c.compression_steps);
  engine.box().set_isotropic_strain_rate(0.0);
  advance(c.relaxation_steps);
  GasState<D> out{engine.box(), engine.particles()};
  out.particles.set_at_rest();
  return out;
}

template GasState<2> dense_frictionless_packing<2>(const std::vector<double>&, const Material&, const DenseCompression&,
                                                   std::uint64_t, const ProgressCallback&);
template GasState<3> dense_frictionless_packing<3>(const std::vector<double>&, const Material&, const DenseCompression&,
                                                   std::uint64_t, const ProgressCallback&);

}  // namespace granjam
