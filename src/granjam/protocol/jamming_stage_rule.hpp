// The stage rule of `granjam pack --jamming` (docs/protocol.md, "Compression only"): when the
// box compresses and when it rests. With e = (p_t - p) / p_t and tol the pressure tolerance:
//
//   compression -> relaxation   when e <= 0 (p >= p_t: hysteresis, the box stops at the target)
//   relaxation  -> compression  at a check of the static criteria, when e >= tol and either
//                               the packing has settled, KE <= (tol / 10)^2 U (its own pressure
//                               fluctuation, of order sqrt(KE / U), is then a tenth of the
//                               tolerance), or e >= e_now: unjammed at this volume, no need to wait
//   otherwise the stage stays.
// e_now is 10 tol under damped relaxation and 1/2 under FIRE. FIRE is a minimiser: its pressure
// falls towards that of the packing's energy minimum at this volume, and cutting the
// minimisation short at 10 tol is the chattering the gate exists to stop. Near jamming a packing
// of 10,000 frictionless spheres (3D) that damped dynamics held at p_t relaxed under FIRE at fixed
// volume from p_t to 0.002 p_t; recompressing each time it passed (1 - 10 tol) p_t kept it creeping
// (phi + 1e-5 per cycle) without ever settling. Below p_t / 2 its minimum lies below the target
// anyway, and the compression resumes.
#pragma once

#include "granjam/protocol/pack_protocol_stage.hpp"

namespace granjam {

/// The settling bound of the rule: KE <= (tol / 10)^2 U.
inline bool settled_for_recompression(double kinetic_energy, double elastic_energy, double tolerance) {
  return kinetic_energy <= 0.01 * tolerance * tolerance * elastic_energy;
}

/// e_now of the rule: 10 tol for damped relaxation, 1/2 for FIRE (`minimising`).
inline double immediate_recompression_error(double tolerance, bool minimising) {
  return minimising ? 0.5 : 10.0 * tolerance;
}

/// The stage after this control interval's pressure error. `settled()` is asked only when its
/// answer matters (it measures energies of the whole packing).
template <class Settled>
PackStage jamming_stage_after(PackStage stage, double error, double tolerance, bool at_check, bool minimising,
                              Settled&& settled) {
  if (error <= 0.0) return PackStage::relaxation;
  if (stage != PackStage::relaxation || !at_check || error < tolerance) return stage;
  if (error >= immediate_recompression_error(tolerance, minimising) || settled()) return PackStage::compression;
  return stage;
}

}  // namespace granjam
