#include "granjam/io/lammps_data.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include <fmt/format.h>

#include "granjam/io/atomic_file.hpp"
#include "granjam/io/grain_plane.hpp"
#include "granjam/io/text_tokens.hpp"
#include "granjam/material/material.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::io {
namespace {

// ---------------------------------------------------------------------------------------------
// Writing

/// Density whose sphere mass (as Particles::add computes it) is exactly `mass`, so that a read
/// reproduces the mass bit for bit. m / V is within an ulp or two of such a density when `mass`
/// came from sphere_mass(r, rho); when none is found nearby, m / V itself is returned.
double density_for_mass(double mass, double radius) {
  const double d0 = mass / sphere_mass(radius, 1.0);
  if (sphere_mass(radius, d0) == mass) return d0;
  double up = d0;
  double down = d0;
  for (int step = 0; step < 8; ++step) {
    up = std::nextafter(up, INFINITY);
    down = std::nextafter(down, 0.0);
    if (sphere_mass(radius, up) == mass) return up;
    if (sphere_mass(radius, down) == mass) return down;
  }
  return d0;
}

bool finite_vec(const Vec<2>& v) { return std::isfinite(v[0]) && std::isfinite(v[1]); }
bool finite_vec(const Vec<3>& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
bool finite_vec(double w) { return std::isfinite(w); }

template <int D>
void check_writable(const std::string& path, const PeriodicBox<D>& box, const Particles<D>& p) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(fmt::format("cannot write LAMMPS data '{}': {}", path, what));
  };
  for (int k = 0; k < D; ++k) {
    const double l = box.lengths()[k];
    if (!(std::isfinite(l) && l > 0.0)) fail(fmt::format("box length {} on axis {} is not positive", l, k));
  }
  const std::size_t n = p.size();
  if (p.velocity.size() != n || p.angular_velocity.size() != n || p.radius.size() != n || p.mass.size() != n)
    fail("the particle arrays have different lengths");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(p.radius[i]) && p.radius[i] > 0.0))
      fail(fmt::format("grain {} has radius {}", i, p.radius[i]));
    if (!(std::isfinite(p.mass[i]) && p.mass[i] > 0.0)) fail(fmt::format("grain {} has mass {}", i, p.mass[i]));
    if (!finite_vec(p.position[i])) fail(fmt::format("grain {} has a non-finite position", i));
    if (!finite_vec(p.velocity[i])) fail(fmt::format("grain {} has a non-finite velocity", i));
    if (!finite_vec(p.angular_velocity[i])) fail(fmt::format("grain {} has a non-finite spin", i));
  }
}

// ---------------------------------------------------------------------------------------------
// Reading

bool is_number_start(char c) { return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.'; }
bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

struct AtomRecord {
  long long id = 0;
  double diameter = 0.0;
  double density = 0.0;
  double x[3] = {0.0, 0.0, 0.0};
  std::size_t line = 0;
};

struct VelocityRecord {
  long long id = 0;
  double v[3] = {0.0, 0.0, 0.0};
  double w[3] = {0.0, 0.0, 0.0};
  std::size_t line = 0;
};

enum class Section { Header, Atoms, Velocities, Skip };

template <int D>
class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}

  LammpsData<D> read() {
    errno = 0;
    std::ifstream in(path_);
    if (!in)
      throw InputError(path_, fmt::format("cannot open for reading: {}",
                                          errno != 0 ? std::strerror(errno) : "unknown error"));
    std::string raw;
    std::size_t line = 0;
    while (std::getline(in, raw)) {
      ++line;
      if (line == 1) {  // the title, whatever it says (as in LAMMPS), unless it is a binary file's signature
        if (const auto format = binary_format_of(raw))
          throw InputError(path_, fmt::format("is an {} file, not a LAMMPS data file", *format));
        continue;
      }
      handle_line(line, raw);
    }
    if (in.bad()) throw read_failure(path_, line);
    if (line == 0) fail(1, "empty file (no title line)");
    const std::size_t eof_line = line + 1;
    if (section_ == Section::Header) finish_header(eof_line);
    end_section(eof_line, true);
    if (!atoms_seen_ && natoms_ > 0)
      fail(eof_line, fmt::format("unexpected end of file: no Atoms section (the header declares {} atoms)", natoms_));
    return assemble();
  }

 private:
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    // One printable line, whatever bytes the file held (the message quotes its tokens).
    throw InputError(path_, fmt::format("line {}: {}", line, printable_excerpt(what, 240)));
  }

  void handle_line(std::size_t line, const std::string& raw) {
    const std::string_view full(raw);
    const auto hash = full.find('#');
    const std::string_view content = trim(full.substr(0, hash));
    const std::string_view comment = hash == std::string_view::npos ? std::string_view{} : trim(full.substr(hash + 1));
    if (content.empty()) return;

    if (is_letter(content[0])) {
      start_section(line, content, comment);
      return;
    }
    const auto tokens = split(content);
    switch (section_) {
      case Section::Header:
        if (!is_number_start(content[0])) fail(line, fmt::format("cannot parse header line '{}'", printable_excerpt(content)));
        header_line(line, tokens);
        break;
      case Section::Atoms:
        atom_line(line, tokens);
        break;
      case Section::Velocities:
        velocity_line(line, tokens);
        break;
      case Section::Skip:
        break;
    }
  }

  // --- header ---------------------------------------------------------------------------------

  void header_line(std::size_t line, const std::vector<std::string_view>& tokens) {
    std::size_t nnum = 0;
    while (nnum < tokens.size() && is_number_start(tokens[nnum][0])) ++nnum;
    const std::string keyword = join(tokens, nnum);
    if (keyword.empty()) fail(line, fmt::format("header line '{}' has no keyword", join(tokens, 0)));
    auto expect_count = [&](std::size_t n) {
      if (nnum != n)
        fail(line, fmt::format("header line '{}' needs {} value{} before '{}'", join(tokens, 0), n, n == 1 ? "" : "s",
                               keyword));
    };
    auto number = [&](std::size_t i) {
      const auto v = to_double(tokens[i]);
      if (!v) fail(line, fmt::format("'{}' in '{}' is not a finite number", tokens[i], keyword));
      return *v;
    };
    auto count = [&](std::size_t i) {
      const auto v = to_integer(tokens[i]);
      if (!v || *v < 0) fail(line, fmt::format("'{}' in '{}' is not a non-negative integer", tokens[i], keyword));
      return *v;
    };
    auto once = [&](bool& seen) {
      if (seen) fail(line, fmt::format("second '{}' line in the header", keyword));
      seen = true;
    };

    if (keyword == "atoms") {
      expect_count(1);
      once(have_natoms_);
      natoms_ = count(0);
    } else if (keyword == "atom types") {
      expect_count(1);
      once(have_ntypes_);
      ntypes_ = count(0);
      if (ntypes_ < 1) fail(line, "the number of atom types must be at least 1");
    } else if (keyword == "xlo xhi" || keyword == "ylo yhi" || keyword == "zlo zhi") {
      expect_count(2);
      const int axis = keyword[0] - 'x';
      once(have_bounds_[axis]);
      lo_[axis] = number(0);
      hi_[axis] = number(1);
      if (!(hi_[axis] > lo_[axis]))
        fail(line, fmt::format("{}hi ({}) must exceed {}lo ({})", keyword[0], hi_[axis], keyword[0], lo_[axis]));
    } else if (keyword == "xy xz yz") {
      expect_count(3);
      for (std::size_t i = 0; i < 3; ++i)
        if (number(i) != 0.0)
          fail(line, fmt::format("triclinic box (xy xz yz = {} {} {}) is not supported", tokens[0], tokens[1], tokens[2]));
    } else {
      if (nnum == 0) fail(line, fmt::format("cannot parse header line '{}'", printable_excerpt(keyword)));
      for (std::size_t i = 0; i < nnum; ++i)
        if (number(i) != 0.0)
          fail(line, fmt::format("unsupported header line '{}' (granjam reads atom_style sphere in an orthogonal box)",
                                 join(tokens, 0)));
    }
  }

  void finish_header(std::size_t line) {
    if (!have_natoms_) fail(line, "the header has no 'atoms' line");
    if (!have_ntypes_) fail(line, "the header has no 'atom types' line");
    static const char* const names[3] = {"xlo xhi", "ylo yhi", "zlo zhi"};
    for (int k = 0; k < D; ++k)
      if (!have_bounds_[k]) fail(line, fmt::format("the header has no '{}' line", names[k]));
    if (!have_bounds_[2]) {  // LAMMPS's default z range (2D only: 3D requires it above)
      lo_[2] = -0.5;
      hi_[2] = 0.5;
    }
    Vec<D> lengths;
    for (int k = 0; k < D; ++k) {
      lengths[k] = hi_[k] - lo_[k];
      if (!(std::isfinite(lengths[k]) && lengths[k] > 0.0))
        fail(line, fmt::format("box length on axis {} is not a positive finite number", k));
    }
    box_ = PeriodicBox<D>(lengths);
  }

  // --- sections -------------------------------------------------------------------------------

  void start_section(std::size_t line, std::string_view content, std::string_view comment) {
    const std::string name = join(split(content), 0);
    if (section_ == Section::Header)
      finish_header(line);
    else
      end_section(line, false);

    if (name == "Atoms") {
      if (atoms_seen_) fail(line, "second Atoms section");
      atoms_seen_ = true;
      const auto style = split(comment);
      if (!style.empty() && style[0] != "sphere")
        fail(line, fmt::format("Atoms section is for atom style '{}'; granjam reads atom_style sphere", style[0]));
      section_ = Section::Atoms;
      section_line_ = line;
      section_count_ = 0;
    } else if (name == "Velocities") {
      if (velocities_seen_) fail(line, "second Velocities section");
      velocities_seen_ = true;
      section_ = Section::Velocities;
      section_line_ = line;
      section_count_ = 0;
    } else if (name == "Masses" || name.ends_with(" Coeffs") || name.ends_with(" Type Labels")) {
      section_ = Section::Skip;
    } else {
      fail(line, fmt::format("unsupported section '{}' (granjam reads Atoms and Velocities of atom_style sphere, and "
                             "skips Masses, Coeffs and Type Labels sections)",
                             name));
    }
  }

  /// Checks that the section that ends at `line` had one line per atom.
  void end_section(std::size_t line, bool at_eof) {
    if (section_ != Section::Atoms && section_ != Section::Velocities) return;
    if (section_count_ == static_cast<std::size_t>(natoms_)) return;
    const char* name = section_ == Section::Atoms ? "Atoms" : "Velocities";
    fail(line, fmt::format("{}{} section (line {}) has {} of the {} atoms declared in the header",
                           at_eof ? "unexpected end of file: " : "", name, section_line_, section_count_, natoms_));
  }

  void count_line(std::size_t line) {
    if (section_count_ == static_cast<std::size_t>(natoms_))
      fail(line, fmt::format("more lines than the {} atoms declared in the header", natoms_));
    ++section_count_;
  }

  double number(std::size_t line, std::string_view token, const char* what) const {
    const auto v = to_double(token);
    if (!v) fail(line, fmt::format("{} '{}' is not a finite number", what, token));
    return *v;
  }
  long long atom_id(std::size_t line, std::string_view token) const {
    const auto v = to_integer(token);
    if (!v || *v < 1) fail(line, fmt::format("atom id '{}' is not a positive integer", token));
    return *v;
  }

  void atom_line(std::size_t line, const std::vector<std::string_view>& t) {
    count_line(line);
    if (t.size() != 7 && t.size() != 10)
      fail(line, fmt::format("Atoms line has {} values; expected 7 (id type diameter density x y z) or 10 (with image "
                             "flags ix iy iz)",
                             t.size()));
    AtomRecord a;
    a.line = line;
    a.id = atom_id(line, t[0]);
    const auto type = to_integer(t[1]);
    if (!type) fail(line, fmt::format("atom type '{}' is not an integer", t[1]));
    if (*type < 1 || *type > ntypes_) fail(line, fmt::format("atom type {} is outside 1..{}", *type, ntypes_));
    a.diameter = number(line, t[2], "diameter");
    if (!(a.diameter > 0.0)) fail(line, fmt::format("diameter must be positive (got {})", t[2]));
    a.density = number(line, t[3], "density");
    if (!(a.density > 0.0)) fail(line, fmt::format("density must be positive (got {})", t[3]));
    static const char* const coords[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) a.x[k] = number(line, t[4 + k], coords[k]);
    for (std::size_t k = 7; k < t.size(); ++k)
      if (!to_integer(t[k])) fail(line, fmt::format("image flag '{}' is not an integer", t[k]));
    if (D == 2 && (a.x[2] < lo_[2] || a.x[2] > hi_[2]))
      fail(line, fmt::format("z = {} lies outside the z range [{}, {}] of a 2D box", t[6], lo_[2], hi_[2]));
    if (const auto [it, fresh] = atom_lines_.emplace(a.id, line); !fresh)
      fail(line, fmt::format("duplicate atom id {} (first on line {})", a.id, it->second));
    atoms_.push_back(a);
  }

  void velocity_line(std::size_t line, const std::vector<std::string_view>& t) {
    count_line(line);
    if (t.size() != 7)
      fail(line, fmt::format("Velocities line has {} values; expected 7 (id vx vy vz wx wy wz)", t.size()));
    VelocityRecord v;
    v.line = line;
    v.id = atom_id(line, t[0]);
    static const char* const names[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
    for (int k = 0; k < 3; ++k) v.v[k] = number(line, t[1 + k], names[k]);
    for (int k = 0; k < 3; ++k) v.w[k] = number(line, t[4 + k], names[3 + k]);
    if (const auto [it, fresh] = velocity_lines_.emplace(v.id, line); !fresh)
      fail(line, fmt::format("second velocity for atom id {} (first on line {})", v.id, it->second));
    velocities_.push_back(v);
  }

  // --- result ---------------------------------------------------------------------------------

  /// A 2D read keeps x and y: a 3D file read as 2D would lose z and let its grains overlap.
  void require_one_z_plane() const {
    const auto off = first_grain_off_plane(atoms_.size(), [&](std::size_t i) { return atoms_[i].x[2]; });
    if (off) throw off_plane_error(path_, atoms_.front().line, atoms_.front().x[2], atoms_[*off].line, atoms_[*off].x[2]);
  }

  LammpsData<D> assemble() {
    if constexpr (D == 2) require_one_z_plane();  // atoms_ still in file order
    std::sort(atoms_.begin(), atoms_.end(), [](const AtomRecord& a, const AtomRecord& b) { return a.id < b.id; });
    LammpsData<D> data;
    data.box = box_;
    data.lo = {lo_[0], lo_[1], lo_[2]};
    data.ids.reserve(atoms_.size());
    std::unordered_map<long long, std::size_t> index;
    index.reserve(atoms_.size());
    for (const AtomRecord& a : atoms_) {
      Vec<D> x;
      for (int k = 0; k < D; ++k) x[k] = a.x[k] - lo_[k];
      const double r = 0.5 * a.diameter;
      index.emplace(a.id, data.particles.size());
      data.particles.add(box_.wrap(x), r, a.density);
      const double m = data.particles.mass.back();
      if (!(std::isfinite(m) && m > 0.0) || !std::isfinite(data.particles.inverse_mass.back()) ||
          !std::isfinite(data.particles.inverse_inertia.back()))
        fail(a.line, fmt::format("diameter {} and density {} give the unusable mass {}", a.diameter, a.density, m));
      data.ids.push_back(a.id);
    }
    for (const VelocityRecord& v : velocities_) {
      const auto it = index.find(v.id);
      if (it == index.end()) fail(v.line, fmt::format("velocity for atom id {}, which is not in the Atoms section", v.id));
      const std::size_t i = it->second;
      for (int k = 0; k < D; ++k) data.particles.velocity[i][k] = v.v[k];
      if constexpr (D == 2) {
        data.particles.angular_velocity[i] = v.w[2];
      } else {
        data.particles.angular_velocity[i] = Vec<3>{{v.w[0], v.w[1], v.w[2]}};
      }
    }
    return data;
  }

  const std::string& path_;
  Section section_ = Section::Header;
  bool have_natoms_ = false;
  bool have_ntypes_ = false;
  bool have_bounds_[3] = {false, false, false};
  long long natoms_ = 0;
  long long ntypes_ = 0;
  double lo_[3] = {0.0, 0.0, 0.0};
  double hi_[3] = {0.0, 0.0, 0.0};
  PeriodicBox<D> box_;
  bool atoms_seen_ = false;
  bool velocities_seen_ = false;
  std::size_t section_line_ = 0;
  std::size_t section_count_ = 0;
  std::vector<AtomRecord> atoms_;
  std::vector<VelocityRecord> velocities_;
  std::unordered_map<long long, std::size_t> atom_lines_;
  std::unordered_map<long long, std::size_t> velocity_lines_;
};

}  // namespace

template <int D>
void write_lammps_data(const std::string& path, const PeriodicBox<D>& box, const Particles<D>& p,
                       const std::string& title) {
  check_writable(path, box, p);
  std::string first_line = title;
  std::replace(first_line.begin(), first_line.end(), '\n', ' ');
  std::replace(first_line.begin(), first_line.end(), '\r', ' ');
  const std::size_t n = p.size();
  const double z_half = n > 0 ? p.max_radius() : 0.5;

  write_file_atomically(path, [&](std::ostream& os) {
    fmt::memory_buffer buf;
    auto out = std::back_inserter(buf);
    auto flush = [&](bool force) {
      if (force || buf.size() > (1u << 16)) {
        os.write(buf.data(), static_cast<std::streamsize>(buf.size()));
        buf.clear();
      }
    };
    fmt::format_to(out, "{}\n\n{} atoms\n1 atom types\n\n", first_line, n);
    fmt::format_to(out, "0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n", box.lengths()[0], box.lengths()[1]);
    if constexpr (D == 3) {
      fmt::format_to(out, "0 {:.17g} zlo zhi\n", box.lengths()[2]);
    } else {
      fmt::format_to(out, "{:.17g} {:.17g} zlo zhi\n", -z_half, z_half);
    }
    if (n > 0) {
      fmt::format_to(out, "\nAtoms # sphere\n\n");
      // Atoms in the order of the grains' stable ids (the engine may have reordered them), with
      // LAMMPS id = granjam id + 1, so that reading the file restores the original order.
      const std::vector<std::size_t> by_id = p.id_order();
      auto atom_id = [&](std::size_t i) -> unsigned long long { return p.id.size() == n ? p.id[i] + 1ull : i + 1ull; };
      for (std::size_t i : by_id) {
        const auto& x = p.position[i];
        double z = 0.0;
        if constexpr (D == 3) z = x[2];
        fmt::format_to(out, "{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", atom_id(i), 2.0 * p.radius[i],
                       density_for_mass(p.mass[i], p.radius[i]), x[0], x[1], z);
        flush(false);
      }
      fmt::format_to(out, "\nVelocities\n\n");
      for (std::size_t i : by_id) {
        const auto& v = p.velocity[i];
        if constexpr (D == 3) {
          const auto& w = p.angular_velocity[i];
          fmt::format_to(out, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", atom_id(i), v[0], v[1], v[2], w[0],
                         w[1], w[2]);
        } else {
          fmt::format_to(out, "{} {:.17g} {:.17g} 0 0 0 {:.17g}\n", atom_id(i), v[0], v[1], p.angular_velocity[i]);
        }
        flush(false);
      }
    }
    flush(true);
  });
}

template <int D>
LammpsData<D> read_lammps_data(const std::string& path) {
  return Reader<D>(path).read();
}

template void write_lammps_data<2>(const std::string&, const PeriodicBox<2>&, const Particles<2>&, const std::string&);
template void write_lammps_data<3>(const std::string&, const PeriodicBox<3>&, const Particles<3>&, const std::string&);
template LammpsData<2> read_lammps_data<2>(const std::string&);
template LammpsData<3> read_lammps_data<3>(const std::string&);

}  // namespace granjam::io
