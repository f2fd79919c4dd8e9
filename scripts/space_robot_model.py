"""The three-body space robot of SPACE_ROBOT.md: parameters, the scenario, and
two of the independent formulations of du/dt used by space_robot_reference.py

(A) Newton-Euler momentum balance, hand derived, and (B) momentum conservation
by complex-step differentiation; see space_robot_reference.py for the
derivations. Written from /work/shared/SPACE_ROBOT.md alone."""

import math

import numpy as np


# ----------------------------------------------------------------------------
# Parameters
# ----------------------------------------------------------------------------
M = 5.0
L = 1.0
TY0 = 20.0 * math.pi / 180.0
TZ0 = -10.0 * math.pi / 180.0
WY = 1.5
WZ = 0.8

M_SAT = M
M_ARM = M / 4.0
M_TOT = M_SAT + 2.0 * M_ARM
I_SAT = M * L * L * np.diag([1.0 / 150.0, 13.0 / 150.0, 13.0 / 150.0])
I_ROD = M_ARM * L * L / 12.0  # transverse moment of a slender rod

R_BM = np.array([L / 2.0, 0.0, 0.0])          # yellow hinge, B comps
R_BN = np.array([-L / 2.0, L / 10.0, 0.0])    # green hinge, B comps
E2 = np.array([0.0, 1.0, 0.0])
E3 = np.array([0.0, 0.0, 1.0])

# Scenario
R0 = np.array([5681e3, 3161e3, 4437e3])
Q0_DOC = np.array([0.699036781954006, 0.25164558446320373,
                   -0.6322326369449692, -0.21978164181107326])
V0 = np.array([2.0, 4.0, 1.0])
W0 = np.array([0.45, 0.03, -0.02])
P_DOC = np.array([14.618861503798726, 29.970090833420947, 7.530278730505073])
H_DOC = np.array([0.013643601489908, 0.049378361590032, 0.056511007792910])
KE_DOC = 77.96217729250338
T_END = 300.0


# ----------------------------------------------------------------------------
# Small helpers (all written so that they also work with complex arrays)
# ----------------------------------------------------------------------------
def cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1],
                     a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def skew(a):
    return np.array([[0.0, -a[2], a[1]],
                     [a[2], 0.0, -a[0]],
                     [-a[1], a[0], 0.0]])


def qmul(p, q):
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return np.array([pw * qw - px * qx - py * qy - pz * qz,
                     pw * qx + px * qw + py * qz - pz * qy,
                     pw * qy - px * qz + py * qw + pz * qx,
                     pw * qz + px * qy - py * qx + pz * qw])


def qnormalize(q):
    return q / np.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])


def qrot(q):
    """Rotation matrix of unit quaternion q (w,x,y,z): v_E = R v_B."""
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def qaxis(axis, ang):
    q = np.zeros(4)
    q[0] = math.cos(ang / 2)
    q[1 + axis] = math.sin(ang / 2)
    return q


def qdot(q, w):
    return 0.5 * qmul(q, np.array([0.0 * w[0], w[0], w[1], w[2]]))


# ----------------------------------------------------------------------------
# Prescribed joint motion and arm kinematics relative to B (B components)
# ----------------------------------------------------------------------------
def joints(t):
    sy, cy = np.sin(WY * t), np.cos(WY * t)
    sz, cz = np.sin(WZ * t), np.cos(WZ * t)
    ty = TY0 * sy
    tyd = TY0 * WY * cy
    tydd = -TY0 * WY * WY * sy
    tz = TZ0 * (1.0 - cz)
    tzd = TZ0 * WZ * sz
    tzdd = TZ0 * WZ * WZ * cz
    return ty, tyd, tydd, tz, tzd, tzdd


def arm_kinematics(t):
    """Per arm: (rho, rho', rho'', a, s, s') in B components, where rho is
    the arm centre relative to B's centre of mass, a the unit rod direction,
    s the arm's angular velocity relative to B, s' its B-derivative."""
    ty, tyd, tydd, tz, tzd, tzdd = joints(t)
    # yellow: a = (-cos ty, 0, sin ty)
    cY, sY = np.cos(ty), np.sin(ty)
    aY = np.array([-cY, 0.0 * cY, sY])
    daY = np.array([sY, 0.0 * cY, cY])           # d a / d ty
    ddaY = np.array([cY, 0.0 * cY, -sY])         # d2 a / d ty2
    aYd = tyd * daY
    aYdd = tydd * daY + tyd * tyd * ddaY
    # green: a = (cos tz, sin tz, 0)
    cG, sG = np.cos(tz), np.sin(tz)
    aG = np.array([cG, sG, 0.0 * cG])
    daG = np.array([-sG, cG, 0.0 * cG])
    ddaG = np.array([-cG, -sG, 0.0 * cG])
    aGd = tzd * daG
    aGdd = tzdd * daG + tzd * tzd * ddaG
    yellow = (R_BM + 0.5 * L * aY, 0.5 * L * aYd, 0.5 * L * aYdd,
              aY, tyd * E2, tydd * E2)
    green = (R_BN + 0.5 * L * aG, 0.5 * L * aGd, 0.5 * L * aGdd,
             aG, tzd * E3, tzdd * E3)
    return yellow, green


def rod_inertia(a):
    return I_ROD * (np.eye(3) - np.outer(a, a))


# ----------------------------------------------------------------------------
# (A) Newton-Euler momentum balance
# ----------------------------------------------------------------------------
def udot_newton_euler(t, q, u):
    q = qnormalize(q)
    R = qrot(q)
    w = u[3:6]
    arms = arm_kinematics(t)
    # Unknowns x = [aB (B components), dw (B components)]
    A = np.zeros((6, 6))
    rhs = np.zeros(6)
    # satellite
    A[0:3, 0:3] += M_SAT * np.eye(3)
    A[3:6, 3:6] += I_SAT
    rhs[3:6] -= cross(w, I_SAT @ w)
    for rho, rhod, rhodd, a, s, sd in arms:
        J = rod_inertia(a)
        wk = w + s
        # a_k (B comps) = aB - [rho] dw + b,   b = w x (w x rho) + 2 w x rho' + rho''
        b = cross(w, cross(w, rho)) + 2.0 * cross(w, rhod) + rhodd
        # alpha_k = dw + e,   e = s' + w x s
        e = sd + cross(w, s)
        Sr = skew(rho)
        # linear: m (aB - Sr dw + b)
        A[0:3, 0:3] += M_ARM * np.eye(3)
        A[0:3, 3:6] += -M_ARM * Sr
        rhs[0:3] -= M_ARM * b
        # angular about B: rho x m a_k + J alpha_k + wk x J wk
        A[3:6, 0:3] += M_ARM * Sr
        A[3:6, 3:6] += -M_ARM * Sr @ Sr + J
        rhs[3:6] -= M_ARM * cross(rho, b) + J @ e + cross(wk, J @ wk)
    x = np.linalg.solve(A, rhs)
    return np.concatenate([R @ x[0:3], x[3:6]])


def mass_matrix_B(t):
    """6x6 matrix of (A) in B components (symmetric form with -[rho] block)."""
    arms = arm_kinematics(t)
    A = np.zeros((6, 6))
    A[0:3, 0:3] += M_SAT * np.eye(3)
    A[3:6, 3:6] += I_SAT
    for rho, _, _, a, _, _ in arms:
        Sr = skew(rho)
        A[0:3, 0:3] += M_ARM * np.eye(3)
        A[0:3, 3:6] += -M_ARM * Sr
        A[3:6, 0:3] += M_ARM * Sr
        A[3:6, 3:6] += -M_ARM * Sr @ Sr + rod_inertia(a)
    return A


# ----------------------------------------------------------------------------
# Momentum / energy diagnostics (inertial components), complex-safe
# ----------------------------------------------------------------------------
def bodies_state(t, q, u):
    """List of (m, r_rel_E, v_E, J_E, omega_E) with r relative to r_B."""
    q = qnormalize(q)
    R = qrot(q)
    v = u[0:3]
    w = u[3:6]
    out = [(M_SAT, 0.0 * v, v, R @ I_SAT @ R.T, R @ w)]
    for rho, rhod, _, a, s, _ in arm_kinematics(t):
        vk = v + R @ (cross(w, rho) + rhod)
        out.append((M_ARM, R @ rho, vk, R @ rod_inertia(a) @ R.T, R @ (w + s)))
    return out


def momenta(t, q, u):
    bs = bodies_state(t, q, u)
    mt = sum(b[0] for b in bs)
    P = sum(b[0] * b[2] for b in bs)
    rC = sum(b[0] * b[1] for b in bs) / mt
    vC = P / mt
    H = sum(b[0] * cross(b[1] - rC, b[2] - vC) + b[3] @ b[4] for b in bs)
    return P, H


def kinetic_energy(t, q, u):
    bs = bodies_state(t, q, u)
    return sum(0.5 * b[0] * (b[2] @ b[2]) + 0.5 * (b[4] @ (b[3] @ b[4]))
               for b in bs)


# ----------------------------------------------------------------------------
# (B) Momentum conservation via complex step
# ----------------------------------------------------------------------------
def udot_complex_step(t, q, u, h=1e-30):
    q = qnormalize(np.asarray(q, dtype=float))
    u = np.asarray(u, dtype=float)

    def phi(tt, qq, uu):
        P, H = momenta(tt, qq, uu)
        return np.concatenate([P, H])

    A = np.zeros((6, 6))
    for j in range(6):
        du = np.zeros(6, dtype=complex)
        du[j] = 1j * h
        A[:, j] = np.imag(phi(t + 0j, q + 0j, u + du)) / h
    qd = qdot(q, u[3:6])
    g = np.imag(phi(t + 1j * h, q + 1j * h * qd, u + 0j)) / h
    return np.linalg.solve(A, -g)
