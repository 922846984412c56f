#!/usr/bin/env bash
# Installs what is missing, builds quadmc (Release) and runs the main job: the default
# Monte Carlo study (experiments/default.ini), then prints its summary table.
set -euo pipefail
source "$(dirname "$0")/setup_env.sh"
quadmc_install_deps
quadmc_build quadmc
cd "$QUADMC_ROOT"
mkdir -p results
"$QUADMC_BUILD/quadmc" run experiments/default.ini --out results/default.h5 --force
"$QUADMC_BUILD/quadmc" summarize results/default.h5
