#!/usr/bin/env bash
# Shared by scripts/test.sh, scripts/demo.sh and friends: installs the Debian packages
# quadmc needs (only those missing) and configures + builds a Release tree in ./build.
# Source it, then call `quadmc_install_deps` and `quadmc_build [targets...]`.

QUADMC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
QUADMC_BUILD="${QUADMC_BUILD:-$QUADMC_ROOT/build}"

QUADMC_PACKAGES=(
  g++ cmake make git time
  libeigen3-dev libhdf5-dev hdf5-tools libhwy-dev libsleef-dev libxsimd-dev
  libboost-dev libboost-program-options-dev
  libgtest-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  python3-numpy python3-h5py python3-matplotlib
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-pandas python3-numba
  clang libclang-rt-14-dev libomp-dev
  chromium
)

quadmc_install_deps() {
  local missing=()
  for p in "${QUADMC_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  echo "quadmc: installing missing packages: ${missing[*]}" >&2
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
      echo "quadmc: need root (or sudo) to install: ${missing[*]}" >&2
      return 1
    fi
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

quadmc_build() {
  cmake -S "$QUADMC_ROOT" -B "$QUADMC_BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
  if [ $# -gt 0 ]; then
    local t args=()
    for t in "$@"; do args+=(--target "$t"); done
    cmake --build "$QUADMC_BUILD" -j"$(nproc)" "${args[@]}"
  else
    cmake --build "$QUADMC_BUILD" -j"$(nproc)"
  fi
}
