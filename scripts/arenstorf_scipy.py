#!/usr/bin/env python3
"""Compare kane's Rk45 with SciPy's solve_ivp(method="RK45") on the Arenstorf
orbit (Hairer, Norsett & Wanner, Solving ODEs I, II.0) over one period at
rtol = atol = 1e-8: number of right-hand side evaluations and the distance of
the final state from y0 (the orbit is periodic, so y(T) = y0 exactly).

Usage (from the repository root):
    pip install scipy
    python3 scripts/arenstorf_scipy.py            # SciPy, then kane via cargo
    python3 scripts/arenstorf_scipy.py --no-kane  # SciPy only

kane's numbers come from the integration test `arenstorf_comparison_at_1e8`
(tests/ode_reference.rs), run with --nocapture.
"""

import re
import subprocess
import sys

import numpy as np
from scipy.integrate import solve_ivp

MU = 0.012277471
T = 17.0652165601579625588917206249
Y0 = np.array([0.994, 0.0, 0.0, -2.00158510637908252240537862224])
TOL = 1e-8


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


def scipy_run():
    sol = solve_ivp(arenstorf, (0.0, T), Y0, method="RK45", rtol=TOL, atol=TOL)
    assert sol.success, sol.message
    yT = sol.y[:, -1]
    return {
        "nfev": sol.nfev,
        "steps": len(sol.t) - 1,
        "err": float(np.linalg.norm(yT - Y0)),
        "pos_err": float(np.linalg.norm(yT[:2] - Y0[:2])),
    }


def kane_run():
    out = subprocess.run(
        [
            "cargo", "test", "--release", "--test", "ode_reference",
            "arenstorf_comparison_at_1e8", "--", "--nocapture",
        ],
        capture_output=True, text=True, check=True,
    ).stdout
    m = re.search(
        r"KANE nfev=(\d+) naccepted=(\d+) nrejected=(\d+) err=(\S+) pos_err=(\S+)", out
    )
    if m is None:
        sys.exit("could not find the KANE line in the test output:\n" + out)
    return {
        "nfev": int(m.group(1)),
        "steps": int(m.group(2)),
        "rejected": int(m.group(3)),
        "err": float(m.group(4)),
        "pos_err": float(m.group(5)),
    }


def main():
    s = scipy_run()
    print(f"Arenstorf orbit, one period, rtol = atol = {TOL:g}")
    print(f"{'':8} {'nfev':>6} {'accepted':>9} {'|y(T)-y0|':>12} {'|q(T)-q0|':>12}")
    print(f"{'SciPy':8} {s['nfev']:>6} {s['steps']:>9} {s['err']:>12.3e} {s['pos_err']:>12.3e}")
    if "--no-kane" not in sys.argv:
        k = kane_run()
        print(f"{'kane':8} {k['nfev']:>6} {k['steps']:>9} {k['err']:>12.3e} {k['pos_err']:>12.3e}")


if __name__ == "__main__":
    main()
