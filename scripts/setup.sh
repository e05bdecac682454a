#!/usr/bin/env bash
# Installs the Debian packages granwave needs (only those missing), then configures and builds
# into build/. Safe to run again: a second run installs nothing and rebuilds only what changed.
# Usage: setup.sh [--target NAME]... [--readers] [cmake configure arguments]; without --target, everything
# (granwave, the tests, the benchmarks) is built.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake g++ make pkg-config git libeigen3-dev libfftw3-dev libhdf5-dev hdf5-tools
  libosmesa6-dev libegl-dev libopengl-dev libegl-mesa0 libpng-dev libfreetype-dev fonts-dejavu-core libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev python3 python3-matplotlib python3-h5py python3-numpy
  libsuitesparse-dev libspectra-dev libopenblas0-serial libopenmpi-dev openmpi-bin ffmpeg)
# --readers: the programs the tests check granwave's files with (LAMMPS, ParaView's XDMF
# readers, ASE's dump and extended XYZ readers, xarray through h5netcdf, scipy's dense
# eigensolver; ~700 MB, so not by default: those tests are skipped without them), and strace,
# which tests/cli/test_concurrency_cli.cpp injects delays, write errors and kills with.
for a in "$@"; do
  [ "$a" = "--readers" ] && packages+=(lammps python3-paraview python3-ase python3-xarray python3-h5netcdf python3-scipy strace)
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing missing Debian packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

targets=()
names=()
configure=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--target" ] && [ $# -ge 2 ]; then targets+=(--target "$2"); names+=("$2"); shift 2
  elif [ "$1" = "--readers" ]; then shift
  else configure+=("$1"); shift
  fi
done
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${configure[@]+"${configure[@]}"}
cmake --build build -j "$jobs" ${targets[@]+"${targets[@]}"}
echo "setup: built ${names[*]:-everything} in build/"
