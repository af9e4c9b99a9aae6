// Step 2 of Engine::compute_forces: each grain sums the forces and torques of its slots in a
// fixed order (so the bits do not depend on the thread count), then its wall contacts and the
// background damping, then velocity Verlet's second half kick.
//
// This file is compiled without GCC's vectoriser (CMakeLists.txt): it vectorised the sums over a
// grain's own row with gather instructions, and the step was 5 % slower in 3D (docs/benchmarks.md).
// An optimize attribute on the function did not stop it.
#include "granjam/contact/contact_kinematics.hpp"
#include "granjam/dynamics/engine.hpp"

namespace granjam {

template <int D>
bool Engine<D>::gather_grains(std::size_t begin, std::size_t end, double history_dt, double half_kick) {
  const Vec<D>* x = particles_.position.data();
  const Vec<D>* v = particles_.velocity.data();
  const Angular<D>* w = particles_.angular_velocity.data();
  const double* radius = particles_.radius.data();
  const double* mass = particles_.mass.data();
  const double dt = history_dt;
  const double overlap_limit = settings_.max_overlap_fraction;
  const std::size_t n_walls = walls_.size();
  const double gamma_b = settings_.background_damping;
  // At mu = 0 every n x F_t is exactly (+-)0, and adding it to a torque that starts at +0 keeps
  // +0: skipping the torque rows gives the same bits without reading them.
  const bool pair_torques = settings_.friction != 0.0;
  bool wall_runaway = false;
  for (std::size_t p = begin; p < end; ++p) {
    Vec<D> force{};
    Angular<D> torque{};
    // Grain p's slots in increasing slot order, a fixed order: those where it is the second
    // grain (pairs (a, p), a < p: rows before p's), then its own row, contiguous. -F on the
    // second grain, +F on the first.
    for (std::size_t q = neighbors_.seconds_begin(p); q < neighbors_.seconds_end(p); ++q) {
      const std::size_t s = neighbors_.second_slot(q);
      force -= contacts_.force_on_first(s);
      if (pair_torques) torque += (radius[p] - 0.5 * contacts_.overlap[s]) * contacts_.normal_cross_tangential_of(s);
    }
    for (std::size_t s = neighbors_.row_begin(p); s < neighbors_.row_begin(p + 1); ++s) {
      force += contacts_.force_on_first(s);
      // (M8): torque (R_p - delta/2) n x F_t on either grain of the pair.
      if (pair_torques) torque += (radius[p] - 0.5 * contacts_.overlap[s]) * contacts_.normal_cross_tangential_of(s);
    }
    for (std::size_t wi = 0; wi < n_walls; ++wi) {
      const Wall& wall = walls_[wi];
      WallContact<D>& c = wall_contacts_[p * n_walls + wi];
      const double overlap = radius[p] - wall.side * (x[p][wall.axis] - wall.position);
      if (!(overlap > 0.0)) {
        c = WallContact<D>{};
        continue;
      }
      if (!(overlap < overlap_limit * radius[p])) wall_runaway = true;
      Vec<D> normal{};
      normal[wall.axis] = -wall.side;  // from the grain towards the wall
      double arm = 0.0;
      const ContactKinematics<D> k =
          wall_contact_kinematics<D>(normal, overlap, GrainView<D>{v[p], w[p], radius[p], mass[p]}, arm);
      const ContactForce<D> f = hertz_mindlin_contact(wall_law_, k, dt, c.history);
      c.force = f.tangential_force - f.normal_force * k.normal;
      c.torque = arm * cross(k.normal, f.tangential_force);
      c.normal_force = f.normal_force;
      c.overlap = overlap;
      c.sliding = f.sliding;
      force += c.force;
      torque += c.torque;
    }
    if (gamma_b > 0.0) {
      force -= (gamma_b * mass[p]) * v[p];
      torque -= (gamma_b / particles_.inverse_inertia[p]) * w[p];
    }
    particles_.force[p] = force;
    particles_.torque[p] = torque;
    if (half_kick != 0.0) {  // velocity Verlet's second half kick, fused into the gather
      particles_.velocity[p] += (half_kick * particles_.inverse_mass[p]) * force;
      particles_.angular_velocity[p] += (half_kick * particles_.inverse_inertia[p]) * torque;
    }
  }
  return wall_runaway;
}

template bool Engine<2>::gather_grains(std::size_t, std::size_t, double, double);
template bool Engine<3>::gather_grains(std::size_t, std::size_t, double, double);

}  // namespace granjam
