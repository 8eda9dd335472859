"""Quaternion algebra and quaternion <-> matrix, against the reference and scipy.

Accuracy target (design brief): float64 results within 1e-15 of the reference
(tests/reference.py, correctly rounded for these operations) and of scipy, on
matrices and canonical quaternions; float32 within 1e-6. Quaternions are
compared after canonicalising the sign, or up to sign where the sign is not
defined (s at rounding level). Any tolerance above 1e-15 says why next to it.
"""

from __future__ import annotations

import math

import eigrot
import numpy as np
import pytest
import reference as ref
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

TOL = 1e-15
PI = math.pi
EPS = float(np.finfo(np.float64).eps)
ONE, I, J, K = np.eye(4)


def sp_from_quat(q):
    return Rotation.from_quat(ref.wxyz_to_xyzw(np.asarray(q, dtype=float)))


def sp_canonical(r):
    return ref.xyzw_to_wxyz(r.as_quat(canonical=True))


def scaled_quats(rng, n):
    """Non-unit quaternions: random directions with norms between 0.05 and 20."""
    return ref.random_quaternions(rng, n) * np.exp(rng.uniform(-3, 3, (n, 1)))


def rowmax(a):
    return np.abs(a).reshape(a.shape[0], -1).max(axis=1)


# ---------------------------------------------------------------------------
# Hamilton product
# ---------------------------------------------------------------------------

@pytest.mark.parametrize(
    "a, b, expected",
    [
        # design.md: i^2 = j^2 = k^2 = -1, ij = k, jk = i, ki = j
        (I, I, -ONE), (J, J, -ONE), (K, K, -ONE),
        (I, J, K), (J, K, I), (K, I, J),
        # and so ji = -k, kj = -i, ik = -j
        (J, I, -K), (K, J, -I), (I, K, -J),
        (ONE, K, K), (I, ONE, I),
    ],
)
def test_multiply_units(a, b, expected):
    np.testing.assert_array_equal(eigrot.quat_multiply(a, b), expected)


def test_multiply_vs_reference(rng):
    p, q = scaled_quats(rng, 300), scaled_quats(rng, 300)
    got = eigrot.quat_multiply(p, q)
    want = ref.apply(ref.quat_multiply, p, q, core=(1, 1))
    scale = np.linalg.norm(p, axis=1) * np.linalg.norm(q, axis=1)
    # relative to |p||q|, the size of the terms being summed
    assert (rowmax(got - want) / scale).max() <= TOL


def test_multiply_vs_scipy(quats, rng):
    q2 = ref.random_quaternions(rng, len(quats))
    got = eigrot.quat_multiply(quats, q2)
    want = ref.xyzw_to_wxyz((sp_from_quat(quats) * sp_from_quat(q2)).as_quat())
    assert ref.quat_equal_up_to_sign(got, want, TOL)


def test_multiply_float32(rng):
    p = scaled_quats(rng, 200).astype(np.float32)
    q = ref.random_quaternions(rng, 200).astype(np.float32)
    got = eigrot.quat_multiply(p, q)
    assert got.dtype == np.float32
    want = ref.apply(ref.quat_multiply, p, q, core=(1, 1))
    scale = np.linalg.norm(p.astype(float), axis=1)
    assert (rowmax(got - want) / scale).max() <= 1e-6


def test_conjugate(rng):
    q = scaled_quats(rng, 50)
    np.testing.assert_array_equal(eigrot.quat_conjugate(q), q * [1, -1, -1, -1])


def test_norm_and_dot(rng, dtype, tol):
    p = scaled_quats(rng, 200).astype(dtype)
    q = scaled_quats(rng, 200).astype(dtype)
    n = eigrot.quat_norm(p)
    assert n.shape == (200,) and n.dtype == dtype
    np.testing.assert_allclose(n, ref.apply(ref.quat_norm, p, core=(1,)), rtol=tol, atol=0)
    d = eigrot.quat_dot(p, q)
    assert d.shape == (200,) and d.dtype == dtype
    want = ref.apply(ref.quat_dot, p, q, core=(1, 1))
    scale = np.linalg.norm(p.astype(float), axis=1) * np.linalg.norm(q.astype(float), axis=1)
    assert (np.abs(d - want) / scale).max() <= tol
    # Pythagorean quadruple 1^2 + 2^2 + 2^2 + 4^2 = 5^2 (exact in any precision)
    assert eigrot.quat_norm(np.array([1, 2, 2, 4], dtype=dtype)) == 5


def test_normalize(rng, dtype, tol):
    q = scaled_quats(rng, 200).astype(dtype)
    u = eigrot.quat_normalize(q)
    assert u.dtype == dtype
    np.testing.assert_allclose(u, ref.apply(ref.quat_normalize, q, core=(1,)), rtol=0, atol=tol)
    np.testing.assert_allclose(np.linalg.norm(u.astype(float), axis=-1), 1, rtol=0, atol=tol)


def test_inverse(rng, dtype, tol):
    q = scaled_quats(rng, 200).astype(dtype)
    inv = eigrot.quat_inverse(q)
    assert inv.dtype == dtype
    want = ref.apply(ref.quat_inverse, q, core=(1,))
    # relative to |q^-1| = 1/|q|
    assert (rowmax(inv - want) / np.linalg.norm(want, axis=1)).max() <= tol


def test_inverse_of_unit_is_conjugate(quats):
    np.testing.assert_allclose(eigrot.quat_inverse(quats), eigrot.quat_conjugate(quats),
                               rtol=0, atol=TOL)


# ---------------------------------------------------------------------------
# rotating vectors
# ---------------------------------------------------------------------------

def test_rotate_right_hand_rule():
    # a quarter turn about z takes x to y (design.md: active, right-hand rule)
    q = [math.cos(math.pi / 4), 0, 0, math.sin(math.pi / 4)]
    np.testing.assert_allclose(eigrot.quat_rotate(q, [1.0, 0, 0]), [0, 1, 0], rtol=0, atol=TOL)
    q = [math.cos(math.pi / 4), math.sin(math.pi / 4), 0, 0]
    np.testing.assert_allclose(eigrot.quat_rotate(q, [0, 1.0, 0]), [0, 0, 1], rtol=0, atol=TOL)


def test_rotate_vs_reference(rng, dtype, tol):
    q = scaled_quats(rng, 200).astype(dtype)
    v = (rng.standard_normal((200, 3)) * np.exp(rng.uniform(-3, 3, (200, 1)))).astype(dtype)
    got = eigrot.quat_rotate(q, v)
    assert got.dtype == dtype
    want = ref.apply(ref.quat_rotate, q, v, core=(1, 1))
    # relative to |v|: a rotation is linear in v
    assert (rowmax(got - want) / np.linalg.norm(v.astype(float), axis=1)).max() <= tol


def test_rotate_vs_scipy(quats, rng):
    v = ref.random_unit_vectors(rng, len(quats))
    got = eigrot.quat_rotate(quats, v)
    # scipy's apply() is itself up to ~5e-16 from the exact rotation (measured
    # against the reference), so the two may differ by a few ulps more than
    # eigrot and the reference do.
    np.testing.assert_allclose(got, sp_from_quat(quats).apply(v), rtol=0, atol=2e-15)


def test_rotate_is_q_v_qinv(rng):
    # the literal definition, with eigrot's own product: [0, v'] = q [0, v] q^-1
    q = scaled_quats(rng, 100)
    v = ref.random_unit_vectors(rng, 100)
    v4 = np.concatenate([np.zeros((100, 1)), v], axis=1)
    lit = eigrot.quat_multiply(eigrot.quat_multiply(q, v4), eigrot.quat_inverse(q))
    # two chained products and an inverse, each a few ulps: 2e-15
    np.testing.assert_allclose(lit[:, 0], 0, rtol=0, atol=2e-15)
    np.testing.assert_allclose(eigrot.quat_rotate(q, v), lit[:, 1:], rtol=0, atol=2e-15)


def test_rotate_matches_matrix(rng, dtype, tol):
    # design.md: quat_to_matrix(q) @ v == quat_rotate(q, v)
    q = scaled_quats(rng, 200).astype(dtype)
    v = ref.random_unit_vectors(rng, 200).astype(dtype)
    mv = np.einsum("nij,nj->ni", eigrot.quat_to_matrix(q).astype(float), v.astype(float))
    # both sides carry their own rounding (~1e-15 each at float64) and the
    # float product M @ v adds a 3-term sum: 2e-15
    np.testing.assert_allclose(eigrot.quat_rotate(q, v), mv, rtol=0, atol=2 * tol)


# ---------------------------------------------------------------------------
# quaternion <-> matrix
# ---------------------------------------------------------------------------

def test_quat_to_matrix_vs_reference_and_scipy(quats):
    got = eigrot.quat_to_matrix(quats)
    assert got.shape == (len(quats), 3, 3) and got.dtype == np.float64
    np.testing.assert_allclose(got, ref.apply(ref.quat_to_matrix, quats, core=(1,)),
                               rtol=0, atol=TOL)
    np.testing.assert_allclose(got, sp_from_quat(quats).as_matrix(), rtol=0, atol=TOL)


def test_quat_to_matrix_nonunit_and_sign(rng):
    # q, -q and 3.7 q are one rotation (design.md: rotation by q v q^-1)
    q = scaled_quats(rng, 200)
    m = eigrot.quat_to_matrix(q)
    np.testing.assert_allclose(m, ref.apply(ref.quat_to_matrix, q, core=(1,)), rtol=0, atol=TOL)
    np.testing.assert_allclose(eigrot.quat_to_matrix(-q), m, rtol=0, atol=TOL)


@pytest.mark.parametrize("scale", [1e-200, 1e-150, 1e150, 1e200])
def test_extreme_scales_are_the_same_rotation(scale, rng):
    # any non-zero q is a rotation: no overflow or underflow in |q|^2 along the way
    q = ref.random_quaternions(rng, 20)
    m = eigrot.quat_to_matrix(q)
    np.testing.assert_allclose(eigrot.quat_to_matrix(scale * q), m, rtol=0, atol=TOL)
    np.testing.assert_allclose(eigrot.quat_normalize(scale * q), q, rtol=0, atol=TOL)
    np.testing.assert_allclose(eigrot.quat_norm(scale * q), scale, rtol=TOL, atol=0)
    v = ref.random_unit_vectors(rng, 20)
    np.testing.assert_allclose(eigrot.quat_rotate(scale * q, v), eigrot.quat_rotate(q, v),
                               rtol=0, atol=TOL)
    np.testing.assert_allclose(eigrot.quat_inverse(scale * q) * scale, eigrot.quat_conjugate(q),
                               rtol=0, atol=TOL)
    for got, want in zip(eigrot.quat_to_axis_angle(scale * q), eigrot.quat_to_axis_angle(q)):
        np.testing.assert_allclose(got, want, rtol=0, atol=2e-15)   # angles up to pi
    axis = ref.random_unit_vectors(rng, 20)
    angle = rng.uniform(-PI, PI, 20)
    np.testing.assert_allclose(eigrot.axis_angle_to_matrix(scale * axis, angle),
                               eigrot.axis_angle_to_matrix(axis, angle), rtol=0, atol=TOL)


def test_quat_to_matrix_float32(quats):
    q = quats.astype(np.float32)
    got = eigrot.quat_to_matrix(q)
    assert got.dtype == np.float32
    np.testing.assert_allclose(got, ref.apply(ref.quat_to_matrix, q, core=(1,)),
                               rtol=0, atol=1e-6)


def test_matrix_to_quat_vs_reference_and_scipy(rotations, quats):
    got = eigrot.matrix_to_quat(rotations)
    assert got.shape == (len(rotations), 4) and got.dtype == np.float64
    # the sign is only meaningful away from half turns; keep the sample so
    assert np.abs(ref.canonical_quats(quats)[:, 0]).min() > 1e-6
    np.testing.assert_allclose(got, ref.apply(ref.matrix_to_quat, rotations, core=(2,)),
                               rtol=0, atol=TOL)
    np.testing.assert_allclose(got, sp_canonical(Rotation.from_matrix(rotations)),
                               rtol=0, atol=TOL)
    np.testing.assert_allclose(got, ref.canonical_quats(quats), rtol=0, atol=TOL)


def test_matrix_to_quat_canonical_sign(rng):
    # design.md "Canonical outputs": s >= 0, whatever the input's sign was
    m = ref.apply(ref.quat_to_matrix, -ref.canonical_quats(ref.random_quaternions(rng, 100)),
                  core=(1,))
    q = eigrot.matrix_to_quat(m)
    assert np.all(q[:, 0] >= 0)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1, rtol=0, atol=TOL)


@pytest.mark.parametrize("m, expected", ref.HALF_TURNS)
def test_matrix_to_quat_half_turns(m, expected):
    got = eigrot.matrix_to_quat(m)
    assert got.shape == (4,)
    np.testing.assert_allclose(got, expected, rtol=0, atol=TOL)
    np.testing.assert_allclose(got, ref.matrix_to_quat(m), rtol=0, atol=TOL)


def test_matrix_to_quat_float32(rotations):
    m = rotations.astype(np.float32)
    got = eigrot.matrix_to_quat(m)
    assert got.dtype == np.float32
    want = ref.apply(ref.matrix_to_quat, m, core=(2,))
    assert ref.quat_equal_up_to_sign(got, want, 1e-6)
    sure = np.abs(want[:, 0]) > 1e-4   # sign decided well above float32 rounding
    np.testing.assert_allclose(got[sure], want[sure], rtol=0, atol=1e-6)


def test_roundtrip_matrix_quat_matrix(rotations):
    back = eigrot.quat_to_matrix(eigrot.matrix_to_quat(rotations))
    np.testing.assert_allclose(back, rotations, rtol=0, atol=TOL)


def test_roundtrip_quat_matrix_quat(quats):
    back = eigrot.matrix_to_quat(eigrot.quat_to_matrix(quats))
    np.testing.assert_allclose(back, ref.canonical_quats(quats), rtol=0, atol=TOL)


def test_roundtrip_hard_cases(hard_cases):
    for label, axis, angle in hard_cases:
        m = ref.axis_angle_to_matrix(axis, angle)
        q = eigrot.matrix_to_quat(m)
        np.testing.assert_allclose(eigrot.quat_to_matrix(q), m, rtol=0, atol=TOL, err_msg=label)
        # at a half turn the sign is set by rounding in m, so compare up to sign
        assert ref.quat_equal_up_to_sign(q, ref.axis_angle_to_quat(axis, angle), TOL), label
        assert q[0] >= 0, label


# ---------------------------------------------------------------------------
# algebraic laws (hypothesis)
# ---------------------------------------------------------------------------

_comp = st.floats(-10, 10, allow_nan=False, allow_infinity=False, allow_subnormal=False)
quaternion = st.tuples(_comp, _comp, _comp, _comp).map(np.array)


def _nonzero(q):
    assume(np.linalg.norm(q) > 1e-3)
    return q


@given(quaternion, quaternion)
def test_law_norm_is_multiplicative(p, q):
    p, q = _nonzero(p), _nonzero(q)
    lhs = eigrot.quat_norm(eigrot.quat_multiply(p, q))
    rhs = eigrot.quat_norm(p) * eigrot.quat_norm(q)
    # each component of pq is a 4-term sum accurate to 2 eps |p||q|, so |pq| is
    # good to ~4 eps relative; the three norms add ~1.5 eps each and the product
    # 0.5 eps: about 9 eps = 2e-15 in all.
    assert lhs == pytest.approx(rhs, rel=2e-15, abs=0)


@given(quaternion, quaternion)
def test_law_conjugate_of_product(p, q):
    lhs = eigrot.quat_conjugate(eigrot.quat_multiply(p, q))
    rhs = eigrot.quat_multiply(eigrot.quat_conjugate(q), eigrot.quat_conjugate(p))
    # the same terms summed in another order: each side within 2 eps |p||q|
    scale = max(np.linalg.norm(p) * np.linalg.norm(q), 1e-300)
    assert np.abs(lhs - rhs).max() <= TOL * scale


@given(quaternion, quaternion)
def test_law_matrix_of_product(p, q):
    p, q = _nonzero(p), _nonzero(q)
    lhs = eigrot.quat_to_matrix(eigrot.quat_multiply(p, q))
    rhs = eigrot.quat_to_matrix(p) @ eigrot.quat_to_matrix(q)
    # R(p) R(q) multiplies two matrices each ~1e-15 off, then rounds a 3-term sum
    # per entry: a few ulps more than one conversion, so 2e-15.
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=2e-15)


@given(quaternion)
def test_law_q_and_minus_q(q):
    q = _nonzero(q)
    np.testing.assert_allclose(eigrot.quat_to_matrix(-q), eigrot.quat_to_matrix(q),
                               rtol=0, atol=TOL)
    np.testing.assert_allclose(eigrot.matrix_to_quat(eigrot.quat_to_matrix(-q)),
                               eigrot.matrix_to_quat(eigrot.quat_to_matrix(q)), rtol=0, atol=TOL)


@given(quaternion)
def test_law_inverse(q):
    q = _nonzero(q)
    inv = eigrot.quat_inverse(q)
    # q^-1 is a few ulps off relative to 1/|q|, then a product: |q||q^-1| = 1,
    # so ~2 eps from the inverse plus ~2 eps from the product: 2e-15.
    np.testing.assert_allclose(eigrot.quat_multiply(q, inv), ONE, rtol=0, atol=2e-15)
    np.testing.assert_allclose(eigrot.quat_multiply(inv, q), ONE, rtol=0, atol=2e-15)


@given(quaternion, quaternion, quaternion)
def test_law_associative(p, q, r):
    lhs = eigrot.quat_multiply(eigrot.quat_multiply(p, q), r)
    rhs = eigrot.quat_multiply(p, eigrot.quat_multiply(q, r))
    # two chained products on each side (~2 eps |p||q||r| each): 1e-15 per side
    scale = max(np.linalg.norm(p) * np.linalg.norm(q) * np.linalg.norm(r), 1e-300)
    assert np.abs(lhs - rhs).max() <= 2e-15 * scale


@given(quaternion, st.tuples(_comp, _comp, _comp).map(np.array))
def test_law_rotation_preserves_length(q, v):
    q = _nonzero(q)
    r = eigrot.quat_rotate(q, v)
    # r is within ~1e-15 |v| of the exact rotation (see test_rotate_vs_reference);
    # the two norms add ~1.5 eps each: 2e-15 relative
    assert np.linalg.norm(r) == pytest.approx(np.linalg.norm(v), rel=2e-15, abs=1e-300)
