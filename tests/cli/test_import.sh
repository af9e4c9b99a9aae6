#!/usr/bin/env bash
# Command-line contract of granjam import on hand-made sources (no LAMMPS needed): a simple
# cubic lattice of 64 grains, every bond loaded by the same normal force (static by symmetry),
# written as a LAMMPS dump custom + dump local (image flags, listed pairs that do not touch), as
# LIGGGHTS pair/gran/local output, as the YADE CSV tables of docs/import.md and, through granjam
# export, as a LAMMPS data file. Every route gives the same packing numbers; granjam info,
# info --verify and analyze read the result unchanged. Malformed and truncated files, missing
# constants and bad options exit 2 with one line naming the file and line (or the option) and
# write nothing.
# Usage: test_import.sh PATH/TO/granjam
set -u
granjam=$1
source "$(dirname "$0")/cli_lib.sh"

$python - "$work" <<'PY' || fail "generating the sources"
import itertools, sys
import numpy as np
work = sys.argv[1]
k, a, r, f = 4, 1e-4, 0.51e-4, 0.02           # spacing, radius, bond force [N]
L = k * a
ids = {}
pos = []
for n, (i, j, l) in enumerate(itertools.product(range(k), repeat=3)):
    ids[(i, j, l)] = n + 1
    pos.append(((i + 0.5) * a, (j + 0.5) * a, (l + 0.5) * a))
pos = np.array(pos)
img = np.zeros((len(pos), 3), dtype=int)
img[::5, 0] = 1; img[::7, 1] = -2              # some grains written one or two boxes away
shown = pos - img * L                          # x + ix L is the unwrapped position
bonds, diag = [], []
for (i, j, l), n in ids.items():
    for d in ((1, 0, 0), (0, 1, 0), (0, 0, 1)):
        m = ids[((i + d[0]) % k, (j + d[1]) % k, (l + d[2]) % k)]
        bonds.append((n, m, -f * np.array(d, float)))   # force on n, pushed away from m
    diag.append((n, ids[((i + 1) % k, (j + 1) % k, l)]))  # listed, not touching
g = lambda v: "%.17g" % v
def head(step, count, kind, cols):
    return (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF {kind}\n{count}\nITEM: BOX BOUNDS pp pp pp\n"
            + f"0 {g(L)}\n" * 3 + f"ITEM: {'ATOMS' if kind == 'ATOMS' else 'ENTRIES'} {cols}\n")
mass = 4 / 3 * np.pi * r**3 * 2500
with open(f"{work}/atoms.dump", "w") as o:
    for step in (0, 1000):                     # two frames: the last is imported by default
        o.write(head(step, len(pos), "ATOMS", "id type x y z ix iy iz radius mass vx vy vz omegax omegay omegaz"))
        for n in range(len(pos)):
            o.write(" ".join([str(n + 1), "1"] + [g(v) for v in shown[n]] + [str(v) for v in img[n]]
                             + [g(r), g(mass)] + ["0"] * 6) + "\n")
with open(f"{work}/pairs.dump", "w") as o:     # compute property/local patom1 patom2 + pair/local fx fy fz p1 p2 p3
    for step in (0, 1000):
        o.write(head(step, len(bonds) + len(diag), "ENTRIES", "c_pl[1] c_pl[2] c_pf[1] c_pf[2] c_pf[3] c_pf[4] c_pf[5] c_pf[6]"))
        for n, m, fv in bonds:
            o.write(f"{n} {m} " + " ".join(g(v) for v in fv) + " 0 0 0\n")
        for n, m in diag:
            o.write(f"{n} {m} 0 0 0 0 0 0\n")
with open(f"{work}/liggghts.dump", "w") as o:  # compute pair/gran/local id force: id1 id2 periodic fx fy fz
    o.write(head(1000, len(bonds), "ENTRIES", "c_pgl[1] c_pgl[2] c_pgl[3] c_pgl[4] c_pgl[5] c_pgl[6]"))
    for n, m, fv in bonds:
        o.write(f"{n} {m} 0 " + " ".join(g(v) for v in fv) + "\n")
with open(f"{work}/bodies.csv", "w") as o:     # YADE: ids from 0, positions unwrapped
    o.write(f"# YADE export\n# cell {g(L)} {g(L)} {g(L)}\n# mu 0.4\n# count {len(pos)}\nid,x,y,z,radius,mass\n")
    for n in range(len(pos)):
        o.write(",".join([str(n)] + [g(v) for v in shown[n]] + [g(r), g(mass)]) + "\n")
with open(f"{work}/interactions.csv", "w") as o:  # normalForce, shearForce: on id2
    o.write(f"# count {len(bonds)}\nid1,id2,normalForce_x,normalForce_y,normalForce_z,shearForce_x,shearForce_y,shearForce_z\n")
    for n, m, fv in bonds:
        o.write(",".join([str(n - 1), str(m - 1)] + [g(-v) for v in fv] + ["0", "0", "0"]) + "\n")
PY

# check_import JSON: the lattice's numbers.
check_lattice() {
  $python - "$1" <<'PY'
import json, math, sys
j = json.load(open(sys.argv[1]))
assert j["dim"] == 3 and j["n"] == 64 and j["contacts"] == 192, j
assert j["contacts_geometric"] == 192 and j["contacts_missing"] == 0, j
assert j["static"] is True and j["force_residual"] < 1e-12 and j["torque_residual"] < 1e-12, j
assert abs(j["z_all"] - 6) < 1e-12 and abs(j["z"] - 6) < 1e-12, j
phi = 64 * 4 / 3 * math.pi * 0.51e-4**3 / 4e-4**3
assert abs(j["phi"] - phi) < 1e-12 * phi, (j["phi"], phi)
p = 192 * 1e-4 * 0.02 / 4e-4**3 / 3       # Love-Weber: sum r F / (3 V)
assert abs(j["pressure"] - p) < 1e-9 * p, (j["pressure"], p)
PY
}

# LAMMPS: dump custom (last of two frames) + dump local with the default column meanings.
if "$granjam" import lammps "$work/atoms.dump" "$work/pairs.dump" --mu 0.4 --youngs-modulus 70e9 --poisson 0.2 \
    -o "$work/lattice.h5" --json >"$out" 2>"$err" && check_lattice "$out" &&
  $python -c '
import json, sys; j = json.load(open(sys.argv[1]))
assert j["timestep"] == 1000 and j["contacts_listed"] == 256 and j["listed_not_touching"] == 64, j
assert j["listed_not_touching_with_force"] == 0 and j["warnings"] == [], j
assert j["normal_misalignment"] < 1e-12, j' "$out"; then
  passed=$((passed + 1))
else
  fail "import lammps: $(cat "$err") $(head -c 600 "$out")"
fi
# The packing file: attributes of the import, read unchanged by info (--verify) and analyze.
if "$granjam" info "$work/lattice.h5" --verify --json >"$out" 2>"$err" && check_lattice_info=1 &&
  $python - "$out" "$work/lattice.h5" <<'PY'
import json, sys, h5py
j = json.load(open(sys.argv[1]))
assert j["checksum"]["ok"] and j["n"] == 64 and j["contacts"] == 192 and abs(j["z_all"] - 6) < 1e-12, j
with h5py.File(sys.argv[2], "r") as f:
    a = f.attrs
    assert a["dim"] == 3 and a["mu"] == 0.4 and a["youngs_modulus"] == 70e9 and a["poisson_ratio"] == 0.2, dict(a)
    assert abs(a["shear_modulus"] - 70e9 / 2.4) < 1, a["shear_modulus"]
    assert a["source"] == "granjam import lammps" and a["import_format"] == "lammps" and a["import_timestep"] == 1000
    assert a["static_reached"] == 1 and a["import_contacts_missing"] == 0 and a["import_listed_not_touching"] == 64
    assert list(f["particles/id"][:3]) == [0, 1, 2]               # LAMMPS id - 1
    x = f["particles/position"][()]
    assert (x >= 0).all() and (x < 4e-4).all()                     # image flags applied and wrapped
    assert abs(x[5][0] - 0.5e-4) < 1e-18 and abs(x[7][1] - 1.5e-4) < 1e-18, (x[5], x[7])
PY
then
  passed=$((passed + 1))
else
  fail "info on the imported packing: $(cat "$err") $(head -c 600 "$out")"
fi
if "$granjam" analyze "$work/lattice.h5" --out "$work/an" --json >"$out" 2>"$err" &&
  $python -c 'import json, sys; j = json.load(open(sys.argv[1])); assert j["groups"][0]["mu"] == 0.4, j["groups"]' "$out"; then
  passed=$((passed + 1))
else
  fail "analyze on the imported packing: $(cat "$err") $(head -c 300 "$out")"
fi
# Text report.
if "$granjam" import lammps "$work/atoms.dump" "$work/pairs.dump" --mu 0.4 --step 0 -o "$work/step0.h5" >"$out" 2>"$err" &&
  grep -q "timestep 0" "$out" && grep -q "static              yes" "$out" && grep -q "192 touching pairs" "$out"; then
  passed=$((passed + 1))
else
  fail "import text report: $(cat "$err") $(cat "$out")"
fi
# LIGGGHTS pair/gran/local (total force on id1), YADE CSV, and a LAMMPS data file as the grains.
if "$granjam" import liggghts "$work/atoms.dump" "$work/liggghts.dump" --mu 0.4 -o "$work/lig.h5" --json >"$out" 2>"$err" &&
  check_lattice "$out"; then
  passed=$((passed + 1))
else
  fail "import liggghts: $(cat "$err") $(head -c 600 "$out")"
fi
if "$granjam" import yade "$work/bodies.csv" "$work/interactions.csv" --density 2500 -o "$work/yade.h5" --json >"$out" 2>"$err" &&
  check_lattice "$out" && $python -c '
import h5py, sys
with h5py.File(sys.argv[1], "r") as f:
    assert f.attrs["mu"] == 0.4 and f.attrs["density"] == 2500 and f.attrs["source"] == "granjam import yade"
    assert list(f["particles/id"][:3]) == [0, 1, 2]' "$work/yade.h5"; then
  passed=$((passed + 1))
else
  fail "import yade: $(cat "$err") $(head -c 600 "$out")"
fi
if "$granjam" export "$work/lattice.h5" --format lammps-data -o "$work/lattice.data" 2>"$err" &&
  "$granjam" import lammps "$work/lattice.data" "$work/pairs.dump" --mu 0.4 -o "$work/data.h5" --json >"$out" 2>>"$err" &&
  check_lattice "$out" && $python -c 'import json, sys; assert json.load(open(sys.argv[1]))["timestep"] == 1000' "$out"; then
  passed=$((passed + 1))
else
  fail "import of a data file: $(cat "$err") $(head -c 600 "$out")"
fi

# Bad input: exit 2, one line naming the file and line (or the option), nothing written.
bad=$work/bad.h5
head -n 30 "$work/atoms.dump" >"$work/cut.dump"           # inside the first frame's rows
expect_error 2 "cut.dump: line 31: unexpected end of file: timestep 0 has 21 of the 64 rows declared on line 4" \
  import lammps "$work/cut.dump" "$work/pairs.dump" --mu 0.4 -o "$bad"
head -c 2000 "$work/atoms.dump" >"$work/cutline.dump"      # inside a line
line=$(wc -l <"$work/cutline.dump"); line=$((line + 1))
expect_error 2 "cutline.dump: line $line: " import lammps "$work/cutline.dump" "$work/pairs.dump" --mu 0.4 -o "$bad"
sed '15s/^\([0-9]*\) 1 [^ ]*/\1 1 1.0.0/' "$work/atoms.dump" >"$work/badnum.dump"
expect_error 2 "badnum.dump: line 15: column 'x': '1.0.0' is not a finite number" \
  import lammps "$work/badnum.dump" "$work/pairs.dump" --mu 0.4 -o "$bad"
head -n 100 "$work/pairs.dump" >"$work/cutpairs.dump"
expect_error 2 "cutpairs.dump: line 101: unexpected end of file" \
  import lammps "$work/atoms.dump" "$work/cutpairs.dump" --mu 0.4 -o "$bad" --step 0
sed 's/^17 18 /17 999 /' "$work/pairs.dump" >"$work/unknown.dump"
expect_error 2 "atom id 999 is not in" import lammps "$work/atoms.dump" "$work/unknown.dump" --mu 0.4 -o "$bad"
expect_error 2 "--mu" import lammps "$work/atoms.dump" "$work/pairs.dump" -o "$bad"
expect_error 2 "--mu" import lammps "$work/atoms.dump" "$work/pairs.dump" --mu -1 -o "$bad"
expect_error 2 "--local-columns" import lammps "$work/atoms.dump" "$work/pairs.dump" --mu 0.4 --local-columns id1,id2,fx,fy,fz -o "$bad"
expect_error 2 "--local-columns" import lammps "$work/atoms.dump" "$work/pairs.dump" --mu 0.4 --local-columns id1,id2,fx -o "$bad"
expect_error 2 "no frame of timestep 7" import lammps "$work/atoms.dump" "$work/pairs.dump" --mu 0.4 --step 7 -o "$bad"
expect_error 2 "a dump local (ITEM: ENTRIES)" import lammps "$work/pairs.dump" "$work/pairs.dump" --mu 0.4 -o "$bad"
expect_error 2 "format" import gromacs "$work/atoms.dump" "$work/pairs.dump" --mu 0.4 -o "$bad"
expect_error 2 "--output" import lammps "$work/atoms.dump" "$work/pairs.dump" --mu 0.4 -o /nonexistent/dir/x.h5
expect_error 2 "--dim" import lammps "$work/atoms.dump" "$work/pairs.dump" --mu 0.4 --dim 2 -o "$bad"
expect_error 2 "missing.dump: cannot open" import lammps "$work/missing.dump" "$work/pairs.dump" --mu 0.4 -o "$bad"
grep -v '^# cell' "$work/bodies.csv" >"$work/nocell.csv"
expect_error 2 "--box" import yade "$work/nocell.csv" "$work/interactions.csv" -o "$bad"
cut -d, -f1-5 "$work/bodies.csv" >"$work/nomass.csv"
expect_error 2 "--density" import yade "$work/nomass.csv" "$work/interactions.csv" -o "$bad"
expect_error 2 "--step" import yade "$work/bodies.csv" "$work/interactions.csv" --step 3 -o "$bad"
expect_error 2 "--box" import yade "$work/bodies.csv" "$work/interactions.csv" --box 1,1 -o "$bad"
# --box against the file's own '# cell' line: it silently replaced it (phi came out 0).
expect_error 2 "--sliding-tolerance" import yade "$work/bodies.csv" "$work/interactions.csv" --sliding-tolerance 1e-3,1e-2 -o "$bad"
expect_error 2 "differs: leave --box out" import yade "$work/bodies.csv" "$work/interactions.csv" --box 1,2,3 -o "$bad"
head -n 50 "$work/interactions.csv" >"$work/cutinter.csv"
expect_error 2 "cutinter.csv: line 51: unexpected end of file: 48 rows, but line 1 declares 192" \
  import yade "$work/bodies.csv" "$work/cutinter.csv" -o "$bad"
if [ -e "$bad" ] || ls "$work"/bad.h5.tmp.* >/dev/null 2>&1; then fail "an import that failed wrote '$bad'"; else passed=$((passed + 1)); fi
# An output that is one of the inputs: the import replaced the dump or table it read with HDF5
# (exit 0). Also as ./ spelling and through a symbolic link; the inputs stay as they were.
mkdir "$work/kept"
cp "$work/atoms.dump" "$work/pairs.dump" "$work/liggghts.dump" "$work/bodies.csv" "$work/interactions.csv" "$work/kept/"
ln -s atoms.dump "$work/atoms_link.dump"
expect_error 2 "--output: '$work/atoms.dump' is the grains file '$work/atoms.dump'" \
  import lammps "$work/atoms.dump" "$work/pairs.dump" --mu 0.4 -o "$work/atoms.dump"
expect_error 2 "--output: '$work/./pairs.dump' is the contacts file" \
  import lammps "$work/atoms.dump" "$work/pairs.dump" --mu 0.4 -o "$work/./pairs.dump"
expect_error 2 "is the grains file '$work/atoms_link.dump'" \
  import lammps "$work/atoms_link.dump" "$work/pairs.dump" --mu 0.4 -o "$work/atoms.dump"
expect_error 2 "--output: '$work/atoms_link.dump' is the grains file" \
  import lammps "$work/atoms.dump" "$work/pairs.dump" --mu 0.4 -o "$work/atoms_link.dump"
expect_error 2 "is the contacts file" import liggghts "$work/atoms.dump" "$work/liggghts.dump" --mu 0.4 -o "$work/liggghts.dump"
expect_error 2 "is the grains file" import yade "$work/bodies.csv" "$work/interactions.csv" -o "$work/bodies.csv"
expect_error 2 "is the contacts file" import yade "$work/bodies.csv" "$work/interactions.csv" -o "$work/interactions.csv"
for f in atoms.dump pairs.dump liggghts.dump bodies.csv interactions.csv; do
  if cmp -s "$work/$f" "$work/kept/$f"; then passed=$((passed + 1)); else fail "import -o $f changed the input $f"; fi
done
if [ -L "$work/atoms_link.dump" ]; then passed=$((passed + 1)); else fail "import -o replaced the link atoms_link.dump"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
