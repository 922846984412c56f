#!/usr/bin/env bash
# Reproduces the dissertation's simulation figures (5.2-5.6, 6.5-6.9, 7.5-7.23, 8.1-8.22)
# and the two examples of Lee et al. 2010 (fig_lee2010_helix.png, fig_lee2010_flip.png):
# installs what is missing, builds quadmc (Release, into $QUADMC_BUILD, default build/), runs
# the simulations into OUTDIR/data/<run>.h5, writes OUTDIR/fig_<chapter>_<number>.png and
# the page OUTDIR/index.html (scripts/figures_index.py: captions, commands, claims), and
# re-measures every claim of the README (scripts/claims.py -> results/claims.{md,json}).
#
#   scripts/reproduce_figures.sh [OUTDIR]        # default: results/figures
#
# The run list and the figure definitions live in scripts/figures.py only
# (`/usr/bin/python3 scripts/figures.py --list-runs` prints the quadmc commands).
set -euo pipefail
source "$(dirname "$0")/setup_env.sh"

OUTDIR="${1:-$QUADMC_ROOT/results/figures}"
PY=/usr/bin/python3
SCRIPTS="$QUADMC_ROOT/scripts"

quadmc_install_deps test
quadmc_build quadmc

# The plots need Debian's numpy, h5py and matplotlib, seen by the system interpreter only
# (not by a python3 that comes first on PATH); quadmc_plot.py --check prints the hint.
if [ ! -x "$PY" ]; then
  echo "reproduce_figures: $PY not found; install it and the plotting modules with:" >&2
  echo "  apt-get install python3 python3-numpy python3-h5py python3-matplotlib" >&2
  exit 1
fi
"$PY" "$SCRIPTS/quadmc_plot.py" --check || exit 1

mkdir -p "$OUTDIR/data"
start=$SECONDS
# 1. every simulation the figures need (quadmc simulate ... --out OUTDIR/data/<run>.h5 --quiet)
"$PY" "$SCRIPTS/figures.py" --quadmc "$QUADMC_BUILD/quadmc" --data "$OUTDIR/data"
# 2. the figures
"$PY" "$SCRIPTS/figures.py" --data "$OUTDIR/data" --out "$OUTDIR"
# 3. every claim of experiments/claims.py re-measured -> results/claims.{md,json} (fails
#    naming a claim that no longer measures its value; QUADMC_SKIP_CLAIMS=1 skips it)
if [ "${QUADMC_SKIP_CLAIMS:-0}" != 1 ]; then
  "$PY" "$SCRIPTS/claims.py" --quadmc "$QUADMC_BUILD/quadmc"
  "$PY" "$SCRIPTS/claims.py" --check-readme
fi
# 4. OUTDIR/index.html: every figure with its caption, the commands of its runs and the
#    dissertation's claims about it with the measured numbers (results/claims.json)
"$PY" "$SCRIPTS/figures_index.py" "$OUTDIR"
echo "reproduce_figures: done in $((SECONDS - start)) s -> $OUTDIR"
