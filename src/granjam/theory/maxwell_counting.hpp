// The coordination number of a jammed frictional packing from the extended Maxwell counting of the
// paper (Eqs. 4-8; the algebra restated and checked in ../shared/THEORY.md; docs/theory.md), and
// what follows from it: the collapse factor lambda, the sliding fraction S(mu), the weight eta(mu),
// the mobilised contacts n_m and the margin of generalised isostaticity, and phi(z) in 3D.
//
// kappa is kappa_inf = <F_n>/<F_t> measured at mu = inf (not each packing's own kappa); mu lies in
// [0, inf] with both ends exact (mu = +infinity as a double). Pure functions; each throws
// std::invalid_argument for dim not in {2, 3}, kappa not finite and > 0, or mu < 0 or NaN.
#pragma once

#include <optional>

namespace granjam::theory {

/// The paper's kappa_inf (Fig. 1 caption): 3.80 in 2D, 3.43 in 3D.
inline constexpr double kPaperKappa2D = 3.80;
inline constexpr double kPaperKappa3D = 3.43;
double paper_kappa(int dim);

/// Isostatic end points of the counting (Eq. 4): z0 = 2d at mu = 0, z_inf = d + 1 at mu = inf.
double frictionless_coordination(int dim);
double infinite_friction_coordination(int dim);

/// 3D: the root x = (6 - z)/2 in [0, 1] of the cubic (Eq. 7)
///   x^3 / (kappa mu)^2 + 3 x - 3 = 0,
/// as a function of kappa_mu = kappa * mu in [0, inf]: 0 at kappa_mu = 0, 1 at inf, in between the
/// one real root by the hyperbolic (trigonometric) form of Cardano's formula,
///   x = 2 c sinh( asinh(3 / (2 c)) / 3 ),  c = kappa mu,
/// which has no cancellation for tiny or huge c, polished by one Newton step (relative error
/// about 1e-16 for every c from the smallest subnormal to DBL_MAX).
double maxwell_cubic_root(double kappa_mu);

/// z_c(mu): 2D closed form (Eq. 8) z = (4 + 2 s)/(1 + s), s = kappa mu / sqrt(1 + kappa^2 mu^2);
/// 3D z = 6 - 2 x with x from maxwell_cubic_root. Decreases from 2d (mu = 0) to d + 1 (mu = inf).
double critical_coordination(int dim, double kappa, double mu);

/// Collapse factor lambda = (z0 - z_inf)/(z0 - z) in 3D = 2/(6 - z) (inf at z = 6), 1 in 2D (the
/// paper's text before Eq. 4).
double collapse_factor(int dim, double z);

/// Sliding fraction (Eq. 6) for a finite collapse factor lambda >= 1:
///   S = 1 - integral_0^mu lambda^2 P_inf(lambda u) du = 1 - lambda (kappa lambda mu / sqrt(1 + kappa^2 lambda^2 mu^2))^(d-1).
double sliding_fraction(int dim, double kappa, double mu, double lambda);

/// The counting weight eta = 1 - (1 - S)/lambda (the paper's choice before Eq. 7); 1 at lambda = inf.
double counting_weight(double sliding_fraction, double lambda);

/// Floppy modes per grain of the extended counting (Eq. 5) at a trial z, with lambda, S and eta
/// computed from z and mu (not from the cubic):
///   F/N = z d/2 - d(d+1)/2 + [d(d-1)/2 - z(d-1)/2] eta(mu; z).
/// Zero at z = critical_coordination. Needs z < 2d in 3D (finite lambda).
double counting_residual(int dim, double kappa, double mu, double z);

/// Mobilised (sliding) contacts per grain n_m = S z / 2, and the margin of generalised isostaticity
/// z - (d + 1 + 2 n_m / d) (Shundyak, van Hecke & van Saarloos 2007); THEORY.md: the theory breaks
/// the bound in 2D at every 0 < mu < inf and in 3D for 4 < z < 4.5.
double mobilised_contacts(double sliding_fraction, double z);
double isostatic_bound(int dim, double n_m);

/// 3D volume fraction from z (Song, Wang & Makse 2008): phi = z / (z + 2 sqrt 3). 2D has no such
/// relation.
double volume_fraction_3d(double z);

/// Everything the theory predicts at one (d, kappa, mu).
struct MaxwellPrediction {
  int dim = 3;
  double kappa = 0.0;
  double mu = 0.0;
  double z = 0.0;               ///< z_c(mu)
  std::optional<double> phi;    ///< 3D only (Song, Wang & Makse); nullopt in 2D
  double lambda = 1.0;          ///< collapse factor; inf in 3D at mu = 0
  double sliding_fraction = 0;  ///< S(mu), Eq. 6; at mu = 0 its limit (2/3 in 3D, 1 in 2D)
  double eta = 0.0;             ///< 1 - (1 - S)/lambda
  double n_m = 0.0;             ///< S z / 2
  double isostatic_bound = 0;   ///< d + 1 + 2 n_m / d
  double isostatic_margin = 0;  ///< z - isostatic_bound
};

MaxwellPrediction predict_coordination(int dim, double kappa, double mu);

}  // namespace granjam::theory
