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

Only numpy, h5py and matplotlib (Debian: python3-numpy python3-h5py python3-matplotlib) are
needed; matplotlib runs with the non-interactive Agg backend. `python3 quadmc_plot.py --check`
reports whether they import.
"""

import importlib
import math
import os
import sys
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
    import matplotlib.ticker  # noqa: F401  (violin_plot)
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3-D projection)
except Exception:  # pragma: no cover - reported by check_modules()
    np = h5py = matplotlib = plt = None


STATUS_NAMES = {0: "ok", 1: "diverged", 2: "overturned", 3: "singular", 4: "nonfinite", 5: "error",
                255: "not_run"}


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


class Study:
    """One `quadmc run` study file, read into memory (a few MB even for large studies).

    attrs: root attributes (str, or int/float for numeric ones); name, n_samples, plant,
    reference, variants (list, in study order), complete (bool), config (the resolved INI);
    status[v]: uint8 (N); metrics[v][m]: float64 (N) or (N x 3); units[m], definitions[m];
    samples[p]: float64 (N) for every /samples dataset (index and seed included),
    sample_attrs[p]: dict (distribution, unit); failures[v]: the /variants/<v>/failures attrs.
    """

    def __init__(self, path, attrs, variants, status, metrics, units, definitions, samples,
                 sample_attrs, failures):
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
        self.name = str(attrs.get("study_name", os.path.splitext(os.path.basename(path))[0]))
        self.n_samples = int(attrs.get("n_samples", len(next(iter(status.values()), []))))
        self.plant = str(attrs.get("plant", ""))
        self.reference = str(attrs.get("reference", "")) or (variants[0] if variants else "")
        self.complete = str(attrs.get("complete", "0")) == "1"
        self.config = str(attrs.get("config", ""))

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
            status, metrics, failures = {}, {}, {}
            units, definitions = {}, {}
            for v in variants:
                g = f["variants"][v]
                if "status" not in g:
                    raise StudyError("%s: /variants/%s has no status dataset" % (path, v))
                status[v] = np.asarray(g["status"][()]).astype(np.uint8)
                metrics[v] = {}
                if "metrics" in g:
                    for m, d in g["metrics"].items():
                        metrics[v][m] = np.asarray(d[()], dtype=float)
                        units.setdefault(m, _text(d.attrs.get("units", "")))
                        definitions.setdefault(m, _text(d.attrs.get("definition", "")))
                failures[v] = ({k: cls._attr(a) for k, a in g["failures"].attrs.items()}
                               if "failures" in g else {})
            samples, sample_attrs = {}, {}
            if "samples" in f:
                for p, d in f["samples"].items():
                    samples[p] = np.asarray(d[()], dtype=float)
                    sample_attrs[p] = {k: _text(a) for k, a in d.attrs.items()}
        return cls(path, attrs, variants, status, metrics, units, definitions, samples,
                   sample_attrs, failures)

    def title(self, what):
        """Figure title: what the figure shows, with the study name and N."""
        return "%s - study '%s', N = %d, plant %s" % (what, self.name, self.n_samples, self.plant)

    def ok(self, variant):
        """Boolean mask of the samples with status ok (0)."""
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
        """/variants/<v>/metrics/<m> (None if absent); ok_only keeps status-ok samples."""
        a = self.metrics[variant].get(metric)
        if a is None:
            return None
        return a[self.ok(variant)] if ok_only else a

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
        """{status name: count} of the failed statuses (count_<status> attrs, else counted)."""
        fa = self.failures.get(variant, {})
        out = {}
        for code, name in STATUS_NAMES.items():
            if code == 0 or name == "not_run":
                continue
            key = "count_" + name
            out[name] = int(fa[key]) if key in fa else \
                int(np.count_nonzero(self.status[variant] == code))
        return out

    def failure_rate(self, variant):
        """(rate, Wilson 95 % lo, hi) from the failures attrs (NaN if absent)."""
        fa = self.failures.get(variant, {})
        return tuple(float(fa.get(k, float("nan")))
                     for k in ("failure_rate", "failure_ci_lo", "failure_ci_hi"))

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
    })


def new_figure(nrows, ncols, title, projection=None, panel_size=PANEL_SIZE, sharex=False):
    """A figure with nrows x ncols panels and a suptitle (wrapped to the figure width);
    returns (fig, flat list of axes)."""
    apply_style()
    w, h = panel_size
    if projection == "3d":
        w, h = max(w, 7.0), max(h, 6.0)
    width = max(MIN_WIDTH, w * ncols)
    lines = []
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
    fig._quadmc_title = fig.suptitle(title, fontsize=10, fontweight="bold", y=0.995, va="top")
    return fig, axes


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
    """Ranks 1..n with ties given their average rank (scipy.stats.rankdata 'average')."""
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


def shared_legend(fig, ax, ncol=None):
    """One legend for the whole figure, placed below the suptitle by save_figure()."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        fig._quadmc_legend = fig.legend(handles, labels, loc="upper center",
                                        ncol=ncol or len(handles), frameon=False,
                                        bbox_to_anchor=(0.5, 0.9))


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
    (axes_has_data: lines with >= 2 finite points, scatter points, bars, images...)."""
    for i, ax in enumerate(fig.axes):
        if ax.get_label() == "<colorbar>":
            continue
        if not axes_has_data(ax):
            raise ValueError("%s: axes %d (%r) shows no finite data"
                             % (name, i, ax.get_title()))


def _layout(fig):
    """tight_layout below the suptitle and the shared legend (measured, not guessed)."""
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
    try:
        fig.tight_layout(rect=(0, 0, 1, top))
        # tight_layout leaves a generous band under rect's top: close it up to the title
        y1 = max(ax.get_tightbbox(renderer).y1 for ax in fig.axes) / height
        new_top = fig.subplotpars.top + (top - pad - y1)
        if fig.subplotpars.bottom < new_top <= 1.0:
            fig.subplots_adjust(top=new_top)
    except Exception:
        pass


def save_figure(fig, path):
    """Checks fig is non-blank, writes it as PNG (tight layout) and closes it."""
    check_nonblank(fig, os.path.basename(path))
    _layout(fig)
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=DPI, format="png")
    plt.close(fig)
    os.replace(tmp, path)
    return path


if __name__ == "__main__":
    if len(sys.argv) == 2 and sys.argv[1] == "--check":
        sys.exit(0 if check_modules() else 1)
    print("usage: %s --check   (do numpy, h5py and matplotlib import?)" % sys.argv[0],
          file=sys.stderr)
    sys.exit(2)
