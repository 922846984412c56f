#!/usr/bin/env bash
# Builds Release and measures speed: the Google Benchmark programs (plant derivative, one
# closed-loop step per attitude law with rteel, a whole 10 s hover), both engines
# (--engine scalar|batched) on every quadrotor variant in steps per CPU-second, the
# reference study experiments/bench64.ini with 1 and 2 threads (wall-time speedup, the
# default batched engine; and two independent 1-thread runs at once, the machine's own
# ceiling for that speedup; the part of the whole process beyond the simulations, process
# start-up alone and the whole-process speedup that part allows), peak memory for two
# simulated durations, and the per-simulation overhead of short simulations (20 000
# ten-step runs on the quadrotor and on integrator3, one thread), the set-up cost per
# sample (sampling, /samples, result rows) of a 1e6-sample study. Prints the targets of the
# performance issues and whether each is met. Extra arguments go to the benchmark binary
# (e.g. --benchmark_filter=Hover).
set -euo pipefail
source "$(dirname "$0")/setup_env.sh"
quadmc_install_deps test
quadmc_build quadmc quadmc_bench pd lee_abi _quadmc
Q="$QUADMC_BUILD/quadmc"
B="$QUADMC_BUILD/tests/quadmc_bench"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
cd "$QUADMC_ROOT"

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "== $("$Q" --version | grep 'vector math')"
echo "== Google Benchmark (single thread)"
"$B" --benchmark_min_time=1 "$@" | tee "$T/bench.txt"

echo "== reference study experiments/bench64.ini"
run() {  # threads duration label -> prints quadmc's throughput line, stores wall and peak RSS
  /usr/bin/time -f "%e %M" -o "$T/time_$3" \
    "$Q" run experiments/bench64.ini --threads "$1" --set "scenario.duration_s=$2" \
    --out "$T/$3.h5" --force --quiet | tee "$T/line_$3"
}
# Three alternating 1- and 2-thread pairs (this VM's speed drifts): the medians count.
for r in 1 2 3; do
  run 1 30 "t1_$r"
  run 2 30 "t2_$r"
done
run 2 5 short
median() {  # file... -> the median of their first fields
  for f in "$@"; do cut -d' ' -f1 "$f"; done | sort -g | sed -n 2p
}
w1=$(median "$T"/time_t1_*)
w2=$(median "$T"/time_t2_*)
m1=$(cut -d' ' -f2 "$T/time_t1_1")
m2=$(cut -d' ' -f2 "$T/time_t2_1")
read -r ws ms < "$T/time_short"
# The machine's own ceiling for two threads: two independent 1-thread processes at once
# (nothing shared but the machine), their aggregate speedup over one alone. On a VM whose
# two vCPUs slow each other down it is below 2, and no threading can beat it.
for r in 1 2 3; do
  /usr/bin/time -f "%e" -o "$T/pa_$r" "$Q" run experiments/bench64.ini --threads 1 \
    --set scenario.duration_s=30 --out "$T/pa_$r.h5" --force --quiet >/dev/null &
  /usr/bin/time -f "%e" -o "$T/pb_$r" "$Q" run experiments/bench64.ini --threads 1 \
    --set scenario.duration_s=30 --out "$T/pb_$r.h5" --force --quiet >/dev/null
  wait
  cat "$T/pa_$r" "$T/pb_$r" | sort -g | tail -1 > "$T/pair_$r"
done
wp=$(median "$T"/pair_*)
ceiling=$(awk -v a="$w1" -v b="$wp" 'BEGIN { printf "%.2f", 2 * a / b }')

# Both engines on every quadrotor variant: closed-loop steps per CPU-second of quadmc run's
# throughput line (bench64's sampled cases, 10 s each, one thread), the median of three
# runs of each engine taken in alternation (single runs on a shared VM vary by +-30 %).
engines() {  # variant engine -> steps per CPU-second
  "$Q" run experiments/bench64.ini --threads 1 --set "study.variants=$1" \
    --set "study.reference=$1" --set scenario.duration_s=10 --engine "$2" \
    --out "$T/eng.h5" --force --quiet |
    sed -E 's/.* ([0-9.e+]+) closed-loop steps per CPU-second.*/\1/'
}
median3() { printf '%s\n' "$@" | sort -g | sed -n 2p; }
VARIANTS=$("$Q" list | sed -n 's/^  quadrotor: //p' | tr -d '*')
: > "$T/engines.txt"
for v in $VARIANTS; do
  s1=$(engines "$v" scalar) b1=$(engines "$v" batched)
  s2=$(engines "$v" scalar) b2=$(engines "$v" batched)
  s3=$(engines "$v" scalar) b3=$(engines "$v" batched)
  echo "$v $(median3 "$s1" "$s2" "$s3") $(median3 "$b1" "$b2" "$b3")" \
    "$(printf '%s\n' "$b1" "$b2" "$b3" | sort -g | sed -n '1p;3p' | tr '\n' ' ')" \
    >> "$T/engines.txt"
done

# Controller plug-ins on the scalar engine (docs/plugins.md): the built-in lee against
# examples/plugins/lee (its law header behind the C ABI, the built-in's gains: the same
# trajectories) and the C pd, steps per CPU-second as above (medians of 3, alternating).
P="$QUADMC_BUILD/plugins"
"$Q" simulate experiments/bench64.ini --variant lee --set scenario.duration_s=0.01 \
  --out "$T/lee_cfg.h5" -q
lee_sets=$(/usr/bin/python3 - "$T/lee_cfg.h5" <<'PY'
import sys
import h5py
sec, sets = None, []
for line in h5py.File(sys.argv[1], "r").attrs["config"].splitlines():
    if line.startswith("["):
        sec = line.strip("[]")
    elif sec == "gains.lee" and " = " in line:
        k, v = line.split(" = ", 1)
        sets.append(f"--set gains.lee_abi.{k}={v}")
print(" ".join(sets))
PY
)
plugin_engine() {  # plugin variant extra-args -> steps per CPU-second (scalar engine)
  # shellcheck disable=SC2086
  "$Q" run experiments/bench64.ini --plugin "$P/$1.so" --threads 1 --set "study.variants=$2" \
    --set "study.reference=$2" --set scenario.duration_s=10 --engine scalar $3 \
    --out "$T/plug.h5" --force --quiet |
    sed -E 's/.* ([0-9.e+]+) closed-loop steps per CPU-second.*/\1/'
}
for r in 1 2 3; do
  engines lee scalar > "$T/plug_lee_$r"
  plugin_engine lee_abi lee_abi "$lee_sets" > "$T/plug_abi_$r"
  plugin_engine pd pd "" > "$T/plug_pd_$r"
done
plug_lee=$(sort -g "$T"/plug_lee_* | sed -n 2p)
plug_abi=$(sort -g "$T"/plug_abi_* | sed -n 2p)
plug_pd=$(sort -g "$T"/plug_pd_* | sed -n 2p)

# The same PD law as the C plug-in (examples/plugins/pd), a numba cfunc and a Python
# object (examples/python/my_controller.py), through quadmc.run on bench64's cases, one
# thread: closed-loop steps (the file's sim_steps) per CPU-second of the process.
py_line=$(PYTHONPATH="$QUADMC_BUILD/python" /usr/bin/python3 - "$QUADMC_BUILD" "$T" <<'PY' 2>/dev/null || echo "python controllers: not measured (no numba or no _quadmc)"
import os, sys, time, warnings
import h5py
sys.path.insert(0, "examples/python")
warnings.simplefilter("ignore")
import quadmc
import my_controller as m
build, tmp = sys.argv[1], sys.argv[2]
quadmc.load_plugin(os.path.join(build, "plugins", "pd.so"))
quadmc.register_cfunc("pd_numba", m.pd_compute, init=m.pd_init, state_size=40, params=m.PARAMS)
quadmc.register_controller("pd_python", m.PythonPd, params=m.PARAMS)
rate = {}
for v, d in (("pd", 10), ("pd_numba", 10), ("pd_python", 0.5)):
    best = 0.0
    for r in range(3 if v != "pd_python" else 1):
        out = os.path.join(tmp, f"py_{v}_{r}.h5")
        t = time.process_time()
        quadmc.run("experiments/bench64.ini", out=out, threads=1, progress=False,
                   set={"study.variants": v, "study.reference": v,
                        "scenario.duration_s": d})
        cpu = time.process_time() - t
        best = max(best, h5py.File(out, "r").attrs["sim_steps"] / cpu)
    rate[v] = best
print("python controllers (quadmc.run, bench64, 1 thread; best of 3): C pd %.2fM, numba cfunc %.2fM = %.0f %% of it (target >= 50 %%: %s), Python object %.3fM steps per CPU-second"
      % (rate["pd"] / 1e6, rate["pd_numba"] / 1e6, 100 * rate["pd_numba"] / rate["pd"],
         "met" if rate["pd_numba"] >= 0.5 * rate["pd"] else "NOT met", rate["pd_python"] / 1e6))
PY
)

# The turbulence-like case (scripts/turbulence_like.sh: mixer, motor lag, delay, sensor
# noise, Dryden, drag) on the default (batched) engine, rteel+asbs2, lee and pid, one
# thread: steps per CPU-second, the median of three runs.
scripts/turbulence_like.sh "$T/turbulence_like.ini"
turb_runs=()
for r in 1 2 3; do
  turb_runs+=("$("$Q" run "$T/turbulence_like.ini" --threads 1 \
    --set study.variants=rteel+asbs2,lee,pid --set study.reference=rteel+asbs2 \
    --out "$T/turb.h5" --force --quiet |
    sed -E 's/.* ([0-9.e+]+) closed-loop steps per CPU-second.*/\1/')")
done
turb=$(printf '%s\n' "${turb_runs[@]}" | sort -g | sed -n 2p)

# Short simulations: 20 000 runs of 10 control steps, one thread; the throughput line's
# wall and CPU seconds cover the simulations (and their file writing), not the set-up.
short() {  # config variant label
  "$Q" run "$1" --samples 20000 --threads 1 --set "study.variants=$2" \
    --set scenario.duration_s=0.01 --out "$T/short_$3.h5" --force --quiet > "$T/short_$3.txt"
  sed -E 's/.* ([0-9]+) simulations.*wall ([0-9.]+) s, CPU ([0-9.]+) s.*/\1 \2 \3/' "$T/short_$3.txt"
}
read -r nq wq cq < <(short experiments/bench64.ini rteel+asbs2 quad)
read -r ni wi ci < <(short experiments/figures/fig5_5.ini rteel int3)

# Set-up cost per sample (sampling, /samples written, result rows allocated): runs stopped
# right after set-up for 1e5 and 1e6 samples; the rows' memory is what a second variant
# adds. Time is shown including the row (a second variant's time is too noisy to split).
setup() {  # samples variants label -> "wall_s peak_kb"
  /usr/bin/time -f "%e %M" -o "$T/setup_$3" "$Q" run experiments/ci_smoke.ini \
    --samples "$1" --set study.sampler=random --set "study.variants=$2" \
    --set study.reference=rteel+asbs2 --set study.traces=0 --threads 1 \
    --out "$T/setup_$3.h5" --force --quiet --debug-signal-at setup 2>/dev/null || true
  tail -n 1 "$T/setup_$3"
}
read -r sw0 sm0 < <(setup 100000 rteel+asbs2 small)
read -r sw1 sm1 < <(setup 1000000 rteel+asbs2 one)
read -r _ sm2 < <(setup 1000000 rteel+asbs2,teel+asbs2 two)

steps=$(grep -E '^BM_ClosedLoopStep/rteel\+asbs2' "$T/bench.txt" | grep -oE 'steps_per_s=[0-9.]+[kMG]?' | cut -d= -f2)
speedup=$(awk -v a="$w1" -v b="$w2" 'BEGIN { printf "%.2f", a / b }')
# The run's own wall time (its throughput line: the simulations and their file writing,
# without process start-up, set-up and the summary statistics).
rw1=$(for f in "$T"/line_t1_*; do sed -E 's/.*wall ([0-9.]+) s.*/\1/' "$f"; done | sort -g | sed -n 2p)
rw2=$(for f in "$T"/line_t2_*; do sed -E 's/.*wall ([0-9.]+) s.*/\1/' "$f"; done | sort -g | sed -n 2p)
# The whole process beyond the simulations, per run (the process's wall time less its
# throughput line's), median of three per thread count.
serial() {  # t1|t2 -> median over runs of whole - simulations
  for r in 1 2 3; do
    awk -v a="$(cut -d' ' -f1 "$T/time_$1_$r")" \
      -v b="$(sed -E 's/.*wall ([0-9.]+) s.*/\1/' "$T/line_$1_$r")" 'BEGIN { print a - b }'
  done | sort -g | sed -n 2p
}
s1=$(serial t1)
s2=$(serial t2)
# Lane occupancy of the batched engine in that study: the lane-steps of the samples over
# those the batches ran (a batch runs as long as its longest lane; a failed lane idles).
# Refilling a failed lane with the next sample could gain at most the idle share.
occupancy=$(/usr/bin/python3 - "$T/t1_1.h5" 30 <<'PY'
import re, sys
import h5py
import numpy as np
f = h5py.File(sys.argv[1], "r")
duration = float(sys.argv[2])
w = int(re.search(r"\((\d+) lanes", f.attrs["vector_math"]).group(1))
used = run = 0.0
for name in f["variants"]:
    g = f["variants"][name]
    ok = g["status"][()] == 0
    t = np.where(ok, duration, g["metrics/fail_time_s"][()])
    for i in range(0, len(t), w):
        used += t[i:i + w].sum()
        run += w * t[i:i + w].max()  # a partial batch computes its padding lanes too
print(f"{100 * used / run:.2f} % of lane-steps busy ({w} lanes; refill could gain at most {100 * (run / used - 1):.2f} %)")
PY
)
run_speedup=$(awk -v a="$rw1" -v b="$rw2" 'BEGIN { printf "%.2f", a / b }')
echo
echo "== targets"
echo "single thread rteel+asbs2 hover, 1 kHz, RK4 1 substep: ${steps} closed-loop steps/s (target >= 1M)"
echo "quadmc run, 64 samples (batched engine; medians of three alternating 1/2-thread pairs): whole process 1 thread ${w1} s, 2 threads ${w2} s wall: speedup ${speedup}x; simulations (throughput line) ${rw1} s vs ${rw2} s: speedup ${run_speedup}x (target >= 1.9x)"
# Amdahl: the whole process adds a part the threads do not share (start-up, set-up, file
# creation, the summary statistics' serial parts); with it, even a perfect 2x simulation
# part bounds the whole-process speedup.
# Process start-up alone (loading the shared libraries: Debian's HDF5 brings libcurl and
# its TLS, Kerberos and LDAP libraries; OpenMPI its own): 20 runs of `quadmc --version`.
TIMEFORMAT=%R
startup=$( { time for _ in $(seq 20); do "$Q" --version >/dev/null 2>&1; done; } 2>&1 )
unset TIMEFORMAT
awk -v a="$w1" -v c="$rw1" -v s1="$s1" -v s2="$s2" -v u="$startup" 'BEGIN {
  printf "whole process beyond the simulations: %.3f s at 1 thread, %.3f s at 2 threads (process start-up alone, quadmc --version: %.3f s); with a perfect 2.00x simulation part the whole process would reach at most %.2fx\n",
    s1, s2, u / 20, a / (c / 2 + s2) }'
echo "two independent 1-thread runs at once (this machine's ceiling for 2 threads): the slower ${wp} s wall against ${w1} s alone: aggregate ${ceiling}x"
echo "batched engine lane occupancy (bench64, 30 s): ${occupancy}"
echo "peak memory, 2 threads: ${m2} KB with 30 s runs, ${ms} KB with 5 s runs (independent of duration)"
awk -v n="$nq" -v w="$wq" -v c="$cq" -v s="$steps" 'BEGIN {
  if (s ~ /M$/) { sub(/M$/, "", s); s *= 1e6 } else if (s ~ /k$/) { sub(/k$/, "", s); s *= 1e3 }
  step = 1 / s;  # seconds per closed-loop step
  printf "short simulations, quadrotor rteel+asbs2 (%d x 10 steps, 1 thread): %.0f per CPU-second, %.0f per wall-second; %.1f us CPU, %.1f us wall per simulation, of which %.1f us CPU / %.1f us wall beyond its steps (target <= 10 / 15; all %d in <= 0.3 s wall: %s)\n",
    n, n / c, n / w, 1e6 * c / n, 1e6 * w / n, 1e6 * (c / n - 10 * step), 1e6 * (w / n - 10 * step), n, (w <= 0.3 ? "met" : "NOT met") }'
awk -v n="$ni" -v w="$wi" -v c="$ci" 'BEGIN {
  printf "short simulations, integrator3 rteel (%d x 10 steps, 1 thread): %.0f per CPU-second, %.0f per wall-second; %.1f us CPU, %.1f us wall per simulation\n",
    n, n / c, n / w, 1e6 * c / n, 1e6 * w / n }'
awk -v w0="$sw0" -v w1="$sw1" -v m0="$sm0" -v m1="$sm1" -v m2="$sm2" 'BEGIN {
  n = 900000; rm = (m2 - m1) * 1024 / 1e6; t = 1e6 * (w1 - w0) / n;
  printf "set-up of 1e6 samples (random sampler, 1 variant, 1 thread): %.2f s, %.0f MB peak; per sample: %.0f B beyond its result row of %.0f B (target <= 100 B: %s), %.2f us including its row (target <= 1 us beyond the row: %s)\n",
    w1, m1 / 1024, (m1 - m0) * 1024 / n - rm, rm, ((m1 - m0) * 1024 / n - rm <= 100 ? "met" : "NOT met"), t, (t <= 1 ? "met" : "not shown") }'
echo
echo "== engines: closed-loop steps per CPU-second, one thread (bench64 cases, 10 s, hover, 1 kHz; medians of 3)"
awk 'BEGIN { printf "%-12s %10s %10s %13s %7s  %s\n", "variant", "scalar", "batched", "(its 3 runs)", "ratio", "target (batched)" }
  { t = ($1 == "rteel+asbs2") ? 6e6 : 4e6;
    printf "%-12s %9.2fM %9.2fM %13s %6.2fx  >= %.0fM: %s\n", $1, $2 / 1e6, $3 / 1e6,
      sprintf("%.2f-%.2fM", $4 / 1e6, $5 / 1e6), $3 / $2, t / 1e6, ($3 >= t ? "met" : "NOT met") }' "$T/engines.txt"
for s in "whole process:$speedup" "simulations:$run_speedup"; do
  awk -v s="${s#*:}" 'BEGIN { exit !(s >= 1.9) }' && echo "speedup target (>= 1.9x), ${s%%:*}: met (${s#*:}x)" ||
    echo "speedup target (>= 1.9x), ${s%%:*}: NOT met (${s#*:}x)"
done
awk -v l="$plug_lee" -v a="$plug_abi" -v p="$plug_pd" 'BEGIN {
  printf "plug-ins, scalar engine (bench64, 10 s, 1 thread; medians of 3): built-in lee %.2fM, lee through the C ABI (examples/plugins/lee) %.2fM = %.0f %% of it (target >= 80 %%: %s), C pd (examples/plugins/pd) %.2fM steps per CPU-second\n",
    l / 1e6, a / 1e6, 100 * a / l, (a >= 0.8 * l ? "met" : "NOT met"), p / 1e6 }'
echo "$py_line"
awk -v t="$turb" -v p="$("$Q" --version | sed -n 's/^vector math: \([a-z0-9]*\).*/\1/p')" 'BEGIN {
  printf "turbulence-like case (mixer, lag 20 ms, delay 2.4 ms, sensor noise, Dryden, drag; rteel+asbs2, lee, pid; default engine, 1 thread; median of 3): %.2fM steps per CPU-second on %s (target >= 4M on AVX2: %s)\n",
    t / 1e6, p, (p == "avx2" ? (t >= 4e6 ? "met" : "NOT met") : "run with QUADMC_SIMD=avx2") }'
echo
echo "== quadmc rare: simulations per estimate (subset simulation, N = 1000, p0 = 0.1, seed 1, on P(sum(u)/sqrt(10) >= beta), u standard normal in 10-d; crude: simulations crude Monte Carlo needs for the same coefficient of variation)"
grep -E '^BM_SubsetSimulation/' "$T/bench.txt" | awk '
  function c(name,   m) { return match($0, " " name "=[0-9.e+-]+[kMGmunp]?") ? val(substr($0, RSTART + length(name) + 2, RLENGTH - length(name) - 2)) : -1 }
  function val(s,   u, x) { u = substr(s, length(s)); x = s + 0;
    if (u == "k") x *= 1e3; else if (u == "M") x *= 1e6; else if (u == "G") x *= 1e9;
    else if (u == "m") x *= 1e-3; else if (u == "u") x *= 1e-6; else if (u == "n") x *= 1e-9; else if (u == "p") x *= 1e-12;
    return x }
  BEGIN { printf "%10s %10s %8s %14s %16s %8s\n", "exact P", "estimate", "sims", "CoV (bound)", "crude for bound", "ratio" }
  { printf "%10.3g %10.3g %8d %6.3f (%5.3f) %16.3g %7.0fx\n", c("exact"), c("estimate"), c("sims"), c("cov"), c("cov_max"), c("crude_sims"), c("crude_sims") / c("sims") }'
