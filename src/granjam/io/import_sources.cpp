#include "granjam/io/import_sources.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "granjam/io/lammps_data.hpp"
#include "granjam/io/lammps_dump.hpp"
#include "granjam/io/text_tokens.hpp"
#include "granjam/io/yade_text.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::io {
namespace {

const char* const kAxes[3] = {"x", "y", "z"};

/// An atom or body id: an integral value in [0, 2^53).
long long id_value(const std::string& path, std::size_t line, const std::string& column, double v) {
  if (!(v >= 0.0 && v < 9007199254740992.0) || v != std::floor(v))
    throw InputError(path, fmt::format("line {}: column '{}': {} is not a non-negative integer id", line, column, v));
  return static_cast<long long>(v);
}

/// Column index by name, or InputError naming the file and its header line.
std::size_t require_column(const std::string& path, const NumericTable& t, const std::string& name,
                           const std::string& hint) {
  if (const auto c = t.find(name)) return *c;
  throw InputError(path, fmt::format("line {}: no column '{}'{}", t.header_line, name, hint));
}

/// The precision the columns were written with: the fewest, over the columns, of the most
/// significant digits of a value (%.17g writes some values short, %g never more than 6).
/// Columns of zeros (z in 2D) say nothing about the precision and are passed over.
int written_digits(const NumericTable& t, const std::vector<std::size_t>& columns) {
  int d = 17;
  for (std::size_t c : columns)
    if (c < t.max_digits.size() && t.max_digits[c] > 0) d = std::min(d, t.max_digits[c]);
  return d;
}

// ---------------------------------------------------------------------------------------------
// Grains of a LAMMPS dump custom

/// Positions of one axis: x (wrapped, with optional image flag ix), xu (unwrapped), xs and xsu
/// (scaled by the box), as LAMMPS names them.
struct AxisColumns {
  std::size_t value = 0;
  bool scaled = false;
  std::optional<std::size_t> image;
};

std::optional<AxisColumns> axis_columns(const NumericTable& t, int k) {
  const std::string a = kAxes[k];
  AxisColumns c;
  if (auto v = t.find(a)) {
    c.value = *v;
    c.image = t.find("i" + a);
  } else if (auto u = t.find(a + "u")) {
    c.value = *u;
  } else if (auto s = t.find(a + "s")) {
    c.value = *s;
    c.scaled = true;
    c.image = t.find("i" + a);
  } else if (auto su = t.find(a + "su")) {
    c.value = *su;
    c.scaled = true;
  } else {
    return std::nullopt;
  }
  return c;
}

void grains_from_dump(ImportedState& s, const DumpFrame& f) {
  const std::string& path = s.grains_file;
  const NumericTable& t = f.table;
  if (f.local)
    throw InputError(path, fmt::format("line {}: a dump local (ITEM: ENTRIES); the grains come from a dump custom of "
                                       "atoms or a data file",
                                       t.header_line));
  s.timestep = f.timestep;
  s.lo = f.lo;
  s.hi = f.hi;
  s.boundary = f.boundary;
  s.box_line = f.box_line;
  s.box_digits = f.box_digits;
  const std::size_t id = require_column(path, t, "id", " (dump custom ... id x y z radius ...)");
  std::array<std::optional<AxisColumns>, 3> axis;
  std::vector<std::size_t> position_columns;
  for (int k = 0; k < 3; ++k) {
    axis[k] = axis_columns(t, k);
    if (!axis[k] && k < 2)
      throw InputError(path, fmt::format("line {}: no column {}, {}u, {}s or {}su for the positions", t.header_line,
                                         kAxes[k], kAxes[k], kAxes[k], kAxes[k]));
    if (axis[k]) position_columns.push_back(axis[k]->value);
  }
  s.has_z = axis[2].has_value();
  const auto radius = t.find("radius");
  const auto diameter = t.find("diameter");
  if (!radius && !diameter)
    throw InputError(path, fmt::format("line {}: no column radius or diameter", t.header_line));
  const auto mass = t.find("mass");
  const auto vx = t.find("vx"), vy = t.find("vy"), vz = t.find("vz");
  const auto wx = t.find("omegax"), wy = t.find("omegay"), wz = t.find("omegaz");
  s.position_digits = written_digits(t, position_columns);
  s.grains.reserve(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    ImportedGrain g;
    g.line = t.row_line[r];
    g.id = id_value(path, g.line, "id", t.at(r, id));
    for (int k = 0; k < 3; ++k) {
      if (!axis[k]) continue;
      const double length = f.hi[k] - f.lo[k];
      double x = t.at(r, axis[k]->value);
      if (axis[k]->scaled) x = f.lo[k] + x * length;
      if (axis[k]->image) {
        const double image = t.at(r, *axis[k]->image);
        if (image != std::floor(image))
          throw InputError(path, fmt::format("line {}: image flag i{} = {} is not an integer", g.line, kAxes[k], image));
        x += image * length;
      }
      g.position[k] = x;
    }
    g.radius = radius ? t.at(r, *radius) : 0.5 * t.at(r, *diameter);
    if (!(g.radius > 0.0))
      throw InputError(path, fmt::format("line {}: {} must be positive (got {})", g.line, radius ? "radius" : "diameter",
                                         radius ? g.radius : 2.0 * g.radius));
    if (mass) {
      g.mass = t.at(r, *mass);
      if (!(*g.mass > 0.0)) throw InputError(path, fmt::format("line {}: mass must be positive (got {})", g.line, *g.mass));
    }
    if (vx) g.velocity[0] = t.at(r, *vx);
    if (vy) g.velocity[1] = t.at(r, *vy);
    if (vz) g.velocity[2] = t.at(r, *vz);
    if (wx) g.angular_velocity[0] = t.at(r, *wx);
    if (wy) g.angular_velocity[1] = t.at(r, *wy);
    if (wz) g.angular_velocity[2] = t.at(r, *wz);
    s.grains.push_back(g);
  }
}

void grains_from_data_file(ImportedState& s) {
  // The data-file reader of granjam export (atom_style sphere), read as 3D: a 2D file has a z
  // range too, and the dimension is decided later from the z coordinates.
  const LammpsData<3> data = read_lammps_data<3>(s.grains_file);
  // The reader shifted the box to [0, L); the source's bounds are kept to compare them with the
  // pair dump's.
  s.lo = data.lo;
  for (int k = 0; k < 3; ++k) s.hi[k] = data.lo[k] + data.box.lengths()[k];
  const auto& p = data.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ImportedGrain g;
    g.id = data.ids[i];
    for (int k = 0; k < 3; ++k) g.position[k] = p.position[i][k] + data.lo[k];
    g.radius = p.radius[i];
    g.mass = p.mass[i];
    g.velocity = {p.velocity[i][0], p.velocity[i][1], p.velocity[i][2]};
    g.angular_velocity = {p.angular_velocity[i][0], p.angular_velocity[i][1], p.angular_velocity[i][2]};
    s.grains.push_back(g);
  }
}

// ---------------------------------------------------------------------------------------------
// Contacts of a dump local

const std::set<std::string>& local_vocabulary() {
  static const std::set<std::string> v = {"id1", "id2", "fx", "fy", "fz", "fnx", "fny", "fnz", "ftx", "fty", "ftz"};
  return v;
}

/// The columns' meanings are the header names themselves when every name is in the vocabulary
/// (or "-"), as with `dump_modify colname` in recent LAMMPS.
bool header_is_vocabulary(const NumericTable& t) {
  for (const std::string& c : t.columns)
    if (c != "-" && !local_vocabulary().count(c)) return false;
  return true;
}

void contacts_from_local_dump(ImportedState& s, const LammpsSourceOptions& o, const DumpFrame& f) {
  const std::string& path = s.contacts_file;
  const NumericTable& t = f.table;
  if (!f.local)
    throw InputError(path, fmt::format("line {}: a dump of atoms (ITEM: ATOMS); the contacts come from a dump local "
                                       "(ITEM: ENTRIES)",
                                       t.header_line));
  std::vector<std::string> meaning;
  std::string option = "--local-columns";
  if (o.local_columns) {
    meaning = parse_local_columns(option, *o.local_columns);
  } else if (header_is_vocabulary(t)) {
    std::string names;
    for (const std::string& c : t.columns) names += (names.empty() ? "" : ",") + c;
    meaning = parse_local_columns(fmt::format("{}: line {}", path, t.header_line), names);
  } else {
    meaning = parse_local_columns(option, default_local_columns(o.format));
  }
  if (meaning.size() != t.columns.size()) {
    std::string header;
    for (const std::string& c : t.columns) header += (header.empty() ? "" : " ") + c;
    throw InputError(option, fmt::format("{} has {} columns ({}: line {}: '{}'), the column list {} names {}; give the "
                                         "meaning of each with --local-columns (docs/import.md)",
                                         path, t.columns.size(), path, t.header_line, header,
                                         o.local_columns ? "given" : "assumed", meaning.size()));
  }
  auto col = [&](const char* name) -> std::optional<std::size_t> {
    for (std::size_t c = 0; c < meaning.size(); ++c)
      if (meaning[c] == name) return c;
    return std::nullopt;
  };
  const std::size_t id1 = *col("id1"), id2 = *col("id2");
  const bool total = col("fx").has_value();
  const char* const total_names[3] = {"fx", "fy", "fz"};
  const char* const normal_names[3] = {"fnx", "fny", "fnz"};
  const char* const tangential_names[3] = {"ftx", "fty", "ftz"};
  std::array<std::size_t, 3> f_col{}, fn_col{};
  std::array<std::optional<std::size_t>, 3> ft_col{};
  std::vector<std::size_t> force_columns;
  for (int k = 0; k < 3; ++k) {
    if (total) {
      f_col[k] = *col(total_names[k]);
      force_columns.push_back(f_col[k]);
    } else {
      fn_col[k] = *col(normal_names[k]);
      ft_col[k] = col(tangential_names[k]);
      force_columns.push_back(fn_col[k]);
      if (ft_col[k]) force_columns.push_back(*ft_col[k]);
    }
  }
  s.force_digits = written_digits(t, force_columns);
  s.contacts.reserve(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    ImportedContact c;
    c.line = t.row_line[r];
    c.id1 = id_value(path, c.line, t.columns[id1], t.at(r, id1));
    c.id2 = id_value(path, c.line, t.columns[id2], t.at(r, id2));
    if (total) {
      for (int k = 0; k < 3; ++k) c.force_on_first[k] = t.at(r, f_col[k]);
    } else {
      Triple normal{};
      for (int k = 0; k < 3; ++k) {
        normal[k] = t.at(r, fn_col[k]);
        c.force_on_first[k] = normal[k] + (ft_col[k] ? t.at(r, *ft_col[k]) : 0.0);
      }
      c.normal_part = normal;
    }
    s.contacts.push_back(c);
  }
}

/// The two frames must describe the same box (they come from the same step).
void require_same_box(const ImportedState& s, const DumpFrame& f) {
  for (int k = 0; k < 3; ++k) {
    const double scale = std::fabs(s.hi[k] - s.lo[k]);
    if (std::fabs(f.lo[k] - s.lo[k]) > 1e-9 * scale || std::fabs(f.hi[k] - s.hi[k]) > 1e-9 * scale)
      throw InputError(s.contacts_file,
                       fmt::format("line {}: box {} bounds [{}, {}] differ from those of {} ([{}, {}]{}): not the same "
                                   "step?",
                                   f.box_line, kAxes[k], f.lo[k], f.hi[k], s.grains_file, s.lo[k], s.hi[k],
                                   s.box_line ? fmt::format(", line {}", s.box_line) : std::string()));
  }
}

}  // namespace

std::vector<std::string> parse_local_columns(const std::string& option, const std::string& text) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const std::string name(trim(item));
    if (name != "-" && !local_vocabulary().count(name))
      throw InputError(option, fmt::format("unknown column '{}' (known: id1 id2 fx fy fz fnx fny fnz ftx fty ftz, and "
                                           "- for a column to ignore)",
                                           name));
    if (name != "-" && !seen.insert(name).second) throw InputError(option, fmt::format("column '{}' named twice", name));
    names.push_back(name);
  }
  if (text.empty() || text.back() == ',') throw InputError(option, fmt::format("empty column name in '{}'", text));
  auto has = [&](const char* n) { return seen.count(n) > 0; };
  auto has_all = [&](const char* a, const char* b, const char* c) { return has(a) && has(b) && has(c); };
  auto has_any = [&](const char* a, const char* b, const char* c) { return has(a) || has(b) || has(c); };
  if (!has("id1") || !has("id2")) throw InputError(option, "needs the atom id columns id1 and id2");
  const bool total = has_any("fx", "fy", "fz"), normal = has_any("fnx", "fny", "fnz"),
             tangential = has_any("ftx", "fty", "ftz");
  if (total && (normal || tangential))
    throw InputError(option, "give either the total force (fx fy fz) or its parts (fnx fny fnz [ftx fty ftz]), not both");
  if (total && !has_all("fx", "fy", "fz")) throw InputError(option, "needs all of fx, fy and fz");
  if (!total && !has_all("fnx", "fny", "fnz"))
    throw InputError(option, "needs the force on id1: fx,fy,fz (total) or fnx,fny,fnz (normal part) with ftx,fty,ftz");
  if (tangential && !has_all("ftx", "fty", "ftz")) throw InputError(option, "needs all of ftx, fty and ftz");
  return names;
}

std::string default_local_columns(const std::string& format) {
  // LAMMPS: compute property/local patom1 patom2 and compute pair/local fx fy fz p1 p2 p3 with
  // pair_style granular, whose fx fy fz are the normal part and p1 p2 p3 the tangential force
  // on atom 1. LIGGGHTS: compute pair/gran/local id force (id1 id2 periodic-flag fx fy fz).
  if (format == "liggghts") return "id1,id2,-,fx,fy,fz";
  return "id1,id2,fnx,fny,fnz,ftx,fty,ftz";
}

ImportedState read_lammps_source(const LammpsSourceOptions& o) {
  ImportedState s;
  s.format = o.format;
  s.grains_file = o.grains_file;
  s.contacts_file = o.contacts_file;
  if (is_lammps_dump(o.grains_file)) {
    grains_from_dump(s, read_lammps_dump(o.grains_file, o.step));
  } else {
    grains_from_data_file(s);
  }
  // The contacts of the grains' timestep (a data file has none: --step or the last frame).
  const DumpFrame local = read_lammps_dump(o.contacts_file, s.timestep ? s.timestep : o.step);
  if (!s.timestep) s.timestep = local.timestep;
  require_same_box(s, local);
  contacts_from_local_dump(s, o, local);
  return s;
}

ImportedState read_yade_source(const YadeSourceOptions& o) {
  ImportedState s;
  s.format = "yade";
  s.grains_file = o.bodies_file;
  s.contacts_file = o.interactions_file;
  const TextTable bodies = read_text_table(o.bodies_file, "bodies");
  const NumericTable& t = bodies.table;
  const auto file_cell = bodies.directives.find("cell");
  if (o.cell && file_cell != bodies.directives.end()) {
    // --box is for files without a cell; one that contradicts the file's would give another phi.
    for (int k = 0; k < 3; ++k)
      if ((*o.cell)[k] != file_cell->second.values[k])
        throw InputError("--box", fmt::format("{} line {} gives the cell ({} {} {}); --box ({} {} {}) differs: leave "
                                              "--box out",
                                              o.bodies_file, file_cell->second.line, file_cell->second.values[0],
                                              file_cell->second.values[1], file_cell->second.values[2], (*o.cell)[0],
                                              (*o.cell)[1], (*o.cell)[2]));
  }
  if (o.cell) {
    s.hi = *o.cell;
  } else if (const auto it = file_cell; it != bodies.directives.end()) {
    for (int k = 0; k < 3; ++k) s.hi[k] = it->second.values[k];
    s.box_line = it->second.line;
  } else {
    throw InputError("--box", fmt::format("{} has no '# cell LX LY LZ' line (O.cell.size); give the periodic cell "
                                          "with --box LX,LY,LZ",
                                          o.bodies_file));
  }
  for (int k = 0; k < 3; ++k)
    if (!(s.hi[k] > 0.0))
      throw InputError(o.cell ? "--box" : o.bodies_file,
                       fmt::format("{}cell length {} on axis {} is not positive",
                                   o.cell ? "" : fmt::format("line {}: ", s.box_line), s.hi[k], kAxes[k]));
  for (const char* key : {"mu", "youngs_modulus", "poisson_ratio", "density"})
    if (const auto it = bodies.directives.find(key); it != bodies.directives.end()) s.material[key] = it->second.values[0];

  const std::string hint = " (the YADE export of docs/import.md writes id x y z radius ...)";
  const std::size_t id = require_column(o.bodies_file, t, "id", hint);
  std::array<std::size_t, 3> x{};
  for (int k = 0; k < 3; ++k) x[k] = require_column(o.bodies_file, t, kAxes[k], hint);
  const std::size_t radius = require_column(o.bodies_file, t, "radius", hint);
  const auto mass = t.find("mass");
  const std::array<std::optional<std::size_t>, 3> v = {t.find("vx"), t.find("vy"), t.find("vz")};
  const std::array<std::optional<std::size_t>, 3> w = {t.find("wx"), t.find("wy"), t.find("wz")};
  s.position_digits = written_digits(t, {x[0], x[1], x[2]});
  for (std::size_t r = 0; r < t.rows(); ++r) {
    ImportedGrain g;
    g.line = t.row_line[r];
    g.id = id_value(o.bodies_file, g.line, "id", t.at(r, id));
    for (int k = 0; k < 3; ++k) {
      g.position[k] = t.at(r, x[k]);
      if (v[k]) g.velocity[k] = t.at(r, *v[k]);
      if (w[k]) g.angular_velocity[k] = t.at(r, *w[k]);
    }
    g.radius = t.at(r, radius);
    if (!(g.radius > 0.0))
      throw InputError(o.bodies_file, fmt::format("line {}: radius must be positive (got {})", g.line, g.radius));
    if (mass) {
      g.mass = t.at(r, *mass);
      if (!(*g.mass > 0.0))
        throw InputError(o.bodies_file, fmt::format("line {}: mass must be positive (got {})", g.line, *g.mass));
    }
    s.grains.push_back(g);
  }

  // Interactions: YADE's normalForce and shearForce act on body id2; body id1 feels
  // -(normalForce + shearForce) (Law2_ScGeom_FrictPhys_CundallStrack).
  const TextTable inter = read_text_table(o.interactions_file, "interactions");
  const NumericTable& c = inter.table;
  const std::string ihint = " (the YADE export of docs/import.md writes id1 id2 normalForce_x ... shearForce_z)";
  const std::size_t i1 = require_column(o.interactions_file, c, "id1", ihint);
  const std::size_t i2 = require_column(o.interactions_file, c, "id2", ihint);
  std::array<std::size_t, 3> fn{}, fs{};
  std::vector<std::size_t> force_columns;
  for (int k = 0; k < 3; ++k) {
    fn[k] = require_column(o.interactions_file, c, std::string("normalForce_") + kAxes[k], ihint);
    fs[k] = require_column(o.interactions_file, c, std::string("shearForce_") + kAxes[k], ihint);
    force_columns.push_back(fn[k]);
    force_columns.push_back(fs[k]);
  }
  s.force_digits = written_digits(c, force_columns);
  for (std::size_t r = 0; r < c.rows(); ++r) {
    ImportedContact k;
    k.line = c.row_line[r];
    k.id1 = id_value(o.interactions_file, k.line, "id1", c.at(r, i1));
    k.id2 = id_value(o.interactions_file, k.line, "id2", c.at(r, i2));
    Triple normal{};
    for (int a = 0; a < 3; ++a) {
      normal[a] = -c.at(r, fn[a]);
      k.force_on_first[a] = -(c.at(r, fn[a]) + c.at(r, fs[a]));
    }
    k.normal_part = normal;
    s.contacts.push_back(k);
  }
  return s;
}

}  // namespace granjam::io
