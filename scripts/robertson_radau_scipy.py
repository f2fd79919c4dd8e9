"""SciPy's Radau with its own finite-difference Jacobian (num_jac) on
Robertson's kinetics over [0, 1e11], atol 1e-10, rtol 1e-4 to 1e-10: the
counts that `cargo run --release -p kane-ode --example robertson_fd_jacobian`
is compared with (issue 20, point 11). SciPy's nfev excludes the Jacobian's
evaluations, as kane's `Stats::rhs_evaluations` does.

    OPENBLAS_NUM_THREADS=1 python3 scripts/robertson_radau_scipy.py
"""
import scipy
from scipy.integrate import solve_ivp


def robertson(t, y):
    return [
        -0.04 * y[0] + 1e4 * y[1] * y[2],
        0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] ** 2,
        3e7 * y[1] ** 2,
    ]


print(f"SciPy {scipy.__version__}")
print("rtol   steps  rhs  jacobians  LUs  y2(1e11)")
for k in range(4, 11):
    s = solve_ivp(robertson, (0, 1e11), [1, 0, 0], method="Radau", rtol=10.0**-k, atol=1e-10)
    print(f"1e-{k:<3} {len(s.t) - 1:5} {s.nfev:5} {s.njev:9} {s.nlu:4}  {s.y[1, -1]:.6e}")
