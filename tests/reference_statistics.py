"""Independent reference code for the rotation statistics (never calls eigrot).

Written from the definitions, in plain numpy, one set at a time:

* the chordal L2 mean twice: as the eigenvector of Markley's
  ``K = sum w q q^T`` (``numpy.linalg.eigh``) and, independently of
  quaternions, as the projection onto SO(3) of the weighted sum of the
  rotation matrices (Hartley et al., "Rotation averaging", 2013, Thm. 4.2:
  the chordal L2 mean of rotations is the nearest rotation to their
  arithmetic mean);
* Wahba's problem by the Kabsch algorithm (SVD of the covariance
  ``H = sum w b a^T``, Kabsch 1976), the shortest arc by Rodrigues' formula
  about ``b x a`` with the angle from arccos, and the constrained
  alignment about a fixed axis by the closed-form optimum of
  ``sum w a . R_p(phi) c`` (Rodrigues expanded);
* Haar-measure statistics of random rotations: the angle's CDF
  ``(t - sin t) / pi``.
"""

from __future__ import annotations

import math

import numpy as np


def quat_to_matrix(q):
    """Rotation matrix of a (not necessarily unit) quaternion [w, x, y, z]."""
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def rodrigues(axis, angle):
    """I + sin(t) K + (1 - cos(t)) K^2 for the unit axis u, K = [u]_x."""
    u = np.asarray(axis, float)
    u = u / np.linalg.norm(u)
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * (K @ K)


def nearest_rotation(M):
    """The rotation nearest to M in the Frobenius norm (SVD, det +1)."""
    U, _, Vt = np.linalg.svd(M)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))])
    return U @ D @ Vt


def mean_eigen(q, w=None):
    """Markley: the eigenvector of the largest eigenvalue of sum w q q^T / |q|^2."""
    q = np.asarray(q, float).reshape(-1, 4)
    w = np.ones(len(q)) if w is None else np.asarray(w, float).reshape(-1)
    qn = q / np.linalg.norm(q, axis=1, keepdims=True)
    K = np.einsum("i,ij,ik->jk", w, qn, qn)
    vals, vecs = np.linalg.eigh(K)
    return vecs[:, np.argmax(vals)]


def mean_chordal(q, w=None):
    """The chordal L2 mean as a matrix: the nearest rotation to sum w R_i."""
    q = np.asarray(q, float).reshape(-1, 4)
    w = np.ones(len(q)) if w is None else np.asarray(w, float).reshape(-1)
    M = sum(wi * quat_to_matrix(qi) for wi, qi in zip(w, q))
    return nearest_rotation(M)


def chordal_cost(R, q, w=None):
    """sum_i w_i |R_i - R|_F^2."""
    q = np.asarray(q, float).reshape(-1, 4)
    w = np.ones(len(q)) if w is None else np.asarray(w, float).reshape(-1)
    return sum(wi * np.sum((quat_to_matrix(qi) - R) ** 2) for wi, qi in zip(w, q))


def kabsch(a, b, w=None):
    """R minimising sum w |a_i - R b_i|^2 (Kabsch): H = sum w b a^T = U S V^T,
    R = V diag(1, 1, d) U^T with d = sign(det(V U^T))."""
    a = np.asarray(a, float).reshape(-1, 3)
    b = np.asarray(b, float).reshape(-1, 3)
    w = np.ones(len(a)) if w is None else np.asarray(w, float)
    H = (b * w[:, None]).T @ a
    U, _, Vt = np.linalg.svd(H)
    V = Vt.T
    d = np.sign(np.linalg.det(V @ U.T))
    return V @ np.diag([1.0, 1.0, d]) @ U.T


def wahba_loss(R, a, b, w=None):
    a = np.asarray(a, float).reshape(-1, 3)
    b = np.asarray(b, float).reshape(-1, 3)
    w = np.ones(len(a)) if w is None else np.asarray(w, float)
    return float(np.sum(w * np.sum((a - b @ R.T) ** 2, axis=1)))


def shortest_arc(a, b):
    """The rotation by the angle between b and a about b x a (b to a)."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    an, bn = a / np.linalg.norm(a), b / np.linalg.norm(b)
    c = np.cross(bn, an)
    angle = math.acos(max(-1.0, min(1.0, float(an @ bn))))
    if np.linalg.norm(c) < 1e-300:
        if angle < 1:
            return np.eye(3)
        i = int(np.argmin(np.abs(an)))  # scipy's deterministic axis for a half turn
        return rodrigues(np.cross(np.eye(3)[i], an), math.pi)
    return rodrigues(c, angle)


def align_constrained(a, b, w, primary):
    """Align pair `primary` exactly, the others best about that axis.

    With R1 the shortest arc of the primary pair, c_i = R1 b_i and p the unit
    primary a: R_p(phi) c = c cos + (p x c) sin + p (p . c)(1 - cos), so
    sum w a . R_p(phi) c = A cos + S sin + const with S = sum w a . (p x c),
    A = sum w (a . c - (a . p)(p . c)): the maximum is at atan2(S, A)."""
    a = np.asarray(a, float).reshape(-1, 3)
    b = np.asarray(b, float).reshape(-1, 3)
    w = np.asarray(w, float)
    R1 = shortest_arc(a[primary], b[primary])
    p = a[primary] / np.linalg.norm(a[primary])
    rest = [i for i in range(len(a)) if i != primary]
    if not rest:
        return R1
    c = b[rest] @ R1.T
    S = sum(w[i] * a[i] @ np.cross(p, cj) for i, cj in zip(rest, c))
    A = sum(w[i] * (a[i] @ cj - (a[i] @ p) * (p @ cj)) for i, cj in zip(rest, c))
    return rodrigues(p, math.atan2(S, A)) @ R1


def haar_angle_cdf(t):
    """CDF of the rotation angle of a uniform rotation: (t - sin t) / pi."""
    t = np.asarray(t, float)
    return (t - np.sin(t)) / np.pi
