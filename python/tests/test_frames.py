"""kane's frame, Jacobian and centroidal functions from Python: against
finite differences of the poses and centre of mass (computed here, never by
the code under test's Jacobians), the identities A_G[:3] = m J_com and
h_G = A_G u, and a fuzz test over mutated inputs (NaN, inf, wrong lengths,
unknown frames, bad options): a value or ValueError / TypeError /
kane.Error, never anything else."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import kane
from conftest import urdf_path

ALLOWED = (ValueError, TypeError, kane.Error)
UR5 = kane.load_urdf(urdf_path("ur5/ur5.urdf"))
ANYMAL = kane.load_urdf(urdf_path("anymal_c/anymal.urdf"), base="floating")
RNG = np.random.default_rng(20261223)


def state(model):
    q = RNG.uniform(-1.5, 1.5, model.nq)
    if model.nq != model.nu:  # free base: (p, quaternion w x y z, joints)
        quat = RNG.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
    return q, RNG.uniform(-1.0, 1.0, model.nu)


def test_every_urdf_link_is_a_frame_welded_ones_included():
    names = kane.frame_names(ANYMAL)
    assert len(names) == 78  # ANYmal C's links (Pinocchio's BODY frames)
    assert len(names) > ANYMAL.num_bodies
    assert set(ANYMAL.body_names) <= set(names)


def test_jacobian_is_the_rate_of_the_pose_on_a_fixed_base_arm():
    # On a fixed-base arm dq/dt = u: the Jacobian's linear rows are the
    # derivative of the frame origin along q (central differences, error
    # O(h^2) ~ 1e-10 at h = 1e-5), the angular rows the rotation's rate.
    q, u = state(UR5)
    h = 1e-5
    for frame in kane.frame_names(UR5):
        j = kane.frame_jacobian(UR5, q, frame)
        assert j.shape == (6, UR5.nu)
        (p1, r1), (p0, r0) = kane.frame_pose(UR5, q + h * u, frame), kane.frame_pose(UR5, q - h * u, frame)
        np.testing.assert_allclose(j[:3] @ u, (p1 - p0) / (2 * h), atol=1e-8)
        _, r = kane.frame_pose(UR5, q, frame)
        w_hat = (r1 - r0) / (2 * h) @ r.T
        w = np.array([w_hat[2, 1], w_hat[0, 2], w_hat[1, 0]])
        np.testing.assert_allclose(j[3:] @ u, w, atol=1e-8)
        local = kane.frame_jacobian(UR5, q, frame, components="local")
        np.testing.assert_allclose(local[:3], r.T @ j[:3], atol=1e-14)
        np.testing.assert_allclose(kane.frame_velocity(UR5, q, u, frame), j @ u, atol=1e-13)


def test_bias_is_the_acceleration_of_the_frame_at_constant_speeds():
    # At du/dt = 0 on a fixed base, q(t) = q + t u: the bias is the second
    # derivative of the frame origin (central differences, h = 1e-4).
    q, u = state(UR5)
    h = 1e-4
    for frame in ["tool0", "wrist_3_link", "forearm_link"]:
        p = [kane.frame_pose(UR5, q + k * h * u, frame)[0] for k in (-1, 0, 1)]
        b = kane.frame_bias_acceleration(UR5, q, u, frame)
        np.testing.assert_allclose(b[:3], (p[2] - 2 * p[1] + p[0]) / h**2, atol=1e-6)


def test_centroidal_identities_and_com_jacobian_on_a_floating_base():
    q, u = state(ANYMAL)
    a_g = kane.centroidal_momentum_matrix(ANYMAL, q)
    j_c = kane.com_jacobian(ANYMAL, q)
    h = kane.centroidal_momentum(ANYMAL, q, u)
    assert a_g.shape == (6, ANYMAL.nu) and j_c.shape == (3, ANYMAL.nu)
    np.testing.assert_allclose(a_g[:3], h["mass"] * j_c, atol=1e-12 * h["mass"])
    np.testing.assert_allclose(h["momentum"], a_g @ u, atol=1e-12)
    np.testing.assert_allclose(h["prescribed_momentum"], 0.0)
    np.testing.assert_allclose(h["center_of_mass"], kane.center_of_mass(ANYMAL, q), atol=1e-15)
    assert h["mass"] == pytest.approx(ANYMAL.total_mass)
    # The free base's translation speeds move the centre of mass one to one.
    np.testing.assert_allclose(j_c[:, :3], np.eye(3), atol=1e-14)


def test_unknown_frames_and_bad_options_are_value_errors():
    q, u = state(UR5)
    with pytest.raises(ValueError, match="no frame or body named `nope`"):
        kane.frame_jacobian(UR5, q, "nope")
    with pytest.raises(ValueError, match="components"):
        kane.frame_jacobian(UR5, q, "tool0", components="LOCAL")
    with pytest.raises(ValueError, match="shape"):
        kane.frame_jacobian(UR5, q[:-1], "tool0")
    with pytest.raises(kane.EvalError, match="not finite"):
        kane.frame_velocity(UR5, q, np.full(UR5.nu, np.nan), "tool0")
    with pytest.raises(ValueError, match="finite"):
        kane.com_jacobian(UR5, q, t=np.inf)


weird_float = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, 1e300]),
)
weird_array = st.one_of(
    st.integers(0, 25).map(lambda n: np.full(n, 0.5)),
    st.lists(weird_float, min_size=0, max_size=25),
    st.just(np.zeros((2, 3))),
    st.just(np.array([object()])),
    st.just("abc"),
    st.none(),
)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    which=st.sampled_from([UR5, ANYMAL]),
    q_mut=st.one_of(st.none(), weird_array, st.tuples(st.integers(0, 24), weird_float)),
    u_mut=st.one_of(st.none(), weird_array, st.tuples(st.integers(0, 24), weird_float)),
    frame=st.one_of(st.sampled_from(["tool0", "base", "LF_FOOT", "base_link", ""]), st.text(max_size=5)),
    components=st.sampled_from(["world", "local", "LOCAL", ""]),
    t=weird_float,
    fn=st.sampled_from(["pose", "jacobian", "velocity", "bias", "com", "jcom", "ag", "h"]),
)
def test_fuzz_returns_or_raises_a_typed_error(which, q_mut, u_mut, frame, components, t, fn):
    q, u = state(which)

    def mutate(x, m):
        if m is None:
            return x
        if isinstance(m, tuple):
            x = x.copy()
            x[m[0] % len(x)] = m[1]
            return x
        return m

    q, u = mutate(q, q_mut), mutate(u, u_mut)
    calls = {
        "pose": lambda: kane.frame_pose(which, q, frame, t=t),
        "jacobian": lambda: kane.frame_jacobian(which, q, frame, components=components, t=t),
        "velocity": lambda: kane.frame_velocity(which, q, u, frame, components, t),
        "bias": lambda: kane.frame_bias_acceleration(which, q, u, frame, components, t),
        "com": lambda: kane.center_of_mass(which, q, t),
        "jcom": lambda: kane.com_jacobian(which, q, t),
        "ag": lambda: kane.centroidal_momentum_matrix(which, q, t),
        "h": lambda: kane.centroidal_momentum(which, q, u, t),
    }
    try:
        out = calls[fn]()
    except ALLOWED:
        return
    # A result has the documented shape.
    nu = which.nu
    shapes = {"jacobian": (6, nu), "velocity": (6,), "bias": (6,), "com": (3,),
              "jcom": (3, nu), "ag": (6, nu)}
    if fn in shapes:
        assert out.shape == shapes[fn]
