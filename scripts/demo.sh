#!/usr/bin/env bash
# Installs what is missing, builds quadmc (Release) and runs the main job.
set -euo pipefail
source "$(dirname "$0")/setup_env.sh"
quadmc_install_deps
quadmc_build quadmc
mkdir -p "$QUADMC_ROOT/results"
"$QUADMC_BUILD/quadmc" simulate --variant teel+bs --set scenario.duration_s=60 \
  --out "$QUADMC_ROOT/results/demo_hover.h5"
