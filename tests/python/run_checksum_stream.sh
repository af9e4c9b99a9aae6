#!/usr/bin/env bash
# Writes sample packings with the C++ test binary, then recomputes their content checksums in
# Python (h5py, numpy) from the byte stream of docs/file-format.md.
# Usage: run_checksum_stream.sh TEST_PACKING_CHECKSUM_FIELDS_BINARY TEST_CHECKSUM_STREAM_PY FILE_FORMAT_MD [PYTHON]
# PYTHON defaults to /usr/bin/python3 (Debian's python3-h5py). Exits 77 (skipped) without h5py.
set -euo pipefail
binary=$1
script=$2
markdown=$3
python=${4:-/usr/bin/python3}
if ! "$python" -c 'import h5py, numpy' 2>/dev/null; then
  echo "h5py or numpy not available for $python: skipped"
  exit 77
fi
dir=$(mktemp -d "${TMPDIR:-/tmp}/granjam_checksum.XXXXXX")
trap 'rm -rf "$dir"' EXIT
GRANJAM_CHECKSUM_SAMPLES="$dir" "$binary" --gtest_filter='packing_checksum_sample.write_for_python'
samples=("$dir"/contacts_3d.h5 "$dir"/contacts_2d.h5 "$dir"/no_contacts_3d.h5)
for f in "${samples[@]}"; do test -f "$f" || { echo "the C++ writer produced no $f"; exit 1; }; done
"$python" "$script" "$markdown" "${samples[@]}"
