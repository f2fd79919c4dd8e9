"""`Model.udot(..., out=...)`: the result written into a caller's array and
that array returned; every other `out` (another type, dtype, shape, memory
order, byte order, a read-only array) raises ValueError naming `out` and
leaves it unchanged; an evaluation error leaves it unchanged too; `out` may
be one of the inputs. A property test draws arbitrary candidates."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import kane

SETTINGS = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


def state(m):
    q = np.linspace(0.1, 0.7, m.nq)
    u = np.linspace(-0.3, 0.3, m.nu)
    tau = np.linspace(-2.0, 3.0, m.nu)
    return q, u, tau


def test_out_is_returned_with_the_same_bits(panda):
    q, u, tau = state(panda)
    ref = panda.udot(q, u, 0.25, tau)
    out = np.full(panda.nu, np.nan)
    r = panda.udot(q, u, 0.25, tau, out)
    assert r is out
    assert out.tobytes() == ref.tobytes()
    r = panda.udot(q, u, t=0.25, tau=tau, out=out)
    assert r is out and out.tobytes() == ref.tobytes()
    # out=None is the default: a new array.
    a = panda.udot(q, u, 0.25, tau, out=None)
    assert a is not out and a.tobytes() == ref.tobytes()


@pytest.mark.parametrize("which", ["u", "tau"])
def test_out_may_alias_an_input(panda, which):
    q, u, tau = state(panda)
    ref = panda.udot(q, u, tau=tau)
    args = {"u": u.copy(), "tau": tau.copy()}
    r = panda.udot(q, args["u"], tau=args["tau"], out=args[which])
    assert r is args[which]
    assert r.tobytes() == ref.tobytes()


def test_out_views_of_a_larger_buffer(panda):
    q, u, tau = state(panda)
    ref = panda.udot(q, u, tau=tau)
    buf = np.zeros(3 * panda.nu)
    view = buf[panda.nu:2 * panda.nu]  # contiguous view
    assert panda.udot(q, u, tau=tau, out=view) is view
    assert np.array_equal(buf[panda.nu:2 * panda.nu], ref)
    assert not buf[:panda.nu].any() and not buf[2 * panda.nu:].any()


def bad_outs(nu):
    ro = np.zeros(nu)
    ro.flags.writeable = False
    return [
        ("list", [0.0] * nu),
        ("float32", np.zeros(nu, np.float32)),
        ("int64", np.zeros(nu, np.int64)),
        ("complex", np.zeros(nu, complex)),
        ("object", np.zeros(nu, object)),
        ("big-endian", np.zeros(nu, ">f8")),
        ("short", np.zeros(nu - 1)),
        ("long", np.zeros(nu + 1)),
        ("2-D", np.zeros((nu, 1))),
        ("0-D", np.zeros(())),
        ("strided", np.zeros(2 * nu)[::2]),
        ("reversed", np.zeros(nu)[::-1]),
        ("read-only", ro),
        ("scalar", 1.0),
    ]


@pytest.mark.parametrize("i", range(14))
def test_bad_out_raises_and_is_left_alone(panda, i):
    q, u, tau = state(panda)
    name, bad = bad_outs(panda.nu)[i]
    before = bad.copy() if isinstance(bad, np.ndarray) else None
    with pytest.raises(ValueError, match="`out`"):
        panda.udot(q, u, tau=tau, out=bad)
    if before is not None:
        assert before.tobytes() == bad.tobytes(), name


def test_evaluation_error_leaves_out_unchanged(panda):
    q, u, tau = state(panda)
    out = np.full(panda.nu, 7.0)
    q[2] = np.nan
    with pytest.raises(kane.EvalError):
        panda.udot(q, u, tau=tau, out=out)
    assert np.array_equal(out, np.full(panda.nu, 7.0))
    with pytest.raises(ValueError, match="`t`"):
        panda.udot(state(panda)[0], u, t=np.inf, out=out)
    assert np.array_equal(out, np.full(panda.nu, 7.0))


DTYPES = [np.float64, np.float32, np.int64, np.bool_, complex, object, ">f8", "<f8"]


@st.composite
def out_candidate(draw, nu):
    kind = draw(st.sampled_from(["array", "list", "none", "scalar", "alias"]))
    if kind == "list":
        return draw(st.lists(st.floats(), max_size=nu + 2))
    if kind == "none":
        return None
    if kind == "scalar":
        return draw(st.one_of(st.floats(), st.integers(), st.text(max_size=2)))
    if kind == "alias":
        return "alias"
    shape = draw(st.one_of(
        st.just((nu,)),
        st.tuples(st.integers(0, nu + 2)),
        st.tuples(st.integers(0, 3), st.integers(0, nu + 1)),
        st.just(()),
    ))
    dtype = draw(st.sampled_from(DTYPES))
    step = draw(st.sampled_from([1, 1, 2, -1]))
    n = int(np.prod(shape)) if shape else 1
    base = np.zeros(max(n, 1) * abs(step) + 1, dtype=dtype)
    offset = draw(st.sampled_from([0, 1]))
    if dtype in (np.float64, "<f8", ">f8") and offset:
        # A misaligned float64 view: one byte into a byte buffer.
        raw = np.zeros(max(n, 1) * 8 * abs(step) + 16, np.uint8)
        flat = raw[1:1 + max(n, 1) * 8 * abs(step)].view(dtype)
    else:
        flat = base[offset:offset + max(n, 1) * abs(step)]
    flat = flat[::step][:n] if step > 0 else flat[::-1][:n]
    arr = flat.reshape(shape) if shape else flat[:1].reshape(())
    if draw(st.booleans()):
        arr.flags.writeable = False
    return arr


@given(data=st.data())
@SETTINGS
def test_out_property(panda, data):
    q, u, tau = state(panda)
    ref = panda.udot(q, u, tau=tau)
    cand = data.draw(out_candidate(panda.nu))
    if isinstance(cand, str) and cand == "alias":
        which = data.draw(st.sampled_from(["q", "u", "tau"]))
        ins = {"q": q.copy(), "u": u.copy(), "tau": tau.copy()}
        cand = ins[which]
        if cand.shape != (panda.nu,):  # q, when nq != nu
            with pytest.raises(ValueError, match="`out`"):
                panda.udot(ins["q"], ins["u"], tau=ins["tau"], out=cand)
            return
        r = panda.udot(ins["q"], ins["u"], tau=ins["tau"], out=cand)
        assert r is cand and r.tobytes() == ref.tobytes()
        return
    valid = (isinstance(cand, np.ndarray) and cand.dtype == np.float64
             and cand.dtype.isnative and cand.shape == (panda.nu,)
             and cand.flags.c_contiguous and cand.flags.aligned and cand.flags.writeable)
    before = cand.copy() if isinstance(cand, np.ndarray) else None
    try:
        r = panda.udot(q, u, tau=tau, out=cand)
    except ValueError as e:
        assert not valid, f"valid out refused: {e}"
        assert cand is not None
        assert "`out`" in str(e)
        if before is not None:
            assert before.tobytes() == cand.tobytes()
        return
    assert valid or cand is None, f"invalid out accepted: {cand!r}"
    if cand is None:
        assert r.tobytes() == ref.tobytes()
    else:
        assert r is cand and r.tobytes() == ref.tobytes()
