#include "granjam/dynamics/pair_force_batch.hpp"

#include <cmath>
#include <cstdint>

#include "granjam/contact/contact_kinematics.hpp"
#include "granjam/util/parallel.hpp"

namespace granjam {
namespace {

constexpr std::size_t kBlockPairs = 128;  ///< listed pairs per block (a multiple of kLaneWidth)
static_assert(kBlockPairs % kLaneWidth == 0);
static_assert(kBlockPairs <= ContactArrays<3>::kUniformRow);

/// The kinematic inputs of one block's pairs as structure of arrays (one row per component, one
/// column per lane), plus the outputs that must not overwrite the contact arrays before the
/// large-twist pass has read the old springs. Uninitialised on purpose.
template <int D>
struct PairBatch {
  static constexpr int A = ContactArrays<D>::A;
  alignas(64) double separation[D][kBlockPairs];  ///< r = x_j - x_i (minimum image)
  alignas(64) double velocity[D][kBlockPairs];    ///< u = v_j - v_i + edot . r
  alignas(64) double spin_first[A][kBlockPairs];
  alignas(64) double spin_second[A][kBlockPairs];
  alignas(64) double radius_first[kBlockPairs];
  alignas(64) double radius_second[kBlockPairs];
  alignas(64) double new_spring[D][kBlockPairs];
  alignas(64) double new_spring_radius[kBlockPairs];
  alignas(64) double twist_angle[kBlockPairs];  ///< of touching pairs, else 0
  alignas(64) double runaway[kBlockPairs];      ///< 1: overlap beyond the limit, or NaN
};

/// Rows of the contact arrays from pair `begin` on: lane l is pair begin + l.
template <int D>
struct ContactRows {
  static constexpr int A = ContactArrays<D>::A;
  double* force[D];
  double* normal_cross_tangential[A];
  double* signed_normal_force;
  double* overlap;
  double* spring[D];
  double* spring_radius;
  const double* radius_eff;
  const double* mass_eff;

  ContactRows(ContactArrays<D>& c, std::size_t begin) {
    for (int k = 0; k < D; ++k) {
      force[k] = c.force.data() + k * c.stride + begin;
      spring[k] = c.spring.data() + k * c.stride + begin;
    }
    for (int k = 0; k < A; ++k) normal_cross_tangential[k] = c.normal_cross_tangential.data() + k * c.stride + begin;
    signed_normal_force = c.signed_normal_force.data() + begin;
    overlap = c.overlap.data() + begin;
    spring_radius = c.spring_radius.data() + begin;
    const std::size_t constants_begin = c.uniform_pair_constants ? 0 : begin;
    radius_eff = c.radius_eff.data() + constants_begin;
    mass_eff = c.mass_eff.data() + constants_begin;
  }
};

template <int D, class Rows>
GRANJAM_INLINE Vec<D> load_vec(const Rows& rows, std::size_t l) {
  Vec<D> v;
  for (int k = 0; k < D; ++k) v[k] = rows[k][l];
  return v;
}
template <int D, class Rows>
GRANJAM_INLINE void store_vec(Rows& rows, std::size_t l, const Vec<D>& v) {
  for (int k = 0; k < D; ++k) rows[k][l] = v[k];
}
template <int D, class Rows>
GRANJAM_INLINE Angular<D> load_angular(const Rows& rows, std::size_t l) {
  if constexpr (D == 3) return Vec<3>{{rows[0][l], rows[1][l], rows[2][l]}};
  else return rows[0][l];
}
template <int D, class Rows>
GRANJAM_INLINE void store_angular(Rows& rows, std::size_t l, const Angular<D>& a) {
  if constexpr (D == 3) {
    for (int k = 0; k < 3; ++k) rows[k][l] = a[k];
  } else {
    rows[0][l] = a;
  }
}
GRANJAM_INLINE double select(bool keep, double x) { return keep ? x : 0.0; }
template <int D>
GRANJAM_INLINE Vec<D> select(bool keep, const Vec<D>& v) {
  Vec<D> r;
  for (int k = 0; k < D; ++k) r[k] = keep ? v[k] : 0.0;
  return r;
}

/// Kinematics and contact law of lane l, the twist by the series or (exact_twist) by libm.
/// Pairs that do not touch (|r| >= R_i + R_j, the test of the neighbour list) are evaluated too
/// and their results replaced by zeros: no branch, so the loop over lanes vectorises.
template <int D, FrictionRegime F>
GRANJAM_INLINE void evaluate_lane(PairBatch<D>& b, const ContactRows<D>& c, std::size_t l, const ContactLawParams& law,
                                  double dt, double overlap_limit, bool exact_twist) {
  const Vec<D> r = load_vec<D>(b.separation, l);
  const double radius_i = b.radius_first[l], radius_j = b.radius_second[l];
  const double dist2 = dot(r, r);
  const double reach = radius_i + radius_j;
  const bool touching = dist2 < reach * reach;
  PairArms arms;
  const ContactKinematics<D> kin = pair_contact_kinematics<D>(
      r, load_vec<D>(b.velocity, l), load_angular<D>(b.spin_first, l), load_angular<D>(b.spin_second, l), radius_i,
      radius_j, c.radius_eff[l], c.mass_eff[l], arms);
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
  h.elastic_force = load_vec<D>(c.spring, l);
  h.contact_radius = c.spring_radius[l];
  const ContactForce<D> f = hertz_mindlin_law<D, F>(law, kin, dt, twist, h);
  store_vec<D>(c.force, l, select(touching, f.tangential_force - f.normal_force * kin.normal));
  store_angular<D>(c.normal_cross_tangential, l, select(touching, cross(kin.normal, f.tangential_force)));
  // F_n and the sliding flag in one row (ContactArrays::signed_normal_force).
  c.signed_normal_force[l] = select(touching, ContactArrays<D>::signed_normal(f.normal_force, f.sliding));
  c.overlap[l] = select(touching, kin.overlap);
  store_vec<D>(b.new_spring, l, select(touching, h.elastic_force));
  b.new_spring_radius[l] = select(touching, h.contact_radius);
  const double smaller = radius_i < radius_j ? radius_i : radius_j;
  const bool too_deep = touching & !(kin.overlap < overlap_limit * smaller);
  b.runaway[l] = (too_deep | std::isnan(dist2)) ? 1.0 : 0.0;
}

/// Pass 2 over lanes [0, lanes), lanes a multiple of kLaneWidth: vectorised, with the series
/// for the twist; touching lanes whose twist angle is beyond the series' range are redone with
/// libm's sin and cos. Then the new springs replace the old. True on a runaway.
template <int D, FrictionRegime F>
__attribute__((noinline)) bool evaluate_lanes(PairBatch<D>& b, const ContactRows<D> c, std::size_t lanes,
                                              const ContactLawParams law, double dt, double overlap_limit) {
  // c and law by value: their pointers and constants are loop invariants the compiler can keep in
  // registers (through references it would reload them, and address every lane by a gather).
#pragma GCC ivdep
  for (std::size_t l = 0; l < lanes; ++l) evaluate_lane<D, F>(b, c, l, law, dt, overlap_limit, false);
  if constexpr (D == 3 && F != FrictionRegime::frictionless) {
    for (std::size_t l = 0; l < lanes; ++l)
      if (!(std::fabs(b.twist_angle[l]) < kSmallTwistAngle))  // rare: spins of ~1e-3/dt
        evaluate_lane<D, F>(b, c, l, law, dt, overlap_limit, true);
  }
  double runaway = 0.0;
  for (std::size_t l = 0; l < lanes; ++l) {
    for (int k = 0; k < D; ++k) c.spring[k][l] = b.new_spring[k][l];
    c.spring_radius[l] = b.new_spring_radius[l];
    runaway += b.runaway[l];
  }
  return runaway != 0.0;
}

// Pass 1 reads the grains at scattered indices: vectorised, it would need gather instructions,
// which measured slower than scalar code here.
#if defined(__GNUC__) && !defined(__clang__)
#define GRANJAM_SCALAR_LOOPS __attribute__((optimize("no-tree-loop-vectorize")))
#else
#define GRANJAM_SCALAR_LOOPS
#endif

/// Pass 1: the listed pairs [begin, end) into lanes [0, end - begin), padded with lane 0.
template <int D>
GRANJAM_SCALAR_LOOPS std::size_t stage_block(const PairForceInputs<D>& in, std::size_t begin, std::size_t end,
                                             PairBatch<D>& b) {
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
  }
  // Padding lanes repeat lane 0 (finite inputs; their results land in the arrays' padding).
  const std::size_t padded = (lanes + kLaneWidth - 1) / kLaneWidth * kLaneWidth;
  for (std::size_t l = lanes; l < padded; ++l) {
    for (int k = 0; k < D; ++k) {
      b.separation[k][l] = b.separation[k][0];
      b.velocity[k][l] = b.velocity[k][0];
    }
    for (int k = 0; k < PairBatch<D>::A; ++k) {
      b.spin_first[k][l] = b.spin_first[k][0];
      b.spin_second[k][l] = b.spin_second[k][0];
    }
    b.radius_first[l] = b.radius_first[0];
    b.radius_second[l] = b.radius_second[0];
  }
  return padded;
}

template <int D, FrictionRegime F>
bool evaluate_all_blocks(const PairForceInputs<D>& in, ContactArrays<D>& contacts) {
  const std::size_t m = contacts.count;
  const std::size_t blocks = (m + kBlockPairs - 1) / kBlockPairs;
  bool runaway = false;
  BalancedSplit equal;
  BalancedSplit& split = in.split != nullptr ? *in.split : equal;
#pragma omp parallel reduction(|| : runaway) if (m > kParallelThreshold)
  {
    PairBatch<D> batch;  // one per thread, on its stack
    const BalancedShare share(split, blocks);  // contiguous blocks; the bits do not depend on it
    for (std::size_t blk = share.begin(); blk < share.end(); ++blk) {
      const std::size_t begin = blk * kBlockPairs;
      const std::size_t end = begin + kBlockPairs < m ? begin + kBlockPairs : m;
      const std::size_t padded = stage_block<D>(in, begin, end, batch);
      const ContactRows<D> rows(contacts, begin);
      if (evaluate_lanes<D, F>(batch, rows, padded, in.law, in.history_dt, in.overlap_limit)) runaway = true;
    }
  }
  split.update();
  return runaway;
}

}  // namespace

template <int D>
bool evaluate_pair_forces(const PairForceInputs<D>& in, ContactArrays<D>& contacts) {
  if (contacts.count == 0) return false;
  switch (friction_regime(in.law)) {
    case FrictionRegime::frictionless:
      return evaluate_all_blocks<D, FrictionRegime::frictionless>(in, contacts);
    case FrictionRegime::coulomb:
      return evaluate_all_blocks<D, FrictionRegime::coulomb>(in, contacts);
    case FrictionRegime::unlimited:
      break;
  }
  return evaluate_all_blocks<D, FrictionRegime::unlimited>(in, contacts);
}

template bool evaluate_pair_forces<2>(const PairForceInputs<2>&, ContactArrays<2>&);
template bool evaluate_pair_forces<3>(const PairForceInputs<3>&, ContactArrays<3>&);

}  // namespace granjam
