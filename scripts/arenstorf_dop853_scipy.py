#!/usr/bin/env python3
"""Reference data for kane's Dop853: SciPy's solve_ivp(method="DOP853") on
the Arenstorf orbit (Hairer, Norsett & Wanner, Solving ODEs I, II.0) over
one period, at several tolerances rtol = atol = tol.

SciPy's DOP853 implements the same method as Hairer's dop853.f (same
coefficients, the combined 5th/3rd-order error estimator, the 7th-order
dense output) with an I controller (safety 0.9, factors in [0.2, 10]), the
initial step of Hairer's hinit, and the last step clipped at t_bound. kane's
`Dop853Options::scipy` uses the same settings, so the step counts must
agree.

Writes tests/data/arenstorf_dop853_scipy.json with, per tolerance: the
accepted steps, the right-hand side evaluations (without dense output), the
final state, and the dense output (dense_output=True) at a few times.

Usage (from the repository root):
    pip install scipy
    python3 scripts/arenstorf_dop853_scipy.py
"""

import json

import numpy as np
import scipy
from scipy.integrate import solve_ivp

MU = 0.012277471
T = 17.0652165601579625588917206249
Y0 = [0.994, 0.0, 0.0, -2.00158510637908252240537862224]
TOLS = [1e-6, 1e-8, 1e-10, 1e-12]
DENSE_TIMES = [0.5, 3.0, 7.25, 11.0, 16.9]


def arenstorf(_t, y):
    mu1 = 1.0 - MU
    d1 = ((y[0] + MU) ** 2 + y[1] ** 2) ** 1.5
    d2 = ((y[0] - mu1) ** 2 + y[1] ** 2) ** 1.5
    return [
        y[2],
        y[3],
        y[0] + 2.0 * y[3] - mu1 * (y[0] + MU) / d1 - MU * (y[0] - mu1) / d2,
        y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - MU * y[1] / d2,
    ]


def main():
    runs = []
    for tol in TOLS:
        sol = solve_ivp(arenstorf, (0.0, T), Y0, method="DOP853", rtol=tol, atol=tol)
        assert sol.success, sol.message
        dense = solve_ivp(arenstorf, (0.0, T), Y0, method="DOP853", rtol=tol,
                          atol=tol, dense_output=True)
        assert len(dense.t) == len(sol.t)
        runs.append({
            "tol": tol,
            "accepted_steps": len(sol.t) - 1,
            "nfev": int(sol.nfev),
            "y_final": [float(v) for v in sol.y[:, -1]],
            "dense_t": DENSE_TIMES,
            "dense_y": [[float(v) for v in dense.sol(t)] for t in DENSE_TIMES],
        })
        print(f"tol {tol:g}: {runs[-1]['accepted_steps']} steps, {sol.nfev} evaluations, "
              f"|y(T) - y0| = {np.linalg.norm(sol.y[:, -1] - np.array(Y0)):.3e}")
    out = {"source": f"scipy {scipy.__version__} solve_ivp DOP853", "runs": runs}
    with open("tests/data/arenstorf_dop853_scipy.json", "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
