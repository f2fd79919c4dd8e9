"""SciPy's own round-off spread of the errors in tests/data/radau_fd_scipy.json:
the same SciPy `Radau` runs (num_jac Jacobian) with the first step SciPy
would choose multiplied by (1 + k 1e-13), k = 0..4, and the error at t_end
in the measure of scripts/radau_fd_scipy.py. A chaotic or stiff problem
amplifies such a change to the size of the error differences between two
implementations of the same method (issue 20, point 11); tests/ode_radau5_fd.rs
quotes the figures.

Run: OPENBLAS_NUM_THREADS=1 /work/venv-tools/bin/python scripts/radau_fd_spread_scipy.py NAME RTOL
(NAME one of robertson, van_der_pol, hires, oregonator; prints one line per k).
"""
import json
import pathlib
import sys

import numpy as np
from scipy.integrate import solve_ivp
from scipy.integrate._ivp.common import select_initial_step

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from radau_fd_scipy import PROBLEMS  # noqa: E402


def main():
    name, rtol = sys.argv[1], float(sys.argv[2])
    data = json.loads((pathlib.Path(__file__).resolve().parent.parent
                       / "tests" / "data" / "radau_fd_scipy.json").read_text())
    fun, _jac, y0, t_end, atol_of = PROBLEMS[name]
    atol = atol_of(rtol)
    y_ref = np.array(data[name]["y_ref"])
    y0 = np.array(y0)
    h0 = select_initial_step(fun, 0.0, y0, t_end, np.inf, np.array(fun(0.0, y0)), 1, 3, rtol, atol)
    for k in range(5):
        s = solve_ivp(fun, (0.0, t_end), y0, method="Radau", rtol=rtol, atol=atol,
                      first_step=h0 * (1 + k * 1e-13))
        err = np.max(np.abs(s.y[:, -1] - y_ref) / (atol + rtol * np.abs(y_ref)))
        print(name, rtol, k, len(s.t) - 1, s.nfev, s.njev, s.nlu, "%.3e" % err, flush=True)


if __name__ == "__main__":
    main()
