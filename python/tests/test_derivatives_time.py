"""The explicit time derivatives in kane.inverse_dynamics_derivatives and
kane.udot_derivatives: ``dtau_dt`` (at fixed q, u, udot) and ``dudot_dt``
(at fixed q, u, tau), from the prescribed motions' rates, accelerations and
jerks.

Checked against Richardson central differences in t of kane.rnea and
Model.udot on a floating arm with a sinusoidal, a 1 - cos and a polynomial
prescribed joint and a Python callable giving its jerk (four values); a
callable giving three values leaves the time derivatives unavailable
(None, with ``dt_unavailable`` naming the joint) while the q and u
derivatives stay.
"""

import numpy as np
import pytest

import kane

T = 0.4
INERTIA = [[0.02, 0.0, 0.001], [0.0, 0.03, 0.0], [0.001, 0.0, 0.025]]


def cubic3(t):
    return (0.3 * t**3, 0.9 * t**2, 1.8 * t)


def cubic4(t):
    return (0.3 * t**3, 0.9 * t**2, 1.8 * t, 1.8)


def arm(tip_motion, floating=True):
    b = kane.ModelBuilder()
    b.add_body("base", 2.0, INERTIA, center_of_mass=[0.05, 0.0, 0.02],
               joint="free" if floating else "revolute", axis=[0.2, 0.1, 1.0])
    b.add_body("crank", 0.8, INERTIA, center_of_mass=[0.2, 0.01, 0.0], parent="base",
               axis=[0.0, 0.3, 1.0], parent_placement=([0.2, 0.0, 0.1], [1.0, 0.0, 0.0, 0.0]),
               motion=kane.OneMinusCos(0.6, 1.7))
    b.add_body("knee", 0.6, INERTIA, center_of_mass=[0.15, 0.0, 0.02], parent="crank",
               axis=[1.0, 0.2, 0.1], parent_placement=([0.3, 0.05, 0.0], [1.0, 0.0, 0.0, 0.0]))
    b.add_body("lift", 0.4, INERTIA, center_of_mass=[0.0, 0.04, 0.01], parent="knee",
               joint="prismatic", axis=[0.2, 1.0, -0.1],
               motion=kane.Polynomial([0.05, -0.2, 0.3, 0.4, -0.25]))
    b.add_body("spin", 0.5, INERTIA, center_of_mass=[0.03, -0.02, 0.1], parent="base",
               axis=[0.1, 1.0, 0.3], motion=kane.Sinusoid(0.4, 2.0, phase=0.3))
    b.add_body("tip", 0.2, INERTIA, center_of_mass=[0.1, 0.0, 0.01], parent="spin",
               axis=[0.0, 0.2, 1.0], motion=tip_motion)
    b.add_gravity([0.2, -0.4, -9.81])
    b.add_spring_damper("knee", 30.0, 1.2, 0.1)
    return b.build()


def state(model):
    rng = np.random.default_rng(7)
    q = model.normalize_quaternions(model.neutral_q() + rng.uniform(-0.5, 0.5, model.nq))
    return q, rng.uniform(-1.0, 1.0, model.nu), rng.uniform(-1.0, 1.0, model.nu)


def richardson_t(f, t, h=1e-3):
    def d(s):
        return (f(t + s) - f(t - s)) / (2.0 * s)

    return (4.0 * d(h / 2.0) - d(h)) / 3.0


def relative(got, want):
    return np.max(np.abs(got - want)) / max(1.0, np.max(np.abs(want)))


@pytest.mark.parametrize("floating", [True, False])
def test_time_derivatives_agree_with_richardson_differences(floating):
    model = arm(cubic4, floating)
    q, u, a = state(model)
    d = kane.inverse_dynamics_derivatives(model, q, u, a, t=T)
    assert d["dt_unavailable"] is None
    want = richardson_t(lambda t: kane.rnea(model, q, u, a, t=t), T)
    assert np.max(np.abs(want)) > 1e-2
    assert relative(d["dtau_dt"], want) < 1e-8
    f = kane.udot_derivatives(model, q, u, t=T)
    want = richardson_t(lambda t: model.udot(q, u, t=t), T)
    assert relative(f["dudot_dt"], want) < 1e-8
    # The package's results are the library's: -M^-1 dtau/dt.
    np.testing.assert_allclose(f["dudot_dt"], -f["dudot_dtau"] @ f["dtau_dt"],
                               rtol=1e-9, atol=1e-9)


def test_a_callable_without_jerk_leaves_the_time_derivatives_unavailable():
    model, reference = arm(cubic3), arm(cubic4)
    q, u, _ = state(model)
    f = kane.udot_derivatives(model, q, u, t=T)
    g = kane.udot_derivatives(reference, q, u, t=T)
    assert f["dtau_dt"] is None and f["dudot_dt"] is None
    assert "prescribed motion of joint `tip_joint`" in f["dt_unavailable"]
    np.testing.assert_array_equal(f["dudot_dq"], g["dudot_dq"])
    np.testing.assert_array_equal(f["dudot_du"], g["dudot_du"])


def test_a_callable_with_a_wrong_number_of_values_raises():
    model = arm(lambda t: (0.0, 0.0))
    q, u, _ = state(model)
    with pytest.raises(kane.Error):
        model.udot(q, u, t=T)
