#include "granjam/setup/grain_sizes.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include <fmt/format.h>

#include "granjam/material/validate.hpp"
#include "granjam/setup/random_gas.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {

void validate(const GrainSizes& g) {
  require_radius("--radius", g.radius);
  // The largest grain too (--size-ratio is bounded only below).
  if (g.size_ratio >= 1.0 && std::isfinite(g.size_ratio) && !(g.radius * g.size_ratio <= kMaxRadius))
    throw InputError("--size-ratio", fmt::format("makes the large grains' radius {:g} m, above {:g} m (granjam works in SI "
                                                 "units)", g.radius * g.size_ratio, kMaxRadius));
  if (!(g.size_ratio >= 1.0 && std::isfinite(g.size_ratio)))
    throw InputError("--size-ratio", fmt::format("must be at least 1 (got {})", g.size_ratio));
  if (!(g.polydispersity >= 0.0 && g.polydispersity < 1.0))
    throw InputError("--polydispersity", fmt::format("must lie in [0, 1) (got {})", g.polydispersity));
  if (g.size_ratio != 1.0 && g.polydispersity != 0.0)
    throw InputError("--polydispersity", "cannot be combined with --size-ratio");
}

std::vector<double> grain_radii(std::size_t n, const GrainSizes& g, std::uint64_t seed) {
  validate(g);
  std::vector<double> r(n, g.radius);
  if (g.size_ratio != 1.0) {
    for (std::size_t i = 0; i < n / 2; ++i) r[i] = g.size_ratio * g.radius;
  } else if (g.polydispersity > 0.0) {
    std::mt19937_64 rng(seed ^ 0x5DEECE66Dull);
    for (double& x : r) x = g.radius * (1.0 + g.polydispersity * (2.0 * uniform01(rng) - 1.0));
    std::sort(r.begin(), r.end(), std::greater<>());
  }
  return r;
}

}  // namespace granjam
