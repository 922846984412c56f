"""Shared fixtures of the Python module's tests (run by ctest: tests/CMakeLists.txt sets
PYTHONPATH to the build tree's python/ folder, QUADMC_EXE and QUADMC_SOURCE_DIR)."""

import os
import subprocess

import h5py
import numpy as np
import pytest

EXE = os.environ.get("QUADMC_EXE", "quadmc")
SRC = os.environ.get("QUADMC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))

# Root attributes that describe the invocation, not the results.
INVOCATION_ATTRS = {"command_line", "created_utc", "wall_time_s", "cpu_time_s"}


def experiment(name):
    return os.path.join(SRC, "experiments", name)


def cli(*args, check=True):
    """Runs the quadmc binary; returns the CompletedProcess (text)."""
    p = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"quadmc {' '.join(map(str, args))} exited {p.returncode}:\n"
                             f"{p.stderr}")
    return p


def cli_error(*args):
    """The message of a failing CLI command ('quadmc CMD: error: MSG' -> MSG) and its
    exit code."""
    p = cli(*args, check=False)
    assert p.returncode != 0, p.stdout
    line = [l for l in p.stderr.splitlines() if ": error: " in l][0]
    return line.split(": error: ", 1)[1], p.returncode


def same_bits(a, b):
    """Bit-identical arrays (NaNs included, dtype and shape equal)."""
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.dtype.names:  # compound: field by field (variable-length strings are objects)
        return all(same_bits(a[n], b[n]) for n in a.dtype.names)
    if a.dtype.kind == "O":
        return list(a.reshape(-1)) == list(b.reshape(-1))
    return a.tobytes() == b.tobytes()


def h5_contents(path):
    """Every dataset (path -> array) and every attribute (path@name -> value) of a file,
    except the root attributes describing the invocation."""
    out = {}
    with h5py.File(path, "r") as f:
        for k, v in f.attrs.items():
            if k not in INVOCATION_ATTRS:
                out["/@" + k] = v

        def visit(name, obj):
            for k, v in obj.attrs.items():
                out[f"{name}@{k}"] = v
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()]

        f.visititems(visit)
    return out


def assert_same_file(a, b):
    ca, cb = h5_contents(a), h5_contents(b)
    assert sorted(ca) == sorted(cb)
    differ = [k for k in ca if not same_bits(ca[k], cb[k])]
    assert not differ, f"{a} and {b} differ in {differ[:10]}"


@pytest.fixture(scope="session")
def smoke_cli(tmp_path_factory):
    """experiments/ci_smoke.ini run by the CLI (12 samples x 3 variants, 2 traces)."""
    out = tmp_path_factory.mktemp("cli") / "smoke.h5"
    cli("run", experiment("ci_smoke.ini"), "--out", out, "--quiet", "--threads", 1)
    return out
