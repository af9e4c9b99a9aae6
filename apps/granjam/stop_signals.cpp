#include "stop_signals.hpp"

#include <utility>

#include <fmt/format.h>

namespace granjam::cli {
namespace {

volatile std::sig_atomic_t g_recorded_signal = 0;

extern "C" void record_stop_signal(int signal) { g_recorded_signal = signal; }

struct sigaction recording_action() {
  struct sigaction a {};
  a.sa_handler = record_stop_signal;
  sigemptyset(&a.sa_mask);
  a.sa_flags = SA_RESETHAND | SA_RESTART;  // a second signal of the kind takes its default action
  return a;
}

}  // namespace

StopSignalScope::StopSignalScope() {
  g_recorded_signal = 0;
  const struct sigaction a = recording_action();
  // A signal ignored when the scope begins stays ignored: a shell starts background jobs with
  // SIGINT ignored (so that Ctrl-C reaches only the foreground), and nohup-like launchers do
  // the same; catching it would stop such a job on the terminal's Ctrl-C.
  for (auto [signal, old] : {std::pair{SIGTERM, &old_term_}, std::pair{SIGINT, &old_int_}}) {
    sigaction(signal, nullptr, old);
    if (old->sa_handler != SIG_IGN) sigaction(signal, &a, nullptr);
  }
}

StopSignalScope::~StopSignalScope() {
  sigaction(SIGTERM, &old_term_, nullptr);
  sigaction(SIGINT, &old_int_, nullptr);
  if (const int signal = g_recorded_signal) {
    g_recorded_signal = 0;
    std::raise(signal);
  }
}

int StopSignalScope::take() {
  const int signal = g_recorded_signal;
  g_recorded_signal = 0;
  return signal;
}

std::string signal_name(int signal) {
  if (signal == SIGTERM) return "SIGTERM";
  if (signal == SIGINT) return "SIGINT";
  return fmt::format("signal {}", signal);
}

}  // namespace granjam::cli
