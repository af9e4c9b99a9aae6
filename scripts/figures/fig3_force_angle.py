"""Figure 3 of the paper: the radial force distribution at fixed angle, and the force distributions.

(a) log-linear P_inf(f, theta) / g(theta) against f = sqrt(f_t^2 + f_n^2) for each theta bin
    (theta = arctan(f_t / f_n), g(theta) = (d-1) sin^(d-2)(theta) cos(theta)) of the 3D mu = inf
    packings. The paper's point: the curves collapse onto one pure exponential a exp(-sqrt(a) f)
    for f > 1, i.e. P_inf(f, theta) = a g(theta) exp(-sqrt(a) f) factorises (Eq. 2). Dashed: that law
    with the a fitted by the analysis (`tail_a`; the paper's fit gave 0.8). Error bars are Poisson,
    density / sqrt(count), since force_angle.csv carries the counts and no error column.
(b) log-linear P_inf(f_t), P_inf(f_n) (mu = inf) and P_0(f_n) (mu = 0, frictionless), with the
    analysis' error bars; the caption of the paper notes the stretched-exponential tail of P_0(f_n)
    (exponent 1.65 there); the fitted exponent of the analysis is quoted in the legend.
Forces are normalised by each packing's own means (f_n = F_n / <F_n>, f_t = |F_t| / <|F_t|>).
Inputs: mu_inf/force_angle.csv, mu_inf/normal_force.csv, mu_inf/tangential_force.csv,
mu_0/normal_force.csv, summary.json (fits.tail_a, fits.stretched_exponent).
"""

import math

import matplotlib.pyplot as plt
import numpy as np

import figcommon as fc

NAME = "fig3_force_angle"


def _panel_a(ax, g, ctx):
    t = g.tables["force_angle"]
    edges = sorted({(lo, hi) for lo, hi in zip(t["theta_lo"], t["theta_hi"])})
    for k, (lo, hi) in enumerate(edges):
        sel = (t["theta_lo"] == lo) & (t["count"] > 0) & (t["density_over_g"] > 0)
        y = t["density_over_g"][sel]
        err = t["density_over_g_error"][sel]
        label = rf"${math.degrees(lo):.0f}^\circ \leq \theta < {math.degrees(hi):.0f}^\circ$"
        fc.positive_errorbar(ax, t["f"][sel], y, err, marker=fc.DATA_MARKERS[k % 9], color=fc.DATA_COLORS[k % 9],
                             markerfacecolor="none", elinewidth=0.6, markersize=3.5, label=label)
    a, a_err = g.fit("tail_a")
    if a is not None and np.any(np.isfinite(t["formula"])):
        first = t["theta_lo"] == edges[0][0]  # the formula does not depend on theta
        err_text = f" \\pm {a_err:.2g}" if a_err is not None else ""
        ax.plot(t["f"][first], t["formula"][first], **fc.THEORY_STYLE,
                label=rf"$a\,e^{{-\sqrt{{a}} f}}$, $a = {a:.3g}{err_text}$ (tail fit)")
    else:
        ctx.note(NAME, "panel (a): no fitted a, the law a exp(-sqrt(a) f) left out")
    ax.set_yscale("log")
    f_used = t["f"][t["count"] > 0]
    ax.set_xlim(0, float(np.max(f_used)) * 1.05 if f_used.size else None)
    pos = t["density_over_g"][(t["count"] > 0) & (t["density_over_g"] > 0)]
    if pos.size:
        ax.set_ylim(pos.min() / 3, pos.max() * 3)
    ax.set_xlabel(r"$f = \sqrt{f_t^2 + f_n^2}$")
    ax.set_ylabel(r"$P_\infty(f, \theta) / g(\theta)$")
    ax.set_title(r"(a) 3D, $\mu = \infty$", fontsize=9, loc="left")
    ax.legend(loc="upper right", fontsize=6.5)


def _panel_b(ax, inf, zero, ctx):
    curves = []
    if inf is not None:
        curves.append((inf.tables["tangential_force"], "f_t", r"$P_\infty(f_t)$", 0))
        curves.append((inf.tables["normal_force"], "f_n", r"$P_\infty(f_n)$", 1))
    else:
        ctx.note(NAME, "panel (b): no mu = inf group, P_inf(f_t) and P_inf(f_n) left out")
    if zero is not None:
        beta, beta_err = zero.fit("stretched_exponent")
        extra = ""
        if beta is not None:
            extra = rf", tail $\sim e^{{-c f_n^{{\beta}}}}$, $\beta = {beta:.2f}$"
            extra += rf"$\pm {beta_err:.2f}$" if beta_err is not None else ""
        curves.append((zero.tables["normal_force"], "f_n", r"$P_0(f_n)$" + extra, 2))
        c, _ = zero.fit("stretched_c")
        amplitude, _ = zero.fit("stretched_amplitude")
        if beta is not None and c is not None and amplitude is not None:
            # The fitted tail A exp(-c f_n^beta) over the fit range f_n > tail_min (F13).
            f = np.linspace(ctx.analysis3d.summary["settings"]["tail_min"], 6.0, 100)
            ax.plot(f, amplitude * np.exp(-c * f ** beta), **{**fc.THEORY_STYLE, "color": fc.DATA_COLORS[2]})
    else:
        ctx.note(NAME, "panel (b): no mu = 0 group, P_0(f_n) left out")
    xmax, ys = 0.0, []
    for t, x, label, k in curves:
        ok = (t["count"] > 0) & (t["density"] > 0)
        if not np.any(ok):
            ctx.note(NAME, f"panel (b): {label} has no counts")
            continue
        fc.positive_errorbar(ax, t[x], t["density"], t["density_error"], marker=fc.DATA_MARKERS[k],
                             color=fc.DATA_COLORS[k], markerfacecolor="none", elinewidth=0.6, markersize=3.5,
                             label=label)
        xmax = max(xmax, float(np.max(t[x][ok])))
        ys += list(t["density"][ok])
    ax.set_yscale("log")
    if ys:
        ax.set_xlim(0, xmax * 1.05)
        ax.set_ylim(min(ys) / 3, max(ys) * 3)
    ax.set_xlabel(r"$f_t = |F_t| / \langle |F_t| \rangle$,  $f_n = F_n / \langle F_n \rangle$")
    ax.set_ylabel("probability density")
    ax.set_title("(b) 3D", fontsize=9, loc="left")
    ax.legend(loc="lower left", fontsize=6.5)


def make(ctx):
    a3 = ctx.analysis3d
    inf, zero = a3.group(math.inf), a3.group(0.0)
    if inf is None and zero is None:
        raise fc.Skipped("no 3D mu = inf or mu = 0 group")
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(8.6, 3.6))
    if inf is not None:
        _panel_a(ax_a, inf, ctx)
    else:
        ctx.note(NAME, "panel (a) empty (no 3D mu = inf group)")
        ax_a.text(0.5, 0.5, r"no $\mu = \infty$ group", transform=ax_a.transAxes, ha="center")
    _panel_b(ax_b, inf, zero, ctx)
    fig.tight_layout()
    return fc.save_figure(fig, ctx.outdir, NAME, ctx.options.dpi)


if __name__ == "__main__":
    # This figure alone: the arguments of make_figures.py, with --only fig3.
    import sys

    import make_figures

    sys.exit(make_figures.main(sys.argv[1:] + ["--only", "fig3"]))
