#!/usr/bin/env python3
"""Independent attitude reference for a rigid satellite in low Earth orbit
with the gravity-gradient torque (issue 20, point 10).

Written from the physics alone, without the crate: Newton-Euler about the
mass centre C.

    dr/dt = v
    dv/dt = -mu r / |r|^3 + F2 / m                    (point mass + MacCullagh force)
    dq/dt = 1/2 q (x) (0, w)                           (q maps body to inertial components)
    I dw/dt = T_b - w x I w,   T_b = 3 mu / |r|^5  r_b x I r_b,   r_b = R(q)^T r

with the second-order (MacCullagh) force of the potential
V2 = -mu / (2 r^3) (tr I - 3 r_hat^T I r_hat):
    F2 = -3 mu / (2 r^5) [ (tr I - 5 r_hat^T I_E r_hat) r + 2 I_E r ],  I_E = R I R^T
(it moves the orbit by about 1e-13 of the point-mass force and is kept so
that the reference states the same model).

SciPy's DOP853 at rtol 1e-13 with absolute tolerances scaled per component
(positions 1e-6 m, velocities 1e-9 m/s, quaternion 1e-15, rates 1e-18 rad/s);
the quaternion is normalized where R(q) is formed. Two runs (rtol 1e-13 and
3e-14 with atol scaled alike) estimate the reference's own error: their
largest attitude difference is written as `self_difference_rad`.

Output (relative to the repository root): tests/data/satellite_attitude_reference.json
with the parameters, the initial state and the state at nine times over two
orbits. Run with /work/venv-tools/bin/python scripts/satellite_attitude_reference.py.
"""

import json
import math
import os

import numpy as np
from scipy.integrate import solve_ivp

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "tests", "data", "satellite_attitude_reference.json")

MU = 3.986004418e14
MASS = 830.0
INERTIA = np.array([[410.0, 12.5, -31.0], [12.5, 655.0, 18.0], [-31.0, 18.0, 905.0]])
RADIUS = 6.9e6

r_hat = np.array([0.6, -0.3, 0.742])
r_hat /= np.linalg.norm(r_hat)
along = np.cross(np.array([0.2, 0.9, 0.1]), r_hat)
along /= np.linalg.norm(along)
R0 = r_hat * RADIUS
V0 = along * math.sqrt(MU / RADIUS)
Q0 = np.array([0.8, 0.2, -0.4, 0.3])
Q0 /= np.linalg.norm(Q0)
W0 = np.array([2.0e-4, -1.1e-3, 6.0e-4])
PERIOD = 2.0 * math.pi * math.sqrt(RADIUS**3 / MU)
T_END = 2.0 * PERIOD
TIMES = [k * T_END / 8.0 for k in range(9)]

I_INV = np.linalg.inv(INERTIA)
TRACE = np.trace(INERTIA)


def rotation(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def rhs(_t, y):
    r, v, q, w = y[0:3], y[3:6], y[6:10], y[10:13]
    rot = rotation(q)
    rn = np.linalg.norm(r)
    r_b = rot.T @ r
    rh_b = r_b / rn
    i_rh = INERTIA @ rh_b
    f2_b = -1.5 * MU / rn**4 * ((TRACE - 5.0 * rh_b @ i_rh) * rh_b + 2.0 * i_rh)
    acc = -MU * r / rn**3 + rot @ f2_b / MASS
    torque = 3.0 * MU / rn**5 * np.cross(r_b, INERTIA @ r_b)
    dw = I_INV @ (torque - np.cross(w, INERTIA @ w))
    qw, qx, qy, qz = q
    wx, wy, wz = w
    dq = 0.5 * np.array(
        [
            -qx * wx - qy * wy - qz * wz,
            qw * wx + qy * wz - qz * wy,
            qw * wy - qx * wz + qz * wx,
            qw * wz + qx * wy - qy * wx,
        ]
    )
    return np.concatenate([v, acc, dq, dw])


def run(rtol):
    scale = rtol / 1e-13
    atol = np.array([1e-6] * 3 + [1e-9] * 3 + [1e-15] * 4 + [1e-18] * 3) * scale
    y0 = np.concatenate([R0, V0, Q0, W0])
    sol = solve_ivp(rhs, (0.0, T_END), y0, method="DOP853", rtol=rtol, atol=atol, t_eval=TIMES)
    assert sol.success, sol.message
    return sol.y.T


def angle(qa, qb):
    qa = qa / np.linalg.norm(qa)
    qb = qb / np.linalg.norm(qb)
    d = min(1.0, abs(float(qa @ qb)))
    # 2 asin(|vector part of qa^-1 qb|), accurate for small angles.
    w1, v1 = qa[0], qa[1:]
    w2, v2 = qb[0], qb[1:]
    vec = w1 * v2 - w2 * v1 - np.cross(v1, v2)
    return 2.0 * math.asin(min(1.0, np.linalg.norm(vec))) if d > 0.5 else 2.0 * math.acos(d)


def main():
    ref = run(1e-13)
    tight = run(3e-14)
    self_diff = max(angle(a[6:10], b[6:10]) for a, b in zip(ref, tight))
    samples = [
        {
            "t": t,
            "r": list(map(float, y[0:3])),
            "v": list(map(float, y[3:6])),
            "q": list(map(float, y[6:10] / np.linalg.norm(y[6:10]))),
            "w": list(map(float, y[10:13])),
        }
        for t, y in zip(TIMES, ref)
    ]
    out = {
        "source": "scripts/satellite_attitude_reference.py (SciPy DOP853, Newton-Euler about the mass centre)",
        "mu": MU,
        "mass": MASS,
        "inertia": INERTIA.tolist(),
        "period": PERIOD,
        "r0": R0.tolist(),
        "v0": V0.tolist(),
        "q0": Q0.tolist(),
        "w0": W0.tolist(),
        "rtol": 1e-13,
        "self_difference_rad": self_diff,
        "samples": samples,
    }
    with open(OUT, "w") as f:
        json.dump(out, f, indent=1)
    print(f"wrote {OUT}; reference rtol 1e-13 vs 3e-14: {self_diff:.2e} rad")


if __name__ == "__main__":
    main()
