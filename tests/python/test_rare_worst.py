"""quadmc.open on the files of `quadmc rare` and `quadmc worst`: the tables hold what the
commands printed and stored, the worst case's settings are its replay's values exactly,
and the history's best-so-far is the running maximum of the objective."""

import shlex

import h5py
import numpy as np
import pytest

import quadmc
from conftest import cli, experiment


def test_a_rare_file_opens_as_a_rare_estimate(tmp_path):
    out = tmp_path / "r.h5"
    p = cli("rare", experiment("rare_failure.ini"), "--event", "pos_rms > 0.3",
            "--samples-per-level", "50", "-q", "--out", out)
    r = quadmc.open(out)
    assert isinstance(r, quadmc.RareEstimate)
    assert r.event == "pos_rms > 0.3" and r.reference == "rteel+sbs"
    assert r.variants == ["rteel+sbs", "teel+sbs"] and r.samples_per_level == 50
    t = r.table()
    with h5py.File(out, "r") as f:
        for _, row in t.iterrows():
            a = f["rare"][row.variant].attrs
            assert row.probability == a["probability"] and row.cov_max == a["cov_max"]
            lv = r.levels(row.variant)
            assert np.prod(lv.conditional_probability) == pytest.approx(row.probability,
                                                                        rel=1e-15)
            assert lv.threshold.iloc[-1] == np.nextafter(0.3, 1.0)  # strict ">"
            # the printed table shows the same P
            line = [l for l in p.stdout.splitlines() if l.startswith(row.variant + " ")][0]
            assert float(line.split()[1]) == pytest.approx(row.probability, rel=1e-3)
    assert t.loc[t.variant == "rteel+sbs", "ratio_to_reference"].item() == 1.0


def test_a_worst_file_opens_as_a_worst_case(tmp_path):
    out = tmp_path / "w.h5"
    cli("worst", experiment("rare_failure.ini"), "--metric", "pos_rms", "--budget", "30",
        "-q", "--out", out)
    w = quadmc.open(out)
    assert isinstance(w, quadmc.WorstCase)
    assert w.metric == "pos_rms" and w.budget == 30
    assert w.dimensions[0] == "disturbance.force.amplitude_x" and len(w.dimensions) == 7
    t = w.table()
    for _, row in t.iterrows():
        h = w.history(row.variant)
        assert len(h) == row.evaluations
        assert np.array_equal(h.best_so_far, np.maximum.accumulate(h.objective))
        s = w.settings(row.variant)
        # the replay sets exactly these values
        words = shlex.split(row.replay)
        sets = dict(words[i + 1].split("=", 1) for i, x in enumerate(words) if x == "--set")
        assert {k: float(v) for k, v in sets.items() if k in s} == s
        assert h.objective.iloc[row.found_at - 1] == row.objective_value


def test_a_study_file_still_opens_as_a_study(smoke_cli):
    assert isinstance(quadmc.open(smoke_cli), quadmc.Study)
