// One core's streaming bandwidth: c[i] = a[i] + 3 b[i] over three 512 MB arrays, counted as 24
// bytes per element (the write-allocate read not counted). The yardstick for the engine's memory
// traffic at N = 10^6 (docs/benchmarks.md). Run by bench/machine_probes.sh.
#include <chrono>
#include <cstdio>
#include <vector>

int main() {
  const std::size_t n = std::size_t{1} << 26;
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.0);
  double best = 0.0;
  for (int r = 0; r < 5; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < n; ++i) c[i] = a[i] + 3.0 * b[i];
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double gbs = 24.0 * static_cast<double>(n) / s / 1e9;
    best = gbs > best ? gbs : best;
    std::printf("triad %.1f GB/s\n", gbs);
  }
  std::printf("best %.1f GB/s (check %g)\n", best, c[n / 2]);
}
