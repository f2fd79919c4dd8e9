"""kane's du/dt and mass matrix against Pinocchio on real robots (UR5, Panda,
ANYmal C; fixed and floating base; gravity and joint torques), to 1e-10.

Two checks: the committed reference data/pinocchio_reference.json (written by
python/scripts/pinocchio_reference.py with Pinocchio; always runs), and the
same comparison live against the `pinocchio` package when it is importable
(skipped with a message otherwise).
"""

import importlib.util
import json
import os

import numpy as np
import pytest

import kane
from conftest import DATA, HERE, urdf_path

TOL = 1e-10

with open(os.path.join(DATA, "pinocchio_reference.json")) as f:
    REF = json.load(f)

_models = {}


def model(rel, base):
    key = (rel, base)
    if key not in _models:
        _models[key] = kane.load_urdf(
            urdf_path(rel), base=base, gravity=REF["gravity"],
            joint_dynamics="ignore", mimic="independent",
        )
    return _models[key]


def kane_vectors(m, state):
    """q, u, tau, expected du/dt in kane's order, and the permutation of
    Pinocchio's speed order into kane's."""
    q = np.zeros(m.nq)
    u, tau, udot = np.zeros(m.nu), np.zeros(m.nu), np.zeros(m.nu)
    perm = np.zeros(m.nu, dtype=int)
    for name, values in state["q"].items():
        q[m.q_slice(name)] = values
        su = m.u_slice(name)
        u[su] = state["u"][name]
        tau[su] = state["tau"][name]
        udot[su] = state["udot"][name]
        start, nv = state["v_index"][name]
        perm[su] = np.arange(start, start + nv)
    M = np.array(state["mass_matrix"])[np.ix_(perm, perm)]
    return q, u, tau, udot, M


def compare(m, state):
    q, u, tau, udot, M = kane_vectors(m, state)
    got = m.udot(q, u, tau=tau)
    e_udot = np.max(np.abs(got - udot)) / max(1.0, np.max(np.abs(udot)))
    e_m = np.max(np.abs(m.mass_matrix(q) - M)) / max(1.0, np.max(np.abs(M)))
    return e_udot, e_m


CASES = [(c["robot"], c["base"], i) for c in REF["cases"] for i in range(len(c["states"]))]


@pytest.mark.parametrize("robot,base,i", CASES)
def test_committed_reference(robot, base, i):
    case = next(c for c in REF["cases"] if c["robot"] == robot and c["base"] == base)
    e_udot, e_m = compare(model(case["urdf"], base), case["states"][i])
    assert e_udot <= TOL, f"{robot} {base}: du/dt differs from pin.aba by {e_udot:.2e}"
    assert e_m <= TOL, f"{robot} {base}: M differs from pin.crba by {e_m:.2e}"


def _script():
    spec = importlib.util.spec_from_file_location(
        "pinocchio_reference", os.path.join(HERE, "..", "scripts", "pinocchio_reference.py")
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("robot,rel", [("ur5", "ur5/ur5.urdf"), ("panda", "panda/panda.urdf"),
                                       ("anymal_c", "anymal_c/anymal.urdf")])
@pytest.mark.parametrize("base", ["fixed", "floating"])
def test_live_pinocchio(robot, rel, base):
    try:
        import pinocchio as pin  # noqa: F401
    except ImportError:
        pytest.skip("pinocchio is not installed (pip install pin): the live comparison "
                    "is skipped; the committed reference still checks kane against it")
    s = _script()
    pm = s.build(urdf_path(rel), base)
    data = pm.createData()
    rng = np.random.default_rng(7)
    m = model(rel, base)
    for _ in range(5):
        q, v, tau, T, kq, ku, ktau, vidx = s.random_state(pm, rng)
        a = pin.aba(pm, data, q, v, tau).copy()
        Mp = pin.crba(pm, data, q).copy()
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        state = {"q": kq, "u": ku, "tau": ktau, "udot": s.kane_udot(pm, q, v, a),
                 "v_index": vidx, "mass_matrix": (T.T @ Mp @ T).tolist()}
        e_udot, e_m = compare(m, state)
        assert e_udot <= TOL and e_m <= TOL, (e_udot, e_m)
