// Tangential springs across neighbour-list rebuilds (dynamics/engine.cpp, rebuild_neighbors).
//
// A rebuild changes the list, not the physics: with no time passing (refresh(), history_dt = 0)
// the force of every contact after a forced rebuild must equal the force without one. Above
// kSpatialSortThreshold (1024 grains) the rebuild also reorders the grains spatially, so a pair can
// change which of its grains is "first"; its stored elastic force (the force on the first grain)
// must then change sign (docs/models.md, M5: the spring belongs to the pair, not to the slot).
//
// The oracle is the engine without the rebuild, compared pair by pair through the stable grain
// ids. Two states are compared: the same state with and without a rebuild (every spring must
// survive), and the state rigidly translated through the periodic box before the rebuild. A rigid
// translation changes no force (every force depends on minimum-image differences of positions and
// on velocities only), but it moves grains across the cells of the spatial order, so that many
// pairs swap their order at the rebuild.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <utility>

#include "granjam/dynamics/engine.hpp"
#include "support/compressed_engine.hpp"

namespace granjam {
namespace {

constexpr double kFriction = 1.0;  // high: most contacts stick
/// kSpatialSortThreshold of dynamics/engine.cpp: from this many grains on, a rebuild reorders them.
constexpr std::size_t kReorderThreshold = 1024;

/// A frictional gas of 1500 grains under compression: about 2000 contacts, two thirds sticking.
Engine<3> loaded_frictional_state() {
  Engine<3> e = testing_support::compressed_frictional_engine<3>(1500, kFriction, 21);
  e.run(1200);
  return e;
}

struct PairForce {
  Vec<3> on_lower_id{};        ///< the total contact force on the grain of the lower id
  bool lower_id_first = true;  ///< the grain of the lower id is the slot's first grain
  double normal_force = 0.0;
  bool sliding = false;
};
using ForcesById = std::map<std::pair<std::uint32_t, std::uint32_t>, PairForce>;

/// Every touching pair of the last force evaluation, keyed by its grains' stable ids (lower first).
ForcesById forces_by_id(const Engine<3>& e) {
  ForcesById m;
  const auto& id = e.particles().id;
  const auto& c = e.contacts();
  for (std::size_t s = 0; s < e.neighbors().pair_count(); ++s) {
    if (!(c.overlap[s] > 0.0)) continue;
    std::uint32_t a = id[e.neighbors().first(s)], b = id[e.neighbors().second(s)];
    PairForce f{c.force_on_first(s), true, c.normal_force_of(s), c.sliding_of(s)};
    if (a > b) {
      std::swap(a, b);
      f.on_lower_id = -f.on_lower_id;
      f.lower_id_first = false;
    }
    m[{a, b}] = f;
  }
  return m;
}

/// Compares the contact forces of `reference` and `rebuilt` pair by pair; returns the number of
/// pairs whose first grain differs between the two (the pairs swapped by the rebuild).
std::size_t expect_same_forces(const ForcesById& reference, const ForcesById& rebuilt) {
  EXPECT_EQ(reference.size(), rebuilt.size());
  std::size_t changed = 0, swapped = 0, shown = 0;
  double worst = 0.0;
  for (const auto& [key, f] : reference) {
    const auto it = rebuilt.find(key);
    if (it == rebuilt.end()) {
      ADD_FAILURE() << "contact " << key.first << "-" << key.second << " lost by the rebuild";
      continue;
    }
    const PairForce& g = it->second;
    if (f.lower_id_first != g.lower_id_first) ++swapped;
    const double d = norm(g.on_lower_id - f.on_lower_id);
    worst = std::max(worst, d / norm(f.on_lower_id));
    if (d > 1e-9 * norm(f.on_lower_id)) {
      ++changed;
      if (shown++ < 5)
        ADD_FAILURE() << "contact " << key.first << "-" << key.second << (f.lower_id_first != g.lower_id_first ? " (swapped)" : "")
                      << ": |F| = " << norm(f.on_lower_id) << " N, changed by " << d / norm(f.on_lower_id)
                      << " relative";
    }
  }
  EXPECT_EQ(changed, 0u) << "of " << reference.size() << " contacts";
  std::cout << "[ info ] " << reference.size() << " contacts, " << swapped << " swapped by the rebuild, largest change "
            << worst << " relative\n";
  return swapped;
}

/// The state has what the test needs: many contacts whose tangential spring is loaded and sticks.
void expect_loaded_springs(const Engine<3>& e, const ForcesById& forces) {
  std::size_t sticking = 0;
  for (std::size_t s = 0; s < e.neighbors().pair_count(); ++s) {
    if (!(e.contacts().overlap[s] > 0.0) || e.contacts().sliding_of(s)) continue;
    const double ft = norm(slot_tangential_force(e, s));
    if (ft > 0.05 * kFriction * e.contacts().normal_force_of(s)) ++sticking;
  }
  EXPECT_GT(forces.size(), 500u);
  EXPECT_GT(sticking, forces.size() / 2) << "sticking contacts with a loaded spring, of " << forces.size();
}

TEST(spring_history, a_forced_rebuild_keeps_every_contact_force) {
  Engine<3> e = loaded_frictional_state();
  ASSERT_GE(e.particles().size(), kReorderThreshold);
  Engine<3> rebuilt = e;
  const std::uint64_t builds = e.neighbor_builds();
  e.refresh();
  ASSERT_EQ(e.neighbor_builds(), builds) << "refresh() rebuilt the list: the reference is not rebuild-free";
  rebuilt.rebuild_and_refresh();
  ASSERT_EQ(rebuilt.neighbor_builds(), builds + 1);
  const ForcesById reference = forces_by_id(e);
  expect_loaded_springs(e, reference);
  expect_same_forces(reference, forces_by_id(rebuilt));
}

TEST(spring_history, pairs_swapped_by_the_reorder_keep_their_force) {
  Engine<3> e = loaded_frictional_state();
  Engine<3> moved = e;
  // A rigid translation by an irregular fraction of the box on every axis; rebuild_and_refresh
  // wraps the positions back into the box.
  const Vec<3> L = e.box().lengths();
  const Vec<3> shift{{0.3711 * L[0], 0.2093 * L[1], 0.5437 * L[2]}};
  for (auto& x : moved.particles().position) x += shift;
  e.refresh();
  moved.rebuild_and_refresh();
  const ForcesById reference = forces_by_id(e);
  expect_loaded_springs(e, reference);
  const std::size_t swapped = expect_same_forces(reference, forces_by_id(moved));
  // The point of the translation: a good share of the pairs changed their first grain.
  EXPECT_GT(swapped, reference.size() / 5) << "pairs swapped by the reorder, of " << reference.size();
}

}  // namespace
}  // namespace granjam
