#!/usr/bin/env bash
# OpenMP on a shared machine (docs/benchmarks.md): `granjam bench` on 1 and 2 threads, alone and
# beside one busy process of the same priority in a session of its own (a shell loop under setsid,
# as another user's job or another terminal's run would be; the scheduler then shares the cores
# between the sessions first), with granjam's default wait policy (GOMP_SPINCOUNT=1000,
# apps/granjam/openmp_spin.hpp) and with libgomp's own (GOMP_SPINCOUNT=300000).
#
#   bash bench/openmp_shared_machine.sh [ROUNDS] [STEPS]      e.g.  bash bench/openmp_shared_machine.sh 3 3000
set -euo pipefail
rounds=${1:-3}
steps=${2:-3000}
here=$(cd "$(dirname "$0")/.." && pwd)
granjam=${GRANJAM:-$here/build/granjam}
python=/usr/bin/python3
busy=""
trap '[ -n "$busy" ] && kill -9 "$busy" 2>/dev/null; true' EXIT

# throughput ENV...: one line of particle-steps/s per dimension and thread count.
throughput() {
  env -u GOMP_SPINCOUNT -u OMP_WAIT_POLICY "$@" "$granjam" bench --dim 3,2 --n 10000 --steps "$steps" \
    --threads 1,2 --json --quiet |
    "$python" -c 'import json, sys
print("  ".join("%dD %dt %.3e" % (r["dim"], r["threads"], r["particle_steps_per_second"]) for r in json.load(sys.stdin)["runs"]))'
}

for round in $(seq "$rounds"); do
  for beside in alone busy; do
    if [ "$beside" = busy ]; then
      setsid bash -c 'while :; do :; done' &
      busy=$!
      sleep 0.5
    fi
    echo "round $round, $beside, granjam default (spin 1000): $(throughput)"
    echo "round $round, $beside, GOMP_SPINCOUNT=300000:       $(throughput GOMP_SPINCOUNT=300000)"
    if [ -n "$busy" ]; then kill -9 "$busy"; wait "$busy" 2>/dev/null || true; busy=""; fi
  done
done
