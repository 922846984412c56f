#!/usr/bin/env bash
# Shared by scripts/test.sh, scripts/demo.sh and friends: installs the Debian packages
# quadmc needs (only those missing) and configures + builds a Release tree in ./build.
# Source it, then call `quadmc_install_deps [build|test|all]` and
# `quadmc_build [targets...]`.

QUADMC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
QUADMC_BUILD="${QUADMC_BUILD:-$QUADMC_ROOT/build}"

# The Debian packages, by what needs them (README "Set-up" lists the three groups; the
# test ReadmeKeys.SetUpSectionListsEveryInstalledPackage checks it):
# building quadmc and running the main job (scripts/demo.sh):
QUADMC_PACKAGES_BUILD=(
  g++ cmake make git
  libeigen3-dev libhdf5-dev libhwy-dev libboost-dev libboost-program-options-dev
)
# what the test suite adds (scripts/test.sh; also bench.sh, reproduce_figures.sh):
QUADMC_PACKAGES_TEST=(
  time hdf5-tools libsleef-dev libxsimd-dev
  libgtest-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  python3-numpy python3-h5py python3-matplotlib
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-pandas python3-numba mkdocs
  python3-yaml python3-openturns ccache
)
# what the sanitizer, fuzz and report-in-a-browser checks add (CI's .ci/run):
QUADMC_PACKAGES_CHECKS=(
  clang libclang-rt-14-dev libomp-dev
  chromium
)

# quadmc_install_deps [build|test|all]: installs the missing packages of that level and
# the ones below it (default all).
quadmc_install_deps() {
  local level="${1:-all}" wanted=("${QUADMC_PACKAGES_BUILD[@]}")
  case "$level" in
    build) ;;
    test) wanted+=("${QUADMC_PACKAGES_TEST[@]}") ;;
    all) wanted+=("${QUADMC_PACKAGES_TEST[@]}" "${QUADMC_PACKAGES_CHECKS[@]}") ;;
    *) echo "quadmc_install_deps: unknown level '$level' (build, test or all)" >&2; return 2 ;;
  esac
  local missing=()
  for p in "${wanted[@]}"; do
    if ! quadmc_have "$p"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    quadmc_ccache_env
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
  quadmc_ccache_env
}

# Whether a Debian package is installed.
quadmc_have() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"
}

# quadmc_build [targets...]: configures and builds the Release tree; the test suite is
# configured only when GoogleTest is there (a build-level machine has no libgtest-dev).
# The compiler launcher of every build the scripts configure: ccache when it is installed
# (the test packages), keyed on the sources relative to the clone (CCACHE_BASEDIR) and not
# on the directory it builds in (CCACHE_NOHASHDIR), so a fresh clone of the same commit --
# as CI builds, three trees of it, and the workflow test a fourth -- compiles each unit
# once per compiler and flags; nothing else changes (the objects are the compiler's).
# QUADMC_CCACHE=0 turns it off. Prints the CMake arguments.
# (Called as $(quadmc_launcher), a subshell: the ccache settings are exported by
# quadmc_ccache_env, which every script runs through quadmc_install_deps.)
quadmc_launcher() {
  if [ "${QUADMC_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
    echo "-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
  fi
}

quadmc_ccache_env() {
  if [ "${QUADMC_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
    export CCACHE_BASEDIR="$QUADMC_ROOT" CCACHE_NOHASHDIR=1
  fi
}

quadmc_build() {
  local tests=OFF
  if quadmc_have libgtest-dev; then tests=ON; fi
  # shellcheck disable=SC2046
  cmake -S "$QUADMC_ROOT" -B "$QUADMC_BUILD" -DCMAKE_BUILD_TYPE=Release \
    -DQUADMC_BUILD_TESTS="$tests" $(quadmc_launcher) >/dev/null
  if [ $# -gt 0 ]; then
    local t args=()
    for t in "$@"; do args+=(--target "$t"); done
    cmake --build "$QUADMC_BUILD" -j"$(nproc)" "${args[@]}"
  else
    cmake --build "$QUADMC_BUILD" -j"$(nproc)"
  fi
}
