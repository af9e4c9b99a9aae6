// granjam reproduce: the paper, end to end — the packings of a fixed recipe, their analysis, the
// figures and DIR/report.md. The orchestration (job scheduling, resumption, report) is the Python
// program scripts/reproduce/main.py (Debian's /usr/bin/python3 with numpy and matplotlib); this
// command checks its options, finds the scripts and this executable, and hands over.
// docs/reproduce.md.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {
namespace {

namespace fs = std::filesystem;

struct ReproduceOptions {
  std::string scale = "quick";
  std::string out;
  std::optional<int> jobs;  // none: one per core
  int threads = 1;
  std::string scripts = GRANJAM_SCRIPTS_DIR;
  std::string python = "/usr/bin/python3";
  bool no_figures = false, dry_run = false, quiet = false;
  std::vector<std::string> campaigns;
};

/// Whether `python -c "import MODULES"` succeeds (its output discarded): a Python without numpy
/// had ended the run in a traceback, and /bin/false silently with code 1.
bool python_imports(const std::string& python, const std::string& modules) {
  const pid_t pid = fork();
  if (pid < 0) return true;  // cannot probe: let the run itself report
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
    }
    const std::string code = "import " + modules;
    execl(python.c_str(), python.c_str(), "-c", code.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return true;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

void run(const ReproduceOptions& o) {
  if (o.scale != "quick" && o.scale != "paper" && o.scale != "smoke")
    throw InputError("--scale", fmt::format("must be quick, paper or smoke (got '{}')", o.scale));
  if (o.jobs && *o.jobs < 1) throw InputError("--jobs", fmt::format("must be at least 1 (got {})", *o.jobs));
  if (o.threads < 1) throw InputError("--threads", fmt::format("must be at least 1 (got {})", o.threads));
  std::error_code ec;
  require_creatable_directory("--out", o.out);
  const fs::path main_py = fs::path(o.scripts) / "reproduce" / "main.py";
  if (!fs::is_regular_file(main_py, ec))
    throw InputError("--scripts", fmt::format("no reproduce/main.py under '{}' (give granjam's scripts directory)",
                                              o.scripts));
  if (fs::is_directory(o.python, ec) || access(o.python.c_str(), X_OK) != 0)
    throw InputError("--python", fmt::format("'{}' is not executable (Debian's python3 with python3-numpy and "
                                             "python3-matplotlib)", o.python));
  const std::string modules = o.no_figures ? "numpy" : "numpy, matplotlib";
  if (!python_imports(o.python, modules))
    throw InputError("--python", fmt::format("'{}' cannot import {} (Debian's /usr/bin/python3 with python3-numpy and "
                                             "python3-matplotlib can)", o.python, modules));
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the granjam executable (/proc/self/exe): " + ec.message());

  std::vector<std::string> args = {o.python, main_py.string(), "--scale", o.scale, "--out", o.out,
                                   "--granjam", self.string(), "--threads", std::to_string(o.threads)};
  if (o.jobs) args.insert(args.end(), {"--jobs", std::to_string(*o.jobs)});
  if (o.no_figures) args.push_back("--no-figures");
  if (o.dry_run) args.push_back("--dry-run");
  if (o.quiet) args.push_back("--quiet");
  for (const std::string& c : o.campaigns) {
    if (!fs::is_regular_file(fs::path(c) / "index.sqlite", ec))
      throw InputError("--campaign", fmt::format("'{}' is not a campaign directory of granjam sweep (no index.sqlite)", c));
    args.insert(args.end(), {"--campaign", c});
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(o.python.c_str(), argv.data());
  throw std::runtime_error(fmt::format("cannot run '{}': {}", o.python, std::strerror(errno)));
}

}  // namespace

void register_reproduce(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  auto* cmd = app.add_subcommand("reproduce", "Reproduce the paper: packings of a fixed recipe, analysis, figures and "
                                              "report.md (resumable)");
  cmd->add_option("--scale", o->scale, "quick (under 30 minutes on 2 cores), paper (N = 10,000, 20 packings per point) or smoke (a minute: checks the pipeline)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "directory for packings, analysis, figures and report.md (reused: finished "
                                   "packings are kept)")
      ->required();
  cmd->add_option("--jobs", o->jobs, "packings made side by side (default: one per core)");
  cmd->add_option("--threads", o->threads, "OpenMP threads per packing")->capture_default_str();
  cmd->add_option("--scripts", o->scripts, "granjam's scripts directory")->capture_default_str();
  cmd->add_option("--python", o->python, "Python with numpy and matplotlib")->capture_default_str();
  cmd->add_flag("--no-figures", o->no_figures, "skip the figures");
  cmd->add_option("--campaign", o->campaigns,
                  "campaign directories of granjam sweep whose done units are the packings (the recipe is then not "
                  "run)")
      ->type_name("DIR");
  cmd->add_flag("--dry-run", o->dry_run, "list the packings of the recipe and exit");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->callback([o] { run(*o); });
}

}  // namespace granjam::cli
