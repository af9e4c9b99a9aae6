#include "granjam/protocol/jamming_extrapolation.hpp"

#include <cmath>
#include <stdexcept>

namespace granjam {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2) throw std::invalid_argument("fit_line needs two or more points");
  const double n = static_cast<double>(x.size());
  double xbar = 0.0, ybar = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    xbar += x[k];
    ybar += y[k];
  }
  xbar /= n;
  ybar /= n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - xbar) * (x[k] - xbar);
    sxy += (x[k] - xbar) * (y[k] - ybar);
  }
  if (!(sxx > 0.0)) throw std::invalid_argument("fit_line needs two distinct abscissae");
  LineFit f;
  f.points = static_cast<int>(x.size());
  f.slope = sxy / sxx;
  f.intercept = ybar - f.slope * xbar;
  if (x.size() > 2) {
    double ssr = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double r = y[k] - (f.intercept + f.slope * x[k]);
      ssr += r * r;
    }
    const double s2 = ssr / (n - 2.0);
    f.intercept_error = std::sqrt(s2 * (1.0 / n + xbar * xbar / sxx));
  }
  return f;
}

JammingPoint extrapolate_jamming_point(const std::vector<double>& pressure, const std::vector<double>& z,
                                       const std::vector<double>& phi) {
  std::vector<double> x13, x23;
  for (double p : pressure) {
    x13.push_back(std::cbrt(p));
    x23.push_back(std::cbrt(p) * std::cbrt(p));
  }
  return {fit_line(x13, z), fit_line(x23, phi)};
}

}  // namespace granjam
