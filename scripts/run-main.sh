#!/usr/bin/env bash
# Fresh machine to the main job on defaults: install, build, run `granjam simulate`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/granjam simulate "$@"
