#include "granjam/contact/restitution_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granjam {
namespace {

// Dimensionless acceleration of the overlap, with the no-attraction clamp.
double overlap_acceleration(double x, double xdot, double alpha) {
  const double xp = std::max(x, 0.0);
  const double a = -xp * std::sqrt(xp) - alpha * std::sqrt(std::sqrt(xp)) * xdot;
  return std::min(a, 0.0);
}

}  // namespace

double restitution_from_damping(double alpha) {
  if (!(alpha >= 0.0)) throw std::invalid_argument("restitution_from_damping: alpha must be >= 0");
  // The undamped contact lasts tau_c = 3.218; a step of 1e-4 makes e accurate to ~1e-8.
  constexpr double h = 1e-4;
  double x = 0.0, v = 1.0;
  for (int step = 0; step < 10'000'000; ++step) {
    // Classical RK4 on (x, v).
    const double k1x = v, k1v = overlap_acceleration(x, v, alpha);
    const double k2x = v + 0.5 * h * k1v, k2v = overlap_acceleration(x + 0.5 * h * k1x, k2x, alpha);
    const double k3x = v + 0.5 * h * k2v, k3v = overlap_acceleration(x + 0.5 * h * k2x, k3x, alpha);
    const double k4x = v + h * k3v, k4v = overlap_acceleration(x + h * k3x, k4x, alpha);
    const double x_new = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double v_new = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (v_new < 0.0) {
      // Restitution phase: the force ends when the clamp engages (acceleration reaches 0, where
      // v is stationary) or when the overlap closes, whichever comes first.
      if (x_new <= 0.0) {
        const double s = x / (x - x_new);  // linear interpolation of the zero crossing
        return -(v + s * (v_new - v));
      }
      if (overlap_acceleration(x_new, v_new, alpha) >= 0.0) return -v_new;
    }
    x = x_new;
    v = v_new;
  }
  return 0.0;  // never rebounds (overdamped)
}

double damping_from_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument("damping_from_restitution: e must lie in (0, 1]");
  if (e == 1.0) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (restitution_from_damping(hi) > e) {
    hi *= 2.0;
    if (hi > 1e6) throw std::runtime_error("damping_from_restitution: no damping gives this restitution");
  }
  // e(alpha) decreases monotonically; bisect to 1e-10 in e.
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double em = restitution_from_damping(mid);
    if (std::fabs(em - e) < 1e-10) return mid;
    (em > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace granjam
