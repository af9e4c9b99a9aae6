#!/usr/bin/env bash
# granjam import on packings YADE makes in the test itself (Debian's yade): 200 frictional spheres
# (mu = 0.4, FrictMat, Law2_ScGeom_FrictPhys_CundallStrack) compressed in a periodic cell by
# PeriTriaxController to 10 kPa, exported with the export_granjam() lines of docs/import.md
# (taken from the document, so that the documented lines are the tested ones) once at
# unbalancedForce 1e-4 and once at 1e-6. granjam's z_all, phi and contact pressure are compared
# with YADE's own (interactions, utils.porosity, utils.getStress); the signs of YADE's forces
# are checked by the balance (no attractive contact, small force and torque residuals); the
# 1e-6 state is static by granjam's criteria, the 1e-4 one is not. Skipped (exit 77) without yade.
# Usage: test_import_yade.sh PATH/TO/granjam PATH/TO/docs/import.md
set -u
granjam=$1
doc=$2
source "$(dirname "$0")/cli_lib.sh"
require_program yade yade "the import of real YADE output"

# The export lines of docs/import.md, without their final call.
$python - "$doc" "$work/export.py" <<'PY' || fail "no export_granjam block in $doc"
import sys
text = open(sys.argv[1]).read()
start = text.index("```python\nimport math\n\ndef export_granjam") + len("```python\n")
block = text[start:text.index("```", start)]
assert block.rstrip().endswith("export_granjam()"), block[-200:]
open(sys.argv[2], "w").write(block.rstrip()[: -len("export_granjam()")])
PY
cat >"$work/run.py" <<'PY'
import math
from yade import pack, utils
exec(open("export.py").read())
L = 1e-3
O.periodic = True
O.cell.setBox(L, L, L)
mat = O.materials.append(FrictMat(young=1e8, poisson=0.5, frictionAngle=math.atan(0.4), density=2500))
sp = pack.SpherePack()
sp.makeCloud((0, 0, 0), (L, L, L), rMean=0.04e-3, rRelFuzz=0.2, periodic=True, num=200, seed=11)
sp.toSimulation(material=mat)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
    PeriTriaxController(goal=(-1e4, -1e4, -1e4), stressMask=7, dynCell=True, maxStrainRate=(200, 200, 200),
                        maxUnbalanced=1e-4, relStressTol=1e-3, doneHook="O.pause()", label="triax"),
    NewtonIntegrator(damping=0.4),
]
O.dt = 0.5 * PWaveTimeStep()
def snapshot(name):
    export_granjam(name + "_bodies.csv", name + "_interactions.csv")
    real = [i for i in O.interactions if i.isReal]
    print("CHECK %s zall %.17g phi %.17g p %.17g unbalanced %.3g" % (name, 2.0 * len(real) / len(O.bodies),
          1 - utils.porosity(), -utils.getStress().trace() / 3, utils.unbalancedForce()))
O.run(200000, True)
snapshot("loose")
triax.maxUnbalanced = 1e-6
O.run(200000, True)
snapshot("tight")
PY
(cd "$work" && timeout 300 yade -n -x run.py) >"$work/yade.log" 2>&1 || fail "YADE run failed: $(tail -5 "$work/yade.log")"

for state in loose tight; do
  if "$granjam" import yade "$work/${state}_bodies.csv" "$work/${state}_interactions.csv" -o "$work/$state.h5" --json \
      >"$out" 2>"$err" &&
    # YADE's signs: a flipped normalForce makes every contact attractive, a flipped shearForce
    # leaves force residuals of order 1.
    $python "$(dirname "$0")/import_compare.py" "$out" "$work/yade.log" "$state" --code YADE --max-residual 1e-2 \
      --static "$([ "$state" = tight ] && echo yes || echo no)"
  then
    passed=$((passed + 1))
  else
    fail "YADE $state: $(cat "$err") $(head -c 600 "$out")"
  fi
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
