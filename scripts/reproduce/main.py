"""granjam reproduce: every packing of a fixed recipe, their analysis, the paper's figures and
DIR/report.md (docs/reproduce.md). Normally started by `granjam reproduce`, which passes --granjam.

    /usr/bin/python3 scripts/reproduce/main.py --scale quick --out DIR --granjam build/granjam
"""
import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import recipes  # noqa: E402
import report  # noqa: E402
import runner  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
FIGURES = os.path.join(os.path.dirname(HERE), "figures", "make_figures.py")


def fail(parameter, message):
    print(f"granjam reproduce: error: {parameter}: {message}", file=sys.stderr)
    sys.exit(2)


def parse(argv):
    p = argparse.ArgumentParser(prog="granjam reproduce", description=__doc__.split("\n")[0])
    p.add_argument("--scale", default="quick", help="recipe: quick (under 30 min on 2 cores) or paper")
    p.add_argument("--out", required=True, help="directory for packings, analysis, figures and report.md")
    p.add_argument("--granjam", required=True, help="the granjam executable")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="packings made side by side")
    p.add_argument("--threads", type=int, default=1, help="OpenMP threads per packing")
    p.add_argument("--no-figures", action="store_true", help="skip the figures (no matplotlib needed)")
    p.add_argument("--dry-run", action="store_true", help="list the packings and exit")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument("--campaign", action="append", default=[],
                   help="a granjam sweep campaign directory whose done units are the packings (repeatable; "
                        "the recipe is then not run)")
    a = p.parse_args(argv)
    if a.scale not in recipes.RECIPES:
        fail("--scale", f"must be one of {', '.join(recipes.RECIPES)} (got '{a.scale}')")
    if a.jobs < 1:
        fail("--jobs", f"must be at least 1 (got {a.jobs})")
    if a.threads < 1:
        fail("--threads", f"must be at least 1 (got {a.threads})")
    if not (os.path.isfile(a.granjam) and os.access(a.granjam, os.X_OK)):
        fail("--granjam", f"'{a.granjam}' is not an executable file")
    if os.path.exists(a.out) and not os.path.isdir(a.out):
        fail("--out", f"'{a.out}' exists and is not a directory")
    parent = os.path.dirname(os.path.abspath(a.out))
    if not os.path.exists(a.out) and not (os.path.isdir(parent) and os.access(parent, os.W_OK)):
        fail("--out", f"cannot create '{a.out}': directory '{parent}' does not exist or is not writable")
    for c in a.campaign:
        if not os.path.isfile(os.path.join(c, "index.sqlite")):
            fail("--campaign", f"'{c}' is not a campaign directory of granjam sweep (no index.sqlite)")
    if not a.no_figures and not a.dry_run:
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            fail("--no-figures", "matplotlib is missing (Debian: python3-matplotlib); install it or pass --no-figures")
    return a


def make_figures(a, analyses, failures, quiet):
    """The paper's figures from the jamming analyses: 3D (the last phi_i series), 2D, and z(mu) for
    every 3D phi_i. Returns the figure files; a failure goes into `failures`."""
    three = sorted(g for g in analyses if g.startswith("d3_phi"))
    two = sorted(g for g in analyses if g.startswith("d2_phi"))
    if not three:
        return []
    figdir = os.path.join(a.out, "figures")
    args = [sys.executable, FIGURES, "--analysis3d", analyses[three[-1]], "--out", figdir, "--granjam", a.granjam]
    if two:
        args += ["--analysis2d", analyses[two[-1]]]
    for g in three:
        args += ["--phi-series", f"{analyses[g]}:phi_i = {g.split('_phi')[1]}"]
    if not quiet:
        print("reproduce: figures", file=sys.stderr, flush=True)
    done = subprocess.run(args, stdout=subprocess.DEVNULL if quiet else None, stderr=subprocess.PIPE, text=True)
    if done.stderr and not quiet:
        print(done.stderr, file=sys.stderr, end="")
    if done.returncode != 0:
        lines = [l for l in done.stderr.splitlines() if l.strip()]
        failures["figures"] = f"exit {done.returncode}: {lines[-1] if lines else 'no message'}"
    if not os.path.isdir(figdir):
        return []
    return sorted(os.path.join(figdir, f) for f in os.listdir(figdir) if f.endswith(".png"))


def main(argv):
    a = parse(argv)
    recipe = recipes.RECIPES[a.scale]
    jobs = recipes.jobs(recipe)
    if a.dry_run:
        for j in jobs:
            print(j["tag"], " ".join(j["args"]))
        return 0
    os.makedirs(a.out, exist_ok=True)
    start = time.monotonic()
    if a.campaign:
        # The packings come from campaigns of granjam sweep (e.g. made on a cluster).
        failures = {}
        groups = runner.groups_of_campaigns(a.campaign)
        title = "granjam reproduce --campaign " + " ".join(a.campaign)
        source = report.campaign_lines(a.campaign, groups)
        made = sum(len(f) for f in groups.values())
    else:
        with open(os.path.join(a.out, "recipe.json.tmp"), "w") as f:
            json.dump(recipe, f, indent=2)
        os.replace(os.path.join(a.out, "recipe.json.tmp"), os.path.join(a.out, "recipe.json"))
        failures = runner.run_packings(a.granjam, a.out, jobs, a.jobs, a.threads, a.quiet)
        results = runner.load_pack_results(a.out, jobs)
        groups = runner.groups_of_jobs(a.out, jobs)
        title = f"granjam reproduce --scale {recipe['name']}"
        source = report.recipe_lines(recipe, jobs, results)
        made = len(results)
    analyses = runner.run_analyses(a.granjam, a.out, groups, failures, a.quiet)
    figures = [] if a.no_figures else make_figures(a, analyses, failures, a.quiet)
    path = os.path.join(a.out, "report.md")
    report.write_report(path, title, source, failures, analyses, figures, a.granjam, time.monotonic() - start)
    if not a.quiet:
        print(f"reproduce: {path} ({made} packings, {len(figures)} figures, "
              f"{(time.monotonic() - start) / 60:.1f} min)", file=sys.stderr)
    return 4 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
