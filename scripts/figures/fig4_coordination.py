"""Figure 4 of the paper: the coordination number z^mu against mu.

Main panel: z^mu (backbone, rattlers removed; each group's mean over its packings with the analysis'
error) against mu on a log axis, one series per analysis directory (the paper: one per initial volume
fraction phi_i; --phi-series DIR:LABEL), mu = 0 and mu = inf drawn at the two ends of the axis.
Dashed: the theory, z_c(mu) from the extended Maxwell counting (the cubic Eq. 7 in 3D,
x^3 / (kappa mu)^2 + 3 x - 3 = 0 with x = (6 - z)/2), from `granjam theory --table mu` with the
kappa_inf of the analysis' summary (the paper draws it solid red; here every theory curve is dashed).
Inset: log-log z^0 - z^mu at small mu and z^mu - z^inf at large mu (the paper plots half of each), with
the theory's curves (dashed and dash-dot, as in the paper) and its power laws mu^alpha and mu^-beta
(dotted; the exponents are measured on the granjam table's end points: 2/3 and 2 in 3D). The data
use z^0 = 2d and z^inf = d + 1 of the theory, or with --inset-reference measured the series' own
mu = 0 and mu = inf groups.
Inputs: summary.json of each directory (groups[].mu, z, kappa_inf, settings.rattler_min_contacts).
"""

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import FixedLocator, NullFormatter

import figcommon as fc

NAME = "fig4_coordination"


def _range(series):
    mus = [g.mu for a, _ in series for g in a.groups if 0 < g.mu < math.inf]
    lo, hi = (min(mus), max(mus)) if mus else (1e-2, 1e2)
    xlo = min(10.0 ** (math.floor(math.log10(lo)) - 1), 1e-3)
    xhi = max(10.0 ** (math.ceil(math.log10(hi)) + 1), 1e3)
    return xlo, xhi


def _rule_text(analysis):
    m = analysis.settings.get("rattler_min_contacts", "default")
    if m == "default":
        return r"rattlers: $< d+1$ contacts at $\mu = 0$, $< 2$ otherwise"
    return f"rattlers: < {m} contacts"


def _log_ticks(ax, xlo, xhi, x_zero, x_inf):
    decades = [10.0**k for k in range(round(math.log10(xlo)), round(math.log10(xhi)) + 1)]
    ticks = [x_zero] + decades + [x_inf]
    labels = ["0"] + [rf"$10^{{{round(math.log10(d))}}}$" for d in decades] + [r"$\infty$"]
    ax.set_xticks(ticks)
    ax.set_xticklabels(labels)
    minor = [m * d for d in decades[:-1] for m in range(2, 10)]
    ax.xaxis.set_minor_locator(FixedLocator(minor))
    ax.xaxis.set_minor_formatter(NullFormatter())


def _references(analysis, z0_theory, zinf_theory, mode, ctx, label):
    if mode != "measured":
        return z0_theory, zinf_theory
    g0, ginf = analysis.group(0.0), analysis.group(math.inf)
    # The same quantity as the plotted points (z_c where the packings give one, else z): a
    # reference of the other kind would subtract a finite-pressure z from a z_c.
    z0 = g0.z_plot if g0 is not None and g0.z_plot is not None else None
    zinf = ginf.z_plot if ginf is not None and ginf.z_plot is not None else None
    if z0 is None:
        ctx.note(NAME, f"inset: series {label} has no mu = 0 group; z^0 = {z0_theory:g} of the theory used")
    if zinf is None:
        ctx.note(NAME, f"inset: series {label} has no mu = inf group; z^inf = {zinf_theory:g} of the theory used")
    return (z0 if z0 is not None else z0_theory), (zinf if zinf is not None else zinf_theory)


def make(ctx):
    if ctx.phi_series:
        series = ctx.phi_series
        # A legend title unless the labels say what they are (e.g. "phi_i = 0.55").
        legend_title = None if any("phi" in lab for _, lab in series) else r"$\phi_i$"
    else:
        series = [(ctx.analysis3d, "this analysis (no --phi-series)")]
        legend_title = None
        ctx.note(NAME, "no --phi-series: one series, the --analysis3d directory")
    dims = {a.dim for a, _ in series}
    if len(dims) != 1:
        raise fc.InputError("--phi-series", "the series mix 2D and 3D analyses")
    dim = dims.pop()
    # kappa_inf of the theory: from --analysis3d's summary when it is of the same dimension.
    ref = ctx.analysis3d if ctx.analysis3d.dim == dim else series[0][0]
    kappa = ref.kappa_inf
    others = [f"{lab}: {a.kappa_inf:.4g}" for a, lab in series if abs(a.kappa_inf - kappa) > 0.01 * kappa]
    if others:
        ctx.note(NAME, f"theory drawn with kappa_inf = {kappa:.4g} ({ref.directory}); other series measured "
                       + ", ".join(others))
    xlo, xhi = _range(series)
    table = ctx.theory.mu_table(dim, kappa, xlo, xhi)
    z0_th, zinf_th = ctx.theory.end_points(dim, kappa)
    x_zero, x_inf = xlo / 10**0.6, xhi * 10**0.6

    fig, ax = plt.subplots(figsize=(6.0, 4.4))
    ax.set_xscale("log")
    # The theory's z_c(mu) (solid red in the paper, dashed here like every theory curve).
    ax.plot(table["mu"], table["z"], **fc.THEORY_STYLE,
            label=rf"theory, Eq. ({7 if dim == 3 else 8}), $\kappa_\infty = {kappa:.3g}$")
    for x, z in ((x_zero, z0_th), (x_inf, zinf_th)):
        ax.plot([x / 1.8, x * 1.8], [z, z], **fc.THEORY_STYLE)
    for x in (xlo, xhi):
        ax.axvline(x, color="0.75", linestyle=":", linewidth=0.8)
    zs = [z0_th, zinf_th]
    for k, (a, label) in enumerate(series):
        pts = [(x_zero if g.mu == 0 else x_inf if math.isinf(g.mu) else g.mu, g.z_plot, g.z_plot_error or 0.0)
               for g in a.groups if g.z_plot is not None]
        dropped = [g.name for g in a.groups if g.z_plot is None]
        if dropped:
            ctx.note(NAME, f"series {label}: z not determined in {', '.join(dropped)}")
        if not pts:
            continue
        x, z, e = map(np.array, zip(*pts))
        ax.errorbar(x, z, yerr=e, linestyle="none", marker=fc.DATA_MARKERS[k % 9], color=fc.DATA_COLORS[k % 9],
                    markerfacecolor="none", elinewidth=0.8, label=label)
        zs += list(z + e) + list(z - e)
    ax.set_xlim(xlo / 10, xhi * 10)
    span = max(zs) - min(zs)
    # Room above the curve at large mu for the inset.
    ax.set_ylim(min(zs) - 0.06 * span, max(zs) + 0.06 * span)
    _log_ticks(ax, xlo, xhi, x_zero, x_inf)
    ax.set_xlabel(r"friction coefficient $\mu$")
    ax.set_ylabel(r"coordination number at jamming $z_c^\mu$ ($p \to 0$)" if ref.zc_available
                  else r"coordination number $z^\mu$")
    ax.set_title(rf"{dim}D; {_rule_text(ref)}; $\kappa_\infty$ {ref.kappa_source}", fontsize=8, loc="left")
    ax.legend(loc="lower left", title=legend_title, title_fontsize=7.5)
    _inset(ax, ctx, series, table, dim, kappa, z0_th, zinf_th, xlo, xhi)
    fig.tight_layout()
    return fc.save_figure(fig, ctx.outdir, NAME, ctx.options.dpi)


def _inset(ax, ctx, series, table, dim, kappa, z0_th, zinf_th, xlo, xhi):
    """log-log z^0 - z^mu and z^mu - z^inf: the approach to the two ends."""
    ins = ax.inset_axes([0.50, 0.45, 0.48, 0.47])
    mu = table["mu"]
    low, high = z0_th - table["z"], table["z"] - zinf_th
    mid = int(np.argmin(np.abs(low - high)))  # where the two curves cross, z = (z0 + z_inf)/2
    ins.plot(mu, low, color=fc.THEORY_COLOR, linestyle="--", linewidth=1.0, label=r"theory $z^0 - z^\mu$")
    ins.plot(mu, high, color=fc.THEORY_COLOR, linestyle="-.", linewidth=1.0, label=r"theory $z^\mu - z^\infty$")
    # The theory's power laws: exponents and prefactors from a granjam table reaching mu = 1e-8 and
    # 1e5, far into both asymptotic regimes (beyond 1e5, z - z_inf drowns in the rounding of z),
    # drawn over the plotted range.
    far = ctx.theory.mu_table(dim, kappa, 1e-8, 1e5, 131)
    fm, flow, fhigh = far["mu"], z0_th - far["z"], far["z"] - zinf_th
    alpha = math.log(flow[1] / flow[0]) / math.log(fm[1] / fm[0])
    beta = -math.log(fhigh[-1] / fhigh[-2]) / math.log(fm[-1] / fm[-2])
    left, right = mu[: mid + 1], mu[mid:]
    ins.plot(left, flow[0] * (left / fm[0]) ** alpha, color="0.35", linestyle=":", linewidth=1.1,
             label=rf"$\propto \mu^{{{alpha:.3g}}}$")
    ins.plot(right, fhigh[-1] * (right / fm[-1]) ** (-beta), color="0.35", linestyle=(0, (1, 3)), linewidth=1.1,
             label=rf"$\propto \mu^{{-{beta:.3g}}}$")
    ys = list(low[: mid + 1]) + list(high[mid:])
    for k, (a, label) in enumerate(series):
        z0, zinf = _references(a, z0_th, zinf_th, ctx.options.inset_reference, ctx, label)
        color, marker = fc.DATA_COLORS[k % 9], fc.DATA_MARKERS[k % 9]
        for g in a.groups:
            if not (0 < g.mu < math.inf) or g.z_plot is None:
                continue
            # Both distances for every finite mu: z^0 - z filled, z - z^inf open.
            for y, filled, what in ((z0 - g.z_plot, True, "z^0 - z"), (g.z_plot - zinf, False, "z - z^inf")):
                if not y > 0:
                    ctx.note(NAME, f"inset: series {label}, {g.name}: {what} = {y:.3g} <= 0, left out of the log plot")
                    continue
                e = g.z_plot_error or 0.0
                ins.errorbar([g.mu], [y], yerr=[[min(e, 0.999 * y)], [e]], linestyle="none", marker=marker,
                             color=color, markersize=3, markerfacecolor=color if filled else "none", elinewidth=0.6)
                ys.append(y)
    ins.set_xscale("log")
    ins.set_yscale("log")
    ins.set_xlim(xlo, xhi)
    pos = [y for y in ys if y > 0]
    ins.set_ylim(max(min(pos), 1e-4 * max(pos)) / 2, max(pos) * 3)
    ins.tick_params(labelsize=6)
    ins.set_xlabel(r"$\mu$", fontsize=7, labelpad=1)
    ref_text = "the series' mu = 0, inf groups" if ctx.options.inset_reference == "measured" else f"theory ({z0_th:g}, {zinf_th:g})"
    ins.set_ylabel(r"$z^0 - z^\mu$ (filled), $z^\mu - z^\infty$ (open)", fontsize=5.5, labelpad=1)
    ins.set_title(rf"data: $z^0$, $z^\infty$ of the {ref_text}", fontsize=6, pad=2)
    ins.legend(fontsize=5.5, loc="lower center", handlelength=2.2, ncol=2, columnspacing=1.0)


if __name__ == "__main__":
    # This figure alone: the arguments of make_figures.py, with --only fig4.
    import sys

    import make_figures

    sys.exit(make_figures.main(sys.argv[1:] + ["--only", "fig4"]))
