#!/usr/bin/env bash
# A controller plug-in built as a user builds one (docs/plugins.md): quadmc installed
# into a fresh prefix (cmake --install), examples/plugins/pd configured in a directory of
# its own against that prefix (find_package(quadmc CONFIG) + quadmc_add_controller),
# built, listed and run paired with built-in laws by the installed quadmc; and the C++
# example examples/plugins/lee built against the installed headers.
# usage: out_of_tree.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -f "$work/prefix/include/quadmc/plugin.h"
cp -r "$src/examples/plugins/pd" "$work/pd-src"
cmake -S "$work/pd-src" -B "$work/pd-build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/pd-build" >/dev/null
so="$work/pd-build/pd.so"
test -f "$so"
q="$work/prefix/bin/quadmc"
"$q" list --plugin "$so" | grep -q "gains.pd.kp"
"$q" run "$src/experiments/ci_smoke.ini" --plugin "$so" --samples 4 --threads 1 \
  --set study.variants=pd,lee --set study.reference=lee --set scenario.duration_s=2 \
  --set study.traces=0 --out "$work/s.h5" >/dev/null
"$q" summarize "$work/s.h5" | grep -q "^ *pd "
# The C++ example against the installed headers (quadmc::headers + Eigen).
cp -r "$src/examples/plugins/lee" "$work/lee-src"
cmake -S "$work/lee-src" -B "$work/lee-build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/lee-build" >/dev/null
"$q" list --plugin "$work/lee-build/lee_abi.so" | grep -q "gains.lee_abi.kR"
# The example plug-in of docs/howto/own-controller.md, compiled by hand against the installed header and run
# paired with a built-in: it holds the smoke study's hover on every sample.
sed -n '/<!-- readme-plugin-example -->/,/^```$/p' "$src/docs/howto/own-controller.md" | sed '1,2d;$d' \
  > "$work/my_pd.c"
test -s "$work/my_pd.c"
cc -O2 -std=c99 -D_DEFAULT_SOURCE -Wall -Werror -shared -fPIC -I"$work/prefix/include" \
  "$work/my_pd.c" -o "$work/my_pd.so" -lm
"$q" run "$src/experiments/ci_smoke.ini" --plugin "$work/my_pd.so" --samples 6 \
  --set study.variants=my_pd,lee --set study.reference=lee --set study.traces=0 \
  --out "$work/r.h5" >/dev/null
/usr/bin/python3 - "$work/r.h5" <<'PY'
import sys
import h5py
st = h5py.File(sys.argv[1], "r")["variants/my_pd/status"][()]
assert (st == 0).all(), f"README plug-in failed samples: statuses {list(st)}"
PY
echo "out-of-tree plug-ins: pd built, listed and run; lee_abi built and listed"
