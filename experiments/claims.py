"""Every quantitative claim quadmc's README makes about results, as code.

One entry per claim: its id, the dissertation's statement and value (with the section),
the quadmc runs that measure it, how the number is read off those runs, the value this
repository measures and the tolerance it must hold to, and the rule that gives the
verdict (reproduced / refuted / not comparable). `scripts/claims.py` runs what is needed,
measures every claim, writes results/claims.md and results/claims.json, and checks that
the README quotes exactly the measured numbers (docs/design.md, "Claims as code").

Runs of group "fast" (single simulations, ~20 s together) are re-measured by ctest
(`claims_fast`); group "full" (Monte Carlo studies and margins, ~10 min on 2 cores) by
`scripts/reproduce_figures.sh` and `scripts/claims.py` without `--fast`.

Run names used below are files <name>.h5 in the work directory; `{quadmc}` and `{out}` in
a command are the binary and that file.
"""

import math

import h5py
import numpy as np

from quadmc_plot import wilson

FIG = "experiments/figures/"


# --------------------------------------------------------------------------- runs

class Run:
    """A quadmc command; kind: simulate (a trace file), run (a study), margin."""

    def __init__(self, kind, args, group="fast"):
        self.kind, self.args, self.group = kind, list(args), group

    def command(self, quadmc, out):
        return [quadmc, self.kind] + self.args + ["--out", out, "--quiet"] + \
            (["--force"] if self.kind != "simulate" else [])


class Output:
    """A printout the README shows (a `claims-output` block): the quadmc command `args`
    (after the binary; {work} is the run directory) run after `runs`, or with args None
    the printout of the single run in `runs` itself; `keep(lines)` selects the lines
    shown (trailing blanks stripped)."""

    def __init__(self, runs, args, keep=lambda lines: lines):
        self.runs, self.args, self.keep = list(runs), args, keep


def sim(config, variant, *sets):
    args = [FIG + config, "--variant", variant]
    for s in sets:
        args += ["--set", s]
    return Run("simulate", args)


def study(config, *extra):
    return Run("run", [config] + list(extra), group="full")


def margin(config, parameter, rng, tol, *extra):
    return Run("margin", [config, "--parameter", parameter, "--range", rng, "--criterion",
                          "failure_rate <= 0.05", "--tol", tol] + list(extra), group="full")


HOVER = "fig8_1-8_11_hover.ini"
MIX = ["--set", "vehicle.mixer=true", "--set", "vehicle.thrust_to_weight=2.5"]
NO_DIST = ("disturbance.force.amplitude=0", "disturbance.torque.amplitude=0")
LAGS_MS = (0, 10, 20, 50)
TURB_W20 = (0, 4, 8, 12, 16)
TURB_LABEL = {0: "0 (mean wind only)", 8: '8 (about "light")', 16: '16 (about "moderate")'}

RUNS = {
    # chapter 5: triple integrator, delta = 0.1 sin t in the input channel
    "c5_teel": sim("fig5_3.ini", "teel"),
    "c5_rteel": sim("fig5_5.ini", "rteel"),
    "c5_rteel_w001": sim("fig5_5.ini", "rteel", "gains.translational.width=0.01"),
    "c5_printed": sim("fig5_5.ini", "rteel", "gains.translational.inner_sign=as_printed"),
    "c5_printed_sign": sim("fig5_5.ini", "rteel", "gains.translational.inner_sign=as_printed",
                           "gains.translational.switching=sign"),
    "c5_teel_x0b": sim("fig5_2.ini", "teel", "initial.x=0.5,0.5,0.5"),
    "c5_rteel_x0b": sim("fig5_4.ini", "rteel", "initial.x=0.5,0.5,0.5"),
    # chapter 6: attitude plant, adaptive backstepping
    "c6_abs_dist": sim("fig6_5-6_9_attitude_abs.ini", "abs"),
    "c6_abs_nodist": sim("fig6_5-6_9_attitude_abs.ini", "abs", "disturbance.torque.amplitude=0"),
    # chapter 7: x'' = 2 sin x + sin t + u
    "c7_tanh10": sim("fig7_5-7_7_smc_boundary_layer.ini", "smc"),
    "c7_tanh500": sim("fig7_5-7_7_smc_boundary_layer.ini", "smc", "gains.smc.width=0.002"),
    "c7_tanh500_1k": sim("fig7_5-7_7_smc_boundary_layer.ini", "smc", "gains.smc.width=0.002",
                         "scenario.controller_rate_hz=1000"),
    "c7_asmc1": sim("fig7_8-7_11_smc_adaptive.ini", "asmc1"),
    "c7_asmc2": sim("fig7_8-7_11_smc_adaptive.ini", "asmc2"),
    "c7_sbs1": sim("fig7_12-7_14_sliding_backstepping.ini", "sbs1"),
    "c7_sbs2": sim("fig7_12-7_14_sliding_backstepping.ini", "sbs2"),
    "c7_smc_sbscfg": sim("fig7_12-7_14_sliding_backstepping.ini", "smc"),
    "c7_asbs2_dist": sim("fig7_15-7_23_attitude_asbs2.ini", "asbs2"),
    "c7_asbs2_nodist": sim("fig7_15-7_23_attitude_asbs2.ini", "asbs2",
                           "disturbance.torque.amplitude=0"),
    # chapter 8: the full quadrotor, rteel+asbs2 at 10 kHz
    "c8_hover_dist": sim(HOVER, "rteel+asbs2"),
    "c8_hover_nodist": sim(HOVER, "rteel+asbs2", *NO_DIST),
    "c8_hover_k3_0": sim(HOVER, "rteel+asbs2", "gains.translational.K=0.5,0.3,0"),
    "c8_hover_bl01": sim(HOVER, "rteel+asbs2", "gains.translational.width=0.1"),
    "c8_hover_wn60": sim(HOVER, "rteel+asbs2", "gains.attitude.filter_wn=60"),
    "c8_hover_teel": sim(HOVER, "teel+asbs2"),
    "c8_hover_1k": sim(HOVER, "rteel+asbs2", "scenario.controller_rate_hz=1000",
                       "output.trace_stride=1"),
    "c8_fig8_nodist": sim("fig8_12-8_22_figure8.ini", "rteel+asbs2", *NO_DIST),
    # Lee, Leok, McClamroch 2010, section V
    "lee_helix": sim("lee2010_helix.ini", "lee"),
    "lee_flip": sim("lee2010_flip.ini", "lee"),
    # rotor saturation: the default study's nominal case with the mixer (thrust/weight 2.5)
    "mix_asbs1_03": Run("simulate", ["experiments/default.ini", "--variant", "rteel+asbs1"] + MIX
                        + ["--set", "disturbance.torque.amplitude=0.3"]),
    "mix_asbs2_03": Run("simulate", ["experiments/default.ini", "--variant", "rteel+asbs2"] + MIX
                        + ["--set", "disturbance.torque.amplitude=0.3"]),
    "mix_bs_1": Run("simulate", ["experiments/default.ini", "--variant", "rteel+bs"] + MIX
                    + ["--set", "disturbance.torque.amplitude=1"]),
    # the README's first study (2 x 100 simulations of 20 s, 0.2 s)
    "first": Run("run", ["experiments/first_study.ini"]),
    # Monte Carlo studies and margins
    "default": study("experiments/default.ini"),
    "baselines": study("experiments/baselines.ini"),
    "margin_force": margin("experiments/margin_disturbance.ini", "disturbance.force.amplitude",
                           "0,10", "0.1", "--set", "study.variants=rteel+asbs2,teel+asbs2,lee,pid",
                           "--set", "study.reference=teel+asbs2"),
    "turbulence": study("experiments/turbulence.ini"),
    "margin_delay": margin("experiments/delay_margin.ini", "actuator.delay_s", "0,0.1", "0.001"),
    "margin_lag": margin("experiments/delay_margin.ini", "actuator.motor_tau_s", "0,0.2", "0.002",
                         "--set", "actuator.delay_s=0"),
    # The same with divergence only (fail.oscillation off): how far a law goes before it
    # leaves the envelope, past the onset of a sustained oscillation.
    "margin_delay_div": margin("experiments/delay_margin.ini", "actuator.delay_s", "0,0.1",
                               "0.001", "--set", "fail.oscillation=false"),
    "margin_lag_div": margin("experiments/delay_margin.ini", "actuator.motor_tau_s", "0,0.2",
                             "0.002", "--set", "actuator.delay_s=0", "--set",
                             "fail.oscillation=false"),
    "inertia": study("experiments/inertia_sweep.ini", "--samples", "10"),
    "dist_sweep": study("experiments/disturbance_sweep.ini", "--samples", "100"),
    "margin_all": margin("experiments/margin_disturbance.ini", "disturbance.force.amplitude",
                         "0,10", "0.1"),
    "sens64": Run("sensitivity", ["experiments/default.ini", "--samples", "64"], group="full"),
    # rare failures: 50 000 crude samples against subset simulation (N = 500 per level)
    "rare_crude": study("experiments/rare_failure.ini"),
    "rare_sus": Run("rare", ["experiments/rare_failure.ini", "--event", "failure",
                             "--samples-per-level", "500"], group="full"),
}
for _ms in LAGS_MS:
    RUNS["c8_lag_%d" % _ms] = sim(HOVER, "rteel+asbs2", "scenario.duration_s=30",
                                  "actuator.motor_tau_s=%g" % (_ms / 1000.0))


# --------------------------------------------------------------------------- measures

def window(tr, name, col=None, t0=-math.inf, t1=math.inf):
    """(t, signal) of /trace/<name>[, col] for t0 <= t <= t1."""
    t = tr.t
    sel = (t >= t0) & (t <= t1)
    return t[sel], tr.column(name, col)[sel]


def tail(tr, name, col=None, seconds=10.0):
    """The last `seconds` of a signal."""
    return window(tr, name, col, tr.t[-1] - seconds)[1]


def half_p2p(x):
    """Half the peak-to-peak amplitude."""
    return 0.5 * float(np.max(x) - np.min(x))


def dominant_hz(t, x, fmin=0.5):
    """The largest peak of the Hann-windowed spectrum above fmin (the 1 rad/s disturbance
    itself is not a limit cycle)."""
    x = x - np.mean(x)
    spec = np.abs(np.fft.rfft(x * np.hanning(len(x))))
    freq = np.fft.rfftfreq(len(x), d=float(np.median(np.diff(t))))
    spec[freq < fmin] = 0.0
    return float(freq[int(np.argmax(spec))])


def pos_err(tr):
    """|p - p_d| [m] per sample."""
    return np.linalg.norm(tr["position"] - tr["position_ref"], axis=1)


def osc_amp(ctx, run, col=0, fmin=1.0):
    """Amplitude of the oscillation of an Euler angle [rad]: half the peak-to-peak over the
    last 10 s of the signal with its content below fmin removed (the response to the
    1 rad/s = 0.16 Hz disturbance is not the limit cycle)."""
    tr = ctx.trace(run)
    t, x = window(tr, "euler", col, tr.t[-1] - 10.0)
    spec = np.fft.rfft(x - np.mean(x))
    spec[np.fft.rfftfreq(len(x), d=float(np.median(np.diff(t)))) < fmin] = 0.0
    return half_p2p(np.fft.irfft(spec, len(x)))


def roll_amp(ctx, run):
    return osc_amp(ctx, run, 0)


def roll_hz(ctx, run):
    tr = ctx.trace(run)
    t, x = window(tr, "euler", 0, tr.t[-1] - 10.0)
    return dominant_hz(t, x)


def steady_x1(ctx, run, t0=30.0):
    """max |x1| for t >= t0 (default: the last 10 s of the 40 s chapter 5 runs)."""
    return float(np.max(np.abs(window(ctx.trace(run), "x", 0, t0)[1])))


def steady_abs(ctx, run, name, col=None, frac=0.5):
    tr = ctx.trace(run)
    return float(np.max(np.abs(window(tr, name, col, frac * tr.t[-1])[1])))


def at_time(ctx, run, name, col, t):
    tr = ctx.trace(run)
    return float(tr.column(name, col)[int(np.argmin(np.abs(tr.t - t)))])


def _alternation_of(u):
    du = np.diff(u)
    return float(np.mean(du[1:] * du[:-1] < 0))


def alternation(ctx, run):
    """Fraction of samples in the second half at which the control's increment changes
    sign (1: u alternates every step, Nyquist-rate chattering)."""
    tr = ctx.trace(run)
    return _alternation_of(window(tr, "u", None, 0.5 * tr.t[-1])[1])


def _rel_diff(ctx, a, b):
    """max |x1_a - x1_b| over max |x1_a| (two runs on the same time grid)."""
    xa, xb = ctx.trace(a).column("x", 0), ctx.trace(b).column("x", 0)
    return float(np.max(np.abs(xa - xb)) / np.max(np.abs(xa)))


def first_below(ctx, run, name, level):
    """First time /trace/<name> < level; NaN if it never is."""
    tr = ctx.trace(run)
    below = tr[name] < level
    return float(tr.t[np.argmax(below)]) if np.any(below) else float("nan")


def metric(ctx, run, name):
    return float(ctx.trace(run).metrics[name])


def max_track_err(ctx, run, col, t0=0.0):
    """max |euler - euler_ref| [rad] of one channel for t >= t0, and its time."""
    tr = ctx.trace(run)
    sel = tr.t >= t0
    e = np.abs(tr.column("euler", col) - tr.column("euler_ref", col))[sel]
    i = int(np.argmax(e))
    return float(e[i]), float(tr.t[sel][i])


def median(ctx, run, variant, name, col=None):
    a = ctx.study(run).metric(variant, name)
    if col is not None:
        a = a[:, col]
    return float(np.median(a))


def sweep_point(study, column, value):
    """The plain Study of the sweep point where `column` equals value (exactly: a changed
    grid must not silently move a claim to another point)."""
    col = study.sweep_columns.index(column)
    hits = np.flatnonzero(np.isclose(study.sweep_point[:, col], value, rtol=0, atol=1e-12))
    if len(hits) != 1:
        raise ValueError("%s: no sweep point %s = %g (points: %s)" % (
            study.path, column, value, study.sweep_point[:, col]))
    return study.point(int(hits[0]))


def valid_failures(status):
    """(failed, valid) counts: invalid cases (status 6, not simulated) are left out."""
    valid = status != 6
    return int(np.sum((status != 0) & valid)), int(np.sum(valid))


def fail_count(ctx, run, variant):
    st = ctx.study(run).status[variant]
    valid = st != 6
    return int(np.sum((st != 0) & valid)), int(np.sum(valid))


def margin_of(ctx, run, variant):
    """The margin, NaN when none was found in the range (then `r` says why)."""
    r = ctx.margin(run).results[variant]
    return r["margin"] if r["outcome"] == "found" else float("nan"), r


def margin_display(ctx, run, variant, scale, digits, unit=""):
    """(margin, its display in units of 1/scale, with `unit`): "none (...)" when the
    criterion fails at the lower end, "≥ hi unit (the whole range)" when it holds
    everywhere."""
    m, r = margin_of(ctx, run, variant)
    u = " " + unit if unit else ""
    if r["outcome"] == "fails_everywhere":
        n_ok = 1.0 - float(r["failure_rate"][np.argmin(r["value"])])
        return m, "none (%d %% ok at the range's start)" % round(100 * n_ok)
    if r["outcome"] == "holds_everywhere":
        return m, "≥ %.*f%s (the whole range)" % (digits, scale * ctx.margin(run).range_hi, u)
    return m, "%.*f%s" % (digits, scale * m, u)


# --------------------------------------------------------------------------- verdicts

def bound(value):
    """reproduced when the measurement is within the dissertation's stated bound."""
    return lambda m, ctx: "reproduced" if m <= value else "refuted"


def near(value, rel):
    """reproduced when the measurement is within rel of the dissertation's value."""
    return lambda m, ctx: "reproduced" if abs(m - value) <= rel * abs(value) else "refuted"


def holds(fn):
    """reproduced when fn(ctx) holds (a qualitative statement tested on the runs)."""
    return lambda m, ctx: "reproduced" if fn(ctx) else "refuted"


def not_comparable(m, ctx):
    return "not comparable"


# --------------------------------------------------------------------------- claims

class Claim:
    """One quantitative claim.

    id: stable name (README markers refer to it); section: where the dissertation (or
    paper) states it; figures: figure ids; dissertation: its statement, quoted or
    paraphrased; dissertation_value: the number it states (None: none); quantity: what
    quadmc measures; runs: keys of RUNS; measure(ctx) -> float; expected: the value this
    repository measures; tol: absolute tolerance on it; fmt: how the README prints it
    (a format spec, or a callable); judge(measured, ctx) -> verdict; note: the
    difference, in a sentence.
    """

    def __init__(self, id, section, dissertation, quantity, runs, measure, expected, tol,
                 fmt="{:.3g}", unit="", judge=not_comparable, dissertation_value=None,
                 figures=(), note=""):
        self.id, self.section, self.dissertation = id, section, dissertation
        self.quantity, self.runs, self.measure = quantity, list(runs), measure
        self.expected, self.tol, self.fmt, self.unit = expected, tol, fmt, unit
        self.judge, self.dissertation_value = judge, dissertation_value
        self.figures, self.note = list(figures), note

    def display(self, value):
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return "n/a"
        return self.fmt(value) if callable(self.fmt) else self.fmt.format(value)


def sci(digits):
    """Scientific notation as the README writes it: 4.9e-4, 5e-10."""
    def f(v):
        m, e = ("%.*e" % (digits, v)).split("e")
        return "%se%d" % (m, int(e))
    return f


def pct(v):
    return "%d %%" % round(100 * v)


def ms(v):
    return "%.1f" % (1000 * v)


def x_of(factor):
    return "%.2g" % factor


TEEL_BOUND = "states bounded to within 4×10^-2 from the origin (original controller)"
ROBUST_BOUND = "states bounded to within 5×10^-3 from the origin (modified controller)"

CLAIMS = [
    # ---------------------------------------------------------------- chapter 5
    Claim("ch5.teel_bound", "5.3, fig. 5.3 (p. after (5.24))", TEEL_BOUND,
          "steady max |x1|, Teel, δ = 0.1 sin t, zero start (t ≥ 30 s)", ["c5_teel"],
          lambda c: steady_x1(c, "c5_teel"), 0.03536, 2e-4, fmt="{:.4f}",
          dissertation_value=0.04, judge=bound(0.04), figures=["5.3"],
          note="equals the theoretical 0.1/2^{3/2} = 0.03536 of the linear region"),
    Claim("ch5.robust_bound", "5.3, fig. 5.5", ROBUST_BOUND,
          "steady max |x1|, robust law (theorem sign), tanh width 0.001", ["c5_rteel"],
          lambda c: steady_x1(c, "c5_rteel"), 4.9e-4, 2e-5, fmt=sci(1),
          dissertation_value=5e-3, judge=bound(5e-3), figures=["5.5"],
          note="the bound holds and is ten times tighter than the printed one"),
    Claim("ch5.robust_bound_w001", "5.3, fig. 5.5 (as probably run)", ROBUST_BOUND,
          "steady max |x1|, robust law, tanh width 0.01", ["c5_rteel_w001"],
          lambda c: steady_x1(c, "c5_rteel_w001"), 4.4e-3, 3e-4, fmt=sci(0),
          dissertation_value=5e-3, judge=near(5e-3, 0.3), figures=["5.5"],
          note="a ten times wider boundary layer gives the dissertation's bound"),
    Claim("ch5.printed_sign", "5.3, (5.20)/(5.24) as printed", ROBUST_BOUND,
          "max |x1| after 10 s, robust law with the printed inner sign (tanh width 0.001)",
          ["c5_printed"], lambda c: steady_x1(c, "c5_printed", 10.0), 0.135, 2e-3, fmt="{:.3f}",
          dissertation_value=5e-3, judge=bound(5e-3), figures=["5.5"],
          note="worse than Teel's (erratum); still decaying at 40 s (0.095 over the last 10 s)"),
    Claim("ch5.printed_sign_sgn", "5.3, (5.20)/(5.24) as printed, sgn = sign", ROBUST_BOUND,
          "max |x1| after 10 s, printed inner sign with sign() switching", ["c5_printed_sign"],
          lambda c: steady_x1(c, "c5_printed_sign", 10.0), 0.133, 3e-3, fmt="{:.3f}",
          dissertation_value=5e-3, judge=bound(5e-3), figures=["5.5"]),
    Claim("ch5.slow_undershoot", "5.3, fig. 5.4", "(not discussed: the undershoot)",
          "min x1 of the robust law from (0.5, 0.5, 0.5), no disturbance", ["c5_rteel_x0b"],
          lambda c: float(np.min(c.trace("c5_rteel_x0b").column("x", 0))), -0.071, 2e-3,
          fmt="{:.2f}", figures=["5.4"]),
    Claim("ch5.slow_undershoot_t", "5.3, fig. 5.4", "(time of the undershoot)",
          "time of min x1 [s]", ["c5_rteel_x0b"],
          lambda c: float(c.trace("c5_rteel_x0b").t[
              int(np.argmin(c.trace("c5_rteel_x0b").column("x", 0)))]), 15.5, 0.5,
          fmt="{:.0f}", figures=["5.4"]),
    Claim("ch5.slow_final", "5.3, fig. 5.4", "(not discussed: the robust law converges "
          "more slowly than Teel's without disturbance)",
          "x1 at 40 s, robust law from (0.5, 0.5, 0.5) (Teel's: below 1e-3)",
          ["c5_rteel_x0b", "c5_teel_x0b"], lambda c: at_time(c, "c5_rteel_x0b", "x", 0, 40.0),
          0.016, 1e-3, fmt="{:.3f}", figures=["5.4"],
          note="Teel's law is below 1e-3 at 40 s from the same start"),
    # ---------------------------------------------------------------- chapter 6
    Claim("ch6.abs_tracking", "6.5, figs. 6.5-6.9",
          "adaptive backstepping with nonlinear damping tracks with bounded error",
          "max |φ - φ_d|, |θ - θ_d| after 1 s, with the 0.1 sin disturbances [rad]",
          ["c6_abs_dist"],
          lambda c: max(max_track_err(c, "c6_abs_dist", k, 1.0)[0] for k in (0, 1)),
          4.9e-4, 5e-5, fmt=sci(0), figures=["6.5", "6.6"],
          judge=holds(lambda c: max(max_track_err(c, "c6_abs_dist", k, 1.0)[0]
                                    for k in (0, 1)) < 1e-2)),
    # ---------------------------------------------------------------- chapter 7
    Claim("ch7.bl_tanh10", "7.2, figs. 7.5-7.7",
          "a bigger boundary layer removes the chattering but deteriorates performance",
          "steady max |x| with tanh(10x) (second half of 10 s, 10 kHz)", ["c7_tanh10", "c7_tanh500"],
          lambda c: steady_abs(c, "c7_tanh10", "x", 0), 0.0071, 3e-4, fmt="{:.3f}",
          figures=["7.5"], judge=holds(lambda c: steady_abs(c, "c7_tanh10", "x", 0) >
                                       10 * steady_abs(c, "c7_tanh500", "x", 0))),
    Claim("ch7.bl_tanh500", "7.2, figs. 7.5-7.7", "(the thin boundary layer tracks better)",
          "steady max |x| with tanh(500x) (10 kHz)", ["c7_tanh500"],
          lambda c: steady_abs(c, "c7_tanh500", "x", 0), 1.4e-4, 1e-5, fmt=sci(1),
          figures=["7.5"]),
    Claim("ch7.tanh500_1k_chatter", "7.2, fig. 7.7 (as probably run)",
          "a smaller boundary layer chatters (fig. 7.7: tanh(500x))",
          "fraction of control steps at which Δu changes sign, tanh(500x) at 1 kHz (second half)",
          ["c7_tanh500_1k", "c7_tanh500"], lambda c: alternation(c, "c7_tanh500_1k"), 1.0, 0.02,
          fmt="{:.2f}", figures=["7.7"],
          judge=holds(lambda c: alternation(c, "c7_tanh500_1k") > 0.5 > alternation(c, "c7_tanh500")),
          note="at the configured 10 kHz the same law does not chatter; `quadmc check` "
               "warns at 1 kHz (K dt / width = 3.25)"),
    Claim("ch7.asmc1_K20", "7.3, fig. 7.10",
          "law 2 gives the smallest gain that counteracts the uncertainty; law 1 over-estimates",
          "K̂ of adaptation law 1 at 20 s", ["c7_asmc1", "c7_asmc2"],
          lambda c: at_time(c, "c7_asmc1", "gain", None, 20.0), 7.6, 0.1, fmt="{:.1f}",
          figures=["7.10"], judge=holds(lambda c: at_time(c, "c7_asmc2", "gain", None, 20.0) <
                                        at_time(c, "c7_asmc1", "gain", None, 20.0))),
    Claim("ch7.asmc2_K20", "7.3, fig. 7.10", "(law 2)", "K̂ of adaptation law 2 at 20 s",
          ["c7_asmc2"], lambda c: at_time(c, "c7_asmc2", "gain", None, 20.0), 5.6, 0.1,
          fmt="{:.1f}", figures=["7.10"]),
    Claim("ch7.sbs1_vs_sbs2", "7.4, figs. 7.12-7.14",
          "the two sliding backstepping approaches give similar responses",
          "max |x1_sbs1 - x1_sbs2| over max |x1| (laws (7.37a) and (7.35))", ["c7_sbs1", "c7_sbs2"],
          lambda c: _rel_diff(c, "c7_sbs1", "c7_sbs2"), 0.077, 0.005, fmt="{:.2f}",
          figures=["7.12"], judge=holds(lambda c: _rel_diff(c, "c7_sbs1", "c7_sbs2") < 0.25),
          note="similar: the x1 curves differ by a small part of their range"),
    Claim("ch7.sbs2_is_smc", "7.4, (7.35) and (7.12)",
          "(not stated: with f1 = 0 the law (7.35) is the classical law (7.12))",
          "max |x_sbs2 - x_smc| on the fig. 7.12 config", ["c7_sbs2", "c7_smc_sbscfg"],
          lambda c: float(np.max(np.abs(c.trace("c7_sbs2")["x"] - c.trace("c7_smc_sbscfg")["x"]))),
          0.0, 0.0, fmt=lambda v: "0" if v == 0 else "%.1e" % v, figures=["7.12"],
          note="identical runs, bit for bit"),
    Claim("ch7.asbs2_theta_err_nodist", "7.5, figs. 7.15-7.17",
          "almost no difference with and without disturbance; asymptotic tracking",
          "max |θ - θ_d| without disturbance, after 1 s [rad]", ["c7_asbs2_nodist"],
          lambda c: max_track_err(c, "c7_asbs2_nodist", 1, 1.0)[0], 0.26, 0.01, fmt="{:.2f}",
          figures=["7.16"], judge=holds(lambda c: max_track_err(c, "c7_asbs2_nodist", 1, 1.0)[0]
                                        < 0.02),
          note="with ε = 1 the Plestan law lowers K̂ whenever |z2| < 1"),
    Claim("ch7.asbs2_theta_err_nodist_t", "7.5, fig. 7.16", "(time of the largest θ error)",
          "time of max |θ - θ_d| without disturbance [s]", ["c7_asbs2_nodist"],
          lambda c: max_track_err(c, "c7_asbs2_nodist", 1, 1.0)[1], 7.0, 1.0, fmt="{:.0f}",
          figures=["7.16"]),
    Claim("ch7.asbs2_theta_err_dist", "7.5, figs. 7.15-7.17",
          "almost no difference with and without disturbance; asymptotic tracking",
          "max |θ - θ_d| with unit disturbances, after 1 s [rad]", ["c7_asbs2_dist"],
          lambda c: max_track_err(c, "c7_asbs2_dist", 1, 1.0)[0], 0.165, 0.01, fmt="{:.3f}",
          figures=["7.16"], judge=holds(lambda c: max_track_err(c, "c7_asbs2_dist", 1, 1.0)[0]
                                        < 0.02)),
    Claim("ch7.asbs2_Ktheta_min_nodist", "7.5, figs. 7.18-7.20",
          "the adaptation gives the smallest gain that counteracts the uncertainties",
          "min K̂_θ without disturbance", ["c7_asbs2_nodist"],
          lambda c: float(np.min(c.trace("c7_asbs2_nodist").column("gain", 1))), 0.13, 0.01,
          fmt="{:.2f}", figures=["7.19"],
          judge=holds(lambda c: max_track_err(c, "c7_asbs2_nodist", 1, 1.0)[0] < 0.02),
          note="too small to counteract them: the θ error grows to 0.26 rad"),
    Claim("ch7.asbs2_Ktheta_min_dist", "7.5, figs. 7.18-7.20", "(with disturbance)",
          "min K̂_θ with unit disturbances", ["c7_asbs2_dist"],
          lambda c: float(np.min(c.trace("c7_asbs2_dist").column("gain", 1))), 1.08, 0.02,
          fmt="{:.2f}", figures=["7.19"]),
    # ---------------------------------------------------------------- chapter 8
    Claim("ch8.hover_perfect", "8.2.1, figs. 8.1-8.11",
          "without disturbances the controller achieves perfect tracking of the reference",
          "final |p - p_d| without disturbance [m]", ["c8_hover_nodist"],
          lambda c: float(pos_err(c.trace("c8_hover_nodist"))[-1]), 5e-10, 5e-10, fmt=sci(0),
          dissertation_value=0.0, judge=bound(1e-6), figures=["8.1", "8.3"]),
    Claim("ch8.hover_max_dev", "8.2.1, figs. 8.1-8.3",
          "with disturbances ... a maximum deviation of only 0.1 m",
          "max |p - p_d| with unit force and torque disturbances [m]", ["c8_hover_dist"],
          lambda c: float(np.max(pos_err(c.trace("c8_hover_dist")))), 0.0735, 1e-3,
          fmt="{:.4f}", dissertation_value=0.1, judge=bound(0.1), figures=["8.1", "8.2", "8.3"]),
    Claim("ch8.hover_max_dev_t", "8.2.1", "(time of the largest deviation)",
          "time of max |p - p_d| [s]", ["c8_hover_dist"],
          lambda c: float(c.trace("c8_hover_dist").t[int(np.argmax(pos_err(c.trace("c8_hover_dist"))))]),
          5.2, 0.3, fmt="{:.1f}", figures=["8.3"]),
    Claim("ch8.hover_dev_after10", "8.2.1", "(after the climb)",
          "max |p - p_d| for t ≥ 10 s [m]", ["c8_hover_dist"],
          lambda c: float(np.max(pos_err(c.trace("c8_hover_dist"))[c.trace("c8_hover_dist").t >= 10])),
          0.063, 2e-3, fmt="{:.3f}", figures=["8.3"]),
    Claim("ch8.roll_amp", "8.2.1, fig. 8.4",
          "figures described as smooth (no oscillation is mentioned)",
          "roll oscillation amplitude (> 1 Hz, last 10 s) with disturbances [rad]",
          ["c8_hover_dist"], lambda c: roll_amp(c, "c8_hover_dist"), 0.183, 0.005,
          fmt="{:.3f}", figures=["8.4"], judge=holds(lambda c: roll_amp(c, "c8_hover_dist") < 0.02),
          note="a relay-with-lag limit cycle of the translational sliding term"),
    Claim("ch8.roll_hz", "8.2.1, fig. 8.4", "(frequency of the oscillation)",
          "dominant roll frequency over the last 10 s [Hz]", ["c8_hover_dist"],
          lambda c: roll_hz(c, "c8_hover_dist"), 3.0, 0.15, fmt="{:.0f}", figures=["8.4"]),
    Claim("ch8.roll_hz_wn60", "8.2.1", "(not in the dissertation)",
          "dominant roll frequency with filter_wn = 60 [Hz]", ["c8_hover_wn60"],
          lambda c: roll_hz(c, "c8_hover_wn60"), 9.0, 0.5, fmt="{:.0f}", figures=["8.4"]),
    Claim("ch8.roll_amp_k3_0", "8.2.1", "(not in the dissertation)",
          "roll amplitude with k3 = 0 [rad]", ["c8_hover_k3_0"],
          lambda c: roll_amp(c, "c8_hover_k3_0"), 0.046, 0.005, fmt="{:.3f}", figures=["8.4"]),
    Claim("ch8.roll_amp_bl01", "8.2.1, fig. 8.4 (as probably run)",
          "figures described as smooth",
          "roll amplitude with a 0.1 boundary layer of the translational law [rad]",
          ["c8_hover_bl01"], lambda c: roll_amp(c, "c8_hover_bl01"), 0.008, 0.003, fmt="{:.3f}",
          figures=["8.4"], judge=holds(lambda c: roll_amp(c, "c8_hover_bl01") < 0.02)),
    Claim("ch8.bl01_pos_cost", "8.2.1", "(not in the dissertation)",
          "pos_rms with a 0.1 boundary layer over pos_rms with 0.001, minus 1", ["c8_hover_bl01",
                                                                                "c8_hover_dist"],
          lambda c: metric(c, "c8_hover_bl01", "pos_rms") / metric(c, "c8_hover_dist", "pos_rms") - 1,
          0.30, 0.02, fmt=lambda v: "%+d %%" % round(100 * v), figures=["8.4"]),
    Claim("ch8.roll_amp_teel", "8.2.1", "(not in the dissertation)",
          "roll amplitude with Teel's law (teel+asbs2) [rad]", ["c8_hover_teel"],
          lambda c: roll_amp(c, "c8_hover_teel"), 0.022, 0.003, fmt="{:.3f}", figures=["8.4"]),
    Claim("ch8.fig8_nodist_amp", "8.2.2, figs. 8.15-8.17",
          "(not stated: an oscillation without disturbance)",
          "roll amplitude on the figure-8 without disturbance, last 10 s [rad]",
          ["c8_fig8_nodist"], lambda c: roll_amp(c, "c8_fig8_nodist"), 0.19, 0.005, fmt="{:.2f}",
          figures=["8.15"]),
    Claim("ch8.thrust_1k_lo", "8.2", "(not in the dissertation: controller rate)",
          "thrust minimum over the last 5 s at a 1 kHz controller [N]", ["c8_hover_1k"],
          lambda c: float(np.min(tail(c.trace("c8_hover_1k"), "thrust", None, 5.0))), 5.66, 0.05,
          fmt="{:.1f}", figures=["8.10"]),
    Claim("ch8.thrust_1k_alternates", "8.2", "(not in the dissertation: controller rate)",
          "fraction of control steps at which the thrust increment changes sign, 1 kHz, last 5 s",
          ["c8_hover_1k"], lambda c: _alternation_of(tail(c.trace("c8_hover_1k"), "thrust", None,
                                                          5.0)), 0.32, 0.02, fmt="{:.2f}",
          figures=["8.10"]),
    Claim("ch8.thrust_1k_hi", "8.2", "(not in the dissertation: controller rate)",
          "thrust maximum over the last 5 s at a 1 kHz controller [N]", ["c8_hover_1k"],
          lambda c: float(np.max(tail(c.trace("c8_hover_1k"), "thrust", None, 5.0))), 7.41, 0.05,
          fmt="{:.1f}", figures=["8.10"]),
    # ---------------------------------------------------------------- Lee et al. 2010
    Claim("lee.helix_after5", "Lee et al. 2010, V, example 1",
          "the position error converges (figure only)", "max |p - p_d| for t ≥ 5 s [mm]",
          ["lee_helix"],
          lambda c: 1000 * float(np.max(pos_err(c.trace("lee_helix"))[c.trace("lee_helix").t >= 5])),
          0.49, 0.02, fmt="{:.2f}", figures=["lee2010.helix"],
          judge=holds(lambda c: float(np.max(pos_err(c.trace("lee_helix"))
                                             [c.trace("lee_helix").t >= 5])) < 1e-3)),
    Claim("lee.helix_final", "Lee et al. 2010, V, example 1", "(final error)",
          "final |p - p_d| [mm]", ["lee_helix"],
          lambda c: 1000 * float(pos_err(c.trace("lee_helix"))[-1]), 0.44, 0.02, fmt="{:.2f}",
          figures=["lee2010.helix"]),
    Claim("lee.flip_psi", "Lee et al. 2010, V, example 2",
          "recovers from an upside-down start (figure only)",
          "first time Ψ < 1e-4 [s]", ["lee_flip"],
          lambda c: first_below(c, "lee_flip", "attitude_error_psi", 1e-4), 2.6, 0.1, fmt="{:.1f}",
          figures=["lee2010.flip"],
          judge=holds(lambda c: float(c.trace("lee_flip")["attitude_error_psi"][-1]) < 1e-4)),
    # ---------------------------------------------------------------- Monte Carlo studies
    Claim("mc.default_fail_teel", "5 (conclusion 9.1)",
          "the robust law performs better than Teel's with regards to disturbance rejection",
          "failure rate of teel+asbs2 on the default study", ["default"],
          lambda c: fail_count(c, "default", "teel+asbs2")[0] / fail_count(c, "default", "teel+asbs2")[1],
          0.04, 1e-9, fmt=pct,
          judge=holds(lambda c: fail_count(c, "default", "rteel+asbs2")[0] <
                      fail_count(c, "default", "teel+asbs2")[0])),
    Claim("mc.default_fail_rteel", "9.1", "(robust law)", "failure rate of rteel+asbs2",
          ["default"], lambda c: fail_count(c, "default", "rteel+asbs2")[0] /
          fail_count(c, "default", "rteel+asbs2")[1], 0.0, 1e-9, fmt=pct),
    Claim("mc.default_rms_rteel", "9.1", "(robust law)", "median pos_rms of rteel+asbs2 [cm]",
          ["default"], lambda c: 100 * median(c, "default", "rteel+asbs2", "pos_rms"), 5.6, 0.1,
          fmt="{:.0f}"),
    Claim("mc.default_rms_teel", "9.1", "(Teel)", "median pos_rms of teel+asbs2 [cm]",
          ["default"], lambda c: 100 * median(c, "default", "teel+asbs2", "pos_rms"), 34.8, 0.3,
          fmt="{:.0f}"),
    Claim("mc.default_effort_ratio", "9.1", "(not in the dissertation)",
          "median effort_l2 of rteel+asbs2 over teel+asbs2", ["default"],
          lambda c: median(c, "default", "rteel+asbs2", "effort_l2") /
          median(c, "default", "teel+asbs2", "effort_l2"), 1160, 30, fmt=lambda v: "%d" % round(v, -1)),
    Claim("mc.default_tv_ratio", "9.1", "(not in the dissertation)",
          "median torque_tv of rteel+asbs2 over teel+asbs2", ["default"],
          lambda c: median(c, "default", "rteel+asbs2", "torque_tv") /
          median(c, "default", "teel+asbs2", "torque_tv"), 650, 20, fmt=lambda v: "%d" % round(v, -1)),
    Claim("mc.default_K_roll", "7.5", "(not stated: K̂ in the full loop)",
          "median final K̂_φ of rteel+asbs2 (from 5)", ["default"],
          lambda c: median(c, "default", "rteel+asbs2", "gain_final", 0), 19.0, 0.6, fmt="{:.0f}",
          note="the limit cycle keeps |z2| above ε, so K̂ grows"),
    Claim("mc.default_K_pitch", "7.5", "(pitch)", "median final K̂_θ of rteel+asbs2",
          ["default"], lambda c: median(c, "default", "rteel+asbs2", "gain_final", 1), 18.0, 0.6,
          fmt="{:.0f}"),
    Claim("mc.default_K_max", "7.5", "(max)", "max final K̂_φ, K̂_θ of rteel+asbs2",
          ["default"], lambda c: float(np.max(c.study("default").metric("rteel+asbs2", "gain_final")[:, :2])),
          63.0, 1.0, fmt="{:.0f}"),
    Claim("mc.default_K_teel", "7.5", "(under Teel's law)", "median final K̂_φ of teel+asbs2",
          ["default"], lambda c: median(c, "default", "teel+asbs2", "gain_final", 0), 3.5, 0.2,
          fmt="{:.1f}"),
    Claim("mc.inertia_abs_4x", "6 (robust against parametric uncertainty)",
          "adaptive backstepping is robust against parametric uncertainty",
          "failures of rteel+abs at a true inertia 4 times the model (of 10)", ["inertia"],
          lambda c: float(np.sum(c.study("inertia").point(c.study("inertia").n_points - 1)
                                 .status["rteel+abs"] != 0)), 10, 0, fmt="{:.0f}",
          judge=holds(lambda c: np.sum(c.study("inertia").point(c.study("inertia").n_points - 1)
                                       .status["rteel+abs"] != 0) == 0),
          note="see mc.inertia_abs_ok_up_to and mc.inertia_others_fail"),
]

def _inertia_fails(ctx, variants):
    s = ctx.study("inertia")
    return sum(valid_failures(s.point(p).status[v])[0] for p in range(s.n_points)
               for v in variants)


def _inertia_ok_up_to(ctx, v):
    """The largest swept inertia scale up to which the variant never fails."""
    s = ctx.study("inertia")
    col = s.sweep_columns.index("vehicle.inertia_scale")
    last = float("nan")
    for p in np.argsort(s.sweep_point[:, col]):
        if valid_failures(s.point(int(p)).status[v])[0] > 0:
            break
        last = float(s.sweep_point[p, col])
    return last


def _status(ctx, run):
    tr = ctx.trace(run)
    return tr.status, tr.status_name


CLAIMS += [
    Claim("mc.inertia_abs_ok_up_to", "6", "(robust against parametric uncertainty)",
          "largest true/model inertia scale up to which rteel+abs never fails", ["inertia"],
          lambda c: _inertia_ok_up_to(c, "rteel+abs"), 2.83, 0.01, fmt="{:.3g}"),
    Claim("mc.inertia_others_fail", "6, 7", "(robust against parametric uncertainty)",
          "failures of every other variant over the whole inertia sweep (0.25-4 times)",
          ["inertia"], lambda c: float(_inertia_fails(c, [v for v in c.study("inertia").variants
                                                        if v != "rteel+abs"])), 0, 0,
          fmt="{:.0f}"),
    Claim("mix.asbs1_03", "-", "(the mixer is not in the dissertation's simulations)",
          "rteel+asbs1, mixer, thrust/weight 2.5, torque disturbance 0.3: time it overturns [s]",
          ["mix_asbs1_03"], lambda c: (metric(c, "mix_asbs1_03", "fail_time_s"),
                                       "%s at %.1f s" % (_status(c, "mix_asbs1_03")[1],
                                                         metric(c, "mix_asbs1_03", "fail_time_s"))),
          6.97, 0.05),
    Claim("mix.asbs2_03", "-", "(mixer)", "the same for rteel+asbs2 [s]", ["mix_asbs2_03"],
          lambda c: (metric(c, "mix_asbs2_03", "fail_time_s"),
                     "%s at %.1f s" % (_status(c, "mix_asbs2_03")[1],
                                       metric(c, "mix_asbs2_03", "fail_time_s"))), 3.955, 0.05),
    Claim("mix.bs_1", "-", "(mixer)", "status of rteel+bs with a unit torque disturbance",
          ["mix_bs_1"], lambda c: (float(_status(c, "mix_bs_1")[0]), _status(c, "mix_bs_1")[1]),
          0, 0),
    Claim("lee.flip_psi_final", "Lee et al. 2010, V, example 2", "(final attitude error)",
          "Ψ at the end of the 6 s run", ["lee_flip"],
          lambda c: float(c.trace("lee_flip")["attitude_error_psi"][-1]), 2.2e-16, 1e-15,
          fmt=sci(0)),
    Claim("mc.default_same8", "-", "(not in the dissertation)",
          "samples where teel+asbs2 and teel+sbs fail, counted once (the same cases: 8)",
          ["default"], lambda c: float(np.sum((c.study("default").status["teel+asbs2"] != 0) |
                                              (c.study("default").status["teel+sbs"] != 0))), 8, 0,
          fmt="{:.0f}"),
    Claim("mc.default_hl", "-", "(not in the dissertation)",
          "Hodges-Lehmann shift of pos_rms, rteel+asbs2 - teel+sbs, over all pairs [m]",
          ["default"], lambda c: _comparison(c, "rteel+asbs2", "hl_shift"), -0.3816, 0.005,
          fmt="{:.2f}"),
    Claim("mc.default_survivor_median", "-", "(not in the dissertation)",
          "median paired difference of pos_rms over the survivor pairs, rteel+asbs2 [m]",
          ["default"], lambda c: _comparison(c, "rteel+asbs2", "median_diff"), -0.2734, 0.005,
          fmt="{:.2f}"),
]


def _comparison(ctx, variant, field):
    with h5py.File(ctx.path("default"), "r") as f:
        rec = f["comparison"][variant]["pos_rms"][()]
        return float(np.asarray(rec[field]).ravel()[0])


# The disturbance sweep (experiments/disturbance_sweep.ini, 100 samples per amplitude).
def _sweep_rate(ctx, amp, v):
    k, n = valid_failures(sweep_point(ctx.study("dist_sweep"), "disturbance.force.amplitude",
                                      amp).status[v])
    return k / n


def _sweep_first_fail(ctx, v):
    s = ctx.study("dist_sweep")
    col = s.sweep_columns.index("disturbance.force.amplitude")
    for p in np.argsort(s.sweep_point[:, col]):
        if valid_failures(s.point(int(p)).status[v])[0] > 0:
            return float(s.sweep_point[p, col])
    return float("nan")


def _rteel_range(ctx, amp):
    """(min, "min-max %") of the rteel+* failure rates; the display carries both ends, so
    the ctest's display comparison checks the maximum too."""
    rates = [_sweep_rate(ctx, amp, v) for v in ctx.study("dist_sweep").variants
             if v.startswith("rteel+")]
    return min(rates), "%d-%d %%" % (round(100 * min(rates)), round(100 * max(rates)))


def _sens(ctx, v, metric, parameter):
    """(S1, S1 lo, S1 hi, ST, ST lo, ST hi) from `quadmc summarize --sensitivity`."""
    with h5py.File(ctx.path("sens64"), "r") as f:
        g = f["sensitivity"][v][metric]
        rec = g[()]
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in rec["parameter"]]
        r = rec[names.index(parameter)]
        return {k: float(r[k]) for k in rec.dtype.names if k != "parameter"}


def _sens_base_rows(ctx):
    """R N: the base rows of all replicates of the sens64 design."""
    with h5py.File(ctx.path("sens64"), "r") as f:
        g = f["sensitivity"]
        return float(int(g.attrs.get("replicates", 1)) * int(g.attrs["base_samples"]))


CLAIMS += [
    Claim("sweep.teel_first_fail", "5 (disturbance rejection)", "(a sweep is not in the "
          "dissertation)", "smallest swept force amplitude at which teel+sbs fails [m/s²]",
          ["dist_sweep"], lambda c: _sweep_first_fail(c, "teel+sbs"), 2.0, 0.0, fmt="{:.0f}"),
    Claim("sweep.teel_at3", "5", "(sweep)", "failure rate of teel+sbs at amplitude 3",
          ["dist_sweep"], lambda c: _sweep_rate(c, 3, "teel+sbs"), 0.75, 0.02, fmt=pct),
    Claim("sweep.rteel_at3", "5", "(sweep)", "largest failure rate of the rteel+* laws at 3",
          ["dist_sweep"], lambda c: max(_sweep_rate(c, 3, v) for v in c.study("dist_sweep").variants
                                        if v.startswith("rteel+")), 0.0, 0.0, fmt=pct),
    Claim("sweep.rteel_at4", "5", "(sweep)", "failure rates of the rteel+* laws at 4 (range)",
          ["dist_sweep"], lambda c: _rteel_range(c, 4), 0.29, 0.02),
    Claim("sens.rteel_phase_st", "-", "(sensitivity is not in the dissertation)",
          "ST of disturbance.force.phase for pos_rms of rteel+asbs2 (N = 64)", ["sens64"],
          lambda c: _sens(c, "rteel+asbs2", "pos_rms", "disturbance.force.phase")["st"], 0.225,
          0.01, fmt="{:.1f}"),
    Claim("sens.rteel_phase_st_lo", "-", "(sensitivity)",
          "lower end of that ST's 95 % interval", ["sens64"],
          lambda c: _sens(c, "rteel+asbs2", "pos_rms", "disturbance.force.phase")["st_ci_lo"],
          -0.221, 0.005, fmt="{:.2f}"),
    Claim("sens.attitude_st_max", "-", "(sensitivity)",
          "largest upper ST interval end of the inertia and torque parameters, pos_rms and "
          "pos_tail_max, every variant (rounded up)", ["sens64"],
          lambda c: max(_sens(c, v, m, p)["st_ci_hi"] for v in c.study("sens64").variants
                        for m in ("pos_rms", "pos_tail_max")
                        for p in ("vehicle.inertia_xx", "vehicle.inertia_yy", "vehicle.inertia_zz",
                                  "disturbance.torque.amplitude", "disturbance.torque.frequency",
                                  "disturbance.torque.phase")), 0.008, 0.003,
          fmt=lambda v: "%.2f" % (math.ceil(v * 100) / 100)),
    Claim("sens.teel_fail_rows", "-", "(sensitivity)",
          "base rows of teel+sbs with a failed run among their k + 2 rows (of R N = 640)",
          ["sens64"],
          lambda c: _sens_base_rows(c) - _sens(c, "teel+sbs", "pos_rms", "vehicle.mass")["n_rows"],
          117, 0, fmt="{:.0f}"),
]


# The baselines table: failures, median pos_rms and effort_l2 on experiments/baselines.ini,
# the force-disturbance margin of experiments/margin_disturbance.ini.
BASELINE_ROWS = (("rteel+asbs2", 0, 0.056, 10.9, 3.59), ("teel+asbs2", 8, 0.348, 0.0094, 2.19),
                 ("lee", 0, 0.175, 0.0100, 3.75), ("pid", 0, 0.371, 0.00909, 4.38))
for _v, _f, _r, _e, _m in BASELINE_ROWS:
    _k = _v.replace("+", "_")
    CLAIMS += [
        Claim("base.%s.failures" % _k, "-", "(baselines are not in the dissertation)",
              "failures of %s on experiments/baselines.ini (of 200)" % _v, ["baselines"],
              (lambda v: lambda c: float(fail_count(c, "baselines", v)[0]))(_v), _f, 0,
              fmt="{:.0f}"),
        Claim("base.%s.pos_rms" % _k, "-", "(baselines)", "median pos_rms of %s [m]" % _v,
              ["baselines"], (lambda v: lambda c: median(c, "baselines", v, "pos_rms"))(_v), _r,
              0.002, fmt="{:.3f}"),
        Claim("base.%s.effort" % _k, "-", "(baselines)", "median effort_l2 of %s" % _v,
              ["baselines"], (lambda v: lambda c: median(c, "baselines", v, "effort_l2"))(_v), _e,
              0.02 * _e, fmt="{:#.3g}"),
        Claim("base.%s.margin" % _k, "-", "(baselines)",
              "force-disturbance margin of %s [m/s²] (failure rate ≤ 5 %%)" % _v, ["margin_force"],
              (lambda v: lambda c: margin_display(c, "margin_force", v, 1, 2))(_v), _m, 0.1),
    ]
CLAIMS += [
    Claim("base.rms_ratio_lee", "-", "(baselines)", "median pos_rms of lee over rteel+asbs2",
          ["baselines"], lambda c: median(c, "baselines", "lee", "pos_rms") /
          median(c, "baselines", "rteel+asbs2", "pos_rms"), 3.1, 0.1, fmt="{:.0f}"),
    Claim("base.rms_ratio_pid", "-", "(baselines)", "median pos_rms of pid over rteel+asbs2",
          ["baselines"], lambda c: median(c, "baselines", "pid", "pos_rms") /
          median(c, "baselines", "rteel+asbs2", "pos_rms"), 6.6, 0.2, fmt="{:.1f}"),
    Claim("base.effort_ratio", "-", "(baselines)",
          "median effort_l2 of rteel+asbs2 over the mean of lee's and pid's", ["baselines"],
          lambda c: median(c, "baselines", "rteel+asbs2", "effort_l2") /
          (0.5 * (median(c, "baselines", "lee", "effort_l2") +
                  median(c, "baselines", "pid", "effort_l2"))), 1160, 60,
          fmt=lambda v: "%d" % round(v, -2)),
]



def _rare(ctx, variant, attr):
    """An attribute of /rare/<variant> of the rare_sus run."""
    with h5py.File(ctx.path("rare_sus"), "r") as f:
        return float(f["rare"][variant].attrs[attr])


def _crude_rate(ctx, variant, what="rate"):
    """The failure rate of the 50 000 crude samples (rate, lo or hi of its Wilson CI)."""
    n_failed, n_valid = fail_count(ctx, "rare_crude", variant)
    if what == "rate":
        return n_failed / n_valid
    lo, hi = wilson(n_failed, n_valid)
    return float(lo if what == "lo" else hi)


CLAIMS += [
    Claim("rare.crude_rteel", "-", "(rare events are not in the dissertation)",
          "failure rate of rteel+sbs over 50 000 crude samples (experiments/rare_failure.ini)",
          ["rare_crude"], lambda c: _crude_rate(c, "rteel+sbs"), 0.0117, 0.0005,
          fmt="{:.4f}"),
    Claim("rare.crude_rteel_lo", "-", "(rare events are not in the dissertation)",
          "lower end of its Wilson 95 % interval", ["rare_crude"],
          lambda c: _crude_rate(c, "rteel+sbs", "lo"), 0.0108, 0.0005, fmt="{:.4f}"),
    Claim("rare.crude_rteel_hi", "-", "(rare events are not in the dissertation)",
          "upper end of its Wilson 95 % interval", ["rare_crude"],
          lambda c: _crude_rate(c, "rteel+sbs", "hi"), 0.0127, 0.0005, fmt="{:.4f}"),
    Claim("rare.sus_rteel", "-", "(rare events are not in the dissertation)",
          "P(failure) of rteel+sbs by subset simulation, N = 500 per level", ["rare_sus"],
          lambda c: _rare(c, "rteel+sbs", "probability"), 0.0136, 0.0005, fmt="{:.4f}"),
    Claim("rare.sus_rteel_lo", "-", "(rare events are not in the dissertation)",
          "lower end of its 95 % interval", ["rare_sus"],
          lambda c: _rare(c, "rteel+sbs", "ci_lo"), 0.0074, 0.0005, fmt="{:.4f}"),
    Claim("rare.sus_rteel_hi", "-", "(rare events are not in the dissertation)",
          "upper end of its 95 % interval", ["rare_sus"],
          lambda c: _rare(c, "rteel+sbs", "ci_hi"), 0.0249, 0.0005, fmt="{:.4f}"),
    Claim("rare.sus_rteel_sims", "-", "(rare events are not in the dissertation)",
          "simulations the subset estimate of rteel+sbs took", ["rare_sus"],
          lambda c: _rare(c, "rteel+sbs", "evaluations"), 950, 0, fmt="{:.0f}"),
    Claim("rare.crude_teel", "-", "(rare events are not in the dissertation)",
          "failure rate of teel+sbs over the same 50 000 crude samples", ["rare_crude"],
          lambda c: _crude_rate(c, "teel+sbs"), 0.5, 0.5, fmt="{:.3f}"),
    Claim("rare.sus_teel", "-", "(rare events are not in the dissertation)",
          "P(failure) of teel+sbs by subset simulation", ["rare_sus"],
          lambda c: _rare(c, "teel+sbs", "probability"), 0.546, 0.005, fmt="{:.3f}"),
]

# The turbulence table (experiments/turbulence.ini: W20 swept over 0..16 m/s, 30 cases).
TURB_LAWS = ("rteel+asbs2", "teel+sbs", "lee", "pid")


def _turb_point(ctx, w20):
    return sweep_point(ctx.study("turbulence"), "wind.w20_m_s", w20)


def _turb_fail(ctx, w20, laws):
    """Failure rate and its display "rate [Wilson 95 % CI]" ("0" for none) of `laws`, all
    alike; when they differ, the display is "lo-hi" (and the README table disagrees)."""
    pt = _turb_point(ctx, w20)
    laws = [v for v in pt.variants if laws(v)]
    counts = [valid_failures(pt.status[v]) for v in laws]
    k = [c[0] for c in counts]
    n = counts[0][1]
    if min(k) != max(k):
        return max(k) / n, "%.3g-%.3g" % (min(k) / n, max(k) / n)
    return rate_display(k[0], n)


def is_teel(v):
    return v.startswith("teel+")


def is_other(v):
    return not v.startswith("teel+") and v != "rteel+abs"


def rate_display(k, n):
    lo, hi = wilson(k, n)
    return k / n, "0" if k == 0 else "%.3f [%.3f, %.3f]" % (k / n, lo, hi)


TURB_EXPECTED = {  # W20: failure rate teel+*, rteel+abs; median pos_rms of TURB_LAWS
    0: (0.0, 0.0, 0.108, 0.248, 0.312, 0.312), 4: (0.0, 0.667, 0.106, 0.392, 0.320, 0.332),
    8: (0.067, 0.567, 0.137, 0.644, 0.333, 0.415), 12: (0.233, 0.333, 0.184, 1.065, 0.349, 0.505),
    16: (0.367, 0.267, 0.239, 1.212, 0.373, 0.628)}
for _w, _e in TURB_EXPECTED.items():
    CLAIMS += [
        Claim("turb.w%d.fail_teel" % _w, "-", "(turbulence is not in the dissertation)",
              "failure rate of every teel+* law (all alike) at W20 = %d m/s" % _w, ["turbulence"],
              (lambda w: lambda c: _turb_fail(c, w, is_teel))(_w), _e[0], 1e-3),
        Claim("turb.w%d.fail_rteel_abs" % _w, "-", "(turbulence)",
              "failure rate of rteel+abs at W20 = %d m/s" % _w, ["turbulence"],
              (lambda w: lambda c: _turb_fail(c, w, lambda v: v == "rteel+abs"))(_w), _e[1],
              1e-3),
        Claim("turb.w%d.fail_others" % _w, "-", "(turbulence)",
              "failure rate of every other law (rteel+*, lee, pid) at W20 = %d m/s" % _w,
              ["turbulence"], (lambda w: lambda c: _turb_fail(c, w, is_other))(_w), 0.0, 1e-3),
    ]
    for _v, _x in zip(TURB_LAWS, _e[2:]):
        CLAIMS.append(Claim(
            "turb.w%d.rms_%s" % (_w, _v.replace("+", "_")), "-", "(turbulence)",
            "median pos_rms of %s at W20 = %d m/s [m]" % (_v, _w), ["turbulence"],
            (lambda w, v: lambda c: float(np.median(_turb_point(c, w).metric(v, "pos_rms"))))(_w, _v),
            _x, 2e-3, fmt="{:.3f}"))

# The delay and lag margins (experiments/delay_margin.ini, 40 cases, failure rate <= 5 %).
MARGIN_LAWS = ("rteel+asbs2", "rteel+asbs1", "rteel+sbs", "rteel+bs", "rteel+abs", "teel+asbs2",
               "teel+asbs1", "teel+sbs", "teel+bs", "teel+abs", "lee", "pid")
# Stability margins (a sustained oscillation is a failure: quadmc margin's default) and
# divergence margins (fail.oscillation = false; the margins before issue 36.4).
_NONE = float("nan")  # no margin in the range (fails at its start)
MARGIN_EXPECTED = {  # law: (delay margin [s], lag margin [s]); nan: none found in the range
    "rteel+asbs2": (_NONE, _NONE), "rteel+asbs1": (_NONE, _NONE), "rteel+sbs": (_NONE, _NONE),
    "rteel+bs": (_NONE, _NONE), "rteel+abs": (_NONE, _NONE),
    "teel+asbs2": (0.0102, 0.067), "teel+asbs1": (0.0102, 0.066), "teel+sbs": (0.0305, 0.094),
    "teel+bs": (0.0422, 0.109), "teel+abs": (0.0297, 0.091), "lee": (0.0195, 0.111),
    "pid": (0.0570, 0.116)}
MARGIN_DIV_EXPECTED = {  # the same, divergence only
    "rteel+asbs2": (0.0125, 0.061), "rteel+asbs1": (0.0133, 0.061), "rteel+sbs": (0.0352, 0.100),
    "rteel+bs": (0.0344, 0.095), "rteel+abs": (float("nan"), 0.011),
    "teel+asbs2": (0.0164, 0.078), "teel+asbs1": (0.0164, 0.078), "teel+sbs": (0.0391, 0.141),
    "teel+bs": (0.0422, 0.147), "teel+abs": (0.0297, 0.094), "lee": (0.0258, 0.177),
    "pid": (0.0781, float("nan"))}
for _suffix, _what, _expected in (("", "stability", MARGIN_EXPECTED),
                                  ("_div", "divergence", MARGIN_DIV_EXPECTED)):
    for _v, (_d, _l) in _expected.items():
        _k = _v.replace("+", "_")
        CLAIMS += [
            Claim("act.%s.delay%s" % (_k, _suffix), "-", "(the dissertation does not model delay)",
                  "%s delay margin of %s with a 20 ms motor lag [ms]" % (_what, _v),
                  ["margin_delay" + _suffix],
                  (lambda v, r: lambda c: margin_display(c, r, v, 1000, 1, "ms"))(
                      _v, "margin_delay" + _suffix), _d, 0.0011),
            Claim("act.%s.lag%s" % (_k, _suffix), "-", "(the dissertation does not model motors)",
                  "%s motor-lag margin of %s without delay [ms]" % (_what, _v),
                  ["margin_lag" + _suffix],
                  (lambda v, r: lambda c: margin_display(c, r, v, 1000, 0, "ms"))(
                      _v, "margin_lag" + _suffix), _l, 0.0021),
        ]

# The chapter 8 limit cycle against the motor lag (last 10 s of 30 s). At 50 ms the cycle is
# irregular and round-off sensitive: when the vector math changed in its last bits (glibc to
# Highway, docs/design.md "Batched engine") its roll amplitude moved from 0.447 to 0.463 rad
# and its pos_rms from 0.0690 to 0.0686 m (the 0-20 ms rows did not move); the values below
# are those of the current math.
LAG_EXPECTED = {0: (0.205, 0.210, 3.00, 35.84, 0.0404), 10: (0.214, 0.221, 3.00, 30.22, 0.0429),
                20: (0.217, 0.227, 3.10, 37.8, 0.0463), 50: (0.463, 0.332, 3.20, 53.47, 0.0686)}
for _ms, _e in LAG_EXPECTED.items():
    _r = "c8_lag_%d" % _ms
    CLAIMS += [
        Claim("lag%d.roll" % _ms, "-", "(motors are not modelled)", "roll amplitude [rad]", [_r],
              (lambda r: lambda c: roll_amp(c, r))(_r), _e[0], 0.005, fmt="{:.3f}"),
        Claim("lag%d.pitch" % _ms, "-", "(motors)", "pitch amplitude [rad]", [_r],
              (lambda r: lambda c: osc_amp(c, r, 1))(_r), _e[1], 0.005,
              fmt="{:.3f}"),
        Claim("lag%d.hz" % _ms, "-", "(motors)",
              "dominant roll frequency [Hz] (the spectrum of 10 s resolves 0.1 Hz)", [_r],
              (lambda r: lambda c: roll_hz(c, r))(_r), _e[2], 0.15, fmt="{:.1f}"),
        Claim("lag%d.torque_tv" % _ms, "-", "(motors)", "torque_tv [N m/s]", [_r],
              (lambda r: lambda c: metric(c, r, "torque_tv"))(_r), _e[3], 0.03 * _e[3],
              fmt="{:.4g}"),
        Claim("lag%d.pos_rms" % _ms, "-", "(motors)", "pos_rms [m]", [_r],
              (lambda r: lambda c: metric(c, r, "pos_rms"))(_r), _e[4], 0.002, fmt="{:.4f}"),
    ]


# --------------------------------------------------------------------------- README tables
# Generated README blocks: <!-- claims-table:NAME --> ... <!-- /claims-table -->, each cell
# a claim id in braces, e.g. "{act.lee.delay} ms", or literal text.

TABLES = {
    "baselines": [
        "| variant | failures | median `pos_rms` [m] | median `effort_l2` | force-disturbance margin [m/s²] |",
        "|---|---|---|---|---|"] + [
        "| `%s` | {base.%s.failures} / 200 | {base.%s.pos_rms} | {base.%s.effort} | {base.%s.margin} |"
        % ((v,) + (v.replace("+", "_"),) * 4) for v, *_ in BASELINE_ROWS],
    "turbulence": [
        "| W20 [m/s] | failure rate: every `teel+*` (the five alike) | `rteel+abs` | every other law "
        "| median pos_rms: rteel+asbs2 | teel+sbs | lee | pid |",
        "|---|---|---|---|---|---|---|---|"] + [
        "| %s | {turb.w%d.fail_teel} | {turb.w%d.fail_rteel_abs} | {turb.w%d.fail_others} "
        "| {turb.w%d.rms_rteel_asbs2} m | {turb.w%d.rms_teel_sbs} m | {turb.w%d.rms_lee} m "
        "| {turb.w%d.rms_pid} m |" % ((TURB_LABEL.get(w, str(w)),) + (w,) * 7) for w in TURB_W20],
    "margins": [
        "| law | delay margin (τ_m = 20 ms) | divergence only | lag margin τ_m (no delay) "
        "| divergence only |", "|---|---|---|---|---|"] + [
        "| %s | {act.%s.delay} | {act.%s.delay_div} | {act.%s.lag} | {act.%s.lag_div} |"
        % ((v,) + (v.replace("+", "_"),) * 4) for v in MARGIN_LAWS],
    "limit_cycle": [
        "| motor lag τ_m | roll amplitude | pitch amplitude | roll frequency | torque_tv | pos_rms |",
        "|---|---|---|---|---|---|"] + [
        "| %d ms | {lag%d.roll} rad | {lag%d.pitch} rad | {lag%d.hz} Hz | {lag%d.torque_tv} N m/s "
        "| {lag%d.pos_rms} m |" % ((m,) * 6) for m in LAGS_MS],
}


# --------------------------------------------------------------------------- README outputs
# Generated README code blocks: <!-- claims-output:NAME --> ... <!-- /claims-output -->.

def _until(prefix):
    """The lines from the first table header ("variant ...") through the end of the table
    that follows the first line starting with prefix, then "..." (the README shows the
    head of a long printout)."""
    def keep(lines):
        i = next(k for k, l in enumerate(lines) if l.startswith("variant"))
        j = next(k for k, l in enumerate(lines) if l.startswith(prefix))
        j = next((k for k in range(j, len(lines)) if not lines[k].strip()), len(lines))
        return lines[i:j] + ["..."]
    return keep


def _sens_excerpt(lines):
    head = [l for l in lines if l.startswith("Sobol indices") or l.startswith("variant ")][:2]
    rows = [l for l in lines if l.split()[:1] in (["rteel+asbs2"], ["teel+sbs"]) and
            len(l.split()) > 1 and l.split()[1] in ("failure", "pos_rms")]
    return head + rows


def _margin_table(lines):
    i = next(k for k, l in enumerate(lines) if l.startswith("margin of "))
    return [l for l in lines[i:] if l.strip() and not l.startswith("->")]


OUTPUTS = {
    "first_study": Output(["first"], ["summarize", "{work}/first.h5", "--metric", "pos_rms"],
                          _until("pos_rms [m]")),
    "default_summary": Output(["default"], ["summarize", "{work}/default.h5"],
                              _until("pos_rms, survivors only")),
    "sensitivity": Output(["sens64"], None, _sens_excerpt),
    "margin": Output(["margin_all"], None, _margin_table),
    "rare": Output(["rare_sus"], None, lambda lines: [l for l in lines if l.strip() and
                                                      not l.startswith("->")]),
}
