"""Differential tests: eigrot.RigidTransform and eigrot.Slerp against scipy 1.17.

As in ``test_rotation_scipy.py``: the same inputs to both classes, results
compared (rotations as rotations, dual quaternions up to their overall sign),
and the same exception types for bad inputs.
"""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest
from eigrot import RigidTransform as ET
from eigrot import Rotation as E
from eigrot import Slerp as ESlerp
from hypothesis import given
from hypothesis import strategies as st

tr = pytest.importorskip("scipy.spatial.transform")
S, ST, SSlerp = tr.Rotation, tr.RigidTransform, tr.Slerp

rng0 = np.random.default_rng(29)


def rand_tf(shape, rng=rng0):
    q = rng.normal(size=tuple(shape) + (4,))
    t = rng.normal(size=tuple(shape) + (3,)) * 3
    return S.from_quat(q).as_matrix(), t


def mats(shape, rng=rng0):
    R, t = rand_tf(shape, rng)
    m = np.zeros(tuple(shape) + (4, 4))
    m[..., :3, :3] = R
    m[..., :3, 3] = t
    m[..., 3, 3] = 1
    return m


def both(fn_e, fn_s):
    try:
        rs = fn_s()
    except Exception as es:  # noqa: BLE001 - the type is what is compared
        with pytest.raises(type(es)):
            fn_e()
        return None, None
    return fn_e(), rs


def same_tf(e, s, atol=1e-12):
    assert e.shape == s.shape and e.single == s.single
    np.testing.assert_allclose(e.as_matrix(), s.as_matrix(), atol=atol)


SHAPES = [(), (1,), (4,), (2, 3), (0,)]


# ---------------------------------------------------------------- RigidTransform
@pytest.mark.parametrize("shape", SHAPES)
def test_from_as_matrix(shape):
    m = mats(shape)
    same_tf(ET.from_matrix(m), ST.from_matrix(m))
    same_tf(ET(m), ST(m))
    same_tf(ET(m, normalize=False, copy=False), ST(m, normalize=False, copy=False))


def test_from_matrix_normalizes_rotation_block():
    m = mats((5,))
    m[..., :3, :3] *= 1.5
    same_tf(ET.from_matrix(m), ST.from_matrix(m), atol=1e-10)


@pytest.mark.parametrize("shape", SHAPES)
def test_components(shape):
    R, t = rand_tf(shape)
    re, rs = E.from_matrix(R), S.from_matrix(R)
    e, s = ET.from_components(t, re), ST.from_components(t, rs)
    same_tf(e, s)
    te, ree = e.as_components()
    ts, rss = s.as_components()
    np.testing.assert_allclose(te, ts, atol=1e-13)
    np.testing.assert_allclose(ree.as_matrix(), rss.as_matrix(), atol=1e-13)
    np.testing.assert_allclose(e.translation, s.translation, atol=1e-13)
    np.testing.assert_allclose(e.rotation.as_matrix(), s.rotation.as_matrix(), atol=1e-13)
    same_tf(ET.from_rotation(re), ST.from_rotation(rs))
    same_tf(ET.from_translation(t), ST.from_translation(t))


@pytest.mark.parametrize(("ts", "rs"), [((), (4,)), ((4,), ()), ((2, 1), (3,)), ((3,), (4,))])
def test_components_broadcast(ts, rs):
    t = rng0.normal(size=ts + (3,))
    q = rng0.normal(size=rs + (4,))
    e, s = both(lambda: ET.from_components(t, E.from_quat(q)),
                lambda: ST.from_components(t, S.from_quat(q)))
    if s is not None:
        same_tf(e, s)


@pytest.mark.parametrize("shape", SHAPES)
def test_exp_coords(shape):
    e6 = rng0.normal(size=shape + (6,))
    e6[..., :3] *= 1.5
    e, s = ET.from_exp_coords(e6), ST.from_exp_coords(e6)
    same_tf(e, s)
    np.testing.assert_allclose(e.as_exp_coords(), s.as_exp_coords(), atol=1e-11)


def test_exp_coords_small_and_large_angles():
    e6 = np.array([[0, 0, 0, 1, 2, 3], [1e-5, 0, 0, 1, 2, 3], [1e-9, 2e-9, 0, 1, 0, 0],
                   [0, 0, 3.1, 1, 1, 1], [0.5, 0.5, 0.5, 0, 0, 0]])
    e, s = ET.from_exp_coords(e6), ST.from_exp_coords(e6)
    same_tf(e, s)
    np.testing.assert_allclose(e.as_exp_coords(), s.as_exp_coords(), atol=1e-10)


@given(st.lists(st.floats(-3, 3, allow_nan=False), min_size=6, max_size=6))
def test_exp_coords_hypothesis(v):
    e, s = ET.from_exp_coords(v), ST.from_exp_coords(v)
    same_tf(e, s, atol=1e-11)


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("scalar_first", [False, True])
def test_dual_quat(shape, scalar_first):
    m = mats(shape)
    e, s = ET.from_matrix(m), ST.from_matrix(m)
    de, ds = e.as_dual_quat(scalar_first=scalar_first), s.as_dual_quat(scalar_first=scalar_first)
    # a dual quaternion and its negative are the same transform
    sign = np.where(np.sum(de[..., :4] * ds[..., :4], axis=-1) < 0, -1.0, 1.0)[..., None]
    np.testing.assert_allclose(de, sign * ds, atol=1e-13)
    same_tf(ET.from_dual_quat(ds, scalar_first=scalar_first),
            ST.from_dual_quat(ds, scalar_first=scalar_first))
    # not normalised input is normalised as scipy does
    raw = ds * 2.0 + 0.01
    same_tf(ET.from_dual_quat(raw, scalar_first=scalar_first),
            ST.from_dual_quat(raw, scalar_first=scalar_first), atol=1e-12)


def test_dual_quat_zero_real_part():
    d = np.array([0, 0, 0, 0, 1, 2, 3, 4.0])
    same_tf(ET.from_dual_quat(d), ST.from_dual_quat(d))


@pytest.mark.parametrize(("ts", "vs"), [((), (3,)), ((), (5, 3)), ((5,), (3,)), ((5,), (5, 3)),
                                        ((2, 3), (3, 3)), ((5,), (4, 3)), ((1,), (3,))])
@pytest.mark.parametrize("inverse", [False, True])
def test_apply(ts, vs, inverse):
    m = mats(ts)
    v = rng0.normal(size=vs)
    e, s = both(lambda: ET.from_matrix(m).apply(v, inverse),
                lambda: ST.from_matrix(m).apply(v, inverse))
    if s is not None:
        assert e.shape == s.shape
        np.testing.assert_allclose(e, s, atol=1e-12)


@pytest.mark.parametrize(("a", "b"), [((), ()), ((), (4,)), ((4,), (4,)), ((4,), ()),
                                      ((2, 1), (1, 3)), ((3,), (4,))])
def test_mul_inv(a, b):
    ma, mb = mats(a), mats(b)
    e, s = both(lambda: ET.from_matrix(ma) * ET.from_matrix(mb),
                lambda: ST.from_matrix(ma) * ST.from_matrix(mb))
    if s is not None:
        same_tf(e, s)
    same_tf(ET.from_matrix(ma).inv(), ST.from_matrix(ma).inv())
    with pytest.raises(TypeError):
        ET.from_matrix(ma) * 2


@pytest.mark.parametrize("n", [0, 1, -1, 2, -3, 0.5, 1.7, np.float64(0.25), np.array(0.75)])
@pytest.mark.parametrize("shape", [(), (4,)])
def test_pow(n, shape):
    m = mats(shape)
    s = ST.from_matrix(m)
    # the definition, exp(n log T), through scipy's exponential coordinates
    same_tf(ET.from_matrix(m) ** n, ST.from_exp_coords(s.as_exp_coords() * n), atol=1e-12)
    if n in (0, 1, -1, 2, -3):
        same_tf(ET.from_matrix(m) ** n, s**n, atol=1e-12)


def test_difference_pow_is_exp_n_log():
    # scipy 1.17's compiled RigidTransform.__pow__ is off its own definition
    # exp(n log T) by up to ~1e-7 for fractional n; eigrot's is exact to rounding
    m = mats((20,), np.random.default_rng(1))
    s = ST.from_matrix(m)
    ref = ST.from_exp_coords(s.as_exp_coords() * 1.7).as_matrix()
    err_e = np.abs((ET.from_matrix(m) ** 1.7).as_matrix() - ref).max()
    err_s = np.abs((s**1.7).as_matrix() - ref).max()
    assert err_e < 1e-13
    assert err_e <= err_s


@pytest.mark.parametrize("shape", [(), (5,), (2, 3)])
@pytest.mark.parametrize("weighted", [False, True])
def test_mean(shape, weighted):
    rng = np.random.default_rng(2)
    base = ST.from_matrix(mats(()))
    small = ST.from_exp_coords(0.2 * rng.normal(size=shape + (6,)))
    m = (small * base).as_matrix()
    w = rng.uniform(0.2, 2, size=shape) if weighted else None
    axes = [None] if len(shape) < 2 else [None, 0, -1, (0, 1)]
    for axis in axes:
        e, s = both(lambda axis=axis: ET.from_matrix(m).mean(w, axis=axis),
                    lambda axis=axis: ST.from_matrix(m).mean(w, axis=axis))
        if s is not None:
            same_tf(e, s, atol=1e-10)


@pytest.mark.parametrize(("num", "shape"), [(None, None), (3, None), (None, (2, 3)), (None, 2),
                                            (2, 2)])
def test_identity(num, shape):
    e, s = both(lambda: ET.identity(num, shape=shape), lambda: ST.identity(num, shape=shape))
    if s is not None:
        same_tf(e, s)


def test_concatenate_and_container():
    a, b = mats(()), mats((3,))
    same_tf(ET.concatenate([ET.from_matrix(a), ET.from_matrix(b)]),
            ST.concatenate([ST.from_matrix(a), ST.from_matrix(b)]))
    same_tf(ET.concatenate(ET.from_matrix(b)), ST.concatenate(ST.from_matrix(b)))
    e, s = ET.from_matrix(b), ST.from_matrix(b)
    assert len(e) == len(s) == 3
    for idx in (0, -1, slice(0, 2), [2, 0], np.array([True, False, True])):
        same_tf(e[idx], s[idx])
    for x, y in zip(e, s):
        same_tf(x, y)
    e[1] = ET.from_matrix(a)
    s[1] = ST.from_matrix(a)
    same_tf(e, s)
    for f in (len, list, lambda r: r[0], lambda r: r.__setitem__(0, r)):
        x, y = both(lambda f=f: f(ET.identity()), lambda f=f: f(ST.identity()))
        assert x is None
    x, y = both(lambda: ET.concatenate([ET.identity(), 1]),
                lambda: ST.concatenate([ST.identity(), 1]))
    assert x is None
    x, y = both(lambda: e.__setitem__(0, 1), lambda: s.__setitem__(0, 1))
    assert x is None


@pytest.mark.parametrize("shape", [(), (3,)])
def test_repr_pickle_copy(shape):
    m = mats(shape)
    e = ET.from_matrix(m)
    assert repr(e).startswith("RigidTransform.from_matrix(array(")
    same_tf(eval(repr(e), {"RigidTransform": ET, "array": np.array}), ST.from_matrix(m), atol=1e-7)
    for f in (lambda r: pickle.loads(pickle.dumps(r)), copy.copy, copy.deepcopy):
        r = f(e)
        assert type(r) is ET
        np.testing.assert_array_equal(r.as_matrix(), e.as_matrix())


BAD = [
    lambda T, R: T.from_matrix(np.eye(3)),
    lambda T, R: T.from_matrix(np.ones((4, 4))),
    lambda T, R: T.from_matrix(np.diag([1, 1, -1, 1.0])),
    lambda T, R: T.from_rotation(np.eye(3)),
    lambda T, R: T.from_translation([1, 2]),
    lambda T, R: T.from_components([1, 2, 3], np.eye(3)),
    lambda T, R: T.from_exp_coords([1, 2, 3]),
    lambda T, R: T.from_dual_quat([1, 2, 3, 4]),
    lambda T, R: T.identity().apply([1, 2]),
    lambda T, R: T.identity(3) * T.identity(4),
    lambda T, R: T.identity(2, shape=2),
    lambda T, R: T.identity(3).mean([1, -1, 1]),
    lambda T, R: T.identity(3).mean([1, 1]),
    lambda T, R: T.identity() ** np.array([1.0, 2.0]),
]


@pytest.mark.parametrize("case", range(len(BAD)))
def test_bad_input_same_exception_type(case):
    e, s = both(lambda: BAD[case](ET, E), lambda: BAD[case](ST, S))
    assert e is None, "scipy accepted this input; the case list is wrong"


def test_float32_kept():
    m = mats((3,)).astype(np.float32)
    e = ET.from_matrix(m)
    assert e.dtype == np.float32
    for out in (e.as_matrix(), e.apply(np.ones(3, np.float32)), e.inv().as_matrix(),
                (e * e).as_matrix(), e.translation, e.as_dual_quat()):
        assert out.dtype == np.float32
    assert e.astype(np.float64).dtype == np.float64
    np.testing.assert_allclose(e.as_matrix(), ST.from_matrix(m).as_matrix(), atol=1e-6)


# ---------------------------------------------------------------- Slerp
@pytest.mark.parametrize("n", [2, 3, 10])
def test_slerp(n):
    rng = np.random.default_rng(n)
    times = np.cumsum(rng.uniform(0.1, 2, n))
    q = rng.normal(size=(n, 4))
    se, ss = ESlerp(times, E.from_quat(q)), SSlerp(times, S.from_quat(q))
    t = np.concatenate([rng.uniform(times[0], times[-1], 50), times])
    re, rs = se(t), ss(t)
    assert re.shape == rs.shape
    np.testing.assert_allclose(re.as_matrix(), rs.as_matrix(), atol=1e-12)
    one_e, one_s = se(times[0] + 0.01), ss(times[0] + 0.01)
    assert one_e.single and one_s.single
    np.testing.assert_allclose(one_e.as_matrix(), one_s.as_matrix(), atol=1e-12)
    np.testing.assert_allclose(se([]).as_quat().shape, ss([]).as_quat().shape)
    # the key times give the key rotations
    np.testing.assert_allclose(se(times).as_matrix(), E.from_quat(q).as_matrix(), atol=1e-12)


@given(st.lists(st.floats(0, 1, allow_nan=False), min_size=1, max_size=5), st.integers(0, 1000))
def test_slerp_hypothesis(t, seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(3, 4))
    times = [0.0, 0.4, 1.0]
    np.testing.assert_allclose(ESlerp(times, E.from_quat(q))(t).as_matrix(),
                               SSlerp(times, S.from_quat(q))(t).as_matrix(), atol=1e-12)


SLERP_BAD = [
    lambda R, Sl: Sl([0, 1], np.eye(3)),
    lambda R, Sl: Sl([0], R.identity(1)),
    lambda R, Sl: Sl(0, R.identity()),
    lambda R, Sl: Sl([0, 1, 2], R.identity(2)),
    lambda R, Sl: Sl([[0, 1]], R.identity(2)),
    lambda R, Sl: Sl([1, 0], R.identity(2)),
    lambda R, Sl: Sl([0, 0], R.identity(2)),
    lambda R, Sl: Sl([0, 1], R.identity(shape=(2, 2))),
    lambda R, Sl: Sl([0, 1], R.identity(2))(2.0),
    lambda R, Sl: Sl([0, 1], R.identity(2))(-0.1),
    lambda R, Sl: Sl([0, 1], R.identity(2))([[0.5]]),
]


@pytest.mark.parametrize("case", range(len(SLERP_BAD)))
def test_slerp_bad_input_same_exception_type(case):
    e, s = both(lambda: SLERP_BAD[case](E, ESlerp), lambda: SLERP_BAD[case](S, SSlerp))
    assert e is None


def test_slerp_extrapolate_opt_in():
    r = E.from_rotvec([[0, 0, 0], [0, 0, 0.5], [0, 0, 1.0]])
    s = ESlerp([0, 1, 2], r, extrapolate=True)
    # beyond either end the first / last interval's constant angular velocity continues
    np.testing.assert_allclose(s([-1.0, 3.0, 1.5]).as_rotvec(),
                               [[0, 0, -0.5], [0, 0, 1.5], [0, 0, 0.75]], atol=1e-12)
    with pytest.raises(ValueError, match="extrapolate"):
        ESlerp([0, 1, 2], r)(3.0)


def test_bool_like_scipy():
    # scipy's RigidTransform has no __bool__: bool() goes through __len__, which a
    # single transform lacks (TypeError); many transforms are truthy if non-empty
    for f in (lambda T: bool(T.identity()), lambda T: bool(T.identity(2)),
              lambda T: bool(T.identity(0))):
        e, s = both(lambda f=f: f(ET), lambda f=f: f(ST))
        assert e == s


def test_slerp_float32():
    r = E.from_rotvec(np.array([[0, 0, 0], [0, 0, 1.0]], np.float32))
    s = ESlerp([0, 1], r)
    out = s([0.25, 0.5])
    assert out.dtype == np.float32
    np.testing.assert_allclose(out.as_rotvec(), [[0, 0, 0.25], [0, 0, 0.5]], atol=1e-6)
