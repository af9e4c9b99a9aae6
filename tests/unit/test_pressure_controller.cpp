// The protocol's pressure controller (protocol/pressure_controller.hpp) against its definition:
// proportional rate with a floor, dead band, compression-only mode, and the inertial-number
// bound, whose round trip through inertial_number() gives back I_max.
#include <gtest/gtest.h>

#include <cmath>

#include "granjam/protocol/pressure_controller.hpp"

namespace granjam {
namespace {

PressureController controller(bool expand) {
  PressureController c;
  c.target = 1e5;
  c.max_strain_rate = 10.0;
  c.gain = 1.0;
  c.floor = 0.1;
  c.dead_band = 0.005;
  c.allow_expansion = expand;
  return c;
}

TEST(pressure_controller, proportional_rate_with_floor_and_dead_band) {
  const PressureController c = controller(true);
  EXPECT_DOUBLE_EQ(c.strain_rate(0.0), -10.0);         // gas: full rate
  EXPECT_DOUBLE_EQ(c.strain_rate(-1e5), -10.0);        // clamped at the bound
  EXPECT_DOUBLE_EQ(c.strain_rate(0.5e5), -5.0);        // e = 0.5
  EXPECT_DOUBLE_EQ(c.strain_rate(0.95e5), -1.0);       // e = 0.05 < f: the floor
  EXPECT_DOUBLE_EQ(c.strain_rate(0.996e5), 0.0);       // inside the band
  EXPECT_DOUBLE_EQ(c.strain_rate(1.004e5), 0.0);
  EXPECT_DOUBLE_EQ(c.strain_rate(1.05e5), 1.0);        // expansion, floor
  EXPECT_DOUBLE_EQ(c.strain_rate(2e5), 10.0);
}

TEST(pressure_controller, compression_only_never_expands) {
  const PressureController c = controller(false);
  EXPECT_DOUBLE_EQ(c.strain_rate(0.5e5), -5.0);
  EXPECT_DOUBLE_EQ(c.strain_rate(1.05e5), 0.0);
  EXPECT_DOUBLE_EQ(c.strain_rate(3e5), 0.0);
}

TEST(pressure_controller, bound_is_the_inertial_number_at_the_target) {
  const double rho = 2500.0, d = 1e-4, p = 5e5;
  const double edot = PressureController::strain_rate_bound(1e-4, p, rho, d);
  EXPECT_NEAR(edot, 1e-4 * std::sqrt(p / rho) / d, 1e-15);
  EXPECT_NEAR(inertial_number(edot, d, rho, p), 1e-4, 1e-18);
  EXPECT_TRUE(std::isinf(inertial_number(edot, d, rho, 0.0)));
  EXPECT_DOUBLE_EQ(bulk_stress<3>(5.0, d), 5.0);
  EXPECT_DOUBLE_EQ(bulk_stress<2>(5.0, d), 5.0 / d);  // N/m over a layer of thickness d
}

}  // namespace
}  // namespace granjam
