"""Shared helpers of the figure scripts (scripts/figures, docs/figures.md).

Reads what `granjam analyze PACK.h5... --out DIR` wrote (DIR/summary.json and the per-mu CSV tables
DIR/mu_<mu>/*.csv), takes the paper's theory curves from the Python module granjam when it can be
imported (granjam.theory on arrays; docs/python.md) or else from `granjam theory`, sets the common style and
saves every figure as PNG and PDF atomically (a temporary name in the same directory, then
os.replace, so a reader never sees half a file).

Runs under /usr/bin/python3 with Debian's numpy, matplotlib (Agg backend) and nothing else; the
module is optional (GRANJAM_FIGURES_CLI=1 uses `granjam theory` even where it is built).
"""

import json
import math
import os
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

# The theory curves are red and dashed in every figure, as in the paper.
THEORY_COLOR = "#d62728"
THEORY_STYLE = dict(color=THEORY_COLOR, linestyle="--", linewidth=1.3)
# Data colours and markers: tab10 without its red (kept for the theory).
DATA_COLORS = ["#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"]
DATA_MARKERS = ["o", "s", "^", "D", "v", "<", ">", "p", "h"]

# The tables of one group, with the columns each figure needs (the analysis writes more).
TABLE_COLUMNS = {
    "force_ratio": ["u_lo", "u_hi", "u", "count", "density", "density_error", "p_inf", "collapse"],
    "normal_force": ["f_n_lo", "f_n_hi", "f_n", "count", "density", "density_error"],
    "tangential_force": ["f_t_lo", "f_t_hi", "f_t", "count", "density", "density_error"],
    "joint_force": ["f_t_lo", "f_t_hi", "f_n_lo", "f_n_hi", "count", "density", "formula"],
    "force_angle": ["theta_lo", "theta_hi", "f_lo", "f_hi", "f", "count", "density_over_g", "density_over_g_error",
                    "formula"],
    "angle_cumulative": ["theta", "measured", "sin_power"],
}


class InputError(Exception):
    """A missing or malformed input; `argument` names the command-line argument it came from."""

    def __init__(self, argument, message):
        super().__init__(message)
        self.argument = argument
        self.message = message

    def line(self):
        return f"{self.argument}: {self.message}"


def apply_style():
    """Common look: small serif-free fonts, inward ticks on all sides (as in PRL figures)."""
    plt.rcParams.update(
        {
            "font.size": 9,
            "axes.labelsize": 10,
            "legend.fontsize": 7.5,
            "legend.frameon": False,
            "xtick.direction": "in",
            "ytick.direction": "in",
            "xtick.top": True,
            "ytick.right": True,
            "lines.markersize": 4,
            "errorbar.capsize": 0,
            "savefig.bbox": "tight",
            "pdf.fonttype": 42,
        }
    )


def mu_text(mu):
    """mu as mathtext for labels: 0.3, \\infty."""
    if math.isinf(mu):
        return r"\infty"
    return f"{mu:g}"


def mu_label(mu):
    return rf"$\mu = {mu_text(mu)}$"


def parse_mu(value, where, argument):
    """The summary's mu: a number >= 0 or the string "inf"."""
    if value == "inf":
        return math.inf
    if isinstance(value, (int, float)) and not isinstance(value, bool) and value >= 0 and not math.isnan(value):
        return float(value)
    raise InputError(argument, f"{where}: mu must be a number >= 0 or \"inf\" (got {value!r})")


def number(value):
    """A summary number, or None where the analysis wrote null (not determined)."""
    if value is None or isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    if value == "inf":
        return math.inf
    return None


def estimate(obj, key):
    """(value, error) of an estimate {value, error}; either may be None."""
    e = obj.get(key) if isinstance(obj, dict) else None
    if not isinstance(e, dict):
        return None, None
    return number(e.get("value")), number(e.get("error"))


def read_table(path, columns, argument):
    """A CSV table of granjam analyze as a structured array of floats: a header line, then rows of
    numbers ('nan' and 'inf' allowed, as numpy.genfromtxt reads them). Strict: a row of the wrong
    length or a field that is not a number is an error (genfromtxt would turn it into nan)."""
    if not os.path.isfile(path):
        raise InputError(argument, f"'{path}' is missing (summary.json lists its group)")
    try:
        with open(path, encoding="utf-8") as f:
            lines = [line.rstrip("\r\n") for line in f]
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(argument, f"cannot read '{path}' ({e})") from None
    if not lines:
        raise InputError(argument, f"'{path}' is empty")
    header = [h.strip() for h in lines[0].split(",")]
    missing = [c for c in columns if c not in header]
    if missing:
        raise InputError(argument, f"'{path}' lacks the column(s) {', '.join(missing)}")
    rows = []
    for k, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        fields = line.split(",")
        if len(fields) != len(header):
            raise InputError(argument, f"'{path}' line {k}: {len(fields)} fields, the header has {len(header)}")
        try:
            rows.append([float(x) for x in fields])
        except ValueError:
            raise InputError(argument, f"'{path}' line {k}: not a number in '{line[:60]}'") from None
    if not rows:
        raise InputError(argument, f"'{path}' has no data rows")
    values = np.array(rows, dtype=float)
    data = np.empty(len(rows), dtype=[(h, float) for h in header])
    for j, h in enumerate(header):
        data[h] = values[:, j]
    return data


class Group:
    """One mu group of an analysis: the summary's entry and its tables."""

    def __init__(self, entry, root, argument, index):
        where = f"summary.json groups[{index}]"
        if not isinstance(entry, dict):
            raise InputError(argument, f"{where} is not an object")
        for key in ("name", "mu", "directory", "fits"):
            if key not in entry:
                raise InputError(argument, f"{where} has no '{key}'")
        self.entry = entry
        self.name = str(entry["name"])
        self.mu = parse_mu(entry["mu"], where, argument)
        self.directory = os.path.join(root, str(entry["directory"]))
        if not os.path.isdir(self.directory):
            raise InputError(argument, f"group directory '{self.directory}' does not exist")
        self.fits = entry["fits"] if isinstance(entry["fits"], dict) else {}
        self.z, self.z_error = estimate(entry, "z")
        self.phi, self.phi_error = estimate(entry, "phi")
        self.lam = number(entry.get("lambda"))
        self.theory = entry.get("theory") if isinstance(entry.get("theory"), dict) else {}
        self.tables = {name: read_table(os.path.join(self.directory, name + ".csv"), cols, argument)
                       for name, cols in TABLE_COLUMNS.items()}

    def fit(self, key):
        return estimate(self.fits, key)

    def label(self):
        return mu_label(self.mu)


class Analysis:
    """An analysis directory: summary.json plus its groups, in increasing mu (inf last)."""

    def __init__(self, directory, argument, expect_dim=None):
        self.directory = directory
        self.argument = argument
        if not os.path.isdir(directory):
            raise InputError(argument, f"'{directory}' is not a directory")
        path = os.path.join(directory, "summary.json")
        if not os.path.isfile(path):
            raise InputError(argument, f"'{directory}' has no summary.json (run granjam analyze ... --out {directory})")
        try:
            with open(path, encoding="utf-8") as f:
                self.summary = json.load(f)
        except (OSError, ValueError, UnicodeDecodeError) as e:
            raise InputError(argument, f"'{path}' is not valid JSON ({e})") from None
        s = self.summary
        if not isinstance(s, dict):
            raise InputError(argument, f"'{path}' is not a JSON object")
        self.dim = s.get("dim")
        if self.dim not in (2, 3):
            raise InputError(argument, f"'{path}': dim must be 2 or 3 (got {self.dim!r})")
        if expect_dim is not None and self.dim != expect_dim:
            raise InputError(argument, f"'{directory}' is a {self.dim}D analysis, {expect_dim}D expected")
        kappa = s.get("kappa_inf")
        self.kappa_inf = number(kappa.get("value")) if isinstance(kappa, dict) else None
        if self.kappa_inf is None or not (0 < self.kappa_inf < math.inf):
            raise InputError(argument, f"'{path}': kappa_inf.value must be a finite number > 0")
        self.kappa_source = str(kappa.get("source", "?"))
        groups = s.get("groups")
        if not isinstance(groups, list) or not groups:
            raise InputError(argument, f"'{path}': groups must be a non-empty list")
        self.settings = s.get("settings") if isinstance(s.get("settings"), dict) else {}
        self.groups = sorted((Group(g, directory, argument, k) for k, g in enumerate(groups)), key=lambda g: g.mu)
        # The coordination number to plot against mu: the jamming point z_c (pack --jamming's
        # extrapolation to p -> 0) when every group has it, else z of the packings as they are.
        self.zc_available = all(estimate(g.entry, "z_c")[0] is not None for g in self.groups)
        for g in self.groups:
            g.z_plot, g.z_plot_error = estimate(g.entry, "z_c") if self.zc_available else (g.z, g.z_error)

    def group(self, mu):
        for g in self.groups:
            if g.mu == mu or (math.isfinite(mu) and math.isfinite(g.mu) and abs(g.mu - mu) <= 1e-12 * max(1.0, mu)):
                return g
        return None

    def ratio_range(self):
        """The u range of the ratio histograms (settings.ratio_bins), for the theory curve."""
        r = self.settings.get("ratio_bins", {})
        lo, hi = number(r.get("min")), number(r.get("max"))
        if lo is None or hi is None or not (0 < lo < hi < math.inf):
            u = self.groups[0].tables["force_ratio"]
            lo, hi = float(np.min(u["u_lo"][u["u_lo"] > 0])), float(np.max(u["u_hi"]))
        return lo, hi


def default_granjam():
    """build/granjam of this checkout if it exists, else `granjam` on PATH."""
    here = os.path.dirname(os.path.abspath(__file__))
    local = os.path.normpath(os.path.join(here, "..", "..", "build", "granjam"))
    if os.access(local, os.X_OK):
        return local
    return shutil.which("granjam") or local


def import_module(granjam):
    """The Python module granjam (docs/python.md) when it can be imported: from PYTHONPATH or
    installed, else from BUILD/python beside the --granjam executable of a build tree; None when
    it is not built or GRANJAM_FIGURES_CLI=1 asks for the CLI."""
    if os.environ.get("GRANJAM_FIGURES_CLI") == "1":
        return None
    try:
        import granjam as module
        return module
    except ImportError:
        pass
    beside = os.path.join(os.path.dirname(os.path.abspath(granjam)), "python")
    if not os.path.isdir(beside):
        return None
    sys.path.insert(0, beside)
    try:
        import granjam as module
        return module
    except ImportError:
        return None
    finally:
        sys.path.remove(beside)


class Theory:
    """The paper's theory curves from granjam's own routines, never recomputed here: from the
    Python module's granjam.theory on arrays when it is importable (import_module), else from
    `granjam theory ... --json` (the same functions behind the CLI)."""

    def __init__(self, granjam):
        self.granjam = granjam
        self.cache = {}
        self.module = import_module(granjam)

    def _run(self, args, table=True):
        key = tuple(args)
        if key in self.cache:
            return self.cache[key]
        cmd = [self.granjam, "theory", *args, "--json"]
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
        except (OSError, subprocess.TimeoutExpired) as e:
            raise InputError("--granjam", f"cannot run '{self.granjam}' ({e})") from None
        if r.returncode != 0:
            last = (r.stderr.strip().splitlines() or ["no message"])[-1]
            raise InputError("--granjam", f"'{' '.join(cmd)}' exited {r.returncode}: {last}")
        try:
            out = json.loads(r.stdout)
            if not table:
                float(out["z_frictionless"]), float(out["z_infinite_friction"])
                self.cache[key] = (out, None)
                return out, None
            data = {k: np.array([number(v) if number(v) is not None else np.nan for v in col], dtype=float)
                    for k, col in out["data"].items()}
        except (ValueError, KeyError, TypeError, AttributeError) as e:
            raise InputError("--granjam", f"'{' '.join(cmd)}' did not print a theory table ({e})") from None
        self.cache[key] = (out, data)
        return out, data

    def mu_table(self, dim, kappa, mu_min, mu_max, points=241):
        """z_c(mu) on log-spaced mu (columns mu and z; from the CLI also lambda, sliding_fraction, ...)."""
        if self.module is not None:
            mu = np.geomspace(mu_min, mu_max, points)
            return {"mu": mu, "z": self.module.theory.z(mu, dim=dim, kappa=float(kappa))}
        return self._run(["--dim", str(dim), "--kappa", repr(float(kappa)), "--table", "mu",
                          "--mu-min", repr(float(mu_min)), "--mu-max", repr(float(mu_max)),
                          "--points", str(points)])[1]

    def ratio_table(self, dim, kappa, u_min, u_max, points=241):
        """P_inf(u) (column p_inf) on log-spaced u (mu = inf: the collapse column equals p_inf)."""
        if self.module is not None:
            u = np.geomspace(u_min, u_max, points)
            return {"u": u, "p_inf": self.module.theory.ratio_density(u, dim=dim, kappa=float(kappa))}
        return self._run(["--dim", str(dim), "--kappa", repr(float(kappa)), "--table", "u", "--mu", "inf",
                          "--u-min", repr(float(u_min)), "--u-max", repr(float(u_max)),
                          "--points", str(points)])[1]

    def end_points(self, dim, kappa):
        """z at mu = 0 and at mu = inf (z_frictionless, z_infinite_friction)."""
        if self.module is not None:
            z = self.module.theory.z(np.array([0.0, np.inf]), dim=dim, kappa=float(kappa))
            return float(z[0]), float(z[1])
        out, _ = self._run(["--dim", str(dim), "--kappa", repr(float(kappa)), "--mu", "1"], table=False)
        return float(out["z_frictionless"]), float(out["z_infinite_friction"])


def positive_errorbar(ax, x, y, err, **kw):
    """Error bars on a log y axis: points with y > 0 only; a lower bar that would reach y <= 0 is
    drawn down to the axis (matplotlib clips it), i.e. consistent with zero."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    err = np.zeros_like(y) if err is None else np.nan_to_num(np.asarray(err, float), nan=0.0)
    ok = np.isfinite(x) & np.isfinite(y) & (y > 0)
    lower = np.minimum(err[ok], y[ok] * (1 - 1e-9))
    return ax.errorbar(x[ok], y[ok], yerr=[lower, err[ok]], linestyle="none", **kw)


def save_figure(fig, outdir, stem, dpi=200):
    """stem.png and stem.pdf in outdir, each written to a temporary name there and renamed."""
    written = []
    for ext in ("png", "pdf"):
        final = os.path.join(outdir, f"{stem}.{ext}")
        tmp = os.path.join(outdir, f".{stem}.{ext}.tmp{os.getpid()}")
        try:
            fig.savefig(tmp, format=ext, dpi=dpi)
            os.replace(tmp, final)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
        written.append(final)
    plt.close(fig)
    return written


class Skipped(Exception):
    """A figure the data do not allow; the message says why."""


class Context:
    """What every figure module gets: the loaded analyses, the theory, the options and a notes list
    (parts of figures left out, and why)."""

    def __init__(self, analysis3d, analysis2d, phi_series, theory, outdir, options):
        self.analysis3d = analysis3d
        self.analysis2d = analysis2d
        self.phi_series = phi_series  # [(Analysis, label)]
        self.theory = theory
        self.outdir = outdir
        self.options = options
        self.notes = []
        analyses = [a for a in (analysis3d, analysis2d) if a is not None] + [a for a, _ in phi_series]
        self.mu_order = sorted({g.mu for a in analyses for g in a.groups})

    def mu_style(self, mu):
        """Colour and marker of a mu, the same in every figure and panel."""
        k = self.mu_order.index(mu) if mu in self.mu_order else len(self.mu_order)
        return DATA_COLORS[k % len(DATA_COLORS)], DATA_MARKERS[k % len(DATA_MARKERS)]

    def note(self, figure, text):
        self.notes.append(f"{figure}: {text}")
