#!/usr/bin/env bash
# granjam import on a packing LIGGGHTS makes in the test itself (Debian's liggghts 3.8): 200
# spheres (d = 100 um, Hertz with tangential history, mu = 0.5) inserted by fix insert/pack,
# compressed with fix deform and relaxed with fix viscous; `run 0` writes a dump custom of the
# atoms and a dump local of compute pair/gran/local id force. granjam's z_all, phi and contact
# pressure are compared with LIGGGHTS's own computes (contact/atom, the volume, compute pressure
# ... virial; to 1e-5, as LIGGGHTS writes the dump's box with 6 digits), and the packing is static
# by granjam's criteria. Skipped (exit 77) without liggghts.
# Usage: test_import_liggghts.sh PATH/TO/granjam
set -u
granjam=$1
source "$(dirname "$0")/cli_lib.sh"
require_program liggghts liggghts "the import of real LIGGGHTS output"

cat >"$work/in.lig" <<'LIG'
variable N  equal 200
variable d  equal 1e-4
variable L0 equal (v_N*PI/6*v_d^3/0.15)^(1/3)
atom_style granular
atom_modify map array
boundary p p p
newton off
communicate single vel yes
units si
region reg block 0 ${L0} 0 ${L0} 0 ${L0} units box
create_box 1 reg
neighbor 2e-5 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 7e10
fix m2 all property/global poissonsRatio peratomtype 0.2
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
hard_particles yes
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-8
fix pts all particletemplate/sphere 15485863 atom_type 1 volume_limit 1e-20 density constant 2500 radius constant 5e-5
fix pdd all particledistribution/discrete 32452843 1 pts 1.0
fix ins all insert/pack seed 49979687 distributiontemplate pdd insert_every once overlapcheck yes all_in yes particles_in_region ${N} region reg
fix integr all nve/sphere
compute pgl all pair/gran/local id force
compute cn all contact/atom
compute zsum all reduce sum c_cn
compute pv all pressure thermo_temp virial
run 1
variable Lf equal (atoms*PI/6*v_d^3/0.64)^(1/3)
variable phi equal atoms*PI/6*v_d^3/vol
variable zall equal c_zsum/atoms
thermo_style custom step atoms c_pv v_phi v_zall
thermo 5000
fix 2 all deform 1 x final 0 ${Lf} y final 0 ${Lf} z final 0 ${Lf}
fix 3 all viscous 1e-4
run 20000
unfix 2
run 20000
unfix 3
dump a all custom 1 atoms.dump id type x y z ix iy iz radius mass vx vy vz omegax omegay omegaz
dump_modify a format "%d %d %.17g %.17g %.17g %d %d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g"
dump c all local 1 pairs.dump c_pgl[1] c_pgl[2] c_pgl[3] c_pgl[4] c_pgl[5] c_pgl[6]
dump_modify c format "%.17g %.17g %.17g %.17g %.17g %.17g"
run 0
print "CHECK lig zall $(v_zall) phi $(v_phi) p $(c_pv)"
LIG
# (LIGGGHTS writes progress to the screen unconditionally: -screen none crashes it.)
(cd "$work" && timeout 300 liggghts -in in.lig -log log.lig) >"$work/screen.txt" 2>&1 ||
  fail "LIGGGHTS run failed: $(tail -5 "$work/log.lig")"

if "$granjam" import liggghts "$work/atoms.dump" "$work/pairs.dump" --mu 0.5 -o "$work/lig.h5" --json >"$out" 2>"$err" &&
  # LIGGGHTS writes the box bounds of its dumps with %g (6 digits): phi and the pressure agree to
  # that precision, and the import says so.
  $python "$(dirname "$0")/import_compare.py" "$out" "$work/log.lig" lig --code LIGGGHTS --rel-tol 1e-5 --static yes &&
  $python -c 'import json, sys; w = json.load(open(sys.argv[1]))["warnings"]; assert any("box bounds are written with 6 significant digits" in x for x in w), w' "$out"
then
  passed=$((passed + 1))
else
  fail "LIGGGHTS packing: $(cat "$err") $(head -c 600 "$out")"
fi
if "$granjam" info "$work/lig.h5" --verify >/dev/null 2>"$err"; then passed=$((passed + 1)); else fail "info: $(cat "$err")"; fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
