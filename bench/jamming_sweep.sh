#!/usr/bin/env bash
# The jamming point against friction (issue 4's validation runs; docs/validation.md):
# fresh --jamming compressions from the gas for every mu and phi_i, one table of z_c, phi_c and
# the state of the lowest rung (z, z_all, rattlers, kappa, Q6 or psi6, crystal-like fraction), beside the z_c and phi that
# the extended Maxwell counting predicts (granjam theory) with kappa_inf from the mu = inf packing.
#
#   bash bench/jamming_sweep.sh [N] [MUS] [PHI_INITS] [DIM] [EXTRA PACK OPTIONS...]
#   e.g. bash bench/jamming_sweep.sh 10000 "0 0.001 0.01 0.03 0.1 0.3 1 10 inf" "0.55 0.45" 3
#        bash bench/jamming_sweep.sh 10000 "0 inf" "0.75" 2 --size-ratio 1.4
#
# Long: a 3D N = 10,000 packing at the default inertial number takes tens of minutes on 2 cores.
# Packings stay in OUT (default ./jamming_sweep) and a finished one is not rerun, so the sweep can
# be interrupted and started again; a killed pack resumes from its checkpoint, and so does one that
# reached --max-steps (OUT/TAG.h5.unconverged.h5 holds its last state): rerun with a larger
# --max-steps among the EXTRA PACK OPTIONS. Each pack's progress
# lines (rung, stage, p, phi, z_all, KE/U, step, ETA) go to OUT/TAG.log: `tail -n 1 OUT/TAG.log`.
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
    if ! "$granjam" pack --dim "$dim" --n "$n" --mu "$mu" --phi-init "$phi" --jamming --json \
      -o "$out/$tag.h5" "${resume[@]}" "$@" >"$out/$tag.json.tmp" 2>>"$out/$tag.log"; then
      echo "jamming_sweep: $tag failed; the end of $out/$tag.log:" >&2
      tail -n 3 "$out/$tag.log" >&2
      exit 1
    fi
    "$granjam" info "$out/$tag.h5" --json >"$out/$tag.info.json"
    mv "$out/$tag.json.tmp" "$out/$tag.json"
  done
done

"$python" - "$out" "$dim" "$n" "$mus" "$phis" "$granjam" <<'PY'
import json, subprocess, sys
out, dim, n, mus, phis, granjam = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4].split(), sys.argv[5].split(), sys.argv[6]
order = "q6" if dim == "3" else "psi6"

def load(tag):
    try:
        return json.load(open(f"{out}/{tag}.json")), json.load(open(f"{out}/{tag}.info.json"))
    except FileNotFoundError:
        return None, None

def predicted(mu, kappa):
    """z_c and phi of the paper's extended Maxwell counting (granjam theory, THEORY.md) at this mu."""
    if kappa is None:
        return None
    r = subprocess.run([granjam, "theory", "--dim", dim, "--mu", mu, "--kappa", repr(kappa), "--json"],
                       check=True, capture_output=True, text=True)
    return json.loads(r.stdout)

# Measured beside predicted, not pass/fail (THEORY.md: the two need not agree). The prediction
# takes kappa_inf = <F_n>/<|F_t|> from the lowest rung of the mu = inf packing of the same phi_i.
print(f"{'mu':>6} {'phi_i':>6} {'z_c':>14} {'z_c theory':>10} {'phi_c':>16} {'phi theory':>10} {'z':>7} {'z_all':>7} "
      f"{'ratt':>6} {'kappa':>7} {order:>6} {'cryst':>6} {'steps':>10} {'wall s':>8}")
for phi in phis:
    _, inf_info = load(f"d{dim}_n{n}_muinf_phi{phi}")
    kappa_inf = inf_info.get("kappa") if inf_info else None
    for mu in mus:
        d, i = load(f"d{dim}_n{n}_mu{mu}_phi{phi}")
        if d is None:
            continue
        kappa = i.get("kappa")
        kappa = f"{kappa:7.3f}" if isinstance(kappa, (int, float)) else f"{'-':>7}"
        cryst = i.get("crystal_fraction")  # info files of granjam before ee90c5c lack it or (9d96b8f) count contacts
        cryst = f"{cryst:6.3f}" if isinstance(cryst, (int, float)) else f"{'-':>6}"
        t = predicted(mu, kappa_inf)
        z_t = f"{t['z']:10.3f}" if t else f"{'-':>10}"
        phi_t = f"{t['phi']:10.4f}" if t else f"{'-':>10}"
        print(f"{mu:>6} {phi:>6} {d['z_c']:7.3f}+-{d['z_c_error']:.3f} {z_t} {d['phi_c']:8.4f}+-{d['phi_c_error']:.5f} "
              f"{phi_t} {i['z']:7.3f} {i['z_all']:7.3f} {i['rattler_fraction']:6.3f} {kappa} {i[order]:6.3f} {cryst} "
              f"{d['steps']:10d} {d['wall_seconds']:8.0f}")
    if kappa_inf is not None:
        print(f"(phi_i {phi}: theory columns with kappa_inf = {kappa_inf:.3f} from the mu = inf packing)")
PY
