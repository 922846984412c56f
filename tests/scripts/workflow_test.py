#!/usr/bin/python3
"""The CI template .github/workflows/robustness.yml works (issue 37.3): its steps run in
order in a clean clone of this repository's HEAD, as GitHub Actions would run them in its
debian:bookworm container, and each succeeds on main: the build, the smoke study with
its criteria, the diff against the committed baseline; the files the publish step
uploads exist and the JUnit files parse.

How the steps are run:
- `run:` steps run with bash -eo pipefail in the clone, in order, HOME pointing at a
  scratch directory (the template's `git config --global` must not touch this machine's).
  With ccache installed the builds go through it (CMAKE_<LANG>_COMPILER_LAUNCHER, keyed on
  the clone: scripts/setup_env.sh, quadmc_launcher), so the clone's build costs what the
  suite's own build left to compile.
- The package step is not executed (a test suite does not run apt-get): its package list
  must be scripts/setup_env.sh's build group (plus ca-certificates, which the container
  lacks), every package of it installed here.
- `uses: actions/checkout` is the clone itself; `uses: actions/upload-artifact` checks
  that every path it names exists.
- `if:` is honoured for the forms the template uses: no condition (run only while every
  earlier step succeeded), `always()`, and `steps.<id>.outcome == 'success'` conjuncts.

    workflow_test.py SOURCE_DIR          exit 0 pass, 1 fail, 77 without python3-yaml
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

try:
    import yaml
except ImportError:  # pragma: no cover
    print("skipped: python3-yaml missing")
    sys.exit(77)

SRC = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                      os.path.join(os.path.dirname(__file__), "..", ".."))
WORKFLOW = os.path.join(SRC, ".github", "workflows", "robustness.yml")
errors = []


def fail(msg):
    errors.append(msg)
    print("FAIL:", msg, flush=True)


def build_packages():
    text = open(os.path.join(SRC, "scripts", "setup_env.sh")).read()
    m = re.search(r"QUADMC_PACKAGES_BUILD=\(([^)]*)\)", text)
    return set(m.group(1).split())


def installed(pkg):
    r = subprocess.run(["dpkg-query", "-W", "-f=${Status}", pkg], capture_output=True,
                       text=True)
    return r.returncode == 0 and "install ok installed" in r.stdout


def condition_holds(cond, outcomes, failed_before):
    """The step's `if:` for the forms the template uses."""
    if cond is None:
        return not failed_before
    cond = str(cond).strip()
    if cond.startswith("${{") and cond.endswith("}}"):
        cond = cond[3:-2].strip()
    ok = True
    for part in (p.strip() for p in cond.split("&&")):
        m = re.fullmatch(r"steps\.([\w-]+)\.outcome\s*==\s*'(\w+)'", part)
        if part == "always()":
            continue
        elif m:
            ok = ok and outcomes.get(m.group(1)) == m.group(2)
        else:
            raise ValueError("if: %r: a form this test does not evaluate" % part)
    if "always()" not in cond and failed_before:
        return False
    return ok


with open(WORKFLOW) as f:
    wf = yaml.safe_load(f)
jobs = wf.get("jobs", {})
if len(jobs) != 1:
    fail("expected one job, found %s" % list(jobs))
job = next(iter(jobs.values()))
if job.get("container") != "debian:bookworm":
    fail("the job runs in container %r, not debian:bookworm" % job.get("container"))
steps = job.get("steps", [])

scratch = tempfile.mkdtemp(prefix="quadmc-workflow-")
clone = os.path.join(scratch, "repo")
home = os.path.join(scratch, "home")
os.mkdir(home)
try:
    subprocess.run(["git", "clone", "-q", "--no-hardlinks", SRC, clone], check=True)
    env = dict(os.environ, HOME=home, GIT_CONFIG_NOSYSTEM="1")
    env.pop("MAKEFLAGS", None)
    if shutil.which("ccache"):
        cache = subprocess.run(["ccache", "-k", "cache_dir"], capture_output=True,
                               text=True).stdout.strip()
        env.update(CMAKE_C_COMPILER_LAUNCHER="ccache", CMAKE_CXX_COMPILER_LAUNCHER="ccache",
                   CCACHE_BASEDIR=clone, CCACHE_NOHASHDIR="1", CCACHE_DIR=cache)
    outcomes, failed_before, ran = {}, False, []
    for i, step in enumerate(steps):
        name = step.get("name") or step.get("uses") or "step %d" % (i + 1)
        if not condition_holds(step.get("if"), outcomes, failed_before):
            print("-- skipped:", name, flush=True)
            outcome = "skipped"
        elif "uses" in step:
            action = step["uses"].split("@")[0]
            outcome = "success"
            if action == "actions/upload-artifact":
                for p in str(step.get("with", {}).get("path", "")).split():
                    if not os.path.exists(os.path.join(clone, p)):
                        fail("%s: %s does not exist" % (name, p))
                        outcome = "failure"
            elif action != "actions/checkout":
                fail("%s: an action this test does not emulate" % step["uses"])
                outcome = "failure"
            print("-- %s: %s" % (name, outcome), flush=True)
        elif "apt-get install" in step.get("run", ""):
            pkgs = set(re.findall(r"[a-z0-9][a-z0-9+.-]+",
                                  step["run"].split("--no-install-recommends", 1)[1]))
            want = build_packages() | {"ca-certificates"}
            if pkgs != want:
                fail("%s installs %s, scripts/setup_env.sh's build group is %s"
                     % (name, sorted(pkgs), sorted(want)))
            missing = sorted(p for p in pkgs if not installed(p))
            if missing:
                fail("%s: not installed here: %s" % (name, missing))
            outcome = "failure" if missing else "success"
            print("-- %s: checked, not run (%s)" % (name, outcome), flush=True)
        else:
            print("-- running:", name, flush=True)
            r = subprocess.run(["bash", "-eo", "pipefail", "-c", step["run"]], cwd=clone,
                               env=env, capture_output=True, text=True)
            outcome = "success" if r.returncode == 0 else "failure"
            if r.returncode != 0:
                fail("%s: exit %d\n%s\n%s" % (name, r.returncode, r.stdout[-3000:],
                                              r.stderr[-3000:]))
        ran.append((name, outcome))
        if "id" in step:
            outcomes[step["id"]] = outcome
        failed_before = failed_before or outcome == "failure"
    for junit in ("smoke.xml", "diff.xml"):
        p = os.path.join(clone, junit)
        if os.path.exists(p):
            root = ET.parse(p).getroot()
            cases = root.iter("testcase")
            if not any(True for _ in cases):
                fail("%s has no test case" % junit)
        else:
            fail("%s was not written" % junit)
    # The template's own rules: a criterion failure (exit 5 of the smoke step) must not
    # skip the diff or the publishing.
    for s in steps:
        if "diff" in s.get("run", "") or "upload-artifact" in s.get("uses", ""):
            if "always()" not in str(s.get("if", "")):
                fail("%s runs only when every earlier step passed" % (s.get("name") or s))
finally:
    shutil.rmtree(scratch, ignore_errors=True)

for name, outcome in ran:
    print("%-32s %s" % (name, outcome))
print("workflow:", "ok" if not errors else "%d failure(s)" % len(errors))
sys.exit(1 if errors else 0)
