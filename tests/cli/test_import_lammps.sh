#!/usr/bin/env bash
# granjam import on packings LAMMPS makes in the test itself (Debian's lammps, `lmp`; .ci/run
# installs it with apt-get): a 3D frictional packing of 200 spheres (mu = 0.5) and a 2D
# bidisperse one of 300 (mu = 0.3, dimension 2, z = 0), compressed with fix deform and relaxed
# with fix viscous, then `run 0` writes a dump custom of the atoms and a dump local of
# compute property/local patom1 patom2 + compute pair/local fx fy fz p1 p2 p3 (%.17g).
# granjam's z_all, phi and contact pressure of the imported packing are compared with LAMMPS's
# own computes (contact/atom, the volume, compute pressure NULL virial); the same atoms dumped
# with unwrapped coordinates (xu yu zu) give the same packing; a state dumped mid-compression
# is reported as not static; granjam info reads the files unchanged. Skipped (exit 77) when
# lmp cannot be found.
# Usage: test_import_lammps.sh PATH/TO/granjam
set -u
granjam=$1
source "$(dirname "$0")/cli_lib.sh"
require_program lmp lammps "the import of real LAMMPS output"
compare="$python $(dirname "$0")/import_compare.py"

# Shared by both runs: the computes LAMMPS measures with (phi is defined by each run) and the
# snapshot: run 0 with the two dumps the import reads, files named after ${snap}.
cat >"$work/computes.lmp" <<'LMP'
compute cn all contact/atom
compute zsum all reduce sum c_cn
compute pv all pressure NULL virial
compute pl all property/local patom1 patom2
compute pf all pair/local fx fy fz p1 p2 p3
variable zall equal c_zsum/atoms
thermo_style custom step atoms press c_pv v_phi v_zall
LMP
cat >"$work/snapshot.lmp" <<'LMP'
dump sa all custom 1 ${snap}_atoms.dump id type x y z ix iy iz radius mass vx vy vz omegax omegay omegaz
dump_modify sa format float %.17g
dump sc all local 1 ${snap}_pairs.dump c_pl[1] c_pl[2] c_pf[1] c_pf[2] c_pf[3] c_pf[4] c_pf[5] c_pf[6]
dump_modify sc format float %.17g
run 0
print "CHECK ${snap} zall $(v_zall:%.17g) phi $(v_phi:%.17g) p $(c_pv:%.17g)"
write_data ${snap}.data
undump sa
undump sc
LMP

cat >"$work/in.3d" <<'LMP'
variable N  equal 200
variable d  equal 1e-4
variable L0 equal (v_N*PI/6*v_d^3/0.35)^(1/3)
variable Lf equal (v_N*PI/6*v_d^3/0.64)^(1/3)
units      si
atom_style sphere
dimension  3
boundary   p p p
comm_modify vel yes
region     box block 0 ${L0} 0 ${L0} 0 ${L0}
create_box 1 box
create_atoms 1 random ${N} 4321 NULL
set type 1 diameter ${d}
set type 1 density 2500
neighbor 2e-5 bin
pair_style soft $(1.05*v_d)
pair_coeff * * 1e-9
min_modify dmax 1e-6
minimize 0 0 5000 50000
reset_timestep 0
pair_style granular
pair_coeff * * hertz/material 70e9 0.5 0.2 tangential mindlin NULL 1.0 0.5 damping tsuji
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere
fix 2 all deform 1 x final 0 ${Lf} y final 0 ${Lf} z final 0 ${Lf}
fix 3 all viscous 1e-4
timestep 1e-8
variable phi equal v_N*PI/6*v_d^3/vol
include computes.lmp
thermo 1000
run 9000
# Mid-compression (still deforming, grains moving): not static.
variable snap string dyn
include snapshot.lmp
run 1000
unfix 2
run 10000
unfix 3
# The same atoms also with unwrapped coordinates.
dump u all custom 1 3d_atoms_u.dump id type xu yu zu radius mass
dump_modify u format float %.17g
variable snap string 3d
include snapshot.lmp
LMP

cat >"$work/in.2d" <<'LMP'
variable N  equal 300
variable d1 equal 1e-4
variable d2 equal 1.4e-4
variable A  equal 0.5*v_N*PI/4*(v_d1^2+v_d2^2)
variable L0 equal sqrt(v_A/0.4)
variable Lf equal sqrt(v_A/0.86)
units si
atom_style sphere
dimension 2
boundary p p p
comm_modify vel yes
region box block 0 ${L0} 0 ${L0} -1e-4 1e-4
create_box 1 box
create_atoms 1 random ${N} 777 NULL
group big id <= 150
set type 1 diameter ${d1}
set group big diameter ${d2}
set type 1 density 2500
neighbor 2e-5 bin
pair_style soft $(1.05*v_d2)
pair_coeff * * 1e-9
fix e2 all enforce2d
min_modify dmax 1e-6
minimize 0 0 5000 50000
reset_timestep 0
pair_style granular
pair_coeff * * hertz/material 70e9 0.5 0.2 tangential mindlin NULL 1.0 0.3 damping tsuji
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere disc
fix 2 all deform 1 x final 0 ${Lf} y final 0 ${Lf}
fix 3 all viscous 1e-4
fix e2 all enforce2d
timestep 1e-8
run 10000
unfix 2
run 20000
unfix 3
variable phi equal v_A/vol
include computes.lmp
variable snap string 2d
include snapshot.lmp
LMP

for run in 3d 2d; do
  (cd "$work" && lmp -in "in.$run" -log "log.$run" -screen none) >"$err" 2>&1 ||
    fail "LAMMPS run $run failed: $(tail -5 "$work/log.$run")"
done

if "$granjam" import lammps "$work/3d_atoms.dump" "$work/3d_pairs.dump" --mu 0.5 --youngs-modulus 70e9 --poisson 0.2 \
    --restitution 0.5 -o "$work/lammps3d.h5" --json >"$work/3d.json" 2>"$err" &&
  $compare "$work/3d.json" "$work/log.3d" 3d --code LAMMPS --static yes --max-normal-sine 1e-12 --max-residual 1e-6; then
  passed=$((passed + 1))
else
  fail "3D LAMMPS packing: $(cat "$err") $(head -c 800 "$work/3d.json")"
fi
# Unwrapped coordinates (no image flags) give the same packing.
if "$granjam" import lammps "$work/3d_atoms_u.dump" "$work/3d_pairs.dump" --mu 0.5 -o "$work/lammps3d_u.h5" --json >"$out" 2>"$err" &&
  $python - "$work/3d.json" "$out" "$work/lammps3d.h5" "$work/lammps3d_u.h5" <<'PY'
import json, sys, h5py, numpy as np
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for k in ("n", "contacts", "z", "z_all", "phi"):
    assert a[k] == b[k], (k, a[k], b[k])
assert abs(a["pressure"] - b["pressure"]) < 1e-12 * a["pressure"], (a["pressure"], b["pressure"])
with h5py.File(sys.argv[3], "r") as f, h5py.File(sys.argv[4], "r") as g:
    L = f["box/lengths"][()]
    d = f["particles/position"][()] - g["particles/position"][()]
    d -= L * np.round(d / L)
    assert np.abs(d).max() < 1e-15, np.abs(d).max()
    assert (f["contacts/pairs"][()] == g["contacts/pairs"][()]).all()
PY
then
  passed=$((passed + 1))
else
  fail "unwrapped coordinates: $(cat "$err") $(head -c 400 "$out")"
fi
# granjam info and analyze read the imported packing unchanged; info measures the same numbers.
if "$granjam" info "$work/lammps3d.h5" --verify --json >"$out" 2>"$err" &&
  $python - "$out" "$work/3d.json" <<'PY'
import json, sys
i, j = (json.load(open(p)) for p in sys.argv[1:])
assert i["checksum"]["ok"], i["checksum"]
for k in ("z", "z_all", "phi", "pressure", "force_residual", "torque_residual"):
    assert i[k] == j[k], (k, i[k], j[k])
PY
  "$granjam" analyze "$work/lammps3d.h5" --out "$work/an" >/dev/null 2>>"$err" && [ -s "$work/an/summary.json" ]
then
  passed=$((passed + 1))
else
  fail "info on the imported LAMMPS packing: $(cat "$err") $(head -c 400 "$out")"
fi
# Mid-compression: the check says it was not static.
if "$granjam" import lammps "$work/dyn_atoms.dump" "$work/dyn_pairs.dump" --mu 0.5 -o "$work/dyn.h5" --json >"$out" 2>"$err" &&
  $python -c '
import json, sys; j = json.load(open(sys.argv[1]))
assert not j["static"] and j["force_residual"] > 1e-3, j
print("  mid-compression: force residual %.3g, static %s" % (j["force_residual"], j["static"]))' "$out"; then
  passed=$((passed + 1))
else
  fail "mid-compression state: $(cat "$err") $(head -c 400 "$out")"
fi
# 2D (dimension 2, z = 0): granjam dim 2.
if "$granjam" import lammps "$work/2d_atoms.dump" "$work/2d_pairs.dump" --mu 0.3 -o "$work/lammps2d.h5" --json >"$work/2d.json" 2>"$err" &&
  $compare "$work/2d.json" "$work/log.2d" 2d --code LAMMPS --dim 2 --static yes --max-normal-sine 1e-12 &&
  "$granjam" info "$work/lammps2d.h5" --json >"$out" 2>>"$err" &&
  $python -c 'import json, sys; assert json.load(open(sys.argv[1]))["dim"] == 2' "$out"; then
  passed=$((passed + 1))
else
  fail "2D LAMMPS packing: $(cat "$err") $(head -c 800 "$work/2d.json")"
fi
# LAMMPS's write_data of the same state as the grains: the same packing (2D: dim 2 from z = 0).
for d in 3d 2d; do
  if "$granjam" import lammps "$work/$d.data" "$work/${d}_pairs.dump" --mu 0.5 -o "$work/data_$d.h5" --json >"$out" 2>"$err" &&
    $python - "$work/$d.json" "$out" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a["dim"] == b["dim"] and a["n"] == b["n"] and a["contacts"] == b["contacts"] and a["z_all"] == b["z_all"], (a, b)
for k in ("phi", "pressure"):
    assert abs(a[k] - b[k]) < 1e-12 * a[k], (k, a[k], b[k])
assert b["timestep"] == a["timestep"], b["timestep"]
PY
  then
    passed=$((passed + 1))
  else
    fail "import of LAMMPS's write_data ($d): $(cat "$err") $(head -c 400 "$out")"
  fi
done
# A LAMMPS dump cut short is rejected naming the file and line; nothing is written.
head -c 5000 "$work/3d_atoms.dump" >"$work/cut.dump"
line=$(($(wc -l <"$work/cut.dump") + 1))
expect_error 2 "cut.dump: line $line: " import lammps "$work/cut.dump" "$work/3d_pairs.dump" --mu 0.5 -o "$work/cut.h5"
if [ -e "$work/cut.h5" ]; then fail "a failed import wrote cut.h5"; else passed=$((passed + 1)); fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
