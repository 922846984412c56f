"""Shared plotting helpers for quadmc traces (`quadmc simulate`) and studies (`quadmc run`).

Used by scripts/figures.py (the dissertation's figures) and scripts/plot_study.py (study
statistics). Traces:

    import quadmc_plot as qp
    qp.require_modules()                   # exits 1 with the apt-get hint if something is missing
    tr = qp.Trace.load("run.h5")           # tr.t, tr["euler"], tr.column("euler", 0), tr.status_name
    fig, axes = qp.new_figure(2, 1, "Fig. 7.5: x")
    qp.plot_series(axes[0], tr.t, tr.column("x", 0), label="tanh(10x)")
    qp.plot_series(axes[0], tr.t, ref, label="reference", reference=True)   # dashed
    qp.finish_axes(axes[0], "t [s]", "x [-]")
    qp.save_figure(fig, "fig.png")         # refuses to write a figure with an empty axes

Study files (every figure title via st.title(); save_figure accepts lines, bars, scatter
points and images as data):

    st = qp.Study.load("study.h5")         # qp.StudyError unless a complete quadmc study
    st.variants, st.reference, st.n_samples, st.status[v], st.metric(v, "pos_rms")  # ok only
    st.samples[p], st.sampled_parameters(), st.failure_rate(v), st.failure_counts(v)
    styles = qp.variant_styles(st.variants)                 # colour / line style / marker
    qp.box_plot(ax, groups, labels, n_total=[...])         # n annotated, log y if > 2 decades
    qp.violin_plot(ax, groups, labels, reference=5.0)      # same, violins
    qp.ecdf(ax, values, n_total=N)                         # left-out samples count at +inf
    qp.hist_compare(ax, groups, labels)                    # overlaid step histograms
    im = qp.heat_map(ax, matrix, rows, cols)               # annotated cells, colour in [-1, 1]
    rho, n = qp.spearman(x, y)                             # rank correlation, NaN-safe

Sweep studies (`[sweep]`, st.n_points = P > 1: per-sample data are P x N) and margin files:

    st.is_sweep, st.sweep_columns, st.sweep_point (P x K), st.sweep_mode, st.point(p)
    st.point_metric(v, "pos_rms", p), st.failure_rates(v)  # per point: rate, Wilson lo, hi (P)
    lay = st.sweep_layout()                 # x parameter, zipped others, panels of a grid
    qp.line_band(ax, x, median, p05, p95, label=v, **style)  # line, markers, shaded band
    qp.dodge(ax, i, n), qp.log_spaced(x), qp.value_ticks(ax, x), qp.percent_axis(ax)
    qp.mark_empty(ax, "no data")            # a deliberately empty panel of small multiples
    qp.file_kind("f.h5")                    # 'study' | 'margin' | 'trace' | None
    mg = qp.Margin.load("margin.h5")        # mg.results[v]: outcome, margin, bracket, evaluations
    se = qp.Sensitivity.load("study.h5", order=st.variants)   # None without /sensitivity
    se.parameters, se.n_base, se.cost, se.bootstrap, se.metrics, se.results[v][m]["s1"]
    qp.figure_caption(fig, "...")           # a wrapped note under the panels

Output options shared by figures.py and plot_study.py (--format png|svg|pdf, --dpi N,
--labels NAME=LABEL,..., --no-title):

    qp.add_output_options(ap, labels_help="...")   # adds the four options to an ArgumentParser
    qp.configure_output(args)               # sets qp.OUTPUT (format, dpi, labels, no_title)
    qp.check_labels(known, "variant")       # LabelError naming a --labels name not in known
    qp.display_name("rteel+asbs2")          # the --labels display name (default: the name)
    qp.output_path("dir/box_pos_rms.png")   # 'dir/box_pos_rms.svg' under --format svg
    # new_figure() leaves the suptitle out under --no-title; save_figure() writes the
    # format of the path's extension at OUTPUT.dpi (SVG text stays text: svg.fonttype none)

Only numpy, h5py and matplotlib (Debian: python3-numpy python3-h5py python3-matplotlib) are
needed; matplotlib runs with the non-interactive Agg backend. `python3 quadmc_plot.py --check`
reports whether they import.
"""

import importlib
import math
import os
import stat
import sys
import tempfile
import textwrap

REQUIRED_MODULES = ("numpy", "h5py", "matplotlib")
APT_HINT = "apt-get install python3-numpy python3-h5py python3-matplotlib"

DPI = 100
MAX_POINTS = 3000          # per plotted time series (min/max envelope beyond this)
MAX_POINTS_3D = 4000       # per 3-D path (plain stride)
PANEL_SIZE = (6.4, 2.9)    # inches per panel (width, height)
MIN_WIDTH = 8.0            # inches, so that one-column figures have room for their title
REFERENCE_COLOR = "black"
REFERENCE_STYLE = dict(linestyle="--", linewidth=1.3, zorder=3, color=REFERENCE_COLOR)
RUN_STYLE = dict(linestyle="-", linewidth=1.2, zorder=2)


FORMATS = ("png", "svg", "pdf")   # --format choices; the file extension follows


class OutputOptions:
    """The output settings of a plotting run (qp.OUTPUT, set by configure_output()):
    format (png | svg | pdf), dpi (raster resolution: PNG pixels, images inside PDF/SVG),
    labels ({name: display name} for legends and tick labels), no_title (figure titles
    left out: the caption of a paper carries them)."""

    def __init__(self, format="png", dpi=None, labels=None, no_title=False):
        self.format = format
        self.dpi = DPI if dpi is None else int(dpi)
        self.labels = dict(labels or {})
        self.no_title = bool(no_title)


def missing_modules():
    """Names of the required modules that do not import in this interpreter."""
    missing = []
    for name in REQUIRED_MODULES:
        try:
            importlib.import_module(name)
        except Exception:  # ImportError, or a broken install raising something else
            missing.append(name)
    return missing


def check_modules(stream=sys.stderr):
    """True when numpy, h5py and matplotlib import; otherwise prints how to install them."""
    missing = missing_modules()
    if not missing:
        return True
    print("quadmc plots: missing Python modules for %s: %s" % (sys.executable, ", ".join(missing)),
          file=stream)
    print("  install them with:  %s   (as root or with sudo)" % APT_HINT, file=stream)
    print("  (use the system interpreter /usr/bin/python3, which sees Debian's packages)",
          file=stream)
    return False


def require_modules():
    """check_modules(), exiting with status 1 if something is missing."""
    if not check_modules():
        sys.exit(1)


try:
    import numpy as np
    import h5py
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.collections  # noqa: F401  (check_nonblank)
    import matplotlib.transforms  # noqa: F401  (dodge)
    import matplotlib.ticker  # noqa: F401  (violin_plot)
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3-D projection)
except Exception:  # pragma: no cover - reported by check_modules()
    np = h5py = matplotlib = plt = None


STATUS_NAMES = {0: "ok", 1: "diverged", 2: "overturned", 3: "singular", 4: "nonfinite", 5: "error",
                6: "invalid", 7: "oscillating", 255: "not_run"}   # quadmc's kAllStatuses


def _text(value):
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if hasattr(value, "item") and not isinstance(value, str):
        try:
            return _text(value.item())
        except Exception:
            return str(value)
    return str(value)


class Trace:
    """One `quadmc simulate` output file, fully read into memory.

    data: dict of /trace/<name> arrays; metrics: dict of /metrics/<name> (float or array);
    attrs: root attributes as str; status (int), status_name, plant, variant, path.
    """

    def __init__(self, path, data, metrics, attrs, status):
        self.path = path
        self.data = data
        self.metrics = metrics
        self.attrs = attrs
        self.status = status
        self.status_name = attrs.get("status_name", STATUS_NAMES.get(status, str(status)))
        self.plant = attrs.get("plant", "")
        self.variant = attrs.get("variant", "")

    @classmethod
    def load(cls, path):
        with h5py.File(path, "r") as f:
            data = {k: np.asarray(v[()]) for k, v in f["trace"].items()} if "trace" in f else {}
            metrics = {}
            if "metrics" in f:
                for k, v in f["metrics"].items():
                    value = np.asarray(v[()])
                    metrics[k] = float(value) if value.ndim == 0 else value
            attrs = {k: _text(v) for k, v in f.attrs.items()}
            status = int(np.asarray(f["status"][()])) if "status" in f else -1
        return cls(path, data, metrics, attrs, status)

    @property
    def t(self):
        return self.data["t"]

    @property
    def ok(self):
        return self.status == 0

    def __getitem__(self, name):
        try:
            return self.data[name]
        except KeyError:
            raise KeyError("%s: no /trace/%s (has: %s)"
                           % (self.path, name, ", ".join(sorted(self.data)))) from None

    def __contains__(self, name):
        return name in self.data

    def column(self, name, col=None):
        """/trace/<name>, or its column `col` for an n x k dataset."""
        a = self[name]
        if col is None:
            return a
        if a.ndim != 2:
            raise ValueError("%s: /trace/%s is 1-D, no column %d" % (self.path, name, col))
        return a[:, col]

    def status_note(self):
        """'' for an ok run, else e.g. ' [diverged at t = 3.21 s]' for legends."""
        if self.ok:
            return ""
        ft = self.metrics.get("fail_time_s", float("nan"))
        if isinstance(ft, float) and math.isfinite(ft):
            return " [%s at t = %.3g s]" % (self.status_name, ft)
        return " [%s]" % self.status_name


class StudyError(ValueError):
    """The file is not a complete `quadmc run` study (message says why)."""


FAILURE_COLUMNS = ("ok", "diverged", "overturned", "singular", "nonfinite", "error", "invalid",
                   "oscillating", "not_run")   # the order of /variants/<v>/failures/counts


def wilson(k, n, z=1.959963984540054):
    """Wilson score interval (lo, hi) of k successes in n trials (arrays allowed; NaN if n = 0)."""
    k = np.asarray(k, dtype=float)
    n = np.asarray(n, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = k / n
        den = 1.0 + z * z / n
        mid = (p + z * z / (2 * n)) / den
        half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
        lo = np.where(n > 0, np.clip(mid - half, 0, 1), np.nan)
        hi = np.where(n > 0, np.clip(mid + half, 0, 1), np.nan)
    return lo, hi


def file_kind(path):
    """'study' (`quadmc run`: has /variants), 'margin' (`quadmc margin`: /margin, no
    /variants), 'rare' (`quadmc rare`: /rare), 'worst' (`quadmc worst`: /worst), 'trace'
    (`quadmc simulate`: /trace), or None (unknown or unreadable)."""
    try:
        with h5py.File(path, "r") as f:
            if "variants" in f:
                return "study"
            if "margin" in f:
                return "margin"
            if "rare" in f and "event" in f.attrs:
                return "rare"
            if "worst" in f and "objective" in f.attrs:
                return "worst"
            if "trace" in f:
                return "trace"
    except Exception:
        return None
    return None


class Study:
    """One `quadmc run` study file, read into memory (a few MB even for large studies).

    attrs: root attributes (str, or int/float for numeric ones); name, n_samples (N per
    point), n_points (P: 1 on plain studies and on files older than sweeps), plant,
    reference, variants (list, in study order), complete (bool), config (the resolved INI).

    Per-(point, sample) data are (N) on a plain study and (P x N) on a sweep (P > 1):
    status[v]: uint8; metrics[v][m]: float64, with a trailing 3 for per-axis metrics;
    samples[p]: float64 (N), or (P x N) for a parameter whose value depends on the point
    (a scale_* distribution on a swept parameter); sample_attrs[p]: dict (distribution,
    unit); units[m], definitions[m]. failures[v]: the /variants/<v>/failures attrs of a
    plain study (for a sweep: synthesised per point by point(p)); failure_table[v]: per-point
    arrays rate, ci_lo, ci_hi, n_run (P) and counts {status name: (P)}.

    Sweeps: sweep_columns (swept parameter names, /sweep/point column order), sweep_point
    (P x K values), sweep_units {name: unit}, sweep_mode (grid | zip); point(p) is a plain
    Study view of one point; sweep_layout() picks the x parameter and the panels.
    """

    def __init__(self, path, attrs, variants, status, metrics, units, definitions, samples,
                 sample_attrs, failures, n_points=1, failure_table=None, sweep_columns=(),
                 sweep_point=None, sweep_units=None, sweep_mode="", summary=None,
                 point_index=None):
        self.path = path
        self.attrs = attrs
        self.variants = variants
        self.status = status
        self.metrics = metrics
        self.units = units
        self.definitions = definitions
        self.samples = samples
        self.sample_attrs = sample_attrs
        self.failures = failures
        self.n_points = int(n_points)
        self.failure_table = failure_table or {}
        self.sweep_columns = list(sweep_columns)
        self.sweep_point = (np.zeros((self.n_points, 0)) if sweep_point is None
                            else np.asarray(sweep_point, dtype=float).reshape(self.n_points, -1))
        self.sweep_units = sweep_units or {}
        self.sweep_mode = sweep_mode
        self.summary = summary or {}
        self.point_index = point_index        # set on point(p) views of a sweep
        self.name = str(attrs.get("study_name", os.path.splitext(os.path.basename(path))[0]))
        first = next(iter(status.values()), np.zeros(0))
        self.n_samples = int(attrs.get("n_samples", first.shape[-1] if first.ndim else 0))
        self.plant = str(attrs.get("plant", ""))
        self.reference = str(attrs.get("reference", "")) or (variants[0] if variants else "")
        self.complete = str(attrs.get("complete", "0")) == "1"
        self.config = str(attrs.get("config", ""))

    @property
    def is_sweep(self):
        """True for a sweep with more than one point (per-point data are P x N)."""
        return self.n_points > 1

    @staticmethod
    def _attr(value):
        if isinstance(value, (bytes, str)):
            return _text(value)
        a = np.asarray(value)
        if a.ndim == 0 and a.dtype.kind in "iub":
            return int(a)
        if a.ndim == 0 and a.dtype.kind == "f":
            return float(a)
        return _text(value)

    @staticmethod
    def _per_point(a, pointed, P, N, what, path):
        """a as (P, N, ...): a dataset with a leading point dimension (`pointed`, a sweep
        file) is checked, a plain (N, ...) one becomes point 0 of P = 1."""
        a = np.asarray(a)
        if pointed and a.ndim >= 2 and a.shape[:2] == (P, N):
            return a
        if not pointed and P == 1 and a.ndim >= 1 and a.shape[0] == N:
            return a[None, ...]
        raise StudyError("%s: %s has shape %s, expected %s" % (
            path, what, a.shape, "(%d x %d)" % (P, N) if pointed else "(%d)" % N))

    @classmethod
    def load(cls, path, require_complete=True):
        """Reads a study file; StudyError unless it is a (complete) quadmc study."""
        if not os.path.isfile(path):
            raise StudyError("%s: no such file" % path)
        try:
            f = h5py.File(path, "r")
        except Exception as e:
            raise StudyError("%s: not an HDF5 file (%s)" % (path, e)) from None
        with f:
            attrs = {k: cls._attr(v) for k, v in f.attrs.items()}
            if "variants" not in f or not isinstance(f["variants"], h5py.Group):
                if "margin" in f:
                    raise StudyError("%s: a `quadmc margin` file, not a study (use "
                                     "quadmc_plot.Margin.load)" % path)
                raise StudyError("%s: not a quadmc study file (no /variants group; a "
                                 "`quadmc simulate` trace? use scripts/figures.py)" % path)
            if "complete" not in attrs:
                raise StudyError("%s: not a quadmc study file (no root attribute 'complete')"
                                 % path)
            if require_complete and str(attrs["complete"]) != "1":
                raise StudyError("%s: incomplete study (complete = %s); finish it with "
                                 "`quadmc run STUDY.ini --resume --out %s`"
                                 % (path, attrs["complete"], path))
            listed = [v.strip() for v in str(attrs.get("variants", "")).split(",") if v.strip()]
            present = list(f["variants"].keys())
            variants = [v for v in listed if v in f["variants"]] + \
                [v for v in present if v not in listed]
            if not variants:
                raise StudyError("%s: the study has no variants" % path)
            # P: the n_points attr (absent on files older than sweeps: 1, or /sweep/point rows)
            sweep_point, sweep_columns, sweep_units, sweep_mode = None, [], {}, ""
            if "sweep" in f and "point" in f["sweep"]:
                d = f["sweep"]["point"]
                sweep_point = np.asarray(d[()], dtype=float)
                if sweep_point.ndim == 1:
                    sweep_point = sweep_point[:, None]
                sweep_columns = [c.strip() for c in _text(d.attrs.get("columns", "")).split(",")
                                 if c.strip()]
                if len(sweep_columns) != sweep_point.shape[1]:
                    sweep_columns = ["sweep_%d" % k for k in range(sweep_point.shape[1])]
                sweep_mode = _text(f["sweep"].attrs.get("mode", ""))
                for c in sweep_columns:
                    if c in f["sweep"]:
                        sweep_units[c] = _text(f["sweep"][c].attrs.get("units", f["sweep"][c].attrs.get("unit", "")))
            if "n_points" in attrs:
                P = int(attrs["n_points"])
            else:
                P = sweep_point.shape[0] if sweep_point is not None else 1
            if sweep_point is not None and sweep_point.shape[0] != P:
                raise StudyError("%s: /sweep/point has %d rows but n_points = %d"
                                 % (path, sweep_point.shape[0], P))
            N = int(attrs.get("n_samples", 0))
            status, metrics, failures, table, summary = {}, {}, {}, {}, {}
            units, definitions = {}, {}
            for v in variants:
                g = f["variants"][v]
                if "status" not in g:
                    raise StudyError("%s: /variants/%s has no status dataset" % (path, v))
                st = np.asarray(g["status"][()]).astype(np.uint8)
                pointed = st.ndim == 2          # (P x N) on sweep files, (N) on plain ones
                if not N:
                    N = st.shape[-1]
                status[v] = cls._per_point(st, pointed, P, N, "/variants/%s/status" % v, path)
                metrics[v] = {}
                if "metrics" in g:
                    for m, d in g["metrics"].items():
                        metrics[v][m] = cls._per_point(
                            np.asarray(d[()], dtype=float), pointed, P, N,
                            "/variants/%s/metrics/%s" % (v, m), path)
                        units.setdefault(m, _text(d.attrs.get("units", "")))
                        definitions.setdefault(m, _text(d.attrs.get("definition", "")))
                fg = g["failures"] if "failures" in g else None
                failures[v] = {k: cls._attr(a) for k, a in fg.attrs.items()} if fg else {}
                table[v] = cls._failure_table(fg, status[v], P)
                if "summary" in g:
                    summary[v] = np.asarray(g["summary"][()])
            samples, sample_attrs = {}, {}
            if "samples" in f:
                for p, d in f["samples"].items():
                    a = np.asarray(d[()], dtype=float)
                    if a.ndim == 2 and a.shape[0] == 1 and P == 1:
                        a = a[0]                            # single-point sweep
                    samples[p] = a
                    sample_attrs[p] = {k: _text(a_) for k, a_ in d.attrs.items()}
        if P == 1:            # plain study: (N) arrays, as before sweeps existed
            status = {v: a[0] for v, a in status.items()}
            metrics = {v: {m: a[0] for m, a in ms.items()} for v, ms in metrics.items()}
        study = cls(path, attrs, variants, status, metrics, units, definitions, samples,
                    sample_attrs, failures, n_points=P, failure_table=table,
                    sweep_columns=sweep_columns, sweep_point=sweep_point,
                    sweep_units=sweep_units, sweep_mode=sweep_mode, summary=summary)
        if P == 1:
            for v in variants:        # old files: attrs only; new ones: datasets (and attrs)
                study.failures[v] = dict(study._point_failure_attrs(v, 0), **failures[v])
        return study

    @staticmethod
    def _failure_table(group, status_pn, P):
        """Per-point failure arrays from /variants/<v>/failures (datasets of length P, else
        counted from the statuses, CIs by wilson())."""
        counted = {name: np.count_nonzero(status_pn == code, axis=1)
                   for code, name in STATUS_NAMES.items()}
        out = {}
        counts = None
        if group is not None and "counts" in group:
            c = np.asarray(group["counts"][()], dtype=float).reshape(P, -1)
            cols = [s.strip() for s in _text(group["counts"].attrs.get(
                "columns", ",".join(FAILURE_COLUMNS))).split(",")]
            if len(cols) == c.shape[1]:
                counts = {name: c[:, k].astype(int) for k, name in enumerate(cols)}
        out["counts"] = counts or {name: counted[name].astype(int) for name in FAILURE_COLUMNS}
        out["counted"] = {name: counted[name].astype(int) for name in FAILURE_COLUMNS}
        n_run_counted = (status_pn != 255).sum(axis=1)
        # the rate is over the valid cases: an invalid sampled case is neither ok nor failed
        # (quadmc's FailureStats::n_valid)
        n_valid_counted = n_run_counted - counted["invalid"]
        fail_counted = n_valid_counted - counted["ok"]

        def dataset(name, fallback):
            if group is not None and name in group and isinstance(group[name], h5py.Dataset):
                a = np.asarray(group[name][()], dtype=float).ravel()
                if len(a) == P:
                    return a
            if group is not None and name in group.attrs and P == 1:
                return np.array([float(group.attrs[name])])
            return np.asarray(fallback, dtype=float)

        out["n_run"] = dataset("n_run", n_run_counted).astype(int)
        with np.errstate(invalid="ignore", divide="ignore"):
            rate = np.where(n_valid_counted > 0, fail_counted / n_valid_counted, np.nan)
        lo, hi = wilson(fail_counted, n_valid_counted)
        out["rate"] = dataset("failure_rate", rate)
        out["ci_lo"] = dataset("failure_ci_lo", lo)
        out["ci_hi"] = dataset("failure_ci_hi", hi)
        return out

    def _point_failure_attrs(self, variant, p):
        """The plain-study failures attrs (failure_rate, failure_ci_lo/hi, n_run,
        count_<status>) of point p."""
        t = self.failure_table[variant]
        out = {"failure_rate": float(t["rate"][p]), "failure_ci_lo": float(t["ci_lo"][p]),
               "failure_ci_hi": float(t["ci_hi"][p]), "n_run": int(t["n_run"][p])}
        for name, c in t["counts"].items():
            out["count_" + name] = int(c[p])
        return out

    def point(self, p):
        """A plain Study (1-D per-sample arrays) of sweep point p; titles name the point."""
        if not self.is_sweep:
            if p != 0:
                raise IndexError("plain study: only point 0")
            return self
        if not 0 <= p < self.n_points:
            raise IndexError("point %d out of range (P = %d)" % (p, self.n_points))
        samples = {k: (a[p] if a.ndim == 2 and a.shape[0] == self.n_points else a)
                   for k, a in self.samples.items()}
        view = Study(self.path, self.attrs, self.variants,
                     {v: a[p] for v, a in self.status.items()},
                     {v: {m: a[p] for m, a in ms.items()} for v, ms in self.metrics.items()},
                     self.units, self.definitions, samples, self.sample_attrs,
                     {v: self._point_failure_attrs(v, p) for v in self.variants},
                     n_points=1,
                     failure_table={v: {k: ({n: c[p:p + 1] for n, c in a.items()}
                                            if isinstance(a, dict) else a[p:p + 1])
                                        for k, a in t.items()}
                                    for v, t in self.failure_table.items()},
                     sweep_columns=self.sweep_columns, sweep_point=self.sweep_point[p:p + 1],
                     sweep_units=self.sweep_units, sweep_mode=self.sweep_mode,
                     point_index=p)
        return view

    def point_label(self, p, columns=None, short=False):
        """'disturbance.force.amplitude = 2, vehicle.inertia_scale = 0.5' for point p
        (short: the last dotted component of each name)."""
        cols = self.sweep_columns if columns is None else columns
        parts = []
        for c in cols:
            k = self.sweep_columns.index(c)
            name = c.split(".")[-1] if short else c
            parts.append("%s = %s" % (name, fmt_value(self.sweep_point[p, k])))
        return ", ".join(parts)

    def sweep_label(self, column):
        """'vehicle.inertia_scale' or 'disturbance.force.amplitude [m/s^2]'."""
        u = self.sweep_units.get(column, "")
        return "%s [%s]" % (column, u) if u and u != "1" else column

    def sweep_layout(self, max_panels=16):
        """How to draw per-point statistics: dict(x=column drawn on the x axis, others=
        the zipped columns noted in the axis label, panel_columns=columns that split the
        panels (grid sweeps of >= 2 parameters), panels=[(title, point indices sorted by
        x)], x_is_index=True when x repeats within a panel (points then drawn at 0..n-1),
        dropped=panels beyond max_panels)."""
        P, K = self.sweep_point.shape
        cols = list(self.sweep_columns)
        varying = [c for k, c in enumerate(cols) if np.ptp(self.sweep_point[:, k]) > 0] \
            if P else []
        x = varying[0] if varying else (cols[0] if cols else None)
        if x is None:
            return dict(x=None, others=[], panel_columns=[], x_is_index=True, dropped=0,
                        panels=[("", list(range(P)))])
        kx = cols.index(x)
        rest = [c for c in varying if c != x]
        if self.sweep_mode == "grid" and rest:
            panel_columns, others = rest, []
        else:
            panel_columns, others = [], rest
        keys = []
        groups = {}
        for p in range(P):
            key = tuple(self.sweep_point[p, cols.index(c)] for c in panel_columns)
            if key not in groups:
                groups[key] = []
                keys.append(key)
            groups[key].append(p)
        panels = []
        x_is_index = False
        for key in sorted(keys):
            pts = sorted(groups[key], key=lambda q: (self.sweep_point[q, kx], q))
            xs = self.sweep_point[pts, kx]
            if len(np.unique(xs)) < len(xs):
                x_is_index = True
                pts = sorted(groups[key])
            title = ", ".join("%s = %s" % (c, fmt_value(v)) for c, v in zip(panel_columns, key))
            panels.append((title, pts))
        dropped = max(0, len(panels) - max_panels)
        return dict(x=x, others=others, panel_columns=panel_columns, panels=panels[:max_panels],
                    x_is_index=x_is_index, dropped=dropped)

    def title(self, what):
        """Figure title: what the figure shows, with the study name and N (and the sweep:
        P points, or the point of a point(p) view)."""
        if self.is_sweep:
            return "%s - study '%s', N = %d samples at each of P = %d points (%s sweep), " \
                "plant %s" % (what, self.name, self.n_samples, self.n_points,
                              self.sweep_mode or "parameter", self.plant)
        if self.point_index is not None:
            return "%s - study '%s', point %d (%s), N = %d, plant %s" % (
                what, self.name, self.point_index, self.point_label(0), self.n_samples,
                self.plant)
        return "%s - study '%s', N = %d, plant %s" % (what, self.name, self.n_samples, self.plant)

    def ok(self, variant):
        """Boolean mask of the samples with status ok (0) ((P x N) on a sweep)."""
        return self.status[variant] == 0

    def n_ok(self, variant):
        return int(np.count_nonzero(self.ok(variant)))

    def n_run(self, variant):
        """Samples that were run (status != 255 not_run)."""
        return int(np.count_nonzero(self.status[variant] != 255))

    def has_metric(self, metric, variant=None):
        vs = [variant] if variant else self.variants
        return any(metric in self.metrics[v] for v in vs)

    def metric(self, variant, metric, ok_only=True):
        """/variants/<v>/metrics/<m> (None if absent); ok_only keeps status-ok samples
        (pooled over the points of a sweep: use point(p) or point_metric there)."""
        a = self.metrics[variant].get(metric)
        if a is None:
            return None
        return a[self.ok(variant)] if ok_only else a

    def point_metric(self, variant, metric, p, ok_only=True):
        """The values of `metric` at sweep point p (successful samples with ok_only)."""
        a = self.metrics[variant].get(metric)
        if a is None:
            return None
        a = a[p] if self.is_sweep else a
        if ok_only:
            st = self.status[variant][p] if self.is_sweep else self.status[variant]
            a = a[st == 0]
        return a

    def summary_rows(self, variant, metric):
        """Rows of /variants/<v>/summary for `metric` (structured array; empty if none)."""
        s = self.summary.get(variant)
        if s is None or s.dtype.names is None or "metric" not in s.dtype.names:
            return np.zeros(0)
        names = np.array([_text(x) for x in s["metric"]])
        return s[names == metric]

    def label(self, metric):
        """'pos_rms [m]' (units from the file)."""
        u = self.units.get(metric, "")
        return "%s [%s]" % (metric, u) if u and u != "1" else metric

    def sampled_parameters(self, skip=("index", "seed")):
        """Names of the sampled parameters that vary (constant columns left out)."""
        out = []
        for p, a in self.samples.items():
            if p in skip:
                continue
            good = a[np.isfinite(a)]
            if len(good) >= 2 and np.ptp(good) > 0:
                out.append(p)
        return out

    def failure_counts(self, variant):
        """{status name: count} of the failed statuses (count_<status> attrs, else counted;
        summed over the points of a sweep)."""
        fa = self.failures.get(variant, {})
        t = self.failure_table.get(variant)
        out = {}
        for code, name in STATUS_NAMES.items():
            if code == 0 or name == "not_run":
                continue
            key = "count_" + name
            if key in fa:
                out[name] = int(fa[key])
            elif t is not None and name in t["counts"]:
                out[name] = int(np.sum(t["counts"][name]))
            else:
                out[name] = int(np.count_nonzero(self.status[variant] == code))
        return out

    def failure_rate(self, variant):
        """(rate, Wilson 95 % lo, hi) from the failures attrs (NaN if absent; on a sweep
        use failure_rates())."""
        fa = self.failures.get(variant, {})
        return tuple(float(fa.get(k, float("nan")))
                     for k in ("failure_rate", "failure_ci_lo", "failure_ci_hi"))

    def failure_rates(self, variant):
        """(rate, Wilson 95 % lo, hi) per point, each an array of length P."""
        t = self.failure_table[variant]
        return t["rate"], t["ci_lo"], t["ci_hi"]

    def config_value(self, section, key):
        """A value of the resolved config (str), or None."""
        section_now = None
        for line in self.config.splitlines():
            line = line.split(";")[0].split("#")[0].strip()
            if line.startswith("[") and line.endswith("]"):
                section_now = line[1:-1].strip()
            elif section_now == section and "=" in line:
                k, v = line.split("=", 1)
                if k.strip() == key:
                    return v.strip()
        return None


def fmt_value(x, digits=4):
    """A parameter value for labels: '2', '0.25', '1.2e-05', 'nan'."""
    x = float(x)
    if not math.isfinite(x):
        return str(x)
    return "%.*g" % (digits, x)


class Margin:
    """One `quadmc margin` file: the largest value of `parameter` in [range_lo, range_hi]
    at which `criterion` holds, per variant (bisection on paired samples).

    attrs (root), name, parameter, range_lo, range_hi, criterion, tol, n_samples, variants;
    results[v]: dict(outcome = found | holds_everywhere | fails_everywhere, margin,
    bracket_lo, bracket_hi, and per evaluation (in evaluation order) arrays value,
    statistic, holds (bool), failure_rate, failure_ci_lo, failure_ci_hi, n_run).
    """

    OUTCOMES = ("found", "holds_everywhere", "fails_everywhere")
    ARRAYS = ("value", "statistic", "holds", "failure_rate", "failure_ci_lo", "failure_ci_hi",
              "n_run")

    def __init__(self, path, attrs, variants, results):
        self.path = path
        self.attrs = attrs
        self.variants = variants
        self.results = results
        self.name = str(attrs.get("study_name", os.path.splitext(os.path.basename(path))[0]))
        self.parameter = str(attrs.get("parameter", "parameter"))
        self.range_lo = float(attrs.get("range_lo", float("nan")))
        self.range_hi = float(attrs.get("range_hi", float("nan")))
        self.criterion = str(attrs.get("criterion", ""))
        self.tol = float(attrs.get("tol", float("nan")))
        self.n_samples = int(attrs.get("n_samples", 0))

    @classmethod
    def load(cls, path):
        """Reads a margin file; StudyError unless it has a /margin group."""
        if not os.path.isfile(path):
            raise StudyError("%s: no such file" % path)
        try:
            f = h5py.File(path, "r")
        except Exception as e:
            raise StudyError("%s: not an HDF5 file (%s)" % (path, e)) from None
        with f:
            if "margin" not in f or not isinstance(f["margin"], h5py.Group):
                raise StudyError("%s: not a `quadmc margin` file (no /margin group)" % path)
            attrs = {k: Study._attr(v) for k, v in f.attrs.items()}
            listed = [v.strip() for v in str(attrs.get("variants", "")).split(",") if v.strip()]
            present = list(f["margin"].keys())
            variants = [v for v in listed if v in f["margin"]] + \
                [v for v in present if v not in listed]
            if not variants:
                raise StudyError("%s: the margin file has no variants" % path)
            results = {}
            for v in variants:
                g = f["margin"][v]
                r = {k: Study._attr(a) for k, a in g.attrs.items()}
                r["outcome"] = str(r.get("outcome", ""))
                for k in ("margin", "bracket_lo", "bracket_hi"):
                    r[k] = float(r.get(k, float("nan")))
                for k in cls.ARRAYS:
                    a = np.asarray(g[k][()]).ravel() if k in g else np.full(0, np.nan)
                    r[k] = a.astype(bool) if k == "holds" else a.astype(float)
                n = len(r["value"])
                for k in cls.ARRAYS:
                    if len(r[k]) != n:
                        raise StudyError("%s: /margin/%s/%s has %d entries, value has %d"
                                         % (path, v, k, len(r[k]), n))
                results[v] = r
        return cls(path, attrs, variants, results)

    def criterion_parts(self):
        """(statistic, operator, threshold) of the criterion, e.g. ('failure_rate', '<=',
        0.05); (criterion, '', NaN) if it does not parse."""
        import re
        m = re.match(r"^\s*(.+?)\s*(<=|>=|<|>)\s*([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?)\s*$",
                     self.criterion)
        if not m:
            return self.criterion, "", float("nan")
        return m.group(1), m.group(2), float(m.group(3))

    def evaluation_at(self, variant, value):
        """Index of the evaluation of `variant` at `value` (nearest; None if none)."""
        vals = self.results[variant]["value"]
        if not len(vals) or not np.isfinite(value):
            return None
        i = int(np.nanargmin(np.abs(vals - value)))
        span = abs(self.range_hi - self.range_lo) or 1.0
        return i if abs(vals[i] - value) <= 1e-9 * span else None

    def title(self, what):
        return "%s - margin study '%s', N = %d paired samples per evaluation, criterion " \
            "'%s', %s in [%s, %s], tol %s" % (what, self.name, self.n_samples, self.criterion,
                                              self.parameter, fmt_value(self.range_lo),
                                              fmt_value(self.range_hi), fmt_value(self.tol))


class Sensitivity:
    """The /sensitivity group of a `quadmc sensitivity` study file: Sobol indices (Jansen
    estimators on a Saltelli design, 95 % CIs from R independently shifted replicates of
    the design, or percentile-bootstrap ones with one replicate) per variant and metric.

    n_base (N base points per replicate), parameters (the k names, in file order),
    interval ("replicates" or "bootstrap"; files without the attribute: "bootstrap"),
    replicates (R), bootstrap (resamples, 0: none), cost (R N (k + 2) simulations per
    variant), variants (those with a group:
    `order` first, then the others), metrics (union over the variants; pos_rms,
    pos_tail_max, failure first); results[v][m]: dict of float arrays of length k,
    aligned to `parameters`: s1, s1_ci_lo, s1_ci_hi, st, st_ci_lo, st_ci_hi (NaN where
    undefined) and n_rows (base rows used); problems: what load() had to repair (notes).
    """

    FIELDS = ("s1", "s1_ci_lo", "s1_ci_hi", "st", "st_ci_lo", "st_ci_hi")
    FIRST_METRICS = ("pos_rms", "pos_tail_max", "failure")

    def __init__(self, path, n_base, parameters, bootstrap, cost, variants, metrics, results,
                 problems=(), interval="bootstrap", replicates=1):
        self.path = path
        self.n_base = int(n_base)
        self.parameters = list(parameters)
        self.bootstrap = int(bootstrap)
        self.interval = str(interval)
        self.replicates = int(replicates)
        self.cost = int(cost)
        self.variants = list(variants)
        self.metrics = list(metrics)
        self.results = results
        self.problems = list(problems)

    @staticmethod
    def _names(value):
        """The `parameters` attribute as a list of str (an array of strings, or one
        comma-separated string)."""
        a = np.asarray(value)
        if a.ndim == 0:
            return [t.strip() for t in _text(a).split(",") if t.strip()]
        return [_text(x) for x in a.ravel()]

    @classmethod
    def load(cls, path, order=()):
        """Reads /sensitivity of a study file: None when the file has no such group,
        StudyError when it is malformed (no parameters, a dataset without the fields)."""
        with h5py.File(path, "r") as f:
            if "sensitivity" not in f:
                return None
            g = f["sensitivity"]
            if not isinstance(g, h5py.Group):
                raise StudyError("%s: /sensitivity is not a group" % path)
            params = cls._names(g.attrs["parameters"]) if "parameters" in g.attrs else []
            if not params:
                raise StudyError("%s: /sensitivity has no 'parameters' attribute" % path)
            k = len(params)
            n_base = int(np.asarray(g.attrs.get("base_samples", 0)))
            bootstrap = int(np.asarray(g.attrs.get("bootstrap", 0)))
            interval = _text(np.asarray(g.attrs["interval"])) if "interval" in g.attrs \
                else "bootstrap"
            replicates = int(np.asarray(g.attrs.get("replicates", 1)))
            cost = int(np.asarray(g.attrs.get("cost", replicates * n_base * (k + 2))))
            present = [v for v in g.keys() if isinstance(g[v], h5py.Group)]
            variants = [v for v in order if v in present] + \
                [v for v in present if v not in order]
            results, problems, seen = {}, [], []
            for v in variants:
                results[v] = {}
                for m, d in g[v].items():
                    if not isinstance(d, h5py.Dataset):
                        continue
                    rows = np.asarray(d[()])
                    names = rows.dtype.names or ()
                    lacking = [c for c in cls.FIELDS + ("n_rows",) if c not in names]
                    if lacking:
                        raise StudyError("%s: /sensitivity/%s/%s lacks the fields %s"
                                         % (path, v, m, ", ".join(lacking)))
                    rows = rows.ravel()
                    if "parameter" in names:
                        labels = [_text(x) for x in rows["parameter"]]
                        if labels != params:
                            problems.append("/sensitivity/%s/%s: rows %s, attribute "
                                            "parameters %s (matched by name)"
                                            % (v, m, ", ".join(labels), ", ".join(params)))
                        index = [labels.index(p) if p in labels else None for p in params]
                    elif len(rows) == k:
                        index = list(range(k))
                    else:
                        raise StudyError("%s: /sensitivity/%s/%s has %d rows for %d "
                                         "parameters" % (path, v, m, len(rows), k))
                    r = {}
                    for c in cls.FIELDS + ("n_rows",):
                        col = np.asarray(rows[c], dtype=float)
                        r[c] = np.array([np.nan if i is None else col[i] for i in index])
                    results[v][m] = r
                    if m not in seen:
                        seen.append(m)
            metrics = [m for m in cls.FIRST_METRICS if m in seen] + \
                sorted(m for m in seen if m not in cls.FIRST_METRICS)
        return cls(path, n_base, params, bootstrap, cost, variants, metrics, results,
                   problems, interval, replicates)

    def ci_label(self):
        """How the file's 95 % CIs were computed, for titles and legends."""
        if self.interval == "replicates":
            return "95 %% CI of %d replicates" % self.replicates
        return "bootstrap 95 % CI"

    def defined(self, variant, metric):
        """Boolean (k): parameters of `variant` with a finite S1 or ST for `metric`."""
        r = self.results.get(variant, {}).get(metric)
        if r is None:
            return np.zeros(len(self.parameters), dtype=bool)
        return np.isfinite(r["s1"]) | np.isfinite(r["st"])


def apply_style():
    """The common rcParams of every quadmc plot."""
    matplotlib.rcParams.update({
        "figure.dpi": DPI,
        "savefig.dpi": DPI,
        "font.size": 9,
        "axes.titlesize": 9,
        "axes.labelsize": 9,
        "legend.fontsize": 8,
        "xtick.labelsize": 8,
        "ytick.labelsize": 8,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "axes.formatter.useoffset": False,
        "axes.formatter.limits": (-3, 4),
        "lines.solid_capstyle": "butt",
        "legend.framealpha": 0.85,
        "svg.fonttype": "none",       # SVG text as <text> (editable, searchable)
        "svg.hashsalt": "quadmc",     # reproducible SVG element ids
        "pdf.fonttype": 42,           # TrueType in PDFs (editable text, no Type 3)
    })


# --------------------------------------------------------------------------- output options

OUTPUT = OutputOptions()


class LabelError(ValueError):
    """A --labels name that the data does not have (the message names it)."""


def positive_int(text):
    """argparse type: an integer >= 1."""
    import argparse
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError("%r is not an integer" % text) from None
    if value < 1:
        raise argparse.ArgumentTypeError("%d is not positive" % value)
    return value


def parse_labels(text):
    """'a=first,b=second' -> [('a', 'first'), ('b', 'second')] (argparse type of --labels;
    ArgumentTypeError for an entry without '=' or with an empty name or label)."""
    import argparse
    pairs = []
    for item in text.split(","):
        if not item.strip():
            continue
        if "=" not in item:
            raise argparse.ArgumentTypeError("%r: expected NAME=LABEL" % item.strip())
        name, label = item.split("=", 1)
        name, label = name.strip(), label.strip()
        if not name or not label:
            raise argparse.ArgumentTypeError("%r: empty name or label" % item.strip())
        pairs.append((name, label))
    if not pairs:
        raise argparse.ArgumentTypeError("no NAME=LABEL pair in %r" % text)
    return pairs


def add_output_options(ap, labels_help):
    """--format, --dpi, --labels, --no-title on an ArgumentParser (an 'output' group);
    labels_help says which names --labels takes (variants, runs...)."""
    g = ap.add_argument_group("output options")
    g.add_argument("--format", choices=FORMATS, default="png",
                   help="file format of the figures, also their extension (default "
                   "%(default)s; svg keeps text as text, pdf embeds TrueType fonts)")
    g.add_argument("--dpi", type=positive_int, default=DPI, metavar="N",
                   help="resolution in dots per inch: PNG pixels per inch, images "
                   "embedded in SVG/PDF (default %(default)s; 300 for print)")
    g.add_argument("--labels", type=parse_labels, action="append", default=[],
                   metavar="NAME=LABEL[,NAME=LABEL...]", help=labels_help +
                   " Repeatable; a label cannot contain ','; the last of repeated names "
                   "wins.")
    g.add_argument("--no-title", action="store_true",
                   help="leave out the figure titles (for papers whose captions carry "
                   "them); panel titles that tell panels apart ((a), (b), variant, "
                   "zoom window) stay")
    return g


def configure_output(args):
    """Sets OUTPUT from the parsed options of add_output_options(); returns it."""
    labels = {}
    for pairs in args.labels or []:
        labels.update(dict(pairs))
    OUTPUT.__init__(format=args.format, dpi=args.dpi, labels=labels,
                    no_title=args.no_title)
    return OUTPUT


def check_labels(known, what="variant"):
    """LabelError unless every --labels name is in `known` (the message names the
    unknown ones and lists the known)."""
    known = list(known)
    unknown = [n for n in OUTPUT.labels if n not in known]
    if unknown:
        raise LabelError("--labels: unknown %s%s %s (known: %s)"
                         % (what, "s" if len(unknown) > 1 else "",
                            ", ".join("'%s'" % n for n in unknown), ", ".join(known)))


def display_name(name):
    """The --labels display name of a variant or run (the name itself by default)."""
    return OUTPUT.labels.get(name, name)


def display_names(names):
    return [display_name(n) for n in names]


def output_path(path):
    """path with its .png/.svg/.pdf extension (or none) replaced by OUTPUT.format's."""
    root, ext = os.path.splitext(path)
    if ext.lower().lstrip(".") not in FORMATS:
        root = path
    return root + "." + OUTPUT.format


def new_figure(nrows, ncols, title, projection=None, panel_size=PANEL_SIZE, sharex=False):
    """A figure with nrows x ncols panels and a suptitle (wrapped to the figure width;
    none under --no-title: OUTPUT.no_title); returns (fig, flat list of axes)."""
    apply_style()
    w, h = panel_size
    if projection == "3d":
        w, h = max(w, 7.0), max(h, 6.0)
    width = max(MIN_WIDTH, w * ncols)
    lines = []
    if not OUTPUT.no_title:
        for para in title.split("\n"):
            lines += textwrap.wrap(para, width=int(width * 11)) or [""]
    fig = plt.figure(figsize=(width, h * nrows + 0.19 * len(lines) + 0.2))
    title = "\n".join(lines)
    axes = []
    for i in range(nrows * ncols):
        kw = {}
        if projection:
            kw["projection"] = projection
        if sharex and axes and projection is None:
            kw["sharex"] = axes[0]
        axes.append(fig.add_subplot(nrows, ncols, i + 1, **kw))
    fig._quadmc_title = None
    if lines:
        fig._quadmc_title = fig.suptitle(title, fontsize=10, fontweight="bold", y=0.995,
                                         va="top")
    return fig, axes


def figure_caption(fig, text, fontsize=8):
    """A caption (wrapped to the figure width) under the panels; the figure grows by its
    height and save_figure() lays the panels out above it."""
    width = fig.get_figwidth()
    lines = []
    for para in text.split("\n"):
        lines += textwrap.wrap(para, width=int(width * 13.5 * 8.0 / fontsize)) or [""]
    fig.set_figheight(fig.get_figheight() + 0.165 * len(lines) * fontsize / 8.0 + 0.08)
    fig._quadmc_caption = fig.text(0.5, 0.004, "\n".join(lines), ha="center", va="bottom",
                                   fontsize=fontsize, color="0.2")
    return fig._quadmc_caption


def decimate(t, y, max_points=MAX_POINTS):
    """(t, y) reduced to about max_points samples, keeping each bucket's min and max.

    An envelope rather than a stride, so chattering and spikes stay visible; non-finite
    samples are dropped. Short series are returned unchanged (as float arrays).
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    good = np.isfinite(t) & np.isfinite(y)
    if not good.all():
        t, y = t[good], y[good]
    n = len(t)
    if n <= max_points:
        return t, y
    k = int(math.ceil(n / (max_points / 2.0)))
    nb = n // k
    head_y = y[:nb * k].reshape(nb, k)
    imin, imax = head_y.argmin(axis=1), head_y.argmax(axis=1)
    first = np.minimum(imin, imax)
    second = np.maximum(imin, imax)
    rows = np.arange(nb)
    idx = np.empty(2 * nb, dtype=int)
    idx[0::2] = rows * k + first
    idx[1::2] = rows * k + second
    tail = np.arange(nb * k, n)
    if len(tail):
        seg = y[tail]
        extra = np.unique([tail[seg.argmin()], tail[seg.argmax()], n - 1])
        idx = np.concatenate([idx, extra])
    else:
        idx = np.concatenate([idx, [n - 1]])
    idx = np.unique(np.concatenate([[0], idx]))
    return t[idx], y[idx]


def plot_series(ax, t, y, label, reference=False, color=None, max_points=MAX_POINTS, **kw):
    """One time series on ax: solid for a run, dashed (drawn on top) for a reference."""
    td, yd = decimate(t, y, max_points)
    style = dict(REFERENCE_STYLE if reference else RUN_STYLE)
    style.update(kw)
    if color is not None:
        style["color"] = color
    return ax.plot(td, yd, label=label, **style)[0]


def plot_path3d(ax, x, y, z, label, reference=False, color=None, max_points=MAX_POINTS_3D, **kw):
    """A 3-D path (stride-decimated, non-finite samples dropped)."""
    x, y, z = (np.asarray(a, dtype=float) for a in (x, y, z))
    good = np.isfinite(x) & np.isfinite(y) & np.isfinite(z)
    x, y, z = x[good], y[good], z[good]
    step = max(1, int(math.ceil(len(x) / float(max_points))))
    if step > 1:
        idx = np.unique(np.concatenate([np.arange(0, len(x), step), [len(x) - 1]]))
        x, y, z = x[idx], y[idx], z[idx]
    style = dict(REFERENCE_STYLE if reference else RUN_STYLE)
    style.update(kw)
    if color is not None:
        style["color"] = color
    return ax.plot(x, y, z, label=label, **style)[0]


# --------------------------------------------------------------------------- study plots

def variant_colors(variants):
    """{variant: colour}, in study order (tab10, tab20 beyond ten variants)."""
    cmap = plt.get_cmap("tab10" if len(variants) <= 10 else "tab20")
    return {v: cmap(i % cmap.N) for i, v in enumerate(variants)}


LINESTYLES = ("-", "--", "-.", ":")
MARKERS = ("o", "s", "^", "v", "D", "P", "X", "<", ">", "*")


def variant_styles(variants):
    """{variant: dict(color, linestyle, marker)}: colour as variant_colors(), line style and
    marker cycling so that curves or points of variants that coincide stay distinguishable."""
    colors = variant_colors(variants)
    return {v: dict(color=colors[v], linestyle=LINESTYLES[i % len(LINESTYLES)],
                    marker=MARKERS[i % len(MARKERS)]) for i, v in enumerate(variants)}


def finite(values):
    """The finite entries of values as a flat float array."""
    a = np.asarray(values, dtype=float).ravel()
    return a[np.isfinite(a)]


def spans_decades(values, decades=2.0):
    """True when every value is > 0 and max/min exceeds 10**decades (worth a log axis)."""
    a = finite(values)
    if len(a) < 2 or a.min() <= 0:
        return False
    return a.max() / a.min() > 10.0 ** decades


def log_spaced(values, ratio=8.0):
    """True when the distinct values are > 0, span at least `ratio` (max/min) and are more
    evenly spaced in log than in linear terms (a logspace sweep): worth a log axis."""
    a = np.unique(finite(values))
    if len(a) < 3 or a.min() <= 0 or a.max() / a.min() < ratio:
        return len(a) == 2 and a.min() > 0 and a.max() / a.min() >= ratio

    def spread(d):
        return np.std(d) / np.mean(d) if np.mean(d) > 0 else np.inf
    return spread(np.diff(np.log(a))) < spread(np.diff(a))


def value_ticks(ax, values, axis="x", max_ticks=12):
    """Major ticks at the given values (labelled '%g'-style) when there are at most
    max_ticks distinct finite ones; minor tick labels off (log axes)."""
    a = np.unique(finite(values))
    if not len(a) or len(a) > max_ticks:
        return
    target = ax.xaxis if axis == "x" else ax.yaxis
    target.set_major_locator(matplotlib.ticker.FixedLocator(a))
    target.set_major_formatter(matplotlib.ticker.FixedFormatter([fmt_value(v, 3) for v in a]))
    target.set_minor_formatter(matplotlib.ticker.NullFormatter())
    if len(a) > 7 and axis == "x":
        longest = max(len(fmt_value(v, 3)) for v in a)
        if longest * len(a) * 0.075 > ax.get_position().width * ax.figure.get_figwidth():
            for t in ax.get_xticklabels():
                t.set_rotation(30)
                t.set_ha("right")


def dodge(ax, i, n, step=2.5):
    """ax.transData shifted horizontally by (i - (n-1)/2) * step points, so that markers
    and error bars of n series at the same x stay apart (also on log axes)."""
    return matplotlib.transforms.offset_copy(ax.transData, fig=ax.figure,
                                             x=(i - (n - 1) / 2.0) * step, y=0, units="points")


def line_band(ax, x, mid, lo=None, hi=None, label=None, color=None, linestyle="-",
              marker="o", hollow=None, band_alpha=0.12, transform=None, markersize=4.5,
              linewidth=1.4, zorder=3):
    """A line with markers through (x, mid) and a shaded band [lo, hi] (both optional).
    NaN entries leave gaps (line, band and marker); `hollow` (bool array) draws those
    markers unfilled (e.g. statistics of few samples). Returns the line (for legends)."""
    x = np.asarray(x, dtype=float)
    mid = np.asarray(mid, dtype=float)
    kw = {} if transform is None else dict(transform=transform)
    if lo is not None and hi is not None:
        lo = np.asarray(lo, dtype=float)
        hi = np.asarray(hi, dtype=float)
        good = np.isfinite(x) & np.isfinite(lo) & np.isfinite(hi)
        if good.any():
            ax.fill_between(x, np.where(good, lo, np.nan), np.where(good, hi, np.nan),
                            where=good, color=color, alpha=band_alpha, linewidth=0,
                            interpolate=False, zorder=zorder - 1, **kw)
    line = ax.plot(x, mid, color=color, linestyle=linestyle, linewidth=linewidth,
                   label=label, zorder=zorder, **kw)[0]
    hollow = np.zeros(len(x), dtype=bool) if hollow is None else np.asarray(hollow, dtype=bool)
    for mask, face in ((~hollow, color), (hollow, "white")):
        if mask.any():
            ax.plot(x[mask], mid[mask], linestyle="none", marker=marker, markersize=markersize,
                    markerfacecolor=face, markeredgecolor=color, markeredgewidth=1.0,
                    zorder=zorder + 1, **kw)
    if marker:
        line.set_marker(marker)           # the legend shows line and marker
        line.set_markersize(markersize)
        line.set_markevery([])
    return line


def percent_axis(ax, axis="y"):
    """Tick labels as percentages of 1 (0.05 -> 5 %)."""
    (ax.yaxis if axis == "y" else ax.xaxis).set_major_formatter(
        matplotlib.ticker.PercentFormatter(1.0))


def free_inset_box(ax, points_axes, size=(0.42, 0.42), margin=0.03, label_room=(0.09, 0.11)):
    """[x0, y0, w, h] (axes fraction) of the candidate inset position (corners, then edge
    middles) that covers the fewest of points_axes (N x 2, axes-fraction coordinates,
    e.g. from to_axes()); ties go to the earlier candidate. label_room keeps the inset's own
    tick labels (left, below) inside the axes."""
    w, h = size
    pts = np.asarray(points_axes, dtype=float).reshape(-1, 2)
    pts = pts[np.isfinite(pts).all(axis=1)]
    lo_x, lo_y = label_room
    mid_x, mid_y = 0.5 - w / 2 + lo_x / 2, 0.5 - h / 2 + lo_y / 2
    hi_x, hi_y = 1 - margin - w, 1 - margin - h
    candidates = [(lo_x, hi_y), (hi_x, hi_y), (hi_x, lo_y), (lo_x, lo_y), (mid_x, hi_y),
                  (hi_x, mid_y), (mid_x, lo_y), (lo_x, mid_y)]
    best, best_n = None, None
    for x0, y0 in candidates:
        inside = ((pts[:, 0] > x0 - lo_x) & (pts[:, 0] < x0 + w + margin) &
                  (pts[:, 1] > y0 - lo_y) & (pts[:, 1] < y0 + h + margin))
        n = int(inside.sum())
        if best_n is None or n < best_n:
            best, best_n = [x0, y0, w, h], n
    return best


def to_axes(ax, x, y):
    """Data coordinates -> axes fraction (N x 2), for the axes' current limits and scales."""
    xy = np.column_stack([np.asarray(x, dtype=float), np.asarray(y, dtype=float)])
    good = np.isfinite(xy).all(axis=1)
    out = np.full(xy.shape, np.nan)
    if good.any():
        disp = ax.transData.transform(xy[good])
        out[good] = ax.transAxes.inverted().transform(disp)
    return out


def mark_empty(ax, message):
    """Marks ax as intentionally empty (e.g. one panel of small multiples without data):
    writes `message` in its middle; check_nonblank() accepts it as long as another axes
    of the figure shows data."""
    ax.text(0.5, 0.5, message, transform=ax.transAxes, ha="center", va="center",
            fontsize=8, color="0.35", wrap=True)
    ax._quadmc_empty_ok = True


def _headroom(ax, fraction):
    """Raises the top of the y-range by `fraction` of its height (log-aware)."""
    lo, hi = ax.get_ylim()
    if ax.get_yscale() == "log" and lo > 0 and hi > 0:
        ax.set_ylim(lo, hi * (hi / lo) ** fraction)
    else:
        ax.set_ylim(lo, hi + (hi - lo) * fraction)


def set_category_ticks(ax, positions, labels, axis="x"):
    """Category tick labels, slanted when they would collide."""
    longest = max((len(str(l)) for l in labels), default=0)
    slant = axis == "x" and len(labels) * max(longest, 1) * 0.075 > ax.figure.get_figwidth() * 0.8
    if axis == "x":
        ax.set_xticks(positions)
        ax.set_xticklabels(labels, rotation=25 if slant else 0, ha="right" if slant else "center")
    else:
        ax.set_yticks(positions)
        ax.set_yticklabels(labels)


def box_plot(ax, groups, labels, n_total=None, colors=None, log="auto", decades=2.0):
    """One box per group (non-finite values dropped), annotated 'n = k' (or 'n = k/N' with
    n_total) above each box; an empty group keeps its slot and says n = 0.

    log: True, False or "auto" (log y when all values are > 0 and span > `decades` decades).
    Whiskers at 1.5 IQR, outliers as small dots, mean as a white diamond. Returns True if
    the y-axis is logarithmic.
    """
    data = [finite(g) for g in groups]
    positions = np.arange(1, len(data) + 1)
    filled = [i for i, d in enumerate(data) if len(d)]
    if filled:
        bp = ax.boxplot([data[i] for i in filled], positions=positions[filled], widths=0.55,
                        patch_artist=True, showmeans=True, manage_ticks=False,
                        medianprops=dict(color="black", linewidth=1.5),
                        meanprops=dict(marker="D", markerfacecolor="white",
                                       markeredgecolor="black", markersize=4),
                        flierprops=dict(marker=".", markersize=3, alpha=0.6))
        for k, (i, box) in enumerate(zip(filled, bp["boxes"])):
            box.set_facecolor(colors[i] if colors else "tab:blue")
            box.set_alpha(0.55)
            bp["fliers"][k].set_markeredgecolor(colors[i] if colors else "tab:blue")
    use_log = spans_decades(np.concatenate(data) if data else [], decades) if log == "auto" \
        else bool(log)
    if use_log:
        ax.set_yscale("log")
    ax.set_xlim(0.4, len(data) + 0.6)
    set_category_ticks(ax, positions, labels)
    _headroom(ax, 0.10)
    for i, d in enumerate(data):
        text = "n = %d" % len(d) if n_total is None else "n = %d/%d" % (len(d), n_total[i])
        ax.text(positions[i], 0.985, text, transform=ax.get_xaxis_transform(), ha="center",
                va="top", fontsize=7.5,
                bbox=dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor="none",
                          alpha=0.8))
    ax.grid(True, axis="y", which="major", alpha=0.3)
    ax.grid(False, axis="x")
    return use_log


def ecdf(ax, values, n_total=None, label=None, color=None, **kw):
    """Empirical CDF of the finite values as a step line starting at 0.

    n_total (default: the number of finite values) is the denominator: the samples left out
    count at +inf, so the curve tops out at len(values)/n_total. Returns the line, or None
    when there is no finite value.
    """
    x = np.sort(finite(values))
    if not len(x):
        return None
    n = float(n_total if n_total else len(x))
    y = np.arange(1, len(x) + 1) / n
    x = np.concatenate([[x[0]], x])
    y = np.concatenate([[0.0], y])
    style = dict(RUN_STYLE)
    style.update(kw)
    if color is not None:
        style["color"] = color
    return ax.step(x, y, where="post", label=label, **style)[0]


def violin_plot(ax, groups, labels, n_total=None, colors=None, log="auto", decades=2.0,
                reference=None, reference_label=None):
    """One violin per group (non-finite values dropped) with median (white dot) and
    quartiles (thick bar), annotated 'n = k' (or 'n = k/N') like box_plot().

    Each violin is scaled to its own width, so a narrow and a wide distribution stay
    readable side by side. log: True, False or "auto" (positive data spanning more than
    `decades` decades): the violins are then drawn for log10 of the values (the kernel
    density of the logarithm) on an axis labelled in the original values. A constant group
    is drawn as a bar. reference: a value drawn as a dashed horizontal line (legend entry
    reference_label). Returns True if the axis is logarithmic.
    """
    data = [finite(g) for g in groups]
    allv = np.concatenate(data) if data else np.array([])
    use_log = (spans_decades(allv, decades) if log == "auto"
               else bool(log and len(allv) and allv.min() > 0))
    tf = np.log10 if use_log else (lambda a: a)
    positions = np.arange(1, len(data) + 1)
    spread = [i for i, d in enumerate(data) if len(d) >= 2 and np.ptp(d) > 0]
    if spread:
        parts = ax.violinplot([tf(data[i]) for i in spread], positions=positions[spread],
                              widths=0.75, showextrema=False)
        for i, body in zip(spread, parts["bodies"]):
            body.set_facecolor(colors[i] if colors else "tab:blue")
            body.set_edgecolor("black")
            body.set_linewidth(0.6)
            body.set_alpha(0.6)
    for i, d in enumerate(data):
        if not len(d):
            continue
        q1, med, q3 = np.percentile(tf(d), [25, 50, 75])
        if i not in spread:                                   # constant (or single) value
            ax.plot([positions[i] - 0.3, positions[i] + 0.3], [med, med], linewidth=3,
                    color=colors[i] if colors else "tab:blue")
        ax.plot([positions[i], positions[i]], [q1, q3], color="black", linewidth=4,
                solid_capstyle="butt", zorder=3)
        ax.plot([positions[i]], [med], marker="o", markersize=4, color="white",
                markeredgecolor="black", zorder=4)
    if reference is not None and np.isfinite(reference) and (reference > 0 or not use_log):
        ax.axhline(tf(reference), color=REFERENCE_COLOR, linestyle="--", linewidth=1.0,
                   label=reference_label, zorder=1)
    if use_log:
        fmt = matplotlib.ticker.FuncFormatter(lambda v, _pos: "%g" % (10.0 ** v))
        ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
        ax.yaxis.set_major_formatter(fmt)
    ax.set_xlim(0.4, len(data) + 0.6)
    set_category_ticks(ax, positions, labels)
    _headroom(ax, 0.12)
    for i, d in enumerate(data):
        text = "n = %d" % len(d) if n_total is None else "n = %d/%d" % (len(d), n_total[i])
        ax.text(positions[i], 0.985, text, transform=ax.get_xaxis_transform(), ha="center",
                va="top", fontsize=7.5)
    ax.grid(False, axis="x")
    return use_log


def hist_compare(ax, groups, labels, colors=None, bins=30, log="auto", decades=2.0):
    """Overlaid step histograms of several groups on shared bins (non-finite dropped);
    log: True, False or "auto" (log-spaced bins and a log x-axis for positive data spanning
    more than `decades` decades). Groups without finite values are skipped. Returns True if
    the x-axis is logarithmic."""
    data = [finite(g) for g in groups]
    allv = np.concatenate(data) if data else np.array([])
    if not len(allv):
        return False
    use_log = spans_decades(allv, decades) if log == "auto" else bool(log and allv.min() > 0)
    lo, hi = allv.min(), allv.max()
    if use_log:
        edges = np.geomspace(lo, hi, bins + 1)
        ax.set_xscale("log")
    else:
        if hi == lo:
            lo, hi = lo - 0.5 * max(abs(lo), 1e-3), hi + 0.5 * max(abs(hi), 1e-3)
        edges = np.linspace(lo, hi, bins + 1)
    for i, d in enumerate(data):
        if not len(d):
            continue
        ax.hist(d, bins=edges, histtype="step", linewidth=1.5, label=labels[i],
                color=colors[i] if colors else None)
    return use_log


def heat_map(ax, matrix, row_labels, col_labels, vmin=-1.0, vmax=1.0, cmap="RdBu_r",
             fmt="%.2f", annotate=True, row_ticks=True, emphasize=None):
    """A matrix as coloured cells (colour scale fixed to [vmin, vmax], NaN in grey and
    annotated '-'), each cell annotated with its value (in bold where |value| >= emphasize);
    returns the image for colorbar()."""
    m = np.asarray(matrix, dtype=float)
    cm = plt.get_cmap(cmap).copy()
    cm.set_bad("0.85")
    im = ax.imshow(np.ma.masked_invalid(m), cmap=cm, vmin=vmin, vmax=vmax, aspect="auto",
                   interpolation="nearest")
    ax.grid(False)
    ax.set_xticks(np.arange(m.shape[1]))
    ax.set_xticklabels(col_labels, rotation=30, ha="right")
    ax.set_yticks(np.arange(m.shape[0]))
    ax.set_yticklabels(row_labels if row_ticks else [""] * m.shape[0])
    ax.tick_params(length=0)
    if annotate:
        span = max(abs(vmin), abs(vmax)) or 1.0
        size = 7.5 if m.shape[0] <= 20 else 6.5
        for i in range(m.shape[0]):
            for j in range(m.shape[1]):
                v = m[i, j]
                if not np.isfinite(v):
                    ax.text(j, i, "-", ha="center", va="center", fontsize=size, color="0.4")
                    continue
                bold = emphasize is not None and abs(v) >= emphasize
                ax.text(j, i, fmt % v, ha="center", va="center", fontsize=size,
                        color="white" if abs(v) > 0.6 * span else "black",
                        fontweight="bold" if bold else "normal")
    return im


def rankdata(values):
    """Ranks 1..n with ties given their average rank (the 'average' tie method)."""
    a = np.asarray(values, dtype=float)
    order = np.argsort(a, kind="mergesort")
    sa = a[order]
    new = np.concatenate([[True], sa[1:] != sa[:-1]])
    dense = np.cumsum(new)
    counts = np.concatenate([np.nonzero(new)[0], [len(a)]])
    ranks = np.empty(len(a))
    ranks[order] = 0.5 * (counts[dense] + counts[dense - 1] + 1)
    return ranks


def spearman(x, y, min_n=3):
    """(Spearman rank correlation, n) over the pairs where both are finite; NaN if fewer
    than min_n pairs or either side is constant."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    good = np.isfinite(x) & np.isfinite(y)
    n = int(good.sum())
    if n < min_n:
        return float("nan"), n
    rx, ry = rankdata(x[good]), rankdata(y[good])
    rx -= rx.mean()
    ry -= ry.mean()
    den = math.sqrt(float((rx * rx).sum() * (ry * ry).sum()))
    if den == 0:
        return float("nan"), n
    return float((rx * ry).sum() / den), n


def shared_legend(fig, ax, ncol=None, extra=()):
    """One legend for the whole figure, placed below the suptitle by save_figure(): the
    labelled artists of ax, then `extra` (handle, label) pairs (e.g. proxy artists that
    explain bands or marker styles). Columns are reduced until it fits the figure width."""
    handles, labels = ax.get_legend_handles_labels()
    for h, l in extra:
        handles.append(h)
        labels.append(l)
    if not handles:
        return
    ncol = ncol or len(handles)
    renderer = fig.canvas.get_renderer()
    while True:
        legend = fig.legend(handles, labels, loc="upper center", ncol=ncol, frameon=False,
                            bbox_to_anchor=(0.5, 0.9))
        if ncol == 1 or legend.get_window_extent(renderer).width <= 0.98 * fig.bbox.width:
            break
        legend.remove()
        ncol -= 1
    fig._quadmc_legend = legend


def finish_axes(ax, xlabel, ylabel, title=None, legend=True, zlabel=None, legend_loc="best"):
    """Axis labels (with units), optional panel title and legend."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if zlabel is not None:
        ax.set_zlabel(zlabel)
    if title:
        ax.set_title(title)
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(loc=legend_loc)


def _line_has_data(line):
    if hasattr(line, "get_data_3d"):
        arrays = line.get_data_3d()
    else:
        arrays = line.get_data()
    arrays = [np.asarray(a, dtype=float) for a in arrays]
    if not arrays or len(arrays[0]) < 2:
        return False
    good = np.ones(len(arrays[0]), dtype=bool)
    for a in arrays:
        good &= np.isfinite(a)
    return int(good.sum()) >= 2


def _collection_has_data(coll):
    if isinstance(coll, matplotlib.collections.PathCollection):   # scatter: the offsets
        off = np.asarray(coll.get_offsets(), dtype=float).reshape(-1, 2)
        return bool(np.isfinite(off).all(axis=1).any())
    for path in coll.get_paths():
        v = np.asarray(path.vertices, dtype=float)
        if len(v) >= 2 and np.isfinite(v).all():
            return True
    return False


def _patch_has_data(patch):
    v = np.asarray(patch.get_verts(), dtype=float)
    return len(v) >= 2 and bool(np.isfinite(v).all())


def _image_has_data(image):
    return bool(np.isfinite(np.ma.filled(np.ma.asarray(image.get_array(), dtype=float),
                                         np.nan)).any())


def axes_has_data(ax):
    """True when ax shows data: a line with >= 2 finite points, a scatter point, a
    collection or patch (bars, histograms, error bars) with finite coordinates, or an image
    with a finite cell."""
    return (any(_line_has_data(line) for line in ax.get_lines())
            or any(_collection_has_data(c) for c in ax.collections)
            or any(_patch_has_data(p) for p in ax.patches)
            or any(_image_has_data(im) for im in ax.images))


def check_nonblank(fig, name="figure"):
    """Raises ValueError unless every axes of fig (colorbars aside) shows data
    (axes_has_data: lines with >= 2 finite points, scatter points, bars, images...);
    axes marked by mark_empty() may be empty when another one shows data."""
    shown = 0
    for i, ax in enumerate(fig.axes):
        if ax.get_label() == "<colorbar>":
            continue
        if axes_has_data(ax):
            shown += 1
        elif not getattr(ax, "_quadmc_empty_ok", False):
            raise ValueError("%s: axes %d (%r) shows no finite data"
                             % (name, i, ax.get_title()))
    if not shown:
        raise ValueError("%s: no axes shows finite data" % name)


def _layout(fig):
    """tight_layout below the suptitle and the shared legend and above the caption
    (measured, not guessed)."""
    renderer = fig.canvas.get_renderer()
    height = fig.bbox.height
    pad = 4.0 / height
    top = 1.0
    title = getattr(fig, "_quadmc_title", None)
    if title is not None:
        top = title.get_window_extent(renderer).y0 / height - pad
    legend = getattr(fig, "_quadmc_legend", None)
    if legend is not None:
        legend.set_bbox_to_anchor((0.5, top), transform=fig.transFigure)
        top = legend.get_window_extent(renderer).y0 / height - pad
    bottom = 0.0
    caption = getattr(fig, "_quadmc_caption", None)
    if caption is not None:
        bottom = caption.get_window_extent(renderer).y1 / height + pad
    try:
        fig.tight_layout(rect=(0, bottom, 1, top))
        # tight_layout leaves a generous band under rect's top: close it up to the title
        y1 = max(ax.get_tightbbox(renderer).y1 for ax in fig.axes) / height
        new_top = fig.subplotpars.top + (top - pad - y1)
        if fig.subplotpars.bottom < new_top <= 1.0:
            fig.subplots_adjust(top=new_top)
    except Exception:
        pass


# Files the running script reads (set by its main): no output may replace one of them.
INPUTS = []


class OutputPathError(OSError):
    """An output path the scripts refuse; exit_code 2 (an input of the command) or 3 (not
    a regular file quadmc may replace)."""

    def __init__(self, exit_code, message):
        super().__init__(message)
        self.exit_code = exit_code


def check_output(path):
    """Raises OutputPathError unless `path` is absent or a regular file with one link that
    is none of INPUTS: never a symbolic link, a directory, a device or FIFO."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        st = None
    if st is not None:
        if stat.S_ISLNK(st.st_mode):
            raise OutputPathError(3, "%s is a symbolic link (refused: write to the file it "
                                  "names, or remove the link)" % path)
        if not stat.S_ISREG(st.st_mode):
            raise OutputPathError(3, "%s is not a regular file" % path)
        if st.st_nlink > 1:
            raise OutputPathError(3, "%s has other hard links (refused: replacing it would "
                                  "leave them on the old data)" % path)
        for name in INPUTS:
            try:
                s = os.stat(name)
            except OSError:
                continue
            if (s.st_dev, s.st_ino) == (st.st_dev, st.st_ino):
                raise OutputPathError(2, "%s is the input %s (refused: it would be "
                                      "overwritten)" % (path, name))


def write_output(path, write, binary=True):
    """The scripts' one output rule, as quadmc's own (docs/design.md, "The one output
    discipline"): check_output(path), then write(f) fills a fresh temporary of the target
    directory (created exclusively by mkstemp: never an existing name, never through a
    link), which is renamed over `path` only when complete, and removed on any error.
    Raises OutputPathError or OSError; the file at `path` is untouched then."""
    check_output(path)
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".partial",
                               dir=d)
    try:
        with os.fdopen(fd, "wb" if binary else "w",
                       **({} if binary else {"encoding": "utf-8"})) as f:
            write(f)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return path


def save_figure(fig, path):
    """Checks fig is non-blank, writes it (tight layout) in the format of path's extension
    (png, svg or pdf; PNG for another one) at OUTPUT.dpi and closes it. Callers pass
    output_path(...) to follow --format. SVG and PDF carry no creation date, so that the
    same figure gives the same file."""
    check_nonblank(fig, os.path.basename(path))
    _layout(fig)
    fmt = os.path.splitext(path)[1].lower().lstrip(".")
    fmt = fmt if fmt in FORMATS else "png"
    metadata = {"svg": {"Date": None}, "pdf": {"CreationDate": None}}.get(fmt)
    try:
        write_output(path, lambda f: fig.savefig(f, dpi=OUTPUT.dpi, format=fmt,
                                                 metadata=metadata))
    except OSError as e:
        print("%s: cannot write %s: %s" % (os.path.basename(sys.argv[0]), path,
                                           e.strerror or e), file=sys.stderr)
        sys.exit(getattr(e, "exit_code", 3))
    finally:
        plt.close(fig)
    return path


if __name__ == "__main__":
    if len(sys.argv) == 2 and sys.argv[1] == "--check":
        sys.exit(0 if check_modules() else 1)
    print("usage: %s --check   (do numpy, h5py and matplotlib import?)" % sys.argv[0],
          file=sys.stderr)
    sys.exit(2)
