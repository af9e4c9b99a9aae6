#include "openmp_spin.hpp"

#include <cstdlib>

#include <unistd.h>

namespace granjam::cli {

void adopt_throttled_openmp_spin(char** argv) {
#if defined(_OPENMP) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
  if (std::getenv("GOMP_SPINCOUNT") != nullptr || std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  if (::setenv("GOMP_SPINCOUNT", kThrottledSpinCount, 0) != 0) return;
  ::execv("/proc/self/exe", argv);
  // exec failed (no /proc, say): go on with libgomp's default; children inherit the setting.
#else
  (void)argv;
#endif
}

}  // namespace granjam::cli
