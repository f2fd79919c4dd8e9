#!/usr/bin/env python3
"""Reference final state of the stiff chain of the work-precision comparison
(examples/work_precision, problem `stiff_chain`; issue 23: Radau5 with exact
Jacobians on a stiff multibody problem).

Writes tests/data/stiff_chain_reference.json. Nothing here comes from the
crate under test: the chain is built in Pinocchio (`pin`) and integrated by
SciPy.

The chain: N = 8 rods of 1 kg, each a homogeneous box of 0.5 x 0.05 x 0.05 m
hanging from its joint at one end (mass centre 0.25 m along x, inertia
m/12 diag(y^2+z^2, x^2+z^2, x^2+y^2) about it), joint k a revolute about z
at x = 0.5 m of rod k-1 (rod 0's at the origin). Gravity (0, -9.81, 0).
Joint 0 is a free hinge (the chain swings as a pendulum); joints 1..N-1
carry springs of 1e5 N m/rad and dampers of 1e3 N m s/rad (relaxed at 0),
tau_k = -k q_k - c qdot_k: overdamped flex modes decaying at up to about
1e4 /s beside the slow swing, a stiff problem.
Initial state: q = (0.5, 0.1, -0.1, 0.1, -0.1, 0.1, -0.1, 0.1) rad, at rest;
t in [0, 5] s.

Reference: SciPy's Radau at rtol = atol = 1e-12 with the exact Jacobian from
Pinocchio's computeABADerivatives (plus the springs' -Minv K and -Minv C).
Cross-checks, both written to the file: the same at 1e-11, and SciPy's
DOP853 (explicit, no Jacobian) at rtol = atol = 1e-13.

Run: OPENBLAS_NUM_THREADS=1 python3 scripts/stiff_chain_reference.py
(needs numpy, scipy and pin; about a minute of CPU time).
"""
import json
import os
import sys
import time

import numpy as np
import pinocchio as pin
import scipy
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(os.path.dirname(HERE), "tests", "data", "stiff_chain_reference.json")

N = 8
MASS, DIMS, LINK = 1.0, (0.5, 0.05, 0.05), 0.5
STIFFNESS, DAMPING = 1e5, 1e3
GRAVITY = (0.0, -9.81, 0.0)
Q0 = [0.5] + [0.1 * (-1) ** (k + 1) for k in range(1, N)]
T_END = 5.0


def chain():
    model = pin.Model()
    x, y, z = DIMS
    i_c = MASS / 12.0 * np.diag([y * y + z * z, x * x + z * z, x * x + y * y])
    parent = 0
    for k in range(N):
        placement = pin.SE3(np.eye(3), np.array([LINK if k > 0 else 0.0, 0.0, 0.0]))
        jid = model.addJoint(parent, pin.JointModelRZ(), placement, f"j{k}")
        model.appendBodyToJoint(jid, pin.Inertia(MASS, np.array([0.25, 0.0, 0.0]), i_c), pin.SE3.Identity())
        parent = jid
    model.gravity.linear = np.array(GRAVITY)
    return model


MODEL = chain()
DATA = MODEL.createData()
K = np.diag([0.0] + [STIFFNESS] * (N - 1))
C = np.diag([0.0] + [DAMPING] * (N - 1))


def f(t, y):
    q, v = y[:N], y[N:]
    tau = -K @ q - C @ v
    return np.concatenate([v, pin.aba(MODEL, DATA, q, v, tau)])


def jac(t, y):
    q, v = y[:N], y[N:]
    tau = -K @ q - C @ v
    pin.computeABADerivatives(MODEL, DATA, q, v, tau)
    minv = np.triu(DATA.Minv) + np.triu(DATA.Minv, 1).T
    j = np.zeros((2 * N, 2 * N))
    j[:N, N:] = np.eye(N)
    j[N:, :N] = DATA.ddq_dq - minv @ K
    j[N:, N:] = DATA.ddq_dv - minv @ C
    return j


def run(method, tol, **kw):
    t0 = time.process_time()
    sol = solve_ivp(f, (0.0, T_END), np.array(Q0 + [0.0] * N), method=method,
                    rtol=tol, atol=tol, **kw)
    assert sol.success, sol.message
    print(f"{method} {tol:g}: nfev {sol.nfev}, njev {sol.njev}, {time.process_time() - t0:.1f} s",
          flush=True)
    return sol.y[:, -1], int(sol.nfev)


def main():
    # The analytic Jacobian against central differences (a wrong sign or a
    # missing spring term is of order 1; differences are good to ~1e-7).
    rng = np.random.default_rng(1)
    y = rng.uniform(-1, 1, 2 * N)
    j = jac(0.0, y)
    h = 1e-6
    fd = np.column_stack([(f(0, y + h * e) - f(0, y - h * e)) / (2 * h) for e in np.eye(2 * N)])
    jac_check = float(np.max(np.abs(j - fd)) / np.max(np.abs(j)))
    print("Jacobian vs central differences:", jac_check)
    assert jac_check < 1e-6
    ref, nfev = run("Radau", 1e-12, jac=jac)
    y11, _ = run("Radau", 1e-11, jac=jac)
    y_dop, nfev_dop = run("DOP853", 1e-13)
    mixed = lambda a, b: float(np.max(np.abs(a - b) / (1.0 + np.abs(b))))
    out = {
        "description": __doc__.split("\n\n")[1],
        "links": N, "mass": MASS, "dims": list(DIMS), "link_length": LINK,
        "stiffness": STIFFNESS, "damping": DAMPING, "gravity": list(GRAVITY),
        "y0": Q0 + [0.0] * N, "t_end": T_END,
        "y_final": [float(x) for x in ref],
        "nfev": nfev,
        "checks": {
            "jacobian_vs_central_differences": jac_check,
            "radau_1e-11_mixed_error": mixed(y11, ref),
            "dop853_1e-13_mixed_error": mixed(y_dop, ref),
            "dop853_1e-13_nfev": nfev_dop,
        },
        "versions": {"python": sys.version.split()[0], "numpy": np.__version__,
                     "scipy": scipy.__version__, "pinocchio": pin.__version__},
    }
    print(json.dumps(out["checks"]))
    with open(OUT, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main()
