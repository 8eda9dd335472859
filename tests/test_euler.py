"""Euler angles in all 12 sequences x intrinsic/extrinsic x active/passive.

Checked against the reference (products of elementary matrices / quaternions,
tests/reference.py and tests/reference_euler.py), against scipy, and by round
trips that compare matrices. Tolerances (float64): 1e-15 max abs for matrices
built from angles and for round trips of random rotations; 1e-14 at and near
gimbal lock; 1e-13 rad for angles recovered away from lock (design.md, issue #3).
float32: 2e-6 for matrices and round trips (a few float32 ulps, eps = 1.2e-7,
of entries that are sums of three products), 1e-5 rad for recovered angles.
"""

from __future__ import annotations

import math
import warnings

import eigrot
import numpy as np
import pytest
import reference as ref
import reference_euler as refe
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

ALL = refe.ALL_SEQUENCES
TB = [s for s in ALL if not refe.is_proper(s)]
PROPER = [s for s in ALL if refe.is_proper(s)]
# ("xy" is no longer bad for euler_to_*: scipy's 2-axis sequences, issue #15; it still is
# for the conversions to angles, tested in test_davenport.py's short-sequence tests)
BAD_SEQUENCES = ["xxz", "xyzw", "XyZ", "", "abc", "xyy", "xYy", "x y", "XYz", "ZZY"]

F64_TOL = 1e-15
GIMBAL_TOL = 1e-14
ANGLE_TOL = 1e-13
F32_TOL = 2e-6


def seeded(seq: str, extra: int = 0) -> np.random.Generator:
    return np.random.default_rng([sum(map(ord, seq)), seq.isupper(), extra])


def max_abs(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def wrap(d):
    """Angle differences reduced to [-pi, pi]."""
    return np.angle(np.exp(1j * np.asarray(d, dtype=float)))


def random_matrices(seed: int, n: int) -> np.ndarray:
    return Rotation.random(n, random_state=seed).as_matrix()


# ---------------------------------------------------------------------------
# euler_to_matrix: the definition, scipy, passive


@pytest.mark.parametrize("passive", [False, True])
@pytest.mark.parametrize("seq", ALL)
def test_euler_to_matrix_matches_reference_product(seq, passive):
    rng = seeded(seq, 1)
    angles = rng.uniform(-4.0, 4.0, (12, 3))  # also beyond +-pi
    got = eigrot.euler_to_matrix(angles, seq, passive=passive)
    want = np.array([ref.euler_to_matrix(a, seq, passive) for a in angles])
    assert max_abs(got, want) <= F64_TOL


@pytest.mark.parametrize("seq", ALL)
def test_euler_to_matrix_matches_scipy(seq):
    angles = seeded(seq, 2).uniform(-math.pi, math.pi, (500, 3))
    got = eigrot.euler_to_matrix(angles, seq)
    want = Rotation.from_euler(seq, angles).as_matrix()
    assert max_abs(got, want) <= F64_TOL


@pytest.mark.parametrize("seq", ["xyz", "ZYX", "zxz", "YXY"])
def test_passive_is_transpose_and_product_of_passive_elementaries(seq):
    angles = seeded(seq, 3).uniform(-math.pi, math.pi, (20, 3))
    active = eigrot.euler_to_matrix(angles, seq)
    passive = eigrot.euler_to_matrix(angles, seq, passive=True)
    np.testing.assert_array_equal(passive, np.swapaxes(active, -1, -2))
    # Intrinsic R1 R2 R3 transposed is M3 M2 M1; extrinsic R3 R2 R1 -> M1 M2 M3.
    for a, m in zip(angles[:5], passive[:5]):
        e = [ref.elementary(ax, t, passive=True) for ax, t in zip(seq.lower(), a)]
        want = ref.matmul(e[2], e[1], e[0]) if seq.isupper() else ref.matmul(e[0], e[1], e[2])
        assert max_abs(m, want) <= F64_TOL


def test_euler_to_matrix_hard_coded():
    # R_z(90 deg) maps x to y; intrinsic "ZYX" with (90, 0, 0) is R_z(90).
    M = eigrot.euler_to_matrix([90.0, 0.0, 0.0], "ZYX", degrees=True)
    np.testing.assert_allclose(M, [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-16)
    # Extrinsic "xyz" with (0, 0, 90) is also R_z(90); passive gives M_z(90).
    np.testing.assert_allclose(
        eigrot.euler_to_matrix([0, 0, math.pi / 2], "xyz", passive=True),
        [[0, 1, 0], [-1, 0, 0], [0, 0, 1]],
        atol=1e-16,
    )


def test_intrinsic_is_extrinsic_reversed():
    a = np.array([0.3, -1.1, 2.5])
    np.testing.assert_array_equal(
        eigrot.euler_to_matrix(a, "XZY"), eigrot.euler_to_matrix(a[::-1], "yzx")
    )


# ---------------------------------------------------------------------------
# matrix_to_euler: round trips, canonical ranges, recovery


def assert_canonical(angles, seq):
    a = np.asarray(angles)
    assert np.all(np.isfinite(a))
    assert np.all(a[..., 0] > -math.pi) and np.all(a[..., 0] <= math.pi)
    assert np.all(a[..., 2] > -math.pi) and np.all(a[..., 2] <= math.pi)
    if refe.is_proper(seq):
        assert np.all(a[..., 1] >= 0) and np.all(a[..., 1] <= math.pi)
    else:
        assert np.all(np.abs(a[..., 1]) <= math.pi / 2)


@pytest.mark.parametrize("passive", [False, True])
@pytest.mark.parametrize("seq", ALL)
def test_round_trip_random_rotations(seq, passive):
    M = random_matrices(sum(map(ord, seq)) + passive, 400)
    a = eigrot.matrix_to_euler(M, seq, passive=passive)
    assert_canonical(a, seq)
    assert max_abs(eigrot.euler_to_matrix(a, seq, passive=passive), M) <= F64_TOL


@pytest.mark.parametrize("seq", ALL)
def test_angles_in_canonical_ranges_come_back(seq):
    a = refe.canonical_angles(seeded(seq, 4), 400, seq)
    got = eigrot.matrix_to_euler(eigrot.euler_to_matrix(a, seq), seq)
    assert max_abs(got, a) <= ANGLE_TOL
    got_p = eigrot.matrix_to_euler(eigrot.euler_to_matrix(a, seq, passive=True), seq, passive=True)
    assert max_abs(got_p, a) <= ANGLE_TOL


@pytest.mark.parametrize("seq", ALL)
def test_matrix_to_euler_agrees_with_scipy_away_from_lock(seq):
    a = refe.canonical_angles(seeded(seq, 5), 200, seq, margin=0.1)
    M = eigrot.euler_to_matrix(a, seq)
    got = eigrot.matrix_to_euler(M, seq)
    want = Rotation.from_matrix(M).as_euler(seq)
    assert np.max(np.abs(wrap(got - want))) <= 1e-10  # scipy's own accuracy is the limit


def test_outer_angle_pi_is_canonical():
    # A rotation by pi about z, as XYZ: (0, 0, pi), never -pi.
    M = np.diag([-1.0, -1.0, 1.0])
    for seq in ["XYZ", "xyz", "ZYX", "zyx"]:
        a = eigrot.matrix_to_euler(M, seq)
        assert_canonical(a, seq)
        assert max_abs(eigrot.euler_to_matrix(a, seq), M) <= F64_TOL
    a = eigrot.matrix_to_euler(np.diag([1.0, -1.0, -1.0]), "XYZ")
    np.testing.assert_array_equal(a, [math.pi, 0.0, 0.0])
    assert not np.signbit(a).any()  # no -0.0


@settings(max_examples=300, deadline=None)
@given(
    seq=st.sampled_from(ALL),
    passive=st.booleans(),
    angles=st.lists(st.floats(-10.0, 10.0), min_size=3, max_size=3),
)
def test_property_round_trip_matrix(seq, passive, angles):
    M = eigrot.euler_to_matrix(angles, seq, passive=passive)
    a = eigrot.matrix_to_euler(M, seq, passive=passive, gimbal="ignore")
    assert_canonical(a, seq)
    assert max_abs(eigrot.euler_to_matrix(a, seq, passive=passive), M) <= GIMBAL_TOL


# ---------------------------------------------------------------------------
# Gimbal lock


def near_lock_angles(seq, offset, n=100, extra=0):
    """Random outer angles; middle angle `offset` rad inside the canonical range
    from each singular value."""
    rng = seeded(seq, 10 + extra)
    out = []
    for s in refe.singular_values(seq):
        a = np.empty((n, 3))
        a[:, 0] = rng.uniform(-math.pi, math.pi, n)
        a[:, 2] = rng.uniform(-math.pi, math.pi, n)
        a[:, 1] = s - math.copysign(offset, s) if s != 0 else offset
        out.append(a)
    return np.concatenate(out)


@pytest.mark.parametrize("offset", [0.0, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3])
@pytest.mark.parametrize("passive", [False, True])
@pytest.mark.parametrize("seq", ALL)
def test_round_trip_near_gimbal_lock(seq, passive, offset):
    a = near_lock_angles(seq, offset)
    M = eigrot.euler_to_matrix(a, seq, passive=passive)
    got = eigrot.matrix_to_euler(M, seq, passive=passive, gimbal="ignore")
    assert_canonical(got, seq)
    assert max_abs(eigrot.euler_to_matrix(got, seq, passive=passive), M) <= GIMBAL_TOL
    # The middle angle itself is well conditioned everywhere.
    assert max_abs(got[:, 1], a[:, 1]) <= 1e-15
    # Quaternion input at the same rotations (matrix entries carry their own rounding).
    q = eigrot.euler_to_quat(a, seq, passive=passive)
    gq = eigrot.quat_to_euler(q, seq, passive=passive, gimbal="ignore")
    Mq = Rotation.from_quat(q[:, [1, 2, 3, 0]]).as_matrix()
    assert max_abs(eigrot.euler_to_matrix(gq, seq, passive=passive), Mq) <= GIMBAL_TOL


@pytest.mark.parametrize("seq", ALL)
def test_exact_lock_sets_third_angle_to_zero(seq):
    a = near_lock_angles(seq, 0.0, n=50)
    M = eigrot.euler_to_matrix(a, seq)
    got = eigrot.matrix_to_euler(M, seq, gimbal="ignore")
    np.testing.assert_array_equal(got[:, 2], 0.0)
    # The determined combination is carried by the first angle.
    assert max_abs(eigrot.euler_to_matrix(got, seq), M) <= GIMBAL_TOL
    # Also through a quaternion (entries with rounding noise of a few eps).
    gq = eigrot.quat_to_euler(eigrot.euler_to_quat(a, seq), seq, gimbal="ignore")
    np.testing.assert_array_equal(gq[:, 2], 0.0)


@pytest.mark.skipif(np.finfo(np.longdouble).eps >= np.finfo(np.float64).eps,
                    reason="needs a long double wider than float64")
@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "yzy"])
def test_zeroed_band_reproduces_matrix_to_4_eps(seq):
    # Matrices 3e-17..3e-15 rad from lock (built in long double, rounded once), where
    # the direct pair is at rounding level (<= 4 eps) and the third angle is set to
    # 0: the middle angle's factor is the projection of that pair, so the angles
    # reproduce M to within its length (<= 4 eps; the length itself gave up to 8 eps).
    g = np.random.default_rng(41)
    n = 4000
    d = 10 ** g.uniform(-16.5, -14.5, n)
    proper = seq[0].lower() == seq[2].lower()
    if proper:
        mid = np.where(g.random(n) < 0.5, d, np.pi - d)
    else:
        mid = np.where(g.random(n) < 0.5, np.pi / 2 - d, -np.pi / 2 + d)
    a = np.stack([g.uniform(-3, 3, n), mid, g.uniform(-3, 3, n)], -1)
    M = ref.euler_to_matrix_longdouble(a, seq).astype(np.float64)
    got = eigrot.matrix_to_euler(M, seq, gimbal="ignore")
    band = got[:, 2] == 0
    assert band.sum() > n // 4  # the band is reached
    err = np.abs(ref.euler_to_matrix_longdouble(got, seq) - M.astype(np.longdouble))
    err = err.max(axis=(1, 2))
    eps = np.finfo(np.float64).eps
    assert float(err[band].max()) <= 4.5 * eps
    assert float(err[~band].max()) <= 2 * eps


@pytest.mark.parametrize("seq", ["xyz", "ZYX", "zxz", "XZX"])
def test_near_lock_third_angle_not_zeroed(seq):
    # Unlike scipy (which zeroes it inside 1e-7 rad), the angles are kept.
    a = near_lock_angles(seq, 1e-9, n=20)
    a[:, 2] = 1.0
    got = eigrot.matrix_to_euler(eigrot.euler_to_matrix(a, seq), seq, gimbal="ignore")
    # Its condition number is ~1/1e-9, so ~eps/1e-9 = 2e-7 rad of error is expected.
    assert max_abs(got[:, 2], 1.0) <= 1e-5


def test_gimbal_lock_hard_coded():
    # Intrinsic ZYX (yaw, pitch, roll) at pitch +90: R_z(y) R_y(90) R_x(r) depends on y - r.
    got = eigrot.matrix_to_euler(
        eigrot.euler_to_matrix([50, 90, 20], "ZYX", degrees=True),
        "ZYX",
        degrees=True,
        gimbal="ignore",
    )
    np.testing.assert_allclose(got, [30, 90, 0], atol=1e-12)
    # At pitch -90 it depends on y + r.
    got = eigrot.matrix_to_euler(
        eigrot.euler_to_matrix([50, -90, 20], "ZYX", degrees=True),
        "ZYX",
        degrees=True,
        gimbal="ignore",
    )
    np.testing.assert_allclose(got, [70, -90, 0], atol=1e-12)
    # zxz at 0: R_z(a) R_x(0) R_z(c) = R_z(a + c).
    got = eigrot.matrix_to_euler(
        eigrot.euler_to_matrix([0.5, 0, 0.25], "zxz"), "zxz", gimbal="ignore"
    )
    np.testing.assert_allclose(got, [0.75, 0, 0], atol=1e-15)


def lock_batch(seq="xyz"):
    """5 matrices, those at indices 1 and 3 within the band."""
    mid = [0.3, math.pi / 2, 0.1, -math.pi / 2 + 1e-7, 1.0]
    return eigrot.euler_to_matrix([[0.2, m, 0.4] for m in mid], seq)


def test_gimbal_warn_once_with_count():
    M = lock_batch()
    with pytest.warns(eigrot.GimbalLockWarning, match=r"2 of 5 rotations") as rec:
        a = eigrot.matrix_to_euler(M, "xyz")
    assert len(rec) == 1
    assert rec[0].filename == __file__  # stacklevel points at the caller
    assert max_abs(eigrot.euler_to_matrix(a, "xyz"), M) <= GIMBAL_TOL


def test_gimbal_warn_quat_and_degrees():
    q = eigrot.euler_to_quat([[0, 90, 0], [0, 0, 0]], "XYZ", degrees=True)
    with pytest.warns(eigrot.GimbalLockWarning, match=r"1 of 2 rotations") as rec:
        a = eigrot.quat_to_euler(q, "XYZ", degrees=True)
    assert len(rec) == 1 and rec[0].filename == __file__
    np.testing.assert_allclose(a, [[0, 90, 0], [0, 0, 0]], atol=1e-12)


def test_gimbal_raise_with_count_and_first_index():
    M = lock_batch()
    with pytest.raises(eigrot.GimbalLockError, match=r"2 of 5 .*first at index \(1,\)"):
        eigrot.matrix_to_euler(M, "xyz", gimbal="raise")
    assert issubclass(eigrot.GimbalLockError, ValueError)
    with pytest.raises(eigrot.GimbalLockError, match=r"first at index \(1, 0\)"):
        eigrot.matrix_to_euler(M[[0, 2, 3, 1]].reshape(2, 2, 3, 3), "xyz", gimbal="raise")
    q = eigrot.euler_to_quat([0.0, math.pi / 2, 0.0], "xyz")
    with pytest.raises(eigrot.GimbalLockError, match=r"1 of 1 rotation "):
        eigrot.quat_to_euler(q, "xyz", gimbal="raise")


def test_gimbal_ignore_is_silent_and_no_warning_outside_band():
    M = lock_batch()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a = eigrot.matrix_to_euler(M, "xyz", gimbal="ignore")
        b = eigrot.matrix_to_euler(M[[0, 2, 4]], "xyz")  # default "warn", nothing to report
        eigrot.matrix_to_euler(M[[0, 2, 4]], "xyz", gimbal="raise")
    assert max_abs(a[[0, 2, 4]], b) == 0.0


@pytest.mark.parametrize("bad", ["Warn", "error", "", None, True, 0])
def test_bad_gimbal_value(bad):
    M = np.eye(3)
    for call in (
        lambda: eigrot.matrix_to_euler(M, "xyz", gimbal=bad),
        lambda: eigrot.quat_to_euler([1, 0, 0, 0], "xyz", gimbal=bad),
    ):
        with pytest.raises(ValueError, match=r"'warn', 'raise' or 'ignore'"):
            call()


@pytest.mark.parametrize("seq", ALL)
def test_is_gimbal_lock_mask(seq):
    s = refe.singular_values(seq)
    offsets = [(0.0, True), (1e-9, True), (9e-7, True), (2e-6, False), (0.3, False)]
    mids, want, offs = [], [], []
    for v in s:
        inward = -math.copysign(1.0, v) if v != 0 else 1.0
        for off, inside in offsets:
            mids.append(v + inward * off)
            want.append(inside)
            offs.append(off)
    a = np.array([[0.7, m, -0.2] for m in mids])
    M = eigrot.euler_to_matrix(a, seq)
    np.testing.assert_array_equal(eigrot.is_gimbal_lock(M, seq), want)
    Mp = eigrot.euler_to_matrix(a, seq, passive=True)
    np.testing.assert_array_equal(eigrot.is_gimbal_lock(Mp, seq, passive=True), want)
    # atol widens or narrows the band.
    np.testing.assert_array_equal(eigrot.is_gimbal_lock(M, seq, atol=0.5), [True] * len(mids))
    np.testing.assert_array_equal(
        eigrot.is_gimbal_lock(M, seq, atol=1e-8), [o <= 1e-8 for o in offs]
    )
    # The warning count matches the mask.
    with pytest.warns(eigrot.GimbalLockWarning, match=rf"{sum(want)} of {len(want)} rotations"):
        eigrot.matrix_to_euler(M, seq)


def test_is_gimbal_lock_shapes_and_atol():
    M = eigrot.euler_to_matrix([0.0, math.pi / 2, 0.0], "xyz")
    r = eigrot.is_gimbal_lock(M, "xyz")
    assert isinstance(r, np.bool_) and bool(r)
    assert not eigrot.is_gimbal_lock(M, "zyz")
    assert eigrot.is_gimbal_lock(np.zeros((0, 3, 3)), "xyz").shape == (0,)
    assert eigrot.is_gimbal_lock(np.broadcast_to(M, (2, 3, 3, 3)), "xyz").shape == (2, 3)
    with pytest.raises(ValueError, match="atol"):
        eigrot.is_gimbal_lock(M, "xyz", atol=-1.0)
    assert eigrot.GIMBAL_ATOL == 1e-6


# ---------------------------------------------------------------------------
# Quaternions


@pytest.mark.parametrize("passive", [False, True])
@pytest.mark.parametrize("seq", ALL)
def test_euler_to_quat_matches_reference_and_matrix(seq, passive):
    angles = seeded(seq, 6).uniform(-4.0, 4.0, (10, 3))
    q = eigrot.euler_to_quat(angles, seq, passive=passive)
    want = np.array([refe.euler_to_quat(a, seq, passive) for a in angles])
    assert ref.quat_equal_up_to_sign(q, want, F64_TOL)
    assert np.all(q[:, 0] >= 0)  # canonical sign
    Mq = np.array([ref.quat_to_matrix(x) for x in q])
    assert max_abs(Mq, eigrot.euler_to_matrix(angles, seq, passive=passive)) <= 1e-15


@pytest.mark.parametrize("seq", ALL)
def test_euler_to_quat_matches_scipy(seq):
    angles = seeded(seq, 7).uniform(-math.pi, math.pi, (300, 3))
    q = eigrot.euler_to_quat(angles, seq)
    want = Rotation.from_euler(seq, angles).as_quat()[:, [3, 0, 1, 2]]
    assert ref.quat_equal_up_to_sign(q, want, F64_TOL)


@pytest.mark.parametrize("seq", ["xyz", "ZXY", "yzy", "XZX"])
def test_quat_to_euler_round_trip_and_sign_invariance(seq):
    a = refe.canonical_angles(seeded(seq, 8), 200, seq)
    q = eigrot.euler_to_quat(a, seq)
    assert max_abs(eigrot.quat_to_euler(q, seq), a) <= ANGLE_TOL
    np.testing.assert_array_equal(eigrot.quat_to_euler(-q, seq), eigrot.quat_to_euler(q, seq))
    # Non-unit quaternions are the rotation of q / |q|.
    assert max_abs(eigrot.quat_to_euler(3.5 * q, seq), a) <= ANGLE_TOL
    ap = eigrot.quat_to_euler(eigrot.euler_to_quat(a, seq, passive=True), seq, passive=True)
    assert max_abs(ap, a) <= ANGLE_TOL


def test_quat_to_euler_zero_quaternion():
    with pytest.raises(ValueError, match=r"zero-norm quaternion.*1 of 3.*index \(2,\)"):
        eigrot.quat_to_euler([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0]], "xyz")


# ---------------------------------------------------------------------------
# Sequences


@pytest.mark.parametrize("bad", BAD_SEQUENCES + [5, None, b"xyz", ["x", "y", "z"]])
def test_bad_sequence(bad):
    calls = [
        lambda: eigrot.euler_to_matrix([0, 0, 0], bad),
        lambda: eigrot.euler_to_quat([0, 0, 0], bad),
        lambda: eigrot.matrix_to_euler(np.eye(3), bad),
        lambda: eigrot.quat_to_euler([1, 0, 0, 0], bad),
        lambda: eigrot.is_gimbal_lock(np.eye(3), bad),
    ]
    for call in calls:
        with pytest.raises(ValueError, match=r"'seq' must be .*xyz xzy yxz.*XYZ XZY") as e:
            call()
        assert repr(bad) in str(e.value)


def test_all_24_sequences_accepted_and_distinct():
    a = np.array([0.3, 0.5, 0.7])
    mats = [eigrot.euler_to_matrix(a, s) for s in ALL]
    assert len({m.round(12).tobytes() for m in mats}) == 24


# ---------------------------------------------------------------------------
# Matrix check, NaN


def test_not_a_rotation_is_rejected_unless_check_false():
    bad = np.stack([np.eye(3), np.diag([1.0, 1.0, -1.0]), 2 * np.eye(3)])
    with pytest.raises(ValueError, match=r"not a rotation matrix.*2 of 3.*index \(1,\)"):
        eigrot.matrix_to_euler(bad, "xyz")
    a = eigrot.matrix_to_euler(bad, "xyz", check=False, gimbal="ignore")
    assert a.shape == (3, 3) and np.all(np.isfinite(a))
    # Rounding-level deviations (six significant digits) pass.
    M = np.round(eigrot.euler_to_matrix([0.1, 0.2, 0.3], "xyz"), 6)
    np.testing.assert_allclose(eigrot.matrix_to_euler(M, "xyz"), [0.1, 0.2, 0.3], atol=1e-5)


def test_nan_in_nan_out():
    M = np.full((2, 3, 3), np.nan)
    a = eigrot.matrix_to_euler(M, "zyz")
    assert a.shape == (2, 3) and np.all(np.isnan(a))
    assert np.all(np.isnan(eigrot.euler_to_matrix([np.nan, 0, 0], "xyz")[1:, 1:]))
    assert not eigrot.is_gimbal_lock(M[0], "xyz")


# ---------------------------------------------------------------------------
# Batches, broadcasting, out=, dtypes, layouts, degrees


@pytest.mark.parametrize("shape", [(), (0,), (4,), (2, 3)])
def test_batch_shapes(shape):
    rng = np.random.default_rng(20)
    a = rng.uniform(-1, 1, shape + (3,))
    M = eigrot.euler_to_matrix(a, "zyx")
    assert M.shape == shape + (3, 3)
    assert eigrot.matrix_to_euler(M, "zyx").shape == shape + (3,)
    q = eigrot.euler_to_quat(a, "zyx")
    assert q.shape == shape + (4,)
    assert eigrot.quat_to_euler(q, "zyx").shape == shape + (3,)
    assert np.shape(eigrot.is_gimbal_lock(M, "zyx")) == shape
    if a.size:
        flat = eigrot.euler_to_matrix(a.reshape(-1, 3), "zyx").reshape(M.shape)
        np.testing.assert_array_equal(M, flat)
        np.testing.assert_allclose(eigrot.matrix_to_euler(M, "zyx"), a, atol=ANGLE_TOL)


def test_wrong_trailing_shape_names_function_and_argument():
    with pytest.raises(
        ValueError,
        match=r"euler_to_matrix: argument 'angles' must have shape "
        r"\(\.\.\., 3\), got shape \(2, 4\)",
    ):
        eigrot.euler_to_matrix(np.zeros((2, 4)), "xyz")
    with pytest.raises(ValueError, match=r"matrix_to_euler: argument 'M' must have shape"):
        eigrot.matrix_to_euler(np.zeros((3, 4)), "xyz")
    with pytest.raises(ValueError, match=r"quat_to_euler: argument 'q' must have shape"):
        eigrot.quat_to_euler(np.zeros(3), "xyz")


def test_out_parameter():
    a = np.random.default_rng(21).uniform(-1, 1, (5, 3))
    out = np.empty((5, 3, 3))
    r = eigrot.euler_to_matrix(a, "XYZ", out=out)
    assert r is out
    np.testing.assert_array_equal(out, eigrot.euler_to_matrix(a, "XYZ"))
    ang = np.empty((5, 3))
    r = eigrot.matrix_to_euler(out, "XYZ", out=ang, degrees=True)
    assert r is ang
    np.testing.assert_allclose(ang, np.rad2deg(a), atol=1e-11)
    qo = np.empty((5, 4))
    assert eigrot.euler_to_quat(a, "XYZ", out=qo) is qo
    ang2 = np.empty((5, 3))
    assert eigrot.quat_to_euler(qo, "XYZ", out=ang2) is ang2
    np.testing.assert_allclose(ang2, a, atol=ANGLE_TOL)
    # In place: angles overwritten by their own round trip.
    b = a.copy()
    eigrot.quat_to_euler(eigrot.euler_to_quat(b, "XYZ"), "XYZ", out=b)
    np.testing.assert_allclose(b, a, atol=ANGLE_TOL)
    with pytest.raises(ValueError, match="out= must have shape"):
        eigrot.euler_to_matrix(a, "XYZ", out=np.empty((5, 3)))
    with pytest.raises(ValueError, match="out= must have dtype"):
        eigrot.matrix_to_euler(out, "XYZ", out=np.empty((5, 3), np.float32))


def test_dtypes():
    a64 = np.array([[0.1, -0.2, 0.3]])
    assert eigrot.euler_to_matrix(a64.astype(np.float32), "xyz").dtype == np.float32
    assert eigrot.euler_to_matrix(a64.astype(np.float16), "xyz").dtype == np.float32
    assert eigrot.euler_to_matrix([[0, 1, 2]], "xyz").dtype == np.float64  # list of ints
    assert eigrot.euler_to_matrix(np.array([[0, 1, 2]]), "xyz", degrees=True).dtype == np.float64
    assert eigrot.euler_to_matrix(a64.astype(np.float32), "xyz", degrees=True).dtype == np.float32
    M32 = eigrot.euler_to_matrix(a64.astype(np.float32), "xyz")
    assert eigrot.matrix_to_euler(M32, "xyz").dtype == np.float32
    assert eigrot.matrix_to_euler(M32, "xyz", degrees=True).dtype == np.float32
    assert eigrot.euler_to_quat(a64.astype(np.float32), "xyz").dtype == np.float32
    with pytest.raises(TypeError):
        eigrot.euler_to_matrix(a64.astype(complex), "xyz")
    with pytest.raises(TypeError):
        eigrot.euler_to_matrix(a64.astype(complex), "xyz", degrees=True)
    with pytest.raises(TypeError):
        eigrot.matrix_to_euler(np.eye(3).astype(object), "xyz")


def test_any_memory_layout_and_input_untouched():
    rng = np.random.default_rng(22)
    M = random_matrices(22, 6)
    want = eigrot.matrix_to_euler(M, "yxz")
    F = np.asfortranarray(M)
    np.testing.assert_array_equal(eigrot.matrix_to_euler(F, "yxz"), want)
    np.testing.assert_array_equal(eigrot.matrix_to_euler(M[::-1], "yxz"), want[::-1])
    big = np.zeros((6, 3, 6))
    big[:, :, ::2] = M
    np.testing.assert_array_equal(eigrot.matrix_to_euler(big[:, :, ::2], "yxz"), want)
    sw = M.astype(M.dtype.newbyteorder(">"))
    np.testing.assert_array_equal(eigrot.matrix_to_euler(sw, "yxz"), want)
    ro = M.copy()
    ro.flags.writeable = False
    np.testing.assert_array_equal(eigrot.matrix_to_euler(ro, "yxz"), want)
    a = rng.uniform(-1, 1, (6, 3))
    a0 = a.copy()
    eigrot.euler_to_matrix(a, "yxz", degrees=True)
    np.testing.assert_array_equal(a, a0)


def test_degrees():
    a = np.array([[10.0, 20.0, 30.0], [-170.0, 80.0, 179.0]])
    np.testing.assert_array_equal(
        eigrot.euler_to_matrix(a, "zxy", degrees=True), eigrot.euler_to_matrix(np.deg2rad(a), "zxy")
    )
    M = eigrot.euler_to_matrix(a, "zxy", degrees=True)
    np.testing.assert_allclose(eigrot.matrix_to_euler(M, "zxy", degrees=True), a, atol=1e-11)
    q = eigrot.euler_to_quat(a, "zxy", degrees=True)
    np.testing.assert_allclose(eigrot.quat_to_euler(q, "zxy", degrees=True), a, atol=1e-11)


# ---------------------------------------------------------------------------
# float32


@pytest.mark.parametrize("seq", ["xyz", "ZYX", "zxz", "YZY", "yxz", "XZX"])
def test_float32(seq):
    a = refe.canonical_angles(seeded(seq, 30), 300, seq)
    a32 = a.astype(np.float32)
    M32 = eigrot.euler_to_matrix(a32, seq)
    assert M32.dtype == np.float32
    M64 = eigrot.euler_to_matrix(a32.astype(np.float64), seq)
    assert max_abs(M32, M64) <= F32_TOL
    got = eigrot.matrix_to_euler(M32, seq)
    assert got.dtype == np.float32
    assert max_abs(got, a32) <= 1e-5
    assert max_abs(eigrot.euler_to_matrix(got, seq), M32) <= F32_TOL
    # Near and at gimbal lock: still reproduces the float32 matrix.
    for off in (0.0, 1e-6, 1e-3):
        b = near_lock_angles(seq, off, n=50).astype(np.float32)
        Mb = eigrot.euler_to_matrix(b, seq)
        gb = eigrot.matrix_to_euler(Mb, seq, gimbal="ignore")
        assert gb.dtype == np.float32 and np.all(np.isfinite(gb))
        assert max_abs(eigrot.euler_to_matrix(gb, seq), Mb) <= F32_TOL
    q32 = eigrot.euler_to_quat(a32, seq)
    assert q32.dtype == np.float32
    assert max_abs(eigrot.quat_to_euler(q32, seq), a32) <= 1e-5
