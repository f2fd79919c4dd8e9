"""Batches (threads, GIL released), pickling of every kind of model, a
process pool, and Python callbacks."""

import pickle
import threading
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import kane
from conftest import urdf_path
from test_rust_bits import builder_model


def states(m, n, seed=0):
    rng = np.random.default_rng(seed)
    Q = rng.uniform(-1, 1, (n, m.nq))
    U = rng.uniform(-1, 1, (n, m.nu))
    for name in m.joint_names:
        s = m.q_slice(name)
        if s.stop - s.start == 7:  # free joint: unit quaternion
            Q[:, s.start + 3 : s.start + 7] /= np.linalg.norm(Q[:, s.start + 3 : s.start + 7], axis=1)[:, None]
    return Q, U


def test_batch_equals_serial_bits(panda):
    Q, U = states(panda, 300)
    T = np.linspace(0, 1, 300)
    TAU = np.random.default_rng(1).uniform(-3, 3, (300, panda.nu))
    serial = np.array([panda.udot(Q[i], U[i], t=T[i], tau=TAU[i]) for i in range(300)])
    for threads in (None, 1, 2, 3):
        batch = panda.udot_batch(Q, U, T=T, TAU=TAU, threads=threads)
        assert np.array_equal(batch.view(np.uint64), serial.view(np.uint64))


def test_two_python_threads_run_concurrently(panda):
    """Two threads in udot_batch at once: both finish with the serial
    numbers, and the GIL is released meanwhile (the main thread keeps
    running Python while they compute)."""
    Q, U = states(panda, 20000, seed=3)
    ref = panda.udot_batch(Q, U, threads=1)
    out = [None, None]

    def work(k):
        out[k] = panda.udot_batch(Q, U, threads=1)

    ticks = 0
    th = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in th:
        t.start()
    while any(t.is_alive() for t in th):
        ticks += 1
        time.sleep(0.001)
    for t in th:
        t.join()
    assert all(np.array_equal(o, ref) for o in out)
    assert ticks > 3  # Python ran while both batches computed


def test_simulate_batch_equals_serial():
    r = kane.models.space_robot()
    y0 = r.initial_state()
    Y0 = np.tile(y0, (3, 1))
    Y0[:, 10] += [0.0, 0.01, 0.02]
    t_eval = np.linspace(0, 2, 5)
    sols = kane.simulate_batch(r.model, Y0, (0.0, 2.0), t_eval=t_eval, threads=2)
    for i, s in enumerate(sols):
        ref = kane.simulate(r.model, Y0[i], (0.0, 2.0), t_eval=t_eval)
        assert np.array_equal(s.y, ref.y) and s.stats == ref.stats


def all_models():
    return {
        "urdf_fixed": kane.load_urdf(urdf_path("ur5/ur5.urdf"), gravity=(0, 0, -3.7)),
        "urdf_floating": kane.load_urdf(urdf_path("anymal_c/anymal.urdf"), base="floating"),
        "urdf_damping": kane.load_urdf(urdf_path("panda/panda.urdf"), joint_dynamics="damping",
                                       mimic="independent"),
        "builder": builder_model(),
        "space_robot": kane.models.space_robot(satellite_mass=7.0).model,
    }


def fingerprint(m, seed=5):
    Q, U = states(m, 4, seed)
    return m.udot_batch(Q, U, T=np.full(4, 0.3), threads=1)


def test_pickle_round_trip_every_kind():
    for name, m in all_models().items():
        m2 = pickle.loads(pickle.dumps(m))
        assert (m2.nq, m2.nu, m2.joint_names) == (m.nq, m.nu, m.joint_names), name
        assert np.array_equal(fingerprint(m2), fingerprint(m)), name
    r = kane.models.space_robot(length=1.2)
    r2 = pickle.loads(pickle.dumps(r))
    assert r2.params == r.params
    s = kane.Sinusoid(1.0, 2.0, phase=0.5)
    assert pickle.loads(pickle.dumps(s)).sample(0.3) == s.sample(0.3)


def _remote(m):
    return fingerprint(m)


def test_process_pool():
    models = all_models()
    with ProcessPoolExecutor(max_workers=2) as ex:
        results = dict(zip(models, ex.map(_remote, models.values())))
    for name, m in models.items():
        assert np.array_equal(results[name], fingerprint(m)), name


def test_python_callbacks_and_their_pickling():
    b = kane.ModelBuilder()
    b.add_body("bob", 2.0, np.eye(3) * 0.01, center_of_mass=(0, 0, -1), axis=(0, 1, 0))
    calls = []

    def damper(t, q, u):
        calls.append(t)
        return -0.5 * u

    b.add_force(damper)
    m = b.build()
    ud = m.udot([0.3], [1.0])
    # Compare with the library's own damper on the same pendulum.
    b2 = kane.ModelBuilder()
    b2.add_body("bob", 2.0, np.eye(3) * 0.01, center_of_mass=(0, 0, -1), axis=(0, 1, 0))
    b2.add_spring_damper(0, 0.0, damping=0.5)
    assert np.allclose(ud, b2.build().udot([0.3], [1.0]), rtol=0, atol=1e-15)
    assert calls
    with pytest.raises(TypeError, match="Python"):
        pickle.dumps(m)
    # A failing callback: EvalError caused by the Python exception.
    b3 = kane.ModelBuilder()
    b3.add_body("bob", 2.0, np.eye(3) * 0.01, axis=(0, 1, 0))
    b3.add_force(lambda t, q, u: 1 / 0)
    m3 = b3.build()
    with pytest.raises(kane.EvalError) as e:
        m3.udot([0.0], [0.0])
    assert isinstance(e.value.__cause__, ZeroDivisionError)
    # A Python prescribed motion.
    b4 = kane.ModelBuilder()
    b4.add_body("arm", 1.0, np.eye(3) * 0.1, axis=(0, 0, 1),
                motion=lambda t: (np.sin(t), np.cos(t), -np.sin(t)))
    b4.add_body("tip", 1.0, np.eye(3) * 0.1, parent=0, axis=(0, 0, 1),
                parent_placement=((1, 0, 0), (1, 0, 0, 0)))
    m4 = b4.build()
    assert m4.nu == 1 and np.isfinite(m4.udot([0.1], [0.2], t=0.4)).all()
    with pytest.raises(TypeError):
        pickle.dumps(m4)
    # Callbacks also work inside a parallel batch (they take the GIL).
    Q = np.zeros((64, 1))
    U = np.ones((64, 1))
    assert np.array_equal(m.udot_batch(Q, U, threads=2), np.tile(ud * 0 + m.udot([0], [1]), (64, 1)))
