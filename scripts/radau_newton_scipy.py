"""Work counts of SciPy's `Radau` with analytic Jacobians, for comparing the
Newton iteration of kane's Radau5 (the same method, controller and Newton
stopping rule) with SciPy's.

Writes tests/data/radau_newton_scipy.json with, for each problem and rtol:
accepted steps, right-hand-side evaluations (nfev), Jacobians (njev), LU
decompositions (nlu). With an analytic Jacobian nfev is one evaluation at
t0, those of the initial-step heuristic, three (one per stage) per Newton
iteration, one per accepted step (f at the new point) and one per error
estimate that is refined (the first step and after a rejection): so nfev
follows the Newton iterations, the part a wrong Newton norm changes.

Problems (atol = rtol unless stated):
- Van der Pol, mu = 1000, Hairer & Wanner's scaled form
  y0' = y1, y1' = mu ((1 - y0^2) y1 - y0), y(0) = (2, 0), t in [0, 20];
- Robertson's kinetics, y(0) = (1, 0, 0), t in [0, 1e5], atol = 1e-6 rtol
  on y1, y3 and 1e-10 rtol on y2 (the species that lives near 1e-5).

Run: OPENBLAS_NUM_THREADS=1 /work/venv-tools/bin/python scripts/radau_newton_scipy.py
(a few seconds).
"""
import json
import pathlib

import scipy
from scipy.integrate import solve_ivp

MU = 1000.0


def vdp(t, y):
    return [y[1], MU * ((1.0 - y[0] ** 2) * y[1] - y[0])]


def vdp_jac(t, y):
    return [[0.0, 1.0], [MU * (-2.0 * y[0] * y[1] - 1.0), MU * (1.0 - y[0] ** 2)]]


def rober(t, y):
    y1, y2, y3 = y
    return [
        -0.04 * y1 + 1e4 * y2 * y3,
        0.04 * y1 - 1e4 * y2 * y3 - 3e7 * y2 * y2,
        3e7 * y2 * y2,
    ]


def rober_jac(t, y):
    y1, y2, y3 = y
    return [
        [-0.04, 1e4 * y3, 1e4 * y2],
        [0.04, -1e4 * y3 - 6e7 * y2, -1e4 * y2],
        [0.0, 6e7 * y2, 0.0],
    ]


def counts(sol):
    assert sol.success, sol.message
    return {
        "steps": int(len(sol.t) - 1),
        "nfev": int(sol.nfev),
        "njev": int(sol.njev),
        "nlu": int(sol.nlu),
        "y_end": [float(v) for v in sol.y[:, -1]],
    }


def main():
    rtols = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]
    out = {"scipy_version": scipy.__version__, "van_der_pol": {}, "robertson": {}}
    for rtol in rtols:
        sol = solve_ivp(vdp, (0.0, 20.0), [2.0, 0.0], method="Radau", jac=vdp_jac,
                        rtol=rtol, atol=rtol)
        out["van_der_pol"][repr(rtol)] = counts(sol)
        atol = [1e-6 * rtol, 1e-10 * rtol, 1e-6 * rtol]
        sol = solve_ivp(rober, (0.0, 1e5), [1.0, 0.0, 0.0], method="Radau", jac=rober_jac,
                        rtol=rtol, atol=atol)
        out["robertson"][repr(rtol)] = counts(sol)
    out["van_der_pol_problem"] = {"mu": MU, "y0": [2.0, 0.0], "t_end": 20.0, "atol": "rtol"}
    out["robertson_problem"] = {"y0": [1.0, 0.0, 0.0], "t_end": 1e5,
                                "atol": "[1e-6, 1e-10, 1e-6] x rtol"}
    path = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "radau_newton_scipy.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print("wrote", path)
    for p in ("van_der_pol", "robertson"):
        for k, v in out[p].items():
            print(p, k, {x: v[x] for x in ("steps", "nfev", "njev", "nlu")})


if __name__ == "__main__":
    main()
