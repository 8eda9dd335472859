"""Omega-phi-kappa: Wolf's object-to-image matrix M = M_z(kappa) M_y(phi) M_x(omega).

Checked against the definition (reference.opk_to_matrix, a product of passive
elementary matrices), against Wolf's closed-form entries, against
euler_to_matrix(opk, "XYZ", passive=True), and by round trips. Tolerances as
in test_euler.py: 1e-15 (matrices, round trips), 1e-14 at and near phi = +-90
degrees, 1e-13 rad for recovered angles; float32 2e-6 / 1e-5.
"""

from __future__ import annotations

import math
import warnings

import eigrot
import numpy as np
import pytest
import reference as ref
import reference_euler as refe

F64_TOL = 1e-15
GIMBAL_TOL = 1e-14
ANGLE_TOL = 1e-13


def max_abs(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def random_opk(seed, n, margin=0.05):
    """omega, kappa in (-pi, pi), phi in (-pi/2, pi/2), away from the ends."""
    rng = np.random.default_rng(seed)
    return np.column_stack(
        [
            rng.uniform(-math.pi + margin, math.pi - margin, n),
            rng.uniform(-math.pi / 2 + margin, math.pi / 2 - margin, n),
            rng.uniform(-math.pi + margin, math.pi - margin, n),
        ]
    )


def wolf_entries(omega, phi, kappa):
    """The five entries Wolf writes out (1-based names, 0-based indices)."""
    return {
        (2, 0): math.sin(phi),  # m31
        (2, 1): -math.sin(omega) * math.cos(phi),  # m32
        (2, 2): math.cos(omega) * math.cos(phi),  # m33
        (0, 0): math.cos(phi) * math.cos(kappa),  # m11
        (1, 0): -math.cos(phi) * math.sin(kappa),  # m21
    }


def test_opk_to_matrix_matches_definition_and_wolf():
    x = np.random.default_rng(1).uniform(-4.0, 4.0, (40, 3))
    M = eigrot.opk_to_matrix(x)
    want = np.array([ref.opk_to_matrix(a) for a in x])
    assert max_abs(M, want) <= F64_TOL
    for a, m in zip(x, M):
        for (r, c), v in wolf_entries(*a).items():
            assert abs(m[r, c] - v) <= F64_TOL


def test_opk_is_passive_xyz():
    x = random_opk(2, 200)
    np.testing.assert_array_equal(
        eigrot.opk_to_matrix(x), eigrot.euler_to_matrix(x, "XYZ", passive=True)
    )
    M = eigrot.opk_to_matrix(x)
    np.testing.assert_array_equal(
        eigrot.matrix_to_opk(M), eigrot.matrix_to_euler(M, "XYZ", passive=True)
    )


def test_opk_hard_coded():
    # kappa alone: M_z(kappa) rotates the axes, so it is R_z(-kappa).
    np.testing.assert_allclose(
        eigrot.opk_to_matrix([0.0, 0.0, 90.0], degrees=True),
        [[0, 1, 0], [-1, 0, 0], [0, 0, 1]],
        atol=1e-16,
    )
    # phi = 30 deg: m31 = sin(phi) = 1/2, m33 = cos(phi).
    M = eigrot.opk_to_matrix([0.0, 30.0, 0.0], degrees=True)
    # (30 degrees is not exact in radians: a few ulps.)
    assert abs(M[2, 0] - 0.5) <= 3e-16
    assert abs(M[2, 2] - math.sqrt(3) / 2) <= 3e-16


def test_matrix_to_opk_round_trip_and_recovery():
    x = random_opk(3, 1000)
    M = eigrot.opk_to_matrix(x)
    got = eigrot.matrix_to_opk(M)
    assert max_abs(got, x) <= ANGLE_TOL
    assert max_abs(eigrot.opk_to_matrix(got), M) <= F64_TOL
    # Random rotations (not built from angles).
    R = np.array(
        [ref.quat_to_matrix(q) for q in ref.random_quaternions(np.random.default_rng(4), 300)]
    )
    assert max_abs(eigrot.opk_to_matrix(eigrot.matrix_to_opk(R)), R) <= F64_TOL


def test_matrix_to_opk_equals_wolf_atan2_formulas_away_from_lock():
    x = random_opk(5, 500, margin=0.1)
    M = eigrot.opk_to_matrix(x)
    got = eigrot.matrix_to_opk(M)
    phi = np.arctan2(M[:, 2, 0], np.hypot(M[:, 0, 0], M[:, 1, 0]))
    omega = np.arctan2(-M[:, 2, 1], M[:, 2, 2])
    kappa = np.arctan2(-M[:, 1, 0], M[:, 0, 0])
    # numpy's SIMD atan2/hypot may differ from libm's by an ulp.
    assert max_abs(got[:, 1], phi) <= 1e-15
    assert max_abs(got[:, 2], kappa) <= 1e-15
    assert max_abs(got[:, 0], omega) <= 1e-14


@pytest.mark.parametrize("omega", [100.0, 135.0, 179.0, 180.0, -100.0, -135.0, -179.0])
@pytest.mark.parametrize("kappa", [95.0, 150.0, 180.0, -95.0, -150.0, -179.5])
def test_omega_kappa_beyond_90_degrees_keep_their_quadrant(omega, kappa):
    for phi in (-60.0, 5.0, 80.0):
        x = np.array([omega, phi, kappa])
        got = eigrot.matrix_to_opk(eigrot.opk_to_matrix(x, degrees=True), degrees=True)
        want = x.copy()
        want[want == -180.0] = 180.0
        assert max_abs(got, want) <= 1e-11
        assert np.sign(got[0]) == np.sign(want[0]) and np.sign(got[2]) == np.sign(want[2])


@pytest.mark.parametrize("offset", [0.0, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_phi_near_90_degrees(offset, sign):
    rng = np.random.default_rng(6)
    x = np.column_stack(
        [
            rng.uniform(-math.pi, math.pi, 200),
            np.full(200, sign * (math.pi / 2 - offset)),
            rng.uniform(-math.pi, math.pi, 200),
        ]
    )
    M = eigrot.opk_to_matrix(x)
    got = eigrot.matrix_to_opk(M, gimbal="ignore")
    assert np.all(np.isfinite(got))
    assert np.all(np.abs(got[:, 1]) <= math.pi / 2)
    assert np.all((got[:, [0, 2]] > -math.pi) & (got[:, [0, 2]] <= math.pi))
    assert max_abs(eigrot.opk_to_matrix(got), M) <= GIMBAL_TOL
    assert max_abs(got[:, 1], x[:, 1]) <= 1e-15
    if offset == 0.0:
        np.testing.assert_array_equal(got[:, 2], 0.0)  # kappa = 0, omega carries the rest
    elif offset >= 1e-9:
        assert np.all(got[:, 2] != 0)  # not zeroed inside the band (unlike scipy)
    # The same through quaternions.
    q = eigrot.opk_to_quat(x)
    gq = eigrot.quat_to_opk(q, gimbal="ignore")
    Mq = np.array([ref.quat_to_matrix(v) for v in q[:20]])
    assert max_abs(eigrot.opk_to_matrix(gq[:20]), Mq) <= GIMBAL_TOL


def test_phi_90_hard_coded():
    # phi = +90: M_z(k) M_y(90) M_x(w) depends on omega + kappa only.
    M = eigrot.opk_to_matrix([30.0, 90.0, 15.0], degrees=True)
    np.testing.assert_allclose(
        eigrot.matrix_to_opk(M, degrees=True, gimbal="ignore"), [45.0, 90.0, 0.0], atol=1e-12
    )
    # phi = -90: on omega - kappa.
    M = eigrot.opk_to_matrix([30.0, -90.0, 15.0], degrees=True)
    np.testing.assert_allclose(
        eigrot.matrix_to_opk(M, degrees=True, gimbal="ignore"), [15.0, -90.0, 0.0], atol=1e-12
    )


def test_opk_gimbal_warn_raise_ignore_and_mask():
    x = np.array([[0.1, 0.2, 0.3], [0.1, math.pi / 2, 0.3], [0.1, -math.pi / 2 + 5e-7, 0.3]])
    M = eigrot.opk_to_matrix(x)
    with pytest.warns(eigrot.GimbalLockWarning, match="2 of 3 rotations") as rec:
        eigrot.matrix_to_opk(M)
    assert len(rec) == 1 and rec[0].filename == __file__
    with pytest.raises(eigrot.GimbalLockError, match=r"2 of 3.*first at index \(1,\)"):
        eigrot.matrix_to_opk(M, gimbal="raise")
    with pytest.raises(eigrot.GimbalLockError, match=r"1 of 1"):
        eigrot.quat_to_opk(eigrot.opk_to_quat(x[1]), gimbal="raise")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        eigrot.matrix_to_opk(M, gimbal="ignore")
        eigrot.quat_to_opk(eigrot.opk_to_quat(x), gimbal="ignore")
        eigrot.matrix_to_opk(M[0])  # nothing in the band
    np.testing.assert_array_equal(
        eigrot.is_gimbal_lock(M, "XYZ", passive=True), [False, True, True]
    )
    with pytest.raises(ValueError, match="'warn', 'raise' or 'ignore'"):
        eigrot.matrix_to_opk(M, gimbal="loud")
    with pytest.raises(ValueError, match="'warn', 'raise' or 'ignore'"):
        eigrot.quat_to_opk([1, 0, 0, 0], gimbal=None)


def test_opk_to_quat_matches_reference():
    x = np.random.default_rng(7).uniform(-4, 4, (30, 3))
    q = eigrot.opk_to_quat(x)
    want = np.array([refe.opk_to_quat(a) for a in x])
    assert ref.quat_equal_up_to_sign(q, want, F64_TOL)
    assert np.all(q[:, 0] >= 0)
    Mq = np.array([ref.quat_to_matrix(v) for v in q])
    assert max_abs(Mq, eigrot.opk_to_matrix(x)) <= F64_TOL
    np.testing.assert_array_equal(q, eigrot.euler_to_quat(x, "XYZ", passive=True))


def test_quat_to_opk_round_trip():
    x = random_opk(8, 300)
    q = eigrot.opk_to_quat(x)
    assert max_abs(eigrot.quat_to_opk(q), x) <= ANGLE_TOL
    np.testing.assert_array_equal(eigrot.quat_to_opk(-q), eigrot.quat_to_opk(q))
    with pytest.raises(ValueError, match="zero-norm quaternion"):
        eigrot.quat_to_opk([[0, 0, 0, 0]])


def test_opk_checks_and_shapes():
    with pytest.raises(ValueError, match="not a rotation matrix"):
        eigrot.matrix_to_opk(np.diag([1.0, -1.0, 1.0]))
    assert np.all(
        np.isfinite(eigrot.matrix_to_opk(np.diag([1.0, -1.0, 1.0]), check=False, gimbal="ignore"))
    )
    with pytest.raises(ValueError, match=r"opk_to_matrix: argument 'opk' must have shape"):
        eigrot.opk_to_matrix(np.zeros(4))
    with pytest.raises(ValueError, match=r"matrix_to_opk: argument 'M' must have shape"):
        eigrot.matrix_to_opk(np.zeros((2, 3)))
    for shape in [(), (0,), (3,), (2, 2)]:
        x = np.zeros(shape + (3,))
        M = eigrot.opk_to_matrix(x)
        assert M.shape == shape + (3, 3)
        assert eigrot.matrix_to_opk(M).shape == shape + (3,)
        assert eigrot.opk_to_quat(x).shape == shape + (4,)
        assert eigrot.quat_to_opk(eigrot.opk_to_quat(x)).shape == shape + (3,)
    x = random_opk(9, 4)
    out = np.empty((4, 3, 3))
    assert eigrot.opk_to_matrix(x, out=out) is out
    o2 = np.empty((4, 3))
    assert eigrot.matrix_to_opk(out, out=o2) is o2
    np.testing.assert_allclose(o2, x, atol=ANGLE_TOL)
    o4 = np.empty((4, 4))
    assert eigrot.opk_to_quat(x, out=o4) is o4
    assert eigrot.quat_to_opk(o4, out=o2) is o2
    np.testing.assert_allclose(o2, x, atol=ANGLE_TOL)


def test_opk_degrees_and_float32():
    x = np.array([[12.5, -33.0, 170.0], [-120.0, 45.0, -95.0]])
    M = eigrot.opk_to_matrix(x, degrees=True)
    np.testing.assert_array_equal(M, eigrot.opk_to_matrix(np.deg2rad(x)))
    np.testing.assert_allclose(eigrot.matrix_to_opk(M, degrees=True), x, atol=1e-11)
    np.testing.assert_allclose(
        eigrot.quat_to_opk(eigrot.opk_to_quat(x, degrees=True), degrees=True), x, atol=1e-11
    )
    x32 = random_opk(10, 200).astype(np.float32)
    M32 = eigrot.opk_to_matrix(x32)
    assert M32.dtype == np.float32
    assert max_abs(M32, eigrot.opk_to_matrix(x32.astype(np.float64))) <= 2e-6
    g32 = eigrot.matrix_to_opk(M32)
    assert g32.dtype == np.float32 and max_abs(g32, x32) <= 1e-5
    q32 = eigrot.opk_to_quat(x32)
    assert q32.dtype == np.float32
    assert eigrot.quat_to_opk(q32).dtype == np.float32
    assert max_abs(eigrot.quat_to_opk(q32), x32) <= 1e-5
    # float32 at phi = 90 deg: finite, reproduces the matrix.
    lock = np.array([[0.4, math.pi / 2, -1.2]], dtype=np.float32)
    Ml = eigrot.opk_to_matrix(lock)
    gl = eigrot.matrix_to_opk(Ml, gimbal="ignore")
    assert gl.dtype == np.float32 and np.all(np.isfinite(gl))
    assert max_abs(eigrot.opk_to_matrix(gl), Ml) <= 2e-6
