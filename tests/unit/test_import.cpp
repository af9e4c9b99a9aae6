// Tests of the import of other codes' packings (io/lammps_dump, io/yade_text, io/import_sources,
// analysis/import_check; docs/import.md).
//
//   * Text tokens: CSV and white-space fields, significant digits of a number token.
//   * LAMMPS dumps: the last frame by default, a frame by timestep, an unknown timestep named
//     with the file's timesteps; truncated frames, short rows, bad numbers, a tilted box and
//     a missing item rejected with InputError naming the file and the line.
//   * YADE tables: directives (cell, mu, count), CSV, a count that does not match the rows.
//   * --local-columns: unknown, repeated and incomplete column sets rejected.
//   * The packing: grains sorted by id (granjam id = LAMMPS id - 1), positions shifted by -lo,
//     image flags applied and wrapped; a force listed on the second grain of a pair negated
//     onto the first; F_n and F_t along the minimum-image branch vector across the boundary;
//     listed pairs that do not touch dropped and counted; touching pairs that are not listed
//     counted; attractive normal forces counted and set to 0; sliding flags; YADE's sign
//     2D from equal z; force and torque balance of a symmetric
//     lattice (static) and of a perturbed one (not static).
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"

#include <cmath>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "granjam/analysis/import_check.hpp"
#include "granjam/io/import_sources.hpp"
#include "granjam/io/lammps_dump.hpp"
#include "granjam/io/text_tokens.hpp"
#include "granjam/io/yade_text.hpp"
#include "granjam/util/errors.hpp"

namespace granjam {
namespace {

using testing_support::TempDir;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

/// Runs f, expects an InputError whose parameter is `parameter` and whose message contains
/// `needle` (and is one line).
template <class F>
void expect_input_error(F&& f, const std::string& parameter, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected '" << needle << "')";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), parameter);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

std::string frame(long long step, const std::string& box, const std::string& item, const std::string& rows,
                  int count, bool local = false) {
  return fmt::format("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF {}\n{}\nITEM: BOX BOUNDS {}\n0 10\n0 10\n0 10\nITEM: {}\n{}",
                     step, local ? "ENTRIES" : "ATOMS", count, box, item, rows);
}

TEST(import_tokens, fields_and_digits) {
  EXPECT_EQ(io::split_fields("1, 2 ,3").size(), 3u);
  EXPECT_EQ(io::split_fields("1, 2 ,3")[1], "2");
  EXPECT_EQ(io::split_fields("a  b\tc").size(), 3u);
  EXPECT_EQ(io::split_fields("a,,c")[1], "");
  EXPECT_EQ(io::significant_digits("1.2500e-3"), 5);
  EXPECT_EQ(io::significant_digits("0.000125"), 3);
  EXPECT_EQ(io::significant_digits("-5.4695241972394404e-04"), 17);
  EXPECT_EQ(io::significant_digits("100"), 1);
}

// Messages that quote a file's bytes stay one printable line; an HDF5 file is named as such; a
// directory opened as a text file is named as one.
TEST(import_tokens, printable_excerpts_and_binary_signatures) {
  EXPECT_EQ(io::printable_excerpt("abc def"), "abc def");
  EXPECT_EQ(io::printable_excerpt(std::string("a\0b\x89\n\x7f", 6)), "a?b???");
  EXPECT_EQ(io::printable_excerpt(std::string(100, 'x'), 10), "xxxxxxxxxx...");
  EXPECT_EQ(io::binary_format_of(std::string("\x89HDF\r", 5)), std::optional<std::string>("HDF5"));
  EXPECT_EQ(io::binary_format_of(std::string("\x89HDF\r\n\x1a\n\0\0", 10)), std::optional<std::string>("HDF5"));
  EXPECT_FALSE(io::binary_format_of("LAMMPS data file").has_value());
  EXPECT_FALSE(io::binary_format_of("").has_value());
  TempDir dir;
  EXPECT_NE(std::string(io::read_failure(dir.path().string(), 0).what()).find("is a directory"), std::string::npos);
  EXPECT_EQ(std::string(io::read_failure(dir.file("x"), 7).what()), "read error after line 7");
}

TEST(import_dump, frames_by_timestep) {
  TempDir dir;
  const std::string path = dir.file("a.dump");
  write_text(path, frame(0, "pp pp pp", "ATOMS id x", "1 0.5\n2 1.5\n", 2) +
                       frame(100, "pp pp pp", "ATOMS id x", "1 0.25\n2 1.25\n", 2));
  const io::DumpFrame last = io::read_lammps_dump(path, std::nullopt);
  EXPECT_EQ(last.timestep, 100);
  EXPECT_EQ(last.table.rows(), 2u);
  EXPECT_DOUBLE_EQ(last.table.at(0, 1), 0.25);
  EXPECT_EQ(last.table.row_line[0], 21u);
  EXPECT_EQ(last.boundary[0], "pp");
  const io::DumpFrame first = io::read_lammps_dump(path, 0);
  EXPECT_DOUBLE_EQ(first.table.at(1, 1), 1.5);
  expect_input_error([&] { io::read_lammps_dump(path, 50); }, path, "no frame of timestep 50 (the file has timesteps 0, 100)");
  EXPECT_TRUE(io::is_lammps_dump(path));
}

TEST(import_dump, malformed_files_name_the_line) {
  TempDir dir;
  const std::string path = dir.file("bad.dump");
  // Truncated: 3 rows declared, 2 written.
  write_text(path, frame(5, "pp pp pp", "ATOMS id x y z", "1 0 0 0\n2 1 1 1\n", 3));
  expect_input_error([&] { io::read_lammps_dump(path, std::nullopt); }, path,
                     "line 12: unexpected end of file: timestep 5 has 2 of the 3 rows declared on line 4");
  // Cut inside a line: a short row.
  write_text(path, frame(5, "pp pp pp", "ATOMS id x y z", "1 0 0 0\n2 1 1", 2));
  expect_input_error([&] { io::read_lammps_dump(path, std::nullopt); }, path,
                     "line 11: 3 values, expected 4 (the columns named on line 9)");
  // A value that is not a number.
  write_text(path, frame(5, "pp pp pp", "ATOMS id x y z", "1 0 0 0\n2 1 nan? 1\n", 2));
  expect_input_error([&] { io::read_lammps_dump(path, std::nullopt); }, path, "line 11: column 'y': 'nan?' is not a finite number");
  // A frame cut before its rows, followed by the next frame.
  write_text(path, frame(5, "pp pp pp", "ATOMS id x", "1 0\n", 2) + frame(6, "pp pp pp", "ATOMS id x", "1 0\n2 0\n", 2));
  expect_input_error([&] { io::read_lammps_dump(path, std::nullopt); }, path, "line 11: 'ITEM: TIMESTEP' after 1 of the 2 rows");
  // Header items.
  write_text(path, "ITEM: TIMESTEP\nfive\n");
  expect_input_error([&] { io::read_lammps_dump(path, std::nullopt); }, path, "line 2: timestep 'five' is not an integer");
  write_text(path, "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n");
  expect_input_error([&] { io::read_lammps_dump(path, std::nullopt); }, path, "line 4: unexpected end of file: expected the number of rows");
  write_text(path, "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz pp pp pp\n0 1 0.1\n0 1 0\n0 1 0\n");
  expect_input_error([&] { io::read_lammps_dump(path, std::nullopt); }, path, "line 6: tilted (triclinic) box");
  write_text(path, "hello\n");
  expect_input_error([&] { io::read_lammps_dump(path, std::nullopt); }, path, "line 1: expected 'ITEM: TIMESTEP', found 'hello'");
  write_text(path, "");
  expect_input_error([&] { io::read_lammps_dump(path, std::nullopt); }, path, "empty file");
  expect_input_error([&] { io::read_lammps_dump(dir.file("missing.dump"), std::nullopt); }, dir.file("missing.dump"),
                     "cannot open");
}

TEST(import_yade, tables_and_directives) {
  TempDir dir;
  const std::string path = dir.file("bodies.csv");
  write_text(path, "# exported by YADE\n# cell 1 2 3\n# mu 0.25\n# count 2\nid,x,y,z,radius\n0,0.1,0.2,0.3,0.05\n1,0.5,0.5,0.5,0.05\n");
  const io::TextTable t = io::read_text_table(path, "bodies");
  EXPECT_EQ(t.table.rows(), 2u);
  EXPECT_EQ(t.table.columns[4], "radius");
  EXPECT_DOUBLE_EQ(t.table.at(1, 1), 0.5);
  EXPECT_DOUBLE_EQ(t.directives.at("cell").values[2], 3.0);
  EXPECT_DOUBLE_EQ(t.directives.at("mu").values[0], 0.25);
  write_text(path, "# count 3\nid x y z radius\n0 0.1 0.2 0.3 0.05\n1 0.5 0.5 0.5 0.05\n");
  expect_input_error([&] { io::read_text_table(path, "bodies"); }, path,
                     "line 5: unexpected end of file: 2 rows, but line 1 declares 3");
  write_text(path, "# cell 1 2\nid x\n");
  expect_input_error([&] { io::read_text_table(path, "bodies"); }, path, "line 1: '# cell' needs 3 numbers (got 2)");
  write_text(path, "# nothing\n");
  expect_input_error([&] { io::read_text_table(path, "bodies"); }, path, "no header line naming the columns of the bodies");
}

TEST(import_columns, local_column_lists) {
  EXPECT_EQ(io::parse_local_columns("--local-columns", "id1,id2,-,fx,fy,fz").size(), 6u);
  EXPECT_EQ(io::parse_local_columns("--local-columns", io::default_local_columns("lammps")).size(), 8u);
  expect_input_error([] { io::parse_local_columns("--local-columns", "id1,id2,fx,fy,fq"); }, "--local-columns",
                     "unknown column 'fq'");
  expect_input_error([] { io::parse_local_columns("--local-columns", "id1,id1,fx,fy,fz"); }, "--local-columns",
                     "column 'id1' named twice");
  expect_input_error([] { io::parse_local_columns("--local-columns", "id1,id2,fx,fy"); }, "--local-columns",
                     "needs all of fx, fy and fz");
  expect_input_error([] { io::parse_local_columns("--local-columns", "id1,id2,fx,fy,fz,ftx,fty,ftz"); },
                     "--local-columns", "not both");
  expect_input_error([] { io::parse_local_columns("--local-columns", "id1,fnx,fny,fnz"); }, "--local-columns",
                     "id1 and id2");
}

// --- the packing --------------------------------------------------------------------------------

/// A state of grains of radius r at the given positions in a box [lo, lo + L)^3.
io::ImportedState state_of(const std::vector<io::Triple>& x, double r, double lo, double length) {
  io::ImportedState s;
  s.format = "lammps";
  s.grains_file = "atoms.dump";
  s.contacts_file = "pairs.dump";
  s.lo = {lo, lo, lo};
  s.hi = {lo + length, lo + length, lo + length};
  s.boundary = {"pp", "pp", "pp"};
  for (std::size_t k = 0; k < x.size(); ++k) {
    io::ImportedGrain g;
    g.id = static_cast<long long>(k) + 1;
    g.position = x[k];
    g.radius = r;
    g.mass = 1.0;
    g.line = 10 + k;
    s.grains.push_back(g);
  }
  return s;
}

io::ImportedContact contact(long long id1, long long id2, io::Triple f, std::size_t line) {
  io::ImportedContact c;
  c.id1 = id1;
  c.id2 = id2;
  c.force_on_first = f;
  c.line = line;
  return c;
}

analysis::ImportSettings settings(double mu) {
  analysis::ImportSettings s;
  s.mu = mu;
  return s;
}

TEST(import_packing, forces_across_the_boundary_in_granjam_conventions) {
  // Two grains touching across the x boundary of [-1, 9): A at x = 8.6 (id 5) and B at x = -0.6
  // (id 2), branch vector from B (row 0) to A (row 1) in minimum image: -0.8 along x.
  io::ImportedState s = state_of({{8.6, 4.0, 4.0}, {-0.6 + 10.0 * 2, 4.0, 4.0}}, 0.5, -1.0, 10.0);
  s.grains[0].id = 5;  // listed first, larger id: becomes row 1
  s.grains[1].id = 2;  // position unwrapped by two box lengths (xu or image flags): row 0
  // Listed on id 5 (row 1), whose image sits 0.8 to the left of B: repulsion of 3 N along -x
  // (away from B) and a tangential 0.5 N along y.
  s.contacts.push_back(contact(5, 2, {-3.0, 0.5, 0.0}, 20));
  const auto out = analysis::build_imported_packing<3>(s, settings(0.5));
  const auto& p = out.packing;
  ASSERT_EQ(p.particles.size(), 2u);
  EXPECT_EQ(p.particles.id[0], 1u);  // LAMMPS id 2 -> granjam id 1
  EXPECT_EQ(p.particles.id[1], 4u);
  EXPECT_NEAR(p.particles.position[0][0], 0.4, 1e-12);  // -0.6 + 20 - lo, wrapped into [0, 10)
  EXPECT_NEAR(p.particles.position[1][0], 9.6, 1e-12);
  ASSERT_EQ(p.contacts.size(), 1u);
  EXPECT_EQ(p.contacts.pairs[0], (std::array<std::uint32_t, 2>{0, 1}));
  EXPECT_NEAR(p.contacts.normal_force[0], 3.0, 1e-12);
  // Force on row 0 = -(force on row 1) = (-3, -0.5, 0); n = (-1, 0, 0); F_t = F + F_n n = (0, -0.5, 0).
  EXPECT_NEAR(p.contacts.tangential_force[0][1], -0.5, 1e-12);
  EXPECT_NEAR(p.contacts.tangential_force[0][0], 0.0, 1e-12);
  EXPECT_EQ(p.contacts.sliding[0], 0);
  EXPECT_EQ(out.check.geometric, 1u);
  EXPECT_EQ(out.check.missing, 0u);
  EXPECT_EQ(out.check.kept, 1u);
  EXPECT_EQ(p.metadata.strings.at("import_format"), "lammps");
  EXPECT_DOUBLE_EQ(p.metadata.numbers.at("mu"), 0.5);
  // At the Coulomb limit: |F_t| = mu F_n.
  s.contacts[0].force_on_first = {-2.0, 1.0, 0.0};
  EXPECT_EQ(analysis::build_imported_packing<3>(s, settings(0.5)).packing.contacts.sliding[0], 1);
}

TEST(import_packing, listed_and_recomputed_contacts_compared) {
  // A row of three grains along x (neighbours touching), and a touching pair far away (4, 5).
  io::ImportedState s = state_of({{1.0, 1.0, 1.0}, {1.9, 1.0, 1.0}, {2.8, 1.0, 1.0}, {6.0, 6.0, 6.0}, {6.9, 6.0, 6.0}},
                                 0.5, 0.0, 10.0);
  s.contacts.push_back(contact(1, 2, {-1.0, 0.0, 0.0}, 20));  // touching, repulsive
  s.contacts.push_back(contact(3, 2, {-2.0, 0.0, 0.0}, 21));  // touching but attractive (3 pulled towards 2)
  s.contacts.push_back(contact(1, 4, {0.0, 0.0, 0.0}, 22));   // not touching, no force
  s.contacts.push_back(contact(3, 4, {0.1, 0.0, 0.0}, 23));   // not touching, with a force
  const auto out = analysis::build_imported_packing<3>(s, settings(0.5));
  const auto& c = out.check;
  EXPECT_EQ(c.listed, 4u);
  EXPECT_EQ(c.kept, 2u);
  EXPECT_EQ(c.not_touching_without_force, 1u);
  EXPECT_EQ(c.not_touching_with_force, 1u);
  EXPECT_EQ(c.attractive, 1u);
  EXPECT_EQ(c.geometric, 3u);  // 1-2, 2-3 and 4-5
  EXPECT_EQ(c.missing, 1u);    // 4-5
  EXPECT_EQ(out.packing.contacts.normal_force[1], 0.0);
  EXPECT_FALSE(c.warnings.empty());

  // Errors name the file and line.
  s.contacts.push_back(contact(2, 9, {0.0, 0.0, 0.0}, 24));
  expect_input_error([&] { analysis::build_imported_packing<3>(s, settings(0.5)); }, "pairs.dump",
                     "line 24: atom id 9 is not in atoms.dump");
  s.contacts.back() = contact(2, 1, {0.0, 0.0, 0.0}, 25);
  expect_input_error([&] { analysis::build_imported_packing<3>(s, settings(0.5)); }, "pairs.dump",
                     "line 25: second entry for the pair of atoms 2 and 1 (first on line 20)");
  s.contacts.pop_back();
  s.grains[3].id = 2;
  expect_input_error([&] { analysis::build_imported_packing<3>(s, settings(0.5)); }, "atoms.dump", "atom id 2 appears twice");
  s.grains[3].id = 4;
  s.boundary[1] = "ff";
  expect_input_error([&] { analysis::build_imported_packing<3>(s, settings(0.5)); }, "atoms.dump",
                     "boundary 'ff' on axis y");
  s.boundary[1] = "pp";
  s.grains[0].mass.reset();
  expect_input_error([&] { analysis::build_imported_packing<3>(s, settings(0.5)); }, "--density", "no masses");
}

/// A simple cubic lattice of k^3 grains with spacing a in a box k a, every bond loaded by f.
io::ImportedState cubic_lattice(int k, double a, double r, double f) {
  std::vector<io::Triple> x;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      for (int l = 0; l < k; ++l) x.push_back({(i + 0.5) * a, (j + 0.5) * a, (l + 0.5) * a});
  io::ImportedState s = state_of(x, r, 0.0, k * a);
  auto id = [&](int i, int j, int l) { return static_cast<long long>(((i % k) * k + (j % k)) * k + (l % k)) + 1; };
  std::size_t line = 100;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      for (int l = 0; l < k; ++l) {
        // Force on the grain, pushed away from its +x, +y, +z neighbours.
        s.contacts.push_back(contact(id(i, j, l), id(i + 1, j, l), {-f, 0.0, 0.0}, line++));
        s.contacts.push_back(contact(id(i, j, l), id(i, j + 1, l), {0.0, -f, 0.0}, line++));
        s.contacts.push_back(contact(id(i, j, l), id(i, j, l + 1), {0.0, 0.0, -f}, line++));
      }
  return s;
}

TEST(import_packing, balance_of_a_lattice) {
  io::ImportedState s = cubic_lattice(4, 1.0, 0.51, 2.0);
  const auto out = analysis::build_imported_packing<3>(s, settings(0.3));
  EXPECT_EQ(out.check.kept, 192u);
  EXPECT_EQ(out.check.missing, 0u);
  EXPECT_NEAR(out.summary.z_all, 6.0, 1e-12);
  EXPECT_LT(out.summary.residuals.force, 1e-12);
  EXPECT_TRUE(out.check.static_reached);
  EXPECT_EQ(out.packing.metadata.integers.at("static_reached"), 1);
  // Love-Weber: sigma_xx = (1/V) sum r_x F_x = 64 * 1 * 2 / 64 = 2; p = 2.
  EXPECT_NEAR(out.summary.pressure, 2.0, 1e-12);
  // One force changed: that grain and its neighbour are out of balance.
  s.contacts[7].force_on_first[0] = -3.0;
  const auto off = analysis::build_imported_packing<3>(s, settings(0.3));
  EXPECT_FALSE(off.check.static_reached);
  EXPECT_GT(off.summary.residuals.force, 0.1);
  // Every force attractive (the force on id2 given as the one on id1): all set to 0, not static.
  const auto pulled = analysis::build_imported_packing<3>(cubic_lattice(4, 1.0, 0.51, -2.0), settings(0.3));
  EXPECT_EQ(pulled.check.attractive, 192u);
  EXPECT_FALSE(pulled.check.static_reached);
  EXPECT_NE(pulled.check.warnings.back().find("is the force the one on id1?"), std::string::npos);
}

TEST(import_packing, two_dimensions_from_equal_z) {
  // A 4 x 4 square lattice at z = 0.
  io::ImportedState s;
  s.format = "yade";
  s.grains_file = "bodies.txt";
  s.contacts_file = "interactions.txt";
  s.hi = {4.0, 4.0, 1.0};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      io::ImportedGrain g;
      g.id = i * 4 + j;
      g.position = {i + 0.5, j + 0.5, 0.0};
      g.radius = 0.51;
      g.angular_velocity = {0.0, 0.0, 3.0};
      s.grains.push_back(g);
      // YADE: the force on id1 is -(normalForce + shearForce); normalForce along +n (id1 -> id2).
      s.contacts.push_back(contact(g.id, ((i + 1) % 4) * 4 + j, {-1.0, 0.0, 0.0}, 10));
      s.contacts.push_back(contact(g.id, i * 4 + (j + 1) % 4, {0.0, -1.0, 0.0}, 11));
    }
  for (std::size_t k = 0; k < s.contacts.size(); ++k) s.contacts[k].line = 10 + k;
  EXPECT_EQ(analysis::imported_dimension(s, std::nullopt), 2);
  analysis::ImportSettings set = settings(INFINITY);
  set.density = 2500.0;
  const auto out = analysis::build_imported_packing<2>(s, set);
  EXPECT_EQ(out.packing.particles.id[5], 5u);  // YADE ids are kept
  EXPECT_DOUBLE_EQ(out.packing.particles.angular_velocity[5], 3.0);
  EXPECT_NEAR(out.summary.z_all, 4.0, 1e-12);
  EXPECT_NEAR(out.summary.pressure, 1.0, 1e-12);  // (1/A) sum r F / 2 = 32 * 1 / 16 / 2
  EXPECT_NEAR(out.summary.phi, 16 * M_PI * 0.51 * 0.51 / 16.0, 1e-12);
  EXPECT_TRUE(out.check.static_reached);
  s.grains[3].position[2] = 0.1;
  EXPECT_EQ(analysis::imported_dimension(s, std::nullopt), 3);
  expect_input_error([&] { analysis::imported_dimension(s, 2); }, "--dim", "2D needs every grain at the same z");
}

}  // namespace
}  // namespace granjam
