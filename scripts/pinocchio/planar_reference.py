#!/usr/bin/env python3
"""Reference mass matrix and du/dt of two models with a planar joint, by Pinocchio.

Writes tests/data/planar_pinocchio.txt, read by tests/joint_planar_reference.rs.

Models (built here with Pinocchio's own joint models, JointModelPlanar with
the normal z; the same numbers are typed into tests/planar/mod.rs):
- "planar_root": world -planar(placement P1)- puck -revolute(unaligned axis,
  placement P2)- arm.
- "planar_on_arm": world -RY- link -planar(placement P3)- slider, so the
  planar joint's parent moves (the across-joint terms with a moving parent).
Gravity g = (0.3, -9.81, 1.2) m/s^2 (in-plane and out-of-plane parts), zero
joint torque. du/dt by ABA, cross-checked in the script against CRBA and
M^-1 (tau - nle) to 1e-10 relative: two formulations, neither kane's.

Coordinates (Pinocchio -> kane): planar q = (x, y, cos t, sin t) -> kane
(x, y, t) with t = atan2(sin t, cos t); Pinocchio's planar v (the joint
velocity in the child frame: vx, vy, wz) is kane's u unchanged; revolute
q, v are the same scalars.

Output lines (';'-separated, floats as Python repr, which round-trips):
    case;<model>;<state index>
    q;<kane q>
    u;<kane u>
    udot;<du/dt>
    M;<mass matrix, row-major>
    end

Run:  pip install pin numpy && python3 scripts/pinocchio/planar_reference.py
"""

import os

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "tests", "data", "planar_pinocchio.txt")
G = np.array([0.3, -9.81, 1.2])
STATES = 3


def inertia(mass, com, i_c):
    return pin.Inertia(mass, np.array(com), np.array(i_c))


def placement(axis, angle, translation):
    r = pin.AngleAxis(angle, np.array(axis) / np.linalg.norm(axis)).toRotationMatrix()
    return pin.SE3(r, np.array(translation))


# Shared with tests/planar/mod.rs (typed there by hand).
PUCK = (2.0, [0.1, -0.05, 0.02], [[0.05, 0.004, -0.002], [0.004, 0.07, 0.003], [-0.002, 0.003, 0.09]])
ARM = (0.7, [0.15, 0.0, 0.01], [[0.002, 0.0, 0.0003], [0.0, 0.02, 0.0], [0.0003, 0.0, 0.021]])
LINK = (1.5, [0.2, 0.0, 0.0], [[0.01, 0.0, 0.0], [0.0, 0.03, 0.001], [0.0, 0.001, 0.03]])
SLIDER = (0.8, [0.05, 0.03, -0.02], [[0.006, 0.001, 0.0], [0.001, 0.008, -0.0005], [0.0, -0.0005, 0.01]])
P1 = ([0.3, -0.2, 1.0], 0.4, [0.2, -0.1, 0.3])
ARM_AXIS = [0.2, 1.0, 0.3]
P2 = ([1.0, 0.0, 0.0], 0.0, [0.3, 0.1, 0.05])
P3 = ([1.0, 0.5, 0.0], 0.7, [0.4, 0.0, 0.1])


def planar_root():
    m = pin.Model()
    j = m.addJoint(0, pin.JointModelPlanar(), placement(*P1), "table")
    m.appendBodyToJoint(j, inertia(*PUCK), pin.SE3.Identity())
    axis = np.array(ARM_AXIS) / np.linalg.norm(ARM_AXIS)
    k = m.addJoint(j, pin.JointModelRevoluteUnaligned(axis), placement(*P2), "hinge")
    m.appendBodyToJoint(k, inertia(*ARM), pin.SE3.Identity())
    return m


def planar_on_arm():
    m = pin.Model()
    j = m.addJoint(0, pin.JointModelRY(), pin.SE3.Identity(), "shoulder")
    m.appendBodyToJoint(j, inertia(*LINK), pin.SE3.Identity())
    k = m.addJoint(j, pin.JointModelPlanar(), placement(*P3), "table")
    m.appendBodyToJoint(k, inertia(*SLIDER), pin.SE3.Identity())
    return m


def state(model, rng):
    """Pinocchio (q, v) and kane (q, u)."""
    q, v, kq = [], [], []
    for jm in model.joints[1:]:
        if jm.shortname() == "JointModelPlanar":
            x, y, t = rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-3, 3)
            q += [x, y, np.cos(t), np.sin(t)]
            kq += [x, y, t]
            v += list(rng.uniform(-1.5, 1.5, 3))
        else:
            t = rng.uniform(-2, 2)
            q.append(t)
            kq.append(t)
            v.append(rng.uniform(-1.5, 1.5))
    return np.array(q), np.array(v), kq, list(v)


def main():
    rng = np.random.default_rng(19)
    lines = [
        "# Pinocchio %s planar-joint reference for tests/joint_planar_reference.rs; written by "
        "scripts/pinocchio/planar_reference.py (see its docstring)." % pin.__version__
    ]
    for name, build in [("planar_root", planar_root), ("planar_on_arm", planar_on_arm)]:
        model = build()
        model.gravity.linear = G
        data = model.createData()
        for s in range(STATES):
            q, v, kq, ku = state(model, rng)
            tau = np.zeros(model.nv)
            a = pin.aba(model, data, q, v, tau).copy()
            M = pin.crba(model, data, q).copy()
            M = np.triu(M) + np.triu(M, 1).T
            nle = pin.nonLinearEffects(model, data, q, v)
            a2 = np.linalg.solve(M, tau - nle)
            rel = np.max(np.abs(a - a2)) / max(1.0, np.max(np.abs(a)))
            assert rel < 1e-10, (name, s, rel)
            lines.append("case;%s;%d" % (name, s))
            lines.append("q;" + ";".join(repr(float(x)) for x in kq))
            lines.append("u;" + ";".join(repr(float(x)) for x in ku))
            lines.append("udot;" + ";".join(repr(float(x)) for x in a))
            lines.append("M;" + ";".join(repr(float(x)) for x in M.flatten()))
            lines.append("end")
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("wrote", os.path.normpath(OUT))


if __name__ == "__main__":
    main()
