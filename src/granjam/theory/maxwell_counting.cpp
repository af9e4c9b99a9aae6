// Extended Maxwell counting: z_c(mu) in 2D and 3D and what follows from it (paper Eqs. 4-8;
// THEORY.md; docs/theory.md).
#include "granjam/theory/maxwell_counting.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "granjam/theory/force_distributions.hpp"

namespace granjam::theory {
namespace {

void require_dimension(int dim) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("theory: dim must be 2 or 3 (got " + std::to_string(dim) + ")");
}

void require_inputs(int dim, double kappa, double mu) {
  require_dimension(dim);
  if (!(kappa > 0.0) || !std::isfinite(kappa)) throw std::invalid_argument("theory: kappa must be a finite number > 0");
  if (!(mu >= 0.0)) throw std::invalid_argument("theory: mu must be >= 0 or inf");
}

}  // namespace

double paper_kappa(int dim) {
  require_dimension(dim);
  return dim == 2 ? kPaperKappa2D : kPaperKappa3D;
}

double frictionless_coordination(int dim) {
  require_dimension(dim);
  return 2.0 * dim;  // Eq. 4 with N_r(0) = d(d-1)N/2 and N_c(0) = N_c(inf) + z(d-1)N/2
}

double infinite_friction_coordination(int dim) {
  require_dimension(dim);
  return dim + 1.0;  // Eq. 4 with N_r(inf) = 0, N_c(inf) = d(d+1)N/2
}

double maxwell_cubic_root(double kappa_mu) {
  const double c = kappa_mu;
  if (!(c >= 0.0)) throw std::invalid_argument("theory: kappa mu must be >= 0 or inf");
  if (c == 0.0) return 0.0;       // mu = 0: x = 0, z = 6
  if (std::isinf(c)) return 1.0;  // mu = inf: x = 1, z = 4
  // Eq. 7 times c^2 is the depressed cubic x^3 + p x + q = 0 with p = 3 c^2 > 0, q = -3 c^2: one
  // real root, x = -2 sqrt(p/3) sinh( asinh( (3q/2p) sqrt(3/p) ) / 3 ) = 2 c sinh( asinh(3/(2c)) / 3 ).
  // For c below 1.5/DBL_MAX, 3/(2c) overflows; there asinh(y) = log(2y) = log 3 - log c exactly.
  const double y = 1.5 / c;
  const double a = std::isfinite(y) ? std::asinh(y) : std::log(3.0) - std::log(c);
  double x = 2.0 * std::sinh(a / 3.0) * c;  // this order: 2 c overflows for c near DBL_MAX
  // One Newton step on h(x) = x^3/c^2 + 3x - 3 = x (x/c)^2 + 3x - 3 (no under- or overflow for any
  // c > 0: x/c ~ c^(-1/3) for small c); h' = 3 (x/c)^2 + 3 >= 3.
  const double r = x / c;
  x -= (x * r * r + 3.0 * x - 3.0) / (3.0 * r * r + 3.0);
  return std::clamp(x, 0.0, 1.0);
}

double critical_coordination(int dim, double kappa, double mu) {
  require_inputs(dim, kappa, mu);
  const double c = kappa * mu;  // inf at mu = inf, 0 at mu = 0
  if (dim == 2) {
    // Eq. 8: z = (4 + 2 s)/(1 + s), s = kappa mu / sqrt(1 + kappa^2 mu^2)
    const double s = sin_arctan(c);
    return (4.0 + 2.0 * s) / (1.0 + s);
  }
  return 6.0 - 2.0 * maxwell_cubic_root(c);  // x = (6 - z)/2 in Eq. 7
}

double collapse_factor(int dim, double z) {
  require_dimension(dim);
  if (dim == 2) return 1.0;
  // lambda = (z0 - z_inf)/(z0 - z) = 2/(6 - z); inf at z = 6 (the factor diverges at mu = 0)
  if (!(z >= 4.0 && z <= 6.0)) throw std::invalid_argument("theory: z must lie in [4, 6] in 3D");
  return z == 6.0 ? INFINITY : 2.0 / (6.0 - z);
}

double sliding_fraction(int dim, double kappa, double mu, double lambda) {
  require_inputs(dim, kappa, mu);
  if (!(lambda >= 1.0) || std::isinf(lambda))
    throw std::invalid_argument("theory: sliding_fraction needs a finite collapse factor lambda >= 1");
  // Eq. 6: S = 1 - integral_0^mu lambda^2 P_inf(lambda u) du = 1 - lambda C_inf(lambda mu),
  // C_inf(u) = (kappa u / sqrt(1 + kappa^2 u^2))^(d-1) the cumulative of P_inf(u).
  return 1.0 - lambda * ratio_cumulative(dim, kappa, lambda * mu);
}

double counting_weight(double sliding_fraction, double lambda) {
  return 1.0 - (1.0 - sliding_fraction) / lambda;  // eta(mu), the paper's choice before Eq. 7
}

double counting_residual(int dim, double kappa, double mu, double z) {
  require_inputs(dim, kappa, mu);
  const double lambda = collapse_factor(dim, z);
  const double eta = counting_weight(sliding_fraction(dim, kappa, mu, lambda), lambda);
  // Eq. 5 per grain: z d/2 - N_c(inf)/N + [N_r(0)/N - z (d-1)/2] eta
  const double d = dim;
  return z * d / 2.0 - d * (d + 1.0) / 2.0 + (d * (d - 1.0) / 2.0 - z * (d - 1.0) / 2.0) * eta;
}

double mobilised_contacts(double sliding_fraction, double z) { return sliding_fraction * z / 2.0; }

double isostatic_bound(int dim, double n_m) {
  require_dimension(dim);
  return dim + 1.0 + 2.0 * n_m / dim;  // z >= d + 1 + 2 n_m / d (Shundyak, van Hecke & van Saarloos 2007)
}

double volume_fraction_3d(double z) {
  return z / (z + 2.0 * std::numbers::sqrt3);  // Song, Wang & Makse 2008
}

MaxwellPrediction predict_coordination(int dim, double kappa, double mu) {
  require_inputs(dim, kappa, mu);
  MaxwellPrediction p;
  p.dim = dim;
  p.kappa = kappa;
  p.mu = mu;
  const double c = kappa * mu;  // 0 at mu = 0, inf at mu = inf
  // S, eta and z - z_inf all vanish as mu -> inf, where 1 - lambda C_inf(lambda mu) (Eq. 6) and
  // 1 - (1 - S)/lambda subtract numbers close to 1 and lose every digit (S = -2e-16 instead of
  // 5e-20 at kappa mu = 4e9). Each is written here as a product without that cancellation.
  double z_above_inf = 0.0;  // z - z_inf
  if (dim == 3) {
    // x = (6 - z)/2 from Eq. 7; lambda = 1/x = 2/(6 - z), taken from x itself since 6 - z loses
    // digits at small x.
    const double x = maxwell_cubic_root(c);
    p.z = 6.0 - 2.0 * x;
    p.phi = volume_fraction_3d(p.z);
    p.lambda = x == 0.0 ? INFINITY : 1.0 / x;
    // Along the cubic x^3 = 3 c^2 (1 - x), so with r = x/c: 1 - x = x r^2 / 3 (exact, no
    // cancellation at x -> 1; 0 at c = inf), lambda C_inf(lambda mu) = 1/(x (1 + r^2)) = 1/(3 - 2x),
    // S = 1 - 1/(3 - 2x) = 2 (1 - x)/(3 - 2x) and eta = 1 - x (1 - S) = 3 (1 - x)/(3 - 2x).
    // At mu = 0 (x = 0) these are the limits S = 2/3, eta = 1 (THEORY.md).
    const double one_minus_x = x == 0.0 ? 1.0 : x * (x / c) * (x / c) / 3.0;
    p.sliding_fraction = 2.0 * one_minus_x / (3.0 - 2.0 * x);
    p.eta = 3.0 * one_minus_x / (3.0 - 2.0 * x);
    z_above_inf = 2.0 * one_minus_x;
  } else {
    // Eq. 8 with s = c / sqrt(1 + c^2); lambda = 1, so S = 1 - s and eta = S. 1 - s without
    // cancellation: 1/(q (q + c)) with q = sqrt(1 + c^2), or with t = 1/c for c > 1 (no overflow of
    // c^2): t^2 / (w (1 + w)), w = sqrt(1 + t^2); 0 at c = inf.
    p.z = critical_coordination(dim, kappa, mu);
    p.lambda = 1.0;
    double one_minus_s = 0.0;
    if (c <= 1.0) {
      const double q = std::sqrt(1.0 + c * c);
      one_minus_s = 1.0 / (q * (q + c));
    } else if (std::isfinite(c)) {
      const double t = 1.0 / c, w = std::sqrt(1.0 + t * t);
      one_minus_s = t * t / (w * (1.0 + w));
    }
    p.sliding_fraction = one_minus_s;
    p.eta = one_minus_s;
    z_above_inf = one_minus_s / (2.0 - one_minus_s);  // z - 3 = (1 - s)/(1 + s)
  }
  p.n_m = mobilised_contacts(p.sliding_fraction, p.z);
  p.isostatic_bound = isostatic_bound(dim, p.n_m);
  // z - (d + 1 + 2 n_m/d) from z - z_inf, which keeps its digits where z rounds to z_inf
  p.isostatic_margin = z_above_inf - 2.0 * p.n_m / dim;
  return p;
}

}  // namespace granjam::theory
