#!/usr/bin/env bash
# Contact forces of mu = 0 packings from their geometry alone (issue 4; scripts/isostatic_forces.py):
# packs a 3D and a 2D bidisperse frictionless packing of 300 grains with granjam pack, recomputes
# the contacts from positions and radii, removes rattlers (m = d + 1), solves the force balance
# A f = 0 with the pressure fixing the scale by least squares, and compares with the file's forces.
# Then feeds the script two copies whose normal forces were replaced (shuffled among the contacts;
# drawn at random with the same mean) and requires the comparison to fail on both.
# Usage: run_isostatic_forces.sh GRANJAM_BINARY [PYTHON]   (PYTHON defaults to /usr/bin/python3)
# Exits 77 (skipped) when PYTHON lacks numpy or h5py. About 30 s on one core.
#
# Tolerances (figures of docs/validation.md, "Contact forces from the geometry"):
# - null_space_distance, |f_sim - P f_sim| / |f_sim| with P the projector on the self-stresses
#   (null space) of A, must stay below null_space_bound = tol sqrt(N'/M') / s_min: the packing's
#   static criterion (every non-rattler's net force < tol <F_n>, tol = 1e-4) implies it, since
#   |A f_sim| <= tol <F_n> sqrt(N'), |f_sim| >= <F_n> sqrt(M') and |P_row y| <= |A y| / s_min.
#   Measured 1.1e-6 (3D) and 0.9e-6 (2D) against bounds of 3.2e-3 and 4.5e-3.
# - The least-squares forces themselves are fixed by the geometry only when A has a single
#   self-stress (M' = d (N' - 1) + 1). These packings are hyperstatic at their pressures: 16 (3D)
#   and 4 (2D) self-stresses, so geometry plus pressure leave 15 and 3 directions of f free and the
#   minimum-norm solution differs from f_sim by an amount the packing sets, not the static
#   criterion: |f_ls - f_sim| / |f_sim| measured 0.109 (3D) and 0.203 (2D); earlier, over seeds 1-3,
#   0.116-0.197 (3D) and 0.077-0.191 (2D); correlation 0.94-0.99. Tolerance: 0.4 and
#   correlation > 0.8.
# Why neither passes by accident: forces uncorrelated with the geometry but with the same mean and
# spread (CV of F_n about 0.6) give |f - f_sim| / |f_sim| ~ sqrt(2) CV / sqrt(1 + CV^2) ~ 0.75:
# shuffled forces measured 0.74-0.84 (3 permutations each), exponential ones 0.79-0.87, with a
# spread of about 0.02 between permutations, and null_space_distance 0.70-0.81 (the mean force lies
# largely in the null space, its fluctuations do not), 200 times the bound.
set -euo pipefail
granjam=$1
python=${2:-/usr/bin/python3}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
script=$here/../../scripts/isostatic_forces.py
if ! "$python" -c 'import numpy, h5py' 2>/dev/null; then
  echo "numpy or h5py not available for $python: skipped"
  exit 77
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/granjam_isostatic.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1

"$granjam" pack --dim 3 --n 300 --mu 0 --pressure 3.6e4 --inertial-number 1e-3 --quiet -o "$tmp/p3.h5"
"$granjam" pack --dim 2 --n 300 --mu 0 --size-ratio 1.4 --phi-init 0.75 --pressure 3.6 \
  --inertial-number 1e-3 --quiet -o "$tmp/p2.h5"

# A copy of PACK whose normal forces are replaced: shuffle (a random permutation) or random
# (exponential with the same mean). Geometry and everything else unchanged.
replace_forces() {
  "$python" - "$1" "$2" "$3" <<'EOF'
import shutil, sys
import h5py, numpy as np
src, dst, mode = sys.argv[1:]
shutil.copyfile(src, dst)
rng = np.random.default_rng(12345)
with h5py.File(dst, "r+") as f:
    fn = f["contacts/normal_force"][()]
    f["contacts/normal_force"][...] = rng.permutation(fn) if mode == "shuffle" else rng.exponential(fn.mean(), fn.shape)
EOF
}

# judge JSON EXPECT: EXPECT = pass (every check holds) or fail (the force comparisons fail).
judge() {
  "$python" - "$1" "$2" <<'EOF'
import json, sys
path, expect = sys.argv[1:]
r = json.load(open(path))
name = r["file"].rsplit("/", 1)[-1]
print(f"{name}: N' = {r['backbone_grains']}, M' = {r['backbone_contacts']}, d N' = {r['d_n_backbone']}, "
      f"rattlers {r['rattler_fraction']:.4f}, rank A {r['rank_A']}, self-stresses {r['self_stresses']}, "
      f"cond {r['condition_A']:.1f}; |f_ls - f_sim|/|f_sim| = {r['relative_l2_difference']:.4g}, "
      f"max/<F_n> = {r['max_difference_over_mean']:.3g}, corr = {r['correlation']:.4f}, "
      f"null-space distance {r['null_space_distance']:.3g} (bound {r['null_space_bound']:.3g})")
forces = {
    "least-squares forces within 0.4": r["relative_l2_difference"] < 0.4,
    "correlation above 0.8": r["correlation"] > 0.8,
    "f_sim a self-stress of the geometric network (static criterion)": r["null_space_distance"] < r["null_space_bound"],
}
geometry = {
    "the file lists exactly the overlapping pairs": r["contacts_only_in_geometry"] == 0 and r["contacts_only_in_file"] == 0,
    "rigid backbone: rank A = d N' - d": r["rank_A"] == r["d_n_backbone"] - r["dim"],
}
bad = []
if expect == "pass":
    bad = [k for k, ok in {**forces, **geometry}.items() if not ok]
else:
    bad = [f"NOT rejected: {k}" for k, ok in forces.items() if ok]
for k in bad:
    print(f"  FAILED: {k}")
sys.exit(1 if bad else 0)
EOF
}

status=0
for d in 3 2; do
  "$python" "$script" "$tmp/p$d.h5" --json > "$tmp/p$d.json"
  judge "$tmp/p$d.json" pass || status=1
  for mode in shuffle random; do
    replace_forces "$tmp/p$d.h5" "$tmp/p${d}_$mode.h5" "$mode"
    "$python" "$script" "$tmp/p${d}_$mode.h5" --json > "$tmp/p${d}_$mode.json"
    judge "$tmp/p${d}_$mode.json" fail || status=1
  done
done

# The sparse solver (scipy's LSQR and ARPACK, used for N of 10^4) against the dense one (LAPACK's
# SVD and lstsq) on the same packings: two independent computations of the same quantities. The
# integers must be equal; the floats agreed to about 1e-10 relative when this was written
# (2026-12-12), and are required to agree to 1e-6.
if "$python" -c 'import scipy.sparse.linalg' 2>/dev/null; then
  for d in 3 2; do
    "$python" "$script" "$tmp/p$d.h5" --json --solver sparse > "$tmp/p${d}_sparse.json"
    "$python" - "$tmp/p$d.json" "$tmp/p${d}_sparse.json" <<'EOF' || status=1
import json, math, sys
dense, sparse = (json.load(open(p)) for p in sys.argv[1:])
assert dense["solver"] == "dense" and sparse["solver"] == "sparse"
bad = [k for k in ("rank_A", "self_stresses", "zero_modes", "backbone_contacts") if dense[k] != sparse[k]]
for k in ("relative_l2_difference", "max_difference_over_mean", "correlation", "condition_A", "null_space_bound"):
    if not math.isclose(dense[k], sparse[k], rel_tol=1e-6):
        bad.append(k)
if not math.isclose(dense["null_space_distance"], sparse["null_space_distance"], rel_tol=1e-6, abs_tol=1e-12):
    bad.append("null_space_distance")
print(f"{dense['dim']}D sparse vs dense: rank {sparse['rank_A']} / {dense['rank_A']}, "
      f"|f_ls - f_sim|/|f_sim| {sparse['relative_l2_difference']:.12g} / {dense['relative_l2_difference']:.12g}")
for k in bad:
    print(f"  FAILED: sparse and dense solvers differ in {k}: {sparse[k]} vs {dense[k]}")
sys.exit(1 if bad else 0)
EOF
  done
else
  echo "scipy not available for $python: the sparse solver's comparison skipped"
fi

# Bad input: one line, exit 2 (a missing file; a frictional packing without --force).
expect_exit_2() {
  local rc=0 err
  err=$("$python" "$script" "$@" 2>&1 >/dev/null) || rc=$?
  if [[ $rc -ne 2 || $(printf '%s\n' "$err" | wc -l) -ne 1 ]]; then
    echo "FAILED: isostatic_forces.py $* exited $rc with: $err"; status=1
  fi
}
expect_exit_2 "$tmp/missing.h5"
cp "$tmp/p2.h5" "$tmp/mu.h5"
"$python" -c 'import h5py, sys; h5py.File(sys.argv[1], "r+").attrs["mu"] = 0.3' "$tmp/mu.h5"
expect_exit_2 "$tmp/mu.h5"
"$python" "$script" "$tmp/mu.h5" --force --json > /dev/null || { echo "FAILED: --force on mu = 0.3"; status=1; }

[[ $status -eq 0 ]] && echo "isostatic forces: all checks passed"
exit $status
