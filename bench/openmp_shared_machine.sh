#!/usr/bin/env bash
# OpenMP on a shared machine (docs/benchmarks.md): `granjam bench` on 1 and 2 threads, alone and
# beside one busy process of the same priority (a shell loop), under several libgomp wait settings.
#
#   bash bench/openmp_shared_machine.sh [ROUNDS] [STEPS] [SETTINGS] [SESSION]
#   e.g. bash bench/openmp_shared_machine.sh 3 3000
#        bash bench/openmp_shared_machine.sh 2 3000 "default 100 10000 100000 300000 passive"
#
# SETTINGS (default "default 300000"): `default` is granjam's own (GOMP_SPINCOUNT=1000 by its restart,
# apps/granjam/openmp_spin.hpp), a number N runs under GOMP_SPINCOUNT=N (300000 is libgomp's default),
# `passive` under OMP_WAIT_POLICY=PASSIVE. SESSION (default `own`): the busy loop runs under setsid,
# in a session of its own, as another user's job or another terminal's run would be, so that the
# scheduler shares the cores between the sessions first; `same` runs it in this script's session.
set -euo pipefail
rounds=${1:-3}
steps=${2:-3000}
settings=${3:-"default 300000"}
session=${4:-own}
here=$(cd "$(dirname "$0")/.." && pwd)
granjam=${GRANJAM:-$here/build/granjam}
python=/usr/bin/python3
busy=""
trap '[ -n "$busy" ] && kill -9 "$busy" 2>/dev/null; true' EXIT
case $session in own) launcher=(setsid) ;; same) launcher=() ;; *) echo "SESSION must be own or same" >&2; exit 2 ;; esac

# throughput SETTING: one line of particle-steps/s per dimension and thread count.
throughput() {
  local setting=()
  case $1 in
    default) ;;
    passive) setting=(OMP_WAIT_POLICY=PASSIVE) ;;
    *[!0-9]* | "") echo "unknown setting '$1'" >&2; exit 2 ;;
    *) setting=("GOMP_SPINCOUNT=$1") ;;
  esac
  env -u GOMP_SPINCOUNT -u OMP_WAIT_POLICY "${setting[@]}" "$granjam" bench --dim 3,2 --n 10000 --steps "$steps" \
    --threads 1,2 --json --quiet |
    "$python" -c 'import json, sys
print("  ".join("%dD %dt %.3e" % (r["dim"], r["threads"], r["particle_steps_per_second"]) for r in json.load(sys.stdin)["runs"]))'
}

for round in $(seq "$rounds"); do
  for beside in alone busy; do
    if [ "$beside" = busy ]; then
      "${launcher[@]}" bash -c 'while :; do :; done' &
      busy=$!
      sleep 0.5
    fi
    for setting in $settings; do
      printf 'round %s, %s, %-8s %s\n' "$round" "$beside" "$setting:" "$(throughput "$setting")"
    done
    if [ -n "$busy" ]; then kill -9 "$busy"; wait "$busy" 2>/dev/null || true; busy=""; fi
  done
done
