#!/usr/bin/env bash
# Installs granjam's build and test dependencies from Debian's packages (Debian 12).
# Usage: bash scripts/install-deps.sh        (as root, or with sudo available)
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libcli11-dev nlohmann-json3-dev libfmt-dev libtomlplusplus-dev
  libhdf5-dev libgtest-dev libgmock-dev libbenchmark-dev libsqlite3-dev libopenmpi-dev openmpi-bin
  python3-numpy python3-matplotlib python3-h5py python3-scipy
  pybind11-dev python3-pybind11 python3-pytest python3-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
