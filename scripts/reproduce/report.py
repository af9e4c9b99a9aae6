"""DIR/report.md of `granjam reproduce`: the recipe, the figures, and one table of the paper's values
beside the measured ones (with errors) and the theory's (docs/reproduce.md)."""
import json
import math
import os
import subprocess

import numpy as np

# The paper's numbers (THEORY.md, "Numbers the paper reports").
PAPER = {
    "kappa": {2: 3.80, 3: 3.43},
    "a": 0.8,
    "slope_small": {2: 0.0, 3: 1.0},
    "slope_large": -3.0,
    "stretched": {3: 1.65},
    "z0": {2: 4.0, 3: 6.0},
    "zinf": {2: 3.0, 3: 4.0},
    "alpha": {2: 1.0, 3: 2.0 / 3.0},
    "beta": {2: 2.0, 3: 2.0},
    "beta_simulation": {2: "1.86", 3: "close to 2"},
}


def mu_value(mu):
    return math.inf if mu in ("inf", math.inf) else float(mu)


def fmt(v, e=None, digits=3):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "not determined"
    if e is None or (isinstance(e, float) and math.isnan(e)):
        return f"{v:.{digits}f}"
    return f"{v:.{digits}f} ± {e:.{digits}f}"


def est(entry):
    """(value, error) of a summary.json estimate, None for null."""
    if entry is None:
        return None, None
    return entry.get("value"), entry.get("error")


def theory(granjam, dim, kappa, mu):
    out = subprocess.run([granjam, "theory", "--dim", str(dim), "--kappa", repr(kappa), "--mu",
                          "inf" if math.isinf(mu) else repr(mu), "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def jamming_points(summary):
    """z_c and phi_c (pack's extrapolation to p -> 0, from the packing files) per mu of one analysis:
    the group's mean and standard error over its packings (summary.json)."""
    points = {}
    for g in summary["groups"]:
        zc, pc = g.get("z_c") or {}, g.get("phi_c") or {}
        points[mu_value(g["mu"])] = {"z_c": (zc.get("value"), zc.get("error")),
                                     "phi_c": (pc.get("value"), pc.get("error")), "seeds": len(g["packings"])}
    return dict(sorted(points.items()))


def log_log_slope(x, y):
    """Least-squares slope of log y against log x, and its standard error (None below 3 points)."""
    lx, ly = np.log(x), np.log(y)
    A = np.vstack([lx, np.ones_like(lx)]).T
    coef, *_ = np.linalg.lstsq(A, ly, rcond=None)
    resid = ly - A @ coef
    dof = max(len(lx) - 2, 1)
    cov = np.linalg.inv(A.T @ A) * float(resid @ resid) / dof
    return float(coef[0]), (float(math.sqrt(cov[0, 0])) if len(lx) > 2 else None)


def power_law_exponent(x, y, yerr):
    """Slope of log y against log x with its standard error, and the x it used; needs 3 points with y
    above twice its error."""
    # A point counts only with an error (2 or more seeds) and a difference above twice that error.
    keep = [(a, b, c) for a, b, c in zip(x, y, yerr) if b is not None and c and b > 2 * c and b > 0]
    if len(keep) < 3:
        return None, None, f"{len(keep)} values of mu with z - z_limit above twice its error (3 needed)", []
    used = [k[0] for k in keep]
    slope, error = log_log_slope(used, [k[1] for k in keep])
    return slope, error, None, used


def theory_slope(granjam, dim, kappa, mus, end):
    """The theory's own log-log slope of |z(mu) - z(end)| over the same mu as a measured exponent: at
    finite mu it differs from the asymptotic 2/3 (1 in 2D) and 2 (in 3D 0.616 over mu = 0.001..0.1)."""
    if len(mus) < 2:
        return None
    z_end = theory(granjam, dim, kappa, end)["z"]
    return log_log_slope(mus, [abs(theory(granjam, dim, kappa, mu)["z"] - z_end) for mu in mus])[0]


def exponents(points, dim):
    """alpha from z0 - z_c(mu) at mu <= 0.1 and beta from z_c(mu) - z_inf at 1 <= mu < inf, with the
    measured end points z_c(0) and z_c(inf); each with the mu values it used."""
    out = {}
    # Only mu values whose z_c exists (a failed or undetermined extrapolation is left out).
    points = {mu: p for mu, p in points.items() if p["z_c"][0] is not None}
    z0 = points.get(0.0, {}).get("z_c", (None, None))
    zi = points.get(math.inf, {}).get("z_c", (None, None))
    if z0[0] is None:
        out["alpha"] = (None, None, "no mu = 0 packings", [])
    else:
        xs = [mu for mu in points if 0 < mu <= 0.1]
        out["alpha"] = power_law_exponent(xs, [z0[0] - points[m]["z_c"][0] for m in xs],
                                          [math.hypot(points[m]["z_c"][1], z0[1]) if points[m]["z_c"][1] and z0[1] else None
                                           for m in xs])
    if zi[0] is None:
        out["beta"] = (None, None, "no mu = inf packings", [])
    else:
        xs = [mu for mu in points if 1 <= mu < math.inf]
        b = power_law_exponent(xs, [points[m]["z_c"][0] - zi[0] for m in xs],
                               [math.hypot(points[m]["z_c"][1], zi[1]) if points[m]["z_c"][1] and zi[1] else None
                                for m in xs])
        out["beta"] = (-b[0] if b[0] is not None else None, b[1], b[2], b[3])
    return out


def recipe_lines(recipe, jobs, results):
    """The recipe as run: its table and how many packings are done."""
    lines = [f"Budget: {recipe['budget']}.", ""]
    lines += ["## Recipe", "", "| dim | N | protocol | mu | phi_i | seeds | pack options |", "|---|---|---|---|---|---|---|"]
    for s in recipe["series"]:
        target = "jamming ladder" if s["protocol"] == "jamming" else "pressure " + ", ".join(s["pressures"])
        lines.append(f"| {s['dim']} | {s['n']} | {target} | {', '.join(s['mus'])} | {', '.join(s['phis'])} | "
                     f"{len(s['seeds'])} ({s['seeds'][0]}..{s['seeds'][-1]}) | {' '.join(s['options']) or 'defaults'} |")
    if recipe.get("finite_size"):
        fs = recipe["finite_size"]
        lines.append(f"| {fs['dim']} | {', '.join(map(str, fs['ns']))} | jamming ladder (finite size) | "
                     f"{', '.join(fs['mus'])} | {fs['phi']} | {len(fs['seeds'])} | {' '.join(fs['options']) or 'defaults'} |")
    lines += ["", f"{len(results)} of {len(jobs)} packings done."]
    return lines


def campaign_lines(campaigns, series):
    lines = ["## Packings", "", "From the campaign directories of `granjam sweep` (their done units), "
             "grouped into series by dimension, protocol, N and phi_i:", ""]
    lines += [f"- `{c}`" for c in campaigns]
    lines += ["", "| series | packings |", "|---|---|"]
    lines += [f"| {name} | {len(files)} |" for name, files in sorted(series.items())]
    return lines


def write_report(path, title, source_lines, failures, analyses, figures, granjam, wall_seconds):
    lines = [f"# {title}", "", f"Wall time of this run: {wall_seconds / 60:.1f} min (packings made earlier and "
             "reused are not counted).", ""]
    lines += source_lines
    if failures:
        lines += ["", "Failures (packing logs are in packings/):", ""]
        lines += [f"- `{tag}`: {msg}" for tag, msg in sorted(failures.items())]
    lines.append("")

    lines += ["## Figures", ""]
    for f in figures:
        lines.append(f"![{os.path.basename(f)}]({os.path.relpath(f, os.path.dirname(path))})")
    if not figures:
        lines.append("No figures were made.")
    lines.append("")

    lines += ["## Paper against measurement", "",
              "Errors: jackknife over packings (2 or more; with 2 a rough estimate), else bootstrap over contacts; z_c and phi_c: standard "
              "error over seeds. Theory: extended Maxwell counting at the measured kappa_inf (docs/theory.md).", ""]
    lines += ["| quantity | dim | series | paper | measured | theory |", "|---|---|---|---|---|---|"]
    jamming_groups = [g for g in sorted(analyses) if "_phi" in g]
    for group in sorted(analyses):
        with open(os.path.join(analyses[group], "summary.json")) as f:
            summary = json.load(f)
        dim = summary["dim"]
        groups = {mu_value(g["mu"]): g for g in summary["groups"]}
        inf = groups.get(math.inf)
        if inf:
            f = inf["fits"]
            lines.append(f"| kappa_inf | {dim} | {group} | {PAPER['kappa'][dim]} | {fmt(*est(f['kappa']))} | |")
            lines.append(f"| P_inf(u) slope, small u | {dim} | {group} | {PAPER['slope_small'][dim]:g} | "
                         f"{fmt(*est(f['ratio_slope_small']), digits=2)} | {PAPER['slope_small'][dim]:g} |")
            lines.append(f"| P_inf(u) slope, large u | {dim} | {group} | {PAPER['slope_large']:g} | "
                         f"{fmt(*est(f['ratio_slope_large']), digits=2)} | -3 |")
            lines.append(f"| a (tail of P(f, theta)/g, f > 1) | {dim} | {group} | {PAPER['a']} | "
                         f"{fmt(*est(f['tail_a']))} (amplitude {fmt(*est(f['tail_amplitude']))}) | "
                         f"{'16/9 = 1.778 with mean normalisation' if dim == 3 else ''} |")
            lines.append(f"| KS distance of P_<(theta) from sin^(d-1) | {dim} | {group} | 0 | "
                         f"{fmt(*est(f['angle_ks_distance']))} | 0 |")
        zero = groups.get(0.0)
        if zero and dim == 3:
            lines.append(f"| stretched exponent of P_0(f_n) | 3 | {group} | {PAPER['stretched'][3]} | "
                         f"{fmt(*est(zero['fits']['stretched_exponent']), digits=2)} | |")
    lines.append("")

    for group in jamming_groups:
        with open(os.path.join(analyses[group], "summary.json")) as f:
            summary = json.load(f)
        dim = summary["dim"]
        kappa = summary["kappa_inf"]["value"]
        points = jamming_points(summary)
        lines += [f"### z_c(mu) and S(mu): {group} (kappa_inf = {kappa:.3f}, {summary['kappa_inf']['source']})", ""]
        eps_text = " / ".join(f"{t:g}" for t in summary["settings"]["sliding_tolerances"])
        lines += [f"S measured for eps_s = {eps_text}; n_m and the margin use the first.", ""]
        lines += ["| mu | seeds | z_c (p -> 0) | phi_c | z (lowest rung) | theory z | theory phi | S measured | "
                  "S theory | n_m | z - (d+1+2n_m/d) | theory margin |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for g in summary["groups"]:
            mu = mu_value(g["mu"])
            t = theory(granjam, dim, kappa, mu)
            p = points.get(mu, {"z_c": (None, None), "phi_c": (None, None), "seeds": 0})
            # S for every sliding tolerance eps_s: the choice moves S a lot (THEORY.md).
            tolerances = summary["settings"]["sliding_tolerances"]
            S_all = " / ".join(fmt(*est(g["fits"]["sliding_fraction"].get(f"{t:g}"))) for t in tolerances)
            tphi = t.get("phi")
            mu_text = "inf" if math.isinf(mu) else f"{mu:g}"
            lines.append(f"| {mu_text} | {p['seeds']} | {fmt(*p['z_c'])} | {fmt(*p['phi_c'], digits=4)} | "
                         f"{fmt(*est(g['z']))} | {t['z']:.3f} | {fmt(tphi, digits=4) if tphi is not None else '-'} | "
                         f"{S_all} | {t['sliding_fraction']:.3f} | {fmt(*est(g['n_m']))} | "
                         f"{fmt(*est(g['isostatic_margin']))} | {t['isostatic_margin']:.3f} |")
        ex = exponents(points, dim)
        lines.append("")
        for name, end, sign in (("alpha", 0.0, 1.0), ("beta", math.inf, -1.0)):
            v, e, why, used = ex[name]
            measured = fmt(v, e, digits=2) if v is not None else f"not determined: {why}"
            # Beside the asymptotic exponent, the theory's own slope over the mu the fit used.
            t_slope = theory_slope(granjam, dim, kappa, used, end)
            window = (f", {sign * t_slope:.3f} over the same mu ({', '.join(f'{m:g}' for m in used)})"
                      if t_slope is not None else "")
            lines.append(f"- {name}: theory {PAPER[name][dim]:.3g} (asymptotic){window}, measured {measured}"
                         + (f" (paper's simulations: beta {PAPER['beta_simulation'][dim]})" if name == "beta" else ""))
        lines.append("")

    fs_groups = sorted((g for g in analyses if g.startswith("finite_size_n")), key=lambda g: int(g.split("_n")[1]))
    if fs_groups:
        lines += ["### Finite size: z_c and phi_c against N", "", "| N | mu | seeds | z_c | phi_c |", "|---|---|---|---|---|"]
        for group in fs_groups:
            with open(os.path.join(analyses[group], "summary.json")) as f:
                fs_summary = json.load(f)
            for mu, p in jamming_points(fs_summary).items():
                lines.append(f"| {group.split('_n')[1]} | {'inf' if math.isinf(mu) else f'{mu:g}'} | {p['seeds']} | "
                             f"{fmt(*p['z_c'])} | {fmt(*p['phi_c'], digits=4)} |")
        lines.append("")

    lines += ["## Notes", "",
              "- THEORY.md: the theory's S(mu) -> 2/3 as mu -> 0 in 3D (the paper says 1), and the theory's z(mu) and "
              "S(mu) break generalised isostaticity in 2D at every mu and in 3D for 4 < z < 4.5; the margins above are "
              "findings, not pass/fail.",
              "- With sample-mean normalisation the 3D empirical law is self-consistent only for a = 16/9; the paper's "
              "a = 0.8 is a tail fit (docs/force-statistics.md, F12).", ""]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, path)
