#include "granjam/setup/periodic_tiling.hpp"

#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "granjam/util/errors.hpp"

namespace granjam {

template <int D>
TiledPacking<D> tile_periodic(const PeriodicBox<D>& box, const Particles<D>& grains, int copies) {
  if (copies < 1) throw InputError("--tile", fmt::format("must be at least 1 (got {})", copies));
  std::size_t cells = 1;
  for (int k = 0; k < D; ++k) cells *= static_cast<std::size_t>(copies);
  const std::size_t n = grains.size();
  if (n * cells > std::numeric_limits<std::uint32_t>::max())
    throw InputError("--tile", fmt::format("{} copies of {} grains exceed 2^32 grains", cells, n));
  TiledPacking<D> out;
  Vec<D> lengths = box.lengths();
  for (int k = 0; k < D; ++k) lengths[k] *= copies;
  out.box = PeriodicBox<D>(lengths);
  Particles<D>& p = out.particles;
  const std::size_t total = n * cells;
  p.position.reserve(total);
  p.velocity.reserve(total);
  p.angular_velocity.reserve(total);
  p.radius.reserve(total);
  p.mass.reserve(total);
  p.inverse_mass.reserve(total);
  p.inverse_inertia.reserve(total);
  p.id.reserve(total);
  for (std::size_t cell = 0; cell < cells; ++cell) {
    Vec<D> shift{};
    std::size_t rest = cell;
    for (int k = 0; k < D; ++k) {
      shift[k] = static_cast<double>(rest % static_cast<std::size_t>(copies)) * box.lengths()[k];
      rest /= static_cast<std::size_t>(copies);
    }
    for (std::size_t i = 0; i < n; ++i) {
      p.position.push_back(out.box.wrap(grains.position[i] + shift));  // x + c L can round up to K L
      p.velocity.push_back(grains.velocity[i]);
      p.angular_velocity.push_back(grains.angular_velocity[i]);
      p.radius.push_back(grains.radius[i]);
      p.mass.push_back(grains.mass[i]);
      p.inverse_mass.push_back(grains.inverse_mass[i]);
      p.inverse_inertia.push_back(grains.inverse_inertia[i]);
      p.id.push_back(static_cast<std::uint32_t>(p.id.size()));
    }
  }
  p.force.assign(total, Vec<D>{});
  p.torque.assign(total, Angular<D>{});
  return out;
}

template TiledPacking<2> tile_periodic<2>(const PeriodicBox<2>&, const Particles<2>&, int);
template TiledPacking<3> tile_periodic<3>(const PeriodicBox<3>&, const Particles<3>&, int);

}  // namespace granjam
