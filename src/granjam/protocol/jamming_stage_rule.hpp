// The stage rule of `granjam pack --jamming` (docs/protocol.md, "Compression only"): when the
// box compresses and when it rests. With e = (p_t - p) / p_t and tol the pressure tolerance:
//
//   compression -> relaxation   when e <= 0 (p >= p_t: hysteresis, the box stops at the target)
//   relaxation  -> compression  at a check of the static criteria, when e >= tol and either
//                               the packing has settled, KE <= (tol / 10)^2 U (its own pressure
//                               fluctuation, of order sqrt(KE / U), is then a tenth of the
//                               tolerance), or e >= 10 tol: unjammed at this volume, no need to wait
//   otherwise the stage stays.
// The same rule holds under damped and FIRE relaxation (docs/protocol.md records the variants
// that were measured against it).
#pragma once

#include "granjam/protocol/pack_protocol_stage.hpp"

namespace granjam {

/// The settling bound of the rule: KE <= (tol / 10)^2 U.
inline bool settled_for_recompression(double kinetic_energy, double elastic_energy, double tolerance) {
  return kinetic_energy <= 0.01 * tolerance * tolerance * elastic_energy;
}

/// The stage after this control interval's pressure error. `settled()` is asked only when its
/// answer matters (it measures energies of the whole packing).
template <class Settled>
PackStage jamming_stage_after(PackStage stage, double error, double tolerance, bool at_check, Settled&& settled) {
  if (error <= 0.0) return PackStage::relaxation;
  if (stage != PackStage::relaxation || !at_check || error < tolerance) return stage;
  if (error >= 10.0 * tolerance || settled()) return PackStage::compression;
  return stage;
}

}  // namespace granjam
