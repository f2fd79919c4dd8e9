"""The Python calls equal the Rust crate's, bit for bit.

The reference (data/rust_reference.json) is written by the Rust crate itself:
`cargo run --release --example python_reference` (examples/python_reference.rs),
the same models built through the Rust API, du/dt and M at the same states.
"""

import json
import os

import numpy as np
import pytest

import kane
from conftest import DATA, REPO

with open(os.path.join(DATA, "rust_reference.json")) as f:
    REF = json.load(f)


def bits(values):
    return np.array([int(h, 16) for h in values], dtype=np.uint64).view(np.float64)


def same_bits(a, b):
    a = np.ascontiguousarray(a, dtype=np.float64).ravel()
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def check_states(model, states):
    for s in states:
        q, u, t = bits(s["q"]), bits(s["u"]), bits([s["t"]])[0]
        tau = None if s["tau"] is None else bits(s["tau"])
        got = model.udot(q, u, t=t, tau=tau)
        assert same_bits(got, bits(s["udot"])), (got, bits(s["udot"]))
        assert same_bits(model.mass_matrix(q, t=t), bits(s["mass_matrix"]))
        # The batch gives the same bits.
        T = np.array([t])
        TAU = None if tau is None else tau[None, :]
        batch = model.udot_batch(q[None, :], u[None, :], T=T, TAU=TAU)
        assert same_bits(batch[0], bits(s["udot"]))


@pytest.mark.parametrize(
    "case", ["panda_fixed", "panda_floating", "ur5_fixed", "anymal_c_floating"]
)
def test_urdf_models(case):
    c = REF[case]
    m = kane.load_urdf(
        os.path.join(REPO, c["urdf"]),
        base=c["base"],
        gravity=c["gravity"],
        joint_dynamics=c["joint_dynamics"],
        mimic=c["mimic"],
    )
    check_states(m, c["states"])


def builder_model():
    """The model of examples/python_reference.rs `builder_model`, call for call."""
    b = kane.ModelBuilder()
    l1 = b.add_body(
        "link1",
        1.5,
        [[0.02, 0.001, 0.0], [0.001, 0.03, 0.0], [0.0, 0.0, 0.04]],
        center_of_mass=(0.1, 0.0, -0.2),
        joint="revolute",
        joint_name="hinge1",
        axis=(0.0, 1.0, 0.0),
    )
    l2 = b.add_body(
        "link2",
        0.8,
        np.diag([0.01, 0.01, 0.005]),
        center_of_mass=(0.0, 0.0, -0.3),
        parent=l1,
        joint="revolute",
        joint_name="hinge2",
        axis=(1.0, 0.0, 0.0),
        parent_placement=((0.0, 0.0, -0.5), (1.0, 0.0, 0.0, 0.0)),
    )
    b.add_body(
        "slider",
        0.3,
        None,
        parent="link2",
        joint="prismatic",
        joint_name="slide",
        axis=(0.0, 0.0, 1.0),
        parent_placement=((0.1, 0.0, 0.0), (np.cos(0.2), 0.0, np.sin(0.2), 0.0)),
        motion=kane.Sinusoid(0.1, 2.0, phase=0.3, offset=0.05),
    )
    b.add_gravity((0.0, 0.0, -9.81))
    b.add_spring_damper(l2, 3.0, damping=0.2, rest=0.1)
    b.add_body_load(l1, force=(1.0, 0.0, 0.5), point=(0.1, 0.0, 0.0), torque=(0.0, 0.2, 0.0))
    return b.build()


def test_builder_model():
    check_states(builder_model(), REF["builder"]["states"])


def test_space_robot_model():
    check_states(kane.models.space_robot().model, REF["space_robot"]["states"])
