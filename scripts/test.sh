#!/usr/bin/env bash
# Installs what is missing (Debian packages), builds (Release) and runs every test.
# Exit status is non-zero on any failure.
set -euo pipefail
source "$(dirname "$0")/setup_env.sh"
quadmc_install_deps
quadmc_build
ctest --test-dir "$QUADMC_BUILD" --output-on-failure -j"$(nproc)"
