"""Modified Rodrigues parameters and Gibbs vectors, against scipy (as_mrp /
from_mrp), the reference (tan(theta/4) n, tan(theta/2) n from the axis and
angle) and round trips compared as rotations."""

from __future__ import annotations

import eigrot
import numpy as np
import pytest
import reference_algebra as ra
from scipy.spatial.transform import Rotation

EPS = float(np.finfo(np.float64).eps)


@pytest.fixture
def rng():
    return np.random.default_rng(4242)


def rq(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def sp(q):
    return Rotation.from_quat(np.asarray(q, float), scalar_first=True)


def same_rot(a, b, tol):
    d = np.minimum(np.abs(a - b).max(-1), np.abs(a + b).max(-1))
    assert np.all(d <= tol), d.max()


# ---------------------------------------------------------------------------
# MRP


def test_quat_to_mrp_matches_scipy_and_reference(rng):
    q = rq(rng, 500) * rng.uniform(0.1, 10, (500, 1))
    p = eigrot.quat_to_mrp(q)
    np.testing.assert_allclose(p, sp(q).as_mrp(), atol=1e-15)
    np.testing.assert_allclose(p, ra.apply(ra.mrp, q, core_out=(3,)), atol=1e-14)
    assert np.all(np.linalg.norm(p, axis=-1) <= 1 + 2 * EPS)
    np.testing.assert_array_equal(eigrot.quat_to_mrp(-q), p)


def test_mrp_half_turn_is_scipys_choice():
    # |p| = 1 exactly: scipy returns v / (1 + w) for the quaternion as given
    for q in ([0.0, 0, 0, 1], [0.0, 0, 0, -1], [-0.0, 0.6, -0.8, 0], [0.0, -0.6, 0.8, 0]):
        np.testing.assert_array_equal(eigrot.quat_to_mrp(q), sp(q).as_mrp())


def test_mrp_to_quat_matches_scipy(rng):
    p = rng.normal(size=(500, 3)) * rng.uniform(0.01, 5, (500, 1))  # |p| > 1 too: shadows
    q = eigrot.mrp_to_quat(p)
    same_rot(q, Rotation.from_mrp(p).as_quat(scalar_first=True), 1e-15)
    assert np.all(q[:, 0] >= 0)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1, atol=2 * EPS)
    # the shadow -p/|p|^2 is the same rotation
    s = -p / np.sum(p * p, -1, keepdims=True)
    same_rot(eigrot.mrp_to_quat(s), q, 1e-15)


def test_mrp_round_trips(rng):
    q = rq(rng, 300)
    same_rot(eigrot.mrp_to_quat(eigrot.quat_to_mrp(q)), q, 2e-16 * 4)
    M = eigrot.quat_to_matrix(q)
    p = eigrot.matrix_to_mrp(M)
    np.testing.assert_allclose(p, eigrot.quat_to_mrp(q), atol=1e-15)
    np.testing.assert_allclose(p, Rotation.from_matrix(M).as_mrp(), atol=1e-15)
    np.testing.assert_allclose(eigrot.mrp_to_matrix(p), M, atol=1e-15)
    np.testing.assert_allclose(eigrot.mrp_to_matrix(p), Rotation.from_mrp(p).as_matrix(),
                               atol=1e-15)


def test_mrp_huge_and_infinite():
    # huge p: the shadow is tiny, the rotation almost the identity (never NaN)
    q = eigrot.mrp_to_quat([1e300, -1e300, 0])
    np.testing.assert_allclose(q, [1, 0, 0, 0], atol=1e-15)
    assert np.isfinite(q).all()
    np.testing.assert_array_equal(eigrot.mrp_to_quat([np.inf, 0, 0]), [1, 0, 0, 0])
    assert np.isnan(eigrot.mrp_to_quat([np.nan, 0, 0])).all()
    p = np.array([3e200, 0, 0])
    np.testing.assert_allclose(eigrot.mrp_to_quat(p), [1, -2 / 3e200, 0, 0], rtol=1e-15)


def test_matrix_to_mrp_refuses_non_rotations():
    with pytest.raises(ValueError, match=r"matrix_to_mrp: argument 'M' is not a rotation"):
        eigrot.matrix_to_mrp(np.diag([1.0, 1, -1]))
    assert np.isfinite(eigrot.matrix_to_mrp(np.diag([1.0, 1, -1]), check=False)).all()


# ---------------------------------------------------------------------------
# Gibbs


def test_gibbs_reference(rng):
    q = rq(rng, 500) * rng.uniform(0.1, 10, (500, 1))
    g = eigrot.quat_to_gibbs(q)
    np.testing.assert_allclose(g, ra.apply(ra.gibbs, q, core_out=(3,)), rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(g, q[:, 1:] / q[:, :1], rtol=2 * EPS)
    np.testing.assert_array_equal(eigrot.quat_to_gibbs(-q), g)
    # tan(theta/2) n: from scipy's rotation vectors
    rv = sp(q).as_rotvec()
    th = np.linalg.norm(rv, axis=-1, keepdims=True)
    np.testing.assert_allclose(g, np.tan(th / 2) * rv / th, rtol=1e-12, atol=1e-14)


def test_gibbs_round_trips(rng):
    q = rq(rng, 300)
    same_rot(eigrot.gibbs_to_quat(eigrot.quat_to_gibbs(q)), q, 8 * EPS)
    M = eigrot.quat_to_matrix(q)
    g = eigrot.matrix_to_gibbs(M)
    np.testing.assert_allclose(g, eigrot.quat_to_gibbs(q), rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(eigrot.gibbs_to_matrix(g), M, atol=1e-15)
    # Cayley: R = (I - G)^-1 (I + G) with G = [g]x
    G = np.zeros((300, 3, 3))
    G[:, 0, 1], G[:, 0, 2], G[:, 1, 2] = -g[:, 2], g[:, 1], -g[:, 0]
    G -= np.swapaxes(G, 1, 2)
    cay = np.linalg.solve(np.eye(3) - G, np.eye(3) + G)
    np.testing.assert_allclose(eigrot.gibbs_to_matrix(g), cay, atol=1e-12)


def test_gibbs_half_turn_is_inf_never_nan():
    g = eigrot.quat_to_gibbs([[0.0, 0, 0, 1], [0.0, 0.6, -0.8, 0], [-0.0, -1, 0, 0]])
    np.testing.assert_array_equal(g, [[0, 0, np.inf], [np.inf, -np.inf, 0], [np.inf, 0, 0]])
    M = eigrot.quat_to_matrix([0.0, 0, 1, 0])
    np.testing.assert_array_equal(eigrot.matrix_to_gibbs(M), [0, np.inf, 0])
    # back: the half turn about the direction of the infinite components
    np.testing.assert_array_equal(eigrot.gibbs_to_quat([0, 0, -np.inf]), [0, 0, 0, 1])
    np.testing.assert_allclose(eigrot.gibbs_to_quat([np.inf, -np.inf, 0]),
                               [0, np.sqrt(0.5), -np.sqrt(0.5), 0], atol=1e-16)
    np.testing.assert_allclose(eigrot.gibbs_to_matrix([0, 0, np.inf]), np.diag([-1.0, -1, 1]),
                               atol=1e-16)
    # near a half turn: huge but finite, and back without overflow
    q = eigrot.axis_angle_to_quat([0, 1, 0], np.pi - 1e-12)
    g = eigrot.quat_to_gibbs(q)
    assert np.isfinite(g).all() and g[1] > 1e11
    same_rot(eigrot.gibbs_to_quat(g), q, 1e-15)
    np.testing.assert_allclose(eigrot.gibbs_to_quat([0, 1e300, 1e300]),
                               [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-16)
    assert np.isnan(eigrot.gibbs_to_quat([np.nan, 0, 0])).all()


def test_gibbs_zero_quaternion_refused():
    with pytest.raises(ValueError, match=r"quat_to_gibbs: zero-norm quaternion in argument 'q'"):
        eigrot.quat_to_gibbs([0.0, 0, 0, 0])
    np.testing.assert_array_equal(eigrot.quat_to_gibbs([1e-300, 0, 0, 1e-300]), [0, 0, 1])
