"""Bad inputs raise the documented exceptions; array-likes of any memory
order and numeric dtype are accepted; results are new arrays."""

import numpy as np
import pytest

import kane
from conftest import urdf_path


def state(m):
    q = np.linspace(0.1, 0.7, m.nq)
    u = np.linspace(-0.3, 0.3, m.nu)
    return q, u


def test_array_likes_and_orders(panda):
    q, u = state(panda)
    ref = panda.udot(q, u)
    assert np.array_equal(panda.udot(list(q), tuple(u)), ref)
    qs = np.zeros(2 * panda.nq)
    qs[::2] = q  # a strided view
    assert np.array_equal(panda.udot(qs[::2], u), ref)
    Q = np.asfortranarray(np.tile(q, (5, 1)))
    U = np.asfortranarray(np.tile(u, (5, 1)))
    assert np.array_equal(panda.udot_batch(Q, U), np.tile(ref, (5, 1)))
    assert np.array_equal(panda.udot(q.astype(np.float32).astype(np.float64), u),
                          panda.udot(q.astype(np.float32), u))
    # Results are new arrays, not views of the inputs or of each other.
    a, b = panda.udot(q, u), panda.udot(q, u)
    assert a is not b and not np.shares_memory(a, b)
    a[:] = 0
    assert np.array_equal(panda.udot(q, u), ref)


@pytest.mark.parametrize("bad", [np.zeros(3), np.zeros((9, 1)), [], 1.0])
def test_wrong_shapes(panda, bad):
    _, u = state(panda)
    with pytest.raises(ValueError, match="`q`"):
        panda.udot(bad, u)


@pytest.mark.parametrize("bad", [np.array(["a"] * 9), np.array([object()] * 9),
                                 np.ones(9, dtype=complex), "abcdefghi", {"a": 1}])
def test_wrong_dtypes(panda, bad):
    _, u = state(panda)
    with pytest.raises(ValueError):
        panda.udot(bad, u)


def test_non_finite(panda):
    q, u = state(panda)
    for bad in (np.nan, np.inf, -np.inf):
        qb = q.copy()
        qb[3] = bad
        with pytest.raises(kane.EvalError, match="not finite"):
            panda.udot(qb, u)
        ub = u.copy()
        ub[0] = bad
        with pytest.raises(kane.EvalError):
            panda.udot(q, ub)
        with pytest.raises(ValueError, match="tau"):
            panda.udot(q, u, tau=np.full(panda.nu, bad))
        with pytest.raises(ValueError, match="`t`"):
            panda.udot(q, u, t=bad)
        with pytest.raises(kane.EvalError):
            panda.mass_matrix(qb)


def test_batch_errors_name_the_row(panda):
    q, u = state(panda)
    Q = np.tile(q, (50, 1))
    U = np.tile(u, (50, 1))
    Q[17, 2] = np.nan
    Q[30, 2] = np.nan
    with pytest.raises(kane.EvalError, match="row 17"):
        panda.udot_batch(Q, U)
    with pytest.raises(ValueError, match="`U`"):
        panda.udot_batch(Q, U[:10])
    with pytest.raises(ValueError, match="threads"):
        panda.udot_batch(Q, U, threads=0)
    with pytest.raises(ValueError, match="`T`"):
        panda.udot_batch(np.tile(q, (50, 1)), U, T=np.full(50, np.nan))


def test_zero_quaternion(anymal):
    q = anymal.neutral_q()
    q[3:7] = 0.0
    with pytest.raises(kane.EvalError, match="quaternion"):
        anymal.udot(q, np.zeros(anymal.nu))


def test_simulate_bad_options():
    r = kane.models.space_robot()
    y0 = r.initial_state()
    with pytest.raises(kane.OdeError):
        kane.simulate(r.model, y0, (0.0, 1.0), rtol=-1e-8)
    with pytest.raises(kane.OdeError):
        kane.simulate(r.model, y0, (0.0, 1.0), atol=-1.0)
    with pytest.raises(kane.OdeError):
        kane.simulate(r.model, y0, (0.0, 1.0), method="rk4", dt=-0.1)
    with pytest.raises(ValueError, match="dt"):
        kane.simulate(r.model, y0, (0.0, 1.0), method="rk4")
    with pytest.raises(ValueError, match="method"):
        kane.simulate(r.model, y0, (0.0, 1.0), method="euler")
    with pytest.raises(kane.OdeError):
        kane.simulate(r.model, y0, (0.0, 1.0), t_eval=[2.0])
    with pytest.raises(ValueError):
        kane.simulate(r.model, y0[:5], (0.0, 1.0))
    with pytest.raises(kane.OdeError):
        r.simulate(rtol=-1.0, t_end=1.0)


def test_urdf_errors(tmp_path):
    with pytest.raises(kane.UrdfError, match="dynamics"):
        kane.load_urdf(urdf_path("panda/panda.urdf"))
    with pytest.raises(kane.UrdfError):
        kane.load_urdf(tmp_path / "missing.urdf")
    with pytest.raises(kane.UrdfError):
        kane.load_urdf_string("<robot name='x'><link name='a'/>")
    with pytest.raises(ValueError, match="base"):
        kane.load_urdf(urdf_path("ur5/ur5.urdf"), base="flying")
    closed = """<robot name="loop">
      <link name="a"/><link name="b"><inertial><mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
      <joint name="j2" type="revolute"><parent link="b"/><child link="a"/><axis xyz="0 0 1"/></joint>
    </robot>"""
    with pytest.raises(kane.UrdfError):
        kane.load_urdf_string(closed)
    with pytest.raises(ValueError, match="no joint"):
        kane.load_urdf(urdf_path("ur5/ur5.urdf")).q_slice("nope")


def test_builder_errors():
    b = kane.ModelBuilder()
    with pytest.raises(kane.BuildError, match="mass"):
        b.add_body("a", -1.0, np.eye(3) * 0.1, axis=(0, 0, 1))
    with pytest.raises(ValueError, match="axis"):
        b.add_body("a", 1.0, np.eye(3) * 0.1)
    with pytest.raises(ValueError, match="parent"):
        b.add_body("a", 1.0, np.eye(3) * 0.1, axis=(0, 0, 1), parent=3)
    with pytest.raises(kane.BuildError):
        b.add_body("a", 1.0, np.diag([1.0, 1.0, 5.0]), axis=(0, 0, 1))  # triangle inequality
    with pytest.raises(ValueError, match="quaternion"):
        b.add_body("a", 1.0, np.eye(3) * 0.1, axis=(0, 0, 1),
                   parent_placement=((0, 0, 0), (2, 0, 0, 0)))
    b.add_body("a", 1.0, np.eye(3) * 0.1, axis=(0, 0, 1))
    with pytest.raises(kane.BuildError, match="a"):
        b.add_body("a", 1.0, np.eye(3) * 0.1, axis=(0, 0, 1))  # duplicate name
    m = b.build()
    assert m.nu == 1
    with pytest.raises(kane.BuildError, match="already built"):
        b.build()
    with pytest.raises(kane.BuildError, match="already built"):
        b.add_gravity()
