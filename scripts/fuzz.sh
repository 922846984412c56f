#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz (clang, AddressSanitizer, UBSan) and runs
# each for FUZZ_SECONDS seconds (default 30; FUZZ_SEED fixes libFuzzer's seed, default 0 =
# random) on a copy of its seed corpus: the INI/config
# reader, the distribution parser and the study-file readers (edited through HDF5, and
# damaged at the byte level: fuzz_h5_bytes). A crash, leak, undefined
# behaviour or broken property fails the run; the input that caused it is kept in
# build-fuzz/artifacts.
set -euo pipefail
source "$(dirname "$0")/setup_env.sh"
quadmc_install_deps
B="${QUADMC_FUZZ_BUILD:-$QUADMC_ROOT/build-fuzz}"
S="${FUZZ_SECONDS:-30}"
# -O1, as libFuzzer's documentation builds its harnesses: the harnesses parse and
# sample, they never run the closed loop, and -O3 costs the instrumented library's two
# largest units twice and 1.5 times the compile time (measured with clang 14: the generic
# batched engine 343 s at -O3 against 172 s at -O1, the registry 118 s against 79 s).
# -O0 would compile in 0.6 of the time but run the harnesses 3-5 times slower in their
# fixed FUZZ_SECONDS (measured: fuzz_config 1374 against 6309 inputs in 20 s); with
# ccache the compile is paid once per change anyway.
# shellcheck disable=SC2046
CC=clang CXX=clang++ cmake -S "$QUADMC_ROOT" -B "$B" -DCMAKE_BUILD_TYPE=Release $(quadmc_launcher) \
  -DCMAKE_CXX_FLAGS=-g1 "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" \
  -DQUADMC_FUZZ=ON -DQUADMC_MPI=OFF >/dev/null
cmake --build "$B" -j"$(nproc)" --target fuzz_config fuzz_distribution fuzz_study_reader fuzz_h5_bytes
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
mkdir -p "$B/artifacts"
# FUZZ_HARNESSES picks harnesses (default: all four, as CI runs them).
for name in ${FUZZ_HARNESSES:-config distribution study_reader h5_bytes}; do
  mkdir -p "$T/$name"
  cp "$QUADMC_ROOT/tests/fuzz/corpus/$name/"* "$T/$name/"
  echo "== fuzz_$name, ${S} s"
  supp="$QUADMC_ROOT/tests/sanitize/lsan.supp"
  [ -f "$QUADMC_ROOT/tests/fuzz/$name.lsan.supp" ] && supp="$QUADMC_ROOT/tests/fuzz/$name.lsan.supp"
  if ! LSAN_OPTIONS="suppressions=$supp:print_suppressions=0" \
      "$B/tests/fuzz/fuzz_$name" -max_total_time="$S" -seed="${FUZZ_SEED:-0}" \
      -timeout=20 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$B/artifacts/$name-" "$T/$name" \
      > "$T/$name.log" 2>&1; then
    grep -v -E "^#[0-9]+ " "$T/$name.log" | tail -n 60
    echo "fuzz_$name FAILED (input kept in $B/artifacts)" >&2
    exit 1
  fi
  grep -E '^(#[0-9]+ *DONE|stat::number_of_executed_units|stat::new_units_added)' "$T/$name.log" || true
  # A run that passed crashed nowhere in the harness: an oom- file left by the damage
  # probe's child (fuzz_h5_bytes: HDF5 allocating for a damaged extent, then refused) is
  # not a finding.
  rm -f "$B/artifacts/$name-"*
done
echo "fuzz: every harness ran ${S} s without a failure"
