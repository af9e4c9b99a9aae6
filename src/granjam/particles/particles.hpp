// Grain state as a structure of arrays: one array per field, indexed by grain.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granjam/geometry/vec.hpp"
#include "granjam/material/material.hpp"

namespace granjam {

template <int D>
struct Particles {
  std::vector<Vec<D>> position;              ///< centre [m], inside [0, L)
  std::vector<Vec<D>> velocity;              ///< peculiar velocity (relative to the affine flow) [m/s]
  std::vector<Angular<D>> angular_velocity;  ///< spin [rad/s]; 2D: about the plane normal
  std::vector<Vec<D>> force;                 ///< net force of the last force evaluation [N]
  std::vector<Angular<D>> torque;            ///< net torque of the last force evaluation [N m]
  std::vector<double> radius;                ///< [m]
  std::vector<double> mass;                  ///< sphere mass 4/3 pi R^3 rho, also in 2D [kg]
  std::vector<double> inverse_mass;
  std::vector<double> inverse_inertia;       ///< 1 / (2/5 m R^2)
  /// Stable identity of each grain: its index when it was added. The engine reorders grains
  /// spatially for cache locality (neighbor/spatial_order.hpp); `id` follows every grain.
  std::vector<std::uint32_t> id;

  std::size_t size() const { return position.size(); }

  /// Adds a grain at rest; mass and inertia follow from the radius and the density.
  void add(const Vec<D>& x, double r, double density) {
    position.push_back(x);
    velocity.push_back(Vec<D>{});
    angular_velocity.push_back(Angular<D>{});
    force.push_back(Vec<D>{});
    torque.push_back(Angular<D>{});
    radius.push_back(r);
    const double m = sphere_mass(r, density);
    mass.push_back(m);
    inverse_mass.push_back(1.0 / m);
    inverse_inertia.push_back(1.0 / sphere_moment_of_inertia(m, r));
    id.push_back(static_cast<std::uint32_t>(id.size()));
  }

  /// Calls f(array) for every per-grain array, always in this order (reordering, checkpoints).
  template <class F>
  void for_each_array(F&& f) { visit_arrays(*this, f); }
  template <class F>
  void for_each_array(F&& f) const { visit_arrays(*this, f); }

  /// Reorders every per-grain array: grain k of the result is grain order[k] of this one.
  void permute(const std::vector<std::uint32_t>& order) {
    for_each_array([&](auto& field) {
      auto copy = field;
      for (std::size_t k = 0; k < order.size(); ++k) field[k] = copy[order[k]];
    });
  }

  /// Grain indices sorted by stable id: the order in which files list the grains.
  std::vector<std::size_t> id_order() const {
    std::vector<std::size_t> order(size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    if (id.size() == size())
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
    return order;
  }

  /// Velocities, spins, forces and torques set to zero (a packing at rest).
  void set_at_rest() {
    std::fill(velocity.begin(), velocity.end(), Vec<D>{});
    std::fill(angular_velocity.begin(), angular_velocity.end(), Angular<D>{});
    std::fill(force.begin(), force.end(), Vec<D>{});
    std::fill(torque.begin(), torque.end(), Angular<D>{});
  }

  double max_radius() const {
    double m = 0.0;
    for (double r : radius) m = r > m ? r : m;
    return m;
  }

 private:
  template <class Self, class F>
  static void visit_arrays(Self& p, F& f) {
    f(p.position);
    f(p.velocity);
    f(p.angular_velocity);
    f(p.force);
    f(p.torque);
    f(p.radius);
    f(p.mass);
    f(p.inverse_mass);
    f(p.inverse_inertia);
    f(p.id);
  }
};

/// A rigid flat wall (infinitely stiff and massive), normal to `axis` at `position`. Grains
/// live on the side given by `side` (+1: x_axis > position, -1: x_axis < position).
struct Wall {
  int axis = 0;
  double position = 0.0;
  int side = 1;
};

}  // namespace granjam
