"""quadmc.run and quadmc.open against `quadmc run`: the same file bit for bit, the tidy
samples table, an interrupt that leaves a resumable file."""

import os
import signal
import sys
import threading
import time

import h5py
import numpy as np
import pytest

import quadmc
from conftest import assert_same_file, cli, experiment


def test_run_equals_the_cli_study_file_bit_for_bit(tmp_path, smoke_cli):
    # Another thread count than the CLI's: results never depend on it.
    study = quadmc.run(experiment("ci_smoke.ini"), out=str(tmp_path / "py.h5"), threads=2,
                       progress=False)
    assert study.complete and os.path.exists(tmp_path / "py.h5")
    assert not os.path.exists(tmp_path / "py.h5.partial")
    assert_same_file(smoke_cli, tmp_path / "py.h5")
    assert study.provenance["command_line"].startswith("python: quadmc.run(")
    # The study's criteria were evaluated, as the CLI prints them.
    assert study.criteria and all(c["passed"] for c in study.criteria)


def test_samples_is_the_documented_tidy_table(smoke_cli):
    study = quadmc.open(smoke_cli)
    df = study.samples()
    n, variants = 12, ["rteel+asbs2", "teel+asbs2", "rteel+sbs"]
    assert study.variants == variants and study.n_samples == n
    assert len(df) == n * len(variants)
    with h5py.File(smoke_cli, "r") as f:
        sampled = [k for k in f["samples"] if k not in ("index", "seed")]
        metrics = []
        for k, ds in f["variants/rteel+asbs2/metrics"].items():
            metrics += [k] if ds.ndim == 1 else [f"{k}_{a}" for a in "xyz"]
        expected = ["variant", "point", "sample", *sampled, *sorted(metrics), "status",
                    "message"]
        assert sorted(df.columns) == sorted(expected)
        assert list(df.columns[:3]) == ["variant", "point", "sample"]
        assert list(df.columns[-2:]) == ["status", "message"]
        for v in variants:
            rows = df[df.variant == v].sort_values("sample")
            assert list(rows["sample"]) == list(range(n))
            for k in sampled:
                assert np.array_equal(rows[k].to_numpy(), f["samples"][k][()])
            for k in ("pos_rms", "torque_tv"):
                assert np.array_equal(rows[k].to_numpy(), f[f"variants/{v}/metrics/{k}"][()],
                                      equal_nan=True)
            g = f[f"variants/{v}/metrics/gain_final"][()]
            assert np.array_equal(rows["gain_final_y"].to_numpy(), g[:, 1], equal_nan=True)
    assert df["sample"].dtype == np.int64 and df["pos_rms"].dtype == np.float64
    assert set(df.status) <= {"ok", "diverged", "overturned", "singular", "nonfinite",
                              "error", "oscillating"}
    assert df.attrs["units"]["vehicle.mass"] == "kg"


def test_summary_comparison_and_failures_are_the_files_tables(smoke_cli):
    study = quadmc.open(smoke_cli)
    s = study.summary()
    c = study.comparison()
    fl = study.failures()
    with h5py.File(smoke_cli, "r") as f:
        rec = f["variants/teel+asbs2/summary"][()]
        row = s[(s.variant == "teel+asbs2") & (s.metric == "pos_rms")].iloc[0]
        r = rec[[m.decode() == "pos_rms" for m in rec["metric"]]][0]
        assert row["p50"] == r["p50"] and row["n_ok"] == r["n_ok"]
        cmp = f["comparison/rteel+asbs2/pos_rms"][()]
        crow = c[(c.variant == "rteel+asbs2") & (c.metric == "pos_rms")].iloc[0]
        assert crow["median_diff"] == cmp["median_diff"] and crow["reference"] == "teel+asbs2"
        assert (c.variant == "teel+asbs2").sum() == 0  # the reference is not compared
        # Holm over one metric's table: two comparisons, so min(1, 2 p) for the smaller
        # and max(that, p) for the larger.
        t = c[c.metric == "pos_rms"].sort_values("wilcoxon_p")
        p1, p2 = t.wilcoxon_p.tolist()
        assert t.holm_p.tolist() == [min(1.0, 2 * p1), max(min(1.0, 2 * p1), p2)]
        # The headline (worst-rank) fields and their Holm column come from the same record.
        assert crow["hl_shift"] == cmp["hl_shift"] and crow["n_all"] == cmp["n_all"]
        t = c[c.metric == "pos_rms"].sort_values("worst_rank_p")
        p1, p2 = t.worst_rank_p.tolist()
        assert t.worst_rank_holm_p.tolist() == [min(1.0, 2 * p1), max(min(1.0, 2 * p1), p2)]
        fc = study.failure_comparison()
        frec = f["failure_comparison/rteel+asbs2"][()]
        frow = fc[fc.variant == "rteel+asbs2"].iloc[0]
        assert frow["diff"] == frec["diff"] and frow["mcnemar_p"] == frec["mcnemar_p"]
        assert frow["n"] == 12 and list(fc.variant) == ["rteel+asbs2", "rteel+sbs"]
    assert list(fl.variant) == study.variants and (fl.n_run == 12).all()
    assert "[study]" in study.config and study.provenance["seed"] == 7


def test_sweep_rows_and_columns(tmp_path):
    study = quadmc.run(experiment("ci_smoke.ini"), samples=3, out=str(tmp_path / "sw.h5"),
                       set={"sweep.vehicle.mass": [0.6, 0.7], "study.traces": 0},
                       progress=False)
    df = study.samples()
    assert len(df) == 3 * 2 * 3
    # vehicle.mass is swept and sampled (scale_uniform): the sampled column keeps the
    # name, the sweep column is sweep:vehicle.mass.
    assert "sweep:vehicle.mass" in df.columns
    assert sorted(set(df["sweep:vehicle.mass"])) == [0.6, 0.7]
    for p, m in ((0, 0.6), (1, 0.7)):
        rows = df[df.point == p]
        assert (rows["sweep:vehicle.mass"] == m).all()
        ratio = rows["vehicle.mass"] / m
        assert ((ratio >= 0.8) & (ratio <= 1.2)).all()


def test_keyboard_interrupt_leaves_a_resumable_file(tmp_path):
    out = tmp_path / "int.h5"
    args = dict(samples=300, out=str(out), threads=2, set={"study.traces": 0})
    sent = []

    def progress(done, total):
        if done > 0 and not sent:  # a real SIGINT from another thread, as Ctrl-C sends
            sent.append(threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT)))
            sent[0].start()

    with pytest.warns(UserWarning, match="interrupted"):
        with pytest.raises(KeyboardInterrupt):
            quadmc.run(experiment("ci_smoke.ini"), progress=progress, **args)
    assert not out.exists() and (tmp_path / "int.h5.partial").exists()
    with h5py.File(tmp_path / "int.h5.partial", "r") as f:
        assert f.attrs["complete"] == 0
        st = f["variants/rteel+asbs2/status"][()]
        assert 0 < (st != 255).sum() < 300  # stopped part-way, rows so far written
    part = quadmc.open(tmp_path / "int.h5.partial")
    with pytest.warns(UserWarning, match="rows not run yet are left out"):
        assert not part.complete and 0 < len(part.samples()) < 900
    with pytest.raises(quadmc.ConfigError, match="incomplete"):
        part.summary()
    study = quadmc.run(experiment("ci_smoke.ini"), resume=True, progress=False, **args)
    assert study.complete and not (tmp_path / "int.h5.partial").exists()
    ref = tmp_path / "ref.h5"
    cli("run", experiment("ci_smoke.ini"), "--samples", 300, "--set", "study.traces=0",
        "--out", ref, "--quiet")
    # Everything but the throughput counters (two invocations) equals one straight run.
    with h5py.File(ref, "r") as a, h5py.File(out, "r") as b:
        for v in study.variants:
            for k in ("status", "messages"):
                assert list(a[f"variants/{v}/{k}"][()]) == list(b[f"variants/{v}/{k}"][()])
            for m, ds in a[f"variants/{v}/metrics"].items():
                assert ds[()].tobytes() == b[f"variants/{v}/metrics/{m}"][()].tobytes(), m


def test_an_exception_in_the_progress_callback_stops_the_run_resumably(tmp_path):
    out = tmp_path / "cb.h5"

    def progress(done, total):
        if done > 0:
            raise RuntimeError("callback failed")

    with pytest.warns(UserWarning, match="interrupted"):
        with pytest.raises(RuntimeError, match="callback failed"):
            quadmc.run(experiment("ci_smoke.ini"), samples=200, out=str(out),
                       set={"study.traces": 0}, progress=progress)
    assert not out.exists() and (tmp_path / "cb.h5.partial").exists()


def test_the_progress_callback_sees_a_known_total_and_the_end(tmp_path):
    seen = []
    quadmc.run(experiment("ci_smoke.ini"), samples=40, out=str(tmp_path / "p.h5"),
               set={"study.traces": 0}, progress=lambda d, n: seen.append((d, n)))
    assert seen and all(n == 120 for _, n in seen)  # never (0, 0)
    assert seen[-1] == (120, 120)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_an_existing_file_is_refused_without_force(tmp_path, smoke_cli):
    import shutil

    out = tmp_path / "x.h5"
    shutil.copy(smoke_cli, out)
    before = out.read_bytes()
    with pytest.raises(quadmc.OutputError, match="exists"):
        quadmc.run(experiment("ci_smoke.ini"), out=str(out), progress=False)
    assert out.read_bytes() == before
    assert quadmc.run(experiment("ci_smoke.ini"), out=str(out), force=True,
                      progress=False).complete


def test_the_gil_is_released_while_simulating(tmp_path):
    # Decided by who holds the GIL, not by speed: with a switch interval of 1e6 s the
    # interpreter never takes the GIL from the thread holding it, so it changes hands only
    # where a thread releases it itself. The main thread counts, releasing the GIL at each
    # sleep, while quadmc.run simulates in another thread: between two progress reports
    # of the running study (the run polls every 50 ms; its count changes every 200 ms)
    # the count advances only if quadmc.run released the GIL while simulating. Holding it
    # (the mutation) leaves the count where it was until the run returns.
    counter = [0]
    seen = []
    done = []
    old = sys.getswitchinterval()
    sys.setswitchinterval(1e6)
    try:
        t = threading.Thread(target=lambda: done.append(quadmc.run(
            experiment("ci_smoke.ini"), samples=300, out=str(tmp_path / "gil.h5"),
            threads=1, set={"study.traces": 0, "scenario.duration_s": 10},
            progress=lambda d, n: seen.append((d, n, counter[0])))))
        t.start()
        while t.is_alive():
            counter[0] += 1
            time.sleep(0.001)
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert done and done[0].complete
    running = [c for d, n, c in seen if 0 < d < n]
    assert len(running) >= 2, seen  # a run of ~1 s (a precondition, not the property)
    assert running[-1] > running[0], seen


def test_an_external_design_is_evaluated_as_written(tmp_path):
    # A SALib-style design: 2 parameters x 16 rows, values that %g would round.
    rng = np.random.default_rng(5)
    mass = 0.6 + 0.1 * rng.random(16)
    amp = 2.0 * rng.random(16) + 1.0 / 3.0
    with open(tmp_path / "points.csv", "w") as f:
        f.write("vehicle.mass,disturbance.force.amplitude_z\n")
        for m, a in zip(mass, amp):
            f.write(f"{m!r},{a!r}\n")
    (tmp_path / "study.ini").write_text(
        "[study]\nname = designed\nvariants = rteel+asbs2, teel+sbs\n"
        "[scenario]\nduration_s = 2\n[sample]\ndesign = points.csv\n")
    study = quadmc.run(str(tmp_path / "study.ini"), out=str(tmp_path / "d.h5"),
                       progress=False)
    df = study.samples()
    assert study.n_samples == 16 and len(df) == 32
    for v in ("rteel+asbs2", "teel+sbs"):
        rows = df[df.variant == v].sort_values("sample")
        assert rows["vehicle.mass"].to_numpy().tobytes() == mass.tobytes()
        assert rows["disturbance.force.amplitude_z"].to_numpy().tobytes() == amp.tobytes()
    import hashlib
    assert study.provenance["design_sha1"] == \
        hashlib.sha1((tmp_path / "points.csv").read_bytes()).hexdigest()


def test_sensitivity_table_is_the_files_indices(tmp_path):
    out = str(tmp_path / "sens.h5")
    cli("sensitivity", experiment("ci_smoke.ini"), "--samples", "4", "-q", "--out", out,
        "--set", "scenario.duration_s=1")
    study = quadmc.open(out)
    df = study.sensitivity()
    with h5py.File(out, "r") as f:
        g = f["sensitivity"]
        params = [_p.decode() if isinstance(_p, bytes) else _p for _p in g.attrs["parameters"]]
        assert int(g.attrs["base_samples"]) == 4
        # The default interval: R = 10 independently shifted replicates, R N (k + 2) runs.
        assert g.attrs["interval"] in ("replicates", b"replicates")
        assert int(g.attrs["replicates"]) == 10
        assert int(g.attrs["cost"]) == 10 * 4 * (len(params) + 2)
        n_metrics = len(g[study.variants[0]])
        assert len(df) == len(study.variants) * n_metrics * len(params)
        rec = g["rteel+asbs2/pos_rms"][()]
        rows = df[(df.variant == "rteel+asbs2") & (df.metric == "pos_rms")]
        assert list(rows.parameter) == params
        assert np.array_equal(rows.s1.to_numpy(), rec["s1"], equal_nan=True)
        assert np.array_equal(rows.st_ci_hi.to_numpy(), rec["st_ci_hi"], equal_nan=True)
    assert "failure" in set(df.metric)
    assert quadmc.open(out).sensitivity().equals(df)


def test_a_config_given_as_a_dict_is_the_ini_study_bit_for_bit(tmp_path):
    # Issue 37.5: quadmc.run({...}) used to raise pybind11's raw TypeError.
    ini = tmp_path / "d.ini"
    ini.write_text("[study]\nname = d\nsamples = 4\nseed = 5\nvariants = rteel+asbs2, pid\n"
                   "[scenario]\nduration_s = 0.5\n[sample]\nvehicle.mass = uniform(0.6, 0.7)\n")
    a = quadmc.run(str(ini), out=str(tmp_path / "a.h5"), progress=False)
    b = quadmc.run({"study": {"name": "d", "samples": 4, "seed": 5,
                              "variants": ["rteel+asbs2", "pid"]},
                    "scenario": {"duration_s": 0.5},
                    "sample": {"vehicle.mass": "uniform(0.6, 0.7)"}},
                   out=str(tmp_path / "b.h5"), progress=False)
    assert a.config == b.config
    assert_same_file(tmp_path / "a.h5", tmp_path / "b.h5")
    with pytest.raises(quadmc.ConfigError, match="INI file path or a dict"):
        quadmc.run(12, out=str(tmp_path / "c.h5"))
    with pytest.raises(quadmc.ConfigError, match="section 'study' must be a dict"):
        quadmc.run({"study": 3}, out=str(tmp_path / "c.h5"))
    assert not os.path.exists(tmp_path / "c.h5")


def test_a_bad_progress_argument_is_refused_before_anything_runs(tmp_path):
    # Issue 38.20: run(progress=5) used to run the whole study, then raise.
    with pytest.raises(TypeError, match="progress must be"):
        quadmc.run(experiment("ci_smoke.ini"), out=str(tmp_path / "p.h5"), progress=5)
    assert not os.path.exists(tmp_path / "p.h5")
    assert not os.path.exists(tmp_path / "p.h5.partial")


def test_a_run_in_a_worker_thread_is_cancelled_by_its_event(tmp_path):
    # Issue 38.20: run() in a thread can be stopped; the file stays resumable.
    out = tmp_path / "c.h5"
    stop = threading.Event()
    seen, raised = [], []

    def progress(done, total):
        seen.append(done)
        if done > 0:
            stop.set()   # as another thread would

    def work():
        try:
            quadmc.run(experiment("ci_smoke.ini"), samples=400, out=str(out),
                       set={"study.traces": 0}, progress=progress, cancel=stop)
        except quadmc.Cancelled as e:
            raised.append(e)

    with pytest.warns(UserWarning, match="interrupted"):
        t = threading.Thread(target=work)
        t.start()
        t.join(120)
    assert raised and "resumable" in str(raised[0])
    assert not out.exists() and (tmp_path / "c.h5.partial").exists()
    assert quadmc.run(experiment("ci_smoke.ini"), samples=400, out=str(out),
                      set={"study.traces": 0}, progress=False, resume=True).complete
    with pytest.raises(TypeError, match="cancel must be"):
        quadmc.run(experiment("ci_smoke.ini"), out=str(tmp_path / "d.h5"), cancel=3)


def test_a_damaged_file_raises_instead_of_crashing(tmp_path, smoke_cli):
    # Issue 38.9: quadmc.open of a damaged file used to crash the interpreter (SIGSEGV in
    # HDF5) or raise a raw OSError. Bytes flipped through the file: every open either
    # works or raises quadmc.ConfigError, and the process lives on.
    good = bytearray(open(smoke_cli, "rb").read())
    refused = 0
    for off in list(range(5000, 7000, 97)) + list(range(0, len(good), 20011)):
        bad = bytearray(good)
        for k in range(off, min(len(bad), off + 16)):
            bad[k] ^= 0xA5
        p = tmp_path / ("d%d.h5" % off)
        p.write_bytes(bytes(bad))
        try:
            s = quadmc.open(str(p))
            s.samples()
        except quadmc.ConfigError:
            refused += 1
        except (quadmc.OutputError, KeyError, ValueError):
            refused += 1   # damage the readers see as a missing or malformed dataset
    assert refused > 0
