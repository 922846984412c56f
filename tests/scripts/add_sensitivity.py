#!/usr/bin/env python3
"""Copies a complete study file and adds a synthetic /sensitivity group in the layout of
`quadmc sensitivity` (used by plot_smoke.sh to test plot_study.py's sensitivity figures).

    add_sensitivity.py SRC.h5 DST.h5

Layout: /sensitivity attrs base_samples (uint64 N), parameters (vlen UTF-8 strings, k),
bootstrap (int64), cost (uint64 N (k + 2)); /sensitivity/<v>/<metric> for every group of
/variants: compound rows (parameter, s1, s1_ci_lo, s1_ci_hi, st, st_ci_lo, st_ci_hi,
n_rows), one per parameter. Plausible values, plus the cases the plots must handle: a
NaN row (pos_rms of the first variant), a variant with an all-NaN failure dataset (no
failure: zero variance), a CI beyond the plotted range, negative S1 estimates, and an
all-NaN metric (torque_tv, every variant). Prints the variants written, one per line.
Run with /usr/bin/python3 (numpy, h5py).
"""

import shutil
import sys

import numpy as np
import h5py

N = 32
BOOTSTRAP = 200
PARAMETERS = ("vehicle.mass", "vehicle.inertia_xx", "vehicle.inertia_yy", "vehicle.inertia_zz",
              "disturbance.force.amplitude", "disturbance.torque.amplitude",
              "disturbance.force.frequency", "disturbance.torque.frequency")
# (S1, ST) per parameter of each metric; the variants get perturbed copies
TRUE = {
    "pos_rms": [(0.05, 0.08), (0.02, 0.04), (0.01, 0.03), (0.0, 0.01), (0.55, 0.66),
                (0.18, 0.27), (0.03, 0.07), (0.0, 0.02)],
    "pos_tail_max": [(0.08, 0.12), (0.03, 0.05), (0.02, 0.05), (0.0, 0.02), (0.40, 0.55),
                     (0.25, 0.38), (0.05, 0.12), (0.01, 0.03)],
    "failure": [(0.10, 0.30), (0.02, 0.15), (0.02, 0.12), (0.0, 0.05), (0.15, 0.45),
                (0.30, 0.60), (0.0, 0.10), (0.0, 0.08)],
}
DTYPE = np.dtype([("parameter", h5py.string_dtype("utf-8")), ("s1", "f8"), ("s1_ci_lo", "f8"),
                  ("s1_ci_hi", "f8"), ("st", "f8"), ("st_ci_lo", "f8"), ("st_ci_hi", "f8"),
                  ("n_rows", "u8")])


def rows(rng, truth, n_rows, half=0.18):
    """One dataset: estimates scattered around the truth, CIs around the estimates."""
    out = np.zeros(len(PARAMETERS), dtype=DTYPE)
    for i, (p, (s1, st)) in enumerate(zip(PARAMETERS, truth)):
        e1 = s1 + rng.normal(0, 0.06)              # may be < 0 for small indices
        et = max(st + rng.normal(0, 0.04), 0.0)
        w1, wt = half * rng.uniform(0.6, 1.4), half * rng.uniform(0.4, 1.0)
        out[i] = (p, e1, e1 - w1, e1 + w1, et, max(et - wt, 0.0), et + wt, n_rows)
    return out


def main(argv):
    if len(argv) != 3:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    src, dst = argv[1], argv[2]
    shutil.copyfile(src, dst)
    rng = np.random.RandomState(17)
    with h5py.File(dst, "r+") as f:
        variants = list(f["variants"].keys())
        g = f.create_group("sensitivity")
        g.attrs["base_samples"] = np.uint64(N)
        g.attrs.create("parameters", data=np.array(PARAMETERS, dtype=object),
                       dtype=h5py.string_dtype("utf-8"))
        g.attrs["bootstrap"] = np.int64(BOOTSTRAP)
        g.attrs["cost"] = np.uint64(N * (len(PARAMETERS) + 2))
        for k, v in enumerate(variants):
            gv = g.create_group(v)
            for metric, truth in TRUE.items():
                r = rows(rng, truth, N - 2 * k)
                if metric == "pos_rms" and k == 0:          # one undefined row
                    for c in DTYPE.names[1:7]:
                        r[c][3] = np.nan
                if metric == "failure" and k == 0:          # no failure: zero variance
                    for c in DTYPE.names[1:7]:
                        r[c][:] = np.nan
                if metric == "failure" and k == 1:          # a CI beyond the plotted range
                    r["st_ci_hi"][5] = 2.6
                gv.create_dataset(metric, data=r)
            r = rows(rng, TRUE["pos_rms"], 1)              # fewer than 2 usable rows
            for c in DTYPE.names[1:7]:
                r[c][:] = np.nan
            gv.create_dataset("torque_tv", data=r)
    for v in variants:
        print(v)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
