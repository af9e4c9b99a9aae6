#!/usr/bin/env bash
# Writes a sample packing with the C++ test binary, then reads it with h5py.
# Usage: run_h5py_check.sh TEST_PACKING_FILE_BINARY TEST_H5PY_READS_PY [PYTHON]
# PYTHON defaults to /usr/bin/python3 (Debian's python3-h5py). Exits 77 (skipped) without h5py.
set -euo pipefail
binary=$1
script=$2
python=${3:-/usr/bin/python3}
if ! "$python" -c 'import h5py' 2>/dev/null; then
  echo "h5py not available for $python: skipped"
  exit 77
fi
dir=$(mktemp -d "${TMPDIR:-/tmp}/granjam_h5py.XXXXXX")
trap 'rm -rf "$dir"' EXIT
sample="$dir/sample.h5"
GRANJAM_H5_SAMPLE="$sample" "$binary" --gtest_filter='packing_sample.write_for_h5py'
test -f "$sample" || { echo "the C++ writer produced no $sample"; exit 1; }
"$python" "$script" "$sample"
