#!/usr/bin/env python3
"""Table of docs/models.md: the damping alpha of the Tsuji law that gives a restitution e with and
without the no-attraction clamp, and the e obtained under the clamp with the tensile-tail alpha.
Integrates x'' = -x^(3/2) - alpha x^(1/4) x' (clamped: min(0, .)) with RK4. Pure Python, ~1 min.
Usage: /usr/bin/python3 docs/scripts/restitution_clamp_table.py"""


def restitution(alpha, clamp, h=1e-3):
    x, v = 0.0, 1.0

    def acc(x, v):
        xp = max(x, 0.0)
        a = -xp ** 1.5 - alpha * xp ** 0.25 * v
        return min(a, 0.0) if clamp else a

    for _ in range(200000):
        k1x, k1v = v, acc(x, v)
        k2x = v + 0.5 * h * k1v
        k2v = acc(x + 0.5 * h * k1x, k2x)
        k3x = v + 0.5 * h * k2v
        k3v = acc(x + 0.5 * h * k2x, k3x)
        k4x = v + h * k3v
        k4v = acc(x + h * k3x, k4x)
        xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        if vn < 0 and xn <= 0:
            return -vn
        if clamp and vn < 0 and acc(xn, vn) >= 0:
            return -vn
        x, v = xn, vn
    return 0.0  # overdamped: never separates


def damping_for(e, clamp):
    lo, hi = 0.0, 4.0
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if restitution(mid, clamp) > e:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


print("| e | alpha, clamped (granjam) | alpha, tensile tail kept | e under the clamp with the tensile-tail alpha |")
print("|---|---|---|---|")
for e in (0.2, 0.5, 0.8, 0.98):
    ac, au = damping_for(e, True), damping_for(e, False)
    eu = restitution(au, True)
    print(f"| {e:.2f} | {ac:.4f} | {au:.4f} | {eu:.3f} ({100 * (eu / e - 1):+.0f} %) |")
