#!/usr/bin/env bash
# Before/after speed of two quadmc binaries (e.g. the build of the last commit and this
# one): closed-loop steps per CPU-second of every quadrotor variant on both engines, one
# thread, the 64 cases of experiments/bench64.ini for 10 s; three alternating runs per
# binary (this VM's speed drifts), the medians and their ratio NEW/OLD. Then the same on a
# turbulence.ini-like case (mixer, motor lag 20 ms, delay 2.4 ms, sensor noise and bias,
# Dryden turbulence at W20 = 8 m/s, drag; 30 cases of 30 s, rteel+asbs2, lee and pid).
# QUADMC_SIMD (avx512, avx2, baseline) chooses the path of both binaries.
#
# usage: scripts/engine_compare.sh OLD_QUADMC NEW_QUADMC
set -euo pipefail
if [ $# -ne 2 ]; then
  sed -n 2,9p "$0"
  exit 2
fi
OLD="$1"
NEW="$2"
cd "$(dirname "$0")/.."
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
rate() {  # binary config variants -> steps per CPU-second
  "$1" run "$2" --threads 1 --set "study.variants=$3" --set "study.reference=${3%%,*}" \
    "${@:4}" --out "$T/o.h5" --force --quiet |
    sed -E 's/.* ([0-9.e+]+) closed-loop steps per CPU-second.*/\1/'
}
median3() { printf '%s\n' "$@" | sort -g | sed -n 2p; }
echo "== $("$NEW" --version | grep 'vector math')"
printf '%-8s %-12s %10s %10s %7s\n' engine variant old new ratio
for engine in batched scalar; do
  for v in teel+bs teel+abs teel+sbs teel+asbs1 teel+asbs2 rteel+bs rteel+abs rteel+sbs \
           rteel+asbs1 rteel+asbs2 lee pid; do
    a=() b=()
    for r in 1 2 3; do
      a+=("$(rate "$OLD" experiments/bench64.ini "$v" --engine "$engine" \
             --set scenario.duration_s=10)")
      b+=("$(rate "$NEW" experiments/bench64.ini "$v" --engine "$engine" \
             --set scenario.duration_s=10)")
    done
    o="$(median3 "${a[@]}")" n="$(median3 "${b[@]}")"
    printf '%-8s %-12s %10s %10s %7s\n' "$engine" "$v" "$o" "$n" \
      "$(awk -v n="$n" -v o="$o" 'BEGIN { printf "%.3f", n / o }')"
  done
done
# The turbulence-like case (scripts/turbulence_like.sh).
scripts/turbulence_like.sh "$T/turbulence_like.ini"
a=() b=()
for r in 1 2 3; do
  a+=("$(rate "$OLD" "$T/turbulence_like.ini" rteel+asbs2,lee,pid)")
  b+=("$(rate "$NEW" "$T/turbulence_like.ini" rteel+asbs2,lee,pid)")
done
o="$(median3 "${a[@]}")" n="$(median3 "${b[@]}")"
printf '%-8s %-12s %10s %10s %7s\n' default turbulence "$o" "$n" \
  "$(awk -v n="$n" -v o="$o" 'BEGIN { printf "%.3f", n / o }')"
