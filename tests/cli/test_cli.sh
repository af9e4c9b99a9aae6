#!/usr/bin/env bash
# Command-line contract of granjam: bad input gives one line on stderr naming the parameter,
# exit code 2 and nothing on stdout; a blow-up exits with 3 naming the step; JSON output parses
# (mu = inf written as "inf", never as a bare Infinity); a changed packing file fails `info --verify`
# with 5.
# Usage: test_cli.sh PATH/TO/granjam
set -u
granjam=$1
source "$(dirname "$0")/cli_lib.sh"

expect_error 2 "--radius" impact --radius -1
expect_error 2 "--radius2" impact --radius2 0
expect_error 2 "--radius" impact --radius abc
expect_error 2 "--poisson" impact --poisson 0.5
expect_error 2 "--poisson" impact --poisson -1
expect_error 2 "--mu" impact --mu -0.1
expect_error 2 "--mu" impact --mu nan
expect_error 2 "--mu" simulate --mu banana
expect_error 2 "--restitution" impact --restitution 0
expect_error 2 "--restitution" impact --restitution 1.01
expect_error 2 "--youngs-modulus" impact --youngs-modulus -5e9
expect_error 2 "--density" impact --density 0
expect_error 2 "--normal-velocity" impact --normal-velocity -1
expect_error 2 "--dim" impact --dim 4
expect_error 2 "--angular-velocity" impact --dim 2 --angular-velocity 1 2 3
expect_error 2 "--bogus" impact --bogus 3
expect_error 2 "--n" simulate --n 1
expect_error 2 "--n" simulate --n -5
expect_error 2 "--threads" simulate --threads 0
expect_error 2 "--phi-init" simulate --phi-init 0.9
expect_error 2 "--time-step" simulate --time-step -1e-9
expect_error 2 "--youngs-modulus" impact --youngs-modulus 1e9 --shear-modulus 1e9
expect_error 2 "subcommand" nosuchcommand
expect_error 2 "--threads" bench --threads 1,0
expect_error 2 "--dim" bench --dim 4
expect_error 2 "--n" bench --n 1
expect_error 2 "--tile" bench --tile 0
expect_error 2 "--rebuild-every" bench --rebuild-every -1
expect_error 2 "--time-step: 1e-06 s exceeds the Rayleigh time" bench --time-step 1e-6 --n 100 --steps 10  # had run, then blown up
expect_error 2 "/nonexistent/file.data" bench --dim 3 --packing /nonexistent/file.data
expect_error 2 "--output" simulate --n 200 --steps 10 --quiet -o /nonexistent/dir/pack.h5
expect_error 2 "--output" export /nonexistent.data -o /nonexistent/dir/x.xyz
# A blow-up (a step at the Rayleigh time in a 100 m/s gas) names the step and the time step to change.
expect_error 3 "--time-step" simulate --n 300 --time-step 5e-8 --speed 100 --quiet
expect_error 3 "step" simulate --n 300 --time-step 5e-8 --speed 100 --quiet

# JSON that a strict parser reads, with mu = inf as a string.
if "$granjam" impact --mu inf --tangential-velocity 0.5 --json >"$out" 2>"$err" &&
  "$python" -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["mu"]=="inf", d["mu"]; assert len(d["velocity_after"])==3' "$out"; then
  passed=$((passed + 1))
else
  fail "impact --mu inf --json: $(cat "$err") $(head -c 300 "$out")"
fi
if "$granjam" simulate --n 200 --steps 200 --json --quiet >"$out" 2>"$err" &&
  "$python" -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["n"]==200 and d["steps"]==200' "$out"; then
  passed=$((passed + 1))
else
  fail "simulate --json: $(cat "$err") $(head -c 300 "$out")"
fi
# bench: builds and caches a (small) standard packing as a LAMMPS data file, then one JSON
# object with one run per dimension and thread count.
cache=$(mktemp -d)
if "$granjam" bench --dim 2 --n 300 --steps 20 --threads 1,2 --json --quiet --cache "$cache" >"$out" 2>"$err" &&
  "$python" -c '
import json, sys
runs = json.load(open(sys.argv[1]))["runs"]
assert [r["threads"] for r in runs] == [1, 2], runs
for r in runs:
    assert r["dim"] == 2 and r["n"] == 300 and r["steps"] == 20
    assert r["particle_steps_per_second"] > 0 and r["contacts_per_particle"] > 2.5, r
    assert r["pressure_start"] == runs[0]["pressure_start"]
' "$out" && grep -q "^300 atoms" "$cache"/standard-2d-n300-v1.data; then
  passed=$((passed + 1))
else
  fail "bench --json: $(cat "$err") $(head -c 300 "$out")"
fi
# bench --tile 2: four copies of the cached packing, the same contacts per grain and pressure.
if "$granjam" bench --dim 2 --n 300 --steps 5 --tile 2 --rebuild-every 2 --json --quiet --cache "$cache" >"$out.tiled" 2>"$err" &&
  "$python" -c '
import json, sys
one = json.load(open(sys.argv[1]))["runs"][0]
four = json.load(open(sys.argv[2]))["runs"][0]
assert four["n"] == 1200 and four["tile"] == 2 and four["contacts_start"] == 4 * one["contacts_start"], four
assert four["neighbor_rebuilds"] == 3, four  # forced after steps 2, 4 and 5
assert abs(four["pressure_start"] / one["pressure_start"] - 1) < 1e-9, (four, one)
' "$out" "$out.tiled"; then
  passed=$((passed + 1))
else
  fail "bench --tile: $(cat "$err") $(head -c 300 "$out.tiled")"
fi
# export: the cached packing to LAMMPS data (same atoms), XYZ and VTK; bad format rejected.
"$granjam" bench --dim 3 --n 300 --steps 5 --quiet --cache "$cache" >/dev/null 2>&1
packing="$cache/standard-3d-n300-v1.data"
if "$granjam" export "$packing" -o "$cache/copy.data" 2>"$err" && "$granjam" export "$packing" --format xyz -o "$cache/p.xyz" 2>>"$err" &&
  "$granjam" export "$packing" --format vtk -o "$cache/p.vtk" 2>>"$err" &&
  [ "$(grep -c . "$cache/p.xyz")" -eq 302 ] && grep -q "^POINTS 300 double" "$cache/p.vtk" &&
  diff <(tail -n +2 "$packing") <(tail -n +2 "$cache/copy.data") >/dev/null; then
  passed=$((passed + 1))
else
  fail "export: $(cat "$err")"
fi
expect_error 2 "--format" export "$packing" --format pdf -o "$cache/x"
# simulate -o writes a packing file that export reads (its dimension from the file).
if "$granjam" simulate --dim 2 --n 300 --steps 200 --phi-init 0.4 --phi-final 0.45 --quiet -o "$cache/s.h5" >/dev/null 2>"$err" &&
  "$granjam" export "$cache/s.h5" --format lammps-data -o "$cache/s.data" 2>>"$err" && grep -q "^300 atoms" "$cache/s.data" &&
  "$granjam" export "$cache/s.h5" --format lammps-dump -o "$cache/s.dump" 2>>"$err" &&
  [ "$(sed -n 4p "$cache/s.dump")" = 300 ]; then
  passed=$((passed + 1))
else
  fail "simulate -o / export of a packing file: $(cat "$err")"
fi
# A packing file carries its dimension: a --dim that contradicts it is refused (it was ignored).
expect_error 2 "--dim" export "$cache/s.h5" --format xyz --dim 3 -o "$cache/x.xyz"
# Output = input: export p.h5 -o p.h5 had replaced the packing with a LAMMPS data file (exit 0),
# also spelt ./ or through a symbolic link. The input stays as it was.
cp "$cache/s.h5" "$cache/same.h5" && cp "$cache/s.h5" "$cache/same_kept.h5" && ln -s same.h5 "$cache/same_link.h5"
expect_error 2 "--output: '$cache/same.h5' is the input '$cache/same.h5'" export "$cache/same.h5" -o "$cache/same.h5"
expect_error 2 "--output: '$cache/./same.h5' is the input" export "$cache/same.h5" --format xyz -o "$cache/./same.h5"
expect_error 2 "--output: '$cache/same_link.h5' is the input" export "$cache/same.h5" -o "$cache/same_link.h5"
expect_error 2 "--output: '$cache/same.h5' is the input '$cache/same_link.h5'" export "$cache/same_link.h5" -o "$cache/same.h5"
if cmp -s "$cache/same.h5" "$cache/same_kept.h5" && [ -L "$cache/same_link.h5" ]; then passed=$((passed + 1)); else fail "export -o its input changed it"; fi
# A 3D data file exported with --dim 2 lost z (every z written as 0, the grains overlapping);
# refused as import refuses it.
expect_error 2 "--dim: 2D needs every grain at the same z, but $packing line " export "$packing" --dim 2 -o "$cache/flat.data"
if [ -e "$cache/flat.data" ]; then fail "export --dim 2 of a 3D data file wrote it"; else passed=$((passed + 1)); fi
# A NaN or an infinity in a packing file: info, export, analyze and bench had read it (exit 0,
# 'pressure nan'); each now names the file, the dataset and the row.
for spot in "particles/position 3 1 nan" "particles/velocity 0 0 inf" "particles/angular_velocity 5 - nan" \
  "contacts/normal_force 0 - nan" "contacts/tangential_force 0 1 -inf"; do
  read -r name row col value <<<"$spot"
  $python - "$cache/s.h5" "$cache/nonfinite.h5" "$name" "$row" "$col" "$value" <<'PY' || fail "writing a packing with $spot"
import shutil, sys, h5py
shutil.copy(sys.argv[1], sys.argv[2])
name, row, col, value = sys.argv[3], int(sys.argv[4]), sys.argv[5], float(sys.argv[6])
with h5py.File(sys.argv[2], "r+") as f:
    d = f[name]
    if col == "-":
        d[row] = value
    else:
        d[row, int(col)] = value
PY
  needle="packing file '$cache/nonfinite.h5': /$name: row $row holds"
  expect_error 2 "$cache/nonfinite.h5: $needle" info "$cache/nonfinite.h5"
  expect_error 2 "$needle" export "$cache/nonfinite.h5" --format xyz -o "$cache/nonfinite.xyz"
  expect_error 2 "$needle" analyze "$cache/nonfinite.h5" --out "$cache/nonfinite_an"
  expect_error 2 "--packing: '$cache/nonfinite.h5' (a 2D packing file expected): $needle" bench --dim 2 --packing "$cache/nonfinite.h5" --steps 5 --threads 1
done
if [ -e "$cache/nonfinite.xyz" ] || [ -e "$cache/nonfinite_an" ]; then fail "a packing file with NaN was exported or analysed"; else passed=$((passed + 1)); fi
# bench --packing takes a packing file too, and starts from its grains: the touching pairs at
# step 0 are the file's contacts (info). (Its forces are bench's standard material's, so the
# pressure is not the file's.)
if "$granjam" bench --dim 2 --packing "$cache/s.h5" --steps 50 --threads 1 --quiet --json >"$out" 2>"$err" &&
  "$granjam" info "$cache/s.h5" --json >"$cache/s.info.json" 2>>"$err" &&
  "$python" -c '
import json, sys
b = json.load(open(sys.argv[1]))["runs"][0]
i = json.load(open(sys.argv[2]))
assert b["n"] == 300 and b["dim"] == 2, b
assert b["contacts_start"] == i["contacts"] and b["pressure_start"] > 0, (b, i["contacts"])
' "$out" "$cache/s.info.json" 2>>"$err"; then
  passed=$((passed + 1))
else
  fail "bench --packing on a packing file: $(cat "$err") $(head -c 300 "$out")"
fi
expect_error 2 "is a 2D packing file" bench --dim 3 --packing "$cache/s.h5" --steps 10
expect_error 2 "--skin: the box of" bench --dim 2 --packing "$cache/s.h5" --steps 10 --skin 1  # was 'box: box length ...'
expect_error 2 "--time-step: 1e-06 s exceeds the Rayleigh time" bench --dim 2 --packing "$cache/s.h5" --steps 10 --time-step 1e-6
# info: the contact network of a packing file, as JSON (2D, mu = 0.3 from the file) and as text.
if "$granjam" simulate --dim 2 --n 300 --steps 3000 --phi-init 0.4 --phi-final 0.8 --quiet -o "$cache/d2.h5" >/dev/null 2>"$err" &&
  "$granjam" info "$cache/d2.h5" --json >"$out" 2>>"$err" &&
  "$python" -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["dim"] == 2 and d["n"] == 300 and d["mu"] == 0.3, d
assert abs(d["z_all"] - 2 * d["contacts"] / d["n"]) < 1e-12
assert d["rattler_min_contacts"] == 2 and sorted(d["z_by_rule"]) == ["1", "2", "3"]
assert d["z"] == d["z_by_rule"]["2"]["z"] and d["rattler_fraction"] == d["z_by_rule"]["2"]["rattler_fraction"]
assert sorted(d["sliding_fraction"]) == ["0.001", "0.01", "1e-06"] and d["sliding_tolerance"] == 0.001
assert 0 <= d["psi6"] <= 1 and "q6" not in d and "q6_local" not in d
assert 0 <= d["psi6_local"] <= 1 and 0 <= d["crystal_fraction"] <= 1 and 0 < d["local_order_grains"] <= d["n"], d
assert len(d["stress"]) == 2 and len(d["fabric"]) == 2 and abs(d["fabric"][0][0] + d["fabric"][1][1] - 1) < 1e-12
assert abs(d["pressure"] - (d["stress"][0][0] + d["stress"][1][1]) / 2) < 1e-9 * abs(d["pressure"])
for k in ["phi", "kappa", "n_m", "isostatic_margin", "force_residual", "torque_residual", "force_threshold"]:
    assert k in d, k
assert d["backbone_contacts"] > 100 and 0 < d["sliding_fraction"]["0.01"] <= 1, d
' "$out" && "$granjam" info "$cache/d2.h5" >"$out" 2>"$err" && grep -q "^  z  " "$out" && grep -q "psi6" "$out" && grep -q "crystal-like" "$out"; then
  passed=$((passed + 1))
else
  fail "info: $(cat "$err") $(head -c 300 "$out")"
fi
# export's per-grain columns, recomputed grain by grain with numpy from the file's positions,
# radii and contacts (docs/analysis.md A2, A12a, A12b; a dense 2D state, mu = 0.3), and their
# sums against granjam info on the same file; --no-analysis leaves them out.
if "$granjam" export "$cache/d2.h5" --format xyz -o "$cache/d2.xyz" 2>"$err" &&
  "$granjam" export "$cache/d2.h5" --format xyz --no-analysis -o "$cache/d2_plain.xyz" 2>>"$err" &&
  "$granjam" info "$cache/d2.h5" --json >"$out" 2>>"$err" &&
  "$python" - "$cache/d2.xyz" "$cache/d2_plain.xyz" "$out" "$cache/d2.h5" <<'PY'
import json, sys
import h5py, numpy as np
lines = open(sys.argv[1]).read().splitlines()
props = lines[1].split("Properties=")[1].split()[0].split(":")
names = props[0::3]
assert names == ["id", "pos", "radius", "velocity", "contacts", "rattler", "neighbours", "local_order",
                 "crystal_like"], names
rows = np.array([list(map(float, l.split())) for l in lines[2:]])
col = {k: rows[:, 8 + n] for n, k in enumerate(names[4:])}
info = json.load(open(sys.argv[3]))
h = h5py.File(sys.argv[4], "r")
x, R, L = h["particles/position"][:], h["particles/radius"][:], h["box/lengths"][:]
pairs, fn = h["contacts/pairs"][:], h["contacts/normal_force"][:]
n = len(x)
assert (rows[:, 0] == h["particles/id"][:] + 1).all()  # file order, id + 1
# contacts per grain
contacts = np.bincount(pairs.ravel(), minlength=n)
assert (col["contacts"] == contacts).all()
# rattlers: force-bearing F_n > 1e-6 <F_n>, iterative removal with m = 2 (mu = 0.3)
bearing = pairs[fn > 1e-6 * fn.mean()]
alive = np.ones(n, bool)
while True:
    live = bearing[alive[bearing[:, 0]] & alive[bearing[:, 1]]]
    k = np.bincount(live.ravel(), minlength=n)
    drop = alive & (k < 2)
    if not drop.any():
        break
    alive &= ~drop
assert (col["rattler"] == ~alive).all() and (~alive).sum() == info["rattlers"]
# neighbours within 1.2 (R_i + R_j), brute force, minimum image; psi_6 per grain
d = x[None, :, :] - x[:, None, :]
d -= L * np.round(d / L)
r = np.linalg.norm(d, axis=2)
near = (r < 1.2 * (R[:, None] + R[None, :])) & ~np.eye(n, dtype=bool)
nb = near.sum(1)
assert (col["neighbours"] == nb).all()
phase = np.where(near, np.exp(6j * np.arctan2(d[:, :, 1], d[:, :, 0])), 0)
psi = phase.sum(1) / np.maximum(nb, 1)
counted = nb >= 3
assert np.allclose(col["local_order"], np.where(counted, np.abs(psi), 0), atol=1e-12)
# crystal-like: at least 5 counted neighbours with cos(arg psi_i - arg psi_j) > 0.7
a = np.abs(psi)
s = np.real(psi[:, None] * np.conj(psi[None, :])) / np.maximum(a[:, None] * a[None, :], 1e-300)
ok = near & counted[:, None] & counted[None, :] & (a[:, None] > 1e-8) & (a[None, :] > 1e-8) & (s > 0.7)
crystal = counted & (ok.sum(1) >= 5)
assert (col["crystal_like"] == crystal).all()
assert col["contacts"].sum() == 2 * info["contacts"] and counted.sum() == info["local_order_grains"]
assert abs(crystal.sum() / counted.sum() - info["crystal_fraction"]) < 1e-12
assert 0 < (~alive).sum() < n and 0 < counted.sum(), ((~alive).sum(), counted.sum())
assert "contacts" not in open(sys.argv[2]).read().splitlines()[1]
PY
then
  passed=$((passed + 1))
else
  fail "export's analysis columns: $(cat "$err")"
fi
# info on a 3D packing with mu = inf: nothing slides, Q6 reported, the rule and tolerances settable.
if "$granjam" simulate --n 300 --steps 400 --phi-init 0.3 --phi-final 0.5 --mu inf --quiet -o "$cache/s3.h5" >/dev/null 2>"$err" &&
  "$granjam" info "$cache/s3.h5" --json --rattler-min-contacts 1 --sliding-tolerance 0.1,0 --force-threshold 0 >"$out" 2>>"$err" &&
  "$python" -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["dim"] == 3 and d["mu"] == "inf" and "q6" in d and "psi6" not in d and "psi6_local" not in d, d
assert 0 < d["q6_local"] <= 1 and 0 <= d["crystal_fraction"] <= 1 and d["local_order_grains"] <= d["n"], d
assert d["rattler_min_contacts"] == 1 and d["z"] == d["z_by_rule"]["1"]["z"] and d["force_threshold"] == 0
assert d["sliding_fraction"] == {"0.1": 0, "0": 0} and d["n_m"] == 0 and d["sliding_tolerance"] == 0.1
' "$out"; then
  passed=$((passed + 1))
else
  fail "info --json (3D, mu = inf): $(cat "$err") $(head -c 300 "$out")"
fi
expect_error 2 "/nonexistent.h5" info /nonexistent.h5
expect_error 2 "$cache/s.data" info "$cache/s.data"
expect_error 2 "--rattler-min-contacts" info "$cache/s.h5" --rattler-min-contacts 0
expect_error 2 "--rattler-min-contacts" info "$cache/s.h5" --rattler-min-contacts two
expect_error 2 "--force-threshold" info "$cache/s.h5" --force-threshold -1
expect_error 2 "--force-threshold" info "$cache/s.h5" --force-threshold abc
expect_error 2 "--sliding-tolerance" info "$cache/s.h5" --sliding-tolerance 1e-3,1.5
expect_error 2 "--mu" info "$cache/s.h5" --mu -1
# info --verify: the content checksum of a fresh file checks out (text and JSON; without --verify
# the JSON has no checksum); a position changed by 1e-9 m and a file without the attribute exit
# with 5 and one line naming the file (JSON: "ok": false, still printed).
if "$granjam" info "$cache/s.h5" --verify >"$out" 2>"$err" && grep -q "^  checksum ok (sha256:[0-9a-f]\{64\})$" "$out" &&
  "$granjam" info "$cache/s.h5" --verify --json >"$out" 2>>"$err" &&
  "$python" -c '
import json, sys, h5py
c = json.load(open(sys.argv[1]))["checksum"]
assert c["ok"] is True and c["stored"] == c["computed"] and c["computed"].startswith("sha256:"), c
assert h5py.File(sys.argv[2], "r").attrs["content_checksum"] == c["stored"]
' "$out" "$cache/s.h5" && "$granjam" info "$cache/s.h5" --json >"$out" 2>>"$err" && ! grep -q checksum "$out" &&
  cp "$cache/s.h5" "$cache/bad.h5" && cp "$cache/s.h5" "$cache/old.h5" &&
  "$python" -c '
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    f["particles/position"][0, 0] += 1e-9
with h5py.File(sys.argv[2], "r+") as f:
    del f.attrs["content_checksum"]
' "$cache/bad.h5" "$cache/old.h5" 2>>"$err"; then
  passed=$((passed + 1))
else
  fail "info --verify: $(cat "$err") $(head -c 300 "$out")"
fi
expect_error 5 "$cache/bad.h5: content checksum mismatch" info "$cache/bad.h5" --verify
expect_error 5 "$cache/old.h5: content checksum missing" info "$cache/old.h5" --verify
"$granjam" info "$cache/bad.h5" --verify --json >"$out" 2>"$err"
rc=$?
if [ "$rc" -eq 5 ] && [ "$(wc -l <"$err")" -eq 1 ] &&
  "$python" -c 'import json,sys; c=json.load(open(sys.argv[1]))["checksum"]; assert c["ok"] is False and c["stored"] != c["computed"], c' "$out"; then
  passed=$((passed + 1))
else
  fail "info --verify --json on a changed file: exit $rc, $(cat "$err") $(head -c 300 "$out")"
fi
if "$granjam" info "$cache/bad.h5" >/dev/null 2>"$err"; then passed=$((passed + 1)); else fail "info without --verify refused a changed file: $(cat "$err")"; fi
rm -rf "$cache"

# pack: bad input is refused before any work, naming the option.
mkdir -p "$work"
expect_error 2 "--phi-init" pack --n 300 --pressure 1e5 --phi-init 0.8 -o "$work/p.h5"
expect_error 2 "--phi-init" pack --dim 2 --n 300 --pressure 1 --phi-init 0.95 -o "$work/p.h5"
expect_error 2 "--phi-init" pack --n 300 --pressure 1e5 --phi-init 0 -o "$work/p.h5"
expect_error 2 "--pressure" pack --n 300 --pressure -5 -o "$work/p.h5"
expect_error 2 "--pressure" pack --n 300 --pressure 0 -o "$work/p.h5"
expect_error 2 "--pressure" pack --n 300 -o "$work/p.h5"
expect_error 2 "--jamming" pack --n 300 --pressure 1e5 --jamming -o "$work/p.h5"
# A bad ladder names --ladder (it was blamed on --pressure, which a --jamming run does not take).
expect_error 2 "--ladder: the ladder of target pressures must increase" pack --n 300 --jamming --ladder 2e5,1e5 -o "$work/p.h5"
expect_error 2 "--ladder: must be a finite number" pack --n 300 --jamming --ladder 1e5,nan -o "$work/p.h5"
expect_error 2 "--ladder: must be positive" pack --n 300 --jamming --ladder -1e5,1e5 -o "$work/p.h5"
expect_error 2 "--n" pack --n 10 --pressure 1e5 -o "$work/p.h5"
expect_error 2 "--ladder" pack --n 300 --jamming --ladder 1e5 -o "$work/p.h5"
expect_error 2 "--ladder" pack --n 300 --pressure 1e5 --ladder 1e4,1e5 -o "$work/p.h5"
expect_error 2 "--output" pack --n 300 --pressure 1e5 -o /nonexistent/dir/p.h5
expect_error 2 "--resume" pack --n 300 --pressure 1e5 -o "$work/p.h5" --resume
expect_error 2 "--size-ratio" pack --n 300 --pressure 1e5 --size-ratio 0.5 -o "$work/p.h5"
expect_error 2 "--mu" pack --n 300 --pressure 1e5 --mu -0.1 -o "$work/p.h5"
expect_error 2 "--check-interval" pack --n 300 --pressure 1e5 --check-interval 75 -o "$work/p.h5"
expect_error 2 "--time-step" pack --n 300 --pressure 1e5 --time-step -1e-9 -o "$work/p.h5"
expect_error 2 "--time-step" pack --n 300 --pressure 1e5 --time-step 1e-6 -o "$work/p.h5"  # above the Rayleigh time
if [ -n "$(ls "$work")" ]; then fail "pack with bad input left files: $(ls "$work")"; else passed=$((passed + 1)); fi
# The 2026-12-18 audit of bad input (each case below was a crash, a wrapped unsigned, an error
# found only after the work, or a lost file before):
expect_error 2 "--radius" pack --dim 2 --n 300 --pressure 1 --radius 1e300 -o "$work/p.h5"    # was a segfault
expect_error 2 "--radius" simulate --n 300 --steps 10 --radius 1e-300 --quiet                   # was blamed on --n
expect_error 2 "--size-ratio" pack --n 300 --pressure 1e5 --size-ratio 1e300 -o "$work/p.h5"
expect_error 2 "--density" simulate --n 300 --steps 10 --density 1e-300 --quiet              # was blamed on --time-step
expect_error 2 "--radius" impact --radius 1e300                                             # was blamed on --time-step
expect_error 2 "--seed" pack --n 300 --pressure 1e5 --seed -1 -o "$work/p.h5"                # ran with seed 2^64 - 1
expect_error 2 "--max-steps" pack --n 300 --pressure 1e5 --max-steps -1 -o "$work/p.h5"
expect_error 2 "--control-interval" pack --n 300 --pressure 1e5 --control-interval -1 -o "$work/p.h5"
expect_error 2 "--steps" simulate --n 300 --steps -1 --quiet                                  # ran for ever
expect_error 2 "--check-interval" pack --n 300 --pressure 1e5 --check-interval 0 -o "$work/p.h5"
expect_error 2 "--rattler-min-contacts" pack --n 300 --pressure 1e5 --rattler-min-contacts 100 -o "$work/p.h5"
expect_error 2 "--pressure-tolerance" pack --n 300 --pressure 1e5 --pressure-tolerance 2 -o "$work/p.h5"
expect_error 2 "--keep-ladder" pack --n 300 --pressure 1e5 --keep-ladder -o "$work/p.h5"
expect_error 2 "--restitution" pack --n 300 --pressure 1e5 --restitution 0.5 --damping-coefficient 0.1 -o "$work/p.h5"
expect_error 2 "--n" pack --n 99999999999999 --pressure 1e5 -o "$work/p.h5"                   # was std::bad_alloc
expect_error 2 "--n" pack --n 1000000000 --pressure 1e5 -o "$work/p.h5"
expect_error 2 "--n" simulate --n 99999999999 --quiet
expect_error 2 "--phi-final" simulate --n 300 --steps 10 --phi-final 0.99 --quiet          # was a blow-up (exit 3)
expect_error 2 "--phi-final" simulate --dim 2 --n 300 --steps 10 --phi-final 0.95 --quiet
expect_error 2 "--time-step" simulate --n 300 --steps 10 --time-step 1 --quiet               # above the Rayleigh time
# /proc takes no new files, though access(W_OK) says yes to root: these ran all their work and
# then failed with "internal error" (exit 1).
expect_error 2 "--output" pack --n 300 --pressure 1e5 -o /proc/granjam-test.h5
expect_error 2 "--output" simulate --n 300 --steps 10 --quiet -o /proc/granjam-test.h5
expect_error 2 "--csv" theory --table mu --csv /proc/granjam-test.csv
expect_error 2 "--out" reproduce --out /proc/granjam-test
expect_error 2 "--cache" bench --dim 2 --n 50 --steps 10 --cache /proc/granjam-test
expect_error 2 "--jobs" reproduce --out "$work/r" --jobs 0                                     # started the recipe
expect_error 2 "--python" reproduce --out "$work/r" --python /tmp
# bench checks the engine's options before it builds (and caches) the standard packing.
expect_error 2 "--skin" bench --dim 2 --n 50 --steps 10 --cache "$work/cache" --skin 0
expect_error 2 "--time-step" bench --dim 2 --n 50 --steps 10 --cache "$work/cache" --time-step nan
expect_error 2 "--packing" bench --dim 3 --packing "$work" --steps 10
# A box too narrow for the neighbour list (VerletList::box_admits, skin included) is refused before
# any work: pack --check passed it and the run failed after the gas ('box: box length ...'), simulate
# and bench built their grains first (bench its standard packing: seconds to minutes).
expect_error 2 "--skin: a skin of 1 m" pack --n 200 --pressure 1e4 --skin 1 --check -o "$work/p.h5"
expect_error 2 "--skin: a skin of 1 m" pack --n 200 --pressure 1e4 --skin 1 -o "$work/p.h5"
expect_error 2 "--n: 10 grains are too few" pack --n 10 --pressure 1e4 --check -o "$work/p.h5"
expect_error 2 "--n: 2 grains are too few" simulate --n 2 --quiet
expect_error 2 "--skin: a skin of 1 m" bench --dim 3 --n 400 --skin 1 --steps 10 --cache "$work/cache"
expect_error 2 "--n: 4 grains are too few" bench --dim 2 --n 4 --steps 10 --cache "$work/cache"
expect_error 2 "--steps-per-contact" impact --steps-per-contact 1e12                          # ran for ever
# Targets whose Hertz overlap would pass the blow-up limit are refused up front (docs/protocol.md,
# "Pressure bound"); they passed --check and blew up (exit 3) advising 'reduce --time-step'.
expect_error 2 "--pressure: 1e+300 Pa is more than the grains can bear" pack --n 200 --pressure 1e300 -o "$work/p.h5"
expect_error 2 "--pressure: 2e+04 N/m is more than" pack --dim 2 --n 100 --pressure 2e4 --inertial-number 1e-3 -o "$work/p.h5"
expect_error 2 "--ladder: 1e+05 N/m is more than" pack --dim 2 --n 100 --jamming --ladder 1,10,1e5 -o "$work/p.h5"
# The paper's and the project's pressures pass: 500 and 1500 kPa, 1 MPa at E = 70 GPa, the 2D ladder.
for p in 500e3 1500e3; do
  if "$granjam" pack --n 200 --pressure "$p" --check -o "$work/p.h5" 2>"$err"; then passed=$((passed + 1)); else fail "pack --pressure $p --check: $(cat "$err")"; fi
done
if "$granjam" pack --n 200 --pressure 1e6 --youngs-modulus 70e9 --check -o "$work/p.h5" 2>"$err" &&
  "$granjam" pack --dim 2 --n 100 --jamming --ladder 1.09,3.63,10.9,36.3 --check -o "$work/p.h5" 2>>"$err"; then
  passed=$((passed + 1))
else
  fail "pack --check of the project's pressures: $(cat "$err")"
fi
expect_error 2 "--inertial-number: must be at most 0.1" pack --n 200 --pressure 1e4 --inertial-number 1e300 -o "$work/p.h5"  # blamed --time-step
# impact has no --time-step: a speed whose Hertz overlap the law cannot take is refused up front,
# naming --normal-velocity (it had blown up advising --time-step).
"$granjam" impact --normal-velocity 1000 >"$out" 2>"$err"
if [ $? -eq 2 ] && grep -q -- "--normal-velocity" "$err" && ! grep -q -- "--time-step" "$err"; then
  passed=$((passed + 1))
else
  fail "impact at 1000 m/s: $(cat "$err")"
fi
if [ -n "$(ls "$work")" ]; then fail "bad input left files: $(ls "$work")"; else passed=$((passed + 1)); fi
# The file records the contact damping that was used. --damping-coefficient A: `damping_coefficient`
# A and `restitution` e(A), not the default 0.5 (which it had recorded). Then --restitution e(A)
# must give back alpha = A: the map's inversion (bisection) against its forward integration.
if "$granjam" pack --n 150 --pressure 1e6 --inertial-number 1e-3 --damping-coefficient 0.3 -o "$work/alpha.h5" --quiet --json >"$out" 2>"$err" &&
  e=$("$python" -c '
import json, sys, h5py
a, j = h5py.File(sys.argv[1], "r").attrs, json.load(open(sys.argv[2]))
assert a["damping_coefficient"] == 0.3 == j["damping_coefficient"], (a["damping_coefficient"], j["damping_coefficient"])
assert 0.3 < a["restitution"] < 0.9 and a["restitution"] != 0.5 and a["restitution"] == j["restitution"], a["restitution"]
print(repr(float(a["restitution"])))' "$work/alpha.h5" "$out") &&
  "$granjam" pack --n 150 --pressure 1e6 --inertial-number 1e-3 --restitution "$e" -o "$work/e.h5" --quiet 2>"$err" &&
  "$python" -c 'import sys, h5py; a = h5py.File(sys.argv[1], "r").attrs; assert abs(a["damping_coefficient"] / 0.3 - 1) < 1e-6, a["damping_coefficient"]; assert a["restitution"] == float(sys.argv[2])' "$work/e.h5" "$e"; then
  passed=$((passed + 1))
else
  fail "pack --damping-coefficient: the file's restitution and damping_coefficient: $(tail -3 "$err")"
fi
# --checkpoint on the --output path: the run wrote the packing, then removed it as its checkpoint.
echo "a file to keep" >"$work/keep.h5"
expect_error 2 "--checkpoint" pack --n 300 --pressure 1e5 --quiet -o "$work/keep.h5" --checkpoint "$work/keep.h5"
if [ "$(cat "$work/keep.h5")" = "a file to keep" ]; then passed=$((passed + 1)); else fail "pack clobbered $work/keep.h5"; fi
# A gas that cannot be made (3D phi_init 0.7399, far above jamming) is bad input naming --phi-init,
# as simulate's random addition says; it blew up in the gas's relaxation (exit 3).
expect_error 2 "--phi-init: the frictionless gas at phi 0.7399 could not be made" pack --n 100 --pressure 1e4 --phi-init 0.7399 --quiet -o "$work/keep.h5"
if [ "$(cat "$work/keep.h5")" = "a file to keep" ] && [ "$(ls "$work" | grep -c keep)" -eq 1 ]; then passed=$((passed + 1)); else fail "pack at phi_init 0.7399 touched $work/keep.h5: $(ls "$work")"; fi
# A binary file read as a LAMMPS data file: one printable line, not the file's raw bytes.
head -c 4000 /dev/urandom | tr -d '\n' >"$work/noise.data"
expect_error 2 "noise.data" export "$work/noise.data" -o "$work/x.xyz" --format xyz
if LC_ALL=C grep -q -P '[^\x20-\x7e]' "$err"; then fail "export of a binary file printed non-printable bytes"; else passed=$((passed + 1)); fi
expect_error 2 "is a directory" export "$work" -o "$work/x.xyz" --format xyz
printf '\x89HDF\r\n\x1a\n' >"$work/fake.h5data"
expect_error 2 "fake.h5data" bench --dim 3 --packing "$work/fake.h5data" --steps 10  # an HDF5 signature, no packing
rm -rf "${work:?}"/*

# pack: a run killed with SIGKILL after a checkpoint, resumed (on another thread count), writes
# the same bytes as an uninterrupted run; the summary JSON parses; info reads the result.
pack_args=(pack --n 800 --mu 0.3 --pressure 5e5 --inertial-number 1e-3 --quiet --seed 4)
if OMP_NUM_THREADS=1 "$granjam" "${pack_args[@]}" -o "$work/whole.h5" --json >"$out" 2>"$err" &&
  "$python" -c '
import json, sys
d = json.load(open(sys.argv[1]))
r = d["ladder"][0]
assert d["protocol"] == "pressure" and len(d["ladder"]) == 1, d
assert abs(r["pressure"] - 5e5) < 0.01 * 5e5 and r["force_residual"] < 1e-4 and r["kinetic_ratio"] < 1e-12, r
assert 0.5 < r["phi"] < 0.66 and 3.5 < r["z"] < 6.5, r
' "$out" && "$granjam" info "$work/whole.h5" --json >"$out" 2>>"$err"; then
  passed=$((passed + 1))
else
  fail "pack --json: $(cat "$err") $(head -c 300 "$out")"
fi
OMP_NUM_THREADS=1 "$granjam" "${pack_args[@]}" -o "$work/killed.h5" --checkpoint-every 0.05 2>"$err" &
pid=$!
for _ in $(seq 200); do
  [ -s "$work/killed.h5.checkpoint" ] && break
  sleep 0.1
done
sleep 0.3
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
# Another --seed or --phi-init than the checkpoint's gas is refused (format 4; before, the run went
# on from the old gas and wrote the new seed into the file), and the checkpoint stays usable.
other_seed=(pack --n 800 --mu 0.3 --pressure 5e5 --inertial-number 1e-3 --quiet --seed 5)
other_phi=("${pack_args[@]}" --phi-init 0.5)
expect_error 2 "the checkpoint's gas was made with --n 800 --seed 4" "${other_seed[@]}" -o "$work/killed.h5" --resume
expect_error 2 "--resume" "${other_phi[@]}" -o "$work/killed.h5" --resume
if [ -e "$work/killed.h5" ]; then
  fail "pack finished before it could be killed (or left an output when killed)"
elif ! OMP_NUM_THREADS=2 "$granjam" "${pack_args[@]}" -o "$work/killed.h5" --checkpoint-every 0.05 --resume \
    --json >"$out" 2>"$err"; then
  fail "pack --resume: $(cat "$err")"
elif ! cmp -s "$work/whole.h5" "$work/killed.h5"; then
  fail "pack --resume after SIGKILL wrote other bytes than an uninterrupted run"
elif [ -e "$work/killed.h5.checkpoint" ]; then
  fail "pack left its checkpoint after finishing"
elif ! "$python" -c '
import json, sys
d = json.load(open(sys.argv[1]))
# The killed leg ran at least until its first checkpoint (0.05 s): the total counts it.
assert d["resumed"] and d["wall_seconds"] >= d["wall_seconds_this_process"] + 0.04, d
' "$out" 2>>"$err"; then
  fail "pack --resume: the summary does not count the killed leg's wall time: $(cat "$err")"
else
  passed=$((passed + 1))
fi
# pack stopped by SIGTERM (a batch scheduler's warning before SIGKILL) or SIGINT: it checkpoints
# after the current interval and exits with 128 + the signal, writing no output; before, the
# default action lost the work since the last checkpoint (here none: --checkpoint-every 1000).
# The resume writes the bytes of the uninterrupted run.
for signal in TERM INT; do
  # Job control on: a background job of a script starts with SIGINT ignored, which pack keeps.
  set -m
  OMP_NUM_THREADS=1 "$granjam" "${pack_args[@]}" -o "$work/stopped_$signal.h5" --checkpoint-every 1000 2>"$err" &
  pid=$!
  set +m
  sleep 1
  kill -s "$signal" "$pid"
  wait "$pid"
  rc=$?
  code=$([ "$signal" = TERM ] && echo 143 || echo 130)
  if [ "$rc" != "$code" ] || ! grep -q "stopped by SIG$signal at step [0-9]" "$err"; then
    fail "pack on SIG$signal: exit $rc (expected $code): $(cat "$err")"
  elif [ -e "$work/stopped_$signal.h5" ] || [ ! -s "$work/stopped_$signal.h5.checkpoint" ]; then
    fail "pack on SIG$signal: wrote an output, or no checkpoint: $(ls "$work")"
  else
    passed=$((passed + 1))
  fi
done
# --check --resume reads the checkpoint as the resume would, and runs nothing: a good one passes,
# one of another gas or with a flipped byte is refused (before, --check never read it).
# It says where the checkpoint stands: its rung, stage and step, as text and as JSON.
if ! "$granjam" "${pack_args[@]}" -o "$work/stopped_INT.h5" --resume --check >"$out" 2>"$err"; then
  fail "pack --check --resume refused a good checkpoint: $(cat "$err")"
elif ! grep -q "stopped_INT.h5.checkpoint' resumes with these options: rung 1/1 (target 5e+05 Pa) [a-z]*, 0 rung(s) done: .* step [1-9]" "$out"; then
  fail "pack --check --resume does not say where the checkpoint stands: $(cat "$out")"
elif ! "$granjam" "${pack_args[@]}" -o "$work/stopped_INT.h5" --resume --check --json >"$out" 2>"$err" || ! "$python" -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["resumable"] and d["stage"] in ("compression", "relaxation") and d["steps"] > 0 and d["rungs"] == 1, d
assert d["target_pressure"] == 5e5 and 0.5 < d["phi"] < 0.7, d
# The rung under way is the first: its account holds every step so far.
assert d["rung_step_account_complete"] and d["rung_steps_compressing"] + d["rung_steps_at_rest"] == d["steps"], d
' "$out"; then
  fail "pack --check --resume --json: $(cat "$err") $(head -c 300 "$out")"
else
  passed=$((passed + 1))
fi
expect_error 2 "the checkpoint's gas was made with" "${other_seed[@]}" -o "$work/stopped_INT.h5" --resume --check
"$python" -c '
import sys
p = sys.argv[1]
b = bytearray(open(p, "rb").read())
b[len(b) // 2] ^= 1
open(p, "wb").write(b)
' "$work/stopped_INT.h5.checkpoint"
expect_error 2 "SHA-256 does not match" "${pack_args[@]}" -o "$work/stopped_INT.h5" --resume --check
[ -e "$work/stopped_INT.h5" ] && fail "pack --check --resume wrote an output"
# Started with SIGINT ignored (a script's background job without job control), pack leaves it
# ignored: it is not stopped by a terminal's Ctrl-C meant for the foreground.
OMP_NUM_THREADS=1 "$granjam" "${pack_args[@]}" -o "$work/ignored.h5" --checkpoint-every 1000 2>"$err" &
pid=$!
sleep 0.5
if ! kill -s INT "$pid"; then
  fail "pack ended before the SIGINT meant to be ignored"
elif ! wait "$pid" || ! cmp -s "$work/whole.h5" "$work/ignored.h5"; then
  fail "pack started with SIGINT ignored was stopped by it: $(cat "$err")"
else
  passed=$((passed + 1))
fi
if ! OMP_NUM_THREADS=2 "$granjam" "${pack_args[@]}" -o "$work/stopped_TERM.h5" --resume 2>"$err" >/dev/null; then
  fail "pack --resume after SIGTERM: $(cat "$err")"
elif ! cmp -s "$work/whole.h5" "$work/stopped_TERM.h5"; then
  fail "pack --resume after SIGTERM wrote other bytes than an uninterrupted run"
else
  passed=$((passed + 1))
fi
# pack that reaches --max-steps: the output keeps what it held (it was overwritten with the
# unconverged state), the last state goes to OUTPUT.unconverged.h5 with static_reached = 0, and the
# checkpoint at the cap resumes with a larger --max-steps (it was refused: max_steps was part of the
# settings a resume must match) to the bytes of a run given that budget from the start. A resume
# with another setting names it.
nc_args=(pack --n 150 --mu 0.3 --pressure 1e6 --inertial-number 1e-3 --quiet --seed 3)
if OMP_NUM_THREADS=1 "$granjam" "${nc_args[@]}" --max-steps 2000000 -o "$work/nc_whole.h5" 2>"$err" >/dev/null; then
  cp "$work/nc_whole.h5" "$work/nc.h5"
  OMP_NUM_THREADS=1 "$granjam" "${nc_args[@]}" --max-steps 5000 --checkpoint-every 0.05 -o "$work/nc.h5" >"$out" 2>"$err"
  rc=$?
  if [ "$rc" -ne 4 ] || ! grep -q "nothing was written to '$work/nc.h5': the last state is in '$work/nc.h5.unconverged.h5'" "$err"; then
    fail "pack at --max-steps: exit $rc, $(cat "$err")"
  elif ! cmp -s "$work/nc.h5" "$work/nc_whole.h5"; then
    fail "pack at --max-steps overwrote the good packing in its output"
  elif ! "$python" -c '
import h5py, sys
f = h5py.File(sys.argv[1], "r")
assert f.attrs["static_reached"] == 0 and f.attrs["steps"] == 5000, dict(f.attrs)
' "$work/nc.h5.unconverged.h5" 2>>"$err" || [ ! -s "$work/nc.h5.checkpoint" ]; then
    fail "pack at --max-steps: no unconverged state or no checkpoint: $(cat "$err"; ls "$work")"
  else
    passed=$((passed + 1))
  fi
  rm "$work/nc.h5"
  expect_error 2 "the checkpoint was written with --inertial-number 0.001, not 0.002" \
    pack --n 150 --mu 0.3 --pressure 1e6 --inertial-number 2e-3 --quiet --seed 3 -o "$work/nc.h5" --resume
  if OMP_NUM_THREADS=2 "$granjam" "${nc_args[@]}" --max-steps 2000000 --resume -o "$work/nc.h5" >/dev/null 2>"$err" &&
    cmp -s "$work/nc.h5" "$work/nc_whole.h5" && [ ! -e "$work/nc.h5.checkpoint" ]; then
    passed=$((passed + 1))
  else
    fail "pack --resume with a larger --max-steps: $(cat "$err"), not the uninterrupted run's bytes, or a checkpoint left"
  fi
else
  fail "pack ${nc_args[*]}: $(cat "$err")"
fi
# A --jamming resume past rung 0 needs rung 0's file (the output is the lowest rung): without it
# the resume is refused at once, naming --resume (it failed with 'cannot open' only after the rest of the
# ladder was computed).
jam_args=(pack --n 150 --mu 0.3 --jamming --ladder 1e6,2e6 --inertial-number 1e-3 --quiet)
OMP_NUM_THREADS=1 "$granjam" "${jam_args[@]}" --max-steps 35000 -o "$work/jr.h5" >/dev/null 2>"$err"
rc=$?
if [ "$rc" -eq 4 ] && [ -s "$work/jr.h5.rung0.h5" ] && [ -s "$work/jr.h5.checkpoint" ] && grep -q "rung files" "$err"; then
  rm "$work/jr.h5.rung0.h5"
  expect_error 2 "--resume: the checkpoint is past rung 0, and its packing '$work/jr.h5.rung0.h5'" \
    "${jam_args[@]}" --max-steps 100000 -o "$work/jr.h5" --resume
  if grep -q "rerun without --resume" "$err" && [ ! -e "$work/jr.h5" ] && [ -z "$(ls "$work" | grep jr.h5.rung1)" ]; then
    passed=$((passed + 1))
  else
    fail "a --jamming resume without rung 0: $(cat "$err"; ls "$work")"
  fi
else
  fail "pack --jamming at --max-steps past rung 0: exit $rc, $(cat "$err"; ls "$work")"
fi
rm -f "$work"/nc* "$work"/jr.h5*
# pack --jamming: a ladder of static packings at increasing measured pressure, the jamming point
# extrapolated, the lowest rung written with the ladder as /protocol series (h5py reads them).
if OMP_NUM_THREADS=1 "$granjam" pack --n 200 --mu inf --jamming --inertial-number 1e-3 --quiet --json \
    -o "$work/jam.h5" >"$out" 2>"$err" &&
  "$python" -c '
import json, sys, h5py
d = json.load(open(sys.argv[1]))
lad = d["ladder"]
assert d["protocol"] == "jamming" and len(lad) == 4, d
p = [r["pressure"] for r in lad]
assert all(a < b for a, b in zip(p, p[1:])), p
assert all(r["pressure"] > 0.99 * r["target_pressure"] and r["force_residual"] < 1e-4 for r in lad), lad
assert 3.0 < d["z_c"] < 5.0 and 0.5 < d["phi_c"] < 0.64 and d["z_c_error"] >= 0, d
f = h5py.File(sys.argv[2], "r")
assert list(f["protocol/ladder_pressure"][()]) == p and f.attrs["protocol"] == "jamming"
assert f.attrs["z_c"] == d["z_c"] and abs(f.attrs["pressure"] - p[0]) < 1e-9 * p[0]
' "$out" "$work/jam.h5" && [ -z "$(ls "$work" | grep rung)" ]; then
  passed=$((passed + 1))
else
  fail "pack --jamming: $(cat "$err") $(head -c 300 "$out")"
fi
expect_error 2 "--resume" pack --n 800 --mu 0.5 --pressure 5e5 --quiet -o "$work/other.h5" --checkpoint "$work/whole.h5" --resume
rm -rf "$work"

# theory: the paper's predictions as JSON (exact end points, mu = inf and lambda = inf as "inf",
# phi null in 2D), tables as arrays and as CSV; bad input names the option.
mkdir -p "$work"
if "$granjam" theory --dim 3 --mu 0 --json >"$out" 2>"$err" &&
  "$python" -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["dim"] == 3 and d["z"] == 6 and d["lambda"] == "inf" and d["kappa"] == 3.43 and d["kappa_source"] == "paper", d
assert abs(d["phi"] - 0.634) < 5e-4 and abs(d["sliding_fraction"] - 2 / 3) < 1e-12 and d["eta"] == 1, d
' "$out" && "$granjam" theory --dim 3 --mu inf --json >"$out" 2>"$err" &&
  "$python" -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["z"] == 4 and d["mu"] == "inf" and d["lambda"] == 1 and d["sliding_fraction"] == 0, d
' "$out" && "$granjam" theory --dim 2 --mu 0.3 --json >"$out" 2>"$err" &&
  "$python" -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["kappa"] == 3.8 and d["phi"] is None and abs(d["z"] - 3.142) < 5e-4 and abs(d["isostatic_bound"] - 3.390) < 5e-4, d
assert d["isostatic_margin"] < 0 and d["lambda"] == 1, d
' "$out" && "$granjam" theory --dim 3 --kappa 3.43 --mu 0.1 >"$out" 2>"$err" && grep -q "^  isostatic margin" "$out"; then
  passed=$((passed + 1))
else
  fail "theory --json: $(cat "$err") $(head -c 300 "$out")"
fi
if "$granjam" theory --dim 3 --table mu --mu-min 1e-4 --mu-max 1e4 --points 81 --csv "$work/z.csv" --json >"$out" 2>"$err" &&
  "$python" -c '
import csv, json, sys
d = json.load(open(sys.argv[1]))
t = d["data"]
assert d["table"] == "mu" and d["points"] == 81 and d["columns"][:3] == ["mu", "z", "phi"], d["columns"]
assert all(len(t[c]) == 81 for c in d["columns"]) and t["mu"][0] == 1e-4 and t["mu"][-1] == 1e4 and t["mu"][40] == 1
assert all(a > b for a, b in zip(t["z"], t["z"][1:])) and 4 < t["z"][-1] < t["z"][0] < 6
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == 81 and abs(float(rows[40]["z"]) - t["z"][40]) < 1e-15 and list(rows[0]) == d["columns"]
' "$out" "$work/z.csv" &&
  "$granjam" theory --dim 2 --table u --mu 0.3 --points 11 --json >"$out" 2>"$err" &&
  "$python" -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["columns"] == ["u", "p_inf", "cdf_inf", "collapse"] and len(d["data"]["u"]) == 11 and d["lambda"] == 1, d
assert d["data"]["collapse"] == d["data"]["p_inf"]
' "$out" && "$granjam" theory --dim 2 --table theta --points 5 >"$out" 2>"$err" && grep -q "theta  *g  *p_less" "$out" &&
  [ "$(grep -c . "$out")" -eq 7 ]; then
  passed=$((passed + 1))
else
  fail "theory --table: $(cat "$err") $(head -c 300 "$out")"
fi
expect_error 2 "--dim" theory --dim 4 --mu 0.1
expect_error 2 "--kappa" theory --kappa 0 --mu 0.1
expect_error 2 "--kappa" theory --kappa -3 --mu 0.1
expect_error 2 "--mu" theory --mu -0.1
expect_error 2 "--mu" theory --mu nan
expect_error 2 "--mu" theory
expect_error 2 "--mu" theory --table mu --mu 0.3
expect_error 2 "--mu" theory --table u --mu 0
expect_error 2 "--points" theory --table mu --points 1
expect_error 2 "--points" theory --mu 0.3 --points 10
expect_error 2 "--mu-min" theory --table mu --mu-min 10 --mu-max 1
expect_error 2 "--mu-min" theory --table mu --mu-min 0
expect_error 2 "--mu-min" theory --mu 0.3 --mu-min 1e-3
expect_error 2 "--table" theory --table z
expect_error 2 "--csv" theory --table mu --csv /nonexistent/dir/z.csv
if [ -n "$(ls "$work" | grep -v '^z.csv$')" ]; then fail "theory left files: $(ls "$work")"; else passed=$((passed + 1)); fi
rm -rf "$work"

# The same seed gives the same bits; another thread count too.
# Each run's exit code counts (a pipe into grep had hidden it).
sim=(simulate --n 400 --steps 300 --json --quiet)
if "$granjam" "${sim[@]}" --threads 1 >"$out" 2>"$err" && a=$(grep -v -E 'wall_seconds|per_second' "$out") &&
  "$granjam" "${sim[@]}" --threads 2 >"$out" 2>>"$err" && b=$(grep -v -E 'wall_seconds|per_second' "$out") &&
  [ "$a" = "$b" ] && [ -n "$a" ]; then
  passed=$((passed + 1))
else
  fail "simulate failed, or differs between 1 and 2 threads: $(tail -n 2 "$err")"
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
