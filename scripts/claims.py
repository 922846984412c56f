#!/usr/bin/python3
"""Measures every claim of experiments/claims.py and writes results/claims.{md,json}.

    scripts/claims.py [--quadmc build/quadmc] [--work DIR] [--fast] [--out results]
    scripts/claims.py --check-readme [FILE] [--claims results/claims.json]
    scripts/claims.py --update-readme [FILE]
    scripts/claims.py --render-only [--claims results/claims.json] [--out DIR]

1. Runs the quadmc commands the claims need into --work (default build/claims; a run whose
   file exists is reused only with --reuse), measures each claim, compares it with the
   value experiments/claims.py expects (exit 1 naming every claim off by more than its
   tolerance), and writes results/claims.md and results/claims.json. claims.md opens with
   the tally (claims per verdict), then the refuted claims' rows, then every claim (claim,
   dissertation, quadmc, value, expected ± tolerance, verdict, note) and the commands.
   --fast measures the single-simulation claims only (ctest `claims_fast`) and writes
   nothing unless --out is given; --fast --compare JSON checks the measured values against
   the committed JSON too.
2. --check-readme: the pages are README.md and every docs/**/*.md (sorted), or only FILE
   when given. The text just before every `<!--claim:ID-->` marker in a page must be the
   measured value as claims.json displays it, and every generated table
   (`<!-- claims-table:NAME -->` ... `<!-- /claims-table -->`) must equal the table rendered
   from claims.json, and so must every printout block (`<!-- claims-output:NAME -->`: the
   lines OUTPUTS selects from a quadmc printout) (exit 1 listing each difference as "FILE
   line N: ...", FILE relative to the repository). A marker written as code (in a `code
   span` or a fenced block) is documentation, not a marker. --update-readme rewrites the
   tables and printouts of every page that needs it (markers are fixed by hand: the
   message gives the measured value).
3. --render-only: rewrites claims.md from the claims.json of --claims (into --out, default
   that file's directory) without running anything, with the function a full run writes
   it with; refused (exit 1) when the JSON's claims no longer are those experiments/
   claims.py declares (then rerun the claims).

Run with Debian's /usr/bin/python3 (numpy, h5py).
"""

import argparse
import glob
import importlib.util
import json
import math
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)

try:
    import numpy as np  # noqa: F401  (experiments/claims.py needs it)
    import quadmc_plot as qp
except ImportError as e:  # pragma: no cover
    sys.exit("claims.py: %s; run with /usr/bin/python3 (apt-get install python3-numpy "
             "python3-h5py python3-matplotlib)" % e)

MARKER = re.compile(r"<!--claim:([A-Za-z0-9_.+-]+)-->")
TABLE = re.compile(r"(<!-- claims-table:([a-z_0-9]+) -->\n)(.*?)(<!-- /claims-table -->)",
                   re.S)
OUTPUT = re.compile(r"(<!-- claims-output:([a-z_0-9]+) -->\n)(.*?)(<!-- /claims-output -->)",
                    re.S)
CELL = re.compile(r"\{([A-Za-z0-9_.+-]+)\}")
ALL_PAGES = object()   # --check-readme/--update-readme without FILE: README.md and docs/**/*.md


def load_claims(path=os.path.join(ROOT, "experiments", "claims.py")):
    spec = importlib.util.spec_from_file_location("quadmc_claims", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    ids = [c.id for c in mod.CLAIMS]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        sys.exit("claims.py: duplicate claim ids: %s" % ", ".join(dup))
    for c in mod.CLAIMS:
        missing = [r for r in c.runs if r not in mod.RUNS]
        if missing:
            sys.exit("claims.py: claim %s needs unknown run(s) %s" % (c.id, ", ".join(missing)))
    return mod


class Context:
    """What a claim's measure() reads: the run files of the work directory."""

    def __init__(self, work):
        self.work = work
        self.cache = {}

    def path(self, run):
        return os.path.join(self.work, run + ".h5")

    def _load(self, run, loader):
        if run not in self.cache:
            self.cache[run] = loader(self.path(run))
        return self.cache[run]

    def trace(self, run):
        return self._load(run, qp.Trace.load)

    def study(self, run):
        return self._load(run, qp.Study.load)

    def margin(self, run):
        return self._load(run, qp.Margin.load)


def run_all(mod, names, quadmc, work, jobs, reuse):
    os.makedirs(work, exist_ok=True)

    def one(name):
        out = os.path.join(work, name + ".h5")
        printout = os.path.join(work, name + ".out")
        stamp = os.path.join(work, name + ".cmd")
        cmd = mod.RUNS[name].command(quadmc, out)
        text = " ".join(cmd[1:])   # the run's definition, without the binary's path
        if reuse and os.path.exists(out) and os.path.exists(printout) and \
                os.path.exists(stamp) and open(stamp).read() == text:
            return name, 0, "", True
        for f in (out, printout, stamp):   # never reuse a half-written or other run
            if os.path.exists(f):
                os.remove(f)
        p = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
        if p.returncode == 0:
            with open(printout, "w") as f:   # the run's printout (README output blocks)
                f.write(p.stdout)
            with open(stamp, "w") as f:
                f.write(text)
        return name, p.returncode, "%s\n%s%s" % (" ".join(cmd), p.stdout, p.stderr), False

    failed = []
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        for name, rc, out, reused in pool.map(one, names):
            if rc != 0:
                failed.append(name)
                print("claims.py: run %s FAILED (exit %d):\n%s" % (name, rc, out), file=sys.stderr)
            else:
                print("  %-16s %s" % (name, "reused" if reused else "done"), flush=True)
    if failed:
        sys.exit("claims.py: %d run(s) failed: %s" % (len(failed), ", ".join(failed)))


def printouts(mod, names, quadmc, work):
    """{name: text} of every README output block whose runs are all in `names`."""
    out = {}
    for name, o in mod.OUTPUTS.items():
        if not all(r in names for r in o.runs):
            continue
        if o.args is None:
            with open(os.path.join(work, o.runs[0] + ".out")) as f:
                text = f.read()
        else:
            cmd = [quadmc] + [a.replace("{work}", work) for a in o.args]
            p = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
            if p.returncode != 0:
                sys.exit("claims.py: output %s: %s failed (%d): %s"
                         % (name, " ".join(cmd), p.returncode, p.stderr))
            text = p.stdout
        lines = [l.rstrip() for l in text.splitlines()]
        out[name] = "\n".join(o.keep(lines)) + "\n"
    return out


def command_text(mod, c):
    return "; ".join(" ".join(["quadmc"] + mod.RUNS[r].command("quadmc", r + ".h5")[1:])
                     for r in c.runs)


def measure(mod, claims, ctx):
    """[(claim, record)], record as written to claims.json."""
    out = []
    for c in claims:
        value = c.measure(ctx)
        if isinstance(value, tuple):
            value, display = float(value[0]), value[1]
        else:
            value = float(value)
            display = c.display(value)
        if math.isnan(value) and math.isnan(float(c.expected)):
            ok = True
        else:
            ok = abs(value - float(c.expected)) <= float(c.tol)
        verdict = c.judge(value, ctx)
        out.append((c, {
            "id": c.id, "section": c.section, "figures": c.figures,
            "dissertation": c.dissertation, "dissertation_value": c.dissertation_value,
            "quantity": c.quantity, "command": command_text(mod, c),
            "runs": c.runs, "group": sorted({mod.RUNS[r].group for r in c.runs}),
            "measured": None if math.isnan(value) else value, "display": display,
            "unit": c.unit, "expected": None if math.isnan(float(c.expected)) else c.expected,
            "tolerance": c.tol, "within_tolerance": ok, "verdict": verdict, "note": c.note}))
    return out


VERDICTS = ("reproduced", "refuted", "not comparable")   # the tally's order


def number(v):
    """A declared number as the tables write it: %g with a short exponent (2e-5, 1e6)."""
    m = re.fullmatch(r"(-?[0-9.]+)e([+-])0*([0-9]+)", "%g" % v)
    if not m:
        return "%g" % v
    return "%se%s%s" % (m.group(1), "-" if m.group(2) == "-" else "", m.group(3))


def expected_text(r):
    """The "expected ± tolerance" cell: what experiments/claims.py declares the claim
    measures (n/a: no value, e.g. no margin in the range) and the absolute tolerance the
    measurement must hold to (—: the claim declares none)."""
    if r.get("expected") is None:
        return "n/a"
    e = number(r["expected"]) + (" " + r["unit"] if r.get("unit") else "")
    if r.get("tolerance") is None:
        return e + " ± —"
    return "%s ± %s" % (e, number(r["tolerance"]))


def md_rows(records):
    """The table of `records` (header included)."""
    lines = ["| claim | dissertation (section) | quadmc measures | value | expected ± tolerance "
             "| verdict | note |",
             "|---|---|---|---|---|---|---|"]
    for r in records:
        d = r["dissertation"].replace("|", "\\|")
        if r["dissertation_value"] is not None:
            d += " [%g]" % r["dissertation_value"]
        lines.append("| `%s` | %s (%s) | %s | %s | %s | %s | %s |" % (
            r["id"], d, r["section"], r["quantity"].replace("|", "\\|"), r["display"],
            expected_text(r), r["verdict"], r["note"].replace("|", "\\|")))
    return lines


def write_md(records, path, fast):
    """results/claims.md from the records of claims.json (a full run and --render-only)."""
    counts = {}
    for r in records:
        counts[r["verdict"]] = counts.get(r["verdict"], 0) + 1
    order = list(VERDICTS) + sorted(v for v in counts if v not in VERDICTS)
    refuted = [r for r in records if r["verdict"] == "refuted"]
    lines = [
        "# Claims: the dissertation against quadmc",
        "",
        "Generated by `scripts/claims.py` from `experiments/claims.py`%s; do not edit. Each row"
        % (" (single-simulation claims only)" if fast else ""),
        "is one number the documentation (README.md, docs/) states: what the dissertation says",
        "(and where; its value in brackets), what quadmc measures, the value this repository",
        "expects to measure with the absolute tolerance the measurement must hold to (expected",
        "± tolerance), and the verdict: *reproduced* (the measurement satisfies the statement),",
        "*refuted* (it does not), *not comparable* (the dissertation states nothing to compare",
        "with: a quadmc finding). The tally comes first, then the refuted claims, then every",
        "claim; the runs are listed at the end.",
        "",
        "## Tally",
        "",
        "| verdict | claims |",
        "|---|---|",
    ]
    lines += ["| %s | %d |" % (v, counts.get(v, 0)) for v in order]
    lines += ["| all | %d |" % len(records),
              "", "## Refuted", ""]
    lines += md_rows(refuted) if refuted else ["No claim is refuted."]
    lines += ["", "## All claims", ""] + md_rows(records)
    lines += ["", "## Commands", ""]
    seen = set()
    for r in records:
        if r["command"] not in seen:
            seen.add(r["command"])
            lines.append("- `%s`: %s" % (", ".join(r["runs"]), r["command"]))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def render_table(rows, by_id, name):
    out = []
    for row in rows:
        def sub(m):
            rec = by_id.get(m.group(1))
            if rec is None:
                raise KeyError("claims-table %s: no claim %s in claims.json" % (name, m.group(1)))
            return rec["display"]
        out.append(CELL.sub(sub, row))
    return "\n".join(out) + "\n"


FENCE = re.compile(r" {0,3}(`{3,}|~{3,})")


def code_mask(text):
    """text with every fenced code block and code span blanked (same length and lines): a
    marker a page shows as code (`VALUE<!--claim:ID-->`) documents the syntax, it is none."""
    out = list(text)

    def blank(a, b):
        for i in range(a, b):
            if out[i] != "\n":
                out[i] = " "

    prose, fence, pos = [], None, 0   # prose: (start, end) of the text outside fences
    start = 0
    for line in text.splitlines(keepends=True):
        m = FENCE.match(line)
        if fence is None and m:
            prose.append((start, pos))
            fence, fstart = m.group(1), pos
        elif fence is not None and m and m.group(1)[0] == fence[0] and \
                len(m.group(1)) >= len(fence) and not line[m.end():].strip():
            blank(fstart, pos + len(line))
            fence, start = None, pos + len(line)
        pos += len(line)
    if fence is not None:             # an unclosed fence runs to the end of the page
        blank(fstart, pos)
    else:
        prose.append((start, pos))
    for a, b in prose:                # code spans: a run of n backticks to the next run of
        for para in re.finditer(r"(?:.+\n?)+", text[a:b]):   # n, within a paragraph
            p0, seg = a + para.start(), para.group(0)
            runs = [r for r in re.finditer(r"`+", seg)
                    if r.start() == 0 or seg[r.start() - 1] != "\\"]
            i = 0
            while i < len(runs):
                n = len(runs[i].group(0))
                j = next((k for k in range(i + 1, len(runs)) if len(runs[k].group(0)) == n),
                         None)
                if j is None:
                    i += 1
                    continue
                blank(p0 + runs[i].start(), p0 + runs[j].end())
                i = j + 1
    return "".join(out)


def pages(explicit):
    """[(path, label)] of the pages to check: `explicit` alone, or README.md and every
    docs/**/*.md (sorted by path); label: the path relative to the repository."""
    def label(path):
        rel = os.path.relpath(os.path.abspath(path), ROOT)
        return path if rel.startswith("..") else rel.replace(os.sep, "/")
    if explicit is not None:
        return [(explicit, label(explicit))]
    found = [os.path.join(ROOT, "README.md")] if os.path.exists(
        os.path.join(ROOT, "README.md")) else []
    found += sorted(glob.glob(os.path.join(ROOT, "docs", "**", "*.md"), recursive=True),
                    key=label)
    return [(f, label(f)) for f in found]


def check_page(path, label, records, outputs, mod, update):
    """Differences between one page and the claims, as "LABEL line N: ..." messages, and
    the ids of the claims it quotes (markers and generated tables); rewrites the page's
    tables and printouts with update."""
    by_id = {r["id"]: r for r in records}
    with open(path) as f:
        text = f.read()
    masked = code_mask(text)
    problems = []

    def where(pos):
        return "%s line %d" % (label, text.count("\n", 0, pos) + 1)

    quoted = set()
    for m in MARKER.finditer(masked):
        rec = by_id.get(m.group(1))
        if rec is None:
            problems.append("%s: marker claim:%s names no claim in claims.json"
                            % (where(m.start()), m.group(1)))
            continue
        quoted.add(rec["id"])
        # the quoted number is the display exactly, not the tail of a longer number or
        # expression (-0.183, 1,200, 1e3, 10^3, 2×5e-10): the display carries the sign
        quoted_ok = re.search(r"(?<![\w.,^×+\-−])" + re.escape(rec["display"]) + r"$",
                              text[max(0, m.start() - len(rec["display"]) - 1):m.start()])
        if not quoted_ok:
            got = re.search(r"(\S*)$", text[max(0, m.start() - 40):m.start()]).group(1)
            problems.append("%s quotes %r for claim %s; measured: %r (%s)"
                            % (where(m.start()), got, rec["id"], rec["display"],
                               rec["quantity"]))

    edits = []   # (start, end, replacement) of the bodies of the generated blocks

    def table(m):
        name = m.group(2)
        if name not in mod.TABLES:
            problems.append("%s: claims-table:%s: no such table in experiments/claims.py"
                            % (where(m.start()), name))
            return None
        quoted.update(set(CELL.findall("\n".join(mod.TABLES[name]))) & set(by_id))
        try:
            want = render_table(mod.TABLES[name], by_id, name)
        except KeyError as e:
            problems.append("%s: %s" % (where(m.start()), e.args[0]))
            return None
        if text[m.start(3):m.end(3)] != want:
            problems.append("%s: claims-table:%s differs from the measured table"
                            % (where(m.start()), name))
        return want

    def output(m):
        name = m.group(2)
        if name not in outputs:
            problems.append("%s: claims-output:%s: no such printout in claims.json"
                            % (where(m.start()), name))
            return None
        want = "```\n" + outputs[name] + "```\n"
        if text[m.start(3):m.end(3)] != want:
            problems.append("%s: claims-output:%s differs from the printout in claims.json"
                            % (where(m.start()), name))
        return want

    # the blocks are found outside code (masked) and their bodies read from the page
    # (a printout's body is itself a fenced block)
    for regex, fix in ((TABLE, table), (OUTPUT, output)):
        for m in regex.finditer(masked):
            want = fix(m)
            if want is not None:
                edits.append((m.start(3), m.end(3), want))
    text2, last = [], 0
    for a, b, want in sorted(edits):
        if a < last:
            problems.append("%s: generated blocks overlap" % where(a))
            continue
        text2 += [text[last:a], want]
        last = b
    text2 = "".join(text2) + text[last:]
    changed = update and text2 != text
    if changed:
        with open(path, "w") as f:
            f.write(text2)
    return problems, quoted, changed


def check_pages(files, records, outputs, mod, update):
    """check_page over every (path, label) of files: (problems, quoted ids, rewritten)."""
    problems, quoted, rewritten = [], set(), []
    for path, label in files:
        p, q, changed = check_page(path, label, records, outputs, mod, update)
        problems += p
        quoted |= q
        if changed:
            rewritten.append(label)
    return problems, quoted, rewritten


def render_only(mod, claims_path, out):
    """claims.md rewritten from claims.json (no runs): 0, or 1 when the JSON is stale."""
    with open(claims_path) as f:
        data = json.load(f)
    records = data["claims"]
    declared = {c.id: c for c in mod.CLAIMS}
    stale = []
    ids = [r["id"] for r in records]
    if data.get("fast_only"):
        want = [c.id for c in mod.CLAIMS if all(mod.RUNS[r].group == "fast" for r in c.runs)]
    else:
        want = [c.id for c in mod.CLAIMS]
    if not set(ids) <= set(want) or (not data.get("fast_only") and ids != want):
        stale.append("its claims are not those of experiments/claims.py (missing: %s; "
                     "unknown: %s)" % (", ".join(i for i in want if i not in ids) or "none",
                                       ", ".join(i for i in ids if i not in want) or "none"))
    for r in records:
        c = declared.get(r["id"])
        if c is None:
            continue
        now = {"section": c.section, "dissertation": c.dissertation,
               "dissertation_value": c.dissertation_value, "quantity": c.quantity,
               "command": command_text(mod, c), "runs": c.runs, "unit": c.unit,
               "expected": None if math.isnan(float(c.expected)) else c.expected,
               "tolerance": c.tol, "note": c.note}
        diff = [k for k, v in now.items() if r.get(k) != v]
        if diff:
            stale.append("claim %s: %s changed in experiments/claims.py" % (r["id"],
                                                                          ", ".join(diff)))
    if stale:
        for s in stale:
            print("claims.py: %s is stale: %s" % (claims_path, s), file=sys.stderr)
        print("claims.py: claims.md not rewritten (rerun scripts/claims.py to measure "
              "the claims)", file=sys.stderr)
        return 1
    os.makedirs(out, exist_ok=True)
    write_md(records, os.path.join(out, "claims.md"), bool(data.get("fast_only")))
    counts = {}
    for r in records:
        counts[r["verdict"]] = counts.get(r["verdict"], 0) + 1
    print("claims.py: wrote %s from %s (%d claims: %s)"
          % (os.path.join(out, "claims.md"), claims_path, len(records),
             ", ".join("%s %d" % (v, counts[v]) for v in sorted(counts))))
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quadmc", default=os.path.join(ROOT, "build", "quadmc"))
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "claims"))
    ap.add_argument("--out", help="directory for claims.md and claims.json (default: results, "
                                  "none with --fast)")
    ap.add_argument("--fast", action="store_true", help="single-simulation claims only")
    ap.add_argument("--only", help="comma-separated claim ids")
    ap.add_argument("--reuse", action="store_true", help="reuse run files in --work")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--compare", help="claims.json whose measured values must match")
    ap.add_argument("--check-readme", nargs="?", const=ALL_PAGES, metavar="FILE",
                    help="check FILE, or README.md and docs/**/*.md, against --claims")
    ap.add_argument("--update-readme", nargs="?", const=ALL_PAGES, metavar="FILE",
                    help="rewrite the generated blocks of FILE, or of README.md and "
                         "docs/**/*.md")
    ap.add_argument("--claims", default=os.path.join(ROOT, "results", "claims.json"))
    ap.add_argument("--render-only", action="store_true",
                    help="rewrite claims.md from --claims (into --out, default its "
                         "directory) without running anything")
    a = ap.parse_args(argv)
    mod = load_claims()

    if a.render_only:
        return render_only(mod, a.claims, a.out or os.path.dirname(os.path.abspath(a.claims)))

    readme = a.update_readme or a.check_readme
    if readme:
        with open(a.claims) as f:
            data = json.load(f)
        if data.get("fast_only") or "outputs" not in data:
            sys.exit("claims.py: %s holds a subset of the claims (--fast or --only); the "
                     "README is checked against the complete table" % a.claims)
        files = pages(None if readme is ALL_PAGES else readme)
        if not files:
            sys.exit("claims.py: no README.md and no docs/**/*.md under %s" % ROOT)
        what = "README.md and docs" if readme is ALL_PAGES else files[0][1]
        records, outputs = data["claims"], data.get("outputs", {})
        problems, quoted, rewritten = check_pages(files, records, outputs, mod,
                                                  update=bool(a.update_readme))
        for p in problems:
            print("claims.py: " + p, file=sys.stderr)
        if a.update_readme:
            for label in rewritten:
                print("claims.py: rewrote %s" % label)
            problems, quoted, _ = check_pages(files, records, outputs, mod, update=False)
            for p in problems:
                print("claims.py: still: " + p, file=sys.stderr)
            print("claims.py: %s updated (%d file(s) scanned, %d rewritten; %d claims quoted); "
                  "%d difference(s) left (markers are fixed by hand)"
                  % (what, len(files), len(rewritten), len(quoted), len(problems)))
            return 1 if problems else 0
        print("claims.py: %s %s %d of %d claims; %d difference(s)"
              % (what, "quote" if readme is ALL_PAGES else "quotes", len(quoted),
                 len(records), len(problems)))
        return 1 if problems else 0

    claims = mod.CLAIMS
    if a.only:
        want = set(s.strip() for s in a.only.split(","))
        claims = [c for c in claims if c.id in want]
    if a.fast:
        claims = [c for c in claims if all(mod.RUNS[r].group == "fast" for r in c.runs)]
    if not os.access(a.quadmc, os.X_OK):
        sys.exit("claims.py: no quadmc binary at %s (--quadmc PATH)" % a.quadmc)
    names = []
    for c in claims:
        names += [r for r in c.runs if r not in names]
    if not a.only:   # and the runs of the README's printouts
        for o in mod.OUTPUTS.values():
            if not a.fast or all(mod.RUNS[r].group == "fast" for r in o.runs):
                names += [r for r in o.runs if r not in names]
    print("claims.py: %d claims, %d runs -> %s" % (len(claims), len(names), a.work), flush=True)
    run_all(mod, names, a.quadmc, a.work, a.jobs, a.reuse)
    outputs_bad = []
    outputs = printouts(mod, names, a.quadmc, a.work)
    if a.compare:
        with open(a.compare) as f:
            old_out = json.load(f).get("outputs", {})
        for name, text in outputs.items():
            if old_out.get(name) != text:
                print("claims.py: the printout %s differs from %s" % (name, a.compare),
                      file=sys.stderr)
                outputs_bad.append(name)
    pairs = measure(mod, claims, Context(a.work))
    records = [r for _, r in pairs]
    bad = [r for r in records if not r["within_tolerance"]]
    for r in bad:
        print("claims.py: claim %s measures %s (%r), expected %r ± %r"
              % (r["id"], r["display"], r["measured"], r["expected"], r["tolerance"]),
              file=sys.stderr)
    if a.compare:
        with open(a.compare) as f:
            old = {r["id"]: r for r in json.load(f)["claims"]}
        for r in records:
            o = old.get(r["id"])
            if o is None:
                bad.append(r)
                print("claims.py: claim %s is not in %s" % (r["id"], a.compare), file=sys.stderr)
            elif o["display"] != r["display"] or \
                    (o["measured"] is None) != (r["measured"] is None) or (
                    r["measured"] is not None and
                    abs(o["measured"] - r["measured"]) > r["tolerance"]):
                bad.append(r)
                print("claims.py: claim %s measures %s, %s says %s (tolerance %g)"
                      % (r["id"], r["display"], a.compare, o["display"], r["tolerance"]),
                      file=sys.stderr)
    # results/ holds the complete table only: a subset is written where --out says
    out = a.out or (None if a.fast or a.only else os.path.join(ROOT, "results"))
    if out:
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, "claims.json"), "w") as f:
            json.dump({"generated_by": "scripts/claims.py", "fast_only": bool(a.fast),
                       "claims": records, "outputs": outputs},
                      f, indent=1, ensure_ascii=False)
            f.write("\n")
        write_md(records, os.path.join(out, "claims.md"), a.fast)
        print("claims.py: wrote %s/claims.md and claims.json" % out)
    counts = {}
    for r in records:
        counts[r["verdict"]] = counts.get(r["verdict"], 0) + 1
    print("claims.py: %d claims measured (%s); %d off their expected value"
          % (len(records), ", ".join("%s %d" % kv for kv in sorted(counts.items())), len(bad)))
    return 1 if bad or outputs_bad else 0


if __name__ == "__main__":
    sys.exit(main())
