"""kane.simulate: the methods agree with each other on the space robot, the
rk4 step is honoured, and conservation holds on a model from the builder."""

import numpy as np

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
