#!/usr/bin/env python3
"""The crate's generic du/dt of the space robot at seeded random states.

Writes space_robot_udot_kane.json beside this file: the states (t, q, u) and
kane's du/dt there, computed by the crate's generic Kane core through its
Python package (``kane.models.space_robot().model.udot``, default
parameters). check.py compares the SymPy-generated C against these values.

Run with a Python that has the crate's package installed (maturin develop
--release in python/, see python/README.md), e.g.
    /work/wt/python-venv/bin/python scripts/sympy_codegen/kane_reference.py
"""

import json
import os

import numpy as np
import kane
import kane.models as km

HERE = os.path.dirname(os.path.abspath(__file__))
SEED = 20261224


def main():
    robot = km.space_robot()
    model = robot.model
    rng = np.random.default_rng(SEED)
    cases = []
    # The scenario's initial state, then random ones: t over the seed's
    # 300 s and beyond, unit quaternions, speeds of a few units, positions
    # at orbit scale (not read by the dynamics).
    y0 = robot.initial_state()
    states = [(0.0, y0[:7], y0[7:])]
    for k in range(24):
        t = float(rng.uniform(0.0, 300.0)) if k < 20 else float(rng.uniform(300.0, 5000.0))
        r = rng.uniform(-7e6, 7e6, size=3)
        qa = rng.normal(size=4)
        qa /= np.linalg.norm(qa)
        u = rng.uniform(-3.0, 3.0, size=6)
        states.append((t, np.concatenate([r, qa]), u))
    for t, q, u in states:
        du = model.udot(q, u, t)
        cases.append({"t": t, "q": [float(v) for v in q], "u": [float(v) for v in u],
                      "udot": [float(v) for v in du]})
    out = {
        "description": ("du/dt of the kane space robot (default parameters) by the crate's "
                        "generic Kane core, through kane.models.space_robot().model.udot; "
                        "written by scripts/sympy_codegen/kane_reference.py (seed %d). "
                        "Reference for check.py, which compares the SymPy-generated C "
                        "(space_robot_sympy.c) against it." % SEED),
        "kane_package": getattr(kane, "__version__", "unknown"),
        "params": robot.params,
        "layout": {"q": "x, y, z, qw, qx, qy, qz", "u": "u1..u3 (v_B, E), u4..u6 (omega_B, B)"},
        "cases": cases,
    }
    path = os.path.join(HERE, "space_robot_udot_kane.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print("wrote", path, "(%d cases)" % len(cases))


if __name__ == "__main__":
    main()
