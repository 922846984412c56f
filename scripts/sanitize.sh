#!/usr/bin/env bash
# Builds an AddressSanitizer + UndefinedBehaviorSanitizer tree (build-asan) and runs the
# whole test suite in it: any memory error, leak or undefined behaviour fails the run.
# Open MPI's own leaks are suppressed (tests/sanitize/lsan.supp), nothing of quadmc is.
set -euo pipefail
source "$(dirname "$0")/setup_env.sh"
quadmc_install_deps
B="${QUADMC_ASAN_BUILD:-$QUADMC_ROOT/build-asan}"
# -O1, as AddressSanitizer's documentation advises: half the compile time of -O3 for the
# large registry unit, and IEEE arithmetic either way (no -ffast-math), so the golden
# digests hold in this tree too. -O2, measured: the registry unit 135 s to compile against
# 87 s, and the instrumented closed loop hardly faster (experiments/bench64.ini, 5 s, one
# thread: scalar engine 19.8 s against 19.1 s, batched 9.5 s against 11.7 s); the
# sanitizers' checks, not the optimisation level, make the tests slow here.
# shellcheck disable=SC2046
cmake -S "$QUADMC_ROOT" -B "$B" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-g1 $(quadmc_launcher) \
  "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" \
  -DQUADMC_SANITIZE=ON -DQUADMC_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$B" -j"$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
# The slow unwinder gives full stacks through Open MPI's libraries (the fast one stops in
# code built without frame pointers, and the suppressions could not match); Open MPI's
# components stay loaded until exit so their frames have names.
export LSAN_OPTIONS="suppressions=$QUADMC_ROOT/tests/sanitize/lsan.supp:print_suppressions=0:fast_unwind_on_malloc=0"
export OMPI_MCA_mca_base_component_disable_dlclose=1
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The `scripts` label (Python plotting, report, claims and figure-config checks) runs in the
# Release tree only: those scripts drive quadmc through the same commands the C++ CLI tests
# run here, and under ASan they would add minutes to CI without reaching new C++ code. The
# `slow` label likewise (the Sobol ground-truth check: 20 sensitivity studies of the code
# the other sensitivity tests run here).
ctest --test-dir "$B" --output-on-failure -j"$(nproc)" -LE '^(scripts|slow)$'
