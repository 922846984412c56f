#!/usr/bin/python3
"""quadmc_plot's failure table counted from the statuses (files without a failures group)
agrees with quadmc's rule (src/study/study_summary.cpp failure_stats): every status has a
name, n_run counts every simulated case, and the failure rate is over the valid cases only
(an invalid sampled case, status 6, is neither ok nor failed). Exit 77 without numpy/h5py."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts"))
try:
    import numpy as np
    import quadmc_plot as qp
except Exception as e:  # pragma: no cover
    print("skipped:", e)
    sys.exit(77)
if qp.np is None:
    print("skipped: numpy/h5py/matplotlib missing")
    sys.exit(77)

# one point, 10 cases: 5 ok, 2 diverged, 1 oscillating, 1 invalid, 1 not run
status = np.array([[0, 0, 0, 0, 0, 1, 1, 7, 6, 255]], dtype=np.uint8)
t = qp.Study._failure_table(None, status, 1)
errors = []
for code in (0, 1, 2, 3, 4, 5, 6, 7, 255):
    if code not in qp.STATUS_NAMES:
        errors.append(f"status {code} has no name")
if t["counted"]["invalid"][0] != 1 or t["counted"]["oscillating"][0] != 1:
    errors.append(f"counted {t['counted']}")
if t["n_run"][0] != 9:
    errors.append(f"n_run {t['n_run'][0]} (want 9: every case but the one not run)")
if abs(t["rate"][0] - 3.0 / 8.0) > 1e-15:
    errors.append(f"rate {t['rate'][0]} (want 3/8: 3 failed of 8 valid)")
lo, hi = qp.wilson(3, 8)
if abs(t["ci_lo"][0] - lo) > 1e-15 or abs(t["ci_hi"][0] - hi) > 1e-15:
    errors.append("interval is not Wilson's over the 8 valid cases")
for e in errors:
    print("FAIL:", e)
print("plot failure table:", "ok" if not errors else f"{len(errors)} failure(s)")
sys.exit(1 if errors else 0)
