#include "openmp_spin.hpp"

#include <cstdlib>

#include <unistd.h>

namespace granjam::cli {

namespace {

/// Spins per barrier before sleeping: short enough that a partner descheduled by another job is
/// not waited for through whole time slices, long enough that an idle machine loses nothing
/// (measured against 100, 10,000, 100,000, 300,000 and PASSIVE: docs/benchmarks.md).
constexpr const char* kSharedMachineSpinCount = "1000";

/// The variables through which a user chooses libgomp's waiting (GCC 13 added the _ALL forms).
constexpr const char* kWaitPolicyVariables[] = {"GOMP_SPINCOUNT", "GOMP_SPINCOUNT_ALL", "OMP_WAIT_POLICY",
                                                "OMP_WAIT_POLICY_ALL"};

}  // namespace

void adopt_shared_machine_openmp_spin(char** argv) {
#if defined(_OPENMP) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
  for (const char* name : kWaitPolicyVariables)
    if (std::getenv(name) != nullptr) return;
  if (::setenv("GOMP_SPINCOUNT", kSharedMachineSpinCount, 0) != 0) return;
  ::execv("/proc/self/exe", argv);
  // exec failed (no /proc, say): go on with libgomp's default; children inherit the setting.
#else
  (void)argv;
#endif
}

}  // namespace granjam::cli
