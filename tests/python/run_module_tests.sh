#!/usr/bin/env bash
# Runs the pytest suite of the Python module granjam (tests/python/test_module.py).
# Usage: run_module_tests.sh MODULE_DIR GRANJAM_BINARY TEST_MODULE_PY [PYTHON]
# MODULE_DIR holds granjam.<abi>.so; PYTHON defaults to /usr/bin/python3 (Debian's python3-numpy,
# python3-pytest). Exits 77 (skipped) when the module was not built or pytest or numpy is missing.
set -euo pipefail
module_dir=$(realpath -m "$1")
binary=$(realpath "$2")
tests=$(realpath "$3")
python=${4:-/usr/bin/python3}
if ! compgen -G "$module_dir/granjam*.so" >/dev/null; then
  echo "the Python module was not built (no $module_dir/granjam*.so; pybind11-dev, python3-dev): skipped"
  exit 77
fi
if ! "$python" -c 'import pytest, numpy' 2>/dev/null; then
  echo "pytest or numpy not available for $python (python3-pytest, python3-numpy): skipped"
  exit 77
fi
export PYTHONPATH="$module_dir${PYTHONPATH:+:$PYTHONPATH}"
export GRANJAM_BINARY="$binary"
cd "$(dirname "$tests")"
exec "$python" -m pytest -q -p no:cacheprovider "$(basename "$tests")"
