#!/usr/bin/env bash
# cmake --install of a build tree into a temporary DESTDIR: the granjam executable and the Python
# module land under the prefix (bin/, GRANJAM_PYTHON_INSTALL_DIR), and the installed module imports
# with /usr/bin/python3 from there alone (no build tree on PYTHONPATH) and packs, analyses and
# matches the installed CLI's theory.
# Usage: run_install_check.sh BUILD_DIR [PYTHON]. Exits 77 (skipped) when the module was not built.
set -euo pipefail
build=$(realpath "$1")
python=${2:-/usr/bin/python3}
if ! compgen -G "$build/python/granjam*.so" >/dev/null; then
  echo "the Python module was not built: skipped"
  exit 77
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/granjam_install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=/opt/granjam-test
DESTDIR="$tmp/root" cmake --install "$build" --prefix "$prefix" > "$tmp/install.txt"
root=$tmp/root$prefix
dir=$(sed -n 's/^GRANJAM_PYTHON_INSTALL_DIR:[A-Z]*=//p' "$build/CMakeCache.txt")
case $dir in /*) site=$tmp/root$dir ;; *) site=$root/$dir ;; esac
test -x "$root/bin/granjam" || { cat "$tmp/install.txt"; echo "FAILED: no $root/bin/granjam"; exit 1; }
compgen -G "$site/granjam*.so" >/dev/null || { cat "$tmp/install.txt"; echo "FAILED: no module in $site"; exit 1; }
cd "$tmp"
env -u PYTHONPATH PYTHONPATH="$site" OMP_NUM_THREADS=1 GRANJAM="$root/bin/granjam" "$python" - <<'PY'
import json, os, subprocess
import granjam
assert os.path.realpath(granjam.__file__).startswith(os.path.realpath(os.environ["PYTHONPATH"])), granjam.__file__
cli = json.loads(subprocess.run([os.environ["GRANJAM"], "theory", "--mu", "0.1", "--json"], check=True,
                                capture_output=True, text=True).stdout)
assert granjam.theory.z(0.1) == cli["z"], (granjam.theory.z(0.1), cli["z"])
p = granjam.Packing.from_arrays([1.0, 1.0, 1.0], [[0.2, 0.5, 0.5], [0.39, 0.5, 0.5]], [0.1, 0.1],
                                pairs=[[0, 1]], normal_force=[1.0], metadata={"mu": 0.5})
assert p.info()["contacts"] == 1
print(f"installed granjam {granjam.__version__} imports from {os.path.dirname(granjam.__file__)}")
PY
echo "cmake --install: $(grep -c Installing "$tmp/install.txt") files under $prefix; module and CLI work"
