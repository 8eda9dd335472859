"""Slerp, power, exp / log, angles, quat_between, canonical and continuous signs.

Against the independent reference (tests/reference_algebra.py, from the
definitions), scipy (Slerp, Rotation.__pow__, magnitude of relative
rotations), and algebraic properties (hypothesis). Tolerances: 1e-14 float64
unless said otherwise next to the assertion; float32 2e-6.
"""

from __future__ import annotations

import math

import eigrot
import numpy as np
import pytest
import reference_algebra as ra
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

TOL = 1e-14
EPS = float(np.finfo(np.float64).eps)


def rq(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def sp(q):
    return Rotation.from_quat(np.asarray(q, float), scalar_first=True)


def same_rot(a, b, tol):
    a, b = np.asarray(a, float), np.asarray(b, float)
    d = np.minimum(np.abs(a - b).max(-1), np.abs(a + b).max(-1))
    assert np.all(d <= tol), f"quaternions differ by {d.max()} as rotations"


unit_quat = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(
    lambda v: sum(a * a for a in v) > 0.01).map(lambda v: np.array(v) / np.linalg.norm(v))


@pytest.fixture
def rng():
    return np.random.default_rng(1515)


# ---------------------------------------------------------------------------
# slerp


def test_slerp_matches_reference(rng):
    p, q = rq(rng, 200), rq(rng, 200) * rng.uniform(0.1, 10, (200, 1))
    t = rng.uniform(-2, 3, 200)
    got = eigrot.quat_slerp(p, q, t)
    want = ra.apply(ra.slerp, p, q, t, core_out=(4,))
    np.testing.assert_allclose(got, want, atol=1e-13)  # not up to sign: the path is continuous


def test_slerp_matches_scipy(rng):
    p, q = rq(rng, 50), rq(rng, 50)
    t = np.linspace(0, 1, 11)
    got = eigrot.quat_slerp(p[:, None], q[:, None], t)
    for i in range(50):
        s = Slerp([0, 1], Rotation.from_quat(np.stack([p[i], q[i]]), scalar_first=True))(t)
        same_rot(got[i], s.as_quat(scalar_first=True), 1e-14)


def test_slerp_exact_endpoints(rng):
    p = rq(rng, 100) * 3.0
    q = rq(rng, 100) * 0.5
    np.testing.assert_array_equal(eigrot.quat_slerp(p, q, 0.0), eigrot.quat_normalize(p))
    q1 = eigrot.quat_slerp(p, q, 1.0)
    qn = eigrot.quat_normalize(q)
    sign = np.where(np.sum(p * q, -1) < 0, -1.0, 1.0)[:, None]
    np.testing.assert_array_equal(q1, sign * qn)


def test_slerp_stays_on_the_geodesic_and_shortest(rng):
    p, q = rq(rng, 300), rq(rng, 300)
    d = eigrot.quat_angle(p, q)
    for t in (0.1, 0.37, 0.5, 0.9):
        s = eigrot.quat_slerp(p, q, t)
        np.testing.assert_allclose(eigrot.quat_angle(p, s), t * d, atol=1e-13)
        np.testing.assert_allclose(eigrot.quat_angle(s, q), (1 - t) * d, atol=1e-13)
        np.testing.assert_allclose(np.linalg.norm(s, axis=-1), 1, atol=4 * EPS)


@settings(max_examples=60, deadline=None)
@given(unit_quat, unit_quat, st.floats(0, 1))
def test_slerp_geodesic_property(p, q, t):
    s = eigrot.quat_slerp(p, q, t)
    d = float(eigrot.quat_angle(p, q))
    assert abs(float(eigrot.quat_angle(p, s)) - t * d) <= 1e-12
    assert abs(float(eigrot.quat_angle(s, q)) - (1 - t) * d) <= 1e-12


def test_slerp_extrapolates(rng):
    p, q = rq(rng, 50), rq(rng, 50)
    q = q * np.where(np.sum(p * q, -1) < 0, -1, 1)[:, None]
    # slerp(p, q, 2) = q p^-1 q: one more step of the same rotation
    want = ra.apply(lambda a, b: ra.qmul(ra.qmul(b, ra.qconj(a)), b), p, q, core_out=(4,))
    np.testing.assert_allclose(eigrot.quat_slerp(p, q, 2.0), want, atol=1e-13)
    want = ra.apply(lambda a, b: ra.qmul(ra.qmul(a, ra.qconj(b)), a), p, q, core_out=(4,))
    np.testing.assert_allclose(eigrot.quat_slerp(p, q, -1.0), want, atol=1e-13)


def test_slerp_nearly_equal_is_accurate(rng):
    """p and q 1e-13 .. 1e-9 rad apart: the interpolant is p rotated by t times the
    small relative rotation, to ~1e-16 absolute (no 0/0, no acos)."""
    p = rq(rng, 40)
    axis = rng.normal(size=(40, 3))
    small = 10 ** rng.uniform(-13, -9, 40)
    dq = eigrot.axis_angle_to_quat(axis, small)
    q = eigrot.quat_multiply(p, dq)
    s = eigrot.quat_slerp(p, q, 0.5)
    want = eigrot.quat_multiply(p, eigrot.axis_angle_to_quat(axis, small / 2))
    np.testing.assert_allclose(s, want, atol=4e-16)
    assert np.all(np.isfinite(s))
    # identical inputs: exactly p for any t
    np.testing.assert_allclose(eigrot.quat_slerp(p, p, 0.3), p, atol=2 * EPS)


def test_slerp_opposite_signs_same_rotation(rng):
    p = rq(rng, 20)
    for t in (0.25, 0.5, 3.0):
        s = eigrot.quat_slerp(p, -p, t)
        same_rot(s, p, 4 * EPS)


def test_slerp_half_turn_apart_is_deterministic():
    p = np.array([1.0, 0, 0, 0])
    q = np.array([0.0, 0, 0, 1])  # p . q = 0: 180 degrees about z
    s = eigrot.quat_slerp(p, q, 0.5)
    np.testing.assert_allclose(s, [math.sqrt(0.5), 0, 0, math.sqrt(0.5)], atol=EPS)
    np.testing.assert_array_equal(s, eigrot.quat_slerp(p, q, 0.5))


def test_slerp_float32_and_broadcast(rng):
    p, q = rq(rng, 5).astype(np.float32), rq(rng, 5).astype(np.float32)
    t = np.linspace(0, 1, 7, dtype=np.float32)
    s = eigrot.quat_slerp(p[:, None], q[:, None], t)
    assert s.dtype == np.float32 and s.shape == (5, 7, 4)
    ref = eigrot.quat_slerp(p[:, None].astype(float), q[:, None].astype(float), t.astype(float))
    np.testing.assert_allclose(s, ref, atol=2e-6)


def test_slerp_errors_name_the_argument(rng):
    p, q = rq(rng, 3), rq(rng, 3)
    p[1] = 0
    with pytest.raises(ValueError, match=r"quat_slerp: zero-norm quaternion in argument 'p'.*"
                                         r"1 of 3, first at index \(1,\)"):
        eigrot.quat_slerp(p, q, 0.5)
    with pytest.raises(ValueError, match="argument 'q'"):
        eigrot.quat_slerp(q, p, 0.5)


def test_slerp_non_finite_t(rng):
    p, q = rq(rng, 3), rq(rng, 3)
    s = eigrot.quat_slerp(p, q, [0.5, np.nan, 1e300])
    assert np.isnan(s[1]).all()
    assert np.isfinite(s[2]).all()
    np.testing.assert_allclose(np.linalg.norm(s[2]), 1, atol=1e-15)


# ---------------------------------------------------------------------------
# power, exp, log


def test_power_matches_reference(rng):
    q = rng.normal(size=(200, 4)) * rng.uniform(0.2, 3, (200, 1))
    t = rng.uniform(-3, 3, 200)
    got = eigrot.quat_power(q, t)
    want = ra.apply(ra.qpow, q, t, core_out=(4,))
    np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13 * np.abs(want).max())


@pytest.mark.parametrize("n", [-3, -2, -1, 0, 1, 2, 3, 5])
def test_power_integer_is_repeated_product(n, rng):
    q = rng.normal(size=(100, 4)) * rng.uniform(0.5, 1.5, (100, 1))
    base = q if n >= 0 else eigrot.quat_inverse(q)
    want = np.tile([1.0, 0, 0, 0], (100, 1))
    for _ in range(abs(n)):
        want = eigrot.quat_multiply(want, base)
    got = eigrot.quat_power(q, float(n))
    np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13 * np.abs(want).max())
    if n == 0:
        np.testing.assert_array_equal(got, want)  # exactly 1


def test_power_of_canonical_is_scipy_pow(rng):
    q = rq(rng, 100)
    for t in (0.5, -0.3, 2.5, -2.0, 0.0):
        got = eigrot.quat_power(eigrot.quat_canonical(q), t)
        same_rot(got, (sp(q) ** t).as_quat(scalar_first=True), 1e-13)


def test_power_laws(rng):
    q = rng.normal(size=(100, 4))
    a, b = 0.7, -1.9
    np.testing.assert_allclose(
        eigrot.quat_multiply(eigrot.quat_power(q, a), eigrot.quat_power(q, b)),
        eigrot.quat_power(q, a + b), rtol=1e-13, atol=1e-13)
    u = eigrot.quat_normalize(q)
    np.testing.assert_allclose(eigrot.quat_power(eigrot.quat_power(u, 0.5), 2.0), u, atol=1e-14)


def test_power_real_quaternions():
    np.testing.assert_allclose(eigrot.quat_power([4.0, 0, 0, 0], 0.5), [2, 0, 0, 0], atol=1e-15)
    # w < 0, v = 0: axis [1, 0, 0]
    np.testing.assert_allclose(eigrot.quat_power([-1.0, 0, 0, 0], 0.5), [0, 1, 0, 0], atol=1e-15)
    with pytest.raises(ValueError, match=r"quat_power: zero-norm quaternion in argument 'q'"):
        eigrot.quat_power([0.0, 0, 0, 0], 2.0)


def test_exp_log_reference(rng):
    q = rng.normal(size=(200, 4)) * 2
    np.testing.assert_allclose(eigrot.quat_exp(q), ra.apply(ra.qexp, q, core_out=(4,)),
                               rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(eigrot.quat_log(q), ra.apply(ra.qlog, q, core_out=(4,)),
                               rtol=1e-13, atol=1e-13)


@settings(max_examples=80, deadline=None)
@given(st.lists(st.floats(-20, 20), min_size=4, max_size=4).filter(
    lambda v: sum(a * a for a in v) > 1e-6))
def test_exp_of_log_is_identity(v):
    q = np.array(v)
    np.testing.assert_allclose(eigrot.quat_exp(eigrot.quat_log(q)), q, rtol=1e-13,
                               atol=1e-13 * np.abs(q).max())


def test_log_of_exp_inside_pi(rng):
    v = rng.normal(size=(100, 3))
    v *= (rng.uniform(0, 3.1, 100) / np.linalg.norm(v, axis=-1))[:, None]
    q = np.concatenate([rng.uniform(-3, 3, (100, 1)), v], -1)
    np.testing.assert_allclose(eigrot.quat_log(eigrot.quat_exp(q)), q, atol=1e-13)


def test_exp_is_rotvec_to_quat(rng):
    r = rng.normal(size=(50, 3))
    got = eigrot.quat_exp(np.concatenate([np.zeros((50, 1)), r / 2], -1))
    np.testing.assert_allclose(got, eigrot.rotvec_to_quat(r) * np.sign(got[:, :1]), atol=1e-15)


def test_log_extreme_scale(rng):
    q = rng.normal(size=(10, 4))
    for s in (1e300, 1e-300):
        got = eigrot.quat_log(q * s)
        want = eigrot.quat_log(q)
        want[:, 0] += math.log(s)
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-12)
    with pytest.raises(ValueError, match="quat_log: zero-norm quaternion in argument 'q'"):
        eigrot.quat_log([0.0, 0, 0, 0])


# ---------------------------------------------------------------------------
# angles


def test_quat_angle_matches_scipy_magnitude(rng):
    p, q = rq(rng, 500), rq(rng, 500) * 7.0
    got = eigrot.quat_angle(p, q)
    want = (sp(p).inv() * sp(q)).magnitude()
    np.testing.assert_allclose(got, want, atol=1e-13)
    assert np.all((got >= 0) & (got <= np.pi))
    np.testing.assert_array_equal(got, eigrot.quat_angle(-p, q))


@pytest.mark.parametrize("angle", [1e-15, 1e-12, 1e-8, 1e-4, 1.0, np.pi - 1e-9, np.pi])
def test_quat_angle_accurate_small_and_large(angle, rng):
    """Against mpmath on the exact float inputs: absolute error below 1.5e-16 rad
    (~0.7 eps; the rounding of p* q's vector part), so 1e-15 rad is resolved to 15 %
    and 1e-12 to 0.015 %, where 2 acos(|p . q|) returns 0 (or 2.1e-8)."""
    pytest.importorskip("mpmath")
    p = rq(rng, 30)
    q = eigrot.quat_multiply(p, eigrot.axis_angle_to_quat(rng.normal(size=(30, 3)), angle))
    got = eigrot.quat_angle(p, q)
    want = np.array([ra.angle_mp(a, b) for a, b in zip(p, q)])
    np.testing.assert_allclose(got, want, rtol=1e-14, atol=1.5e-16)
    if angle <= 1e-12:
        # (the stored q is itself rounded, so its exact angle is only near `angle`)
        np.testing.assert_allclose(got, angle, rtol=0.5)
        acos_form = 2 * np.arccos(np.minimum(np.abs(np.sum(p * q, -1)), 1.0))
        assert np.all(np.abs(acos_form - want) > 0.5 * want)  # what atan2 avoids


def test_matrix_angle(rng):
    p, q = rq(rng, 300), rq(rng, 300)
    A, B = eigrot.quat_to_matrix(p), eigrot.quat_to_matrix(q)
    got = eigrot.matrix_angle(A, B)
    np.testing.assert_allclose(got, (sp(p).inv() * sp(q)).magnitude(), atol=1e-13)
    np.testing.assert_allclose(got, eigrot.quat_angle(p, q), atol=2e-15)
    # small angles: not the 1e-8 floor of acos((tr - 1) / 2)
    small = eigrot.elementary_matrix("y", 1e-12)
    np.testing.assert_allclose(eigrot.matrix_angle(np.eye(3), small), 1e-12, rtol=1e-3)
    assert eigrot.matrix_angle(np.eye(3), np.diag([1.0, -1, -1])) == np.pi


def test_matrix_angle_refuses_non_rotations(rng):
    A = eigrot.quat_to_matrix(rq(rng, 4))
    B = A.copy()
    B[2] = np.diag([1.0, 1.0, -1.0])
    with pytest.raises(ValueError, match=r"matrix_angle: argument 'B' is not a rotation matrix.*"
                                         r"1 of 4, first at index \(2,\)"):
        eigrot.matrix_angle(A, B)
    with pytest.raises(ValueError, match=r"argument 'A' is not a rotation"):
        eigrot.matrix_angle(B, A)
    with pytest.raises(ValueError, match=r"argument 'A'.*4 of 4"):  # broadcast bad matrix
        eigrot.matrix_angle(2 * np.eye(3), A)
    r = eigrot.matrix_angle(A, B, check=False)
    assert np.isfinite(r).all()


# ---------------------------------------------------------------------------
# quat_between


def test_between_rotates_u_onto_v(rng):
    u = rng.normal(size=(500, 3)) * rng.uniform(0.01, 100, (500, 1))
    v = rng.normal(size=(500, 3))
    q = eigrot.quat_between(u, v)
    r = eigrot.quat_rotate(q, u)
    vn = v / np.linalg.norm(v, axis=-1, keepdims=True)
    np.testing.assert_allclose(r / np.linalg.norm(u, axis=-1, keepdims=True), vn, atol=1e-14)
    np.testing.assert_allclose(q, ra.apply(ra.between, u, v, core_out=(4,)), atol=1e-14)
    assert np.all(q[:, 0] >= 0)
    # shortest: the angle is the angle between the vectors
    cosang = np.sum(vn * u, -1) / np.linalg.norm(u, axis=-1)
    np.testing.assert_allclose(eigrot.quat_angle([1.0, 0, 0, 0], q),
                               np.arccos(np.clip(cosang, -1, 1)), atol=1e-7)


def test_between_parallel_and_antiparallel():
    x, y, z = np.eye(3)
    np.testing.assert_array_equal(eigrot.quat_between(x, 3 * x), [1, 0, 0, 0])
    np.testing.assert_array_equal(eigrot.quat_between(x, -x), [0, 0, 0, 1])
    np.testing.assert_array_equal(eigrot.quat_between(y, -y), [0, 0, 0, 1])
    np.testing.assert_array_equal(eigrot.quat_between(z, -z), [0, 0, 1, 0])
    u = np.array([1.0, 2.0, 3.0])
    q = eigrot.quat_between(u, -2 * u)
    assert q[0] == 0 and abs(np.dot(q[1:], u)) < 1e-15
    np.testing.assert_allclose(eigrot.quat_rotate(q, u), -u, atol=1e-14)


def test_between_near_antiparallel_is_deterministic(rng):
    """Anti-parallel to rounding (normalised separately, perturbed by 1 ulp): the
    documented axis, the same for all, and u still goes to v."""
    u = np.array([0.3, -0.5, 0.8])
    vs = np.stack([-u * s for s in (1.0, 2.0, 1 / 3, 7.1)])
    vs[1, 0] = np.nextafter(vs[1, 0], 0)
    q = eigrot.quat_between(u, vs)
    for k in range(1, 4):
        np.testing.assert_array_equal(q[k], q[0])
    e = np.array([1.0, 0, 0])  # smallest |component| of u is x
    ax = np.cross(u, e)
    ax /= np.linalg.norm(ax)
    ax = ax if ax[np.flatnonzero(ax)[0]] > 0 else -ax  # canonical sign
    np.testing.assert_allclose(q[0], [0, *ax], atol=1e-16)
    r = eigrot.quat_rotate(q, u)
    np.testing.assert_allclose(r, np.broadcast_to(-u, r.shape), atol=1e-15)
    # a little more than rounding away: the true shortest axis again
    v = -u + np.array([0, 1e-9, 0])
    qq = eigrot.quat_between(u, v)
    np.testing.assert_allclose(eigrot.quat_rotate(qq, u) / np.linalg.norm(u),
                               v / np.linalg.norm(v), atol=1e-14)


def test_between_zero_vectors_refused():
    with pytest.raises(ValueError, match=r"quat_between: zero vector in argument 'u'"):
        eigrot.quat_between([0.0, 0, 0], [1.0, 0, 0])
    with pytest.raises(ValueError, match=r"zero vector in argument 'v'.*2 of 3, first at index "
                                         r"\(1,\)"):
        eigrot.quat_between([1.0, 0, 0], [[1.0, 0, 0], [0, 0, 0], [0, 0, 0]])
    np.testing.assert_allclose(eigrot.quat_between([1e-300, 0, 0], [0, 1e300, 0]),
                               [math.sqrt(0.5), 0, 0, math.sqrt(0.5)], atol=1e-16)
    assert np.isnan(eigrot.quat_between([np.nan, 0, 0], [1.0, 0, 0])).all()


# ---------------------------------------------------------------------------
# canonical and continuous signs


def test_canonical(rng):
    q = rng.normal(size=(100, 4))
    q[:10, 0] = 0.0
    q[:3, 1] = -0.0
    c = eigrot.quat_canonical(q)
    same_rot(c, q, 0)
    first = np.array([row[np.flatnonzero(row)[0]] for row in c])
    assert np.all(first > 0)
    np.testing.assert_array_equal(eigrot.quat_canonical(c), c)
    np.testing.assert_array_equal(c, ra.apply(lambda a: [float(x) for x in a], c, core_out=(4,)))


def test_continuous_series(rng):
    q = eigrot.quat_slerp(rq(rng, 1), rq(rng, 1), np.linspace(0, 3, 40)[:, None])[:, 0]
    flips = rng.uniform(size=40) < 0.5
    noisy = np.where(flips[:, None], -q, q)
    got = eigrot.quat_continuous(noisy)
    np.testing.assert_array_equal(got, ra.continuous(noisy))
    assert np.all(np.sum(got[1:] * got[:-1], -1) >= 0)
    same_rot(got, noisy, 0)
    # along another axis, with several series
    b = np.stack([noisy, -noisy[::-1]], 0)  # (2, 40, 4)
    g1 = eigrot.quat_continuous(b, axis=1)
    np.testing.assert_array_equal(g1[0], got)
    np.testing.assert_array_equal(g1[1], ra.continuous(-noisy[::-1]))
    gT = eigrot.quat_continuous(np.swapaxes(b, 0, 1), axis=0)
    np.testing.assert_array_equal(np.swapaxes(gT, 0, 1), g1)
    np.testing.assert_array_equal(eigrot.quat_continuous(b, axis=-1), g1)


def test_continuous_nan_and_axis_errors():
    q = np.array([[1.0, 0, 0, 0], [np.nan, 0, 0, 0], [-1.0, 0, 0, 0], [0, 0, 0, 0],
                  [-0.9, 0.1, 0, 0]])
    got = eigrot.quat_continuous(q)
    assert np.isnan(got[1, 0])
    np.testing.assert_array_equal(got[2], [1, 0, 0, 0])  # continues from row 0
    np.testing.assert_array_equal(got[4], [0.9, -0.1, 0, 0])
    with pytest.raises(ValueError, match=r"quat_continuous: axis 1 is out of bounds"):
        eigrot.quat_continuous(q, axis=1)
    with pytest.raises(TypeError, match="quat_continuous: argument 'axis'"):
        eigrot.quat_continuous(q, axis=0.5)
    with pytest.raises(ValueError, match=r"quat_continuous: .*'q'.*\(\.\.\., 4\)"):
        eigrot.quat_continuous(np.ones((3, 3)))


def test_continuous_out_with_moved_axis(rng):
    b = rq(rng, 24).reshape(2, 12, 4) * np.where(rng.uniform(size=(2, 12, 1)) < 0.5, -1, 1)
    want = eigrot.quat_continuous(b, axis=1)
    out = np.empty_like(b)
    res = eigrot.quat_continuous(b, axis=1, out=out)
    assert res is out
    np.testing.assert_array_equal(out, want)
    bt = np.ascontiguousarray(np.swapaxes(b, 0, 1))  # (12, 2, 4), series along axis 0
    out2 = np.empty_like(bt)
    res2 = eigrot.quat_continuous(bt, axis=0, out=out2)
    assert res2 is out2
    np.testing.assert_array_equal(np.swapaxes(out2, 0, 1), want)
    with pytest.raises(ValueError, match="quat_continuous: out="):
        eigrot.quat_continuous(b, axis=0, out=np.empty((2, 12, 4), np.float32))
