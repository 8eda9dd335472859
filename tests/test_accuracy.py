"""Accuracy regression tests (issue #14): max errors against the mpmath
references of tests/reference_accuracy.py on seeded samples, with bounds
below what the previous kernels reached on the same samples (each bound
says both numbers), so that a regression fails.

The inputs are built from the definitions (reference_accuracy), never by
eigrot; the errors are measured in mpmath from the exact binary values.
"""

from __future__ import annotations

import numpy as np
import pytest

mp = pytest.importorskip("mpmath")

import eigrot  # noqa: E402
import reference_accuracy as ref  # noqa: E402

N = 1200


def _rand_quats(rng, n, angles=None):
    """Unit quaternions (canonical sign not imposed), uniformly random, or
    with the given rotation angles about random axes."""
    if angles is None:
        q = rng.standard_normal((n, 4))
        return q / np.linalg.norm(q, axis=1)[:, None]
    u = rng.standard_normal((n, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    return np.concatenate([np.cos(angles / 2)[:, None], np.sin(angles / 2)[:, None] * u], axis=1)


def _matrices(q):
    """The rotation matrices of q rounded to float64 (reference, not eigrot)."""
    return np.array([ref.to_float(ref.quat_to_matrix(a)) for a in q])


def _quat_err(out, rq, relvec=False):
    """Max abs entry error of out against the mpf quaternion rq (q ~ -q);
    relvec: the vector part's error relative to its norm."""
    with mp.workdps(ref.DPS):
        o = [mp.mpf(float(a)) for a in out]
        if sum(a * b for a, b in zip(o, rq)) < 0:
            o = [-a for a in o]
        if relvec:
            d = mp.sqrt(sum((a - b) ** 2 for a, b in zip(o[1:], rq[1:])))
            return float(d / mp.sqrt(sum(b * b for b in rq[1:])))
        return float(max(abs(a - b) for a, b in zip(o, rq)))


def _max_matrix_quat_err(m, relvec=False):
    out = eigrot.matrix_to_quat(m)
    return max(
        _quat_err(o, ref.rotation_quat(ref.nearest_rotation(a, steps=2)), relvec)
        for o, a in zip(out, m)
    )


def test_matrix_to_quat_random():
    # Markley's one-square-root form: 1.5e-16 (was 3.0e-16 with the
    # normalised Shepperd quaternion on these samples)
    m = _matrices(_rand_quats(np.random.default_rng([14, 1]), N))
    assert _max_matrix_quat_err(m) < 2.2e-16


def test_matrix_to_quat_near_identity():
    # vector part relative to its norm: 2.4e-16 (was 5.4e-16)
    rng = np.random.default_rng([14, 2])
    m = _matrices(_rand_quats(rng, N, 10.0 ** rng.uniform(-15, -1, N)))
    assert _max_matrix_quat_err(m, relvec=True) < 3.2e-16


def _rotvec_err(out, m):
    axis, angle = ref.quat_axis_angle(ref.matrix_quat(m))
    with mp.workdps(ref.DPS):
        r = [a * angle for a in axis]
        o = [mp.mpf(float(a)) for a in out]
        d = min(
            mp.sqrt(sum((a - b) ** 2 for a, b in zip(o, r))),
            mp.sqrt(sum((a + b) ** 2 for a, b in zip(o, r))),
        )
        return float(d / angle)


def test_matrix_to_rotvec_near_half_turn_example():
    # issue #14's example: rotvec_to_matrix([-0.8845664818406376,
    # -2.379542505413351, -1.8506550205870937]) at commit 434aff3 (its
    # entries below); relative error 2.0e-16 (was 3.4e-16; scipy 9.2e-17)
    m = np.array(
        [
            [-0.841440886787805, 0.42653453104395345, 0.3317311077798807],
            [0.42653453104388406, 0.14740617859903135, 0.8923786821400452],
            [0.33173110777996995, 0.8923786821400121, -0.3059652918112262],
        ]
    )
    assert _rotvec_err(eigrot.matrix_to_rotvec(m), m) < 2.6e-16


SEVEN_DIGITS = np.array(
    [
        [-0.8974359, -0.2564103, 0.3589744],
        [0.3589744, -0.8974359, 0.2564103],
        [0.2564103, 0.3589744, 0.8974359],
    ]
)


def test_matrix_to_quat_nearest_rotation_issue_example():
    # issue #14: the rotation with quaternion [1, 1, 1, 6] / sqrt(39) rounded
    # to 7 digits. The nearest rotation (scipy's answer) is 6.0e-8 rad from
    # the exact one; the quaternion was 7.2e-8 rad from it (1.2e-8 from the
    # nearest rotation), and is now the nearest rotation's to rounding.
    rq = ref.matrix_quat(SEVEN_DIGITS)
    exact = [1, 1, 1, 6] / np.sqrt(39.0)
    assert ref.quat_distance(rq, exact) == pytest.approx(5.9956e-8, rel=1e-4)
    assert ref.quat_distance(rq, eigrot.matrix_to_quat(SEVEN_DIGITS)) < 1e-15
    axis, angle = eigrot.matrix_to_axis_angle(SEVEN_DIGITS)
    ra, rang = ref.quat_axis_angle(rq)
    assert abs(float(rang) - angle) < 1e-15
    np.testing.assert_allclose(axis, ref.to_float(ra), rtol=0, atol=1e-15)
    np.testing.assert_allclose(
        eigrot.matrix_to_rotvec(SEVEN_DIGITS), ref.to_float(ra) * float(rang), rtol=0, atol=1e-15
    )


@pytest.mark.parametrize("digits", [5, 7, 9, 12])
def test_matrix_to_quat_nearest_rotation_rounded(digits):
    # random rotations rounded to a few digits (accepted, deviation up to
    # ~1e-5): the nearest rotation's quaternion to rounding (the plain
    # Shepperd quaternion of the rounded matrix was up to ~1e-(digits) off)
    q = _rand_quats(np.random.default_rng([14, 3, digits]), 200)
    m = np.round(_matrices(q), digits)
    out = eigrot.matrix_to_quat(m)
    err = max(ref.quat_distance(ref.matrix_quat(a), o) for a, o in zip(m, out))
    assert err < 1e-15


def _max_rotate_err(q, v):
    out = eigrot.quat_rotate(q, v)
    return max(
        float(np.linalg.norm(o - ref.rotate(a, b)) / np.linalg.norm(b))
        for o, a, b in zip(out, q, v)
    )


def test_quat_rotate_random():
    # R(q) v from n R / 2, scaled once: 4.1e-16 (was 6.5e-16 by
    # v + 2 s (u x v) + 2 u x (u x v))
    rng = np.random.default_rng([14, 4])
    q = _rand_quats(rng, N) * rng.choice([-1.0, 1.0], N)[:, None]
    v = rng.standard_normal((N, 3))
    assert _max_rotate_err(q, v) < 5.0e-16


def test_quat_rotate_near_identity_and_non_unit():
    # within 60 degrees of the identity v + (R - I) v: 9.0e-17 near identity
    # (7.9e-17 before; R v alone would give ~3.4e-16); non-unit q: 5.1e-16
    # (was 7.8e-16)
    rng = np.random.default_rng([14, 5])
    q = _rand_quats(rng, N, 10.0 ** rng.uniform(-15, -1, N))
    v = rng.standard_normal((N, 3))
    assert _max_rotate_err(q, v) < 1.0e-16
    q = _rand_quats(rng, N) * (10.0 ** rng.uniform(-3, 3, N))[:, None]
    assert _max_rotate_err(q, v) < 5.5e-16


def _max_quat_err(out, refs, relvec=False):
    return max(_quat_err(o, r, relvec) for o, r in zip(out, refs))


def test_axis_angle_to_quat():
    # sincos of the half angle and the near-unit axis scaled without a
    # square root: random 1.6e-16 (was 3.2e-16), near a half turn 1.5e-16
    # (was 4.4e-16)
    rng = np.random.default_rng([14, 6])
    u = rng.standard_normal((N, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    for t, bound in [
        (rng.uniform(-np.pi, np.pi, N), 2.2e-16),
        (np.pi - 10.0 ** rng.uniform(-15, -1, N), 2.2e-16),
    ]:
        refs = [ref.axis_angle_quat(a, b) for a, b in zip(u, t)]
        assert _max_quat_err(eigrot.axis_angle_to_quat(u, t), refs) < bound


def test_matrices_near_identity():
    # diagonal entries within 1/2 of 1 as 1 - 2 (y^2 + z^2) / n: near
    # identity 1.4e-17 and 2.8e-17 (were 3.3e-16 both) for quat_to_matrix and
    # axis_angle_to_matrix
    rng = np.random.default_rng([14, 7])
    t = 10.0 ** rng.uniform(-15, -1, N)
    q = _rand_quats(rng, N, t)
    err = max(
        float(np.max(np.abs(o - ref.to_float(ref.quat_to_matrix(a)))))
        for o, a in zip(eigrot.quat_to_matrix(q), q)
    )
    assert err < 1.0e-16
    u = q[:, 1:] / np.linalg.norm(q[:, 1:], axis=1)[:, None]
    out = eigrot.axis_angle_to_matrix(u, t)
    err = max(
        float(np.max(np.abs(o - ref.to_float(ref.quat_to_matrix(ref.axis_angle_quat(a, b))))))
        for o, a, b in zip(out, u, t)
    )
    assert err < 1.0e-16


@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "yzy"])
def test_matrix_to_euler_nearest_rotation_rounded(seq):
    # matrices rounded to 7 digits: the angles reproduce the nearest rotation
    # to rounding (~5e-16; they reproduced the rounded matrix's own nearby
    # rotation, 7.6-8.9e-8 from the nearest one on such samples)
    import reference as exact

    q = _rand_quats(np.random.default_rng([14, 8]), 150)
    m = np.round(_matrices(q), 7)
    out = eigrot.matrix_to_euler(m, seq, gimbal="ignore")
    err = max(
        float(np.max(np.abs(exact.euler_to_matrix(a, seq) - ref.to_float(ref.nearest_rotation(b)))))
        for a, b in zip(out, m)
    )
    assert err < 2e-15
    out = eigrot.matrix_to_opk(m, gimbal="ignore")
    err = max(
        float(np.max(np.abs(exact.opk_to_matrix(a) - ref.to_float(ref.nearest_rotation(b)))))
        for a, b in zip(out, m)
    )
    assert err < 2e-15


@pytest.mark.skipif(np.finfo(np.longdouble).eps >= np.finfo(np.float64).eps,
                    reason="needs a long double wider than float64")
@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "yzy"])
def test_matrix_to_euler_other_angle_makes_up_for_direct_rounding(seq):
    # The other outer angle is computed from the sine and cosine of the direct
    # one as returned, so the direct angle's rounding is made up for: 99 % of
    # random rotations reproduce to 0.50 eps here (the angles' own rounding).
    # When both were rounded independently (the other from the sum or
    # difference minus the direct angle) the 99th percentile was 0.79-0.81 eps
    # on these samples (max 1.42-1.72 eps, now 1.00-1.06).
    import reference as exact

    g = np.random.default_rng([14, 9, ord(seq[0]), ord(seq[1])])
    n = 20000
    proper = seq[0].lower() == seq[2].lower()
    a = g.uniform(-np.pi, np.pi, (n, 3))
    a[:, 1] = g.uniform(0, np.pi, n) if proper else g.uniform(-np.pi / 2, np.pi / 2, n)
    r = exact.euler_to_matrix_longdouble(a, seq)
    got = eigrot.matrix_to_euler(r.astype(np.float64), seq, gimbal="ignore")
    err = np.abs(exact.euler_to_matrix_longdouble(got, seq) - r).max(axis=(1, 2))
    eps = np.finfo(np.float64).eps
    assert float(np.quantile(err, 0.99)) < 0.6 * eps
    assert float(err.max()) < 1.3 * eps


def test_nearest_rotation_path_batch_and_simd_bit_identical():
    # the blocked kernels flag matrices off a rotation in a vectorised pass
    # and redo them element by element:
    # a batch mixing exact and rounded matrices (and NaN) gives, bit for bit,
    # what one matrix at a time gives (the short batches take the
    # single-rotation functions), on the AVX2 and the portable path alike
    from eigrot import _core

    rng = np.random.default_rng([14, 9])
    m = _matrices(_rand_quats(rng, 16 * 5 + 7))
    m[::3] = np.round(m[::3], 7)
    m[4, 1, 2] = np.nan
    fns = [
        eigrot.matrix_to_quat,
        eigrot.matrix_to_rotvec,
        lambda a: eigrot.matrix_to_euler(a, "zyx", gimbal="ignore"),
        # the test of the blocked kernel runs on the relabelled entries (a
        # permutation, transposed for passive=True): the single function too
        lambda a: eigrot.matrix_to_euler(a, "XYZ", passive=True, gimbal="ignore"),
        lambda a: eigrot.matrix_to_euler(a, "yzy", gimbal="ignore"),
        lambda a: eigrot.matrix_to_opk(a, gimbal="ignore"),
    ]
    default = _core._simd()
    try:
        results = {}
        for path in ("generic", "avx2"):
            try:
                _core._set_simd(path)
            except ValueError:  # no AVX2 on this CPU (or build)
                continue
            for k, f in enumerate(fns):
                whole = f(m)
                one = np.stack([f(a) for a in m])
                assert whole.tobytes() == one.tobytes()
                results.setdefault(k, []).append(whole.tobytes())
        for r in results.values():
            assert len(set(r)) == 1
    finally:
        _core._set_simd(default)


N32 = 600


@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "yzy"])
def test_euler_to_matrix_quat_float32(seq):
    # float32 angles: computed in double and rounded once, 2.98e-8 (0.5 ulp of
    # float) for matrices and quaternions, where float arithmetic gave
    # 1.2-1.5e-7 (issue #14); the reference is tests/reference.py's float64
    # product of elementary matrices of the float32 angles (~1e-16). Batch and
    # single agree bit for bit (the short batches run the single function).
    import reference as exact

    a = np.random.default_rng([14, 32, 5]).uniform(-np.pi, np.pi, (N32, 3)).astype(np.float32)
    refm = [exact.euler_to_matrix(x.astype(np.float64), seq) for x in a]
    out = eigrot.euler_to_matrix(a, seq)
    assert out.dtype == np.float32
    assert max(float(np.max(np.abs(o - r))) for o, r in zip(out, refm)) < 3.1e-8
    assert out.tobytes() == np.stack([eigrot.euler_to_matrix(x, seq) for x in a]).tobytes()
    q = eigrot.euler_to_quat(a, seq)
    assert q.dtype == np.float32
    assert max(_quat_err(o, ref.matrix_quat(r)) for o, r in zip(q, refm)) < 3.2e-8
    assert q.tobytes() == np.stack([eigrot.euler_to_quat(x, seq) for x in a]).tobytes()
    if seq == "XYZ":
        out = eigrot.opk_to_matrix(a)
        refm = [exact.opk_to_matrix(x.astype(np.float64)) for x in a]
        assert max(float(np.max(np.abs(o - r))) for o, r in zip(out, refm)) < 3.1e-8


@pytest.mark.parametrize("seq", ["XYZ", "zyx", "ZXZ", "yzy"])
def test_matrix_quat_to_euler_float32(seq):
    # float32 rotations and quaternions are extracted in double and rounded
    # once (issue #14). A quaternion's middle and third angles away from
    # gimbal lock (random samples) are then exactly its float64 angles rounded
    # to float32 (float arithmetic gave other angles: up to 4x scipy's error in
    # accuracy.py); the first comes from the sine and cosine of the third as
    # rounded, so it makes up for that rounding: off the float64 one rounded by
    # at most an ulp of each of the two outer angles, and the triple
    # reproduces the rotation better than the float64 angles rounded.
    # A float32 matrix counts as a rotation to float precision (no nearest
    # rotation first, unlike the same matrix in float64), and its angles
    # reproduce it to about half an ulp of each angle, as scipy's float64
    # computation rounded. Batch and single agree bit for bit.
    import reference as exact

    q = _rand_quats(np.random.default_rng([14, 32, 6]), N32)
    m = _matrices(q).astype(np.float32)
    out = eigrot.matrix_to_euler(m, seq, gimbal="ignore")
    assert out.dtype == np.float32
    err = max(
        float(
            np.max(
                np.abs(
                    exact.euler_to_matrix(a.astype(np.float64), seq)
                    - ref.to_float(ref.nearest_rotation(b.astype(np.float64)))
                )
            )
        )
        for a, b in zip(out, m)
    )
    assert err < 1.9e-7  # (float arithmetic: up to 2.0e-7 on these samples)
    one = np.stack([eigrot.matrix_to_euler(b, seq, gimbal="ignore") for b in m])
    assert out.tobytes() == one.tobytes()
    q32 = q.astype(np.float32)
    out = eigrot.quat_to_euler(q32, seq, gimbal="ignore")
    assert out.dtype == np.float32
    wide = eigrot.quat_to_euler(q32.astype(np.float64), seq, gimbal="ignore")
    assert np.array_equal(out[:, 1:], wide[:, 1:].astype(np.float32))
    w0 = wide[:, 0].astype(np.float32)
    w2 = out[:, 2]
    assert np.all(np.abs(out[:, 0] - w0) <= np.spacing(np.abs(w0)) + np.spacing(np.abs(w2)))
    assert np.mean(out[:, 0] != w0) > 0.1  # it does differ where the rounding is made up for

    def q_err(a):
        return np.array([
            float(np.max(np.abs(exact.euler_to_matrix(x.astype(np.float64), seq)
                                - ref.to_float(ref.quat_to_matrix(b.astype(np.float64))))))
            for x, b in zip(a, q32)
        ])

    e_out, e_wide = q_err(out), q_err(wide.astype(np.float32))
    assert e_out.max() <= e_wide.max() and e_out.mean() < 0.96 * e_wide.mean()  # 0.93-0.94
    one = np.stack([eigrot.quat_to_euler(b, seq, gimbal="ignore") for b in q32])
    assert out.tobytes() == one.tobytes()


@pytest.mark.parametrize("regime", ["random", "near identity", "near half turn"])
def test_quat_to_rotvec_axis_angle_float32(regime):
    # float32 quaternions: axis-angle and rotation vector computed in double
    # and rounded once (issue #14), so exactly the float64 results of the same
    # data rounded to float32 (float arithmetic: 1.4-1.5e-7 against scipy's
    # 5.5e-8 in accuracy.py). Batch and single agree bit for bit. (From a
    # float32 matrix: test_matrix_to_quat_axis_angle_float32.)
    rng = np.random.default_rng([14, 32, 7, len(regime)])
    ang = {
        "near identity": 10.0 ** rng.uniform(-7, -1, N32),
        "near half turn": np.pi - 10.0 ** rng.uniform(-7, -1, N32),
    }.get(regime)
    q32 = _rand_quats(rng, N32, ang).astype(np.float32)
    q64 = q32.astype(np.float64)
    rv = eigrot.quat_to_rotvec(q32)
    assert rv.dtype == np.float32
    assert np.array_equal(rv, eigrot.quat_to_rotvec(q64).astype(np.float32))
    axis, angle = eigrot.quat_to_axis_angle(q32)
    axis64, angle64 = eigrot.quat_to_axis_angle(q64)
    assert np.array_equal(axis, axis64.astype(np.float32))
    assert np.array_equal(angle, angle64.astype(np.float32))
    assert rv.tobytes() == np.stack([eigrot.quat_to_rotvec(a) for a in q32]).tobytes()


def _regime_angles(rng, regime, n):
    return {
        "near identity": 10.0 ** rng.uniform(-7, -1, n),
        "near half turn": np.pi - 10.0 ** rng.uniform(-7, -1, n),
    }.get(regime)


@pytest.mark.parametrize("regime", ["random", "near identity", "near half turn"])
def test_matrix_to_quat_axis_angle_float32(regime):
    # float32 matrices: the quaternion, axis-angle and rotation vector are
    # computed in double throughout (the quaternion in between too), a float32
    # matrix counting as a rotation to float precision, and rounded once
    # (issue #14). Against the nearest rotation of the float32 data (mpmath):
    # 4.4-5.9e-8 here, as scipy's float64 computation rounded; float
    # arithmetic gave 1.5-2.4e-7 in accuracy.py. Batch and single agree bit
    # for bit.
    rng = np.random.default_rng([14, 32, 8, len(regime)])
    q = _rand_quats(rng, N32, _regime_angles(rng, regime, N32))
    m32 = _matrices(q).astype(np.float32)
    m64 = m32.astype(np.float64)
    rq = [ref.matrix_quat(a) for a in m64]
    out = eigrot.matrix_to_quat(m32)
    assert out.dtype == np.float32
    relvec = regime == "near identity"
    assert max(_quat_err(o, r, relvec) for o, r in zip(out, rq)) < 7.5e-8
    assert out.tobytes() == np.stack([eigrot.matrix_to_quat(a) for a in m32]).tobytes()
    rv = eigrot.matrix_to_rotvec(m32)
    assert rv.dtype == np.float32
    assert max(_rotvec_err(o, a) for o, a in zip(rv, m64)) < 7.5e-8
    assert rv.tobytes() == np.stack([eigrot.matrix_to_rotvec(a) for a in m32]).tobytes()
    axis, angle = eigrot.matrix_to_axis_angle(m32)
    assert axis.dtype == angle.dtype == np.float32
    err = 0.0
    for u, t, r in zip(axis, angle, rq):
        ra, rt = ref.quat_axis_angle(r)
        err = max(
            err,
            abs(float(t) / float(rt) - 1),
            float(np.max(np.abs(u.astype(np.float64) - ref.to_float(ra)))),
        )
    assert err < 7.5e-8
    one = [eigrot.matrix_to_axis_angle(a) for a in m32]
    assert axis.tobytes() == np.stack([u for u, _ in one]).tobytes()
    assert angle.tobytes() == np.array([t for _, t in one], dtype=np.float32).tobytes()


@pytest.mark.parametrize("regime", ["random", "near identity", "near half turn"])
def test_axis_angle_rotvec_to_matrix_float32(regime):
    # float32 axis-angle and rotation vectors: the matrix (and the axis-angle
    # quaternion) computed in double and rounded once (issue #14), so exactly
    # the float64 results of the same data rounded to float32 (float
    # arithmetic: 1.4-2.8e-7 in accuracy.py, against scipy's 3.0e-8). Batch
    # (a broadcast axis or angle too) and single agree bit for bit.
    rng = np.random.default_rng([14, 32, 9, len(regime)])
    t = _regime_angles(rng, regime, N32)
    if t is None:
        t = rng.uniform(-np.pi, np.pi, N32)
    u = rng.standard_normal((N32, 3))
    axis = u.astype(np.float32)
    angle = t.astype(np.float32)
    a64, t64 = axis.astype(np.float64), angle.astype(np.float64)
    for f in (eigrot.axis_angle_to_matrix, eigrot.axis_angle_to_quat):
        out = f(axis, angle)
        assert out.dtype == np.float32
        assert np.array_equal(out, f(a64, t64).astype(np.float32))
        assert out.tobytes() == np.stack([f(a, b) for a, b in zip(axis, angle)]).tobytes()
        wide_axis = np.broadcast_to(axis[0], axis.shape)
        assert f(axis[0], angle).tobytes() == f(wide_axis, angle).tobytes()
        wide_angle = np.broadcast_to(angle[0], angle.shape)
        assert f(axis, angle[0]).tobytes() == f(axis, wide_angle).tobytes()
    rv = (u / np.linalg.norm(u, axis=1)[:, None] * t[:, None]).astype(np.float32)
    out = eigrot.rotvec_to_matrix(rv)
    assert out.dtype == np.float32
    assert np.array_equal(out, eigrot.rotvec_to_matrix(rv.astype(np.float64)).astype(np.float32))
    assert out.tobytes() == np.stack([eigrot.rotvec_to_matrix(r) for r in rv]).tobytes()
