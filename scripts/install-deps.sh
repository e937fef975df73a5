#!/usr/bin/env bash
# Installs every build and test dependency of hvi from Debian 12 packages.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libfftw3-dev libeigen3-dev libopencv-dev libhdf5-dev libceres-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libtomlplusplus-dev
  nlohmann-json3-dev libfmt-dev libsqlite3-dev libflac-dev libpugixml-dev ccache
  libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  paraview python3-paraview python3-h5py xvfb
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
