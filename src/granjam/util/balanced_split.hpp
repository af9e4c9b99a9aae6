// A static split of a loop between OpenMP threads, sized by each thread's measured speed.
//
// schedule(static) gives every thread the same number of items, so the slowest core sets the
// pace: on a machine whose cores run at different speeds (the 2-vCPU VM of docs/benchmarks.md
// measured 17 % apart; SMT siblings, turbo, a busy neighbour) the fast thread waits at every
// barrier. schedule(dynamic) would balance, but libgomp's dynamic scheduling measured 20x slower
// there. BalancedSplit keeps contiguous static ranges and moves their boundaries instead: after
// each loop, thread t's share follows its speed s_t = items_t / seconds_t,
//     share_t <- (1 - a) share_t + a s_t / sum_u s_u,   a = 0.25,
// bounded below by a tenth of the equal share so that every thread keeps being measured.
//
// Only use it for loops whose items are independent (each item writes its own outputs, and any
// reduction is order-free: ||, max, or a sum used only for a finiteness test). The results are
// then the same bits whatever the split, the timings only move work between threads.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace granjam {

class BalancedSplit {
 public:
  /// The range [begin, end) of `items` that thread `thread` of `threads` takes. The ranges of
  /// threads 0..threads-1 are contiguous, in order, and cover [0, items) exactly.
  void range(int thread, int threads, std::size_t items, std::size_t& begin, std::size_t& end) const {
    begin = boundary(thread, threads, items);
    end = boundary(thread + 1, threads, items);
  }

  /// Thread `thread` of `threads` did `items` items in `seconds`; called by each thread of the
  /// team, for its own entry only (thread 0 also notes the team size for update()).
  void record(int thread, int threads, std::size_t items, double seconds) {
    if (thread == 0) team_ = threads;
    if (threads != static_cast<int>(timings_.size())) return;  // resized by update() first
    timings_[static_cast<std::size_t>(thread)].items = items;
    timings_[static_cast<std::size_t>(thread)].seconds = seconds;
  }

  /// Folds the timings of the last loop into the shares; called by one thread after the loop.
  /// A change of the team size starts again from equal shares.
  void update() {
    const int threads = team_;
    if (threads < 1) return;
    if (threads != static_cast<int>(timings_.size())) {
      reset(threads);
      return;
    }
    double total_speed = 0.0;
    for (const Timing& t : timings_) {
      if (!(t.seconds > 0.0) || t.items == 0) return;  // nothing measurable: keep the shares
      total_speed += static_cast<double>(t.items) / t.seconds;
    }
    const double floor = 0.1 / threads;
    for (std::size_t t = 0; t < timings_.size(); ++t) {
      const double measured = static_cast<double>(timings_[t].items) / timings_[t].seconds / total_speed;
      share_[t] = std::max(floor, (1.0 - kSmoothing) * share_[t] + kSmoothing * measured);
    }
    normalise_shares();
  }

  /// Sets the shares (normalised here), for tests that move the boundaries on purpose.
  void set_shares(const std::vector<double>& shares) {
    reset(static_cast<int>(shares.size()));
    share_ = shares;
    normalise_shares();
  }

  /// The current share of thread t (equal shares before any update).
  double share(int thread, int threads) const {
    if (threads != static_cast<int>(share_.size())) return 1.0 / threads;
    return share_[static_cast<std::size_t>(thread)];
  }

 private:
  static constexpr double kSmoothing = 0.25;
  struct alignas(64) Timing {  // one cache line per thread: no false sharing while recording
    std::size_t items = 0;
    double seconds = 0.0;
  };

  void reset(int threads) {
    timings_.assign(static_cast<std::size_t>(threads), Timing{});
    share_.assign(static_cast<std::size_t>(threads), 1.0 / threads);
    prefix_.resize(static_cast<std::size_t>(threads) + 1);
    for (int t = 0; t <= threads; ++t) prefix_[static_cast<std::size_t>(t)] = static_cast<double>(t) / threads;
    prefix_.back() = 1.0;
  }

  /// Shares summing to 1 and their running sums, the range boundaries (the last exactly 1).
  void normalise_shares() {
    double sum = 0.0;
    for (double x : share_) sum += x;
    double cumulative = 0.0;
    for (std::size_t t = 0; t < share_.size(); ++t) {
      share_[t] /= sum;
      cumulative += share_[t];
      prefix_[t + 1] = cumulative;
    }
    prefix_.back() = 1.0;
  }

  std::size_t boundary(int k, int threads, std::size_t items) const {
    if (k <= 0) return 0;
    if (k >= threads) return items;
    const double fraction = threads == static_cast<int>(share_.size())
                                ? prefix_[static_cast<std::size_t>(k)]
                                : static_cast<double>(k) / threads;
    return std::min(items, static_cast<std::size_t>(fraction * static_cast<double>(items)));
  }

  int team_ = 0;  ///< team size of the last recorded loop
  std::vector<Timing> timings_;
  std::vector<double> share_;
  std::vector<double> prefix_;
};

/// Inside a parallel region: this thread's range of a BalancedSplit loop, timed from construction
/// to destruction. After the region, call split.update().
class BalancedShare {
 public:
  BalancedShare(BalancedSplit& split, std::size_t items) : split_(split) {
#ifdef _OPENMP
    thread_ = omp_get_thread_num();
    threads_ = omp_get_num_threads();
#endif
    split_.range(thread_, threads_, items, begin_, end_);
    start_ = std::chrono::steady_clock::now();
  }
  ~BalancedShare() {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    split_.record(thread_, threads_, end_ - begin_, seconds);
  }
  BalancedShare(const BalancedShare&) = delete;
  BalancedShare& operator=(const BalancedShare&) = delete;
  std::size_t begin() const { return begin_; }
  std::size_t end() const { return end_; }
  int threads() const { return threads_; }

 private:
  BalancedSplit& split_;
  int thread_ = 0;
  int threads_ = 1;
  std::size_t begin_ = 0, end_ = 0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace granjam
