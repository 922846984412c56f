#!/usr/bin/env bash
# CTest smoke test of the plotting scripts: plot_study.py on the ci_smoke study output and
# one dissertation figure through figures.py; checks that non-empty PNGs appear.
# Exits 77 (reported as skipped) when Debian's numpy/h5py/matplotlib are not installed.
set -euo pipefail
QUADMC="$1"
ROOT="$2"
PY=/usr/bin/python3
if [ ! -x "$PY" ] || ! "$PY" -c "import numpy, h5py, matplotlib" 2>/dev/null; then
  echo "SKIPPED: /usr/bin/python3 with numpy, h5py, matplotlib not available" \
       "(apt-get install python3-numpy python3-h5py python3-matplotlib)"
  exit 77
fi
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
"$QUADMC" run "$ROOT/experiments/ci_smoke.ini" --out "$T/smoke.h5" --quiet
"$PY" "$ROOT/scripts/plot_study.py" "$T/smoke.h5" "$T/plots"
for f in box_pos_rms ecdf_pos_tail_max failure_rates effort_vs_error rank_correlation; do
  test -s "$T/plots/$f.png" || { echo "missing or empty: $f.png"; exit 1; }
done
"$PY" "$ROOT/scripts/figures.py" --quadmc "$QUADMC" --data "$T/figdata" --out "$T/figs" --only 5.2
test -s "$T/figs/fig_5_2.png" || { echo "missing or empty: fig_5_2.png"; exit 1; }
echo "plot smoke test: PNGs written"
