"""Your own controller from Python, two ways (docs/plugins.md, "Python controllers"),
on one law: examples/plugins/pd/pd.c (PD position control to a thrust direction, PD
attitude control on SO(3)), paired with the built-ins rteel+asbs2 and lee.

  PYTHONPATH=build/python /usr/bin/python3 examples/python/my_controller.py

(a) a numba @cfunc with the ABI's signature: quadmc calls it directly, without the GIL,
    on every thread (the same bits as the C plug-in);
(b) a plain Python object with compute(obs, ref): easy, but one GIL-held call per step.
"""

import math
import sys

import numpy as np
from numba import carray, cfunc, njit, types

import quadmc
from quadmc import (CMD_ATTITUDE_ERROR, CMD_THRUST, CMD_TORQUE, OBS_P, OBS_R, OBS_SIZE,
                    OBS_V, OBS_W, REF_A, REF_P, REF_V, REF_YAW, SETUP_GRAVITY,
                    SETUP_INERTIA, SETUP_MASS)

PARAMS = [("kp", 16.0, 0.0, 1e4, "1/s^2", "position gain"),
          ("kd", 5.6, 0.0, 1e3, "1/s", "velocity gain"),
          ("kR", 106.0, 0.0, 1e5, "1/s^2", "attitude gain (per unit inertia)"),
          ("kw", 30.5, 0.0, 1e3, "1/s", "body-rate gain")]

f64p = types.CPointer(types.float64)


@cfunc(types.int32(f64p, f64p, f64p, types.voidptr), nopython=True)
def pd_init(state, k, setup, message):
    s, su = carray(state, 5), carray(setup, 6)
    s[0] = su[SETUP_MASS]
    for i in range(3):
        s[1 + i] = su[SETUP_INERTIA + i]
    s[4] = su[SETUP_GRAVITY]
    return 0


@njit
def skew(a0, a1, a2, r0, r1, r2, q0, q1, q2, b0, b1, b2):
    """(Rd^T R - R^T Rd)[i, j] from Rd's column i (a), R's column j (r), R's column i
    (q) and Rd's column j (b), summed as pd.c does."""
    return (0.0 + a0 * r0 + a1 * r1 + a2 * r2) - (0.0 + q0 * b0 + q1 * b1 + q2 * b2)


@cfunc(types.int32(f64p, f64p, f64p, f64p), nopython=True)
def pd_compute(state, kp, obs, out):
    # The arithmetic of pd.c, operation for operation (scalars: nothing allocated).
    s, k, o, u = carray(state, 5), carray(kp, 4), carray(obs, OBS_SIZE), carray(out, 8)
    m, g = s[0], s[4]
    F0 = m * (o[REF_A] - k[0] * (o[OBS_P] - o[REF_P]) - k[1] * (o[OBS_V] - o[REF_V]) - 0.0)
    F1 = m * (o[REF_A + 1] - k[0] * (o[OBS_P + 1] - o[REF_P + 1]) -
              k[1] * (o[OBS_V + 1] - o[REF_V + 1]) - 0.0)
    F2 = m * (o[REF_A + 2] - k[0] * (o[OBS_P + 2] - o[REF_P + 2]) -
              k[1] * (o[OBS_V + 2] - o[REF_V + 2]) - g)
    n = math.sqrt(0.0 + F0 * F0 + F1 * F1 + F2 * F2)
    if not n > 1e-9:
        return 1
    z0, z1, z2 = -F0 / n, -F1 / n, -F2 / n  # b3d
    r = OBS_R  # R_IB row-major: R(i, j) = o[r + 3 i + j]
    u[CMD_THRUST] = -(F0 * o[r + 2] + F1 * o[r + 5] + F2 * o[r + 8])
    c, sn = math.cos(o[REF_YAW]), math.sin(o[REF_YAW])
    y0, y1, y2 = z1 * 0.0 - z2 * sn, z2 * c - z0 * 0.0, z0 * sn - z1 * c  # b3d x b1c
    n2 = math.sqrt(0.0 + y0 * y0 + y1 * y1 + y2 * y2)
    y0, y1, y2 = y0 / n2, y1 / n2, y2 / n2  # b2d
    x0, x1, x2 = y1 * z2 - y2 * z1, y2 * z0 - y0 * z2, y0 * z1 - y1 * z0  # b1d
    # e_R = vee(Rd^T R - R^T Rd) / 2 with Rd = [b1d, b2d, b3d] (columns).
    e0 = 0.5 * skew(z0, z1, z2, o[r + 1], o[r + 4], o[r + 7],  # (2, 1)
                    o[r + 2], o[r + 5], o[r + 8], y0, y1, y2)
    e1 = 0.5 * skew(x0, x1, x2, o[r + 2], o[r + 5], o[r + 8],  # (0, 2)
                    o[r], o[r + 3], o[r + 6], z0, z1, z2)
    e2 = 0.5 * skew(y0, y1, y2, o[r], o[r + 3], o[r + 6],  # (1, 0)
                    o[r + 1], o[r + 4], o[r + 7], x0, x1, x2)
    u[CMD_TORQUE] = s[1] * (-k[2] * e0 - k[3] * o[OBS_W])
    u[CMD_TORQUE + 1] = s[2] * (-k[2] * e1 - k[3] * o[OBS_W + 1])
    u[CMD_TORQUE + 2] = s[3] * (-k[2] * e2 - k[3] * o[OBS_W + 2])
    d0, d1, d2 = o[r + 2] - z0, o[r + 5] - z1, o[r + 8] - z2
    u[CMD_ATTITUDE_ERROR] = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    return 0


class PythonPd:
    """The same law as a plain Python object (one per run: its state)."""

    def __init__(self, setup, k):
        self.m, self.J, self.g, self.k = (setup["mass_kg"], setup["inertia_kgm2"],
                                          setup["gravity_m_s2"], k)

    def compute(self, obs, ref):
        kp, kd, kR, kw = self.k
        p, v, R, w = obs[1:4], obs[4:7], obs[7:16].reshape(3, 3), obs[16:19]
        F = self.m * (ref[6:9] - kp * (p - ref[0:3]) - kd * (v - ref[3:6]) -
                      np.array([0.0, 0.0, self.g]))
        b3d = -F / np.linalg.norm(F)
        b2d = np.cross(b3d, [math.cos(ref[15]), math.sin(ref[15]), 0.0])
        b2d /= np.linalg.norm(b2d)
        Rd = np.column_stack([np.cross(b2d, b3d), b2d, b3d])
        E = Rd.T @ R - R.T @ Rd
        eR = 0.5 * np.array([E[2, 1], E[0, 2], E[1, 0]])
        return (-F @ R[:, 2], *(self.J * (-kR * eR - kw * w)))


def main(out="my_controller.h5"):
    quadmc.register_cfunc("pd_numba", pd_compute, init=pd_init, state_size=40,
                          params=PARAMS, description="pd.c's law as a numba cfunc")
    quadmc.register_controller("pd_python", PythonPd, params=PARAMS,
                               description="pd.c's law as a Python object")
    study = quadmc.run("experiments/ci_smoke.ini", out=out, progress=False,
                       set={"study.variants": "pd_numba, pd_python, rteel+asbs2, lee",
                            "study.reference": "rteel+asbs2", "study.traces": 0})
    table = study.summary()
    print(table[table.metric == "pos_rms"].to_string(index=False))


if __name__ == "__main__":
    main(*sys.argv[1:])
