# Sourced by the bench scripts: installs Debian's lammps (the `lmp` binary) when it is missing.
if ! command -v lmp >/dev/null 2>&1; then
  echo "bench: installing Debian's lammps" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq lammps >/dev/null
fi
