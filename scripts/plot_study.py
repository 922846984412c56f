#!/usr/bin/env python3
"""Figures of one `quadmc run` (or `quadmc sensitivity`) study file (the robustness
statistics, not the traces), or of one `quadmc margin` file.

    plot_study.py FILE.h5 [OUTDIR] [--point K]
                                        # default OUTDIR: <dir of FILE>/<stem of FILE>_plots/

writes into OUTDIR (titles carry the study name and N):

  plain study (one point):
    box_pos_rms.png, box_pos_tail_max.png   per-variant box plots over successful samples
    ecdf_pos_rms.png, ecdf_pos_tail_max.png empirical CDFs, failed runs counted at +inf
    failure_rates.png                       failure rate, Wilson 95 % CI, status breakdown
    gain_estimates.png                      final adaptive gains (asbs1 vs asbs2, else any
                                            adaptive variant: asbs1/asbs2/abs, asmc1/asmc2)
    effort_vs_error.png                     effort_l2 against pos_rms, per variant
    rank_correlation.png                    Spearman correlation, sampled parameters x metrics

  sweep study ([sweep] section, n_points P > 1) - these replace the figures above:
    sweep_pos_rms.png, sweep_pos_tail_max.png, sweep_effort_l2.png, sweep_torque_tv.png
                                            median over successful samples, p05-p95 band,
                                            against the swept parameter, one line per variant
    sweep_failure_rate.png                  failure rate with Wilson 95 % CI per point
    x axis: the (first) swept parameter, other zipped parameters named in the axis label;
    a grid of several parameters gets one panel per value of the others (small multiples).
    --point K draws the plain-study figures of point K alone (default OUTDIR .../pointK/).

  sensitivity study (`quadmc sensitivity`: a complete study with a /sensitivity group),
  in addition to the figures above:
    sensitivity_<metric>.png                one per /sensitivity/<variant>/<metric> dataset
                                            (pos_rms, pos_tail_max, failure, ...): Sobol
                                            first-order S1 and total ST index per parameter
                                            with bootstrap 95 % CIs, one panel per variant
                                            (at most 12, shared y range); NaN indices
                                            marked n/a, an all-NaN variant an empty panel,
                                            an all-NaN metric skipped with a note

  margin file (`quadmc margin`: /margin, no /variants):
    margin.png                              margin per variant with its bisection bracket and
                                            the failure rates (Wilson CI) at the bracket ends
    margin_evaluations.png                  criterion statistic of every evaluation, threshold

Every name above ends in .png; --format svg|pdf writes .svg/.pdf instead (options: --format,
--dpi, --labels for the variants' display names, --no-title; see --help).
Figures whose data the study lacks (e.g. metrics the small example plants do not write)
are skipped with a note. Exit status: 0 done, 1 numpy/h5py/matplotlib missing (the
apt-get hint is printed), 2 bad command line or FILE is not a complete quadmc study or a
margin file.
Run with /usr/bin/python3 (Debian's numpy, h5py, matplotlib); helpers in quadmc_plot.py.
"""

import argparse
import os
import re
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import quadmc_plot as qp  # noqa: E402

np = qp.np          # None when numpy is missing: main() exits 1 with the hint first

BOX_METRICS = ("pos_rms", "pos_tail_max")
CORRELATION_METRICS = ("pos_rms", "pos_tail_max", "effort_l2", "torque_tv", "thrust_l2")
MAX_CORRELATION_PANELS = 4          # one panel per variant up to this many variants
SWEEP_METRICS = ("pos_rms", "pos_tail_max", "effort_l2", "torque_tv")
MAX_SWEEP_PANELS = 16               # small multiples of a grid sweep
FAILURE_DODGE_PT = 2.5              # sideways offset of each variant's CI bar [points]
ZOOM_BELOW = 0.25                   # margin_evaluations: inset when the values around the
                                    # final bracket span less than this share of the range
ZOOM_CONTEXT = 3.0                  # inset: at most this many bracket widths either side
# adaptive laws whose final gain estimate is stored in gain_final: K-hat of the adaptive
# sliding laws (method 1 / method 2 adaptation), a-hat (inertia-ratio estimate) of abs
KHAT_PAIRS = (("asbs1", "asbs2"), ("asmc1", "asmc2"))
KHAT_LAWS = ("asbs1", "asbs2", "asmc1", "asmc2")
AHAT_LAWS = ("abs",)
AXES = ("x", "y", "z")
KHAT = r"$\hat K$ (adaptive sliding gain)"
AHAT = r"$\hat a$ (abs inertia-ratio estimate)"
SENSITIVITY_METRICS = ("pos_rms", "pos_tail_max", "failure")   # noted when absent
MAX_SENSITIVITY_PANELS = 12         # variants per sensitivity figure
SENSITIVITY_YLIM = (-0.5, 1.5)      # the shared y range never extends beyond this
SENSITIVITY_MAX_WIDTH = 18.0        # inches: panels per row of the sensitivity figures
S1_COLOR = "tab:blue"
ST_COLOR = "tab:orange"
STATUS_COLORS = {"diverged": "tab:red", "overturned": "tab:orange", "singular": "tab:purple",
                 "nonfinite": "tab:brown", "error": "tab:gray", "oscillating": "tab:pink"}


def note(msg):
    # the notes name skipped figures as <name>.png: under --format they get its extension
    if qp.OUTPUT.format != "png":
        msg = re.sub(r"(\w)\.png\b", r"\1." + qp.OUTPUT.format, msg)
    print("plot_study: note: %s" % msg)


def law_of(variant):
    """'rteel+asbs2' -> 'asbs2'; the small plants' variants are the law itself."""
    return variant.split("+")[-1]


class StudyPlots:
    def __init__(self, study, outdir):
        self.s = study
        self.outdir = outdir
        self.styles = qp.variant_styles(study.variants)
        self.colors = {v: st["color"] for v, st in self.styles.items()}
        self.written = []

    def save(self, fig, name):
        self.written.append(qp.save_figure(fig, qp.output_path(os.path.join(self.outdir,
                                                                             name))))

    def _missing(self, metric):
        """Variants without `metric`; notes them. True if no variant has it."""
        lacking = [v for v in self.s.variants if metric not in self.s.metrics[v]]
        if len(lacking) == len(self.s.variants):
            return True
        if lacking:
            note("%s missing for %s" % (metric, ", ".join(lacking)))
        return False

    # ------------------------------------------------------------------ 1. box plots
    def box(self, metric):
        s = self.s
        if self._missing(metric):
            note("no variant has %s: box_%s.png skipped" % (metric, metric))
            return
        vs = s.variants
        groups = [s.metric(v, metric) if metric in s.metrics[v] else [] for v in vs]
        if not any(len(qp.finite(g)) for g in groups):
            note("no successful sample has a finite %s: box_%s.png skipped" % (metric, metric))
            return
        fig, (ax,) = qp.new_figure(1, 1, s.title("%s of the successful samples" % metric),
                                   panel_size=(max(6.4, 1.25 * len(vs)), 4.0))
        log = qp.box_plot(ax, groups, qp.display_names(vs),
                          n_total=[s.n_run(v) for v in vs],
                          colors=[self.colors[v] for v in vs])
        qp.finish_axes(ax, "variant (reference: %s);  n = successful/run;  box: quartiles and "
                       "median, whiskers: 1.5 IQR, diamond: mean"
                       % qp.display_name(s.reference),
                       s.label(metric) + (", log scale" if log else ""), legend=False)
        self.save(fig, "box_%s.png" % metric)

    # ------------------------------------------------------------------ 2. ECDFs
    def ecdf(self, metric):
        s = self.s
        if self._missing(metric):
            note("no variant has %s: ecdf_%s.png skipped" % (metric, metric))
            return
        fig, (ax,) = qp.new_figure(1, 1, s.title("empirical CDF of %s per variant (all runs)"
                                                 % metric),
                                   panel_size=(7.2, 4.2))
        allv = []
        drawn = 0
        for v in s.variants:
            if metric not in s.metrics[v]:
                continue
            vals = s.metric(v, metric)
            good = qp.finite(vals)
            n_failed = s.n_run(v) - s.n_ok(v)
            if len(good) < len(vals):
                note("%s: %d successful samples of %s have a non-finite %s (left out)"
                     % (metric, len(vals) - len(good), v, metric))
            n_total = len(good) + n_failed
            name = qp.display_name(v)
            label = "%s (%d failed of %d)" % (name, n_failed, n_total) if n_failed else name
            if len(good):
                qp.ecdf(ax, good, n_total=n_total, label=label, color=self.colors[v],
                        linestyle=self.styles[v]["linestyle"],
                        linewidth=1.8 if v == s.reference else 1.3)
                allv.append(good)
                drawn += 1
            else:
                ax.plot([], [], color=self.colors[v],
                        label="%s: no successful sample" % qp.display_name(v))
        if not drawn:
            qp.plt.close(fig)
            note("no successful sample has a finite %s: ecdf_%s.png skipped" % (metric, metric))
            return
        if qp.spans_decades(np.concatenate(allv)):
            ax.set_xscale("log")
        ax.set_ylim(0, 1.03)
        ax.axhline(1.0, color="0.5", linewidth=0.8, linestyle=":")
        qp.finish_axes(ax, s.label(metric) + (", log scale" if ax.get_xscale() == "log" else ""),
                       "fraction of samples with value <= x\n(failed runs counted as +inf: "
                       "curve ends at 1 - failure rate)", legend_loc="lower right")
        self.save(fig, "ecdf_%s.png" % metric)

    # ------------------------------------------------------------------ 3. failures
    def failure_rates(self):
        s = self.s
        vs = s.variants
        x = np.arange(len(vs))
        fig, (ax,) = qp.new_figure(1, 1, s.title("failure rate per variant with Wilson 95 % "
                                                 "CI, stacked by failure status"),
                                   panel_size=(max(6.4, 1.25 * len(vs)), 4.0))
        counts = {v: s.failure_counts(v) for v in vs}
        rates = np.array([s.failure_rate(v) for v in vs])         # rate, lo, hi
        n_run = np.array([max(s.n_run(v), 1) for v in vs], dtype=float)
        bottom = np.zeros(len(vs))
        for status, color in STATUS_COLORS.items():
            c = np.array([counts[v].get(status, 0) for v in vs], dtype=float)
            if not c.any():
                continue
            ax.bar(x, c / n_run, 0.6, bottom=bottom, color=color, alpha=0.85,
                   label=status, edgecolor="black", linewidth=0.5)
            bottom += c / n_run
        for i, v in enumerate(vs):
            if np.isfinite(rates[i, 0]) and abs(bottom[i] - rates[i, 0]) > 1e-9:
                note("%s: failure_rate attr %.4g != status breakdown %.4g"
                     % (v, rates[i, 0], bottom[i]))
        rate = np.where(np.isfinite(rates[:, 0]), rates[:, 0], bottom)
        lo = np.clip(rate - rates[:, 1], 0, None)
        hi = np.clip(rates[:, 2] - rate, 0, None)
        ax.errorbar(x, rate, yerr=[lo, hi], fmt="o", color="black", markersize=3.5,
                    capsize=5, linewidth=1.2, label="failure rate, Wilson 95 % CI")
        top = float(np.nanmax(np.concatenate([rates[:, 2], rate]))) if len(vs) else 0
        top = top if np.isfinite(top) and top > 0 else 0.05
        ax.set_ylim(0, top * 1.4)
        for i, v in enumerate(vs):
            n_fail = sum(counts[v].values())
            parts = ", ".join("%s %d" % (k, n) for k, n in counts[v].items() if n)
            ax.annotate("%d/%d = %.1f %%\n[%.1f, %.1f] %%%s"
                        % (n_fail, s.n_run(v), 100 * rate[i], 100 * rates[i, 1],
                           100 * rates[i, 2], "\n" + parts if parts else ""),
                        (x[i], rates[i, 2] if np.isfinite(rates[i, 2]) else rate[i]),
                        xytext=(0, 3), textcoords="offset points", ha="center", va="bottom",
                        fontsize=7.5)
        if not bottom.any():
            ax.text(0.5, 0.93, "no failed runs (error bars: Wilson 95 % CI)",
                    transform=ax.transAxes, ha="center", va="top", fontsize=8)
        ax.set_xlim(-0.6, len(vs) - 0.4)
        qp.set_category_ticks(ax, x, qp.display_names(vs))
        ax.grid(False, axis="x")
        ax.yaxis.set_major_formatter(qp.matplotlib.ticker.PercentFormatter(1.0))
        qp.finish_axes(ax, "variant", "failure rate [% of runs]", legend_loc="upper left")
        self.save(fig, "failure_rates.png")

    # ------------------------------------------------------------------ 4. gains
    def gain_estimates(self):
        s = self.s
        adaptive = [v for v in s.variants if law_of(v) in KHAT_LAWS + AHAT_LAWS]
        if not adaptive:
            note("no adaptive variant (asbs1/asbs2/abs/asmc1/asmc2): gain_estimates.png skipped")
            return
        without = [v for v in adaptive if "gain_final" not in s.metrics[v]]
        if without:
            note("gain_final missing for %s" % ", ".join(without))
        adaptive = [v for v in adaptive if v not in without]
        laws = {law_of(v) for v in adaptive}
        chosen = adaptive
        for pair in KHAT_PAIRS:
            if set(pair) <= laws:
                chosen = [v for v in adaptive if law_of(v) in pair]
                break
        groups = [(KHAT, [v for v in chosen if law_of(v) in KHAT_LAWS]),
                  (AHAT, [v for v in chosen if law_of(v) in AHAT_LAWS])]
        rows = []
        for name, vs in groups:
            cols = []
            for k in range(3):
                if any(len(qp.finite(self._gain(v)[:, k])) for v in vs):
                    cols.append(k)
            if vs and cols:
                rows.append((name, vs, cols))
            elif vs:
                note("no successful sample with a finite gain_final for %s" % ", ".join(vs))
        if not rows:
            note("no finite gain_final of an adaptive variant: gain_estimates.png skipped")
            return
        ncols = max(len(c) for _, _, c in rows)
        what = "final adaptive gain estimates gain_final over successful samples"
        if len(chosen) < len(adaptive):
            what += " (%s; other adaptive variants left out)" % " vs ".join(
                sorted({law_of(v) for v in chosen}))
        widest = max(len(vs) for _, vs, _ in rows)
        fig, axes = qp.new_figure(len(rows), ncols, s.title(what),
                                  panel_size=(max(3.2, 1.15 * widest) if ncols > 1 else 7.0, 3.6))
        for r, (name, vs, cols) in enumerate(rows):
            k0 = self._initial_gain(vs) if name == KHAT else None
            row_log = qp.spans_decades(np.concatenate([self._gain(v)[:, cols].ravel()
                                                       for v in vs]))
            for c in range(ncols):
                ax = axes[r * ncols + c]
                if c >= len(cols):
                    fig.delaxes(ax)
                    continue
                k = cols[c]
                axis = ", axis " + AXES[k] if s.plant != "smc2" else ""   # smc2: scalar
                log = qp.violin_plot(ax, [self._gain(v)[:, k] for v in vs],
                                     qp.display_names(vs),
                                     n_total=[s.n_run(v) for v in vs],
                                     colors=[self.colors[v] for v in vs], log=row_log,
                                     reference=k0[k] if k0 else None,
                                     reference_label=r"initial $\hat K(0)$ = %g" % k0[k]
                                     if k0 else None)
                short = name.split(" (")[0]
                qp.finish_axes(ax, "", "final %s%s%s" % (short, axis, ", log scale" if log else ""),
                               title=name + axis, legend_loc="lower left")
        self.save(fig, "gain_estimates.png")

    def _gain(self, variant):
        """gain_final of the successful samples as N_ok x 3 (NaN-padded)."""
        g = np.asarray(self.s.metric(variant, "gain_final"), dtype=float)
        if g.ndim == 1:
            g = g[:, None]
        if g.shape[1] < 3:
            g = np.hstack([g, np.full((len(g), 3 - g.shape[1]), np.nan)])
        return g[:, :3]

    def _initial_gain(self, variants):
        """K-hat(0) per axis from the config (None if sampled or not found)."""
        section = "gains.smc" if all(law_of(v).startswith("asmc") for v in variants) \
            else "gains.attitude"
        if any(p.startswith(section + ".K") for p in self.s.samples):
            return None
        text = self.s.config_value(section, "K")
        try:
            vals = [float(t) for t in text.split(",")]
        except (AttributeError, ValueError):
            return None
        return vals * 3 if len(vals) == 1 else vals

    # ------------------------------------------------------------------ 5. scatter
    def effort_vs_error(self):
        s = self.s
        for m in ("effort_l2", "pos_rms"):
            if self._missing(m):
                note("no variant has %s: effort_vs_error.png skipped" % m)
                return
        fig, (ax,) = qp.new_figure(1, 1, s.title("control effort against RMS tracking error, "
                                                 "successful samples"), panel_size=(7.5, 5.0))
        dropped = 0
        medians = []
        for v in s.variants:
            if "effort_l2" not in s.metrics[v] or "pos_rms" not in s.metrics[v]:
                continue
            x, y = s.metric(v, "effort_l2"), s.metric(v, "pos_rms")
            good = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
            dropped += int((~good).sum())
            if good.any():
                st = self.styles[v]
                ax.scatter(x[good], y[good], s=11, alpha=0.55, color=st["color"],
                           marker=st["marker"], edgecolors="none",
                           label="%s (n = %d)" % (qp.display_name(v), good.sum()))
                medians.append((np.median(x[good]), np.median(y[good]), st))
        if dropped:
            note("effort_vs_error: %d successful samples with a non-positive or non-finite "
                 "value left out (log axes)" % dropped)
        if not ax.collections:
            qp.plt.close(fig)
            note("no plottable (effort_l2, pos_rms) pair: effort_vs_error.png skipped")
            return
        for mx, my, st in medians:       # on top: the per-variant medians
            ax.scatter([mx], [my], s=90, color=st["color"], marker=st["marker"],
                       edgecolors="black", linewidths=1.0, zorder=5)
        ax.scatter([], [], s=90, color="white", marker="o", edgecolors="black",
                   label="median of each variant (large marker)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        qp.finish_axes(ax, s.label("effort_l2") + ", log scale",
                       s.label("pos_rms") + ", log scale", legend_loc="best")
        leg = ax.get_legend()
        for h in getattr(leg, "legend_handles", None) or leg.legendHandles:
            h.set_alpha(1.0)
        self.save(fig, "effort_vs_error.png")

    # ------------------------------------------------------------------ 6. correlation
    def rank_correlation(self):
        s = self.s
        params = s.sampled_parameters()
        if not params:
            note("no varying sampled parameter: rank_correlation.png skipped")
            return
        metrics = [m for m in CORRELATION_METRICS if s.has_metric(m)]
        absent = [m for m in CORRELATION_METRICS if m not in metrics]
        if absent:
            note("rank_correlation: %s not in this study (plant %s)" % (", ".join(absent),
                                                                         s.plant))
        if not metrics:
            note("no key metric: rank_correlation.png skipped")
            return
        panels = s.variants if len(s.variants) <= MAX_CORRELATION_PANELS else [s.reference]
        few = [v for v in panels if s.n_ok(v) < 3]
        if few:
            note("rank_correlation: fewer than 3 successful samples for %s" % ", ".join(few))
            panels = [v for v in panels if v not in few]
        if not panels:
            note("rank_correlation.png skipped (no variant to correlate)")
            return
        longest = max(len(p) for p in params)
        width = 0.62 * len(metrics) + 0.9
        fig, axes = qp.new_figure(1, len(panels),
                                  s.title("Spearman rank correlation of sampled parameters with "
                                          "metrics, successful samples%s"
                                          % ("" if len(panels) > 1 else
                                             " of the reference variant")),
                                  panel_size=(width + (0.065 * longest + 0.3) / len(panels),
                                              0.3 * len(params) + 1.6))
        im = None
        for i, (v, ax) in enumerate(zip(panels, axes)):
            ok = s.ok(v)
            m = np.full((len(params), len(metrics)), np.nan)
            n_used = 0
            for j, metric in enumerate(metrics):
                vals = s.metrics[v].get(metric)
                if vals is None:
                    continue
                for k, p in enumerate(params):
                    m[k, j], n = qp.spearman(s.samples[p][ok], vals[ok])
                    n_used = max(n_used, n)
            crit = 1.96 / np.sqrt(n_used - 1) if n_used > 3 else None
            im = qp.heat_map(ax, m, params, metrics, row_ticks=(i == 0), emphasize=crit)
            ref = " (reference)" if v == s.reference else ""
            ax.set_title("%s%s\nn = %d successful" % (qp.display_name(v), ref, n_used))
            if crit:
                ax.set_xlabel("bold: |ρ| ≥ %.2f (p < 0.05, uncorrected)" % crit)
        cb = fig.colorbar(im, ax=axes[-1], fraction=0.08 if len(panels) > 1 else 0.06,
                          pad=0.03)
        cb.set_label("Spearman ρ")
        self.save(fig, "rank_correlation.png")


class SweepPlots:
    """Figures of a sweep study (P > 1 points): per-point statistics against the swept
    parameter, one line per variant; small multiples over a grid's second parameter."""

    def __init__(self, study, outdir):
        self.s = study
        self.outdir = outdir
        self.styles = qp.variant_styles(study.variants)
        self.written = []
        self.layout = study.sweep_layout(max_panels=MAX_SWEEP_PANELS)
        lay = self.layout
        if lay["dropped"]:
            note("%d more panels (values of %s) left out: at most %d per figure"
                 % (lay["dropped"], ", ".join(lay["panel_columns"]), MAX_SWEEP_PANELS))
        self.kx = study.sweep_columns.index(lay["x"]) if lay["x"] else None
        xs = study.sweep_point[:, self.kx] if self.kx is not None else []
        self.log_x = not lay["x_is_index"] and qp.log_spaced(xs)

    def save(self, fig, name):
        self.written.append(qp.save_figure(fig, qp.output_path(os.path.join(self.outdir,
                                                                             name))))

    def _x(self, pts):
        if self.layout["x_is_index"] or self.kx is None:
            return np.arange(len(pts), dtype=float)
        return self.s.sweep_point[pts, self.kx]

    def _x_name(self):
        lay = self.layout
        return "sweep point" if lay["x_is_index"] or lay["x"] is None else lay["x"]

    def _xlabel(self):
        s, lay = self.s, self.layout
        if lay["x_is_index"] or lay["x"] is None:
            return "sweep point"
        label = s.sweep_label(lay["x"])
        pts = lay["panels"][0][1]
        xv = s.sweep_point[pts, self.kx]
        for c in lay["others"]:
            ov = s.sweep_point[pts, s.sweep_columns.index(c)]
            if np.array_equal(ov, xv):
                label += "\n(zipped: %s = the same values)" % s.sweep_label(c)
            elif len(ov) <= 10:
                label += "\n(zipped: %s = %s)" % (s.sweep_label(c),
                                                  ", ".join(qp.fmt_value(v, 3) for v in ov))
            else:
                label += "\n(zipped: %s from %s to %s)" % (s.sweep_label(c),
                                                           qp.fmt_value(ov[0], 3),
                                                           qp.fmt_value(ov[-1], 3))
        return label

    def _figure(self, what):
        panels = self.layout["panels"]
        n = len(panels)
        ncols = min(3, n)
        nrows = int(np.ceil(n / float(ncols)))
        size = (8.5, 4.6) if n == 1 else (4.5, 3.4)
        fig, axes = qp.new_figure(nrows, ncols, self.s.title(what), panel_size=size)
        for ax in axes[n:]:
            fig.delaxes(ax)
        axes = axes[:n]
        for ax in axes[1:]:
            ax.sharex(axes[0])
            ax.sharey(axes[0])
        return fig, axes

    def _finish_panels(self, fig, axes, ylabel, extra=()):
        lay = self.layout
        n = len(axes)
        ncols = min(3, n)
        for i, (ax, (title, pts)) in enumerate(zip(axes, lay["panels"])):
            if self.log_x:
                ax.set_xscale("log")
            if lay["x_is_index"]:
                qp.set_category_ticks(ax, np.arange(len(pts)),
                                      [self.s.point_label(p, short=True).replace(", ", "\n")
                                       for p in pts])
            else:
                qp.value_ticks(ax, self._x(pts))
            bottom_row = i + ncols >= n
            qp.finish_axes(ax, self._xlabel() if bottom_row else "",
                           ylabel if i % ncols == 0 else "", title=title or None, legend=False)
            if not bottom_row:
                ax.tick_params(labelbottom=True)
        # every swept value on the axis, also those where no variant has data
        allx = np.concatenate([self._x(pts) for _, pts in lay["panels"]])
        lo, hi = float(np.min(allx)), float(np.max(allx))
        if self.log_x:
            f = (hi / lo) ** 0.04 if hi > lo else 1.5
            axes[0].set_xlim(lo / f, hi * f)
        else:
            pad = 0.04 * (hi - lo) if hi > lo else 0.5
            axes[0].set_xlim(lo - pad, hi + pad)
        qp.shared_legend(fig, axes[0], ncol=min(5, len(self.s.variants) + len(extra)),
                         extra=extra)

    # ------------------------------------------------------------------ metric vs parameter
    def metric(self, metric):
        s = self.s
        lacking = [v for v in s.variants if metric not in s.metrics[v]]
        if len(lacking) == len(s.variants):
            note("no variant has %s: sweep_%s.png skipped" % (metric, metric))
            return
        if lacking:
            note("%s missing for %s" % (metric, ", ".join(lacking)))
        if any(s.metrics[v][metric].ndim != 2 for v in s.variants if v not in lacking):
            note("%s is per axis (P x N x 3): sweep_%s.png skipped" % (metric, metric))
            return
        stats = {}              # v -> (median, p05, p95, n_ok, n_run), each (P)
        mismatch = []
        for v in s.variants:
            if v in lacking:
                continue
            P = s.n_points
            med, p05, p95 = (np.full(P, np.nan) for _ in range(3))
            n_ok = np.zeros(P, dtype=int)
            for p in range(P):
                vals = qp.finite(s.point_metric(v, metric, p))
                n_ok[p] = len(vals)
                if len(vals):
                    p05[p], med[p], p95[p] = np.percentile(vals, [5, 50, 95])
            stats[v] = (med, p05, p95, n_ok, s.failure_table[v]["n_run"])
            rows = s.summary_rows(v, metric)
            if len(rows) and "point" in rows.dtype.names and "p50" in rows.dtype.names:
                for r in rows:
                    p = int(r["point"])
                    if p < P and np.isfinite(med[p]) and \
                            abs(float(r["p50"]) - med[p]) > 1e-9 * max(1.0, abs(med[p])):
                        mismatch.append("%s point %d: file %.6g, recomputed %.6g"
                                        % (v, p, float(r["p50"]), med[p]))
        if mismatch:
            note("sweep_%s: the file's summary medians differ from the samples' for %d "
                 "(variant, point): %s" % (metric, len(mismatch), "; ".join(mismatch[:3])))
        allv = np.concatenate([np.concatenate(st[:3]) for st in stats.values()])
        if not len(qp.finite(allv)):
            note("no successful sample has a finite %s at any point: sweep_%s.png skipped"
                 % (metric, metric))
            return
        fin = qp.finite(allv)
        # log y when the positive values span > 2 decades; exact zeros (e.g. no torque at
        # zero disturbance) are then marked at the bottom edge instead of forcing linear
        log_y = fin.min() >= 0 and qp.spans_decades(fin[fin > 0])
        zeros = False
        fig, axes = self._figure("median %s of the successful samples (band: p05-p95) vs %s"
                                 % (metric, self._x_name()))
        few = False
        band_alpha = max(0.06, 0.22 / np.sqrt(len(stats)))     # overlapping bands stay light
        for ax, (title, pts) in zip(axes, self.layout["panels"]):
            x = self._x(pts)
            drawn = False
            for v in s.variants:
                if v not in stats:
                    continue
                med, p05, p95, n_ok, n_run = (a[pts] for a in stats[v])
                hollow = (n_ok > 0) & (n_ok < 0.5 * np.maximum(n_run, 1))
                few |= bool(hollow.any())
                st = self.styles[v]
                if log_y:
                    zero = med == 0
                    med, p05, p95 = (np.where(a > 0, a, np.nan) for a in (med, p05, p95))
                    if zero.any():
                        zeros = True
                        tr = qp.matplotlib.transforms.blended_transform_factory(
                            ax.transData, ax.transAxes)
                        ax.plot(x[zero], np.full(zero.sum(), 0.02), linestyle="none",
                                marker="v", markersize=6, markerfacecolor="white",
                                markeredgecolor=st["color"], transform=tr, clip_on=False,
                                zorder=5)
                qp.line_band(ax, x, med, p05, p95, label=qp.display_name(v),
                             color=st["color"],
                             linestyle=st["linestyle"], marker=st["marker"], hollow=hollow,
                             band_alpha=band_alpha,
                             linewidth=1.8 if v == s.reference else 1.3)
                drawn |= bool(np.isfinite(med).any())
            if log_y:
                ax.set_yscale("log")
            if not drawn:
                qp.mark_empty(ax, "no successful sample\nat any point of this panel")
        ylabel = s.label(metric) + (", log scale" if log_y else "")
        extra = [(qp.matplotlib.patches.Patch(color="0.5", alpha=0.25, linewidth=0),
                  "p05-p95 of successful samples")]
        if few:
            extra.append((qp.plt.Line2D([], [], linestyle="none", marker="o",
                                        markerfacecolor="white", markeredgecolor="black"),
                          "hollow: < 50 % of runs ok"))
        if zeros:
            extra.append((qp.plt.Line2D([], [], linestyle="none", marker="v",
                                        markerfacecolor="white", markeredgecolor="black"),
                          "median = 0 (below log axis)"))
        self._finish_panels(fig, axes, ylabel, extra=extra)
        self.save(fig, "sweep_%s.png" % metric)

    # ------------------------------------------------------------------ failure rate
    def failure_rate(self):
        s = self.s
        vs = s.variants
        odd = []
        for v in vs:
            t = s.failure_table[v]
            n_run = t["n_run"].astype(float)
            failed = n_run - t["counts"]["ok"]
            with np.errstate(invalid="ignore", divide="ignore"):
                counted = np.where(n_run > 0, failed / n_run, np.nan)
            bad = np.nonzero(np.abs(counted - t["rate"]) > 1e-9)[0]
            if len(bad):
                odd.append("%s at point %s" % (v, ", ".join(str(p) for p in bad[:5])))
            if not np.array_equal(t["counts"]["ok"], t["counted"]["ok"]):
                odd.append("%s: failures/counts ok != statuses" % v)
        if odd:
            note("failure_rate datasets disagree with the counts for %s" % "; ".join(odd))
        fig, axes = self._figure("failure rate with Wilson 95 %% CI vs %s"
                                 % self._x_name())
        top = 0.0
        for ax, (title, pts) in zip(axes, self.layout["panels"]):
            x = self._x(pts)
            for i, v in enumerate(vs):
                rate, lo, hi = (np.asarray(a, dtype=float)[pts] for a in s.failure_rates(v))
                st = self.styles[v]
                tr = qp.dodge(ax, i, len(vs), step=FAILURE_DODGE_PT)
                ax.vlines(x, lo, hi, color=st["color"], linewidth=1.0, alpha=0.8,
                          transform=tr, zorder=2)
                for end in (lo, hi):
                    ax.plot(x, end, linestyle="none", marker="_", markersize=5,
                            color=st["color"], transform=tr, zorder=2)
                qp.line_band(ax, x, rate, label=qp.display_name(v), color=st["color"],
                             linestyle=st["linestyle"], marker=st["marker"], transform=tr,
                             linewidth=1.8 if v == s.reference else 1.3, markersize=4)
                top = max(top, float(np.nanmax(hi)) if np.isfinite(hi).any() else 0.0)
        for ax in axes:
            ax.set_ylim(-0.02, min(1.0, top if top > 0 else 0.05) * 1.08 + 0.01)
            qp.percent_axis(ax)
        n_run = sorted({int(n) for v in vs for n in s.failure_table[v]["n_run"]})
        self._finish_panels(fig, axes, "failure rate [%% of %s runs per point]"
                            % "/".join(str(n) for n in n_run),
                            extra=[(qp.plt.Line2D([], [], color="black", marker="_",
                                                  markersize=6, linewidth=1.0),
                                    "Wilson 95 % CI (variants offset sideways)")])
        self.save(fig, "sweep_failure_rate.png")


class MarginPlots:
    """Figures of a `quadmc margin` file."""

    def __init__(self, margin, outdir):
        self.m = margin
        self.outdir = outdir
        self.styles = qp.variant_styles(margin.variants)
        self.written = []

    def save(self, fig, name):
        self.written.append(qp.save_figure(fig, qp.output_path(os.path.join(self.outdir,
                                                                             name))))

    def _eval_text(self, v, value):
        """'at 3.44 (holds): failure rate 5.0 % [0.9, 23.6]' (Wilson CI; plus the criterion
        statistic when it is not the failure rate) of the evaluation of v at value."""
        m = self.m
        r = m.results[v]
        i = m.evaluation_at(v, value)
        if i is None:
            return "at %s: not evaluated" % qp.fmt_value(value)
        text = "at %s (%s): failure rate %.1f %% [%.1f, %.1f]" % (
            qp.fmt_value(value), "holds" if r["holds"][i] else "fails",
            100 * r["failure_rate"][i], 100 * r["failure_ci_lo"][i], 100 * r["failure_ci_hi"][i])
        stat, _, _ = m.criterion_parts()
        if stat != "failure_rate":
            text += ", %s = %s" % (stat, qp.fmt_value(r["statistic"][i], 3))
        return text

    def margin(self):
        m = self.m
        vs = m.variants
        lo, hi = m.range_lo, m.range_hi
        span = (hi - lo) if np.isfinite(hi - lo) and hi > lo else 1.0
        fig, (ax,) = qp.new_figure(
            1, 1, m.title("largest %s at which the criterion holds (bar: margin, error bar: "
                          "final bisection bracket)" % m.parameter),
            panel_size=(9.0, 0.62 * len(vs) + 1.3))
        ypos = np.arange(len(vs))
        for y, v in zip(ypos, vs):
            r = m.results[v]
            st = self.styles[v]
            out = r["outcome"]
            if out == "found":
                ax.barh(y, r["margin"] - lo, left=lo, height=0.55, color=st["color"],
                        alpha=0.75, edgecolor="black", linewidth=0.6)
                bl, bh = r["bracket_lo"], r["bracket_hi"]
                ax.errorbar([r["margin"]], [y], xerr=[[r["margin"] - bl], [bh - r["margin"]]],
                            fmt="none", ecolor="black", capsize=6, elinewidth=1.6,
                            capthick=1.6, zorder=4)
                text = "margin %s, bracket [%s, %s]\n%s\n%s" % (
                    qp.fmt_value(r["margin"]), qp.fmt_value(bl), qp.fmt_value(bh),
                    self._eval_text(v, bl), self._eval_text(v, bh))
                self._label(ax, y, bh, r["margin"], text, lo, span)
            elif out == "holds_everywhere":
                ax.barh(y, hi - lo, left=lo, height=0.55, color=st["color"], alpha=0.45,
                        edgecolor="black", linewidth=0.6, hatch="///")
                ax.annotate("", xy=(hi + 0.045 * span, y), xytext=(hi - 0.005 * span, y),
                            arrowprops=dict(arrowstyle="-|>", color="black", linewidth=1.6),
                            annotation_clip=False, zorder=5)
                text = "≥ %s (holds in the whole range)\n%s" % (
                    qp.fmt_value(hi), self._eval_text(v, hi))
                self._label(ax, y, hi, hi, text, lo, span)
            elif out == "fails_everywhere":
                ax.barh(y, 0.012 * span, left=lo, height=0.55, facecolor="none",
                        edgecolor=st["color"], linewidth=1.2)
                ax.plot([lo], [y], marker="x", color="tab:red", markersize=9,
                        markeredgewidth=2, zorder=5, clip_on=False)
                text = "fails at %s (criterion not met anywhere)\n%s" % (
                    qp.fmt_value(lo), self._eval_text(v, lo))
                self._label(ax, y, lo + 0.025 * span, lo, text, lo, span)
            else:
                note("%s: unknown outcome %r, drawn without a bar" % (v, out))
        for edge in (lo, hi):
            ax.axvline(edge, color="0.4", linestyle="--", linewidth=0.9, zorder=1)
        ax.set_xlim(lo - 0.02 * span, hi + 0.08 * span)
        ax.set_ylim(len(vs) - 0.45, -0.55)            # first variant on top
        qp.set_category_ticks(ax, ypos, qp.display_names(vs), axis="y")
        ax.grid(False, axis="y")
        qp.finish_axes(ax, "%s  (search range [%s, %s] dashed; margin = largest value found "
                       "to hold, within tol %s)" % (m.parameter, qp.fmt_value(lo),
                                                    qp.fmt_value(hi), qp.fmt_value(m.tol)),
                       "variant", legend=False)
        self.save(fig, "margin.png")

    @staticmethod
    def _label(ax, y, right_end, bar_end, text, lo, span):
        """The annotation of one bar: right of `right_end` when there is room, otherwise
        inside the bar, left of `bar_end` (on a white box)."""
        if right_end - lo < 0.55 * span:
            ax.text(right_end + 0.012 * span, y, text, va="center", ha="left", fontsize=7.2,
                    zorder=6)
        else:
            ax.text(bar_end - 0.012 * span, y, text, va="center", ha="right", fontsize=7.2,
                    zorder=6, bbox=dict(boxstyle="round,pad=0.2", facecolor="white",
                                        edgecolor="none", alpha=0.85))

    def _draw_evaluations(self, ax, v, is_rate, numbers=None, fontsize=6.5, inset=False):
        """The evaluations of v on ax: statistic vs value (line in evaluation-value order),
        holds / fails markers, Wilson CIs (failure-rate criterion), inf statistics as
        triangles at the top, final bracket shaded, evaluation numbers where `numbers`."""
        m = self.m
        r = m.results[v]
        st = self.styles[v]
        _, _, thr = m.criterion_parts()
        x, y, holds = r["value"], r["statistic"], r["holds"]
        order = np.argsort(x, kind="mergesort")
        if r["outcome"] == "found":
            ax.axvspan(r["bracket_lo"], r["bracket_hi"], color=st["color"], alpha=0.2,
                       linewidth=0, zorder=0)
        yf = np.where(np.isfinite(y), y, np.nan)
        ax.plot(x[order], yf[order], color=st["color"], linestyle=st["linestyle"],
                linewidth=1.0, zorder=2)
        if is_rate:
            ax.vlines(x, r["failure_ci_lo"], r["failure_ci_hi"], color="0.45", linewidth=1.0,
                      zorder=2)
        fin = np.isfinite(y)
        for mask, mk, col in ((holds & fin, "o", "tab:green"), (~holds & fin, "X", "tab:red")):
            if mask.any():
                ax.plot(x[mask], y[mask], linestyle="none", marker=mk, color=col,
                        markeredgecolor="black", markeredgewidth=0.5, markersize=6.5, zorder=4)
        tr = qp.matplotlib.transforms.blended_transform_factory(ax.transData, ax.transAxes)
        for i in np.nonzero(~fin)[0]:
            if inset and numbers is not None and not numbers[i]:
                continue                         # outside the zoom window
            ax.plot([x[i]], [0.95], linestyle="none", marker="^",
                    color="tab:green" if holds[i] else "tab:red", markeredgecolor="black",
                    markeredgewidth=0.5, markersize=7, transform=tr, zorder=4,
                    clip_on=inset)
            ax.text(x[i], 0.89, "inf", transform=tr, ha="center", va="top", fontsize=fontsize)
        for i in range(len(x)):
            if numbers is not None and not numbers[i]:
                continue
            if np.isfinite(y[i]):
                ax.annotate(str(i + 1), (x[i], y[i]), xytext=(4, 3), textcoords="offset points",
                            fontsize=fontsize, color="0.2", zorder=5)
            else:
                ax.text(x[i], 0.95, " %d" % (i + 1), transform=tr, ha="left", va="bottom",
                        fontsize=fontsize, color="0.2")
        if np.isfinite(thr):
            ax.axhline(thr, color="black", linestyle="--", linewidth=1.0, zorder=1)

    def _zoom_window(self, v):
        """(lo, hi) of the values around the final bracket (the nearest evaluations outside
        it), or None when the bracket is readable without a zoom."""
        m = self.m
        r = m.results[v]
        if r["outcome"] != "found" or not np.isfinite(r["bracket_lo"]):
            return None
        vals = np.unique(qp.finite(r["value"]))
        bl, bh = r["bracket_lo"], r["bracket_hi"]
        below, above = vals[vals < bl], vals[vals > bh]
        width = bh - bl
        wlo = max(below.max(), bl - ZOOM_CONTEXT * width) if len(below) else bl
        whi = min(above.min(), bh + ZOOM_CONTEXT * width) if len(above) else bh
        span = (m.range_hi - m.range_lo) or 1.0
        if whi - wlo > ZOOM_BELOW * span or whi <= wlo:
            return None
        pad = 0.1 * (whi - wlo)
        return wlo - pad, whi + pad

    def evaluations(self):
        m = self.m
        vs = m.variants
        stat, op, thr = m.criterion_parts()
        is_rate = stat == "failure_rate"
        allv = np.concatenate([m.results[v]["statistic"] for v in vs])
        fin = qp.finite(allv)
        if not len(fin) and not np.isinf(allv).any():
            note("no finite criterion statistic: margin_evaluations.png skipped")
            return
        with_thr = np.concatenate([fin, [thr]]) if np.isfinite(thr) else fin
        log_y = (not is_rate) and qp.spans_decades(with_thr)
        n = len(vs)
        ncols = min(3, n)
        nrows = int(np.ceil(n / float(ncols)))
        fig, axes = qp.new_figure(
            nrows, ncols, m.title("criterion statistic %s at every bisection evaluation "
                                  "(numbers: evaluation order; inset: zoom on the final "
                                  "bracket)" % stat),
            panel_size=(4.6, 3.5) if n > 1 else (8.0, 4.8))
        for ax in axes[n:]:
            fig.delaxes(ax)
        axes = axes[:n]
        for ax in axes[1:]:
            ax.sharex(axes[0])
            ax.sharey(axes[0])
        windows = {v: self._zoom_window(v) for v in vs}
        for k, (ax, v) in enumerate(zip(axes, vs)):
            r = m.results[v]
            w = windows[v]
            numbers = None if w is None else ~((r["value"] >= w[0]) & (r["value"] <= w[1]))
            self._draw_evaluations(ax, v, is_rate, numbers=numbers)
            if log_y:
                ax.set_yscale("log")
            outcome = {"found": "margin %s" % qp.fmt_value(r["margin"]),
                       "holds_everywhere": "holds everywhere (≥ %s)" % qp.fmt_value(m.range_hi),
                       "fails_everywhere": "fails at %s" % qp.fmt_value(m.range_lo)}
            ne = len(r["value"])
            ax.set_title("%s: %s (%d evaluation%s)" % (qp.display_name(v),
                                                       outcome.get(r["outcome"], r["outcome"]),
                                                       ne, "" if ne == 1 else "s"))
            bottom_row = k + ncols >= n
            qp.finish_axes(ax, m.parameter if bottom_row else "",
                           (stat + (", log scale" if log_y else "")) if k % ncols == 0 else "",
                           legend=False)
            if not bottom_row:
                ax.tick_params(labelbottom=True)
        span = (m.range_hi - m.range_lo) or 1.0
        axes[0].set_xlim(m.range_lo - 0.04 * span, m.range_hi + 0.06 * span)
        lo_fin = with_thr.min() if len(with_thr) else 0.0
        hi_fin = with_thr.max() if len(with_thr) else 1.0
        if is_rate:
            ci_hi = qp.finite(np.concatenate([m.results[v]["failure_ci_hi"] for v in vs]))
            hi_fin = max(hi_fin, ci_hi.max() if len(ci_hi) else hi_fin)
        if log_y:
            axes[0].set_ylim(lo_fin / 2.0, hi_fin * 8.0)    # room for the 'inf' markers
        else:
            pad = 0.05 * ((hi_fin - lo_fin) or 1.0)
            axes[0].set_ylim(min(0.0, lo_fin) - pad, hi_fin + 3 * pad)
        for ax, v in zip(axes, vs):
            if windows[v] is not None:
                self._inset(ax, v, windows[v], is_rate, log_y)
            if is_rate:
                qp.percent_axis(ax)
        L = qp.plt.Line2D
        extra = [(L([], [], linestyle="none", marker="o", color="tab:green",
                    markeredgecolor="black"), "criterion holds"),
                 (L([], [], linestyle="none", marker="X", color="tab:red",
                    markeredgecolor="black"), "criterion fails"),
                 (L([], [], color="black", linestyle="--"),
                  "threshold %s %s" % (op, qp.fmt_value(thr)) if np.isfinite(thr)
                  else "threshold"),
                 (qp.matplotlib.patches.Patch(color="0.5", alpha=0.3, linewidth=0),
                  "final bracket")]
        if is_rate:
            extra.append((L([], [], color="0.45"), "Wilson 95 % CI"))
        if np.isinf(allv).any():
            extra.append((L([], [], linestyle="none", marker="^", color="tab:red",
                            markeredgecolor="black"),
                          "statistic = inf (failed samples count as worst)"))
        qp.shared_legend(fig, axes[0], ncol=len(extra), extra=extra)
        self.save(fig, "margin_evaluations.png")

    def _inset(self, ax, v, window, is_rate, log_y):
        """A zoom on the values around v's final bracket, where the panel has room."""
        m = self.m
        r = m.results[v]
        x, y = r["value"], r["statistic"]
        inside = (x >= window[0]) & (x <= window[1])
        ys = [y[inside]]
        _, _, thr = m.criterion_parts()
        if np.isfinite(thr):
            ys.append([thr])
        if is_rate:
            ys += [r["failure_ci_lo"][inside], r["failure_ci_hi"][inside]]
        yv = qp.finite(np.concatenate([np.asarray(a, dtype=float) for a in ys]))
        if log_y:
            yv = yv[yv > 0]
        if not len(yv):
            return
        tr = qp.matplotlib.transforms.blended_transform_factory(ax.transData, ax.transAxes)
        pts = [qp.to_axes(ax, x, y)]
        pts.append(ax.transAxes.inverted().transform(
            tr.transform(np.column_stack([x[~np.isfinite(y)],
                                          np.full((~np.isfinite(y)).sum(), 0.92)]))))
        if is_rate:
            for a in (r["failure_ci_lo"], r["failure_ci_hi"], (r["failure_ci_lo"] +
                                                               r["failure_ci_hi"]) / 2):
                pts.append(qp.to_axes(ax, x, a))
        box = qp.free_inset_box(ax, np.vstack(pts), size=(0.40, 0.42))
        ins = ax.inset_axes(box)
        self._draw_evaluations(ins, v, is_rate, numbers=inside, fontsize=6, inset=True)
        ins.set_xlim(*window)
        lo, hi = yv.min(), yv.max()
        if log_y:
            ins.set_yscale("log")
            ins.set_ylim(lo / 1.6, hi * 2.2)
        else:
            pad = 0.12 * ((hi - lo) or max(abs(hi), 0.01))
            ins.set_ylim(lo - pad, hi + 2 * pad)
        if is_rate:
            ins.yaxis.set_major_formatter(qp.matplotlib.ticker.PercentFormatter(1.0, decimals=0))
        ins.tick_params(labelsize=6, length=2, pad=1)
        ins.set_facecolor("white")
        ins.grid(True, alpha=0.3)
        _, connectors = ax.indicate_inset_zoom(ins, edgecolor="0.35", alpha=0.6)
        for c in connectors:
            c.set_visible(False)


class SensitivityPlots:
    """Figures of the /sensitivity group (`quadmc sensitivity`): Sobol indices S1 and ST
    per parameter, one panel per variant (small multiples on a shared y range)."""

    def __init__(self, study, sens, outdir):
        self.s = study
        self.se = sens
        self.outdir = outdir
        self.written = []

    def save(self, fig, name):
        self.written.append(qp.save_figure(fig, qp.output_path(os.path.join(self.outdir,
                                                                             name))))

    def check(self):
        """Notes what the file has that does not fit together (variants, row order)."""
        se, s = self.se, self.s
        extra = [v for v in se.variants if v not in s.variants]
        if extra:
            note("/sensitivity has variants that /variants lacks: %s" % ", ".join(extra))
        without = [v for v in s.variants if v not in se.variants]
        if without:
            note("no /sensitivity group for %s" % ", ".join(without))
        for text in se.problems:
            note(text)
        for m in SENSITIVITY_METRICS:
            if m not in se.metrics:
                note("no /sensitivity/*/%s dataset: sensitivity_%s.png skipped" % (m, m))

    def _ylabel(self, metric):
        if metric == "failure":
            return "Sobol index (dimensionless) of\nthe failure indicator (1 = failed)"
        return "Sobol index (dimensionless)\nof %s" % metric

    @staticmethod
    def _empty_reason(r, metric):
        n = qp.finite(r["n_rows"])
        n_max = int(n.max()) if len(n) else 0
        if n_max < 2:
            return "S1, ST undefined:\nfewer than 2 usable base rows (n = %d)" % n_max
        return "S1, ST undefined: %s constant over\nthe %d usable base rows (zero variance)" \
            % (metric, n_max)

    def figure(self, metric):
        s, se = self.s, self.se
        vs = [v for v in se.variants if metric in se.results[v]]
        lacking = [v for v in se.variants if v not in vs]
        if lacking:
            note("sensitivity_%s: no /sensitivity/<v>/%s for %s" % (metric, metric,
                                                                    ", ".join(lacking)))
        if not any(se.defined(v, metric).any() for v in vs):
            note("no variant has a defined (finite) index of %s: sensitivity_%s.png skipped"
                 % (metric, metric))
            return
        if len(vs) > MAX_SENSITIVITY_PANELS:
            note("sensitivity_%s: %d more variants (%s) left out: at most %d panels"
                 % (metric, len(vs) - MAX_SENSITIVITY_PANELS,
                    ", ".join(vs[MAX_SENSITIVITY_PANELS:]), MAX_SENSITIVITY_PANELS))
            vs = vs[:MAX_SENSITIVITY_PANELS]
        params = se.parameters
        k, n = len(params), len(vs)
        x = np.arange(k, dtype=float)
        # shared y range: [min(0, lowest), max(1, highest)] over estimates and CIs, clipped
        vals = qp.finite(np.concatenate([se.results[v][metric][c] for v in vs
                                         for c in qp.Sensitivity.FIELDS]))
        ylo = max(SENSITIVITY_YLIM[0], min(0.0, vals.min()))
        yhi = min(SENSITIVITY_YLIM[1], max(1.0, vals.max()))
        pad = 0.05 * (yhi - ylo)
        clip_lo, clip_hi = ylo, yhi                # triangles mark values beyond these
        ylo, yhi = ylo - pad, yhi + pad
        panel_w = max(3.6, 0.48 * k + 1.3)
        ncols = max(1, min(n, 3, int(SENSITIVITY_MAX_WIDTH // panel_w)))
        nrows = int(np.ceil(n / float(ncols)))
        longest = max(len(p) for p in params)
        label_h = 0.036 * longest + 0.5            # the slanted parameter names [inches]
        has_ci = (se.bootstrap > 0 or se.interval == "replicates") and any(
            np.isfinite(se.results[v][metric][c]).any() for v in vs
            for c in ("s1_ci_lo", "st_ci_lo"))
        if se.interval == "replicates":
            ci_what = ", 95 %% CIs from %d independently shifted replicates" % se.replicates
        else:
            ci_what = ", percentile-bootstrap 95 %% CIs (%d resamples)" % se.bootstrap
        what = ("Sobol sensitivity indices of %s per variant: first order S1 and total ST%s"
                % (metric, ci_what if has_ci else " (no CIs in the file)"))
        per = " per replicate x %d" % se.replicates if se.replicates > 1 else ""
        title = "%s - study '%s', N = %d base points%s, %d simulations per variant " \
            "(k = %d parameters), plant %s" % (what, s.name, se.n_base, per, se.cost, k,
                                               s.plant)
        fig, axes = qp.new_figure(nrows, ncols, title,
                                  panel_size=(panel_w, 2.6 + label_h / nrows))
        for ax in axes[n:]:
            fig.delaxes(ax)
        axes = axes[:n]
        clipped = nan_shown = False
        for i, (ax, v) in enumerate(zip(axes, vs)):
            r = se.results[v][metric]
            ax.set_xlim(-0.6, k - 0.4)
            ax.set_ylim(ylo, yhi)
            ax.set_xticks(x)
            bottom_row = i + ncols >= n
            if bottom_row:
                ax.set_xticklabels(params, rotation=35, ha="right", rotation_mode="anchor",
                                   fontsize=7.5)
            else:
                ax.set_xticklabels([])
            ax.grid(False, axis="x")
            n_rows = qp.finite(r["n_rows"])
            rows_text = ("n = %d" % n_rows.min() if len(n_rows) and n_rows.min() == n_rows.max()
                         else "n = %d-%d" % (n_rows.min(), n_rows.max()) if len(n_rows)
                         else "n = ?")
            ref = " (reference)" if v == s.reference else ""
            defined = se.defined(v, metric)
            if not defined.any():
                ax.set_title("%s%s\n%s/%d base rows" % (qp.display_name(v), ref, rows_text,
                                                          se.n_base * se.replicates))
                qp.mark_empty(ax, self._empty_reason(r, metric))
            else:
                ax.axhline(0.0, color="black", linewidth=0.9, zorder=1)
                ax.axhline(1.0, color="0.5", linewidth=0.8, linestyle=":", zorder=1)
                for field, color, dx in (("s1", S1_COLOR, -0.2), ("st", ST_COLOR, 0.2)):
                    est = r[field]
                    lo, hi = r[field + "_ci_lo"], r[field + "_ci_hi"]
                    good = np.isfinite(est)
                    ax.bar(x[good] + dx, est[good], 0.38, color=color, alpha=0.85,
                           edgecolor="black", linewidth=0.5, zorder=2)
                    ci = good & np.isfinite(lo) & np.isfinite(hi)
                    if ci.any():
                        ax.vlines(x[ci] + dx, np.clip(lo[ci], clip_lo, clip_hi),
                                  np.clip(hi[ci], clip_lo, clip_hi), color="black",
                                  linewidth=1.0, zorder=3)
                        for end in (lo, hi):
                            cap = ci & (end >= clip_lo) & (end <= clip_hi)
                            ax.plot(x[cap] + dx, end[cap], linestyle="none", marker="_",
                                    markersize=5, color="black", zorder=3)
                    for j in np.nonzero(~good)[0]:
                        nan_shown = True
                        ax.text(x[j] + dx, 0.02 * (yhi - ylo), "n/a", rotation=90,
                                ha="center", va="bottom", fontsize=6.5, color="0.4")
                    # values or CI ends beyond the clipped y range: a triangle at the edge
                    for edge, sign, mk in ((clip_hi, 1, "^"), (clip_lo, -1, "v")):
                        ends = np.vstack([np.where(good, est, np.nan),
                                          np.where(ci, lo, np.nan), np.where(ci, hi, np.nan)])
                        with np.errstate(invalid="ignore"):
                            out = (sign * (ends - edge) > 0).any(axis=0)
                        if out.any():
                            clipped = True
                            ax.plot(x[out] + dx, np.full(out.sum(), edge), linestyle="none",
                                    marker=mk, markersize=6, color=color,
                                    markeredgecolor="black", markeredgewidth=0.5,
                                    zorder=5)
                s1_sum = float(np.sum(qp.finite(r["s1"])))
                partial = "" if np.isfinite(r["s1"]).all() else " (defined ones)"
                ax.set_title("%s%s\n%s/%d base rows, ΣS1 = %.2f%s"
                             % (qp.display_name(v), ref, rows_text,
                                se.n_base * se.replicates, s1_sum, partial))
            qp.finish_axes(ax, "", self._ylabel(metric) if i % ncols == 0 else "",
                           legend=False)
        P = qp.matplotlib.patches.Patch
        extra = [(P(facecolor=S1_COLOR, alpha=0.85, edgecolor="black", linewidth=0.5),
                  "S1 (first order)"),
                 (P(facecolor=ST_COLOR, alpha=0.85, edgecolor="black", linewidth=0.5),
                  "ST (total)")]
        if has_ci:
            extra.append((qp.plt.Line2D([], [], color="black", marker="_", markersize=6,
                                        linewidth=1.0), se.ci_label()))
        if clipped:
            extra.append((qp.plt.Line2D([], [], linestyle="none", marker="^", color="0.5",
                                        markeredgecolor="black"),
                          "beyond the axis range [%g, %g]" % SENSITIVITY_YLIM))
        qp.shared_legend(fig, axes[0], ncol=len(extra), extra=extra)
        caption = ("In theory 0 ≤ S1 ≤ ST ≤ 1; estimates outside (e.g. S1 < 0) are "
                   "sampling error of the %d base points and are drawn as estimated. "
                   % (se.n_base * se.replicates))
        if has_ci:
            caption += "An index whose CI crosses 0 is not distinguishable from 0. "
        caption += "ΣS1 < 1: the rest of the variance comes from interactions."
        if nan_shown:
            caption += " n/a: undefined in the file (NaN)."
        qp.figure_caption(fig, caption)
        self.save(fig, "sensitivity_%s.png" % metric)


def plot_sensitivity(study, outdir):
    """sensitivity_<metric>.png when the study file has a /sensitivity group."""
    try:
        sens = qp.Sensitivity.load(study.path, order=study.variants)
    except (qp.StudyError, KeyError, ValueError, TypeError) as e:
        note("unreadable /sensitivity group (%s): sensitivity figures skipped" % e)
        return []
    if sens is None:
        return []
    print("plot_study: sensitivity indices of %d parameters, N = %d base points, %d "
          "simulations per variant, %d variants, metrics %s"
          % (len(sens.parameters), sens.n_base, sens.cost, len(sens.variants),
             ", ".join(sens.metrics) or "none"))
    p = SensitivityPlots(study, sens, outdir)
    p.check()
    for metric in sens.metrics:
        p.figure(metric)
    return p.written


def plot_plain(study, outdir):
    p = StudyPlots(study, outdir)
    for metric in BOX_METRICS:
        p.box(metric)
    for metric in BOX_METRICS:
        p.ecdf(metric)
    p.failure_rates()
    p.gain_estimates()
    p.effort_vs_error()
    p.rank_correlation()
    return p.written


def plot_sweep(study, outdir):
    p = SweepPlots(study, outdir)
    for metric in SWEEP_METRICS:
        p.metric(metric)
    p.failure_rate()
    return p.written


class SearchPlots:
    """Figures of a `quadmc rare` file (the levels of subset simulation) and of a
    `quadmc worst` file (the best case so far against the simulations spent)."""

    def __init__(self, path, outdir):
        self.path = path
        self.f = qp.h5py.File(path, "r")
        self.attrs = {k: qp.Study._attr(v) for k, v in self.f.attrs.items()}
        self.variants = [v for v in str(self.attrs.get("variants", "")).split(",") if v]
        self.styles = qp.variant_styles(self.variants)
        self.outdir = outdir
        self.written = []

    def save(self, fig, name):
        self.written.append(qp.save_figure(fig, qp.output_path(os.path.join(self.outdir,
                                                                             name))))

    def levels(self):
        """P after each level (log scale, one staircase per variant), each point labelled
        with its threshold; the final estimate with its 95 % interval."""
        a = self.attrs
        fig, (ax,) = qp.new_figure(1, 1, "%s: P(%s) by subset simulation, level by level "
                                   "(N = %d per level, p0 = %s)" % (
                                       a.get("study_name", ""), a.get("event", ""),
                                       int(a.get("samples_per_level", 0)),
                                       qp.fmt_value(float(a.get("level_probability", 0)))),
                                   panel_size=(9.0, 5.0))
        for v in self.variants:
            g = self.f["rare"][v]
            cp = g["levels"]["conditional_probability"][()]
            th = g["levels"]["threshold"][()]
            p = np.cumprod(cp)
            x = np.arange(1, len(p) + 1)
            st = self.styles[v]
            ax.plot(x, p, "-", color=st["color"], linewidth=1.6,
                    label="%s: P = %s [%s, %s]" % (
                        qp.display_name(v), qp.fmt_value(float(g.attrs["probability"]), 3),
                        qp.fmt_value(float(g.attrs["ci_lo"]), 3),
                        qp.fmt_value(float(g.attrs["ci_hi"]), 3)))
            ax.plot(x, p, "o", color=st["color"])
            for xi, pi, ti in zip(x, p, th):
                if pi > 0:
                    ax.annotate("b = %s" % qp.fmt_value(float(ti), 3), (xi, pi),
                                textcoords="offset points", xytext=(6, 4), fontsize=7)
            if g.attrs["probability"] > 0:
                ax.errorbar([x[-1] + 0.15], [g.attrs["probability"]],
                            yerr=[[g.attrs["probability"] - g.attrs["ci_lo"]],
                                  [g.attrs["ci_hi"] - g.attrs["probability"]]],
                            fmt="none", ecolor=st["color"], capsize=5)
        ax.set_yscale("log")
        ax.set_xlabel("level (its threshold b on %s)" % a.get("severity", "the severity"))
        ax.set_ylabel("probability of reaching the level")
        ax.xaxis.set_major_locator(qp.matplotlib.ticker.MaxNLocator(integer=True))
        ax.legend(fontsize=8)
        self.save(fig, "rare_levels")

    def best_so_far(self):
        """The worst case found so far against the simulations spent, per variant; the
        simulation that found the worst is marked."""
        a = self.attrs
        failure = a.get("metric") == "failure"
        fig, (ax,) = qp.new_figure(1, 1, "%s: worst case of %s so far (CMA-ES, seed %d)" % (
            a.get("study_name", ""), a.get("objective", ""), int(a.get("seed", 0))),
            panel_size=(9.0, 5.0))
        for v in self.variants:
            g = self.f["worst"][v]
            best = g["best_so_far"][()]
            x = np.arange(1, len(best) + 1)
            st = self.styles[v]
            shown = np.where(np.isfinite(best), best, np.nan)
            ax.step(x, shown, where="post", color=st["color"], linewidth=1.6,
                    label="%s: %s at simulation %d (%s)" % (
                        qp.display_name(v), qp.fmt_value(float(g.attrs["objective_value"]), 4),
                        int(g.attrs["found_at"]), g.attrs["status"]))
            k = int(g.attrs["found_at"]) - 1
            if np.isfinite(best[k]):
                ax.plot([k + 1], [best[k]], "*", markersize=12, color=st["color"])
            else:  # a failure: the worst value of a metric, off the axis
                ax.axvline(k + 1, color=st["color"], linestyle=":", linewidth=1.2)
        if failure:
            ax.axhline(1.0, color="black", linestyle="--", linewidth=1.0)
            ax.annotate("failure (score 1)", (0.01, 1.0), xycoords=("axes fraction", "data"),
                        textcoords="offset points", xytext=(0, 4), fontsize=8)
        ax.set_xlabel("simulations")
        ax.set_ylabel("failure score" if failure else "worst %s so far" % a.get("metric", ""))
        ax.legend(fontsize=8)
        self.save(fig, "worst_best_so_far")


def plot_search(path, kind, outdir):
    p = SearchPlots(path, outdir)
    p.levels() if kind == "rare" else p.best_so_far()
    return p.written


def plot_margin(margin, outdir):
    p = MarginPlots(margin, outdir)
    p.margin()
    p.evaluations()
    return p.written


def main(argv=None):
    ap = argparse.ArgumentParser(description="Plot the statistics of a quadmc study file "
                                 "(`quadmc run`) or margin file (`quadmc margin`).")
    ap.add_argument("file", metavar="FILE.h5",
                    help="study file written by `quadmc run`, or a `quadmc margin` file")
    ap.add_argument("outdir", metavar="OUTDIR", nargs="?",
                    help="output directory (default: <dir of FILE>/<stem>_plots/)")
    ap.add_argument("--point", type=int, metavar="K",
                    help="sweep study: the plain per-variant figures of sweep point K "
                    "(0-based) instead of the sweep figures")
    qp.add_output_options(ap, labels_help="display names of variants in legends, tick "
                          "labels and panel titles, e.g. 'rteel+asbs2=robust law,"
                          "teel+asbs2=Teel'; NAME is a variant of FILE (a name it lacks is "
                          "an error, exit 2); variants not named keep their names.")
    args = ap.parse_args(argv)
    qp.configure_output(args)
    qp.require_modules()
    qp.INPUTS.append(args.file)  # no figure may replace the study (quadmc_plot.write_output)
    start = time.time()
    outdir = args.outdir or os.path.join(
        os.path.dirname(os.path.abspath(args.file)),
        os.path.splitext(os.path.basename(args.file))[0] + "_plots")
    try:
        kind = qp.file_kind(args.file)
        if kind in ("rare", "worst"):
            if args.point is not None:
                print("plot_study: --point applies to sweep studies, not to %s files" % kind,
                      file=sys.stderr)
                return 2
            print("plot_study: %s file '%s' -> %s" % (kind, args.file, outdir))
            written = plot_search(args.file, kind, outdir)
        elif kind == "margin":
            if args.point is not None:
                print("plot_study: --point applies to sweep studies, not to margin files",
                      file=sys.stderr)
                return 2
            margin = qp.Margin.load(args.file)
            qp.check_labels(margin.variants)
            print("plot_study: margin study '%s' of %s in [%s, %s], criterion '%s', N = %d, "
                  "%d variants -> %s" % (margin.name, margin.parameter,
                                         qp.fmt_value(margin.range_lo),
                                         qp.fmt_value(margin.range_hi), margin.criterion,
                                         margin.n_samples, len(margin.variants), outdir))
            written = plot_margin(margin, outdir)
        else:
            study = qp.Study.load(args.file)
            qp.check_labels(study.variants)
            if args.point is not None and not 0 <= args.point < study.n_points:
                print("plot_study: --point %d: the study has %d point%s (0 to %d)"
                      % (args.point, study.n_points, "s" if study.n_points > 1 else "",
                         study.n_points - 1), file=sys.stderr)
                return 2
            sweep = ""
            if study.is_sweep:
                sweep = ", %s sweep of %s over P = %d points" % (
                    study.sweep_mode or "parameter", ", ".join(study.sweep_columns),
                    study.n_points)
            if study.is_sweep and args.point is not None:
                view = study.point(args.point)
                outdir = args.outdir or os.path.join(outdir, "point%d" % args.point)
                print("plot_study: study '%s', point %d of %d (%s), N = %d, plant %s, "
                      "%d variants (reference %s) -> %s"
                      % (study.name, args.point, study.n_points, view.point_label(0),
                         study.n_samples, study.plant, len(study.variants), study.reference,
                         outdir))
                written = plot_plain(view, outdir)
            elif study.is_sweep:
                print("plot_study: study '%s', N = %d per point%s, plant %s, %d variants "
                      "(reference %s) -> %s"
                      % (study.name, study.n_samples, sweep, study.plant,
                         len(study.variants), study.reference, outdir))
                note("sweep study: the per-variant figures (box_*, ecdf_*, failure_rates, "
                     "gain_estimates, effort_vs_error, rank_correlation) are replaced by the "
                     "sweep figures sweep_*.png; `--point K` draws them for one point")
                written = plot_sweep(study, outdir)
            else:
                print("plot_study: study '%s', N = %d, plant %s, %d variants (reference %s) "
                      "-> %s" % (study.name, study.n_samples, study.plant,
                                 len(study.variants), study.reference, outdir))
                written = plot_plain(study, outdir)
            if not (study.is_sweep and args.point is not None):    # not a --point view
                written += plot_sensitivity(study, outdir)
    except (qp.StudyError, qp.LabelError) as e:
        print("plot_study: %s" % e, file=sys.stderr)
        return 2
    print("plot_study: wrote %d files in %.1f s:" % (len(written), time.time() - start))
    for path in written:
        print("  %s" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
