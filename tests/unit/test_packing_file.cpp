// Tests of the HDF5 packing file (io/packing_file.hpp).
//
//   * Round trip (2D, 3D): a random gas with velocities, spins and metadata (mu = +inf, an
//     integer seed, a string) written and read back is bit for bit the same; grains given out of
//     id order come back sorted by id; a packing without contacts (M = 0) works.
//   * contacts_from_engine on a compressed frictional gas large enough (N = 1500) for the engine
//     to reorder its grains: after a write/read, every listed contact overlaps according to the
//     file's own positions and radii, every overlapping pair of the file is listed, pairs are
//     i < j and sorted, normal forces are the engine's, |F_t| <= mu F_n.
//   * Errors: a missing file, a non-HDF5 file and a wrong dim throw InputError naming the path.
//   * Atomic write: writing into a missing directory throws and leaves nothing; a failed write
//     leaves no temporary file.
//   * Content checksum: SHA-256 against the FIPS 180-2 vectors; a written file carries
//     content_checksum = packing_checksum of what was written, which the read packing reproduces
//     (not in the metadata; writing a read packing again gives the same bytes); changing one
//     position in the file (HDF5 C API) or one attribute makes verification fail; a file without
//     the attribute reads fine and verifies as missing.
//   * When GRANJAM_H5_SAMPLE is set, a small 3D packing is written there for the h5py check
//     (tests/python/test_h5py_reads.py).
//
// Suites are named packing_* so that `ctest -R packing` selects all of them.
#include <gtest/gtest.h>
#include <hdf5.h>

#include "support/temp_dir.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <functional>
#include <iostream>
#include <map>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/io/checksum.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/setup/random_gas.hpp"
#include "granjam/util/errors.hpp"
#include "support/compressed_engine.hpp"
#include "support/dimensions.hpp"

namespace granjam {
namespace {

namespace fs = std::filesystem;

constexpr double kRadius = 50e-6;

using testing_support::TempDir;

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  static_assert(std::is_trivially_copyable_v<T>);
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <int D>
void set_random_spins(Particles<D>& p, std::mt19937_64& rng) {
  for (auto& w : p.angular_velocity) {
    if constexpr (D == 2) {
      w = 1e4 * (2.0 * uniform01(rng) - 1.0);
    } else {
      for (int k = 0; k < 3; ++k) w[k] = 1e4 * (2.0 * uniform01(rng) - 1.0);
    }
  }
}

io::PackingMetadata sample_metadata() {
  io::PackingMetadata m;
  m.numbers["mu"] = std::numeric_limits<double>::infinity();
  m.numbers["restitution"] = 0.5;
  m.numbers["pressure"] = 1.0 / 3.0;
  m.numbers["tiny"] = 5e-324;  // a subnormal survives too
  m.integers["seed"] = 12345678901234LL;
  m.integers["negative"] = -7;
  m.strings["protocol"] = "compress then relax";
  m.strings["unicode"] = "µ = ∞, grains";
  m.strings["empty"] = "";
  return m;
}

/// A random gas with velocities and spins, grains given in a shuffled (non-id) order.
template <int D>
io::Packing<D> random_packing(std::size_t n, std::uint64_t seed) {
  GasState<D> gas = random_gas<D>(n, kRadius, 2500.0, D == 3 ? 0.3 : 0.45, seed);
  std::mt19937_64 rng(seed + 1);
  randomize_velocities(gas.particles, 0.7, rng);
  set_random_spins(gas.particles, rng);
  io::Packing<D> p;
  p.box = gas.box;
  p.particles = std::move(gas.particles);
  p.metadata = sample_metadata();
  return p;
}

template <typename Dim>
class packing_round_trip : public ::testing::Test {};
TYPED_TEST_SUITE(packing_round_trip, testing_support::Dimensions, testing_support::DimensionName);

TYPED_TEST(packing_round_trip, is_bitwise_identical) {
  constexpr int D = TypeParam::value;
  TempDir dir;
  const std::string path = dir.file("state.h5");
  io::Packing<D> p = random_packing<D>(300, 11);
  // A few hand-made contacts (the contact datasets are compared as they are).
  p.contacts.pairs = {{{0, 5}}, {{2, 3}}, {{7, 299}}};
  p.contacts.normal_force = {1.5e-3, 0.0, 2.0 / 3.0};
  Vec<D> t;
  for (int a = 0; a < D; ++a) t[a] = 0.1 * (a + 1) / 3.0;
  p.contacts.tangential_force = {t, -t, t * 1e-20};
  p.contacts.sliding = {1, 0, 1};

  io::Packing<D> sorted = p;  // the grains as they should come back: in id order
  // Hand the writer the grains in a shuffled order: it must sort them by id.
  std::vector<std::uint32_t> order(p.particles.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint32_t>(k);
  std::mt19937_64 rng(5);
  std::shuffle(order.begin(), order.end(), rng);
  p.particles.permute(order);

  io::write_packing(path, p);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"state.h5"});
  EXPECT_EQ(io::packing_dimension(path), D);
  const io::Packing<D> q = io::read_packing<D>(path);

  EXPECT_TRUE(same_bits(std::vector<Vec<D>>{sorted.box.lengths()}, std::vector<Vec<D>>{q.box.lengths()}));
  EXPECT_TRUE(same_bits(sorted.particles.position, q.particles.position));
  EXPECT_TRUE(same_bits(sorted.particles.radius, q.particles.radius));
  EXPECT_TRUE(same_bits(sorted.particles.velocity, q.particles.velocity));
  EXPECT_TRUE(same_bits(sorted.particles.angular_velocity, q.particles.angular_velocity));
  EXPECT_TRUE(same_bits(sorted.particles.mass, q.particles.mass));
  EXPECT_TRUE(same_bits(sorted.particles.id, q.particles.id));
  EXPECT_TRUE(same_bits(sorted.particles.inverse_mass, q.particles.inverse_mass));
  EXPECT_EQ(q.particles.force.size(), q.particles.size());
  EXPECT_EQ(q.particles.torque.size(), q.particles.size());
  for (std::size_t k = 0; k < q.particles.size(); ++k) {
    const double expected = 1.0 / (0.4 * q.particles.mass[k] * q.particles.radius[k] * q.particles.radius[k]);
    EXPECT_NEAR(q.particles.inverse_inertia[k], expected, 1e-12 * expected);
  }

  EXPECT_EQ(q.contacts.pairs, sorted.contacts.pairs);
  EXPECT_TRUE(same_bits(q.contacts.normal_force, sorted.contacts.normal_force));
  EXPECT_TRUE(same_bits(q.contacts.tangential_force, sorted.contacts.tangential_force));
  EXPECT_EQ(q.contacts.sliding, sorted.contacts.sliding);

  EXPECT_EQ(q.metadata.integers, sorted.metadata.integers);
  EXPECT_EQ(q.metadata.strings, sorted.metadata.strings);
  ASSERT_EQ(q.metadata.numbers.size(), sorted.metadata.numbers.size());
  for (const auto& [name, value] : sorted.metadata.numbers) {
    ASSERT_EQ(q.metadata.numbers.count(name), 1u) << name;
    EXPECT_TRUE(same_bits(q.metadata.numbers.at(name), value)) << name;
  }
  EXPECT_TRUE(std::isinf(q.metadata.numbers.at("mu")));
  EXPECT_EQ(q.metadata.integers.count("dim"), 0u);
}

TYPED_TEST(packing_round_trip, without_contacts_and_metadata_dim_is_overridden) {
  constexpr int D = TypeParam::value;
  TempDir dir;
  const std::string path = dir.file("empty.h5");
  io::Packing<D> p = random_packing<D>(20, 3);
  p.metadata.integers["dim"] = 7;  // ignored: dim is always D
  io::write_packing(path, p);
  EXPECT_EQ(io::packing_dimension(path), D);
  const io::Packing<D> q = io::read_packing<D>(path);
  EXPECT_EQ(q.contacts.size(), 0u);
  EXPECT_TRUE(q.contacts.normal_force.empty());
  EXPECT_TRUE(q.contacts.tangential_force.empty());
  EXPECT_TRUE(q.contacts.sliding.empty());
  EXPECT_TRUE(same_bits(p.particles.position, q.particles.position));
  EXPECT_EQ(q.metadata.integers.count("dim"), 0u);

  // Overwriting an existing file replaces it.
  io::Packing<D> r = random_packing<D>(40, 4);
  io::write_packing(path, r);
  EXPECT_EQ(io::read_packing<D>(path).particles.size(), 40u);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"empty.h5"});
}

// ---------------------------------------------------------------------------------------------

template <int D>
Engine<D> compressed_engine(std::size_t n, double mu, std::uint64_t seed) {
  return testing_support::compressed_frictional_engine<D>(n, mu, seed);
}

template <typename Dim>
class packing_contacts : public ::testing::Test {};
TYPED_TEST_SUITE(packing_contacts, testing_support::Dimensions, testing_support::DimensionName);

TYPED_TEST(packing_contacts, match_the_geometry_of_the_file) {
  constexpr int D = TypeParam::value;
  constexpr double mu = 0.3;
  constexpr std::size_t n = 1500;  // >= 1024: the engine reorders its grains spatially
  Engine<D> e = compressed_engine<D>(n, mu, 21);
  e.run(1000);

  const auto& ep = e.particles();
  bool reordered = false;
  for (std::size_t k = 0; k < ep.size(); ++k) reordered = reordered || ep.id[k] != k;
  EXPECT_TRUE(reordered) << "the engine did not reorder its grains: the test misses its point";

  // Engine slot normal forces by stable-id pair, for comparison.
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> engine_fn;
  for (std::size_t s = 0; s < e.slots().size(); ++s) {
    if (!(e.slots()[s].overlap > 0.0)) continue;
    std::uint32_t a = ep.id[e.neighbors().first(s)], b = ep.id[e.neighbors().second(s)];
    if (a > b) std::swap(a, b);
    engine_fn[{a, b}] = e.slots()[s].normal_force;
  }
  ASSERT_GT(engine_fn.size(), 100u);

  io::Packing<D> p;
  p.box = e.box();
  p.particles = e.particles();
  p.contacts = io::contacts_from_engine(e);
  p.metadata.numbers["mu"] = mu;
  EXPECT_EQ(p.contacts.size(), engine_fn.size());

  TempDir dir;
  const std::string path = dir.file("jammed.h5");
  io::write_packing(path, p);
  const io::Packing<D> q = io::read_packing<D>(path);
  const auto& x = q.particles.position;
  const auto& r = q.particles.radius;
  for (std::size_t k = 0; k < q.particles.size(); ++k) ASSERT_EQ(q.particles.id[k], k);

  // Listed contacts: i < j, sorted, overlapping in the file's geometry, engine's F_n, Coulomb.
  std::size_t sliding = 0;
  for (std::size_t c = 0; c < q.contacts.size(); ++c) {
    const auto [i, j] = q.contacts.pairs[c];
    ASSERT_LT(i, j);
    if (c > 0) {
      ASSERT_LT(q.contacts.pairs[c - 1], q.contacts.pairs[c]);
    }
    const double dist = norm(q.box.minimum_image(x[j] - x[i]));
    EXPECT_GT(r[i] + r[j] - dist, 0.0) << "contact " << i << " " << j;
    ASSERT_EQ(engine_fn.count({i, j}), 1u);
    EXPECT_EQ(q.contacts.normal_force[c], engine_fn.at({i, j}));
    const double fn = q.contacts.normal_force[c];
    EXPECT_LE(norm(q.contacts.tangential_force[c]), mu * fn * (1.0 + 1e-9) + 1e-300);
    // The stored tangential force is orthogonal to the normal (it is a tangential force).
    const Vec<D> unit = q.box.minimum_image(x[j] - x[i]) * (1.0 / dist);
    EXPECT_LE(std::abs(dot(q.contacts.tangential_force[c], unit)), 1e-9 * fn + 1e-300);
    sliding += q.contacts.sliding[c];
  }
  EXPECT_GT(sliding, 0u);
  std::cout << "[ info ] " << D << "D: " << q.contacts.size() << " contacts, " << sliding << " sliding\n";

  // Every overlapping pair of the file is listed (brute force over all pairs).
  std::size_t overlapping = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      if (r[i] + r[j] - norm(q.box.minimum_image(x[j] - x[i])) > 0.0) {
        ++overlapping;
        const std::array<std::uint32_t, 2> key{static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)};
        EXPECT_TRUE(std::binary_search(q.contacts.pairs.begin(), q.contacts.pairs.end(), key))
            << "unlisted overlap " << i << " " << j;
      }
    }
  EXPECT_EQ(overlapping, q.contacts.size());
}

// ---------------------------------------------------------------------------------------------

void expect_input_error_naming(const std::function<void()>& f, const std::string& path, const std::string& word) {
  try {
    f();
    ADD_FAILURE() << "no InputError for " << path;
  } catch (const InputError& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(word), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_EQ(err.parameter(), path);
  }
}

TEST(packing_errors, missing_file_not_hdf5_and_wrong_dim) {
  TempDir dir;
  const std::string missing = dir.file("missing.h5");
  expect_input_error_naming([&] { (void)io::read_packing<3>(missing); }, missing, "No such file");
  expect_input_error_naming([&] { (void)io::packing_dimension(missing); }, missing, "No such file");

  const std::string text = dir.file("text.h5");
  std::ofstream(text) << "not an HDF5 file\n";
  expect_input_error_naming([&] { (void)io::read_packing<2>(text); }, text, "not an HDF5 file");

  const std::string two = dir.file("two.h5");
  io::write_packing(two, random_packing<2>(10, 1));
  expect_input_error_naming([&] { (void)io::read_packing<3>(two); }, two, "dim is 2, expected 3");
  EXPECT_EQ(io::packing_dimension(two), 2);
}

TEST(packing_errors, writing_into_a_missing_directory_leaves_nothing) {
  TempDir dir;
  const std::string path = dir.file("no/such/dir/state.h5");
  try {
    io::write_packing(path, random_packing<3>(10, 2));
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find(path), std::string::npos) << err.what();
  }
  EXPECT_TRUE(dir.entries().empty());
  EXPECT_FALSE(fs::exists(path));
}

TEST(packing_errors, a_failed_write_keeps_the_old_file_and_removes_the_temporary) {
  TempDir dir;
  const std::string path = dir.file("state.h5");
  io::write_packing(path, random_packing<2>(10, 1));
  io::Packing<2> bad = random_packing<2>(12, 2);
  bad.metadata.strings["mu"] = "duplicate of a number";  // the same name twice: the write fails
  EXPECT_THROW(io::write_packing(path, bad), std::runtime_error);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"state.h5"});
  EXPECT_EQ(io::read_packing<2>(path).particles.size(), 10u);

  io::Packing<2> inconsistent = random_packing<2>(12, 2);
  inconsistent.contacts.pairs = {{{0, 12}}};
  inconsistent.contacts.normal_force = {1.0};
  inconsistent.contacts.tangential_force = {Vec<2>{}};
  inconsistent.contacts.sliding = {0};
  EXPECT_THROW(io::write_packing(path, inconsistent), std::runtime_error);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"state.h5"});
}

// ---------------------------------------------------------------------------------------------

TEST(packing_checksum, sha256_matches_the_fips_180_2_vectors) {
  EXPECT_EQ(io::sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(io::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const std::string msg448 = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  ASSERT_EQ(msg448.size() * 8, 448u);
  EXPECT_EQ(io::sha256_hex(msg448), "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  // One million 'a', fed in uneven pieces (buffering across blocks).
  io::Sha256 h;
  const std::string chunk(997, 'a');
  std::size_t left = 1000000;
  for (std::size_t piece = 1; left > 0; piece = piece % 997 + 1) {
    const std::size_t take = std::min(piece, left);
    h.update(chunk.data(), take);
    left -= take;
  }
  EXPECT_EQ(h.hex_digest(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Lengths around the padding boundary (55, 56, 63, 64 bytes) agree one-shot and byte by byte.
  for (std::size_t n : {55u, 56u, 63u, 64u, 65u, 119u, 120u}) {
    const std::string text(n, 'x');
    io::Sha256 bytewise;
    for (char c : text) bytewise.update(&c, 1);
    EXPECT_EQ(bytewise.hex_digest(), io::sha256_hex(text)) << n;
  }
}

std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// A random packing with contacts and a /protocol series.
template <int D>
io::Packing<D> checksummed_packing() {
  io::Packing<D> p = random_packing<D>(50, 17);
  p.contacts.pairs = {{{1, 4}}, {{3, 49}}};
  p.contacts.normal_force = {2e-3, 0.5};
  Vec<D> t;
  for (int a = 0; a < D; ++a) t[a] = 1e-4 * (a + 1);
  p.contacts.tangential_force = {t, -t};
  p.contacts.sliding = {0, 1};
  p.metadata.series["ladder_pressure"] = {1e4, 2e4, 4e4};
  p.metadata.series["ladder_z"] = {4.1, 4.3, 4.6};
  return p;
}

/// Opens `path` read-write with the HDF5 C API, lets `edit` change it, closes it.
void edit_hdf5(const std::string& path, const std::function<void(hid_t)>& edit) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0) << path;
  edit(file);
  ASSERT_GE(H5Fclose(file), 0);
}

/// Overwrites value `index` (row-major) of float64 dataset `name` in the file at `path`.
void overwrite_value(const std::string& path, const char* name, std::size_t index, double value) {
  edit_hdf5(path, [&](hid_t file) {
    const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
    ASSERT_GE(set, 0) << name;
    const hid_t space = H5Dget_space(set);
    std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    ASSERT_GE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
    values.at(index) = value;
    ASSERT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
    H5Sclose(space);
    H5Dclose(set);
  });
}

template <typename Dim>
class packing_finite_values : public ::testing::Test {};
TYPED_TEST_SUITE(packing_finite_values, testing_support::Dimensions, testing_support::DimensionName);

// A NaN or an infinity in a state was read as a packing (info printed 'pressure nan Pa'): every
// float dataset of the state must be finite, and the error names the file, dataset and row.
TYPED_TEST(packing_finite_values, a_nan_or_infinity_is_an_error_naming_the_dataset_and_row) {
  constexpr int D = TypeParam::value;
  constexpr std::size_t W = D == 2 ? 1 : 3;  // values per row of angular_velocity
  TempDir dir;
  io::Packing<D> p = random_packing<D>(10, 7);
  p.contacts.pairs = {{{0, 5}}, {{2, 3}}, {{7, 9}}};
  p.contacts.normal_force = {1.0, 2.0, 3.0};
  p.contacts.tangential_force = {Vec<D>{}, Vec<D>{}, Vec<D>{}};
  p.contacts.sliding = {0, 0, 0};
  struct Case {
    const char* dataset;
    std::size_t index;
    double value;
    std::string row;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"/particles/position", 4 * D + 1, nan, "row 4"},
      {"/particles/velocity", 9 * D, -inf, "row 9"},
      {"/particles/angular_velocity", 2 * W, inf, "row 2"},
      {"/particles/radius", 3, nan, "grain 3"},
      {"/particles/mass", 6, inf, "grain 6"},
      {"/box/lengths", D - 1, nan, "length nan"},
      {"/contacts/normal_force", 1, nan, "row 1"},
      {"/contacts/tangential_force", 2 * D + (D - 1), inf, "row 2"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.dataset);
    const std::string path = dir.file("bad.h5");
    io::write_packing(path, p);
    ASSERT_NO_THROW((void)io::read_packing<D>(path));
    overwrite_value(path, c.dataset, c.index, c.value);
    expect_input_error_naming([&] { (void)io::read_packing<D>(path); }, path, std::string(c.dataset) + ": " + c.row);
  }
}

template <typename Dim>
class packing_checksum_file : public ::testing::Test {};
TYPED_TEST_SUITE(packing_checksum_file, testing_support::Dimensions, testing_support::DimensionName);

TYPED_TEST(packing_checksum_file, round_trips_and_is_not_metadata) {
  constexpr int D = TypeParam::value;
  TempDir dir;
  io::Packing<D> p = checksummed_packing<D>();
  // Grains out of id order: the checksum is of the file's (id) order.
  std::vector<std::uint32_t> order(p.particles.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint32_t>(order.size() - 1 - k);
  io::Packing<D> shuffled = p;
  shuffled.particles.permute(order);
  const std::string expected = io::packing_checksum(p);
  EXPECT_EQ(io::packing_checksum(shuffled), expected);
  ASSERT_EQ(expected.size(), 7u + 64u);
  EXPECT_EQ(expected.substr(0, 7), "sha256:");
  EXPECT_EQ(expected.find_first_not_of("0123456789abcdef", 7), std::string::npos) << expected;
  EXPECT_FALSE(p.stored_checksum.has_value());

  const std::string path = dir.file("a.h5");
  io::write_packing(path, shuffled);
  const io::Packing<D> q = io::read_packing<D>(path);
  ASSERT_TRUE(q.stored_checksum.has_value());
  EXPECT_EQ(*q.stored_checksum, expected);
  EXPECT_EQ(io::packing_checksum(q), expected);
  const io::ChecksumCheck check = io::verify_checksum(q);
  EXPECT_TRUE(check.ok);
  EXPECT_EQ(check.stored, expected);
  EXPECT_EQ(check.computed, expected);
  EXPECT_EQ(q.metadata.strings.count("content_checksum"), 0u);
  EXPECT_EQ(q.metadata, p.metadata);

  // Writing the read packing again: one attribute, the same checksum, the same bytes. A
  // metadata entry named content_checksum is ignored like dim.
  io::Packing<D> again = q;
  again.stored_checksum = "sha256:stale";
  again.metadata.strings["content_checksum"] = "sha256:bogus";
  const std::string path2 = dir.file("b.h5");
  io::write_packing(path2, again);
  EXPECT_EQ(io::read_packing<D>(path2).stored_checksum, expected);
  EXPECT_EQ(file_bytes(path2), file_bytes(path));

  // Every part counts: a metadata value, a series value, a sliding flag, the box.
  auto differs = [&](auto change) {
    io::Packing<D> r = p;
    change(r);
    return io::packing_checksum(r) != expected;
  };
  EXPECT_TRUE(differs([](io::Packing<D>& r) { r.metadata.numbers["restitution"] = 0.5000000000000001; }));
  EXPECT_TRUE(differs([](io::Packing<D>& r) { r.metadata.strings["protocol"] += " "; }));
  EXPECT_TRUE(differs([](io::Packing<D>& r) { r.metadata.integers["extra"] = 0; }));
  EXPECT_TRUE(differs([](io::Packing<D>& r) { r.metadata.series["ladder_z"][2] = 4.6000001; }));
  EXPECT_TRUE(differs([](io::Packing<D>& r) { r.contacts.sliding[0] = 1; }));
  EXPECT_TRUE(differs([](io::Packing<D>& r) { r.particles.id[0] += 1000; }));
  EXPECT_TRUE(differs([](io::Packing<D>& r) { r.box = PeriodicBox<D>(r.box.lengths() * 2.0); }));
  EXPECT_FALSE(differs([](io::Packing<D>& r) { r.stored_checksum = "anything"; }));
}

TYPED_TEST(packing_checksum_file, one_changed_value_in_the_file_fails_verification) {
  constexpr int D = TypeParam::value;
  TempDir dir;
  const std::string path = dir.file("p.h5");
  io::write_packing(path, checksummed_packing<D>());
  const std::string stored = *io::read_packing<D>(path).stored_checksum;

  // Overwrite one position value (the last bit of one coordinate) in place.
  edit_hdf5(path, [](hid_t file) {
    const hid_t set = H5Dopen2(file, "/particles/position", H5P_DEFAULT);
    ASSERT_GE(set, 0);
    std::vector<double> x(50 * D);
    ASSERT_GE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data()), 0);
    x[7] = std::nextafter(x[7], 1.0);
    ASSERT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data()), 0);
    ASSERT_GE(H5Dclose(set), 0);
  });
  const io::Packing<D> q = io::read_packing<D>(path);  // still a valid packing
  const io::ChecksumCheck check = io::verify_checksum(q);
  EXPECT_FALSE(check.ok);
  EXPECT_EQ(check.stored, stored);
  EXPECT_NE(check.computed, stored);

  // An attribute (metadata) changed in place fails too.
  const std::string path2 = dir.file("attr.h5");
  io::write_packing(path2, checksummed_packing<D>());
  edit_hdf5(path2, [](hid_t file) {
    const hid_t attr = H5Aopen(file, "restitution", H5P_DEFAULT);
    ASSERT_GE(attr, 0);
    const double e = 0.25;
    ASSERT_GE(H5Awrite(attr, H5T_NATIVE_DOUBLE, &e), 0);
    ASSERT_GE(H5Aclose(attr), 0);
  });
  const io::Packing<D> r = io::read_packing<D>(path2);
  EXPECT_EQ(r.metadata.numbers.at("restitution"), 0.25);
  EXPECT_FALSE(io::verify_checksum(r).ok);
}

TEST(packing_checksum_file, a_file_without_the_attribute_reads_and_verifies_as_missing) {
  TempDir dir;
  const std::string path = dir.file("old.h5");
  const io::Packing<3> p = checksummed_packing<3>();
  io::write_packing(path, p);
  edit_hdf5(path, [](hid_t file) { ASSERT_GE(H5Adelete(file, "content_checksum"), 0); });
  const io::Packing<3> q = io::read_packing<3>(path);  // an older file: still read
  EXPECT_FALSE(q.stored_checksum.has_value());
  EXPECT_EQ(q.metadata, p.metadata);
  const io::ChecksumCheck check = io::verify_checksum(q);
  EXPECT_FALSE(check.ok);
  EXPECT_FALSE(check.stored.has_value());
  EXPECT_EQ(check.computed, io::packing_checksum(p));

  // Written again, it gets its checksum back.
  io::write_packing(path, q);
  EXPECT_TRUE(io::verify_checksum(io::read_packing<3>(path)).ok);

  // A content_checksum that is not a string is an error naming the file.
  edit_hdf5(path, [](hid_t file) {
    ASSERT_GE(H5Adelete(file, "content_checksum"), 0);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(file, "content_checksum", H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
    const std::int64_t v = 1;
    ASSERT_GE(H5Awrite(attr, H5T_NATIVE_INT64, &v), 0);
    H5Aclose(attr);
    H5Sclose(space);
  });
  expect_input_error_naming([&] { (void)io::read_packing<3>(path); }, path, "content_checksum is not a string");
}

// Writes the sample read by tests/python/test_h5py_reads.py (through run_h5py_check.sh).
TEST(packing_sample, write_for_h5py) {
  const char* target = std::getenv("GRANJAM_H5_SAMPLE");
  if (target == nullptr || *target == '\0') GTEST_SKIP() << "GRANJAM_H5_SAMPLE not set";
  Engine<3> e = compressed_engine<3>(200, 0.3, 8);
  e.run(300);
  io::Packing<3> p;
  p.box = e.box();
  p.particles = e.particles();
  p.contacts = io::contacts_from_engine(e);
  p.metadata = sample_metadata();
  io::write_packing(target, p);
  // Every value the file must hold, as text (%.17g round-trips a double exactly), from memory in
  // the engine's own grain order: test_h5py_reads.py compares h5py's arrays with it by id.
  std::ofstream values(std::string(target) + ".values.txt");
  values << fmt::format("box {:.17g} {:.17g} {:.17g}\n", p.box.lengths()[0], p.box.lengths()[1], p.box.lengths()[2]);
  for (std::size_t i = 0; i < p.particles.size(); ++i) {
    const auto& x = p.particles.position[i];
    const auto& v = p.particles.velocity[i];
    const auto& w = p.particles.angular_velocity[i];
    values << fmt::format("grain {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n",
                          p.particles.id[i], x[0], x[1], x[2], p.particles.radius[i], p.particles.mass[i], v[0], v[1],
                          v[2], w[0], w[1], w[2]);
  }
  for (std::size_t c = 0; c < p.contacts.size(); ++c) {
    const auto& t = p.contacts.tangential_force[c];
    values << fmt::format("contact {} {} {:.17g} {:.17g} {:.17g} {:.17g} {}\n", p.contacts.pairs[c][0],
                          p.contacts.pairs[c][1], p.contacts.normal_force[c], t[0], t[1], t[2],
                          static_cast<int>(p.contacts.sliding[c]));
  }
  values.close();
  ASSERT_TRUE(values) << "could not write " << target << ".values.txt";
  std::cout << "[ info ] wrote " << target << ": " << p.particles.size() << " grains, " << p.contacts.size()
            << " contacts\n";
}

}  // namespace
}  // namespace granjam
