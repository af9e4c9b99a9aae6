// The time left in a relaxation at rest, from the decay of the kinetic energy (docs/protocol.md,
// section 7): the progress line's ETA while a rung relaxes.
//
// Under damping, a mode of rate gamma loses kinetic energy as exp(-2 gamma t); once the fast modes
// are gone the slowest ones dominate and ln(KE/U) falls about linearly in steps (the mu = 0.1
// relaxation of docs/validation.md decayed by 8 % per 15,000 steps for 1.5e6 steps). A
// least-squares slope through the last `window` samples of (step, ln KE/U), extrapolated from the
// newest sample to the kinetic tolerance of the static criteria, gives the steps left:
//     steps_left = (ln(KE/U) - ln(tol)) / (-slope),   slope = d ln(KE/U) / d step < 0.
// A decay that slows as it goes (fast modes first) makes this an underestimate.
// Only the kinetic criterion is extrapolated: the force, torque and pressure criteria usually hold
// before it does, and when KE/U is already below the tolerance there is no estimate.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

namespace granjam {

class KineticDecayEta {
 public:
  /// At least this many samples before a line is fitted.
  static constexpr std::size_t kMinSamples = 4;

  explicit KineticDecayEta(std::size_t window = 30) : window_(window < kMinSamples ? kMinSamples : window) {}

  /// Forgets every sample (a new stage or rung starts).
  void reset() { samples_.clear(); }

  /// Adds the sample (steps, kinetic_ratio) and returns the steps left until kinetic_ratio falls
  /// below `tolerance`, when the fit over the window decays; nothing otherwise (too few samples,
  /// no decay, already below the tolerance, or a ratio that is not positive and finite).
  std::optional<double> add(std::uint64_t steps, double kinetic_ratio, double tolerance) {
    if (!(kinetic_ratio > 0.0) || !std::isfinite(kinetic_ratio) || !(tolerance > 0.0)) {
      reset();
      return std::nullopt;
    }
    if (!samples_.empty() && steps <= samples_.back().steps) reset();  // a step count that went back
    samples_.push_back(Sample{steps, std::log(kinetic_ratio)});
    if (samples_.size() > window_) samples_.pop_front();
    if (samples_.size() < kMinSamples || !(kinetic_ratio > tolerance)) return std::nullopt;
    // Least squares in steps measured from the first sample (small numbers, no cancellation).
    const double s0 = static_cast<double>(samples_.front().steps);
    double mean_s = 0.0, mean_y = 0.0;
    for (const Sample& q : samples_) {
      mean_s += static_cast<double>(q.steps) - s0;
      mean_y += q.log_ratio;
    }
    const auto count = static_cast<double>(samples_.size());
    mean_s /= count;
    mean_y /= count;
    double sxx = 0.0, sxy = 0.0;
    for (const Sample& q : samples_) {
      const double ds = static_cast<double>(q.steps) - s0 - mean_s;
      sxx += ds * ds;
      sxy += ds * (q.log_ratio - mean_y);
    }
    if (!(sxx > 0.0)) return std::nullopt;
    const double slope = sxy / sxx;
    if (!(slope < 0.0)) return std::nullopt;
    // From the newest sample itself: the decay usually slows as it goes (fast modes first), and
    // the fitted line, pulled down by the window's older and faster part, would put the newest
    // point below its actual value, at worst below the tolerance already.
    const double left = (samples_.back().log_ratio - std::log(tolerance)) / -slope;
    return left > 0.0 ? std::optional<double>(left) : std::nullopt;
  }

 private:
  struct Sample {
    std::uint64_t steps;
    double log_ratio;
  };
  std::size_t window_;
  std::deque<Sample> samples_;
};

}  // namespace granjam
