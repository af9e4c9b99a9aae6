// The progress line's ETA in either stage of a rung (docs/protocol.md, section 7): a quantity
// whose logarithm moves about linearly in steps, extrapolated to the value that ends the stage.
//
// - Compression: the pressure, from the gas up to the rung's target. The two-point rate of one
//   progress interval swung the ETA of an N = 10,000 gas between 1,400 s and 9,200 s from one
//   line to the next (its pressure fluctuates by a few per cent); a fit over the window follows
//   the trend underneath.
// - Relaxation: KE/U down to the kinetic tolerance of the static criteria. Under damping a mode
//   of rate gamma loses kinetic energy as exp(-2 gamma t); once the fast modes are gone the
//   slowest ones dominate and ln(KE/U) falls about linearly in steps (the mu = 0.1 relaxation of
//   docs/validation.md decayed by 8 % per 15,000 steps for 1.5e6 steps).
// A least-squares slope through the last `window` samples of (step, ln value), extrapolated from
// the newest sample to the target, gives the steps left:
//     steps_left = (ln(target) - ln(value)) / slope,   slope = d ln(value) / d step,
// an estimate only where it is positive: the trend heads for the target and has not passed it.
// A trend that slows as it goes (the fast modes of a relaxation first) makes it an underestimate,
// one that speeds up (a compression nearing jamming) an overestimate.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

namespace granjam {

class LogTrendEta {
 public:
  /// At least this many samples before a line is fitted.
  static constexpr std::size_t kMinSamples = 4;

  explicit LogTrendEta(std::size_t window = 30) : window_(window < kMinSamples ? kMinSamples : window) {}

  /// Forgets every sample (a new stage or rung starts).
  void reset() { samples_.clear(); }

  /// Adds the sample (steps, value) and returns the steps left until the fitted trend carries
  /// value to `target`; nothing when there are too few samples, the trend points away from the
  /// target or is flat, the target is passed already, or value or target is not positive and finite.
  std::optional<double> add(std::uint64_t steps, double value, double target) {
    if (!(value > 0.0) || !std::isfinite(value) || !(target > 0.0) || !std::isfinite(target)) {
      reset();
      return std::nullopt;
    }
    if (!samples_.empty() && steps <= samples_.back().steps) reset();  // a step count that went back
    samples_.push_back(Sample{steps, std::log(value)});
    if (samples_.size() > window_) samples_.pop_front();
    if (samples_.size() < kMinSamples) return std::nullopt;
    // Least squares in steps measured from the first sample (small numbers, no cancellation).
    const double s0 = static_cast<double>(samples_.front().steps);
    double mean_s = 0.0, mean_y = 0.0;
    for (const Sample& q : samples_) {
      mean_s += static_cast<double>(q.steps) - s0;
      mean_y += q.log_value;
    }
    const auto count = static_cast<double>(samples_.size());
    mean_s /= count;
    mean_y /= count;
    double sxx = 0.0, sxy = 0.0;
    for (const Sample& q : samples_) {
      const double ds = static_cast<double>(q.steps) - s0 - mean_s;
      sxx += ds * ds;
      sxy += ds * (q.log_value - mean_y);
    }
    if (!(sxx > 0.0)) return std::nullopt;
    const double slope = sxy / sxx;
    if (slope == 0.0 || !std::isfinite(slope)) return std::nullopt;
    // From the newest sample itself: a relaxation's decay usually slows as it goes (fast modes
    // first), and the fitted line, pulled down by the window's older and faster part, would put
    // the newest point below its actual value, at worst past the target already.
    const double left = (std::log(target) - samples_.back().log_value) / slope;
    return left > 0.0 ? std::optional<double>(left) : std::nullopt;
  }

 private:
  struct Sample {
    std::uint64_t steps;
    double log_value;
  };
  std::size_t window_;
  std::deque<Sample> samples_;
};

}  // namespace granjam
