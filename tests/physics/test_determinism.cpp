// Thread-count independence of the engine (dynamics/engine.hpp, "Determinism"): every contact
// is evaluated into its own slot and every grain gathers its slots in a fixed order, so a run is
// a deterministic function of its inputs; the number of OpenMP threads must not change a single
// bit of the trajectory. Granular gases are chaotic (a one-ulp difference grows by orders of
// magnitude within a few collisions), so bitwise equality after a few hundred steps of a
// colliding, compressed frictional gas is a sharp test of a thread-dependent summation order,
// a race, or a thread-dependent neighbour list.
#include <gtest/gtest.h>

#include "support/dimensions.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/observables.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/setup/random_gas.hpp"

namespace granjam {
namespace {

constexpr double kRadius = kDefaultRadius;  // [m]

/// A frictional (mu 0.3, e 0.5) gas with random velocities and spins in a box compressed
/// isotropically at rate -edot, so that collisions are frequent, contacts last, and the
/// neighbour list is rebuilt during the run. The time step is advised for the thermal approach
/// speed plus the affine approach speed across a contact.
template <int D>
Engine<D> make_gas(std::size_t n, double phi, double speed, double edot, std::uint64_t seed) {
  const Material glass = Material::glass();
  GasState<D> gas = random_gas<D>(n, kRadius, glass.density, phi, seed);
  std::mt19937_64 rng(seed + 1);
  randomize_velocities(gas.particles, speed, rng);
  for (auto& w : gas.particles.angular_velocity) {
    if constexpr (D == 2) {
      w = speed / kRadius * (2.0 * uniform01(rng) - 1.0);
    } else {
      for (int k = 0; k < 3; ++k) w[k] = speed / kRadius * (2.0 * uniform01(rng) - 1.0);
    }
  }
  gas.box.set_isotropic_strain_rate(-edot);
  EngineSettings s;
  s.material = glass;
  s.friction = 0.3;
  s.restitution = 0.5;
  const double approach = 2.0 * std::sqrt(static_cast<double>(D)) * 2.0 * speed + edot * 2.0 * kRadius;
  s.time_step = advise_time_step(glass, kRadius, approach, 0.0).time_step;
  return Engine<D>(s, gas.box, std::move(gas.particles));
}

/// Empty when the two arrays hold the same bytes, otherwise the first differing element.
template <typename T>
std::string first_difference(const std::vector<T>& a, const std::vector<T>& b) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (a.size() != b.size()) return "sizes differ: " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(T)) != 0) return "first difference at element " + std::to_string(i);
  return {};
}

#ifdef _OPENMP
/// Restores the OpenMP thread count when the test ends, whatever happens in between.
class ThreadCountGuard {
 public:
  ThreadCountGuard() : saved_(omp_get_max_threads()) {}
  ~ThreadCountGuard() { omp_set_num_threads(saved_); }
  ThreadCountGuard(const ThreadCountGuard&) = delete;
  ThreadCountGuard& operator=(const ThreadCountGuard&) = delete;

 private:
  int saved_;
};
#endif

template <typename T>
class DeterminismTest : public ::testing::Test {};
using testing_support::DimensionName;
using testing_support::Dimensions;
TYPED_TEST_SUITE(DeterminismTest, Dimensions, DimensionName);

// The same initial state run on 1 and on 2 OpenMP threads gives bitwise identical positions,
// velocities, spins, forces, torques, tangential histories and box.
TYPED_TEST(DeterminismTest, OneAndTwoThreadsGiveTheSameBits) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#else
  constexpr int D = TypeParam::value;
  ThreadCountGuard guard;
  const int steps = 600;
  const Engine<D> initial = make_gas<D>(2000, D == 3 ? 0.3 : 0.5, 1.0, 4e4, 51);

  omp_set_num_threads(1);
  ASSERT_EQ(omp_get_max_threads(), 1);
  Engine<D> serial = initial;
  serial.run(steps);

  omp_set_num_threads(2);
  ASSERT_EQ(omp_get_max_threads(), 2);
  Engine<D> parallel = initial;
  parallel.run(steps);

  // The run exercised what could depend on threads: contacts, sliding, neighbour rebuilds.
  // Summation order only shows in the bits of a grain with three or more forces at once.
  std::size_t sliding = 0, crowded = 0;
  std::vector<int> contacts(serial.particles().size(), 0);
  for (std::size_t s = 0; s < serial.slots().size(); ++s) {
    sliding += serial.slots()[s].sliding ? 1 : 0;
    if (serial.slots()[s].overlap > 0.0) {
      ++contacts[static_cast<std::size_t>(serial.neighbors().first(s))];
      ++contacts[static_cast<std::size_t>(serial.neighbors().second(s))];
    }
  }
  for (int c : contacts) crowded += c >= 3 ? 1 : 0;
  std::cout << "[ info ] " << D << "D: " << touching_pairs(serial) << " contacts, " << crowded
            << " grains with >= 3 contacts, " << sliding << " sliding, " << serial.neighbor_builds()
            << " neighbour builds, L/L0 = " << serial.box().lengths()[0] / initial.box().lengths()[0] << "\n";
  EXPECT_GT(touching_pairs(serial), 20u);
  EXPECT_GT(crowded, 5u);
  EXPECT_GT(sliding, 0u);
  EXPECT_GT(serial.neighbor_builds(), 1u);
  EXPECT_LT(serial.box().lengths()[0], 0.95 * initial.box().lengths()[0]);

  const auto& a = serial.particles();
  const auto& b = parallel.particles();
  EXPECT_EQ(first_difference(a.position, b.position), "") << "positions";
  EXPECT_EQ(first_difference(a.velocity, b.velocity), "") << "velocities";
  EXPECT_EQ(first_difference(a.angular_velocity, b.angular_velocity), "") << "spins";
  EXPECT_EQ(first_difference(a.force, b.force), "") << "forces";
  EXPECT_EQ(first_difference(a.torque, b.torque), "") << "torques";
  EXPECT_EQ(first_difference(serial.histories(), parallel.histories()), "") << "tangential histories";
  EXPECT_EQ(serial.neighbor_builds(), parallel.neighbor_builds());
  EXPECT_EQ(serial.neighbors().pair_count(), parallel.neighbors().pair_count());
  EXPECT_TRUE(serial.box().lengths() == parallel.box().lengths());
  // The trajectory really moved: a comparison of two unchanged states would prove nothing.
  EXPECT_NE(first_difference(a.velocity, initial.particles().velocity), "");
#endif
}

}  // namespace
}  // namespace granjam
