// The content checksum (docs/file-format.md, "Content checksum") covers every dataset of the file:
// one changed value in any of them, in memory or in the file on disk, changes packing_checksum and
// fails verify_checksum. (test_packing_file.cpp changes a position, a sliding flag, an id, the box
// and the metadata; here every dataset has its turn, the velocities and the tangential forces
// included.) The byte stream itself is recomputed independently in Python from the documented
// layout by tests/python/test_checksum_stream.py, on the files written by
// packing_checksum_sample.write_for_python below.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "support/dimensions.hpp"
#include "support/temp_dir.hpp"

#include "granjam/io/packing_file.hpp"

namespace granjam {
namespace {

using testing_support::TempDir;

constexpr std::size_t kGrains = 20;

/// A small packing in which every dataset holds values that are non-zero and distinct, with
/// three contacts, two /protocol series and metadata of every kind.
template <int D>
io::Packing<D> every_field_packing(bool with_contacts = true) {
  io::Packing<D> p;
  Vec<D> lengths;
  for (int a = 0; a < D; ++a) lengths[a] = 1e-3 * (1.0 + 0.1 * a);
  p.box = PeriodicBox<D>(lengths);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < kGrains; ++k) {
    Vec<D> x;
    for (int a = 0; a < D; ++a) x[a] = (0.05 + 0.9 * u(rng)) * lengths[a];
    p.particles.add(x, 40e-6 + 20e-6 * u(rng), 2500.0);
    for (int a = 0; a < D; ++a) p.particles.velocity[k][a] = u(rng) - 0.5;
    if constexpr (D == 3) {
      for (int a = 0; a < 3; ++a) p.particles.angular_velocity[k][a] = 100.0 * (u(rng) - 0.5);
    } else {
      p.particles.angular_velocity[k] = 100.0 * (u(rng) - 0.5);
    }
  }
  if (with_contacts) {
    p.contacts.pairs = {{{0, 5}}, {{2, 7}}, {{4, 9}}};
    p.contacts.normal_force = {1e-3, 2e-3, 3e-3};
    for (int q = 0; q < 3; ++q) {
      Vec<D> t;
      for (int a = 0; a < D; ++a) t[a] = 1e-4 * (q + 1) * (a % 2 == 0 ? 1.0 : -1.0) + 1e-5 * a;
      p.contacts.tangential_force.push_back(t);
    }
    p.contacts.sliding = {0, 1, 0};
    p.metadata.series["ladder_pressure"] = {1e4, 2e4, 4e4};
    p.metadata.series["ladder_z"] = {4.1, 4.3, 4.6};
  }
  p.metadata.numbers["mu"] = std::numeric_limits<double>::infinity();
  p.metadata.numbers["pressure"] = 1.25e6;
  p.metadata.numbers["signed_zero"] = -0.0;
  p.metadata.integers["seed"] = 7;
  p.metadata.integers["negative"] = -3;
  p.metadata.strings["protocol"] = "granjam pack (test) \xc3\xa9";  // a non-ASCII UTF-8 character
  return p;
}

template <typename Dim>
class packing_checksum_fields : public ::testing::Test {};
TYPED_TEST_SUITE(packing_checksum_fields, testing_support::Dimensions, testing_support::DimensionName);

TYPED_TEST(packing_checksum_fields, one_changed_value_in_any_dataset_changes_the_checksum) {
  constexpr int D = TypeParam::value;
  using P = io::Packing<D>;
  const P p = every_field_packing<D>();
  const std::string expected = io::packing_checksum(p);
  auto changed = [&](const char* what, const std::function<void(P&)>& change) {
    P q = p;
    change(q);
    EXPECT_NE(io::packing_checksum(q), expected) << what << ": changed, but the checksum is the same";
  };
  const double up = std::numeric_limits<double>::infinity();
  changed("box/lengths", [&](P& q) {
    Vec<D> l = q.box.lengths();
    l[D - 1] = std::nextafter(l[D - 1], up);
    q.box = PeriodicBox<D>(l);
  });
  changed("particles/angular_velocity", [&](P& q) {
    if constexpr (D == 3)
      q.particles.angular_velocity[3][2] = std::nextafter(q.particles.angular_velocity[3][2], up);
    else
      q.particles.angular_velocity[3] = std::nextafter(q.particles.angular_velocity[3], up);
  });
  changed("particles/id", [](P& q) { q.particles.id.back() += 1; });
  changed("particles/mass", [&](P& q) { q.particles.mass[4] = std::nextafter(q.particles.mass[4], up); });
  changed("particles/position", [&](P& q) { q.particles.position[5][0] = std::nextafter(q.particles.position[5][0], up); });
  changed("particles/radius", [&](P& q) { q.particles.radius[6] = std::nextafter(q.particles.radius[6], up); });
  changed("particles/velocity", [&](P& q) { q.particles.velocity[7][D - 1] = std::nextafter(q.particles.velocity[7][D - 1], up); });
  changed("contacts/normal_force", [&](P& q) { q.contacts.normal_force[1] = std::nextafter(q.contacts.normal_force[1], up); });
  changed("contacts/pairs", [](P& q) { q.contacts.pairs[2][1] = 10; });
  changed("contacts/sliding", [](P& q) { q.contacts.sliding[2] = 1; });
  changed("contacts/tangential_force", [&](P& q) {
    q.contacts.tangential_force[0][0] = std::nextafter(q.contacts.tangential_force[0][0], up);
  });
  changed("contacts/tangential_force (sign)", [](P& q) { q.contacts.tangential_force[1] = -q.contacts.tangential_force[1]; });
  changed("protocol/ladder_pressure", [](P& q) { q.metadata.series["ladder_pressure"][0] = 1.0000000000000002e4; });
  changed("protocol/ladder_z", [](P& q) { q.metadata.series["ladder_z"][2] = std::nextafter(4.6, 5.0); });
  changed("attribute signed_zero (-0.0 -> +0.0)", [](P& q) { q.metadata.numbers["signed_zero"] = 0.0; });
  changed("attribute negative", [](P& q) { q.metadata.integers["negative"] = -4; });
}

/// Opens `path` read-write with the HDF5 C API and replaces element `index` of dataset `name`
/// (read and written as `native`, elements of type T) by change(old value).
template <typename T>
void edit_element(const std::string& path, const char* name, hid_t native, std::size_t index,
                  const std::function<T(T)>& change) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0) << path;
  const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
  ASSERT_GE(set, 0) << name;
  const hid_t space = H5Dget_space(set);
  const hssize_t count = H5Sget_simple_extent_npoints(space);
  ASSERT_GT(count, static_cast<hssize_t>(index)) << name;
  std::vector<T> values(static_cast<std::size_t>(count));
  ASSERT_GE(H5Dread(set, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  values[index] = change(values[index]);
  ASSERT_GE(H5Dwrite(set, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  H5Sclose(space);
  H5Dclose(set);
  ASSERT_GE(H5Fclose(file), 0);
}

TYPED_TEST(packing_checksum_fields, one_changed_value_in_any_dataset_of_the_file_fails_verification) {
  constexpr int D = TypeParam::value;
  TempDir dir;
  const io::Packing<D> p = every_field_packing<D>();
  const std::string path = dir.file("reference.h5");
  io::write_packing(path, p);
  ASSERT_TRUE(io::verify_checksum(io::read_packing<D>(path)).ok);

  int case_number = 0;
  auto check = [&](const char* name, auto edit) {
    const std::string edited = dir.file("edited" + std::to_string(case_number++) + ".h5");
    io::write_packing(edited, p);
    edit(edited, name);
    const io::Packing<D> q = io::read_packing<D>(edited);  // still a valid packing
    const io::ChecksumCheck c = io::verify_checksum(q);
    EXPECT_FALSE(c.ok) << name << " changed in the file, but the checksum still verifies";
    EXPECT_NE(c.computed, *c.stored) << name;
  };
  const auto next_double = [](const std::string& f, const char* name) {
    edit_element<double>(f, name, H5T_NATIVE_DOUBLE, 1, [](double v) { return std::nextafter(v, 2.0 * std::fabs(v) + 1.0); });
  };
  for (const char* name : {"/box/lengths", "/particles/angular_velocity", "/particles/mass", "/particles/position",
                           "/particles/radius", "/particles/velocity", "/contacts/normal_force",
                           "/contacts/tangential_force", "/protocol/ladder_pressure", "/protocol/ladder_z"})
    check(name, next_double);
  check("/particles/id", [](const std::string& f, const char* name) {
    edit_element<std::uint32_t>(f, name, H5T_NATIVE_UINT32, kGrains - 1, [](std::uint32_t v) { return v + 1; });
  });
  check("/contacts/pairs", [](const std::string& f, const char* name) {  // the last contact (4, 9) -> (4, 10)
    edit_element<std::uint32_t>(f, name, H5T_NATIVE_UINT32, 5, [](std::uint32_t v) { return v + 1; });
  });
  check("/contacts/sliding", [](const std::string& f, const char* name) {
    edit_element<std::uint8_t>(f, name, H5T_NATIVE_UINT8, 0, [](std::uint8_t v) { return static_cast<std::uint8_t>(1 - v); });
  });
}

// Not a check: writes the sample files that tests/python/test_checksum_stream.py reads (2D and 3D
// with contacts, series and metadata of every kind; 3D without contacts or series), into the
// directory GRANJAM_CHECKSUM_SAMPLES. Skipped without it.
TEST(packing_checksum_sample, write_for_python) {
  const char* target = std::getenv("GRANJAM_CHECKSUM_SAMPLES");
  if (target == nullptr || *target == '\0') GTEST_SKIP() << "GRANJAM_CHECKSUM_SAMPLES not set";
  const std::string dir(target);
  io::write_packing(dir + "/contacts_3d.h5", every_field_packing<3>());
  io::write_packing(dir + "/contacts_2d.h5", every_field_packing<2>());
  io::write_packing(dir + "/no_contacts_3d.h5", every_field_packing<3>(false));
}

}  // namespace
}  // namespace granjam
