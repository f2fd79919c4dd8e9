#!/usr/bin/env python3
"""Independent reference data for the three-body space robot (SPACE_ROBOT.md).

Written from /work/shared/SPACE_ROBOT.md alone, without looking at the crate.

Model: satellite B (free floating, quaternion attitude) with two arms whose
revolute joint angles are prescribed functions of time:
    ty(t) = ty0 sin(Wy t),        ty0 = 20 pi/180,  Wy = 1.5
    tz(t) = tz0 (1 - cos(Wz t)),  tz0 = -10 pi/180, Wz = 0.8
M = 5 kg, L = 1 m, no external forces.

State y = [x, y, z, qw, qx, qy, qz, u1..u6]; u1..u3 = velocity of B's centre of
mass (inertial components), u4..u6 = angular velocity of B (B components),
q maps B components to inertial components, dq/dt = 0.5 q (x) (0, u4, u5, u6).

Three formulations of du/dt, which must agree:

  (A) PRIMARY -- Newton-Euler momentum balance, hand derived.  Because the arms
      are prescribed, the six equations are exactly
          sum_k m_k a_k = 0
          sum_k [ (r_k - r_B) x m_k a_k + I_k alpha_k + w_k x I_k w_k ] = 0
      (no external force; the moment balance holds about any point when the
      absolute accelerations a_k are used).  a_k and alpha_k are written
      with the transport theorem in B, linear in (dv_B/dt, dw_B/dt):
          a_k     = a_B + R (dw x rho_k + w x (w x rho_k) + 2 w x rho_k' + rho_k'')
          alpha_k = dw + s_k'' + w x s_k'     (s = ty' b2 or tz' b3)
      with rho_k(t), rho_k', rho_k'' the analytic arm centre offsets in B and
      I_k the arm inertia resolved in B at the current joint angle.

  (B) Momentum conservation by complex-step differentiation.  The total
      linear momentum P and the angular momentum about the system centre of
      mass H_C (inertial components, the same function used for the drift
      diagnostics) are affine in u: Phi(t,q,u) = A(t,q) u + b(t,q).  Since
      dPhi/dt = 0,  A du/dt = -(dPhi/dt at fixed u along (1, dq/dt)).  Both A
      and the directional derivative are obtained by complex-step
      differentiation (exact to rounding, no truncation error).  No
      accelerations are written by hand.

  (C) sympy.physics.mechanics.KanesMethod with the arm frames built by axis
      rotations from B and the arm inertias given in the arms' own frames.

Outputs (relative to the repository root, i.e. the parent of scripts/):
  tests/data/space_robot_udot_reference.csv
  tests/data/space_robot_scipy.json
"""

import json
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "tests", "data")

from space_robot_model import (  # noqa: E402
    M,
    L,
    TY0,
    TZ0,
    WY,
    WZ,
    M_SAT,
    M_ARM,
    M_TOT,
    I_SAT,
    I_ROD,
    R_BM,
    R_BN,
    E2,
    E3,
    R0,
    Q0_DOC,
    V0,
    W0,
    P_DOC,
    H_DOC,
    KE_DOC,
    T_END,
    cross,
    skew,
    qmul,
    qnormalize,
    qrot,
    qaxis,
    qdot,
    joints,
    arm_kinematics,
    rod_inertia,
    udot_newton_euler,
    mass_matrix_B,
    bodies_state,
    momenta,
    kinetic_energy,
    udot_complex_step,
)


# ----------------------------------------------------------------------------
# (C) sympy KanesMethod
# ----------------------------------------------------------------------------
def build_sympy_kane():
    import sympy as sp
    from sympy.physics.mechanics import (dynamicsymbols, ReferenceFrame, Point,
                                         RigidBody, inertia, KanesMethod)
    t = dynamicsymbols._t
    xs = dynamicsymbols('x0:3')
    qs = dynamicsymbols('q0:4')
    us = dynamicsymbols('u1:7')
    Ms, Ls = sp.Rational(5), sp.Integer(1)
    ty = 20 * sp.pi / 180 * sp.sin(sp.Rational(3, 2) * t)
    tz = -10 * sp.pi / 180 * (1 - sp.cos(sp.Rational(4, 5) * t))
    N = ReferenceFrame('N')
    qw, qx, qy, qz = qs
    Rs = sp.Matrix([
        [1 - 2 * (qy**2 + qz**2), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
        [2 * (qx * qy + qw * qz), 1 - 2 * (qx**2 + qz**2), 2 * (qy * qz - qw * qx)],
        [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx**2 + qy**2)]])
    B = ReferenceFrame('B')
    # sympy: B.orient_explicit(N, R) sets N.dcm(B) = R, i.e. v_N = R v_B
    # (verified numerically against qrot() in check_geometry).
    B.orient_explicit(N, Rs)
    B.set_ang_vel(N, us[3] * B.x + us[4] * B.y + us[5] * B.z)
    Y = B.orientnew('Y', 'Axis', (ty, B.y))
    G = B.orientnew('G', 'Axis', (tz, B.z))
    O = Point('O')
    O.set_vel(N, 0)
    Bo = O.locatenew('Bo', xs[0] * N.x + xs[1] * N.y + xs[2] * N.z)
    Bo.set_vel(N, us[0] * N.x + us[1] * N.y + us[2] * N.z)
    Mh = Bo.locatenew('Mh', Ls / 2 * B.x)
    Mh.v2pt_theory(Bo, N, B)
    Yo = Mh.locatenew('Yo', -Ls / 2 * Y.x)
    Yo.v2pt_theory(Mh, N, Y)
    Nh = Bo.locatenew('Nh', -Ls / 2 * B.x + Ls / 10 * B.y)
    Nh.v2pt_theory(Bo, N, B)
    Go = Nh.locatenew('Go', Ls / 2 * G.x)
    Go.v2pt_theory(Nh, N, G)
    Irod = Ms / 4 * Ls**2 / 12
    sat = RigidBody('sat', Bo, B, Ms,
                    (inertia(B, Ms * Ls**2 / 150, 13 * Ms * Ls**2 / 150,
                             13 * Ms * Ls**2 / 150), Bo))
    yel = RigidBody('yel', Yo, Y, Ms / 4, (inertia(Y, 0, Irod, Irod), Yo))
    grn = RigidBody('grn', Go, G, Ms / 4, (inertia(G, 0, Irod, Irod), Go))
    w4, w5, w6 = us[3:6]
    qd = [sp.Rational(1, 2) * (-qx * w4 - qy * w5 - qz * w6),
          sp.Rational(1, 2) * (qw * w4 + qy * w6 - qz * w5),
          sp.Rational(1, 2) * (qw * w5 - qx * w6 + qz * w4),
          sp.Rational(1, 2) * (qw * w6 + qx * w5 - qy * w4)]
    kd = [xs[i].diff(t) - us[i] for i in range(3)] + \
         [qs[i].diff(t) - qd[i] for i in range(4)]
    km = KanesMethod(N, q_ind=list(xs) + list(qs), u_ind=list(us), kd_eqs=kd)
    km.kanes_equations([sat, yel, grn], [])
    MM = km.mass_matrix
    FF = km.forcing
    # replace dynamicsymbols by plain symbols
    Q = sp.symbols('Qw Qx Qy Qz')
    U = sp.symbols('U1:7')
    T = sp.Symbol('T')
    rep = dict(zip(qs, Q))
    rep.update(dict(zip(us, U)))
    MMs = MM.xreplace(rep).xreplace({t: T})
    FFs = FF.xreplace(rep).xreplace({t: T})
    assert not (MMs.atoms(sp.Derivative) or FFs.atoms(sp.Derivative)), \
        "unexpected derivatives left in Kane's equations"
    fM = sp.lambdify((T, Q, U), MMs, 'numpy')
    fF = sp.lambdify((T, Q, U), FFs, 'numpy')
    # geometric sanity: arm centres relative to B in B components
    rY = Yo.pos_from(Bo).express(B).to_matrix(B).xreplace({t: T})
    rG = Go.pos_from(Bo).express(B).to_matrix(B).xreplace({t: T})
    frY = sp.lambdify(T, rY, 'numpy')
    frG = sp.lambdify(T, rG, 'numpy')
    dcmNB = sp.lambdify((Q,), N.dcm(B).xreplace(rep), 'numpy')

    def udot(tt, q, u):
        q = qnormalize(np.asarray(q, dtype=float))
        Mm = np.array(fM(tt, tuple(q), tuple(u)), dtype=float)
        Fm = np.array(fF(tt, tuple(q), tuple(u)), dtype=float).reshape(6)
        return np.linalg.solve(Mm, Fm)

    def check_geometry(tt, q):
        (rho_y, *_), (rho_g, *_) = arm_kinematics(tt)
        e1 = np.max(np.abs(np.array(frY(tt), dtype=float).reshape(3) - rho_y))
        e2 = np.max(np.abs(np.array(frG(tt), dtype=float).reshape(3) - rho_g))
        e3 = np.max(np.abs(np.array(dcmNB(tuple(q)), dtype=float) - qrot(q)))
        return max(e1, e2, e3)

    return udot, check_geometry


# ----------------------------------------------------------------------------
# Right-hand side
# ----------------------------------------------------------------------------
def rhs(t, y):
    q = y[3:7]
    u = y[7:13]
    qn = qnormalize(q)
    du = udot_newton_euler(t, qn, u)
    # The rate of q as given (not of q/|q|): it keeps |q| and turns q/|q| at
    # omega whatever |q| is; with q/|q| here the attitude would turn at
    # omega/|q| (kane issue 15).
    return np.concatenate([u[0:3], qdot(q, u[3:6]), du])


def y0_scenario():
    return np.concatenate([R0, Q0_DOC, V0, W0])


def rel_err(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


# ----------------------------------------------------------------------------
def main():
    os.makedirs(DATA, exist_ok=True)
    np.set_printoptions(precision=17)
    print("Space robot independent reference (formulation: Newton-Euler "
          "momentum balance about the satellite CoM, transport theorem in B;")
    print("  cross-checks: complex-step momentum conservation, sympy KanesMethod)")
    print()

    # ---------------- quaternion of the scenario ----------------
    deg = math.pi / 180.0
    q_comp = qmul(qmul(qaxis(0, 45 * deg), qaxis(1, -84 * deg)), qaxis(2, 6 * deg))
    print("[1] initial attitude")
    print("  qx(45) qy(-84) qz(6) =", [float(v) for v in q_comp])
    print("  doc q0               =", [float(v) for v in Q0_DOC])
    print("  max |diff| = %.3e" % np.max(np.abs(q_comp - Q0_DOC)))
    Rm = qrot(Q0_DOC)
    Rx = lambda a: np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    Ry = lambda a: np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    Rz = lambda a: np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    Reul = Rx(45 * deg) @ Ry(-84 * deg) @ Rz(6 * deg)
    print("  max |R(q0) - Rx(45)Ry(-84)Rz(6)| = %.3e" % np.max(np.abs(Rm - Reul)))
    th = math.asin(Rm[0, 2]); ph = math.atan2(-Rm[1, 2], Rm[2, 2]); ps = math.atan2(-Rm[0, 1], Rm[0, 0])
    print("  recovered 1-2-3 angles (deg): %.15g %.15g %.15g" % (ph / deg, th / deg, ps / deg))
    assert np.max(np.abs(q_comp - Q0_DOC)) < 1e-15 * 10
    print()

    # ---------------- initial diagnostics ----------------
    y0 = y0_scenario()
    P0, H0 = momenta(0.0, y0[3:7], y0[7:13])
    KE0 = kinetic_energy(0.0, y0[3:7], y0[7:13])
    print("[2] initial diagnostics vs SPACE_ROBOT.md")
    fl = lambda a: [float(v) for v in a]
    print("  joints at t=0: ty, ty', ty'', tz, tz', tz'' =", fl(joints(0.0)))
    print("  P   =", fl(P0))
    print("  P - doc   =", fl(P0 - P_DOC), " max rel %.3e" % rel_err(P0, P_DOC))
    print("  H_C =", fl(H0))
    print("  H_C - doc =", fl(H0 - H_DOC), " max rel %.3e" % rel_err(H0, H_DOC))
    print("  KE = %r, KE - doc = %.3e (rel %.3e)" % (float(KE0), KE0 - KE_DOC, (KE0 - KE_DOC) / KE_DOC))
    diag = {"P": list(map(float, P0)), "H_C": list(map(float, H0)), "KE": float(KE0),
            "P_minus_doc": list(map(float, P0 - P_DOC)),
            "H_minus_doc": list(map(float, H0 - H_DOC)),
            "KE_minus_doc": float(KE0 - KE_DOC)}
    assert rel_err(P0, P_DOC) < 1e-13
    assert rel_err(H0, H_DOC) < 1e-11  # doc prints H to 15 decimals
    assert abs(KE0 - KE_DOC) / KE_DOC < 1e-13
    print()

    # ---------------- du/dt reference rows ----------------
    print("[3] du/dt at 20 seeded random states (seed 20240611)")
    rng = np.random.default_rng(20240611)
    rows = []
    for _ in range(20):
        t = float(rng.uniform(0.0, 300.0))
        q = rng.normal(size=4)
        q = q / np.linalg.norm(q)
        u = rng.uniform(-1.0, 1.0, size=6)
        rows.append((t, q, u))
    try:
        t_s = time.perf_counter()
        kane_udot, kane_geom = build_sympy_kane()
        print("  sympy KanesMethod built in %.1f s" % (time.perf_counter() - t_s))
    except Exception as exc:  # pragma: no cover
        print("  sympy KanesMethod unavailable:", repr(exc))
        kane_udot = None
    worst_cs = worst_kane = worst_geom = 0.0
    worst_sym = 0.0
    min_eig = np.inf
    lines = ["t,qw,qx,qy,qz,u1,u2,u3,u4,u5,u6,du1,du2,du3,du4,du5,du6"]
    for t, q, u in rows:
        du = udot_newton_euler(t, q, u)
        du_cs = udot_complex_step(t, q, u)
        worst_cs = max(worst_cs, float(np.max(np.abs(du - du_cs)) / max(1.0, np.max(np.abs(du)))))
        if kane_udot is not None:
            du_k = kane_udot(t, q, u)
            worst_kane = max(worst_kane, float(np.max(np.abs(du - du_k)) / max(1.0, np.max(np.abs(du)))))
            worst_geom = max(worst_geom, kane_geom(t, q))
        Mb = mass_matrix_B(t)
        worst_sym = max(worst_sym, float(np.max(np.abs(Mb - Mb.T))))
        min_eig = min(min_eig, float(np.min(np.linalg.eigvalsh(0.5 * (Mb + Mb.T)))))
        vals = [t] + list(q) + list(u) + list(du)
        lines.append(",".join(repr(float(v)) for v in vals))
    with open(os.path.join(DATA, "space_robot_udot_reference.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("  max |du_NE - du_complexstep| / max(1,|du|) = %.3e" % worst_cs)
    if kane_udot is not None:
        print("  max |du_NE - du_sympyKane|   / max(1,|du|) = %.3e" % worst_kane)
        print("  sympy geometry/DCM max diff              = %.3e" % worst_geom)
    print("  mass matrix (B comps) asymmetry max %.3e, min eigenvalue %.6g" % (worst_sym, min_eig))
    assert worst_cs < 1e-12, worst_cs
    if kane_udot is not None:
        assert worst_kane < 1e-12, worst_kane
        assert worst_geom < 1e-14, worst_geom
    # complex-step check also at the scenario's initial state
    du0 = udot_newton_euler(0.0, y0[3:7], y0[7:13])
    du0_cs = udot_complex_step(0.0, y0[3:7], y0[7:13])
    print("  scenario t=0 du/dt =", [float(v) for v in du0])
    print("  scenario t=0 |du_NE - du_cs| max = %.3e" % np.max(np.abs(du0 - du0_cs)))
    # mass matrix positive definiteness over a grid of joint angles (t grid)
    tg = np.linspace(0.0, 300.0, 3001)
    me = min(float(np.min(np.linalg.eigvalsh(mass_matrix_B(tt)))) for tt in tg)
    print("  min eigenvalue of mass matrix over t in [0,300] (3001 pts): %.6g" % me)
    print()

    # ---------------- integrations ----------------
    print("[4] SciPy integrations 0..300 s")
    grid = np.linspace(0.0, T_END, 601)  # uniform 0.5 s grid
    runs = [("RK45", 1e-8, 1e-10), ("DOP853", 1e-13, 1e-13), ("RK45", 1e-12, 1e-12)]
    results = []
    sols = {}
    for method, rtol, atol in runs:
        t_s = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, T_END), y0, method=method, rtol=rtol, atol=atol,
                        dense_output=True)
        wall = time.perf_counter() - t_s
        assert sol.success, sol.message
        Y = sol.sol(grid)
        hd = pd = 0.0
        for k in range(grid.size):
            P, H = momenta(grid[k], Y[3:7, k], Y[7:13, k])
            hd = max(hd, float(np.linalg.norm(H - H0) / np.linalg.norm(H0)))
            pd = max(pd, float(np.linalg.norm(P - P0) / np.linalg.norm(P0)))
        yf = sol.y[:, -1]
        Pf, Hf = momenta(sol.t[-1], yf[3:7], yf[7:13])
        rec = {"method": method, "rtol": rtol, "atol": atol, "nfev": int(sol.nfev),
               "n_steps": int(sol.t.size - 1),
               "final_t": float(sol.t[-1]),
               "final_y": [float(v) for v in yf],
               "h_drift_max_rel": hd, "p_drift_max_rel": pd,
               "h_drift_final_rel": float(np.linalg.norm(Hf - H0) / np.linalg.norm(H0)),
               "p_drift_final_rel": float(np.linalg.norm(Pf - P0) / np.linalg.norm(P0)),
               "final_quat_norm_minus_1": float(np.linalg.norm(yf[3:7]) - 1.0),
               "drift_grid": "uniform 0.5 s grid 0..300 (601 points), states from dense output"}
        if method == "DOP853":
            cps = [0.0, 50.0, 100.0, 150.0, 200.0, 250.0, 300.0]
            cy = sol.sol(np.array(cps))
            cy[:, 0] = y0
            cy[:, -1] = yf
            rec["checkpoints"] = [{"t": c, "y": [float(v) for v in cy[:, i]]}
                                  for i, c in enumerate(cps)]
            rec["checkpoints_note"] = ("t=0 is the initial state, t=300 the last step; "
                                       "interior states from DOP853 dense output")
        results.append(rec)
        sols[(method, rtol)] = sol
        print("  %-6s rtol=%g atol=%g: nfev=%d steps=%d wall=%.1f s, max|dH|/|H0|=%.3e, "
              "max|dP|/|P0|=%.3e" % (method, rtol, atol, sol.nfev, sol.t.size - 1, wall, hd, pd))

    def qangle(a, b):
        """2 acos|a.b| (as specified; resolution ~3e-8 rad near 0)."""
        a = a / np.linalg.norm(a)
        b = b / np.linalg.norm(b)
        return 2.0 * math.acos(min(1.0, abs(float(a @ b))))

    def qangle_robust(a, b):
        """Same angle via 2 atan2(|vec(a* b)|, |scal(a* b)|), accurate near 0."""
        a = a / np.linalg.norm(a)
        b = b / np.linalg.norm(b)
        d = qmul(np.array([a[0], -a[1], -a[2], -a[3]]), b)
        return 2.0 * math.atan2(float(np.linalg.norm(d[1:4])), abs(float(d[0])))

    truth = sols[("DOP853", 1e-13)].y[:, -1]
    cmp = {}
    for key in [("RK45", 1e-8), ("RK45", 1e-12)]:
        yf = sols[key].y[:, -1]
        ang = qangle(yf[3:7], truth[3:7])
        angr = qangle_robust(yf[3:7], truth[3:7])
        dpos = float(np.linalg.norm(yf[0:3] - truth[0:3]))
        dvel = float(np.max(np.abs(yf[7:13] - truth[7:13])))
        cmp["%s_%g_vs_DOP853" % key] = {"attitude_angle_rad_2acos": ang,
                                        "attitude_angle_rad_atan2": angr,
                                        "position_diff_m": dpos,
                                        "max_abs_u_diff": dvel}
        print("  %s rtol=%g vs DOP853 final: attitude angle 2acos|q1.q2| = %.3e rad "
              "(atan2 form %.3e rad = %.3e deg), |dr| = %.3e m, max|du| = %.3e"
              % (key[0], key[1], ang, angr, angr / deg, dpos, dvel))
    # pitch near -90 deg (information)
    S = sols[("DOP853", 1e-13)]
    def pitch_gap(tgrid):
        Yq = S.sol(tgrid)[3:7]
        best = (1e9, 0.0)
        for k in range(tgrid.size):
            Rk = qrot(Yq[:, k] / np.linalg.norm(Yq[:, k]))
            thk = math.asin(max(-1.0, min(1.0, Rk[0, 2])))
            if abs(thk + math.pi / 2) < best[0]:
                best = (abs(thk + math.pi / 2), float(tgrid[k]))
        return best
    g05 = pitch_gap(grid)
    g_c = pitch_gap(np.linspace(0.0, T_END, 30001))
    g_f = pitch_gap(np.linspace(g_c[1] - 0.02, g_c[1] + 0.02, 4001))
    print("  pitch closest to -90 deg (DOP853): on the 0.5 s grid %.4f deg at t = %.2f s; "
          "refined (1e-5 s) %.4f deg at t = %.5f s" % (g05[0] / deg, g05[1], g_f[0] / deg, g_f[1]))
    pitch_info = {"grid_0p5s_gap_deg": g05[0] / deg, "grid_0p5s_t": g05[1],
                  "refined_gap_deg": g_f[0] / deg, "refined_t": g_f[1]}

    # truth uncertainty: DOP853 restarted at each checkpoint, and DOP853 at 1e-12
    y = y0.copy()
    seg_diff = []
    cpy = {c["t"]: np.array(c["y"]) for c in results[1]["checkpoints"]}
    for a in range(0, 300, 50):
        r = solve_ivp(rhs, (float(a), float(a + 50)), y, method="DOP853", rtol=1e-13, atol=1e-13)
        y = r.y[:, -1]
        d = y - cpy[float(a + 50)]
        seg_diff.append({"t": float(a + 50), "pos_diff_m": float(np.linalg.norm(d[0:3])),
                         "quat_angle_rad": qangle_robust(y[3:7], cpy[float(a + 50)][3:7]),
                         "max_abs_u_diff": float(np.max(np.abs(d[7:13])))})
    r12 = solve_ivp(rhs, (0.0, T_END), y0, method="DOP853", rtol=1e-12, atol=1e-12)
    d12 = r12.y[:, -1] - truth
    unc = {"restarted_DOP853_1e-13_vs_dense_checkpoints": seg_diff,
           "DOP853_1e-12_vs_1e-13_final": {
               "nfev": int(r12.nfev),
               "pos_diff_m": float(np.linalg.norm(d12[0:3])),
               "quat_angle_rad": qangle_robust(r12.y[3:7, -1], truth[3:7]),
               "max_abs_u_diff": float(np.max(np.abs(d12[7:13])))}}
    print("  truth uncertainty: restarted-at-checkpoints max |dr| = %.3e m, max angle = %.3e rad, "
          "max |du| = %.3e" % (max(s["pos_diff_m"] for s in seg_diff),
                                max(s["quat_angle_rad"] for s in seg_diff),
                                max(s["max_abs_u_diff"] for s in seg_diff)))
    print("  truth uncertainty: DOP853 1e-12 (nfev %d) vs 1e-13 final |dr| = %.3e m, angle = %.3e rad, "
          "max |du| = %.3e" % (r12.nfev, unc["DOP853_1e-12_vs_1e-13_final"]["pos_diff_m"],
                                unc["DOP853_1e-12_vs_1e-13_final"]["quat_angle_rad"],
                                unc["DOP853_1e-12_vs_1e-13_final"]["max_abs_u_diff"]))

    out = {"description": ("Independent reference for the kane space robot (SPACE_ROBOT.md), "
                           "produced by scripts/space_robot_reference.py (Newton-Euler "
                           "momentum balance, cross-checked by complex-step momentum "
                           "conservation and sympy KanesMethod), not by the crate."),
           "state_layout": "x,y,z,qw,qx,qy,qz,u1,u2,u3,u4,u5,u6",
           "parameters": {"M": M, "L": L, "ty0": TY0, "tz0": TZ0, "Wy": WY, "Wz": WZ},
           "y0": [float(v) for v in y0],
           "initial_diagnostics": diag,
           "runs": results,
           "final_comparisons": cmp,
           "truth_uncertainty": unc,
           "pitch_near_minus_90": pitch_info,
           "udot_crosscheck_max_rel": {"complex_step": worst_cs,
                                       "sympy_kane": worst_kane if kane_udot is not None else None},
           "versions": {"python": sys.version.split()[0], "numpy": np.__version__,
                        "scipy": __import__("scipy").__version__}}
    with open(os.path.join(DATA, "space_robot_scipy.json"), "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print()
    print("wrote", os.path.join(DATA, "space_robot_udot_reference.csv"))
    print("wrote", os.path.join(DATA, "space_robot_scipy.json"))


if __name__ == "__main__":
    main()
