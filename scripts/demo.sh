#!/usr/bin/env bash
# Installs what is missing, builds quadmc (Release) and runs the main job: the default
# Monte Carlo study (experiments/default.ini), then prints its summary table.
set -euo pipefail
source "$(dirname "$0")/setup_env.sh"
quadmc_install_deps build
quadmc_build quadmc
cd "$QUADMC_ROOT"
mkdir -p results
start=$(date +%s.%N)
"$QUADMC_BUILD/quadmc" run experiments/default.ini --out results/default.h5 --force
end=$(date +%s.%N)
"$QUADMC_BUILD/quadmc" summarize results/default.h5
# The time the README and experiments/default.ini quote: the study alone, build excluded.
awk -v a="$start" -v b="$end" -v n="$(nproc)" \
  'BEGIN { printf "demo: the default study took %.1f s (wall) on %d cores\n", b - a, n }'

