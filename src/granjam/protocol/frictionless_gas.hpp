// Step 1 of the protocol (docs/protocol.md, "Gas"): N grains at random in a periodic box at the
// initial volume fraction phi_i, overlaps removed without friction, at rest.
//   1. random sequential addition at phi_a = min(phi_i, kAdditionFraction) (no overlaps);
//   2. if phi_i > phi_a: frictionless affine compression from phi_a to phi_i with strong
//      background damping (grains stay at rest relative to the affine flow and push apart
//      only where they touch);
//   3. frictionless relaxation at fixed volume until the largest overlap is below
//      kGasOverlapTolerance R_min (or the step cap: the gas is then jammed, and says so);
//   4. velocities and spins set to zero.
#pragma once

#include <cstdint>
#include <vector>

#include "granjam/material/material.hpp"
#include "granjam/setup/random_gas.hpp"

namespace granjam {

/// Largest fraction placed by random addition before the compression (well below its limit,
/// about 0.38 in 3D and 0.55 in 2D, where addition slows down).
template <int D>
inline constexpr double kAdditionFraction = D == 3 ? 0.3 : 0.5;
inline constexpr double kGasOverlapTolerance = 1e-6;

struct GasReport {
  double max_overlap = 0.0;  ///< largest remaining overlap over R_min
  std::uint64_t steps = 0;   ///< frictionless steps of stages 2 and 3
  bool overlaps_removed = false;
};

template <int D>
GasState<D> frictionless_gas(const std::vector<double>& radii, const Material& m, double phi_init, std::uint64_t seed,
                             GasReport& report);

}  // namespace granjam
