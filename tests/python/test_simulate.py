"""quadmc.simulate against `quadmc simulate`, the listing functions against
`quadmc list`, and errors against the CLI's messages."""

import math

import h5py
import numpy as np
import pytest

import quadmc
from conftest import cli, cli_error, experiment, same_bits


def cli_simulation(tmp_path, *args):
    out = tmp_path / "cli_sim.h5"
    cli("simulate", *args, "--out", out, "--quiet")
    with h5py.File(out, "r") as f:
        trace = {k: v[()] for k, v in f["trace"].items()}
        metrics = {k: v[()] for k, v in f["metrics"].items()}
        status = f["status"][()]
    return trace, metrics, status


@pytest.mark.parametrize(
    "args, kwargs",
    [
        (["--variant", "rteel+asbs2"], dict(variant="rteel+asbs2")),
        (["--variant", "lee", "--set", "vehicle.mass=0.7", "--set", "scenario.duration_s=3"],
         dict(variant="lee", set={"vehicle.mass": 0.7, "scenario.duration_s": 3})),
        ([experiment("ci_smoke.ini"), "--variant", "teel+asbs2", "--sample", "3"],
         dict(config=experiment("ci_smoke.ini"), variant="teel+asbs2", sample=3)),
        ([experiment("ci_smoke.ini"), "--set", "scenario.plant=smc2", "--set",
          "study.variants=sbs2", "--set", "study.reference=sbs2", "--variant", "sbs2"],
         dict(config=experiment("ci_smoke.ini"), variant="sbs2",
              set=["scenario.plant=smc2", "study.variants=sbs2", "study.reference=sbs2"])),
    ],
)
def test_simulate_equals_the_cli_bit_for_bit(tmp_path, args, kwargs):
    trace, metrics, status = cli_simulation(tmp_path, *args)
    sim = quadmc.simulate(**kwargs)
    assert sorted(sim.trace) == sorted(trace)
    for k in trace:
        assert same_bits(sim.trace[k], trace[k]), k
        assert sim.trace[k].flags["C_CONTIGUOUS"]
    # Every metric the file stores, bit for bit (a per-axis metric as its _x/_y/_z), and
    # no other.
    names_in_file = set()
    for k, v in metrics.items():
        v = np.atleast_1d(v)
        names = [k] if v.size == 1 else [f"{k}_{a}" for a in "xyz"]
        for name, x in zip(names, v):
            names_in_file.add(name)
            if name in sim.metrics:
                assert same_bits(np.float64(sim.metrics[name]), np.float64(x)), name
            else:  # a column the plant does not have (smc2: gains of x only)
                assert np.isnan(x), name
    assert set(sim.metrics) <= names_in_file and "pos_rms" in sim.metrics
    assert sim.steps > 0 and sim.trace["t"][0] == 0.0
    assert isinstance(sim.status, str) and sim.ok == (sim.status == "ok")


def test_simulate_out_writes_the_cli_file(tmp_path):
    out = tmp_path / "py.h5"
    sim = quadmc.simulate(variant="teel+sbs", out=str(out))
    trace, _, _ = cli_simulation(tmp_path, "--variant", "teel+sbs")
    with h5py.File(out, "r") as f:
        for k in trace:
            assert same_bits(f["trace"][k][()], trace[k]), k
        assert f.attrs["command_line"].startswith("python: quadmc.simulate(")
    assert math.isfinite(sim.final_error)


@pytest.mark.parametrize(
    "cli_args, call",
    [
        (["simulate", "--set", "vehicle.mas=1", "--out", "/tmp/never.h5"],
         lambda: quadmc.simulate(set={"vehicle.mas": 1})),
        (["simulate", "--variant", "rteel_asbs2", "--out", "/tmp/never.h5"],
         lambda: quadmc.simulate(variant="rteel_asbs2")),
        (["run", experiment("ci_smoke.ini"), "--set", "sample.vehicle.mass=normal(1", "--out",
          "/tmp/never.h5"],
         lambda: quadmc.run(experiment("ci_smoke.ini"), set={"sample.vehicle.mass": "normal(1"},
                            out="/tmp/never.h5")),
        (["run", experiment("ci_smoke.ini"), "--samples", "0", "--out", "/tmp/never.h5"],
         lambda: quadmc.run(experiment("ci_smoke.ini"), samples=0, out="/tmp/never.h5")),
        (["run", "/nonexistent/study.ini"], lambda: quadmc.run("/nonexistent/study.ini")),
    ],
)
def test_a_bad_input_raises_config_error_with_the_cli_message(cli_args, call):
    message, code = cli_error(*cli_args)
    assert code == 2
    with pytest.raises(quadmc.ConfigError) as e:
        call()
    assert str(e.value) == message
    assert isinstance(e.value, ValueError)


def test_numpy_values_in_set_are_written_as_the_config_reads_them():
    sim = quadmc.simulate(set={"output.trace_stride": np.int64(100), "vehicle.mass": np.float64(0.7),
                               "scenario.duration_s": np.int32(2), "vehicle.mixer": np.bool_(False)})
    assert sim.ok and len(sim.trace["t"]) == 21  # 2 s at 1 kHz, every 100th sample
    assert "trace_stride = 100" in sim.config and "mass = 0.7" in sim.config


def test_output_errors_raise_output_error():
    message, code = cli_error("simulate", "--out", "/nonexistent/dir/x.h5")
    assert code == 3
    with pytest.raises(quadmc.OutputError) as e:
        quadmc.simulate(out="/nonexistent/dir/x.h5")
    assert str(e.value) == message
    assert isinstance(e.value, OSError)


def test_variants_and_keys_mirror_quadmc_list():
    listing = cli("list").stdout.splitlines()
    start = next(i for i, l in enumerate(listing)
                 if l.startswith("plants and their variants (* : runs on the batched"))
    plants, batched = {}, {}
    for line in listing[start + 1:]:
        if not line.startswith("  "):
            break
        name, names = line.strip().split(":")
        plants[name] = [n.rstrip("*") for n in names.split()]
        batched[name] = [n.endswith("*") for n in names.split()]
    assert quadmc.variants() == plants
    # Every quadrotor law runs batched; smc2's laws (gains as plain doubles) only on the
    # scalar engine.
    assert all(batched["quadrotor"])
    assert not any(batched["smc2"])
    assert quadmc.variants("smc2") == plants["smc2"]
    with pytest.raises(quadmc.ConfigError):
        quadmc.variants("hexacopter")
    listed = {l.split()[0]: l for l in listing if l.startswith("  ") and " = " in l}
    keys = quadmc.keys()
    assert {k["key"] for k in keys} == set(listed)
    for k in keys:  # the default printed after '=' in the listing (padded to 22 columns)
        value = listed[k["key"]].split(" = ", 1)[1]
        assert value[:max(22, len(k["default"]))].strip() == k["default"], k
