"""kane.inverse_dynamics_derivatives, kane.udot_derivatives and kane.retract:
the library's exact derivatives of the dynamics from numpy arrays.

Checked against a closed form (a point-mass pendulum), against Richardson
central differences of kane.rnea / Model.udot through kane.retract (the
chart the derivatives are taken in), against the forward dynamics and the
mass matrix the package already exposes, by the identity
dudot_dtau @ dtau_dudot = I, and fuzzed with mutated inputs: every call
returns finite arrays or raises ValueError / TypeError / kane.Error.
"""

import json
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import kane
from conftest import DATA, urdf_path

ALLOWED = (ValueError, TypeError, kane.Error)
G = 9.81


def load(rel, base="fixed"):
    return kane.load_urdf(urdf_path(rel), base=base, gravity=(0.0, 0.0, -G),
                          joint_dynamics="ignore", mimic="independent")


MODELS = {
    "panda_fixed": load("panda/panda.urdf"),
    "anymal_floating": load("anymal_c/anymal.urdf", base="floating"),
    "ur5_fixed": load("ur5/ur5.urdf"),
}


def state(model, seed):
    rng = np.random.default_rng(seed)
    q = model.normalize_quaternions(model.neutral_q() + rng.uniform(-0.5, 0.5, model.nq))
    u = rng.uniform(-1.0, 1.0, model.nu)
    a = rng.uniform(-1.0, 1.0, model.nu)
    return q, u, a


def richardson(f, n, h):
    """Column c: Richardson-extrapolated central difference of f along e_c,
    (4 D(h/2) - D(h)) / 3 with D(h) = (f(h e_c) - f(-h e_c)) / 2h; error
    O(h^4) in truncation and about 3 eps |f| / h in round-off."""
    cols = []
    for c in range(n):
        e = np.zeros(n)
        e[c] = 1.0

        def d(s):
            return (f(s * e) - f(-s * e)) / (2.0 * s)

        cols.append((4.0 * d(h / 2.0) - d(h)) / 3.0)
    return np.column_stack(cols)


def pendulum():
    # A point mass m at l along x, turning about y; gravity -G z. With
    # z = -l sin(theta): tau = m l^2 theta'' - m G l cos(theta).
    b = kane.ModelBuilder()
    b.add_body("rod", 2.0, np.zeros((3, 3)), center_of_mass=(0.5, 0.0, 0.0),
               joint="revolute", axis=(0.0, 1.0, 0.0))
    b.add_gravity((0.0, 0.0, -G))
    return b.build()


def test_pendulum_closed_form():
    m, l, th = 2.0, 0.5, 0.7
    model = pendulum()
    d = kane.inverse_dynamics_derivatives(model, [th], [3.0], [1.5])
    assert set(d) == {"tau", "dtau_dq", "dtau_du", "dtau_dudot", "dtau_dt", "dt_unavailable"}
    # No prescribed joint: the time derivative is exactly zero.
    assert d["dt_unavailable"] is None and np.all(d["dtau_dt"] == 0.0)
    for k in ("dtau_dq", "dtau_du", "dtau_dudot"):
        assert d[k].shape == (1, 1) and d[k].dtype == np.float64
    assert np.isclose(d["tau"][0], m * l**2 * 1.5 - m * G * l * np.cos(th), rtol=1e-14)
    assert np.isclose(d["dtau_dq"][0, 0], m * G * l * np.sin(th), rtol=1e-14)
    assert d["dtau_du"][0, 0] == 0.0
    assert np.isclose(d["dtau_dudot"][0, 0], m * l**2, rtol=1e-15)
    f = kane.udot_derivatives(model, [th], [3.0], tau=[0.25])
    assert np.isclose(f["udot"][0], (0.25 + m * G * l * np.cos(th)) / (m * l**2), rtol=1e-14)
    assert np.isclose(f["dudot_dq"][0, 0], -G * np.sin(th) / l, rtol=1e-14)
    assert f["dudot_du"][0, 0] == 0.0
    assert np.isclose(f["dudot_dtau"][0, 0], 1.0 / (m * l**2), rtol=1e-15)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_inverse_dynamics_derivatives_match_central_differences(name):
    model = MODELS[name]
    nu = model.nu
    h = 1e-3
    for seed in range(2):
        q, u, a = state(model, seed)
        d = kane.inverse_dynamics_derivatives(model, q, u, a, t=0.2)
        for k in ("dtau_dq", "dtau_du", "dtau_dudot"):
            assert d[k].shape == (nu, nu) and np.all(np.isfinite(d[k]))
        tau = kane.rnea(model, q, u, a, t=0.2)
        # tau is the inverse dynamics' own to round-off (a separate pass).
        assert np.abs(d["tau"] - tau).max() <= 1e-12 * (1.0 + np.abs(tau).max())
        fq = richardson(lambda dq: kane.rnea(model, kane.retract(model, q, dq), u, a, t=0.2), nu, h)
        fu = richardson(lambda du: kane.rnea(model, q, u + du, a, t=0.2), nu, h)
        # Truncation O(h^4) = 1e-12 times a fifth derivative of order |tau|,
        # round-off ~3 eps |tau| / h = 7e-13 |tau|: 1e-10 of the scale leaves
        # two orders of margin (measured: at most 3.4e-13, the floating
        # ANYmal) and sees any dropped or mis-signed term (an O(1) relative
        # error of a column).
        scale = 1.0 + np.abs(tau).max() + np.abs(d["dtau_dq"]).max()
        assert np.abs(d["dtau_dq"] - fq).max() <= 1e-10 * scale
        assert np.abs(d["dtau_du"] - fu).max() <= 1e-10 * scale
        # tau is linear in udot: M is its exact derivative and the mass
        # matrix of the composite-rigid-body pass, to round-off.
        mm = model.mass_matrix(q, t=0.2)
        assert np.abs(d["dtau_dudot"] - mm).max() <= 1e-13 * np.abs(mm).max()


@pytest.mark.parametrize("name", sorted(MODELS))
def test_udot_derivatives_match_central_differences(name):
    model = MODELS[name]
    nu = model.nu
    h = 1e-3
    q, u, _ = state(model, 7)
    tau = np.linspace(-2.0, 2.0, nu)
    d = kane.udot_derivatives(model, q, u, t=0.2, tau=tau)
    # du/dt is Model.udot's, bit for bit (the same forward dynamics).
    assert np.array_equal(d["udot"], model.udot(q, u, t=0.2, tau=tau))
    fq = richardson(lambda dq: model.udot(kane.retract(model, q, dq), u, t=0.2, tau=tau), nu, h)
    fu = richardson(lambda du: model.udot(q, u + du, t=0.2, tau=tau), nu, h)
    ft = richardson(lambda dt: model.udot(q, u, t=0.2, tau=tau + dt), nu, h)
    # As above, but du/dt goes through M^-1: its round-off is up to cond(M)
    # (4.2e3 for the ANYmal) times larger, ~3 cond eps / h = 3e-9 at worst;
    # measured at most 7.1e-12 of the scale (the Panda).
    scale = 1.0 + np.abs(d["udot"]).max() + np.abs(d["dudot_dq"]).max()
    assert np.abs(d["dudot_dq"] - fq).max() <= 1e-8 * scale
    assert np.abs(d["dudot_du"] - fu).max() <= 1e-8 * scale
    assert np.abs(d["dudot_dtau"] - ft).max() <= 1e-8 * (1.0 + np.abs(ft).max())
    # The inverse dynamics' derivatives at this du/dt, as the other call.
    i = kane.inverse_dynamics_derivatives(model, q, u, d["udot"], t=0.2)
    for k in ("dtau_dq", "dtau_du", "dtau_dudot"):
        assert np.array_equal(d[k], i[k]), k
    assert np.allclose(d["dudot_dq"], -d["dudot_dtau"] @ i["dtau_dq"], rtol=0,
                       atol=1e-12 * scale)


def bits(values):
    return np.array([int(h, 16) for h in values], dtype=np.uint64).view(np.float64)


def test_rust_path_bit_for_bit():
    # Written by the Rust crate: `cargo run --release --example
    # python_reference` (examples/python_reference.rs, "derivatives").
    with open(os.path.join(DATA, "rust_reference.json")) as f:
        ref = json.load(f)["derivatives"]
    model = MODELS["anymal_floating"]
    nu = model.nu
    q, u, t = bits(ref["q"]), bits(ref["u"]), bits([ref["t"]])[0]
    i = ref["inverse_dynamics_derivatives"]
    d = kane.inverse_dynamics_derivatives(model, q, u, bits(i["udot"]), t=t)
    for k in ("tau", "dtau_dq", "dtau_du", "dtau_dudot"):
        want = bits(i[k]).reshape(d[k].shape)
        assert np.array_equal(d[k].view(np.uint64), want.view(np.uint64)), k
    f = ref["udot_derivatives"]
    d = kane.udot_derivatives(model, q, u, t=t)
    for k in ("udot", "dudot_dq", "dudot_du", "dudot_dtau"):
        want = bits(f[k]).reshape(d[k].shape)
        assert d[k].shape in ((nu,), (nu, nu)), k
        assert np.array_equal(d[k].view(np.uint64), want.view(np.uint64)), k


@pytest.mark.parametrize("name", sorted(MODELS))
def test_inverse_mass_matrix_identity(name):
    model = MODELS[name]
    q, u, _ = state(model, 3)
    d = kane.udot_derivatives(model, q, u)
    m, minv = d["dtau_dudot"], d["dudot_dtau"]
    # A backward-stable Cholesky inverse: residual of order cond(M) eps.
    cond = np.linalg.cond(m)
    assert np.abs(minv @ m - np.eye(model.nu)).max() <= 100 * cond * np.finfo(float).eps


def test_retract_free_joint_convention():
    model = MODELS["anymal_floating"]
    q, _, _ = state(model, 1)
    s = model.q_slice(model.joint_names[0])
    qs = q[s]
    dq = np.zeros(model.nu)
    dq[:3] = (0.1, -0.2, 0.3)
    moved = kane.retract(model, q, dq)
    assert np.array_equal(q, state(model, 1)[0])  # the input is not changed
    # Translation adds (parent-frame components); the quaternion is kept.
    assert np.allclose(moved[s][:3], qs[:3] + dq[:3], rtol=0, atol=1e-15)
    assert np.array_equal(moved[s][3:], qs[3:])
    assert np.array_equal(kane.retract(model, q, np.zeros(model.nu)), q)
    with pytest.raises(ValueError):
        kane.retract(model, q, np.zeros(model.nu + 1))
    with pytest.raises((ValueError, kane.EvalError)):
        kane.retract(model, q, np.full(model.nu, np.nan))


def test_force_without_derivatives_is_refused():
    b = kane.ModelBuilder()
    b.add_body("bob", 2.0, np.eye(3) * 0.01, center_of_mass=(0, 0, -1), axis=(0, 1, 0))
    b.add_force(lambda t, q, u: -0.5 * u)
    model = b.build()
    with pytest.raises(kane.EvalError, match="no exact derivatives"):
        kane.inverse_dynamics_derivatives(model, [0.3], [1.0], [0.0])
    with pytest.raises(kane.EvalError, match="no exact derivatives"):
        kane.udot_derivatives(model, [0.3], [1.0])


def test_shapes_and_values_are_checked():
    model = MODELS["ur5_fixed"]
    q, u, a = state(model, 0)
    with pytest.raises(ValueError):
        kane.inverse_dynamics_derivatives(model, q[:-1], u, a)
    with pytest.raises(ValueError):
        kane.inverse_dynamics_derivatives(model, q, u, np.zeros((2, 3)))
    with pytest.raises(ValueError):
        kane.udot_derivatives(model, q, u, tau=np.zeros(model.nu + 2))
    with pytest.raises(ValueError):
        kane.udot_derivatives(model, q, u, tau=np.full(model.nu, np.inf))
    with pytest.raises(ValueError):
        kane.udot_derivatives(model, q, u, t=np.nan)
    with pytest.raises((ValueError, kane.EvalError)):
        kane.inverse_dynamics_derivatives(model, q, u, np.full(model.nu, np.nan))


weird_float = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, -1.0, 1e-300, 1e300, 1e154]),
)
weird_value = st.one_of(
    weird_float,
    st.text(max_size=3),
    st.none(),
    st.lists(weird_float, max_size=10),
    st.integers(-3, 20).map(lambda n: np.full(max(n, 0), 0.5)),
    st.integers(0, 8).map(lambda n: np.full(n, 1e200)),
    st.just(np.array([object()])),
    st.just(np.zeros((2, 3))),
)


def finite_or_refused(f, *a, **k):
    try:
        out = f(*a, **k)
    except ALLOWED:
        return
    values = out.values() if isinstance(out, dict) else [out]
    for v in values:
        # dt_unavailable is None or a message, dtau_dt None with it.
        if v is None or isinstance(v, str):
            continue
        assert np.all(np.isfinite(v)), (f.__name__, a, k)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(weird_value, weird_value, weird_value, weird_float, weird_value)
def test_fuzz_derivatives(q, u, udot, t, tau):
    model = MODELS["ur5_fixed"]
    finite_or_refused(kane.inverse_dynamics_derivatives, model, q, u, udot, t=t)
    finite_or_refused(kane.udot_derivatives, model, q, u, t=t, tau=tau)
    finite_or_refused(kane.retract, model, q, u)
    # One argument mutated at a time, the others valid.
    q0, u0, a0 = state(model, 0)
    finite_or_refused(kane.inverse_dynamics_derivatives, model, q0, u0, udot)
    finite_or_refused(kane.inverse_dynamics_derivatives, model, q0, u, a0)
    finite_or_refused(kane.udot_derivatives, model, q, u0)
    finite_or_refused(kane.udot_derivatives, model, q0, u0, tau=tau)
    finite_or_refused(kane.retract, model, q0, udot)
