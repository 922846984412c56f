#!/usr/bin/env bash
# CTest smoke test of the plotting scripts: plot_study.py on the ci_smoke study output and
# one dissertation figure through figures.py; checks that non-empty PNGs appear. Then the
# sensitivity figures: a copy of the smoke study with a synthetic /sensitivity group
# (add_sensitivity.py, the layout of `quadmc sensitivity`) through plot_study.py.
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
if ls "$T/plots"/sensitivity_*.png >/dev/null 2>&1; then
  echo "sensitivity figures written for a study without /sensitivity"; exit 1
fi
"$PY" "$ROOT/scripts/figures.py" --quadmc "$QUADMC" --data "$T/figdata" --out "$T/figs" --only 5.2
test -s "$T/figs/fig_5_2.png" || { echo "missing or empty: fig_5_2.png"; exit 1; }

# sensitivity figures: the variants written must be the /variants groups of the study
"$PY" "$ROOT/tests/scripts/add_sensitivity.py" "$T/smoke.h5" "$T/sens.h5" > "$T/sens_variants.txt"
"$PY" - "$T/sens.h5" "$T/sens_variants.txt" <<'PYEOF'
import sys
import h5py
with h5py.File(sys.argv[1], "r") as f:
    study = sorted(f["variants"].keys())
    sens = sorted(f["sensitivity"].keys())
    k = len(f["sensitivity"].attrs["parameters"])
    rows = {len(f["sensitivity"][v][m]) for v in sens for m in f["sensitivity"][v]}
printed = sorted(open(sys.argv[2]).read().split())
if not (study == sens == printed) or rows != {k}:
    sys.exit("sensitivity variants %s / printed %s != /variants %s, or rows %s != k = %d"
             % (sens, printed, study, sorted(rows), k))
PYEOF
"$PY" "$ROOT/scripts/plot_study.py" "$T/sens.h5" "$T/sens_plots" > "$T/sens_log.txt"
for f in sensitivity_pos_rms sensitivity_pos_tail_max sensitivity_failure box_pos_rms; do
  test -s "$T/sens_plots/$f.png" || { cat "$T/sens_log.txt"; echo "missing or empty: $f.png"; exit 1; }
done
# the all-NaN metric torque_tv is skipped with a note, not drawn
grep -q "sensitivity_torque_tv.png skipped" "$T/sens_log.txt" &&
  test ! -e "$T/sens_plots/sensitivity_torque_tv.png" ||
  { cat "$T/sens_log.txt"; echo "all-NaN torque_tv: expected a note and no figure"; exit 1; }
# and the real thing: a small `quadmc sensitivity` file
"$QUADMC" sensitivity "$ROOT/experiments/ci_smoke.ini" --samples 4 -q --out "$T/real.h5" \
  --set scenario.duration_s=1 > /dev/null
"$PY" "$ROOT/scripts/plot_study.py" "$T/real.h5" "$T/real_plots" > "$T/real_log.txt"
test -s "$T/real_plots/sensitivity_pos_rms.png" ||
  { cat "$T/real_log.txt"; echo "missing or empty: sensitivity_pos_rms.png of quadmc sensitivity"; exit 1; }
echo "plot smoke test: PNGs written"
