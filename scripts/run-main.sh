#!/usr/bin/env bash
# Fresh machine to the main job on defaults: install, build, then reproduce the paper at the quick
# scale (docs/reproduce.md): 36 jamming packings (3D mu sweep at two phi_i, 2D bidisperse), their
# force statistics, the paper's Figures 1-4 and repro/report.md with the paper's numbers beside the
# measured ones and the theory's; about 10 minutes on 2 cores, resumable (rerun to continue).
# Extra arguments go to `granjam reproduce`, e.g. `bash scripts/run-main.sh --scale smoke --out /tmp/s`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
if [[ " $* " == *" --out "* ]]; then
  ./build/granjam reproduce "$@"
else
  ./build/granjam reproduce --out repro "$@"
fi
