// Imported packings (import_check.hpp): grains and listed forces in granjam's conventions, the
// recomputed contacts and the network summary. Conventions and signs: docs/import.md.
#include "granjam/analysis/import_check.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>

#include "granjam/io/grain_plane.hpp"
#include "granjam/material/material.hpp"
#include "granjam/neighbor/verlet_list.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::analysis {
namespace {

const char* const kAxes[3] = {"x", "y", "z"};

template <int D>
Vec<D> in_dimension(const io::Triple& t) {
  Vec<D> v;
  for (int k = 0; k < D; ++k) v[k] = t[k];
  return v;
}

template <int D>
Angular<D> spin_in_dimension(const io::Triple& w) {
  if constexpr (D == 2)
    return w[2];  // about the plane normal
  else
    return Vec<3>{{w[0], w[1], w[2]}};
}

double triple_norm(const io::Triple& t) { return std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]); }

/// Sine of the angle between `a` and the unit vector `n` (0 for a = 0).
template <int D>
double sine_to(const Vec<D>& a, const Vec<D>& n) {
  const double len = norm(a);
  if (!(len > 0.0)) return 0.0;
  return norm(a - dot(a, n) * n) / len;
}

/// granjam grain id of a source id: LAMMPS and LIGGGHTS ids start at 1 (granjam export writes
/// id + 1), YADE's at 0.
std::uint32_t granjam_id(const io::ImportedState& s, const io::ImportedGrain& g) {
  const long long offset = s.format == "yade" ? 0 : 1;
  const long long id = g.id - offset;
  if (id < 0 || id > 4294967295LL)
    throw InputError(s.grains_file, fmt::format("line {}: atom id {} is outside {}..{}", g.line, g.id, offset,
                                                4294967295LL + offset));
  return static_cast<std::uint32_t>(id);
}

template <int D>
void require_periodic(const io::ImportedState& s) {
  for (int k = 0; k < D; ++k) {
    const std::string& b = s.boundary[k];
    if (!b.empty() && b != "pp")
      throw InputError(s.grains_file,
                       fmt::format("line {}: boundary '{}' on axis {}: granjam packings are periodic on every axis "
                                   "(LAMMPS boundary p)",
                                   s.box_line, b, kAxes[k]));
  }
}

}  // namespace

int imported_dimension(const io::ImportedState& s, std::optional<int> requested) {
  const std::optional<std::size_t> off_plane =
      s.has_z ? io::first_grain_off_plane(s.grains.size(), [&](std::size_t i) { return s.grains[i].position[2]; })
              : std::nullopt;
  if (!requested) return off_plane ? 3 : 2;
  if (*requested != 2 && *requested != 3)
    throw InputError("--dim", fmt::format("must be 2, 3 or auto (got {})", *requested));
  if (*requested == 2 && off_plane) {
    const io::ImportedGrain& first = s.grains.front();
    const io::ImportedGrain& off = s.grains[*off_plane];
    throw io::off_plane_error(s.grains_file, first.line, first.position[2], off.line, off.position[2]);
  }
  if (*requested == 3 && !s.has_z) throw InputError("--dim", fmt::format("3D needs z coordinates; {} has none", s.grains_file));
  return *requested;
}

template <int D>
ImportedPacking<D> build_imported_packing(const io::ImportedState& s, const ImportSettings& settings) {
  require_periodic<D>(s);
  if (s.grains.empty()) throw InputError(s.grains_file, "no grains");

  // --- grains, sorted by id --------------------------------------------------------------------
  Vec<D> lengths;
  for (int k = 0; k < D; ++k) lengths[k] = s.hi[k] - s.lo[k];
  ImportedPacking<D> out;
  io::Packing<D>& p = out.packing;
  p.box = PeriodicBox<D>(lengths);
  std::vector<std::size_t> order(s.grains.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.grains[a].id < s.grains[b].id; });
  std::unordered_map<long long, std::uint32_t> row_of;
  row_of.reserve(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const io::ImportedGrain& g = s.grains[order[k]];
    if (k > 0 && g.id == s.grains[order[k - 1]].id)
      throw InputError(s.grains_file, fmt::format("line {}: atom id {} appears twice (also on line {})", g.line, g.id,
                                                  s.grains[order[k - 1]].line));
    Vec<D> x = in_dimension<D>(g.position);
    for (int a = 0; a < D; ++a) x[a] -= s.lo[a];
    if (!g.mass && !settings.density)
      throw InputError("--density", fmt::format("{} gives no masses (no mass column); give the grain density with "
                                                "--density",
                                                s.grains_file));
    p.particles.add(p.box.wrap(x), g.radius, g.mass ? 1.0 : *settings.density);
    if (g.mass) {  // the source's mass, as it is (a 2D code may use disk masses)
      p.particles.mass.back() = *g.mass;
      p.particles.inverse_mass.back() = 1.0 / *g.mass;
      p.particles.inverse_inertia.back() = 1.0 / sphere_moment_of_inertia(*g.mass, g.radius);
    }
    p.particles.velocity.back() = in_dimension<D>(g.velocity);
    p.particles.angular_velocity.back() = spin_in_dimension<D>(g.angular_velocity);
    p.particles.id.back() = granjam_id(s, g);
    row_of.emplace(g.id, static_cast<std::uint32_t>(k));
  }
  const std::size_t n = p.particles.size();
  double sum_radius = 0.0;
  for (double r : p.particles.radius) sum_radius += r;
  const double mean_radius = sum_radius / static_cast<double>(n);

  // --- listed contacts, split along the branch vector --------------------------------------------
  ImportCheck& check = out.check;
  check.listed = s.contacts.size();
  struct Kept {
    std::uint32_t i, j;
    double fn;
    Vec<D> ft;
  };
  std::vector<Kept> kept;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> line_of_pair;
  double max_not_touching = 0.0, max_attractive = 0.0;
  auto row = [&](long long id, std::size_t line) {
    const auto it = row_of.find(id);
    if (it == row_of.end())
      throw InputError(s.contacts_file, fmt::format("line {}: atom id {} is not in {}", line, id, s.grains_file));
    return it->second;
  };
  for (const io::ImportedContact& c : s.contacts) {
    const std::uint32_t a = row(c.id1, c.line), b = row(c.id2, c.line);
    if (a == b) throw InputError(s.contacts_file, fmt::format("line {}: a contact of atom {} with itself", c.line, c.id1));
    const std::uint32_t i = std::min(a, b), j = std::max(a, b);
    if (const auto [it, fresh] = line_of_pair.emplace(std::make_pair(i, j), c.line); !fresh)
      throw InputError(s.contacts_file, fmt::format("line {}: second entry for the pair of atoms {} and {} (first on "
                                                    "line {})",
                                                    c.line, c.id1, c.id2, it->second));
    const Vec<D> r = p.box.minimum_image(p.particles.position[j] - p.particles.position[i]);
    const double dist = norm(r);
    if (!(dist > 0.0))
      throw InputError(s.contacts_file, fmt::format("line {}: atoms {} and {} have the same centre", c.line, c.id1, c.id2));
    const Vec<D> nrm = r * (1.0 / dist);
    // The force on the first grain i of the pair (i < j): the listed force on id1, negated
    // when id1 is the second grain.
    const double sign = a == i ? 1.0 : -1.0;
    const Vec<D> on_i = sign * in_dimension<D>(c.force_on_first);
    if constexpr (D == 2) {
      const double total = triple_norm(c.force_on_first);
      if (total > 0.0) check.out_of_plane = std::fmax(check.out_of_plane.value_or(0.0), std::fabs(c.force_on_first[2]) / total);
    }
    const double overlap = p.particles.radius[i] + p.particles.radius[j] - dist;
    if (!(overlap > 0.0)) {
      if (triple_norm(c.force_on_first) == 0.0) {
        ++check.not_touching_without_force;
      } else {
        ++check.not_touching_with_force;
        max_not_touching = std::fmax(max_not_touching, triple_norm(c.force_on_first));
      }
      continue;
    }
    if (c.normal_part)
      check.normal_misalignment =
          std::fmax(check.normal_misalignment.value_or(0.0), sine_to<D>(in_dimension<D>(*c.normal_part), nrm));
    // F_i = -F_n n + F_t (docs/file-format.md): F_n = -F_i . n, F_t = F_i + F_n n.
    double fn = -dot(on_i, nrm);
    const Vec<D> ft = on_i + fn * nrm;
    if (fn < 0.0) {
      ++check.attractive;
      max_attractive = std::fmax(max_attractive, -fn);
      fn = 0.0;
    }
    kept.push_back({i, j, fn, ft});
  }
  std::sort(kept.begin(), kept.end(), [](const Kept& x, const Kept& y) { return std::tie(x.i, x.j) < std::tie(y.i, y.j); });
  io::PackingContacts<D>& contacts = p.contacts;
  double sum_fn = 0.0;
  for (const Kept& k : kept) {
    contacts.pairs.push_back({k.i, k.j});
    contacts.normal_force.push_back(k.fn);
    contacts.tangential_force.push_back(k.ft);
    const bool slides = std::isfinite(settings.mu) && k.fn > 0.0 &&
                        norm(k.ft) >= (1.0 - kImportSlidingFlagTolerance) * settings.mu * k.fn;
    contacts.sliding.push_back(slides ? 1 : 0);
    check.sliding += slides ? 1 : 0;
    sum_fn += k.fn;
  }
  check.kept = kept.size();
  const double mean_fn = kept.empty() ? 0.0 : sum_fn / static_cast<double>(kept.size());
  auto relative = [&](double f) { return mean_fn > 0.0 ? f / mean_fn : (f > 0.0 ? INFINITY : 0.0); };
  check.max_force_not_touching = relative(max_not_touching);
  check.max_attractive = relative(max_attractive);

  // --- contacts recomputed from positions and radii ------------------------------------------------
  VerletList<D> list;
  try {
    list.build(p.particles.position, p.particles.radius, p.box, 0.0);
  } catch (const InputError& e) {
    throw InputError(s.grains_file, fmt::format("the box is too small for a periodic packing: {}", e.what()));
  }
  for (std::size_t slot = 0; slot < list.pair_count(); ++slot) {
    const auto i = static_cast<std::uint32_t>(std::min(list.first(slot), list.second(slot)));
    const auto j = static_cast<std::uint32_t>(std::max(list.first(slot), list.second(slot)));
    const Vec<D> r = p.box.minimum_image(p.particles.position[j] - p.particles.position[i]);
    const double overlap = p.particles.radius[i] + p.particles.radius[j] - norm(r);
    if (!(overlap > 0.0)) continue;
    ++check.geometric;
    if (!std::binary_search(contacts.pairs.begin(), contacts.pairs.end(), std::array<std::uint32_t, 2>{i, j})) {
      ++check.missing;
      check.max_missing_overlap = std::fmax(check.max_missing_overlap, overlap / mean_radius);
    }
  }

  // --- the network summary, as granjam info computes it ---------------------------------------------
  out.summary = summarize_network(network_from_packing(p), settings.mu, settings.force_threshold,
                                  settings.rattler_min_contacts, settings.sliding_tolerance);
  const auto& res = out.summary.residuals;
  // No force-bearing backbone (no contacts, or every force zero or attractive) is not static: the
  // residuals, relative to a zero <F_n>, say nothing then.
  check.static_reached = out.summary.rattlers.backbone_contacts > 0 && res.force <= settings.force_tolerance &&
                         res.torque <= settings.torque_tolerance;

  // --- warnings -----------------------------------------------------------------------------------
  auto& w = check.warnings;
  if (s.position_digits < 10)
    w.push_back(fmt::format("positions are written with as few as {} significant digits: overlaps below about 1e-{} "
                            "of the box are lost (write dumps with dump_modify format float %.17g)",
                            s.position_digits, s.position_digits));
  if (s.box_digits < 10)
    w.push_back(fmt::format("the box bounds are written with {} significant digits (LIGGGHTS dumps write %g): phi and "
                            "the pressure are known to about 1e-{} relative",
                            s.box_digits, s.box_digits));
  if (check.missing > 0)
    w.push_back(fmt::format("{} touching pairs (largest overlap {:.3g} <R>) are not in {}: they are not in the packing",
                            check.missing, check.max_missing_overlap, s.contacts_file));
  if (check.not_touching_with_force > 0)
    w.push_back(fmt::format("{} listed pairs carry a force (up to {:.3g} <F_n>) but do not touch: dropped (positions "
                            "and forces of different steps?)",
                            check.not_touching_with_force, check.max_force_not_touching));
  if (check.attractive > 0)
    w.push_back(fmt::format("{} contacts have an attractive normal force (up to {:.3g} <F_n>), set to 0{}", check.attractive,
                            check.max_attractive,
                            2 * check.attractive > check.kept ? ": most are attractive, is the force the one on id1? "
                                                                "(--local-columns)"
                                                              : ""));
  // A wrong column or sign gives sines of order 1; a code that lists the forces of the positions
  // of the step before (YADE) gives about its strain per step.
  if (check.normal_misalignment && *check.normal_misalignment > 1e-3)
    w.push_back(fmt::format("listed normal forces deviate from the branch vector by a sine of up to {:.3g}: the "
                            "columns or sign conventions do not match the source's (--local-columns)",
                            *check.normal_misalignment));
  if (check.out_of_plane && *check.out_of_plane > 1e-9)
    w.push_back(fmt::format("2D: listed forces have out-of-plane parts up to {:.3g} |F| (dropped)", *check.out_of_plane));

  // --- metadata of the import (docs/import.md) ------------------------------------------------------
  io::PackingMetadata& md = p.metadata;
  md.numbers["mu"] = settings.mu;
  md.numbers["phi"] = out.summary.phi;
  md.numbers["z"] = out.summary.rattlers.z;
  md.numbers["z_all"] = out.summary.z_all;
  md.numbers["rattler_fraction"] = out.summary.rattlers.rattler_fraction;
  md.numbers["pressure"] = out.summary.pressure;
  md.numbers["force_residual"] = res.force;
  md.numbers["torque_residual"] = res.torque;
  md.numbers["force_tolerance"] = settings.force_tolerance;
  md.numbers["torque_tolerance"] = settings.torque_tolerance;
  md.numbers["force_bearing_threshold"] = settings.force_threshold;
  md.integers["rattler_min_contacts"] = out.summary.rattlers.min_contacts;
  md.integers["n"] = static_cast<std::int64_t>(n);
  md.integers["static_reached"] = check.static_reached ? 1 : 0;
  md.strings["protocol"] = "import";
  md.strings["import_format"] = s.format;
  md.strings["import_grains_file"] = s.grains_file;
  md.strings["import_contacts_file"] = s.contacts_file;
  if (s.timestep) md.integers["import_timestep"] = *s.timestep;
  md.integers["import_contacts_listed"] = static_cast<std::int64_t>(check.listed);
  md.integers["import_contacts_geometric"] = static_cast<std::int64_t>(check.geometric);
  md.integers["import_contacts_missing"] = static_cast<std::int64_t>(check.missing);
  md.integers["import_listed_not_touching"] =
      static_cast<std::int64_t>(check.not_touching_without_force + check.not_touching_with_force);
  md.integers["import_listed_not_touching_with_force"] = static_cast<std::int64_t>(check.not_touching_with_force);
  md.integers["import_attractive_contacts"] = static_cast<std::int64_t>(check.attractive);
  md.integers["import_position_digits"] = s.position_digits;
  if (check.normal_misalignment) md.numbers["import_normal_misalignment"] = *check.normal_misalignment;
  return out;
}

template ImportedPacking<2> build_imported_packing<2>(const io::ImportedState&, const ImportSettings&);
template ImportedPacking<3> build_imported_packing<3>(const io::ImportedState&, const ImportSettings&);

}  // namespace granjam::analysis
