#!/usr/bin/python3
"""report.py's "Settings that differ from the defaults" (issue 37.4): every section counts
([wind] included: a turbulence study says so), a default value is left out however it is
spelled (0.65 vs 6.5e-1, one value vs three equal ones), sampled entries are always shown.

    report_settings_test.py QUADMC          exit 0 pass, 1 fail, 77 without numpy/h5py
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts"))
try:
    import report
except Exception as e:  # pragma: no cover
    print("skipped:", e)
    sys.exit(77)
if report.qp.np is None:
    print("skipped: numpy/h5py/matplotlib missing")
    sys.exit(77)


class Obj:
    attrs = {"config": "[study]\nname = t\nsamples = 100\n[vehicle]\nmass = 6.5e-1\n"
                       "[wind]\nw20_m_s = 8\nmean_m_s = 5, 0, 0\ndrag_kg_s = 0, 0, 0\n"
                       "[sample]\nvehicle.inertia_xx = scale_uniform(0.5, 1.5)\n"}


errors = []
html = report.settings_section(Obj(), sys.argv[1])
for want in ("wind.w20_m_s", ">8<", "wind.mean_m_s", "5, 0, 0", "study.name",
             "sample.vehicle.inertia_xx", "scale_uniform(0.5, 1.5)"):
    if want not in html:
        errors.append("missing %r" % want)
for unwanted in ("vehicle.mass", "study.samples", "wind.drag_kg_s"):   # their defaults
    if unwanted in html:
        errors.append("a default shown: %r" % unwanted)
for a, b, same in (("0.65", "6.5e-1", True), ("0", "0, 0, 0", True), ("1, 2, 3", "1", False),
                   ("hover", "Hover", True), ("lhs", "random", False)):
    if report.same_value(a, b) != same:
        errors.append("same_value(%r, %r) != %s" % (a, b, same))
# Without a quadmc binary the page says so instead of guessing.
if "could not be run" not in report.settings_section(Obj(), "/nonexistent/quadmc"):
    errors.append("no note when quadmc list cannot run")
for e in errors:
    print("FAIL:", e)
print("report settings:", "ok" if not errors else "%d failure(s)" % len(errors))
sys.exit(1 if errors else 0)
