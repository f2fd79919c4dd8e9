#!/usr/bin/env python3
"""Check that the Pinocchio model of space_robot_aba.cpp is the SPACE_ROBOT.md problem:
compare its base accelerations (crba + rnea + 6x6 solve, arm motion prescribed) with
tests/data/space_robot_udot_reference.csv (independent Python reference).

Mapping: reference u1..u3 = inertial velocity of the satellite centre (= Pinocchio's
free-flyer origin), u4..u6 = body angular velocity.  Pinocchio's free-flyer velocity
is the spatial velocity in the local frame, so v_lin = R^T u_lin, v_ang = u_ang, and
the classical inertial acceleration is R (a_lin + w x v_lin)."""
import csv, math, os
import numpy as np
import pinocchio as pin

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
M, L = 5.0, 1.0
TY0, TZ0, WY, WZ = 20 * math.pi / 180, -10 * math.pi / 180, 1.5, 0.8

model = pin.Model()
base = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base")
model.appendBodyToJoint(base, pin.Inertia(M, np.zeros(3), np.diag([M / 150, 13 * M / 150, 13 * M / 150])), pin.SE3.Identity())
m = M / 4
Irod = np.diag([0, m / 12, m / 12])
jy = model.addJoint(base, pin.JointModelRY(), pin.SE3(np.eye(3), np.array([0.5, 0, 0])), "yellow")
model.appendBodyToJoint(jy, pin.Inertia(m, np.array([-0.5, 0, 0]), Irod), pin.SE3.Identity())
jz = model.addJoint(base, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array([-0.5, 0.1, 0])), "green")
model.appendBodyToJoint(jz, pin.Inertia(m, np.array([0.5, 0, 0]), Irod), pin.SE3.Identity())
model.gravity = pin.Motion.Zero()  # free floating in orbit: no gravity field in this problem
data = model.createData()

worst = 0.0
n = 0
with open(os.path.join(ROOT, "tests", "data", "space_robot_udot_reference.csv")) as f:
    for row in csv.DictReader(f):
        r = {k: float(v) for k, v in row.items()}
        t = r["t"]
        ty, tyd, tydd = TY0 * math.sin(WY * t), TY0 * WY * math.cos(WY * t), -TY0 * WY * WY * math.sin(WY * t)
        tz, tzd, tzdd = TZ0 * (1 - math.cos(WZ * t)), TZ0 * WZ * math.sin(WZ * t), TZ0 * WZ * WZ * math.cos(WZ * t)
        quat = np.array([r["qx"], r["qy"], r["qz"], r["qw"]])
        quat /= np.linalg.norm(quat)
        R = pin.Quaternion(quat[3], quat[0], quat[1], quat[2]).toRotationMatrix()
        ulin = np.array([r["u1"], r["u2"], r["u3"]])
        w = np.array([r["u4"], r["u5"], r["u6"]])
        q = np.concatenate([np.zeros(3), quat, [ty, tz]])
        vlin = R.T @ ulin
        v = np.concatenate([vlin, w, [tyd, tzd]])
        a0 = np.zeros(8); a0[6], a0[7] = tydd, tzdd
        Mfull = pin.crba(model, data, q)
        Mfull = np.triu(Mfull) + np.triu(Mfull, 1).T
        b = pin.rnea(model, data, q, v, a0)
        ab = np.linalg.solve(Mfull[:6, :6], -b[:6])
        du = np.concatenate([R @ (ab[:3] + np.cross(w, vlin)), ab[3:]])
        ref = np.array([r[f"du{i}"] for i in range(1, 7)])
        worst = max(worst, np.max(np.abs(du - ref)) / max(1.0, np.max(np.abs(ref))))
        n += 1
print(f"rows: {n}, max relative |du_pinocchio - du_reference| = {worst:.3e}")
