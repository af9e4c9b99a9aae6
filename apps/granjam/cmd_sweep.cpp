// granjam sweep: a campaign of packings (a grid of granjam pack settings in a TOML file), one
// HDF5 packing per unit and a SQLite index of every unit, resumable after any kill, and
// distributed with MPI when started by mpirun (rank 0 hands out units, every other rank packs).
// docs/campaigns.md.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#ifdef GRANJAM_HAVE_MPI
#include <mpi.h>
#endif

#include "cli_common.hpp"
#include "commands.hpp"
#include "stop_signals.hpp"
#include "granjam/analysis/contact_network.hpp"
#include "granjam/analysis/network_statistics.hpp"
#include "granjam/analysis/network_summary.hpp"
#include "granjam/campaign/campaign_file.hpp"
#include "granjam/campaign/unit_index.hpp"
#include "granjam/io/packing_file.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using campaign::Campaign;
using campaign::Unit;

struct SweepOptions {
  std::string file;
  std::optional<std::string> status_dir;
  bool retry_failed = false;
  bool force = false;
  bool quiet = false;
  bool json = false;
};

std::string host_name() {
  char name[256] = {};
  gethostname(name, sizeof name - 1);
  return name;
}

/// granjam pack's option for a campaign key: "inertial_number" -> "--inertial-number".
std::string option_of(const std::string& key) {
  std::string o = "--" + key;
  for (char& c : o)
    if (c == '_') c = '-';
  return o;
}

/// Runs `granjam pack ARGS` in this process and returns its stdout (not printed); exceptions
/// propagate.
std::string run_pack(const std::vector<std::string>& args) {
  CLI::App app;
  register_pack(app);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  reversed.push_back("pack");
  std::ostringstream captured;
  auto* old = std::cout.rdbuf(captured.rdbuf());
  try {
    app.parse(reversed);  // CLI11 takes the arguments in reverse order
  } catch (...) {
    std::cout.rdbuf(old);
    throw;
  }
  std::cout.rdbuf(old);
  return captured.str();
}

/// Keys of the campaign file: the options of granjam pack.
bool pack_key(const std::string& key, bool& is_flag) {
  CLI::App app;
  register_pack(app);
  const CLI::Option* o = app.get_subcommand("pack")->get_option_no_throw(option_of(key));
  if (!o) return false;
  is_flag = o->get_items_expected_max() == 0;  // a flag takes no value
  return true;
}

std::string unit_path(const Campaign& c, const Unit& u) { return (fs::path(c.output) / "units" / (u.name + ".h5")).string(); }

std::vector<std::string> unit_args(const Campaign& c, const Unit& u) {
  std::vector<std::string> a = u.pack_args;
  const std::string out = unit_path(c, u);
  a.insert(a.end(), {"--quiet", "--json", "-o", out, "--checkpoint-every", fmt::format("{}", c.checkpoint_every)});
  if (fs::exists(out + ".checkpoint")) a.push_back("--resume");
  return a;
}

/// The file line of a pack option's setting in this unit (grid or shared), for error messages.
std::string where_set(const Campaign& c, const Unit& u, const std::string& option) {
  for (const auto* list : {&u.parameters, &c.shared})
    for (const campaign::Setting& s : *list)
      if (option_of(s.key) == option) return fmt::format("{}:{}", c.file, s.line);
  return c.file;
}

/// Every unit's settings checked by pack itself (--check) before any work: the first bad one
/// throws InputError naming the file, line and key.
void check_units(const Campaign& c) {
  // The output directory: an existing one, or a new one in an existing directory.
  std::error_code ec;
  const fs::path out(c.output);
  if (fs::exists(out, ec) ? !fs::is_directory(out, ec) : !fs::is_directory(out.parent_path(), ec))
    throw InputError(c.file, fmt::format("output '{}': not a directory, and not creatable in an existing one", c.output));
  // pack's own checks on a stand-in output path (the units' directory may not exist yet).
  const std::string probe = (fs::temp_directory_path() / "granjam-sweep-check.h5").string();
  for (const Unit& u : c.units) {
    std::vector<std::string> a = u.pack_args;
    a.insert(a.end(), {"--check", "-o", probe});
    try {
      run_pack(a);
    } catch (const InputError& e) {
      std::string key = e.parameter();
      if (key.rfind("--", 0) == 0) key = key.substr(2);
      for (char& ch : key)
        if (ch == '-') ch = '_';
      throw InputError(where_set(c, u, e.parameter()), fmt::format("key '{}' (unit {}): {}", key, u.name, e.what()));
    } catch (const CLI::ParseError& e) {
      throw InputError(c.file, fmt::format("unit {}: {}", u.name, e.what()));
    }
  }
}

/// The summary metrics of a finished unit, from its packing file.
template <int D>
campaign::UnitMetrics metrics_of(const std::string& path) {
  const io::Packing<D> p = io::read_packing<D>(path);
  campaign::UnitMetrics m;
  const double mu = packing_friction(path, p.metadata);
  const auto sum = analysis::summarize_network(analysis::network_from_packing(p), mu,
                                               analysis::kDefaultForceBearingThreshold, std::nullopt,
                                               analysis::kDefaultSlidingTolerances.front());
  m.z = sum.rattlers.z;
  m.phi = sum.phi;
  m.pressure = sum.pressure;
  m.kappa = sum.kappa;
  return m;
}

campaign::UnitMetrics read_metrics(const std::string& path) {
  campaign::UnitMetrics m;
  with_dimension(io::packing_dimension(path), [&](auto d) { m = metrics_of<decltype(d)::value>(path); });
  return m;
}

/// A packing file that a previous run finished: no checkpoint left, static, and its content
/// checksum intact (a run killed after pack wrote it but before the index recorded it).
bool finished_file(const std::string& path) {
  if (!fs::exists(path) || fs::exists(path + ".checkpoint")) return false;
  try {
    bool ok = false;
    with_dimension(io::packing_dimension(path), [&](auto d) {
      const auto p = io::read_packing<decltype(d)::value>(path);
      const auto it = p.metadata.integers.find("static_reached");
      ok = it != p.metadata.integers.end() && it->second == 1 && io::verify_checksum(p).ok;
    });
    return ok;
  } catch (const std::exception&) {
    return false;
  }
}

/// The outcome of one unit, as the coordinator records it.
struct Outcome {
  bool ok = false;
  std::string message;
  campaign::UnitMetrics metrics;
};

Outcome run_unit(const Campaign& c, const Unit& u) {
  const auto start = Clock::now();
  Outcome out;
  const std::string path = unit_path(c, u);
  // pack's own wall_seconds counts the earlier legs of a resumed unit too (checkpoint format 3).
  std::optional<double> pack_wall;
  try {
    if (!finished_file(path)) {
      const nlohmann::json summary = nlohmann::json::parse(run_pack(unit_args(c, u)));
      if (summary.contains("wall_seconds")) pack_wall = summary["wall_seconds"].get<double>();
    }
    out.metrics = read_metrics(path);
    out.ok = true;
  } catch (const StoppedBySignal&) {
    throw;  // the sweep stops too; the unit stays 'running', and the next sweep resumes its checkpoint
  } catch (const InputError& e) {
    out.message = fmt::format("{}: {}", e.parameter(), e.what());
  } catch (const NotConvergedError& e) {  // pack's total here too, so a resumed unit's earlier legs count
    out.message = e.what();
    pack_wall = e.wall_seconds();
  } catch (const std::exception& e) {
    out.message = e.what();
  }
  out.metrics.wall_seconds = pack_wall ? *pack_wall : std::chrono::duration<double>(Clock::now() - start).count();
  out.metrics.host = host_name();
  return out;
}

/// One coordinator per campaign directory: an exclusive lock on DIR/.lock held while it runs.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir) {
    fd_ = ::open((fs::path(dir) / ".lock").c_str(), O_CREAT | O_RDWR, 0644);
    if (fd_ < 0 || flock(fd_, LOCK_EX | LOCK_NB) != 0)
      throw InputError(dir, fmt::format("campaign directory '{}' is in use by another granjam sweep", dir));
  }
  ~DirectoryLock() {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  int fd_ = -1;
};

/// Progress lines: units done / running / left and the time left.
class SweepProgress {
 public:
  SweepProgress(bool quiet, std::size_t workers) : quiet_(quiet), workers_(workers), start_(Clock::now()) {}
  void finished(const std::string& name, const Outcome& o, const campaign::StatusCounts& c) {
    if (quiet_) return;
    ++finished_;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double left = static_cast<double>(c.pending + c.running);
    // Elapsed time per finished unit already counts the workers running side by side.
    const double eta = elapsed / static_cast<double>(finished_) * left;
    std::cerr << fmt::format("sweep: {} {} in {:.0f} s; done {}, running {}, pending {}, failed {} of {}; about {:.0f} s "
                             "left{}\n",
                             name, o.ok ? "done" : "FAILED (" + o.message + ")", o.metrics.wall_seconds, c.done,
                             c.running, c.pending, c.failed, c.total(), eta,
                             workers_ > 1 ? fmt::format(" ({} workers)", workers_) : "");
  }
  void say(const std::string& s) const {
    if (!quiet_) std::cerr << "sweep: " << s << '\n';
  }

 private:
  bool quiet_;
  std::size_t workers_, finished_ = 0;
  Clock::time_point start_;
};

/// Opens (or creates) the campaign directory and its index, refusing a directory made with other
/// settings unless --force; requeues units a killed run left running.
std::unique_ptr<campaign::UnitIndex> open_campaign(const Campaign& c, const SweepOptions& o, SweepProgress& progress) {
  fs::create_directories(fs::path(c.output) / "units");
  auto index = std::make_unique<campaign::UnitIndex>((fs::path(c.output) / "index.sqlite").string());
  const auto stored = index->fingerprint();
  if (stored && *stored != c.fingerprint && !o.force)
    throw InputError(c.file, fmt::format("campaign directory '{}' was made with other settings; use another output "
                                         "directory, or --force to add these units to it",
                                         c.output));
  std::vector<std::pair<std::string, std::string>> units;
  for (const Unit& u : c.units) {
    std::string parameters;
    for (const auto& s : u.parameters) parameters += (parameters.empty() ? "" : " ") + s.key + "=" + s.value;
    units.emplace_back(u.name, parameters);
  }
  index->register_units(c.fingerprint, units);
  if (const std::size_t n = index->requeue_running()) progress.say(fmt::format("{} interrupted unit(s) will resume", n));
  if (o.retry_failed)
    if (const std::size_t n = index->requeue_failed()) progress.say(fmt::format("{} failed unit(s) will be retried", n));
  return index;
}

const Unit& unit_named(const Campaign& c, const std::string& name) {
  for (const Unit& u : c.units)
    if (u.name == name) return u;
  throw std::runtime_error("unit '" + name + "' is not in the campaign file");
}

void record(campaign::UnitIndex& index, const std::string& name, const Outcome& out) {
  if (out.ok)
    index.mark_done(name, out.metrics);
  else
    index.mark_failed(name, out.message, out.metrics.wall_seconds, out.metrics.host);
}

void run_serial(const Campaign& c, campaign::UnitIndex& index, SweepProgress& progress) {
  while (const auto name = index.claim_next(host_name())) {
    const Outcome out = run_unit(c, unit_named(c, *name));
    record(index, *name, out);
    progress.finished(*name, out, index.counts());
  }
}

#ifdef GRANJAM_HAVE_MPI
// Messages between rank 0 (coordinator) and the workers, as strings:
//   worker -> 0, kTagResult: "" (first request) or "name\nok\nmessage\nz phi pressure kappa wall\nhost"
//   worker -> 0, kTagStopped: "name\nsignal": the unit's pack stopped on a signal with its state in
//     its checkpoint; the worker leaves without asking for more work
//   0 -> worker, kTagWork: a unit name, or "" for "stop".
constexpr int kTagResult = 1, kTagWork = 2, kTagStopped = 3;

void send_text(const std::string& s, int to, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive_text(int from, int tag, int* source) {
  MPI_Status st;
  MPI_Probe(from, tag, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string s(static_cast<std::size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (source) *source = st.MPI_SOURCE;
  return s;
}

std::string encode(const std::string& name, const Outcome& o) {
  std::string flat = o.message;
  for (char& ch : flat)
    if (ch == '\n') ch = ' ';
  return fmt::format("{}\n{}\n{}\n{:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n{}", name, o.ok ? 1 : 0, flat, o.metrics.z,
                     o.metrics.phi, o.metrics.pressure, o.metrics.kappa.value_or(NAN), o.metrics.wall_seconds,
                     o.metrics.host);
}

std::pair<std::string, Outcome> decode(const std::string& s) {
  std::istringstream in(s);
  std::string name, ok, numbers;
  Outcome o;
  std::getline(in, name);
  std::getline(in, ok);
  std::getline(in, o.message);
  std::getline(in, numbers);
  std::getline(in, o.metrics.host);
  o.ok = ok == "1";
  double kappa = NAN;
  std::istringstream(numbers) >> o.metrics.z >> o.metrics.phi >> o.metrics.pressure >> kappa >> o.metrics.wall_seconds;
  if (kappa == kappa) o.metrics.kappa = kappa;
  return {name, o};
}

/// Rank 0: hands out units on request, records results; polls without spinning a core.
///
/// Signals (docs/campaigns.md): mpirun and srun pass a SIGTERM or SIGINT on to every rank. On its
/// own signal rank 0 hands out no more units and waits for the workers: each running unit's pack
/// stops at the end of its interval and writes its checkpoint, and its worker reports it with
/// kTagStopped. A worker stopped alone (its rank signalled, not rank 0) leaves, and the others go
/// on. Either way the units stopped stay `running` in the index, for the next sweep to resume, and
/// the sweep ends with 128 + the signal. A second signal to rank 0 ends it at once.
void coordinate(campaign::UnitIndex& index, int workers, SweepProgress& progress) {
  StopSignalScope signals;
  int own_signal = 0, first_signal = 0;
  std::vector<std::string> stopped_units;
  int active = workers;  // workers not yet told to stop, and not yet heard to stop
  while (active > 0) {
    if (!own_signal && (own_signal = signals.take())) {
      if (!first_signal) first_signal = own_signal;
      progress.say(fmt::format("{}: no more units handed out; waiting for the running ones to stop",
                               signal_name(own_signal)));
    }
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    int source = 0;
    const std::string msg = receive_text(st.MPI_SOURCE, st.MPI_TAG, &source);
    if (st.MPI_TAG == kTagStopped) {
      std::istringstream in(msg);
      std::string name;
      int signal = 0;
      std::getline(in, name);
      in >> signal;
      stopped_units.push_back(name);
      if (!first_signal) first_signal = signal;
      progress.say(fmt::format("{} stopped by {} on rank {}; its checkpoint is kept", name, signal_name(signal), source));
      --active;
      continue;
    }
    if (!msg.empty()) {
      const auto [name, out] = decode(msg);
      record(index, name, out);
      progress.finished(name, out, index.counts());
    }
    const auto next = own_signal ? std::nullopt : index.claim_next(fmt::format("{} (rank {})", host_name(), source));
    send_text(next.value_or(""), source, kTagWork);
    if (!next) --active;
  }
  if (first_signal) {
    std::string names;
    for (const std::string& n : stopped_units) names += (names.empty() ? "" : ", ") + n;
    const std::string left = stopped_units.empty()
                                 ? "no unit left running"
                                 : fmt::format("{} unit(s) left running with their checkpoints ({})", stopped_units.size(), names);
    throw StoppedBySignal(first_signal, fmt::format("sweep stopped by {}: {}; the same command continues the campaign",
                                                    signal_name(first_signal), left));
  }
}

void work(const Campaign& c) {
  std::string result;  // the first request carries no result
  while (true) {
    send_text(result, 0, kTagResult);
    const std::string name = receive_text(0, kTagWork, nullptr);
    if (name.empty()) return;
    try {
      result = encode(name, run_unit(c, unit_named(c, name)));
    } catch (const StoppedBySignal& e) {
      // The unit's state is in its checkpoint. Rank 0 learns that this rank has stopped, and the
      // rank waits, without work, for the job to end: rank 0 ends the sweep once every worker
      // has stopped or finished, and mpirun then ends the other ranks. Neither leaves through
      // MPI_Finalize, which waits for every rank (and, once mpirun itself had the signal,
      // for a teardown that never serves it).
      std::cerr << fmt::format("granjam: {}\n", e.what()) << std::flush;  // one write: ranks stop together
      send_text(fmt::format("{}\n{}", name, e.signal()), 0, kTagStopped);
      while (true) std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  }
}

/// Rank and size when started by mpirun (Open MPI, MPICH or PMIx environment), else nullopt.
bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}
#endif

void print_status(const std::string& dir, bool json) {
  const fs::path db = fs::path(dir) / "index.sqlite";
  if (!fs::is_regular_file(db)) throw InputError("--status", fmt::format("'{}' is not a campaign directory (no index.sqlite)", dir));
  campaign::UnitIndex index(db.string());
  const campaign::StatusCounts c = index.counts();
  const auto units = index.units();
  const double mean = c.done ? c.done_wall_seconds / static_cast<double>(c.done) : NAN;
  const double left = mean * static_cast<double>(c.pending + c.running);
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& u : units)
      list.push_back({{"name", u.name}, {"parameters", u.parameters}, {"status", campaign::status_name(u.status)},
                      {"message", u.message}, {"attempts", u.attempts}, {"completions", u.completions},
                      {"z", u.status == campaign::UnitStatus::done ? number_json(u.metrics.z) : nullptr},
                      {"phi", u.status == campaign::UnitStatus::done ? number_json(u.metrics.phi) : nullptr},
                      {"pressure", u.status == campaign::UnitStatus::done ? number_json(u.metrics.pressure) : nullptr},
                      {"kappa", u.metrics.kappa ? number_json(*u.metrics.kappa) : nullptr},
                      {"wall_seconds", u.metrics.wall_seconds}, {"host", u.metrics.host}});
    print_json({{"directory", dir}, {"total", c.total()}, {"done", c.done}, {"running", c.running},
                {"pending", c.pending}, {"failed", c.failed}, {"seconds_left_one_worker", number_json(left)},
                {"units", list}});
    return;
  }
  std::cout << fmt::format("granjam sweep: {}: {} units, {} done, {} running, {} pending, {} failed\n", dir, c.total(),
                           c.done, c.running, c.pending, c.failed);
  if (c.done)
    std::cout << fmt::format("  mean wall time {:.1f} s per unit; about {:.0f} s left for one worker\n", mean, left);
  for (const auto& u : units)
    if (u.status == campaign::UnitStatus::failed)
      std::cout << fmt::format("  failed: {} ({}): {}\n", u.name, u.parameters, u.message);
}

void run(const SweepOptions& o) {
  if (o.status_dir) {
    print_status(*o.status_dir, o.json);
    return;
  }
  if (o.file.empty()) throw InputError("campaign", "give a campaign file (TOML) or --status DIR");
  bool distributed = false;
  int rank = 0, size = 1;
#ifdef GRANJAM_HAVE_MPI
  if (launched_by_mpirun()) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    distributed = size > 1;
  }
  struct Finalize {
    bool on;
    ~Finalize() {
      if (on) MPI_Finalize();
    }
  } finalize{launched_by_mpirun()};
#endif
  // Every rank reads and checks the campaign the same way; only rank 0 reports a bad one.
  Campaign c;
  try {
    c = campaign::read_campaign(o.file, pack_key);
    check_units(c);
    require_creatable_directory(o.file + ": output", c.output);
  } catch (const InputError&) {
    if (rank != 0) {
#ifdef GRANJAM_HAVE_MPI
      MPI_Finalize();
#endif
      std::_Exit(2);
    }
    throw;
  }
  SweepProgress progress(o.quiet, distributed ? static_cast<std::size_t>(size - 1) : 1);
  if (!distributed) {
    fs::create_directories(c.output);
    DirectoryLock lock(c.output);
    auto index = open_campaign(c, o, progress);
    progress.say(fmt::format("{}: {} units in '{}'", c.file, c.units.size(), c.output));
    run_serial(c, *index, progress);
    const auto counts = index->counts();
    progress.say(fmt::format("{} done, {} failed of {}", counts.done, counts.failed, counts.total()));
    if (counts.failed) throw NotConvergedError(fmt::format("{} unit(s) failed: granjam sweep --status {} lists them; "
                                                           "--retry-failed reruns them", counts.failed, c.output));
    return;
  }
#ifdef GRANJAM_HAVE_MPI
  if (rank == 0) {
    fs::create_directories(c.output);
    std::optional<DirectoryLock> lock;
    std::unique_ptr<campaign::UnitIndex> index;
    std::string error;
    try {
      lock.emplace(c.output);
      index = open_campaign(c, o, progress);
    } catch (const std::exception& e) {
      error = e.what();
    }
    // Workers wait for their first unit; on an error they are told to stop at once.
    if (!error.empty()) {
      for (int w = 1; w < size; ++w) {
        receive_text(MPI_ANY_SOURCE, kTagResult, nullptr);
        send_text("", w, kTagWork);
      }
      throw InputError(c.output, error);
    }
    progress.say(fmt::format("{}: {} units in '{}', {} workers", c.file, c.units.size(), c.output, size - 1));
    try {
      coordinate(*index, size - 1, progress);
    } catch (const StoppedBySignal&) {
      finalize.on = false;  // the stopped workers wait without finalizing (see work)
      throw;
    }
    const auto counts = index->counts();
    progress.say(fmt::format("{} done, {} failed of {}", counts.done, counts.failed, counts.total()));
    if (counts.failed) throw NotConvergedError(fmt::format("{} unit(s) failed: granjam sweep --status {} lists them; "
                                                           "--retry-failed reruns them", counts.failed, c.output));
  } else {
    work(c);
  }
#endif
}

}  // namespace

void register_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = app.add_subcommand("sweep", "A campaign of packings from a TOML grid: one HDF5 file per unit, a SQLite "
                                          "index, resumable, MPI-distributed under mpirun");
  cmd->add_option("campaign", o->file, "campaign file (TOML; docs/campaigns.md)");
  cmd->add_option("--status", o->status_dir, "summarise the campaign directory DIR and exit")->type_name("DIR");
  cmd->add_flag("--retry-failed", o->retry_failed, "run the failed units again");
  cmd->add_flag("--force", o->force, "add units to a directory made with other settings");
  cmd->add_flag("--json", o->json, "with --status: one JSON object");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->callback([o] { run(*o); });
}

}  // namespace granjam::cli
