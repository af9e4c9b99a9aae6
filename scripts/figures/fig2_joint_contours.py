"""Figure 2 of the paper: contour plots of the joint distribution P_mu(f_t, f_n).

The paper shows P_inf(f_t, f_n) from the simulations (2D and 3D), the empirical formula
P_inf(f, theta) = a g(theta) exp(-sqrt(a) f), g = (d-1) sin^(d-2)(theta) cos(theta), f = sqrt(f_t^2 + f_n^2),
theta = arctan(f_t / f_n), and P_0.3(f_t, f_n). Here every panel holds one group's measured contours
(solid, coloured by level) and, on the same levels, the formula with that group's fitted a (the
analysis' `tail_a`, the tail fit of P(f, theta)/g) dashed. Rows: 3D, and 2D when given; columns:
mu = inf and mu = 0.3 (or --contour-mu, or the frictional groups present).
Forces are normalised by each packing's own means: f_n = F_n / <F_n>, f_t = |F_t| / <|F_t|>.
Inputs: mu_*/joint_force.csv (2D histogram, f_t bins outer, f_n inner; density per df_t df_n, and
the formula at the bin centres) and summary.json (mu, fits.tail_a).
Bins are merged K x K (--joint-rebin K; densities averaged, which keeps the normalisation; by default
the smallest K up to 6 whose occupied merged bins hold a median of at least 10 contacts), and only
levels that at least 3 contacts per merged bin can resolve are drawn.
"""

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.lines import Line2D

import figcommon as fc

NAME = "fig2_joint_contours"
MIN_COUNT_PER_BIN = 3.0
AUTO_MEDIAN_COUNT = 10.0
AUTO_MAX_REBIN = 6


def _grid(table, argument, path):
    """The histogram as arrays [f_t index, f_n index] plus bin edges."""
    ft_lo, fn_lo = np.unique(table["f_t_lo"]), np.unique(table["f_n_lo"])
    nt, nn = ft_lo.size, fn_lo.size
    if nt * nn != table.size:
        raise fc.InputError(argument, f"'{path}' is not a full f_t x f_n grid ({table.size} rows, {nt} x {nn} bins)")
    order = np.lexsort((table["f_n_lo"], table["f_t_lo"]))
    t = table[order]
    shape = (nt, nn)
    ft_edges = np.append(ft_lo, np.max(t["f_t_hi"]))
    fn_edges = np.append(fn_lo, np.max(t["f_n_hi"]))
    return (t["count"].reshape(shape), t["density"].reshape(shape), t["formula"].reshape(shape), ft_edges, fn_edges)


def _rebin(a, k):
    nt, nn = (a.shape[0] // k) * k, (a.shape[1] // k) * k
    return a[:nt, :nn].reshape(nt // k, k, nn // k, k).mean(axis=(1, 3))


def _choose_groups(analysis, ctx, where):
    wanted = ctx.options.contour_mu
    if wanted:
        out = []
        for mu in wanted:
            g = analysis.group(mu)
            if g is None:
                ctx.note(NAME, f"{where}: no group at mu = {mu:g} (--contour-mu)")
            else:
                out.append(g)
        return out
    frictional = [g for g in analysis.groups if g.mu > 0]
    preferred = [g for g in (analysis.group(math.inf), analysis.group(0.3)) if g is not None]
    if preferred:
        missing = [m for m, g in ((r"mu = inf", analysis.group(math.inf)), ("mu = 0.3", analysis.group(0.3))) if g is None]
        for m in missing:
            ctx.note(NAME, f"{where}: no {m} group")
        return preferred
    if frictional:
        ctx.note(NAME, f"{where}: no mu = inf or 0.3 group; showing the frictional groups present")
    return frictional[::-1][:3]


def _prepare(g, analysis, ctx, where, rebin):
    """Merged grid, levels floor and maximum of one group; None (with a note) when nothing to contour."""
    path = f"{g.directory}/joint_force.csv"
    count, density, formula, ft_edges, fn_edges = _grid(g.tables["joint_force"], analysis.argument, path)
    total = np.nansum(count)
    if total <= 0:
        ctx.note(NAME, f"{where}: {g.name} has an empty joint histogram")
        return None
    if rebin == "auto":
        k = 1
        while k < AUTO_MAX_REBIN:
            merged = _rebin(count, k) * k * k
            if np.median(merged[merged > 0]) >= AUTO_MEDIAN_COUNT:
                break
            k += 1
    else:
        k = int(rebin)
    c, d, f = _rebin(count, k), _rebin(density, k), _rebin(formula, k)
    ft_edges, fn_edges = ft_edges[::k][: c.shape[0] + 1], fn_edges[::k][: c.shape[1] + 1]
    # c is the mean fine count of a merged bin, so d / c = 1 / (N A_fine) and one contact in a merged
    # bin (area k^2 A_fine) has density (d / c) / k^2.
    nz = (c > 0) & (d > 0)
    one = float(np.median(d[nz] / c[nz])) / k**2
    lo, hi = MIN_COUNT_PER_BIN * one, float(np.nanmax(d))
    if not hi > lo:
        ctx.note(NAME, f"{where}: {g.name}: too few contacts for contours")
        return None
    return dict(group=g, where=where, analysis=analysis, total=total, c=c, d=d, f=f, k=k,
                ft_edges=ft_edges, fn_edges=fn_edges, lo=lo, hi=hi)


def _draw(ax, p, norm, cmap, ctx):
    g, c, d, f = p["group"], p["c"], p["d"], p["f"]
    ft_edges, fn_edges = p["ft_edges"], p["fn_edges"]
    ft = 0.5 * (ft_edges[1:] + ft_edges[:-1])
    fn = 0.5 * (fn_edges[1:] + fn_edges[:-1])
    # Levels: the half decades 10^(k/2) from the resolvable floor up to the maximum (the same grid in
    # every panel, so one colour is one level everywhere).
    levels = 10.0 ** np.arange(math.ceil(2 * math.log10(p["lo"])) / 2, math.log10(p["hi"]), 0.5)
    if levels.size < 2:
        levels = np.geomspace(p["lo"], p["hi"], 4)[:-1]
    # contour() wants z[y, x]: f_n on the vertical axis, f_t on the horizontal one.
    ax.contour(ft, fn, np.where(d > 0, d, np.nan).T, levels=levels, cmap=cmap, norm=norm, linewidths=1.0)
    a, _ = g.fit("tail_a")
    formula_drawn = a is not None and np.any(np.isfinite(f))
    if formula_drawn:
        ax.contour(ft, fn, f.T, levels=levels, cmap=cmap, norm=norm, linewidths=0.9, linestyles="--")
    else:
        ctx.note(NAME, f"{p['where']}: {g.name}: no fitted a, formula contours left out")
    # Show the region the data reach (the formula's contours go on beyond it).
    used_t = np.nonzero(c.sum(axis=1) > 0)[0]
    used_n = np.nonzero(c.sum(axis=0) > 0)[0]
    reach = max(ft_edges[min(len(ft_edges) - 1, used_t[-1] + 1)], fn_edges[min(len(fn_edges) - 1, used_n[-1] + 1)])
    lim = min(max(ft_edges[-1], fn_edges[-1]), max(2.0, 0.8 * reach))
    ax.set_xlim(0, lim)
    ax.set_ylim(0, lim)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$f_t = |F_t| / \langle |F_t| \rangle$")
    ax.set_ylabel(r"$f_n = F_n / \langle F_n \rangle$")
    ax.set_title(f"{p['analysis'].dim}D, {g.label()}", fontsize=9, loc="left")
    width = ft_edges[1] - ft_edges[0]
    handles = [Line2D([], [], color="k", linewidth=1.0,
                      label=f"simulation ({int(p['total'])} contacts, bins {width:.2g})")]
    if formula_drawn:
        handles.append(Line2D([], [], color="k", linestyle="--", linewidth=0.9,
                              label=rf"$a\,g(\theta)\,e^{{-\sqrt{{a}} f}}$, $a = {a:.3g}$"))
    ax.legend(handles=handles, loc="upper right", frameon=True, framealpha=0.85, edgecolor="none")


def make(ctx):
    rows = [("3D", ctx.analysis3d)]
    if ctx.analysis2d is not None:
        rows.append(("2D", ctx.analysis2d))
    else:
        ctx.note(NAME, "2D row left out (no --analysis2d)")
    grid = []
    for where, a in rows:
        panels = [_prepare(g, a, ctx, where, ctx.options.joint_rebin) for g in _choose_groups(a, ctx, where)]
        panels = [p for p in panels if p is not None]
        if panels:
            grid.append(panels)
    if not grid:
        raise fc.Skipped("no group with mu > 0 and enough contacts to contour (at mu = 0 every f_t is 0)")
    lo = min(p["lo"] for row in grid for p in row)
    hi = max(p["hi"] for row in grid for p in row)
    norm = LogNorm(vmin=10 ** (math.ceil(2 * math.log10(lo)) / 2), vmax=hi)
    cmap = plt.get_cmap("viridis")
    ncol = max(len(row) for row in grid)
    fig, axes = plt.subplots(len(grid), ncol, figsize=(3.4 * ncol + 1.0, 3.3 * len(grid)), squeeze=False)
    for r, row in enumerate(grid):
        for c in range(ncol):
            if c < len(row):
                _draw(axes[r][c], row[c], norm, cmap, ctx)
            else:
                axes[r][c].set_visible(False)
    fig.tight_layout()
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, ax=axes.ravel().tolist(), shrink=0.85, pad=0.02)
    cb.set_label(r"contour level of $P_\mu(f_t, f_n)$ (half decades)")
    return fc.save_figure(fig, ctx.outdir, NAME, ctx.options.dpi)


if __name__ == "__main__":
    # This figure alone: the arguments of make_figures.py, with --only fig2.
    import sys

    import make_figures

    sys.exit(make_figures.main(sys.argv[1:] + ["--only", "fig2"]))
