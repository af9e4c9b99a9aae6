#include "granjam/dynamics/engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "granjam/contact/contact_kinematics.hpp"
#include "granjam/contact/restitution_map.hpp"
#include "granjam/io/binary_stream.hpp"
#include "granjam/material/validate.hpp"
#include "granjam/neighbor/spatial_order.hpp"
#include "granjam/setup/box_capacity.hpp"
#include "granjam/util/errors.hpp"
#include "granjam/util/memory.hpp"
#include "granjam/util/parallel.hpp"

namespace granjam {

// Systems at least this large are reordered spatially at every neighbour-list build.
constexpr std::size_t kSpatialSortThreshold = 1024;

void validate(const EngineSettings& s) {
  validate_material(s.material, "--youngs-modulus", "--poisson", "--density");
  require_friction("--mu", s.friction);
  require_restitution("--restitution", s.restitution);
  if (s.damping_coefficient) require_non_negative("--damping-coefficient", *s.damping_coefficient);
  if (s.tangential_damping_factor) require_non_negative("--tangential-damping-factor", *s.tangential_damping_factor);
  require_positive("--time-step", s.time_step);
  if (s.skin) require_positive("--skin", *s.skin);
  require_non_negative("--background-damping", s.background_damping);
  if (!(s.max_overlap_fraction > 0.0 && s.max_overlap_fraction <= 1.0))
    throw InputError("--max-overlap", fmt::format("must lie in (0, 1] (got {})", s.max_overlap_fraction));
}

double EngineSettings::normal_damping_coefficient() const {
  return damping_coefficient ? *damping_coefficient : damping_from_restitution(restitution);
}

double EngineSettings::collision_restitution() const {
  return damping_coefficient ? restitution_from_damping(*damping_coefficient) : restitution;
}

template <int D>
Engine<D>::Engine(const EngineSettings& settings, const PeriodicBox<D>& box, Particles<D> particles,
                  std::vector<Wall> walls)
    : settings_(settings), box_(box), particles_(std::move(particles)), walls_(std::move(walls)) {
  validate(settings_);
  if (particles_.size() < 1) throw InputError("--n", "needs at least one grain");
  for (int k = 0; k < D; ++k) require_positive("box", box_.lengths()[k]);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    require_positive("--radius", particles_.radius[i]);
    for (int k = 0; k < D; ++k) require_finite("position", particles_.position[i][k]);
    particles_.position[i] = box_.wrap(particles_.position[i]);
  }
  for (const Wall& w : walls_)
    if (w.axis < 0 || w.axis >= D || (w.side != 1 && w.side != -1)) throw InputError("wall", "axis or side out of range");
  if (!settings_.skin) settings_.skin = default_skin(particles_.max_radius());

  const double alpha = settings_.normal_damping_coefficient();
  pair_law_ = ContactLawParams::make(effective_moduli(settings_.material, settings_.material), alpha, settings_.friction);
  wall_law_ = ContactLawParams::make(effective_moduli_with_rigid_wall(settings_.material), alpha, settings_.friction);
  if (settings_.tangential_damping_factor) {
    pair_law_.tangential_damping_ratio = *settings_.tangential_damping_factor;
    wall_law_.tangential_damping_ratio = *settings_.tangential_damping_factor;
  }
  wall_contacts_.assign(particles_.size() * walls_.size(), WallContact<D>{});
  rebuild_neighbors();
  compute_forces(0.0, 0.0);
}

template <int D>
void Engine<D>::set_time_step(double dt) {
  require_positive("--time-step", dt);
  settings_.time_step = dt;
}

template <int D>
void Engine<D>::refresh() {
  for (auto& x : particles_.position) x = box_.wrap(x);
  displacement_bound_ = std::numeric_limits<double>::infinity();  // the caller may have moved grains
  if (list_needs_rebuild()) rebuild_neighbors();
  compute_forces(0.0, 0.0);
}

template <int D>
void Engine<D>::rebuild_and_refresh() {
  for (auto& x : particles_.position) x = box_.wrap(x);
  rebuild_neighbors();
  compute_forces(0.0, 0.0);
}

template <int D>
std::string Engine<D>::blow_up_hint() const {
  return fmt::format("{} (time step {:.3g} s)", settings_.blow_up_advice, settings_.time_step);
}

template <int D>
bool Engine<D>::list_needs_rebuild() const {
  // The skip is exact: the bound is at least d_max, so a skipped check would have said no.
  if (box_.lengths() == bound_lengths_ && 2.0 * displacement_bound_ < neighbors_.rebuild_margin(box_)) return false;
  try {
    double d_max = 0.0;
    if (neighbors_.needs_rebuild(particles_.position, box_, rebuild_check_split_, &d_max)) return true;
    displacement_bound_ = d_max;
    bound_lengths_ = box_.lengths();
    return false;
  } catch (const BlowUpError& e) {  // the list does not know the step
    throw BlowUpError(fmt::format("blow-up at step {}: {}; {}", step_, e.what(), blow_up_hint()));
  }
}

template <int D>
void Engine<D>::rebuild_neighbors() {
  const std::size_t n = particles_.size();
  // Memory: the rebuild never holds more than the steady state (measured in docs/benchmarks.md).
  // Only the springs survive it (the forces are recomputed right after); the new list's springs
  // are filled while the old list exists, then the old list and springs go, then the rest of the
  // new contact arrays is allocated.
  contacts_.release_all_but_springs();
  // Grains reordered by cell for cache locality; new_place[old grain] is its new index.
  std::vector<std::uint32_t> new_place;
  if (n >= kSpatialSortThreshold) {
    const auto order = spatial_order(particles_.position, box_, VerletList<D>::cutoff_for(particles_.max_radius(), *settings_.skin));
    new_place.resize(n);
    for (std::size_t k = 0; k < n; ++k) new_place[order[k]] = static_cast<std::uint32_t>(k);
    particles_.permute(order);
    if (!walls_.empty()) {
      const std::vector<WallContact<D>> old = wall_contacts_;
      const std::size_t w = walls_.size();
      for (std::size_t k = 0; k < n; ++k)
        for (std::size_t q = 0; q < w; ++q) wall_contacts_[k * w + q] = old[order[k] * w + q];
    }
  }
  VerletList<D> fresh;
  fresh.build(particles_.position, particles_.radius, box_, *settings_.skin);
  // Carry every tangential history over to the new slots.
  ContactArrays<D> carried;
  carried.assign_springs_zero(fresh.pair_count());
  if (neighbors_.pair_count() > 0 && new_place.empty()) {
    // Same grain order: both lists are sorted by (i, j); merge row by row.
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t o = neighbors_.row_begin(i);
      const std::size_t o_end = neighbors_.row_begin(i + 1);
      for (std::size_t s = fresh.row_begin(i); s < fresh.row_begin(i + 1); ++s) {
        while (o < o_end && neighbors_.second(o) < fresh.second(s)) ++o;
        if (o < o_end && neighbors_.second(o) == fresh.second(s)) carried.set_history(s, contacts_.history(o));
      }
    }
  } else if (neighbors_.pair_count() > 0) {
    // Reordered grains: find each live history's pair in its new row. The stored force is the
    // force on the first grain, so it changes sign when the pair's order flips.
    for (std::size_t s = 0; s < neighbors_.pair_count(); ++s) {
      TangentialHistory<D> h = contacts_.history(s);
      if (h.contact_radius == 0.0) continue;
      std::uint32_t a = new_place[neighbors_.first(s)], b = new_place[neighbors_.second(s)];
      if (a > b) {
        std::swap(a, b);
        h.elastic_force = -h.elastic_force;
      }
      for (std::size_t t = fresh.row_begin(a); t < fresh.row_begin(a + 1); ++t)
        if (fresh.second(t) == static_cast<int>(b)) {
          carried.set_history(t, h);
          break;
        }
    }
  }
  neighbors_ = std::move(fresh);   // frees the old list
  contacts_ = std::move(carried);  // frees the old springs
  contacts_.assign_state_zero();
  contacts_.set_pair_constants(neighbors_.first_data(), neighbors_.second_data(), particles_.radius.data(),
                               particles_.mass.data());
  views_valid_ = false;
  ++neighbor_builds_;
  displacement_bound_ = 0.0;
  bound_lengths_ = box_.lengths();
}

template <int D>
void Engine<D>::compute_forces(double history_dt, double half_kick) {
  const Vec<D>* x = particles_.position.data();
  const Vec<D>* v = particles_.velocity.data();
  const Angular<D>* w = particles_.angular_velocity.data();
  const double* radius = particles_.radius.data();
  const double* mass = particles_.mass.data();
  const int* first = neighbors_.first_data();
  const int* second = neighbors_.second_data();
  const double dt = history_dt;
  const double overlap_limit = settings_.max_overlap_fraction;
  const std::size_t m = contacts_.count;

  // 1. Every listed pair once, into its own slot (dynamics/pair_force_batch.hpp).
  PairForceInputs<D> pairs;
  pairs.position = x;
  pairs.velocity = v;
  pairs.angular_velocity = w;
  pairs.radius = radius;
  pairs.mass = mass;
  pairs.first = first;
  pairs.second = second;
  pairs.box = box_;
  pairs.law = pair_law_;
  pairs.history_dt = dt;
  pairs.overlap_limit = overlap_limit;
  pairs.split = &force_split_;
  const bool runaway = evaluate_pair_forces<D>(pairs, contacts_);
  views_valid_ = false;
  if (runaway) {
    // Name the grains by their stable ids (the engine reorders grains internally).
    for (std::size_t s = 0; s < m; ++s) {
      const int i = first[s], j = second[s];
      const double ratio = contacts_.overlap[s] / std::fmin(radius[i], radius[j]);
      if (!(ratio < overlap_limit))
        throw BlowUpError(fmt::format(
            "blow-up at step {}: grains {} and {} overlap by {:.3g} of the smaller radius (limit {}); {}", step_,
            particles_.id[i], particles_.id[j], ratio, overlap_limit, blow_up_hint()));
    }
    throw BlowUpError(fmt::format("blow-up at step {}: a grain position became NaN; {}", step_, blow_up_hint()));
  }

  // 2. Each grain gathers its slots in slot order, then its wall contacts and damping
  // (dynamics/grain_gather.cpp).
  const std::size_t n = particles_.size();
  bool wall_runaway = false;
#pragma omp parallel reduction(|| : wall_runaway) if (n > kParallelThreshold)
  {
    const BalancedShare share(gather_split_, n);
    wall_runaway = gather_grains(share.begin(), share.end(), dt, half_kick);
  }
  gather_split_.update();
  if (wall_runaway)
    throw BlowUpError(fmt::format("blow-up at step {}: a grain overlaps a wall by more than {} of its radius; {}",
                                  step_, overlap_limit, blow_up_hint()));
}

template <int D>
void Engine<D>::kick_and_drift(double dt) {
  auto& p = particles_;
  const std::size_t n = p.size();
  const double half_dt = 0.5 * dt;
  const Vec<D> stretch = box_.deformation_factors(dt);
  bool deforming = false;
  for (int k = 0; k < D; ++k) deforming = deforming || stretch[k] != 1.0;
  const bool outside_change = box_.lengths() != bound_lengths_;  // the box changed by another hand
  if (deforming) box_.scale_lengths(stretch);
  // The largest |v| of the drift, for the displacement bound; the sum of squares only tells
  // whether every speed is finite (its order does not matter).
  double max_speed2 = 0.0, sum_speed2 = 0.0;
#pragma omp parallel reduction(max : max_speed2) reduction(+ : sum_speed2) if (n > kParallelThreshold)
  {
    const BalancedShare share(drift_split_, n);
    for (std::size_t i = share.begin(); i < share.end(); ++i) {
      p.velocity[i] += (half_dt * p.inverse_mass[i]) * p.force[i];
      p.angular_velocity[i] += (half_dt * p.inverse_inertia[i]) * p.torque[i];
      const double v2 = dot(p.velocity[i], p.velocity[i]);
      max_speed2 = v2 > max_speed2 ? v2 : max_speed2;
      sum_speed2 += v2;
      Vec<D> xi = p.position[i] + dt * p.velocity[i];
      if (deforming) xi = hadamard(xi, stretch);  // affine remap: x -> x L(t+dt)/L(t)
      p.position[i] = box_.wrap_after_step(xi);
    }
  }
  drift_split_.update();
  // Displacement bound: d <- (d + dt |v|) max(1, stretch); a relative 1e-12 covers the rounding
  // of this update, far below the skin's margin.
  double growth = 1.0;
  for (int k = 0; k < D; ++k) growth = std::fmax(growth, stretch[k]);
  if (outside_change || !std::isfinite(sum_speed2))
    displacement_bound_ = std::numeric_limits<double>::infinity();
  else
    displacement_bound_ = (displacement_bound_ + dt * std::sqrt(max_speed2)) * growth * (1.0 + 1e-12);
  bound_lengths_ = box_.lengths();
}

template <int D>
void Engine<D>::step() {
  const double dt = settings_.time_step;
  kick_and_drift(dt);  // first half kick, then the drift
  ++step_;
  time_ += dt;
  if (list_needs_rebuild()) rebuild_neighbors();
  compute_forces(dt, 0.5 * dt);  // forces, then the second half kick
}

template <int D>
void Engine<D>::run(std::uint64_t steps) {
  for (std::uint64_t s = 0; s < steps; ++s) step();
}

template <int D>
const std::vector<ContactSlot<D>>& Engine<D>::slots() const {
  if (!views_valid_) {
    contacts_.to_records(slot_view_, history_view_);
    views_valid_ = true;
  }
  return slot_view_;
}

template <int D>
const std::vector<TangentialHistory<D>>& Engine<D>::histories() const {
  slots();  // assembles both views
  return history_view_;
}

template <int D>
std::size_t Engine<D>::memory_bytes() const {
  const auto bytes = [](const auto& v) { return capacity_bytes(v); };
  std::size_t grains = 0;
  particles_.for_each_array([&](const auto& field) { grains += bytes(field); });
  return grains + contacts_.memory_bytes() + bytes(wall_contacts_) + neighbors_.memory_bytes();
}

template <int D>
void Engine<D>::save_state(io::BinaryWriter& out) const {
  out.put<std::int32_t>(D);
  out.put(box_.lengths());
  out.put(box_.strain_rate());
  particles_.for_each_array([&](const auto& field) { out.put_vector(field); });
  neighbors_.save_state(out);
  // The checkpoint keeps one ContactSlot and one TangentialHistory per listed pair (transient
  // copies, not the cached views).
  std::vector<ContactSlot<D>> slots;
  std::vector<TangentialHistory<D>> histories;
  contacts_.to_records(slots, histories);
  out.put_vector(slots);
  out.put_vector(histories);
  out.put<std::uint64_t>(walls_.size());
  out.put_vector(wall_contacts_);
  out.put(settings_.time_step);
  out.put(settings_.background_damping);
  out.put(time_);
  out.put(step_);
  out.put(neighbor_builds_);
}

template <int D>
void Engine<D>::read_grains(io::BinaryReader& in, PeriodicBox<D>& box, Particles<D>& p) {
  if (in.get<std::int32_t>() != D) throw std::runtime_error("the checkpoint is for another dimension");
  box = PeriodicBox<D>(in.get<Vec<D>>());
  box.set_strain_rate(in.get<Vec<D>>());
  p.for_each_array([&](auto& field) { in.get_vector(field); });
  p.for_each_array([&](const auto& field) {
    if (field.size() != p.position.size()) throw std::runtime_error("grain arrays of different lengths");
  });
}

template <int D>
void Engine<D>::restore_dynamics(io::BinaryReader& in) {
  const std::size_t n = particles_.size();
  neighbors_.restore_state(in, n);
  std::vector<ContactSlot<D>> slots;
  std::vector<TangentialHistory<D>> histories;
  in.get_vector(slots);
  in.get_vector(histories);
  if (slots.size() != neighbors_.pair_count() || histories.size() != neighbors_.pair_count())
    throw std::runtime_error("contact slots do not match the neighbour list");
  contacts_.from_records(slots, histories);
  contacts_.set_pair_constants(neighbors_.first_data(), neighbors_.second_data(), particles_.radius.data(),
                               particles_.mass.data());
  views_valid_ = false;
  if (in.get<std::uint64_t>() != walls_.size()) throw std::runtime_error("the checkpoint has other walls");
  in.get_vector(wall_contacts_);
  if (wall_contacts_.size() != n * walls_.size()) throw std::runtime_error("wall contacts do not match the grains");
  in.get(settings_.time_step);
  in.get(settings_.background_damping);
  in.get(time_);
  in.get(step_);
  in.get(neighbor_builds_);
  displacement_bound_ = std::numeric_limits<double>::infinity();  // the first check is exact
}

template <int D>
void Engine<D>::restore_state(io::BinaryReader& in) {
  read_grains(in, box_, particles_);
  restore_dynamics(in);
}

template <int D>
Engine<D> Engine<D>::from_state(const EngineSettings& settings, io::BinaryReader& in, std::vector<Wall> walls) {
  PeriodicBox<D> box;
  Particles<D> grains;
  read_grains(in, box, grains);
  Engine<D> e(settings, box, grains, std::move(walls));
  // The constructor may have reordered the grains: put back the saved order and box.
  e.box_ = box;
  e.particles_ = std::move(grains);
  e.restore_dynamics(in);
  return e;
}

template <int D>
void Engine<D>::set_background_damping(double rate) {
  require_non_negative("--background-damping", rate);
  settings_.background_damping = rate;
}

template class Engine<2>;
template class Engine<3>;

}  // namespace granjam
