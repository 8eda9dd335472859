"""Axis-angle and rotation vectors, against the reference and scipy, and round trips.

Matrices and canonical quaternions are held to 1e-15 (float64) and 1e-6
(float32). Angles and rotation vectors have magnitudes up to pi, whose ulp is
4.4e-16, and ``angle = 2 atan2(|v|, s)`` doubles a quaternion's rounding; they
are compared at 2e-15 absolute, and the recovered angle is held to 1e-12
*relative* error from 1e-12 rad to pi (design brief).
"""

from __future__ import annotations

import math

import eigrot
import numpy as np
import pytest
import reference as ref
from scipy.spatial.transform import Rotation

TOL = 1e-15
ANGLE_TOL = 2e-15  # absolute, for angles / rotation vectors of size up to pi
PI = math.pi


def sp_canonical(r):
    return ref.xyzw_to_wxyz(r.as_quat(canonical=True))


def random_axes(rng, n):
    """Non-unit axes (norms 0.05 .. 20): eigrot normalises them."""
    return ref.random_unit_vectors(rng, n) * np.exp(rng.uniform(-3, 3, (n, 1)))


def rowmax(a):
    return np.abs(a).reshape(len(a), -1).max(axis=1)


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


# ---------------------------------------------------------------------------
# axis-angle -> matrix / quaternion
# ---------------------------------------------------------------------------

def test_axis_angle_to_matrix_vs_reference(rng, dtype, tol):
    axis = random_axes(rng, 200).astype(dtype)
    angle = rng.uniform(-2 * PI, 2 * PI, 200).astype(dtype)
    got = eigrot.axis_angle_to_matrix(axis, angle)
    assert got.shape == (200, 3, 3) and got.dtype == dtype
    want = ref.apply(ref.axis_angle_to_matrix, axis, angle, core=(1, 0))
    np.testing.assert_allclose(got, want, rtol=0, atol=tol)


def test_axis_angle_to_matrix_vs_scipy(rng):
    # scipy's rotation vector is unit axis * angle; |angle| <= pi, where scipy's
    # from_rotvec is itself accurate to ~5e-16.
    axis = ref.random_unit_vectors(rng, 300)
    angle = rng.uniform(-PI, PI, 300)
    got = eigrot.axis_angle_to_matrix(axis, angle)
    want = Rotation.from_rotvec(axis * angle[:, None]).as_matrix()
    np.testing.assert_allclose(got, want, rtol=0, atol=TOL)


@pytest.mark.parametrize("t", [0.0, 1e-12, 0.3, -1.2, PI / 2, 2.5, PI, -PI, 4.0])
def test_axis_angle_coordinate_axes_are_elementary(t):
    # design.md: R_x(t) = [[1,0,0],[0,c,-s],[0,s,c]] and its y, z analogues
    for axis, f in (([1, 0, 0], ref.R_x), ([0, 1, 0], ref.R_y), ([0, 0, 1], ref.R_z)):
        np.testing.assert_allclose(eigrot.axis_angle_to_matrix(axis, t), f(t), rtol=0, atol=TOL)


def test_axis_angle_to_matrix_properties(rng):
    axis = random_axes(rng, 100)
    angle = rng.uniform(-PI, PI, 100)
    m = eigrot.axis_angle_to_matrix(axis, angle)
    # the axis is fixed
    np.testing.assert_allclose(np.einsum("nij,nj->ni", m, unit(axis)), unit(axis),
                               rtol=0, atol=TOL)
    # negative angle and reversed axis both give the inverse
    mt = np.swapaxes(m, -1, -2)
    np.testing.assert_allclose(eigrot.axis_angle_to_matrix(axis, -angle), mt, rtol=0, atol=TOL)
    np.testing.assert_allclose(eigrot.axis_angle_to_matrix(-axis, angle), mt, rtol=0, atol=TOL)
    # only the direction of the axis matters
    np.testing.assert_allclose(eigrot.axis_angle_to_matrix(unit(axis), angle), m,
                               rtol=0, atol=TOL)


def test_axis_angle_zero_axis_zero_angle_is_identity():
    # design.md makes only a zero axis with a *non-zero* angle an error.
    np.testing.assert_array_equal(eigrot.axis_angle_to_matrix([0.0, 0, 0], 0.0), np.eye(3))
    np.testing.assert_array_equal(eigrot.axis_angle_to_quat([0.0, 0, 0], 0.0), [1, 0, 0, 0])


def test_axis_angle_to_quat_vs_reference_and_scipy(rng):
    axis = random_axes(rng, 300)
    angle = rng.uniform(-2 * PI, 2 * PI, 300)
    got = eigrot.axis_angle_to_quat(axis, angle)
    assert got.shape == (300, 4)
    # canonical even for angles outside [-pi, pi]
    assert np.all(got[:, 0] >= 0)
    np.testing.assert_allclose(got, ref.apply(ref.axis_angle_to_quat, axis, angle, core=(1, 0)),
                               rtol=0, atol=TOL)
    inside = np.abs(angle) <= PI
    rv = unit(axis[inside]) * angle[inside, None]
    np.testing.assert_allclose(got[inside], sp_canonical(Rotation.from_rotvec(rv)),
                               rtol=0, atol=TOL)


def test_axis_angle_to_quat_float32(rng):
    axis = random_axes(rng, 200).astype(np.float32)
    angle = rng.uniform(-PI, PI, 200).astype(np.float32)
    got = eigrot.axis_angle_to_quat(axis, angle)
    assert got.dtype == np.float32
    want = ref.apply(ref.axis_angle_to_quat, axis, angle, core=(1, 0))
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-6)


def test_axis_angle_matrix_and_quat_agree(rng):
    axis = random_axes(rng, 200)
    angle = rng.uniform(-2 * PI, 2 * PI, 200)
    np.testing.assert_allclose(eigrot.quat_to_matrix(eigrot.axis_angle_to_quat(axis, angle)),
                               eigrot.axis_angle_to_matrix(axis, angle), rtol=0, atol=TOL)


def test_degrees(rng):
    axis = random_axes(rng, 50)
    deg = rng.uniform(-360, 360, 50)
    rad = np.deg2rad(deg)
    # converting degrees rounds the angle (or each rotation-vector component),
    # moving the rotation by up to ~2 ulps of 2 pi (1.8e-15) beyond TOL
    tol = TOL + 2 * np.spacing(2 * PI)
    np.testing.assert_allclose(eigrot.axis_angle_to_matrix(axis, deg, degrees=True),
                               eigrot.axis_angle_to_matrix(axis, rad), rtol=0, atol=tol)
    np.testing.assert_allclose(eigrot.axis_angle_to_quat(axis, deg, degrees=True),
                               eigrot.axis_angle_to_quat(axis, rad), rtol=0, atol=tol)
    np.testing.assert_allclose(eigrot.axis_angle_to_matrix([0, 0, 1], 90.0, degrees=True),
                               [[0, -1, 0], [1, 0, 0], [0, 0, 1]], rtol=0, atol=TOL)
    m = eigrot.axis_angle_to_matrix(axis, rad)
    a_rad = eigrot.matrix_to_axis_angle(m)[1]
    a_deg = eigrot.matrix_to_axis_angle(m, degrees=True)[1]
    # the same angle times 180/pi, up to the rounding of that product
    np.testing.assert_allclose(a_deg, np.rad2deg(a_rad), rtol=TOL, atol=0)
    q = eigrot.matrix_to_quat(m)
    np.testing.assert_allclose(eigrot.quat_to_axis_angle(q, degrees=True)[1],
                               np.rad2deg(eigrot.quat_to_axis_angle(q)[1]), rtol=TOL, atol=0)
    rv = unit(axis) * rad[:, None]
    np.testing.assert_allclose(eigrot.rotvec_to_matrix(np.rad2deg(rv), degrees=True),
                               eigrot.rotvec_to_matrix(rv), rtol=0, atol=tol)
    np.testing.assert_allclose(eigrot.rotvec_to_quat(np.rad2deg(rv), degrees=True),
                               eigrot.rotvec_to_quat(rv), rtol=0, atol=tol)
    # 180/pi scales the rotation vector's few-ulp error
    np.testing.assert_allclose(eigrot.matrix_to_rotvec(m, degrees=True),
                               np.rad2deg(eigrot.matrix_to_rotvec(m)), rtol=0, atol=1e-13)
    np.testing.assert_allclose(eigrot.quat_to_rotvec(q, degrees=True),
                               np.rad2deg(eigrot.quat_to_rotvec(q)), rtol=0, atol=1e-13)


# ---------------------------------------------------------------------------
# matrix / quaternion -> axis-angle
# ---------------------------------------------------------------------------

def test_quat_to_axis_angle_vs_reference(rng, dtype, tol):
    q = (ref.random_quaternions(rng, 300) * np.exp(rng.uniform(-3, 3, (300, 1)))).astype(dtype)
    axis, angle = eigrot.quat_to_axis_angle(q)
    assert axis.shape == (300, 3) and angle.shape == (300,)
    assert axis.dtype == dtype and angle.dtype == dtype
    want_axis, want_angle = ref.apply(ref.quat_to_axis_angle, q, core=(1,))
    assert np.all((angle >= 0) & (angle <= PI))
    # angles up to pi: twice the unit tolerance (see the module docstring)
    np.testing.assert_allclose(angle, want_angle, rtol=0, atol=2 * tol)
    np.testing.assert_allclose(axis, want_axis, rtol=0, atol=tol)


def test_matrix_to_axis_angle_vs_reference(rotations):
    axis, angle = eigrot.matrix_to_axis_angle(rotations)
    assert axis.shape == (len(rotations), 3) and angle.shape == (len(rotations),)
    want_axis, want_angle = ref.apply(ref.matrix_to_axis_angle, rotations, core=(2,))
    assert np.all((angle >= 0) & (angle <= PI))
    np.testing.assert_allclose(angle, want_angle, rtol=0, atol=ANGLE_TOL)
    np.testing.assert_allclose(axis, want_axis, rtol=0, atol=TOL)
    # and scipy's rotation vector
    np.testing.assert_allclose(axis * angle[:, None], Rotation.from_matrix(rotations).as_rotvec(),
                               rtol=0, atol=ANGLE_TOL)


def test_matrix_to_axis_angle_float32(rotations):
    m = rotations.astype(np.float32)
    axis, angle = eigrot.matrix_to_axis_angle(m)
    assert axis.dtype == np.float32 and angle.dtype == np.float32
    np.testing.assert_allclose(eigrot.axis_angle_to_matrix(axis, angle), m, rtol=0, atol=1e-6)


@pytest.mark.parametrize("q", [[1.0, 0, 0, 0], [-1.0, 0, 0, 0], [2.5, 0, 0, 0], [1e-3, 0, 0, 0]])
def test_identity_axis_angle_is_canonical(q):
    # design.md: at angle 0 the axis is [1, 0, 0]
    axis, angle = eigrot.quat_to_axis_angle(q)
    np.testing.assert_array_equal(axis, [1, 0, 0])
    assert angle == 0
    assert np.shape(angle) == ()
    axis, angle = eigrot.matrix_to_axis_angle(np.eye(3))
    np.testing.assert_array_equal(axis, [1, 0, 0])
    assert angle == 0


def test_angle_above_pi_comes_back_canonical(rng):
    # a rotation by t in (pi, 2 pi) about a is one by 2 pi - t about -a
    a = ref.random_unit_vectors(rng, 20)
    t = rng.uniform(PI + 0.01, 2 * PI - 0.01, 20)
    axis, angle = eigrot.matrix_to_axis_angle(eigrot.axis_angle_to_matrix(a, t))
    np.testing.assert_allclose(angle, 2 * PI - t, rtol=0, atol=4 * ANGLE_TOL)
    np.testing.assert_allclose(axis, -a, rtol=0, atol=1e-14)
    axis, angle = eigrot.quat_to_axis_angle(eigrot.axis_angle_to_quat(a, t))
    np.testing.assert_allclose(angle, 2 * PI - t, rtol=0, atol=4 * ANGLE_TOL)
    np.testing.assert_allclose(axis, -a, rtol=0, atol=1e-14)
    # "4 *": 2 pi - t itself is rounded at the ulp of 2 pi (8.9e-16)


# ---------------------------------------------------------------------------
# round trips and hard cases
# ---------------------------------------------------------------------------

def test_roundtrip_matrix_axis_angle_matrix(rotations):
    axis, angle = eigrot.matrix_to_axis_angle(rotations)
    np.testing.assert_allclose(eigrot.axis_angle_to_matrix(axis, angle), rotations,
                               rtol=0, atol=TOL)


def test_roundtrip_matrix_rotvec_matrix(rotations):
    np.testing.assert_allclose(eigrot.rotvec_to_matrix(eigrot.matrix_to_rotvec(rotations)),
                               rotations, rtol=0, atol=TOL)


def test_roundtrip_quat_axis_angle_quat(quats):
    axis, angle = eigrot.quat_to_axis_angle(quats)
    np.testing.assert_allclose(eigrot.axis_angle_to_quat(axis, angle),
                               ref.canonical_quats(quats), rtol=0, atol=TOL)
    np.testing.assert_allclose(eigrot.rotvec_to_quat(eigrot.quat_to_rotvec(quats)),
                               ref.canonical_quats(quats), rtol=0, atol=TOL)


def test_roundtrip_hard_cases(hard_cases):
    for label, axis, angle in hard_cases:
        m = ref.axis_angle_to_matrix(axis, angle)
        a2, t2 = eigrot.matrix_to_axis_angle(m)
        np.testing.assert_allclose(eigrot.axis_angle_to_matrix(a2, t2), m, rtol=0, atol=TOL,
                                   err_msg=label)
        np.testing.assert_allclose(eigrot.rotvec_to_matrix(eigrot.matrix_to_rotvec(m)), m,
                                   rtol=0, atol=TOL, err_msg=label)
        assert 0 <= t2 <= PI, label
        if angle == 0:
            np.testing.assert_array_equal(a2, [1, 0, 0])


RECOVERY_ANGLES = [*np.logspace(-12, 0, 13), 2.0, 3.0, PI - 1e-6, PI - 1e-8, PI]


@pytest.mark.parametrize("t", RECOVERY_ANGLES, ids=lambda t: f"{t:.3g}")
def test_angle_recovery_relative_accuracy(t, rng):
    axes = np.vstack([np.eye(3), ref.random_unit_vectors(rng, 5)])
    angle = np.full(len(axes), t)
    paths = {
        "matrix": eigrot.matrix_to_axis_angle(eigrot.axis_angle_to_matrix(axes, angle)),
        "quat": eigrot.quat_to_axis_angle(eigrot.axis_angle_to_quat(axes, angle)),
    }
    rv = eigrot.matrix_to_rotvec(eigrot.rotvec_to_matrix(axes * t))
    paths["rotvec"] = (rv / np.linalg.norm(rv, axis=1, keepdims=True), np.linalg.norm(rv, axis=1))
    rvq = eigrot.quat_to_rotvec(eigrot.rotvec_to_quat(axes * t))
    paths["rotvec-quat"] = (rvq / np.linalg.norm(rvq, axis=1, keepdims=True),
                            np.linalg.norm(rvq, axis=1))
    for name, (a2, t2) in paths.items():
        rel = np.abs(t2 - t) / t
        assert rel.max() <= 1e-12, f"{name}: relative angle error {rel.max():.2e} at {t:.3g}"
        if t < PI:
            np.testing.assert_allclose(a2, axes, rtol=0, atol=1e-12, err_msg=name)
        else:   # a half turn about a is one about -a
            d = np.minimum(np.abs(a2 - axes).max(axis=1), np.abs(a2 + axes).max(axis=1))
            assert d.max() <= 1e-12, name


# ---------------------------------------------------------------------------
# rotation vectors
# ---------------------------------------------------------------------------

def test_rotvec_to_matrix_vs_reference_and_scipy(rng, dtype, tol):
    rv = (ref.random_unit_vectors(rng, 300) * rng.uniform(0, PI, (300, 1))).astype(dtype)
    got = eigrot.rotvec_to_matrix(rv)
    assert got.shape == (300, 3, 3) and got.dtype == dtype
    np.testing.assert_allclose(got, ref.apply(ref.rotvec_to_matrix, rv, core=(1,)),
                               rtol=0, atol=tol)
    np.testing.assert_allclose(got, Rotation.from_rotvec(rv.astype(float)).as_matrix(),
                               rtol=0, atol=tol)


def test_rotvec_beyond_pi_vs_reference(rng):
    rv = ref.random_unit_vectors(rng, 200) * rng.uniform(PI, 4 * PI, (200, 1))
    # the angle |rv| is itself only defined to the rounding of a norm, an ulp of
    # |rv| (up to 1.8e-15 here), so the tolerance grows by two such ulps
    tol = TOL + 2 * np.spacing(np.linalg.norm(rv, axis=1))
    m = eigrot.rotvec_to_matrix(rv)
    assert np.all(rowmax(m - ref.apply(ref.rotvec_to_matrix, rv, core=(1,))) <= tol)
    q = eigrot.rotvec_to_quat(rv)
    assert np.all(q[:, 0] >= 0)
    assert np.all(rowmax(q - ref.apply(ref.rotvec_to_quat, rv, core=(1,))) <= tol)


def test_rotvec_to_quat_vs_reference_and_scipy(rng):
    rv = ref.random_unit_vectors(rng, 300) * rng.uniform(0, PI - 1e-6, (300, 1))
    got = eigrot.rotvec_to_quat(rv)
    np.testing.assert_allclose(got, ref.apply(ref.rotvec_to_quat, rv, core=(1,)),
                               rtol=0, atol=TOL)
    np.testing.assert_allclose(got, sp_canonical(Rotation.from_rotvec(rv)), rtol=0, atol=TOL)


def test_matrix_to_rotvec_vs_reference_and_scipy(rotations):
    got = eigrot.matrix_to_rotvec(rotations)
    assert got.shape == (len(rotations), 3)
    assert np.all(np.linalg.norm(got, axis=1) <= PI + 4.5e-16)
    np.testing.assert_allclose(got, ref.apply(ref.matrix_to_rotvec, rotations, core=(2,)),
                               rtol=0, atol=ANGLE_TOL)
    np.testing.assert_allclose(got, Rotation.from_matrix(rotations).as_rotvec(),
                               rtol=0, atol=ANGLE_TOL)


def test_quat_to_rotvec_vs_reference_and_scipy(quats, rng):
    q = quats * np.exp(rng.uniform(-3, 3, (len(quats), 1)))
    got = eigrot.quat_to_rotvec(q)
    np.testing.assert_allclose(got, ref.apply(ref.quat_to_rotvec, q, core=(1,)),
                               rtol=0, atol=ANGLE_TOL)
    np.testing.assert_allclose(got, Rotation.from_quat(ref.wxyz_to_xyzw(q)).as_rotvec(),
                               rtol=0, atol=ANGLE_TOL)


def test_rotvec_float32(rotations):
    m = rotations.astype(np.float32)
    rv = eigrot.matrix_to_rotvec(m)
    assert rv.dtype == np.float32
    np.testing.assert_allclose(eigrot.rotvec_to_matrix(rv), m, rtol=0, atol=1e-6)
    q = eigrot.matrix_to_quat(m)
    # two float32 conversions, each within 2e-6 for vectors of size up to pi
    np.testing.assert_allclose(eigrot.quat_to_rotvec(q), rv, rtol=0, atol=4e-6)


def test_rotvec_zero():
    np.testing.assert_array_equal(eigrot.rotvec_to_matrix([0.0, 0, 0]), np.eye(3))
    np.testing.assert_array_equal(eigrot.rotvec_to_quat([0.0, 0, 0]), [1, 0, 0, 0])
    np.testing.assert_array_equal(eigrot.matrix_to_rotvec(np.eye(3)), [0, 0, 0])
    np.testing.assert_array_equal(eigrot.quat_to_rotvec([1.0, 0, 0, 0]), [0, 0, 0])


@pytest.mark.parametrize("t", [1e-20, 1e-100, 1e-160, 1e-200, 1e-300])
def test_tiny_rotations_keep_relative_accuracy(t):
    """Beyond the design's 1e-12 range, but cheap to get right: a rotation by
    1e-200 is not the identity, and a norm computed as sqrt(x^2 + y^2 + z^2)
    underflows below ~1.5e-154 (hypot or scaling does not). No 0/0 either."""
    m = eigrot.rotvec_to_matrix([t, 0, 0])
    assert np.all(np.isfinite(m))
    np.testing.assert_array_equal(np.diag(m), [1, 1, 1])
    assert m[2, 1] == pytest.approx(t, rel=1e-15)
    q = eigrot.rotvec_to_quat([0, 2 * t, 0])
    assert q[0] == 1 and q[2] == pytest.approx(t, rel=1e-15)
    np.testing.assert_allclose(eigrot.quat_to_rotvec(q), [0, 2 * t, 0], rtol=1e-15, atol=0)
    axis, angle = eigrot.quat_to_axis_angle(q)
    assert angle == pytest.approx(2 * t, rel=1e-15)
    np.testing.assert_array_equal(axis, [0, 1, 0])
    np.testing.assert_allclose(eigrot.matrix_to_rotvec(m), [t, 0, 0], rtol=1e-15, atol=0)


def test_tiny_rotations_no_division_by_zero():
    # whatever the small-angle branch, 0/0 must not leak out as NaN
    for t in (1e-20, 1e-160, 1e-200, 5e-324):
        rv = np.array([0.0, 0.0, t])
        m = eigrot.rotvec_to_matrix(rv)
        q = eigrot.rotvec_to_quat(rv)
        for x in (m, q, eigrot.matrix_to_rotvec(m), eigrot.quat_to_rotvec(q),
                  *eigrot.quat_to_axis_angle(q), *eigrot.matrix_to_axis_angle(m),
                  eigrot.matrix_to_quat(m)):
            assert np.all(np.isfinite(x)), t
        np.testing.assert_allclose(m, np.eye(3), rtol=0, atol=1e-15)
        np.testing.assert_allclose(eigrot.matrix_to_rotvec(m), rv, rtol=0, atol=1e-15)


def test_rotvec_half_turn_beyond_pi_is_shortened():
    # 3 pi / 2 about z is the same rotation as pi / 2 about -z (canonical |r| <= pi)
    rv = eigrot.matrix_to_rotvec(eigrot.rotvec_to_matrix([0, 0, 1.5 * PI]))
    np.testing.assert_allclose(rv, [0, 0, -PI / 2], rtol=0, atol=ANGLE_TOL)


@pytest.mark.parametrize("q", [[np.inf, 0, 0, 0], [-np.inf, 0, 0, 0], [1, np.inf, 0, 0],
                               [0, 0, -np.inf, 0], [np.inf, np.inf, 0, 1]])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_infinite_quaternion_components_give_nan(q, dtype):
    """Issue #14: quat_to_axis_angle([inf, 0, 0, 0]) was the identity and
    [1, inf, 0, 0] gave angle pi; quat_to_rotvec([inf, 0, 0, 0]) zeros. Like
    every other conversion (and NaN), infinite input now gives a non-finite result,
    one rotation or a batch."""
    qa = np.array(q, dtype)
    axis, angle = eigrot.quat_to_axis_angle(qa)
    assert np.isnan(angle) and np.all(np.isnan(axis))
    assert np.all(np.isnan(eigrot.quat_to_rotvec(qa)))
    batch = np.tile(qa, (40, 1))
    batch[::3] = [0.5, 0.5, 0.5, 0.5]
    axis, angle = eigrot.quat_to_axis_angle(batch)
    assert np.all(np.isnan(angle[1::3])) and np.all(np.isfinite(angle[::3]))
    rv = eigrot.quat_to_rotvec(batch)
    assert np.all(np.isnan(rv[1::3])) and np.all(np.isfinite(rv[::3]))
