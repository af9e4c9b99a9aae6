#include "granjam/dynamics/pair_force_batch.hpp"

#include <cmath>
#include <cstdint>

#include "granjam/contact/contact_kinematics.hpp"
#include "granjam/util/parallel.hpp"

namespace granjam {
namespace {

constexpr std::size_t kBlockPairs = 128;  ///< listed pairs per block (the batch's capacity)
constexpr std::size_t kLaneWidth = 8;     ///< lanes are padded to a multiple of this

/// The listed pairs of one block as structure of arrays: one row per component, one column
/// (lane) per pair. Uninitialised on purpose; only lanes [0, lanes) are read.
template <int D>
struct PairBatch {
  static constexpr int A = D == 3 ? 3 : 1;  ///< components of an angular quantity
  // Inputs.
  alignas(64) double separation[D][kBlockPairs];  ///< r = x_j - x_i (minimum image)
  alignas(64) double velocity[D][kBlockPairs];    ///< u = v_j - v_i + edot . r
  alignas(64) double spin_first[A][kBlockPairs];
  alignas(64) double spin_second[A][kBlockPairs];
  alignas(64) double radius_first[kBlockPairs];
  alignas(64) double radius_second[kBlockPairs];
  alignas(64) double mass_first[kBlockPairs];
  alignas(64) double mass_second[kBlockPairs];
  alignas(64) double spring[D][kBlockPairs];  ///< stored elastic tangential force
  alignas(64) double spring_radius[kBlockPairs];
  // Outputs (zero for pairs that do not touch).
  alignas(64) double force[D][kBlockPairs];  ///< F on i
  alignas(64) double normal_cross_tangential[A][kBlockPairs];
  alignas(64) double normal_force[kBlockPairs];
  alignas(64) double overlap[kBlockPairs];
  alignas(64) double sliding[kBlockPairs];  ///< 1 at the Coulomb cap, else 0
  alignas(64) double new_spring[D][kBlockPairs];
  alignas(64) double new_spring_radius[kBlockPairs];
  alignas(64) double twist_angle[kBlockPairs];  ///< of touching pairs, else 0
  alignas(64) double runaway[kBlockPairs];      ///< 1: overlap beyond the limit, or NaN
};

template <int D>
GRANJAM_INLINE Angular<D> load_angular(const double (&rows)[PairBatch<D>::A][kBlockPairs], std::size_t l) {
  if constexpr (D == 3) return Vec<3>{{rows[0][l], rows[1][l], rows[2][l]}};
  else return rows[0][l];
}
template <int D>
GRANJAM_INLINE void store_angular(double (&rows)[PairBatch<D>::A][kBlockPairs], std::size_t l, const Angular<D>& a) {
  if constexpr (D == 3) {
    for (int k = 0; k < 3; ++k) rows[k][l] = a[k];
  } else {
    rows[0][l] = a;
  }
}
template <int D>
GRANJAM_INLINE Vec<D> load_vec(const double (&rows)[D][kBlockPairs], std::size_t l) {
  Vec<D> v;
  for (int k = 0; k < D; ++k) v[k] = rows[k][l];
  return v;
}
template <int D>
GRANJAM_INLINE void store_vec(double (&rows)[D][kBlockPairs], std::size_t l, const Vec<D>& v) {
  for (int k = 0; k < D; ++k) rows[k][l] = v[k];
}
GRANJAM_INLINE double select(bool keep, double x) { return keep ? x : 0.0; }
template <int D>
GRANJAM_INLINE Vec<D> select(bool keep, const Vec<D>& v) {
  Vec<D> r;
  for (int k = 0; k < D; ++k) r[k] = keep ? v[k] : 0.0;
  return r;
}

/// Kinematics and contact law of lane l, the twist by `twist` (series or exact sincos). Pairs
/// that do not touch (|r| >= R_i + R_j, the test of the neighbour list) are evaluated too, and
/// their results replaced by zeros: no branch, so the loop over lanes vectorises.
template <int D, FrictionRegime F>
GRANJAM_INLINE void evaluate_lane(PairBatch<D>& b, std::size_t l, const ContactLawParams& law, double dt,
                                  double overlap_limit, bool exact_twist) {
  const Vec<D> r = load_vec<D>(b.separation, l);
  const double radius_i = b.radius_first[l], radius_j = b.radius_second[l];
  const double dist2 = dot(r, r);
  const double reach = radius_i + radius_j;
  const bool touching = dist2 < reach * reach;
  PairArms arms;
  const ContactKinematics<D> kin = pair_contact_kinematics<D>(
      r, load_vec<D>(b.velocity, l), load_angular<D>(b.spin_first, l), load_angular<D>(b.spin_second, l), radius_i,
      radius_j, b.mass_first[l], b.mass_second[l], arms);
  TwistRotation twist;
  if constexpr (D == 3) {
    const double angle = kin.twist_rate * dt;
    if (exact_twist) {
      twist = twist_rotation(kin, dt);
    } else {
      small_angle_sincos_series(angle, twist.sin, twist.cos);
    }
    b.twist_angle[l] = select(touching, angle);
  }
  TangentialHistory<D> h;
  h.elastic_force = load_vec<D>(b.spring, l);
  h.contact_radius = b.spring_radius[l];
  const ContactForce<D> f = hertz_mindlin_law<D, F>(law, kin, dt, twist, h);
  store_vec<D>(b.force, l, select(touching, f.tangential_force - f.normal_force * kin.normal));
  const Angular<D> n_cross_ft = cross(kin.normal, f.tangential_force);
  if constexpr (D == 3) store_angular<D>(b.normal_cross_tangential, l, select(touching, n_cross_ft));
  else store_angular<D>(b.normal_cross_tangential, l, select(touching, n_cross_ft));
  b.normal_force[l] = select(touching, f.normal_force);
  b.overlap[l] = select(touching, kin.overlap);
  b.sliding[l] = (touching & f.sliding) ? 1.0 : 0.0;
  store_vec<D>(b.new_spring, l, select(touching, h.elastic_force));
  b.new_spring_radius[l] = select(touching, h.contact_radius);
  const double smaller = radius_i < radius_j ? radius_i : radius_j;
  const bool too_deep = touching & !(kin.overlap < overlap_limit * smaller);
  b.runaway[l] = (too_deep | std::isnan(dist2)) ? 1.0 : 0.0;
}

/// Pass 2 over lanes [0, lanes), lanes a multiple of kLaneWidth: vectorised, with the series
/// for the twist; touching lanes whose twist angle is beyond the series' range are redone with
/// libm's sin and cos.
template <int D, FrictionRegime F>
__attribute__((noinline)) void evaluate_lanes(PairBatch<D>& b, std::size_t lanes, const ContactLawParams& law, double dt, double overlap_limit) {
#pragma GCC ivdep
  for (std::size_t l = 0; l < lanes; ++l) evaluate_lane<D, F>(b, l, law, dt, overlap_limit, false);
  if constexpr (D == 3 && F != FrictionRegime::frictionless) {
    for (std::size_t l = 0; l < lanes; ++l)
      if (!(std::fabs(b.twist_angle[l]) < kSmallTwistAngle))  // rare: spins of ~1e-3/dt
        evaluate_lane<D, F>(b, l, law, dt, overlap_limit, true);
  }
}

// Passes 1 and 3 read and write the grains and slots at scattered indices: vectorised, they
// would need gather and scatter instructions, which measured slower than scalar code here.
#if defined(__GNUC__) && !defined(__clang__)
#define GRANJAM_SCALAR_LOOPS __attribute__((optimize("no-tree-loop-vectorize")))
#else
#define GRANJAM_SCALAR_LOOPS
#endif

/// Pass 1: the listed pairs [begin, end) into lanes [0, end - begin), padded with lane 0.
template <int D>
GRANJAM_SCALAR_LOOPS std::size_t stage_block(const PairForceInputs<D>& in, std::size_t begin, std::size_t end,
                                             const TangentialHistory<D>* histories, PairBatch<D>& b) {
  const std::size_t lanes = end - begin;
  for (std::size_t l = 0; l < lanes; ++l) {
    const std::size_t s = begin + l;
    const int i = in.first[s], j = in.second[s];
    const Vec<D> dx = in.box.minimum_image(in.position[j] - in.position[i]);
    store_vec<D>(b.separation, l, dx);
    store_vec<D>(b.velocity, l, in.velocity[j] - in.velocity[i] + in.box.affine_velocity(dx));
    store_angular<D>(b.spin_first, l, in.angular_velocity[i]);
    store_angular<D>(b.spin_second, l, in.angular_velocity[j]);
    b.radius_first[l] = in.radius[i];
    b.radius_second[l] = in.radius[j];
    b.mass_first[l] = in.mass[i];
    b.mass_second[l] = in.mass[j];
    store_vec<D>(b.spring, l, histories[s].elastic_force);
    b.spring_radius[l] = histories[s].contact_radius;
  }
  // Padding lanes repeat lane 0 (finite inputs; their results are not read).
  const std::size_t padded = (lanes + kLaneWidth - 1) / kLaneWidth * kLaneWidth;
  for (std::size_t l = lanes; l < padded; ++l) {
    for (int k = 0; k < D; ++k) {
      b.separation[k][l] = b.separation[k][0];
      b.velocity[k][l] = b.velocity[k][0];
      b.spring[k][l] = b.spring[k][0];
    }
    for (int k = 0; k < PairBatch<D>::A; ++k) {
      b.spin_first[k][l] = b.spin_first[k][0];
      b.spin_second[k][l] = b.spin_second[k][0];
    }
    b.radius_first[l] = b.radius_first[0];
    b.radius_second[l] = b.radius_second[0];
    b.mass_first[l] = b.mass_first[0];
    b.mass_second[l] = b.mass_second[0];
    b.spring_radius[l] = b.spring_radius[0];
  }
  return padded;
}

/// Pass 3: lanes [0, end - begin) into the slots and histories [begin, end). True on a runaway.
template <int D>
GRANJAM_SCALAR_LOOPS bool scatter_block(const PairBatch<D>& b, std::size_t begin, std::size_t end,
                                        ContactSlot<D>* slots, TangentialHistory<D>* histories) {
  bool runaway = false;
  for (std::size_t l = 0; l < end - begin; ++l) {
    const std::size_t s = begin + l;
    ContactSlot<D>& slot = slots[s];
    slot.force_on_first = load_vec<D>(b.force, l);
    slot.normal_cross_tangential = load_angular<D>(b.normal_cross_tangential, l);
    slot.normal_force = b.normal_force[l];
    slot.overlap = b.overlap[l];
    slot.sliding = b.sliding[l] != 0.0;
    histories[s].elastic_force = load_vec<D>(b.new_spring, l);
    histories[s].contact_radius = b.new_spring_radius[l];
    runaway = runaway || b.runaway[l] != 0.0;
  }
  return runaway;
}

/// Passes 1–3 for the listed pairs [begin, end) (end - begin <= kBlockPairs).
template <int D, FrictionRegime F>
bool evaluate_block(const PairForceInputs<D>& in, std::size_t begin, std::size_t end, PairBatch<D>& b,
                    ContactSlot<D>* slots, TangentialHistory<D>* histories) {
  const std::size_t padded = stage_block<D>(in, begin, end, histories, b);
  evaluate_lanes<D, F>(b, padded, in.law, in.history_dt, in.overlap_limit);
  return scatter_block<D>(b, begin, end, slots, histories);
}

template <int D, FrictionRegime F>
bool evaluate_all_blocks(const PairForceInputs<D>& in, ContactSlot<D>* slots, TangentialHistory<D>* histories) {
  const std::size_t m = in.pair_count;
  const std::size_t blocks = (m + kBlockPairs - 1) / kBlockPairs;
  bool runaway = false;
#pragma omp parallel reduction(|| : runaway) if (m > kParallelThreshold)
  {
    PairBatch<D> batch;  // one per thread, on its stack
#pragma omp for schedule(static)
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      const std::size_t begin = blk * kBlockPairs;
      const std::size_t end = begin + kBlockPairs < m ? begin + kBlockPairs : m;
      if (evaluate_block<D, F>(in, begin, end, batch, slots, histories)) runaway = true;
    }
  }
  return runaway;
}

}  // namespace

template <int D>
bool evaluate_pair_forces(const PairForceInputs<D>& in, ContactSlot<D>* slots, TangentialHistory<D>* histories) {
  switch (friction_regime(in.law)) {
    case FrictionRegime::frictionless:
      return evaluate_all_blocks<D, FrictionRegime::frictionless>(in, slots, histories);
    case FrictionRegime::coulomb:
      return evaluate_all_blocks<D, FrictionRegime::coulomb>(in, slots, histories);
    case FrictionRegime::unlimited:
      break;
  }
  return evaluate_all_blocks<D, FrictionRegime::unlimited>(in, slots, histories);
}

template bool evaluate_pair_forces<2>(const PairForceInputs<2>&, ContactSlot<2>*, TangentialHistory<2>*);
template bool evaluate_pair_forces<3>(const PairForceInputs<3>&, ContactSlot<3>*, TangentialHistory<3>*);

}  // namespace granjam
