"""Contact entry points: bad inputs raise the documented exceptions; URDF
collisions and limits; reports as arrays; pickling by description."""

import pickle

import numpy as np
import pytest

import kane
from conftest import urdf_path

NAN, INF = float("nan"), float("inf")


def law(**kw):
    p = dict(stiffness=1e5, exponent=1.5, dissipation=0.2, friction=0.5, transition_speed=1e-3)
    p.update(kw)
    return kane.CompliantContact(**p)


def ball_builder():
    b = kane.ModelBuilder()
    b.add_body("ball", 1.0, np.eye(3) * 0.004, joint="free")
    b.add_gravity()
    return b


def ball_model():
    b = ball_builder()
    b.add_ground_plane()
    b.add_contact_geometry("ball", "sphere", body="ball", radius=0.1)
    b.add_compliant_contact(law())
    return b.build()


@pytest.mark.parametrize("name,value", [
    ("stiffness", -1.0), ("stiffness", 0.0), ("stiffness", NAN), ("stiffness", INF),
    ("exponent", 0.5), ("exponent", NAN), ("dissipation", -0.1), ("dissipation", INF),
    ("friction", -0.5), ("friction", NAN), ("transition_speed", 0.0),
    ("transition_speed", -1e-3), ("transition_speed", INF),
])
def test_contact_law_refuses_bad_parameters(name, value):
    with pytest.raises(kane.BuildError, match=name):
        law(**{name: value})


def test_contact_law_properties_and_pickle():
    c = law()
    assert (c.stiffness, c.exponent, c.dissipation, c.friction, c.transition_speed,
            c.adjacent_bodies) == (1e5, 1.5, 0.2, 0.5, 1e-3, False)
    d = pickle.loads(pickle.dumps(c))
    assert repr(d) == repr(c)


@pytest.mark.parametrize("kwargs,exc,match", [
    (dict(shape="sphere", radius=-0.1), kane.BuildError, "radius"),
    (dict(shape="sphere", radius=NAN), kane.BuildError, "radius"),
    (dict(shape="sphere"), ValueError, "radius"),
    (dict(shape="sphere", radius=0.1, half_extents=(1, 1, 1)), ValueError, "half_extents"),
    (dict(shape="capsule", radius=0.1, half_length=-1.0), kane.BuildError, "half_length"),
    (dict(shape="box", half_extents=(0.1, 0.0, 0.1)), kane.BuildError, "half_extents"),
    (dict(shape="box", half_extents=(0.1, 0.1)), ValueError, "half_extents"),
    (dict(shape="box", half_extents=(0.1, INF, 0.1)), kane.BuildError, "half_extents"),
    (dict(shape="cylinder", radius=0.1), ValueError, "shape"),
    (dict(shape="sphere", radius=0.1, body="nobody"), ValueError, "nobody"),
    (dict(shape="sphere", radius=0.1, body=7), ValueError, "no such body"),
    (dict(shape="sphere", radius=0.1, pose=((0, 0, NAN), (1, 0, 0, 0))), ValueError, "pose"),
    (dict(shape="sphere", radius=0.1, pose=((0, 0, 0), (2, 0, 0, 0))), ValueError, "unit"),
])
def test_geometry_refuses_bad_input(kwargs, exc, match):
    b = ball_builder()
    kwargs = dict(kwargs)
    kwargs.setdefault("body", "ball")
    shape = kwargs.pop("shape")
    with pytest.raises(exc, match=match):
        b.add_contact_geometry("g", shape, **kwargs)


def test_builder_contact_order_rules():
    b = ball_builder()
    with pytest.raises(kane.BuildError, match="geometries"):
        b.add_compliant_contact(law())
    with pytest.raises(ValueError, match="CompliantContact"):
        b.add_compliant_contact({"stiffness": 1e5})
    b.add_ground_plane(height=0.0)
    b.add_compliant_contact(law())
    with pytest.raises(kane.BuildError, match="one compliant contact"):
        b.add_compliant_contact(law())
    with pytest.raises(kane.BuildError, match="after add_compliant_contact"):
        b.add_ground_plane("other")
    b.build()


def test_joint_limits_refuse_bad_input():
    for bad in [(-1.0, 0.0), (NAN, 0.0), (INF, 0.0), (1.0, -0.1)]:
        with pytest.raises(kane.ImpactError):
            kane.SpringDamperLimit(*bad)
    for e in [-0.1, 1.5, NAN]:
        with pytest.raises(kane.ImpactError, match="restitution"):
            kane.ImpactLimit(e)
    b = kane.ModelBuilder()
    b.add_body("rod", 1.0, np.eye(3) * 0.1, axis=(0, 1, 0))
    for lo, hi in [(1.0, -1.0), (NAN, 1.0), (0.5, 0.5), (INF, INF)]:
        with pytest.raises(kane.ImpactError):
            b.add_joint_limit("rod", lo, hi, kane.ImpactLimit(0.5))
    with pytest.raises(ValueError, match="SpringDamperLimit"):
        b.add_joint_limit("rod", -1.0, 1.0, 0.5)
    with pytest.raises(ValueError, match="no body"):
        b.add_joint_limit("stick", -1.0, 1.0, kane.ImpactLimit(0.5))
    # A limit on a free joint: refused where the model is evaluated.
    f = kane.ModelBuilder()
    f.add_body("float", 1.0, np.eye(3) * 0.1, joint="free")
    f.add_joint_limit("float", -1.0, 1.0, kane.SpringDamperLimit(10.0))
    m = f.build()
    with pytest.raises(kane.EvalError, match="revolute and prismatic"):
        m.udot(m.neutral_q(), np.zeros(6))
    g = kane.ModelBuilder()
    g.add_body("float", 1.0, np.eye(3) * 0.1, joint="free")
    g.add_joint_limit("float", -1.0, 1.0, kane.ImpactLimit(0.5))
    m = g.build()
    with pytest.raises(kane.ImpactError):
        kane.simulate_with_impacts(m, np.r_[m.neutral_q(), np.zeros(6)], (0, 0.1))


def test_contacts_reports_and_bad_states():
    m = ball_model()
    q = np.array([0.0, 0.0, 0.099, 1.0, 0.0, 0.0, 0.0])
    u = np.array([0.2, 0.0, -0.1, 0.0, 0.0, 0.0])
    c = m.contacts(q, u)
    assert set(c) == {"point", "normal", "force", "friction_force", "slip_velocity",
                      "normal_force", "penetration", "penetration_rate", "geometry_a",
                      "geometry_b"}
    # Closed form: delta = 1 mm, rate 0.1 m/s, f_n = k delta^1.5 (1 + c rate).
    fn = 1e5 * 1e-3**1.5 * (1 + 0.2 * 0.1)
    assert abs(c["normal_force"][0] - fn) < 1e-12 * fn
    assert np.allclose(c["point"], [[0.0, 0.0, -0.0005]], atol=1e-15)
    assert np.array_equal(c["normal"], [[0.0, 0.0, 1.0]])
    # Friction at slip 0.2 m/s: -mu fn v / sqrt(v^2 + vs^2).
    ft = -0.5 * fn * 0.2 / np.sqrt(0.04 + 1e-6)
    assert abs(c["friction_force"][0, 0] - ft) < 1e-12 * abs(ft)
    assert np.allclose(c["force"][0], [ft, 0.0, fn], rtol=1e-15)
    assert c["geometry_a"].tolist() == [1] and c["geometry_b"].tolist() == [0]
    # Out of contact: empty arrays of the documented shapes.
    q[2] = 1.0
    c = m.contacts(q, u)
    assert c["point"].shape == (0, 3) and c["normal_force"].shape == (0,)
    with pytest.raises(ValueError, match="`q`"):
        m.contacts(np.zeros(3), u)
    with pytest.raises(ValueError, match="`t`"):
        m.contacts(q, u, t=NAN)
    qb = q.copy()
    qb[0] = NAN
    with pytest.raises(kane.EvalError):
        m.contacts(qb, u)
    plain = ball_builder().build()
    with pytest.raises(ValueError, match="no compliant contact"):
        plain.contacts(q, u)
    assert plain.contact_geometry_names == [] and plain.impact_limits == []


def test_point_contact_and_impact_run_refuse_bad_input():
    for kw, match in [(dict(restitution=1.5), "restitution"), (dict(restitution=NAN), "restitution"),
                      (dict(friction=-1.0), "friction"), (dict(normal=(0, 0, 0)), "normal"),
                      (dict(normal=(0, NAN, 1)), "normal"), (dict(point=(INF, 0, 0)), "point"),
                      (dict(offset=NAN), "offset")]:
        with pytest.raises(kane.ImpactError, match=match):
            kane.PointContact("ball", **kw)
    with pytest.raises(ValueError, match="point"):
        kane.PointContact("ball", point=(0, 0))
    m = ball_model()
    y0 = np.r_[[0, 0, 0.5, 1, 0, 0, 0], np.zeros(6)]
    ok = kane.PointContact("ball", offset=0.1, restitution=0.5)
    with pytest.raises(ValueError, match="no body named `moon`"):
        kane.simulate_with_impacts(m, y0, (0, 1), [kane.PointContact("moon")])
    with pytest.raises(ValueError, match="PointContact"):
        kane.simulate_with_impacts(m, y0, (0, 1), [ok, 3])
    with pytest.raises(ValueError, match="rk4"):
        kane.simulate_with_impacts(m, y0, (0, 1), [ok], method="rk4")
    with pytest.raises(ValueError, match="y0"):
        kane.simulate_with_impacts(m, y0[:5], (0, 1), [ok])
    with pytest.raises(ValueError, match="t_span"):
        kane.simulate_with_impacts(m, y0, (0, NAN), [ok])
    for name in ("rest_speed", "gap_tolerance", "event_time_tolerance"):
        with pytest.raises(kane.ImpactError, match=name):
            kane.simulate_with_impacts(m, y0, (0, 1), [ok], **{name: -1.0})
    with pytest.raises(kane.OdeError):
        kane.simulate_with_impacts(m, y0, (0, 1), [ok], rtol=-1.0)
    sol = kane.simulate_with_impacts(m, y0, (0, 1), [ok])
    assert sol.y.shape == (len(sol.t), 13) and sol.impacts


def test_urdf_collisions_and_limits():
    path = urdf_path("anymal_c/anymal.urdf")
    with pytest.raises(ValueError, match="CompliantContact"):
        kane.load_urdf(path, base="floating", contact=1.0)
    with pytest.raises(ValueError, match="ground_height"):
        kane.load_urdf(path, base="floating", contact=law(), ground_height=NAN)
    with pytest.raises(ValueError, match="joint_limits"):
        kane.load_urdf(path, base="floating", joint_limits="spring")
    m = kane.load_urdf(path, base="floating", contact=law())
    names = m.contact_geometry_names
    assert names[0] == "ground"
    assert {"LF_FOOT/0", "RF_FOOT/0", "LH_FOOT/0", "RH_FOOT/0", "base/0"} <= set(names)
    q, u = m.neutral_q(), np.zeros(m.nu)
    q[2] = 10.0
    assert m.contacts(q, u)["point"].shape == (0, 3)
    # Lowered until the feet are in the ground: every foot sphere touches
    # the ground, and only the ground.
    q[2] = -0.3
    c = m.contacts(q, u)
    touching = {names[a] for a in c["geometry_a"]}
    assert {"LF_FOOT/0", "RF_FOOT/0", "LH_FOOT/0", "RH_FOOT/0"} <= touching
    assert set(c["geometry_b"].tolist()) == {0}
    no_ground = kane.load_urdf(path, base="floating", contact=law(), ground_height=None)
    assert "ground" not in no_ground.contact_geometry_names
    # Panda's limits as springs: beyond joint1's lower limit -2.8973 by
    # 0.1 rad at rest, the limit adds the torque k * 0.1 on joint1, so
    # du/dt changes by M^-1 (k 0.1 e_1).
    p = urdf_path("panda/panda.urdf")
    free = kane.load_urdf(p, joint_dynamics="ignore", mimic="independent")
    k = 300.0
    lim = kane.load_urdf(p, joint_dynamics="ignore", mimic="independent",
                         joint_limits=kane.SpringDamperLimit(k, 5.0))
    q = np.zeros(free.nq)
    q[3] = -1.0  # joint4's range is [-3.0718, -0.0698]
    q[free.q_slice("panda_joint1")] = -2.8973 - 0.1
    u = np.zeros(free.nu)
    tau = np.zeros(free.nu)
    tau[free.u_slice("panda_joint1")] = k * 0.1
    expected = free.udot(q, u, tau=tau)
    assert np.allclose(lim.udot(q, u), expected, rtol=1e-12, atol=1e-12)
    imp = kane.load_urdf(p, joint_dynamics="ignore", mimic="independent",
                         joint_limits=kane.ImpactLimit(0.3))
    assert [n for n, _, _ in imp.impact_limits][:2] == ["panda_joint1", "panda_joint2"]
    assert np.array_equal(imp.udot(q, u), free.udot(q, u))


def test_contact_models_pickle_by_description():
    b = ball_builder()
    b.add_ground_plane()
    b.add_contact_geometry("ball", "sphere", body="ball", radius=0.1)
    b.add_compliant_contact(law())
    b.add_body("rod", 1.0, np.eye(3) * 0.1, axis=(0, 1, 0))
    b.add_joint_limit("rod", -0.5, 0.5, kane.ImpactLimit(0.4))
    urdf = kane.load_urdf(urdf_path("anymal_c/anymal.urdf"), base="floating", contact=law(),
                          ground_height=0.1, joint_limits=kane.SpringDamperLimit(100.0))
    for m in (b.build(), urdf):
        r = pickle.loads(pickle.dumps(m))
        assert r.contact_geometry_names == m.contact_geometry_names
        assert r.impact_limits == m.impact_limits
        q = m.neutral_q()
        q[2] = 0.05
        u = np.linspace(-0.2, 0.3, m.nu)
        assert np.array_equal(r.udot(q, u), m.udot(q, u))
        a, c = r.contacts(q, u), m.contacts(q, u)
        assert all(np.array_equal(a[k], c[k]) for k in a)
    # URDF limits survive the round trip: Panda beyond joint1's lower limit.
    p = kane.load_urdf(urdf_path("panda/panda.urdf"), joint_dynamics="ignore",
                       mimic="independent", joint_limits=kane.SpringDamperLimit(300.0, 5.0))
    q = np.zeros(p.nq)
    q[3], q[0] = -1.0, -3.0
    r = pickle.loads(pickle.dumps(p))
    assert np.array_equal(r.udot(q, np.zeros(p.nu)), p.udot(q, np.zeros(p.nu)))
    free = kane.load_urdf(urdf_path("panda/panda.urdf"), joint_dynamics="ignore",
                          mimic="independent")
    assert not np.array_equal(r.udot(q, np.zeros(p.nu)), free.udot(q, np.zeros(p.nu)))


def test_capsule_contacts_closed_form():
    # A capsule (radius r, half-length l) on a free body: upright (axis z)
    # with its lowest point delta below z = 0, one contact at the bottom end
    # sphere, point -delta/2 (midway between the deepest points), force
    # k delta^1.5; lying (axis along y: the pose turns G's z onto E's y), two
    # contacts at y = +-l.
    r, l, delta, k = 0.05, 0.2, 1e-3, 1e5
    for turned, centre, ys in [(False, l + r - delta, [0.0]), (True, r - delta, [-l, l])]:
        b = ball_builder()
        b.add_ground_plane()
        quat = (np.cos(np.pi / 4), -np.sin(np.pi / 4), 0.0, 0.0) if turned else (1, 0, 0, 0)
        b.add_contact_geometry("cap", "capsule", body="ball", radius=r, half_length=l,
                               pose=((0, 0, 0), quat))
        b.add_compliant_contact(law(dissipation=0.0))
        m = b.build()
        q = np.array([0.0, 0.0, centre, 1.0, 0.0, 0.0, 0.0])
        c = m.contacts(q, np.zeros(6))
        order = np.argsort(c["point"][:, 1])
        assert np.allclose(c["point"][order, 1], ys, atol=1e-12)
        assert np.allclose(c["point"][:, 2], -delta / 2, atol=1e-12)
        assert np.allclose(c["penetration"], delta, rtol=1e-9)
        assert np.allclose(c["normal_force"], k * delta**1.5, rtol=1e-9)
