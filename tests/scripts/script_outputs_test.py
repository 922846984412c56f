#!/usr/bin/python3
"""The scripts that write next to a study (report.py, plot_study.py; issue 38) follow
quadmc's output rule: a symbolic link, a FIFO, a directory, a file with other hard links
or the input itself is refused before anything is written (exit 3, or 2 for the input),
the file there is untouched, and a write that fails half-way leaves the old file and no
temporary behind.

    script_outputs_test.py QUADMC          exit 0 pass, 1 fail, 77 without numpy/h5py
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
REPO = os.path.join(HERE, "..", "..")
sys.path.insert(0, SCRIPTS)
try:
    import quadmc_plot as qp
except Exception as e:  # pragma: no cover
    print("skipped:", e)
    sys.exit(77)
if qp.np is None:
    print("skipped: numpy/h5py/matplotlib missing")
    sys.exit(77)

quadmc = sys.argv[1]
errors = []


def check(cond, what):
    if not cond:
        errors.append(what)


def script(name, *args):
    return subprocess.run(["/usr/bin/python3", os.path.join(SCRIPTS, name)] + list(args),
                          capture_output=True, text=True)


with tempfile.TemporaryDirectory() as d:
    study = os.path.join(d, "s.h5")
    subprocess.run([quadmc, "run", os.path.join(REPO, "experiments", "ci_smoke.ini"),
                    "--samples", "3", "--set", "scenario.duration_s=1", "--set",
                    "study.traces=0", "--out", study, "--quiet"], check=True)
    study_bytes = open(study, "rb").read()
    victim = os.path.join(d, "victim.txt")
    with open(victim, "w") as f:
        f.write("keep me\n")

    # report.py: a link, a FIFO, a hard link of the study, the study itself
    link = os.path.join(d, "r.html")
    os.symlink(victim, link)
    r = script("report.py", study, link, "--no-figures", "--quadmc", quadmc)
    check(r.returncode == 3 and "symbolic link" in r.stderr,
          "report onto a symlink: exit %d %r" % (r.returncode, r.stderr))
    check(open(victim).read() == "keep me\n" and os.path.islink(link),
          "report followed the symlink")
    fifo = os.path.join(d, "fifo.html")
    os.mkfifo(fifo)
    r = script("report.py", study, fifo, "--no-figures", "--quadmc", quadmc)
    check(r.returncode == 3 and "not a regular file" in r.stderr,
          "report onto a FIFO: exit %d %r" % (r.returncode, r.stderr))
    hard = os.path.join(d, "hard.html")
    os.link(study, hard)
    r = script("report.py", study, hard, "--no-figures", "--quadmc", quadmc)
    check(r.returncode in (2, 3), "report onto a hard link of the study: exit %d" % r.returncode)
    os.unlink(hard)
    r = script("report.py", study, os.path.join(d, ".", "s.h5"), "--no-figures")
    check(r.returncode == 2, "report onto its own input: exit %d" % r.returncode)
    check(open(study, "rb").read() == study_bytes, "the study changed")
    # and a plain target works, leaving no temporary behind
    page = os.path.join(d, "ok.html")
    r = script("report.py", study, page, "--no-figures", "--quadmc", quadmc)
    check(r.returncode == 0 and os.path.getsize(page) > 1000,
          "report to a plain path: exit %d %s" % (r.returncode, r.stderr[-300:]))

    # plot_study.py: a figure name planted as a link to another file
    outdir = os.path.join(d, "plots")
    os.mkdir(outdir)
    planted = os.path.join(outdir, "box_pos_rms.png")
    os.symlink(victim, planted)
    r = script("plot_study.py", study, outdir)
    check(r.returncode == 3 and "symbolic link" in r.stderr,
          "plot onto a planted link: exit %d %r" % (r.returncode, r.stderr[-300:]))
    check(open(victim).read() == "keep me\n", "plot_study wrote through the link")

    # write_output: a write that fails keeps the old file and leaves no temporary
    target = os.path.join(d, "t.txt")
    with open(target, "w") as f:
        f.write("old\n")

    def fail(f):
        f.write(b"half")
        raise RuntimeError("disk full")
    try:
        qp.write_output(target, fail)
        errors.append("a failing write did not raise")
    except RuntimeError:
        pass
    check(open(target).read() == "old\n", "a failed write changed the target")
    left = [n for n in os.listdir(d) if n.startswith(".t.txt.")]
    check(not left, "temporaries left behind: %s" % left)
    check(not [n for n in os.listdir(d) if n.endswith(".partial")] and
          not [n for n in os.listdir(outdir) if n.endswith(".partial")],
          "a .partial left by the scripts")

for e in errors:
    print("FAIL:", e)
print("script outputs:", "ok" if not errors else "%d failure(s)" % len(errors))
sys.exit(1 if errors else 0)
