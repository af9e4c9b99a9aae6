// granjam bench: particle-steps per second on the standard dense packings (docs/benchmarks.md).
// The packing is built once (frictionless compression of a random gas, dense_packing.hpp) and
// cached as a LAMMPS data file, so that LAMMPS can run exactly the same configuration.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "cli_common.hpp"
#include "commands.hpp"
#include "granjam/dynamics/engine.hpp"
#include "granjam/dynamics/observables.hpp"
#include "granjam/dynamics/time_step_advisor.hpp"
#include "granjam/io/lammps_data.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/material/validate.hpp"
#include "granjam/setup/box_capacity.hpp"
#include "granjam/setup/dense_packing.hpp"
#include "granjam/setup/periodic_tiling.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

// The standard workload (issue "Throughput"): glass, d = 100 um, E = 70 GPa, nu = 0.2,
// rho = 2500 kg/m^3; 3D monodisperse at phi 0.64; 2D bidisperse 1:1.4 (50:50) at phi 0.85.
const Material kBenchMaterial{70e9, 0.2, 2500.0};
constexpr double kBenchRadius = 50e-6;
// LAMMPS `damping tsuji` with its coefficient 0.5 uses alpha = poly(0.5) = 0.3407406 (the Tsuji
// polynomial); `tangential mindlin NULL 1.0` sets gamma_t = 1.0 gamma_n.
constexpr double kBenchDampingAlpha = 0.340740625;

struct BenchOptions {
  std::vector<int> dims{3, 2};
  long long n = 10000;
  long long steps = 5000;
  int tile = 1;
  long long rebuild_every = 0;
  std::vector<int> threads{1};
  double mu = 0.3;
  double time_step = 5e-9;
  double skin = 1e-5;
  std::optional<std::string> packing;
  std::optional<std::string> cache;
  bool json = false;
  bool quiet = false;
};

std::filesystem::path cache_directory(const BenchOptions& o) {
  if (o.cache) return *o.cache;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "granjam";
  if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".cache" / "granjam";
  return std::filesystem::temp_directory_path() / "granjam-cache";
}

template <int D>
std::vector<double> standard_radii(std::size_t n) {
  std::vector<double> radii(n, kBenchRadius);
  if constexpr (D == 2)
    for (std::size_t i = 1; i < n; i += 2) radii[i] = 1.4 * kBenchRadius;  // 50:50 bidisperse
  return radii;
}

/// Volume fraction of the standard packing.
template <int D>
constexpr double standard_fraction() { return D == 3 ? 0.64 : 0.85; }

/// Before any work: the standard packing's box holds the neighbour list of its builder (default
/// skin) and of the timed runs (--skin, --tile copies per axis); setup/box_capacity.hpp.
template <int D>
void require_standard_box_holds_neighbour_list(const BenchOptions& o) {
  const std::vector<double> radii = standard_radii<D>(static_cast<std::size_t>(o.n));
  require_box_holds_neighbour_list<D>(radii, standard_fraction<D>(), std::nullopt);
  require_box_holds_neighbour_list<D>(radii, standard_fraction<D>(), o.skin, o.tile);
}

/// A --packing's box (times --tile) must hold the neighbour list of --skin, the condition the
/// list's build checks (VerletList::box_admits).
template <int D>
void require_packing_holds_neighbour_list(const BenchOptions& o, const io::LammpsData<D>& packing) {
  const double r_max = packing.particles.max_radius();
  Vec<D> lengths = packing.box.lengths();
  for (int k = 0; k < D; ++k) lengths[k] *= o.tile;
  const PeriodicBox<D> box(lengths);
  const NeighbourListFit fit = neighbour_list_fit(box, r_max, std::optional<double>(o.skin));
  if (fit == NeighbourListFit::fits) return;
  const bool blame_skin = fit == NeighbourListFit::skin_too_large;
  throw InputError(blame_skin ? "--skin" : "--packing",
                   fmt::format("the box of '{}' ({:.4g} m at its narrowest{}) must exceed twice the neighbour cutoff "
                               "2 R_max + skin = {:.4g} m: {}",
                               *o.packing, box.min_length(), o.tile > 1 ? ", with --tile" : "",
                               VerletList<D>::cutoff_for(r_max, o.skin),
                               blame_skin ? fmt::format("give a --skin below {:.4g} m", largest_admitted_skin(box, r_max))
                                          : std::string("the packing has too few grains (a larger --tile helps)")));
}

/// The engine of every run: the standard material and damping, with --mu, --time-step, --skin.
EngineSettings bench_engine_settings(const BenchOptions& o) {
  EngineSettings s;
  s.material = kBenchMaterial;
  s.friction = o.mu;
  s.damping_coefficient = kBenchDampingAlpha;
  s.tangential_damping_factor = 1.0;
  s.time_step = o.time_step;
  s.skin = o.skin;
  s.blow_up_advice = "give a smaller --time-step";
  return s;
}

/// The standard packing: from --packing, from the cache, or built (and cached) now.
template <int D>
io::LammpsData<D> standard_packing(const BenchOptions& o, std::string& source) {
  if (o.packing) {
    source = *o.packing;
    const bool hdf5 = io::is_hdf5_file(*o.packing);
    if (hdf5)
      if (const int dim = io::packing_dimension(*o.packing); dim != D)
        throw InputError("--packing", fmt::format("'{}' is a {}D packing file (got --dim {})", *o.packing, dim, D));
    try {
      if (!hdf5) return io::read_lammps_data<D>(*o.packing);
      io::Packing<D> p = io::read_packing<D>(*o.packing);  // a granjam packing file: its grains and box
      io::LammpsData<D> data;
      data.box = p.box;
      data.particles = std::move(p.particles);
      return data;
    } catch (const InputError& e) {  // the reader names the file; the user gave it as --packing
      throw InputError("--packing", fmt::format("'{}' (a {}D {} expected): {}", *o.packing, D,
                                                hdf5 ? "packing file" : "LAMMPS data file", e.what()));
    }
  }
  const auto dir = cache_directory(o);
  const auto file = dir / fmt::format("standard-{}d-n{}-v1.data", D, o.n);
  source = file.string();
  if (std::filesystem::exists(file)) return io::read_lammps_data<D>(file.string());
  std::filesystem::create_directories(dir);
  DenseCompression c;
  c.phi_target = standard_fraction<D>();
  if (!o.quiet) std::cerr << fmt::format("bench: building the standard {}D packing of {} grains (once)\n", D, o.n);
  const auto start = std::chrono::steady_clock::now();
  const GasState<D> packed = dense_frictionless_packing<D>(
      standard_radii<D>(static_cast<std::size_t>(o.n)), kBenchMaterial, c, 12345, [&](std::uint64_t done, std::uint64_t total) {
        if (o.quiet || done % 10000 != 0) return;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::cerr << fmt::format("bench: packing step {}/{}, ETA {:.0f} s\n", done, total,
                                 elapsed * static_cast<double>(total - done) / static_cast<double>(done));
      });
  io::write_lammps_data<D>(file.string(), packed.box, packed.particles,
                           fmt::format("granjam standard {}D benchmark packing, N = {}, phi = {}", D, o.n, c.phi_target));
  // Read back what was cached, so that the first run times exactly what later runs will read.
  return io::read_lammps_data<D>(file.string());
}

template <int D>
std::vector<nlohmann::json> run_dim(const BenchOptions& o) {
  std::string source;
  const io::LammpsData<D> packing = standard_packing<D>(o, source);
  if (o.packing) {
    require_packing_holds_neighbour_list<D>(o, packing);
    const double smallest = *std::min_element(packing.particles.radius.begin(), packing.particles.radius.end());
    require_step_within_rayleigh_time("--time-step", o.time_step, kBenchMaterial, smallest);
  }
  std::vector<nlohmann::json> runs;
  for (int threads : o.threads) {
#ifdef _OPENMP
    omp_set_num_threads(threads);
#endif
    const EngineSettings s = bench_engine_settings(o);
    // Tangential history starts at zero; --tile K runs K^D copies side by side (periodic_tiling.hpp).
    TiledPacking<D> tiled = tile_periodic(packing.box, packing.particles, o.tile);
    Engine<D> engine(s, tiled.box, std::move(tiled.particles));
    const std::size_t contacts_start = touching_pairs(engine);
    const double pressure_start = stress(engine).pressure();
    const std::uint64_t builds_before = engine.neighbor_builds();
    const auto start = std::chrono::steady_clock::now();
    if (o.rebuild_every > 0) {
      for (long long done = 0; done < o.steps; done += o.rebuild_every) {
        engine.run(static_cast<std::uint64_t>(std::min(o.rebuild_every, o.steps - done)));
        engine.rebuild_and_refresh();
      }
    } else {
      engine.run(static_cast<std::uint64_t>(o.steps));
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double n = static_cast<double>(engine.particles().size());
    nlohmann::json run = {{"dim", D},
                          {"n", engine.particles().size()},
                          {"threads", threads},
                          {"tile", o.tile},
                          {"steps", o.steps},
                          {"seconds", seconds},
                          {"particle_steps_per_second", n * static_cast<double>(o.steps) / seconds},
                          {"contacts_per_particle", 2.0 * static_cast<double>(contacts_start) / n},
                          {"contacts_start", contacts_start},
                          {"pressure_start", pressure_start},
                          {"pressure_end", stress(engine).pressure()},
                          {"neighbor_rebuilds", engine.neighbor_builds() - builds_before},
                          {"engine_memory_bytes", engine.memory_bytes()},
                          {"packing", source}};
    if (!o.json)
      std::cout << fmt::format(
          "{}D N={} threads={}: {:.4g} particle-steps/s ({} steps in {:.2f} s), {:.3f} contacts/particle, "
          "pressure {:.4g} {}, {} neighbour rebuilds\n",
          D, engine.particles().size(), threads, run["particle_steps_per_second"].get<double>(), o.steps, seconds,
          run["contacts_per_particle"].get<double>(), pressure_start, D == 3 ? "Pa" : "N/m",
          run["neighbor_rebuilds"].get<std::uint64_t>());
    runs.push_back(run);
  }
  return runs;
}

}  // namespace

void register_bench(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = app.add_subcommand("bench", "Throughput (particle-steps/s) on the standard dense packings");
  cmd->add_option("--dim", o->dims, "dimensions to run (3, 2 or both)")->delimiter(',')->capture_default_str();
  cmd->add_option("--n", o->n, "number of grains")->capture_default_str();
  cmd->add_option("--steps", o->steps, "timed steps per run")->capture_default_str();
  cmd->add_option("--tile", o->tile,
                  "run K^D copies of the packing side by side (K times the box on each axis), e.g. "
                  "--n 15625 --tile 4 for 10^6 spheres")
      ->capture_default_str();
  cmd->add_option("--rebuild-every", o->rebuild_every,
                  "force a neighbour-list rebuild every K steps (0: only when due), to time a rebuild and "
                  "measure its memory peak")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "OpenMP thread counts, e.g. 1,2")->delimiter(',')->capture_default_str();
  add_friction_option(*cmd, o->mu, "friction coefficient (default 0.3)");
  cmd->add_option("--time-step", o->time_step, "time step [s]")->capture_default_str();
  cmd->add_option("--skin", o->skin, "Verlet skin [m]")->capture_default_str();
  cmd->add_option("--packing", o->packing,
                  "packing to run instead of the standard one: a LAMMPS data file or a granjam packing file "
                  "(HDF5; its grains, with bench's material and --mu)");
  cmd->add_option("--cache", o->cache, "directory of cached standard packings (default ~/.cache/granjam)");
  cmd->add_flag("--json", o->json, "print one JSON object {\"runs\": [...]}");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->callback([o] {
    if (o->n < 2) throw InputError("--n", fmt::format("must be at least 2 (got {})", o->n));
    if (o->rebuild_every < 0)
      throw InputError("--rebuild-every", fmt::format("must be at least 0 (got {})", o->rebuild_every));
    if (o->tile < 1) throw InputError("--tile", fmt::format("must be at least 1 (got {})", o->tile));
    if (o->steps < 1) throw InputError("--steps", fmt::format("must be at least 1 (got {})", o->steps));
    for (int t : o->threads)
      if (t < 1) throw InputError("--threads", fmt::format("must be at least 1 (got {})", t));
    for (int d : o->dims)
      if (d != 2 && d != 3) throw InputError("--dim", fmt::format("must be 2 or 3 (got {})", d));
    if (o->packing && o->dims.size() != 1) throw InputError("--packing", "needs exactly one --dim");
    // Everything the engine checks, before the standard packing is built (minutes at N = 10^4).
    validate(bench_engine_settings(*o));
    std::error_code ec;
    if (o->packing && !std::filesystem::is_regular_file(*o->packing, ec))
      throw InputError("--packing", fmt::format("'{}' is not a file (a LAMMPS data file or a packing file)", *o->packing));
    if (!o->packing) {
      // The standard grains' Rayleigh time bounds --time-step (a --packing's, once it is read).
      require_step_within_rayleigh_time("--time-step", o->time_step, kBenchMaterial, kBenchRadius);
      const int widest = *std::max_element(o->dims.begin(), o->dims.end());
      require_grain_count("--n", static_cast<double>(o->n) * std::pow(static_cast<double>(o->tile), widest));
      require_creatable_directory("--cache", cache_directory(*o).string());
      for (int d : o->dims) {
        if (d == 3)
          require_standard_box_holds_neighbour_list<3>(*o);
        else
          require_standard_box_holds_neighbour_list<2>(*o);
      }
    }
    nlohmann::json runs = nlohmann::json::array();
    for (int d : o->dims)
      for (auto& r : (d == 3 ? run_dim<3>(*o) : run_dim<2>(*o))) runs.push_back(r);
    if (o->json) print_json({{"runs", runs}});
  });
}

}  // namespace granjam::cli
