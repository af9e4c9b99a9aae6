#!/usr/bin/env bash
# Fresh machine to test results in one command: install, build, run the CTest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
