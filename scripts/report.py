#!/usr/bin/env python3
"""One self-contained HTML page for a quadmc result file: a `quadmc run` study (plain or
sweep, with or without the /sensitivity group of `quadmc sensitivity`) or a `quadmc
margin` file.

    report.py FILE.h5 [OUT.html]          # default OUT: FILE with the suffix .html
    report.py FILE.h5 --quadmc build/quadmc --metric pos_rms --metric effort_l2

The page holds, in this order (the answer first, the provenance last):

  answer        study: per metric the best variant by the headline shift (a failed run
                ranked worst) against the reference and whether its 95 % interval
                excludes 0; one table of failure rate, paired failure-rate difference
                and every metric's headline shift per variant
  settings      every setting of the stored config that differs from quadmc's defaults
                (`quadmc list`), any section, and the [sample]/[sweep]/[criteria] entries
  tables        study: runs and failures per variant (and sweep point), the paired
                failure-rate difference to the reference, per metric the median / p95 /
                mean and the paired comparison to the reference (headline Hodges-Lehmann
                shift with failures ranked worst, survivors-only median difference, win
                rates, p values; from `quadmc summarize --csv`), the study's criteria, the
                Sobol indices of a sensitivity study and the full `quadmc summarize` text;
                margin (first: its answer): margin, bracket and failure rates at the
                bracket ends per variant, and every evaluation
  figures       every figure scripts/plot_study.py draws for the file, embedded as PNG
                data: URIs
  config        the resolved INI stored in the file (also as a download link) and the
                sampled parameters
  reproduce     the commands that rebuild the file from the recorded commit and config,
                and the ones that turn it into tables, figures and this page
  provenance    the file's root attributes (quadmc version, git commit, creation time,
                command line, seed, sampler, N, plant, variants, timings, ...), the
                file's size and SHA-256

No external resources, no scripts: the page renders offline in any browser.
Exit status: 0 written, 1 numpy/h5py/matplotlib missing (the apt-get hint is printed),
2 bad command line or FILE is not a quadmc study or margin file, 3 OUT not writable.
Run with /usr/bin/python3 (Debian's numpy, h5py, matplotlib); helpers in quadmc_plot.py,
figures from plot_study.py.
"""

import argparse
import base64
import contextlib
import csv
import datetime
import hashlib
import html
import io
import os
import re
import shlex
import struct
import subprocess
import sys
import tempfile
import time
import urllib.parse

SCRIPTS = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(SCRIPTS)
sys.path.insert(0, SCRIPTS)
import quadmc_plot as qp  # noqa: E402

PROG = "report.py"
DEFAULT_QUADMC = os.path.join(ROOT, "build", "quadmc")
SUMMARIZE_TRIES = 5            # the binary may be replaced by a rebuild for a moment
SUMMARIZE_WAIT_S = 1.0

# Root attributes shown first in the provenance table (label, unit); the rest follow
# alphabetically. `config` has a section of its own.
PROVENANCE = (
    ("study_name", "study name", ""),
    ("quadmc_version", "quadmc version", ""),
    ("git_commit", "git commit", ""),
    ("created_utc", "created (UTC)", ""),
    ("command_line", "command line", ""),
    ("seed", "master seed", ""),
    ("sampler", "sampler", ""),
    ("n_samples", "samples N", ""),
    ("n_points", "sweep points P", ""),
    ("plant", "plant", ""),
    ("variants", "variants", ""),
    ("reference", "reference variant", ""),
    ("parameter", "margin parameter", ""),
    ("range_lo", "range low", ""),
    ("range_hi", "range high", ""),
    ("criterion", "criterion", ""),
    ("tol", "bracket tolerance", ""),
    ("max_evaluations", "max. evaluations", ""),
    ("stopped_early", "stopped early", ""),
    ("complete", "complete", ""),
    ("simulations", "simulations", ""),
    ("sim_steps", "closed-loop steps", ""),
    ("simulated_s", "simulated time", "s"),
    ("wall_time_s", "wall time", "s"),
    ("cpu_time_s", "CPU time", "s"),
    ("design_sha1", "design file SHA-1", ""),
)

# What each plot_study.py figure shows (by file stem; prefixes for the families).
FIGURE_NOTES = {
    "box_pos_rms": "pos_rms per variant over the successful samples (box plot)",
    "box_pos_tail_max": "pos_tail_max per variant over the successful samples (box plot)",
    "ecdf_pos_rms": "empirical CDF of pos_rms per variant, failed runs counted at +inf",
    "ecdf_pos_tail_max": "empirical CDF of pos_tail_max per variant, failed runs counted "
                         "at +inf",
    "failure_rates": "failure rate per variant with its Wilson 95 % interval and the "
                     "status breakdown",
    "gain_estimates": "final adaptive gain estimates of the adaptive laws",
    "effort_vs_error": "control effort effort_l2 against pos_rms, per variant",
    "rank_correlation": "Spearman rank correlation of the sampled parameters with the "
                        "metrics",
    "sweep_failure_rate": "failure rate with its Wilson 95 % interval at every sweep point",
    "margin": "margin per variant with its bisection bracket and the failure rates at the "
              "bracket ends",
    "margin_evaluations": "criterion statistic of every evaluation against the threshold",
}
FIGURE_PREFIX_NOTES = (
    ("sweep_", "median over the successful samples with the p05-p95 band against the "
               "swept parameter, one line per variant: "),
    ("sensitivity_", "Sobol first-order (S1) and total (ST) indices per parameter with "
                     "95 % intervals (replicates or bootstrap, as the title says): "),
)

CSS = """
:root { --fg: #1b1f24; --muted: #5b6470; --line: #d5dae1; --head: #eef1f5; --accent: #1f5fa8;
        --ok: #1d7a38; --bad: #b42318; --warn: #9a6700; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif;
       color: var(--fg); background: #fff; }
header { padding: 20px 32px 14px; border-bottom: 3px solid var(--accent); background: #f7f9fc; }
header h1 { margin: 0 0 4px; font-size: 24px; }
header p { margin: 2px 0; color: var(--muted); }
nav { padding: 8px 32px; border-bottom: 1px solid var(--line); font-size: 14px; }
nav a { margin-right: 16px; color: var(--accent); text-decoration: none; }
main { padding: 4px 32px 32px; max-width: 1500px; }
section { margin-top: 22px; }
h2 { font-size: 20px; border-bottom: 1px solid var(--line); padding-bottom: 3px; }
h3 { font-size: 16px; margin: 18px 0 6px; }
p.note, li.note { color: var(--muted); font-size: 13px; }
.scroll { overflow-x: auto; max-width: 100%; }
table { border-collapse: collapse; margin: 6px 0 12px; font-size: 13px; }
th, td { border: 1px solid var(--line); padding: 3px 8px; vertical-align: top; }
th { background: var(--head); text-align: left; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.key { font-weight: 600; white-space: nowrap; }
td.ref { color: var(--muted); font-style: italic; }
td.pass, .verdict-reproduced { color: var(--ok); font-weight: 600; }
td.fail, .verdict-refuted { color: var(--bad); font-weight: 600; }
.verdict-not-comparable { color: var(--warn); font-weight: 600; }
pre { background: #f5f7fa; border: 1px solid var(--line); padding: 8px 10px; overflow-x: auto;
      font: 12.5px/1.4 ui-monospace, "DejaVu Sans Mono", Menlo, Consolas, monospace; }
code { font: 13px ui-monospace, "DejaVu Sans Mono", Menlo, Consolas, monospace; }
figure { margin: 14px 0 24px; }
figure img { max-width: 100%; height: auto; border: 1px solid var(--line); }
figcaption { font-size: 13px; color: var(--muted); margin-top: 4px; max-width: 1100px; }
details { margin: 8px 0; }
summary { cursor: pointer; color: var(--accent); }
footer { padding: 12px 32px; color: var(--muted); font-size: 12px;
         border-top: 1px solid var(--line); }
"""


class ReportError(Exception):
    """A problem with the input file or the command line (exit 2)."""


# --------------------------------------------------------------------------- HTML helpers

def esc(x):
    """HTML-escaped str(x)."""
    return html.escape(str(x), quote=True)


def fmt(x, digits=4):
    """A number for a table cell: '0.0267', '1.2e-05', '12'; 'n/a' for NaN/None."""
    if x is None:
        return "n/a"
    if isinstance(x, (bool,)):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    try:
        v = float(x)
    except (TypeError, ValueError):
        return str(x)
    if v != v:
        return "n/a"
    if v in (float("inf"), float("-inf")):
        return "inf" if v > 0 else "-inf"
    if v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return "%.*g" % (digits, v)


def fmt_ci(value, lo, hi, digits=4):
    """'0.04 [0.02, 0.077]' (the interval left out where it is NaN)."""
    s = fmt(value, digits)
    if s == "n/a":
        return s
    if fmt(lo) == "n/a" and fmt(hi) == "n/a":
        return s
    return "%s [%s, %s]" % (s, fmt(lo, digits), fmt(hi, digits))


def cell(value, cls=None, colspan=None, raw=False):
    """One <td>; numbers (or cls='num') right-aligned."""
    attrs = ""
    if cls is None and isinstance(value, (int, float)) and not isinstance(value, bool):
        cls = "num"
    if cls:
        attrs += ' class="%s"' % cls
    if colspan:
        attrs += ' colspan="%d"' % colspan
    text = value if raw else esc(fmt(value) if isinstance(value, (int, float)) else value)
    return "<td%s>%s</td>" % (attrs, text)


def table(header, rows, caption=None):
    """A table in a horizontally scrolling box; rows are lists of ready <td> strings."""
    out = ['<div class="scroll"><table>']
    if caption:
        out.append("<caption>%s</caption>" % esc(caption))
    out.append("<thead><tr>%s</tr></thead><tbody>" % "".join("<th>%s</th>" % esc(h)
                                                               for h in header))
    for r in rows:
        out.append("<tr>%s</tr>" % "".join(r))
    out.append("</tbody></table></div>")
    return "\n".join(out)


def pre(text):
    return "<pre>%s</pre>" % esc(text)


def note(text):
    """A muted paragraph; `x` becomes <code>x</code>."""
    return '<p class="note">%s</p>' % re.sub(r"`([^`]+)`", r"<code>\1</code>", esc(text))


def page(title, subtitle_lines, sections, generator):
    """The complete HTML document: sections are (anchor, heading, html)."""
    nav = " ".join('<a href="#%s">%s</a>' % (esc(a), esc(h)) for a, h, _ in sections)
    body = "\n".join('<section id="%s">\n<h2>%s</h2>\n%s\n</section>' % (esc(a), esc(h), s)
                     for a, h, s in sections)
    sub = "\n".join("<p>%s</p>" % esc(line) for line in subtitle_lines)
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")
    return """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>%s</title>
<link rel="icon" href="data:,">
<style>%s</style>
</head>
<body>
<header>
<h1>%s</h1>
%s
</header>
<nav>%s</nav>
<main>
%s
</main>
<footer>Written by %s on %s.</footer>
</body>
</html>
""" % (esc(title), CSS, esc(title), sub, nav, body, esc(generator), esc(stamp))


def png_size(data):
    """(width, height) from a PNG's IHDR chunk, or None."""
    if len(data) >= 24 and data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR":
        return struct.unpack(">II", data[16:24])
    return None


def write_atomic(path, text, prog=PROG):
    """Writes text to path by quadmc_plot.write_output (a fresh temporary renamed when
    complete; never through a link, onto a device or over an input): exit 3 on an error,
    2 when path is an input."""
    try:
        qp.write_output(path, lambda f: f.write(text), binary=False)
    except OSError as e:
        print("%s: cannot write %s: %s" % (prog, path, e.strerror or e), file=sys.stderr)
        sys.exit(getattr(e, "exit_code", 3))


# --------------------------------------------------------------------------- reading

def file_digest(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def load(path):
    """('study', Study) or ('margin', Margin); ReportError naming the file otherwise."""
    if not os.path.exists(path):
        raise ReportError("%s: no such file" % path)
    if not os.path.isfile(path):
        raise ReportError("%s: not a regular file" % path)
    kind = qp.file_kind(path)
    if kind is None:
        try:
            qp.h5py.File(path, "r").close()
        except Exception:
            raise ReportError("%s: not an HDF5 file (a quadmc study or margin file is "
                              "expected)" % path) from None
        raise ReportError("%s: not a quadmc study or margin file (no /variants or /margin "
                          "group)" % path)
    if kind == "trace":
        raise ReportError("%s: a `quadmc simulate` trace, not a study or margin file (plot "
                          "traces with scripts/figures.py or scripts/quadmc_plot.py)" % path)
    try:
        if kind == "margin":
            return kind, qp.Margin.load(path)
        return kind, qp.Study.load(path)
    except qp.StudyError as e:
        raise ReportError(str(e)) from None
    except (KeyError, ValueError, TypeError, OSError) as e:
        raise ReportError("%s: unreadable quadmc file (%s)" % (path, e)) from None


def find_quadmc(option):
    """The quadmc binary: --quadmc, else $QUADMC, else build/quadmc of this repository."""
    return option or os.environ.get("QUADMC") or DEFAULT_QUADMC


def summarize(quadmc, path, metrics, as_csv):
    """(stdout of `quadmc summarize FILE [--metric M]... [--csv]`, None) when it exits 0
    (or 5: a criterion failed), else (None, reason). Retried while the binary is being
    rebuilt; ReportError when summarize refuses a --metric given (exit 2)."""
    cmd = [quadmc, "summarize", path]
    for m in metrics:
        cmd += ["--metric", m]
    if as_csv:
        cmd.append("--csv")
    reason = "not run"
    for attempt in range(SUMMARIZE_TRIES):
        if attempt:
            time.sleep(SUMMARIZE_WAIT_S)
        if not (os.path.isfile(quadmc) and os.access(quadmc, os.X_OK)):
            reason = "%s not found or not executable (give --quadmc or QUADMC)" % quadmc
            continue
        try:
            r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               universal_newlines=True, timeout=600)
        except OSError as e:            # e.g. ETXTBSY while the linker writes the binary
            reason = "%s: %s" % (quadmc, e)
            continue
        except subprocess.TimeoutExpired:
            return None, "%s timed out" % shlex.join(cmd)
        if r.returncode in (0, 5) and r.stdout.strip():
            return r.stdout, None
        reason = "%s exited %d: %s" % (shlex.join(cmd), r.returncode,
                                       (r.stderr.strip() or r.stdout.strip())[:500])
        if r.returncode == 2:           # invalid input: retrying does not help
            if metrics and "--metric" in r.stderr:
                raise ReportError("%s: %s" % (path, r.stderr.strip()))
            break
    return None, reason


def parse_csv(text):
    """(header, rows as dicts) of `quadmc summarize --csv`."""
    reader = csv.DictReader(io.StringIO(text))
    rows = [r for r in reader]
    return list(reader.fieldnames or []), rows


def num(row, key):
    """A float from a CSV row (NaN when missing or empty)."""
    try:
        return float(row.get(key, ""))
    except (TypeError, ValueError):
        return float("nan")


# --------------------------------------------------------------------------- sections

def provenance_section(obj, path, kind):
    attrs = dict(obj.attrs)
    rows = []
    size = os.path.getsize(path)
    rows.append([cell("file", "key"), cell(os.path.abspath(path))])
    rows.append([cell("file size", "key"), cell("%s bytes" % format(size, ","))])
    rows.append([cell("file SHA-256", "key"), cell("<code>%s</code>" % file_digest(path),
                                                   raw=True)])
    rows.append([cell("file kind", "key"), cell(describe_kind(obj, kind))])
    shown = {"config"}
    for key, label, unit in PROVENANCE:
        if key in attrs:
            v = attrs[key]
            text = fmt(v) if isinstance(v, (int, float)) else str(v)
            if unit:
                text += " " + unit
            if key == "command_line":
                rows.append([cell(label, "key"),
                             cell("<code>%s</code>" % esc(v), raw=True)])
            else:
                rows.append([cell(label, "key"), cell(text)])
            shown.add(key)
    for key in sorted(k for k in attrs if k not in shown):
        v = attrs[key]
        rows.append([cell(key, "key"), cell(fmt(v) if isinstance(v, (int, float)) else str(v))])
    out = [table(["item", "value"], rows)]
    commit = str(attrs.get("git_commit", "unknown"))
    if commit in ("", "unknown"):
        out.append(note("The file records no git commit: the source it was built from is "
                        "unknown."))
    elif commit.endswith("dirty"):
        out.append(note("The commit ends in 'dirty': the binary was built from uncommitted "
                        "changes, so the exact source cannot be recovered from git."))
    return "\n".join(out)


def describe_kind(obj, kind):
    if kind == "margin":
        return "quadmc margin file: margin of %s in [%s, %s], criterion '%s', N = %d " \
               "paired samples per evaluation, %d variants" % (
                   obj.parameter, qp.fmt_value(obj.range_lo), qp.fmt_value(obj.range_hi),
                   obj.criterion, obj.n_samples, len(obj.variants))
    what = "quadmc run study"
    if obj.is_sweep:
        what += ", %s sweep of %s over P = %d points" % (
            obj.sweep_mode or "parameter", ", ".join(obj.sweep_columns), obj.n_points)
    if has_sensitivity(obj.path):
        what += ", with the Sobol indices of quadmc sensitivity"
    return "%s: N = %d samples, plant %s, %d variants (reference %s)" % (
        what, obj.n_samples, obj.plant, len(obj.variants), obj.reference)


def has_sensitivity(path):
    with qp.h5py.File(path, "r") as f:
        return "sensitivity" in f


def point_cells(study, p):
    """The sweep columns' values of point p as <td>s (none on a plain study)."""
    if not study.is_sweep:
        return []
    return [cell(qp.fmt_value(study.sweep_point[p, k]), "num")
            for k in range(len(study.sweep_columns))]


def point_header(study):
    if not study.is_sweep:
        return []
    return ["point"] + [study.sweep_label(c) for c in study.sweep_columns]


def failures_table(study):
    """Runs, status counts and failure rate per variant (and point) from the file."""
    names = [n for n in qp.FAILURE_COLUMNS if n not in ("ok", "invalid", "not_run")]
    # The oscillating column only when a run oscillated (fail.oscillation on).
    if not any(int(sum(study.failure_table[v]["counts"].get("oscillating", [0])))
               for v in study.variants):
        names.remove("oscillating")
    any_not_run = any(int(sum(study.failure_table[v]["counts"].get("not_run", [0])))
                      for v in study.variants)
    header = ["variant"] + point_header(study) + ["runs", "ok"] + names
    if any_not_run:
        header.append("not run")
    header.append("failure rate [95% CI]")
    rows = []
    for v in study.variants:
        t = study.failure_table[v]
        for p in range(study.n_points):
            c = t["counts"]
            r = [cell(v, "key")]
            if study.is_sweep:
                r.append(cell(p, "num"))
            r += point_cells(study, p)
            r += [cell(int(t["n_run"][p])), cell(int(c.get("ok", [0] * (p + 1))[p]))]
            r += [cell(int(c.get(n, [0] * (p + 1))[p])) for n in names]
            if any_not_run:
                r.append(cell(int(c.get("not_run", [0] * (p + 1))[p])))
            r.append(cell(fmt_ci(t["rate"][p], t["ci_lo"][p], t["ci_hi"][p], 3), "num"))
            rows.append(r)
    return table(header, rows)


def csv_point_columns(header):
    """The swept-parameter columns of summarize --csv (between 'point' and 'metric')."""
    if "point" in header and "metric" in header:
        return header[header.index("point") + 1:header.index("metric")]
    return []


def csv_lead(study, row, pcols):
    r = [cell(row.get("variant", ""), "key")]
    if study.is_sweep:
        r.append(cell(row.get("point", ""), "num"))
        r += [cell(fmt(num(row, c)), "num") for c in pcols]
    return r


def per_variant_point(rows):
    """The first CSV row of each (variant, point): the per-variant fields of summarize
    --csv repeat on every metric's row."""
    seen = set()
    for row in rows:
        key = (row.get("variant"), row.get("point"))
        if key not in seen:
            seen.add(key)
            yield row


def failure_diff_table(study, header, rows):
    """Paired failure-rate difference to the reference, per variant (and point)."""
    pcols = csv_point_columns(header)
    out = []
    for row in per_variant_point(rows):
        r = csv_lead(study, row, pcols)
        if row.get("variant") == study.reference:
            r.append(cell("(reference)", "ref", colspan=2))
        else:
            r += [cell(fmt_ci(num(row, "failure_diff"), num(row, "failure_diff_ci_lo"),
                              num(row, "failure_diff_ci_hi"), 3), "num"),
                  cell(fmt(num(row, "mcnemar_p"), 2), "num")]
        out.append(r)
    head = ["variant"] + (["point"] + pcols if study.is_sweep else []) + \
        ["difference [95%% CI] (variant - %s)" % study.reference, "McNemar p"]
    return table(head, out)


def metric_tables(study, header, rows):
    """Per metric: statistics over the successful samples and the paired comparison."""
    pcols = csv_point_columns(header)
    metrics = []
    for row in rows:
        if row.get("metric") not in metrics:
            metrics.append(row.get("metric"))
    out = []
    for m in metrics:
        base = m[:-2] if m[-2:] in ("_x", "_y", "_z") else m      # gain_final_x
        unit = study.units.get(m, study.units.get(base, ""))
        title = m + (" [%s]" % unit if unit and unit != "1" else "")
        body = []
        for row in (r for r in rows if r.get("metric") == m):
            r = csv_lead(study, row, pcols)
            r += [cell(fmt(num(row, "n_ok")), "num"), cell(fmt(num(row, "median")), "num"),
                  cell(fmt(num(row, "p95")), "num"), cell(fmt(num(row, "mean")), "num")]
            if row.get("variant") == study.reference:
                r.append(cell("(reference)", "ref", colspan=7))
            else:
                r += [cell(fmt(num(row, "n_all")), "num"),
                      cell(fmt_ci(num(row, "hl_shift"), num(row, "hl_ci_lo"),
                                  num(row, "hl_ci_hi")), "num"),
                      cell(fmt(num(row, "win_rate_all"), 3), "num"),
                      cell(fmt(num(row, "worst_rank_p"), 2), "num"),
                      cell(fmt_ci(num(row, "diff_median"), num(row, "diff_ci_lo"),
                                  num(row, "diff_ci_hi")), "num"),
                      cell(fmt(num(row, "win_rate"), 3), "num"),
                      cell(fmt(num(row, "wilcoxon_p"), 2), "num")]
            body.append(r)
        head = ["variant"] + (["point"] + pcols if study.is_sweep else []) + \
            ["n ok", "median", "p95", "mean", "pairs", "shift [95% CI]", "win (all)",
             "worst-rank p", "survivors: median diff. [95% CI]", "win", "Wilcoxon p"]
        out.append("<h3>%s</h3>" % esc(title))
        d = study.definitions.get(m, study.definitions.get(base, ""))
        if d:
            out.append(note("%s: %s" % (m, d)))
        out.append(table(head, body))
    out.append(note(
        "median, p95, mean: over the samples that ended ok. shift: Hodges-Lehmann shift of "
        "variant - %s over all valid pairs, a failed run ranked worse than any success, with "
        "its 95 %% interval; win (all): share of those pairs the variant wins; worst-rank p: "
        "its test. survivors: the median difference over the pairs where both ended ok "
        "(bootstrap 95 %% CI), its win rate and Wilcoxon signed-rank p." % study.reference))
    return "\n".join(out)


def summary_fallback_tables(study):
    """Statistics from /variants/<v>/summary when `quadmc summarize` is unavailable."""
    out = []
    metrics = []
    for v in study.variants:
        s = study.summary.get(v)
        if s is None or s.dtype.names is None or "metric" not in s.dtype.names:
            continue
        for x in s["metric"]:
            name = x.decode() if isinstance(x, bytes) else str(x)
            if name not in metrics:
                metrics.append(name)
    for m in [x for x in ("pos_rms", "pos_tail_max") if x in metrics]:
        body = []
        for v in study.variants:
            for row in study.summary_rows(v, m):
                p = int(row["point"]) if "point" in row.dtype.names else 0
                r = [cell(v, "key")]
                if study.is_sweep:
                    r.append(cell(p, "num"))
                r += point_cells(study, p)
                r += [cell(int(row["n_ok"])), cell(float(row["p50"])),
                      cell(float(row["p95"])), cell(float(row["mean"]))]
                body.append(r)
        out.append("<h3>%s</h3>" % esc(study.label(m)))
        out.append(table(["variant"] + point_header(study) + ["n ok", "median", "p95",
                                                               "mean"], body))
    return "\n".join(out)


def criteria_table(path):
    """The study's criteria (/criteria), or '' when the study has none."""
    with qp.h5py.File(path, "r") as f:
        if "criteria" not in f:
            return ""
        d = f["criteria"]
        rows = d[()]
        n_failed = int(d.attrs.get("n_failed", 0))
        definition = d.attrs.get("definition", "")
        point_field = "point" in (rows.dtype.names or ())
    multi = point_field and len(set(int(r["point"]) for r in rows)) > 1

    def text(x):
        return x.decode() if isinstance(x, bytes) else str(x)

    body = []
    for r in rows:
        passed = bool(r["pass"])
        t = [cell(text(r["variant"]), "key"), cell(text(r["criterion"]))]
        if multi:
            t.append(cell(int(r["point"])))
        t += [cell(fmt_ci(r["value"], r["ci_lo"], r["ci_hi"]), "num"), cell(int(r["n"])),
              cell("pass" if passed else "FAIL", "pass" if passed else "fail")]
        body.append(t)
    head = ["variant", "criterion"] + (["point"] if multi else []) + \
        ["value [95% CI]", "n", "result"]
    out = ["<h3>Criteria: %d of %d hold</h3>" % (len(body) - n_failed, len(body)),
           table(head, body)]
    if definition:
        out.append(note(text(definition)))
    return "\n".join(out)


def sensitivity_tables(study):
    try:
        sens = qp.Sensitivity.load(study.path, order=study.variants)
    except (qp.StudyError, KeyError, ValueError, TypeError) as e:
        return note("unreadable /sensitivity group: %s" % e)
    if sens is None:
        return ""
    out = ["<h3>Sobol indices (quadmc sensitivity)</h3>",
           note("N = %d base points%s, %d simulations per variant, %s; S1 "
                "first-order, ST total index with 95 %% intervals; n/a where undefined."
                % (sens.n_base, " per replicate" if sens.replicates > 1 else "", sens.cost,
                   "intervals from %d independently shifted replicates" % sens.replicates
                   if sens.interval == "replicates"
                   else "%d bootstrap resamples" % sens.bootstrap))]
    for m in sens.metrics:
        vs = [v for v in sens.variants if m in sens.results.get(v, {})]
        head = ["parameter"]
        for v in vs:
            head += ["%s S1" % v, "%s ST" % v]
        body = []
        for k, p in enumerate(sens.parameters):
            r = [cell(p, "key")]
            for v in vs:
                x = sens.results[v][m]
                r += [cell(fmt_ci(x["s1"][k], x["s1_ci_lo"][k], x["s1_ci_hi"][k], 2), "num"),
                      cell(fmt_ci(x["st"][k], x["st_ci_lo"][k], x["st_ci_hi"][k], 2), "num")]
            body.append(r)
        out += ["<h3>%s</h3>" % esc(m), table(head, body)]
    for problem in sens.problems:
        out.append(note(problem))
    return "\n".join(out)


def metric_direction(path, metric):
    """'higher' or 'lower' (is better): the metric dataset's `direction` attribute (any
    variant; a per-axis column reads its metric's); 'lower' when the file has none."""
    base = metric[:-2] if metric[-2:] in ("_x", "_y", "_z") else metric
    try:
        with qp.h5py.File(path, "r") as f:
            for v in f.get("variants", {}).values():
                for m in (metric, base):
                    if "metrics" in v and m in v["metrics"]:
                        d = qp._text(v["metrics"][m].attrs.get("direction", "lower"))
                        return "higher" if d == "higher" else "lower"
    except (OSError, KeyError, ValueError):
        pass
    return "lower"


def answer_section(study, header, rows):
    """The answer first (issue 37.4): per metric the best variant by the headline shift
    (a failed run ranked worst) against the reference, whether its interval excludes 0,
    then one table: failure rate, paired failure-rate difference and every metric's
    headline shift per variant."""
    pcols = csv_point_columns(header)
    metrics = []
    for row in rows:
        if row.get("metric") not in metrics:
            metrics.append(row.get("metric"))
    ref = study.reference
    out = []
    points = sorted({row.get("point", "0") for row in rows}, key=lambda x: int(x or 0))
    for m in metrics:
        higher = metric_direction(study.path, m) == "higher"
        base = m[:-2] if m[-2:] in ("_x", "_y", "_z") else m
        unit = study.units.get(m, study.units.get(base, ""))
        unit_text = " " + unit if unit and unit not in ("1", "per law") else ""
        for pt in points:
            cand = [r for r in rows if r.get("metric") == m and r.get("point", "0") == pt
                    and r.get("variant") != ref and qp.np.isfinite(num(r, "hl_shift"))]
            where = (" at point %s" % pt) if study.is_sweep else ""
            lead = "<b>%s</b> (%s is better)%s: " % (esc(m), "higher" if higher else "lower",
                                                    esc(where))
            if not cand:
                out.append("<p>%sno comparison with the reference %s.</p>"
                           % (lead, esc(ref)))
                continue
            best = (max if higher else min)(cand, key=lambda r: num(r, "hl_shift"))
            sh, lo, hi = num(best, "hl_shift"), num(best, "hl_ci_lo"), num(best, "hl_ci_hi")
            better = (lo > 0) if higher else (hi < 0)
            favourable = (sh > 0) if higher else (sh < 0)
            if not favourable:
                verdict = "no variant improves on the reference <b>%s</b>" % esc(ref)
                if not qp.np.isfinite(sh) or sh != 0:
                    verdict += " (closest: %s, shift %s%s)" % (
                        esc(best["variant"]), esc(fmt_ci(sh, lo, hi)), esc(unit_text))
            else:
                verdict = "best <b>%s</b>: shift %s%s against %s, win %s; %s" % (
                    esc(best["variant"]), esc(fmt_ci(sh, lo, hi)), esc(unit_text), esc(ref),
                    esc(fmt(num(best, "win_rate_all"), 2)),
                    "its 95 % interval excludes 0" if better else
                    "not distinguishable from the reference (its 95 % interval contains 0)")
            out.append("<p>%s%s.</p>" % (lead, verdict))
    head = ["variant"] + (["point"] + pcols if study.is_sweep else []) + \
        ["failure rate [95% CI]", "failure-rate difference [95% CI]"] + \
        ["%s shift [95%% CI]" % m for m in metrics]
    body = []
    for row in per_variant_point(rows):
        r = csv_lead(study, row, pcols)
        r.append(cell(fmt_ci(num(row, "failure_rate"), num(row, "failure_ci_lo"),
                             num(row, "failure_ci_hi"), 3), "num"))
        if row.get("variant") == ref:
            r.append(cell("(reference)", "ref", colspan=1 + len(metrics)))
        else:
            r.append(cell(fmt_ci(num(row, "failure_diff"), num(row, "failure_diff_ci_lo"),
                                 num(row, "failure_diff_ci_hi"), 3), "num"))
            for m in metrics:
                mr = next((x for x in rows if x.get("variant") == row.get("variant")
                           and x.get("point") == row.get("point") and x.get("metric") == m),
                          None)
                r.append(cell(fmt_ci(num(mr, "hl_shift"), num(mr, "hl_ci_lo"),
                                     num(mr, "hl_ci_hi")) if mr else "-", "num"))
        body.append(r)
    out.append(table(head, body))
    out.append(note("shift: Hodges-Lehmann shift of variant - %s over all valid pairs, a "
                    "failed run ranked worse than any success; failure-rate difference: "
                    "paired, Newcombe's interval. The tables below give every statistic."
                    % ref))
    return "\n".join(out)


def list_defaults(quadmc):
    """{key: default text} from `quadmc list` ("  key  = value   doc" lines), or None."""
    try:
        r = subprocess.run([quadmc, "list"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if r.returncode != 0:
        return None
    out = {}
    for line in r.stdout.splitlines():
        mm = re.match(r"^  ([a-z_0-9]+\.[A-Za-z_0-9.]+)\s+= (.*?)(?:\s{2,}.*)?$", line)
        if mm:
            out[mm.group(1)] = mm.group(2).strip()
    return out or None


def same_value(a, b):
    """Whether two config values are the same setting: numbers compared as numbers, a
    one-value list the same as three equal values."""
    def parts(x):
        vals = [t.strip() for t in str(x).split(",")]
        try:
            return [float(t) for t in vals]
        except ValueError:
            return [t.lower() for t in vals]
    pa, pb = parts(a), parts(b)
    if len(pa) == 1 and len(pb) > 1:
        pa = pa * len(pb)
    if len(pb) == 1 and len(pa) > 1:
        pb = pb * len(pa)
    return pa == pb


# Sections whose every entry is a setting of this study (there is no default to differ
# from).
ALWAYS_SHOWN = ("sample", "sweep", "criteria", "plugins")


def settings_section(obj, quadmc):
    """Every setting of the stored config that differs from quadmc's defaults, any
    section (wind and turbulence included), then the [sample]/[sweep]/[criteria] entries."""
    config = str(obj.attrs.get("config", ""))
    if not config.strip():
        return note("The file stores no config text.")
    defaults = list_defaults(quadmc)
    rows = []
    for name, body in config_sections(config):
        for line in body[1:]:
            t = line.split(";", 1)[0].strip()
            if not t or "=" not in t:
                continue
            k, v = (x.strip() for x in t.split("=", 1))
            key = "%s.%s" % (name, k) if name else k
            if name in ALWAYS_SHOWN:
                rows.append([cell(key, "key"), cell(v), cell("")])
            elif defaults is None or key not in defaults:
                continue
            elif not same_value(v, defaults[key]):
                rows.append([cell(key, "key"), cell(v), cell(defaults[key])])
    if defaults is None:
        lead = note("quadmc list could not be run (%s): the settings are not compared with "
                    "the defaults; the Config section has them all." % quadmc)
        return lead + table(["setting", "value", "default"], rows) if rows else lead
    if not rows:
        return note("Every setting is quadmc's default.")
    return ("<p>Every setting of this study that differs from quadmc's default, in any "
            "section, and the sampled, swept and criteria entries:</p>"
            + table(["setting", "value", "default"], rows))


def study_tables(study, quadmc, metrics):
    """(answer html or None, tables html)."""
    out = ["<h3>Runs and failures</h3>", failures_table(study)]
    text, reason = summarize(quadmc, study.path, metrics, as_csv=True)
    answer = None
    if text is not None:
        header, rows = parse_csv(text)
        if rows:
            answer = answer_section(study, header, rows)
            out += ["<h3>Failure-rate difference to the reference, paired</h3>",
                    failure_diff_table(study, header, rows),
                    note("Paired on the samples valid for both; Newcombe 95 % interval, exact "
                         "McNemar p."),
                    metric_tables(study, header, rows)]
        else:
            out.append(note("`quadmc summarize --csv` printed no rows."))
    else:
        out.append(note("The comparison tables of `quadmc summarize` are not available (%s); "
                        "the statistics below are the file's summary datasets." % reason))
        out.append(summary_fallback_tables(study))
    out.append(criteria_table(study.path))
    out.append(sensitivity_tables(study))
    full, _ = summarize(quadmc, study.path, metrics, as_csv=False) if text is not None \
        else (None, None)
    if full:
        out.append("<details><summary>The full output of <code>quadmc summarize</code> "
                   "(Holm-adjusted p values included)</summary>%s</details>" % pre(full))
    return answer, "\n".join(x for x in out if x)


def margin_tables(margin):
    body = []
    for v in margin.variants:
        r = margin.results[v]
        ends = []
        for end in ("bracket_lo", "bracket_hi"):
            i = margin.evaluation_at(v, r[end])
            ends.append("n/a" if i is None else fmt_ci(r["failure_rate"][i],
                                                       r["failure_ci_lo"][i],
                                                       r["failure_ci_hi"][i], 3))
        shown = fmt(r["margin"]) if r["outcome"] == "found" else r["outcome"].replace("_", " ")
        body.append([cell(v, "key"), cell(r["outcome"]), cell(shown, "num"),
                     cell("[%s, %s]" % (fmt(r["bracket_lo"]), fmt(r["bracket_hi"])), "num"),
                     cell(ends[0], "num"), cell(ends[1], "num"), cell(len(r["value"]))])
    out = [table(["variant", "outcome", "margin", "bracket", "failure rate at lo [95% CI]",
                  "failure rate at hi [95% CI]", "evaluations"], body),
           note("Largest %s in [%s, %s] at which '%s' holds, by bisection on the same %d paired "
                "samples at every evaluated value (tolerance %s). A failed sample counts as "
                "the worst value." % (margin.parameter, qp.fmt_value(margin.range_lo),
                                      qp.fmt_value(margin.range_hi), margin.criterion,
                                      margin.n_samples, qp.fmt_value(margin.tol)))]
    for v in margin.variants:
        r = margin.results[v]
        rows = []
        for i in range(len(r["value"])):
            rows.append([cell(i + 1), cell(float(r["value"][i])), cell(float(r["statistic"][i])),
                         cell("holds" if r["holds"][i] else "fails",
                              "pass" if r["holds"][i] else "fail"),
                         cell(fmt_ci(r["failure_rate"][i], r["failure_ci_lo"][i],
                                     r["failure_ci_hi"][i], 3), "num"),
                         cell(fmt(r["n_run"][i]), "num")])
        out.append("<details><summary>Evaluations of %s (%d)</summary>%s</details>" % (
            esc(v), len(rows), table(["#", margin.parameter, "statistic", "criterion",
                                      "failure rate [95% CI]", "runs"], rows)))
    return "\n".join(out)


def figure_note(stem):
    if stem in FIGURE_NOTES:
        return FIGURE_NOTES[stem]
    for prefix, text in FIGURE_PREFIX_NOTES:
        if stem.startswith(prefix):
            return text + stem[len(prefix):]
    return stem


def draw_figures(kind, obj):
    """Runs plot_study.py's figures into a temporary directory: (list of (name, PNG
    bytes), notes). Its progress lines are captured; its notes are returned."""
    import plot_study  # noqa: E402  (matplotlib is imported only when figures are drawn)
    captured = io.StringIO()
    figures = []
    with tempfile.TemporaryDirectory(prefix="quadmc-report-") as tmp:
        with contextlib.redirect_stdout(captured):
            if kind == "margin":
                written = plot_study.plot_margin(obj, tmp)
            elif obj.is_sweep:
                written = plot_study.plot_sweep(obj, tmp)
            else:
                written = plot_study.plot_plain(obj, tmp)
            if kind == "study":
                written += plot_study.plot_sensitivity(obj, tmp)
        for p in written:
            if p.endswith(".png") and os.path.isfile(p):
                with open(p, "rb") as f:
                    figures.append((os.path.basename(p), f.read()))
    notes = [line.split("note:", 1)[1].strip() for line in captured.getvalue().splitlines()
             if "note:" in line]
    return figures, notes


def figures_section(kind, obj):
    try:
        figures, notes = draw_figures(kind, obj)
    except Exception as e:          # a figure bug must not cost the tables
        return note("The figures could not be drawn (%s: %s); run scripts/plot_study.py on "
                    "the file to see why." % (type(e).__name__, e))
    out = []
    for name, data in figures:
        stem = os.path.splitext(name)[0]
        size = png_size(data)
        dims = ' width="%d" height="%d"' % size if size else ""
        uri = "data:image/png;base64," + base64.b64encode(data).decode("ascii")
        out.append('<figure id="fig-%s"><img src="%s" alt="%s"%s>'
                   '<figcaption><b>%s</b>: %s</figcaption></figure>'
                   % (esc(stem), uri, esc(figure_note(stem)), dims, esc(name),
                      esc(figure_note(stem))))
    if not figures:
        out.append(note("scripts/plot_study.py drew no figure for this file."))
    for n in notes:
        out.append(note("plot_study.py: " + n))
    return "\n".join(out)


def config_sections(text):
    """[(section name, its lines including the header)] of an INI text, in order."""
    out = []
    for line in text.splitlines():
        t = line.strip()
        if t.startswith("[") and t.endswith("]"):
            out.append((t[1:-1].strip(), [line]))
        elif out:
            out[-1][1].append(line)
        elif t:
            out.append(("", [line]))
    return out


def config_section(obj, ini_name):
    config = str(obj.attrs.get("config", ""))
    if not config.strip():
        return note("The file stores no config text.")
    uri = "data:text/plain;charset=utf-8," + urllib.parse.quote(config)
    lines = config.rstrip("\n").count("\n") + 1
    out = ['<p>The resolved config stored in the file (every key, after --set and --samples; '
           '%d lines): <a download="%s" href="%s">download as %s</a>. What differs from '
           'the defaults is listed under <a href="#settings">Settings</a>.</p>'
           % (lines, esc(ini_name), esc(uri), esc(ini_name))]
    out.append("<details><summary>The complete config (%d lines)</summary>%s</details>"
               % (lines, pre(config)))
    if isinstance(obj, qp.Study) and obj.samples:
        rows = []
        for p, a in obj.samples.items():
            if p in ("index", "seed"):
                continue
            at = obj.sample_attrs.get(p, {})
            good = a[qp.np.isfinite(a)]
            lo, med, hi = ((float(good.min()), float(qp.np.median(good)), float(good.max()))
                           if good.size else (float("nan"),) * 3)
            rows.append([cell(p, "key"), cell(at.get("distribution", "")),
                         cell(at.get("units", at.get("unit", ""))), cell(lo), cell(med),
                         cell(hi)])
        if rows:
            out += ["<h3>Sampled parameters</h3>",
                    table(["parameter", "distribution", "units", "min", "median", "max"],
                          rows)]
    return "\n".join(out)


def reproduce_argv(command_line, ini_name, out_name):
    """The recorded quadmc command with the stored config as its INI and --out the file's
    name; options the stored config already holds (--set) or that do not change the
    result (--threads, --quiet, --force, --resume, --junit, --flush-interval) dropped."""
    try:
        argv = shlex.split(command_line)
    except ValueError:
        return None
    subs = ("run", "margin", "sensitivity")
    start = next((i for i, a in enumerate(argv) if a in subs), None)
    if start is None:
        return None
    drop_with_value = {"--set", "--threads", "-j", "--junit", "--flush-interval", "--out", "-o"}
    drop_flag = {"--quiet", "-q", "--force", "--resume", "--verbose"}
    out = ["quadmc", argv[start]]
    rest = argv[start + 1:]
    i, config_done = 0, False
    while i < len(rest):
        a = rest[i]
        name = a.split("=", 1)[0]
        if name in drop_with_value:
            i += 1 if "=" in a else 2
            continue
        if a in drop_flag:
            i += 1
            continue
        if not config_done and not a.startswith("-") and a.endswith(".ini"):
            out.append(ini_name)
            config_done = True
        else:
            out.append(a)
        i += 1
    if not config_done:
        out.insert(2, ini_name)
    return out + ["--out", out_name]


def reproduce_section(kind, obj, path, ini_name):
    attrs = obj.attrs
    base = os.path.basename(path)
    commit = str(attrs.get("git_commit", "unknown"))
    lines = ["# 1. the source the file was built from, built in Release"]
    if commit in ("", "unknown"):
        lines.append("#    (the file records no git commit: use the quadmc version %s)"
                     % attrs.get("quadmc_version", "?"))
    else:
        lines.append("git checkout %s" % shlex.quote(commit.replace("-dirty", "")))
    lines += ["cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j",
              "",
              "# 2. the stored config (section Config) saved as %s, then" % ini_name]
    argv = reproduce_argv(str(attrs.get("command_line", "")), ini_name, base)
    if argv is None:
        argv = ["quadmc", "margin" if kind == "margin" else "run", ini_name, "--out", base]
        if kind == "margin":
            argv[3:3] = ["--parameter", obj.parameter, "--range",
                         "%s,%s" % (qp.fmt_value(obj.range_lo, 17),
                                    qp.fmt_value(obj.range_hi, 17)),
                         "--criterion", obj.criterion, "--tol", qp.fmt_value(obj.tol, 17)]
    argv[0] = "build/quadmc"
    lines.append(shlex.join(argv))
    lines += ["", "# 3. tables, figures and this page"]
    if kind == "study":
        lines.append(shlex.join(["build/quadmc", "summarize", base]))
    lines.append(shlex.join(["/usr/bin/python3", "scripts/plot_study.py", base]))
    lines.append(shlex.join(["/usr/bin/python3", "scripts/report.py", base]))
    out = [pre("\n".join(lines))]
    cl = attrs.get("command_line")
    if cl:
        out.append("<p>The command line recorded in the file:</p>" + pre(str(cl)))
    out.append(note("The results do not depend on the number of threads, MPI ranks or "
                    "shards; the stored config holds every --set and --samples override, so "
                    "these are left out of the command above. Shard files: combine them with "
                    "quadmc merge."))
    return "\n".join(out)


def build(path, quadmc, metrics, figures=True):
    """The report page of FILE as a str (ReportError for a file that is no quadmc file)."""
    kind, obj = load(path)
    stem = os.path.splitext(os.path.basename(path))[0]
    ini_name = (obj.name or stem) + ".ini"
    if kind == "margin":
        title = "quadmc margin report: %s" % obj.name
        sub = ["Margin of %s in [%s, %s], criterion '%s', N = %d paired samples per "
               "evaluation, %d variants." % (obj.parameter, qp.fmt_value(obj.range_lo),
                                             qp.fmt_value(obj.range_hi), obj.criterion,
                                             obj.n_samples, len(obj.variants))]
        tables = margin_tables(obj)
        answer = None
    else:
        title = "quadmc %s report: %s" % ("sweep" if obj.is_sweep else "study", obj.name)
        sub = [describe_kind(obj, kind) + "."]
        answer, tables = study_tables(obj, quadmc, metrics)
    sub.append("File %s, quadmc %s, commit %s, created %s." % (
        os.path.basename(path), obj.attrs.get("quadmc_version", "?"),
        obj.attrs.get("git_commit", "unknown"), obj.attrs.get("created_utc", "?")))
    # The answer first, then what makes this study this study, the details, and the
    # provenance last (issue 37.4).
    sections = []
    if answer:
        sections.append(("answer", "The answer", answer))
    settings = ("settings", "Settings that differ from the defaults",
                settings_section(obj, quadmc))
    main_tables = ("tables", "Summary and comparison" if kind == "study" else "Margins",
                   tables)
    # A margin file's answer is its margin table.
    sections += [main_tables, settings] if kind == "margin" else [settings, main_tables]
    if figures:
        sections.append(("figures", "Figures", figures_section(kind, obj)))
    sections += [("config", "Config", config_section(obj, ini_name)),
                 ("reproduce", "Reproduce", reproduce_section(kind, obj, path, ini_name)),
                 ("provenance", "Provenance", provenance_section(obj, path, kind))]
    return page(title, sub, sections, "scripts/report.py")


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file", metavar="FILE.h5",
                    help="study file (`quadmc run`, `quadmc sensitivity`) or margin file "
                    "(`quadmc margin`)")
    ap.add_argument("out", metavar="OUT.html", nargs="?",
                    help="output page (default: FILE with the suffix .html)")
    ap.add_argument("--quadmc", metavar="BIN",
                    help="quadmc binary for `quadmc summarize` (default: $QUADMC, else "
                    "build/quadmc of this repository)")
    ap.add_argument("-m", "--metric", action="append", default=[], metavar="M",
                    help="metric of the comparison tables (repeatable; default: those of "
                    "`quadmc summarize`, pos_rms and pos_tail_max)")
    ap.add_argument("--no-figures", action="store_true",
                    help="leave the figures out (faster; tables and provenance only)")
    args = ap.parse_args(argv)
    qp.require_modules()
    start = time.time()
    out = args.out or os.path.splitext(args.file)[0] + ".html"
    qp.INPUTS.append(args.file)
    try:  # before any work: the page never replaces the study, a link or a device
        if os.path.abspath(out) == os.path.abspath(args.file):
            raise qp.OutputPathError(2, "%s is the input (OUT.html must differ)" % out)
        qp.check_output(out)
    except qp.OutputPathError as e:
        print("%s: cannot write %s" % (PROG, e), file=sys.stderr)
        return e.exit_code
    try:
        text = build(args.file, find_quadmc(args.quadmc), args.metric, not args.no_figures)
    except ReportError as e:
        print("%s: %s" % (PROG, e), file=sys.stderr)
        return 2
    write_atomic(out, text)
    print("%s: %s -> %s (%d kB) in %.1f s" % (PROG, args.file, out, len(text) // 1024,
                                              time.time() - start))
    return 0


if __name__ == "__main__":
    sys.exit(main())
