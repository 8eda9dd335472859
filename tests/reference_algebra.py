"""Independent reference for the algebra functions, from the definitions.

Plain Python (``math``, ``mpmath`` for the high-precision angle), one element
at a time, never calling eigrot. Quaternions are sequences ``[w, x, y, z]``.

* exp / log of general quaternions: ``exp(w, v) = e^w (cos|v|, sin|v| v/|v|)``,
  ``log q = (ln|q|, acos(w/|q|) v/|v|)`` (acos here: the reference may be slow
  and simple, it is not the thing under test's formula);
* power ``q^t = exp(t log q)``;
* slerp ``p (p^-1 q)^t`` with ``q`` replaced by ``-q`` when ``p . q < 0``;
* the angle between rotations in mpmath at 50 digits from the exact binary
  values of the inputs (``2 acos(|p . q| / (|p| |q|))`` is fine at that precision);
* quat_between from the half-way vector: ``normalize(|u||v| + u . v, u x v)``;
* MRP ``tan(theta/4) n`` and Gibbs ``tan(theta/2) n`` from the axis and angle
  of the canonical quaternion.
"""

from __future__ import annotations

import math

import numpy as np


def qmul(p, q):
    pw, px, py, pz = (float(a) for a in p)
    qw, qx, qy, qz = (float(a) for a in q)
    return [
        pw * qw - px * qx - py * qy - pz * qz,
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
    ]


def qconj(q):
    return [float(q[0]), -float(q[1]), -float(q[2]), -float(q[3])]


def qnorm(q):
    return math.sqrt(sum(float(a) ** 2 for a in q))


def qunit(q):
    n = qnorm(q)
    return [float(a) / n for a in q]


def qexp(q):
    w, x, y, z = (float(a) for a in q)
    n = math.sqrt(x * x + y * y + z * z)
    e = math.exp(w)
    f = e * math.sin(n) / n if n > 0 else e
    return [e * math.cos(n), f * x, f * y, f * z]


def qlog(q):
    w, x, y, z = (float(a) for a in q)
    nq = qnorm(q)
    n = math.sqrt(x * x + y * y + z * z)
    phi = math.acos(max(-1.0, min(1.0, w / nq)))
    if n > 0:
        return [math.log(nq), phi * x / n, phi * y / n, phi * z / n]
    return [math.log(nq), phi, 0.0, 0.0]  # w < 0: axis [1, 0, 0]; w > 0: phi = 0


def qpow(q, t):
    lq = qlog(q)
    return qexp([float(t) * a for a in lq])


def slerp(p, q, t):
    p, q = qunit(p), qunit(q)
    if sum(a * b for a, b in zip(p, q)) < 0:
        q = [-a for a in q]
    r = qmul(qconj(p), q)
    return qmul(p, qunit(qpow(r, t)))


def angle_mp(p, q, dps=50):
    """Angle between the rotations of p and q from their exact binary values."""
    import mpmath  # (only this function needs it)

    with mpmath.workdps(dps):
        P = [mpmath.mpf(float(a)) for a in p]
        Q = [mpmath.mpf(float(a)) for a in q]
        d = abs(sum(a * b for a, b in zip(P, Q)))
        n = mpmath.sqrt(sum(a * a for a in P) * sum(b * b for b in Q))
        # 2 asin(|p q' - ...|) form is not needed: acos is exact enough at 50 digits
        c = min(d / n, mpmath.mpf(1))
        return float(2 * mpmath.acos(c))


def between(u, v):
    u = [float(a) for a in u]
    v = [float(a) for a in v]
    nu, nv = math.sqrt(sum(a * a for a in u)), math.sqrt(sum(a * a for a in v))
    c = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    d = sum(a * b for a, b in zip(u, v))
    return qunit([nu * nv + d, *c])


def _axis_angle(q):
    q = qunit(q)
    if q[0] < 0:
        q = [-a for a in q]
    n = math.sqrt(q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    theta = 2 * math.atan2(n, q[0])
    axis = [a / n for a in q[1:]] if n > 0 else [1.0, 0.0, 0.0]
    return axis, theta


def mrp(q):
    axis, theta = _axis_angle(q)
    return [math.tan(theta / 4) * a for a in axis]


def gibbs(q):
    axis, theta = _axis_angle(q)
    return [math.tan(theta / 2) * a for a in axis]


def continuous(qs):
    out, prev = [], None
    for q in qs:
        q = [float(a) for a in q]
        if prev is not None and sum(a * b for a, b in zip(prev, q)) < 0:
            q = [-a for a in q]
        out.append(q)
        prev = q
    return out


def apply(f, *arrays, core_out):
    """f over the broadcast batch of float64 arrays (each a core shape given by
    its last dims: quaternions 4, vectors 3, scalars)."""
    arrs = [np.asarray(a, float) for a in arrays]
    return np.array([f(*xs) for xs in zip(*arrs)]).reshape(len(arrs[0]), *core_out)
