"""quadmc from Python: Monte Carlo robustness studies of quadrotor trajectory-tracking
controllers (docs/design.md, "Python module").

The functions drive the same C++ library as the ``quadmc`` command line (nothing of the
engine is re-implemented here), so results are bit-identical to the CLI's::

    import quadmc
    sim = quadmc.simulate("experiments/default.ini", variant="rteel+asbs2")
    study = quadmc.run("experiments/ci_smoke.ini", samples=20, out="/tmp/smoke.h5")
    df = study.samples()          # tidy: one row per (variant, point, sample)

Errors raise ``quadmc.ConfigError`` (a ValueError; the CLI's exit 2) or
``quadmc.OutputError`` (an OSError; exit 3) with the CLI's message.
"""

import math
import os
import sys
import warnings
from numbers import Integral, Real

from . import _quadmc
from ._quadmc import ConfigError, OutputError

__version__ = _quadmc.__version__
__all__ = [
    "Cancelled",
    "ConfigError",
    "OutputError",
    "Simulation",
    "Study",
    "keys",
    "load_plugin",
    "register_cfunc",
    "register_controller",
    "open",
    "run",
    "simulate",
    "variants",
]


def load_plugin(path):
    """Loads a controller plug-in (a shared object made against quadmc/plugin.h;
    docs/plugins.md): its controller becomes a quadrotor variant of its name, its
    parameters the config keys gains.<name>.<param>, for every later simulate() and run()
    of this process. Loading the same file again is a no-op. Returns its name, absolute
    path, SHA-256 and ABI version. Raises ConfigError naming the file and the problem."""
    return _quadmc.load_plugin(str(path))


# Layout of the plug-in ABI's structs as arrays of doubles (include/quadmc/plugin.h), for
# numba cfuncs (carray(obs, OBS_SIZE)): quadmc_observation, quadmc_command's doubles,
# quadmc_setup.
OBS_T, OBS_P, OBS_V, OBS_R, OBS_W = 0, 1, 4, 7, 16
REF_P, REF_V, REF_A, REF_J, REF_S, REF_YAW, REF_YAW_RATE, REF_YAW_ACC = (
    19, 22, 25, 28, 31, 34, 35, 36)
OBS_SIZE = 37
CMD_THRUST, CMD_TORQUE, CMD_ATTITUDE_ERROR, CMD_GAIN, CMD_SIZE = 0, 1, 4, 5, 8
SETUP_MASS, SETUP_INERTIA, SETUP_GRAVITY, SETUP_DT, SETUP_SIZE = 0, 1, 4, 5, 6


def _identity(*fns):
    """What identifies a Python controller's code (its SHA-256 goes into the config):
    a cfunc's LLVM IR, else a function's or class's source, else its qualified name."""
    import inspect
    parts = []
    for f in fns:
        if f is None:
            continue
        if hasattr(f, "inspect_llvm"):
            parts.append(f.inspect_llvm())
            continue
        try:
            parts.append(inspect.getsource(f))
        except (OSError, TypeError):
            parts.append(getattr(f, "__qualname__", repr(f)))
    return "\n".join(parts)


def register_cfunc(name, compute, init=None, state_size=0, params=(), description=""):
    """Registers a numba @cfunc (or any C function address) with the ABI's signatures as
    the quadrotor variant `name` (docs/plugins.md, "Python controllers"):

        compute: int32(CPointer(float64) state, CPointer(float64) params,
                       CPointer(float64) obs, CPointer(float64) out)
        init:    int32(CPointer(float64) state, CPointer(float64) params,
                       CPointer(float64) setup, voidptr message)      (optional)

    obs, out and setup are the ABI's structs read as doubles (OBS_*, CMD_*, SETUP_*
    offsets); state is state_size zeroed bytes per run; params are (name, default, min,
    max[, unit[, doc]]) tuples, config keys gains.<name>.<param>. quadmc calls the
    function directly, without the GIL, on every thread: C speed. Returns the
    registration (name, path label, SHA-256 of the cfunc's LLVM IR, ABI version)."""
    def address(f):
        return int(f.address) if hasattr(f, "address") else int(f)
    return _quadmc.register_cfunc(str(name), address(compute),
                                  0 if init is None else address(init), int(state_size),
                                  [tuple(p) for p in params], str(description),
                                  _identity(compute, init))


def register_controller(name, factory, params=(), description=""):
    """Registers a Python controller as the quadrotor variant `name`: factory(setup,
    params) is called once per run (setup: mass_kg, inertia_kgm2, gravity_m_s2, dt_s;
    params: the gains.<name>.* values as an array) and returns an object whose
    compute(obs, ref) -> (thrust_n, tx, ty, tz) is called every control period with obs =
    [t, p(3), v(3), R_IB row-major (9), w(3)] and ref = [p, v, a, jerk, snap (3 each),
    yaw, yaw rate, yaw acceleration] (NED, SI). A Python exception is that sample's
    status `error` with its message. Each call holds the GIL: threads serialize on it,
    so expect Python speed (tens of thousands of steps per second), not C speed; a numba
    cfunc (register_cfunc) is the fast path."""
    return _quadmc.register_controller(str(name), factory, [tuple(p) for p in params],
                                       str(description), _identity(factory))


def variants(plant=None):
    """Controller variants: a dict plant -> list of names, or the list of one plant."""
    v = _quadmc.variants()
    if plant is None:
        return v
    if plant not in v:
        raise ConfigError(f"plant '{plant}' is not one of {', '.join(v)}")
    return v[plant]


def keys():
    """Every config key ``quadmc list`` prints: a list of dicts with key, default, unit,
    doc and choices (the [study] and sweep.mode settings first)."""
    return _quadmc.keys()


def _value_text(v):
    if isinstance(v, bool) or type(v).__name__ == "bool_":  # numpy.bool_ too
        return "true" if v else "false"
    if isinstance(v, Integral):  # int and numpy integers
        return str(int(v))
    if isinstance(v, Real):
        return repr(float(v))  # shortest text that reads back to the same double
    if isinstance(v, (list, tuple)):
        return ", ".join(_value_text(x) for x in v)
    return str(v)


def _sets(set):
    """`set` as a dict {key: value} or a list of 'key=value' strings -> list of strings."""
    if set is None:
        return []
    if isinstance(set, dict):
        return [f"{k}={_value_text(v)}" for k, v in set.items()]
    if isinstance(set, str):
        return [set]
    return [str(s) for s in set]


class Cancelled(Exception):
    """quadmc.run stopped by its ``cancel`` hook: the simulations in flight finished,
    their rows are written and FILE.partial is resumable (``resume=True``)."""


def _cancelling(progress, cancel):
    """progress wrapped so that it raises Cancelled once ``cancel`` (a threading.Event or
    a callable returning True) is set; checked whenever a simulation completes."""
    is_set = getattr(cancel, "is_set", cancel)
    if not callable(is_set):
        raise TypeError(f"cancel must be a threading.Event or a callable, not "
                        f"{type(cancel).__name__}")

    def wrapped(done, total):
        if progress is not None:
            progress(done, total)
        if is_set():
            raise Cancelled(f"cancelled after {done} of {total} simulations; the file is "
                            f"resumable (resume=True)")

    return wrapped


def _config_source(config, what):
    """A config given as an INI path, None (the defaults) or a dict {section: {key: value}}
    (a value may be a list, a dotted key a nested one: {"sample": {"vehicle.mass":
    "uniform(0.6, 0.7)"}}) -> (path, settings): a dict becomes settings on the defaults."""
    if config is None:
        return "", []
    if isinstance(config, (str, os.PathLike)):
        return os.fspath(config), []
    if isinstance(config, dict):
        sets = []
        for section, keys in config.items():
            if not isinstance(keys, dict):
                raise ConfigError(
                    f"{what}: config section '{section}' must be a dict {{key: value}}, "
                    f"not {type(keys).__name__}")
            sets += [f"{section}.{k}={_value_text(v)}" for k, v in keys.items()]
        return "", sets
    raise ConfigError(f"{what}: the config must be an INI file path or a dict "
                      f"{{section: {{key: value}}}}, not {type(config).__name__}")


def _call(name, **kwargs):
    parts = [f"{k}={v!r}" for k, v in kwargs.items() if v is not None]
    return f"python: quadmc.{name}({', '.join(parts)})"


class Simulation:
    """One closed-loop simulation: ``status``, ``message``, ``metrics`` (dict of floats),
    ``trace`` (dict of numpy arrays: rows x width, 1-D for one value per row; ``t`` is the
    time in s), ``units`` (per trace column), ``variant``, ``plant``, ``steps``,
    ``simulated_s``, ``fail_time_s``, ``final_error``, ``wall_time_s``, ``config`` (the
    resolved INI text)."""

    def __init__(self, d):
        self.__dict__.update(d)

    @property
    def ok(self):
        return self.status == "ok"

    def __repr__(self):
        m = self.metrics
        return (
            f"<quadmc.Simulation {self.variant} on {self.plant}: {self.status}"
            f"{' (' + self.message + ')' if self.message else ''}, "
            f"pos_rms {m.get('pos_rms', math.nan):.4g}, {self.steps} steps>"
        )


def _register(controllers):
    """controllers: {name: factory} or {name: (factory, params)}, Python controllers for
    register_controller (a name already registered is kept)."""
    for name, c in (controllers or {}).items():
        factory, params = c if isinstance(c, tuple) else (c, ())
        register_controller(name, factory, params=params)


def simulate(config=None, variant=None, set=None, sample=None, point=None, out=None,
             controllers=None):
    """One simulation with its full trace, as ``quadmc simulate``.

    config: INI path (None: the built-in defaults); variant: e.g. "rteel+asbs2" (None: the
    study's first variant, else the plant's default); set: overrides {key: value} or
    ["key=value", ...]; sample (and point): replay sample i of the study exactly;
    out: also write the HDF5 file the CLI writes; controllers: Python controllers to
    register first, {name: factory} or {name: (factory, params)} (register_controller).
    """
    _register(controllers)
    path, base = _config_source(config, "simulate")
    d = _quadmc.simulate(
        path,
        variant or "",
        base + _sets(set),
        sample,
        point,
        out or "",
        _call("simulate", config=config, variant=variant, set=set, sample=sample,
              point=point, out=out),
    )
    return Simulation(d)


def _progress_printer(stream=None):
    import time

    t0 = time.monotonic()

    def show(done, total):
        if total == 0:  # before the first block
            return
        s = stream or sys.stderr
        el = time.monotonic() - t0
        rate = done / el if el > 0 else 0.0
        eta = (total - done) / rate if rate > 0 else 0.0
        s.write(f"\r  {done}/{total} simulations  {rate:.1f}/s  ETA {eta:.0f} s   ")
        if done >= total:
            s.write("\n")
        s.flush()

    return show


def run(study, samples=None, threads=None, out=None, set=None, progress=True, seed=None,
        resume=False, force=False, require=None, controllers=None, cancel=None):
    """Runs a study as ``quadmc run`` and returns it opened (a :class:`Study`).

    study: STUDY.ini, or the config as a dict {section: {key: value}} (settings on the
    defaults, as --set); samples, seed: override study.samples / study.seed; threads: OpenMP
    threads (None: all cores); out: the HDF5 file (None: results/<study.name>.h5);
    set: overrides; progress: True (a line on stderr), False, or a callable
    progress(done, total); resume / force: as --resume / --force; require: criteria
    'VARIANT: EXPR' (a string or a list), evaluated when the study is complete;
    controllers: Python controllers to register first, {name: factory} or {name: (factory,
    params)} (register_controller), then named in study.variants like any variant.

    cancel: a threading.Event (or a callable returning True) that stops the run from
    another thread: quadmc.Cancelled is raised, the file is resumable.

    The GIL is released while simulating. Ctrl-C (KeyboardInterrupt) stops after the
    simulations in flight; their rows are written, the file FILE.partial stays resumable
    (run again with resume=True) and the KeyboardInterrupt is re-raised.
    Simulations with an internal error (status error) give a RuntimeWarning, as the CLI's
    exit 4 does; failed criteria are in ``Study.criteria``.
    """
    path, base = _config_source(study, "run")   # checked before anything runs
    if resume and force:
        raise ConfigError("--resume and --force exclude each other")
    if threads is not None and not (1 <= int(threads) <= 1024):
        raise ConfigError(f"--threads {threads} must be in [1, 1024]")
    if progress is True:
        progress = _progress_printer() if sys.stderr is not None else None
    elif progress is False:
        progress = None
    elif progress is not None and not callable(progress):   # before anything runs
        raise TypeError(f"progress must be True, False, None or a callable "
                        f"progress(done, total), not {type(progress).__name__}")
    if cancel is not None:
        progress = _cancelling(progress, cancel)
    if isinstance(require, str):
        require = [require]
    _register(controllers)

    def warn(text):
        warnings.warn(f"quadmc run: warning: {text}", UserWarning, stacklevel=3)

    report = _quadmc.run(
        path,
        base + _sets(set),
        samples,
        None if seed is None else str(seed),
        0 if threads is None else int(threads),
        out or "",
        "resume" if resume else "force" if force else "create",
        list(require or []),
        progress,
        warn,
        _call("run", study=study, samples=samples, threads=threads, out=out, set=set,
              seed=seed, resume=resume or None, force=force or None, require=require),
    )
    if report["errors"]:
        warnings.warn(
            f"quadmc run: {report['errors']} simulations raised an internal error (status "
            f"error); see /variants/<v>/failures/message in '{report['out']}'",
            RuntimeWarning,
            stacklevel=2,
        )
    s = open(report["out"])
    s.criteria = report["criteria"]
    s.report = report
    return s


def open(path):  # noqa: A001 (the module's verb, as in h5py.File / xarray.open_dataset)
    """Opens a ``quadmc run`` file (complete, or an interrupted FILE.partial) as a
    :class:`Study`, a ``quadmc rare`` file as a :class:`RareEstimate` and a ``quadmc
    worst`` file as a :class:`WorstCase`. A damaged file raises ConfigError."""
    kind = _quadmc.file_kind(str(path))
    if kind == "rare":
        return RareEstimate(path)
    if kind == "worst":
        return WorstCase(path)
    return Study(path, _probed=True)


def _root_attrs(path):
    import h5py

    with h5py.File(str(path), "r") as f:
        return {k: _plain(v) for k, v in f.attrs.items()}


class RareEstimate:
    """A ``quadmc rare`` file: ``path``, ``event``, ``reference``, ``variants``,
    ``samples_per_level``, ``level_probability``, ``seed``, ``simulations``, ``config``,
    ``provenance``; :meth:`table` (one row per variant: probability, its 95 % interval,
    cov, cov_max, evaluations, converged, note, the ratio to the reference and its
    interval) and :meth:`levels` (one row per level of a variant)."""

    FIELDS = ("probability", "ci_lo", "ci_hi", "cov", "cov_max", "evaluations", "converged",
              "note", "ratio_to_reference", "ratio_ci_lo", "ratio_ci_hi")
    LEVELS = ("threshold", "conditional_probability", "gamma", "acceptance", "evaluations")

    def __init__(self, path):
        self.path = str(path)
        attrs = _root_attrs(self.path)
        self.config = attrs.pop("config", "")
        self.provenance = attrs
        self.event = attrs.get("event", "")
        self.reference = attrs.get("reference", "")
        self.variants = [v for v in str(attrs.get("variants", "")).split(",") if v]
        self.samples_per_level = int(attrs.get("samples_per_level", 0))
        self.level_probability = float(attrs.get("level_probability", float("nan")))
        self.seed = int(attrs.get("seed", 0))
        self.simulations = int(attrs.get("simulations", 0))

    def __repr__(self):
        return (f"<quadmc.RareEstimate '{self.path}': P({self.event}), "
                f"{len(self.variants)} variants, {self.simulations} simulations>")

    def table(self):
        import h5py
        import pandas as pd

        rows = []
        with h5py.File(self.path, "r") as f:
            for v in self.variants:
                a = f["rare"][v].attrs
                rows.append({"variant": v, **{k: _plain(a[k]) for k in self.FIELDS}})
        df = pd.DataFrame(rows)
        df["converged"] = df["converged"].astype(bool)
        return df

    def levels(self, variant):
        import h5py
        import pandas as pd

        with h5py.File(self.path, "r") as f:
            g = f["rare"][variant]["levels"]
            return pd.DataFrame({k: g[k][()] for k in self.LEVELS})


class WorstCase:
    """A ``quadmc worst`` file: ``path``, ``objective``, ``metric``, ``variants``,
    ``budget``, ``seed``, ``simulations``, ``config``, ``provenance``; :meth:`table` (one
    row per variant: the worst value, its status, the simulation that found it, how the
    search stopped, the replay command), :meth:`settings` (the worst case's parameter
    values) and :meth:`history` (one row per simulation: objective, best so far, the
    parameter values)."""

    FIELDS = ("metric_value", "objective_value", "status", "found_at", "evaluations", "stop",
              "replay")

    def __init__(self, path):
        self.path = str(path)
        attrs = _root_attrs(self.path)
        self.config = attrs.pop("config", "")
        self.provenance = attrs
        self.objective = attrs.get("objective", "")
        self.metric = attrs.get("metric", "")
        self.variants = [v for v in str(attrs.get("variants", "")).split(",") if v]
        self.dimensions = [d for d in str(attrs.get("dimensions", "")).split(",") if d]
        self.budget = int(attrs.get("budget", 0))
        self.seed = int(attrs.get("seed", 0))
        self.simulations = int(attrs.get("simulations", 0))

    def __repr__(self):
        return (f"<quadmc.WorstCase '{self.path}': {self.metric}, "
                f"{len(self.variants)} variants, {self.simulations} simulations>")

    def table(self):
        import h5py
        import pandas as pd

        with h5py.File(self.path, "r") as f:
            return pd.DataFrame([{"variant": v, **{k: _plain(f["worst"][v].attrs[k])
                                                   for k in self.FIELDS}}
                                 for v in self.variants])

    def settings(self, variant):
        """{parameter: value} of the worst case of `variant` (exactly the stored doubles)."""
        import h5py

        with h5py.File(self.path, "r") as f:
            pts = f["worst"][variant]["points"][()]
            k = int(f["worst"][variant].attrs["found_at"]) - 1
        return {d: float(pts[k, j]) for j, d in enumerate(self.dimensions)}

    def history(self, variant):
        import h5py
        import pandas as pd

        with h5py.File(self.path, "r") as f:
            g = f["worst"][variant]
            pts = g["points"][()]
            df = pd.DataFrame({"evaluation": range(1, len(g["objective"]) + 1),
                               "objective": g["objective"][()],
                               "best_so_far": g["best_so_far"][()]})
        for j, d in enumerate(self.dimensions):
            df[d] = pts[:, j]
        return df


class Study:
    """A study file: ``path``, ``config`` (resolved INI text), ``provenance`` (root
    attributes), ``complete``, ``variants``, ``reference``, ``plant``, ``n_samples``,
    ``n_points``; tables as pandas DataFrames: :meth:`samples`, :meth:`summary`,
    :meth:`comparison`, :meth:`failures`."""

    def __init__(self, path, _probed=False):
        import h5py

        self.path = str(path)
        # exists, not being written, a run file, readable (open() has probed it already)
        _quadmc.check_study(self.path, probe=not _probed)
        self._table = None  # read by samples()
        try:
            with h5py.File(self.path, "r") as f:
                attrs = {k: _plain(v) for k, v in f.attrs.items()}
        except OSError as e:   # damaged beyond what quadmc's reader checks
            raise ConfigError(f"'{self.path}' cannot be read as a study file: {e}") from None
        self.config = attrs.pop("config", "")
        self.provenance = attrs
        self.complete = bool(attrs.get("complete", 0) == 1)
        self.variants = [v for v in str(attrs.get("variants", "")).split(",") if v]
        self.reference = attrs.get("reference", "")
        self.plant = attrs.get("plant", "")
        self.n_samples = int(attrs.get("n_samples", 0))
        self.n_points = int(attrs.get("n_points", 1))
        self.criteria = []
        self.report = None

    def __repr__(self):
        state = "complete" if self.complete else "incomplete"
        return (
            f"<quadmc.Study '{self.path}': {self.plant}, {len(self.variants)} variants x "
            f"{self.n_samples} samples x {self.n_points} points, {state}>"
        )

    def samples(self):
        """The tidy long table (as ``quadmc export``): one row per (variant, point,
        sample) that ran; columns variant, point, the swept keys, sample, every sampled
        parameter, every metric, status, message. ``df.attrs['units']`` maps columns to
        units."""
        import pandas as pd

        if self._table is None:
            self._table = _quadmc.read_table(self.path)
        if self._table["not_run"]:
            warnings.warn(
                f"'{self.path}' is an incomplete study: {self._table['not_run']} rows not "
                "run yet are left out", UserWarning, stacklevel=2)
        cols = {}
        units = {}
        for c in self._table["columns"]:
            v = c["values"]
            if c["kind"] == "text":
                v = pd.Categorical(v) if c["name"] in ("variant", "status") else v
            cols[c["name"]] = v
            units[c["name"]] = c["unit"]
        df = pd.DataFrame(cols)
        df.attrs["units"] = units
        return df

    def _groups(self):
        import h5py

        return h5py.File(self.path, "r")

    def summary(self):
        """Per (variant, point, metric): statistics over the successful samples, as
        stored in /variants/<v>/summary (n_ok, mean, std, min, p05 ... max, mean CI)."""
        import pandas as pd

        self._require_complete("summary")
        rows = []
        with self._groups() as f:
            for v in self.variants:
                rec = f[f"variants/{v}/summary"][()]
                for r in rec:
                    d = {"variant": v}
                    for name in rec.dtype.names:
                        d[name] = _plain(r[name])
                    rows.append(d)
        return pd.DataFrame(rows)

    def comparison(self):
        """Per (variant, point, metric): the paired comparisons with the reference variant
        as stored in /comparison/<v>/<metric>. The headline, over all valid pairs with a
        failed run ranked worst: n_all, hl_shift (Hodges-Lehmann) with hl_ci_lo/hi,
        win_rate_all, worst_rank_p. Survivors only (both succeeded): n, median_diff and
        its bootstrap CI, win_rate, wilcoxon_p. holm_p and worst_rank_holm_p adjust
        wilcoxon_p and worst_rank_p (Holm) over the comparisons of one metric, as
        ``quadmc summarize``."""
        import pandas as pd

        self._require_complete("comparison")
        rows = []
        with self._groups() as f:
            if "comparison" in f:
                for v in self.variants:
                    if v not in f["comparison"]:
                        continue
                    for m, ds in f["comparison"][v].items():
                        data = ds[()]
                        data = data.reshape(-1)
                        for p, r in enumerate(data):
                            d = {"variant": v, "reference": self.reference, "point": p,
                                 "metric": m}
                            for name in data.dtype.names:
                                d[name] = _plain(r[name])
                            rows.append(d)
        df = pd.DataFrame(rows)
        if len(df):
            df["holm_p"] = float("nan")
            for m, idx in df.groupby("metric").groups.items():
                df.loc[idx, "holm_p"] = _quadmc.holm_adjust(list(df.loc[idx, "wilcoxon_p"]))
            if "worst_rank_p" in df:
                df["worst_rank_holm_p"] = float("nan")
                for m, idx in df.groupby("metric").groups.items():
                    df.loc[idx, "worst_rank_holm_p"] = _quadmc.holm_adjust(
                        list(df.loc[idx, "worst_rank_p"]))
        return df

    def failure_comparison(self):
        """Per (variant, point): the paired failure-rate difference with the reference
        over the samples valid for both (/failure_comparison/<v>): n, both_failed,
        variant_only, reference_only, diff with Newcombe's 95 % interval ci_lo/ci_hi,
        mcnemar_p, and holm_p (Holm over the variants and points, as ``quadmc
        summarize``)."""
        import pandas as pd

        self._require_complete("failure_comparison")
        rows = []
        with self._groups() as f:
            if "failure_comparison" in f:
                for v in self.variants:
                    if v not in f["failure_comparison"]:
                        continue
                    data = f["failure_comparison"][v][()].reshape(-1)
                    for p, r in enumerate(data):
                        d = {"variant": v, "reference": self.reference, "point": p}
                        for name in data.dtype.names:
                            d[name] = _plain(r[name])
                        rows.append(d)
        df = pd.DataFrame(rows)
        if len(df):
            df["holm_p"] = _quadmc.holm_adjust(list(df["mcnemar_p"]))
        return df

    def sensitivity(self):
        """Per (variant, metric, parameter): the Sobol indices of a ``quadmc sensitivity``
        file (/sensitivity/<v>/<metric>): s1 and st with their 95 % intervals
        (s1_ci_lo/hi, st_ci_lo/hi; from the R replicates of the design, or a bootstrap:
        the group's ``interval`` and ``replicates`` attributes say which) and n_rows, the
        base rows used over all replicates; ``metric`` "failure" is the failure
        indicator. Empty when the file has no indices."""
        import pandas as pd

        self._require_complete("sensitivity")
        rows = []
        with self._groups() as f:
            if "sensitivity" in f:
                g = f["sensitivity"]
                for v in self.variants:
                    if v not in g:
                        continue
                    for m, ds in g[v].items():
                        for r in ds[()]:
                            d = {"variant": v, "metric": m}
                            for name in r.dtype.names:
                                d[name] = _plain(r[name])
                            rows.append(d)
        return pd.DataFrame(rows)

    def failures(self):
        """Per (variant, point): samples run, failure rate with its Wilson 95 % interval
        and the count of each status."""
        import pandas as pd

        self._require_complete("failures")
        rows = []
        with self._groups() as f:
            for v in self.variants:
                g = f[f"variants/{v}/failures"]
                n_run = g["n_run"][()].reshape(-1)
                counts = g["counts"][()].reshape(len(n_run), -1)
                names = _plain(g["counts"].attrs["columns"]).split(",")
                for p in range(len(n_run)):
                    d = {"variant": v, "point": p, "n_run": int(n_run[p])}
                    for k in ("failure_rate", "failure_ci_lo", "failure_ci_hi"):
                        d[k] = float(g[k][()].reshape(-1)[p])
                    for k, name in enumerate(names):
                        d["count_" + name] = int(counts[p][k])
                    rows.append(d)
        return pd.DataFrame(rows)

    def _require_complete(self, what):
        if not self.complete:
            raise ConfigError(
                f"'{self.path}' is an incomplete study (interrupted or still running): "
                f"no {what} yet; finish it with quadmc.run(STUDY.ini, out=..., resume=True)"
            )


def _plain(v):
    """numpy scalars and bytes from h5py as plain Python values."""
    if isinstance(v, bytes):
        return v.decode()
    if hasattr(v, "item") and getattr(v, "shape", None) == ():
        return v.item()
    return v
