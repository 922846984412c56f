"""Shared plotting helpers for quadmc traces (`quadmc simulate` HDF5 output).

Used by scripts/figures.py (the dissertation's figures) and by later study-plot scripts:

    import quadmc_plot as qp
    qp.require_modules()                   # exits 1 with the apt-get hint if something is missing
    tr = qp.Trace.load("run.h5")           # tr.t, tr["euler"], tr.column("euler", 0), tr.status_name
    fig, axes = qp.new_figure(2, 1, "Fig. 7.5: x")
    qp.plot_series(axes[0], tr.t, tr.column("x", 0), label="tanh(10x)")
    qp.plot_series(axes[0], tr.t, ref, label="reference", reference=True)   # dashed
    qp.finish_axes(axes[0], "t [s]", "x [-]")
    qp.save_figure(fig, "fig.png")         # refuses to write a figure with an empty axes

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
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3-D projection)
except Exception:  # pragma: no cover - reported by check_modules()
    np = h5py = matplotlib = plt = None


STATUS_NAMES = {0: "ok", 1: "diverged", 2: "overturned", 3: "singular", 4: "nonfinite", 5: "error"}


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


def check_nonblank(fig, name="figure"):
    """Raises ValueError unless every axes of fig has a line with >= 2 finite points."""
    for i, ax in enumerate(fig.axes):
        if ax.get_label() == "<colorbar>":
            continue
        if not any(_line_has_data(line) for line in ax.get_lines()):
            raise ValueError("%s: axes %d (%r) has no line with finite data"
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
