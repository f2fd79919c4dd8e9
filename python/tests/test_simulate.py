"""kane.simulate: the methods agree with each other on the space robot, the
rk4 step is honoured, and conservation holds on a model from the builder."""

import numpy as np
import pytest

import kane


def test_methods_agree():
    r = kane.models.space_robot()
    y0 = r.initial_state()
    t_eval = np.linspace(0.0, 5.0, 6)
    ref = kane.simulate(r.model, y0, (0.0, 5.0), t_eval=t_eval, method="dop853",
                        rtol=1e-12, atol=1e-12)
    for method, kw, tol in [("rk45", {}, 1e-6), ("radau", {"rtol": 1e-10, "atol": 1e-12}, 1e-6),
                            ("rk4", {"dt": 0.005}, 1e-6)]:
        sol = kane.simulate(r.model, y0, (0.0, 5.0), t_eval=t_eval, method=method, **kw)
        assert sol.status == "completed"
        err = np.max(np.abs(sol.y - ref.y) / np.maximum(1.0, np.abs(ref.y)))
        assert err < tol, (method, err)
    rk4 = kane.simulate(r.model, y0, (0.0, 1.0), method="rk4", dt=0.1)
    assert rk4.stats["accepted_steps"] == 10 and len(rk4.t) == 11


def test_energy_conserved_on_a_builder_pendulum():
    b = kane.ModelBuilder()
    b.add_body("bob", 1.0, np.eye(3) * 1e-3, center_of_mass=(0, 0, -1), axis=(0, 1, 0))
    b.add_gravity((0, 0, -9.81))
    m = b.build()
    sol = kane.simulate(m, [1.0, 0.0], (0.0, 10.0), rtol=1e-11, atol=1e-12)

    def energy(y):
        return m.kinetic_energy(y[:1], y[1:]) - 9.81 * 1.0 * np.cos(y[0])

    e = np.array([energy(y) for y in sol.y])
    assert np.max(np.abs(e - e[0])) < 1e-8
    assert sol.t[0] == 0.0 and sol.t_final == 10.0
    assert np.array_equal(sol.y_final, sol.y[-1])


def stiff_chain(links=8, stiffness=1e5, damping=1e3):
    """The work-precision comparison's stiff chain (examples/work_precision):
    1 kg rods of 0.5 x 0.05 x 0.05 m hanging from revolute joints about z, a
    free hinge at the top and stiff, heavily damped springs below."""
    x, y, z = 0.5, 0.05, 0.05
    inertia = np.diag([y * y + z * z, x * x + z * z, x * x + y * y]) / 12.0
    b = kane.ModelBuilder()
    parent = None
    for k in range(links):
        placement = ((0.5 if k else 0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
        parent = b.add_body(f"rod{k}", 1.0, inertia, center_of_mass=(0.25, 0, 0),
                            parent=parent, axis=(0, 0, 1), parent_placement=placement)
        if k:
            b.add_spring_damper(parent, stiffness, damping=damping)
    b.add_gravity((0, -9.81, 0))
    return b.build()


def test_radau_with_the_exact_jacobian():
    m = stiff_chain()
    y0 = np.zeros(16)
    y0[:8] = [0.5, 0.1, -0.1, 0.1, -0.1, 0.1, -0.1, 0.1]
    t_eval = np.linspace(0.0, 2.0, 5)
    fd = kane.simulate(m, y0, (0.0, 2.0), t_eval=t_eval, method="radau", rtol=1e-8, atol=1e-8)
    ex = kane.simulate(m, y0, (0.0, 2.0), t_eval=t_eval, method="radau", rtol=1e-8, atol=1e-8,
                       jacobian="exact")
    assert fd.status == ex.status == "completed"
    # Both within the tolerance of each other (mixed error, as the
    # work-precision comparison's).
    assert np.max(np.abs(ex.y - fd.y) / (1.0 + np.abs(fd.y))) < 1e-6
    # No evaluation inside the exact Jacobians, and fewer Newton iterations
    # (renewed after every step that needed a third): fewer evaluations even
    # without the differences' own.
    assert ex.stats["jacobian_evaluations"] > fd.stats["jacobian_evaluations"] > 0
    assert ex.stats["rhs_evaluations"] < fd.stats["rhs_evaluations"]
    # The same run through simulate_batch, bit for bit; and the explicit
    # methods, which use no Jacobian, are unchanged by it.
    [b] = kane.simulate_batch(m, y0[None, :], (0.0, 2.0), t_eval=t_eval, method="radau",
                              rtol=1e-8, atol=1e-8, jacobian="exact")
    assert np.array_equal(b.y, ex.y) and b.stats == ex.stats
    r1 = kane.simulate(m, y0, (0.0, 0.01), method="rk45")
    r2 = kane.simulate(m, y0, (0.0, 0.01), method="rk45", jacobian="exact")
    assert np.array_equal(r1.y, r2.y)


def test_radau_with_hairer_wanners_newton_test():
    """newton="hairer_wanner" lets a fast-contracting Newton iteration stop
    after one iteration: on the stiff chain with the exact Jacobian at rtol
    1e-12 over 2 s, 11 % fewer evaluations than SciPy's test (which takes at
    least two per step; 29,428 against 33,149 when written), the same
    solution within the tolerance, and simulate_batch bit for bit equal to
    simulate."""
    m = stiff_chain()
    y0 = np.zeros(16)
    y0[:8] = [0.5, 0.1, -0.1, 0.1, -0.1, 0.1, -0.1, 0.1]
    t_eval = np.linspace(0.0, 2.0, 5)
    opts = dict(t_eval=t_eval, method="radau", rtol=1e-12, atol=1e-12, jacobian="exact")
    sp = kane.simulate(m, y0, (0.0, 2.0), **opts)
    assert sp.stats == kane.simulate(m, y0, (0.0, 2.0), newton="scipy", **opts).stats
    hw = kane.simulate(m, y0, (0.0, 2.0), newton="hairer_wanner", **opts)
    assert sp.status == hw.status == "completed"
    steps = sp.stats["accepted_steps"] + sp.stats["rejected_steps"]
    assert sp.stats["rhs_evaluations"] >= 6 * steps
    assert hw.stats["rhs_evaluations"] < 0.95 * sp.stats["rhs_evaluations"]
    assert np.max(np.abs(hw.y - sp.y) / (1.0 + np.abs(sp.y))) < 1e-10
    [b] = kane.simulate_batch(m, y0[None, :], (0.0, 2.0), newton="hairer_wanner", **opts)
    assert np.array_equal(b.y, hw.y) and b.stats == hw.stats
    for bad in ["HairerWanner", "", "hairer"]:
        with pytest.raises(ValueError, match="newton"):
            kane.simulate(m, y0, (0.0, 1.0), method="radau", newton=bad)
    with pytest.raises(TypeError):
        kane.simulate(m, y0, (0.0, 1.0), method="radau", newton=None)


def test_the_jacobian_option_is_checked():
    m = stiff_chain(links=2)
    for bad in ["Exact", "", "finite"]:
        with pytest.raises(ValueError, match="jacobian"):
            kane.simulate(m, np.zeros(4), (0.0, 1.0), method="radau", jacobian=bad)
    with pytest.raises(TypeError):
        kane.simulate(m, np.zeros(4), (0.0, 1.0), method="radau", jacobian=None)
    # A force written in Python has no derivatives: the exact Jacobian
    # refuses the run, naming why, instead of differencing it silently.
    b = kane.ModelBuilder()
    b.add_body("bob", 1.0, np.eye(3) * 1e-3, center_of_mass=(0, 0, -1), axis=(0, 1, 0))
    b.add_force(lambda t, q, u: [-q[0]])
    with pytest.raises(kane.EvalError, match="derivative"):
        kane.simulate(b.build(), [0.1, 0.0], (0.0, 1.0), method="radau", jacobian="exact")
