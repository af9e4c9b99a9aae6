// Pieces shared by the granjam subcommands: material options, friction parsing, JSON helpers.
#pragma once

#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "granjam/io/packing_file.hpp"
#include "granjam/material/material.hpp"
#include "granjam/util/errors.hpp"

namespace granjam::cli {

/// --youngs-modulus or --shear-modulus (one of them; default G = 29 GPa), --poisson, --density.
struct MaterialOptions {
  std::optional<double> youngs_modulus;
  std::optional<double> shear_modulus;
  double poisson_ratio = 0.2;
  double density = 2500.0;

  void add_to(CLI::App& app);
  /// Validated material; throws InputError naming the option.
  Material material() const;
};

/// Adds --mu, which accepts a number >= 0 or "inf" (contacts never slide).
CLI::Option* add_friction_option(CLI::App& app, double& mu, const std::string& description);

/// Adds --threads (OpenMP threads; default: all available) and applies it after parsing.
void add_threads_option(CLI::App& app, std::optional<int>& threads);
/// The largest --threads accepted: 8 per core (std::thread::hardware_concurrency).
int max_threads();
/// Throws InputError("--threads") for a count below 1 or above max_threads().
void apply_threads(const std::optional<int>& threads);

/// Checks before any work starts that `path` can be created: its directory exists and a file
/// can be created in it (a probe file is made and removed). Throws InputError(option).
void require_writable_output(const std::string& option, const std::string& path);
/// Checks before any work starts that directory `path` exists and takes files, or that its
/// nearest existing ancestor does (so that create_directories will succeed). Throws InputError(option).
void require_creatable_directory(const std::string& option, const std::string& path);

/// A check for options read into unsigned integers (seeds, step counts): the text must be a
/// whole number >= 0. CLI11 alone reads "-1" into an unsigned as 2^64 - 1.
const CLI::Validator& whole_number();

/// Calls f(std::integral_constant<int, 2>{}) or f(std::integral_constant<int, 3>{}) for dim 2 or
/// 3; throws InputError("--dim") otherwise.
template <class F>
void with_dimension(int dim, F&& f) {
  if (dim == 2)
    f(std::integral_constant<int, 2>{});
  else if (dim == 3)
    f(std::integral_constant<int, 3>{});
  else
    throw InputError("--dim", "must be 2 or 3 (got " + std::to_string(dim) + ")");
}

/// The JSON key of a sliding tolerance eps_s, six significant digits ("0.001", "1e-06"): the form
/// the Python tools look up (f"{eps:g}").
std::string tolerance_key(double eps_s);

/// --sliding-tolerance: a comma-separated list of eps_s in [0, 1) (unset: the analysis defaults,
/// analysis::kDefaultSlidingTolerances), no two with the same tolerance_key. Throws
/// InputError("--sliding-tolerance").
std::vector<double> parse_sliding_tolerances(const std::optional<std::string>& given);

/// The friction of a packing file, its float64 root attribute `mu` (>= 0 or inf). Throws
/// InputError(path) when it is missing or invalid.
double packing_friction(const std::string& path, const io::PackingMetadata& metadata);

/// A number for JSON, which has neither infinity nor NaN: +-inf as the strings "inf" and "-inf",
/// NaN (not determined) as null.
nlohmann::json number_json(double v);

/// number_json of a value that may be undetermined (unset: null).
nlohmann::json optional_json(const std::optional<double>& v);

/// The finite or infinite number spelled by the whole of `text` (std::stod), or nothing.
std::optional<double> parse_number(const std::string& text);

/// JSON has no infinity: friction inf is written as the string "inf".
nlohmann::json friction_json(double mu);

/// Prints a JSON object on stdout, indented, followed by a newline.
void print_json(const nlohmann::json& j);

}  // namespace granjam::cli
