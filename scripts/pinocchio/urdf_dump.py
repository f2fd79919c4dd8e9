#!/usr/bin/env python3
"""Dump the Pinocchio models of the vendored URDF robots for the C++ timing.

Pinocchio's own URDF parser (Python bindings, urdfdom) builds each model; this
script writes, per robot and base, a plain text file that
urdf_robots_timing.cpp turns back into the same pinocchio::Model with
addJoint / appendBodyToJoint (so the C++ needs neither urdfdom nor the
parser library, and the header-only -march=native build shares no Model
layout with a precompiled library).  Each file also holds one random state
(q, v) and Pinocchio's ABA result there, which the C++ program checks before
timing.  Zero gravity, as in benches/robots.rs.

Format (whitespace-separated):
    nq nv njoints-1
    per joint:  name parent type [axis x y z] placement(R row-major 9, p 3)
                mass lever(3) inertia(xx xy yy xz yz zz)
    q (nq values), v (nv values), aba (nv values)

Run: python3 scripts/pinocchio/urdf_dump.py [OUT_DIR]   (default /tmp)
"""

import os
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.abspath(os.path.join(HERE, "..", "..", "tests", "data", "urdf"))
ROBOTS = [
    ("panda", "panda/panda.urdf"),
    ("anymal_c", "anymal_c/anymal.urdf"),
    ("kane_test_tree", "kane_test_tree/kane_test_tree.urdf"),
    # Last, so that the states drawn for the robots before it stay as they were.
    ("ur5", "ur5/ur5.urdf"),
]
AXIS_TYPES = {
    "JointModelRevoluteUnaligned",
    "JointModelPrismaticUnaligned",
    "JointModelRevoluteUnboundedUnaligned",
}


def g(x):
    return " ".join(repr(float(v)) for v in np.asarray(x).ravel())


def dump(path, base, f, rng):
    """Writes the dump of the URDF at `path` on a `base` ("fixed" or
    "floating") to the file `f`, with a state from `rng`; returns (nq, nv)."""
    if base == "fixed":
        model = pin.buildModelFromUrdf(path)
    else:
        model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    model.gravity.linear = np.zeros(3)
    data = model.createData()
    lines = [f"{model.nq} {model.nv} {model.njoints - 1}"]
    for i in range(1, model.njoints):
        j = model.joints[i]
        short = j.shortname()
        axis = ""
        if short in AXIS_TYPES:
            axis = " " + g(j.extract().axis)
        M = model.jointPlacements[i]
        I = model.inertias[i]
        s = I.inertia  # 3x3 about the com
        lines.append(
            f"{model.names[i]} {model.parents[i]} {short}{axis} {g(M.rotation)} {g(M.translation)} "
            f"{I.mass!r} {g(I.lever)} {g([s[0,0], s[0,1], s[1,1], s[0,2], s[1,2], s[2,2]])}"
        )
    q = pin.integrate(model, pin.neutral(model), rng.uniform(-1, 1, model.nv))
    v = rng.uniform(-1, 1, model.nv)
    a = pin.aba(model, data, q, v, np.zeros(model.nv))
    lines += [g(q), g(v), g(a)]
    with open(f, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return model.nq, model.nv


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "/tmp"
    rng = np.random.default_rng(7)
    for label, rel in ROBOTS:
        for base in ["fixed", "floating"]:
            f = os.path.join(out, f"pin_{label}_{base}.txt")
            nq, nv = dump(os.path.join(DATA, rel), base, f, rng)
            print(f"wrote {f} (nq {nq}, nv {nv})")


if __name__ == "__main__":
    main()
