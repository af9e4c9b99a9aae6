#include "granjam/dynamics/fire_relaxation.hpp"

#include <algorithm>
#include <cmath>

#include "granjam/io/binary_stream.hpp"

namespace granjam {

template <int D>
void FireRelaxation::mix(Particles<D>& p) {
  const std::size_t n = p.size();
  double power = 0.0, force2 = 0.0, speed2 = 0.0;  // in grain order: the same bits on any thread count
  for (std::size_t i = 0; i < n; ++i) {
    power += dot(p.force[i], p.velocity[i]);
    force2 += dot(p.force[i], p.force[i]);
    speed2 += dot(p.velocity[i], p.velocity[i]);
  }
  if (power > 0.0) {
    if (force2 > 0.0) {
      const double steer = alpha * std::sqrt(speed2 / force2);  // alpha |v| / |F|
      for (std::size_t i = 0; i < n; ++i) p.velocity[i] = (1.0 - alpha) * p.velocity[i] + steer * p.force[i];
    }
    if (++downhill_steps > kDelaySteps) {
      step_factor = std::min(kStepIncrease * step_factor, kMaxStepFactor);
      alpha *= kAlphaDecrease;
    }
  } else {
    for (auto& v : p.velocity) v = Vec<D>{};
    step_factor = std::max(kStepDecrease * step_factor, kMinStepFactor);
    alpha = kAlphaStart;
    downhill_steps = 0;
    ++resets;
  }
}

void FireRelaxation::save(io::BinaryWriter& out) const {
  out.put(alpha);
  out.put(step_factor);
  out.put(downhill_steps);
  out.put(resets);
}

void FireRelaxation::load(io::BinaryReader& in) {
  in.get(alpha);
  in.get(step_factor);
  in.get(downhill_steps);
  in.get(resets);
}

template void FireRelaxation::mix<2>(Particles<2>&);
template void FireRelaxation::mix<3>(Particles<3>&);

}  // namespace granjam
