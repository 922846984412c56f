#!/usr/bin/env python3
"""Figures of one `quadmc run` study file (the robustness statistics, not the traces).

    plot_study.py FILE.h5 [OUTDIR]      # default OUTDIR: <dir of FILE>/<stem of FILE>_plots/

writes into OUTDIR (titles carry the study name and N):

    box_pos_rms.png, box_pos_tail_max.png   per-variant box plots over successful samples
    ecdf_pos_rms.png, ecdf_pos_tail_max.png empirical CDFs, failed runs counted at +inf
    failure_rates.png                       failure rate, Wilson 95 % CI, status breakdown
    gain_estimates.png                      final adaptive gains (asbs1 vs asbs2, else any
                                            adaptive variant: asbs1/asbs2/abs, asmc1/asmc2)
    effort_vs_error.png                     effort_l2 against pos_rms, per variant
    rank_correlation.png                    Spearman correlation, sampled parameters x metrics

Figures whose data the study lacks (e.g. metrics the small example plants do not write)
are skipped with a note. Exit status: 0 done, 1 numpy/h5py/matplotlib missing (the
apt-get hint is printed), 2 bad command line or FILE is not a complete quadmc study.
Run with /usr/bin/python3 (Debian's numpy, h5py, matplotlib); helpers in quadmc_plot.py.
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import quadmc_plot as qp  # noqa: E402

np = qp.np          # None when numpy is missing: main() exits 1 with the hint first

BOX_METRICS = ("pos_rms", "pos_tail_max")
CORRELATION_METRICS = ("pos_rms", "pos_tail_max", "effort_l2", "torque_tv", "thrust_l2")
MAX_CORRELATION_PANELS = 4          # one panel per variant up to this many variants
# adaptive laws whose final gain estimate is stored in gain_final: K-hat of the adaptive
# sliding laws (method 1 / method 2 adaptation), a-hat (inertia-ratio estimate) of abs
KHAT_PAIRS = (("asbs1", "asbs2"), ("asmc1", "asmc2"))
KHAT_LAWS = ("asbs1", "asbs2", "asmc1", "asmc2")
AHAT_LAWS = ("abs",)
AXES = ("x", "y", "z")
KHAT = r"$\hat K$ (adaptive sliding gain)"
AHAT = r"$\hat a$ (abs inertia-ratio estimate)"
STATUS_COLORS = {"diverged": "tab:red", "overturned": "tab:orange", "singular": "tab:purple",
                 "nonfinite": "tab:brown", "error": "tab:gray"}


def note(msg):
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
        self.written.append(qp.save_figure(fig, os.path.join(self.outdir, name)))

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
        log = qp.box_plot(ax, groups, vs, n_total=[s.n_run(v) for v in vs],
                          colors=[self.colors[v] for v in vs])
        qp.finish_axes(ax, "variant (reference: %s);  n = successful/run;  box: quartiles and "
                       "median, whiskers: 1.5 IQR, diamond: mean" % s.reference,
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
            label = "%s (%d failed of %d)" % (v, n_failed, n_total) if n_failed else v
            if len(good):
                qp.ecdf(ax, good, n_total=n_total, label=label, color=self.colors[v],
                        linestyle=self.styles[v]["linestyle"],
                        linewidth=1.8 if v == s.reference else 1.3)
                allv.append(good)
                drawn += 1
            else:
                ax.plot([], [], color=self.colors[v], label="%s: no successful sample" % v)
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
        qp.set_category_ticks(ax, x, vs)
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
                log = qp.violin_plot(ax, [self._gain(v)[:, k] for v in vs], vs,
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
                           label="%s (n = %d)" % (v, good.sum()))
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
            ax.set_title("%s%s\nn = %d successful" % (v, ref, n_used))
            if crit:
                ax.set_xlabel("bold: |ρ| ≥ %.2f (p < 0.05, uncorrected)" % crit)
        cb = fig.colorbar(im, ax=axes[-1], fraction=0.08 if len(panels) > 1 else 0.06,
                          pad=0.03)
        cb.set_label("Spearman ρ")
        self.save(fig, "rank_correlation.png")


def main(argv=None):
    ap = argparse.ArgumentParser(description="Plot the statistics of a quadmc study file.")
    ap.add_argument("file", metavar="FILE.h5", help="study file written by `quadmc run`")
    ap.add_argument("outdir", metavar="OUTDIR", nargs="?",
                    help="output directory (default: <dir of FILE>/<stem>_plots/)")
    args = ap.parse_args(argv)
    qp.require_modules()
    start = time.time()
    try:
        study = qp.Study.load(args.file)
    except qp.StudyError as e:
        print("plot_study: %s" % e, file=sys.stderr)
        return 2
    outdir = args.outdir or os.path.join(
        os.path.dirname(os.path.abspath(args.file)),
        os.path.splitext(os.path.basename(args.file))[0] + "_plots")
    print("plot_study: study '%s', N = %d, plant %s, %d variants (reference %s) -> %s"
          % (study.name, study.n_samples, study.plant, len(study.variants), study.reference,
             outdir))
    p = StudyPlots(study, outdir)
    for metric in BOX_METRICS:
        p.box(metric)
    for metric in BOX_METRICS:
        p.ecdf(metric)
    p.failure_rates()
    p.gain_estimates()
    p.effort_vs_error()
    p.rank_correlation()
    print("plot_study: wrote %d files in %.1f s:" % (len(p.written), time.time() - start))
    for path in p.written:
        print("  %s" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
