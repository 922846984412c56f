"""Controllers from outside quadmc, in Python: a C plug-in loaded with quadmc.load_plugin
(the same study file as the CLI's, bit for bit), the numba cfunc of
examples/python/my_controller.py (the C plug-in's bits), the same law as a Python object,
and a Python exception as a sample's status."""

import importlib.util
import math
import os

import h5py
import numpy as np
import pytest

import quadmc
from conftest import SRC, assert_same_file, cli, experiment

PD = os.path.join(os.environ.get("QUADMC_BUILD_DIR", ""), "plugins", "pd.so")
SETS = {"study.variants": "pd, lee", "study.reference": "lee", "scenario.duration_s": 1,
        "study.traces": 0}
# A tracking case that moves every state: offset start, yaw reference, tilted attitude.
CASE = {"initial.position": "0.3, -0.2, 0.5", "initial.euler": "0.2, -0.1, 0.3",
        "reference.yaw_rate": 0.5, "scenario.duration_s": 3}

needs_pd = pytest.mark.skipif(not os.path.exists(PD), reason="build/plugins/pd.so not built")


def example():
    spec = importlib.util.spec_from_file_location(
        "my_controller", os.path.join(SRC, "examples", "python", "my_controller.py"))
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


@needs_pd
def test_plugin_study_equals_the_cli_bit_for_bit(tmp_path):
    info = quadmc.load_plugin(PD)
    assert info["name"] == "pd" and info["abi"] == 1 and len(info["sha256"]) == 64
    assert quadmc.load_plugin(PD) == info  # a second load is the first
    assert "pd" in quadmc.variants("quadrotor")
    assert "gains.pd.kp" in [k["key"] for k in quadmc.keys()]
    study = quadmc.run(experiment("ci_smoke.ini"), out=str(tmp_path / "py.h5"), threads=2,
                       progress=False, set=SETS)
    assert study.complete
    args = [f"--set={k}={v}" for k, v in SETS.items()]
    cli("run", experiment("ci_smoke.ini"), "--plugin", PD, *args, "--threads", "1", "-q",
        "--out", tmp_path / "cli.h5")
    assert_same_file(tmp_path / "cli.h5", tmp_path / "py.h5")


@needs_pd
def test_numba_cfunc_is_the_c_plugin_bit_for_bit():
    pytest.importorskip("numba")
    m = example()
    quadmc.load_plugin(PD)
    quadmc.register_cfunc("pd_numba", m.pd_compute, init=m.pd_init, state_size=40,
                          params=m.PARAMS)
    c = quadmc.simulate(variant="pd", set=CASE)
    n = quadmc.simulate(variant="pd_numba", set=CASE)
    assert c.ok and n.ok and c.steps == n.steps == 3000
    for k in ("position", "velocity", "euler", "omega", "thrust", "torque"):
        assert c.trace[k].tobytes() == n.trace[k].tobytes(), k
    assert all(c.metrics[k] == n.metrics[k] or (math.isnan(c.metrics[k]) and
                                                math.isnan(n.metrics[k])) for k in c.metrics)


def test_python_object_controller_runs_paired_and_matches_the_law(tmp_path):
    pytest.importorskip("numba")
    m = example()
    quadmc.register_cfunc("pd_numba", m.pd_compute, init=m.pd_init, state_size=40,
                          params=m.PARAMS)
    quadmc.register_controller("pd_python", m.PythonPd, params=m.PARAMS)
    n = quadmc.simulate(variant="pd_numba", set=CASE)
    p = quadmc.simulate(variant="pd_python", set=CASE)
    assert p.ok
    # The same law in numpy (other rounding): the same trajectory to round-off.
    assert np.max(np.abs(p.trace["position"] - n.trace["position"])) < 1e-9
    # Paired with built-ins, any thread count: a fresh object per run, so the results do
    # not depend on the order of the samples.
    sets = {"study.variants": "pd_python, lee", "study.reference": "lee",
            "scenario.duration_s": 0.5, "study.traces": 0, "study.samples": 4}
    a = quadmc.run(experiment("ci_smoke.ini"), out=str(tmp_path / "a.h5"), threads=1,
                   progress=False, set=sets)
    b = quadmc.run(experiment("ci_smoke.ini"), out=str(tmp_path / "b.h5"), threads=2,
                   progress=False, set=sets)
    assert a.complete and b.complete
    assert_same_file(tmp_path / "a.h5", tmp_path / "b.h5")


def test_a_python_exception_is_the_samples_status():
    class Failing:
        def __init__(self, setup, k):
            pass

        def compute(self, obs, ref):
            if obs[0] >= 0.25:
                raise ValueError("no thrust for you")
            return (6.4, 0.0, 0.0, 0.0)

    quadmc.register_controller("failing_py", Failing)
    s = quadmc.simulate(variant="failing_py", set={"scenario.duration_s": 1})
    assert s.status == "error" and "no thrust for you" in s.message, s.message
    assert s.fail_time_s == 0.25


def test_a_bad_plugin_is_a_config_error(tmp_path):
    bad = tmp_path / "bad.so"
    bad.write_bytes(b"not an ELF object")
    with pytest.raises(quadmc.ConfigError, match="bad.so.*cannot load"):
        quadmc.load_plugin(bad)


def test_the_readme_python_controller_runs_paired(tmp_path, monkeypatch):
    page = os.path.join("docs", "howto", "own-controller.md")
    text = open(os.path.join(SRC, page)).read()
    block = text.split("<!-- readme-python-controller -->\n```python\n", 1)[1].split("```", 1)[0]
    # The page's study, smaller and shorter (the same code path).
    def swap(text, old, new):
        assert old in text, f"{page}'s Python example no longer has {old!r}"
        return text.replace(old, new)
    block = swap(block, '"experiments/default.ini"', repr(experiment("ci_smoke.ini")))
    block = swap(block, 'out="py.h5"', f'out={str(tmp_path / "py.h5")!r}')
    block = swap(block, '"study.reference": "rteel+asbs2"}',
                 '"study.reference": "rteel+asbs2", "study.samples": 4,'
                 ' "scenario.duration_s": 2, "study.traces": 0}')
    block = swap(block, "print(study.summary())", "summary = study.summary()")
    scope = {}
    exec(compile(block, page, "exec"), scope)
    summary = scope["summary"]
    assert "my_pd_py" in set(summary.variant)
    with h5py.File(tmp_path / "py.h5", "r") as f:
        assert (f["variants/my_pd_py/status"][()] == 0).all()


def test_controllers_passed_to_run_and_simulate():
    m = example()
    s = quadmc.simulate(variant="pd_passed", set=CASE,
                        controllers={"pd_passed": (m.PythonPd, m.PARAMS)})
    assert s.ok and s.steps == 3000
    study = quadmc.run(experiment("ci_smoke.ini"), threads=1, progress=False,
                       out=os.path.join(os.environ.get("TMPDIR", "/tmp"),
                                        f"quadmc_passed_{os.getpid()}.h5"),
                       set={"study.variants": "pd_passed, lee", "study.reference": "lee",
                            "scenario.duration_s": 0.5, "study.traces": 0,
                            "study.samples": 3},
                       controllers={"pd_passed": (m.PythonPd, m.PARAMS)}, force=True)
    assert study.complete
    os.remove(study.path)
