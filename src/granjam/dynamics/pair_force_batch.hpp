// The grain–grain contact loop: every listed pair evaluated once into its own slot, in blocks.
//
// Each block of kBlockPairs consecutive listed pairs is processed in three passes:
//   1. stage (scalar): minimum-image separation of each pair; the touching ones are copied into
//      the lanes of a structure-of-arrays batch (separation, relative velocity, spins, radii,
//      masses, tangential history); open pairs get a zero slot and history;
//   2. evaluate (vectorised): the contact kinematics and the contact law of hertz_mindlin.hpp,
//      branch-free, over contiguous lanes (padded to a multiple of kLaneWidth with copies of lane
//      0, so every contact runs through the same vector code);
//   3. scatter (scalar): the results into the pairs' slots and histories, in slot order.
// A lane's result depends only on its own inputs (no sums across lanes, -ffp-contract=off), so
// the bits do not depend on the blocks a thread takes, nor on the number of threads.
#pragma once

#include <cstddef>

#include "granjam/contact/hertz_mindlin.hpp"
#include "granjam/geometry/periodic_box.hpp"
#include "granjam/geometry/vec.hpp"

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
  std::size_t pair_count = 0;
  PeriodicBox<D> box;
  ContactLawParams law;
  /// The springs advance by v_s * history_dt (0 for an evaluation where no time passes).
  double history_dt = 0.0;
  /// Blow-up limit on delta / min(R_i, R_j).
  double overlap_limit = 0.1;
};

/// Evaluates every listed pair into slots[s] and histories[s] (OpenMP-parallel over blocks).
/// Returns true when a pair overlaps beyond the limit or a separation is NaN (a blow-up; the
/// caller names the grains from the slots).
template <int D>
bool evaluate_pair_forces(const PairForceInputs<D>& in, ContactSlot<D>* slots, TangentialHistory<D>* histories);

extern template bool evaluate_pair_forces<2>(const PairForceInputs<2>&, ContactSlot<2>*, TangentialHistory<2>*);
extern template bool evaluate_pair_forces<3>(const PairForceInputs<3>&, ContactSlot<3>*, TangentialHistory<3>*);

}  // namespace granjam
