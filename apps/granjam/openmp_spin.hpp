// The OpenMP wait policy of the granjam executable (docs/benchmarks.md, "OpenMP on a shared machine").
#pragma once

namespace granjam::cli {

/// GNU libgomp reads its environment in a constructor, before main (libgomp/env.c,
/// initialize_env). With no wait policy set it spins 300,000 times at a barrier before a waiting
/// thread sleeps (about 3 ms by its own estimate), and shortens that (to 100) only for a team with
/// more threads than the process may use CPUs. Another job on the same cores is invisible to it:
/// the thread a barrier waits for is descheduled, its partner spins through its time slices, and
/// two threads ran 10 to 30 times slower than one (docs/benchmarks.md).
///
/// So when the user has set none of GOMP_SPINCOUNT, OMP_WAIT_POLICY and their _ALL forms, this
/// sets GOMP_SPINCOUNT=1000 and executes the same program again (/proc/self/exe, same argv); the
/// second start finds the variable set and returns at once. It returns without doing anything
/// when a variable is set, when the runtime is not libgomp, or when the exec fails (no /proc).
void adopt_shared_machine_openmp_spin(char** argv);

}  // namespace granjam::cli
