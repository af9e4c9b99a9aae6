// Empirical force distributions at mu = inf and the ratio distribution (paper Eqs. 1-3; THEORY.md).
#include "granjam/theory/force_distributions.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace granjam::theory {
namespace {

void require_dimension(int dim) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("theory: dim must be 2 or 3 (got " + std::to_string(dim) + ")");
}

void require_positive_finite(const char* what, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("theory: ") + what + " must be a finite number > 0");
}

bool in_angle_range(double theta) { return theta >= 0.0 && theta <= std::numbers::pi / 2.0; }

}  // namespace

double sin_arctan(double x) {
  if (std::isnan(x)) return x;
  // x / sqrt(1 + x^2), written as 1 / sqrt(1 + 1/x^2) above 1 so that x^2 never overflows.
  if (std::fabs(x) <= 1.0) return x / std::sqrt(1.0 + x * x);
  const double inv = 1.0 / x;
  return std::copysign(1.0 / std::sqrt(1.0 + inv * inv), x);
}

double density_of_states(int dim, double theta) {
  require_dimension(dim);
  if (!in_angle_range(theta)) return 0.0;
  // g(theta) = (d - 1) sin^(d-2)(theta) cos(theta)  (paper, after Eq. 2)
  const double c = std::cos(theta);
  return dim == 2 ? c : 2.0 * std::sin(theta) * c;
}

double angle_cumulative(int dim, double theta) {
  require_dimension(dim);
  if (!(theta > 0.0)) return 0.0;
  if (theta >= std::numbers::pi / 2.0) return 1.0;
  // P_<(theta) = sin^(d-1)(theta)  (Eq. 3)
  const double s = std::sin(theta);
  return dim == 2 ? s : s * s;
}

double joint_force_density_over_g(double a, double f) {
  require_positive_finite("a", a);
  if (!(f >= 0.0)) return 0.0;
  return a * std::exp(-std::sqrt(a) * f);  // Eq. 2 divided by g(theta)
}

double joint_force_density(int dim, double a, double f, double theta) {
  // P_inf(f, theta) = a g(theta) exp(-sqrt(a) f)  (Eq. 2)
  return density_of_states(dim, theta) * joint_force_density_over_g(a, f);
}

double mean_normal_force(int dim, double a) {
  require_dimension(dim);
  require_positive_finite("a", a);
  // <f_n> = integral a f^2 exp(-sqrt(a) f) df * integral g cos = (2/sqrt a) * {pi/4 (2D), 2/3 (3D)}
  const double angular = dim == 2 ? std::numbers::pi / 4.0 : 2.0 / 3.0;
  return 2.0 / std::sqrt(a) * angular;
}

double mean_tangential_force(int dim, double a) {
  require_dimension(dim);
  require_positive_finite("a", a);
  // <f_t> = (2/sqrt a) integral g sin = (2/sqrt a) * {1/2 (2D), 2/3 (3D)}
  const double angular = dim == 2 ? 0.5 : 2.0 / 3.0;
  return 2.0 / std::sqrt(a) * angular;
}

double ratio_density(int dim, double kappa, double u) {
  require_dimension(dim);
  require_positive_finite("kappa", kappa);
  if (!(u >= 0.0) || std::isinf(u)) return 0.0;
  // P_inf(u) = g(theta) dtheta/du at theta = arctan(kappa u):
  //   kappa (d-1) cos^3(theta) sin^(d-2)(theta),  cos(theta) = 1/sqrt(1 + kappa^2 u^2).
  const double ku = kappa * u;
  const double sin_t = sin_arctan(ku);
  // cos(arctan(x)) = 1/sqrt(1 + x^2), as 1/x * sin(arctan x) above 1 so that x^2 never overflows
  const double cos_t = ku <= 1.0 ? 1.0 / std::sqrt(1.0 + ku * ku) : sin_t / ku;
  const double cos3 = cos_t * cos_t * cos_t;
  return dim == 2 ? kappa * cos3 : 2.0 * kappa * cos3 * sin_t;
}

double ratio_cumulative(int dim, double kappa, double u) {
  require_dimension(dim);
  require_positive_finite("kappa", kappa);
  if (!(u > 0.0)) return 0.0;
  // integral_0^u P_inf = (kappa u / sqrt(1 + kappa^2 u^2))^(d-1) = P_<(arctan(kappa u))
  const double s = sin_arctan(kappa * u);
  return dim == 2 ? s : s * s;
}

double ratio_collapse_curve(int dim, double kappa, double lambda, double u) {
  if (!(lambda >= 1.0) || std::isinf(lambda))
    throw std::invalid_argument("theory: the collapse factor lambda must be finite and >= 1");
  return lambda * lambda * ratio_density(dim, kappa, lambda * u);
}

}  // namespace granjam::theory
