#!/usr/bin/env python3
"""Reference inverse dynamics and generalized gravity of real robots, by Pinocchio.

Writes tests/data/rnea_reference.txt, read by tests/inverse_dynamics_pinocchio.rs.

For each robot, fixed base and floating base (JointModelFreeFlyer named
"root_joint", kane's ROOT_JOINT), zero gravity and g = (0, 0, -9.81) m/s^2,
a few random states (q, v) and random accelerations a (uniform in [-1, 1]):
Pinocchio parses the URDF itself (urdfdom) and computes

- tau = pin.rnea(model, data, q, v, a), cross-checked in the script against
  CRBA + nonLinearEffects (M a + nle) to 1e-11 relative;
- g = pin.computeGeneralizedGravity(model, data, q), cross-checked against
  rnea(q, 0, 0) (identical definitions, different code).

The "kane_test_tree_prescribed" cases prescribe the elbow as kane's
Sinusoid::new(0.7, 1.3) at t = 0.4: its q, v, a are set from that motion, and
its rows of tau and g are the drive force and the holding force kane reports
for the prescribed joint (kane's generalized gravity holds prescribed joints at
their position at t, with rate and acceleration zero, as Pinocchio's g does).

Coordinate conversion (Pinocchio -> kane), joint by joint, by name, as in
urdf_reference.py (whose state and acceleration conversions are reused):
- revolute, prismatic: the same scalar q, v, a, tau.
- continuous: Pinocchio's q is (cos t, sin t); kane's q is t.
- free flyer: Pinocchio's v = (R^T dp/dt, w_body), a = dv/dt; kane's
  u = (dp/dt world, w_body), so u_lin = R v_lin, du_lin/dt = R (a_lin + w x
  v_lin), du_ang/dt = a_ang.  The generalized force is dual to the velocity
  (power tau . v is the same in both): Pinocchio's force part is in the root
  link frame, so tau_lin(kane) = R tau_lin(Pinocchio); the torque part (body
  frame, about the root joint origin in both) is the same.

Output lines (';'-separated, floats as Python repr, which round-trips):
    case;<robot>;<base>;<gravity z>;<state index>   (t = 0.4)
    <joint name>;<q>;<u>;<du/dt>;<tau>;<g>
    end
with kane's joint coordinates (a prescribed joint has empty q, u, du/dt).

Run:  /work/venv-tools/bin/python scripts/pinocchio/rnea_reference.py
(pip install pin numpy).
"""

import os
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from urdf_reference import AMPLITUDE, OMEGA, T_PRESCRIBED, fmt, kane_udot, random_state  # noqa: E402

ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
DATA = os.path.join(ROOT, "tests", "data")
OUT = os.path.join(DATA, "rnea_reference.txt")

ROBOTS = [
    # (label, URDF path relative to tests/data, prescribed joint)
    ("panda", "urdf/panda/panda.urdf", None),
    ("ur5", "urdf/ur5/ur5.urdf", None),
    ("anymal_c", "urdf/anymal_c/anymal.urdf", None),
    ("talos_reduced", "urdf/example-robot-data/talos_data__talos_reduced.urdf", None),
    ("kane_test_tree", "urdf/kane_test_tree/kane_test_tree.urdf", None),
    ("kane_test_tree_prescribed", "urdf/kane_test_tree/kane_test_tree.urdf", "elbow"),
]
STATES = 3
GRAVITIES = [0.0, -9.81]


def kane_force(model, q, f):
    """A Pinocchio generalized force in kane's speeds, joint by joint."""
    out = {}
    for i in range(1, model.njoints):
        j = model.joints[i]
        name = model.names[i]
        iq, iv = j.idx_q, j.idx_v
        if j.shortname() == "JointModelFreeFlyer":
            x, y, z, w = q[iq + 3 : iq + 7]
            R = pin.Quaternion(w, x, y, z).toRotationMatrix()
            out[name] = list(R @ f[iv : iv + 3]) + list(f[iv + 3 : iv + 6])
        else:
            out[name] = list(f[iv : iv + j.nv])
    return out


def rel(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1.0)


def main():
    rng = np.random.default_rng(20261223)
    lines = [
        "# Pinocchio %s rnea and computeGeneralizedGravity reference for "
        "tests/inverse_dynamics_pinocchio.rs; written by "
        "scripts/pinocchio/rnea_reference.py (see its docstring for the "
        "coordinate conversion)." % pin.__version__
    ]
    worst_tau = worst_g = 0.0
    for label, relpath, prescribed in ROBOTS:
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
                    if prescribed is not None:
                        j = model.joints[model.getJointId(prescribed)]
                        wt = OMEGA * T_PRESCRIBED
                        q[j.idx_q] = AMPLITUDE * np.sin(wt)
                        v[j.idx_v] = AMPLITUDE * OMEGA * np.cos(wt)
                        a[j.idx_v] = -AMPLITUDE * OMEGA**2 * np.sin(wt)
                        kane[prescribed] = ([], [])
                    tau = pin.rnea(model, data, q, v, a).copy()
                    M = pin.crba(model, data, q).copy()
                    M = np.triu(M) + np.triu(M, 1).T
                    nle = pin.nonLinearEffects(model, data, q, v).copy()
                    e_tau = rel(M @ a + nle, tau)
                    gv = pin.computeGeneralizedGravity(model, data, q).copy()
                    g2 = pin.rnea(model, data, q, np.zeros(model.nv), np.zeros(model.nv)).copy()
                    e_g = rel(g2, gv)
                    worst_tau, worst_g = max(worst_tau, e_tau), max(worst_g, e_g)
                    assert e_tau < 1e-11, (label, base, g, s, e_tau)
                    assert e_g < 1e-13, (label, base, g, s, e_g)
                    udot = kane_udot(model, q, v, a)
                    ktau = kane_force(model, q, tau)
                    kg = kane_force(model, q, gv)
                    lines.append(f"case;{label};{base};{g!r};{s}")
                    for i in range(1, model.njoints):
                        name = model.names[i]
                        kq, ku = kane[name]
                        du = [] if name == prescribed else udot[name]
                        lines.append(
                            f"{name};{fmt(kq)};{fmt(ku)};{fmt(du)};{fmt(ktau[name])};{fmt(kg[name])}"
                        )
                    lines.append("end")
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(
        f"wrote {OUT}; largest |rnea - (M a + nle)| / max(|rnea|, 1) = {worst_tau:.2e}, "
        f"|g - rnea(q, 0, 0)| = {worst_g:.2e}"
    )


if __name__ == "__main__":
    main()
