// Map between the coefficient of restitution e and the dimensionless normal damping coefficient
// alpha of the Tsuji et al. (1992) viscous law used by granjam:
//   F_n = (4/3) E* sqrt(R*) delta^(3/2) + alpha sqrt(m* k_n) d(delta)/dt,
//   k_n = (4/3) E* sqrt(R* delta)                    (secant Hertz stiffness F_H / delta),
// with the total clamped at zero (no attraction). With x = delta/delta0, tau = t v0/delta0 and
// delta0 = (m* v0^2 / ((4/3) E* sqrt R*))^(2/5), a collision becomes
//   x'' = min(0, -x^(3/2) - alpha x^(1/4) x'),  x(0) = 0, x'(0) = 1,
// so e = -x' at the end of the force depends on alpha alone (no velocity dependence).
// The closed forms found in the literature assume a tensile tail and miss under the clamp;
// granjam integrates this ODE (RK4) and inverts e(alpha) by bisection (docs/models.md).
#pragma once

namespace granjam {

/// e for a given alpha >= 0, from the clamped dimensionless collision above.
double restitution_from_damping(double alpha);

/// alpha >= 0 such that restitution_from_damping(alpha) == e (to 1e-10 in e); e in (0, 1].
double damping_from_restitution(double e);

}  // namespace granjam
