#!/usr/bin/env python3
"""The dissertation's simulation figures 5.2-5.6, 6.5-6.9, 7.5-7.23 and 8.1-8.22 from quadmc runs,
and the two numerical examples of Lee et al. 2010 (ids lee2010.helix, lee2010.flip).

This file is the single place that says which simulations a figure needs (RUNS) and what
each figure shows (FIGURES); scripts/reproduce_figures.sh only calls it:

    figures.py --quadmc build/quadmc --data OUT/data      # run the simulations -> OUT/data/<run>.h5
    figures.py --data OUT/data --out OUT                  # plot -> OUT/fig_<chapter>_<number>.png
    figures.py --quadmc Q --data D --out O --only 5.2,8.3 # both steps, for a subset
    figures.py --list-runs                                # the quadmc simulate command lines

Run with /usr/bin/python3 (Debian's numpy, h5py, matplotlib); see scripts/quadmc_plot.py.
"""

import argparse
import os
import shlex
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import List, Optional, Tuple

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import quadmc_plot as qp  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG_DIR = os.path.join(ROOT, "experiments", "figures")

# Colours as named in the printed captions, so the PNGs read like the dissertation's.
BLUE, GREEN, RED = "tab:blue", "tab:green", "tab:red"
RUN_WIDTHS = (2.4, 1.1)          # line width of a panel's first, second... run


# --------------------------------------------------------------------------- runs

@dataclass(frozen=True)
class Run:
    config: str                      # file in experiments/figures/
    variant: str
    label: str                       # legend text, as the caption names the run
    sets: Tuple[str, ...] = ()       # --set key=value overrides

    def command(self, quadmc, config_dir, out):
        cmd = [quadmc, "simulate", os.path.join(config_dir, self.config), "--variant", self.variant]
        for s in self.sets:
            cmd += ["--set", s]
        return cmd + ["--out", out, "--quiet"]


NO_TORQUE = ("disturbance.torque.amplitude=0",)
NO_DIST_QUAD = ("disturbance.force.amplitude=0", "disturbance.torque.amplitude=0")
X0_A, X0_B = "x0 = (0.5, 0.2, 0.1)", "x0 = (0.5, 0.5, 0.5)"

RUNS = {
    # chapter 5: triple integrator
    "fig5_2_x0a": Run("fig5_2.ini", "teel", X0_A),
    "fig5_2_x0b": Run("fig5_2.ini", "teel", X0_B, ("initial.x=0.5,0.5,0.5",)),
    "fig5_3": Run("fig5_3.ini", "teel", "x0 = (0, 0, 0), δ = 0.1 sin t"),
    "fig5_4_x0a": Run("fig5_4.ini", "rteel", X0_A),
    "fig5_4_x0b": Run("fig5_4.ini", "rteel", X0_B, ("initial.x=0.5,0.5,0.5",)),
    "fig5_5": Run("fig5_5.ini", "rteel", "x0 = (0, 0, 0), δ = 0.1 sin t"),
    "fig5_6": Run("fig5_6.ini", "rteel", "x0 = (0.5, 0.5, 0.5), δ = 0.1 sin t"),
    # chapter 6: attitude plant, adaptive backstepping
    "att_abs_dist": Run("fig6_5-6_9_attitude_abs.ini", "abs", "with disturbance"),
    "att_abs_nodist": Run("fig6_5-6_9_attitude_abs.ini", "abs", "without disturbance", NO_TORQUE),
    # chapter 7: smc2 example plant
    "smc_tanh10": Run("fig7_5-7_7_smc_boundary_layer.ini", "smc", "tanh(10x)"),
    "smc_tanh500": Run("fig7_5-7_7_smc_boundary_layer.ini", "smc", "tanh(500x)",
                       ("gains.smc.width=0.002",)),
    "asmc1": Run("fig7_8-7_11_smc_adaptive.ini", "asmc1", "method 1 adaptation"),
    "asmc2": Run("fig7_8-7_11_smc_adaptive.ini", "asmc2", "method 2 adaptation"),
    "sbs1": Run("fig7_12-7_14_sliding_backstepping.ini", "sbs1", "u1"),
    "sbs2": Run("fig7_12-7_14_sliding_backstepping.ini", "sbs2", "u2"),
    # chapter 7: attitude plant, adaptive sliding backstepping (Plestan law)
    "att_asbs2_dist": Run("fig7_15-7_23_attitude_asbs2.ini", "asbs2", "with disturbance"),
    "att_asbs2_nodist": Run("fig7_15-7_23_attitude_asbs2.ini", "asbs2", "without disturbance",
                            NO_TORQUE),
    # chapter 8: full quadrotor
    "hover_dist": Run("fig8_1-8_11_hover.ini", "rteel+asbs2", "with disturbance"),
    "hover_nodist": Run("fig8_1-8_11_hover.ini", "rteel+asbs2", "without disturbance",
                        NO_DIST_QUAD),
    "fig8_dist": Run("fig8_12-8_22_figure8.ini", "rteel+asbs2", "with disturbance"),
    "fig8_nodist": Run("fig8_12-8_22_figure8.ini", "rteel+asbs2", "without disturbance",
                       NO_DIST_QUAD),
    # Lee, Leok, McClamroch 2010: the geometric SE(3) baseline on the paper's examples
    "lee_helix": Run("lee2010_helix.ini", "lee", "lee (geometric SE(3))"),
    "lee_flip": Run("lee2010_flip.ini", "lee", "lee (geometric SE(3))"),
}


# --------------------------------------------------------------------------- figures

@dataclass
class Curve:
    run: str                         # key of RUNS
    data: str                        # /trace/<data>
    col: Optional[int] = None        # column of an n x k dataset
    color: Optional[str] = None
    reference: bool = False          # dashed, drawn on top
    label: Optional[str] = None      # default: the run's label ("reference" for a reference)


@dataclass
class Panel:
    title: str
    ylabel: str
    curves: List[Curve]
    xlabel: str = "t [s]"
    kind: str = "time"               # "time" or "3d" (curves: data = position, z drawn as -z)


@dataclass
class Figure:
    id: str                          # "5.2"
    title: str
    panels: List[Panel]
    ncols: int = 1
    sharex: bool = True

    @property
    def filename(self):
        return "fig_%s.png" % self.id.replace(".", "_")

    def runs(self):
        out = []
        for p in self.panels:
            for c in p.curves:
                if c.run not in out:
                    out.append(c.run)
        return out


def curves(data, col, runs, ref=None, ref_label=None):
    """Curves of one signal for [(run, colour), ...], plus a dashed reference from the first run
    (black: the captions' reference colours clash with run colours of other figures)."""
    out = [Curve(r, data, col, color) for r, color in runs]
    if ref is not None:
        out.append(Curve(runs[0][0], ref, col, None, reference=True, label=ref_label))
    return out


def _chapter5():
    signals = [("x", 0, "$x_1$ [-]", "(a) $x_1$"), ("x", 1, "$x_2$ [1/s]", "(b) $x_2$"),
               ("x", 2, "$x_3$ [1/s²]", "(c) $x_3$"), ("u", None, "$u$ [1/s³]", "(d) control action $u$")]

    def fig(fid, title, runs):
        return Figure(fid, title, [Panel(t, yl, curves(d, c, runs)) for d, c, yl, t in signals],
                      ncols=2)

    return [
        fig("5.2", "Fig. 5.2: System response with Teel's controller, no disturbance",
            [("fig5_2_x0a", BLUE), ("fig5_2_x0b", GREEN)]),
        fig("5.3", "Fig. 5.3: Teel's controller, sinusoidal input disturbance of amplitude 0.1",
            [("fig5_3", BLUE)]),
        fig("5.4", "Fig. 5.4: Robust bounded controller without disturbance",
            [("fig5_4_x0a", BLUE), ("fig5_4_x0b", GREEN)]),
        fig("5.5", "Fig. 5.5: Robust bounded controller, zero initial conditions, "
                   "disturbance 0.1 sin t", [("fig5_5", BLUE)]),
        fig("5.6", "Fig. 5.6: Robust bounded controller, x0 = (0.5, 0.5, 0.5), "
                   "disturbance 0.1 sin t", [("fig5_6", BLUE)]),
    ]


def _chapter6():
    # Sub-panels (a)-(c) as printed, which split the quantities differently from the main
    # captions (e.g. 6.6 (c) is Î_φ): one-run panels blue = actual, two-run panels blue =
    # without, green = with disturbance; references black dashed (green in the printed ones).
    nd, wd = "att_abs_nodist", "att_abs_dist"
    both = [(nd, BLUE), (wd, GREEN)]
    rad, nm = "[rad]", "[N m]"

    def ang(i, sym, runs, sub):
        return Panel(sub, "$\\%s$ %s" % (sym, rad),
                     curves("euler", i, runs, ref="euler_ref", ref_label="$\\%s_d$ (reference)" % sym))

    def gain(i, sym, sub):
        return Panel(sub, "$\\hat{I}_\\%s$ [-]" % sym, curves("gain", i, both))

    def tau(i, sym, runs, sub):
        return Panel(sub, "$\\tau_\\%s$ %s" % (sym, nm), curves("torque", i, runs))

    ref6 = "φ_d = 0.2 sin(πt), θ_d = 0.2 sin(πt/2), ψ_d = 0;  δ = 0.1 (sin 2πt, sin 5πt, sin 7πt)"
    return [
        Figure("6.5", "Fig. 6.5: Adaptive backstepping (abs), φ and θ tracking\n" + ref6, [
            ang(0, "phi", [(nd, BLUE)], "(a) φ without disturbance"),
            ang(0, "phi", [(wd, BLUE)], "(b) φ with disturbance"),
            ang(1, "theta", [(nd, BLUE)], "(c) θ without disturbance")]),
        Figure("6.6", "Fig. 6.6: Adaptive backstepping (abs), θ, ψ and $\\hat{I}_\\phi$\n" + ref6, [
            ang(1, "theta", [(wd, BLUE)], "(a) θ with disturbance"),
            ang(2, "psi", both, "(b) ψ"),
            gain(0, "phi", "(c) $\\hat{I}_\\phi$ (adapted parameter â of the φ channel)")]),
        Figure("6.7", "Fig. 6.7: Adaptive backstepping (abs), $\\hat{I}_\\theta$, $\\hat{I}_\\psi$ "
                      "and $\\tau_\\phi$", [
            gain(1, "theta", "(a) $\\hat{I}_\\theta$"),
            gain(2, "psi", "(b) $\\hat{I}_\\psi$"),
            tau(0, "phi", [(nd, BLUE)], "(c) $\\tau_\\phi$ without disturbance")]),
        Figure("6.8", "Fig. 6.8: Adaptive backstepping (abs), $\\tau_\\phi$ and $\\tau_\\theta$", [
            tau(0, "phi", [(wd, BLUE)], "(a) $\\tau_\\phi$ with disturbance"),
            tau(1, "theta", [(nd, BLUE)], "(b) $\\tau_\\theta$ without disturbance"),
            tau(1, "theta", [(wd, BLUE)], "(c) $\\tau_\\theta$ with disturbance")]),
        Figure("6.9", "Fig. 6.9: Adaptive backstepping (abs), $\\tau_\\psi$", [
            tau(2, "psi", [(nd, BLUE)], "(a) $\\tau_\\psi$ without disturbance"),
            tau(2, "psi", [(wd, BLUE)], "(b) $\\tau_\\psi$ with disturbance")]),
    ]


def _single(fid, title, ylabel, data, col, runs, ref=None):
    return Figure(fid, title, [Panel("", ylabel, curves(data, col, runs, ref=ref))])


def _chapter7():
    bl = [("smc_tanh10", GREEN), ("smc_tanh500", BLUE)]
    ad = [("asmc1", BLUE), ("asmc2", GREEN)]
    sb = [("sbs1", BLUE), ("sbs2", GREEN)]
    smc = "SMC of x'' = 2 sin x + sin t + u"
    figs = [
        _single("7.5", "Fig. 7.5: x, boundary layer tanh(10x) vs tanh(500x) (%s)" % smc, "x [-]", "x", 0, bl),
        _single("7.6", "Fig. 7.6: $\\dot{x}$, boundary layer tanh(10x) vs tanh(500x)", "$\\dot{x}$ [1/s]", "x", 1, bl),
        _single("7.7", "Fig. 7.7: u, boundary layer tanh(10x) vs tanh(500x)", "u [1/s²]", "u", None, bl),
        _single("7.8", "Fig. 7.8: x, adaptive SMC, method 1 vs method 2 adaptation", "x [-]", "x", 0, ad),
        _single("7.9", "Fig. 7.9: $\\dot{x}$, adaptive SMC, method 1 vs method 2 adaptation",
                "$\\dot{x}$ [1/s]", "x", 1, ad),
        _single("7.10", "Fig. 7.10: $\\hat{K}$, adaptive SMC, method 1 vs method 2 adaptation",
                "$\\hat{K}$ [1/s²]", "gain", None, ad),
        _single("7.11", "Fig. 7.11: u, adaptive SMC, method 1 vs method 2 adaptation", "u [1/s²]", "u", None, ad),
        _single("7.12", "Fig. 7.12: $x_1$, sliding backstepping $u_1$ (7.37a) vs $u_2$ (7.35)",
                "$x_1$ [-]", "x", 0, sb),
        _single("7.13", "Fig. 7.13: $x_2$, sliding backstepping $u_1$ vs $u_2$", "$x_2$ [1/s]", "x", 1, sb),
        _single("7.14", "Fig. 7.14: control input, sliding backstepping $u_1$ vs $u_2$", "u [1/s²]", "u", None, sb),
    ]
    nd, wd = "att_asbs2_nodist", "att_asbs2_dist"
    syms = [("phi", "φ"), ("theta", "θ"), ("psi", "ψ")]
    att = "adaptive sliding backstepping (asbs2)"
    for i, (sym, uni) in enumerate(syms):
        figs.append(_single("7.%d" % (15 + i), "Fig. 7.%d: %s, %s, with/without unit disturbance"
                            % (15 + i, uni, att), "$\\%s$ [rad]" % sym, "euler", i,
                            [(nd, BLUE), (wd, RED)], ref="euler_ref"))
    for i, (sym, uni) in enumerate(syms):
        figs.append(_single("7.%d" % (18 + i), "Fig. 7.%d: $\\hat{K}_\\%s$, %s" % (18 + i, sym, att),
                            "$\\hat{K}_\\%s$ [rad/s²]" % sym, "gain", i, [(nd, BLUE), (wd, GREEN)]))
    for i, (sym, uni) in enumerate(syms):
        figs.append(_single("7.%d" % (21 + i), "Fig. 7.%d: $\\tau_\\%s$, %s" % (21 + i, sym, att),
                            "$\\tau_\\%s$ [N m]" % sym, "torque", i, [(nd, BLUE), (wd, GREEN)]))
    return figs


def _chapter8_block(first, manoeuvre, nd, wd, ref_xy, notes=None):
    """Figures first..first+10 of one manoeuvre: x, y, z, φ, θ, ψ, τφ, τθ, τψ, T, 3-D."""
    notes = notes or {}
    if ref_xy:   # figure 8: blue = without, red = with (reference: black dashed)
        pos_runs = [(nd, BLUE), (wd, RED)]
    else:        # hover: x, y green/red without reference; z with the reference
        pos_runs = [(nd, GREEN), (wd, RED)]
    other = [(nd, BLUE), (wd, GREEN)]
    figs = []
    n = first

    def title(what):
        return "Fig. 8.%d: %s manoeuvre, %s%s" % (n, manoeuvre, what, notes.get(n, ""))

    for i, axis in enumerate("xyz"):
        ylabel = "%s [m]" % axis + (" (NED, down positive)" if axis == "z" else "")
        ref = "position_ref" if (ref_xy or axis == "z") else None
        figs.append(_single("8.%d" % n, title(axis), ylabel, "position", i, pos_runs, ref=ref))
        n += 1
    for i, (sym, uni) in enumerate([("phi", "φ"), ("theta", "θ"), ("psi", "ψ")]):
        figs.append(_single("8.%d" % n, title(uni), "$\\%s$ [rad]" % sym, "euler", i, other))
        n += 1
    for i, sym in enumerate(["phi", "theta", "psi"]):
        figs.append(_single("8.%d" % n, title("$\\tau_\\%s$" % sym), "$\\tau_\\%s$ [N m]" % sym,
                            "torque", i, other))
        n += 1
    figs.append(_single("8.%d" % n, title("thrust T"), "T [N]", "thrust", None, other))
    n += 1
    c3 = [Curve(r, "position", None, color) for r, color in pos_runs]
    if ref_xy:
        c3.append(Curve(nd, "position_ref", None, None, reference=True))
    figs.append(Figure("8.%d" % n, title("3-D trajectory"),
                       [Panel("", "y [m]", c3, xlabel="x [m]", kind="3d")], sharex=False))
    return figs


def _chapter8():
    return (_chapter8_block(1, "Hover", "hover_nodist", "hover_dist", ref_xy=False) +
            _chapter8_block(12, "Figure 8", "fig8_nodist", "fig8_dist", ref_xy=True,
                            notes={20: "\n(the printed caption says τ_φ; the panel is τ_ψ)"}))


def _lee2010():
    """The two numerical examples of Lee, Leok, McClamroch (CDC 2010), section V."""
    def xyz(run, ref=True):
        return [Panel("", "%s [m]" % a + (" (NED)" if a == "z" else ""),
                      curves("position", i, [(run, BLUE)], ref="position_ref" if ref else None))
                for i, a in enumerate("xyz")]
    psi = lambda run: Panel("", "Ψ = ½ tr(I − R_dᵀR)", curves("attitude_error_psi", None,
                                                             [(run, RED)]))
    thrust = lambda run: Panel("", "f [N]", curves("thrust", None, [(run, GREEN)]))
    helix = Figure("lee2010.helix", "Lee et al. 2010, example 1: helix from rest at R = I "
                   "(preset lee2010, kx = 16m, kv = 5.6m, kR = 8.81, kΩ = 2.54)",
                   xyz("lee_helix") + [psi("lee_helix"), thrust("lee_helix")])
    flip = Figure("lee2010.flip", "Lee et al. 2010, example 2: recovery from upside down "
                  "(R(0) 178.2° about x) to hover at 0",
                  xyz("lee_flip") + [psi("lee_flip"), thrust("lee_flip"),
                                     Panel("", "Euler angles [rad]",
                                           [Curve("lee_flip", "euler", i, c, label=n)
                                            for i, (c, n) in enumerate(
                                                [(BLUE, "φ"), (GREEN, "θ"), (RED, "ψ")])])])
    return [helix, flip]


FIGURES = _chapter5() + _chapter6() + _chapter7() + _chapter8() + _lee2010()
FIGURE_BY_ID = {f.id: f for f in FIGURES}


# --------------------------------------------------------------------------- simulate

def select(only):
    if not only:
        return list(FIGURES)
    ids = [s.strip() for s in only.split(",") if s.strip()]
    unknown = [i for i in ids if i not in FIGURE_BY_ID]
    if unknown:
        raise SystemExit("figures.py: unknown figure id(s) %s (known: %s)"
                         % (", ".join(unknown), ", ".join(f.id for f in FIGURES)))
    return [FIGURE_BY_ID[i] for i in ids]


def needed_runs(figs):
    out = []
    for f in figs:
        for r in f.runs():
            if r not in out:
                out.append(r)
    return out


def run_path(data_dir, name):
    return os.path.join(data_dir, name + ".h5")


def simulate(quadmc, data_dir, names, config_dir, jobs):
    os.makedirs(data_dir, exist_ok=True)

    def one(name):
        cmd = RUNS[name].command(quadmc, config_dir, run_path(data_dir, name))
        t0 = time.time()
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        return name, cmd, p.returncode, p.stdout, time.time() - t0

    failed = []
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        for name, cmd, rc, out, dt in pool.map(one, names):
            if rc != 0:
                failed.append(name)
                print("figures.py: FAILED (exit %d): %s\n%s" % (rc, shlex.join(cmd), out),
                      file=sys.stderr)
            else:
                print("  simulated %-18s %6.2f s" % (name, dt))
    if failed:
        raise SystemExit("figures.py: %d simulation(s) failed: %s" % (len(failed), ", ".join(failed)))


# --------------------------------------------------------------------------- plot

class Traces:
    def __init__(self, data_dir):
        self.data_dir = data_dir
        self.cache = {}

    def __call__(self, name):
        if name not in self.cache:
            path = run_path(self.data_dir, name)
            if not os.path.exists(path):
                raise SystemExit("figures.py: %s missing; run with --quadmc PATH to simulate it" % path)
            self.cache[name] = qp.Trace.load(path)
        return self.cache[name]


def _label(c, tr):
    if c.label is not None:
        return c.label
    if c.reference:
        return "reference"
    return RUNS[c.run].label + tr.status_note()


def plot_figure(fig_def, traces, out_dir):
    nrows = -(-len(fig_def.panels) // fig_def.ncols)
    is3d = fig_def.panels[0].kind == "3d"
    if is3d:
        fig, axes = qp.new_figure(1, 1, fig_def.title, projection="3d")
    else:
        fig, axes = qp.new_figure(nrows, fig_def.ncols, fig_def.title, sharex=fig_def.sharex)
    labels = [[_label(c, traces(c.run)) for c in p.curves] for p in fig_def.panels]
    shared = len(fig_def.panels) > 1 and all(lab == labels[0] for lab in labels)
    t_end = 0.0
    for ax, panel in zip(axes, fig_def.panels):
        k = 0
        several = sum(not c.reference for c in panel.curves) > 1
        for c in panel.curves:
            tr = traces(c.run)
            label = _label(c, tr)
            color = None if c.reference else c.color   # references: quadmc_plot's style
            kw = {}
            if several and not c.reference:   # first run wider: identical runs stay visible
                kw["linewidth"] = RUN_WIDTHS[min(k, len(RUN_WIDTHS) - 1)]
                k += 1
            if panel.kind == "3d":
                p = tr.column(c.data)
                qp.plot_path3d(ax, p[:, 0], p[:, 1], -p[:, 2], label, reference=c.reference,
                               color=color, **kw)
            else:
                qp.plot_series(ax, tr.t, tr.column(c.data, c.col), label, reference=c.reference,
                               color=color, **kw)
                if len(tr.t):
                    t_end = max(t_end, float(tr.t[-1]))
        if panel.kind == "3d":
            qp.finish_axes(ax, panel.xlabel, panel.ylabel, title=panel.title or None,
                           zlabel="height −z [m]")
        else:
            qp.finish_axes(ax, panel.xlabel, panel.ylabel, title=panel.title or None,
                           legend=not shared)
    if shared:
        qp.shared_legend(fig, axes[0])
    if not is3d and t_end > 0:
        for ax in axes[:len(fig_def.panels)]:
            ax.set_xlim(0.0, t_end)
    path = os.path.join(out_dir, fig_def.filename)
    qp.save_figure(fig, path)
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", help="directory of the run files <run>.h5")
    ap.add_argument("--out", help="directory for fig_<chapter>_<number>.png (omit: simulate only)")
    ap.add_argument("--quadmc", help="quadmc binary: run the needed simulations into --data first")
    ap.add_argument("--configs", default=CONFIG_DIR, help="figure configs (default %(default)s)")
    ap.add_argument("--only", help="comma-separated figure ids, e.g. 5.2,8.3 (default: all)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel simulations")
    ap.add_argument("--list", action="store_true", help="print the figure ids and files, exit")
    ap.add_argument("--list-runs", action="store_true",
                    help="print the quadmc simulate command of every needed run, exit")
    args = ap.parse_args(argv)

    figs = select(args.only)
    if args.list:
        for f in figs:
            print("%-5s %-14s runs: %s" % (f.id, f.filename, ", ".join(f.runs())))
        return 0
    if args.list_runs:
        for name in needed_runs(figs):
            print(shlex.join(RUNS[name].command(args.quadmc or "quadmc", args.configs,
                                                run_path(args.data or "DATA", name))))
        return 0
    if not args.data:
        ap.error("--data is required")
    if not args.quadmc and not args.out:
        ap.error("nothing to do: give --quadmc (simulate) and/or --out (plot)")
    qp.require_modules()

    t0 = time.time()
    if args.quadmc:
        names = needed_runs(figs)
        print("figures.py: %d simulations -> %s" % (len(names), args.data))
        simulate(args.quadmc, args.data, names, args.configs, args.jobs)
        print("figures.py: simulations done in %.1f s" % (time.time() - t0))
    if args.out:
        t1 = time.time()
        os.makedirs(args.out, exist_ok=True)
        traces = Traces(args.data)
        bad = []
        last_use = {r: i for i, f in enumerate(figs) for r in f.runs()}
        for i, f in enumerate(figs):
            for r in [r for r, j in last_use.items() if j == i - 1]:
                traces.cache.pop(r, None)      # free traces no later figure needs
            try:
                plot_figure(f, traces, args.out)
            except ValueError as e:   # e.g. an empty panel (a run that failed at t = 0)
                bad.append(f.id)
                print("figures.py: Fig. %s not written: %s" % (f.id, e), file=sys.stderr)
                qp.plt.close("all")
        print("figures.py: %d figures -> %s in %.1f s"
              % (len(figs) - len(bad), args.out, time.time() - t1))
        if bad:
            print("figures.py: %d figure(s) failed: %s" % (len(bad), ", ".join(bad)), file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
