// The cost of an empty OpenMP parallel region and of a barrier on this machine: the floor under
// the three parallel regions of an engine step (docs/benchmarks.md). Run by bench/machine_probes.sh.
#include <omp.h>

#include <chrono>
#include <cstdio>

int main() {
  constexpr int kReps = 200000;
  volatile double sink = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < kReps; ++r) {
#pragma omp parallel
    {
      if (omp_get_thread_num() == 0) sink = sink + 1.0;  // one writer: no data race
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
#pragma omp parallel
  for (int r = 0; r < kReps; ++r) {
#pragma omp barrier
  }
  const auto t2 = std::chrono::steady_clock::now();
  std::printf("threads %d: fork/join %.2f us, barrier %.2f us\n", omp_get_max_threads(),
              std::chrono::duration<double>(t1 - t0).count() / kReps * 1e6,
              std::chrono::duration<double>(t2 - t1).count() / kReps * 1e6);
}
