#!/usr/bin/env python3
"""Pinocchio's frame Jacobians, frame bias accelerations, centre of mass
Jacobian and centroidal momentum matrix on real robots, for
tests/frames_pinocchio.rs.

Robots (URDFs vendored under tests/data/urdf): Panda, UR5, ANYmal C and
Talos (example-robot-data's talos_full_v2), fixed base and floating base
(Pinocchio's JointModelFreeFlyer named "root_joint", as kane's ROOT_JOINT),
STATES random states each. For every BODY frame (one per URDF link,
fixed-jointed links included) Pinocchio gives:

- computeFrameJacobian in LOCAL and LOCAL_WORLD_ALIGNED (rows: velocity of
  the frame origin, then angular velocity);
- getFrameClassicalAcceleration (LOCAL and LOCAL_WORLD_ALIGNED) after
  forwardKinematics(q, v, a0), a0 the acceleration that is kane's du/dt = 0
  (below): the bias acceleration;
- the frame placement oMf;
and for the model: centerOfMass, jacobianCenterOfMass, ccrba's Ag and
hg = Ag v, and the centroidal bias Ag a0 + dAg v (dccrba), cross-checked in
this script against computeCentroidalMomentumTimeVariation's dhg at a0 and
computeCentroidalMomentum's hg (to 1e-12 relative).

Free-flyer conversion (see urdf_reference.py): Pinocchio's v = (R^T dp/dt,
w_body), kane's u = (dp/dt, w_body), so v = T u with T = blockdiag(R^T, 1)
on the root's six columns and identity elsewhere; every Jacobian is written
as J_pin T (kane's columns). kane's du/dt = 0 means d^2p/dt^2 = 0 and
dw/dt = 0, that is Pinocchio's a0 = (-w_body x v_lin, 0) on the root and 0
elsewhere; every bias is Pinocchio's quantity at a = a0 (on a fixed base
a0 = 0: the classical acceleration at zero acceleration, and dAg v).

Output: tests/data/frames_pinocchio_reference.txt, ';'-separated, floats as
Python repr (round-trips), matrices row-major:
    case;<robot>;<base>;<state index>
    joint;<name>;<kane q values>;<kane u values>      (Pinocchio's joint order)
    columns;<name>:<nv>,...                          (the column blocks, by joint)
    frame;<link>;<origin 3>;<rotation 9>;<J LOCAL 6 x nv>;<J WORLD 6 x nv>;<bias LOCAL 6>;<bias WORLD 6>
    com;<position 3>;<J_com 3 x nv>
    centroidal;<Ag 6 x nv>;<hg 6>;<bias 6>
    end

Run:  /work/venv-tools/bin/python scripts/pinocchio/frames_reference.py
"""

import os
import sys

import numpy as np
import pinocchio as pin

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from urdf_reference import fmt, random_state  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
DATA = os.path.join(ROOT, "tests", "data")
OUT = os.path.join(DATA, "frames_pinocchio_reference.txt")
ROBOTS = [
    ("panda", "urdf/panda/panda.urdf"),
    ("ur5", "urdf/ur5/ur5.urdf"),
    ("anymal_c", "urdf/anymal_c/anymal.urdf"),
    ("talos", "urdf/example-robot-data/talos_data__talos_full_v2.urdf"),
]
STATES = 2
LOCAL, WORLD = pin.ReferenceFrame.LOCAL, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def conversion(model, q, v):
    """T (v = T u) and a0 (Pinocchio's acceleration at kane's du/dt = 0)."""
    T = np.eye(model.nv)
    a0 = np.zeros(model.nv)
    for i in range(1, model.njoints):
        j = model.joints[i]
        if j.shortname() == "JointModelFreeFlyer":
            x, y, z, w = q[j.idx_q + 3 : j.idx_q + 7]
            R = pin.Quaternion(w, x, y, z).toRotationMatrix()
            iv = j.idx_v
            T[iv : iv + 3, iv : iv + 3] = R.T
            a0[iv : iv + 3] = -np.cross(v[iv + 3 : iv + 6], v[iv : iv + 3])
    return T, a0


def flat(m):
    return fmt(np.asarray(m).reshape(-1))


def main():
    rng = np.random.default_rng(20261223)
    lines = [
        "# Pinocchio %s frame Jacobian, bias and centroidal reference for "
        "tests/frames_pinocchio.rs; written by scripts/pinocchio/frames_reference.py "
        "(see its docstring for the conventions)." % pin.__version__
    ]
    worst = 0.0
    for label, rel in ROBOTS:
        path = os.path.join(DATA, rel)
        for base in ["fixed", "floating"]:
            if base == "fixed":
                model = pin.buildModelFromUrdf(path)
            else:
                model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
            data = model.createData()
            for s in range(STATES):
                q, v, kane = random_state(model, rng)
                T, a0 = conversion(model, q, v)
                lines.append(f"case;{label};{base};{s}")
                blocks = []
                for i in range(1, model.njoints):
                    name = model.names[i]
                    kq, ku = kane[name]
                    lines.append(f"joint;{name};{fmt(kq)};{fmt(ku)}")
                    blocks.append(f"{name}:{model.joints[i].nv}")
                lines.append("columns;" + ",".join(blocks))
                pin.forwardKinematics(model, data, q, v, a0)
                pin.updateFramePlacements(model, data)
                pin.computeJointJacobians(model, data, q)
                for fid, frame in enumerate(model.frames):
                    if frame.type != pin.FrameType.BODY:
                        continue
                    jl = pin.computeFrameJacobian(model, data, q, fid, LOCAL)
                    jw = pin.computeFrameJacobian(model, data, q, fid, WORLD)
                    # Cross-check: the same Jacobian from the joint Jacobians.
                    jw2 = pin.getFrameJacobian(model, data, fid, WORLD)
                    assert np.max(np.abs(jw - jw2)) <= 1e-13 * max(1.0, np.max(np.abs(jw)))
                    bl = pin.getFrameClassicalAcceleration(model, data, fid, LOCAL).vector
                    bw = pin.getFrameClassicalAcceleration(model, data, fid, WORLD).vector
                    x = data.oMf[fid]
                    lines.append(
                        f"frame;{frame.name};{fmt(x.translation)};{flat(x.rotation)};"
                        f"{flat(jl @ T)};{flat(jw @ T)};{fmt(bl)};{fmt(bw)}"
                    )
                com = pin.centerOfMass(model, data, q)
                jc = pin.jacobianCenterOfMass(model, data, q)
                lines.append(f"com;{fmt(com)};{flat(jc @ T)}")
                ag = pin.ccrba(model, data, q, v).copy()
                dag = pin.dccrba(model, data, q, v).copy()
                hg = ag @ v
                bias = ag @ a0 + dag @ v
                pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a0)
                dhg = data.dhg.vector.copy()
                hg2 = pin.computeCentroidalMomentum(model, data, q, v).vector.copy()
                spread = max(
                    np.max(np.abs(dhg - bias)) / max(np.max(np.abs(bias)), 1.0),
                    np.max(np.abs(hg2 - hg)) / max(np.max(np.abs(hg)), 1.0),
                )
                worst = max(worst, spread)
                assert spread < 1e-12, (label, base, s, spread)
                lines.append(f"centroidal;{flat(ag @ T)};{fmt(hg)};{fmt(bias)}")
                lines.append("end")
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {OUT}; dccrba vs computeCentroidalMomentumTimeVariation spread {worst:.2e}")


if __name__ == "__main__":
    main()
