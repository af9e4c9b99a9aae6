// The discrete-element engine: grains in a periodic deforming box (plus optional rigid walls),
// Hertz–Mindlin–Coulomb contacts, velocity-Verlet integration of translation and rotation.
//
// Determinism: every contact is evaluated once into its own slot; each grain then gathers its
// slots in a fixed (slot) order. No atomics, no thread-dependent order: the same inputs give the
// same bits for any number of OpenMP threads.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "granjam/contact/hertz_mindlin.hpp"
#include "granjam/dynamics/pair_force_batch.hpp"
#include "granjam/geometry/periodic_box.hpp"
#include "granjam/material/material.hpp"
#include "granjam/neighbor/verlet_list.hpp"
#include "granjam/particles/particles.hpp"

namespace granjam {
namespace io {
class BinaryWriter;
class BinaryReader;
}  // namespace io

/// Run-constant settings of the engine, in SI units. Names in errors are the CLI's option names.
struct EngineSettings {
  Material material = Material::glass();
  double friction = 0.3;             ///< mu in [0, inf]
  double restitution = 0.5;          ///< e in (0, 1], mapped to the Tsuji alpha (restitution_map.hpp)
  /// The Tsuji alpha itself, instead of the restitution (to match another code's coefficient).
  std::optional<double> damping_coefficient;
  /// gamma_t / gamma_n; default sqrt(k_t / k_n) = sqrt(6 G*/E*), the same damping ratio (M6).
  std::optional<double> tangential_damping_factor;
  double time_step = 0.0;            ///< [s], > 0 (see time_step_advisor.hpp for the default)
  std::optional<double> skin;        ///< Verlet skin [m]; default 0.2 R_max
  double background_damping = 0.0;   ///< rate gamma_b [1/s] of F = -gamma_b m c, T = -gamma_b I omega
  double max_overlap_fraction = 0.1; ///< blow-up limit on delta / min(R_i, R_j)
  /// What a blow-up message advises, in the caller's options (granjam impact has no --time-step);
  /// the message adds the time step in use. Not part of the state.
  std::string blow_up_advice = "the loading is too fast, or the time step too long, for these contacts";

  /// The Tsuji alpha the contacts use: damping_coefficient, or the alpha of `restitution`.
  double normal_damping_coefficient() const;
  /// The restitution of a head-on collision under that alpha: `restitution`, or e(alpha) when
  /// damping_coefficient is set (what a packing file records as its `restitution`).
  double collision_restitution() const;
};

/// Throws InputError naming the offending option.
void validate(const EngineSettings& s);

/// State of one grain–wall pair after the last force evaluation.
template <int D>
struct WallContact {
  Vec<D> force{};
  Angular<D> torque{};
  double normal_force = 0.0;
  double overlap = 0.0;
  bool sliding = false;
  TangentialHistory<D> history{};
};

template <int D>
class Engine {
 public:
  Engine(const EngineSettings& settings, const PeriodicBox<D>& box, Particles<D> particles,
         std::vector<Wall> walls = {});

  /// One velocity-Verlet step: half kick, drift (with the affine box deformation), forces, half kick.
  void step();
  void run(std::uint64_t steps);

  /// Recomputes forces after the caller changed the state (positions, velocities, box); no time
  /// passes, so the tangential springs are carried onto the new geometry but not incremented.
  void refresh();
  /// refresh() with a neighbour-list rebuild whether or not one is due (benchmarks of the
  /// rebuild's cost and memory peak: granjam bench --rebuild-every).
  void rebuild_and_refresh();

  const Particles<D>& particles() const { return particles_; }
  /// Mutable grain state; call refresh() after changing it.
  Particles<D>& particles() { return particles_; }
  const PeriodicBox<D>& box() const { return box_; }
  PeriodicBox<D>& box() { return box_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const EngineSettings& settings() const { return settings_; }
  const ContactLawParams& pair_law() const { return pair_law_; }
  const ContactLawParams& wall_law() const { return wall_law_; }

  double time() const { return time_; }
  std::uint64_t step_count() const { return step_; }
  double time_step() const { return settings_.time_step; }
  void set_time_step(double dt);

  const VerletList<D>& neighbors() const { return neighbors_; }
  /// Bytes held by the engine's arrays (grains, slots, histories, neighbour list), capacities.
  std::size_t memory_bytes() const;
  /// Neighbour-list builds so far, the first one included.
  std::uint64_t neighbor_builds() const { return neighbor_builds_; }
  /// The contact state of every listed pair (structure of arrays, as the force loop keeps it).
  const ContactArrays<D>& contacts() const { return contacts_; }
  /// The same as one ContactSlot per listed pair, assembled on first use after each change.
  const std::vector<ContactSlot<D>>& slots() const;
  /// The tangential springs of the listed pairs, assembled on first use after each change.
  const std::vector<TangentialHistory<D>>& histories() const;
  /// Checkpoints: the whole dynamic state (grains in their current order with forces, box and
  /// strain rate, neighbour list, slots, tangential histories, wall contacts, time step, clock),
  /// so that a restored engine continues with the same bits as the saved one.
  void save_state(io::BinaryWriter& out) const;
  /// Restores a state saved by an engine built with the same settings, replacing this one's.
  /// Throws std::runtime_error when the saved state does not fit (other dimension, walls).
  void restore_state(io::BinaryReader& in);
  /// A new engine with `settings` and `walls` continuing a saved state.
  static Engine from_state(const EngineSettings& settings, io::BinaryReader& in, std::vector<Wall> walls = {});

  /// Background damping rate gamma_b [1/s] from the next step on.
  void set_background_damping(double rate);

  /// Grain–wall state of grain p and wall w.
  const WallContact<D>& wall_contact(std::size_t p, std::size_t w) const { return wall_contacts_[p * walls_.size() + w]; }

 private:
  void rebuild_neighbors();
  /// The end of every blow-up message: the caller's advice and the time step in use.
  std::string blow_up_hint() const;
  /// VerletList::needs_rebuild, with the step named in a blow-up; skipped while the displacement
  /// bound shows that no grain can have moved far enough (the same answer, without the pass).
  bool list_needs_rebuild() const;
  /// Forces, torques and slots at the current state. The tangential springs advance by
  /// v_s * history_dt: the time step inside step(), 0 for an evaluation where no time passed
  /// (construction, refresh()), so that re-evaluating a state never adds slip. A non-zero
  /// `half_kick` then applies velocity Verlet's second half kick with the new forces.
  void compute_forces(double history_dt, double half_kick);
  /// Step 2 of compute_forces for grains [begin, end): each sums its slots in slot order, then its
  /// wall contacts and the background damping. True when a grain overlaps a wall beyond the limit.
  bool gather_grains(std::size_t begin, std::size_t end, double history_dt, double half_kick);
  /// First half kick and drift (with the affine remap and the periodic wrap) in one pass; then
  /// the displacement bound.
  void kick_and_drift(double dt);
  /// The first part of a saved state: box and grains.
  static void read_grains(io::BinaryReader& in, PeriodicBox<D>& box, Particles<D>& p);
  /// The rest of a saved state, for these grains.
  void restore_dynamics(io::BinaryReader& in);

  EngineSettings settings_;
  PeriodicBox<D> box_;
  Particles<D> particles_;
  std::vector<Wall> walls_;
  ContactLawParams pair_law_, wall_law_;
  VerletList<D> neighbors_;
  ContactArrays<D> contacts_;
  /// Views of contacts_ for slots() and histories(); emptied (invalid) whenever contacts_ changes.
  mutable std::vector<ContactSlot<D>> slot_view_;
  mutable std::vector<TangentialHistory<D>> history_view_;
  mutable bool views_valid_ = false;
  std::vector<WallContact<D>> wall_contacts_;
  /// Thread shares of the per-step loops, sized by measured speed (util/balanced_split.hpp);
  /// they move work between threads, never the results.
  BalancedSplit force_split_, gather_split_, drift_split_;
  mutable BalancedSplit rebuild_check_split_;
  /// An upper bound on every grain's displacement since the list's build, relative to the affine
  /// flow: the last exact d_max plus dt max|v| of each drift since, times the box's stretch
  /// where it grows; +inf when unknown (after refresh(), a restore, an outside change of the box).
  mutable double displacement_bound_ = std::numeric_limits<double>::infinity();
  /// The box lengths after the last drift, to notice outside changes of the box.
  mutable Vec<D> bound_lengths_{};
  double time_ = 0.0;
  std::uint64_t step_ = 0;
  std::uint64_t neighbor_builds_ = 0;
};

/// Tangential force on the first grain of slot s of the last force evaluation: the slot holds
/// F on i = F_t - F_n n, with n the unit vector from i to j (minimum image).
template <int D>
Vec<D> slot_tangential_force(const Engine<D>& e, std::size_t s) {
  const auto& x = e.particles().position;
  const Vec<D> r = e.box().minimum_image(x[e.neighbors().second(s)] - x[e.neighbors().first(s)]);
  return e.contacts().force_on_first(s) + e.contacts().normal_force_of(s) * (r * (1.0 / norm(r)));
}

extern template class Engine<2>;
extern template class Engine<3>;

}  // namespace granjam
