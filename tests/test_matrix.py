"""Matrices: elementary matrices, is_rotation_matrix, orthonormalize, quaternion
layout, and the "one linear operator" rule linking the representations."""

from __future__ import annotations

import math

import eigrot
import numpy as np
import pytest
import reference as ref
from scipy.spatial.transform import Rotation

TOL = 1e-15
PI = math.pi
ANGLES = [0.0, 1e-12, 0.3, -1.2, PI / 2, -PI / 2, 2.5, PI, -PI, 4.0, 100.0]


# ---------------------------------------------------------------------------
# elementary matrices
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("t", ANGLES)
def test_elementary_x_entries_from_design(t):
    # design.md "Elementary matrices": R_x(t) = [[1,0,0],[0,c,-s],[0,s,c]],
    # M_x(t) = R_x(t)^T = [[1,0,0],[0,c,s],[0,-s,c]].
    c, s = math.cos(t), math.sin(t)
    np.testing.assert_allclose(eigrot.elementary_matrix("x", t),
                               [[1, 0, 0], [0, c, -s], [0, s, c]], rtol=0, atol=TOL)
    np.testing.assert_allclose(eigrot.elementary_matrix("x", t, passive=True),
                               [[1, 0, 0], [0, c, s], [0, -s, c]], rtol=0, atol=TOL)


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_elementary_vs_scipy_and_reference(axis, rng):
    t = np.concatenate([ANGLES, rng.uniform(-2 * PI, 2 * PI, 50)])
    got = eigrot.elementary_matrix(axis, t)
    assert got.shape == (len(t), 3, 3) and got.dtype == np.float64
    # scipy wants the angles of a one-axis sequence as shape (N, 1)
    np.testing.assert_allclose(got, Rotation.from_euler(axis, t[:, None]).as_matrix(),
                               rtol=0, atol=TOL)
    np.testing.assert_allclose(got, np.array([ref.elementary(axis, x) for x in t]),
                               rtol=0, atol=TOL)
    passive = eigrot.elementary_matrix(axis, t, passive=True)
    np.testing.assert_allclose(passive, np.swapaxes(got, -1, -2), rtol=0, atol=TOL)


def test_elementary_right_hand_rule():
    e = np.eye(3)
    for axis, v, w in (("x", e[1], e[2]), ("y", e[2], e[0]), ("z", e[0], e[1])):
        np.testing.assert_allclose(eigrot.elementary_matrix(axis, PI / 2) @ v, w,
                                   rtol=0, atol=TOL)
        # passive: the axes turn, so a fixed vector turns the other way
        np.testing.assert_allclose(eigrot.elementary_matrix(axis, PI / 2, passive=True) @ w, v,
                                   rtol=0, atol=TOL)


def test_elementary_matches_axis_angle(rng):
    t = rng.uniform(-PI, PI, 20)
    for axis, vec in zip("xyz", np.eye(3)):
        np.testing.assert_allclose(eigrot.elementary_matrix(axis, t),
                                   eigrot.axis_angle_to_matrix(vec, t), rtol=0, atol=TOL)


def test_elementary_shapes_degrees_dtype(rng):
    t = rng.uniform(-PI, PI, (2, 3))
    assert eigrot.elementary_matrix("y", t).shape == (2, 3, 3, 3)
    assert eigrot.elementary_matrix("y", 0.5).shape == (3, 3)
    assert eigrot.elementary_matrix("y", np.zeros((0,))).shape == (0, 3, 3)
    np.testing.assert_allclose(eigrot.elementary_matrix("z", np.rad2deg(t), degrees=True),
                               eigrot.elementary_matrix("z", t), rtol=0, atol=TOL)
    np.testing.assert_allclose(eigrot.elementary_matrix("z", 90.0, degrees=True),
                               [[0, -1, 0], [1, 0, 0], [0, 0, 1]], rtol=0, atol=TOL)
    m32 = eigrot.elementary_matrix("x", t.astype(np.float32))
    assert m32.dtype == np.float32
    np.testing.assert_allclose(m32, eigrot.elementary_matrix("x", t.astype(np.float32)
                                                              .astype(float)), rtol=0, atol=1e-6)


@pytest.mark.parametrize("bad", ["w", "xy", "", "1"])
def test_elementary_bad_axis(bad):
    with pytest.raises(ValueError):
        eigrot.elementary_matrix(bad, 0.1)


# ---------------------------------------------------------------------------
# one linear operator (design.md: "There is no hidden transpose anywhere")
# ---------------------------------------------------------------------------

def test_matrix_to_quat_is_the_same_operator(rotations, rng):
    v = ref.random_unit_vectors(rng, len(rotations))
    mv = np.einsum("nij,nj->ni", rotations, v)
    # quat_rotate(matrix_to_quat(M), v) == M @ v: a conversion (~1e-15) plus a
    # rotation (~1e-15 |v|) on one side, a 3-term float sum on the other: 2e-15
    np.testing.assert_allclose(eigrot.quat_rotate(eigrot.matrix_to_quat(rotations), v), mv,
                               rtol=0, atol=2e-15)
    axis, angle = eigrot.matrix_to_axis_angle(rotations)
    np.testing.assert_allclose(
        np.einsum("nij,nj->ni", eigrot.axis_angle_to_matrix(axis, angle), v), mv,
        rtol=0, atol=2e-15)


def test_composition_order(rng):
    # the matrix of p q applies q first: R(pq) v = R(p) (R(q) v)
    p, q = ref.random_quaternions(rng, 2)
    v = rng.standard_normal(3)
    lhs = eigrot.quat_rotate(eigrot.quat_multiply(p, q), v)
    rhs = eigrot.quat_to_matrix(p) @ (eigrot.quat_to_matrix(q) @ v)
    # rhs chains two conversions and two float matrix-vector products (each
    # ~1e-15 |v|), lhs a product and a rotation: 4e-15 |v| between them
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=4e-15 * np.linalg.norm(v))
    wrong = eigrot.quat_to_matrix(q) @ (eigrot.quat_to_matrix(p) @ v)
    assert np.abs(lhs - wrong).max() > 1e-3


# ---------------------------------------------------------------------------
# is_rotation_matrix
# ---------------------------------------------------------------------------

def test_is_rotation_matrix_accepts_rotations(rotations):
    ok = eigrot.is_rotation_matrix(rotations)
    assert ok.shape == (len(rotations),) and ok.dtype == np.bool_
    assert ok.all()
    assert np.shape(eigrot.is_rotation_matrix(np.eye(3))) == ()
    assert bool(eigrot.is_rotation_matrix(np.eye(3)))
    # eigrot's own float32 output is a rotation at float32's default tolerance
    q32 = ref.random_quaternions(np.random.default_rng(1), 100).astype(np.float32)
    assert eigrot.is_rotation_matrix(eigrot.quat_to_matrix(q32)).all()


NOT_ROTATIONS = {
    "reflection": np.diag([1.0, 1.0, -1.0]),
    "minus identity": -np.eye(3),
    "odd permutation": np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, 1]]),
    "scaled": 2.0 * np.eye(3),
    "shrunk": 0.5 * ref.R_z(0.3),
    "shear with det 1": np.array([[1.0, 0.5, 0], [0, 1, 0], [0, 0, 1]]),
    "zeros": np.zeros((3, 3)),
    "garbage": np.arange(9.0).reshape(3, 3),
    "nan": np.full((3, 3), np.nan),
}


@pytest.mark.parametrize("name", NOT_ROTATIONS)
def test_is_rotation_matrix_rejects(name):
    m = NOT_ROTATIONS[name]
    assert not eigrot.is_rotation_matrix(m)
    assert not eigrot.is_rotation_matrix(m, atol=1e-3)


def test_is_rotation_matrix_atol(rotations, rng):
    noisy = rotations + rng.uniform(-1e-6, 1e-6, rotations.shape)
    assert eigrot.is_rotation_matrix(noisy, atol=1e-4).all()
    assert not eigrot.is_rotation_matrix(noisy, atol=1e-9).any()
    mixed = rotations.copy()
    mixed[3] = NOT_ROTATIONS["reflection"]
    mixed[7] *= 1.01
    ok = eigrot.is_rotation_matrix(mixed)
    np.testing.assert_array_equal(np.flatnonzero(~ok), [3, 7])


# ---------------------------------------------------------------------------
# orthonormalize
# ---------------------------------------------------------------------------

def test_orthonormalize_keeps_rotations(rotations):
    # an SVD reproduces an exact rotation only to its backward error, a few ulps
    np.testing.assert_allclose(eigrot.orthonormalize(rotations), rotations, rtol=0, atol=2e-15)


def test_orthonormalize_nearest_rotation(rotations, rng):
    noisy = rotations + 1e-3 * rng.standard_normal(rotations.shape)
    got = eigrot.orthonormalize(noisy)
    assert got.shape == noisy.shape and got.dtype == np.float64
    # against numpy's LAPACK SVD: the polar factor of a well-conditioned matrix is
    # itself well conditioned (its sensitivity is 2/(s_i + s_j) ~ 1 here), so two
    # backward-stable SVDs agree to a small multiple of eps: 1e-14
    np.testing.assert_allclose(got, ref.apply(ref.nearest_rotation, noisy, core=(2,)),
                               rtol=0, atol=1e-14)
    # U V^T is orthonormal only as far as both SVD factors are (each to ~n eps):
    # numpy's own LAPACK result deviates by up to 3.2e-15 over 20000 such
    # matrices, so 4e-15
    gram = np.einsum("nki,nkj->nij", got, got)
    np.testing.assert_allclose(gram, np.broadcast_to(np.eye(3), gram.shape), rtol=0, atol=4e-15)
    # the determinant only has to be +1 rather than -1 (the gram check bounds the
    # rest); numpy's LU adds its own rounding, hence the looser bound
    np.testing.assert_allclose(np.linalg.det(got), 1, rtol=0, atol=1e-14)
    # the nearest in the Frobenius norm: nearby rotations are all further away
    d0 = np.linalg.norm(got - noisy, axis=(1, 2))
    for _ in range(3):
        turn = eigrot.rotvec_to_matrix(1e-4 * ref.random_unit_vectors(rng, len(got)))
        d1 = np.linalg.norm(got @ turn - noisy, axis=(1, 2))
        assert np.all(d1 > d0)


def test_orthonormalize_negative_determinant():
    # the nearest *rotation* (det +1), not the nearest orthogonal matrix:
    # for diag(1, 1, -0.5) that is I (distance 1.5) rather than diag(1, 1, -1).
    np.testing.assert_allclose(eigrot.orthonormalize(np.diag([1.0, 1.0, -0.5])), np.eye(3),
                               rtol=0, atol=2e-15)


def test_orthonormalize_float32(rotations, rng):
    noisy = (rotations + 1e-3 * rng.standard_normal(rotations.shape)).astype(np.float32)
    got = eigrot.orthonormalize(noisy)
    assert got.dtype == np.float32
    np.testing.assert_allclose(got, ref.apply(ref.nearest_rotation, noisy, core=(2,)),
                               rtol=0, atol=1e-6)


# ---------------------------------------------------------------------------
# quaternion layout
# ---------------------------------------------------------------------------

def test_layout_conversions(quats):
    xyzw = eigrot.wxyz_to_xyzw(quats)
    np.testing.assert_array_equal(xyzw, quats[:, [1, 2, 3, 0]])
    np.testing.assert_array_equal(eigrot.xyzw_to_wxyz(xyzw), quats)
    np.testing.assert_array_equal(eigrot.wxyz_to_xyzw([1, 2, 3, 4]), [2, 3, 4, 1])
    np.testing.assert_array_equal(eigrot.xyzw_to_wxyz([1, 2, 3, 4]), [4, 1, 2, 3])
    # scipy is scalar-last: the converted layout means the same rotation there
    np.testing.assert_allclose(Rotation.from_quat(xyzw).as_matrix(), eigrot.quat_to_matrix(quats),
                               rtol=0, atol=TOL)
    q32 = quats.astype(np.float32)
    assert eigrot.wxyz_to_xyzw(q32).dtype == np.float32
    np.testing.assert_array_equal(eigrot.xyzw_to_wxyz(eigrot.wxyz_to_xyzw(q32)), q32)
