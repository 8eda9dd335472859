"""Derivatives (issue #16): SO(3) Jacobians, dM/d(angles), quaternion
Jacobians, Euler rates, quaternion rates and their integration.

Every derivative is checked against central differences (or the complex step
where the function is analytic) of the eigrot functions themselves, and
against the independent reference tests/reference_derivatives.py (elementary
matrices differentiated by the product rule, Wolf's printed partials,
complex-step derivatives of the analytic formulas, the SO(3) series in
40-digit mpmath), at random points and near 0, pi and gimbal lock. Tolerances
(float64): 1e-14 against the references (~20 ulps of entries of size 1, with
the 1e-14 relative bound of the issue for the SO(3) Jacobians measured
against the size of the terms); central differences with h = 1e-5 are good
to ~1e-9 (truncation h^2, rounding eps / h).
"""

from __future__ import annotations

import math
import warnings

import eigrot
import numpy as np
import pytest
import reference_derivatives as rd
import reference_euler as refe
from hypothesis import given
from hypothesis import strategies as st

ALL = refe.ALL_SEQUENCES
TB = [s for s in ALL if not refe.is_proper(s)]
PROPER = [s for s in ALL if refe.is_proper(s)]
SO3 = {
    "right": eigrot.so3_right_jacobian,
    "left": eigrot.so3_left_jacobian,
    "right_inverse": eigrot.so3_right_jacobian_inverse,
    "left_inverse": eigrot.so3_left_jacobian_inverse,
}
H = 1e-5
FD_TOL = 1e-9


def central(f, x, h=H):
    """(..., *f_shape, n) central differences of f at x over x's last axis."""
    x = np.asarray(x, float)
    cols = []
    for k in range(x.shape[-1]):
        e = np.zeros(x.shape[-1])
        e[k] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.stack(cols, -1)


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def random_quats(rng, n):
    return unit(rng.normal(size=(n, 4)))


# ---------------------------------------------------------------------------
# hat and vee


def test_hat_vee(rng):
    v = rng.normal(size=(20, 3))
    w = rng.normal(size=(20, 3))
    S = eigrot.so3_hat(v)
    np.testing.assert_array_equal(np.einsum("...ij,...j->...i", S, w) - np.cross(v, w), 0 * w)
    np.testing.assert_array_equal(S, -np.swapaxes(S, -1, -2))
    np.testing.assert_array_equal(eigrot.so3_vee(S), v)
    A = rng.normal(size=(20, 3, 3))  # any matrix: the vector of its antisymmetric part
    np.testing.assert_allclose(eigrot.so3_vee(A), rd.vee((A - np.swapaxes(A, -1, -2)) / 2),
                               rtol=0, atol=1e-15)
    assert eigrot.so3_hat(v.astype(np.float32)).dtype == np.float32


# ---------------------------------------------------------------------------
# SO(3) Jacobians against 40-digit series


def _so3_points(rng, inverse):
    ts = list(np.logspace(-12, 1.1, 60)) + [1 - 1e-12, 1.0, 1 + 1e-12, np.pi - 1e-8, np.pi,
                                            np.pi + 1e-8, 0.5, 2.0, 3.0]
    if inverse:  # keep away from 2 pi k, where the inverses do not exist
        ts = [t for t in ts if min(abs(t - 2 * np.pi), abs(t - 4 * np.pi)) > 0.3]
    ts.append(0.0)
    return [t * unit(rng.normal(size=3)) for t in ts]


def _term_scale(r, which):
    """Entry-wise size of the terms |I| + |A K| + |B K^2| of the closed form."""
    t = np.linalg.norm(r)
    x, y, z = r
    K = np.abs(np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]]))
    if which.endswith("inverse"):
        a = 0.5
        b = abs(1 / t**2 - (1 + np.cos(t)) / (2 * t * np.sin(t))) if t > 1e-3 else 1 / 12
    else:
        a = (1 - np.cos(t)) / t**2 if t > 1e-3 else 0.5
        b = (t - np.sin(t)) / t**3 if t > 1e-3 else 1 / 6
    return np.eye(3) + a * K + b * (K @ K)


@pytest.mark.parametrize("which", list(SO3))
def test_so3_jacobians_against_series(which, rng):
    """Relative error <= 1e-14 of each entry against the size of the terms that
    make it (so the tiny terms near 0 are checked, not drowned by I), from
    |r| = 1e-12 to 12.6, near pi and at the series / closed-form switch."""
    f = SO3[which]
    worst = 0.0
    for r in _so3_points(rng, which.endswith("inverse")):
        J = f(r)
        ref = rd.so3_jacobian_mp(r, which)
        dev = np.abs(J - ref)
        # the deviation from I carries the information: measured relative to the
        # terms of J - I, plus the rounding of the stored entries themselves
        scale = np.abs(_term_scale(r, which) - np.eye(3))
        err = np.max((dev - 1.2e-16 * np.abs(ref)) / np.maximum(scale, 1e-300))
        worst = max(worst, err)
    assert worst <= 1e-14, worst


def test_so3_jacobians_at_zero_and_tiny():
    for f in SO3.values():
        np.testing.assert_array_equal(f(np.zeros(3)), np.eye(3))
        J = f([1e-300, 0, 0])  # I -+ [r]_x / 2 exactly: the 5e-301 survive
        assert np.all(np.isfinite(J))
        half = 0.5 * np.abs(eigrot.so3_hat([1e-300, 0, 0]))
        np.testing.assert_array_equal(np.abs(J - np.eye(3)), half)
    # first-order term near 0: J_r = I - [r]_x / 2 + O(r^2)
    r = np.array([1e-9, -2e-9, 3e-9])
    np.testing.assert_allclose(eigrot.so3_right_jacobian(r) - np.eye(3),
                               -0.5 * eigrot.so3_hat(r), rtol=1e-8, atol=1e-24)
    np.testing.assert_allclose(eigrot.so3_left_jacobian_inverse(r) - np.eye(3),
                               -0.5 * eigrot.so3_hat(r), rtol=1e-8, atol=1e-24)


def test_so3_inverse_at_two_pi_is_finite_and_huge():
    """Documented: J_r is singular at |r| = 2 pi; the inverse is finite (sin(t/2)
    is never exactly 0 in floating point) and of order 1 / |t - 2 pi|."""
    u = unit([1.0, 2.0, 3.0])
    for f in (eigrot.so3_right_jacobian_inverse, eigrot.so3_left_jacobian_inverse):
        J = f(2 * np.pi * u)
        assert np.all(np.isfinite(J)) and np.abs(J).max() > 1e14
        J = f((2 * np.pi - 1e-6) * u)
        assert 1e5 < np.abs(J).max() < 1e8
    assert abs(np.linalg.det(eigrot.so3_right_jacobian(2 * np.pi * u))) < 1e-30


def test_so3_huge_vectors_finite():
    r = np.array([3e299, -4e299, 1e299])
    for f in SO3.values():
        assert np.all(np.isfinite(f(r)))


@given(st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
       st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3))
def test_so3_first_order_properties(r, d):
    """R(r + d) = R(r) Exp(J_r d) = Exp(J_l d) R(r) to second order in d, and
    the inverses give the first-order change of Log."""
    r = np.asarray(r)
    d = np.asarray(d)
    errs = []
    for h in (1e-3, 1e-4):
        dd = h * d
        Rp = eigrot.rotvec_to_matrix(r + dd)
        R = eigrot.rotvec_to_matrix(r)
        e_r = np.abs(Rp - R @ eigrot.rotvec_to_matrix(eigrot.so3_right_jacobian(r) @ dd)).max()
        e_l = np.abs(Rp - eigrot.rotvec_to_matrix(eigrot.so3_left_jacobian(r) @ dd) @ R).max()
        assert e_r <= 2 * h**2 + 1e-14 and e_l <= 2 * h**2 + 1e-14
        errs.append((e_r, e_l))
    # second order: a tenth of the step, at most ~a hundredth of the error
    for k in range(2):
        if errs[0][k] > 1e-11:
            assert errs[1][k] <= errs[0][k] / 50


@given(st.lists(st.floats(-4.0, 4.0), min_size=3, max_size=3))
def test_so3_algebraic_properties(r):
    r = np.asarray(r)
    Jr, Jl = eigrot.so3_right_jacobian(r), eigrot.so3_left_jacobian(r)
    np.testing.assert_allclose(Jl, eigrot.so3_right_jacobian(-r), rtol=0, atol=1e-15)
    np.testing.assert_allclose(Jl, Jr.T, rtol=0, atol=1e-15)
    np.testing.assert_allclose(Jl, eigrot.rotvec_to_matrix(r) @ Jr, rtol=0, atol=2e-15)
    if abs(np.linalg.norm(r) - 2 * np.pi) > 0.3:
        for J, Ji in ((Jr, eigrot.so3_right_jacobian_inverse(r)),
                      (Jl, eigrot.so3_left_jacobian_inverse(r))):
            np.testing.assert_allclose(J @ Ji, np.eye(3), rtol=0, atol=1e-13)
            np.testing.assert_allclose(Ji @ J, np.eye(3), rtol=0, atol=1e-13)
        np.testing.assert_allclose(eigrot.so3_left_jacobian_inverse(r),
                                   eigrot.so3_right_jacobian_inverse(-r), rtol=0, atol=1e-14)


def test_chain_rotvec_matrix_adjustment(rng):
    """The documented chains: dM/dr_k = M hat(J_r[:, k]); Log(M Exp(delta)) =
    r + J_r^-1 delta; Log(Exp(delta) M) = r + J_l^-1 delta (|r| < pi)."""
    for _ in range(20):
        r = unit(rng.normal(size=3)) * rng.uniform(0, 3.0)
        M = eigrot.rotvec_to_matrix(r)
        J = eigrot.so3_right_jacobian(r)
        dM = central(eigrot.rotvec_to_matrix, r)
        for k in range(3):
            np.testing.assert_allclose(dM[..., k], M @ eigrot.so3_hat(J[:, k]), atol=FD_TOL)
        Jri = eigrot.so3_right_jacobian_inverse(r)
        Jli = eigrot.so3_left_jacobian_inverse(r)
        d_right = central(lambda x, M=M: eigrot.matrix_to_rotvec(M @ eigrot.rotvec_to_matrix(x)),
                          np.zeros(3))
        d_left = central(lambda x, M=M: eigrot.matrix_to_rotvec(eigrot.rotvec_to_matrix(x) @ M),
                         np.zeros(3))
        np.testing.assert_allclose(d_right, Jri, atol=FD_TOL)
        np.testing.assert_allclose(d_left, Jli, atol=FD_TOL)


def test_so3_float32(rng):
    r = (rng.normal(size=(50, 3)) * 2).astype(np.float32)
    for f in SO3.values():
        J32 = f(r)
        assert J32.dtype == np.float32
        # computed in double, rounded: within one float32 rounding of the float64 result
        J64 = f(r.astype(np.float64))
        np.testing.assert_allclose(J32, J64, rtol=1.2e-7, atol=1.2e-7)


# ---------------------------------------------------------------------------
# Euler angles and omega-phi-kappa


def _euler_points(seq, rng, n=30):
    a = rng.uniform(-np.pi, np.pi, size=(n, 3))
    a[:, 1] = rng.uniform(0, np.pi, n) if refe.is_proper(seq) else rng.uniform(-1.5, 1.5, n)
    special = [[0.0, 0.0, 0.0], [np.pi, 0.0, -np.pi], [0.2, np.pi, 0.3], [1e-9, 1e-9, 1e-9]]
    if refe.is_proper(seq):
        special += [[0.4, 0.0, -0.7], [0.4, 1e-9, -0.7], [0.4, np.pi - 1e-9, 0.7]]
    else:
        special += [[0.4, np.pi / 2, -0.7], [0.4, -np.pi / 2, 0.7], [0.4, np.pi / 2 - 1e-9, 0.7]]
    return np.concatenate([a, special])


@pytest.mark.parametrize("passive", [False, True], ids=["active", "passive"])
@pytest.mark.parametrize("seq", ALL)
def test_euler_jacobian(seq, passive, rng):
    a = _euler_points(seq, rng)
    J = eigrot.euler_jacobian(a, seq, passive=passive)
    assert J.shape == (len(a), 3, 3, 3)
    np.testing.assert_allclose(J, rd.euler_jacobian(a, seq, passive), rtol=0, atol=1e-15)
    num = central(lambda x: eigrot.euler_to_matrix(x, seq, passive=passive), a)
    np.testing.assert_allclose(J, num, rtol=0, atol=FD_TOL)


SHORT = [a for a in "xyz"] + [a + b for a in "xyz" for b in "xyz" if a != b]
SHORT = SHORT + [s.upper() for s in SHORT]


@pytest.mark.parametrize("passive", [False, True], ids=["active", "passive"])
@pytest.mark.parametrize("seq", SHORT)
def test_euler_jacobian_short_sequences(seq, passive, rng):
    # scipy's 1- and 2-axis sequences: J has one column per angle, (..., 3, 3, k)
    k = len(seq)
    a = np.concatenate([rng.uniform(-np.pi, np.pi, size=(20, k)),
                        np.zeros((1, k)), np.full((1, k), np.pi), np.full((1, k), 1e-9)])
    J = eigrot.euler_jacobian(a, seq, passive=passive)
    assert J.shape == (len(a), 3, 3, k)
    np.testing.assert_allclose(J, rd.euler_jacobian(a, seq, passive), rtol=0, atol=1e-15)
    num = central(lambda x: eigrot.euler_to_matrix(x, seq, passive=passive), a)
    np.testing.assert_allclose(J, num, rtol=0, atol=FD_TOL)
    # single rotations; one axis also takes a scalar (scipy's rule for from_euler)
    np.testing.assert_array_equal(eigrot.euler_jacobian(a[3], seq, passive=passive), J[3])
    if k == 1:
        np.testing.assert_array_equal(eigrot.euler_jacobian(a[3, 0], seq, passive=passive),
                                      J[3])
    J32 = eigrot.euler_jacobian(a.astype(np.float32), seq, passive=passive)
    assert J32.dtype == np.float32
    np.testing.assert_allclose(J32, rd.euler_jacobian(a.astype(np.float32), seq, passive),
                               atol=2e-6)
    out = np.empty_like(J)
    assert eigrot.euler_jacobian(a, seq, passive=passive, out=out) is out
    np.testing.assert_array_equal(out, J)


def test_euler_jacobian_short_sequence_errors():
    with pytest.raises(ValueError, match=r"^euler_jacobian: argument 'angles' must have shape "
                                         r"\(\.\.\., 2\) for the 2-axis sequence 'XY'"):
        eigrot.euler_jacobian([0.1, 0.2, 0.3], "XY")
    with pytest.raises(ValueError, match=r"^euler_jacobian: argument 'angles' must have shape "
                                         r"\(\.\.\., 1\) for the 1-axis sequence 'z' \(or be "
                                         r"a scalar\), got shape \(3,\)"):
        eigrot.euler_jacobian([0.1, 0.2, 0.3], "z")
    with pytest.raises(ValueError, match=r"^euler_jacobian: argument 'angles' must have shape"):
        eigrot.euler_jacobian(0.5, "XY")
    for bad in ("xx", "xY", "w", "", "xyzx"):
        with pytest.raises(ValueError, match=r"^euler_jacobian: argument 'seq' must be"):
            eigrot.euler_jacobian([0.1, 0.2], bad)
    with pytest.raises(ValueError, match=r"^euler_jacobian: out= "):
        eigrot.euler_jacobian(np.zeros((4, 2)), "XY", out=np.empty((4, 3, 3, 3)))
    assert eigrot.euler_jacobian(np.zeros((0, 2)), "xy").shape == (0, 3, 3, 2)


def test_euler_jacobian_degrees_and_float32(rng):
    a = rng.uniform(-3, 3, size=(10, 3))
    J = eigrot.euler_jacobian(a, "zyx")
    np.testing.assert_allclose(eigrot.euler_jacobian(np.rad2deg(a), "zyx", degrees=True),
                               J * np.pi / 180, rtol=1e-14, atol=1e-17)
    J32 = eigrot.euler_jacobian(a.astype(np.float32), "zyx")
    assert J32.dtype == np.float32
    np.testing.assert_allclose(J32, rd.euler_jacobian(a.astype(np.float32), "zyx"), atol=2e-6)


def test_opk_jacobian_reproduces_wolf(rng):
    opk = np.concatenate([rng.uniform(-np.pi, np.pi, size=(40, 3)),
                          [[0.3, np.pi / 2, 0.2], [0.0, 0.0, 0.0], [np.pi, -np.pi / 2, np.pi]]])
    J = eigrot.opk_jacobian(opk)
    np.testing.assert_allclose(J, rd.opk_jacobian_wolf(opk), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(J, eigrot.euler_jacobian(opk, "XYZ", passive=True))
    np.testing.assert_allclose(J, central(eigrot.opk_to_matrix, opk), rtol=0, atol=FD_TOL)


@pytest.mark.parametrize("frame", ["body", "space"])
@pytest.mark.parametrize("seq", ALL)
def test_euler_rate_matrix(seq, frame, rng):
    a = _euler_points(seq, rng)
    E = eigrot.euler_rate_matrix(a, seq, frame=frame)
    np.testing.assert_allclose(E, rd.euler_rate_matrix(a, seq, frame), rtol=0, atol=2e-15)
    M = eigrot.euler_to_matrix(a, seq)
    if frame == "space":
        np.testing.assert_allclose(E, M @ eigrot.euler_rate_matrix(a, seq), atol=2e-15)
    # det E = +-cos t2 (Tait-Bryan) or +-sin t2 (proper), singular at lock
    det = np.abs(np.linalg.det(E))
    t2 = a[:, 1]
    np.testing.assert_allclose(det, np.abs(np.sin(t2) if refe.is_proper(seq) else np.cos(t2)),
                               atol=1e-15)


@pytest.mark.parametrize("frame", ["body", "space"])
@pytest.mark.parametrize("seq", ALL)
def test_euler_rates_invert_the_rate_matrix(seq, frame, rng):
    a = rng.uniform(-np.pi, np.pi, size=(40, 3))
    proper = refe.is_proper(seq)
    a[:, 1] = rng.uniform(0.2, np.pi - 0.2, 40) if proper else rng.uniform(-1.3, 1.3, 40)
    rates = rng.normal(size=(40, 3))
    omega = np.einsum("...ij,...j->...i", eigrot.euler_rate_matrix(a, seq, frame=frame), rates)
    got = eigrot.euler_rates(a, omega, seq, frame=frame)
    np.testing.assert_allclose(got, rates, rtol=0, atol=1e-13)
    # d/dt of the angles along M(t) with dM/dt = M [omega]_x (body) or [omega]_x M
    ref_rates = np.linalg.solve(rd.euler_rate_matrix(a, seq, frame), omega[..., None])[..., 0]
    np.testing.assert_allclose(got, ref_rates, rtol=0, atol=1e-12)


@pytest.mark.parametrize("seq", ["ZYX", "xyz", "ZXZ", "yxy"])
def test_euler_rates_follow_a_trajectory(seq, rng):
    """Angles of M(t) = M0 Exp(omega t) (body) change at the returned rates."""
    a0 = np.array([0.3, 0.7 if refe.is_proper(seq) else 0.4, -0.8])
    w = np.array([0.3, -0.5, 0.9])
    M0 = eigrot.euler_to_matrix(a0, seq)
    for frame in ("body", "space"):
        def angles(t, frame=frame):
            E = eigrot.rotvec_to_matrix(w * t)
            return eigrot.matrix_to_euler(M0 @ E if frame == "body" else E @ M0, seq)
        num = (angles(1e-6) - angles(-1e-6)) / 2e-6
        np.testing.assert_allclose(eigrot.euler_rates(a0, w, seq, frame=frame), num, atol=1e-8)


@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "xzx"])
def test_euler_rates_gimbal_lock(seq):
    mid = 0.0 if refe.is_proper(seq) else np.pi / 2
    locked = np.array([[0.3, mid, -0.2]])
    near = np.array([[0.3, mid + 1e-7, -0.2]])
    far = np.array([[0.3, mid + 0.3, -0.2]])
    w = np.array([0.2, -0.4, 0.5])
    with pytest.warns(eigrot.GimbalLockWarning, match="1 of 1"):
        r = eigrot.euler_rates(locked, w, seq)
    # exactly singular (to working precision): NaN, not 1e16; the middle rate is determined
    assert np.isnan(r[0, 0]) and np.isnan(r[0, 2]) and np.isfinite(r[0, 1])
    E = eigrot.euler_rate_matrix(locked, seq)[0]
    assert abs(r[0, 1] - E[:, 1] @ w) < 1e-15
    with pytest.raises(eigrot.GimbalLockError):
        eigrot.euler_rates(near, w, seq, gimbal="raise")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = eigrot.euler_rates(near, w, seq, gimbal="ignore")  # large but finite
        assert np.all(np.isfinite(r)) and np.abs(r).max() > 1e5
        eigrot.euler_rates(far, w, seq, gimbal="raise")  # outside the band: silent
    with pytest.warns(eigrot.GimbalLockWarning, match="2 of 3"):
        eigrot.euler_rates(np.concatenate([locked, far, near]), w, seq)


@pytest.mark.parametrize("bad", ["", "WARN", None, True])
def test_euler_rates_bad_gimbal(bad):
    with pytest.raises(ValueError, match=r"^euler_rates: argument 'gimbal'.*'warn'"):
        eigrot.euler_rates([0.1, 0.2, 0.3], [0.0, 0, 1], "xyz", gimbal=bad)


@pytest.mark.parametrize("fn", ["euler_rate_matrix", "euler_rates", "quat_rate",
                                "angular_velocity", "quat_integrate"])
@pytest.mark.parametrize("bad", ["Body", "world", None, 1])
def test_bad_frame(fn, bad):
    args = {"euler_rate_matrix": ([0.1, 0.2, 0.3], "xyz"),
            "euler_rates": ([0.1, 0.2, 0.3], [0.0, 0, 1], "xyz"),
            "quat_rate": ([1.0, 0, 0, 0], [0.0, 0, 1]),
            "angular_velocity": ([1.0, 0, 0, 0], [0.0, 0, 0, 1]),
            "quat_integrate": ([1.0, 0, 0, 0], [0.0, 0, 1], 0.1)}[fn]
    with pytest.raises(ValueError, match=rf"^{fn}: argument 'frame' must be 'body' or 'space'"):
        getattr(eigrot, fn)(*args, frame=bad)


def test_euler_rates_degrees():
    a = np.array([10.0, 20.0, 30.0])
    w = np.array([0.1, 0.2, 0.3])
    r_deg = eigrot.euler_rates(a, w, "ZYX", degrees=True)
    r_rad = eigrot.euler_rates(np.deg2rad(a), w, "ZYX")
    np.testing.assert_allclose(r_deg, np.rad2deg(r_rad), rtol=1e-14)
    E_deg = eigrot.euler_rate_matrix(a, "ZYX", degrees=True)
    np.testing.assert_allclose(E_deg @ r_deg, w, rtol=1e-14)


# ---------------------------------------------------------------------------
# Quaternion Jacobians


def test_quat_to_matrix_jacobian(rng):
    q = np.concatenate([random_quats(rng, 30) * rng.uniform(0.3, 3, (30, 1)),
                        [[1.0, 0, 0, 0], [0.0, 1, 0, 0], [0, 0, 0, -2.0], [1e-8, 1, 0, 0]]])
    J = eigrot.quat_to_matrix_jacobian(q)
    assert J.shape == (len(q), 3, 3, 4)
    np.testing.assert_allclose(J, rd.quat_to_matrix_jacobian(q), rtol=0, atol=4e-15 / 0.3)
    np.testing.assert_allclose(J, central(eigrot.quat_to_matrix, q), rtol=0, atol=FD_TOL / 0.09)
    # scale: R(s q) = R(q), so J(s q) = J(q) / s; J q = 0
    # (1e-310 would need derivatives ~1e310: they overflow to inf, as they must)
    for s in (1e300, 1e-300):
        np.testing.assert_allclose(eigrot.quat_to_matrix_jacobian(q[:5] * s) * s, J[:5],
                                   rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(np.einsum("...ijk,...k->...ij", J, q), 0, atol=2e-15)


def test_quat_rotate_jacobian(rng):
    q = random_quats(rng, 30) * rng.uniform(0.3, 3, (30, 1))
    v = rng.normal(size=(30, 3))
    d_q, d_v = eigrot.quat_rotate_jacobian(q, v)
    r_q, r_v = rd.quat_rotate_jacobian(q, v)
    np.testing.assert_allclose(d_q, r_q, rtol=0, atol=5e-14)
    np.testing.assert_allclose(d_v, r_v, rtol=0, atol=2e-15)
    np.testing.assert_allclose(d_q, central(lambda x: eigrot.quat_rotate(x, v), q), atol=1e-8)
    np.testing.assert_allclose(d_v, central(lambda x: eigrot.quat_rotate(q, x), v), atol=1e-8)
    # broadcasting: one quaternion, many vectors
    d_q1, d_v1 = eigrot.quat_rotate_jacobian(q[0], v)
    assert d_q1.shape == (30, 3, 4) and d_v1.shape == (30, 3, 3)
    np.testing.assert_array_equal(d_v1, np.broadcast_to(eigrot.quat_to_matrix(q[0]), (30, 3, 3)))
    with pytest.raises(ValueError, match="quat_rotate_jacobian: zero-norm quaternion"):
        eigrot.quat_rotate_jacobian(np.zeros(4), v[0])


def test_quat_multiply_jacobian(rng):
    p = rng.normal(size=(20, 4))
    q = rng.normal(size=(20, 4))
    d_p, d_q = eigrot.quat_multiply_jacobian(p, q)
    r_p, r_q = rd.quat_multiply_jacobian(p, q)
    np.testing.assert_allclose(d_p, r_p, rtol=2e-16, atol=0)  # (complex step: / h rounds)
    np.testing.assert_allclose(d_q, r_q, rtol=2e-16, atol=0)
    pq = eigrot.quat_multiply(p, q)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", d_q, q), pq, atol=1e-15)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", d_p, p), pq, atol=1e-15)
    np.testing.assert_allclose(d_p, central(lambda x: eigrot.quat_multiply(x, q), p), atol=1e-9)
    d_p0, d_q0 = eigrot.quat_multiply_jacobian(np.zeros(4), np.zeros(4))  # no rotation needed
    np.testing.assert_array_equal(d_p0, np.zeros((4, 4)))


def test_quaternion_jacobians_float32(rng):
    q = random_quats(rng, 10)
    v = rng.normal(size=(10, 3))
    J32 = eigrot.quat_to_matrix_jacobian(q.astype(np.float32))
    assert J32.dtype == np.float32
    np.testing.assert_allclose(J32, eigrot.quat_to_matrix_jacobian(q.astype(np.float32)
                                                                    .astype(np.float64)), atol=2e-6)
    d_q, d_v = eigrot.quat_rotate_jacobian(q.astype(np.float32), v.astype(np.float32))
    assert d_q.dtype == d_v.dtype == np.float32
    d_q, d_v = eigrot.quat_rotate_jacobian(q.astype(np.float32), v)  # float64 wins
    assert d_q.dtype == np.float64


# ---------------------------------------------------------------------------
# Rates, angular velocity, integration


@pytest.mark.parametrize("frame", ["body", "space"])
def test_quat_rate_and_angular_velocity(frame, rng):
    q = random_quats(rng, 40)
    w = rng.normal(size=(40, 3))
    qd = eigrot.quat_rate(q, w, frame=frame)
    np.testing.assert_allclose(qd, rd.quat_rate(q, w, frame), rtol=0, atol=1e-15)
    np.testing.assert_allclose(eigrot.angular_velocity(q, qd, frame=frame), w, atol=1e-14)
    # the matrix of q moves as dM/dt = M [w]_x (body) or [w]_x M (space)
    M = eigrot.quat_to_matrix(q)
    Jq = eigrot.quat_to_matrix_jacobian(q)
    dM = np.einsum("...ijk,...k->...ij", Jq, qd)
    expect = M @ eigrot.so3_hat(w) if frame == "body" else eigrot.so3_hat(w) @ M
    np.testing.assert_allclose(dM, expect, atol=1e-14)
    # non-unit q: the angular velocity of q / |q| (d|q|/dt does not matter)
    s = rng.uniform(0.2, 5, (40, 1))
    qd_scaled = s * qd + 0.3 * q  # d/dt of s q(t) with ds/dt = 0.3
    np.testing.assert_allclose(eigrot.angular_velocity(s * q, qd_scaled, frame=frame), w,
                               atol=1e-13)
    with pytest.raises(ValueError, match=r"angular_velocity: zero-norm quaternion.*1 of 2"):
        eigrot.angular_velocity([[0.0, 0, 0, 0], [1, 0, 0, 0]], qd[:2], frame=frame)


@pytest.mark.parametrize("frame", ["body", "space"])
def test_quat_integrate_exact_and_rate(frame, rng):
    q = random_quats(rng, 20)
    w = rng.normal(size=(20, 3)) * 3
    dt = rng.uniform(0, 2, 20)
    got = eigrot.quat_integrate(q, w, dt, frame=frame)
    E = eigrot.rotvec_to_quat(w * dt[:, None])
    expect = eigrot.quat_multiply(q, E) if frame == "body" else eigrot.quat_multiply(E, q)
    d = np.minimum(np.abs(got - expect).max(-1), np.abs(got + expect).max(-1))
    assert d.max() <= 1e-15 * 4
    # exact for constant omega: 10 steps of dt/10 == one step of dt
    x = q.copy()
    for _ in range(10):
        x = eigrot.quat_integrate(x, w, dt / 10, frame=frame)
    np.testing.assert_allclose(x, got, atol=2e-15)
    # d/dt quat_integrate(q, w, t) == quat_rate(quat_integrate(q, w, t), w)
    for t in (0.0, 0.7):
        num = (eigrot.quat_integrate(q, w, t + 1e-6, frame=frame)
               - eigrot.quat_integrate(q, w, t - 1e-6, frame=frame)) / 2e-6
        at = eigrot.quat_integrate(q, w, t, frame=frame)
        np.testing.assert_allclose(num, eigrot.quat_rate(at, w, frame=frame), atol=1e-8)


def test_quat_integrate_keeps_unit_norm():
    """1e5 steps here (the C++ suite runs 1e6): |q| stays 1 to rounding and the
    rotation is the closed form's."""
    q = np.array([[0.9, 0.1, -0.3, 0.2], [1.0, 0, 0, 0]])
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    w = np.array([[0.3, -1.1, 0.7], [5.0, 0.0, -2.0]])
    n, dt = 100_000, 1e-3
    x = q.copy()
    for _ in range(n):
        x = eigrot.quat_integrate(x, w, dt)
    assert np.abs(np.linalg.norm(x, axis=-1) - 1).max() <= 4e-16
    exact = eigrot.quat_multiply(q, eigrot.rotvec_to_quat(w * n * dt))
    d = np.minimum(np.abs(x - exact).max(-1), np.abs(x + exact).max(-1))
    assert d.max() <= 1e-10  # rounding accumulated over the steps (~sqrt(n) eps)


def test_quat_integrate_broadcast_and_errors(rng):
    q = random_quats(rng, 3)
    r = eigrot.quat_integrate(q[:, None], rng.normal(size=(1, 4, 3)), np.linspace(0, 1, 4))
    assert r.shape == (3, 4, 4)
    out = np.empty((3, 4, 4))
    assert eigrot.quat_integrate(q[:, None], [0.0, 0, 1], 0.1 * np.ones(4), out=out) is out
    with pytest.raises(ValueError, match=r"quat_integrate: zero-norm quaternion.*first at index"):
        eigrot.quat_integrate(np.zeros(4), [0.0, 0, 1], 0.1)
    with pytest.raises(ValueError, match=r"quat_integrate: .*'dt'"):
        eigrot.quat_integrate(q, [0.0, 0, 1], np.ones((3, 2)))
    np.testing.assert_allclose(eigrot.quat_integrate(q[0], [0.0, 0, 0], 5.0), q[0], atol=3e-16)
    assert np.isnan(eigrot.quat_integrate(q[0], [0.0, 0, 1], np.nan)).all()
    assert eigrot.quat_integrate(q[0].astype(np.float32), np.float32([0, 0, 1]), 0.5).dtype == \
        np.float32
    assert math.isclose(float(np.linalg.norm(eigrot.quat_integrate(q[0] * 1e300, [1.0, 2, 3],
                                                                     0.1))), 1.0, rel_tol=1e-15)
