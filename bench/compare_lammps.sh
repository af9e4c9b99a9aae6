#!/usr/bin/env bash
# Throughput side by side with LAMMPS on the very same packings (docs/benchmarks.md).
#
#   bash bench/compare_lammps.sh [STEPS] [DIMS]      e.g.  bash bench/compare_lammps.sh 5000 "3 2"
#
# For each dimension: granjam builds (once, cached) its standard packing and writes it as a LAMMPS
# data file; LAMMPS (Debian's `lammps`, one rank) runs ../shared/anchors/lammps/bench.in on that file
# with `pair_style granular` (hertz/material + mindlin + tsuji) and with `gran/hertz/history`; granjam
# runs the same configuration with matched physics (E = 70 GPa, nu = 0.2, mu = 0.3, Tsuji
# alpha = 0.3407 (LAMMPS's coefficient for its "0.5"), gamma_t = gamma_n, dt = 5e-9 s, skin 1e-5 m,
# tangential history zero at the start) on 1 and 2 threads. Before timing, the script checks that
# both codes report the same pressure and contacts per grain at step 0 (a physics check), then
# prints both throughputs and the ratios.
set -euo pipefail
steps=${1:-5000}
dims=${2:-"3 2"}
here=$(cd "$(dirname "$0")/.." && pwd)
anchors=${GRANJAM_ANCHORS:-$here/../shared/anchors/lammps}
granjam=${GRANJAM:-$here/build/granjam}
python=/usr/bin/python3

source "$here/bench/ensure_lammps.sh"
[ -x "$granjam" ] || bash "$here/scripts/build.sh" >&2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "lammps: $(lmp -h 2>/dev/null | grep -m1 -o 'Large-scale.*' || true) $(dpkg-query -W -f='${Version}' lammps 2>/dev/null)"
printf '%-4s %-28s %14s %10s %14s %12s\n' dim code "p-steps/s" contacts "pressure" "ratio"
for dim in $dims; do
  # granjam: standard packing (cached) and its timings on 1 and 2 threads.
  "$granjam" bench --dim "$dim" --steps "$steps" --threads 1,2 --json --quiet >"$work/granjam.json"
  packing=$("$python" -c 'import json,sys; print(json.load(open(sys.argv[1]))["runs"][0]["packing"])' "$work/granjam.json")
  for model in granular hertzhist; do
    (cd "$work" && lmp -log none -in "$anchors/bench.in" -var data "$packing" -var model "$model" \
      -var nsteps "$steps" -var dim "$dim" >"$work/lammps-$model.log" 2>&1)
  done
  "$python" - "$dim" "$work" <<'PY'
import json, re, sys
dim, work = int(sys.argv[1]), sys.argv[2]
runs = json.load(open(f"{work}/granjam.json"))["runs"]
def lammps(model):
    text = open(f"{work}/lammps-{model}.log").read()
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on 1 procs for (\d+) steps with (\d+) atoms", text)
    header = re.search(r"Step\s+KinEng\s+Press\s+c_zavg\s*\n\s*0\s+(\S+)\s+(\S+)\s+(\S+)", text)
    if not loop or not header:
        sys.exit(f"compare_lammps: could not read LAMMPS output {work}/lammps-{model}.log")
    seconds, steps, atoms = float(loop.group(1)), int(loop.group(2)), int(loop.group(3))
    return {"rate": atoms * steps / seconds, "pressure": float(header.group(2)), "contacts": float(header.group(3))}
lg, lh = lammps("granular"), lammps("hertzhist")
g1 = next(r for r in runs if r["threads"] == 1)
g2 = next(r for r in runs if r["threads"] == 2)
unit = "Pa" if dim == 3 else "N/m"
rows = [("granjam, 1 thread", g1["particle_steps_per_second"], g1["contacts_per_particle"], g1["pressure_start"]),
        ("granjam, 2 threads", g2["particle_steps_per_second"], g2["contacts_per_particle"], g2["pressure_start"]),
        ("LAMMPS granular", lg["rate"], lg["contacts"], lg["pressure"]),
        ("LAMMPS gran/hertz/history", lh["rate"], lh["contacts"], lh["pressure"])]
for name, rate, z, p in rows:
    print(f"{dim:<4} {name:<28} {rate:14.4g} {z:10.4f} {p:10.5g} {unit:<3} {g1['particle_steps_per_second'] / rate:8.2f}")
# Physics check: the same configuration must give the same step-0 pressure and contact count.
dp = abs(g1["pressure_start"] - lg["pressure"]) / abs(lg["pressure"])
dz = abs(g1["contacts_per_particle"] - lg["contacts"])
print(f"{dim:<4} check: step-0 pressure differs by {dp:.2e} (relative), contacts per grain by {dz:.2e}")
if dp > 1e-6 or dz > 1e-3:
    sys.exit(f"compare_lammps: granjam and LAMMPS disagree on the starting state in {dim}D")
print(f"{dim:<4} two threads / one thread (granjam): {g2['particle_steps_per_second'] / g1['particle_steps_per_second']:.2f}")
PY
done
