// Grain radii of a packing: equal, bidisperse 50:50 with a size ratio, or polydisperse with
// radii uniform in [R (1 - w), R (1 + w)] (docs/protocol.md, "Gas").
#pragma once

#include <cstdint>
#include <vector>

namespace granjam {

struct GrainSizes {
  double radius = 50e-6;       ///< R: the (smaller) radius [m]
  double size_ratio = 1.0;     ///< bidisperse: half the grains have radius size_ratio R (>= 1)
  double polydispersity = 0.0; ///< w in [0, 1): radii uniform in [R (1 - w), R (1 + w)]
};

/// Throws InputError naming --radius, --size-ratio or --polydispersity (both at once is an error).
void validate(const GrainSizes& g);

/// n radii, large grains first (random addition places them more easily); the polydisperse
/// draw uses its own generator seeded from `seed`.
std::vector<double> grain_radii(std::size_t n, const GrainSizes& g, std::uint64_t seed);

}  // namespace granjam
