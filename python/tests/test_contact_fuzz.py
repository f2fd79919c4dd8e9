"""Property test of the contact entry points over mutated real inputs (the
scene of test_contact_bits.py, ANYmal C's URDF with its collisions): each
call returns or raises ValueError / TypeError / a kane.Error; nothing else
(a Rust panic would surface as pyo3's PanicException, a BaseException, and
fail the test; a crash would end the interpreter)."""

import re

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import kane
from conftest import urdf_path
from test_contact_bits import contact_model
from test_fuzz import BAD_NUMBERS, SETTINGS, call, weird_float, weird_value

with open(urdf_path("anymal_c/anymal.urdf")) as f:
    ANYMAL = f.read()
SCENE = contact_model(False)
IMPACT_SCENE = contact_model(True)
LAW = kane.CompliantContact(1e5, 1.5, 0.3, 0.6, 1e-2)
# A real state of the scene (ball, box and arm in contact).
Q0 = np.array([0.0, 0.0, 0.098, 1, 0, 0, 0, 0.5, 0.2, 0.05, np.cos(0.05), np.sin(0.05), 0, 0,
               -0.55])
U0 = np.array([0.3, -0.1, 0.0, 0.5, 0.0, 1.0, 0.4, 0.0, -0.3, 0.0, 0.2, 0.0, -0.7])


def mutate(draw, base):
    """`base` with up to 3 entries replaced by weird floats."""
    v = np.array(base, dtype=float)
    for _ in range(draw(st.integers(0, 3))):
        v[draw(st.integers(0, len(v) - 1))] = draw(weird_float)
    return v


@SETTINGS
@given(st.lists(weird_float, min_size=5, max_size=5), st.booleans())
def test_compliant_contact_params(p, adjacent):
    c = call(kane.CompliantContact, *p, adjacent_bodies=adjacent)
    if c is not None:
        assert c.stiffness > 0 and c.exponent >= 1 and c.transition_speed > 0


@SETTINGS
@given(st.data())
def test_contacts_at_mutated_states(data):
    q = mutate(data.draw, Q0)
    u = mutate(data.draw, U0)
    r = call(SCENE.contacts, q, u, t=data.draw(weird_float))
    if r is not None:
        k = len(r["normal_force"])
        assert r["point"].shape == r["force"].shape == (k, 3)
        assert np.all(r["normal_force"] >= 0)
    call(SCENE.contacts, data.draw(weird_value), data.draw(weird_value))
    call(SCENE.udot, q, u)


@SETTINGS
@given(st.sampled_from(["sphere", "capsule", "box", "half_space", "cone"]),
       st.sampled_from([None, 0, 1, "b0", "nobody", -1, 2.5]),
       st.one_of(st.none(), weird_float), st.one_of(st.none(), weird_float),
       st.one_of(st.none(), weird_value), weird_value, weird_value,
       st.sampled_from(["spring", "impact", "bad"]), weird_float, weird_float, weird_float)
def test_builder_contact_calls(shape, body, radius, half_length, half_extents, position, quat,
                               limit_kind, a, lo, hi):
    b = kane.ModelBuilder()
    b.add_body("b0", 1.0, np.eye(3) * 0.1, joint="free")
    b.add_body("b1", 1.0, np.eye(3) * 0.1, parent=0, axis=(0, 1, 0))
    call(b.add_ground_plane, "ground", a)
    call(b.add_contact_geometry, "g", shape, body, radius=radius, half_length=half_length,
         half_extents=half_extents, pose=(position, quat))
    call(b.add_contact_geometry, "s", "sphere", body, radius=0.1)
    call(b.add_compliant_contact, LAW)
    if limit_kind == "spring":
        enf = call(kane.SpringDamperLimit, a, abs(a) if np.isfinite(a) else 0.0)
    elif limit_kind == "impact":
        enf = call(kane.ImpactLimit, a)
    else:
        enf = a
    call(b.add_joint_limit, body if body is not None else 1, lo, hi, enf)
    m = call(b.build)
    if m is not None:
        q = m.neutral_q()
        q[2] = 0.05
        call(m.udot, q, np.ones(m.nu))
        call(m.contacts, q, np.ones(m.nu))
        y0 = np.r_[q, np.ones(m.nu)]
        call(kane.simulate_with_impacts, m, y0, (0.0, 0.05),
             [kane.PointContact("b0", offset=0.1, restitution=0.5)], max_steps=500)


@SETTINGS
@given(st.data(), weird_float, weird_float, weird_float, weird_float, weird_float,
       st.sampled_from(["rk45", "dop853", "radau", "rk4", "?"]),
       st.sampled_from(["ball", "box", "arm", "nobody"]))
def test_simulate_with_impacts_options(data, t1, rest_speed, gap, rtol, restitution, method,
                                       body):
    y0 = np.r_[Q0, U0]
    y0[2] = 0.3
    y0 = mutate(data.draw, y0) if data.draw(st.booleans()) else y0
    if np.isfinite(t1):
        t1 = float(np.clip(t1, -0.05, 0.05))
    pc = call(kane.PointContact, body, point=data.draw(weird_value),
              normal=data.draw(weird_value), offset=data.draw(weird_float),
              restitution=restitution, friction=data.draw(weird_float))
    contacts = [pc] if pc is not None else data.draw(st.sampled_from([[], None, [1], "x"]))
    sol = call(kane.simulate_with_impacts, IMPACT_SCENE, y0, (0.0, t1), contacts,
               method=method, rtol=rtol, atol=1e-10, rest_speed=rest_speed,
               gap_tolerance=gap, event_time_tolerance=data.draw(weird_float),
               max_impacts=data.draw(st.integers(0, 5)), max_steps=2000)
    if sol is not None:
        assert sol.y.shape == (len(sol.t), 28)


@st.composite
def mutated_anymal(draw):
    """ANYmal C's URDF with numbers of its <collision> elements (and a few
    elsewhere) replaced by bad ones, or a collision duplicated or cut."""
    text = ANYMAL
    pattern = r'<collision>.*?</collision>'
    for _ in range(draw(st.integers(0, 4))):
        blocks = list(re.finditer(pattern, text, re.S))
        blk = draw(st.sampled_from(blocks))
        nums = list(re.finditer(r'"(-?[0-9.e+-]+(?: -?[0-9.e+-]+)*)"', blk.group(0)))
        if not nums:
            continue
        n = draw(st.sampled_from(nums))
        new = (blk.group(0)[: n.start()] + '"' + draw(st.sampled_from(BAD_NUMBERS)) + '"'
               + blk.group(0)[n.end():])
        text = text[: blk.start()] + new + text[blk.end():]
    kind = draw(st.sampled_from(["none", "duplicate", "delete", "truncate"]))
    blocks = list(re.finditer(pattern, text, re.S))
    if kind == "truncate":
        text = text[: draw(st.integers(0, len(text)))]
    elif kind != "none" and blocks:
        e = draw(st.sampled_from(blocks))
        piece = e.group(0) * 2 if kind == "duplicate" else ""
        text = text[: e.start()] + piece + text[e.end():]
    return text


@SETTINGS
@given(mutated_anymal(), st.sampled_from([None, 0.0, -0.2, float("nan")]),
       st.sampled_from([None, kane.SpringDamperLimit(50.0, 1.0), kane.ImpactLimit(0.2), 3]))
def test_load_urdf_with_contact(text, ground, limits):
    m = call(kane.load_urdf_string, text, base="floating", contact=LAW, ground_height=ground,
             joint_limits=limits)
    if m is not None:
        q, u = m.neutral_q(), np.zeros(m.nu)
        q[2] = -0.3
        r = call(m.contacts, q, u)
        assert r is None or r["point"].shape[1] == 3
        call(m.udot, q, u)
