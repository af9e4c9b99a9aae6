// The grain–grain contact loop: every listed pair evaluated once into its own slot, in blocks.
//
// Each block of kBlockPairs consecutive listed pairs is processed in three passes:
//   1. stage (scalar): the minimum-image separation, relative velocity, spins, radii and masses
//      of each pair into the lanes of a structure-of-arrays batch;
//   2. evaluate (vectorised): the contact kinematics and the contact law of hertz_mindlin.hpp,
//      branch-free, over contiguous lanes (padded to a multiple of kLaneWidth with copies of lane
//      0, so every pair runs through the same vector code); pairs that do not touch get zeros;
//   3. the results go straight into the contact arrays (structure of arrays, one row per
//      component, ContactArrays below), which the vectorised pass reads and writes contiguously.
// A lane's result depends only on its own inputs (no sums across lanes, -ffp-contract=off), so
// the bits do not depend on the blocks a thread takes, nor on the number of threads.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "granjam/contact/hertz_mindlin.hpp"
#include "granjam/geometry/periodic_box.hpp"
#include "granjam/geometry/vec.hpp"
#include "granjam/material/material.hpp"
#include "granjam/util/aligned_allocator.hpp"
#include "granjam/util/balanced_split.hpp"

namespace granjam {

/// State of one grain–grain slot (a listed pair) after the last force evaluation.
template <int D>
struct ContactSlot {
  Vec<D> force_on_first{};               ///< F on i (= -F on j)
  Angular<D> normal_cross_tangential{};  ///< n x F_t; the torques are (R - delta/2) n x F_t on both (M8)
  double normal_force = 0.0;        ///< F_n >= 0
  double overlap = 0.0;             ///< delta; <= 0 when the pair does not touch
  bool sliding = false;
};

/// Lanes of the vectorised loop: every array below is padded to a multiple of this.
inline constexpr std::size_t kLaneWidth = 8;

/// The grain–grain contact state of every listed pair s, as structure of arrays: component k of
/// a vector quantity is element k * stride + s. Pairs that do not touch hold zeros.
template <int D>
struct ContactArrays {
  static constexpr int A = D == 3 ? 3 : 1;  ///< components of an angular quantity
  std::size_t count = 0;   ///< listed pairs
  std::size_t stride = 0;  ///< count rounded up to a multiple of kLaneWidth
  using Array = std::vector<double, AlignedAllocator<double>>;  ///< 64-byte aligned, as are the rows
  Array force;                    ///< D rows: F on the first grain
  Array normal_cross_tangential;  ///< A rows: n x F_t (M8)
  /// F_n >= 0 with its sign bit set when the pair is at the Coulomb cap (sliding; -0.0 for a
  /// sliding pair whose F_n is 0): one row for both, read through normal_force_of and sliding_of.
  Array signed_normal_force;
  Array overlap;                  ///< delta; 0 when the pair does not touch
  Array spring;                   ///< D rows: the Mindlin spring's elastic force
  Array spring_radius;            ///< its contact radius; 0 marks no history
  // Constants of the pair, set when the list is built (set_pair_constants):
  Array radius_eff;  ///< R* = R_i R_j / (R_i + R_j), one per pair, or kUniformRow copies of it
  Array mass_eff;    ///< m* = m_i m_j / (m_i + m_j), likewise
  /// Every listed pair has the same R* and m* (equal grains): radius_eff and mass_eff then hold
  /// kUniformRow copies of them, which every block reads (they stay in cache) instead of two
  /// per-pair rows from memory. Same values, so the same bits.
  bool uniform_pair_constants = false;
  static constexpr std::size_t kUniformRow = 128;  ///< at least the pairs of one block

  /// m listed pairs, every entry zero.
  void assign_zero(std::size_t m) {
    assign_springs_zero(m);
    assign_state_zero();
  }
  /// The springs alone, zero, for m listed pairs: a rebuild carries the histories into them, frees
  /// the old list and springs, and only then allocates the rest (assign_state_zero), so that it
  /// never holds more than the steady state.
  void assign_springs_zero(std::size_t m) {
    count = m;
    stride = (m + kLaneWidth - 1) / kLaneWidth * kLaneWidth;
    spring.assign(D * stride, 0.0);
    spring_radius.assign(stride, 0.0);
  }
  /// Everything but the springs and the pair constants (set_pair_constants), zero, for the
  /// current count.
  void assign_state_zero() {
    force.assign(D * stride, 0.0);
    normal_cross_tangential.assign(A * stride, 0.0);
    signed_normal_force.assign(stride, 0.0);
    overlap.assign(stride, 0.0);
  }
  /// Frees everything but the springs (a list rebuild carries only those; the forces are
  /// recomputed right after).
  void release_all_but_springs() {
    for (Array* a : {&force, &normal_cross_tangential, &signed_normal_force, &overlap, &radius_eff, &mass_eff}) Array().swap(*a);
  }
  /// R* and m* of every listed pair (first[s], second[s]); one row of them when all pairs are
  /// alike (uniform_pair_constants).
  void set_pair_constants(const int* first, const int* second, const double* radius, const double* mass) {
    bool uniform = count > 0;
    for (std::size_t s = 0; s < count && uniform; ++s)
      uniform = radius[first[s]] == radius[first[0]] && radius[second[s]] == radius[first[0]] &&
                mass[first[s]] == mass[first[0]] && mass[second[s]] == mass[first[0]];
    if (uniform) {
      const double r = radius[first[0]], m = mass[first[0]];
      Array(kUniformRow, effective_harmonic(r, r)).swap(radius_eff);
      Array(kUniformRow, effective_harmonic(m, m)).swap(mass_eff);
      uniform_pair_constants = true;
      return;
    }
    Array(stride, 1.0).swap(radius_eff);  // padding stays finite
    Array(stride, 1.0).swap(mass_eff);
    for (std::size_t s = 0; s < count; ++s) {
      radius_eff[s] = effective_harmonic(radius[first[s]], radius[second[s]]);
      mass_eff[s] = effective_harmonic(mass[first[s]], mass[second[s]]);
    }
    uniform_pair_constants = false;
  }
  double normal_force_of(std::size_t s) const { return std::fabs(signed_normal_force[s]); }
  bool sliding_of(std::size_t s) const { return std::signbit(signed_normal_force[s]); }
  /// The signed_normal_force entry of a pair: F_n, negated when it slides.
  static double signed_normal(double normal_force, bool sliding) { return sliding ? -normal_force : normal_force; }
  Vec<D> force_on_first(std::size_t s) const {
    Vec<D> f;
    for (int k = 0; k < D; ++k) f[k] = force[k * stride + s];
    return f;
  }
  Angular<D> normal_cross_tangential_of(std::size_t s) const {
    if constexpr (D == 3) {
      return Vec<3>{{normal_cross_tangential[s], normal_cross_tangential[stride + s], normal_cross_tangential[2 * stride + s]}};
    } else {
      return normal_cross_tangential[s];
    }
  }
  ContactSlot<D> slot(std::size_t s) const {
    return ContactSlot<D>{force_on_first(s), normal_cross_tangential_of(s), normal_force_of(s), overlap[s], sliding_of(s)};
  }
  TangentialHistory<D> history(std::size_t s) const {
    TangentialHistory<D> h;
    for (int k = 0; k < D; ++k) h.elastic_force[k] = spring[k * stride + s];
    h.contact_radius = spring_radius[s];
    return h;
  }
  void set_history(std::size_t s, const TangentialHistory<D>& h) {
    for (int k = 0; k < D; ++k) spring[k * stride + s] = h.elastic_force[k];
    spring_radius[s] = h.contact_radius;
  }
  void set_slot(std::size_t s, const ContactSlot<D>& c) {
    for (int k = 0; k < D; ++k) force[k * stride + s] = c.force_on_first[k];
    if constexpr (D == 3) {
      for (int k = 0; k < 3; ++k) normal_cross_tangential[k * stride + s] = c.normal_cross_tangential[k];
    } else {
      normal_cross_tangential[s] = c.normal_cross_tangential;
    }
    signed_normal_force[s] = signed_normal(c.normal_force, c.sliding);
    overlap[s] = c.overlap;
  }
  /// One ContactSlot and one TangentialHistory per listed pair (the checkpoint's records and the
  /// engine's slots() view).
  void to_records(std::vector<ContactSlot<D>>& slots, std::vector<TangentialHistory<D>>& histories) const {
    slots.resize(count);
    histories.resize(count);
    for (std::size_t s = 0; s < count; ++s) {
      slots[s] = slot(s);
      histories[s] = history(s);
    }
  }
  /// The inverse of to_records (the pair constants are set separately).
  void from_records(const std::vector<ContactSlot<D>>& slots, const std::vector<TangentialHistory<D>>& histories) {
    assign_zero(slots.size());
    for (std::size_t s = 0; s < slots.size(); ++s) {
      set_slot(s, slots[s]);
      set_history(s, histories[s]);
    }
  }
  std::size_t memory_bytes() const {
    return sizeof(double) * (force.capacity() + normal_cross_tangential.capacity() + signed_normal_force.capacity() +
                             overlap.capacity() + spring.capacity() + spring_radius.capacity() +
                             radius_eff.capacity() + mass_eff.capacity());
  }
};

/// Everything one evaluation of the grain–grain forces reads.
template <int D>
struct PairForceInputs {
  const Vec<D>* position = nullptr;
  const Vec<D>* velocity = nullptr;
  const Angular<D>* angular_velocity = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;
  const int* first = nullptr;   ///< listed pairs (first[s], second[s])
  const int* second = nullptr;
  PeriodicBox<D> box;
  ContactLawParams law;
  /// The springs advance by v_s * history_dt (0 for an evaluation where no time passes).
  double history_dt = 0.0;
  /// Blow-up limit on delta / min(R_i, R_j).
  double overlap_limit = 0.1;
  /// How the blocks are split between threads (util/balanced_split.hpp); equal shares if null.
  BalancedSplit* split = nullptr;
};

/// Evaluates every listed pair of `contacts` (OpenMP-parallel over blocks), updating its springs.
/// Returns true when a pair overlaps beyond the limit or a separation is NaN (a blow-up; the
/// caller names the grains from the overlaps).
template <int D>
bool evaluate_pair_forces(const PairForceInputs<D>& in, ContactArrays<D>& contacts);

extern template bool evaluate_pair_forces<2>(const PairForceInputs<2>&, ContactArrays<2>&);
extern template bool evaluate_pair_forces<3>(const PairForceInputs<3>&, ContactArrays<3>&);

}  // namespace granjam
