#!/usr/bin/python3
"""quadmc from Python in five steps: one simulation with its trace, a small paired study,
the tidy per-sample table, the summary tables, a plot of pos_rms per variant.

    /usr/bin/python3 examples/python/quickstart.py [--samples N] [--out DIR]

Needs the module built (scripts/test.sh or scripts/demo.sh build it into build/python);
after `cmake --install build` it is found without the path below.
"""

import argparse
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
try:
    import quadmc
except ImportError:  # not installed: the build tree's module
    sys.path.insert(0, os.path.join(os.environ.get("QUADMC_BUILD", os.path.join(ROOT, "build")),
                                    "python"))
    import quadmc

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=40, help="samples of the study (40)")
    ap.add_argument("--out", default=os.path.join(ROOT, "results"), help="output folder")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    study_ini = os.path.join(ROOT, "experiments", "default.ini")

    # 1. One simulation: the nominal case of the default study, with its full trace.
    sim = quadmc.simulate(study_ini, variant="rteel+asbs2")
    t, p, pd_ = sim.trace["t"], sim.trace["position"], sim.trace["position_ref"]
    print(sim)
    print(f"  final position error {sim.final_error:.3g} m after {t[-1]:.0f} s; "
          f"metrics: pos_rms {sim.metrics['pos_rms']:.4g} m, "
          f"torque_tv {sim.metrics['torque_tv']:.4g}")

    # 2. A small study: every variant of default.ini on the same sampled cases.
    out = os.path.join(args.out, "quickstart.h5")
    study = quadmc.run(study_ini, samples=args.samples, out=out, force=True)
    print(study)

    # 3. The tidy table: one row per (variant, sample), parameters, metrics, status.
    df = study.samples()
    print("failure rate per variant:")
    print(df.groupby("variant", observed=True)["status"]
          .apply(lambda s: (s != "ok").mean()).rename("failure rate").to_string())

    # 4. The stored summaries and paired comparisons with the reference variant.
    cmp = study.comparison()
    print(cmp[cmp.metric == "pos_rms"][["variant", "reference", "n", "median_diff",
                                        "ci_lo", "ci_hi", "wilcoxon_p"]].to_string(index=False))

    # 5. pos_rms per variant (successful samples), and the nominal trajectory.
    ok = df[df.status == "ok"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    a1.plot(t, p[:, 0] - pd_[:, 0], label="x")
    a1.plot(t, p[:, 1] - pd_[:, 1], label="y")
    a1.plot(t, p[:, 2] - pd_[:, 2], label="z")
    a1.set(xlabel="t [s]", ylabel="position error [m]",
           title=f"{sim.variant}, nominal case")
    a1.legend()
    names = study.variants
    a2.boxplot([ok[ok.variant == v]["pos_rms"] for v in names], labels=names)
    a2.set_yscale("log")
    a2.set(ylabel="pos_rms [m]", title=f"{args.samples} paired samples (failures left out)")
    a2.tick_params(axis="x", labelrotation=20)
    fig.tight_layout()
    png = os.path.join(args.out, "quickstart.png")
    fig.savefig(png, dpi=110)
    print(f"wrote {out} and {png}")


if __name__ == "__main__":
    main()
