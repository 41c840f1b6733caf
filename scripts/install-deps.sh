#!/usr/bin/env bash
# Installs the Debian packages greenpack needs to build, test and benchmark.
# Idempotent: packages already installed are skipped; runs apt-get only when something is missing.
set -euo pipefail
PKGS=(cmake g++ make ninja-build libfftw3-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
      libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox lammps openmpi-bin
      python3 python3-numpy python3-vtk9 python3-pytest python3-pandas python3-matplotlib time chromium strace)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
