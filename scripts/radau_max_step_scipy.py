"""SciPy's `Radau` (num_jac Jacobian) on Van der Pol (mu = 1000, as
scripts/radau_fd_scipy.py) with a step bound `max_step`, for
tests/ode_radau5_fd.rs: a step the bound moves has no predictive memory in
SciPy (h_abs_old = error_norm_old = None), and kane's Radau5 follows that
rule; the counts show whether the step sequences agree.

Run: OPENBLAS_NUM_THREADS=1 /work/venv-tools/bin/python scripts/radau_max_step_scipy.py
(writes tests/data/radau_max_step_scipy.json; seconds).
"""
import json
import pathlib
import sys

import scipy
from scipy.integrate import solve_ivp

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from radau_fd_scipy import PROBLEMS  # noqa: E402


def main():
    fun, _jac, y0, t_end, _atol_of = PROBLEMS["van_der_pol"]
    runs = []
    for rtol, max_step in [(1e-4, 0.02), (1e-6, 0.01), (1e-8, 0.005)]:
        s = solve_ivp(fun, (0.0, t_end), y0, method="Radau", rtol=rtol, atol=rtol,
                      max_step=max_step)
        assert s.success, s.message
        runs.append({"rtol": rtol, "atol": rtol, "max_step": max_step,
                     "steps": int(len(s.t) - 1), "nfev": int(s.nfev),
                     "njev": int(s.njev), "nlu": int(s.nlu)})
        print(runs[-1], flush=True)
    out = {"scipy_version": scipy.__version__, "problem": "van_der_pol", "y0": y0,
           "t_end": t_end, "runs": runs}
    path = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "radau_max_step_scipy.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
