// Spatial ordering of grains for cache locality: grains sorted by the cell of a grid about one
// neighbour cutoff wide (row-major cell order, stable within a cell), so that neighbours sit
// close in memory. The engine applies it at neighbour-list builds.
#pragma once

#include <cstdint>
#include <vector>

#include "granjam/geometry/periodic_box.hpp"
#include "granjam/geometry/vec.hpp"

namespace granjam {

/// order[k] = the grain that goes to place k. Deterministic (counting sort).
template <int D>
std::vector<std::uint32_t> spatial_order(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box,
                                         double cell_size);

}  // namespace granjam
