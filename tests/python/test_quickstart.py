"""examples/python/quickstart.py runs, and `cmake --install` gives an importable module."""

import os
import subprocess
import sys

from conftest import SRC

BUILD = os.environ.get("QUADMC_BUILD_DIR", os.path.join(SRC, "build"))
CMAKE = os.environ.get("CMAKE_COMMAND", "cmake")


def test_quickstart_runs(tmp_path):
    env = dict(os.environ, QUADMC_BUILD=BUILD)
    env.pop("PYTHONPATH", None)  # the example finds the build tree's module itself
    p = subprocess.run([sys.executable, os.path.join(SRC, "examples/python/quickstart.py"),
                        "--samples", "4", "--out", str(tmp_path)],
                       capture_output=True, text=True, env=env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "quickstart.h5").exists()
    assert (tmp_path / "quickstart.png").stat().st_size > 10000
    assert "rteel+asbs2" in p.stdout and "failure rate" in p.stdout


def test_cmake_install_gives_an_importable_module(tmp_path):
    prefix = tmp_path / "prefix"
    p = subprocess.run([CMAKE, "--install", BUILD, "--prefix", str(prefix)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    site = prefix / "lib" / "python3" / "dist-packages"
    assert (prefix / "bin" / "quadmc").exists()
    code = ("import quadmc; print(quadmc.__file__); "
            "s = quadmc.simulate(set={'scenario.duration_s': 1}); print(s.status)")
    env = dict(os.environ, PYTHONPATH=str(site))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env=env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    file, status = p.stdout.split()
    assert file.startswith(str(site)) and status == "ok"
