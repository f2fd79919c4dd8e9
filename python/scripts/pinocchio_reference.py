#!/usr/bin/env python3
"""Pinocchio references for the Python package's tests (python/tests/test_pinocchio.py).

Writes python/tests/data/pinocchio_reference.json: for UR5, Panda and ANYmal C
(URDFs in tests/data/urdf/), fixed and floating base, gravity (0, 0, -9.81),
random states and random joint torques, Pinocchio's forward dynamics
``pin.aba(model, data, q, v, tau)`` and mass matrix ``pin.crba`` (upper
triangle, symmetrized), converted to kane's coordinates. ABA is cross-checked
here against CRBA + solve (M^-1 (tau - nle)) to 1e-9 relative, so the
reference is two formulations that agree, neither of them kane's.

Conversion (Pinocchio -> kane), joint by joint, by name:
- revolute, prismatic: the same q, v, a, tau.
- continuous: Pinocchio's q is (cos t, sin t); kane's is t = atan2(sin, cos).
- free flyer ("root_joint"): Pinocchio q = (p, quaternion x y z w), v = (R^T dp/dt,
  w_body), a = dv/dt, tau = (f_body, n_body).  kane q = (p, quaternion w x y z),
  u = (dp/dt in world components, w_body): with T = blockdiag(R^T, I) (u_pin = T u),
      u_lin = R v_lin,  du_lin = R (a_lin + w_body x v_lin),  du_ang = a_ang,
      tau_kane = T^T tau_pin (tau_lin = R f_body),  M_kane = T^T M_pin T.
Mimic joints are independent (Pinocchio's default; kane's mimic="independent");
<dynamics damping> is not in ABA (kane's joint_dynamics="ignore").

Floats are written with repr (round trip). Run with Pinocchio installed:
    python python/scripts/pinocchio_reference.py
"""

import json
import os

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
URDF = os.path.join(ROOT, "tests", "data", "urdf")
OUT = os.path.join(ROOT, "python", "tests", "data", "pinocchio_reference.json")

ROBOTS = [
    ("ur5", "ur5/ur5.urdf"),
    ("panda", "panda/panda.urdf"),
    ("anymal_c", "anymal_c/anymal.urdf"),
]
BASES = ["fixed", "floating"]
GRAVITY = [0.0, 0.0, -9.81]
STATES = 3


def build(path, base):
    if base == "floating":
        model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    else:
        model = pin.buildModelFromUrdf(path)
    model.gravity.linear = np.array(GRAVITY)
    return model


def random_state(model, rng):
    """Pinocchio (q, v, tau), T (u_pin = T u_kane), and kane's joint values by name."""
    q = np.zeros(model.nq)
    v = np.zeros(model.nv)
    tau = np.zeros(model.nv)
    T = np.eye(model.nv)
    kq, ku, ktau, vidx = {}, {}, {}, {}
    for i in range(1, model.njoints):
        j = model.joints[i]
        name = model.names[i]
        iq, iv, short = j.idx_q, j.idx_v, j.shortname()
        vidx[name] = [iv, j.nv]
        if short == "JointModelFreeFlyer":
            p = rng.uniform(-1.0, 1.0, 3)
            quat = rng.normal(size=4)
            quat /= np.linalg.norm(quat)  # (w, x, y, z)
            vl = rng.uniform(-1.0, 1.0, 3)
            w = rng.uniform(-1.0, 1.0, 3)
            f = rng.uniform(-5.0, 5.0, 3)
            n = rng.uniform(-5.0, 5.0, 3)
            q[iq : iq + 3] = p
            q[iq + 3 : iq + 7] = [quat[1], quat[2], quat[3], quat[0]]
            v[iv : iv + 3], v[iv + 3 : iv + 6] = vl, w
            tau[iv : iv + 3], tau[iv + 3 : iv + 6] = f, n
            R = pin.Quaternion(quat[0], quat[1], quat[2], quat[3]).toRotationMatrix()
            T[iv : iv + 3, iv : iv + 3] = R.T
            kq[name] = list(p) + list(quat)
            ku[name] = list(R @ vl) + list(w)
            ktau[name] = list(R @ f) + list(n)
        elif short.startswith("JointModelRUB"):
            t = rng.uniform(-np.pi, np.pi)
            q[iq : iq + 2] = [np.cos(t), np.sin(t)]
            v[iv] = rng.uniform(-1.0, 1.0)
            tau[iv] = rng.uniform(-5.0, 5.0)
            kq[name], ku[name], ktau[name] = [t], [v[iv]], [tau[iv]]
        elif j.nq == 1 and j.nv == 1:
            prismatic = "Prismatic" in short or short.startswith("JointModelP")
            x = rng.uniform(-0.1, 0.1) if prismatic else rng.uniform(-np.pi, np.pi)
            q[iq] = x
            v[iv] = rng.uniform(-1.0, 1.0)
            tau[iv] = rng.uniform(-5.0, 5.0)
            kq[name], ku[name], ktau[name] = [x], [v[iv]], [tau[iv]]
        else:
            raise SystemExit(f"joint {name}: unexpected Pinocchio joint {short}")
    return q, v, tau, T, kq, ku, ktau, vidx


def kane_udot(model, q, v, a):
    out = {}
    for i in range(1, model.njoints):
        j = model.joints[i]
        name = model.names[i]
        iq, iv, short = j.idx_q, j.idx_v, j.shortname()
        if short == "JointModelFreeFlyer":
            x, y, z, w = q[iq + 3 : iq + 7]
            R = pin.Quaternion(w, x, y, z).toRotationMatrix()
            vl, om = v[iv : iv + 3], v[iv + 3 : iv + 6]
            out[name] = list(R @ (a[iv : iv + 3] + np.cross(om, vl))) + list(a[iv + 3 : iv + 6])
        else:
            out[name] = list(a[iv : iv + j.nv])
    return out


def main():
    rng = np.random.default_rng(20261223)
    result = {"pinocchio": pin.__version__, "gravity": GRAVITY, "cases": []}
    for label, rel in ROBOTS:
        path = os.path.join(URDF, rel)
        for base in BASES:
            model = build(path, base)
            data = model.createData()
            states = []
            for _ in range(STATES):
                q, v, tau, T, kq, ku, ktau, vidx = random_state(model, rng)
                a = pin.aba(model, data, q, v, tau).copy()
                M = pin.crba(model, data, q).copy()
                M = np.triu(M) + np.triu(M, 1).T
                nle = pin.nonLinearEffects(model, data, q, v).copy()
                a2 = np.linalg.solve(M, tau - nle)
                err = np.max(np.abs(a - a2)) / max(1.0, np.max(np.abs(a)))
                assert err < 1e-9, f"{label} {base}: ABA and CRBA disagree by {err:.2e}"
                states.append(
                    {
                        "q": kq,
                        "u": ku,
                        "tau": ktau,
                        "udot": kane_udot(model, q, v, a),
                        "v_index": vidx,
                        "mass_matrix": (T.T @ M @ T).tolist(),
                    }
                )
            result["cases"].append(
                {"robot": label, "urdf": rel, "base": base, "states": states}
            )
    with open(OUT, "w") as f:
        json.dump(result, f, indent=1)
        f.write("\n")
    print("wrote", OUT)


if __name__ == "__main__":
    main()
