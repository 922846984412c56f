"""`quadmc export`: one header, numeric columns that pandas parses as numbers, values
equal to the HDF5 ones and to Study.samples()."""

import h5py
import numpy as np
import pandas as pd

import quadmc
from conftest import cli, cli_error, experiment


def test_export_round_trip(tmp_path, smoke_cli):
    out = tmp_path / "t.csv"
    cli("export", smoke_cli, "--out", out)
    text = out.read_text()
    assert sum(1 for l in text.splitlines() if l.startswith("variant,")) == 1
    # pandas 1.5's default float parser may miss the nearest double by an ulp;
    # float_precision="round_trip" (as R's read.csv and numpy) reads every value exactly.
    df = pd.read_csv(out, float_precision="round_trip")
    text_columns = {"variant", "status", "message"}
    for c in df.columns:
        if c not in text_columns:
            assert df[c].dtype.kind in "if", (c, df[c].dtype)
    ref = quadmc.open(smoke_cli).samples()
    assert list(df.columns) == list(ref.columns) and len(df) == len(ref)
    for c in df.columns:
        if c in text_columns:
            a = df[c].fillna("").astype(str).tolist()
            assert a == ref[c].astype(str).tolist(), c
        else:  # shortest round-trip text: exactly the stored doubles
            assert np.array_equal(df[c].to_numpy(np.float64), ref[c].to_numpy(np.float64),
                                  equal_nan=True), c
    with h5py.File(smoke_cli, "r") as f:
        rows = df[df.variant == "rteel+sbs"]
        assert rows["torque_tv"].to_numpy().tobytes() == \
            f["variants/rteel+sbs/metrics/torque_tv"][()].tobytes()
    # stdout gives the same text
    assert cli("export", smoke_cli).stdout == text


def test_export_writes_nan_and_infinities_as_numbers(tmp_path):
    # A diverging law: NaN metrics (settle time of a failed run) must stay numeric.
    study = tmp_path / "s.h5"
    cli("run", experiment("ci_smoke.ini"), "--samples", 4, "--set", "study.variants=teel+asbs2",
        "--set", "study.reference=teel+asbs2", "--set", "sample.vehicle.mass=fixed(3)",
        "--set", "study.traces=0", "--out", study, "--quiet", check=False)
    out = tmp_path / "t.csv"
    cli("export", study, "--out", out)
    df = pd.read_csv(out)
    failed = df[df.status != "ok"]
    assert len(failed) > 0, "the overloaded case was expected to fail"
    assert df["settle_time_s"].dtype == np.float64 and df["fail_time_s"].dtype == np.float64
    assert failed["settle_time_s"].isna().all()  # NaN on failure (docs: metrics)
    assert (failed["fail_time_s"] > 0).all()
    assert (failed["message"].str.len() > 0).all()


def study_file(tmp_path):
    out = tmp_path / "small.h5"
    cli("run", experiment("ci_smoke.ini"), "--samples", 2, "--out", out, "--quiet")
    return out


def test_export_refuses_what_is_not_a_study(tmp_path):
    sim = tmp_path / "sim.h5"
    cli("simulate", "--out", sim, "--quiet")
    message, code = cli_error("export", sim)
    assert code == 2 and "not a quadmc run file" in message
    message, code = cli_error("export", tmp_path / "missing.h5")
    assert code == 2 and "does not exist" in message
    message, code = cli_error("export", study_file(tmp_path), "--out", "/nonexistent/d/t.csv")
    assert code == 3
