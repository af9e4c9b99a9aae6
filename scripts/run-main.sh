#!/usr/bin/env bash
# Fresh machine to the main job on defaults: install, build, then make one static frictional
# packing by the paper's protocol (10,000 glass spheres, mu = 0.3, gas at phi 0.55, 500 kPa;
# about 4 minutes on 2 cores) into pack.h5 and print its contact network (`granjam info`).
# Extra arguments go to `granjam pack`, e.g. `bash scripts/run-main.sh --n 2000 --mu inf`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/granjam pack --pressure 500e3 -o pack.h5 "$@"
./build/granjam info pack.h5
