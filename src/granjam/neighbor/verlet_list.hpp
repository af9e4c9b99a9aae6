// Verlet (half) neighbour list with a skin, built from a cell list, in compressed-row form:
// each pair (i, j), i < j, appears once as a "slot", rows sorted by j. Rebuilt when a grain has
// moved, relative to the affine flow of the box, far enough that an unlisted pair could touch.
#pragma once

#include <cstdint>
#include <vector>

#include "granjam/geometry/periodic_box.hpp"
#include "granjam/geometry/vec.hpp"
#include "granjam/util/balanced_split.hpp"

namespace granjam {
namespace io {
class BinaryWriter;
class BinaryReader;
}  // namespace io

template <int D>
class VerletList {
 public:
  /// Whether a box can hold a list of this cutoff: every box length above twice the cutoff, so
  /// that each pair in range has one image in range (build() refuses other boxes).
  static bool box_admits(const PeriodicBox<D>& box, double cutoff) { return box.min_length() > 2.0 * cutoff; }
  /// The list's cutoff: pairs within the contact range 2 R_max plus the skin.
  static double cutoff_for(double max_radius, double skin) { return 2.0 * max_radius + skin; }

  /// Builds the list of all pairs with minimum-image distance below 2 R_max + skin.
  void build(const std::vector<Vec<D>>& position, const std::vector<double>& radius, const PeriodicBox<D>& box,
             double skin);

  /// True when the list may miss a touching pair: with lambda the smallest box stretch since
  /// the build and d_max the largest grain displacement relative to the affine flow,
  /// lambda (2 R_max + skin) - 2 d_max < 2 R_max. Throws BlowUpError on non-finite positions.
  /// `split` shares the loop between threads (util/balanced_split.hpp). `d_max`, if given,
  /// receives d_max when the pass over the grains ran.
  bool needs_rebuild(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box, BalancedSplit& split,
                     double* d_max = nullptr) const;
  bool needs_rebuild(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box) const {
    BalancedSplit equal;
    return needs_rebuild(position, box, equal);
  }
  /// The room the grains have: lambda (2 R_max + skin) - 2 R_max; the list needs a rebuild when
  /// 2 d_max exceeds it. Negative (no room) before the first build.
  double rebuild_margin(const PeriodicBox<D>& box) const;

  std::size_t pair_count() const { return pair_j_.size(); }
  std::size_t particle_count() const { return row_offset_.empty() ? 0 : row_offset_.size() - 1; }
  int first(std::size_t slot) const { return pair_i_[slot]; }
  const int* first_data() const { return pair_i_.data(); }
  const int* second_data() const { return pair_j_.data(); }
  int second(std::size_t slot) const { return pair_j_[slot]; }
  /// Slots of row i (pairs (i, j) with j > i): [row_begin(i), row_begin(i + 1)).
  std::size_t row_begin(std::size_t i) const { return row_offset_[i]; }

  /// Slots where grain p is the second grain, pairs (a, p) with a < p, in increasing slot order:
  /// second_slot(k) for k in [seconds_begin(p), seconds_end(p)). All of them come before row p,
  /// so these and then row p's slots are every slot of p in increasing order (the gather's order).
  std::size_t seconds_begin(std::size_t p) const { return second_offset_[p]; }
  std::size_t seconds_end(std::size_t p) const { return second_offset_[p + 1]; }
  std::size_t second_slot(std::size_t k) const { return static_cast<std::size_t>(second_slot_[k]); }

  double cutoff() const { return cutoff_; }
  /// Bytes held by the list's arrays (capacities).
  std::size_t memory_bytes() const;

  /// Checkpoints: the pairs, the reference positions of the build and the ranges, so that a
  /// restored list makes the same rebuild decisions and slot order as the saved one.
  void save_state(io::BinaryWriter& out) const;
  /// Restores a saved list for `n` grains; throws std::runtime_error when it does not fit.
  void restore_state(io::BinaryReader& in, std::size_t n);

 private:
  /// d_max, the largest displacement since the build relative to the affine flow. Throws
  /// BlowUpError on non-finite positions.
  double max_displacement(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box, BalancedSplit& split) const;
  void build_second_slots();

  std::vector<std::size_t> row_offset_;
  std::vector<int> pair_i_, pair_j_;
  std::vector<std::size_t> second_offset_;
  std::vector<std::int32_t> second_slot_;  // 32 bits: slot counts stay below 2^31
  std::vector<Vec<D>> reference_reduced_;  // x / L at the build
  Vec<D> reference_lengths_{};
  double cutoff_ = 0.0, contact_range_ = 0.0;
  bool built_ = false;
};

/// Brute-force O(N^2) list of the same pairs, the oracle of the tests.
template <int D>
std::vector<std::pair<int, int>> all_pairs_within(const std::vector<Vec<D>>& position, const PeriodicBox<D>& box,
                                                  double cutoff);

}  // namespace granjam
