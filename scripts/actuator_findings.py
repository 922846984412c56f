#!/usr/bin/python3
"""The README's actuator findings (docs/design.md, "Actuators"), measured:

    scripts/actuator_findings.py [--quadmc build/quadmc] [--out DIR] [--margins]

1. The chapter 8 limit cycle (experiments/figures/fig8_1-8_11_hover.ini: rteel+asbs2,
   unit force and torque disturbances, 10 kHz) for motor lags tau_m = 0, 10, 20, 50 ms:
   roll/pitch amplitude (half the peak-to-peak over the last 10 s), dominant frequency
   (the largest FFT peak of roll over the last 10 s), torque_tv and pos_rms.
2. With --margins also the delay and lag margins of experiments/delay_margin.ini
   (quadmc margin, failure rate <= 5 %), a few minutes on 2 cores.

Prints Markdown tables. Run with Debian's /usr/bin/python3 (numpy, h5py).
"""

import argparse
import os
import subprocess
import sys

try:
    import h5py
    import numpy as np
except ImportError:  # pragma: no cover
    sys.exit("needs numpy and h5py: apt-get install python3-numpy python3-h5py")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAGS_S = (0.0, 0.01, 0.02, 0.05)
WINDOW_S = 10.0


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr))
    return r.stdout


def limit_cycle(path):
    """Amplitude [rad] of roll and pitch, roll frequency [Hz], torque_tv, pos_rms."""
    with h5py.File(path, "r") as f:
        t = f["trace/t"][()]
        eu = f["trace/euler"][()]
        tv = float(f["metrics/torque_tv"][()])
        rms = float(f["metrics/pos_rms"][()])
    sel = t >= t[-1] - WINDOW_S
    roll, pitch = eu[sel, 0], eu[sel, 1]
    amp = [0.5 * (np.max(a) - np.min(a)) for a in (roll, pitch)]
    x = roll - np.mean(roll)
    spec = np.abs(np.fft.rfft(x * np.hanning(len(x))))
    freq = np.fft.rfftfreq(len(x), d=float(np.median(np.diff(t[sel]))))
    spec[freq < 0.5] = 0.0  # the 1 rad/s disturbance itself is not the cycle
    return amp[0], amp[1], float(freq[int(np.argmax(spec))]), tv, rms


def margins(quadmc, out):
    ini = os.path.join(ROOT, "experiments", "delay_margin.ini")
    rows = {}
    for key, rng, tol, extra in (
            ("actuator.delay_s", "0,0.1", "0.001", []),
            ("actuator.motor_tau_s", "0,0.2", "0.002", ["--set", "actuator.delay_s=0"])):
        path = os.path.join(out, key.split(".")[1] + "_margin.h5")
        text = run([quadmc, "margin", ini, "--parameter", key, "--range", rng,
                    "--criterion", "failure_rate <= 0.05", "--tol", tol, "--out", path,
                    "--force", "-q"] + extra)
        rows[key] = text
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quadmc", default=os.path.join(ROOT, "build", "quadmc"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "actuator"))
    ap.add_argument("--margins", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    ini = os.path.join(ROOT, "experiments", "figures", "fig8_1-8_11_hover.ini")
    print("| motor lag tau_m | roll amplitude | pitch amplitude | roll frequency | "
          "torque_tv | pos_rms |")
    print("|---|---|---|---|---|---|")
    for tau in LAGS_S:
        path = os.path.join(a.out, "hover_lag_%g.h5" % tau)
        run([a.quadmc, "simulate", ini, "--variant", "rteel+asbs2", "--set",
             "scenario.duration_s=30", "--set", "actuator.motor_tau_s=%r" % tau, "--out",
             path])
        ra, pa, fr, tv, rms = limit_cycle(path)
        print("| %g ms | %.3f rad | %.3f rad | %.2f Hz | %.4g N m/s | %.4f m |"
              % (tau * 1e3, ra, pa, fr, tv, rms))
    if a.margins:
        for key, text in margins(a.quadmc, a.out).items():
            print("\n%s margin (experiments/delay_margin.ini):\n```\n%s```" % (key, text))


if __name__ == "__main__":
    main()
