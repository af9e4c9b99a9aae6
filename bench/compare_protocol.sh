#!/usr/bin/env bash
# Time to a static packing, side by side with LAMMPS (docs/benchmarks.md, "Protocol").
#
#   bash bench/compare_protocol.sh [SEEDS] [THREADS]     e.g.  bash bench/compare_protocol.sh "777 778 779" "1 2"
#
# LAMMPS (Debian's lammps, one rank) runs ../shared/anchors/lammps/protocol.in: N = 2000 glass
# spheres, frictionless gas at phi 0.3, mu = 0.3 compression by fix press/berendsen to 1 MPa with
# background damping (fix viscous 6.5e-5) once the pressure is reached, stopped at |P - Pt| < 1 %
# and translational KE per grain < 1e-8 of the Hertz elastic energy per grain. granjam pack runs
# the same target from a gas at phi 0.3 with matched physics (E = 70 GPa, nu = 0.2, mu = 0.3,
# Tsuji alpha 0.3407 = LAMMPS's coefficient for e = 0.5, skin 1e-5 m) and the same compression:
# Berendsen's rate edot = (Pt - P) / (3 B Pdamp) is granjam's proportional controller with
# edot_max = Pt / (3 B Pdamp), i.e. an inertial-number bound I = sqrt(rho Pt) d / (3 B Pdamp)
# = 8.33e-4 at B = 1e8 Pa, Pdamp = 2e-5 s.
# The background damping is matched as a rate: fix viscous's F = -gamma v, gamma = 6.5e-5 kg/s, on
# grains of m = rho pi d^3 / 6 = 1.309e-9 kg is gamma / m = 4.966e4 1/s, granjam's
# --background-damping. (granjam's default, sqrt(Pt / rho) / d = 2e5 1/s, gave packings 0.003
# looser in phi; BACKGROUND_DAMPING=default runs it, BACKGROUND_DAMPING=RATE another rate.) LAMMPS
# switches it on at the target pressure, granjam keeps it on throughout (docs/protocol.md,
# "Damping").
# granjam's stopping rule is LAMMPS's and more: KE (translation and rotation) of the non-rattlers
# < KINETIC_TOLERANCE (default 1e-9; granjam's own default is 1e-12) of the elastic energy, the
# pressure within 1 %, and force and torque balance of every non-rattler to 1e-4, which LAMMPS does
# not check. LAMMPS counts the translational KE of every grain, rattlers too; so that "at least as
# static" is checked rather than assumed, LAMMPS's own measure (kerat of protocol.in:
# translational KE per grain over e_el = 1.2 P V / N delta/d, delta from the mean Hertz force) is
# computed on granjam's file and must be below 1e-8 too, or the script fails. LAMMPS's kefrac 1e-8
# itself does not suffice: with it, granjam's files measured kerat 1.5e-8 and 2.3e-8 (seeds 777,
# 779), the rattlers' share.
# The formula itself is checked against LAMMPS: on LAMMPS's final data file, with the P and z it
# printed, it must give LAMMPS's printed kerat to 1 %, or the script fails.
# Prints, per seed, wall time, steps, phi, z_all and kerat of both, granjam's force residual, and
# the medians and wall-time ratio.
set -euo pipefail
seeds=${1:-"777 778 779"}
threads=${2:-"1 2"}
here=$(cd "$(dirname "$0")/.." && pwd)
anchors=${GRANJAM_ANCHORS:-$here/../shared/anchors/lammps}
granjam=${GRANJAM:-$here/build/granjam}
python=/usr/bin/python3
source "$here/bench/ensure_lammps.sh"
[ -x "$granjam" ] || bash "$here/scripts/build.sh" >&2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
# The matched material (protocol.in's d, rho, E, nu) and LAMMPS's fix viscous gamma [kg/s].
diameter=1e-4 density=2500 youngs=70e9 poisson=0.2 visc=6.5e-5
rate=$(awk -v g="$visc" -v rho="$density" -v d="$diameter" 'BEGIN { printf "%.6g", g / (rho * 3.14159265358979 / 6 * d^3) }')
damping=(--background-damping "${BACKGROUND_DAMPING:-$rate}")
[ "${BACKGROUND_DAMPING:-}" = default ] && damping=()
for seed in $seeds; do
  start=$(date +%s.%N)
  (cd "$work" && lmp -in "$anchors/protocol.in" -var N 2000 -var seed "$seed" -var visc "$visc" \
    -var out "$work/lammps_$seed.data" -log "$work/lammps_$seed.log" -screen none)
  end=$(date +%s.%N)
  echo "$start $end" >"$work/lammps_$seed.time"
  for t in $threads; do
    OMP_NUM_THREADS=$t "$granjam" pack --n 2000 --mu 0.3 --phi-init 0.3 --pressure 1e6 --seed "$seed" \
      --radius "$(awk -v d="$diameter" 'BEGIN { print d / 2 }')" --youngs-modulus "$youngs" --poisson "$poisson" \
      --density "$density" --damping-coefficient 0.340740625 --skin 1e-5 \
      --inertial-number 8.33e-4 "${damping[@]}" --kinetic-tolerance "${KINETIC_TOLERANCE:-1e-9}" \
      --threads "$t" --quiet --json \
      -o "$work/granjam_${seed}_$t.h5" >"$work/granjam_${seed}_$t.json"
  done
done
"$python" - "$work" "$seeds" "$threads" "$youngs" "$poisson" <<'PY'
import json, math, re, statistics, sys
import h5py, numpy as np
work, seeds, threads = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
youngs, poisson = float(sys.argv[4]), float(sys.argv[5])
formula_wrong = []


def kerat(mass, velocity, volume, pressure, contacts, d, e_star):
    """protocol.in's kerat: translational KE per grain (every grain) over e_el = 1.2 P V / N delta/d,
    delta the Hertz overlap of the mean force Fbar = 3 P V / ((Nc + 1) d), Nc = N z_all / 2 the
    contacts (equal spheres, R* = d / 4)."""
    n = len(mass)
    ke = float(np.sum(0.5 * mass * np.sum(velocity * velocity, axis=1)))
    f_bar = 3 * pressure * volume / ((contacts + 1) * d)
    delta = (abs(f_bar) / (4 / 3 * e_star * math.sqrt(d / 4))) ** (2 / 3)
    return ke / n / (1.2 * pressure * volume / n * delta / d + 1e-300)


def granjam_kerat(path):
    """kerat of a granjam packing file; E* = E / (2 (1 - nu^2)), E = 2 G (1 + nu) from the file."""
    with h5py.File(path, "r") as f:
        v = f["particles/velocity"][()]
        radius = f["particles/radius"][()]
        volume = float(np.prod(f["box/lengths"][()]))
        rho, P = float(f.attrs["density"]), float(f.attrs["pressure"])
        G, nu = float(f.attrs["shear_modulus"]), float(f.attrs["poisson_ratio"])
        contacts = len(f["contacts/pairs"])
    mass = rho * (4 / 3) * math.pi * radius**3
    return kerat(mass, v, volume, P, contacts, 2 * float(radius.mean()), G * (1 + nu) / (1 - nu**2))


def lammps_data_kerat(path, pressure, z, youngs, poisson):
    """The same kerat of LAMMPS's final data file (atom_style sphere: id type diameter density x y
    z ...; Velocities: id vx vy vz ...), with LAMMPS's printed P and z: the check that kerat()
    reproduces LAMMPS's own number."""
    lines = open(path).read().splitlines()
    bounds = [list(map(float, l.split()[:2])) for l in lines if l.strip().endswith(("xlo xhi", "ylo yhi", "zlo zhi"))]
    volume = float(np.prod([hi - lo for lo, hi in bounds]))
    def section(name):
        k = next(i for i, l in enumerate(lines) if l.split()[:1] == [name])
        rows = []
        for l in lines[k + 2:]:
            if not l.strip():
                break
            rows.append(l.split())
        return {int(r[0]): r for r in rows}
    atoms, vel = section("Atoms"), section("Velocities")
    ids = sorted(atoms)
    diameter = np.array([float(atoms[i][2]) for i in ids])
    mass = np.array([float(atoms[i][3]) for i in ids]) * math.pi / 6 * diameter**3
    v = np.array([[float(x) for x in vel[i][1:4]] for i in ids])
    return kerat(mass, v, volume, pressure, 0.5 * len(ids) * z, float(diameter.mean()),
                 youngs / (2 * (1 - poisson**2)))


rows = {"lammps": []}
for t in threads:
    rows[f"granjam, {t} thread{'s' if t != '1' else ''}"] = []
for seed in seeds:
    log = open(f"{work}/lammps_{seed}.log").read()
    done = re.search(r"PROTOCOL_DONE step (\d+) phi (\S+) z (\S+)", log)
    if not done:
        sys.exit(f"compare_protocol: LAMMPS did not finish for seed {seed} (see {work}/lammps_{seed}.log)")
    start, end = map(float, open(f"{work}/lammps_{seed}.time").read().split())
    # The PROTOCOL_DONE line itself, not the input's echo of it.
    printed = re.search(r"PROTOCOL_DONE step \d+ phi \S+ z (\S+) P (\S+) kerat ([-+.0-9eE]+)", log)
    lammps_kerat = float(printed.group(3))
    ours = lammps_data_kerat(f"{work}/lammps_{seed}.data", float(printed.group(2)), float(printed.group(1)),
                             youngs, poisson)
    if not math.isclose(ours, lammps_kerat, rel_tol=0.01):  # LAMMPS prints 3 digits
        formula_wrong.append(f"seed {seed}: kerat of LAMMPS's data file {ours:.4g}, LAMMPS printed {lammps_kerat:.3g}")
    rows["lammps"].append((end - start, int(done.group(1)), float(done.group(2)), float(done.group(3)),
                           lammps_kerat, float("nan")))
    for t in threads:
        d = json.load(open(f"{work}/granjam_{seed}_{t}.json"))
        r = d["ladder"][0]
        rows[f"granjam, {t} thread{'s' if t != '1' else ''}"].append(
            (d["wall_seconds"], d["steps"], r["phi"], r["z_all"], granjam_kerat(f"{work}/granjam_{seed}_{t}.h5"),
             r["force_residual"]))
print(f"{'code':<20} {'seed':>6} {'wall s':>8} {'steps':>9} {'phi':>8} {'z_all':>7} {'kerat':>9} {'F resid':>9}")
not_static = []
for name, rs in rows.items():
    for seed, (w, s, phi, z, kr, fr) in zip(seeds, rs):
        print(f"{name:<20} {seed:>6} {w:8.1f} {s:9d} {phi:8.4f} {z:7.3f} {kr:9.2g} {fr:9.2g}")
        if name != "lammps" and not kr < 1e-8:
            not_static.append(f"{name} seed {seed}: LAMMPS's kerat {kr:.3g} is not below 1e-8")
med = {name: [statistics.median(c) for c in zip(*rs)][:4] for name, rs in rows.items()}
print("medians:")
for name, (w, s, phi, z) in med.items():
    ratio = med["lammps"][0] / w
    print(f"{name:<20} {'':>6} {w:8.1f} {s:9.0f} {phi:8.4f} {z:7.3f}   {ratio:5.2f}x LAMMPS wall time"
          f"   dphi {phi - med['lammps'][2]:+.4f}  dz_all {z - med['lammps'][3]:+.3f}")
for line in formula_wrong:
    print(f"compare_protocol: FAILED: the kerat formula does not reproduce LAMMPS's: {line}")
for line in not_static:
    print(f"compare_protocol: FAILED: {line}")
sys.exit(1 if not_static or formula_wrong else 0)
PY
