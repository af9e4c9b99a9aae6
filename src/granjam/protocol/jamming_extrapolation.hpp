// The jamming point from a ladder of static packings at increasing pressure: for Hertz
// contacts z - z_c ~ p^(1/3) and phi - phi_c ~ p^(2/3) (docs/protocol.md, "Jamming point"), so
// z_c and phi_c are the intercepts of straight-line least-squares fits in x = p^(1/3) and
// x = p^(2/3), with the standard errors of the intercepts.
#pragma once

#include <vector>

namespace granjam {

struct LineFit {
  double intercept = 0.0;
  double slope = 0.0;
  double intercept_error = 0.0;  ///< standard error; 0 for two points (no residual left)
  int points = 0;
};

/// Ordinary least squares y = a + b x with the standard error of a,
/// se(a) = sqrt(s^2 (1/n + xbar^2 / Sxx)), s^2 = sum r^2 / (n - 2). Needs two distinct x.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

struct JammingPoint {
  LineFit z;    ///< z(p) = z_c + a p^(1/3)
  LineFit phi;  ///< phi(p) = phi_c + b p^(2/3)
};

/// Fits z(p) and phi(p) of the ladder (at least two distinct pressures).
JammingPoint extrapolate_jamming_point(const std::vector<double>& pressure, const std::vector<double>& z,
                                       const std::vector<double>& phi);

}  // namespace granjam
