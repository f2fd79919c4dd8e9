"""Property test of every Python entry point over mutated real inputs: each
call returns or raises ValueError / TypeError / a kane.Error; nothing else
(a Rust panic would surface as pyo3's PanicException, a BaseException, and
fail the test; a crash would end the interpreter)."""

import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import kane
from conftest import urdf_path

ALLOWED = (ValueError, TypeError, kane.Error)
SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])

with open(urdf_path("ur5/ur5.urdf")) as f:
    UR5 = f.read()
BAD_NUMBERS = ["nan", "inf", "-inf", "-1", "0", "1e308", "abc", "", "1 2", "-0"]
MODEL = kane.load_urdf_string(UR5)
SPACE = kane.models.space_robot()

weird_float = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, -1.0, 1e-300, 1e300]),
)
weird_value = st.one_of(
    weird_float,
    st.text(max_size=3),
    st.none(),
    st.lists(weird_float, max_size=10),
    st.integers(-3, 20).map(lambda n: np.full(max(n, 0), 0.5)),
    st.just(np.array([object()])),
    st.just(np.zeros((2, 3))),
)


def call(f, *a, **k):
    try:
        return f(*a, **k)
    except ALLOWED:
        return None


@st.composite
def mutated_urdf(draw):
    text = UR5
    numbers = list(re.finditer(r'"(-?[0-9.e+-]+(?: -?[0-9.e+-]+)*)"', text))
    for _ in range(draw(st.integers(0, 4))):
        m = draw(st.sampled_from(numbers))
        text = text[: m.start()] + '"' + draw(st.sampled_from(BAD_NUMBERS)) + '"' + text[m.end():]
        numbers = list(re.finditer(r'"(-?[0-9.e+-]+(?: -?[0-9.e+-]+)*)"', text))
    kind = draw(st.sampled_from(["none", "truncate", "duplicate", "delete"]))
    if kind == "truncate":
        text = text[: draw(st.integers(0, len(text)))]
    elif kind in ("duplicate", "delete"):
        elems = list(re.finditer(r"<(joint|link)\b.*?</\1>", text, re.S))
        e = draw(st.sampled_from(elems))
        piece = e.group(0) if kind == "duplicate" else ""
        text = text[: e.start()] + e.group(0) * (kind == "duplicate") + piece + text[e.end():]
    return text


@SETTINGS
@given(mutated_urdf(), st.sampled_from(["fixed", "floating", "other"]),
       st.sampled_from(["reject", "ignore", "damping", "x"]))
def test_load_urdf_string(text, base, jd):
    m = call(kane.load_urdf_string, text, base=base, joint_dynamics=jd)
    if m is not None:
        q, u = m.neutral_q(), np.zeros(m.nu)
        r = call(m.udot, q, u)
        assert r is None or r.shape == (m.nu,)


@SETTINGS
@given(weird_value, weird_value, weird_float, weird_value)
def test_model_calls(q, u, t, tau):
    m = MODEL
    for f, args in [
        (m.udot, (q, u)), (m.qdot, (q, u)), (m.mass_matrix, (q,)),
        (m.kinetic_energy, (q, u)), (m.drive_forces, (q, u)),
        (m.normalize_quaternions, (q,)),
    ]:
        call(f, *args)
    call(m.udot, q, u, t=t, tau=tau)
    call(m.rhs, t, q, tau)
    call(m.udot_batch, q, u, T=tau, TAU=tau)
    call(m.udot_batch, np.atleast_2d(np.asarray(q, dtype=object)), u)
    call(m.q_slice, str(q)[:5])


@SETTINGS
@given(st.lists(weird_float, min_size=6, max_size=6))
def test_space_robot_params(p):
    r = call(kane.models.space_robot, *p)
    if r is not None:
        call(r.model.udot, r.initial_state()[:7], r.initial_state()[7:], t=1.0)


@SETTINGS
@given(weird_float, weird_float, weird_float, st.sampled_from(["rk45", "dop853", "radau", "rk4", "?"]),
       weird_float, weird_value, st.sampled_from(["finite_difference", "exact", "?", "", 3, None]),
       st.sampled_from(["scipy", "hairer_wanner", "Scipy", "", 0, None]))
def test_simulate(t1, rtol, atol, method, dt, t_eval, jacobian, newton):
    y0 = SPACE.initial_state()
    if np.isfinite(t1):
        t1 = float(np.clip(t1, -0.2, 0.2))
    call(kane.simulate, SPACE.model, y0, (0.0, t1), t_eval=t_eval, method=method,
         rtol=rtol, atol=atol, dt=dt, max_steps=2000, jacobian=jacobian, newton=newton)


@SETTINGS
@given(st.text(max_size=4), weird_float, weird_value, weird_value,
       st.sampled_from(["revolute", "prismatic", "free", "spherical", "fixed", "?"]),
       weird_value, weird_value, st.sampled_from([None, 0, 5, "b0", -1]),
       st.sampled_from([None, kane.Sinusoid(float("nan"), 1.0), kane.Constant(0.1),
                        kane.Polynomial([]), kane.OneMinusCos(1.0, float("inf")), 3]))
def test_builder(name, mass, inertia, com, joint, axis, placement, parent, motion):
    b = kane.ModelBuilder()
    b.add_body("b0", 1.0, np.eye(3) * 0.1, axis=(0, 0, 1))
    call(b.add_body, name, mass, inertia, center_of_mass=com, joint=joint, axis=axis,
         parent=parent, parent_placement=(placement, (1, 0, 0, 0)), motion=motion)
    call(b.add_gravity, axis)
    call(b.add_spring_damper, parent if parent is not None else 0, mass, damping=mass)
    call(b.add_body_load, 0, force=com, point=axis, torque=inertia)
    m = call(b.build)
    if m is not None:
        call(m.udot, m.neutral_q(), np.zeros(m.nu), t=1.0)
        call(m.mass_matrix, m.neutral_q())
