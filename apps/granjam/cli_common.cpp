#include "cli_common.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string_view>
#include <thread>

#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "granjam/analysis/network_statistics.hpp"
#include "granjam/material/validate.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {

void MaterialOptions::add_to(CLI::App& app) {
  auto* e = app.add_option("--youngs-modulus", youngs_modulus, "Young's modulus E [Pa]");
  auto* g = app.add_option("--shear-modulus", shear_modulus, "shear modulus G [Pa] (default 29e9, glass)");
  e->excludes(g);
  app.add_option("--poisson", poisson_ratio, "Poisson ratio nu, in (-1, 0.5)")->capture_default_str();
  app.add_option("--density", density, "grain density [kg/m^3]")->capture_default_str();
}

Material MaterialOptions::material() const {
  return material_from_options(youngs_modulus, shear_modulus, poisson_ratio, density);
}

CLI::Option* add_friction_option(CLI::App& app, double& mu, const std::string& description) {
  return app
      .add_option_function<std::string>(
          "--mu",
          [&mu](const std::string& text) {
            // parse_number reads every spelling of infinity strtod knows (inf, INF, +Infinity, ...);
            // an overflowing number such as 1e400 is refused, not taken for inf.
            const std::optional<double> value = parse_number(text);
            if (!value || std::isnan(*value) || *value < 0.0)
              throw InputError("--mu", "must be a number >= 0 or inf (got '" + text + "')");
            mu = *value + 0.0;  // -0 is 0 (printed as 0, not -0.0)
            require_friction("--mu", mu);
          },
          description + " (a number >= 0, or inf)")
      ->type_name("MU");
}

void add_threads_option(CLI::App& app, std::optional<int>& threads) {
  app.add_option("--threads", threads, "OpenMP threads (default: all cores; where other jobs hold cores, fewer run faster: docs/benchmarks.md); results do not depend on it");
}

int max_threads() {
  // More threads than cores only wait on each other; thousands of them fail in libgomp (or
  // crash under a memory limit) before any work.
  const unsigned cores = std::thread::hardware_concurrency();
  return 8 * static_cast<int>(cores == 0 ? 16 : cores);
}

void apply_threads(const std::optional<int>& threads) {
  if (!threads) return;
  if (*threads < 1) throw InputError("--threads", "must be at least 1 (got " + std::to_string(*threads) + ")");
  if (*threads > max_threads())
    throw InputError("--threads", fmt::format("must be at most {} (8 per core of this machine; got {})", max_threads(),
                                              *threads));
#ifdef _OPENMP
  omp_set_num_threads(*threads);
#endif
}

namespace {

/// Creates (and removes) a file in `dir`, as the atomic writer will: access(W_OK) alone says yes
/// to root for directories such as /proc, where no file can be created, and a run then failed
/// only after all its work. `subject` is the path the user gave.
void require_file_creatable_in(const std::string& option, const std::filesystem::path& dir, const std::string& subject) {
  const std::filesystem::path probe = dir / fmt::format(".granjam-write-probe-{}", static_cast<long>(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0)
    throw InputError(option, fmt::format("cannot write '{}': cannot create a file in directory '{}' ({})", subject,
                                         dir.string(), std::strerror(errno)));
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace

void require_writable_output(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError(option, "must name a file (got '')");
  const fs::path dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
  std::error_code ec;
  if (path.empty() || !fs::is_directory(dir, ec))
    throw InputError(option, "cannot write '" + path + "': directory '" + dir.string() + "' does not exist");
  if (fs::is_directory(path, ec)) throw InputError(option, "cannot write '" + path + "': it is a directory");
  require_file_creatable_in(option, dir, path);
}

void require_creatable_directory(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty()) throw InputError(option, "must name a directory (got '')");
  if (fs::exists(path, ec)) {
    if (!fs::is_directory(path, ec)) throw InputError(option, fmt::format("'{}' exists and is not a directory", path));
    require_file_creatable_in(option, path, path);
    return;
  }
  // The nearest existing ancestor must let us create the missing part (as mkdir -p will).
  fs::path ancestor = fs::path(path).parent_path();
  while (!ancestor.empty() && !fs::exists(ancestor, ec)) ancestor = ancestor.parent_path();
  if (ancestor.empty()) ancestor = ".";
  if (!fs::is_directory(ancestor, ec))
    throw InputError(option, fmt::format("cannot create directory '{}': '{}' is not a directory", path, ancestor.string()));
  require_file_creatable_in(option, ancestor, path);
}

const CLI::Validator& whole_number() {
  static const CLI::Validator check(
      [](const std::string& text) -> std::string {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (!digits) return fmt::format("must be a whole number >= 0 (got '{}')", text);
        // Above 2^64 - 1 the conversion saturates: two different seeds would name one run.
        const std::size_t lead = std::min(text.find_first_not_of('0'), text.size());
        const std::string_view significant = std::string_view(text).substr(lead);
        constexpr std::string_view kMax = "18446744073709551615";
        if (significant.size() > kMax.size() || (significant.size() == kMax.size() && significant > kMax))
          return fmt::format("must be a whole number <= {} (got '{}')", kMax, text);
        return std::string();
      },
      "INT>=0");
  return check;
}

nlohmann::json number_json(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

nlohmann::json optional_json(const std::optional<double>& v) { return v ? number_json(*v) : nlohmann::json(nullptr); }

std::optional<double> parse_number(const std::string& text) {
  // strtod rather than std::stod: stod throws on underflow, so 1e-310 (a subnormal the physics
  // handles) was refused; an overflow (1e400, ERANGE with +-HUGE_VAL) is still refused.
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  if (errno == ERANGE && std::isinf(value)) return std::nullopt;
  return value;
}

nlohmann::json friction_json(double mu) {
  if (std::isinf(mu)) return "inf";
  return mu;
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << '\n'; }

std::string tolerance_key(double eps_s) { return fmt::format("{:g}", eps_s); }

std::vector<double> parse_sliding_tolerances(const std::optional<std::string>& given) {
  if (!given) return analysis::kDefaultSlidingTolerances;
  const std::string& text = *given;
  std::vector<double> list;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const double value = parse_number(item).value_or(NAN);
    if (!(value >= 0.0 && value < 1.0))
      throw InputError("--sliding-tolerance", fmt::format("each entry must be a number in [0, 1) (got '{}')", item));
    for (double earlier : list)
      if (tolerance_key(earlier) == tolerance_key(value))
        throw InputError("--sliding-tolerance", fmt::format("entries '{}' and '{}' give the same key '{}' (six significant "
                                                            "digits); give each tolerance once",
                                                            tolerance_key(earlier), item, tolerance_key(value)));
    list.push_back(value);
  }
  if (list.empty() || text.back() == ',')  // getline drops a trailing empty entry
    throw InputError("--sliding-tolerance",
                     fmt::format("must be a comma-separated list of numbers in [0, 1) (got '{}')", text));
  return list;
}

double packing_friction(const std::string& path, const io::PackingMetadata& metadata) {
  const auto it = metadata.numbers.find("mu");
  if (it == metadata.numbers.end())
    throw InputError(path, fmt::format("packing file '{}' has no float64 root attribute 'mu'; give it with --mu", path));
  if (!(it->second >= 0.0))
    throw InputError(path, fmt::format("packing file '{}': attribute mu must be >= 0 or inf (got {})", path, it->second));
  return it->second;
}

}  // namespace granjam::cli
