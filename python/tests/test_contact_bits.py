"""The contact calls equal the Rust crate's, bit for bit: du/dt and the
contact reports of a scene with compliant contact (sphere, box and capsule
on a ground plane) and a spring-damper joint limit, and a run with rigid
impacts at a point contact and an impact joint limit.

The reference (data/rust_reference.json, key "contact") is written by the
Rust crate: `cargo run --release --example python_reference`
(examples/python_reference.rs, `contact_model` and `contact_case`), the
same scene built through the Rust API call for call.
"""

import json
import os

import numpy as np

import kane
from conftest import DATA
from test_rust_bits import bits, same_bits

with open(os.path.join(DATA, "rust_reference.json")) as f:
    REF = json.load(f)["contact"]

IDENTITY = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))


def contact_model(impact_limit):
    """examples/python_reference.rs `contact_model`, call for call."""
    b = kane.ModelBuilder()
    b.add_body("ball", 0.5, np.diag([0.002, 0.002, 0.002]), joint="free")
    b.add_body("box", 1.0, np.diag([0.004, 0.004, 0.006]), joint="free")
    b.add_body("arm", 0.7, np.diag([0.01, 0.01, 0.002]), center_of_mass=(0.0, 0.0, -0.25),
               joint="revolute", axis=(0.0, 1.0, 0.0),
               parent_placement=((0.0, 1.0, 0.6), (1.0, 0.0, 0.0, 0.0)))
    b.add_gravity((0.0, 0.0, -9.81))
    assert b.add_ground_plane("ground", 0.0) == 0
    b.add_contact_geometry("ball", "sphere", body="ball", radius=0.1)
    b.add_contact_geometry("box", "box", body="box", half_extents=(0.1, 0.1, 0.05),
                           pose=IDENTITY)
    b.add_contact_geometry("arm", "capsule", body="arm", radius=0.05, half_length=0.2,
                           pose=((0.0, 0.0, -0.25), (1.0, 0.0, 0.0, 0.0)))
    b.add_compliant_contact(kane.CompliantContact(1e5, exponent=1.5, dissipation=0.3,
                                                  friction=0.6, transition_speed=1e-2))
    limit = kane.ImpactLimit(0.6) if impact_limit else kane.SpringDamperLimit(200.0, 1.5)
    b.add_joint_limit("arm", -0.5, 0.5, limit)
    return b.build()


def test_udot_and_reports_equal_rust():
    m = contact_model(False)
    assert m.contact_geometry_names == ["ground", "ball", "box", "arm"]
    for s in REF["states"]:
        q, u = bits(s["q"]), bits(s["u"])
        tau = None if s["tau"] is None else bits(s["tau"])
        assert same_bits(m.udot(q, u, tau=tau), bits(s["udot"]))
        c = m.contacts(q, u)
        k = len(s["geometry_a"])
        assert k > 0
        assert c["point"].shape == (k, 3)
        for key in ("point", "normal", "force"):
            assert same_bits(c[key], bits(s[key])), key
        assert same_bits(c["normal_force"], bits(s["normal_force"]))
        assert c["geometry_a"].tolist() == s["geometry_a"]
        assert c["geometry_b"].tolist() == s["geometry_b"]


def test_impact_run_equals_rust():
    r = REF["impacts"]
    m = contact_model(True)
    assert m.impact_limits == [("arm_joint", -0.5, 0.5)]
    ball = kane.PointContact("ball", point=(0, 0, 0), normal=(0, 0, 1), offset=0.1,
                             restitution=0.7, friction=0.2)
    sol = kane.simulate_with_impacts(m, bits(r["y0"]), (0.0, r["t_end"]), [ball],
                                     method="rk45", rtol=1e-9, atol=1e-11)
    assert same_bits(sol.t, bits(r["t"]))
    assert same_bits(sol.y_final, bits(r["y_final"]))
    assert same_bits(sol.impact_times, bits(r["impact_times"]))
    names = {"contact": "Contact", "lower_limit": "LowerLimit", "upper_limit": "UpperLimit"}
    got = [f"{names[k]}({i})" for k, i in (imp["trigger"] for imp in sol.impacts)]
    assert got == r["triggers"]
