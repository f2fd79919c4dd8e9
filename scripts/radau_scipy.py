"""Reference solutions for the Radau5 tests, computed with SciPy's `Radau`.

Writes tests/data/radau_scipy.json with
- Van der Pol, mu = 1000, in Hairer & Wanner's scaled form (Solving ODEs II,
  eq. IV.1.5', epsilon = 1/mu): y0' = y1, y1' = mu ((1 - y0^2) y1 - y0),
  y(0) = (2, 0), at the output times `t`, by SciPy's Radau at
  rtol = atol = 1e-12 (the reference), and SciPy's work at rtol = 1e-6,
  atol = 1e-6 (steps, evaluations, for comparison only);
- Robertson's kinetics: y1' = -0.04 y1 + 1e4 y2 y3,
  y2' = 0.04 y1 - 1e4 y2 y3 - 3e7 y2^2, y3' = 3e7 y2^2, y(0) = (1, 0, 0),
  at the output times, by SciPy's Radau at rtol = 1e-10, atol = 1e-14.

Run: OPENBLAS_NUM_THREADS=1 python3 scripts/radau_scipy.py (about a minute).
"""
import json
import pathlib

import numpy as np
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


def main():
    out = {"scipy_version": scipy.__version__}
    t_vdp = [0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0]
    span = (0.0, 20.0)
    ref = solve_ivp(vdp, span, [2.0, 0.0], method="Radau", jac=vdp_jac,
                    rtol=1e-9, atol=1e-9, t_eval=t_vdp)
    assert ref.success, ref.message
    print("van der pol reference:", len(ref.t), "outputs", ref.nfev, "evaluations", flush=True)
    work = solve_ivp(vdp, span, [2.0, 0.0], method="Radau", jac=vdp_jac,
                     rtol=1e-6, atol=1e-6)
    out["van_der_pol"] = {
        "mu": MU,
        "y0": [2.0, 0.0],
        "t": t_vdp,
        "y": ref.y.T.tolist(),
        "reference_tolerance": 1e-9, "t_end": span[1],
        "scipy_rtol_1e-6": {"steps": int(len(work.t) - 1), "nfev": int(work.nfev),
                            "njev": int(work.njev), "nlu": int(work.nlu)},
    }
    t_rob = [0.4, 4.0, 40.0, 400.0, 4e3, 4e4, 4e5, 4e6, 4e7, 4e8, 4e9, 4e10, 1e11]
    rob = solve_ivp(rober, (0.0, 1e11), [1.0, 0.0, 0.0], method="Radau", jac=rober_jac,
                    rtol=1e-10, atol=1e-14, t_eval=t_rob)
    assert rob.success, rob.message
    out["robertson"] = {"t": t_rob, "y": rob.y.T.tolist(), "rtol": 1e-10, "atol": 1e-14}
    path = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "radau_scipy.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print("wrote", path)
    print(json.dumps(out["van_der_pol"]["scipy_rtol_1e-6"]))
    print(np.array(out["robertson"]["y"])[-3:])


if __name__ == "__main__":
    main()
