"""Rotation statistics: quat_mean, align_vectors, random_quat.

Checked against the independent reference (tests/reference_statistics.py:
Markley's eigenvector in numpy, the chordal mean as the nearest rotation to
the mean matrix, Kabsch by SVD, the constrained alignment in closed form),
against scipy 1.17 (Rotation.mean, Rotation.align_vectors incl. sensitivity
and its special cases), by hypothesis properties and by KS tests of the
distribution of random rotations. Rotations are compared as rotations
(matrices, or quaternions up to sign). Tolerances: float64 1e-12 for results
of eigen/SVD solvers on well-conditioned random data (the reference itself is
only that accurate), float32 2e-5.
"""

from __future__ import annotations

import eigrot
import numpy as np
import pytest
import reference_statistics as ref
from eigrot import _statistics as stat
from hypothesis import given
from hypothesis import strategies as st
from scipy import stats
from scipy.spatial.transform import Rotation

TOL = 1e-12
TOL32 = 2e-5


def rand_quats(rng, shape, unit=False):
    q = rng.normal(size=(*shape, 4))
    if unit:
        q /= np.linalg.norm(q, axis=-1, keepdims=True)
    return q


def same_rotation(p, q, tol):
    """q and -q are the same rotation (unit quaternions)."""
    p = np.asarray(p, float)
    q = np.asarray(q, float)
    d = np.minimum(np.abs(p - q).max(-1), np.abs(p + q).max(-1))
    assert np.all(d <= tol), f"quaternions differ by {np.max(d)}"


def to_scipy(q):
    return Rotation.from_quat(np.asarray(q, float), scalar_first=True)


def clustered(rng, n, spread=0.3):
    """Quaternions around a random rotation (a well-defined mean)."""
    c = rng.normal(size=4)
    q = c / np.linalg.norm(c) + spread * rng.normal(size=(n, 4))
    return q * np.sign(rng.normal(size=(n, 1)))  # random signs: must not matter


# ---------------------------------------------------------------------------
# quat_mean: reference and scipy


@pytest.mark.parametrize("n", [1, 2, 3, 17, 100, 1001])
@pytest.mark.parametrize("weighted", [False, True])
def test_mean_matches_both_references(n, weighted):
    rng = np.random.default_rng([n, weighted])
    q = clustered(rng, n) * rng.uniform(0.2, 5.0, size=(n, 1))  # not unit
    w = rng.uniform(0.0, 3.0, size=n) if weighted else None
    if weighted:
        w[0] += 0.1
    m = eigrot.quat_mean(q, w)
    assert m.shape == (4,) and m[0] >= 0
    np.testing.assert_allclose(np.linalg.norm(m), 1, atol=1e-15)
    same_rotation(m, ref.mean_eigen(q, w), TOL)
    np.testing.assert_allclose(ref.quat_to_matrix(m), ref.mean_chordal(q, w), atol=TOL)
    # and it minimises the chordal cost against nearby rotations
    c0 = ref.chordal_cost(ref.quat_to_matrix(m), q, w)
    for _ in range(5):
        R = ref.quat_to_matrix(m + 1e-4 * rng.normal(size=4))
        assert ref.chordal_cost(R, q, w) >= c0 - 1e-12


def test_mean_matches_scipy_with_weights_and_axis():
    rng = np.random.default_rng(5)
    q = rand_quats(rng, (4, 6, 5), unit=True)
    w = rng.uniform(0.1, 2.0, size=(4, 6, 5))
    qs = np.roll(q, -1, axis=-1)  # scipy is scalar last
    for axis in [None, 0, 1, 2, -1, (0, 2), (1, 0), (0, 1, 2), ()]:
        r = Rotation.from_quat(qs)
        exp = r.mean(weights=w, axis=axis).as_quat(scalar_first=True)
        got = eigrot.quat_mean(q, w, axis=axis)
        assert got.shape == exp.shape, axis
        same_rotation(got, exp, 1e-12)
        exp = r.mean(axis=axis).as_quat(scalar_first=True)
        same_rotation(eigrot.quat_mean(q, axis=axis), exp, 1e-12)


def test_mean_float32():
    rng = np.random.default_rng(6)
    q = clustered(rng, 1000)
    w = rng.uniform(0, 1, 1000)
    m32 = eigrot.quat_mean(q.astype(np.float32), w.astype(np.float32))
    assert m32.dtype == np.float32
    same_rotation(m32, ref.mean_eigen(q.astype(np.float32), w.astype(np.float32)), TOL32)
    assert eigrot.quat_mean(q.astype(np.float16)).dtype == np.float32
    assert eigrot.quat_mean(q.astype(np.float32), w).dtype == np.float64


def test_mean_axis_shapes_and_groups():
    rng = np.random.default_rng(7)
    q = rand_quats(rng, (3, 4, 5))
    assert eigrot.quat_mean(q).shape == (4,)
    assert eigrot.quat_mean(q, axis=0).shape == (4, 5, 4)
    assert eigrot.quat_mean(q, axis=-1).shape == (3, 4, 4)
    assert eigrot.quat_mean(q, axis=(0, 2)).shape == (4, 4)
    assert eigrot.quat_mean(q[0, 0, 0]).shape == (4,)
    # each group on its own
    got = eigrot.quat_mean(q, axis=1)
    for i in range(3):
        for k in range(5):
            same_rotation(got[i, k], ref.mean_eigen(q[i, :, k]), TOL)
    # axis=(): every rotation is its own mean (normalised, canonical)
    own = eigrot.quat_mean(q, axis=())
    same_rotation(own, q / np.linalg.norm(q, axis=-1, keepdims=True), 1e-15)
    assert np.all(own[..., 0] >= 0)
    # weights broadcast against the batch shape
    w = rng.uniform(0.1, 1, size=(4, 1))
    got = eigrot.quat_mean(q, w, axis=1)
    wf = np.broadcast_to(w, (3, 4, 5))
    same_rotation(got[2, 3], ref.mean_eigen(q[2, :, 3], wf[2, :, 3]), TOL)


def test_mean_empty_batches():
    assert eigrot.quat_mean(np.zeros((0, 3, 4)), axis=1).shape == (0, 4)
    with pytest.raises(ValueError, match=r"^quat_mean: the mean of no rotations"):
        eigrot.quat_mean(np.zeros((0, 4)))
    with pytest.raises(ValueError, match=r"^quat_mean: the mean of no rotations"):
        eigrot.quat_mean(np.zeros((3, 0, 4)), axis=1)


def test_mean_errors():
    q = np.array([[1.0, 0, 0, 0], [0.9, 0.1, 0, 0]])
    with pytest.raises(ValueError, match=r"^quat_mean: argument 'weights' must be >= 0"):
        eigrot.quat_mean(q, [1.0, -0.5])
    with pytest.raises(ValueError, match=r"^quat_mean: argument 'weights' is all zero"):
        eigrot.quat_mean(q, [0.0, 0.0])
    with pytest.raises(ValueError,
                       match=r"all zero for 1 of 2 mean\(s\) \(first at index \(1,\)\)"):
        eigrot.quat_mean(np.stack([q, q]), [[1.0, 0], [0, 0]], axis=1)
    with pytest.raises(ValueError, match=r"^quat_mean: zero-norm quaternion in argument 'q'"):
        eigrot.quat_mean([[1.0, 0, 0, 0], [0, 0, 0, 0]])
    with pytest.raises(ValueError, match=r"^quat_mean: argument 'q' must have shape \(\.\.\., 4\)"):
        eigrot.quat_mean(np.ones((3, 3)))
    with pytest.raises(ValueError, match=r"^quat_mean: the batch shapes of the arguments do "
                                         r"not broadcast: 'q' \(2,\), 'weights' \(3,\)"):
        eigrot.quat_mean(q, [1.0, 2.0, 3.0])
    with pytest.raises(np.exceptions.AxisError, match=r"^quat_mean: axis 2 is out of bounds"):
        eigrot.quat_mean(np.ones((2, 3, 4)), axis=2)
    with pytest.raises(ValueError, match=r"^quat_mean: argument 'axis' repeats"):
        eigrot.quat_mean(np.ones((2, 3, 4)), axis=(0, -2))
    for bad in (1.0, "0", True, [0]):
        with pytest.raises(TypeError, match=r"^quat_mean: argument 'axis'"):
            eigrot.quat_mean(np.ones((2, 3, 4)), axis=bad)
    with pytest.raises(TypeError, match=r"^quat_mean: argument 'q' must be an array of real"):
        eigrot.quat_mean(np.ones((2, 4), complex))
    with pytest.raises(TypeError, match=r"^quat_mean: argument 'weights' must be an array of real"):
        eigrot.quat_mean(np.ones((2, 4)), ["a", "b"])
    with pytest.raises(ValueError, match=r"^quat_mean: argument 'q' could not be read"):
        eigrot.quat_mean([[1.0, 0, 0, 0], [1.0, 0]])


def test_mean_nan_and_inf_give_nan_in_their_group_only():
    q = np.tile([1.0, 0.1, 0.2, 0.3], (2, 3, 1))
    q[1, 1, 2] = np.nan
    m = eigrot.quat_mean(q, axis=1)
    assert np.all(np.isnan(m[1])) and not np.any(np.isnan(m[0]))
    w = np.ones((2, 3))
    w[0, 0] = np.nan
    m = eigrot.quat_mean(np.tile([1.0, 0, 0, 0], (2, 3, 1)), w, axis=1)
    assert np.all(np.isnan(m[0])) and not np.any(np.isnan(m[1]))
    w[0, 0] = np.inf
    assert np.all(np.isnan(eigrot.quat_mean(np.tile([1.0, 0, 0, 0], (2, 3, 1)), w, axis=1)[0]))


def test_mean_tiny_and_huge_quaternions():
    rng = np.random.default_rng(8)
    q = clustered(rng, 40)
    scale = 10.0 ** rng.choice([-300, -150, 0, 150, 300], size=(40, 1))
    same_rotation(eigrot.quat_mean(q * scale), ref.mean_eigen(q), TOL)
    q32 = (q * 10.0 ** rng.choice([-30, 0, 30], size=(40, 1))).astype(np.float32)
    same_rotation(eigrot.quat_mean(q32), ref.mean_eigen(q), TOL32 * 10)


def test_mean_out():
    rng = np.random.default_rng(9)
    q = rand_quats(rng, (5, 3))
    out = np.empty((3, 4))
    r = eigrot.quat_mean(q, axis=0, out=out)
    assert r is out
    np.testing.assert_array_equal(out, eigrot.quat_mean(q, axis=0))
    with pytest.raises(ValueError, match=r"^quat_mean: out= must have shape \(3, 4\)"):
        eigrot.quat_mean(q, axis=0, out=np.empty((4,)))


def test_mean_inputs_not_modified_and_layouts():
    rng = np.random.default_rng(10)
    q = rand_quats(rng, (6, 5))
    ref_m = eigrot.quat_mean(q, axis=1)
    for x in (np.asfortranarray(q), q[::-1].copy()[::-1], q.astype(">f8"),
              np.repeat(q, 2, axis=0)[::2]):
        c = x.copy()
        np.testing.assert_array_equal(eigrot.quat_mean(x, axis=1), ref_m)
        np.testing.assert_array_equal(x, c)
    np.testing.assert_array_equal(eigrot.quat_mean(q.tolist(), axis=1), ref_m)


def test_mean_sums_add_up():
    """The private accumulate/finish steps (for tree reductions): sums of
    chunks add up to the sums of the whole."""
    rng = np.random.default_rng(11)
    q = clustered(rng, 1000)
    w = rng.uniform(0, 2, 1000)
    s = stat._quat_mean_sums(q, w)
    parts = [stat._quat_mean_sums(q[i:i + 137], w[i:i + 137]) for i in range(0, 1000, 137)]
    np.testing.assert_allclose(sum(parts), s, rtol=1e-13, atol=1e-12)
    assert s.shape == (stat.QUAT_MEAN_SUMS,)
    same_rotation(stat._quat_mean_finish(sum(parts)), eigrot.quat_mean(q, w), 1e-13)
    np.testing.assert_allclose(s[[0, 4, 7, 9]].sum(), w.sum(), rtol=1e-13)


# ---------------------------------------------------------------------------
# quat_mean: properties

quats = st.lists(
    st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 4).filter(
        lambda t: sum(x * x for x in t) > 0.01), min_size=1, max_size=12)


@given(quats, st.integers(1, 5))
def test_mean_of_one_rotation_is_itself(qs, k):
    q = np.array(qs[0])
    rep = np.stack([q * (i + 1) * (-1) ** i for i in range(k)])  # scaled, sign-flipped copies
    same_rotation(eigrot.quat_mean(rep), q / np.linalg.norm(q), 1e-14)


@given(quats, st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 4).filter(
    lambda t: sum(x * x for x in t) > 0.01))
def test_mean_invariant_under_left_and_right_multiplication(qs, p):
    q = np.array(qs)
    K = np.einsum("ij,ik->jk", q / np.linalg.norm(q, axis=1, keepdims=True),
                  q / np.linalg.norm(q, axis=1, keepdims=True))
    ev = np.sort(np.linalg.eigvalsh(K))
    if ev[-1] - ev[-2] < 1e-3 * ev[-1]:
        return  # the mean is not unique (or ill-conditioned): nothing to compare
    m = eigrot.quat_mean(q)
    p = np.array(p)
    left = eigrot.quat_mean(eigrot.quat_multiply(p, q))
    same_rotation(left, eigrot.quat_normalize(eigrot.quat_multiply(p, m)), 1e-8)
    right = eigrot.quat_mean(eigrot.quat_multiply(q, p))
    same_rotation(right, eigrot.quat_normalize(eigrot.quat_multiply(m, p)), 1e-8)


# ---------------------------------------------------------------------------
# align_vectors: reference and scipy


@pytest.mark.parametrize("n", [2, 3, 10, 1000])
@pytest.mark.parametrize("weighted", [False, True])
def test_align_matches_kabsch_and_scipy(n, weighted):
    rng = np.random.default_rng([n, weighted, 1])
    b = rng.normal(size=(n, 3))
    R = ref.quat_to_matrix(rng.normal(size=4))
    a = b @ R.T + 0.1 * rng.normal(size=(n, 3))
    w = rng.uniform(0.1, 2, n) if weighted else None
    q, rssd, sens = eigrot.align_vectors(a, b, w, return_sensitivity=True)
    assert q.shape == (4,) and np.ndim(rssd) == 0 and sens.shape == (3, 3)
    np.testing.assert_allclose(eigrot.quat_to_matrix(q), ref.kabsch(a, b, w), atol=TOL)
    np.testing.assert_allclose(rssd, np.sqrt(ref.wahba_loss(ref.kabsch(a, b, w), a, b, w)),
                               rtol=1e-12)
    r_s, rssd_s, sens_s = Rotation.align_vectors(a, b, w, return_sensitivity=True)
    same_rotation(q, r_s.as_quat(scalar_first=True), TOL)
    np.testing.assert_allclose(rssd, rssd_s, rtol=1e-12)
    np.testing.assert_allclose(sens, sens_s, rtol=1e-10, atol=1e-14)
    # quat_rotate(q, b) matches a
    np.testing.assert_allclose(eigrot.quat_rotate(q, b), b @ ref.kabsch(a, b, w).T, atol=1e-12)


def test_align_float32():
    rng = np.random.default_rng(12)
    b = rng.normal(size=(50, 3))
    R = ref.quat_to_matrix(rng.normal(size=4))
    a = b @ R.T
    q, rssd = eigrot.align_vectors(a.astype(np.float32), b.astype(np.float32))
    assert q.dtype == np.float32 and rssd.dtype == np.float32
    np.testing.assert_allclose(eigrot.quat_to_matrix(q), R, atol=TOL32)
    assert rssd < 1e-4


def test_align_exact_data_has_rssd_zero():
    """The rssd comes from the vectors, not from the cancelling formula."""
    rng = np.random.default_rng(13)
    b = rng.normal(size=(20, 3))
    R = ref.quat_to_matrix(rng.normal(size=4))
    q, rssd = eigrot.align_vectors(b @ R.T, b)
    assert rssd < 1e-13
    _, rssd_sums = stat._align_vectors_finish(stat._align_vectors_sums(b @ R.T, b))
    assert rssd_sums < 1e-6  # what the sums alone give: ~sqrt(rounding)


def test_align_scipy_docstring_examples():
    a = [[0, 1, 0], [0, 1, 1], [0, 1, 1]]
    b = [[1, 0, 0], [1, 1.1, 0], [1, 0.9, 0]]
    q, rssd, sens = eigrot.align_vectors(a, b, return_sensitivity=True)
    np.testing.assert_allclose(eigrot.quat_to_matrix(q), [[0, 0, 1], [1, 0, 0], [0, 1, 0]],
                               atol=1e-15)
    np.testing.assert_allclose(rssd, 0.141421356237308, rtol=1e-13)
    np.testing.assert_allclose(sens, [[0.2, 0, 0], [0, 1.5, 1], [0, 1, 1]], atol=1e-13)
    a = [[0, 1, 0], [0, 1, 1]]
    for b in ([[1, 0, 0], [1, 1, 0]], [[1, 0, 0], [1, 2, 0]]):
        q, _ = eigrot.align_vectors(a, b, weights=[np.inf, 1])
        np.testing.assert_allclose(eigrot.quat_to_matrix(q), [[0, 0, 1], [1, 0, 0], [0, 1, 0]],
                                   atol=1e-15)


SINGLE_PAIRS = [
    ([1, 0, 0], [0, 1, 0]),
    ([1, 0, 0], [1, 0, 0]),
    ([1, 0, 0], [-1, 0, 0]),  # anti-parallel
    ([0, 0, 2], [0, 0, -3]),
    ([1, 2, 3], [-1, -2, -3]),
    ([1, 2, 3], [-1, -2, -3 + 1e-9]),  # nearly anti-parallel
    ([1, 2, 3], [-1, -2, -3 + 1e-3]),
    ([1, 1e-12, 0], [1, 0, 0]),
    ([0.3, -0.2, 5], [4, 0.1, -0.2]),
]


@pytest.mark.parametrize("a,b", SINGLE_PAIRS)
def test_align_single_pair_is_the_shortest_arc(a, b):
    q, rssd = eigrot.align_vectors(a, b)
    R = eigrot.quat_to_matrix(q)
    an = np.array(a, float) / np.linalg.norm(a)
    bn = np.array(b, float) / np.linalg.norm(b)
    np.testing.assert_allclose(R @ bn, an, atol=1e-14)
    # (the reference's arccos loses half the digits next to anti-parallel)
    np.testing.assert_allclose(R, ref.shortest_arc(a, b), atol=1e-7)
    r_s, rssd_s = Rotation.align_vectors(a, b)
    same_rotation(q, r_s.as_quat(scalar_first=True), 1e-7)
    np.testing.assert_allclose(rssd, rssd_s, atol=1e-14)
    # the angle is the angle between the vectors (shortest arc)
    ang = 2 * np.arctan2(np.linalg.norm(q[1:]), abs(q[0]))
    np.testing.assert_allclose(ang, np.arctan2(np.linalg.norm(np.cross(an, bn)), an @ bn),
                               atol=1e-14)
    # the 1-d and (1, 3) forms agree, weights as scipy (a finite weight counts in rssd)
    q2, rssd2 = eigrot.align_vectors([a], [b], [3.0])
    np.testing.assert_array_equal(q2, q)
    np.testing.assert_allclose(rssd2, Rotation.align_vectors([a], [b], [3.0])[1], atol=1e-14)


def test_align_anti_parallel_axis_is_scipys():
    for a in ([1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [0.6, 0.8, 0], [1, 2, 3]):
        b = -np.array(a)
        q, _ = eigrot.align_vectors(a, b)
        same_rotation(q, Rotation.align_vectors(a, b)[0].as_quat(scalar_first=True), 1e-15)
        q, _ = eigrot.align_vectors([a, [0.3, 0.1, 0.2]], [b, [0.1, -0.2, 0.4]],
                                    [np.inf, 1.0])
        r, _ = Rotation.align_vectors([a, [0.3, 0.1, 0.2]], [b, [0.1, -0.2, 0.4]],
                                      [np.inf, 1.0])
        same_rotation(q, r.as_quat(scalar_first=True), 1e-12)


@pytest.mark.parametrize("seed", range(6))
def test_align_infinite_weight(seed):
    rng = np.random.default_rng([seed, 14])
    n = 2 + seed
    a = rng.normal(size=(n, 3)) * rng.uniform(0.5, 2, (n, 1))
    b = rng.normal(size=(n, 3))
    w = rng.uniform(0.1, 2, n)
    k = seed % n
    w[k] = np.inf
    q, rssd = eigrot.align_vectors(a, b, w)
    R = eigrot.quat_to_matrix(q)
    np.testing.assert_allclose(R @ (b[k] / np.linalg.norm(b[k])), a[k] / np.linalg.norm(a[k]),
                               atol=1e-14)
    np.testing.assert_allclose(R, ref.align_constrained(a, b, w, k), atol=1e-12)
    r_s, rssd_s = Rotation.align_vectors(a, b, w)
    same_rotation(q, r_s.as_quat(scalar_first=True), 1e-12)
    np.testing.assert_allclose(rssd, rssd_s, rtol=1e-12)
    wf = w.copy()
    wf[k] = 0
    np.testing.assert_allclose(rssd, np.sqrt(ref.wahba_loss(R, a, b, wf)), rtol=1e-12)
    # and it is the limit of a large finite weight
    w2 = w.copy()
    w2[k] = 1e9
    q2, _ = eigrot.align_vectors(a, b, w2)
    same_rotation(q2, q, 1e-6)


def test_align_non_unit_vectors_weigh_by_length():
    """scipy's loss: the lengths act as weights, so scaling pair i by s equals
    weight s^2 (a and b both scaled by s)."""
    rng = np.random.default_rng(15)
    a = rng.normal(size=(6, 3))
    b = rng.normal(size=(6, 3))
    s = rng.uniform(0.2, 3, 6)
    q1, _ = eigrot.align_vectors(a * s[:, None], b * s[:, None])
    q2, _ = eigrot.align_vectors(a, b, s**2)
    same_rotation(q1, q2, 1e-12)
    same_rotation(q1, Rotation.align_vectors(a * s[:, None], b * s[:, None])[0]
                  .as_quat(scalar_first=True), 1e-12)


def test_align_degenerate_sets():
    q, rssd = eigrot.align_vectors(np.zeros((0, 3)), np.zeros((0, 3)))
    np.testing.assert_array_equal(q, [1, 0, 0, 0])
    assert rssd == 0
    q, rssd = eigrot.align_vectors([[1.0, 0, 0], [0, 1, 0]], [[1.0, 0, 0], [0, 1, 0]], [0, 0])
    np.testing.assert_array_equal(q, [1, 0, 0, 0])
    # a zero vector in a finite-weight pair contributes nothing
    a = np.array([[0.0, 1, 0], [0, 0, 1], [0, 0, 0]])
    b = np.array([[1.0, 0, 0], [0, 1, 0], [1, 2, 3]])
    q, _ = eigrot.align_vectors(a, b)
    np.testing.assert_allclose(eigrot.quat_to_matrix(q), ref.kabsch(a[:2], b[:2]), atol=1e-15)


def test_align_errors():
    a = [[1.0, 0, 0], [0, 1, 0]]
    with pytest.raises(ValueError, match=r"^align_vectors: argument 'weights' must be >= 0"):
        eigrot.align_vectors(a, a, [1, -1])
    with pytest.raises(ValueError, match=r"^align_vectors: argument 'weights' may hold at most "
                                         r"one infinite"):
        eigrot.align_vectors(a, a, [np.inf, np.inf])
    with pytest.raises(ValueError, match=r"^align_vectors: return_sensitivity=True is not"):
        eigrot.align_vectors(a, a, [np.inf, 1], return_sensitivity=True)
    with pytest.raises(ValueError, match=r"^align_vectors: return_sensitivity=True is not"):
        eigrot.align_vectors([1.0, 0, 0], [0, 1.0, 0], return_sensitivity=True)
    with pytest.raises(ValueError, match=r"^align_vectors: cannot align a zero vector"):
        eigrot.align_vectors([[0.0, 0, 0], [0, 1, 0]], a, [np.inf, 1])
    with pytest.raises(ValueError, match=r"^align_vectors: cannot align a zero vector"):
        eigrot.align_vectors([1.0, 0, 0], [0.0, 0, 0])
    with pytest.raises(ValueError, match=r"^align_vectors: argument 'a' must have shape "
                                         r"\(\.\.\., 2, 3\)"):
        eigrot.align_vectors(np.ones((2, 4)), np.ones((2, 3)))
    with pytest.raises(ValueError, match=r"^align_vectors: arguments 'a' and 'b' must hold the "
                                         r"same number"):
        eigrot.align_vectors(np.ones((2, 3)), np.ones((3, 3)))
    with pytest.raises(ValueError, match=r"^align_vectors: argument 'weights' must have shape "
                                         r"\(\.\.\., 2\)"):
        eigrot.align_vectors(a, a, [1.0, 2, 3])
    with pytest.raises(ValueError, match=r"^align_vectors: the batch shapes .* do not broadcast"):
        eigrot.align_vectors(np.ones((2, 2, 3)), np.ones((3, 2, 3)))
    with pytest.raises(TypeError, match=r"^align_vectors: argument 'b' must be an array of real"):
        eigrot.align_vectors(a, np.ones((2, 3), complex))
    with pytest.raises(TypeError, match=r"^align_vectors: argument 'return_sensitivity'"):
        eigrot.align_vectors(a, a, return_sensitivity=None)


def test_align_nan_gives_nan():
    a = np.array([[[1.0, 0, 0], [0, 1, 0]], [[1.0, 0, 0], [0, 1, 0]]])
    b = a.copy()
    b[1, 0, 0] = np.nan
    q, rssd = eigrot.align_vectors(a, b)
    assert np.all(np.isnan(q[1])) and np.isnan(rssd[1])
    np.testing.assert_array_equal(q[0], [1, 0, 0, 0])
    q, rssd = eigrot.align_vectors(a, a, [[1, 1], [np.nan, 1]])
    assert np.all(np.isnan(q[1])) and not np.any(np.isnan(q[0]))


def test_align_batched_equals_one_by_one():
    rng = np.random.default_rng(16)
    a = rng.normal(size=(3, 4, 7, 3))
    b = rng.normal(size=(4, 7, 3))  # broadcast over the first axis
    w = rng.uniform(0.1, 1, size=(3, 1, 7))
    q, rssd, sens = eigrot.align_vectors(a, b, w, return_sensitivity=True)
    assert q.shape == (3, 4, 4) and rssd.shape == (3, 4) and sens.shape == (3, 4, 3, 3)
    for i in range(3):
        for j in range(4):
            qi, ri, si = eigrot.align_vectors(a[i, j], b[j], w[i, 0], return_sensitivity=True)
            same_rotation(q[i, j], qi, 1e-15)
            np.testing.assert_allclose(rssd[i, j], ri, rtol=1e-15)
            np.testing.assert_allclose(sens[i, j], si, rtol=1e-15)
    assert eigrot.align_vectors(np.zeros((0, 5, 3)), np.zeros((0, 5, 3)))[0].shape == (0, 4)


def test_align_sums_add_up():
    rng = np.random.default_rng(17)
    a = rng.normal(size=(500, 3))
    b = rng.normal(size=(500, 3))
    w = rng.uniform(0, 1, 500)
    w[123] = np.inf
    s = stat._align_vectors_sums(a, b, w)
    parts = sum(stat._align_vectors_sums(a[i:i + 77], b[i:i + 77], w[i:i + 77])
                for i in range(0, 500, 77))
    np.testing.assert_allclose(parts, s, rtol=1e-12, atol=1e-12)
    q1, _ = stat._align_vectors_finish(parts)
    q2, _ = eigrot.align_vectors(a, b, w)
    same_rotation(q1, q2, 1e-12)


@given(st.integers(0, 10**6), st.integers(3, 40), st.floats(0, 0.05))
def test_align_recovers_a_known_rotation_from_noisy_vectors(seed, n, noise):
    rng = np.random.default_rng(seed)
    qt = rng.normal(size=4)
    b = rng.normal(size=(n, 3))
    a = eigrot.quat_rotate(qt, b) + noise * rng.normal(size=(n, 3))
    q, rssd = eigrot.align_vectors(a, b)
    err = 2 * np.arcsin(min(1.0, np.linalg.norm(
        eigrot.quat_multiply(eigrot.quat_conjugate(q), eigrot.quat_normalize(qt))[1:])))
    # the error of a least-squares fit of n noisy unit-size vectors: ~ noise / sqrt(n)
    assert err <= 10 * noise + 1e-12
    assert rssd <= 5 * noise * np.sqrt(n) + 1e-12


# ---------------------------------------------------------------------------
# random_quat


def test_random_quat_shape_dtype_norm_canonical():
    q = eigrot.random_quat((3, 4), rng=1)
    assert q.shape == (3, 4, 4) and q.dtype == np.float64
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1, atol=1e-15)
    assert np.all(q[..., 0] >= 0)
    assert eigrot.random_quat(rng=1).shape == (4,)
    assert eigrot.random_quat(5, rng=1).shape == (5, 4)
    assert eigrot.random_quat((0, 2)).shape == (0, 2, 4)
    q32 = eigrot.random_quat(100, rng=1, dtype=np.float32)
    assert q32.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(q32, axis=-1), 1, atol=1e-6)


def test_random_quat_reproducible():
    np.testing.assert_array_equal(eigrot.random_quat(10, rng=3), eigrot.random_quat(10, rng=3))
    g1, g2 = np.random.default_rng(4), np.random.default_rng(4)
    np.testing.assert_array_equal(eigrot.random_quat(10, rng=g1), eigrot.random_quat(10, rng=g2))
    assert not np.array_equal(eigrot.random_quat(10, rng=g1), eigrot.random_quat(10, rng=g2)[::-1])
    assert not np.array_equal(eigrot.random_quat(10, rng=3), eigrot.random_quat(10, rng=5))
    assert not np.array_equal(eigrot.random_quat(10), eigrot.random_quat(10))
    np.testing.assert_array_equal(eigrot.random_quat(3, rng=np.random.SeedSequence(1)),
                                  eigrot.random_quat(3, rng=1))
    eigrot.random_quat(3, rng=np.random.RandomState(0))  # legacy generators too


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_random_quat_is_uniform_on_so3(dtype):
    """KS tests with a fixed seed: the angle has the CDF (t - sin t) / pi, the
    axis is uniform on the sphere (z uniform in [-1, 1], azimuth uniform),
    and a fixed rotation applied to the sample keeps the angle law (Haar)."""
    q = eigrot.random_quat(20000, rng=20240613, dtype=dtype).astype(float)
    v = q[:, 1:]
    angle = 2 * np.arctan2(np.linalg.norm(v, axis=1), q[:, 0])
    assert stats.kstest(angle, ref.haar_angle_cdf).pvalue > 1e-3
    axis = v / np.linalg.norm(v, axis=1, keepdims=True)
    assert stats.kstest(axis[:, 2], stats.uniform(-1, 2).cdf).pvalue > 1e-3
    assert stats.kstest(np.arctan2(axis[:, 1], axis[:, 0]), stats.uniform(-np.pi, 2 * np.pi).cdf
                        ).pvalue > 1e-3
    p = eigrot.quat_normalize(np.array([0.3, -0.5, 0.2, 0.7]))
    qp = eigrot.quat_multiply(p, q)
    angle_p = 2 * np.arctan2(np.linalg.norm(qp[:, 1:], axis=1), np.abs(qp[:, 0]))
    assert stats.kstest(angle_p, ref.haar_angle_cdf).pvalue > 1e-3
    # and a clearly non-uniform sample fails the same test (the test has power)
    assert stats.kstest(angle[angle < 2.5], ref.haar_angle_cdf).pvalue < 1e-6


def test_random_quat_errors():
    with pytest.raises(TypeError, match=r"^random_quat: argument 'dtype'"):
        eigrot.random_quat(3, dtype=np.int32)
    with pytest.raises(TypeError, match=r"^random_quat: argument 'dtype'"):
        eigrot.random_quat(3, dtype="nonsense")
    with pytest.raises(ValueError, match=r"^random_quat: argument 'shape' must not be negative"):
        eigrot.random_quat(-1)
    for bad in (1.5, "3", (2, None), True):
        with pytest.raises(TypeError, match=r"^random_quat: argument 'shape'"):
            eigrot.random_quat(bad)
    with pytest.raises(TypeError, match=r"^random_quat: argument 'rng'"):
        eigrot.random_quat(3, rng="seed")


# --- the single-set C++ entry points (kernel-ready ndarrays, default keywords):
# the same numbers as the general path, bit for bit, and its errors

@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("n", [1, 2, 7, 300])
def test_mean_single_set_path_equals_general_path(dtype, n):
    q = np.random.default_rng(n).normal(size=(n, 4)).astype(dtype)
    fast = eigrot.quat_mean(q)
    general = eigrot.quat_mean(q, axis=0)  # through the sums / finish of the batch path
    assert fast.dtype == dtype and fast.shape == (4,)
    np.testing.assert_array_equal(fast, general)
    np.testing.assert_array_equal(eigrot.quat_mean(q[0]), eigrot.quat_mean(q[:1], axis=0))
    # a (2, 3, 4) batch: the mean of all six
    q6 = np.random.default_rng(1).normal(size=(2, 3, 4)).astype(dtype)
    np.testing.assert_array_equal(eigrot.quat_mean(q6), eigrot.quat_mean(q6, axis=(0, 1)))


def test_mean_single_set_path_errors_and_nan():
    with pytest.raises(ValueError, match=r"^quat_mean: zero-norm quaternion in argument 'q' .*"
                                         r"\(1 of 1, first at index \(\)\)"):
        eigrot.quat_mean(np.zeros(4))
    with pytest.raises(ValueError, match=r"^quat_mean: argument 'q' must have shape \(\.\.\., 4\)"):
        eigrot.quat_mean(np.ones(3))
    with pytest.raises(ValueError, match=r"^quat_mean: the mean of no rotations"):
        eigrot.quat_mean(np.ones((0, 4)))
    assert np.all(np.isnan(eigrot.quat_mean(np.array([np.nan, 0, 0, 1.0]))))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("n", [1, 2, 5, 400])
@pytest.mark.parametrize("sens", [False, True])
def test_align_single_set_path_equals_general_path(dtype, n, sens):
    rng = np.random.default_rng(n)
    a = rng.normal(size=(n, 3)).astype(dtype)
    b = rng.normal(size=(n, 3)).astype(dtype)
    if sens and n == 1:
        with pytest.raises(ValueError, match=r"^align_vectors: return_sensitivity=True is not"):
            eigrot.align_vectors(a, b, return_sensitivity=True)
        return
    fast = eigrot.align_vectors(a, b, return_sensitivity=sens)
    assert len(fast) == (3 if sens else 2)
    assert fast[0].dtype == dtype and type(fast[1]) is np.dtype(dtype).type
    if dtype == np.float64:  # lists take the general path (float64)
        general = eigrot.align_vectors(a.tolist(), b.tolist(), return_sensitivity=sens)
        for x, y in zip(fast, general):
            assert type(x) is type(y)
            np.testing.assert_array_equal(x, y)
    # the batch path of a (1, n, 3) batch
    batch = eigrot.align_vectors(a[None], b[None], return_sensitivity=sens)
    for x, y in zip(fast, batch):
        np.testing.assert_array_equal(x, y[0])
    if n == 1:  # one vector each: (3,) arrays are the same pair
        for x, y in zip(eigrot.align_vectors(a[0], b[0]), fast):
            np.testing.assert_array_equal(x, y)


def test_align_single_set_path_errors():
    with pytest.raises(ValueError, match=r"^align_vectors: cannot align a zero vector"):
        eigrot.align_vectors(np.array([1.0, 0, 0]), np.zeros(3))
    with pytest.raises(ValueError, match=r"^align_vectors: return_sensitivity=True is not"):
        eigrot.align_vectors(np.array([1.0, 0, 0]), np.array([0.0, 1, 0]),
                             return_sensitivity=True)
    with pytest.raises(ValueError, match=r"^align_vectors: arguments 'a' and 'b' must hold the "
                                         r"same number"):
        eigrot.align_vectors(np.ones((2, 3)), np.ones((3, 3)))
    with pytest.raises(ValueError, match=r"^align_vectors: argument 'a' must have shape "):
        eigrot.align_vectors(np.ones(4), np.ones(4))
    q, rssd = eigrot.align_vectors(np.array([[np.nan, 0, 0], [0, 1, 0]]), np.eye(3)[:2])
    assert np.all(np.isnan(q)) and np.isnan(rssd)


@pytest.mark.parametrize("seed", [0, 1, 12345])
def test_random_quat_one_same_stream_as_the_batch_path(seed):
    g1, g2 = np.random.default_rng(seed), np.random.default_rng(seed)
    one = [eigrot.random_quat(rng=g1) for _ in range(3)]
    batch = eigrot.random_quat((3,), rng=g2)  # gen.random((3, 3)): the same uniforms in order
    for k in range(3):
        assert one[k].shape == (4,) and one[k].dtype == np.float64
        np.testing.assert_array_equal(one[k], batch[k])
    # the generator state advanced the same: the next draws agree
    assert g1.random() == g2.random()
    # other bit generators too
    for bg in (np.random.MT19937, np.random.Philox, np.random.SFC64):
        h1, h2 = np.random.Generator(bg(seed)), np.random.Generator(bg(seed))
        np.testing.assert_array_equal(eigrot.random_quat(rng=h1), eigrot.random_quat(1, rng=h2)[0])
