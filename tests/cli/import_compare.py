"""Compares the `granjam import --json` report of a packing with the numbers the code that made it
printed: a log line `CHECK NAME zall Z phi PHI p P [key value ...]` (z_all = 2 contacts / grains,
phi, the contact pressure). Shared by test_import_lammps.sh, test_import_liggghts.sh and
test_import_yade.sh; prints one line of figures, fails with an AssertionError.

  import_compare.py REPORT.json LOG NAME --code LAMMPS [--dim 3] [--rel-tol 1e-9] [--static yes|no]
                    [--max-normal-sine S] [--max-residual R]
"""
import argparse
import json
import re

ap = argparse.ArgumentParser()
ap.add_argument("report")
ap.add_argument("log")
ap.add_argument("name")
ap.add_argument("--code", required=True)
ap.add_argument("--dim", type=int, default=3)
ap.add_argument("--rel-tol", type=float, default=1e-9, help="of phi and the pressure")
ap.add_argument("--static", choices=["yes", "no"])
ap.add_argument("--max-normal-sine", type=float)
ap.add_argument("--max-residual", type=float, help="of the force and the torque residual")
a = ap.parse_args()

j = json.load(open(a.report))
m = re.search(rf"^CHECK {re.escape(a.name)} (.*)$", open(a.log).read(), re.M)
assert m, f"no 'CHECK {a.name}' line in {a.log}"
words = m.group(1).split()
v = {k: float(x) for k, x in zip(words[::2], words[1::2])}

assert j["dim"] == a.dim, ("dim", j["dim"], a.dim)
assert abs(j["z_all"] - v["zall"]) < 1e-12, ("z_all", j["z_all"], v["zall"])
assert abs(j["phi"] - v["phi"]) <= a.rel_tol * v["phi"], ("phi", j["phi"], v["phi"])
assert abs(j["pressure"] - v["p"]) <= a.rel_tol * v["p"], ("pressure", j["pressure"], v["p"])
assert j["contacts"] == j["contacts_geometric"] and j["contacts_missing"] == 0, j
assert j["listed_not_touching_with_force"] == 0 and j["attractive_contacts"] == 0, j
if a.static:
    assert j["static"] == (a.static == "yes"), ("static", j["static"], j["force_residual"], j["torque_residual"])
if a.max_normal_sine is not None:
    assert j["normal_misalignment"] <= a.max_normal_sine, ("normal sine", j["normal_misalignment"])
if a.max_residual is not None:
    assert j["force_residual"] < a.max_residual and j["torque_residual"] < a.max_residual, j
extra = ", ".join(f"{k} {x:.3g}" for k, x in v.items() if k not in ("zall", "phi", "p"))
print(f"  {a.code} {a.name}: z_all {j['z_all']:.6f} ({a.code} {v['zall']:.6f}), phi {j['phi']:.6f} ({v['phi']:.6f}), "
      f"pressure {j['pressure']:.9g} ({v['p']:.9g}, relative difference {j['pressure'] / v['p'] - 1:.1e}), "
      f"{j['contacts']} contacts, z {j['z']:.4f}, force residual {j['force_residual']:.2e}, torque residual "
      f"{j['torque_residual']:.2e}, static {j['static']}" + (f"; {a.code}: {extra}" if extra else ""))
