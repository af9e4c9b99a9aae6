"""Figure 1 of the paper: the force-ratio distribution P_mu(u), u = |F_t| / F_n.

(a) log-log P_mu(u) of the 3D packings for several mu (markers with the analysis' error bars),
    with the theory P_inf(u) = kappa (d-1) / (1 + kappa^2 u^2)^(3/2) (kappa u / sqrt(1 + kappa^2 u^2))^(d-2)
    dashed (kappa = kappa_inf of the analysis, from `granjam theory --table u --mu inf`). Slopes +1 and
    -3 in 3D; the peak of a finite-mu curve at u = mu holds the sliding contacts.
    Inset (when a 2D analysis is given): the same for disks, where P_inf(u) is flat at small u.
(b) the collapse, Eq. (6) of the paper: P_mu(u) = lambda^2 P_inf(lambda u) apart from the peak, so
    P_mu(u) / lambda^2 against lambda u falls on P_inf for every finite mu, with
    lambda = (z0 - z_inf) / (z0 - z_mu) = 2 / (6 - z_mu) in 3D from each group's measured z (the
    summary's `lambda`).
Inputs: mu_*/force_ratio.csv (u, density, density_error) and summary.json (mu, lambda, kappa_inf).
mu = 0 groups are left out: there every u is 0.
"""

import math

import matplotlib.pyplot as plt
import numpy as np

import figcommon as fc

NAME = "fig1_force_ratio"


def _ratio_groups(analysis, ctx, where):
    """Groups with mu > 0 and some counted u (mu = 0 has u = 0 on every contact)."""
    out = []
    for g in analysis.groups:
        t = g.tables["force_ratio"]
        if g.mu == 0:
            ctx.note(NAME, f"{where}: group {g.name} left out (mu = 0: u = 0 on every contact)")
        elif np.nansum(t["count"]) <= 0:
            ctx.note(NAME, f"{where}: group {g.name} left out (no contact in the u histogram)")
        else:
            out.append(g)
    return out


def _plot_ratio(ax, groups, analysis, theory, collapse, ctx, where, small=False, head_room=5.0):
    lo, hi = analysis.ratio_range()
    table = theory.ratio_table(analysis.dim, analysis.kappa_inf, lo, hi)
    plotted = 0
    for k, g in enumerate(groups):
        t = g.tables["force_ratio"]
        x, y, e = t["u"], t["density"], t["density_error"]
        if collapse:
            if g.lam is None or not math.isfinite(g.lam) or g.lam <= 0:
                ctx.note(NAME, f"{where}: {g.name} left out of the collapse (lambda not determined)")
                continue
            if math.isinf(g.mu):
                continue  # the collapse is of finite mu onto P_inf
            x, y, e = g.lam * x, y / g.lam**2, e / g.lam**2
        label = g.label() if not collapse else rf"{g.label()}, $\lambda = {g.lam:.3g}$"
        color, marker = ctx.mu_style(g.mu)
        fc.positive_errorbar(ax, x, y, e, marker=marker, color=color,
                             markersize=3 if small else 4, markerfacecolor="none", elinewidth=0.7, label=label)
        plotted += 1
    kappa = analysis.kappa_inf
    ax.plot(table["u"], table["p_inf"], **fc.THEORY_STYLE, label=rf"$P_\infty(u)$, $\kappa_\infty = {kappa:.3g}$")
    ax.set_xscale("log")
    ax.set_yscale("log")
    # Show the measured range (and a decade of theory beyond it), not the empty bins.
    xs, ys = [], []
    for g in groups:
        if collapse and (g.lam is None or not math.isfinite(g.lam) or g.lam <= 0 or math.isinf(g.mu)):
            continue
        t = g.tables["force_ratio"]
        ok = (t["count"] > 0) & (t["density"] > 0)
        lam = g.lam if collapse else 1.0
        xs += list(lam * t["u"][ok])
        ys += list(t["density"][ok] / (lam**2 if collapse else 1.0))
    if xs:
        ax.set_xlim(min(xs) / 3, max(xs) * 3)
        # Room above the data for the legend (and, in panel (a), the 2D inset).
        ax.set_ylim(min(ys) / 5, max(ys) * head_room)
    return plotted


def make(ctx):
    a3 = ctx.analysis3d
    groups = _ratio_groups(a3, ctx, "3D")
    if not groups:
        raise fc.Skipped("no 3D group with mu > 0")
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(8.6, 3.7))
    have_2d = ctx.analysis2d is not None
    _plot_ratio(ax_a, groups, a3, ctx.theory, False, ctx, "3D", head_room=3e3 if have_2d else 30)
    ax_a.set_xlabel(r"$u = |F_t| / F_n$")
    ax_a.set_ylabel(r"$P_\mu(u)$")
    ax_a.set_title("(a) 3D", fontsize=9, loc="left")
    ax_a.legend(loc="upper left")

    if ctx.analysis2d is not None:
        g2 = _ratio_groups(ctx.analysis2d, ctx, "2D inset")
        if g2:
            # Upper right, above the large-u branch of the 3D data (the y range leaves room there).
            inset = ax_a.inset_axes([0.58, 0.62, 0.40, 0.36])
            _plot_ratio(inset, g2, ctx.analysis2d, ctx.theory, False, ctx, "2D inset", small=True, head_room=30)
            inset.tick_params(labelsize=6)
            inset.text(0.97, 0.95, rf"2D (same symbols), $\kappa_\infty = {ctx.analysis2d.kappa_inf:.3g}$",
                       transform=inset.transAxes, ha="right", va="top", fontsize=6)
            inset.set_xlabel(r"$u$", fontsize=7, labelpad=1)
            inset.set_ylabel(r"$P_\mu(u)$", fontsize=7, labelpad=1)
            missing = [g.label() for g in g2 if g.mu not in [h.mu for h in groups]]
            if missing:  # symbols that the main legend does not explain
                inset.legend([h for h, lab in zip(*inset.get_legend_handles_labels()) if lab in missing], missing,
                             fontsize=5, loc="lower left", handlelength=1.0, borderpad=0.2)
        else:
            ctx.note(NAME, "2D inset left out (no 2D group with mu > 0)")
    else:
        ctx.note(NAME, "2D inset left out (no --analysis2d)")

    finite = [g for g in groups if math.isfinite(g.mu)]
    if finite:
        n = _plot_ratio(ax_b, finite, a3, ctx.theory, True, ctx, "3D collapse", head_room=30)
        ax_b.legend(loc="upper right")
        if n == 0:
            ax_b.text(0.5, 0.5, "no group with a measured lambda", transform=ax_b.transAxes, ha="center")
    else:
        ctx.note(NAME, "panel (b) empty (no 3D group with 0 < mu < inf)")
        ax_b.text(0.5, 0.5, r"no group with $0 < \mu < \infty$", transform=ax_b.transAxes, ha="center")
        ax_b.set_xscale("log")
        ax_b.set_yscale("log")
    ax_b.set_xlabel(r"$\lambda u$")
    ax_b.set_ylabel(r"$P_\mu(u) / \lambda^2$")
    ax_b.set_title(r"(b) 3D collapse, $\lambda = 2/(6 - z_\mu)$ (measured $z_\mu$)", fontsize=9, loc="left")
    fig.tight_layout()
    return fc.save_figure(fig, ctx.outdir, NAME, ctx.options.dpi)


if __name__ == "__main__":
    # This figure alone: the arguments of make_figures.py, with --only fig1.
    import sys

    import make_figures

    sys.exit(make_figures.main(sys.argv[1:] + ["--only", "fig1"]))
