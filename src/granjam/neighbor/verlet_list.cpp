#include "granjam/neighbor/verlet_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "granjam/io/binary_stream.hpp"
#include "granjam/util/errors.hpp"
#include "granjam/util/memory.hpp"
#include "granjam/util/parallel.hpp"

namespace granjam {

namespace {

/// Grains binned into cells at least one cutoff wide (counting sort, increasing index within a
/// cell), or no cells at all for small systems (every pair is a candidate); visits the partners
/// j > i of grain i within the cutoff.
template <int D>
class CandidateFinder {
 public:
  CandidateFinder(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box, double cutoff)
      : position_(position), box_(box), cutoff2_(cutoff * cutoff) {
    const std::size_t n = position.size();
    int cells_min = 1 << 30;
    for (int k = 0; k < D; ++k) cells_min = std::min(cells_min, static_cast<int>(box.lengths()[k] / cutoff));
    use_cells_ = cells_min >= 3 && n >= 64;
    if (!use_cells_) return;
    // Cells at least one cutoff wide, and not many more cells than grains (dilute systems).
    const double cell_size =
        std::fmax(cutoff, std::pow(box.volume() / static_cast<double>(std::max<std::size_t>(n, 1)), 1.0 / D));
    std::size_t total = 1;
    for (int k = 0; k < D; ++k) {
      cells_[k] = std::max(3, static_cast<int>(box.lengths()[k] / cell_size));  // L / cutoff >= 3 here
      total *= static_cast<std::size_t>(cells_[k]);
    }
    cell_start_.assign(total + 1, 0);
    std::vector<std::size_t> cell_of(n);
    for (std::size_t i = 0; i < n; ++i) {
      cell_of[i] = cell_index(cell_coords(position[i]));
      ++cell_start_[cell_of[i] + 1];
    }
    for (std::size_t c = 0; c < total; ++c) cell_start_[c + 1] += cell_start_[c];
    members_.resize(n);
    std::vector<std::size_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members_[fill[cell_of[i]]++] = static_cast<int>(i);
  }

  template <typename Visit>
  void for_each(std::size_t i, Visit&& visit) const {
    auto consider = [&](int j) {
      if (j <= static_cast<int>(i)) return;
      const Vec<D> dx = box_.minimum_image(position_[j] - position_[i]);
      if (dot(dx, dx) < cutoff2_) visit(j);
    };
    if (!use_cells_) {
      for (std::size_t j = i + 1; j < position_.size(); ++j) consider(static_cast<int>(j));
      return;
    }
    const std::array<int, D> ci = cell_coords(position_[i]);
    constexpr int stencil = D == 2 ? 9 : 27;
    for (int s = 0; s < stencil; ++s) {
      std::array<int, D> cj;
      int code = s;
      for (int k = 0; k < D; ++k) {
        cj[k] = (ci[k] + (code % 3) - 1 + cells_[k]) % cells_[k];
        code /= 3;
      }
      const std::size_t c = cell_index(cj);
      for (std::size_t m = cell_start_[c]; m < cell_start_[c + 1]; ++m) consider(members_[m]);
    }
  }

 private:
  std::array<int, D> cell_coords(const Vec<D>& x) const {
    std::array<int, D> c;
    for (int k = 0; k < D; ++k)
      c[k] = std::clamp(static_cast<int>(x[k] / box_.lengths()[k] * cells_[k]), 0, cells_[k] - 1);
    return c;
  }
  std::size_t cell_index(const std::array<int, D>& c) const {
    std::size_t idx = 0;
    for (int k = D - 1; k >= 0; --k) idx = idx * static_cast<std::size_t>(cells_[k]) + static_cast<std::size_t>(c[k]);
    return idx;
  }

  const std::vector<Vec<D>>& position_;
  const PeriodicBox<D>& box_;
  double cutoff2_;
  bool use_cells_ = false;
  std::array<int, D> cells_{};
  std::vector<std::size_t> cell_start_;
  std::vector<int> members_;
};

}  // namespace

template <int D>
void VerletList<D>::build(const std::vector<Vec<D>>& position, const std::vector<double>& radius,
                          const PeriodicBox<D>& box, double skin) {
  const double r_max = radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
  contact_range_ = 2.0 * r_max;
  cutoff_ = cutoff_for(r_max, skin);
  // The commands check this before any work (setup/box_capacity.hpp); the grain count is what
  // sets the box, hence --n.
  if (!box_admits(box, cutoff_))
    throw InputError("--n", fmt::format("the box length {:.4g} m must exceed twice the neighbour cutoff {:.4g} m "
                                        "(2 R_max + skin): use more grains (--n) or a smaller --skin",
                                        box.min_length(), cutoff_));
  const std::size_t n = position.size();
  const CandidateFinder<D> finder(position, box, cutoff_);
  // Two passes straight into compressed rows (no per-grain scratch): count, then fill and sort.
  row_offset_.assign(n + 1, 0);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t count = 0;
    finder.for_each(i, [&](int) { ++count; });
    row_offset_[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) row_offset_[i + 1] += row_offset_[i];
  pair_i_.resize(row_offset_[n]);
  pair_j_.resize(row_offset_[n]);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t s = row_offset_[i];
    finder.for_each(i, [&](int j) {
      pair_i_[s] = static_cast<int>(i);
      pair_j_[s++] = j;
    });
    std::sort(pair_j_.begin() + static_cast<std::ptrdiff_t>(row_offset_[i]),
              pair_j_.begin() + static_cast<std::ptrdiff_t>(row_offset_[i + 1]));
  }
  build_second_slots();

  reference_lengths_ = box.lengths();
  reference_reduced_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < D; ++k) reference_reduced_[i][k] = position[i][k] / reference_lengths_[k];
  built_ = true;
}

template <int D>
void VerletList<D>::build_second_slots() {
  const std::size_t n = particle_count();
  if (pair_j_.size() >= (std::size_t{1} << 31))
    throw InputError("--n", "more than 2^31 neighbour pairs: the system is too large for one process");
  second_offset_.assign(n + 1, 0);
  for (std::size_t s = 0; s < pair_j_.size(); ++s) ++second_offset_[pair_j_[s] + 1];
  for (std::size_t p = 0; p < n; ++p) second_offset_[p + 1] += second_offset_[p];
  second_slot_.resize(second_offset_[n]);
  std::vector<std::size_t> fill(second_offset_.begin(), second_offset_.end() - 1);
  // Slots in increasing order, so every grain's list is sorted by slot: a fixed gather order.
  for (std::size_t s = 0; s < pair_j_.size(); ++s) second_slot_[fill[pair_j_[s]]++] = static_cast<std::int32_t>(s);
}

template <int D>
bool VerletList<D>::needs_rebuild(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box,
                                  BalancedSplit& split, double* d_max) const {
  if (!built_ || position.size() != reference_reduced_.size()) return true;
  const double d = max_displacement(position, box, split);
  if (d_max != nullptr) *d_max = d;
  return 2.0 * d > rebuild_margin(box);
}

template <int D>
double VerletList<D>::rebuild_margin(const PeriodicBox<D>& box) const {
  if (!built_) return -1.0;
  double stretch = 1e300;
  for (int k = 0; k < D; ++k) stretch = std::fmin(stretch, box.lengths()[k] / reference_lengths_[k]);
  return stretch * cutoff_ - contact_range_;
}

template <int D>
double VerletList<D>::max_displacement(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box,
                                       BalancedSplit& split) const {
  double max_disp2 = 0.0;
  // The sum only tells whether every displacement is finite (a NaN or inf propagates into it; a
  // sum of finite squares below L^2 cannot overflow), so its order does not matter; unlike a
  // flag it lets the loop vectorise.
  double sum_disp2 = 0.0;
  const std::size_t n = position.size();
#pragma omp parallel reduction(max : max_disp2) reduction(+ : sum_disp2) if (n > kParallelThreshold)
  {
    const BalancedShare share(split, n);
    for (std::size_t i = share.begin(); i < share.end(); ++i) {
      const Vec<D> d = box.minimum_image(position[i] - hadamard(reference_reduced_[i], box.lengths()));
      const double d2 = dot(d, d);
      sum_disp2 += d2;
      max_disp2 = d2 > max_disp2 ? d2 : max_disp2;
    }
  }
  split.update();
  if (!std::isfinite(sum_disp2)) throw BlowUpError("a grain position became non-finite (NaN or inf)");
  return std::sqrt(max_disp2);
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

template <int D>
std::size_t VerletList<D>::memory_bytes() const {
  return capacity_bytes(row_offset_) + capacity_bytes(pair_i_) + capacity_bytes(pair_j_) +
         capacity_bytes(second_offset_) + capacity_bytes(second_slot_) + capacity_bytes(reference_reduced_);
}

template <int D>
void VerletList<D>::save_state(io::BinaryWriter& out) const {
  out.put<std::uint8_t>(built_ ? 1 : 0);
  out.put_vector(row_offset_);
  out.put_vector(pair_i_);
  out.put_vector(pair_j_);
  out.put_vector(reference_reduced_);
  out.put(reference_lengths_);
  out.put(cutoff_);
  out.put(contact_range_);
}

template <int D>
void VerletList<D>::restore_state(io::BinaryReader& in, std::size_t n) {
  built_ = in.get<std::uint8_t>() != 0;
  in.get_vector(row_offset_);
  in.get_vector(pair_i_);
  in.get_vector(pair_j_);
  in.get_vector(reference_reduced_);
  in.get(reference_lengths_);
  in.get(cutoff_);
  in.get(contact_range_);
  const bool fits = row_offset_.size() == n + 1 && pair_i_.size() == pair_j_.size() &&
                    reference_reduced_.size() == n && row_offset_.back() == pair_j_.size();
  if (!fits) throw std::runtime_error("neighbour list does not match the grains");
  for (std::size_t s = 0; s < pair_j_.size(); ++s)
    if (pair_i_[s] < 0 || pair_j_[s] < 0 || static_cast<std::size_t>(pair_i_[s]) >= n ||
        static_cast<std::size_t>(pair_j_[s]) >= n)
      throw std::runtime_error("neighbour list refers to a grain out of range");
  build_second_slots();
}

template class VerletList<2>;
template class VerletList<3>;
template std::vector<std::pair<int, int>> all_pairs_within<2>(const std::vector<Vec<2>>&, const PeriodicBox<2>&,
                                                              double);
template std::vector<std::pair<int, int>> all_pairs_within<3>(const std::vector<Vec<3>>&, const PeriodicBox<3>&,
                                                              double);

}  // namespace granjam
