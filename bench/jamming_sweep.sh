#!/usr/bin/env bash
# The jamming point against friction (issue 4's validation runs; docs/validation.md):
# fresh --jamming compressions from the gas for every mu and phi_i, one table of z_c, phi_c and
# the state of the lowest rung (z, z_all, rattlers, kappa, Q6 or psi6).
#
#   bash bench/jamming_sweep.sh [N] [MUS] [PHI_INITS] [DIM] [EXTRA PACK OPTIONS...]
#   e.g. bash bench/jamming_sweep.sh 10000 "0 0.001 0.01 0.03 0.1 0.3 1 10 inf" "0.55 0.45" 3
#        bash bench/jamming_sweep.sh 10000 "0 inf" "0.75" 2 --size-ratio 1.4
#
# Long: a 3D N = 10,000 packing at the default inertial number takes tens of minutes on 2 cores.
# Packings stay in OUT (default ./jamming_sweep) and a finished one is not rerun, so the sweep can
# be interrupted and started again; a killed pack resumes from its checkpoint.
set -euo pipefail
n=${1:-10000}
mus=${2:-"0 0.001 0.01 0.03 0.1 0.3 1 10 inf"}
phis=${3:-"0.55"}
dim=${4:-3}
shift $(($# < 4 ? $# : 4))
here=$(cd "$(dirname "$0")/.." && pwd)
granjam=${GRANJAM:-$here/build/granjam}
python=/usr/bin/python3
out=${OUT:-jamming_sweep}
mkdir -p "$out"
[ -x "$granjam" ] || bash "$here/scripts/build.sh" >&2

for phi in $phis; do
  for mu in $mus; do
    tag="d${dim}_n${n}_mu${mu}_phi${phi}"
    [ -s "$out/$tag.json" ] && continue
    resume=()
    [ -e "$out/$tag.h5.checkpoint" ] && resume=(--resume)
    echo "jamming_sweep: $tag" >&2
    "$granjam" pack --dim "$dim" --n "$n" --mu "$mu" --phi-init "$phi" --jamming --quiet --json \
      -o "$out/$tag.h5" "${resume[@]}" "$@" >"$out/$tag.json.tmp"
    "$granjam" info "$out/$tag.h5" --json >"$out/$tag.info.json"
    mv "$out/$tag.json.tmp" "$out/$tag.json"
  done
done

"$python" - "$out" "$dim" "$n" "$mus" "$phis" <<'PY'
import json, sys
out, dim, n, mus, phis = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4].split(), sys.argv[5].split()
order = "q6" if dim == "3" else "psi6"
print(f"{'mu':>6} {'phi_i':>6} {'z_c':>14} {'phi_c':>16} {'z':>7} {'z_all':>7} {'ratt':>6} {'kappa':>7} {order:>6} {'steps':>10} {'wall s':>8}")
for phi in phis:
    for mu in mus:
        tag = f"d{dim}_n{n}_mu{mu}_phi{phi}"
        try:
            d = json.load(open(f"{out}/{tag}.json"))
            i = json.load(open(f"{out}/{tag}.info.json"))
        except FileNotFoundError:
            continue
        kappa = i.get("kappa")
        kappa = f"{kappa:7.3f}" if isinstance(kappa, (int, float)) else f"{'-':>7}"
        print(f"{mu:>6} {phi:>6} {d['z_c']:7.3f}+-{d['z_c_error']:.3f} {d['phi_c']:8.4f}+-{d['phi_c_error']:.5f} "
              f"{i['z']:7.3f} {i['z_all']:7.3f} {i['rattler_fraction']:6.3f} {kappa} {i[order]:6.3f} "
              f"{d['steps']:10d} {d['wall_seconds']:8.0f}")
PY
