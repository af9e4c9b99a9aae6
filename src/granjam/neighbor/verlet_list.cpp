#include "granjam/neighbor/verlet_list.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granjam/util/errors.hpp"

namespace granjam {

template <int D>
void VerletList<D>::build(const std::vector<Vec<D>>& position, const std::vector<double>& radius,
                          const PeriodicBox<D>& box, double skin) {
  const double r_max = radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
  contact_range_ = 2.0 * r_max;
  cutoff_ = contact_range_ + skin;
  if (box.min_length() <= 2.0 * cutoff_)
    throw InputError("box", fmt::format("box length {} must exceed twice the neighbour cutoff {} (2 R_max + skin); "
                                        "use more grains or a smaller skin",
                                        box.min_length(), cutoff_));
  const std::size_t n = position.size();
  rows_.resize(n);
  int cells_min = 1 << 30;
  for (int k = 0; k < D; ++k) cells_min = std::min(cells_min, static_cast<int>(box.lengths()[k] / cutoff_));
  if (cells_min >= 3 && n >= 64)
    build_rows_cells(position, box);
  else
    build_rows_all_pairs(position, box);

  row_offset_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) row_offset_[i + 1] = row_offset_[i] + rows_[i].size();
  pair_i_.resize(row_offset_[n]);
  pair_j_.resize(row_offset_[n]);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t s = row_offset_[i];
    for (int j : rows_[i]) {
      pair_i_[s] = static_cast<int>(i);
      pair_j_[s] = j;
      ++s;
    }
  }
  build_incidence();

  reference_lengths_ = box.lengths();
  reference_reduced_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < D; ++k) reference_reduced_[i][k] = position[i][k] / reference_lengths_[k];
  built_ = true;
}

template <int D>
void VerletList<D>::build_rows_cells(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box) {
  const std::size_t n = position.size();
  // Cells at least one cutoff wide, and not many more cells than grains (dilute systems).
  const double cell_size = std::fmax(cutoff_, std::pow(box.volume() / static_cast<double>(std::max<std::size_t>(n, 1)), 1.0 / D));
  std::array<int, D> cells;
  std::size_t total = 1;
  for (int k = 0; k < D; ++k) {
    cells[k] = std::max(3, static_cast<int>(box.lengths()[k] / cell_size));  // L / cutoff >= 3 here
    total *= static_cast<std::size_t>(cells[k]);
  }
  auto cell_coord = [&](const Vec<D>& x, int k) {
    int c = static_cast<int>(x[k] / box.lengths()[k] * cells[k]);
    return std::clamp(c, 0, cells[k] - 1);
  };
  auto cell_index = [&](const std::array<int, D>& c) {
    std::size_t idx = 0;
    for (int k = D - 1; k >= 0; --k) idx = idx * static_cast<std::size_t>(cells[k]) + static_cast<std::size_t>(c[k]);
    return idx;
  };
  // Counting sort of grains into cells; within a cell grains stay in increasing index order.
  std::vector<std::size_t> cell_start(total + 1, 0), cell_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::array<int, D> c;
    for (int k = 0; k < D; ++k) c[k] = cell_coord(position[i], k);
    cell_of[i] = cell_index(c);
    ++cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < total; ++c) cell_start[c + 1] += cell_start[c];
  std::vector<int> members(n);
  {
    std::vector<std::size_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members[fill[cell_of[i]]++] = static_cast<int>(i);
  }
  const double cutoff2 = cutoff_ * cutoff_;
  constexpr int stencil = D == 2 ? 9 : 27;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    auto& row = rows_[i];
    row.clear();
    std::array<int, D> ci;
    for (int k = 0; k < D; ++k) ci[k] = cell_coord(position[i], k);
    for (int s = 0; s < stencil; ++s) {
      std::array<int, D> cj;
      int code = s;
      for (int k = 0; k < D; ++k) {
        cj[k] = (ci[k] + (code % 3) - 1 + cells[k]) % cells[k];
        code /= 3;
      }
      const std::size_t c = cell_index(cj);
      for (std::size_t m = cell_start[c]; m < cell_start[c + 1]; ++m) {
        const int j = members[m];
        if (j <= static_cast<int>(i)) continue;
        const Vec<D> dx = box.minimum_image(position[j] - position[i]);
        if (dot(dx, dx) < cutoff2) row.push_back(j);
      }
    }
    std::sort(row.begin(), row.end());
  }
}

template <int D>
void VerletList<D>::build_rows_all_pairs(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box) {
  const std::size_t n = position.size();
  const double cutoff2 = cutoff_ * cutoff_;
  for (std::size_t i = 0; i < n; ++i) {
    rows_[i].clear();
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec<D> dx = box.minimum_image(position[j] - position[i]);
      if (dot(dx, dx) < cutoff2) rows_[i].push_back(static_cast<int>(j));
    }
  }
}

template <int D>
void VerletList<D>::build_incidence() {
  const std::size_t n = particle_count();
  incident_offset_.assign(n + 1, 0);
  for (std::size_t s = 0; s < pair_j_.size(); ++s) {
    ++incident_offset_[pair_i_[s] + 1];
    ++incident_offset_[pair_j_[s] + 1];
  }
  for (std::size_t p = 0; p < n; ++p) incident_offset_[p + 1] += incident_offset_[p];
  incident_.resize(incident_offset_[n]);
  std::vector<std::size_t> fill(incident_offset_.begin(), incident_offset_.end() - 1);
  // Slots in increasing order, so every grain's list is sorted by slot: a fixed gather order.
  for (std::size_t s = 0; s < pair_j_.size(); ++s) {
    incident_[fill[pair_i_[s]]++] = static_cast<std::int64_t>(s);
    incident_[fill[pair_j_[s]]++] = ~static_cast<std::int64_t>(s);
  }
}

template <int D>
bool VerletList<D>::needs_rebuild(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box) const {
  if (!built_ || position.size() != reference_reduced_.size()) return true;
  double stretch = 1e300;
  for (int k = 0; k < D; ++k) stretch = std::fmin(stretch, box.lengths()[k] / reference_lengths_[k]);
  double max_disp2 = 0.0;
  bool finite = true;
  const std::size_t n = position.size();
#pragma omp parallel for schedule(static) reduction(max : max_disp2) reduction(&& : finite) if (n > 256)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec<D> d = box.minimum_image(position[i] - hadamard(reference_reduced_[i], box.lengths()));
    const double d2 = dot(d, d);
    finite = finite && std::isfinite(d2);
    max_disp2 = d2 > max_disp2 ? d2 : max_disp2;
  }
  if (!finite) throw BlowUpError("a grain position became non-finite (NaN or inf); reduce the time step");
  return stretch * cutoff_ - 2.0 * std::sqrt(max_disp2) < contact_range_;
}

template <int D>
std::vector<std::pair<int, int>> all_pairs_within(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box,
                                                  double cutoff) {
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < position.size(); ++i)
    for (std::size_t j = i + 1; j < position.size(); ++j) {
      const Vec<D> dx = box.minimum_image(position[j] - position[i]);
      if (dot(dx, dx) < cutoff * cutoff) pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  return pairs;
}

template class VerletList<2>;
template class VerletList<3>;
template std::vector<std::pair<int, int>> all_pairs_within<2>(const std::vector<Vec<2>>&, const PeriodicBox<2>&,
                                                              double);
template std::vector<std::pair<int, int>> all_pairs_within<3>(const std::vector<Vec<3>>&, const PeriodicBox<3>&,
                                                              double);

}  // namespace granjam
