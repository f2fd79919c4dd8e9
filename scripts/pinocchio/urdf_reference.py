#!/usr/bin/env python3
"""Reference du/dt of the vendored URDF robots, computed by Pinocchio.

Writes tests/data/urdf_udot_reference.txt, read by tests/urdf_robots.rs.

For each robot (tests/data/urdf/*), fixed base and floating base (Pinocchio's
JointModelFreeFlyer named "root_joint", as kane's ROOT_JOINT), zero gravity
and g = (0, 0, -9.81) m/s^2, a few random states: Pinocchio parses the URDF
itself (urdfdom) and computes the forward dynamics by ABA with zero joint
torque (or, for "panda_damped", the viscous damping torque -damping * v). The
ABA result is cross-checked in the script against CRBA + Cholesky (M^-1 (tau
- nle)) to 1e-9 relative, so the reference is two formulations that agree,
neither of them kane's.

Coordinate conversion (Pinocchio -> kane), joint by joint, by name:
- revolute, prismatic: the same scalar q, v, a.
- continuous: Pinocchio's q is (cos t, sin t) (JointModelRUB*); kane's q is
  the angle t = atan2(sin, cos); v and a are the same.
- free flyer: Pinocchio q = (p, quaternion x y z w), v = (R^T dp/dt, w_body),
  a = dv/dt (both parts in the root link frame).  kane q = (p, quaternion
  w x y z), u = (dp/dt in world components, w_body), so
      u_lin    = R v_lin,
      du_lin   = d^2p/dt^2 = R (a_lin + w_body x v_lin),
      du_ang   = a_ang,
  with R the root link's orientation (body -> world). The derivation:
  v_lin = R^T dp/dt  =>  dv_lin/dt = -w x v_lin + R^T d^2p/dt^2.

Output lines (';'-separated, floats as Python repr, which round-trips):
    case;<robot>;<base>;<gravity z>;<state index>   (t = T_PRESCRIBED)
    <joint name>;<q values>;<u values>;<du/dt values>
    end
with kane's joint coordinates.  Mimic joints are loaded as independent joints
(Pinocchio's default; kane's MimicJoints::Independent).

Run:  pip install pin numpy && python3 scripts/pinocchio/urdf_reference.py
"""

import os

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
DATA = os.path.join(ROOT, "tests", "data")
OUT = os.path.join(DATA, "urdf_udot_reference.txt")

ROBOTS = [
    # (label, URDF path relative to tests/data, damping applied, prescribed)
    ("kane_test_tree", "urdf/kane_test_tree/kane_test_tree.urdf", False, None),
    ("panda", "urdf/panda/panda.urdf", False, None),
    ("anymal_c", "urdf/anymal_c/anymal.urdf", False, None),
    ("panda_damped", "urdf/panda/panda.urdf", True, None),
    ("kane_test_tree_prescribed", "urdf/kane_test_tree/kane_test_tree.urdf", False, "elbow"),
]
# The prescribed joint follows kane's Sinusoid::new(AMPLITUDE, OMEGA),
# evaluated at T_PRESCRIBED: q = A sin(w t), dq/dt = A w cos(w t),
# d2q/dt2 = -A w^2 sin(w t).  Its acceleration is imposed and the others
# solved from the partitioned CRBA system M_oo a_o = tau_o - nle_o - M_op a_p.
AMPLITUDE, OMEGA, T_PRESCRIBED = 0.7, 1.3, 0.4
STATES = 3
GRAVITIES = [0.0, -9.81]


def joint_dampings(path):
    """Joint name -> <dynamics damping>, read directly from the XML."""
    import xml.etree.ElementTree as ET

    out = {}
    for j in ET.parse(path).getroot().findall("joint"):
        d = j.find("dynamics")
        out[j.get("name")] = float(d.get("damping", "0")) if d is not None else 0.0
    return out


def random_state(model, rng):
    """Random Pinocchio (q, v) and the same state in kane's coordinates."""
    q = np.zeros(model.nq)
    v = np.zeros(model.nv)
    kane = {}
    for i in range(1, model.njoints):
        j = model.joints[i]
        name = model.names[i]
        iq, iv, short = j.idx_q, j.idx_v, j.shortname()
        if short == "JointModelFreeFlyer":
            p = rng.uniform(-1.0, 1.0, 3)
            quat = rng.normal(size=4)
            quat /= np.linalg.norm(quat)  # (w, x, y, z)
            vl = rng.uniform(-1.0, 1.0, 3)
            w = rng.uniform(-1.0, 1.0, 3)
            q[iq : iq + 3] = p
            q[iq + 3 : iq + 7] = [quat[1], quat[2], quat[3], quat[0]]
            v[iv : iv + 3] = vl
            v[iv + 3 : iv + 6] = w
            R = pin.Quaternion(quat[0], quat[1], quat[2], quat[3]).toRotationMatrix()
            kane[name] = (list(p) + list(quat), list(R @ vl) + list(w))
        elif short.startswith("JointModelRUB"):
            t = rng.uniform(-np.pi, np.pi)
            q[iq : iq + 2] = [np.cos(t), np.sin(t)]
            v[iv] = rng.uniform(-1.0, 1.0)
            kane[name] = ([t], [v[iv]])
        elif j.nq == 1 and j.nv == 1:
            prismatic = "Prismatic" in short or short.startswith("JointModelP")
            x = rng.uniform(-0.1, 0.1) if prismatic else rng.uniform(-np.pi, np.pi)
            q[iq] = x
            v[iv] = rng.uniform(-1.0, 1.0)
            kane[name] = ([x], [v[iv]])
        else:
            raise SystemExit(f"joint {name}: unexpected Pinocchio joint {short}")
    return q, v, kane


def kane_udot(model, q, v, a):
    """Pinocchio's a = dv/dt in kane's du/dt, joint by joint."""
    out = {}
    for i in range(1, model.njoints):
        j = model.joints[i]
        name = model.names[i]
        iq, iv, short = j.idx_q, j.idx_v, j.shortname()
        if short == "JointModelFreeFlyer":
            x, y, z, w = q[iq + 3 : iq + 7]
            R = pin.Quaternion(w, x, y, z).toRotationMatrix()
            vl, om = v[iv : iv + 3], v[iv + 3 : iv + 6]
            al, aa = a[iv : iv + 3], a[iv + 3 : iv + 6]
            out[name] = list(R @ (al + np.cross(om, vl))) + list(aa)
        else:
            out[name] = [a[iv]]
    return out


def fmt(xs):
    return " ".join(repr(float(x)) for x in xs)


def main():
    rng = np.random.default_rng(20261216)
    lines = [
        "# Pinocchio %s ABA reference for tests/urdf_robots.rs; written by "
        "scripts/pinocchio/urdf_reference.py (see its docstring for the "
        "coordinate conversion)." % pin.__version__
    ]
    worst = 0.0
    for label, rel, damped, prescribed in ROBOTS:
        path = os.path.join(DATA, rel)
        damping = joint_dampings(path)
        for base in ["fixed", "floating"]:
            if damped and base == "floating":
                continue
            if base == "fixed":
                model = pin.buildModelFromUrdf(path)
            else:
                model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
            data = model.createData()
            for g in GRAVITIES:
                if damped and g == 0.0:
                    continue
                model.gravity.linear = np.array([0.0, 0.0, g])
                for s in range(STATES):
                    q, v, kane = random_state(model, rng)
                    tau = np.zeros(model.nv)
                    if damped:
                        for i in range(1, model.njoints):
                            j = model.joints[i]
                            if j.nv == 1:
                                tau[j.idx_v] = -damping[model.names[i]] * v[j.idx_v]
                    if prescribed is not None:
                        j = model.joints[model.getJointId(prescribed)]
                        wt = OMEGA * T_PRESCRIBED
                        qp = AMPLITUDE * np.sin(wt)
                        q[j.idx_q] = qp
                        v[j.idx_v] = AMPLITUDE * OMEGA * np.cos(wt)
                        ap = -AMPLITUDE * OMEGA**2 * np.sin(wt)
                        kane[prescribed] = ([], [])
                    M = pin.crba(model, data, q).copy()
                    M = np.triu(M) + np.triu(M, 1).T
                    nle = pin.nonLinearEffects(model, data, q, v).copy()
                    if prescribed is None:
                        a = pin.aba(model, data, q, v, tau).copy()
                        # Independent cross-check: CRBA + Cholesky.
                        a2 = np.linalg.solve(M, tau - nle)
                    else:
                        p = j.idx_v
                        o = [k for k in range(model.nv) if k != p]
                        a = np.zeros(model.nv)
                        a[p] = ap
                        a[o] = np.linalg.solve(M[np.ix_(o, o)], (tau - nle)[o] - M[o, p] * ap)
                        # Cross-check: ABA with the drive torque that
                        # produces the prescribed acceleration.
                        tau2 = tau.copy()
                        tau2[p] = M[p] @ a + nle[p]
                        a2 = pin.aba(model, data, q, v, tau2).copy()
                    rel_err = np.max(np.abs(a - a2)) / np.max(np.abs(a))
                    worst = max(worst, rel_err)
                    assert rel_err < 1e-9, (label, base, g, s, rel_err)
                    udot = kane_udot(model, q, v, a)
                    lines.append(f"case;{label};{base};{g!r};{s}")
                    for i in range(1, model.njoints):
                        name = model.names[i]
                        kq, ku = kane[name]
                        # A prescribed joint has no q, u, du/dt in kane.
                        du = [] if name == prescribed else udot[name]
                        lines.append(f"{name};{fmt(kq)};{fmt(ku)};{fmt(du)}")
                    lines.append("end")
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {OUT}; largest |ABA - CRBA solve| / |ABA| = {worst:.2e}")


if __name__ == "__main__":
    main()
