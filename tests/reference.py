"""Independent reference implementation of eigrot's conventions.

Written straight from the definitions in ``design.md`` (section "Conventions"),
never from the C++ kernels, and never importing eigrot or scipy. Everything works
on one rotation at a time, in plain Python floats (``math``), with small numpy
arrays only as containers and for one symmetric 4x4 eigen-decomposition.

Accuracy. Sums of products (matrix products, Hamilton products, ``q r q^-1``)
are evaluated *exactly* in rational arithmetic (:class:`fractions.Fraction`; every
float64 is a dyadic rational) and rounded once at the end, so they are correctly
rounded functions of their float64 inputs. The only other rounding comes from
``math.sin``/``math.cos``/``math.atan2`` (glibc: < 1 ulp) and from
``numpy.linalg.eigh`` in :func:`matrix_to_quat`. ``1 - cos(t)`` is always formed
as ``2 sin(t/2)**2`` so that small angles keep their relative accuracy.

Conventions (design.md):

* quaternions ``[s, i, j, k]`` (scalar first), Hamilton algebra
  ``i^2 = j^2 = k^2 = -1, ij = k, jk = i, ki = j``;
* a quaternion q rotates r as ``q r q^-1`` (``q r q*`` for unit q);
* active ``R_x(t) = [[1,0,0],[0,c,-s],[0,s,c]]``, passive ``M_x(t) = R_x(t)^T``;
* Euler: upper case intrinsic ``R_a1(t1) R_a2(t2) R_a3(t3)``, lower case
  extrinsic ``R_a3(t3) R_a2(t2) R_a1(t1)`` (scipy's rule), ``passive=True`` is
  the transpose;
* omega-phi-kappa ``M = M_z(kappa) M_y(phi) M_x(omega)`` (Wolf);
* canonical quaternion: ``s >= 0``; if ``s == 0`` the first non-zero of i, j, k
  is positive; canonical axis-angle: angle in ``[0, pi]``, axis ``[1, 0, 0]`` at
  angle 0.

>>> quat_multiply([0, 1, 0, 0], [0, 0, 1, 0])   # i j = k
array([0., 0., 0., 1.])
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

__all__ = [
    "SEQUENCES",
    "R_x",
    "R_y",
    "R_z",
    "M_x",
    "M_y",
    "M_z",
    "elementary",
    "matmul",
    "quat_multiply",
    "quat_conjugate",
    "quat_norm",
    "quat_normalize",
    "quat_inverse",
    "quat_dot",
    "quat_rotate",
    "quat_canonical",
    "quat_to_matrix",
    "bar_itzhack_K",
    "matrix_to_quat",
    "axis_frame",
    "axis_angle_to_matrix",
    "axis_angle_to_quat",
    "quat_to_axis_angle",
    "matrix_to_axis_angle",
    "rotvec_to_matrix",
    "rotvec_to_quat",
    "quat_to_rotvec",
    "matrix_to_rotvec",
    "euler_to_matrix",
    "opk_to_matrix",
    "nearest_rotation",
    "random_quaternions",
    "random_rotations",
    "random_unit_vectors",
    "rotation_distance",
    "quat_equal_up_to_sign",
    "quat_sign_distance",
    "hard_axis_angles",
    "apply",
    "canonical_quats",
    "wxyz_to_xyzw",
    "xyzw_to_wxyz",
]

#: All 12 axis sequences (design.md, "Euler sequences").
SEQUENCES = (
    "xyz", "xzy", "yxz", "yzx", "zxy", "zyx",  # Tait-Bryan
    "xyx", "xzx", "yxy", "yzy", "zxz", "zyz",  # proper Euler
)


# ---------------------------------------------------------------------------
# exact arithmetic helpers
# ---------------------------------------------------------------------------

def _finite(*xs) -> bool:
    return all(math.isfinite(x) for x in xs)


def _fr(x) -> Fraction:
    """Exact rational value of a float64."""
    return Fraction(float(x))


def _round(x: Fraction) -> float:
    """Round an exact rational to the nearest float64 (CPython rounds correctly)."""
    return float(x)


def matmul(*mats) -> np.ndarray:
    """Product of 3x3 matrices, computed exactly and rounded once.

    >>> matmul(np.eye(3), R_x(0.0))
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    mats = [np.asarray(m, dtype=float) for m in mats]
    if not all(_finite(*m.ravel()) for m in mats):
        out = mats[0]
        for m in mats[1:]:
            out = out @ m
        return out
    acc = [[_fr(v) for v in row] for row in mats[0]]
    for m in mats[1:]:
        f = [[_fr(v) for v in row] for row in m]
        acc = [[sum(acc[i][k] * f[k][j] for k in range(3)) for j in range(3)]
               for i in range(3)]
    return np.array([[_round(v) for v in row] for row in acc])


def _exact_matmul_fr(*mats):
    """Exact product of 3x3 matrices, returned as Fractions (no rounding)."""
    acc = [[_fr(v) for v in row] for row in mats[0]]
    for m in mats[1:]:
        f = [[_fr(v) for v in row] for row in m]
        acc = [[sum(acc[i][k] * f[k][j] for k in range(3)) for j in range(3)]
               for i in range(3)]
    return acc


# ---------------------------------------------------------------------------
# elementary matrices (design.md, "Elementary matrices")
# ---------------------------------------------------------------------------

def R_x(t: float) -> np.ndarray:
    """Active rotation by t about x: ``[[1,0,0],[0,c,-s],[0,s,c]]`` (design.md)."""
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def R_y(t: float) -> np.ndarray:
    """Active rotation by t about y (right-hand rule: z -> x)."""
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def R_z(t: float) -> np.ndarray:
    """Active rotation by t about z (right-hand rule: x -> y)."""
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def M_x(t: float) -> np.ndarray:
    """Passive (axes-rotating) matrix ``M_x(t) = R_x(t)^T = [[1,0,0],[0,c,s],[0,-s,c]]``."""
    return R_x(t).T.copy()


def M_y(t: float) -> np.ndarray:
    """Passive ``M_y(t) = R_y(t)^T``."""
    return R_y(t).T.copy()


def M_z(t: float) -> np.ndarray:
    """Passive ``M_z(t) = R_z(t)^T``."""
    return R_z(t).T.copy()


_ACTIVE = {"x": R_x, "y": R_y, "z": R_z}


def elementary(axis: str, t: float, passive: bool = False) -> np.ndarray:
    """Elementary matrix about ``axis`` in {"x", "y", "z"}; passive is the transpose."""
    m = _ACTIVE[axis.lower()](t)
    return m.T.copy() if passive else m


# ---------------------------------------------------------------------------
# quaternions (design.md, "Quaternions")
# ---------------------------------------------------------------------------

# Products of the basis units 1, i, j, k, from the defining relations
#   i^2 = j^2 = k^2 = -1,  ij = k,  jk = i,  ki = j
# and their consequences (multiply ij = k on the left by i: i(ij) = -j = ik, so
# ik = -j; likewise ji = -k, kj = -i). Entry [a][b] = (sign, unit) of e_a e_b
# with units numbered 0 = 1, 1 = i, 2 = j, 3 = k.
_UNIT_TABLE = {
    (0, 0): (+1, 0), (0, 1): (+1, 1), (0, 2): (+1, 2), (0, 3): (+1, 3),
    (1, 0): (+1, 1), (1, 1): (-1, 0), (1, 2): (+1, 3), (1, 3): (-1, 2),
    (2, 0): (+1, 2), (2, 1): (-1, 3), (2, 2): (-1, 0), (2, 3): (+1, 1),
    (3, 0): (+1, 3), (3, 1): (+1, 2), (3, 2): (-1, 1), (3, 3): (-1, 0),
}


def _hamilton_fr(p, q):
    """Exact Hamilton product of two quaternions given as Fractions."""
    out = [Fraction(0)] * 4
    for a in range(4):
        for b in range(4):
            sign, unit = _UNIT_TABLE[(a, b)]
            out[unit] += sign * p[a] * q[b]
    return out


def quat_multiply(p, q) -> np.ndarray:
    """Hamilton product ``p q``, expanded term by term over the unit table.

    Correctly rounded (exact products and sums, one rounding per component).

    >>> quat_multiply([0, 0, 1, 0], [0, 1, 0, 0])   # j i = -k
    array([ 0.,  0.,  0., -1.])
    """
    p = [float(x) for x in p]
    q = [float(x) for x in q]
    if not _finite(*p, *q):
        out = [0.0] * 4
        for a in range(4):
            for b in range(4):
                sign, unit = _UNIT_TABLE[(a, b)]
                out[unit] += sign * p[a] * q[b]
        return np.array(out)
    r = _hamilton_fr([_fr(x) for x in p], [_fr(x) for x in q])
    return np.array([_round(x) for x in r])


def quat_conjugate(q) -> np.ndarray:
    """``q* = [s, -i, -j, -k]``."""
    s, i, j, k = (float(x) for x in q)
    return np.array([s, -i, -j, -k])


def quat_norm(q) -> float:
    """``|q| = sqrt(s^2 + i^2 + j^2 + k^2)`` (math.hypot: accurate, no overflow)."""
    return math.hypot(*(float(x) for x in q))


def quat_normalize(q) -> np.ndarray:
    """``q / |q|``; a zero quaternion is a ValueError."""
    n = quat_norm(q)
    if n == 0.0:
        raise ValueError("zero quaternion")
    return np.array([float(x) / n for x in q])


def quat_dot(p, q) -> float:
    """Euclidean inner product of the four components (correctly rounded)."""
    p = [float(x) for x in p]
    q = [float(x) for x in q]
    if not _finite(*p, *q):
        return sum(a * b for a, b in zip(p, q))
    return _round(sum(_fr(a) * _fr(b) for a, b in zip(p, q)))


def quat_inverse(q) -> np.ndarray:
    """``q^-1 = q* / |q|^2`` for any non-zero q (exact, rounded once)."""
    f = [_fr(x) for x in q]
    n2 = sum(x * x for x in f)
    if n2 == 0:
        raise ValueError("zero quaternion")
    c = [f[0], -f[1], -f[2], -f[3]]
    return np.array([_round(x / n2) for x in c])


def quat_rotate(q, r) -> np.ndarray:
    """Rotate the vector r by the literal Hamilton products ``q r q^-1``.

    ``q^-1 = q*/|q|^2``, so for unit q this is ``q r q*``; for any non-zero q it
    is the rotation of ``q/|q|``. Evaluated exactly and rounded once.
    """
    qf = [_fr(x) for x in q]
    n2 = sum(x * x for x in qf)
    if n2 == 0:
        raise ValueError("zero quaternion")
    rf = [Fraction(0)] + [_fr(x) for x in r]
    qc = [qf[0], -qf[1], -qf[2], -qf[3]]
    out = _hamilton_fr(_hamilton_fr(qf, rf), qc)   # q r q*
    return np.array([_round(x / n2) for x in out[1:]])


def quat_canonical(q) -> np.ndarray:
    """Canonical sign: ``s >= 0``; if ``s == 0``, first non-zero of i, j, k positive."""
    q = np.array([float(x) for x in q])
    if q[0] < 0:
        return -q
    if q[0] == 0:
        for x in q[1:]:
            if x != 0:
                return (-q if x < 0 else q) + 0.0
    return q + 0.0   # + 0.0 turns -0.0 into +0.0


def quat_to_matrix(q) -> np.ndarray:
    """Matrix whose columns are the basis vectors rotated by ``q e_k q^-1``."""
    cols = [quat_rotate(q, e) for e in np.eye(3)]
    return np.column_stack(cols)


def _bar_itzhack_rows(m):
    (m11, m12, m13), (m21, m22, m23), (m31, m32, m33) = m
    return [
        [m11 + m22 + m33, m32 - m23, m13 - m31, m21 - m12],
        [m32 - m23, m11 - m22 - m33, m12 + m21, m13 + m31],
        [m13 - m31, m12 + m21, m22 - m11 - m33, m23 + m32],
        [m21 - m12, m13 + m31, m23 + m32, m33 - m11 - m22],
    ]


def bar_itzhack_K(m) -> np.ndarray:
    """Bar-Itzhack's symmetric 4x4 matrix K3 for an active rotation matrix m.

    Ordered ``[s, i, j, k]``. For an exact rotation with unit quaternion q,
    ``K = (4 q q^T - I) / 3``: eigenvalue 1 with eigenvector q, and -1/3 (three
    times). (I. Y. Bar-Itzhack, "New Method for Extracting the Quaternion from a
    Rotation Matrix", J. Guidance, Control, and Dynamics 23(6), 2000; the entries
    are re-derived here for the active, Hamilton, scalar-first convention from
    ``m32 - m23 = 4 s i``, ``m13 - m31 = 4 s j``, ``m21 - m12 = 4 s k``,
    ``m12 + m21 = 4 i j``, ``m13 + m31 = 4 i k``, ``m23 + m32 = 4 j k``,
    ``trace = 4 s^2 - 1`` and ``m11 - m22 - m33 = 4 i^2 - 1``, ...)
    """
    m = np.asarray(m, dtype=float)
    return np.array(_bar_itzhack_rows(m)) / 3.0


def matrix_to_quat(m) -> np.ndarray:
    """Canonical unit quaternion of a rotation matrix, via Bar-Itzhack's K.

    The eigenvector of the largest eigenvalue of K (``numpy.linalg.eigh``),
    polished by one exact step of power iteration with ``K + I/3`` (whose
    eigenvalues are 4/3 and 0, 0, 0 for an exact rotation, so one step removes
    eigh's rounding), normalised, then given the canonical sign.
    """
    m = np.asarray(m, dtype=float)
    w, V = np.linalg.eigh(bar_itzhack_K(m))
    q = V[:, int(np.argmax(w))]
    if _finite(*m.ravel()):
        rows = _bar_itzhack_rows([[_fr(x) for x in row] for row in m])
        qf = [_fr(x) for x in q]
        q = [_round(sum(rows[a][b] * qf[b] for b in range(4)) + qf[a]) for a in range(4)]
    n = math.hypot(*q)
    return quat_canonical([x / n for x in q])


# ---------------------------------------------------------------------------
# axis-angle and rotation vectors
# ---------------------------------------------------------------------------

def _unit(v):
    v = [float(x) for x in v]
    n = math.hypot(*v)
    if n == 0.0:
        raise ValueError("zero axis")
    return [x / n for x in v]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0]]


def axis_frame(axis) -> np.ndarray:
    """Passive matrix ``M_axis`` with rows (a, b, c): a right-handed orthonormal
    frame whose first axis is the unit rotation axis a, so ``M_axis a = e_x``.

    ``b = (a x e)/|a x e|`` with e the coordinate axis least aligned with a, and
    ``c = a x b``. (Rounded to float64; :func:`axis_angle_to_matrix` uses the
    same frame but keeps it exact, see there.)
    """
    G, nu2, nb2 = _exact_frame(axis)
    norms = [math.sqrt(nu2), math.sqrt(nb2), math.sqrt(nu2 * nb2)]
    return np.array([[_round(g) / n for g in row] for row, n in zip(G, norms)])


def _exact_frame(axis):
    """Exact orthogonal, *unnormalised* frame: rows ``u`` (the axis as given),
    ``b' = u x e`` and ``c' = u x b'``, with ``|u|^2`` and ``|b'|^2`` (then
    ``|c'|^2 = |u|^2 |b'|^2`` since u is orthogonal to b'). All exact rationals."""
    u = [_fr(x) for x in axis]
    nu2 = sum(x * x for x in u)
    if nu2 == 0:
        raise ValueError("zero axis")
    e = [Fraction(0)] * 3
    e[min(range(3), key=lambda i: abs(u[i]))] = Fraction(1)
    b = _cross(u, e)
    c = _cross(u, b)
    nb2 = sum(x * x for x in b)
    return [u, b, c], nu2, nb2


def axis_angle_to_matrix(axis, angle: float) -> np.ndarray:
    """Rotation by ``angle`` about ``axis`` as ``M_axis^T R_x(angle) M_axis``.

    A change of basis taking the axis to x (:func:`axis_frame`), the elementary
    rotation about x, and back -- not Rodrigues' formula. The axis need not be
    unit; a zero axis is the identity at angle 0 and a ValueError otherwise.

    Evaluated so that the frame contributes no rounding at all: write
    ``M_axis = S G`` with G the exact orthogonal rows ``(u, b', c')`` of
    :func:`_exact_frame` and ``S = diag(1/|u|, 1/|b'|, 1/|c'|)``, and
    ``R_x(angle) = I + D`` with ``D = [[0,0,0],[0,-h,-s],[0,s,-h]]``,
    ``h = 1 - cos(angle) = 2 sin(angle/2)^2`` (keeps tiny angles accurate).
    Because ``G^T S^2 G = I`` exactly,

        ``M = I + G^T (S D S) G``,  ``S D S = [[0,0,0],
        [0, -h/|b'|^2, -s/(|u| |b'|^2)], [0, s/(|u| |b'|^2), -h/|c'|^2]]``,

    whose only irrational scalars are ``h``, ``s`` and ``1/|u|``; the rest is
    exact and rounded once.
    """
    angle = float(angle)
    if not _finite(angle, *(float(x) for x in axis)):
        return np.full((3, 3), math.nan)
    try:
        G, nu2, nb2 = _exact_frame(axis)
    except ValueError:
        if angle == 0.0:
            return np.eye(3)
        raise
    s = _fr(math.sin(angle)) / _fr(math.hypot(*(float(x) for x in axis)))
    h = _fr(2.0 * math.sin(0.5 * angle) ** 2)
    nc2 = nu2 * nb2
    SDS = [[Fraction(0)] * 3,
           [Fraction(0), -h / nb2, -s / nb2],
           [Fraction(0), s / nb2, -h / nc2]]
    M = [[sum(G[k][i] * SDS[k][l] * G[l][j] for k in range(3) for l in range(3))
          + (1 if i == j else 0) for j in range(3)] for i in range(3)]
    return np.array([[_round(v) for v in row] for row in M])


def axis_angle_to_quat(axis, angle: float) -> np.ndarray:
    """Canonical ``[cos(angle/2), sin(angle/2) * axis]`` (axis normalised)."""
    angle = float(angle)
    try:
        a = _unit(axis)
    except ValueError:
        if angle == 0.0:
            return np.array([1.0, 0.0, 0.0, 0.0])
        raise
    c, s = math.cos(0.5 * angle), math.sin(0.5 * angle)
    return quat_canonical([c, s * a[0], s * a[1], s * a[2]])


def quat_to_axis_angle(q):
    """Canonical ``(axis, angle)``: ``angle = 2 atan2(|v|, s)`` in [0, pi] after
    the canonical sign, ``axis = v/|v|``, axis ``[1, 0, 0]`` at angle 0."""
    if quat_norm(q) == 0.0:
        raise ValueError("zero quaternion")
    q = quat_canonical(q)
    nv = math.hypot(q[1], q[2], q[3])
    if nv == 0.0:
        return np.array([1.0, 0.0, 0.0]), 0.0
    angle = 2.0 * math.atan2(nv, q[0])
    return np.array([q[1] / nv, q[2] / nv, q[3] / nv]), angle


def matrix_to_axis_angle(m):
    """Canonical ``(axis, angle)`` of a rotation matrix, via :func:`matrix_to_quat`."""
    return quat_to_axis_angle(matrix_to_quat(m))


def rotvec_to_matrix(v) -> np.ndarray:
    """Rotation vector (axis times angle) to matrix; the zero vector is I."""
    v = [float(x) for x in v]
    t = math.hypot(*v)
    if t == 0.0:
        return np.eye(3)
    return axis_angle_to_matrix(v, t)


def rotvec_to_quat(v) -> np.ndarray:
    v = [float(x) for x in v]
    t = math.hypot(*v)
    if t == 0.0:
        return np.array([1.0, 0.0, 0.0, 0.0])
    return axis_angle_to_quat(v, t)


def quat_to_rotvec(q) -> np.ndarray:
    axis, angle = quat_to_axis_angle(q)
    return axis * angle if angle != 0.0 else np.zeros(3)


def matrix_to_rotvec(m) -> np.ndarray:
    return quat_to_rotvec(matrix_to_quat(m))


# ---------------------------------------------------------------------------
# Euler angles and omega-phi-kappa
# ---------------------------------------------------------------------------

def euler_to_matrix(angles, seq: str, passive: bool = False) -> np.ndarray:
    """Euler angles to matrix, as a product of elementary matrices (exact, rounded once).

    Upper case ``seq`` (intrinsic, moving axes): ``R_a1(t1) R_a2(t2) R_a3(t3)``.
    Lower case (extrinsic, fixed axes): ``R_a3(t3) R_a2(t2) R_a1(t1)``.
    ``passive=True`` returns the transpose, i.e. the product of the passive
    elementary matrices in the reverse order.
    """
    if len(seq) != 3 or not (seq.isupper() or seq.islower()):
        raise ValueError(f"bad sequence {seq!r}")
    if seq.lower() not in SEQUENCES:
        raise ValueError(f"bad sequence {seq!r}")
    t1, t2, t3 = (float(a) for a in angles)
    a1, a2, a3 = seq.lower()
    if seq.isupper():
        mats = [_ACTIVE[a1](t1), _ACTIVE[a2](t2), _ACTIVE[a3](t3)]
    else:
        mats = [_ACTIVE[a3](t3), _ACTIVE[a2](t2), _ACTIVE[a1](t1)]
    m = matmul(*mats)
    return m.T.copy() if passive else m


def euler_to_matrix_longdouble(angles, seq: str) -> np.ndarray:
    """Euler angles ``(..., 3)`` to matrices ``(..., 3, 3)`` in numpy's long double
    (80-bit on x86-64), vectorised: the product of the active elementary matrices in
    the order of :func:`euler_to_matrix`, of sin and cos in long double, for measuring
    float64 results to below their own rounding."""
    a = np.asarray(angles).astype(np.longdouble)
    lo = seq.lower()
    m = []
    for k in range(3):
        c, s = np.cos(a[..., k]), np.sin(a[..., k])
        o, z = np.ones_like(c), np.zeros_like(c)
        rows = {"x": ((o, z, z), (z, c, -s), (z, s, c)), "y": ((c, z, s), (z, o, z), (-s, z, c)),
                "z": ((c, -s, z), (s, c, z), (z, z, o))}[lo[k]]
        m.append(np.stack([np.stack(r, -1) for r in rows], -2))
    return m[0] @ m[1] @ m[2] if seq.isupper() else m[2] @ m[1] @ m[0]


def opk_to_matrix(opk) -> np.ndarray:
    """Omega-phi-kappa to the object-to-image matrix ``M_z(kappa) M_y(phi) M_x(omega)``
    (passive elementary matrices; Wolf, *Elements of Photogrammetry*)."""
    omega, phi, kappa = (float(a) for a in opk)
    return matmul(M_z(kappa), M_y(phi), M_x(omega))


# ---------------------------------------------------------------------------
# matrices
# ---------------------------------------------------------------------------

def nearest_rotation(m) -> np.ndarray:
    """Nearest rotation in the Frobenius norm: ``U diag(1, 1, det(U V^T)) V^T``
    from the SVD ``m = U S V^T`` (orthogonal Procrustes / polar decomposition)."""
    U, _, Vt = np.linalg.svd(np.asarray(m, dtype=float))
    d = np.sign(np.linalg.det(U @ Vt)) or 1.0
    return U @ np.diag([1.0, 1.0, d]) @ Vt


# ---------------------------------------------------------------------------
# helpers for tests
# ---------------------------------------------------------------------------

def random_quaternions(rng: np.random.Generator, n: int) -> np.ndarray:
    """n unit quaternions uniform on S^3 (normalised 4D Gaussians), so uniformly
    distributed rotations. Not canonicalised."""
    q = rng.standard_normal((n, 4))
    return q / np.sqrt((q * q).sum(axis=1, keepdims=True))


def random_rotations(rng: np.random.Generator, n: int) -> np.ndarray:
    """n uniformly distributed rotation matrices, shape (n, 3, 3)."""
    return np.array([quat_to_matrix(q) for q in random_quaternions(rng, n)])


def random_unit_vectors(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.standard_normal((n, 3))
    return v / np.sqrt((v * v).sum(axis=1, keepdims=True))


def rotation_distance(a, b) -> np.ndarray:
    """Angle (radians, in [0, pi]) of the rotation taking a to b, for rotation
    matrices; batched over leading axes.

    The angle of ``C = a^T b`` as ``2 atan2(|v|, |s|)`` from its reference
    quaternion (:func:`matrix_to_quat`), with C formed exactly and rounded once.
    Accurate both for small angles and near pi, unlike ``acos((trace C - 1)/2)``
    (loses half the digits near 0) or ``2 asin(||a - b||_F / sqrt 8)`` (loses
    half near pi).
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    shape = np.broadcast_shapes(a.shape, b.shape)
    a = np.broadcast_to(a, shape).reshape(-1, 3, 3)
    b = np.broadcast_to(b, shape).reshape(-1, 3, 3)
    out = []
    for x, y in zip(a, b):
        q = matrix_to_quat(matmul(x.T, y))
        out.append(2.0 * math.atan2(math.hypot(q[1], q[2], q[3]), abs(q[0])))
    return np.array(out).reshape(shape[:-2])


def quat_sign_distance(p, q) -> np.ndarray:
    """``min(max|p - q|, max|p + q|)`` over the last axis: q and -q are one rotation."""
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    return np.minimum(np.abs(p - q).max(axis=-1), np.abs(p + q).max(axis=-1))


def quat_equal_up_to_sign(p, q, atol: float) -> bool:
    """True when every quaternion of p equals the one of q or its negative, within atol."""
    return bool(np.all(quat_sign_distance(p, q) <= atol))


def hard_axis_angles(rng: np.random.Generator, n_random_axes: int = 3):
    """(label, axis, angle) triples for the hard cases: identity, angles 1e-12,
    1e-8, pi - 1e-8 and exactly pi about each coordinate axis and random axes."""
    axes = [("x", np.array([1.0, 0.0, 0.0])),
            ("y", np.array([0.0, 1.0, 0.0])),
            ("z", np.array([0.0, 0.0, 1.0]))]
    for n, v in enumerate(random_unit_vectors(rng, n_random_axes)):
        axes.append((f"rand{n}", v))
    cases = [("identity", np.array([1.0, 0.0, 0.0]), 0.0)]
    for name, ax in axes:
        for label, t in (("1e-12", 1e-12), ("1e-8", 1e-8),
                         ("pi-1e-8", math.pi - 1e-8), ("pi", math.pi)):
            cases.append((f"{name}-{label}", ax, t))
    return cases


def apply(f, *args, core):
    """Apply the one-rotation function ``f`` over the leading batch axes of
    ``args`` with numpy broadcasting. ``core[n]`` is the number of trailing
    (per-rotation) axes of argument n (1 for a quaternion, 2 for a matrix, 0 for
    an angle). A tuple result gives a tuple of stacked arrays.

    >>> apply(quat_norm, np.ones((2, 3, 4)), core=(1,)).shape
    (2, 3)
    """
    arrs = [np.asarray(a, dtype=float) for a in args]
    batch = np.broadcast_shapes(*(a.shape[:a.ndim - c] for a, c in zip(arrs, core)))
    arrs = [np.broadcast_to(a, batch + a.shape[a.ndim - c:]) for a, c in zip(arrs, core)]
    results = [f(*(a[idx] for a in arrs)) for idx in np.ndindex(*batch)]
    if results and isinstance(results[0], tuple):
        return tuple(np.array([r[n] for r in results]).reshape(batch + np.shape(results[0][n]))
                     for n in range(len(results[0])))
    if not results:
        raise ValueError("apply: empty batch")
    return np.array(results).reshape(batch + np.shape(results[0]))


def canonical_quats(q) -> np.ndarray:
    """:func:`quat_canonical` over any batch shape ``(..., 4)``."""
    q = np.asarray(q, dtype=float)
    flat = q.reshape(-1, 4)
    return np.array([quat_canonical(x) for x in flat]).reshape(q.shape)


def wxyz_to_xyzw(q) -> np.ndarray:
    """Scalar-first ``[s, i, j, k]`` to scalar-last ``[i, j, k, s]`` (scipy, Eigen coeffs())."""
    q = np.asarray(q)
    return q[..., [1, 2, 3, 0]]


def xyzw_to_wxyz(q) -> np.ndarray:
    """Scalar-last ``[i, j, k, s]`` to scalar-first ``[s, i, j, k]``."""
    q = np.asarray(q)
    return q[..., [3, 0, 1, 2]]


# ---------------------------------------------------------------------------
# Known values, derived by hand: a half turn about a unit axis a is the matrix
# 2 a a^T - I with quaternion +-[0, a]; s is exactly 0 there, so design.md's
# canonical rule decides the sign (the first non-zero of i, j, k positive).
_S2 = math.sqrt(0.5)
HALF_TURNS = [  # (matrix, canonical quaternion); the identity closes the list
    (np.diag([1.0, -1.0, -1.0]), [0, 1, 0, 0]),
    (np.diag([-1.0, 1.0, -1.0]), [0, 0, 1, 0]),
    (np.diag([-1.0, -1.0, 1.0]), [0, 0, 0, 1]),
    (np.array([[0.0, -1, 0], [-1, 0, 0], [0, 0, -1]]), [0, _S2, -_S2, 0]),   # a ~ (1,-1,0)
    (np.array([[-1.0, 0, 0], [0, 0, -1], [0, -1, 0]]), [0, 0, _S2, -_S2]),   # a ~ (0,1,-1)
    (np.array([[0.0, 0, -1], [0, -1, 0], [-1, 0, 0]]), [0, _S2, 0, -_S2]),   # a ~ (1,0,-1)
    (np.eye(3), [1, 0, 0, 0]),
]
