// Tests of the LAMMPS data file I/O (io/lammps_data.hpp) and of atomic file writes
// (io/atomic_file.hpp).
//
//   * write_file_atomically: the final path holds either the old or the complete new content;
//     a throwing writer or an unwritable directory leaves no file behind.
//   * Round trip: write_lammps_data then read_lammps_data reproduces box lengths, positions,
//     velocities, spins, radii and masses bit for bit (2D and 3D, polydisperse, random
//     densities).
//   * A hand-written file (box origin not at 0, atoms out of id order, image flags, positions
//     outside the box, Masses and Pair Coeffs sections, comments, blank lines, CRLF) is read with
//     positions shifted by -lo and wrapped.
//   * Malformed and truncated files throw InputError naming the file and the line.
//   * When LAMMPS (`lmp`) is on PATH: LAMMPS reads granjam's files (3D and 2D), reports the same
//     total mass (sphere masses also in 2D), and its own write_data output reads back with the
//     same positions and radii.
//
// The suites are named lammps_data and lammps_atomic_file so that `ctest -R lammps` (a
// case-sensitive match on "Suite.Test") selects all of them.
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "granjam/io/atomic_file.hpp"
#include "granjam/io/lammps_data.hpp"
#include "granjam/setup/random_gas.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {
namespace {

namespace fs = std::filesystem;

using testing_support::TempDir;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// ---------------------------------------------------------------------------------------------
// Atomic writes

TEST(lammps_atomic_file, WritesAndReplacesContent) {
  TempDir dir;
  const std::string path = dir.file("out.txt");
  io::write_file_atomically(path, [](std::ostream& os) { os << "first\n"; });
  EXPECT_EQ(read_text(path), "first\n");
  io::write_file_atomically(path, [](std::ostream& os) {
    for (int i = 0; i < 100000; ++i) os << i << '\n';  // several buffer fills
  });
  const std::string text = read_text(path);
  EXPECT_EQ(text.substr(0, 4), "0\n1\n");
  EXPECT_EQ(text.substr(text.size() - 6), "99999\n");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"}) << "temporary files left behind";
}

// A killed writer's "<path>.tmp.<pid>.<n>" is removed by the next successful write of <path>
// once its process is gone and it has not changed for kStaleTemporarySeconds; a live process's
// temporary, a fresh one (a writer on another host may own it), another path's and a name of
// another shape stay.
TEST(lammps_atomic_file, StaleTemporariesOfDeadWritersAreRemoved) {
  pid_t dead = 4194301;  // near the largest pid Linux gives: no process, in all likelihood
  while (dead > 1000 && (::kill(dead, 0) == 0 || errno != ESRCH)) --dead;
  ASSERT_GT(dead, 1000) << "no free pid found";
  TempDir dir;
  const std::string path = dir.file("out.h5");
  const auto old_time = fs::file_time_type::clock::now() - std::chrono::seconds(io::kStaleTemporarySeconds + 60);
  auto leftover = [&](const std::string& name, bool old) {
    write_text(dir.file(name), "partial");
    if (old) fs::last_write_time(dir.file(name), old_time);
  };
  const std::string stale = fmt::format("out.h5.tmp.{}.7", dead);
  const std::string live = fmt::format("out.h5.tmp.{}.3", static_cast<long>(::getppid()));
  const std::string fresh = fmt::format("out.h5.tmp.{}.8", dead);
  const std::string other = fmt::format("other.h5.tmp.{}.1", dead);
  const std::string odd = fmt::format("out.h5.tmp.{}.x", dead);
  leftover(stale, true);
  leftover(live, true);
  leftover(fresh, false);
  leftover(other, true);
  leftover(odd, true);
  io::write_file_atomically(path, [](std::ostream& os) { os << "complete\n"; });
  EXPECT_EQ(read_text(path), "complete\n");
  std::vector<std::string> expected = {"out.h5", live, fresh, other, odd};
  std::sort(expected.begin(), expected.end());
  std::vector<std::string> entries = dir.entries();
  std::sort(entries.begin(), entries.end());
  EXPECT_EQ(entries, expected);
}

TEST(lammps_atomic_file, ThrowingWriterLeavesOldFileAndNoTemporary) {
  TempDir dir;
  const std::string path = dir.file("out.txt");
  write_text(path, "old content\n");
  EXPECT_THROW(io::write_file_atomically(path,
                                         [](std::ostream& os) {
                                           os << std::string(200000, 'x');  // partly on disk already
                                           throw std::logic_error("writer failed");
                                         }),
               std::logic_error);
  EXPECT_EQ(read_text(path), "old content\n");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});

  const std::string fresh = dir.file("fresh.txt");
  EXPECT_THROW(io::write_file_atomically(fresh, [](std::ostream&) { throw std::runtime_error("no"); }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST(lammps_atomic_file, MissingDirectoryIsAOneLineRuntimeError) {
  TempDir dir;
  const std::string path = dir.file("no_such_dir/out.txt");
  try {
    io::write_file_atomically(path, [](std::ostream& os) { os << "x"; });
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_TRUE(dir.entries().empty());
}

// ---------------------------------------------------------------------------------------------
// Round trip

/// Random grains: positions of a random gas, then polydisperse radii and random densities via
/// Particles::add, random velocities and spins.
template <int D>
io::LammpsData<D> random_state(std::size_t n, std::uint64_t seed) {
  const GasState<D> gas = random_gas<D>(n, kDefaultRadius, 2500.0, D == 3 ? 0.1 : 0.2, seed);
  std::mt19937_64 rng(seed + 17);
  io::LammpsData<D> s;
  s.box = gas.box;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = kDefaultRadius * (0.6 + 0.8 * uniform01(rng));
    const double rho = 2500.0 * (0.5 + uniform01(rng));
    s.particles.add(gas.particles.position[i], r, rho);
  }
  randomize_velocities(s.particles, 0.7, rng);
  for (auto& w : s.particles.angular_velocity) {
    if constexpr (D == 2) {
      w = 5e3 * (2.0 * uniform01(rng) - 1.0);
    } else {
      for (int k = 0; k < 3; ++k) w[k] = 5e3 * (2.0 * uniform01(rng) - 1.0);
    }
  }
  return s;
}

template <int D>
void check_round_trip(std::size_t n, std::uint64_t seed) {
  TempDir dir;
  const std::string path = dir.file("state.data");
  const io::LammpsData<D> s = random_state<D>(n, seed);
  io::write_lammps_data<D>(path, s.box, s.particles, "granjam round trip\nsecond line joins the title");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"state.data"});
  const std::string text = read_text(path);
  EXPECT_EQ(text.substr(0, text.find('\n')), "granjam round trip second line joins the title");
  EXPECT_NE(text.find("\nAtoms # sphere\n"), std::string::npos);
  EXPECT_NE(text.find(fmt::format("\n{} atoms\n1 atom types\n", n)), std::string::npos);

  const io::LammpsData<D> r = io::read_lammps_data<D>(path);
  ASSERT_EQ(r.particles.size(), n);
  ASSERT_EQ(r.ids.size(), n);
  for (int k = 0; k < D; ++k) {
    EXPECT_EQ(bits(r.box.lengths()[k]), bits(s.box.lengths()[k])) << "axis " << k;
    EXPECT_EQ(r.box.strain_rate()[k], 0.0);
  }
  for (std::size_t i = 0; i < n; ++i) {
    SCOPED_TRACE(fmt::format("grain {}", i));
    EXPECT_EQ(r.ids[i], static_cast<long long>(i + 1));
    for (int k = 0; k < D; ++k) {
      EXPECT_EQ(bits(r.particles.position[i][k]), bits(s.particles.position[i][k]));
      EXPECT_EQ(bits(r.particles.velocity[i][k]), bits(s.particles.velocity[i][k]));
    }
    if constexpr (D == 2) {
      EXPECT_EQ(bits(r.particles.angular_velocity[i]), bits(s.particles.angular_velocity[i]));
    } else {
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(bits(r.particles.angular_velocity[i][k]), bits(s.particles.angular_velocity[i][k]));
    }
    EXPECT_EQ(bits(r.particles.radius[i]), bits(s.particles.radius[i]));
    EXPECT_EQ(bits(r.particles.mass[i]), bits(s.particles.mass[i]));
    EXPECT_EQ(bits(r.particles.inverse_mass[i]), bits(s.particles.inverse_mass[i]));
    EXPECT_EQ(bits(r.particles.inverse_inertia[i]), bits(s.particles.inverse_inertia[i]));
  }
}

TEST(lammps_data, RoundTripIsBitwise2D) { check_round_trip<2>(400, 11); }
TEST(lammps_data, RoundTripIsBitwise3D) { check_round_trip<3>(400, 12); }

TEST(lammps_data, EmptyStateRoundTrips) {
  TempDir dir;
  const std::string path = dir.file("empty.data");
  io::write_lammps_data<3>(path, PeriodicBox<3>(Vec<3>{{1.0, 2.0, 3.0}}), Particles<3>{}, "empty");
  const io::LammpsData<3> r = io::read_lammps_data<3>(path);
  EXPECT_EQ(r.particles.size(), 0u);
  EXPECT_EQ(r.box.lengths(), (Vec<3>{{1.0, 2.0, 3.0}}));
}

TEST(lammps_data, TwoDimensionalFileHasFlatZ) {
  TempDir dir;
  const std::string path = dir.file("flat.data");
  const io::LammpsData<2> s = random_state<2>(20, 5);
  io::write_lammps_data<2>(path, s.box, s.particles, "flat");
  const std::string text = read_text(path);
  const double rmax = s.particles.max_radius();
  EXPECT_NE(text.find(fmt::format("\n{:.17g} {:.17g} zlo zhi\n", -rmax, rmax)), std::string::npos) << text;
  std::istringstream in(text.substr(text.find("Atoms # sphere")));
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream fields(line);
    double id, type, d, rho, x, y, z;
    ASSERT_TRUE(fields >> id >> type >> d >> rho >> x >> y >> z) << line;
    EXPECT_EQ(z, 0.0) << line;
  }
}

TEST(lammps_data, WriterRejectsUnrepresentableStateAndCreatesNoFile) {
  TempDir dir;
  const std::string path = dir.file("bad.data");
  io::LammpsData<3> s = random_state<3>(10, 3);
  s.particles.position[4][1] = std::nan("");
  EXPECT_THROW(io::write_lammps_data<3>(path, s.box, s.particles, "bad"), std::runtime_error);
  s = random_state<3>(10, 3);
  s.particles.radius[2] = 0.0;
  EXPECT_THROW(io::write_lammps_data<3>(path, s.box, s.particles, "bad"), std::runtime_error);
  EXPECT_TRUE(dir.entries().empty());
}

// ---------------------------------------------------------------------------------------------
// Hand-written files

TEST(lammps_data, ReadsHandWrittenFile3D) {
  TempDir dir;
  const std::string path = dir.file("hand.data");
  write_text(path,
             "3 atoms   # the title line is skipped whatever it says\n"
             "\n"
             "# a comment line in the header\n"
             "3 atoms\n"
             "2 atom types\n"
             "0 bonds\n"
             "   -1.0 2.0 xlo xhi\n"
             "0.5 1.5 ylo yhi    # trailing comment\n"
             "-2 2 zlo zhi\n"
             "0.0 0.0 0.0 xy xz yz\n"
             "\n"
             "Masses\n"
             "\n"
             "1 1.0\n"
             "2 2.0   # skipped\n"
             "\n"
             "Pair Coeffs # granular\n"
             "\n"
             "1 1 hertz 1.0\n"
             "\n"
             "Atoms # sphere\n"
             "\n"
             "3 2 0.2 1000 2.5 0.6 -1.5 -1 0 0\n"
             "\n"
             "# atom 1 has no image flags in this file\n"
             "1 1 0.1 2000 -0.5 1.0 0.0\n"
             "2\t1  3e-1 1.5e3 0.0 0.75 1.0  0 2 -3\n"
             "\n"
             "Velocities\n"
             "\n"
             "2 0.1 0.2 0.3 1 2 3\n"
             "3 0 0 0 0 0 0\n"
             "1 -0.1 -0.2 -0.3 -1 -2 -3\n");
  const io::LammpsData<3> d = io::read_lammps_data<3>(path);
  ASSERT_EQ(d.particles.size(), 3u);
  EXPECT_EQ(d.ids, (std::vector<long long>{1, 2, 3}));
  EXPECT_EQ(d.box.lengths(), (Vec<3>{{3.0, 1.0, 4.0}}));
  const auto& p = d.particles;
  // Shifted by -lo = (1, -0.5, 2); atom 3 lies beyond xhi and wraps from 3.5 to 0.5.
  EXPECT_EQ(p.position[0], (Vec<3>{{0.5, 0.5, 2.0}}));
  EXPECT_EQ(p.position[1], (Vec<3>{{1.0, 0.25, 3.0}}));
  EXPECT_EQ(p.position[2], (Vec<3>{{0.5, 0.6 - 0.5, -1.5 + 2.0}}));
  EXPECT_EQ(p.radius, (std::vector<double>{0.05, 0.15, 0.1}));
  EXPECT_EQ(p.mass[0], sphere_mass(0.05, 2000.0));
  EXPECT_EQ(p.mass[1], sphere_mass(0.15, 1500.0));
  EXPECT_EQ(p.mass[2], sphere_mass(0.1, 1000.0));
  EXPECT_EQ(p.velocity[0], (Vec<3>{{-0.1, -0.2, -0.3}}));
  EXPECT_EQ(p.velocity[1], (Vec<3>{{0.1, 0.2, 0.3}}));
  EXPECT_EQ(p.velocity[2], (Vec<3>{}));
  EXPECT_EQ(p.angular_velocity[0], (Vec<3>{{-1.0, -2.0, -3.0}}));
  EXPECT_EQ(p.angular_velocity[1], (Vec<3>{{1.0, 2.0, 3.0}}));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(p.force[i], (Vec<3>{}));
    EXPECT_EQ(p.inverse_inertia[i], 1.0 / sphere_moment_of_inertia(p.mass[i], p.radius[i]));
  }
}

TEST(lammps_data, ReadsHandWrittenFile2DWithCrlfAndNoVelocities) {
  TempDir dir;
  const std::string path = dir.file("hand2d.data");
  write_text(path,
             "LAMMPS data file\r\n"
             "\r\n"
             "2 atoms\r\n"
             "1 atom types\r\n"
             "10 20 xlo xhi\r\n"
             "-5 5 ylo yhi\r\n"
             "-0.5 0.5 zlo zhi\r\n"
             "\r\n"
             "Atoms\r\n"
             "\r\n"
             "20 1 1.0 3.0 12.0 -6.0 0.0 0 1 0\r\n"
             "7 1 2.0 3.0 19.5 4.0 0.0\r\n");
  const io::LammpsData<2> d = io::read_lammps_data<2>(path);
  ASSERT_EQ(d.particles.size(), 2u);
  EXPECT_EQ(d.ids, (std::vector<long long>{7, 20}));
  EXPECT_EQ(d.box.lengths(), (Vec<2>{{10.0, 10.0}}));
  EXPECT_EQ(d.particles.position[0], (Vec<2>{{9.5, 9.0}}));
  EXPECT_EQ(d.particles.position[1], (Vec<2>{{2.0, 9.0}}));  // y = -6 wraps from -1 to 9
  EXPECT_EQ(d.particles.radius, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(d.particles.mass[0], sphere_mass(1.0, 3.0));  // sphere mass, also in 2D
  EXPECT_EQ(d.particles.velocity[0], (Vec<2>{}));
  EXPECT_EQ(d.particles.angular_velocity[1], 0.0);
}

// ---------------------------------------------------------------------------------------------
// Malformed files

/// A valid 3D file; the comment gives each line's number.
std::vector<std::string> base_lines() {
  return {
      "title",                      // 1
      "",                           // 2
      "4 atoms",                    // 3
      "1 atom types",               // 4
      "0 1 xlo xhi",                // 5
      "0 1 ylo yhi",                // 6
      "0 1 zlo zhi",                // 7
      "",                           // 8
      "Atoms # sphere",             // 9
      "",                           // 10
      "1 1 0.1 1000 0.1 0.1 0.1",   // 11
      "2 1 0.1 1000 0.3 0.3 0.3",   // 12
      "3 1 0.1 1000 0.5 0.5 0.5",   // 13
      "4 1 0.1 1000 0.7 0.7 0.7",   // 14
      "",                           // 15
      "Velocities",                 // 16
      "",                           // 17
      "1 0 0 0 0 0 0",              // 18
      "2 0 0 0 0 0 0",              // 19
      "3 0 0 0 0 0 0",              // 20
      "4 0 0 0 0 0 0",              // 21
  };
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

struct BadCase {
  std::string name;
  std::string text;
  int dimension;
  int line;          ///< expected in what() as "line N:"
  std::string word;  ///< expected somewhere in what()
};

std::string with_line(int number, const std::string& text) {
  auto lines = base_lines();
  lines[static_cast<std::size_t>(number - 1)] = text;
  return join_lines(lines);
}
std::string first_lines(int count) {
  auto lines = base_lines();
  lines.resize(static_cast<std::size_t>(count));
  return join_lines(lines);
}

TEST(lammps_data, BaseFileOfTheMalformedCasesIsValid) {
  TempDir dir;
  const std::string path = dir.file("base.data");
  write_text(path, join_lines(base_lines()));
  EXPECT_EQ(io::read_lammps_data<3>(path).particles.size(), 4u);
}

// A 3D file read as 2D lost z (granjam export --dim 2 wrote every z as 0, the grains overlapping);
// it is refused as granjam import refuses it, naming --dim, the file and the two lines.
TEST(lammps_data, RefusesA3DFileReadAs2D) {
  TempDir dir;
  const std::string path = dir.file("base.data");
  write_text(path, join_lines(base_lines()));
  try {
    (void)io::read_lammps_data<2>(path);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "--dim");
    EXPECT_EQ(std::string(e.what()),
              "2D needs every grain at the same z, but " + path + " line 11 has z = 0.1 and line 12 z = 0.3");
  }
  // One plane, at any z inside the box, reads in 2D.
  auto planar = base_lines();
  for (int line = 11; line <= 14; ++line) planar[line - 1] = fmt::format("{} 1 0.1 1000 0.{} 0.{} 0.25", line - 10, line - 9, line - 9);
  write_text(path, join_lines(planar));
  EXPECT_EQ(io::read_lammps_data<2>(path).particles.size(), 4u);
}

TEST(lammps_data, RejectsMalformedAndTruncatedFilesNamingTheLine) {
  std::string truncated_mid_line = first_lines(11) + "2 1 0.1 10";  // cut inside line 12
  auto no_x = base_lines();
  no_x[4] = "";
  auto two_d_z = base_lines();
  two_d_z[6] = "-0.2 0.2 zlo zhi";  // holds line 11 (z = 0.1), not line 12 (z = 0.3)
  const std::vector<BadCase> cases = {
      {"missing value", with_line(12, "2 1 0.1 1000 0.3 0.3"), 3, 12, "6 values"},
      {"non-numeric value", with_line(12, "2 1 0.1 1000 0.3 abc 0.3"), 3, 12, "'abc' is not a finite number"},
      {"nan coordinate", with_line(12, "2 1 0.1 1000 nan 0.3 0.3"), 3, 12, "not a finite number"},
      {"non-integer id", with_line(12, "2.5 1 0.1 1000 0.3 0.3 0.3"), 3, 12, "atom id"},
      {"zero diameter", with_line(12, "2 1 0 1000 0.3 0.3 0.3"), 3, 12, "diameter must be positive"},
      {"negative diameter", with_line(12, "2 1 -0.1 1000 0.3 0.3 0.3"), 3, 12, "diameter must be positive"},
      {"zero density", with_line(12, "2 1 0.1 0 0.3 0.3 0.3"), 3, 12, "density must be positive"},
      {"type out of range", with_line(12, "2 2 0.1 1000 0.3 0.3 0.3"), 3, 12, "atom type 2"},
      {"bad image flag", with_line(12, "2 1 0.1 1000 0.3 0.3 0.3 0 x 0"), 3, 12, "image flag"},
      {"duplicate id", with_line(12, "1 1 0.1 1000 0.3 0.3 0.3"), 3, 12, "duplicate atom id 1 (first on line 11)"},
      {"more atoms than declared", with_line(3, "3 atoms"), 3, 14, "more lines than the 3 atoms"},
      {"fewer atoms than declared", with_line(3, "5 atoms"), 3, 16, "has 4 of the 5 atoms"},
      {"truncated in Atoms", first_lines(12), 3, 13, "unexpected end of file"},
      {"truncated inside a line", truncated_mid_line, 3, 12, "4 values"},
      {"truncated in Velocities", first_lines(19), 3, 20, "unexpected end of file"},
      {"truncated in header", first_lines(5), 3, 6, "no 'ylo yhi'"},
      {"velocity for unknown id", with_line(20, "7 0 0 0 0 0 0"), 3, 20, "atom id 7"},
      {"second velocity of an atom", with_line(20, "2 0 0 0 0 0 0"), 3, 20, "second velocity for atom id 2"},
      {"velocity with missing value", with_line(20, "3 0 0 0 0 0"), 3, 20, "6 values"},
      {"atom style not sphere", with_line(9, "Atoms # atomic"), 3, 9, "atom style 'atomic'"},
      {"triclinic box", with_line(8, "0.1 0 0 xy xz yz"), 3, 8, "triclinic"},
      {"bonds", with_line(8, "2 bonds"), 3, 8, "unsupported header line '2 bonds'"},
      {"unknown section", with_line(15, "Bonds"), 3, 15, "unsupported section 'Bonds'"},
      {"second Atoms section", with_line(16, "Atoms"), 3, 16, "second Atoms section"},
      {"inverted box", with_line(5, "1 0 xlo xhi"), 3, 5, "xhi (0) must exceed xlo (1)"},
      {"missing box line", join_lines(no_x), 3, 9, "no 'xlo xhi'"},
      {"missing zlo zhi in 3D", with_line(7, ""), 3, 9, "no 'zlo zhi'"},
      {"fractional atom types", with_line(4, "1.5 atom types"), 3, 4, "not a non-negative integer"},
      {"header garbage", with_line(8, "hello world"), 3, 8, "unsupported section 'hello world'"},
      {"duplicate header line", with_line(8, "4 atoms"), 3, 8, "second 'atoms' line"},
      {"2D atom beyond the z box", join_lines(two_d_z), 2, 12, "z = 0.3"},
      {"empty file", "", 3, 1, "empty file"},
      {"title only", "title\n", 3, 2, "no 'atoms' line"},
  };
  TempDir dir;
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.file("bad.data");
    write_text(path, c.text);
    try {
      if (c.dimension == 2)
        (void)io::read_lammps_data<2>(path);
      else
        (void)io::read_lammps_data<3>(path);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.parameter(), path);
      EXPECT_EQ(what.rfind(fmt::format("line {}: ", c.line), 0), 0u) << what;
      EXPECT_NE(what.find(c.word), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

TEST(lammps_data, MissingFileIsAnInputError) {
  TempDir dir;
  const std::string path = dir.file("absent.data");
  try {
    (void)io::read_lammps_data<3>(path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), path);
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// LAMMPS itself

bool have_lammps() { return std::system("command -v lmp >/dev/null 2>&1") == 0; }

/// Writes a 50-grain random gas, lets LAMMPS read it, report its total mass and write its own
/// data file, and compares.
template <int D>
void check_with_lammps() {
  if (!have_lammps()) GTEST_SKIP() << "LAMMPS executable 'lmp' not found on PATH; LAMMPS compatibility not checked";
  TempDir dir;
  io::LammpsData<D> s = random_state<D>(50, 2024 + D);
  const std::string data = dir.file("granjam.data");
  io::write_lammps_data<D>(data, s.box, s.particles, fmt::format("granjam {}D check", D));
  write_text(dir.file("in.check"), fmt::format("units si\n"
                                               "atom_style sphere\n"
                                               "dimension {}\n"
                                               "boundary p p p\n"
                                               "read_data granjam.data\n"
                                               "variable m equal mass(all)\n"
                                               "print \"MASS $(v_m:%.17g)\" file mass.txt\n"
                                               "write_data out.data\n",
                                               D));
  const std::string command =
      fmt::format("cd '{}' && lmp -log log.lammps -screen none -in in.check >lmp_output.txt 2>&1", dir.path().string());
  const int status = std::system(command.c_str());
  ASSERT_EQ(status, 0) << "LAMMPS failed on granjam's data file:\n"
                       << read_text(dir.file("lmp_output.txt")) << read_text(dir.file("log.lammps"));

  const std::string mass_line = read_text(dir.file("mass.txt"));
  ASSERT_EQ(mass_line.rfind("MASS ", 0), 0u) << mass_line << read_text(dir.file("log.lammps"));
  const double lammps_mass = std::stod(mass_line.substr(5));
  double sphere_total = 0.0;
  double disk_total = 0.0;  // the mass with the density taken per disk area (pi r^2)
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    sphere_total += s.particles.mass[i];
    const double r = s.particles.radius[i];
    disk_total += s.particles.mass[i] / (4.0 / 3.0 * M_PI * r * r * r) * M_PI * r * r;
  }
  if constexpr (D == 2) {
    std::cout << fmt::format("[ LAMMPS ] 2D total mass: LAMMPS {:.17g}, granjam (sphere masses) {:.17g}, "
                             "with density per disk area it would be {:.17g}\n",
                             lammps_mass, sphere_total, disk_total);
  } else {
    std::cout << fmt::format("[ LAMMPS ] 3D total mass: LAMMPS {:.17g}, granjam {:.17g}\n", lammps_mass, sphere_total);
  }
  ::testing::Test::RecordProperty("lammps_total_mass", fmt::format("{:.17g}", lammps_mass));
  EXPECT_NEAR(lammps_mass, sphere_total, 1e-12 * sphere_total)
      << (std::abs(lammps_mass - disk_total) < 1e-9 * disk_total ? "LAMMPS used the disk-area mass convention"
                                                                 : "LAMMPS mass matches neither convention");

  const io::LammpsData<D> back = io::read_lammps_data<D>(dir.file("out.data"));
  ASSERT_EQ(back.particles.size(), s.particles.size());
  for (int k = 0; k < D; ++k) EXPECT_NEAR(back.box.lengths()[k], s.box.lengths()[k], 1e-12 * s.box.lengths()[k]);
  const double tolerance = 1e-12 * s.box.min_length();
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    SCOPED_TRACE(fmt::format("grain {}", i));
    ASSERT_EQ(back.ids[i], static_cast<long long>(i + 1));
    const Vec<D> dx = s.box.minimum_image(back.particles.position[i] - s.particles.position[i]);
    EXPECT_LE(norm(dx), tolerance);
    EXPECT_NEAR(back.particles.radius[i], s.particles.radius[i], 1e-12 * s.particles.radius[i]);
    EXPECT_NEAR(back.particles.mass[i], s.particles.mass[i], 1e-12 * s.particles.mass[i]);
    for (int k = 0; k < D; ++k) EXPECT_NEAR(back.particles.velocity[i][k], s.particles.velocity[i][k], 1e-12);
  }
}

TEST(lammps_data, LammpsReadsGranjamFiles3D) { check_with_lammps<3>(); }
TEST(lammps_data, LammpsReadsGranjamFiles2D) { check_with_lammps<2>(); }

}  // namespace
}  // namespace granjam
