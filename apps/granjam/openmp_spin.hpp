// The OpenMP wait policy of the granjam executable (docs/benchmarks.md, "OpenMP on a shared machine").
#pragma once

namespace granjam::cli {

/// The spin count granjam gives GNU libgomp when the user sets neither GOMP_SPINCOUNT nor
/// OMP_WAIT_POLICY: libgomp's own count for a team larger than the machine's CPUs.
inline constexpr const char* kThrottledSpinCount = "1000";

/// libgomp spins 300,000 times at each barrier before it sleeps. When another process holds a
/// core, the thread a barrier waits for is descheduled and its partners spin through their time
/// slices: two threads then ran 14 times slower than one (docs/benchmarks.md). libgomp reads its
/// environment before main, so when neither variable is set this sets GOMP_SPINCOUNT to
/// kThrottledSpinCount and executes the same program again (/proc/self/exe, same arguments);
/// the second start finds the variable set and returns. Returns (does nothing) when either
/// variable is already set, when the OpenMP runtime is not libgomp, or when the exec fails.
void adopt_throttled_openmp_spin(char** argv);

}  // namespace granjam::cli
