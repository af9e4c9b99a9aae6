#include "granjam/setup/random_gas.hpp"

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "granjam/material/validate.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {

template <int D>
GasState<D> random_gas(std::size_t n, double radius, double density, double phi, std::uint64_t seed) {
  if (n < 2) throw InputError("--n", fmt::format("must be at least 2 (got {})", n));
  return random_gas<D>(std::vector<double>(n, radius), density, phi, seed);
}

template <int D>
GasState<D> random_gas(const std::vector<double>& radii, double density, double phi, std::uint64_t seed) {
  const std::size_t n = radii.size();
  if (n < 2) throw InputError("--n", fmt::format("must be at least 2 (got {})", n));
  double volume = 0.0, radius = 0.0;  // radius: the largest
  for (double r : radii) {
    require_radius("--radius", r);
    volume += grain_volume<D>(r);
    radius = std::max(radius, r);
  }
  if (!(phi > 0.0 && phi < 1.0)) throw InputError("--phi-init", fmt::format("must lie in (0, 1) (got {})", phi));
  const double length = std::pow(volume / phi, 1.0 / D);
  Vec<D> lengths;
  for (int k = 0; k < D; ++k) lengths[k] = length;
  GasState<D> gas{PeriodicBox<D>(lengths), {}};

  // Grid of cells one largest diameter wide: a new grain can only overlap grains in adjacent cells.
  const int cells = std::max(1, static_cast<int>(length / (2.0 * radius)));
  const double cell = length / cells;
  std::size_t total = 1;
  for (int k = 0; k < D; ++k) total *= static_cast<std::size_t>(cells);
  std::vector<std::vector<int>> grid(total);
  auto coord = [&](double xk) { return std::min(cells - 1, static_cast<int>(xk / cell)); };
  auto cell_index = [&](const std::array<int, D>& c) {
    std::size_t idx = 0;
    for (int k = D - 1; k >= 0; --k) idx = idx * static_cast<std::size_t>(cells) + static_cast<std::size_t>(c[k]);
    return idx;
  };

  std::mt19937_64 rng(seed);
  const std::size_t max_attempts = 2000 * n + 100000;
  std::size_t attempts = 0;
  while (gas.particles.size() < n) {
    if (++attempts > max_attempts)
      throw InputError("--phi-init", fmt::format("random addition placed only {} of {} grains at phi = {}; use a "
                                                 "smaller initial volume fraction",
                                                 gas.particles.size(), n, phi));
    const double r_new = radii[gas.particles.size()];
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = uniform01(rng) * length;
    auto apart = [&](std::size_t j, const Vec<D>& dx) {
      const double reach = r_new + gas.particles.radius[j];
      return dot(dx, dx) >= reach * reach;
    };
    std::array<int, D> c;
    for (int k = 0; k < D; ++k) c[k] = coord(x[k]);
    bool free = true;
    if (cells < 3) {  // tiny boxes: the stencil would wrap onto itself, check every grain
      for (std::size_t j = 0; j < gas.particles.size() && free; ++j) {
        const Vec<D> dx = gas.box.minimum_image(gas.particles.position[j] - x);
        free = apart(j, dx);
      }
    } else {
      const int stencil = D == 2 ? 9 : 27;
      for (int s = 0; s < stencil && free; ++s) {
        std::array<int, D> cj;
        int code = s;
        for (int k = 0; k < D; ++k) {
          cj[k] = (c[k] + code % 3 - 1 + cells) % cells;
          code /= 3;
        }
        for (int j : grid[cell_index(cj)]) {
          const Vec<D> dx = gas.box.minimum_image(gas.particles.position[j] - x);
          if (!apart(static_cast<std::size_t>(j), dx)) {
            free = false;
            break;
          }
        }
      }
    }
    if (!free) continue;
    grid[cell_index(c)].push_back(static_cast<int>(gas.particles.size()));
    gas.particles.add(x, r_new, density);
  }
  return gas;
}

template <int D>
void randomize_velocities(Particles<D>& p, double speed, std::mt19937_64& rng) {
  Vec<D> mean{};
  for (auto& v : p.velocity) {
    for (int k = 0; k < D; ++k) v[k] = speed * (2.0 * uniform01(rng) - 1.0);
    mean += v;
  }
  mean *= 1.0 / static_cast<double>(p.size());
  for (auto& v : p.velocity) v -= mean;
}

template GasState<2> random_gas<2>(std::size_t, double, double, double, std::uint64_t);
template GasState<2> random_gas<2>(const std::vector<double>&, double, double, std::uint64_t);
template GasState<3> random_gas<3>(const std::vector<double>&, double, double, std::uint64_t);
template GasState<3> random_gas<3>(std::size_t, double, double, double, std::uint64_t);
template void randomize_velocities<2>(Particles<2>&, double, std::mt19937_64&);
template void randomize_velocities<3>(Particles<3>&, double, std::mt19937_64&);

}  // namespace granjam
