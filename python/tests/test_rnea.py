"""kane.rnea, kane.inverse_dynamics and kane.generalized_gravity: the O(n)
recursive Newton-Euler inverse dynamics from numpy arrays.

Checked against the library's forward dynamics (model.udot with tau, the
inverse identity), the mass matrix (linearity in du/dt), Pinocchio's rnea
where Pinocchio is installed, and fuzzed with mutated inputs: every call
returns or raises ValueError / TypeError / kane.Error, never anything else.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import kane
from conftest import urdf_path

ALLOWED = (ValueError, TypeError, kane.Error)


def load(rel, base="fixed", gravity=(0.0, 0.0, -9.81)):
    return kane.load_urdf(urdf_path(rel), base=base, gravity=gravity,
                          joint_dynamics="ignore", mimic="independent")


MODELS = {
    "panda_fixed": load("panda/panda.urdf"),
    "panda_floating": load("panda/panda.urdf", base="floating"),
    "anymal_floating": load("anymal_c/anymal.urdf", base="floating"),
    "ur5_fixed": load("ur5/ur5.urdf"),
}


def state(model, seed):
    rng = np.random.default_rng(seed)
    q = model.normalize_quaternions(model.neutral_q() + rng.uniform(-0.5, 0.5, model.nq))
    u = rng.uniform(-1.0, 1.0, model.nu)
    a = rng.uniform(-1.0, 1.0, model.nu)
    return q, u, a


@pytest.mark.parametrize("name", sorted(MODELS))
def test_rnea_inverts_udot(name):
    model = MODELS[name]
    for seed in range(3):
        q, u, a = state(model, seed)
        tau = kane.rnea(model, q, u, a, t=0.3)
        assert tau.shape == (model.nu,) and tau.dtype == np.float64
        back = model.udot(q, u, t=0.3, tau=tau)
        m = model.mass_matrix(q, t=0.3)
        # Relative to the size of M du/dt (a backward-stable solve).
        scale = 1.0 + np.abs(m).sum(axis=1).max() * np.abs(a).max()
        assert np.abs(m @ (back - a)).max() <= 1e-12 * scale
        # And the other way round: applied tau, then the inverse.
        tau2 = np.linspace(-5.0, 5.0, model.nu)
        ud = model.udot(q, u, t=0.3, tau=tau2)
        assert np.allclose(kane.rnea(model, q, u, ud, t=0.3), tau2, rtol=0, atol=1e-10 * scale)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_rnea_is_affine_in_udot_with_the_mass_matrix(name):
    model = MODELS[name]
    q, u, a = state(model, 7)
    m = model.mass_matrix(q)
    lin = kane.rnea(model, q, u, a) - kane.rnea(model, q, u, np.zeros(model.nu))
    assert np.allclose(lin, m @ a, rtol=0, atol=1e-12 * (1.0 + np.abs(m).max()))


@pytest.mark.parametrize("name", sorted(MODELS))
def test_generalized_gravity(name):
    model = MODELS[name]
    q, _, _ = state(model, 3)
    zeros = np.zeros(model.nu)
    g = kane.generalized_gravity(model, q)
    assert np.array_equal(g, kane.rnea(model, q, zeros, zeros)) or np.allclose(
        g, kane.rnea(model, q, zeros, zeros), rtol=0, atol=1e-12 * (1 + np.abs(g).max()))
    assert np.abs(g).max() > 1.0
    # Without gravity there is nothing to hold.
    base = "floating" if "floating" in name else "fixed"
    rel = {"panda": "panda/panda.urdf", "anymal": "anymal_c/anymal.urdf",
           "ur5": "ur5/ur5.urdf"}[name.split("_")[0]]
    assert np.abs(kane.generalized_gravity(load(rel, base=base, gravity=(0.0, 0.0, 0.0)), q)).max() == 0.0


def test_drive_forces_of_a_prescribed_joint():
    robot = kane.models.space_robot()
    model = robot.model
    y = robot.initial_state()
    q, u = y[: model.nq], y[model.nq:]
    a = model.udot(q, u, t=1.0)
    tau, drives = kane.inverse_dynamics(model, q, u, a, t=1.0)
    assert np.abs(tau).max() < 1e-12
    assert np.allclose(drives, model.drive_forces(q, u, t=1.0), rtol=1e-12, atol=1e-12)
    assert drives.shape == (len(model.prescribed_joint_names),)


def test_matches_pinocchio_rnea_on_the_panda():
    pin = pytest.importorskip("pinocchio")
    path = urdf_path("panda/panda.urdf")
    pm = pin.buildModelFromUrdf(path)
    pm.gravity.linear = np.array([0.0, 0.0, -9.81])
    data = pm.createData()
    model = MODELS["panda_fixed"]
    assert list(model.speed_names) and pm.nv == model.nu
    rng = np.random.default_rng(1)
    q = rng.uniform(-1.0, 1.0, pm.nq)
    v = rng.uniform(-1.0, 1.0, pm.nv)
    a = rng.uniform(-1.0, 1.0, pm.nv)
    # Joint order: kane's depth-first order equals Pinocchio's on the Panda.
    names = [pm.names[i] for i in range(1, pm.njoints)]
    assert names == list(model.joint_names)
    ref = pin.rnea(pm, data, q, v, a)
    got = kane.rnea(model, q, v, a)
    assert np.abs(got - ref).max() <= 1e-10 * max(1.0, np.abs(ref).max())
    g = pin.computeGeneralizedGravity(pm, data, q)
    assert np.abs(kane.generalized_gravity(model, q) - g).max() <= 1e-10 * np.abs(g).max()


def test_wrong_inputs_raise_typed_errors():
    model = MODELS["panda_floating"]
    q, u, a = state(model, 0)
    with pytest.raises(ValueError):
        kane.rnea(model, q, u, a[:-1])
    with pytest.raises(ValueError):
        kane.rnea(model, q[:-1], u, a)
    with pytest.raises(ValueError):
        kane.rnea(model, q, u, np.array(["x"] * model.nu))
    with pytest.raises(ValueError):
        kane.rnea(model, q, u, a, t=float("nan"))
    with pytest.raises(ValueError):
        kane.generalized_gravity(model, q, t=float("inf"))
    bad = a.copy()
    bad[2] = np.nan
    with pytest.raises(kane.EvalError, match="du/dt"):
        kane.rnea(model, q, u, bad)
    zq = q.copy()
    zq[3:7] = 0.0
    with pytest.raises(kane.EvalError):
        kane.generalized_gravity(model, zq)
    with pytest.raises(TypeError):
        kane.rnea("not a model", q, u, a)
    # Other dtypes that numpy converts are accepted: integers, bools, F order.
    ints = np.zeros(model.nu, dtype=np.int32)
    assert np.array_equal(kane.rnea(model, q, u, ints), kane.rnea(model, q, u, np.zeros(model.nu)))
    assert kane.rnea(model, list(q), list(u), list(a)).shape == (model.nu,)


weird_float = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, 1e300, -1e300]),
)
weird_value = st.one_of(
    weird_float,
    st.text(max_size=3),
    st.none(),
    st.lists(weird_float, max_size=20),
    st.integers(-3, 25).map(lambda n: np.full(max(n, 0), 0.5)),
    st.sampled_from([np.array([object()]), np.zeros((2, 3)), np.zeros(15, dtype=np.complex128),
                     np.zeros(15, dtype=np.float32), np.zeros(15, dtype=">f8"),
                     np.zeros(30)[::2], np.array(["a"] * 15)]),
)


@st.composite
def mutated_vector(draw, n):
    """A valid-length vector with some entries replaced, or a wrong value."""
    if draw(st.booleans()):
        return draw(weird_value)
    x = np.array(draw(st.lists(st.floats(-10, 10), min_size=n, max_size=n)))
    for _ in range(draw(st.integers(0, 3))):
        x[draw(st.integers(0, n - 1))] = draw(weird_float)
    return x


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_fuzz_never_crashes(data):
    model = MODELS[data.draw(st.sampled_from(sorted(MODELS)))]
    q = data.draw(mutated_vector(model.nq))
    u = data.draw(mutated_vector(model.nu))
    a = data.draw(mutated_vector(model.nu))
    t = data.draw(st.one_of(weird_float, st.floats(-5, 5)))
    which = data.draw(st.sampled_from(["rnea", "inverse_dynamics", "generalized_gravity"]))
    try:
        if which == "generalized_gravity":
            out = kane.generalized_gravity(model, q, t=t)
        else:
            out = getattr(kane, which)(model, q, u, a, t=t)
    except ALLOWED:
        return
    tau = out[0] if isinstance(out, tuple) else out
    # A result is only returned for valid inputs: finite, of length nu.
    assert tau.shape == (model.nu,)
    assert np.all(np.isfinite(tau))
