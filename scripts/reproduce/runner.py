"""Runs the packings of a recipe side by side, resumably, with progress and an estimate of the time
left (docs/reproduce.md).

A packing is done when DIR/packings/TAG.json exists: it is pack's --json output, renamed into place
only after pack succeeded, so a killed run never leaves a done-looking packing. A killed pack left
its checkpoint (TAG.h5.checkpoint), and the next run continues it with --resume."""
import json
import os
import subprocess
import sys
import time


def done_path(outdir, job):
    return os.path.join(outdir, "packings", job["tag"] + ".json")


def packing_path(outdir, job):
    return os.path.join(outdir, "packings", job["tag"] + ".h5")


def is_done(outdir, job):
    return os.path.exists(done_path(outdir, job)) and os.path.exists(packing_path(outdir, job))


def cost(job):
    """Relative cost of a packing for the time estimate: grains, and about 3x more for a ladder."""
    return job["n"] * (3.0 if job["protocol"] == "jamming" else 1.0)


def format_seconds(s):
    s = int(round(s))
    return f"{s // 3600}h{s % 3600 // 60:02d}m" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"


class Progress:
    """One line per finished packing on stderr: count, tag, wall time, and time left estimated from
    the cost finished so far."""

    def __init__(self, jobs, quiet):
        self.total = sum(cost(j) for j in jobs)
        self.count = len(jobs)
        self.finished_cost = 0.0
        self.finished = 0
        self.start = time.monotonic()
        self.quiet = quiet

    def say(self, text):
        if not self.quiet:
            print(f"reproduce: {text}", file=sys.stderr, flush=True)

    def finish(self, job, seconds, status):
        self.finished += 1
        self.finished_cost += cost(job)
        elapsed = time.monotonic() - self.start
        left = elapsed * (self.total - self.finished_cost) / self.finished_cost if self.finished_cost else 0.0
        self.say(f"[{self.finished}/{self.count}] {job['tag']} {status} in {format_seconds(seconds)}; "
                 f"elapsed {format_seconds(elapsed)}, about {format_seconds(left)} left")


def run_packings(granjam, outdir, jobs, workers, threads, quiet=False):
    """Makes every packing not yet done, `workers` at a time with `threads` OpenMP threads each.
    Returns {tag: failure message} for the packings that failed (the others are done)."""
    os.makedirs(os.path.join(outdir, "packings"), exist_ok=True)
    todo = [j for j in jobs if not is_done(outdir, j)]
    progress = Progress(todo, quiet)
    progress.say(f"{len(jobs) - len(todo)} of {len(jobs)} packings already done, {len(todo)} to make "
                 f"({workers} at a time, {threads} thread(s) each)")
    failures = {}
    running = []  # (process, job, start time, stderr file)
    queue = list(todo)
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    while queue or running:
        while queue and len(running) < workers:
            job = queue.pop(0)
            h5 = packing_path(outdir, job)
            args = [granjam, "pack", *job["args"], "--threads", str(threads), "--quiet", "--json", "-o", h5]
            if os.path.exists(h5 + ".checkpoint"):
                args.append("--resume")
            log = open(os.path.join(outdir, "packings", job["tag"] + ".log"), "w")
            out = open(done_path(outdir, job) + ".tmp", "w")
            proc = subprocess.Popen(args, stdout=out, stderr=log, env=env)
            running.append((proc, job, time.monotonic(), log, out))
        time.sleep(0.5)
        still = []
        for proc, job, started, log, out in running:
            if proc.poll() is None:
                still.append((proc, job, started, log, out))
                continue
            log.close()
            out.close()
            seconds = time.monotonic() - started
            if proc.returncode == 0:
                os.replace(done_path(outdir, job) + ".tmp", done_path(outdir, job))
                progress.finish(job, seconds, "done")
            else:
                with open(os.path.join(outdir, "packings", job["tag"] + ".log")) as f:
                    lines = [l.strip() for l in f if l.strip()]
                failures[job["tag"]] = f"exit {proc.returncode}: {lines[-1] if lines else 'no message'}"
                progress.finish(job, seconds, f"FAILED ({failures[job['tag']]})")
        running = still
    return failures


def load_pack_results(outdir, jobs):
    """pack's JSON of every done packing, by tag."""
    results = {}
    for j in jobs:
        if is_done(outdir, j):
            with open(done_path(outdir, j)) as f:
                results[j["tag"]] = json.load(f)
    return results


def groups_of_jobs(outdir, jobs):
    """{series: packing files} of the done packings of a recipe."""
    groups = {}
    for j in jobs:
        if is_done(outdir, j):
            for g in j["groups"]:
                groups.setdefault(g, []).append(packing_path(outdir, j))
    return groups


def groups_of_campaigns(campaigns):
    """{series: packing files} of the done units of `granjam sweep` campaign directories, grouped by
    dimension, protocol (jamming, or the target pressure), N when a series mixes several, and phi_i,
    read from the packing files' attributes."""
    import sqlite3

    import h5py
    keyed = {}
    for c in campaigns:
        db = sqlite3.connect(f"file:{os.path.join(c, 'index.sqlite')}?mode=ro", uri=True)
        names = [r[0] for r in db.execute("SELECT name FROM units WHERE status = 'done' ORDER BY position")]
        db.close()
        for name in names:
            path = os.path.join(c, "units", name + ".h5")
            with h5py.File(path, "r") as f:
                a = f.attrs
                protocol = a["protocol"].decode() if isinstance(a["protocol"], bytes) else str(a["protocol"])
                target = "" if protocol == "jamming" else f"_p{float(a['target_pressure']):g}"
                key = (int(a["dim"]), target, float(a["phi_init"]))
                keyed.setdefault(key, []).append((int(a["n"]), path))
    groups = {}
    for (dim, target, phi), members in keyed.items():
        ns = sorted({n for n, _ in members})
        for n in ns:
            size = f"_n{n}" if len(ns) > 1 else ""
            name = f"d{dim}{target}{size}_phi{phi:.2f}" if not target else f"d{dim}{target}{size}"
            groups.setdefault(name, []).extend(p for m, p in members if m == n)
    return groups


def analysed_files(summary):
    """The packing files (real paths) an analysis's summary.json says it used; an empty set when it
    cannot be read. A summary newer than its packings is kept only if it used exactly the series'
    files: a sweep unit marked done late keeps its file's old time, and a directory copied with
    its times (rsync -a) keeps theirs, so the times alone let a report count packings that its
    analysis never read."""
    try:
        with open(summary) as f:
            groups = json.load(f)["groups"]
        return {os.path.realpath(p["file"]) for g in groups for p in g["packings"]}
    except (OSError, ValueError, KeyError, TypeError):
        return set()


def run_analyses(granjam, outdir, groups, failures, quiet=False):
    """`granjam analyze` for every series {name: packing files}, into DIR/analysis/NAME; an analysis
    newer than all its packings and than the granjam executable is kept. A failed analysis goes into
    `failures` and the others go on. Returns {name: analysis directory}."""
    dirs = {}
    os.makedirs(os.path.join(outdir, "analysis"), exist_ok=True)
    for group, files in sorted(groups.items()):
        target = os.path.join(outdir, "analysis", group)
        summary = os.path.join(target, "summary.json")
        newest = max([os.path.getmtime(f) for f in files] + [os.path.getmtime(granjam)])
        if os.path.exists(summary) and os.path.getmtime(summary) >= newest and analysed_files(summary) == {
                os.path.realpath(f) for f in files}:
            dirs[group] = target
            continue
        if not quiet:
            print(f"reproduce: analysing {group} ({len(files)} packings)", file=sys.stderr, flush=True)
        done = subprocess.run([granjam, "analyze", *sorted(files), "--out", target], stdout=subprocess.DEVNULL,
                              stderr=subprocess.PIPE, text=True)
        if done.returncode != 0:
            failures[f"analysis {group}"] = f"exit {done.returncode}: {done.stderr.strip()}"
            continue
        dirs[group] = target
    return dirs
