// Small fixed-size vectors for the engine: Vec<D> for positions, velocities and forces,
// Angular<D> for spins and torques (a scalar about the plane normal in 2D, a 3-vector in 3D).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace granjam {

template <int D>
struct Vec {
  static_assert(D == 2 || D == 3, "granjam supports D = 2 and D = 3");
  std::array<double, D> c{};

  constexpr double& operator[](std::size_t k) { return c[k]; }
  constexpr double operator[](std::size_t k) const { return c[k]; }

  constexpr Vec& operator+=(const Vec& o) {
    for (int k = 0; k < D; ++k) c[k] += o.c[k];
    return *this;
  }
  constexpr Vec& operator-=(const Vec& o) {
    for (int k = 0; k < D; ++k) c[k] -= o.c[k];
    return *this;
  }
  constexpr Vec& operator*=(double s) {
    for (int k = 0; k < D; ++k) c[k] *= s;
    return *this;
  }
  friend constexpr Vec operator+(Vec a, const Vec& b) { return a += b; }
  friend constexpr Vec operator-(Vec a, const Vec& b) { return a -= b; }
  friend constexpr Vec operator-(Vec a) { return a *= -1.0; }
  friend constexpr Vec operator*(Vec a, double s) { return a *= s; }
  friend constexpr Vec operator*(double s, Vec a) { return a *= s; }
  friend constexpr bool operator==(const Vec&, const Vec&) = default;
};

template <int D>
constexpr double dot(const Vec<D>& a, const Vec<D>& b) {
  double s = 0.0;
  for (int k = 0; k < D; ++k) s += a[k] * b[k];
  return s;
}

template <int D>
inline double norm(const Vec<D>& a) {
  return std::sqrt(dot(a, a));
}

/// Component-wise product (used for per-axis box lengths and strain rates).
template <int D>
constexpr Vec<D> hadamard(const Vec<D>& a, const Vec<D>& b) {
  Vec<D> r;
  for (int k = 0; k < D; ++k) r[k] = a[k] * b[k];
  return r;
}

/// Angular quantities: in 2D only the component normal to the plane exists.
template <int D>
struct AngularType;
template <>
struct AngularType<2> {
  using type = double;
};
template <>
struct AngularType<3> {
  using type = Vec<3>;
};
template <int D>
using Angular = typename AngularType<D>::type;

/// w x r for an angular quantity w and a vector r (2D: w is along e_z).
inline Vec<2> cross(double w, const Vec<2>& r) { return Vec<2>{{-w * r[1], w * r[0]}}; }
inline Vec<3> cross(const Vec<3>& w, const Vec<3>& r) {
  return Vec<3>{{w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2], w[0] * r[1] - w[1] * r[0]}};
}
/// a x b of two vectors as an angular quantity (2D: its z component).
inline double cross(const Vec<2>& a, const Vec<2>& b) { return a[0] * b[1] - a[1] * b[0]; }

inline double angular_dot(double a, double b) { return a * b; }
inline double angular_dot(const Vec<3>& a, const Vec<3>& b) { return dot(a, b); }

}  // namespace granjam
