#!/usr/bin/env python3
"""Reference derivatives of the dynamics of real robots, by Pinocchio.

Writes tests/data/derivatives_pinocchio.json, read by
tests/derivatives_pinocchio.rs.

For Panda and UR5, fixed base and floating base (JointModelFreeFlyer named
"root_joint"), zero gravity and g = (0, 0, -9.81) m/s^2, two random states
(q, v) and a random acceleration a (uniform in [-1, 1]), Pinocchio parses
the URDF (urdfdom) and computes

- computeRNEADerivatives(q, v, a): dtau/dq, dtau/dv, dtau/da = M;
- computeABADerivatives(q, v, 0): ddq/dq, ddq/dv, ddq/dtau = M^-1, at the
  forward dynamics' ddq = aba(q, v, 0);

converted to kane's coordinates (below). The script checks its own
conversion two ways before writing: the converted ABA derivatives equal
-M^-1 times the converted RNEA derivatives at the forward dynamics'
acceleration (1e-9), and the converted RNEA derivatives equal central
differences of the converted rnea along kane's retraction (1e-5, the
differences' own accuracy at h = 1e-6).

Conventions (Pinocchio -> kane). Fixed-base joints (revolute, prismatic,
continuous) are the same scalars in both. The free flyer, with R its
orientation, p its position, w its body angular velocity:
- state: Pinocchio's v = (R^T dp/dt, w), kane's u = (dp/dt, w) = T v with
  T = diag(R, 1); kane's du/dt = (R (a_lin + w x v_lin), a_ang);
- tangent of q: Pinocchio's integrate moves p by R dv_lin, kane's retraction
  moves it by dxi_lin (world components, p += dxi_lin); both turn the
  rotation by the body-frame rotation vector, R <- R exp(dtheta). So
  xi = T dq_pin to first order;
- generalized force: tau_kane = T tau_pin (power is the same).
Then, with V = T^T u, A = T^T du/dt - (w x v_lin, 0), tau_kane = T tau_pin(q, V, A),
    dtau/dxi  = T (dtau_pin/dq T^T + dtau_pin/dv dV/dxi + M dA/dxi) + (dT/dxi) tau_pin
    dtau/du   = T (dtau_pin/dv T^T + M dA/du)
    dtau/dudot = T M T^T
with the non-zero free-flyer blocks (rows lin, [x]_ the cross-product matrix)
    dV_lin/dtheta = [v_lin]_,  dA_lin/dtheta = [R^T udot_lin]_ - [w]_ [v_lin]_,
    dA_lin/du_lin = -[w]_ R^T, dA_lin/dw = [v_lin]_,  (dT/dtheta tau)_lin = -R [tau_lin]_;
and, with du/dt = G(q, u, a) = (R a_lin + (R w) x u_lin, a_ang) at a = aba(q, V, 0),
    dudot/dxi = dG/dxi + T (da/dq T^T + da/dv dV/dxi),   dG_lin/dtheta = -R [a_lin]_ + [u_lin]_ R [w]_
    dudot/du  = dG/du + T da/dv T^T,                     dG_lin/du_lin = [R w]_,  dG_lin/dw = -[u_lin]_ R
    dudot/dtau = T M^-1 T^T.

Output: JSON {"pinocchio": version, "cases": [...]}, each case with the
robot, base, gravity_z, state index, the joints in Pinocchio's order (name,
kane q, u and the RNEA's du/dt), and the matrices (row-major lists, rows and
columns in Pinocchio's velocity order, i.e. the joints' order with each
joint's kane speeds): tau_q, tau_u, tau_udot, udot (the forward dynamics,
per index), udot_q, udot_u, udot_tau.

Run:  /work/venv-tools/bin/python scripts/pinocchio/derivatives_reference.py
"""

import json
import os
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from urdf_reference import kane_udot, random_state  # noqa: E402

ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
DATA = os.path.join(ROOT, "tests", "data")
OUT = os.path.join(DATA, "derivatives_pinocchio.json")

ROBOTS = [
    ("panda", "urdf/panda/panda.urdf"),
    ("ur5", "urdf/ur5/ur5.urdf"),
]
STATES = 2
GRAVITIES = [0.0, -9.81]


def skew(x):
    return np.array([[0.0, -x[2], x[1]], [x[2], 0.0, -x[0]], [-x[1], x[0], 0.0]])


def sym(m):
    """Pinocchio fills the upper triangle of M and M^-1."""
    return np.triu(m) + np.triu(m, 1).T


class Flyer:
    """The free flyer's state pieces (None on a fixed base)."""

    def __init__(self, model, q, v):
        self.iv = None
        for i in range(1, model.njoints):
            j = model.joints[i]
            if j.shortname() == "JointModelFreeFlyer":
                self.iv, iq = j.idx_v, j.idx_q
                x, y, z, w = q[iq + 3 : iq + 7]
                self.R = pin.Quaternion(w, x, y, z).toRotationMatrix()
                self.v_lin = v[self.iv : self.iv + 3].copy()
                self.w = v[self.iv + 3 : self.iv + 6].copy()
        nv = model.nv
        self.T = np.eye(nv)
        if self.iv is not None:
            self.T[self.lin, self.lin] = self.R

    @property
    def lin(self):
        return slice(self.iv, self.iv + 3)

    @property
    def ang(self):
        return slice(self.iv + 3, self.iv + 6)


def kane_rnea_derivatives(model, data, q, v, a):
    dq, dv, M = pin.computeRNEADerivatives(model, data, q, v, a)
    dq, dv, M = dq.copy(), dv.copy(), sym(M.copy())
    tau = pin.rnea(model, data, q, v, a).copy()
    f = Flyer(model, q, v)
    T = f.T
    nv = model.nv
    dV_dxi = np.zeros((nv, nv))
    dA_dxi = np.zeros((nv, nv))
    dA_du = np.zeros((nv, nv))
    dT_tau = np.zeros((nv, nv))
    if f.iv is not None:
        lin, ang = f.lin, f.ang
        al = a[lin]
        rt_udot_lin = al + np.cross(f.w, f.v_lin)
        dV_dxi[lin, ang] = skew(f.v_lin)
        dA_dxi[lin, ang] = skew(rt_udot_lin) - skew(f.w) @ skew(f.v_lin)
        dA_du[lin, lin] = -skew(f.w) @ f.R.T
        dA_du[lin, ang] = skew(f.v_lin)
        dT_tau[lin, ang] = -f.R @ skew(tau[lin])
    k_q = T @ (dq @ T.T + dv @ dV_dxi + M @ dA_dxi) + dT_tau
    k_u = T @ (dv @ T.T + M @ dA_du)
    k_a = T @ M @ T.T
    return k_q, k_u, k_a


def kane_aba_derivatives(model, data, q, v):
    zero = np.zeros(model.nv)
    a = pin.aba(model, data, q, v, zero).copy()
    da_dq, da_dv, Minv = pin.computeABADerivatives(model, data, q, v, zero)
    da_dq, da_dv, Minv = da_dq.copy(), da_dv.copy(), sym(Minv.copy())
    f = Flyer(model, q, v)
    T = f.T
    nv = model.nv
    dV_dxi = np.zeros((nv, nv))
    dG_dxi = np.zeros((nv, nv))
    dG_du = np.zeros((nv, nv))
    if f.iv is not None:
        lin, ang = f.lin, f.ang
        u_lin = f.R @ f.v_lin
        dV_dxi[lin, ang] = skew(f.v_lin)
        dG_dxi[lin, ang] = -f.R @ skew(a[lin]) + skew(u_lin) @ f.R @ skew(f.w)
        dG_du[lin, lin] = skew(f.R @ f.w)
        dG_du[lin, ang] = -skew(u_lin) @ f.R
    k_q = dG_dxi + T @ (da_dq @ T.T + da_dv @ dV_dxi)
    k_u = dG_du + T @ da_dv @ T.T
    k_tau = T @ Minv @ T.T
    return a, k_q, k_u, k_tau


def kane_retract(model, q, xi):
    """kane's q <- q (+) xi on Pinocchio's q (xi in kane's tangent, v order)."""
    out = q.copy()
    for i in range(1, model.njoints):
        j = model.joints[i]
        iq, iv, short = j.idx_q, j.idx_v, j.shortname()
        if short == "JointModelFreeFlyer":
            out[iq : iq + 3] += xi[iv : iv + 3]
            x, y, z, w = q[iq + 3 : iq + 7]
            R = pin.Quaternion(w, x, y, z).toRotationMatrix() @ pin.exp3(xi[iv + 3 : iv + 6])
            qq = pin.Quaternion(R)
            out[iq + 3 : iq + 7] = [qq.x, qq.y, qq.z, qq.w]
        elif short.startswith("JointModelRUB"):
            t = np.arctan2(q[iq + 1], q[iq]) + xi[iv]
            out[iq : iq + 2] = [np.cos(t), np.sin(t)]
        else:
            out[iq] += xi[iv]
    return out


def kane_tau(model, data, q, u, udot):
    """rnea in kane's speeds and forces (u, udot in Pinocchio's v order)."""
    f = Flyer(model, q, np.zeros(model.nv))
    T = f.T
    v = T.T @ u
    a = T.T @ udot
    if f.iv is not None:
        a[f.lin] -= np.cross(u[f.ang], v[f.lin])
    return T @ pin.rnea(model, data, q, v, a)


def rel(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1.0)


def to_kane(model, q, v, x):
    """A velocity-like vector in kane's speeds (Pinocchio's v order)."""
    return Flyer(model, q, v).T @ x


def main():
    rng = np.random.default_rng(20261224)
    cases = []
    worst_identity = worst_fd = 0.0
    for label, relpath in ROBOTS:
        path = os.path.join(DATA, relpath)
        for base in ["fixed", "floating"]:
            if base == "fixed":
                model = pin.buildModelFromUrdf(path)
            else:
                model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
            data = model.createData()
            for g in GRAVITIES:
                model.gravity.linear = np.array([0.0, 0.0, g])
                for s in range(STATES):
                    q, v, kane = random_state(model, rng)
                    a = rng.uniform(-1.0, 1.0, model.nv)
                    udot_in = kane_udot(model, q, v, a)
                    k_q, k_u, k_a = kane_rnea_derivatives(model, data, q, v, a)
                    a_fd, f_q, f_u, f_tau = kane_aba_derivatives(model, data, q, v)
                    # Self-check 1: forward = -M^-1 inverse at the forward acceleration.
                    r_q, r_u, r_a = kane_rnea_derivatives(model, data, q, v, a_fd)
                    minv = np.linalg.inv(r_a)
                    e = max(rel(f_q, -minv @ r_q), rel(f_u, -minv @ r_u), rel(f_tau, minv))
                    worst_identity = max(worst_identity, e)
                    assert e < 1e-9, (label, base, g, s, e)
                    # Self-check 2: the converted RNEA derivatives against
                    # central differences in kane's coordinates.
                    u = to_kane(model, q, v, v)
                    udot = np.zeros(model.nv)
                    for i in range(1, model.njoints):
                        j = model.joints[i]
                        udot[j.idx_v : j.idx_v + j.nv] = udot_in[model.names[i]]
                    h = 1e-6
                    fd_q = np.zeros((model.nv, model.nv))
                    fd_u = np.zeros((model.nv, model.nv))
                    for c in range(model.nv):
                        e_c = np.zeros(model.nv)
                        e_c[c] = h
                        fd_q[:, c] = (
                            kane_tau(model, data, kane_retract(model, q, e_c), u, udot)
                            - kane_tau(model, data, kane_retract(model, q, -e_c), u, udot)
                        ) / (2 * h)
                        fd_u[:, c] = (
                            kane_tau(model, data, q, u + e_c, udot)
                            - kane_tau(model, data, q, u - e_c, udot)
                        ) / (2 * h)
                    e = max(rel(k_q, fd_q), rel(k_u, fd_u))
                    worst_fd = max(worst_fd, e)
                    assert e < 1e-5, (label, base, g, s, e)
                    fwd = to_kane(model, q, v, a_fd)
                    if Flyer(model, q, v).iv is not None:
                        fl = Flyer(model, q, v)
                        fwd[fl.lin] = fl.R @ (a_fd[fl.lin] + np.cross(fl.w, fl.v_lin))
                    joints = []
                    for i in range(1, model.njoints):
                        name = model.names[i]
                        kq, ku = kane[name]
                        joints.append({"name": name, "q": list(map(float, kq)),
                                       "u": list(map(float, ku)), "udot": list(map(float, udot_in[name]))})
                    cases.append({
                        "robot": label, "base": base, "gravity_z": g, "state": s,
                        "joints": joints,
                        "tau_q": k_q.tolist(), "tau_u": k_u.tolist(), "tau_udot": k_a.tolist(),
                        "udot": fwd.tolist(),
                        "udot_q": f_q.tolist(), "udot_u": f_u.tolist(), "udot_tau": f_tau.tolist(),
                    })
    with open(OUT, "w") as out:
        json.dump({
            "comment": "Pinocchio computeRNEADerivatives / computeABADerivatives in kane's "
                       "coordinates; written by scripts/pinocchio/derivatives_reference.py "
                       "(see its docstring for the conversion).",
            "pinocchio": pin.__version__, "cases": cases}, out)
        out.write("\n")
    print(f"wrote {OUT}: {len(cases)} cases; conversion self-checks: "
          f"forward vs -M^-1 inverse {worst_identity:.1e}, "
          f"RNEA derivatives vs central differences {worst_fd:.1e}")


if __name__ == "__main__":
    main()
