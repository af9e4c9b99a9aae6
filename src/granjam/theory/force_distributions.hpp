// The paper's empirical force distributions at infinite friction and the ratio distribution that
// follows from them (Wang, Song, Briscoe, Wang & Makse; equations restated and checked in
// ../shared/THEORY.md; docs/theory.md). Pure functions of doubles, d = dim in {2, 3}; each throws
// std::invalid_argument for another dim or a parameter out of its range (a <= 0, kappa <= 0),
// never for a point outside a density's support (the density is 0 there).
//
// Variables: normalised forces f_n = F_n/<F_n>, f_t = |F_t|/<F_t>; polar coordinates
// f = sqrt(f_t^2 + f_n^2), theta = arctan(f_t/f_n) in [0, pi/2]; force ratio u = |F_t|/F_n >= 0,
// so tan(theta) = kappa u with kappa = <F_n>/<F_t>.
#pragma once

namespace granjam::theory {

/// sin(arctan(x)) = x / sqrt(1 + x^2) for x in [0, inf], without overflow (1 at x = inf). With
/// x = kappa mu it is sin of the Coulomb cone's angle in the (f_t, f_n) plane.
double sin_arctan(double x);

/// Density of states g(theta) = (d - 1) sin(theta)^(d-2) cos(theta) on [0, pi/2] (the paper's
/// text after Eq. 2); 0 outside. Normalised: integral over [0, pi/2] is 1.
double density_of_states(int dim, double theta);

/// Cumulative distribution of theta, P_<(theta) = sin(theta)^(d-1) (Eq. 3), g = dP_</dtheta;
/// 0 below theta = 0, 1 above pi/2.
double angle_cumulative(int dim, double theta);

/// Joint density at mu = inf, P_inf(f, theta) = a g(theta) exp(-sqrt(a) f) (Eq. 2), with the area
/// element f df dtheta; normalised for every a > 0. 0 for f < 0 or theta outside [0, pi/2].
double joint_force_density(int dim, double a, double f, double theta);

/// The theta-independent part of Eq. 2, P_inf(f, theta) / g(theta) = a exp(-sqrt(a) f) (the
/// collapse of the paper's Fig. 3a); 0 for f < 0.
double joint_force_density_over_g(double a, double f);

/// Means of f_n = f cos(theta) and f_t = f sin(theta) under Eq. 2:
///   <f_n> = (2/sqrt a) integral g cos = 4/(3 sqrt a) (3D), pi/(2 sqrt a) (2D);
///   <f_t> = (2/sqrt a) integral g sin = 4/(3 sqrt a) (3D), 1/sqrt a (2D)
/// (the radial integral is integral_0^inf a f^2 exp(-sqrt(a) f) df = 2/sqrt a). They are 1 only
/// for a = 16/9 in 3D; in 2D their ratio is pi/2 for every a (THEORY.md).
double mean_normal_force(int dim, double a);
double mean_tangential_force(int dim, double a);

/// Ratio distribution at mu = inf from Eqs. 1 and 2 (the paper's Fig. 1 caption):
///   P_inf(u) = kappa (d-1) / (1 + kappa^2 u^2)^(3/2) * (kappa u / sqrt(1 + kappa^2 u^2))^(d-2),
/// independent of a, normalised on [0, inf); 0 for u < 0 and at u = inf.
double ratio_density(int dim, double kappa, double u);

/// Its cumulative, integral_0^u P_inf(u') du' = (kappa u / sqrt(1 + kappa^2 u^2))^(d-1)
/// = P_<(arctan(kappa u)); 0 for u <= 0, 1 at u = inf.
double ratio_cumulative(int dim, double kappa, double u);

/// The scaling collapse of P_mu(u) (Eq. 6 and the text before it): lambda^2 P_inf(lambda u),
/// lambda >= 1 finite (1 in 2D, 2/(6 - z_mu) in 3D; see maxwell_counting.hpp). Its integral over
/// [0, mu] is lambda * ratio_cumulative(dim, kappa, lambda mu) = 1 - S(mu).
double ratio_collapse_curve(int dim, double kappa, double lambda, double u);

}  // namespace granjam::theory
