"""Differential tests: eigrot.Rotation against scipy.spatial.transform.Rotation (1.17).

Every method and keyword gets random inputs (hypothesis and seeded batches) and
edge cases, given to both classes; results are compared, rotations as
rotations where scipy's choice of representative (q or -q, an equivalent Euler
triple) is arbitrary. Bad inputs must raise the same exception type in both.
The deliberate differences (README, "eigrot.Rotation and scipy") each have a
test in the last section.
"""

from __future__ import annotations

import copy
import itertools
import pickle
import warnings

import eigrot
import numpy as np
import pytest
from eigrot import Rotation as E
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

S = pytest.importorskip("scipy.spatial.transform").Rotation

SEQS3 = ["".join(p) for p in itertools.product("xyz", repeat=3) if p[0] != p[1] and p[1] != p[2]]
SEQS = SEQS3 + [s.upper() for s in SEQS3]
SEQS12 = ["x", "y", "z", "xy", "yz", "zx", "XZ", "YX", "Z"]
SHAPES = [(), (1,), (5,), (2, 3), (0,)]

rng0 = np.random.default_rng(17)


def rand_q(shape, rng=rng0):
    return rng.normal(size=tuple(shape) + (4,))


def assert_same_rotation(a_xyzw, b_xyzw, atol=1e-12):
    """q and -q are the same rotation: compare |<a, b>| with 1 (normalised)."""
    a = np.asarray(a_xyzw, dtype=float)
    b = np.asarray(b_xyzw, dtype=float)
    assert a.shape == b.shape
    if a.size == 0:
        return
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    sign = np.where(np.sum(a * b, axis=-1) < 0, -1.0, 1.0)[..., None]
    # the chord |a - sign b| is half the angle between the rotations (to first order)
    ang = 2 * np.linalg.norm(a - sign * b, axis=-1)
    assert np.all(ang <= atol), f"max angle {np.max(ang)}"


def same(e, s, atol=1e-12):
    """An eigrot and a scipy Rotation hold the same rotations (and shape)."""
    assert e.shape == s.shape and e.single == s.single
    assert_same_rotation(e.as_quat(), s.as_quat(), atol)


def both(fn_e, fn_s):
    """Run both; return (result_e, result_s) or assert that both raise the same type."""
    try:
        rs = fn_s()
    except Exception as es:  # noqa: BLE001 - the type is what is compared
        with pytest.raises(type(es)):
            fn_e()
        return None, None
    return fn_e(), rs


quats = st.builds(
    lambda shape, seed: rand_q(shape, np.random.default_rng(seed)),
    st.sampled_from([(), (1,), (3,), (2, 2)]),
    st.integers(0, 2**32 - 1),
)
finite = st.floats(-10, 10, allow_nan=False, width=64)


# ---------------------------------------------------------------- construction and conversion
@given(quats, st.booleans())
def test_from_quat_as_quat(q, scalar_first):
    e, s = E.from_quat(q, scalar_first=scalar_first), S.from_quat(q, scalar_first=scalar_first)
    same(e, s)
    for canonical in (False, True):
        for sf in (False, True):
            np.testing.assert_allclose(e.as_quat(canonical, scalar_first=sf),
                                       s.as_quat(canonical, scalar_first=sf), atol=1e-15)


@pytest.mark.parametrize("normalize", [True, False])
@pytest.mark.parametrize("scalar_first", [True, False])
def test_constructor(normalize, scalar_first):
    q = rand_q((4,))
    qn = q / np.linalg.norm(q, axis=-1, keepdims=True)
    e = E(qn if not normalize else q, normalize=normalize, copy=True, scalar_first=scalar_first)
    s = S(qn if not normalize else q, normalize=normalize, copy=True, scalar_first=scalar_first)
    np.testing.assert_allclose(e.as_quat(), s.as_quat(), atol=1e-15)


def test_constructor_not_normalized_keeps_the_quaternion():
    q = np.array([0.0, 0.0, 2.0, 0.0])  # not unit
    for sf in (False, True):
        e = E(q, normalize=False, scalar_first=sf)
        s = S(q, normalize=False, scalar_first=sf)
        np.testing.assert_array_equal(e.as_quat(scalar_first=sf), s.as_quat(scalar_first=sf))
        np.testing.assert_allclose(E(q, scalar_first=sf).as_quat(scalar_first=sf),
                                   S(q, scalar_first=sf).as_quat(scalar_first=sf))
    # the input array is never modified, nor shared
    q0 = q.copy()
    r = E(q, normalize=False, copy=False, scalar_first=True)
    assert np.array_equal(q, q0)
    q[0] = 5.0
    assert r.as_quat(scalar_first=True)[0] == 0.0


def test_slerp_pickle():
    from eigrot import Slerp

    s = Slerp([0, 1, 2], E.from_rotvec([[0, 0, 0], [0, 0, 1.0], [0, 1.0, 0]]))
    s2 = pickle.loads(pickle.dumps(s))
    np.testing.assert_array_equal(s2([0.3, 1.7]).as_quat(), s([0.3, 1.7]).as_quat())


def test_canonical_edge_cases():
    # w = 0 and leading zeros: the first non-zero of x, y, z decides
    for q in ([0, 0, -1, 0], [0, -1, 1, 0], [-1, 1, 1, 0], [0, 0, 0, -1], [1, 0, 0, 0]):
        np.testing.assert_array_equal(E.from_quat(q).as_quat(canonical=True),
                                      S.from_quat(q).as_quat(canonical=True))


@pytest.mark.parametrize("shape", SHAPES)
def test_from_matrix_valid(shape):
    q = rand_q(shape)
    m = S.from_quat(q).as_matrix() if shape != (0,) else np.zeros((0, 3, 3))
    for assume_valid in (False, True):
        same(E.from_matrix(m, assume_valid=assume_valid),
             S.from_matrix(m, assume_valid=assume_valid))


@pytest.mark.parametrize("kind", ["scaled", "noisy", "tiny_noise", "sheared"])
def test_from_matrix_not_orthogonal_is_nearest_rotation(kind):
    rng = np.random.default_rng(5)
    m = S.random(20, rng=rng).as_matrix()
    if kind == "scaled":
        m = m * 3.0
    elif kind == "noisy":
        m = m + 0.1 * rng.normal(size=m.shape)
    elif kind == "tiny_noise":
        m = m + 1e-8 * rng.normal(size=m.shape)
    else:
        m = m @ np.array([[1, 0.3, 0], [0, 1, 0], [0, 0, 1.0]])
    # keep only positive determinants (the others are errors, tested below)
    m = m[np.linalg.det(m) > 0]
    same(E.from_matrix(m), S.from_matrix(m), atol=1e-10)
    same(E.from_matrix(m[0]), S.from_matrix(m[0]), atol=1e-10)


@pytest.mark.parametrize("bad_at", [0, 255, 256, 299])
def test_from_matrix_one_non_orthogonal_matrix_in_a_batch(bad_at):
    # Rotation.from_matrix first tries one kernel call that converts only when every
    # matrix is a rotation (tested 256 at a time); one that is not, anywhere in the
    # batch, takes the nearest-rotation path for it and leaves the others as they are.
    m = S.random(300, rng=np.random.default_rng(bad_at)).as_matrix()
    m[bad_at] *= 1.5
    same(E.from_matrix(m), S.from_matrix(m), atol=1e-12)


def test_matrix_to_quat_if_rotation():
    f = eigrot._core.matrix_to_quat_if_rotation
    m = S.random(40, rng=np.random.default_rng(3)).as_matrix()
    np.testing.assert_array_equal(f(m, 1e-12, 1e-6), eigrot.matrix_to_quat(m))
    np.testing.assert_array_equal(f(m[7], 1e-12, 1e-6), eigrot.matrix_to_quat(m[7]))
    assert f(np.zeros((0, 3, 3)), 1e-12, 1e-6).shape == (0, 4)
    off = m.copy()
    off[39, 0, 0] += 1e-9
    assert f(off, 1e-12, 1e-6) is None
    assert f(off, 1e-8, 1e-6) is not None  # the float64 tolerance applies to float64
    m32 = m.astype(np.float32)
    q32 = f(m32, 0.0, 1e-6)  # float32: its own tolerance
    assert q32 is not None and q32.dtype == np.float32
    np.testing.assert_array_equal(q32, eigrot.matrix_to_quat(m32))
    assert f(m32, 0.0, 0.0) is None  # float32 rounding exceeds a zero tolerance
    with pytest.raises(ValueError, match=r"Rotation.from_matrix: argument 'matrix' must have"):
        f(np.zeros((2, 3)), 1e-12, 1e-6)


def test_from_matrix_non_positive_determinant():
    for m in (np.diag([1.0, 1.0, -1.0]), np.zeros((3, 3)), np.stack([np.eye(3), -np.eye(3)])):
        e, s = both(lambda m=m: E.from_matrix(m), lambda m=m: S.from_matrix(m))
        assert e is None


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("degrees", [False, True])
def test_rotvec(shape, degrees):
    rv = rng0.normal(size=shape + (3,)) * (100 if degrees else 2)
    e, s = E.from_rotvec(rv, degrees=degrees), S.from_rotvec(rv, degrees=degrees)
    same(e, s)
    np.testing.assert_allclose(e.as_rotvec(degrees=degrees), s.as_rotvec(degrees=degrees),
                               atol=1e-12)


def test_rotvec_edges():
    rv = np.array([[0, 0, 0], [1e-10, 0, 0], [np.pi, 0, 0], [0, 0, -np.pi], [3.14159, 0, 0],
                   [0, 7, 0], [1e-3, 1e-3, 0]])
    e, s = E.from_rotvec(rv), S.from_rotvec(rv)
    same(e, s)
    # half turns: rv and -rv are the same rotation; compare as rotations
    same(E.from_rotvec(e.as_rotvec()), S.from_rotvec(s.as_rotvec()))
    np.testing.assert_allclose(e.magnitude(), s.magnitude(), atol=1e-12)


@pytest.mark.parametrize("shape", SHAPES)
def test_mrp(shape):
    p = rng0.normal(size=shape + (3,))
    e, s = E.from_mrp(p), S.from_mrp(p)
    same(e, s)
    q = rand_q(shape)
    np.testing.assert_allclose(E.from_quat(q).as_mrp(), S.from_quat(q).as_mrp(), atol=1e-13)


@pytest.mark.parametrize("seq", SEQS + SEQS12)
@pytest.mark.parametrize("degrees", [False, True])
def test_from_euler(seq, degrees):
    n = len(seq)
    for shape in [(), (4,), (2, 3)]:
        a = rng0.uniform(-np.pi, np.pi, size=shape + (n,)) * (180 / np.pi if degrees else 1)
        same(E.from_euler(seq, a, degrees=degrees), S.from_euler(seq, a, degrees=degrees))
    if n == 1:  # scipy's scalar rule: a float (or shape (1,)) is one rotation
        same(E.from_euler(seq, 0.3, degrees=degrees), S.from_euler(seq, 0.3, degrees=degrees))
        same(E.from_euler(seq, [0.3], degrees=degrees), S.from_euler(seq, [0.3], degrees=degrees))
        same(E.from_euler(seq, [[0.3], [0.1]]), S.from_euler(seq, [[0.3], [0.1]]))


@pytest.mark.parametrize("seq", SEQS)
def test_as_euler(seq):
    q = rand_q((50,))
    e, s = E.from_quat(q), S.from_quat(q)
    ae, as_ = e.as_euler(seq), s.as_euler(seq)
    # away from gimbal lock the angles are unique but for +-pi on the outer ones
    d = (ae - as_ + np.pi) % (2 * np.pi) - np.pi
    np.testing.assert_allclose(d, 0, atol=1e-10)
    np.testing.assert_allclose(e.as_euler(seq, degrees=True), np.degrees(ae), atol=1e-12)
    same(E.from_euler(seq, ae), S.from_euler(seq, as_), atol=1e-10)


@pytest.mark.parametrize("seq", ["xyz", "ZYX", "zxz", "XYX"])
def test_as_euler_gimbal_lock_warns_like_scipy(seq):
    proper = seq[0].lower() == seq[2].lower()
    mid = [0.0, np.pi] if proper else [np.pi / 2, -np.pi / 2]
    for m in mid:
        a = np.array([0.3, m, 0.2])
        e, s = E.from_euler(seq, a), S.from_euler(seq, a)
        with pytest.warns(UserWarning) as rec:
            ae = e.as_euler(seq)
        assert any(issubclass(w.category, eigrot.GimbalLockWarning) for w in rec)
        with pytest.warns(UserWarning):
            as_ = s.as_euler(seq)
        # both reproduce the rotation
        same(E.from_euler(seq, ae), S.from_euler(seq, as_), atol=1e-12)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            e.as_euler(seq, suppress_warnings=True)
            s.as_euler(seq, suppress_warnings=True)
            e.as_euler(seq, gimbal="ignore")
        with pytest.raises(eigrot.GimbalLockError):
            e.as_euler(seq, gimbal="raise")


@given(st.lists(finite, min_size=3, max_size=3), st.sampled_from(SEQS))
def test_euler_round_trip_hypothesis(a, seq):
    e, s = E.from_euler(seq, a), S.from_euler(seq, a)
    same(e, s, atol=1e-11)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        same(E.from_euler(seq, e.as_euler(seq)), s, atol=1e-10)


def orthogonal_axes(rng, n=3):
    m = S.random(rng=rng).as_matrix()
    return m[:n]  # rows orthonormal: consecutive axes orthogonal


@pytest.mark.parametrize("order", ["e", "i", "extrinsic", "intrinsic"])
@pytest.mark.parametrize("n", [1, 2, 3])
def test_davenport(order, n):
    rng = np.random.default_rng(n)
    axes = orthogonal_axes(rng, n)
    for shape in [(), (6,)]:
        ang = rng.uniform(-np.pi, np.pi, size=shape + (n,))
        e, s = E.from_davenport(axes, order, ang), S.from_davenport(axes, order, ang)
        same(e, s, atol=1e-12)
    if n == 3:
        q = rand_q((40,))
        de = E.from_quat(q).as_davenport(axes, order)
        ds = S.from_quat(q).as_davenport(axes, order)
        np.testing.assert_allclose((de - ds + np.pi) % (2 * np.pi) - np.pi, 0, atol=1e-9)
        same(E.from_davenport(axes, order, de), S.from_quat(q), atol=1e-10)
        np.testing.assert_allclose(E.from_quat(q).as_davenport(axes, order, degrees=True),
                                   np.degrees(de), atol=1e-10)
    # degrees
    ang = rng.uniform(-180, 180, size=(n,))
    same(E.from_davenport(axes, order, ang, degrees=True),
         S.from_davenport(axes, order, ang, degrees=True))


def test_davenport_errors():
    ax = np.eye(3)
    skew = np.array([[1, 0, 0], [1, 1, 0], [0, 0, 1.0]])
    cases = [
        (lambda R: R.from_davenport(ax, "x", [1, 2, 3])),
        (lambda R: R.from_davenport(skew, "e", [1, 2, 3])),
        (lambda R: R.from_davenport(ax[:, :2], "e", [1, 2, 3])),
        (lambda R: R.from_davenport(ax, "e", [1, 2])),
        (lambda R: R.identity().as_davenport(skew, "e")),
        (lambda R: R.identity().as_davenport(ax, "q")),
        (lambda R: R.identity().as_davenport(ax[:2], "e")),
    ]
    for c in cases:
        e, s = both(lambda c=c: c(E), lambda c=c: c(S))
        assert e is None


# ---------------------------------------------------------------- algebra
APPLY_SHAPES = [((), (3,)), ((), (5, 3)), ((5,), (3,)), ((5,), (5, 3)), ((5,), (1, 3)),
                ((1,), (3,)), ((2, 3), (3, 3)), ((2, 1), (4, 3)), ((0,), (3,)), ((5,), (4, 3))]


@pytest.mark.parametrize(("rshape", "vshape"), APPLY_SHAPES)
@pytest.mark.parametrize("inverse", [False, True])
def test_apply(rshape, vshape, inverse):
    q = rand_q(rshape)
    v = rng0.normal(size=vshape)
    e, s = both(lambda: E.from_quat(q).apply(v, inverse=inverse),
                lambda: S.from_quat(q).apply(v, inverse=inverse))
    if s is not None:
        assert e.shape == s.shape
        np.testing.assert_allclose(e, s, atol=1e-13)
    # lists work too
    if rshape == ():
        np.testing.assert_allclose(E.from_quat(q).apply([1, 2, 3], inverse),
                                   S.from_quat(q).apply([1, 2, 3], inverse), atol=1e-13)


@pytest.mark.parametrize(("a", "b"), [((), ()), ((), (4,)), ((4,), ()), ((4,), (4,)),
                                      ((1,), ()), ((4,), (1,)), ((2, 1), (1, 3)), ((3,), (4,))])
def test_mul(a, b):
    qa, qb = rand_q(a), rand_q(b)
    e, s = both(lambda: E.from_quat(qa) * E.from_quat(qb),
                lambda: S.from_quat(qa) * S.from_quat(qb))
    if s is not None:
        same(e, s)
    with pytest.raises(TypeError):
        E.from_quat(qa) * 2
    with pytest.raises(TypeError):
        2 * E.from_quat(qa)


@pytest.mark.parametrize("n", [0, 1, -1, 2, -3, 0.5, -0.25, 1.7, np.array(2.5), np.array([0.3])])
@pytest.mark.parametrize("shape", [(), (6,), (2, 2)])
def test_pow(n, shape):
    q = rand_q(shape)
    same(E.from_quat(q) ** n, S.from_quat(q) ** n, atol=1e-12)
    same(pow(E.from_quat(q), n), pow(S.from_quat(q), n), atol=1e-12)


def test_pow_errors():
    for f in (lambda R: pow(R.identity(), 2, 3), lambda R: R.identity() ** np.array([1.0, 2.0])):
        e, s = both(lambda f=f: f(E), lambda f=f: f(S))
        assert e is None


@pytest.mark.parametrize("shape", SHAPES)
def test_inv_magnitude(shape):
    q = rand_q(shape)
    e, s = E.from_quat(q), S.from_quat(q)
    same(e.inv(), s.inv())
    me, ms = e.magnitude(), s.magnitude()
    assert np.shape(me) == np.shape(ms)
    np.testing.assert_allclose(me, ms, atol=1e-13)


@pytest.mark.parametrize("atol", [None, 1e-3, 0.5])
@pytest.mark.parametrize("degrees", [False, True])
def test_approx_equal(atol, degrees):
    q = rand_q((30,))
    e, s = E.from_quat(q), S.from_quat(q)
    d = np.concatenate([np.zeros((10, 3)), rng0.normal(size=(20, 3)) * 1e-3])
    e2 = E.from_rotvec(d) * e
    s2 = S.from_rotvec(d) * s
    with warnings.catch_warnings(record=True) as we:
        warnings.simplefilter("always")
        re = e.approx_equal(e2, atol=atol, degrees=degrees)
    with warnings.catch_warnings(record=True) as ws:
        warnings.simplefilter("always")
        rs = s.approx_equal(s2, atol=atol, degrees=degrees)
    np.testing.assert_array_equal(re, rs)
    assert len(we) == len(ws)
    assert bool(E.from_quat([0, 0, 0, 1]).approx_equal(E.from_quat([0, 0, 0, -1])))
    e_, s_ = both(lambda: e.approx_equal(E.identity(3)), lambda: s.approx_equal(S.identity(3)))
    assert e_ is None


@pytest.mark.parametrize("shape", [(), (1,), (7,), (3, 4)])
@pytest.mark.parametrize("weighted", [False, True])
def test_mean(shape, weighted):
    rng = np.random.default_rng(3)
    base = rand_q(())
    q = (S.from_rotvec(0.3 * rng.normal(size=shape + (3,))) * S.from_quat(base)).as_quat()
    w = rng.uniform(0.1, 2, size=shape) if weighted else None
    axes = [None] if len(shape) < 2 else [None, 0, 1, -1, (0, 1), ()]
    for axis in axes:
        e, s = both(lambda axis=axis: E.from_quat(q).mean(w, axis=axis),
                    lambda axis=axis: S.from_quat(q).mean(w, axis=axis))
        if s is not None:
            same(e, s, atol=1e-10)


def test_mean_errors():
    q = rand_q((4,))
    cases = [
        lambda R: R.from_quat(np.zeros((0, 4)) + 1).mean(),
        lambda R: R.from_quat(q).mean([1, -1, 1, 1]),
        lambda R: R.from_quat(q).mean([1, 1]),
        lambda R: R.from_quat(q).mean(axis=1),
        lambda R: R.from_quat(q).mean(axis=[0]),
    ]
    for c in cases:
        e, s = both(lambda c=c: c(E), lambda c=c: c(S))
        assert e is None


@pytest.mark.parametrize("group", ["I", "O", "T", "C1", "C4", "D1", "D2", "D5"])
@pytest.mark.parametrize("axis", ["X", "y", "Z"])
def test_create_group(group, axis):
    e, s = E.create_group(group, axis), S.create_group(group, axis)
    same(e, s)  # same elements in the same order


def test_create_group_errors():
    for args in [(3,), ("A",), ("C0",), ("D-1",), ("C4", "w")]:
        e, s = both(lambda a=args: E.create_group(*a), lambda a=args: S.create_group(*a))
        assert e is None


@pytest.mark.parametrize("which", ["left", "right", "both", "none"])
@pytest.mark.parametrize("single", [False, True])
def test_reduce(which, single):
    q = rand_q(() if single else (10,))
    left = (E.create_group("O"), S.create_group("O")) if which in ("left", "both") else (None, None)
    right = ((E.create_group("D3"), S.create_group("D3")) if which in ("right", "both")
             else (None, None))
    re, li_e, ri_e = E.from_quat(q).reduce(left[0], right[0], return_indices=True)
    rs, li_s, ri_s = S.from_quat(q).reduce(left[1], right[1], return_indices=True)
    # the smallest magnitude is unique, the (l, r) reaching it need not be (groups
    # overlap): compare the magnitudes, and check eigrot's indices give its result
    np.testing.assert_allclose(re.magnitude(), rs.magnitude(), atol=1e-12)
    assert re.shape == rs.shape
    for a, b in ((li_e, li_s), (ri_e, ri_s)):
        assert (a is None) == (b is None)
        if a is not None:
            assert np.shape(a) == np.shape(b) and np.asarray(a).dtype.kind == "i"
    p = S.from_quat(q)
    if left[1] is not None:
        p = left[1][li_e[0] if single else li_e] * p
    if right[1] is not None:
        p = p * right[1][ri_e[0] if single else ri_e]
    if which == "none":
        same(re, S.from_quat(q))
    else:
        same(re, p, atol=1e-12)
    if which == "left" or which == "right":  # no ties with one group: same rotation
        same(re, rs, atol=1e-12)
    re2 = E.from_quat(q).reduce(left[0], right[0])
    np.testing.assert_allclose(re2.magnitude(), rs.magnitude(), atol=1e-12)


@pytest.mark.parametrize("n", [1, 2, 3, 10])
@pytest.mark.parametrize("weighted", [False, True])
@pytest.mark.parametrize("sensitivity", [False, True])
def test_align_vectors(n, weighted, sensitivity):
    rng = np.random.default_rng(n)
    b = rng.normal(size=(n, 3))
    a = S.random(rng=rng).apply(b) + 0.01 * rng.normal(size=(n, 3))
    w = rng.uniform(0.5, 2, n) if weighted else None
    e, s = both(lambda: E.align_vectors(a, b, w, sensitivity),
                lambda: S.align_vectors(a, b, w, sensitivity))
    if s is None:
        return
    assert len(e) == len(s)
    same(e[0], s[0], atol=1e-10)
    np.testing.assert_allclose(e[1], s[1], atol=1e-10)
    if sensitivity:
        np.testing.assert_allclose(e[2], s[2], rtol=1e-8, atol=1e-12)


def test_align_vectors_edge_cases():
    rng = np.random.default_rng(9)
    b = rng.normal(size=(5, 3))
    a = S.random(rng=rng).apply(b)
    w = np.ones(5)
    w[2] = np.inf
    for args in [(a, b, w), (a[0], b[0]), (a[:1], b[:1]), (b[0], -b[0]), ([1, 0, 0], [1, 0, 0]),
                 (a[:2], b[:2], [np.inf, 1.0])]:
        e, s = both(lambda args=args: E.align_vectors(*args),
                    lambda args=args: S.align_vectors(*args))
        if s is not None:
            np.testing.assert_allclose(e[0].apply(args[1]), s[0].apply(args[1]), atol=1e-9)
            np.testing.assert_allclose(e[1], s[1], atol=1e-9)
    bad = [(a, b[:4]), (a[:, :2], b[:, :2]), (a, b, -w), (a, b, np.full(5, np.inf)),
           (a, b, np.ones(4)), (a, b, w, True), (np.zeros(3), [1, 0, 0]), (a[None], b[None])]
    for args in bad:
        e, s = both(lambda args=args: E.align_vectors(*args),
                    lambda args=args: S.align_vectors(*args))
        assert e is None


# ---------------------------------------------------------------- factories
@pytest.mark.parametrize(("num", "shape"), [(None, None), (3, None), (0, None), (None, 4),
                                            (None, (2, 3)), (None, ()), (2, 3)])
def test_identity(num, shape):
    e, s = both(lambda: E.identity(num, shape=shape), lambda: S.identity(num, shape=shape))
    if s is not None:
        same(e, s)


@pytest.mark.parametrize(("num", "shape"), [(None, None), (3, None), (None, (2, 3)), (1, (2,))])
def test_random_same_stream_as_scipy(num, shape):
    for seed in (0, 12345, np.random.default_rng(4)):
        s_seed = copy.deepcopy(seed)
        e, s = both(lambda seed=seed: E.random(num, seed, shape=shape),
                    lambda s_seed=s_seed: S.random(num, s_seed, shape=shape))
        if s is not None:
            np.testing.assert_allclose(e.as_quat(), s.as_quat(), atol=1e-15)


def test_random_uniform():
    # the sample is uniform on SO(3): the angle's density is (1 - cos t) / pi
    t = E.random(20000, rng=1).magnitude()
    hist, edges = np.histogram(t, bins=10, range=(0, np.pi))
    cdf = (edges - np.sin(edges)) / np.pi
    expected = np.diff(cdf) * t.size
    assert np.all(np.abs(hist - expected) < 5 * np.sqrt(expected) + 5)


def test_concatenate():
    a, b, c = rand_q(()), rand_q((3,)), rand_q((2,))
    ee = E.concatenate([E.from_quat(a), E.from_quat(b), E.from_quat(c)])
    ss = S.concatenate([S.from_quat(a), S.from_quat(b), S.from_quat(c)])
    same(ee, ss)
    same(E.concatenate(E.from_quat(b)), S.concatenate(S.from_quat(b)))
    same(E.concatenate(E.from_quat(a)), S.concatenate(S.from_quat(a)))
    same(E.concatenate(E.from_quat(x) for x in (b, c)),
         S.concatenate([S.from_quat(x) for x in (b, c)]))
    for bad in ([E.identity(), 3], []):
        sbad = [S.identity(), 3] if bad else []
        e, s = both(lambda bad=bad: E.concatenate(bad), lambda sbad=sbad: S.concatenate(sbad))
        assert e is None


# ---------------------------------------------------------------- container protocol
INDEXERS = [0, -1, 3, slice(1, 4), slice(None, None, -2), [0, 2, 2], np.array([1, 0]),
            np.array([True, False, True, False, True]), np.int64(2), 10, -6,
            np.array([], dtype=int)]


@pytest.mark.parametrize("idx", INDEXERS, ids=repr)
def test_getitem(idx):
    q = rand_q((5,))
    e, s = both(lambda: E.from_quat(q)[idx], lambda: S.from_quat(q)[idx])
    if s is not None:
        same(e, s)


def test_getitem_nd():
    q = rand_q((2, 3))
    e, s = E.from_quat(q), S.from_quat(q)
    for idx in (0, 1, slice(0, 1), np.array([True, False])):
        same(e[idx], s[idx])
    same(e[1][2], s[1][2])


@pytest.mark.parametrize("idx", [0, slice(1, 3), [0, 4],
                                 np.array([True, False, True, False, True])],
                         ids=repr)
def test_setitem(idx):
    q = rand_q((5,))
    e, s = E.from_quat(q), S.from_quat(q)
    v = rand_q(() if isinstance(idx, int) else (np.arange(5)[idx].size,))
    e[idx] = E.from_quat(v)
    s[idx] = S.from_quat(v)
    same(e, s)
    # broadcasting one rotation into many
    e[idx] = E.identity()
    s[idx] = S.identity()
    same(e, s)


def test_single_protocol_errors():
    e, s = E.identity(), S.identity()
    for f in (len, list, lambda r: r[0], lambda r: r.__setitem__(0, r)):
        a, b = both(lambda f=f: f(e), lambda f=f: f(s))
        assert a is None
    a, b = both(lambda: E.identity(3).__setitem__(0, 1), lambda: S.identity(3).__setitem__(0, 1))
    assert a is None


@pytest.mark.parametrize("shape", [(), (0,), (4,), (2, 3)])
def test_shape_len_iter_bool(shape):
    q = rand_q(shape)
    e, s = E.from_quat(q), S.from_quat(q)
    assert e.shape == s.shape and e.single == s.single and bool(e) and bool(s)
    if shape:
        assert len(e) == len(s)
        le, ls = list(e), list(s)
        assert len(le) == len(ls)
        for x, y in zip(le, ls):
            same(x, y)


@pytest.mark.parametrize("shape", [(), (3,), (2, 2)])
def test_repr(shape):
    q = rand_q(shape)
    assert repr(E.from_quat(q)) == repr(S.from_quat(q).from_matrix(E.from_quat(q).as_matrix()))
    # and it evaluates back to the rotation
    from numpy import array  # noqa: F401 - used by eval

    # repr prints 8 digits
    same(eval(repr(E.from_quat(q)), {"Rotation": E, "array": np.array}), S.from_quat(q), atol=1e-7)


@pytest.mark.parametrize("shape", [(), (3,), (2, 2)])
def test_pickle_copy(shape):
    q = rand_q(shape)
    e = E.from_quat(q)
    for f in (lambda r: pickle.loads(pickle.dumps(r)), copy.copy, copy.deepcopy):
        r = f(e)
        assert type(r) is E
        np.testing.assert_array_equal(r.as_quat(), e.as_quat())
        assert r.shape == e.shape
    if shape:  # copies are independent
        r = copy.copy(e)
        r[0] = E.identity()
        assert not np.array_equal(r.as_quat(), e.as_quat())


def test_indexing_copies():
    e = E.from_quat(rand_q((4,)))
    part = e[1:3]
    e[1] = E.identity()
    assert not np.allclose(part[0].as_quat(), [0, 0, 0, 1])


# ---------------------------------------------------------------- bad input: same exception types
BAD = [
    lambda R: R.from_quat([0, 0, 0, 0]),
    lambda R: R.from_quat([[1, 0, 0, 0], [0, 0, 0, 0]]),
    lambda R: R.from_quat([0, 0, 1]),
    lambda R: R.from_quat(np.zeros((2, 5))),
    lambda R: R.from_quat("abcd"),
    lambda R: R.from_quat(np.ones(4, complex)),
    lambda R: R.from_matrix(np.eye(4)),
    lambda R: R.from_matrix(np.ones(3)),
    lambda R: R.from_rotvec([1, 2]),
    lambda R: R.from_rotvec(np.zeros((3, 4))),
    lambda R: R.from_mrp([1, 2, 3, 4]),
    lambda R: R.from_euler("xxz", [1, 2, 3]),
    lambda R: R.from_euler("xyZ", [1, 2, 3]),
    lambda R: R.from_euler("xyzx", [1, 2, 3, 4]),
    lambda R: R.from_euler("", []),
    lambda R: R.from_euler("abc", [1, 2, 3]),
    lambda R: R.from_euler("xyz", [1, 2]),
    lambda R: R.from_euler("x", [0.1, 0.2]),
    lambda R: R.identity().as_euler("xy"),
    lambda R: R.from_euler(None, [1, 2, 3]),
    lambda R: R.from_euler(3, [1, 2, 3]),
    lambda R: R.identity().as_euler(None),
    lambda R: R.identity().as_euler("xxy"),
    lambda R: R.identity().as_euler("xYz"),
    lambda R: R.identity().apply([1, 2]),
    lambda R: R.identity(5).apply(np.ones((4, 3))),
    lambda R: R.identity(3) * R.identity(4),
    lambda R: R.identity(-1),
    lambda R: R.identity(2, shape=3),
    lambda R: R.random(2, shape=3),
]


@pytest.mark.parametrize("case", range(len(BAD)))
def test_bad_input_same_exception_type(case):
    e, s = both(lambda: BAD[case](E), lambda: BAD[case](S))
    assert e is None, "scipy accepted this input; the case list is wrong"


def test_error_messages_name_the_function():
    with pytest.raises(ValueError, match=r"Rotation\.from_quat.*'quat'.*\(\.\.\., 4\).*\(3,\)"):
        E.from_quat([0, 0, 1])
    with pytest.raises(ValueError, match=r"Rotation\.apply.*'vectors'"):
        E.identity().apply([1, 2])
    with pytest.raises(ValueError, match=r"Rotation\.from_quat.*zero norm"):
        E.from_quat([0, 0, 0, 0])


# ---------------------------------------------------------------- eigrot extras
def test_dtype_astype_float32():
    q = rand_q((10,)).astype(np.float32)
    e = E.from_quat(q)
    assert e.dtype == np.float32
    for out in (e.as_quat(), e.as_matrix(), e.as_rotvec(), e.as_euler("xyz"), e.magnitude(),
                e.apply(np.ones(3, np.float32)), (e * e).as_quat(), e.inv().as_quat(),
                e.as_mrp()):
        assert out.dtype == np.float32
    assert e.astype(np.float64).dtype == np.float64
    same(e.astype(np.float64), S.from_quat(q), atol=1e-6)
    with pytest.raises(TypeError):
        e.astype(np.int32)
    assert E.from_matrix(e.as_matrix()).dtype == np.float32
    assert E.from_euler("xyz", np.zeros(3, np.float32)).dtype == np.float32


def test_opk_axis_angle():
    opk = rng0.uniform(-1, 1, size=(20, 3))
    e = E.from_opk(opk)
    np.testing.assert_allclose(e.as_matrix(), eigrot.opk_to_matrix(opk), atol=1e-15)
    np.testing.assert_allclose(e.as_opk(), opk, atol=1e-12)
    np.testing.assert_allclose(E.from_opk(np.degrees(opk), degrees=True).as_opk(degrees=True),
                               np.degrees(opk), atol=1e-10)
    # Wolf's object-to-image matrix is the transpose of the XYZ intrinsic (active) one
    same(e, S.from_euler("XYZ", opk).inv())
    axis = rng0.normal(size=(20, 3))
    ang = rng0.uniform(0, np.pi, 20)
    r = E.from_axis_angle(axis, ang)
    same(r, S.from_rotvec(axis / np.linalg.norm(axis, axis=1, keepdims=True) * ang[:, None]))
    ax2, an2 = r.as_axis_angle()
    np.testing.assert_allclose(an2, ang, atol=1e-12)
    np.testing.assert_allclose(ax2, axis / np.linalg.norm(axis, axis=1, keepdims=True), atol=1e-12)
    _, and_ = E.from_axis_angle(axis, np.degrees(ang), degrees=True).as_axis_angle(degrees=True)
    np.testing.assert_allclose(and_, np.degrees(ang), atol=1e-10)


def test_gimbal_keyword_validated():
    with pytest.raises(ValueError, match="gimbal"):
        E.identity().as_euler("xyz", gimbal="loud")


def test_gimbal_lock_warning_is_user_warning():
    assert issubclass(eigrot.GimbalLockWarning, UserWarning)
    assert issubclass(eigrot.GimbalLockError, ValueError)


# ---------------------------------------------------------------- documented differences
def test_difference_float32_kept():
    q = np.array([0, 0, 0, 1], np.float32)
    assert S.from_quat(q).as_quat().dtype == np.float64
    assert E.from_quat(q).as_quat().dtype == np.float32


def test_difference_nan_in_nan_out():
    q = [np.nan, 0, 0, 1]
    with pytest.raises(ValueError):
        S.from_quat(q)
    assert np.all(np.isnan(E.from_quat(q).as_matrix()))
    m = np.full((3, 3), np.nan)
    with pytest.raises(np.linalg.LinAlgError), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        S.from_matrix(m)
    assert np.all(np.isnan(E.from_matrix(m).as_quat()))


def test_difference_representative_from_rotvec_beyond_pi_and_mrp_beyond_1():
    # a rotation vector longer than pi: scipy's quaternion has w < 0, eigrot's
    # constructors other than from_quat return the canonical w >= 0 (same rotation)
    qs = S.from_rotvec([0, 0, 4.0]).as_quat()
    qe = E.from_rotvec([0, 0, 4.0]).as_quat()
    assert qs[3] < 0 <= qe[3]
    assert_same_rotation(qe, qs)
    qs = S.from_mrp([0, 0, 2.0]).as_quat()
    qe = E.from_mrp([0, 0, 2.0]).as_quat()
    assert qs[3] < 0 <= qe[3]
    assert_same_rotation(qe, qs)
    # from_quat keeps the sign given (as scipy)
    np.testing.assert_allclose(E.from_quat([0, 0, 0, -1]).as_quat(), [0, 0, 0, -1])


def test_difference_ellipsis_index():
    # scipy 1.17 indexes with quat[indexer, ...]: r[...] raises IndexError there;
    # eigrot gives all the rotations (numpy's meaning)
    with pytest.raises(IndexError):
        S.identity(3)[...]
    q = rand_q((3,))
    same(E.from_quat(q)[...], S.from_quat(q))


def test_difference_near_gimbal_lock_accurate_split():
    # 1e-8 rad from lock: scipy sets the third angle to 0 (an error of ~0.2 rad
    # in the outer angles); eigrot returns the actual split, reproducing the rotation
    a = np.array([0.3, np.pi / 2 - 1e-8, 0.2])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ae = E.from_euler("xyz", a).as_euler("xyz")
        as_ = S.from_euler("xyz", a).as_euler("xyz")
    assert as_[2] == 0.0
    np.testing.assert_allclose(ae, a, atol=1e-6)
    m = S.from_euler("xyz", a).as_matrix()
    err_e = np.abs(S.from_euler("xyz", ae).as_matrix() - m).max()
    err_s = np.abs(S.from_euler("xyz", as_).as_matrix() - m).max()
    assert err_e < 1e-12 and err_e <= err_s


def test_difference_tuple_index_is_numpy():
    # scipy 1.17 indexes with quat[(i, j), ...], which for a tuple acts as an
    # index array; eigrot indexes like numpy: r[i, j] is one rotation
    q = rand_q((2, 3))
    assert E.from_quat(q)[0, 1].single
    same(E.from_quat(q)[0, 1], S.from_quat(q[0, 1]))


def test_difference_slerp_times_float64():
    from eigrot import Slerp

    t = np.array([1.7e9, 1.7e9 + 1.0])
    s = Slerp(t, E.from_rotvec(np.array([[0, 0, 0], [0, 0, 1.0]], np.float32)))
    assert s.times.dtype == np.float64
    np.testing.assert_allclose(s(t[0] + 0.25).as_rotvec(), [0, 0, 0.25], atol=1e-6)


def test_difference_mul_not_renormalised():
    # scipy renormalises the product; eigrot's product of unit quaternions is
    # unit to rounding, and stays so over many compositions
    q = rand_q((1000,))
    e = E.from_quat(q)
    acc = E.identity(1000)
    for _ in range(200):  # 200 compositions of 1000 rotations each
        acc = e * acc
    n = np.linalg.norm(acc.as_quat(), axis=-1)
    assert np.all(np.abs(n - 1) < 1e-13)
    s = S.from_quat(q)
    sacc = S.identity(1000)
    for _ in range(200):
        sacc = s * sacc
    same(acc, sacc, atol=1e-11)


def test_difference_reduce_ties():
    # with overlapping groups several (l, r) reach the smallest magnitude; both
    # libraries return one of them (the magnitudes agree, test_reduce)
    q = rand_q((10,))
    re, li, ri = E.from_quat(q).reduce(E.create_group("O"), E.create_group("D3"),
                                       return_indices=True)
    rs = S.from_quat(q).reduce(S.create_group("O"), S.create_group("D3"))
    np.testing.assert_allclose(re.magnitude(), rs.magnitude(), atol=1e-12)
    g_o, g_d = E.create_group("O"), E.create_group("D3")
    np.testing.assert_allclose((g_o[li] * E.from_quat(q) * g_d[ri]).as_matrix(), re.as_matrix(),
                               atol=1e-12)


def test_scipy_dropin_example_prints_the_same_numbers():
    import pathlib
    import re
    import subprocess
    import sys

    ex = pathlib.Path(__file__).resolve().parents[1] / "examples" / "scipy_dropin.py"
    r = subprocess.run([sys.executable, str(ex)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    m = re.search(r"largest difference between the two runs: (\S+)", r.stdout)
    assert m and float(m.group(1)) < 1e-9, r.stdout


# ---------------------------------------------------------------- more hypothesis
@settings(max_examples=25)
@given(hnp.mutually_broadcastable_shapes(num_shapes=2, max_dims=3, max_side=3),
       st.integers(0, 2**32 - 1), st.booleans())
def test_apply_mul_broadcasting_hypothesis(shapes, seed, inverse):
    rng = np.random.default_rng(seed)
    sa, sb = shapes.input_shapes
    qa, qb = rng.normal(size=sa + (4,)), rng.normal(size=sb + (4,))
    v = rng.normal(size=sb + (3,))
    e, s = both(lambda: E.from_quat(qa) * E.from_quat(qb),
                lambda: S.from_quat(qa) * S.from_quat(qb))
    if s is not None:
        same(e, s, atol=1e-12)
    e, s = both(lambda: E.from_quat(qa).apply(v, inverse),
                lambda: S.from_quat(qa).apply(v, inverse))
    if s is not None:
        assert e.shape == s.shape
        np.testing.assert_allclose(e, s, atol=1e-12)
    e, s = both(lambda: E.from_quat(qa).approx_equal(E.from_quat(qb), atol=0.5),
                lambda: S.from_quat(qa).approx_equal(S.from_quat(qb), atol=0.5))
    if s is not None:
        assert np.shape(e) == np.shape(s)
        d = (S.from_quat(qb) * S.from_quat(qa).inv()).magnitude()
        ok = np.abs(d - 0.5) > 1e-9  # away from the threshold the answers agree
        np.testing.assert_array_equal(np.asarray(e)[ok], np.asarray(s)[ok])


@settings(max_examples=25)
@given(hnp.arrays(np.float64, st.sampled_from([(3,), (4, 3), (2, 2, 3)]),
                  elements=st.floats(-10, 10, allow_nan=False)),
       st.floats(-3, 3, allow_nan=False))
def test_rotvec_family_hypothesis(rv, n):
    e, s = E.from_rotvec(rv), S.from_rotvec(rv)
    same(e, s, atol=1e-12)
    same(E.from_rotvec(e.as_rotvec()), S.from_rotvec(s.as_rotvec()), atol=1e-12)
    np.testing.assert_allclose(e.magnitude(), s.magnitude(), atol=1e-12)
    same(E.from_mrp(e.as_mrp()), S.from_mrp(s.as_mrp()), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(e.as_mrp(), axis=-1) <= 1 + 1e-12, True)
    same(e.inv(), s.inv(), atol=1e-12)
    same(e**n, s**n, atol=1e-10)
    np.testing.assert_allclose(e.as_matrix(), s.as_matrix(), atol=1e-13)


@settings(max_examples=25)
@given(st.integers(0, 2**32 - 1), st.floats(0, 0.3), st.sampled_from([(), (3,)]))
def test_from_matrix_perturbed_hypothesis(seed, eps, shape):
    rng = np.random.default_rng(seed)
    m = S.random(shape=shape, rng=rng).as_matrix() + eps * rng.normal(size=shape + (3, 3))
    e, s = both(lambda: E.from_matrix(m), lambda: S.from_matrix(m))
    if s is not None:
        same(e, s, atol=1e-9)


@settings(max_examples=25)
@given(st.integers(0, 2**32 - 1), st.sampled_from(SEQS), st.booleans())
def test_as_euler_hypothesis(seed, seq, degrees):
    q = np.random.default_rng(seed).normal(size=(8, 4))
    e, s = E.from_quat(q), S.from_quat(q)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ae, as_ = e.as_euler(seq, degrees=degrees), s.as_euler(seq, degrees=degrees)
    same(E.from_euler(seq, ae, degrees=degrees), S.from_euler(seq, as_, degrees=degrees), atol=1e-9)


# ---------------------------------------------------------------- the API itself
def _public(cls):
    names = {n for n in dir(cls) if not n.startswith("_")}
    return names | {n for n in ("__init__", "__call__", "__mul__", "__pow__", "__getitem__",
                                "__setitem__", "__len__", "__iter__", "__bool__", "__repr__")
                    if n in vars(cls)}


@pytest.mark.parametrize("name", ["Rotation", "Slerp", "RigidTransform"])
def test_same_names_arguments_defaults_as_scipy(name):
    """Every public scipy method exists in eigrot with the same parameters (names,
    kinds, order, defaults); eigrot may add keyword-only extras at the end."""
    import inspect

    import scipy.spatial.transform as sst

    sc, ec = getattr(sst, name), getattr(eigrot, name)
    missing = _public(sc) - _public(ec)
    assert not missing, f"{name} lacks {sorted(missing)}"
    for meth in sorted(_public(sc)):
        a, b = getattr(sc, meth), getattr(ec, meth)
        if isinstance(inspect.getattr_static(sc, meth), property):
            assert isinstance(inspect.getattr_static(ec, meth), property), meth
            continue
        try:
            ps = list(inspect.signature(a).parameters.values())
        except (TypeError, ValueError):
            continue
        pe = list(inspect.signature(b).parameters.values())
        ks = [(p.name, p.kind, p.default) for p in ps]
        ke = [(p.name, p.kind, p.default) for p in pe[:len(ps)]]
        assert ke == ks, f"{name}.{meth}: {ke} != {ks}"
        extra = pe[len(ps):]
        assert all(p.kind == p.KEYWORD_ONLY and p.default is not p.empty for p in extra), (
            f"{name}.{meth}: extras {extra} must be keyword-only with defaults")
        # static in scipy -> callable on the class in eigrot as well
        assert isinstance(inspect.getattr_static(sc, meth), staticmethod) == isinstance(
            inspect.getattr_static(ec, meth), staticmethod) or meth == "create_group", meth


def test_random_keyword_rng_and_random_state():
    for kw in ({"rng": 0}, {"rng": np.random.default_rng(3)}, {"random_state": 5},
               {"random_state": np.random.RandomState(2)}):
        kw_s = copy.deepcopy(kw)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            e, s = E.random(4, **kw), S.random(4, **kw_s)
        np.testing.assert_allclose(e.as_quat(), s.as_quat(), atol=1e-15)
    with pytest.raises(TypeError):
        E.random(1, 2, 3)
