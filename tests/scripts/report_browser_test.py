#!/usr/bin/python3
"""CTest: the HTML pages of scripts/report.py and scripts/figures_index.py in a real browser.

    report_browser_test.py QUADMC [ROOT] [--keep DIR]

Makes a small study (experiments/ci_smoke.ini), a sweep (disturbance_sweep.ini, few samples,
two variants), a margin file (margin_disturbance.ini) with QUADMC in a temporary directory
and a copy of the study with a synthetic /sensitivity group (add_sensitivity.py), writes
their reports with report.py, draws Fig. 5.2 with figures.py and writes
the figures index with a synthetic claims file. Checks the pages' content (self-contained:
every src/href of a report is a data: URI or an anchor, no script; every figure of
figures.FIGURES in the index, the claims with their numbers) and report.py's exit 2 naming
the file for a missing, a non-HDF5 and a trace file. Then loads every page in headless
Chromium over the DevTools protocol (--remote-debugging-pipe) and fails on any console
error: uncaught exceptions, console.error/assert, error entries of the browser log (e.g.
"Failed to load resource"), failed network loads and images that did not decode. A
screenshot of each page (1200 x 1600) must not be blank. The detector is first run on a
deliberately broken page (an undefined function, a console.error, a missing image), and
the test fails unless it reports all of them.

Exit 0 pass, 1 fail, 77 skipped: no chromium ($CHROMIUM if set, else /usr/bin/chromium or
chromium on PATH), or
/usr/bin/python3 lacks numpy/h5py/matplotlib. --keep DIR keeps the pages and screenshots.
"""

import base64
import fcntl
import html
import io
import json
import os
import queue
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import threading
import time

PY = "/usr/bin/python3"
SKIP = 77
VIEWPORT = (1200, 1600)
LOAD_TIMEOUT_S = 30.0
SETTLE_S = 0.5                 # late console messages after the load event
MIN_INK = 0.01                 # share of screenshot pixels not in the background colour

BROKEN_PAGE = """<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">
<title>broken</title><link rel="icon" href="data:,"></head><body><h1>deliberately broken</h1>
<img src="missing_image.png" alt="missing">
<script>console.error("deliberate console.error"); undefined_fn();</script>
</body></html>
"""

CLAIMS = {
    "generated_by": "report_browser_test.py (synthetic)",
    "claims": [
        {"id": "t-5.2-a", "section": "5.4", "figures": ["5.2"],
         "dissertation": "The triple integrator settles from both initial states.",
         "dissertation_value": 10.0, "quantity": "settling time", "unit": "s",
         "command": "quadmc simulate experiments/figures/fig5_2.ini --variant teel --out a.h5",
         "measured": 8.765, "verdict": "reproduced",
         "note": "synthetic difference note <&> for the test"},
        {"id": "t-5.3-b", "section": "5.4", "figures": ["Fig. 5.3"],
         "dissertation": "The error stays bounded.", "dissertation_value": None,
         "quantity": "max |x1|", "unit": "1", "command": "", "measured": 0.0123,
         "verdict": "refuted", "note": "second synthetic note"},
        {"id": "t-free", "section": "8", "figures": [],
         "dissertation": "A statement without a figure.", "dissertation_value": 0.005,
         "quantity": "pos_rms", "unit": "m", "command": "quadmc run x.ini",
         "measured": None, "verdict": "not comparable", "note": "third synthetic note"},
    ],
}


class Failure(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise Failure(msg)


def run(cmd, expect=0, **kw):
    """Runs cmd, returns CompletedProcess; Failure unless the exit status is `expect`."""
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, **kw)
    if r.returncode != expect:
        raise Failure("%s exited %d (expected %d):\n%s%s" % (" ".join(cmd), r.returncode,
                                                              expect, r.stdout, r.stderr))
    return r


def run_all(cmds, expect=0):
    """Runs the commands concurrently; [(stdout, stderr)], Failure unless each exits
    `expect`."""
    procs = [subprocess.Popen(c, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True) for c in cmds]
    out = [p.communicate() for p in procs]
    for c, p, (o, e) in zip(cmds, procs, out):
        if p.returncode != expect:
            raise Failure("%s exited %d (expected %d):\n%s%s"
                          % (" ".join(c), p.returncode, expect, o, e))
    return out


def find_chromium():
    """$CHROMIUM when set (only that), else /usr/bin/chromium, else chromium on PATH."""
    if os.environ.get("CHROMIUM"):
        c = os.environ["CHROMIUM"]
        return c if os.path.isfile(c) and os.access(c, os.X_OK) else None
    for c in ("/usr/bin/chromium", shutil.which("chromium"), shutil.which("chromium-browser")):
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    return None


# --------------------------------------------------------------------------- DevTools

class Browser:
    """Headless Chromium driven over the DevTools protocol on a pipe (fd 3: commands to
    the browser, fd 4: its replies and events, NUL-terminated JSON)."""

    def __init__(self, binary, workdir):
        self.events = []
        self.queue = queue.Queue()
        self.next_id = 0
        to_r, self.to_w = os.pipe()
        self.from_r, from_w = os.pipe()
        # the child's fds 3 and 4; duplicated above 10 first so that dup2 cannot clobber
        child_in = fcntl.fcntl(to_r, fcntl.F_DUPFD_CLOEXEC, 10)
        child_out = fcntl.fcntl(from_w, fcntl.F_DUPFD_CLOEXEC, 10)
        os.close(to_r)
        os.close(from_w)

        def wire():
            os.dup2(child_in, 3)
            os.dup2(child_out, 4)

        self.log_path = os.path.join(workdir, "chromium.log")
        self.log = open(self.log_path, "w")
        args = [binary, "--headless", "--no-sandbox", "--disable-gpu",
                "--user-data-dir=" + os.path.join(workdir, "profile"),
                "--remote-debugging-pipe", "--window-size=%d,%d" % VIEWPORT,
                "--hide-scrollbars", "--no-first-run", "--no-default-browser-check",
                "--disable-extensions", "--disable-background-networking", "about:blank"]
        self.proc = subprocess.Popen(args, preexec_fn=wire, close_fds=False,
                                     stdin=subprocess.DEVNULL, stdout=self.log,
                                     stderr=subprocess.STDOUT)
        os.close(child_in)
        os.close(child_out)
        threading.Thread(target=self._reader, daemon=True).start()
        targets = self.send("Target.getTargets")["targetInfos"]
        pages = [t for t in targets if t.get("type") == "page"]
        if pages:
            target = pages[0]["targetId"]
        else:
            target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = self.send("Target.attachToTarget",
                                 {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Runtime", "Log", "Page", "Network"):
            self.send(domain + ".enable", session=True)
        self.send("Emulation.setDeviceMetricsOverride",
                  {"width": VIEWPORT[0], "height": VIEWPORT[1], "deviceScaleFactor": 1,
                   "mobile": False}, session=True)

    def _reader(self):
        buf = b""
        while True:
            try:
                data = os.read(self.from_r, 1 << 16)
            except OSError:
                data = b""
            if not data:
                self.queue.put(None)
                return
            buf += data
            while b"\0" in buf:
                msg, buf = buf.split(b"\0", 1)
                self.queue.put(json.loads(msg.decode("utf-8")))

    def _get(self, timeout):
        try:
            m = self.queue.get(timeout=timeout)
        except queue.Empty:
            return False
        if m is None:
            raise Failure("chromium closed the DevTools pipe (exit %s); its log: %s"
                          % (self.proc.poll(), self.log_path))
        if "id" not in m:
            self.events.append(m)
        return m

    def send(self, method, params=None, session=False, timeout=LOAD_TIMEOUT_S):
        """Sends one command and returns its result (events meanwhile go to self.events)."""
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = self.session
        os.write(self.to_w, json.dumps(msg).encode("utf-8") + b"\0")
        deadline = time.time() + timeout
        while time.time() < deadline:
            m = self._get(0.2)
            if m and m.get("id") == self.next_id:
                if "error" in m:
                    raise Failure("DevTools %s: %s" % (method, m["error"]))
                return m.get("result", {})
        raise Failure("DevTools %s: no reply in %.0f s" % (method, timeout))

    def load(self, path, shot_path):
        """Opens file `path`; returns (errors, warnings, image count) and writes the
        screenshot to shot_path."""
        self.events = []
        url = "file://" + os.path.abspath(path)
        nav = self.send("Page.navigate", {"url": url}, session=True)
        if nav.get("errorText"):
            return ["navigation failed: %s" % nav["errorText"]], [], 0
        deadline = time.time() + LOAD_TIMEOUT_S
        while not any(e.get("method") == "Page.loadEventFired" for e in self.events):
            if time.time() > deadline:
                raise Failure("%s: no load event in %.0f s" % (path, LOAD_TIMEOUT_S))
            self._get(0.2)
        end = time.time() + SETTLE_S
        while time.time() < end:
            self._get(0.05)
        images = self.send("Runtime.evaluate", {
            "expression": "JSON.stringify(Array.from(document.images).map("
                          "i => [i.complete && i.naturalWidth > 0, i.src.slice(0, 80)]))",
            "returnByValue": True}, session=True)
        imgs = json.loads(images["result"]["value"])
        shot = self.send("Page.captureScreenshot", {"format": "png"}, session=True)
        with open(shot_path, "wb") as f:
            f.write(base64.b64decode(shot["data"]))
        errors, warnings = [], []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                errors.append("exception: %s %s" % (
                    d.get("text", ""), d.get("exception", {}).get("description", "")))
            elif m == "Runtime.consoleAPICalled":
                text = " ".join(str(a.get("value", a.get("description", "")))
                                for a in p.get("args", []))
                if p.get("type") in ("error", "assert"):
                    errors.append("console.%s: %s" % (p.get("type"), text))
                elif p.get("type") == "warning":
                    warnings.append("console.warn: %s" % text)
            elif m == "Log.entryAdded":
                entry = p.get("entry", {})
                line = "log (%s): %s %s" % (entry.get("source"), entry.get("text"),
                                            entry.get("url", ""))
                (errors if entry.get("level") == "error" else warnings).append(line)
            elif m == "Network.loadingFailed" and not p.get("canceled"):
                errors.append("load failed: %s (%s)" % (p.get("errorText"), p.get("type")))
        errors += ["image not decoded: %s" % src for ok, src in imgs if not ok]
        return errors, warnings, len(imgs)

    def evaluate(self, expression):
        """The JSON value of a JavaScript expression on the loaded page."""
        r = self.send("Runtime.evaluate", {"expression": "JSON.stringify(%s)" % expression,
                                           "returnByValue": True}, session=True)
        return json.loads(r["result"]["value"])

    def close(self):
        try:
            self.send("Browser.close", timeout=5)
        except Failure:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.log.close()


def png_problem(data):
    """None if data is a complete PNG that decodes, else what is wrong."""
    import matplotlib.image
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return "not a PNG"
    if data[-12:-8] != b"\x00\x00\x00\x00" or data[-8:-4] != b"IEND":
        return "truncated (no IEND chunk at the end)"
    try:
        a = matplotlib.image.imread(io.BytesIO(data), format="png")
    except Exception as e:
        return "does not decode: %s" % e
    if a.ndim != 3 or min(a.shape[:2]) < 10:
        return "unexpected shape %s" % (a.shape,)
    return None


def blank_reason(png_path):
    """None if the screenshot shows something, else why it is blank."""
    import matplotlib.image
    import numpy as np
    a = matplotlib.image.imread(png_path)
    if a.ndim != 3 or a.shape[0] < 10 or a.shape[1] < 10:
        return "unexpected image shape %s" % (a.shape,)
    if (a.shape[1], a.shape[0]) != VIEWPORT:
        return "size %dx%d, expected %dx%d" % (a.shape[1], a.shape[0], *VIEWPORT)
    rgb = np.round(a[..., :3] * 255).astype(np.int32)
    flat = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
    values, counts = np.unique(flat, return_counts=True)
    if len(values) < 2:
        return "one colour only (#%06x)" % values[0]
    ink = 1.0 - counts.max() / flat.size
    if ink < MIN_INK:
        return "%.2f %% of the pixels differ from the background (< %.0f %%)" % (
            100 * ink, 100 * MIN_INK)
    return None


# --------------------------------------------------------------------------- content

def check_report(path, kind, min_images):
    text = open(path, encoding="utf-8").read()
    check(text.startswith("<!DOCTYPE html>"), "%s: not an HTML5 document" % path)
    for what in ("Provenance", "Config", "Reproduce", "git commit", "<table"):
        check(what in text, "%s: no %r" % (path, what))
    refs = re.findall(r'(?:src|href)="([^"]*)"', text)
    external = [r for r in refs if not (r.startswith("data:") or r.startswith("#"))]
    check(not external, "%s: not self-contained, links %s" % (path, external[:5]))
    check("<script" not in text.lower(), "%s: has a script" % path)
    embedded = re.findall(r'src="data:image/png;base64,([^"]*)"', text)
    n_img = len(embedded)
    check(n_img >= min_images, "%s: %d embedded figures, expected >= %d"
          % (path, n_img, min_images))
    for k, b64 in enumerate(embedded):     # every byte there: a browser shows a partial PNG
        why = png_problem(base64.b64decode(b64))
        check(why is None, "%s: embedded figure %d: %s" % (path, k + 1, why))
    if kind == "sensitivity":
        check("Sobol indices" in text, "%s: no Sobol indices" % path)
    if kind == "study":
        for what in ("The answer", "(lower is better): best ", "Settings that differ from "
                     "the defaults", "study.samples",
                     "failure rate", "shift [95% CI]", "Criteria", "quadmc summarize",
                     "build/quadmc run ci_smoke.ini --out study.h5"):
            check(what in text, "%s: no %r" % (path, what))
    if kind == "sweep":
        check("disturbance.force.amplitude" in text and "point" in text,
              "%s: no sweep points" % path)
    if kind == "margin":
        for what in ("found", "bracket", "Evaluations of", "build/quadmc margin"):
            check(what in text, "%s: no %r" % (path, what))
    return n_img


def check_index(path, root):
    sys.path.insert(0, os.path.join(root, "scripts"))
    import figures
    text = open(path, encoding="utf-8").read()
    for f in figures.FIGURES:
        check('id="fig-%s"' % f.id.replace(".", "_") in text,
              "%s: no entry for Fig. %s" % (path, f.id))
    check('src="fig_5_2.png"' in text, "%s: Fig. 5.2 not shown" % path)
    check(text.count("<img") == 1, "%s: images of figures not drawn are linked" % path)
    for r in figures.FIGURES[0].runs():
        cmd = shlex.join(figures.RUNS[r].command("quadmc", "experiments/figures",
                                                 "data/%s.h5" % r))
        check(html.escape(cmd) in text, "%s: no command of run %s" % (path, r))
    for c in CLAIMS["claims"]:
        check(c["dissertation"] in text and c["id"] in text,
              "%s: claim %s missing" % (path, c["id"]))
    for what in ("8.765 s", "synthetic difference note &lt;&amp;&gt;", "0.0123",
                 "reproduced", "refuted", "not comparable"):
        check(what in text, "%s: no %r" % (path, what))


# --------------------------------------------------------------------------- main

def main(argv):
    args = [a for a in argv if not a.startswith("--keep")]
    keep = None
    if "--keep" in argv:
        keep = argv[argv.index("--keep") + 1]
        args.remove(keep)
    if not args:
        print(__doc__)
        return 2
    quadmc = os.path.abspath(args[0])
    root = os.path.abspath(args[1]) if len(args) > 1 else \
        os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    chromium = find_chromium()
    if not chromium:
        print("chromium not found: skipped (apt-get install chromium)")
        return SKIP
    r = subprocess.run([PY, "-c", "import numpy, h5py, matplotlib"], stderr=subprocess.PIPE)
    if r.returncode:
        print("SKIPPED: %s with numpy, h5py, matplotlib not available" % PY)
        return SKIP
    start = time.time()
    tmp = tempfile.mkdtemp(prefix="report-browser-")
    browser = None
    try:
        scripts = os.path.join(root, "scripts")
        exp = os.path.join(root, "experiments")
        q = [quadmc]
        # the three kinds of file
        run(q + ["run", os.path.join(exp, "ci_smoke.ini"), "--out",
                 os.path.join(tmp, "study.h5"), "--quiet"], cwd=tmp)
        run(q + ["run", os.path.join(exp, "disturbance_sweep.ini"), "--samples", "4",
                 "--set", "study.variants=rteel+asbs2,teel+asbs2",
                 "--set", "study.reference=teel+asbs2", "--set", "scenario.duration_s=10",
                 "--out", os.path.join(tmp, "sweep.h5"), "--quiet"], cwd=tmp)
        run(q + ["margin", os.path.join(exp, "margin_disturbance.ini"), "--parameter",
                 "disturbance.force.amplitude", "--range", "0,10", "--criterion",
                 "failure_rate <= 0.05", "--tol", "2", "--samples", "6",
                 "--set", "study.variants=rteel+asbs2,teel+sbs",
                 "--set", "scenario.duration_s=10", "--out", os.path.join(tmp, "margin.h5"),
                 "--quiet"], cwd=tmp)
        run([PY, os.path.join(root, "tests", "scripts", "add_sensitivity.py"),
             os.path.join(tmp, "study.h5"), os.path.join(tmp, "sensitivity.h5")])
        print("data files written (%.1f s)" % (time.time() - start))
        # the reports and Fig. 5.2, concurrently (each process mostly imports matplotlib)
        kinds = (("study", 5), ("sweep", 2), ("margin", 2), ("sensitivity", 6))
        figdir = os.path.join(tmp, "figs")
        jobs = [[PY, os.path.join(scripts, "report.py"), os.path.join(tmp, k + ".h5"),
                 os.path.join(tmp, k + ".html"), "--quadmc", quadmc] for k, _ in kinds]
        jobs.append([PY, os.path.join(scripts, "figures.py"), "--quadmc", quadmc, "--data",
                     os.path.join(figdir, "data"), "--out", figdir, "--only", "5.2"])
        run_all(jobs)
        pages = []
        for kind, min_images in kinds:
            out = os.path.join(tmp, kind + ".html")
            n = check_report(out, kind, min_images)
            print("report %-11s %4d kB, %2d embedded figures"
                  % (kind, os.path.getsize(out) // 1024, n))
            pages.append(out)
        # bad inputs: exit 2, the message names the file, no page written
        with open(os.path.join(tmp, "text.h5"), "w") as f:
            f.write("not hdf5\n")
        bad = [os.path.join(tmp, b) for b in ("missing.h5", "text.h5",
                                              os.path.join("figs", "data", "fig5_2_x0a.h5"))]
        results = run_all([[PY, os.path.join(scripts, "report.py"), p,
                            os.path.join(tmp, "x.html")] for p in bad], expect=2)
        for p, r in zip(bad, results):
            check(p in r[1], "report.py %s: the message does not name the file: %r"
                  % (p, r[1]))
            print("report.py %s -> exit 2: %s" % (os.path.relpath(p, tmp), r[1].strip()))
        check(not os.path.exists(os.path.join(tmp, "x.html")), "a page written for bad input")
        # the figures index
        claims = os.path.join(tmp, "claims.json")
        with open(claims, "w") as f:
            json.dump(CLAIMS, f)
        run([PY, os.path.join(scripts, "figures_index.py"), figdir, "--claims", claims])
        index = os.path.join(figdir, "index.html")
        check_index(index, root)
        print("index: %d kB" % (os.path.getsize(index) // 1024))
        pages.append(index)
        broken = os.path.join(tmp, "broken.html")
        with open(broken, "w") as f:
            f.write(BROKEN_PAGE)

        print("pages written and checked (%.1f s)" % (time.time() - start))
        browser = Browser(chromium, tmp)
        # the detector must see every deliberate error of the broken page
        errors, _, _ = browser.load(broken, os.path.join(tmp, "broken.png"))
        wanted = {"exception": "undefined_fn", "console.error": "deliberate",
                  "missing image": "missing_image.png"}
        seen = {k: any(w in e for e in errors) for k, w in wanted.items()}
        check(all(seen.values()) and len(errors) >= 3,
              "the console-error check misses deliberate errors: %s (reported: %s)"
              % ([k for k, v in seen.items() if not v], errors))
        print("detector: broken page -> %d errors reported, as it must" % len(errors))
        for page in pages:
            shot = os.path.splitext(page)[0] + ".png"
            errors, warnings, n_img = browser.load(page, shot)
            check(not errors, "%s: console errors in Chromium:\n  %s"
                  % (page, "\n  ".join(errors)))
            blank = blank_reason(shot)
            check(blank is None, "%s: blank screenshot %s: %s" % (page, shot, blank))
            # The answer leads (issue 37.4): on a study page the answer's heading and the
            # start of its table are on the first screen; the provenance comes last.
            kind = os.path.splitext(os.path.basename(page))[0]
            if kind in ("study", "sweep", "sensitivity"):
                geo = browser.evaluate(
                    "(() => { const a = document.getElementById('answer'); "
                    "const t = a && a.querySelector('table'); "
                    "const ids = Array.from(document.querySelectorAll('main > section'))"
                    ".map(s => s.id); "
                    "return {answer: a ? a.getBoundingClientRect().top : null, "
                    "table: t ? t.getBoundingClientRect().top : null, "
                    "height: window.innerHeight, ids: ids}; })()")
                check(geo["answer"] is not None and geo["table"] is not None,
                      "%s: no answer section with a table" % page)
                check(0 <= geo["answer"] < geo["height"] and geo["table"] < geo["height"],
                      "%s: the answer is not on the first screen (top %s, table %s, "
                      "screen %s px)" % (page, geo["answer"], geo["table"], geo["height"]))
                check(geo["ids"][0] == "answer" and geo["ids"][-1] == "provenance",
                      "%s: sections %s: not answer first, provenance last" % (page, geo["ids"]))
            print("chromium %-11s no console errors, %2d images decoded, screenshot ok%s"
                  % (os.path.basename(page), n_img,
                     "" if not warnings else " (%d warnings: %s)" % (len(warnings),
                                                                       warnings[0])))
        print("report_browser_test: passed in %.1f s" % (time.time() - start))
        return 0
    except Failure as e:
        print("report_browser_test: FAILED: %s" % e)
        return 1
    finally:
        if browser is not None:
            browser.close()
        if keep:
            shutil.rmtree(keep, ignore_errors=True)
            shutil.copytree(tmp, keep, ignore=shutil.ignore_patterns("profile"))
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
