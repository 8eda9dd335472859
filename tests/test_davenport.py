"""Davenport angles and unwrap_euler.

Davenport: against the reference product of axis rotations
(tests/reference_davenport.py), against scipy 1.17 (from_davenport /
as_davenport, both orders, random valid axes), Euler angles as the special
case of coordinate axes, round trips through the matrix (at gimbal lock
too), errors. unwrap_euler: series mixing both branches and 2 pi shifts are
restored to the continuous series; every output sample is the same rotation
as its input (checked by matrices). Tolerances float64 1e-13 (angles away
from gimbal lock, matrices), float32 2e-5.
"""

from __future__ import annotations

import warnings

import eigrot
import numpy as np
import pytest
import reference_davenport as refd
from scipy.spatial.transform import Rotation

TOL = 1e-13
SEQS = ["xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"]
SEQS = SEQS + [s.upper() for s in SEQS]
E = {"x": [1.0, 0, 0], "y": [0, 1.0, 0], "z": [0, 0, 1.0]}


def wrap(d):
    return np.angle(np.exp(1j * np.asarray(d, float)))


@pytest.mark.parametrize("order", ["e", "i", "extrinsic", "intrinsic"])
def test_davenport_to_matrix_and_quat_match_reference_and_scipy(order):
    rng = np.random.default_rng(sum(map(ord, order)))
    for _ in range(20):
        axes = refd.random_axes(rng)
        ang = rng.uniform(-4, 4, 3)
        M = eigrot.davenport_to_matrix(axes, ang, order)
        np.testing.assert_allclose(M, refd.davenport_matrix(axes, ang, order[0] == "i"), atol=TOL)
        np.testing.assert_allclose(M, Rotation.from_davenport(axes, order, ang).as_matrix(),
                                   atol=TOL)
        q = eigrot.davenport_to_quat(axes, ang, order)
        assert q[0] >= 0
        np.testing.assert_allclose(eigrot.quat_to_matrix(q), M, atol=TOL)


@pytest.mark.parametrize("order", ["e", "i"])
def test_davenport_angles_match_scipy(order):
    rng = np.random.default_rng([7, order == "i"])
    for _ in range(30):
        axes = refd.random_axes(rng)
        if rng.uniform() < 0.3:
            axes[2] = -axes[2]  # lambda < 0: scipy's other sign choice
        q = eigrot.random_quat(50, rng=rng)
        ang = eigrot.quat_to_davenport(q, axes, order, gimbal="ignore")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            exp = Rotation.from_quat(q, scalar_first=True).as_davenport(axes, order)
        np.testing.assert_allclose(wrap(ang - exp), 0, atol=1e-9)
        M = eigrot.quat_to_matrix(q)
        np.testing.assert_allclose(eigrot.matrix_to_davenport(M, axes, order, gimbal="ignore"),
                                   ang, atol=1e-12)
        # the angles reproduce the rotation
        np.testing.assert_allclose(eigrot.davenport_to_matrix(axes, ang, order), M, atol=TOL)


@pytest.mark.parametrize("seq", SEQS)
def test_coordinate_axes_are_euler_angles(seq):
    axes = np.array([E[c.lower()] for c in seq])
    order = "i" if seq.isupper() else "e"
    rng = np.random.default_rng(sum(map(ord, seq)))
    a = rng.uniform(-3, 3, (40, 3))
    np.testing.assert_allclose(eigrot.davenport_to_matrix(axes, a, order),
                               eigrot.euler_to_matrix(a, seq), atol=TOL)
    M = eigrot.euler_to_matrix(a, seq)
    np.testing.assert_allclose(eigrot.matrix_to_davenport(M, axes, order, gimbal="ignore"),
                               eigrot.matrix_to_euler(M, seq, gimbal="ignore"), atol=1e-12)


@pytest.mark.parametrize("order", ["e", "i"])
def test_gimbal_lock_reproduces_and_reports(order):
    rng = np.random.default_rng(3)
    axes = refd.random_axes(rng)
    n1, n2, n3 = (x / np.linalg.norm(x) for x in axes)
    if order == "i":
        n1, n3 = n3, n1
    lam = np.arctan2(n3 @ np.cross(n1, n2), n3 @ n1)
    lam = abs(lam)
    for mid in (-lam, np.pi - lam):  # the two ends of the middle angle's range
        sign = -1 if np.arctan2(n3 @ np.cross(n1, n2), n3 @ n1) < 0 else 1
        ang = np.array([0.7, sign * mid, -0.4])
        M = eigrot.davenport_to_matrix(axes, ang, order)
        with pytest.warns(eigrot.GimbalLockWarning, match="Davenport"):
            got = eigrot.matrix_to_davenport(M, axes, order)
        np.testing.assert_allclose(eigrot.davenport_to_matrix(axes, got, order), M, atol=1e-14)
        assert got[2] == 0
        with pytest.raises(eigrot.GimbalLockError):
            eigrot.quat_to_davenport(eigrot.matrix_to_quat(M), axes, order, gimbal="raise")
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            eigrot.matrix_to_davenport(M, axes, order, gimbal="ignore")


def test_davenport_batches_broadcast_dtypes_degrees():
    rng = np.random.default_rng(4)
    axes = np.stack([refd.random_axes(rng) for _ in range(3)])[:, None]  # (3, 1, 3, 3)
    ang = rng.uniform(-3, 3, (1, 5, 3))
    M = eigrot.davenport_to_matrix(axes, ang)
    assert M.shape == (3, 5, 3, 3)
    for i in range(3):
        for j in range(5):
            np.testing.assert_allclose(M[i, j], refd.davenport_matrix(axes[i, 0], ang[0, j],
                                                                      False), atol=TOL)
    M32 = eigrot.davenport_to_matrix(axes.astype(np.float32), ang.astype(np.float32))
    assert M32.dtype == np.float32
    np.testing.assert_allclose(M32, M, atol=2e-5)
    a32 = eigrot.matrix_to_davenport(M32, axes.astype(np.float32), gimbal="ignore")
    assert a32.dtype == np.float32
    np.testing.assert_allclose(eigrot.davenport_to_matrix(axes, a32.astype(float)), M, atol=1e-5)
    np.testing.assert_allclose(eigrot.davenport_to_matrix(axes, np.rad2deg(ang), degrees=True), M,
                               atol=TOL)
    np.testing.assert_allclose(
        eigrot.matrix_to_davenport(M, axes, degrees=True, gimbal="ignore"),
        np.rad2deg(eigrot.matrix_to_davenport(M, axes, gimbal="ignore")), atol=1e-11)
    out = np.empty((3, 5, 4))
    assert eigrot.davenport_to_quat(axes, ang, out=out) is out


def test_davenport_errors():
    good = np.eye(3)
    with pytest.raises(ValueError, match=r"^davenport_to_quat: argument 'axes' must hold three "
                                         r"non-zero axes .* \(1 of 1, first at index \(\)\)"):
        eigrot.davenport_to_quat([[1, 0, 0], [1, 1, 0], [0, 0, 1]], [0.1, 0.2, 0.3])
    bad = np.stack([good, good, [[1, 0, 0], [0, 0, 0], [0, 0, 1]]])
    with pytest.raises(ValueError, match=r"^davenport_to_matrix: argument 'axes'.*\(1 of 3, "
                                         r"first at index \(2,\)\)"):
        eigrot.davenport_to_matrix(bad, np.zeros(3))
    with pytest.raises(ValueError, match=r"^matrix_to_davenport: argument 'axes'"):
        eigrot.matrix_to_davenport(np.eye(3), [[1, 0, 0], [0, 1, 0.1], [0, 0, 1]])
    with pytest.raises(ValueError, match=r"^davenport_to_quat: argument 'order' must be 'e'"):
        eigrot.davenport_to_quat(good, np.zeros(3), "x")
    with pytest.raises(ValueError, match=r"^matrix_to_davenport: argument 'M' is not a rotation"):
        eigrot.matrix_to_davenport(2 * np.eye(3), good)
    eigrot.matrix_to_davenport(2 * np.eye(3), good, check=False, gimbal="ignore")
    with pytest.raises(ValueError, match=r"^quat_to_davenport: zero-norm quaternion"):
        eigrot.quat_to_davenport(np.zeros(4), good)
    with pytest.raises(ValueError, match=r"^davenport_to_matrix: argument 'axes' must have shape "
                                         r"\(\.\.\., 3, 3\)"):
        eigrot.davenport_to_matrix(np.eye(2), np.zeros(3))
    with pytest.raises(ValueError, match=r"^quat_to_davenport: argument 'gimbal'"):
        eigrot.quat_to_davenport([1.0, 0, 0, 0], good, gimbal="loud")
    nan = eigrot.matrix_to_davenport(np.full((3, 3), np.nan), good)
    assert np.all(np.isnan(nan))


# ---------------------------------------------------------------------------
# unwrap_euler


def _alternate(a, proper):
    b = np.array(a, float)
    b[..., 0] += np.pi
    b[..., 1] = -b[..., 1] if proper else np.pi - b[..., 1]
    b[..., 2] += np.pi
    return b


@pytest.mark.parametrize("seq", ["zyx", "XYZ", "zxz", "YXY"])
def test_unwrap_restores_a_continuous_series(seq):
    proper = seq[0].lower() == seq[2].lower()
    rng = np.random.default_rng(sum(map(ord, seq)))
    t = np.linspace(0, 4, 400)
    mid = 0.4 * np.sin(t) + (1.3 if proper else 0.0)  # away from gimbal lock
    true = np.stack([0.5 + 3 * t, mid, -1 - 4 * t], -1)  # outer angles go round several turns
    # scrambled: random branch, random whole turns, first sample kept
    flip = rng.uniform(size=len(t)) < 0.5
    flip[0] = False
    scr = np.where(flip[:, None], _alternate(true, proper), true)
    scr = scr + 2 * np.pi * rng.integers(-3, 4, size=scr.shape) * (np.arange(len(t)) > 0)[:, None]
    got = eigrot.unwrap_euler(scr, seq)
    np.testing.assert_allclose(got, true, atol=1e-12)
    # every sample is the same rotation as its input
    np.testing.assert_allclose(eigrot.euler_to_matrix(got, seq), eigrot.euler_to_matrix(scr, seq),
                               atol=1e-12)
    # canonical extraction (jumps of 2 pi) unwraps to the same continuous series
    canon = eigrot.matrix_to_euler(eigrot.euler_to_matrix(true, seq), seq, gimbal="ignore")
    canon[0] = true[0]
    assert np.max(np.abs(np.diff(canon, axis=0))) > 3  # it did jump
    np.testing.assert_allclose(eigrot.unwrap_euler(canon, seq), true, atol=1e-10)


def test_unwrap_axis_batches_dtype_and_edge_cases():
    rng = np.random.default_rng(9)
    a = rng.uniform(-np.pi, np.pi, (30, 4, 3)) * 0.3
    a[:, :, 0] += np.linspace(0, 20, 30)[:, None]
    canon = (a + np.pi) % (2 * np.pi) - np.pi
    got0 = eigrot.unwrap_euler(canon, "xyz")  # axis=0: time first
    got1 = eigrot.unwrap_euler(np.swapaxes(canon, 0, 1), "xyz", axis=1)
    np.testing.assert_allclose(np.swapaxes(got1, 0, 1), got0, atol=0)
    np.testing.assert_allclose(eigrot.unwrap_euler(np.swapaxes(canon, 0, 1), "xyz", axis=-1),
                               np.swapaxes(got0, 0, 1), atol=0)
    np.testing.assert_allclose(got0[:, :, 0] - got0[0, :, 0], a[:, :, 0] - a[0, :, 0], atol=1e-12)
    g32 = eigrot.unwrap_euler(canon.astype(np.float32), "xyz")
    assert g32.dtype == np.float32
    np.testing.assert_allclose(g32, got0, atol=1e-4)
    np.testing.assert_allclose(eigrot.unwrap_euler(np.rad2deg(canon), "xyz", degrees=True),
                               np.rad2deg(got0), atol=1e-9)
    one = np.array([0.1, 0.2, 0.3])
    np.testing.assert_array_equal(eigrot.unwrap_euler(one, "xyz"), one)
    assert eigrot.unwrap_euler(np.zeros((0, 3)), "xyz").shape == (0, 3)
    s = canon[:, 0].copy()
    s[5] = np.nan
    u = eigrot.unwrap_euler(s, "xyz")
    assert np.all(np.isnan(u[5])) and np.all(np.isfinite(np.delete(u, 5, axis=0)))
    # the series continues from the last finite sample: as if the NaN were not there
    np.testing.assert_array_equal(np.delete(u, 5, axis=0),
                                  eigrot.unwrap_euler(np.delete(s, 5, axis=0), "xyz"))
    before = canon.copy()
    eigrot.unwrap_euler(canon, "xyz")
    np.testing.assert_array_equal(canon, before)


def test_unwrap_errors():
    with pytest.raises(ValueError, match=r"^unwrap_euler: argument 'seq'"):
        eigrot.unwrap_euler(np.zeros((2, 3)), "xxz")
    with pytest.raises(ValueError, match=r"^unwrap_euler: argument 'angles' must have shape"):
        eigrot.unwrap_euler(np.zeros((2, 4)), "xyz")
    with pytest.raises(np.exceptions.AxisError, match=r"^unwrap_euler: axis 2"):
        eigrot.unwrap_euler(np.zeros((2, 2, 3)), "xyz", axis=2)
    with pytest.raises(TypeError, match=r"^unwrap_euler: argument 'angles' must be an array"):
        eigrot.unwrap_euler(np.zeros((2, 3), complex), "xyz")


# ---------------------------------------------------------------------------
# 1- and 2-axis sequences in euler_to_matrix / euler_to_quat (scipy's from_euler)


@pytest.mark.parametrize("seq", ["x", "y", "z", "X", "Y", "Z", "xy", "yx", "zx", "XZ", "YZ", "ZY",
                                 "xz", "ZX"])
def test_short_sequences_match_scipy(seq):
    rng = np.random.default_rng(sum(map(ord, seq)))
    k = len(seq)
    a = rng.uniform(-3, 3, (7, k))
    exp = Rotation.from_euler(seq, a).as_matrix()
    np.testing.assert_allclose(eigrot.euler_to_matrix(a, seq), exp, atol=TOL)
    q = eigrot.euler_to_quat(a, seq)
    np.testing.assert_allclose(eigrot.quat_to_matrix(q), exp, atol=TOL)
    np.testing.assert_allclose(eigrot.euler_to_matrix(a, seq, passive=True),
                               np.swapaxes(exp, -1, -2), atol=TOL)
    np.testing.assert_allclose(eigrot.euler_to_matrix(np.rad2deg(a), seq, degrees=True), exp,
                               atol=TOL)
    assert eigrot.euler_to_matrix(a.astype(np.float32), seq).dtype == np.float32
    # the reference: the product of the elementary rotations
    for i in range(7):
        R = [refd.axis_rotation(E[c.lower()], t) for c, t in zip(seq, a[i])]
        M = R[0] if k == 1 else (R[0] @ R[1] if seq.isupper() else R[1] @ R[0])
        np.testing.assert_allclose(eigrot.euler_to_matrix(a[i], seq), M, atol=TOL)
    if k == 1:
        np.testing.assert_allclose(eigrot.euler_to_matrix(0.5, seq),
                                   Rotation.from_euler(seq, 0.5).as_matrix(), atol=TOL)
        assert eigrot.euler_to_quat(0.5, seq).shape == (4,)


def test_short_sequence_errors():
    with pytest.raises(ValueError, match=r"^euler_to_matrix: argument 'angles' must have shape "
                                         r"\(\.\.\., 2\) for the 2-axis sequence 'XY'"):
        eigrot.euler_to_matrix([0.1, 0.2, 0.3], "XY")
    with pytest.raises(ValueError, match=r"^euler_to_quat: argument 'angles' must have shape "
                                         r"\(\.\.\., 1\)"):
        eigrot.euler_to_quat([0.1, 0.2], "z")
    for bad in ("xx", "xY", "w", "ab"):
        with pytest.raises(ValueError, match=r"^euler_to_matrix: argument 'seq'"):
            eigrot.euler_to_matrix([0.1, 0.2], bad)
    # conversions to angles keep three axes (as scipy's as_euler)
    with pytest.raises(ValueError, match=r"^matrix_to_euler: argument 'seq'"):
        eigrot.matrix_to_euler(np.eye(3), "xy")


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_davenport_one_set_of_axes_as_kernel_ready_array(dtype):
    # (one (3, 3) float array of axes is checked in place: the same errors and results)
    bad = np.array([[1, 0, 0], [1, 1, 0], [0, 0, 1]], dtype)
    for f, args in ((eigrot.davenport_to_quat, (bad, np.zeros(3, dtype))),
                    (eigrot.davenport_to_matrix, (bad, np.zeros(3, dtype))),
                    (eigrot.quat_to_davenport, (np.array([1.0, 0, 0, 0], dtype), bad)),
                    (eigrot.matrix_to_davenport, (np.eye(3, dtype=dtype), bad))):
        with pytest.raises(ValueError, match=rf"^{f.__name__}: argument 'axes' must hold three "
                                             r"non-zero axes .* \(1 of 1, first at index \(\)\)"):
            f(*args)
    axes = np.eye(3, dtype=dtype)[[2, 1, 0]]
    ang = np.array([0.3, -0.4, 1.1], dtype)
    for order in ("e", "extrinsic", "i", "intrinsic"):
        q = eigrot.davenport_to_quat(axes, ang, order)
        assert q.dtype == dtype
        np.testing.assert_array_equal(q, eigrot.davenport_to_quat(axes.tolist(), ang, order))
        np.testing.assert_array_equal(eigrot.quat_to_davenport(q, axes, order),
                                      eigrot.quat_to_davenport(q, axes[None], order)[0])
