#!/usr/bin/env bash
# CTest smoke test of the plotting scripts: plot_study.py on the ci_smoke study output and
# one dissertation figure through figures.py; checks that non-empty PNGs appear. Then the
# output options of both scripts (--format svg|pdf, --dpi, --labels, --no-title: files,
# extensions, the SVG's text, PNG pixel sizes, errors naming an unknown label), a zoom
# figure (8.4, the hover runs: ~2 s) and a stated-value mark (8.1). Then the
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

# ---- output options
fail() { echo "plot smoke test: $*"; exit 1; }
# svg_text FILE: the <text> contents of an SVG (svg.fonttype none keeps text as text)
svg_text() { "$PY" - "$1" <<'PYEOF'
import re, sys
from xml.sax.saxutils import unescape
svg = open(sys.argv[1], encoding="utf-8").read()
print("\n".join(unescape(t) for t in re.findall(r"<text[^>]*>([^<]*)</text>", svg)))
PYEOF
}
# png_size FILE: "width height" in pixels (the IHDR chunk)
png_size() { "$PY" -c 'import struct, sys
d = open(sys.argv[1], "rb").read(24)
assert d[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
print(*struct.unpack(">II", d[16:24]))' "$1"; }

# plot_study.py: svg with display labels, titles on
"$PY" "$ROOT/scripts/plot_study.py" "$T/smoke.h5" "$T/svg" --format svg \
  --labels 'rteel+asbs2=robust law,teel+asbs2=Teel law' > "$T/svg_log.txt"
for f in box_pos_rms ecdf_pos_tail_max failure_rates effort_vs_error rank_correlation; do
  test -s "$T/svg/$f.svg" || fail "missing or empty: svg/$f.svg"
done
! ls "$T/svg"/*.png >/dev/null 2>&1 || fail "--format svg wrote PNGs"
svg_text "$T/svg/box_pos_rms.svg" > "$T/box_text.txt"
grep -qx "robust law" "$T/box_text.txt" || fail "box_pos_rms.svg: no tick label 'robust law'"
grep -q "reference: Teel law" "$T/box_text.txt" || fail "box_pos_rms.svg: reference not relabelled"
! grep -qx "rteel+asbs2" "$T/box_text.txt" || fail "box_pos_rms.svg: the renamed variant's name is left"
grep -qx "rteel+sbs" "$T/box_text.txt" || fail "box_pos_rms.svg: an unnamed variant lost its name"
svg_text "$T/svg/ecdf_pos_tail_max.svg" > "$T/ecdf_text.txt"
grep -q "^robust law" "$T/ecdf_text.txt" || fail "ecdf_pos_tail_max.svg: the legend lacks 'robust law'"
grep -q "study 'ci_smoke'" "$T/box_text.txt" ||
  fail "box_pos_rms.svg: no title (the --no-title check below would be vacuous)"
# --no-title: no figure title in any SVG; pdf files
"$PY" "$ROOT/scripts/plot_study.py" "$T/smoke.h5" "$T/svg_nt" --format svg --no-title > /dev/null
n_svg=0
for f in "$T/svg_nt"/*.svg; do
  svg_text "$f" > "$T/nt_text.txt"
  ! grep -q "ci_smoke" "$T/nt_text.txt" || fail "--no-title: $(basename "$f") has the title"
  n_svg=$((n_svg + 1))
done
[ "$n_svg" -ge 5 ] || fail "--no-title: only $n_svg SVGs"
"$PY" "$ROOT/scripts/plot_study.py" "$T/smoke.h5" "$T/pdf" --format pdf --dpi 72 > /dev/null
"$PY" "$ROOT/scripts/figures.py" --data "$T/figdata" --out "$T/pdf" --only 5.2 --format pdf \
  --no-title > /dev/null
for f in box_pos_rms failure_rates fig_5_2; do
  head -c 5 "$T/pdf/$f.pdf" | grep -q "%PDF-" || fail "$f.pdf is not a PDF"
done
! ls "$T/pdf"/*.png >/dev/null 2>&1 || fail "--format pdf wrote PNGs"
# --dpi: PNG pixels scale with it
"$PY" "$ROOT/scripts/figures.py" --data "$T/figdata" --out "$T/dpi" --only 5.2 --dpi 50 > /dev/null
read -r w100 h100 < <(png_size "$T/figs/fig_5_2.png")
read -r w50 h50 < <(png_size "$T/dpi/fig_5_2.png")
[ $((w100 / 2 - w50)) -ge -1 ] && [ $((w100 / 2 - w50)) -le 1 ] && [ $((h100 / 2 - h50)) -ge -1 ] &&
  [ $((h100 / 2 - h50)) -le 1 ] || fail "--dpi 50: ${w50}x${h50}, expected half of ${w100}x${h100}"
# errors: an unknown label name (named in the message), a bad format or dpi: exit 2
set +e
"$PY" "$ROOT/scripts/plot_study.py" "$T/smoke.h5" "$T/bad" --labels 'nosuch=x' 2> "$T/err1.txt"
rc1=$?
"$PY" "$ROOT/scripts/figures.py" --data "$T/figdata" --out "$T/bad" --only 5.2 \
  --labels 'fig5_2_x0a=a,nosuch_run=x' 2> "$T/err2.txt"
rc2=$?
"$PY" "$ROOT/scripts/figures.py" --list --format jpg 2> "$T/err3.txt" > /dev/null
rc3=$?
"$PY" "$ROOT/scripts/plot_study.py" "$T/smoke.h5" "$T/bad" --dpi 0 2> "$T/err4.txt"
rc4=$?
set -e
[ "$rc1" = 2 ] && grep -q "unknown variant 'nosuch'" "$T/err1.txt" ||
  { cat "$T/err1.txt"; fail "plot_study --labels nosuch=x: exit $rc1, expected 2 naming it"; }
[ "$rc2" = 2 ] && grep -q "unknown run 'nosuch_run'" "$T/err2.txt" ||
  { cat "$T/err2.txt"; fail "figures.py --labels nosuch_run=x: exit $rc2, expected 2 naming it"; }
[ "$rc3" = 2 ] && grep -q "invalid choice: 'jpg'" "$T/err3.txt" || fail "--format jpg: exit $rc3"
[ "$rc4" = 2 ] || fail "--dpi 0: exit $rc4, expected 2"
test ! -e "$T/bad" || fail "a failed command line wrote $T/bad"
# figures.py: file names follow --format
"$PY" "$ROOT/scripts/figures.py" --list --only 8.4,5.5p --format pdf > "$T/list.txt"
grep -q " fig_8_4.pdf " "$T/list.txt" && grep -q " fig_5_5p.pdf " "$T/list.txt" ||
  { cat "$T/list.txt"; fail "figures.py --list --format pdf: no fig_8_4.pdf, fig_5_5p.pdf"; }

# a zoom figure (8.4: full run and a last-1.5-s panel) and a stated value (8.1), as SVG
"$PY" "$ROOT/scripts/figures.py" --quadmc "$QUADMC" --data "$T/figdata" --out "$T/zoom" \
  --only 8.4,8.1 --format svg --labels hover_dist=disturbed > /dev/null
test -s "$T/zoom/fig_8_4.svg" && test -s "$T/zoom/fig_8_1.svg" || fail "missing fig_8_4/8_1.svg"
svg_text "$T/zoom/fig_8_4.svg" > "$T/z_text.txt"
grep -q "^zoom: last 1.5 s (t = 58.5–60 s)" "$T/z_text.txt" || fail "fig_8_4.svg: no zoom panel title"
grep -q "^Fig. 8.4: Hover" "$T/z_text.txt" || fail "fig_8_4.svg: no figure title"
grep -qx "disturbed" "$T/z_text.txt" || fail "fig_8_4.svg: the legend lacks the label 'disturbed'"
grep -qx "without disturbance" "$T/z_text.txt" || fail "fig_8_4.svg: the other run lost its label"
grep -q 'id="axes_2"' "$T/zoom/fig_8_4.svg" || fail "fig_8_4.svg: no second (zoom) axes"
grep -q "58.6" "$T/z_text.txt" || fail "fig_8_4.svg: the zoom axis has no tick in the window"
svg_text "$T/zoom/fig_8_1.svg" > "$T/s_text.txt"
grep -q "^dissertation (8.2.1): max. deviation 0.1 m" "$T/s_text.txt" ||
  fail "fig_8_1.svg: no stated-value mark"
"$PY" "$ROOT/scripts/figures.py" --data "$T/figdata" --out "$T/zoom_nt" --only 8.4 \
  --format svg --no-title > /dev/null
svg_text "$T/zoom_nt/fig_8_4.svg" > "$T/znt_text.txt"
! grep -q "Fig. 8.4" "$T/znt_text.txt" || fail "--no-title: fig_8_4.svg has the title"
grep -q "^zoom: last 1.5 s" "$T/znt_text.txt" || fail "--no-title: the zoom panel lost its title"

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
# quadmc rare and quadmc worst files: the levels and the best-so-far figures
"$QUADMC" rare "$ROOT/experiments/rare_failure.ini" --event failure --samples-per-level 50 \
  --out "$T/rare.h5" -q > /dev/null
"$QUADMC" worst "$ROOT/experiments/rare_failure.ini" --metric pos_rms --budget 20 \
  --out "$T/worst.h5" -q > /dev/null
"$PY" "$ROOT/scripts/plot_study.py" "$T/rare.h5" "$T/rare_plots" > /dev/null
"$PY" "$ROOT/scripts/plot_study.py" "$T/worst.h5" "$T/worst_plots" > /dev/null
[ -s "$T/rare_plots/rare_levels.png" ] || fail "missing or empty: rare_levels.png"
[ -s "$T/worst_plots/worst_best_so_far.png" ] || fail "missing or empty: worst_best_so_far.png"
echo "plot smoke test: PNGs, SVGs and PDFs written, options checked"
