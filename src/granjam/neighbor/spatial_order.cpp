#include "granjam/neighbor/spatial_order.hpp"

#include <algorithm>
#include <array>

namespace granjam {

template <int D>
std::vector<std::uint32_t> spatial_order(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box,
                                         double cell_size) {
  std::array<std::size_t, D> cells;
  std::size_t total = 1;
  for (int k = 0; k < D; ++k) {
    cells[k] = std::max<std::size_t>(1, static_cast<std::size_t>(box.lengths()[k] / cell_size));
    total *= cells[k];
  }
  const std::size_t n = position.size();
  std::vector<std::size_t> cell_of(n), start(total + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t idx = 0;
    for (int k = D - 1; k >= 0; --k) {
      const auto c = std::min(cells[k] - 1, static_cast<std::size_t>(position[i][k] / box.lengths()[k] * cells[k]));
      idx = idx * cells[k] + c;
    }
    cell_of[i] = idx;
    ++start[idx + 1];
  }
  for (std::size_t c = 0; c < total; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[start[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  return order;
}

template std::vector<std::uint32_t> spatial_order<2>(const std::vector<Vec<2>>&, const PeriodicBox<2>&, double);
template std::vector<std::uint32_t> spatial_order<3>(const std::vector<Vec<3>>&, const PeriodicBox<3>&, double);

}  // namespace granjam
