// The contact forces of a packing file add up to the engine's own net force and torque on every
// grain (docs/file-format.md, "Units and conventions"): the total force of contact (i, j) on i is
// -normal_force n + tangential_force with n = r_ij / |r_ij| from i to j (minimum image), and j
// feels the opposite; the torques are (R - delta/2) n x F_t on i and on j alike (docs/models.md,
// M8). With no walls and no background damping, the engine's net force and torque on a grain are
// the sums of its contacts', so the file, read back from disk and summed here, must reproduce
// Particles::force and Particles::torque of the engine grain by grain (matched by stable id).
//
// 1500 grains (>= 1024): the engine reorders its grains spatially, so for many contacts the
// engine's first grain is the file's j and contacts_from_engine must negate the tangential force
// (io/packing_file.cpp); a missing sign flip puts those contacts' tangential forces on the wrong
// grain.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "support/compressed_engine.hpp"
#include "support/dimensions.hpp"
#include "support/temp_dir.hpp"

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/setup/random_gas.hpp"

namespace granjam {
namespace {

using testing_support::TempDir;

constexpr double kRadius = testing_support::kCompressedGrainRadius;

template <int D>
Engine<D> compressed_frictional(std::size_t n, std::uint64_t seed) {
  return testing_support::compressed_frictional_engine<D>(n, 0.3, seed);
}

template <typename Dim>
class packing_file_forces : public ::testing::Test {};
TYPED_TEST_SUITE(packing_file_forces, testing_support::Dimensions, testing_support::DimensionName);

TYPED_TEST(packing_file_forces, sum_per_grain_to_the_engine_force_and_torque) {
  constexpr int D = TypeParam::value;
  Engine<D> e = compressed_frictional<D>(1500, 31);
  e.run(D == 3 ? 700 : 1500);
  const Particles<D>& ep = e.particles();
  // The point of the test: many contacts whose engine order is not the file's (first id > second id).
  std::size_t touching = 0, swapped = 0;
  for (std::size_t s = 0; s < e.neighbors().pair_count(); ++s) {
    if (!(e.contacts().overlap[s] > 0.0)) continue;
    ++touching;
    if (ep.id[e.neighbors().first(s)] > ep.id[e.neighbors().second(s)]) ++swapped;
  }
  EXPECT_GT(swapped, touching / 10) << "contacts stored with the higher id first, of " << touching;

  io::Packing<D> written;
  written.box = e.box();
  written.particles = ep;
  written.contacts = io::contacts_from_engine(e);
  TempDir dir;
  const std::string path = dir.file("forces.h5");
  io::write_packing(path, written);
  const io::Packing<D> p = io::read_packing<D>(path);
  const auto& x = p.particles.position;
  const auto& radius = p.particles.radius;
  const io::PackingContacts<D>& c = p.contacts;
  ASSERT_GT(c.size(), 500u);
  ASSERT_EQ(c.size(), touching);

  std::vector<Vec<D>> force(p.particles.size());
  std::vector<Angular<D>> torque(p.particles.size());
  double largest_contact = 0.0, largest_tangential = 0.0;
  std::size_t with_tangential = 0;
  for (std::size_t q = 0; q < c.size(); ++q) {
    const std::size_t i = c.pairs[q][0], j = c.pairs[q][1];
    const Vec<D> r = p.box.minimum_image(x[j] - x[i]);
    const double distance = norm(r);
    const Vec<D> n = r * (1.0 / distance);
    const double overlap = radius[i] + radius[j] - distance;
    ASSERT_GT(overlap, 0.0) << "contact " << q;
    const Vec<D>& ft = c.tangential_force[q];
    const Vec<D> on_i = ft - c.normal_force[q] * n;
    force[i] += on_i;
    force[j] -= on_i;
    const auto n_x_ft = cross(n, ft);
    torque[i] += (radius[i] - 0.5 * overlap) * n_x_ft;
    torque[j] += (radius[j] - 0.5 * overlap) * n_x_ft;
    largest_contact = std::max(largest_contact, norm(on_i));
    largest_tangential = std::max(largest_tangential, norm(ft));
    if (norm(ft) > 0.01 * c.normal_force[q]) ++with_tangential;
  }
  ASSERT_GT(with_tangential, c.size() / 2) << "too few contacts carry a tangential force";

  // The engine's grains by stable id: the file's rows are in id order, ids 0..N-1.
  std::vector<std::size_t> engine_row(ep.size());
  for (std::size_t k = 0; k < ep.size(); ++k) engine_row[ep.id[k]] = k;
  std::size_t force_off = 0, torque_off = 0;
  for (std::size_t g = 0; g < p.particles.size(); ++g) {
    ASSERT_EQ(p.particles.id[g], g);
    const std::size_t k = engine_row[g];
    if (norm(force[g] - ep.force[k]) > 1e-10 * largest_contact) {
      if (force_off++ < 3)
        ADD_FAILURE() << "grain " << g << ": the file's contacts give " << norm(force[g]) << " N, the engine "
                      << norm(ep.force[k]) << " N (difference " << norm(force[g] - ep.force[k]) << " N)";
    }
    double dt = 0.0;
    if constexpr (D == 3)
      dt = norm(torque[g] - ep.torque[k]);
    else
      dt = std::fabs(torque[g] - ep.torque[k]);
    if (dt > 1e-10 * largest_tangential * kRadius) ++torque_off;
  }
  std::cout << "[ info ] " << c.size() << " contacts, " << swapped << " stored by the engine with the higher id first\n";
  EXPECT_EQ(force_off, 0u) << "grains whose net force differs, of " << p.particles.size();
  EXPECT_EQ(torque_off, 0u) << "grains whose net torque differs, of " << p.particles.size();
}

}  // namespace
}  // namespace granjam
