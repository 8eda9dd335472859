"""High-precision references for the accuracy regression tests (issue #14).

Never calls eigrot. Written from the definitions (design.md "Conventions"), in
mpmath at 40 significant digits, one element at a time, from the exact binary
values of the float64 inputs; the results are returned as Python floats (or
numpy float64 arrays), correctly rounded to well below the 1e-16 errors the
tests bound.

* ``quat_to_matrix(q)``: the matrix of q / |q| (Hamilton, active);
* ``rotate(q, v)``: ``R(q) v``;
* ``nearest_rotation(m)``: the polar factor of m (the rotation nearest in the
  Frobenius norm), by Newton's iteration ``X <- (X + X^-T) / 2``;
* ``rotation_quat(r)``: the canonical unit quaternion of an exact rotation
  ``r`` (largest of the four radicands ``1 + tr``, ``1 + 2 r_ii - tr``);
* ``axis_angle_quat(axis, angle)``: ``(cos(t/2), sin(t/2) axis / |axis|)``;
* ``quat_axis_angle(q)``: angle ``2 atan2(|v|, |s|)`` and axis;
* ``quat_distance(p, q)``: the angle of the rotation between p and q.
"""

from __future__ import annotations

import mpmath as mp
import numpy as np

DPS = 40


def _m(x):
    return mp.mpf(float(x))


def quat_to_matrix(q):
    with mp.workdps(DPS):
        w, x, y, z = (_m(a) for a in q)
        n = w * w + x * x + y * y + z * z
        ww, xx, yy, zz = w * w, x * x, y * y, z * z
        return np.array(
            [
                [(ww + xx - yy - zz) / n, 2 * (x * y - w * z) / n, 2 * (x * z + w * y) / n],
                [2 * (x * y + w * z) / n, (ww - xx + yy - zz) / n, 2 * (y * z - w * x) / n],
                [2 * (x * z - w * y) / n, 2 * (y * z + w * x) / n, (ww - xx - yy + zz) / n],
            ],
            dtype=object,
        )


def rotate(q, v):
    """R(q) v as float64."""
    with mp.workdps(DPS):
        r = quat_to_matrix(q)
        vv = [_m(a) for a in v]
        return np.array([float(sum(r[i, k] * vv[k] for k in range(3))) for i in range(3)])


def _inv_transpose(x):
    cof = [[None] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(3):
            i1, i2, j1, j2 = (i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3
            cof[i][j] = x[i1][j1] * x[i2][j2] - x[i1][j2] * x[i2][j1]
    det = sum(x[0][k] * cof[0][k] for k in range(3))
    return [[cof[i][j] / det for j in range(3)] for i in range(3)]


def nearest_rotation(m, steps=6):
    """Polar factor of m (mpf 3x3 nested list): Newton X <- (X + X^-T) / 2,
    quadratic, so six steps from a matrix off by 1e-4 reach far below 1e-40."""
    with mp.workdps(DPS):
        x = [[_m(m[i][j]) for j in range(3)] for i in range(3)]
        for _ in range(steps):
            it = _inv_transpose(x)
            x = [[(x[i][j] + it[i][j]) / 2 for j in range(3)] for i in range(3)]
        return x


def canonical(q):
    for c in q:
        if c != 0:
            return q if c > 0 else [-a for a in q]
    return q


def rotation_quat(r):
    """Canonical unit quaternion (mpf list) of an exact rotation r (mpf 3x3)."""
    with mp.workdps(DPS):
        tr = r[0][0] + r[1][1] + r[2][2]
        rad = [1 + tr, 1 + 2 * r[0][0] - tr, 1 + 2 * r[1][1] - tr, 1 + 2 * r[2][2] - tr]
        k = max(range(4), key=lambda i: rad[i])
        d = 2 * mp.sqrt(rad[k])  # 4 |q_k|
        a = {
            "w": r[2][1] - r[1][2],
            "x": r[0][2] - r[2][0],
            "y": r[1][0] - r[0][1],
        }
        s01, s02, s12 = r[0][1] + r[1][0], r[0][2] + r[2][0], r[1][2] + r[2][1]
        if k == 0:
            q = [d / 4, a["w"] / d, a["x"] / d, a["y"] / d]
        elif k == 1:
            q = [a["w"] / d, d / 4, s01 / d, s02 / d]
        elif k == 2:
            q = [a["x"] / d, s01 / d, d / 4, s12 / d]
        else:
            q = [a["y"] / d, s02 / d, s12 / d, d / 4]
        return canonical(q)


def matrix_quat(m):
    """Canonical unit quaternion (mpf list) of the nearest rotation of m."""
    return rotation_quat(nearest_rotation(m))


def axis_angle_quat(axis, angle):
    with mp.workdps(DPS):
        u = [_m(a) for a in axis]
        n = mp.sqrt(sum(a * a for a in u))
        h = _m(angle) / 2
        s = mp.sin(h)
        return canonical([mp.cos(h)] + [s * a / n for a in u])


def quat_axis_angle(q):
    """(axis, angle) in mpf of any non-zero q (canonical sign first)."""
    with mp.workdps(DPS):
        q = canonical([_m(a) if not isinstance(a, mp.mpf) else a for a in q])
        nv = mp.sqrt(sum(a * a for a in q[1:]))
        angle = 2 * mp.atan2(nv, q[0])
        if nv == 0:
            return [mp.mpf(1), mp.mpf(0), mp.mpf(0)], angle
        return [a / nv for a in q[1:]], angle


def quat_distance(p, q):
    """Angle (float) of the rotation p^-1 q, for any non-zero p, q (p may be mpf)."""
    with mp.workdps(DPS):
        P = [a if isinstance(a, mp.mpf) else _m(a) for a in p]
        Q = [a if isinstance(a, mp.mpf) else _m(a) for a in q]
        pw, px, py, pz = P[0], -P[1], -P[2], -P[3]  # conjugate
        qw, qx, qy, qz = Q
        w = pw * qw - px * qx - py * qy - pz * qz
        x = pw * qx + px * qw + py * qz - pz * qy
        y = pw * qy - px * qz + py * qw + pz * qx
        z = pw * qz + px * qy - py * qx + pz * qw
        return float(2 * mp.atan2(mp.sqrt(x * x + y * y + z * z), abs(w)))


def to_float(a):
    return np.array([float(x) for x in np.asarray(a, dtype=object).ravel()]).reshape(np.shape(a))
