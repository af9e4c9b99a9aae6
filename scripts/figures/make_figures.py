#!/usr/bin/python3
"""Figures 1-4 of the paper (force-distribution-to-coordination-number.tex) from `granjam analyze` output.

    /usr/bin/python3 scripts/figures/make_figures.py --analysis3d DIR [--analysis2d DIR]
        [--phi-series DIR:LABEL ...] --out FIGDIR [--granjam PATH] [--only fig1,fig3]

Writes FIGDIR/fig1_force_ratio.{png,pdf}, fig2_joint_contours, fig3_force_angle, fig4_coordination:
every figure the data allow; it prints what it left out and why. Missing or malformed inputs: one
line on stderr naming the argument, exit 2. docs/figures.md describes each figure.
"""

import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import figcommon as fc  # noqa: E402
import fig1_force_ratio  # noqa: E402
import fig2_joint_contours  # noqa: E402
import fig3_force_angle  # noqa: E402
import fig4_coordination  # noqa: E402

FIGURES = {
    "fig1": fig1_force_ratio,
    "fig2": fig2_joint_contours,
    "fig3": fig3_force_angle,
    "fig4": fig4_coordination,
}
PROG = "make_figures.py"


class OneLineParser(argparse.ArgumentParser):
    """argparse with a one-line error message (and exit 2, as argparse does)."""

    def error(self, message):
        sys.stderr.write(f"{PROG}: {message}\n")
        sys.exit(2)


def parse_args(argv):
    p = OneLineParser(prog=PROG, description=__doc__.split("\n\n")[0],
                      formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--analysis3d", required=True, metavar="DIR", help="output directory of granjam analyze on 3D packings")
    p.add_argument("--analysis2d", metavar="DIR", help="the same for 2D packings (inset of Fig. 1, row of Fig. 2)")
    p.add_argument("--phi-series", nargs="+", action="extend", default=[], metavar="DIR:LABEL",
                   help="analysis directories for Fig. 4, one per initial volume fraction phi_i (LABEL)")
    p.add_argument("--out", required=True, metavar="FIGDIR", help="directory for the PNG and PDF files (created)")
    p.add_argument("--granjam", metavar="PATH", default=fc.default_granjam(),
                   help="granjam binary for the theory curves (default: build/granjam of this checkout, else PATH)")
    p.add_argument("--only", metavar="LIST", help="comma-separated subset of fig1,fig2,fig3,fig4")
    p.add_argument("--contour-mu", metavar="LIST", help="mu values of the Fig. 2 panels (default: inf and 0.3)")
    p.add_argument("--joint-rebin", default="auto", metavar="K",
                   help="merge K x K bins of P(f_t, f_n) for the contours (default auto: the smallest K <= 6 "
                        "giving a median of 10 contacts per occupied bin)")
    p.add_argument("--inset-reference", choices=["theory", "measured"], default="theory",
                   help="z^0, z^inf of the Fig. 4 inset data: the theory's 2d, d+1 or the series' mu = 0, inf groups")
    p.add_argument("--dpi", type=int, default=200, help="PNG resolution (default 200)")
    return p.parse_args(argv)


def check_options(o):
    if o.only:
        names = [s.strip() for s in o.only.split(",") if s.strip()]
        bad = [n for n in names if n not in FIGURES]
        if not names or bad:
            raise fc.InputError("--only", f"expected names from {', '.join(FIGURES)} (got {o.only!r})")
        o.only = names
    else:
        o.only = list(FIGURES)
    if o.contour_mu:
        mus = []
        for s in o.contour_mu.split(","):
            try:
                mu = math.inf if s.strip() == "inf" else float(s)
            except ValueError:
                raise fc.InputError("--contour-mu", f"'{s}' is not a number or inf") from None
            if not mu > 0:
                raise fc.InputError("--contour-mu", f"mu must be > 0 (got {s}); at mu = 0 every f_t is 0")
            mus.append(mu)
        o.contour_mu = mus
    if o.joint_rebin != "auto":
        try:
            k = int(o.joint_rebin)
        except ValueError:
            k = 0
        if not 1 <= k <= 20:
            raise fc.InputError("--joint-rebin", f"must be auto or an integer from 1 to 20 (got {o.joint_rebin!r})")
        o.joint_rebin = k
    if not 20 <= o.dpi <= 2000:
        raise fc.InputError("--dpi", f"must be between 20 and 2000 (got {o.dpi})")
    if not (os.path.isfile(o.granjam) and os.access(o.granjam, os.X_OK)):
        raise fc.InputError("--granjam", f"'{o.granjam}' is not an executable file")
    if os.path.exists(o.out) and not os.path.isdir(o.out):
        raise fc.InputError("--out", f"'{o.out}' exists and is not a directory")


def load(o):
    a3 = fc.Analysis(o.analysis3d, "--analysis3d", expect_dim=3)
    a2 = fc.Analysis(o.analysis2d, "--analysis2d", expect_dim=2) if o.analysis2d else None
    series = []
    for spec in o.phi_series:
        directory, sep, label = spec.rpartition(":")
        if not sep or not directory or not label:
            raise fc.InputError("--phi-series", f"'{spec}' is not DIR:LABEL")
        series.append((fc.Analysis(directory, "--phi-series", expect_dim=None), label))
    return a3, a2, series


def main(argv=None):
    o = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        check_options(o)
        a3, a2, series = load(o)
        theory = fc.Theory(o.granjam)
        theory.end_points(3, a3.kappa_inf)  # a bad --granjam fails here, before anything is written
        try:
            os.makedirs(o.out, exist_ok=True)
        except OSError as e:
            raise fc.InputError("--out", f"cannot create '{o.out}' ({e.strerror})") from None
        if not os.access(o.out, os.W_OK):
            raise fc.InputError("--out", f"'{o.out}' is not writable")
        fc.apply_style()
        ctx = fc.Context(a3, a2, series, theory, o.out, o)
        made, skipped = [], []
        for name in o.only:
            try:
                made += FIGURES[name].make(ctx)
            except fc.Skipped as e:
                skipped.append(f"skipped: {FIGURES[name].NAME} ({e})")
    except fc.InputError as e:
        sys.stderr.write(f"{PROG}: {e.line()}\n")
        return 2
    for path in made:
        print(f"wrote {path}")
    for line in skipped:
        print(line)
    for line in ctx.notes:  # parts of figures left out, and choices worth knowing
        print(f"note: {line}")
    print(f"{len(made) // 2} figure(s) in {o.out}; kappa_inf = {a3.kappa_inf:.4g} ({a3.kappa_source}) in 3D"
          + (f", {a2.kappa_inf:.4g} ({a2.kappa_source}) in 2D" if a2 else ""))
    return 0 if made else 1


if __name__ == "__main__":
    sys.exit(main())
