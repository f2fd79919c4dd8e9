"""SciPy's `Radau` (num_jac Jacobian) over an ensemble of first steps: for
each problem and rtol of tests/data/radau_fd_scipy.json, the first step
SciPy chooses, h0, multiplied by (1 + k 1e-13), k = 0..K-1, and the error at
t_end of each run in the measure of scripts/radau_fd_scipy.py.

A change of 1e-13 in h0 is round-off: on a problem whose step sequence
amplifies round-off (Robertson, the Oregonator) it moves the error at t_end
as much as two implementations of the same method differ, so the ensemble,
not one run, is the yardstick for "errors no worse than SciPy's" (issue 20,
point 11). tests/ode_radau5_fd.rs runs kane's Radau5 over the same first
steps and compares the two ensembles.

Two errors closer than the reference's own uncertainty cannot be ranked.
Each run records it as `resolution`: the error measure of the difference
between the committed reference (SciPy's `Radau`, analytic Jacobian, rtol
1e-13) and a second one at rtol 3e-14 (atol 10 times smaller).

Run: OPENBLAS_NUM_THREADS=1 /work/venv-tools/bin/python scripts/radau_fd_ensemble_scipy.py
(writes tests/data/radau_fd_ensemble_scipy.json; a few minutes).
"""
import json
import pathlib
import sys

import numpy as np
import scipy
from scipy.integrate import solve_ivp
from scipy.integrate._ivp.common import select_initial_step

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from radau_fd_scipy import PROBLEMS, RTOLS  # noqa: E402

K = 32


def main():
    root = pathlib.Path(__file__).resolve().parent.parent
    data = json.loads((root / "tests" / "data" / "radau_fd_scipy.json").read_text())
    out = {"scipy_version": scipy.__version__, "perturbation": 1e-13, "k": K}
    for name, (fun, jac, y0, t_end, atol_of) in PROBLEMS.items():
        y_ref = np.array(data[name]["y_ref"])
        alt = solve_ivp(fun, (0.0, t_end), y0, method="Radau", jac=jac,
                        rtol=3e-14, atol=1e-4 * atol_of(1e-10))
        assert alt.success, alt.message
        y_alt = alt.y[:, -1]
        y0 = np.array(y0, dtype=float)
        runs = []
        for rtol in RTOLS:
            atol = atol_of(rtol)
            f0 = np.array(fun(0.0, y0))
            h0 = select_initial_step(fun, 0.0, y0, t_end, np.inf, f0, 1, 3, rtol, atol)
            errors, nfev = [], []
            for k in range(K):
                s = solve_ivp(fun, (0.0, t_end), y0, method="Radau", rtol=rtol,
                              atol=atol, first_step=h0 * (1 + k * 1e-13))
                assert s.success, s.message
                err = np.max(np.abs(s.y[:, -1] - y_ref) / (atol + rtol * np.abs(y_ref)))
                errors.append(float(err))
                nfev.append(int(s.nfev))
            resolution = np.max(np.abs(y_alt - y_ref) / (atol + rtol * np.abs(y_ref)))
            runs.append({"rtol": rtol, "atol": atol, "h0": float(h0),
                         "resolution": float(resolution),
                         "errors": errors, "nfev": nfev})
            print(name, rtol, "median %.3e" % np.median(errors),
                  "range %.3e..%.3e" % (min(errors), max(errors)), flush=True)
        out[name] = {"runs": runs}
    (root / "tests" / "data" / "radau_fd_ensemble_scipy.json").write_text(
        json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
