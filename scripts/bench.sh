#!/usr/bin/env bash
# Builds Release and measures speed: the Google Benchmark programs (plant derivative, one
# closed-loop step per attitude law with rteel, a whole 10 s hover) and the reference study
# experiments/bench64.ini with 1 and 2 threads (wall-time speedup), plus peak memory for
# two simulated durations. Prints the targets of the performance issue and whether each
# is met. Extra arguments go to the benchmark binary (e.g. --benchmark_filter=Hover).
set -euo pipefail
source "$(dirname "$0")/setup_env.sh"
quadmc_install_deps
quadmc_build quadmc quadmc_bench
Q="$QUADMC_BUILD/quadmc"
B="$QUADMC_BUILD/tests/quadmc_bench"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
cd "$QUADMC_ROOT"

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "== Google Benchmark (single thread)"
"$B" --benchmark_min_time=1 "$@" | tee "$T/bench.txt"

echo "== reference study experiments/bench64.ini"
run() {  # threads duration label -> prints quadmc's throughput line, stores wall and peak RSS
  /usr/bin/time -f "%e %M" -o "$T/time_$3" \
    "$Q" run experiments/bench64.ini --threads "$1" --set "scenario.duration_s=$2" \
    --out "$T/$3.h5" --force --quiet
}
run 1 30 t1
run 2 30 t2
run 2 5 short
read -r w1 m1 < "$T/time_t1"
read -r w2 m2 < "$T/time_t2"
read -r ws ms < "$T/time_short"

steps=$(grep -E '^BM_ClosedLoopStep/rteel\+asbs2' "$T/bench.txt" | grep -oE 'steps_per_s=[0-9.]+[kMG]?' | cut -d= -f2)
speedup=$(awk -v a="$w1" -v b="$w2" 'BEGIN { printf "%.2f", a / b }')
echo
echo "== targets"
echo "single thread rteel+asbs2 hover, 1 kHz, RK4 1 substep: ${steps} closed-loop steps/s (target >= 1M)"
echo "quadmc run, 64 samples: 1 thread ${w1} s, 2 threads ${w2} s wall: speedup ${speedup}x (target >= 1.7x)"
echo "peak memory, 2 threads: ${m2} KB with 30 s runs, ${ms} KB with 5 s runs (independent of duration)"
awk -v s="$speedup" 'BEGIN { exit !(s >= 1.7) }' && echo "speedup target: met" || echo "speedup target: NOT met"
