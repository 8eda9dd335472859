"""Validation of tests/reference.py against scipy and against the formulas of design.md.

The reference is what the eigrot kernels are judged by, so it is checked here
first: against ``scipy.spatial.transform.Rotation`` wherever scipy has the same
operation, against the hard-coded formulas quoted in design.md (each cited where
it is used), against an 80-bit ``numpy.longdouble`` evaluation where one is
available, and by its own algebraic identities.

Tolerances. float64 has eps = 2.2e-16 (an ulp of 1.0); values of magnitude <= 1
are compared at TOL = 1e-15 (about 4.5 ulps). The reference is correctly rounded
for products, so it is mostly scipy's rounding that the 1e-15 margin absorbs.
Stricter or looser tolerances carry their reason where they are used.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import reference as ref
from scipy.spatial.transform import Rotation

TOL = 1e-15
EPS = np.finfo(np.float64).eps  # 2.22e-16
PI = math.pi

ALL_SEQS = [s for seq in ref.SEQUENCES for s in (seq, seq.upper())]


def sp_from_quat(q):
    """scipy Rotation from scalar-first quaternions (scipy is scalar-last)."""
    q = np.asarray(q, dtype=float)
    return Rotation.from_quat(q[..., [1, 2, 3, 0]])


def sp_as_quat(r):
    """Canonical scalar-first quaternion of a scipy Rotation."""
    return r.as_quat(canonical=True)[..., [3, 0, 1, 2]]


@pytest.fixture
def rng():
    return np.random.default_rng(20240613)


# ---------------------------------------------------------------------------
# Hamilton algebra
# ---------------------------------------------------------------------------

ONE, I, J, K = np.eye(4)


@pytest.mark.parametrize(
    "a, b, expected",
    [
        # design.md "Quaternions": i^2 = j^2 = k^2 = -1, ij = k, jk = i, ki = j
        (I, I, -ONE), (J, J, -ONE), (K, K, -ONE),
        (I, J, K), (J, K, I), (K, I, J),
        # consequences: anticommutation
        (J, I, -K), (K, J, -I), (I, K, -J),
        (ONE, I, I), (J, ONE, J), (ONE, ONE, ONE),
    ],
)
def test_unit_products(a, b, expected):
    np.testing.assert_array_equal(ref.quat_multiply(a, b), expected)


def test_ijk_is_minus_one():
    # Hamilton's defining relation i j k = -1.
    np.testing.assert_array_equal(ref.quat_multiply(ref.quat_multiply(I, J), K), -ONE)


def test_multiply_matches_expanded_formula_longdouble(rng):
    # The textbook expansion of (a1 + b1 i + c1 j + d1 k)(a2 + b2 i + c2 j + d2 k),
    # evaluated in 80-bit long double: the reference is correctly rounded, so the
    # two agree to 1 ulp of the result's magnitude (double rounding).
    L = np.longdouble
    if np.finfo(L).eps > 1e-18:
        pytest.skip("long double is not extended precision here")
    for _ in range(200):
        p = rng.standard_normal(4) * rng.uniform(0.1, 10)
        q = rng.standard_normal(4) * rng.uniform(0.1, 10)
        a1, b1, c1, d1 = (L(x) for x in p)
        a2, b2, c2, d2 = (L(x) for x in q)
        exact = np.array([
            a1 * a2 - b1 * b2 - c1 * c2 - d1 * d2,
            a1 * b2 + b1 * a2 + c1 * d2 - d1 * c2,
            a1 * c2 - b1 * d2 + c1 * a2 + d1 * b2,
            a1 * d2 + b1 * c2 - c1 * b2 + d1 * a2,
        ], dtype=L)
        got = ref.quat_multiply(p, q)
        scale = np.linalg.norm(p) * np.linalg.norm(q)
        assert np.abs(got - exact.astype(float)).max() <= EPS * scale


def test_multiply_is_scipy_composition(rng):
    # scipy: (Rotation(p) * Rotation(q)).apply(v) == p(q v q*)p*, i.e. Hamilton p q.
    p = ref.random_quaternions(rng, 300)
    q = ref.random_quaternions(rng, 300)
    mine = np.array([ref.quat_multiply(a, b) for a, b in zip(p, q)])
    theirs = (sp_from_quat(p) * sp_from_quat(q)).as_quat()[:, [3, 0, 1, 2]]
    assert ref.quat_equal_up_to_sign(mine, theirs, TOL)


def test_multiply_not_commutative():
    p = [0.5, 0.5, 0.5, 0.5]
    q = [0.0, 1.0, 0.0, 0.0]
    assert np.abs(ref.quat_multiply(p, q) - ref.quat_multiply(q, p)).max() > 0.5


def test_conjugate_norm_inverse_dot(rng):
    for _ in range(100):
        q = rng.standard_normal(4) * rng.uniform(0.01, 100)
        np.testing.assert_array_equal(ref.quat_conjugate(q), q * [1, -1, -1, -1])
        assert ref.quat_norm(q) == pytest.approx(np.linalg.norm(q), rel=2 * EPS)
        assert ref.quat_dot(q, q) == pytest.approx(ref.quat_norm(q) ** 2, rel=4 * EPS)
        np.testing.assert_allclose(ref.quat_normalize(q), q / np.linalg.norm(q),
                                   rtol=0, atol=TOL)
        qi = ref.quat_inverse(q)
        # q q^-1 = 1: inverse correctly rounded, then one correctly rounded
        # product: error <= ~2 ulps of 1.
        np.testing.assert_allclose(ref.quat_multiply(q, qi), ONE, rtol=0, atol=TOL)
        np.testing.assert_allclose(ref.quat_multiply(qi, q), ONE, rtol=0, atol=TOL)
    for f in (ref.quat_inverse, ref.quat_normalize):
        with pytest.raises(ValueError):
            f([0.0, 0.0, 0.0, 0.0])


def test_rotate_right_hand_rule():
    # 90 degrees about z takes x to y; about x takes y to z; about y takes z to x
    # (design.md: active, right-hand rule). cos(pi/4)^2 rounding: ~2e-16.
    c = math.cos(PI / 4)
    s = math.sin(PI / 4)
    for axis, v, w in ((3, [1, 0, 0], [0, 1, 0]), (1, [0, 1, 0], [0, 0, 1]),
                       (2, [0, 0, 1], [1, 0, 0])):
        q = np.zeros(4)
        q[0], q[axis] = c, s
        np.testing.assert_allclose(ref.quat_rotate(q, v), w, rtol=0, atol=TOL)


def test_rotate_vs_scipy_apply(rng):
    q = ref.random_quaternions(rng, 300)
    v = rng.standard_normal((300, 3))
    mine = np.array([ref.quat_rotate(a, b) for a, b in zip(q, v)])
    theirs = sp_from_quat(q).apply(v)
    scale = np.maximum(1.0, np.linalg.norm(v, axis=1))[:, None]
    assert (np.abs(mine - theirs) / scale).max() <= TOL


def test_rotate_nonunit_and_sign(rng):
    # q r q^-1 depends only on the rotation: same for 7.3 q and for -q.
    for q in ref.random_quaternions(rng, 50):
        v = rng.standard_normal(3)
        r = ref.quat_rotate(q, v)
        np.testing.assert_allclose(ref.quat_rotate(7.3 * q, v), r, rtol=0, atol=TOL)
        np.testing.assert_array_equal(ref.quat_rotate(-q, v), r)
        # a rotation keeps the length
        assert np.linalg.norm(r) == pytest.approx(np.linalg.norm(v), rel=4 * EPS)


# ---------------------------------------------------------------------------
# quaternion <-> matrix
# ---------------------------------------------------------------------------

def test_quat_to_matrix_vs_scipy(rng):
    q = ref.random_quaternions(rng, 300)
    mine = np.array([ref.quat_to_matrix(x) for x in q])
    np.testing.assert_allclose(mine, sp_from_quat(q).as_matrix(), rtol=0, atol=TOL)


def test_quat_to_matrix_is_the_rotate_operator(rng):
    # design.md: quat_to_matrix(q) @ v == quat_rotate(q, v). The reference matrix
    # is correctly rounded, the float product M @ v adds a 3-term sum's rounding.
    for q in ref.random_quaternions(rng, 100):
        v = rng.standard_normal(3)
        m = ref.quat_to_matrix(q)
        np.testing.assert_allclose(m @ v, ref.quat_rotate(q, v), rtol=0,
                                   atol=TOL * max(1.0, np.linalg.norm(v)))


def test_quat_to_matrix_orthonormal(rng):
    for q in ref.random_quaternions(rng, 100):
        m = ref.quat_to_matrix(q)
        # exact product m^T m: each entry of m is within 0.5 ulp of the truth.
        np.testing.assert_allclose(ref.matmul(m.T, m), np.eye(3), rtol=0, atol=TOL)
        assert np.linalg.det(m) == pytest.approx(1.0, abs=TOL)


def test_bar_itzhack_spectrum(rng):
    # For an exact rotation K = (4 q q^T - I)/3: eigenvalues -1/3 (x3) and 1.
    for q in ref.random_quaternions(rng, 50):
        K = ref.bar_itzhack_K(ref.quat_to_matrix(q))
        np.testing.assert_allclose(K, K.T, rtol=0, atol=0)
        # LAPACK's eigenvalues are backward stable, within a small multiple of
        # n eps ||K|| (||K|| = 1) of the exact ones: up to 1.3e-15 over 3000
        # samples, so 2e-15
        np.testing.assert_allclose(np.linalg.eigvalsh(K), [-1 / 3, -1 / 3, -1 / 3, 1],
                                   rtol=0, atol=2e-15)
        np.testing.assert_allclose(K @ q, q, rtol=0, atol=TOL)


def test_matrix_to_quat_vs_scipy_and_roundtrip(rng):
    q = ref.random_quaternions(rng, 300)
    m = sp_from_quat(q).as_matrix()
    mine = np.array([ref.matrix_to_quat(x) for x in m])
    theirs = sp_as_quat(Rotation.from_matrix(m))
    # the canonical sign is ill-defined only when s is at rounding level
    assert np.all(np.abs(mine[:, 0]) > 1e-6)
    np.testing.assert_allclose(mine, theirs, rtol=0, atol=TOL)
    canon = np.array([ref.quat_canonical(x) for x in q])
    np.testing.assert_allclose(mine, canon, rtol=0, atol=TOL)
    back = np.array([ref.quat_to_matrix(x) for x in mine])
    np.testing.assert_allclose(back, m, rtol=0, atol=TOL)


@pytest.mark.parametrize("m, expected", ref.HALF_TURNS)
def test_matrix_to_quat_exact_half_turns(m, expected):
    q = ref.matrix_to_quat(m)
    np.testing.assert_allclose(q, expected, rtol=0, atol=TOL)
    assert q[0] == 0.0 or q[0] == 1.0


@pytest.mark.parametrize(
    "q, expected",
    [
        ([-0.5, 0.5, -0.5, 0.5], [0.5, -0.5, 0.5, -0.5]),
        ([0.0, -1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]),
        ([0.0, 0.0, -0.6, 0.8], [0.0, 0.0, 0.6, -0.8]),
        ([0.0, 0.0, 0.0, -1.0], [0.0, 0.0, 0.0, 1.0]),
        ([-0.0, 0.0, 0.6, -0.8], [0.0, 0.0, 0.6, -0.8]),
        ([0.8, -0.6, 0.0, 0.0], [0.8, -0.6, 0.0, 0.0]),
    ],
)
def test_quat_canonical_rule(q, expected):
    np.testing.assert_array_equal(ref.quat_canonical(q), expected)


# ---------------------------------------------------------------------------
# elementary matrices
# ---------------------------------------------------------------------------

ANGLES = [0.0, 1e-12, 0.3, -1.2, PI / 2, -PI / 2, 2.5, PI, -PI, 4.0]


@pytest.mark.parametrize("t", ANGLES)
def test_elementary_entries_from_design(t):
    # design.md "Elementary matrices": R_x(t) = [[1,0,0],[0,c,-s],[0,s,c]] and
    # M_x(t) = R_x(t)^T = [[1,0,0],[0,c,s],[0,-s,c]].
    c, s = math.cos(t), math.sin(t)
    np.testing.assert_array_equal(ref.R_x(t), [[1, 0, 0], [0, c, -s], [0, s, c]])
    np.testing.assert_array_equal(ref.M_x(t), [[1, 0, 0], [0, c, s], [0, -s, c]])
    for a in "xyz":
        np.testing.assert_array_equal(ref.elementary(a, t, passive=True),
                                      ref.elementary(a, t).T)
        # scipy's single-axis rotation is the active elementary matrix
        np.testing.assert_allclose(ref.elementary(a, t),
                                   Rotation.from_euler(a, t).as_matrix(), rtol=0, atol=TOL)


def test_elementary_right_hand_rule():
    # R_x takes y to z, R_y takes z to x, R_z takes x to y (a quarter turn).
    e = np.eye(3)
    for f, v, w in ((ref.R_x, e[1], e[2]), (ref.R_y, e[2], e[0]), (ref.R_z, e[0], e[1])):
        np.testing.assert_allclose(f(PI / 2) @ v, w, rtol=0, atol=TOL)
        np.testing.assert_allclose(f(-PI / 2) @ w, v, rtol=0, atol=TOL)


# ---------------------------------------------------------------------------
# Euler angles
# ---------------------------------------------------------------------------

def _euler_angle_sets(rng, n):
    special = [0.0, PI / 2, -PI / 2, PI, -PI, 1e-9, PI - 1e-9]
    grid = [[a, b, c] for a in special[:4] for b in special for c in special[2:5]]
    return np.vstack([rng.uniform(-PI, PI, (n, 3)), rng.uniform(-7, 7, (n // 2, 3)), grid])


@pytest.mark.parametrize("seq", ALL_SEQS)
def test_euler_vs_scipy(seq, rng):
    # design.md: euler_to_matrix(a, seq) equals Rotation.from_euler(seq, a).as_matrix()
    # for all 12 sequences, intrinsic (upper) and extrinsic (lower).
    a = _euler_angle_sets(rng, 60)
    mine = np.array([ref.euler_to_matrix(x, seq) for x in a])
    np.testing.assert_allclose(mine, Rotation.from_euler(seq, a).as_matrix(), rtol=0, atol=TOL)


@pytest.mark.parametrize("seq", ALL_SEQS)
def test_euler_passive_is_transpose_and_product(seq, rng):
    for x in rng.uniform(-PI, PI, (20, 3)):
        m = ref.euler_to_matrix(x, seq)
        p = ref.euler_to_matrix(x, seq, passive=True)
        np.testing.assert_array_equal(p, m.T)
        # and it is the product of the passive elementary matrices, reversed
        a = seq.lower()
        mats = [ref.elementary(a[i], x[i], passive=True) for i in range(3)]
        prod = ref.matmul(*mats[::-1]) if seq.isupper() else ref.matmul(*mats)
        np.testing.assert_array_equal(p, prod)


@pytest.mark.parametrize("seq", ref.SEQUENCES)
def test_intrinsic_is_reversed_extrinsic(seq, rng):
    # scipy's documented rule: intrinsic "XYZ" (a, b, c) == extrinsic "zyx" (c, b, a).
    for x in rng.uniform(-PI, PI, (20, 3)):
        np.testing.assert_array_equal(ref.euler_to_matrix(x, seq.upper()),
                                      ref.euler_to_matrix(x[::-1], seq[::-1]))


def test_intrinsic_differs_from_extrinsic():
    x = [0.3, 0.5, 0.7]
    assert np.abs(ref.euler_to_matrix(x, "XYZ") - ref.euler_to_matrix(x, "xyz")).max() > 0.1


@pytest.mark.parametrize("bad", ["xxy", "xyy", "xYz", "xy", "abc", "xyzx"])
def test_euler_bad_sequence(bad):
    with pytest.raises(ValueError):
        ref.euler_to_matrix([0.1, 0.2, 0.3], bad)


# ---------------------------------------------------------------------------
# omega-phi-kappa
# ---------------------------------------------------------------------------

def _opk_sets(rng):
    return np.vstack([rng.uniform(-PI, PI, (200, 3)),
                      [[0, 0, 0], [PI / 2, PI / 2, PI / 2], [0.1, -PI / 2, 2.0], [PI, 0, -PI]]])


def test_opk_wolf_entries(rng):
    # design.md, quoting Wolf, "Elements of Photogrammetry": m31 = sin(phi),
    # m32 = -sin(omega) cos(phi), m33 = cos(omega) cos(phi),
    # m11 = cos(phi) cos(kappa), m21 = -cos(phi) sin(kappa). These entries are
    # single products of sines and cosines, so the reference (exact product of the
    # passive elementary matrices, rounded once) reproduces them bit for bit.
    for omega, phi, kappa in _opk_sets(rng):
        m = ref.opk_to_matrix([omega, phi, kappa])
        so, co = math.sin(omega), math.cos(omega)
        sp, cp = math.sin(phi), math.cos(phi)
        sk, ck = math.sin(kappa), math.cos(kappa)
        assert m[2, 0] == sp
        assert m[2, 1] == -so * cp
        assert m[2, 2] == co * cp
        assert m[0, 0] == cp * ck
        assert m[1, 0] == -cp * sk


def test_opk_remaining_entries_longdouble(rng):
    # The other four entries of the same matrix, as printed e.g. by B. A. Dewitt,
    # "Initial approximations for the three-dimensional conformal coordinate
    # transformation", Photogramm. Eng. Remote Sens. 1996, eq. (3), which uses
    # Wolf's matrix: m12 = sin w sin p cos k + cos w sin k,
    # m13 = -cos w sin p cos k + sin w sin k, m22 = -sin w sin p sin k + cos w cos k,
    # m23 = cos w sin p sin k + sin w cos k. Evaluated in long double so that
    # only the reference's own rounding is measured.
    L = np.longdouble
    for omega, phi, kappa in _opk_sets(rng):
        m = ref.opk_to_matrix([omega, phi, kappa])
        w, p, k = L(omega), L(phi), L(kappa)
        sw, cw, sp, sk, ck = np.sin(w), np.cos(w), np.sin(p), np.sin(k), np.cos(k)
        expected = {
            (0, 1): sw * sp * ck + cw * sk,
            (0, 2): -cw * sp * ck + sw * sk,
            (1, 1): -sw * sp * sk + cw * ck,
            (1, 2): cw * sp * sk + sw * ck,
        }
        for (i, j), e in expected.items():
            assert abs(m[i, j] - float(e)) <= TOL


def test_opk_is_passive_XYZ(rng):
    # design.md: opk_to_matrix == euler_to_matrix([omega, phi, kappa], "XYZ", passive=True)
    for x in _opk_sets(rng):
        m = ref.opk_to_matrix(x)
        np.testing.assert_array_equal(m, ref.euler_to_matrix(x, "XYZ", passive=True))
    a = _opk_sets(rng)
    mine = np.array([ref.opk_to_matrix(x) for x in a])
    theirs = np.swapaxes(Rotation.from_euler("XYZ", a).as_matrix(), -1, -2)
    np.testing.assert_allclose(mine, theirs, rtol=0, atol=TOL)


def test_opk_omega_rotates_axes_not_vectors():
    # Passive: M_x(omega) expresses a fixed vector in axes turned by +omega, so the
    # y axis, seen from axes turned a quarter turn about x, lies along -z'.
    m = ref.opk_to_matrix([PI / 2, 0.0, 0.0])
    np.testing.assert_allclose(m @ [0.0, 1.0, 0.0], [0.0, 0.0, -1.0], rtol=0, atol=TOL)


# ---------------------------------------------------------------------------
# axis-angle and rotation vectors
# ---------------------------------------------------------------------------

def test_axis_frame_is_right_handed_orthonormal(rng):
    for v in rng.standard_normal((100, 3)) * rng.uniform(0.01, 100, (100, 1)):
        F = ref.axis_frame(v)
        np.testing.assert_allclose(F @ F.T, np.eye(3), rtol=0, atol=TOL)
        assert np.linalg.det(F) == pytest.approx(1.0, abs=TOL)
        np.testing.assert_allclose(F @ (v / np.linalg.norm(v)), [1, 0, 0], rtol=0, atol=TOL)


def test_axis_angle_vs_scipy(rng):
    # scipy has no axis-angle constructor; its rotation vector is axis * angle.
    # Angles in [-pi, pi]: beyond that scipy's own from_rotvec loses ~1e-15.
    axis = ref.random_unit_vectors(rng, 300)
    angle = rng.uniform(-PI, PI, 300)
    mine = np.array([ref.axis_angle_to_matrix(a, t) for a, t in zip(axis, angle)])
    theirs = Rotation.from_rotvec(axis * angle[:, None]).as_matrix()
    np.testing.assert_allclose(mine, theirs, rtol=0, atol=TOL)
    mine_q = np.array([ref.axis_angle_to_quat(a, t) for a, t in zip(axis, angle)])
    np.testing.assert_allclose(mine_q, sp_as_quat(Rotation.from_rotvec(axis * angle[:, None])),
                               rtol=0, atol=TOL)


def test_axis_angle_frame_route_equals_quaternion_route(rng):
    # Two independent constructions inside the reference: the change of basis
    # M_axis^T R_x M_axis and the Hamilton products of [cos t/2, sin t/2 a].
    axis = rng.standard_normal((200, 3)) * rng.uniform(0.1, 10, (200, 1))
    angle = rng.uniform(-2 * PI, 2 * PI, 200)
    for a, t in zip(axis, angle):
        np.testing.assert_allclose(ref.axis_angle_to_matrix(a, t),
                                   ref.quat_to_matrix(ref.axis_angle_to_quat(a, t)),
                                   rtol=0, atol=TOL)


@pytest.mark.parametrize("t", [1e-12, 1e-8, 1e-4])
def test_axis_angle_small_angle_relative_accuracy(t, rng):
    # The skew part (M - M^T)/2 = sin(t) [a]_x must keep relative accuracy, or
    # tiny angles could not be recovered; 2 sin^2(t/2) stands in for 1 - cos t.
    for a in ref.random_unit_vectors(rng, 50):
        m = ref.axis_angle_to_matrix(a, t)
        skew = 0.5 * (m - m.T)
        s = math.sin(t)
        expected = s * np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
        assert np.abs(skew - expected).max() <= 4 * EPS * t
        # symmetric part h (a a^T - I): off the diagonal it is accurate relative to
        # the entries h a_i a_j +- s a_k that carry it; the diagonal
        # 1 - h (1 - a_i^2) is stored to an absolute half ulp.
        h = 2 * math.sin(t / 2) ** 2
        off = ~np.eye(3, dtype=bool)
        sym = 0.5 * (m + m.T)
        assert np.abs(sym - h * np.outer(a, a))[off].max() <= 4 * EPS * (s + h)
        np.testing.assert_allclose(np.diag(m), 1 - h * (1 - a * a), rtol=0, atol=EPS)


def test_axis_angle_properties(rng):
    for a in rng.standard_normal((50, 3)):
        t = rng.uniform(-PI, PI)
        m = ref.axis_angle_to_matrix(a, t)
        np.testing.assert_allclose(m @ a, a, rtol=0, atol=TOL * np.linalg.norm(a))
        # non-unit axis: only its direction matters
        np.testing.assert_allclose(ref.axis_angle_to_matrix(a / np.linalg.norm(a), t), m,
                                   rtol=0, atol=TOL)
        np.testing.assert_array_equal(ref.axis_angle_to_matrix(a, -t), m.T)
        np.testing.assert_allclose(ref.axis_angle_to_matrix(-a, t), m.T, rtol=0, atol=TOL)
    np.testing.assert_array_equal(ref.axis_angle_to_matrix([0, 0, 0], 0.0), np.eye(3))
    with pytest.raises(ValueError):
        ref.axis_angle_to_matrix([0, 0, 0], 0.1)
    # the coordinate axes give the elementary matrices
    for e, f in zip(np.eye(3), (ref.R_x, ref.R_y, ref.R_z)):
        for t in ANGLES:
            np.testing.assert_allclose(ref.axis_angle_to_matrix(e, t), f(t), rtol=0, atol=TOL)


def test_matrix_to_axis_angle_recovers(rng):
    axis = ref.random_unit_vectors(rng, 200)
    angle = rng.uniform(1e-3, PI - 1e-3, 200)
    for a, t in zip(axis, angle):
        a2, t2 = ref.matrix_to_axis_angle(ref.axis_angle_to_matrix(a, t))
        # angle below pi: an ulp of pi is 4.4e-16, and 2 atan2 doubles the
        # quaternion's rounding -> a few ulps.
        assert abs(t2 - t) <= 4 * EPS * max(t, 1.0)
        np.testing.assert_allclose(a2, a, rtol=0, atol=TOL)


@pytest.mark.parametrize("t", [1e-12, 1e-10, 1e-8, 1e-6, 1e-3, 1.0, PI - 1e-8, PI])
def test_matrix_to_axis_angle_relative_angle_accuracy(t, rng):
    for a in ref.random_unit_vectors(rng, 20):
        a2, t2 = ref.matrix_to_axis_angle(ref.axis_angle_to_matrix(a, t))
        assert abs(t2 - t) <= 1e-14 * t
        if t < PI:
            np.testing.assert_allclose(a2, a, rtol=0, atol=1e-14)
        else:
            assert ref.quat_equal_up_to_sign(np.r_[0, a2], np.r_[0, a], 1e-14)


def test_axis_angle_canonical_outputs(rng):
    axis, angle = ref.matrix_to_axis_angle(np.eye(3))
    np.testing.assert_array_equal(axis, [1, 0, 0])
    assert angle == 0.0
    axis, angle = ref.quat_to_axis_angle([-2.0, 0, 0, 0])
    np.testing.assert_array_equal(axis, [1, 0, 0])
    assert angle == 0.0
    for q in ref.random_quaternions(rng, 200):
        axis, angle = ref.quat_to_axis_angle(q)
        assert 0.0 <= angle <= PI
        assert np.linalg.norm(axis) == pytest.approx(1.0, abs=TOL)
    # an input angle above pi comes back as 2 pi - angle about -axis
    axis, angle = ref.matrix_to_axis_angle(ref.axis_angle_to_matrix([0, 0, 1], 4.0))
    assert angle == pytest.approx(2 * PI - 4.0, abs=4 * EPS)
    np.testing.assert_allclose(axis, [0, 0, -1], rtol=0, atol=TOL)


def test_rotvec_vs_scipy(rng):
    axis = ref.random_unit_vectors(rng, 300)
    rv = axis * rng.uniform(0, PI - 1e-3, (300, 1))
    mine = np.array([ref.rotvec_to_matrix(v) for v in rv])
    np.testing.assert_allclose(mine, Rotation.from_rotvec(rv).as_matrix(), rtol=0, atol=TOL)
    mine_q = np.array([ref.rotvec_to_quat(v) for v in rv])
    np.testing.assert_allclose(mine_q, sp_as_quat(Rotation.from_rotvec(rv)), rtol=0, atol=TOL)
    # rotation vectors have magnitude up to pi, whose ulp is 4.4e-16; the angle
    # 2 atan2(|v|, s) also doubles the quaternion's rounding: each side is within
    # ~2 ulps(pi), so they agree to 2e-15.
    back = np.array([ref.matrix_to_rotvec(m) for m in mine])
    np.testing.assert_allclose(back, Rotation.from_matrix(mine).as_rotvec(), rtol=0, atol=2e-15)
    np.testing.assert_allclose(back, rv, rtol=0, atol=2e-15)
    q = ref.random_quaternions(rng, 300)
    np.testing.assert_allclose(np.array([ref.quat_to_rotvec(x) for x in q]),
                               sp_from_quat(q).as_rotvec(), rtol=0, atol=2e-15)
    np.testing.assert_array_equal(ref.rotvec_to_matrix([0, 0, 0]), np.eye(3))
    np.testing.assert_array_equal(ref.rotvec_to_quat([0, 0, 0]), [1, 0, 0, 0])
    np.testing.assert_array_equal(ref.matrix_to_rotvec(np.eye(3)), [0, 0, 0])


# ---------------------------------------------------------------------------
# accuracy against 80-bit long double
# ---------------------------------------------------------------------------

LD = np.longdouble
needs_ld = pytest.mark.skipif(np.finfo(np.longdouble).eps > 1e-18,
                              reason="long double is not extended precision here")


@needs_ld
@pytest.mark.parametrize("seq", ALL_SEQS)
def test_euler_accuracy_longdouble(seq, rng):
    # The reference's only roundings are sin/cos (< 1 ulp each) and the final one,
    # so it is within ~2 ulps of the true product (scipy, via quaternions, is not
    # always: that is what the 1e-15 margin above absorbs).
    for x in rng.uniform(-PI, PI, (30, 3)):
        t = ref.euler_to_matrix_longdouble(x, seq)
        assert np.abs(ref.euler_to_matrix(x, seq) - t).max() <= 2 * EPS


@needs_ld
def test_quaternion_and_axis_angle_accuracy_longdouble(rng):
    for q in ref.random_quaternions(rng, 100):
        w, x, y, z = (LD(v) for v in q)
        n = w * w + x * x + y * y + z * z
        t = np.array([
            [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
        ]) / n
        # correctly rounded: half an ulp, plus the long double's own error
        m = ref.quat_to_matrix(q)
        assert np.abs(m - t).max() <= EPS / 2 * 1.01
        # matrix -> quaternion: eigh, one exact power step, normalisation
        qq = ref.matrix_to_quat(m)
        tq = np.array(ref.quat_canonical(q), dtype=LD)
        assert np.abs(qq - tq).max() <= 2 * EPS
    for _ in range(100):
        a = rng.standard_normal(3)
        ang = rng.uniform(-2 * PI, 2 * PI)
        u = np.array(a, dtype=LD)
        u = u / np.sqrt((u * u).sum())
        Kx = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]], dtype=LD)
        t = np.eye(3, dtype=LD) + np.sin(LD(ang)) * Kx + (1 - np.cos(LD(ang))) * (Kx @ Kx)
        # rounding of sin, 2 sin^2(t/2) and 1/|axis| (~1-3 ulps each) plus once at the end
        assert np.abs(ref.axis_angle_to_matrix(a, ang) - t).max() <= 3 * EPS


# ---------------------------------------------------------------------------
# test helpers
# ---------------------------------------------------------------------------

def test_random_rotations_are_uniform_and_seeded():
    q = ref.random_quaternions(np.random.default_rng(7), 4000)
    np.testing.assert_array_equal(q, ref.random_quaternions(np.random.default_rng(7), 4000))
    assert not np.array_equal(q, ref.random_quaternions(np.random.default_rng(8), 4000))
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, rtol=0, atol=TOL)
    m = sp_from_quat(q).as_matrix()
    # Haar measure on SO(3): E[R] = 0, entries have variance 1/3; 4000 samples
    # give a standard error of 0.009 on each mean -> 5 sigma = 0.046.
    assert np.abs(m.mean(axis=0)).max() < 0.046
    # rotation angle has density (1 - cos t)/pi: P(t <= pi/2) = (pi/2 - 1)/pi
    angle = 2 * np.arccos(np.minimum(np.abs(q[:, 0]), 1.0))
    p = (PI / 2 - 1) / PI
    assert abs((angle <= PI / 2).mean() - p) < 5 * math.sqrt(p * (1 - p) / 4000)
    ms = ref.random_rotations(np.random.default_rng(7), 10)
    np.testing.assert_allclose(ms, m[:10], rtol=0, atol=TOL)
    v = ref.random_unit_vectors(np.random.default_rng(7), 100)
    np.testing.assert_allclose(np.linalg.norm(v, axis=1), 1.0, rtol=0, atol=TOL)


def test_rotation_distance(rng):
    assert ref.rotation_distance(ref.R_x(0.3), np.eye(3)) == pytest.approx(0.3, abs=TOL)
    for t in (1e-12, 1e-8, 1e-3, 1.0, 3.0, PI):
        a = ref.random_unit_vectors(rng, 1)[0]
        # from the identity, small angles keep their relative accuracy (the
        # off-diagonal entries sin(t) a_k do; acos of the trace would not)
        d = ref.rotation_distance(np.eye(3), ref.axis_angle_to_matrix(a, t))
        assert d == pytest.approx(t, rel=1e-14, abs=0)
        # between two general rotations the entries' absolute rounding (~1e-16)
        # bounds what any distance can resolve
        m1 = ref.random_rotations(rng, 1)[0]
        m2 = ref.matmul(m1, ref.axis_angle_to_matrix(a, t))
        d = ref.rotation_distance(m1, m2)
        assert d == pytest.approx(t, rel=1e-14, abs=2 * TOL)
        assert ref.rotation_distance(m2, m1) == pytest.approx(d, rel=1e-14, abs=TOL)
    batch = ref.random_rotations(rng, 4)
    assert ref.rotation_distance(batch, batch).shape == (4,)
    np.testing.assert_allclose(ref.rotation_distance(batch, batch), 0.0, rtol=0, atol=TOL)
    # near a half turn (where asin of the Frobenius distance would lose half the
    # digits) the angle is still good to rounding
    for t in (PI - 1e-6, PI - 1e-9, PI):
        m = ref.axis_angle_to_matrix(ref.random_unit_vectors(rng, 1)[0], t)
        assert ref.rotation_distance(batch[0], ref.matmul(batch[0], m)) == pytest.approx(
            t, rel=0, abs=4 * TOL)


def test_quat_equality_up_to_sign(rng):
    q = ref.random_quaternions(rng, 10)
    assert ref.quat_equal_up_to_sign(q, -q, 0.0)
    assert ref.quat_equal_up_to_sign(q, q, 0.0)
    assert not ref.quat_equal_up_to_sign(q, q + 1e-12, 1e-13)
    mixed = q.copy()
    mixed[::2] *= -1
    assert ref.quat_equal_up_to_sign(q, mixed, 0.0)
    assert not ref.quat_equal_up_to_sign(q, np.roll(q, 1, axis=0), 0.1)


def test_nearest_rotation(rng):
    for m in ref.random_rotations(rng, 20):
        # SVD of an exact rotation reproduces it to a few ulps (LAPACK backward error)
        np.testing.assert_allclose(ref.nearest_rotation(m), m, rtol=0, atol=2e-15)
        noisy = m + 1e-3 * rng.standard_normal((3, 3))
        r = ref.nearest_rotation(noisy)
        # U V^T: orthonormal as far as both SVD factors are, each to ~n eps
        # (up to 3.2e-15 over 20000 samples); det adds LU rounding
        np.testing.assert_allclose(r.T @ r, np.eye(3), rtol=0, atol=4e-15)
        assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-14)
        # nearer to the input than nearby rotations
        d0 = np.linalg.norm(r - noisy)
        for _ in range(5):
            other = r @ ref.axis_angle_to_matrix(rng.standard_normal(3), 1e-4)
            assert np.linalg.norm(other - noisy) > d0
    # a reflection-like input: the nearest *rotation*, not the nearest orthogonal matrix
    np.testing.assert_allclose(ref.nearest_rotation(np.diag([1.0, 1.0, -0.5])), np.eye(3),
                               rtol=0, atol=2e-15)


def test_hard_cases_cover_the_list(rng):
    cases = ref.hard_axis_angles(rng, n_random_axes=3)
    labels = [c[0] for c in cases]
    assert "identity" in labels
    for ax in ("x", "y", "z", "rand0", "rand1", "rand2"):
        for t in ("1e-12", "1e-8", "pi-1e-8", "pi"):
            assert f"{ax}-{t}" in labels
    angles = {c[2] for c in cases}
    assert {0.0, 1e-12, 1e-8, PI - 1e-8, PI} == angles
