"""Contact from Python against closed forms: a rigid bouncing ball
rebounds by e and its apex heights fall by e^2; a box sliding at v0 stops
after v0^2/(2 mu g) at v0/(mu g) within the friction regularization's
documented bounds; a pendulum dropped onto its joint limit rebounds by e
(impact) or rests where the limit spring balances gravity. Every reference
is a closed form (derived in the comments and in kane::contact's docs);
none is produced by the code under test."""

import numpy as np
import pytest

import kane

G = 9.81
RADIUS = 0.1


def ball_model():
    b = kane.ModelBuilder()
    m = 0.3
    b.add_body("ball", m, np.eye(3) * 0.4 * m * RADIUS**2, joint="free")
    b.add_gravity((0.0, 0.0, -G))
    return b.build()


def test_rigid_bouncing_ball_rebounds_by_e_and_apexes_fall_by_e_squared():
    # Dropped from rest with its lowest point at H0 onto z = 0 (its centre
    # on the plane z = RADIUS), e = 0.8, no friction: first touchdown at
    # t1 = sqrt(2 H0 / g) at v1 = sqrt(2 g H0); each impact reverses the
    # speed by exactly e (Newton's law of a frictionless contact); the
    # flight after impact k lasts 2 e^k v1 / g and reaches the apex
    # g dt^2 / 8 = e^(2k) H0; the run stops at rest when e^k v1 falls below
    # rest_speed, after floor(ln(rest_speed / v1) / ln e) + 1 impacts.
    e, h0 = 0.8, 1.0
    m = ball_model()
    y0 = np.zeros(13)
    y0[2], y0[3] = h0 + RADIUS, 1.0
    contact = kane.PointContact("ball", offset=RADIUS, restitution=e)
    sol = kane.simulate_with_impacts(m, y0, (0.0, 20.0), [contact], rtol=1e-10, atol=1e-12)
    v1, t1 = np.sqrt(2 * G * h0), np.sqrt(2 * h0 / G)
    expected = int(np.floor(np.log(1e-3 / v1) / np.log(e))) + 1
    assert sol.status == "resting" and sol.resting_site == ("contact", 0)
    assert len(sol.impacts) == expected
    times = sol.impact_times
    assert abs(times[0] - t1) < 1e-12
    worst_ratio = worst_speed = worst_apex = 0.0
    for k, imp in enumerate(sol.impacts):
        before, after = imp["normal_velocity_before"][0], imp["normal_velocity_after"][0]
        worst_ratio = max(worst_ratio, abs(after / -before - e))
        vk = e**k * v1
        worst_speed = max(worst_speed, abs(-before - vk) / vk)
        if k + 1 < len(times):
            dt = times[k + 1] - times[k]
            apex = G * dt * dt / 8.0
            worst_apex = max(worst_apex, abs(apex / (e ** (2 * (k + 1)) * h0) - 1.0))
    print(f"ball: {len(times)} impacts, |v+/v- - e| {worst_ratio:.1e}, "
          f"speed {worst_speed:.1e}, apex {worst_apex:.1e}")
    assert worst_ratio < 1e-14
    assert worst_speed < 1e-9
    # Event times are located to round-off of t; the last short flights
    # (dt ~ 1e-3 s) carry a relative error of about 2e-15 / dt.
    assert worst_apex < 1e-9
    # Energy: each impact keeps e^2 of the kinetic energy.
    imp = sol.impacts[0]
    assert abs(imp["kinetic_energy_after"] / imp["kinetic_energy_before"] - e * e) < 1e-14


def box_model(mu, vs, k, half, mass):
    b = kane.ModelBuilder()
    a, bb, c = 2 * half
    inertia = mass / 12 * np.diag([bb * bb + c * c, a * a + c * c, a * a + bb * bb])
    b.add_body("box", mass, inertia, joint="free")
    b.add_ground_plane()
    b.add_contact_geometry("box", "box", body="box", half_extents=half)
    # The friction's moment rocks the box on its corners; c = 200 s/m
    # damps the rocking (as in tests/contact_compliant.rs).
    b.add_compliant_contact(kane.CompliantContact(k, exponent=1.0, dissipation=200.0,
                                                  friction=mu, transition_speed=vs))
    b.add_gravity((0.0, 0.0, -G))
    return b.build()


def test_box_slides_to_rest_after_coulomb_distance_and_time():
    mu, vs, v0, mass, k = 0.5, 1e-3, 1.0, 1.0, 1e6
    half = np.array([0.1, 0.1, 0.05])
    m = box_model(mu, vs, k, half, mass)
    y0 = np.zeros(13)
    # Resting on its four bottom corners: delta = m g / (4 k) each (n = 1).
    y0[2], y0[3], y0[7] = half[2] - mass * G / (4 * k), 1.0, v0
    c = m.contacts(y0[:7], y0[7:])
    assert len(c["normal_force"]) == 4
    assert np.allclose(c["normal_force"].sum(), mass * G, rtol=1e-12)
    t_coulomb = v0 / (mu * G)
    grid = np.linspace(t_coulomb - 0.004, t_coulomb + 0.004, 80001)
    sol = kane.simulate(m, y0, (0.0, 0.4), t_eval=np.append(grid, 0.4), rtol=1e-10,
                        atol=1e-12)
    distance, vx_end = sol.y[-1, 0], sol.y[-1, 7]
    coulomb = v0 * v0 / (2 * mu * G)
    # The regularized law's closed forms (kane::contact::RegularizedCoulomb):
    # distance (v0 sqrt(v0^2 + vs^2) + vs^2 asinh(v0/vs)) / (2 mu g), longer
    # than Coulomb's by at most vs^2 (1/2 + asinh(v0/vs)) / (2 mu g).
    regularized = (v0 * np.sqrt(v0**2 + vs**2) + vs**2 * np.arcsinh(v0 / vs)) / (2 * mu * G)
    bound = vs**2 * (0.5 + np.arcsinh(v0 / vs)) / (2 * mu * G)
    # The box tilts by mu m g h / (4 k a^2) under the friction's moment;
    # when friction vanishes the tilt relaxes and shifts the centre by h
    # times that (the closed forms are a point slider's).
    tilt_shift = mu * mass * G * half[2] / (4 * k * half[0] ** 2) * half[2]
    print(f"box: distance {distance!r}, Coulomb {coulomb!r} (err {distance - coulomb:.2e}, "
          f"bound {bound:.2e}), regularized err {distance - regularized:.2e}")
    assert abs(distance - coulomb) <= bound
    assert abs(distance - regularized) <= 2 * tilt_shift
    assert abs(vx_end) < 1e-6
    # Slows to the slip speed vs at t_s = (S(v0) - S(vs)) / (mu g), within
    # vs / (mu g) of Coulomb's stopping time.
    vx = sol.y[:-1, 7]
    i = int(np.argmax(vx < vs))
    assert 0 < i
    t_s = grid[i - 1] + (vx[i - 1] - vs) / (vx[i - 1] - vx[i]) * (grid[i] - grid[i - 1])

    def s_anti(v):
        r = np.sqrt(v * v + vs * vs)
        return r - vs * np.log((vs + r) / v)

    t_closed = (s_anti(v0) - s_anti(vs)) / (mu * G)
    print(f"box: t(vs) {t_s!r}, closed form {t_closed!r}, Coulomb {t_coulomb!r}")
    assert abs(t_s - t_coulomb) < vs / (mu * G)
    assert abs(t_s - t_closed) < tilt_shift / vs


def pendulum(limit, lower=-0.3):
    b = kane.ModelBuilder()
    b.add_body("rod", 1.0, np.diag([0.0, 0.0, 0.0]), center_of_mass=(0.5, 0.0, 0.0),
               joint="revolute", axis=(0.0, 1.0, 0.0))
    b.add_gravity((0.0, 0.0, -G))
    b.add_joint_limit("rod", lower, 1.0, limit)
    return b.build()


def test_pendulum_rebounds_from_impact_limit_by_e():
    # A point mass 1 kg at 0.5 m, released at rest horizontal (q = 0, the
    # rod along +x; gravity turns it to positive q about +y) onto its upper
    # limit q = 1: it arrives at w = sqrt(2 g sin(1) / 0.5) and leaves at
    # -e times that.
    e = 0.5
    m = pendulum(kane.ImpactLimit(e))
    sol = kane.simulate_with_impacts(m, [0.0, 0.0], (0.0, 1.0), rtol=1e-10, atol=1e-12,
                                     max_impacts=1)
    imp = sol.impacts[0]
    assert imp["trigger"] == ("upper_limit", 0)
    w_in = np.sqrt(2 * G * np.sin(1.0) / 0.5)
    assert abs(-imp["normal_velocity_before"][0] - w_in) < 1e-8 * w_in
    ratio = imp["normal_velocity_after"][0] / -imp["normal_velocity_before"][0]
    assert abs(ratio - e) < 1e-15
    assert sol.status == "max_impacts"


def test_pendulum_rests_on_spring_limit_where_spring_balances_gravity():
    # At rest on the upper limit q = 1 the spring holds gravity's moment
    # m g l cos(q) about the hinge: k (q - 1) = m g l cos(q), solved here by
    # Newton's iteration on the closed form.
    k, c = 500.0, 20.0
    m = pendulum(kane.SpringDamperLimit(k, c))
    sol = kane.simulate(m, [0.0, 0.0], (0.0, 20.0), t_eval=[20.0], method="radau",
                        rtol=1e-10, atol=1e-12)
    q = 1.0
    for _ in range(50):
        q -= (k * (q - 1.0) - G * 0.5 * np.cos(q)) / (k + G * 0.5 * np.sin(q))
    assert abs(sol.y_final[0] - q) < 1e-9
    assert abs(sol.y_final[1]) < 1e-9
