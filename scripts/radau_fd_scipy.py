"""SciPy's `Radau` with its own finite-difference Jacobian (`num_jac`) on four
stiff problems at rtol 1e-4 to 1e-10: the work (steps, evaluations,
Jacobians, LU decompositions) and the error at t_end against a tight
reference, that tests/ode_radau5_fd.rs compares kane's `Radau5` with
(issue 20, point 11: within 1.2x SciPy's Jacobians, LUs and evaluations,
errors no worse).

SciPy's nfev excludes the Jacobian's evaluations (it calls
`fun_vectorized`, which is not counted), as kane's `Stats::rhs_evaluations`
does. The reference is SciPy's `Radau` with the analytic Jacobian at
rtol 1e-13 and an atol 1e-3 times the problem's. The error is
max_i |y_i - ref_i| / (atol_i + rtol |ref_i|) at t_end (the tested
tolerances), so < 1 means "within the tolerance asked for".

Problems (Hairer & Wanner, Solving ODEs II, §IV.1 and §IV.10):
- Robertson's kinetics on [0, 1e11], y0 = (1, 0, 0), atol 1e-10;
- Van der Pol, mu = 1000, as tests/ode_radau5.rs: y0' = y1,
  y1' = mu ((1 - y0^2) y1 - y0), y0 = (2, 0), on [0, 2], atol = rtol;
- HIRES (8 components) on [0, 321.8122], atol = 1e-4 rtol;
- the Oregonator (OREGO) on [0, 360], y0 = (1, 2, 3), atol = 1e-4 rtol.

Run: OPENBLAS_NUM_THREADS=1 /work/venv-tools/bin/python scripts/radau_fd_scipy.py
(writes tests/data/radau_fd_scipy.json; a few minutes).
"""
import json
import pathlib

import numpy as np
import scipy
from scipy.integrate import solve_ivp

MU = 1000.0


def rober(t, y):
    return [-0.04 * y[0] + 1e4 * y[1] * y[2],
            0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] ** 2,
            3e7 * y[1] ** 2]


def rober_jac(t, y):
    return [[-0.04, 1e4 * y[2], 1e4 * y[1]],
            [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
            [0.0, 6e7 * y[1], 0.0]]


def vdp(t, y):
    return [y[1], MU * ((1.0 - y[0] ** 2) * y[1] - y[0])]


def vdp_jac(t, y):
    return [[0.0, 1.0], [MU * (-2.0 * y[0] * y[1] - 1.0), MU * (1.0 - y[0] ** 2)]]


def hires(t, y):
    y1, y2, y3, y4, y5, y6, y7, y8 = y
    return [-1.71 * y1 + 0.43 * y2 + 8.32 * y3 + 0.0007,
            1.71 * y1 - 8.75 * y2,
            -10.03 * y3 + 0.43 * y4 + 0.035 * y5,
            8.32 * y2 + 1.71 * y3 - 1.12 * y4,
            -1.745 * y5 + 0.43 * y6 + 0.43 * y7,
            -280.0 * y6 * y8 + 0.69 * y4 + 1.71 * y5 - 0.43 * y6 + 0.69 * y7,
            280.0 * y6 * y8 - 1.81 * y7,
            -280.0 * y6 * y8 + 1.81 * y7]


def hires_jac(t, y):
    j = np.zeros((8, 8))
    j[0, 0], j[0, 1], j[0, 2] = -1.71, 0.43, 8.32
    j[1, 0], j[1, 1] = 1.71, -8.75
    j[2, 2], j[2, 3], j[2, 4] = -10.03, 0.43, 0.035
    j[3, 1], j[3, 2], j[3, 3] = 8.32, 1.71, -1.12
    j[4, 4], j[4, 5], j[4, 6] = -1.745, 0.43, 0.43
    j[5, 3], j[5, 4], j[5, 5], j[5, 6], j[5, 7] = 0.69, 1.71, -0.43 - 280.0 * y[7], 0.69, -280.0 * y[5]
    j[6, 5], j[6, 6], j[6, 7] = 280.0 * y[7], -1.81, 280.0 * y[5]
    j[7, 5], j[7, 6], j[7, 7] = -280.0 * y[7], 1.81, -280.0 * y[5]
    return j


def orego(t, y):
    y1, y2, y3 = y
    return [77.27 * (y2 + y1 * (1.0 - 8.375e-6 * y1 - y2)),
            (y3 - (1.0 + y1) * y2) / 77.27,
            0.161 * (y1 - y3)]


def orego_jac(t, y):
    y1, y2, y3 = y
    return [[77.27 * (1.0 - 2.0 * 8.375e-6 * y1 - y2), 77.27 * (1.0 - y1), 0.0],
            [-y2 / 77.27, -(1.0 + y1) / 77.27, 1.0 / 77.27],
            [0.161, 0.0, -0.161]]


PROBLEMS = {
    "robertson": (rober, rober_jac, [1.0, 0.0, 0.0], 1e11, lambda rtol: 1e-10),
    "van_der_pol": (vdp, vdp_jac, [2.0, 0.0], 2.0, lambda rtol: rtol),
    "hires": (hires, hires_jac, [1.0, 0, 0, 0, 0, 0, 0, 0.0057], 321.8122, lambda rtol: 1e-4 * rtol),
    "oregonator": (orego, orego_jac, [1.0, 2.0, 3.0], 360.0, lambda rtol: 1e-4 * rtol),
}
RTOLS = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]


def main():
    out = {"scipy_version": scipy.__version__, "rtol": RTOLS}
    for name, (fun, jac, y0, t_end, atol_of) in PROBLEMS.items():
        ref = solve_ivp(fun, (0.0, t_end), y0, method="Radau", jac=jac,
                        rtol=1e-13, atol=1e-3 * atol_of(1e-10))
        assert ref.success, ref.message
        y_ref = ref.y[:, -1]
        runs = []
        for rtol in RTOLS:
            atol = atol_of(rtol)
            s = solve_ivp(fun, (0.0, t_end), y0, method="Radau", rtol=rtol, atol=atol)
            assert s.success, s.message
            err = np.max(np.abs(s.y[:, -1] - y_ref) / (atol + rtol * np.abs(y_ref)))
            runs.append({"rtol": rtol, "atol": atol, "steps": int(len(s.t) - 1),
                         "nfev": int(s.nfev), "njev": int(s.njev), "nlu": int(s.nlu),
                         "error": float(err)})
            print(name, runs[-1], flush=True)
        out[name] = {"y0": y0, "t_end": t_end, "y_ref": y_ref.tolist(),
                     "reference_steps": int(len(ref.t) - 1), "runs": runs}
    path = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "radau_fd_scipy.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
