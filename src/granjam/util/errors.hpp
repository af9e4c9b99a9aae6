// Error types that cross the engine/CLI boundary.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

namespace granjam {

/// A parameter given by the user is out of range. `parameter` names it as the user wrote it
/// (e.g. "--radius"); the CLI prints "granjam: error: <parameter>: <what>" and exits with 2.
class InputError : public std::runtime_error {
 public:
  InputError(std::string parameter, const std::string& message)
      : std::runtime_error(message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

/// The dynamics became unphysical (NaN, runaway overlap). The message names the step and what
/// to change; the CLI exits with 3.
class BlowUpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run ended without reaching what was asked (a step cap before static equilibrium). The
/// message says what was reached and what to change; the CLI exits with 4.
class NotConvergedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  /// With the wall-clock seconds the run took, every leg of a resumed run (granjam sweep records
  /// them for a failed unit).
  NotConvergedError(const std::string& what, double wall_seconds)
      : std::runtime_error(what), wall_seconds_(wall_seconds) {}
  std::optional<double> wall_seconds() const { return wall_seconds_; }

 private:
  std::optional<double> wall_seconds_;
};

/// A file's contents do not match its stored checksum, or it has none where one was asked for
/// (`granjam info --verify`). The message names the file; the CLI exits with 5.
class IntegrityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace granjam
