// Periodic orthorhombic box that deforms affinely with a per-axis strain rate.
//
// Velocities in granjam are peculiar velocities c = v - edot (x) (relative to the affine flow
// v_aff(x) = edot . x, edot diagonal). For a pair separated by the minimum-image vector
// r_ij = x_j - x_i + k L, the relative velocity of the centres is
//   v_j(image) - v_i = c_j - c_i + edot . r_ij,
// which contains the image velocity edot . (k L) of a contact across the boundary without a
// special case (docs/models.md, "Periodic deforming box").
#pragma once

#include <cmath>

#include "granjam/geometry/vec.hpp"

namespace granjam {

template <int D>
class PeriodicBox {
 public:
  PeriodicBox() = default;
  explicit PeriodicBox(const Vec<D>& lengths) : lengths_(lengths) {}

  const Vec<D>& lengths() const { return lengths_; }
  const Vec<D>& strain_rate() const { return strain_rate_; }
  void set_strain_rate(const Vec<D>& edot) { strain_rate_ = edot; }
  void set_isotropic_strain_rate(double edot) {
    for (int k = 0; k < D; ++k) strain_rate_[k] = edot;
  }

  /// Volume (area in 2D).
  double volume() const {
    double v = 1.0;
    for (int k = 0; k < D; ++k) v *= lengths_[k];
    return v;
  }
  double min_length() const {
    double m = lengths_[0];
    for (int k = 1; k < D; ++k) m = std::fmin(m, lengths_[k]);
    return m;
  }

  /// Minimum-image form of a separation vector dx = x_j - x_i (|dx_k| <= L_k / 2), for the
  /// separations of wrapped positions (|dx_k| < 1.5 L_k; positions live in [0, L)).
  Vec<D> minimum_image(Vec<D> dx) const {
    for (int k = 0; k < D; ++k) {
      const double l = lengths_[k];
      if (dx[k] > 0.5 * l)
        dx[k] -= l;
      else if (dx[k] < -0.5 * l)
        dx[k] += l;
    }
    return dx;
  }

  /// Velocity of the affine flow across a separation r: edot . r (the image velocity).
  Vec<D> affine_velocity(const Vec<D>& r) const { return hadamard(strain_rate_, r); }

  /// Maps a position into [0, L_k) on every axis.
  Vec<D> wrap(Vec<D> x) const {
    for (int k = 0; k < D; ++k) {
      x[k] -= lengths_[k] * std::floor(x[k] / lengths_[k]);
      if (x[k] >= lengths_[k]) x[k] = 0.0;  // floor rounding at the upper edge
    }
    return x;
  }

  /// wrap() for a position that is at most one length outside [0, L_k) (a grain after one
  /// step's drift): one conditional add or subtract instead of a division, with the same result;
  /// anything else (farther, or a rounding at the edge) goes through wrap().
  Vec<D> wrap_after_step(const Vec<D>& x) const {
    Vec<D> y;
    bool inside = true;
    for (int k = 0; k < D; ++k) {
      const double l = lengths_[k];
      y[k] = x[k] + (x[k] < 0.0 ? l : 0.0) - (x[k] >= l ? l : 0.0);
      inside = inside & (y[k] >= 0.0) & (y[k] < l);
    }
    return inside ? y : wrap(x);
  }

  /// Factor by which each length changes over dt: L(t + dt) = L(t) exp(edot dt).
  Vec<D> deformation_factors(double dt) const {
    Vec<D> f;
    for (int k = 0; k < D; ++k) f[k] = std::exp(strain_rate_[k] * dt);
    return f;
  }
  void scale_lengths(const Vec<D>& factors) { lengths_ = hadamard(lengths_, factors); }

 private:
  Vec<D> lengths_{};
  Vec<D> strain_rate_{};
};

}  // namespace granjam
