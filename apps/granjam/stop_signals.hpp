// SIGTERM and SIGINT as a request to stop at the next safe point, not a kill. A batch scheduler
// sends SIGTERM some seconds before SIGKILL when a job's time is up (Slurm: KillWait, 30 s by
// default); without a handler a pack lost the work since its last checkpoint (up to
// --checkpoint-every, 5 min by default). granjam pack writes a checkpoint after the current
// interval of steps and exits with 128 + the signal's number (docs/protocol.md, section 7).
#pragma once

#include <csignal>
#include <stdexcept>
#include <string>

namespace granjam::cli {

/// While it lives, SIGTERM and SIGINT are recorded instead of ending the process (unless the
/// process was started with them ignored: they stay ignored); a second one of the same kind ends
/// it at once (SA_RESETHAND), so a run that does not come to a safe point can still be stopped. On leaving the scope the previous handlers come back, and a signal that was
/// recorded but not taken is raised again, so that it has its usual effect.
class StopSignalScope {
 public:
  StopSignalScope();
  ~StopSignalScope();
  StopSignalScope(const StopSignalScope&) = delete;
  StopSignalScope& operator=(const StopSignalScope&) = delete;

  /// The signal recorded since the scope began (SIGTERM or SIGINT), or 0; it is no longer raised
  /// on leaving the scope: the caller has acted on it.
  int take();

 private:
  struct sigaction old_term_ {}, old_int_ {};
};

/// "SIGTERM", "SIGINT", or "signal N".
std::string signal_name(int signal);

/// A run stopped at a safe point on a signal, its state saved; the CLI exits with 128 + signal.
class StoppedBySignal : public std::runtime_error {
 public:
  StoppedBySignal(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

}  // namespace granjam::cli
