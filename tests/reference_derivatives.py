"""Independent reference for the derivatives (issue #16), from the definitions.

Never calls eigrot. Plain numpy (and mpmath for the SO(3) Jacobians):

* Euler angles: the matrix as the literal product of elementary matrices, its
  derivative by the product rule with the elementary matrix of angle k
  replaced by its entry-wise derivative (dR_x/dt = [[0,0,0],[0,-s,-c],[0,c,-s]]
  etc.); omega-phi-kappa by Wolf's printed partial derivatives;
* Euler rate matrices from the definition of angular velocity:
  body column k = vee(M^T dM/dt_k), space column k = vee(dM/dt_k M^T);
* quaternion Jacobians by the complex step, f'(x) = Im f(x + i h) / h (exact
  to rounding, no cancellation), of the analytic formulas: R(q) = F(q) / (q.q)
  with q.q = sum q_k^2 (no conjugation, so the continuation is analytic),
  quat_rotate as R(q) v, the Hamilton product written out;
* SO(3) Jacobians by their series definitions in 40-digit mpmath,
  J_r = sum_k (-[r]_x)^k / (k+1)!, J_l = sum_k [r]_x^k / (k+1)!, and the
  inverses as mpmath matrix inverses.
"""

from __future__ import annotations

import mpmath as mp
import numpy as np

AXES = {"x": 0, "y": 1, "z": 2}


def elementary(axis: int, t):
    """Active R_axis(t), shape (..., 3, 3); works for complex t too."""
    t = np.asarray(t)
    c, s = np.cos(t), np.sin(t)
    o, i = np.zeros_like(c), np.ones_like(c)
    if axis == 0:
        rows = [[i, o, o], [o, c, -s], [o, s, c]]
    elif axis == 1:
        rows = [[c, o, s], [o, i, o], [-s, o, c]]
    else:
        rows = [[c, -s, o], [s, c, o], [o, o, i]]
    return np.stack([np.stack(r, -1) for r in rows], -2)


def elementary_derivative(axis: int, t):
    """d R_axis(t) / dt, entry by entry."""
    t = np.asarray(t, float)
    c, s = np.cos(t), np.sin(t)
    o = np.zeros_like(c)
    if axis == 0:
        rows = [[o, o, o], [o, -s, -c], [o, c, -s]]
    elif axis == 1:
        rows = [[-s, o, c], [o, o, o], [-c, o, -s]]
    else:
        rows = [[-s, -c, o], [c, -s, o], [o, o, o]]
    return np.stack([np.stack(r, -1) for r in rows], -2)


def _factors(angles, seq):
    """The elementary matrices in the order of the product and the angle
    index of each (intrinsic: R_a1 R_a2 R_a3; extrinsic: R_a3 R_a2 R_a1).
    Sequences of 1 or 2 axes (scipy's "z", "XY") have as many factors."""
    a = np.asarray(angles)
    axes = [AXES[ch.lower()] for ch in seq]
    order = list(range(len(seq))) if seq.isupper() else list(range(len(seq)))[::-1]
    return [(axes[k], k) for k in order], a


def euler_matrix(angles, seq, passive=False):
    facs, a = _factors(angles, seq)
    m = None
    for ax, k in facs:
        e = elementary(ax, a[..., k])
        m = e if m is None else m @ e
    return np.swapaxes(m, -1, -2) if passive else m


def euler_jacobian(angles, seq, passive=False):
    """(..., 3, 3, n): J[..., i, j, k] = dM_ij / d angle_k by the product rule
    (n = len(seq): 3, or 1 and 2 for scipy's short sequences)."""
    facs, a = _factors(np.asarray(angles, float), seq)
    out = []
    for k in range(len(seq)):
        m = None
        for ax, kk in facs:
            e = (elementary_derivative if kk == k else elementary)(ax, a[..., kk])
            m = e if m is None else m @ e
        out.append(np.swapaxes(m, -1, -2) if passive else m)
    return np.stack(out, -1)


def opk_matrix(opk):
    o, p, k = (np.asarray(opk, float)[..., i] for i in range(3))
    so, co, sp, cp, sk, ck = np.sin(o), np.cos(o), np.sin(p), np.cos(p), np.sin(k), np.cos(k)
    rows = [[cp * ck, co * sk + so * sp * ck, so * sk - co * sp * ck],
            [-cp * sk, co * ck - so * sp * sk, so * ck + co * sp * sk],
            [sp, -so * cp, co * cp]]
    return np.stack([np.stack(r, -1) for r in rows], -2)


def opk_jacobian_wolf(opk):
    """Wolf's partial derivatives of M = M_z(kappa) M_y(phi) M_x(omega)."""
    o, p, k = (np.asarray(opk, float)[..., i] for i in range(3))
    so, co, sp, cp, sk, ck = np.sin(o), np.cos(o), np.sin(p), np.cos(p), np.sin(k), np.cos(k)
    m = opk_matrix(opk)
    z = np.zeros_like(o)
    d_omega = np.stack([np.stack([z, -m[..., r, 2], m[..., r, 1]], -1) for r in range(3)], -2)
    d_phi = np.stack([
        np.stack([-sp * ck, so * cp * ck, -co * cp * ck], -1),
        np.stack([sp * sk, -so * cp * sk, co * cp * sk], -1),
        np.stack([cp, so * sp, -co * sp], -1)], -2)
    d_kappa = np.stack([m[..., 1, :], -m[..., 0, :], np.zeros_like(m[..., 0, :])], -2)
    return np.stack([d_omega, d_phi, d_kappa], -1)


def vee(S):
    return np.stack([S[..., 2, 1], S[..., 0, 2], S[..., 1, 0]], -1)


def euler_rate_matrix(angles, seq, frame="body"):
    """Columns: body vee(M^T dM/dt_k), space vee(dM/dt_k M^T)."""
    m = euler_matrix(np.asarray(angles, float), seq)
    j = euler_jacobian(angles, seq)
    mt = np.swapaxes(m, -1, -2)
    cols = []
    for k in range(3):
        d = j[..., k]
        cols.append(vee(mt @ d) if frame == "body" else vee(d @ mt))
    return np.stack(cols, -1)


# ---------------------------------------------------------------------------
# Quaternions (analytic formulas, complex-step derivatives)


def hamilton(p, q):
    pw, px, py, pz = (p[..., i] for i in range(4))
    qw, qx, qy, qz = (q[..., i] for i in range(4))
    return np.stack([pw * qw - px * qx - py * qy - pz * qz,
                     pw * qx + px * qw + py * qz - pz * qy,
                     pw * qy - px * qz + py * qw + pz * qx,
                     pw * qz + px * qy - py * qx + pz * qw], -1)


def quat_matrix(q):
    """R(q) = F(q) / (q . q), analytic in q (complex q allowed)."""
    w, x, y, z = (q[..., i] for i in range(4))
    n = w * w + x * x + y * y + z * z
    rows = [[w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z]]
    return np.stack([np.stack(r, -1) for r in rows], -2) / n[..., None, None]


def complex_step(f, x, h=1e-30):
    """(..., *f_shape, n): df/dx_k of f at x (last axis of x: n parameters)."""
    x = np.asarray(x, float)
    n = x.shape[-1]
    cols = []
    for k in range(n):
        e = np.zeros(n)
        e[k] = h
        cols.append(np.imag(f(x + 1j * e)) / h)
    return np.stack(cols, -1)


def quat_to_matrix_jacobian(q):
    return complex_step(quat_matrix, q)


def quat_rotate_jacobian(q, v):
    q = np.asarray(q, float)
    v = np.asarray(v, float)
    d_q = complex_step(lambda x: np.einsum("...ij,...j->...i", quat_matrix(x), v), q)
    d_v = complex_step(lambda x: np.einsum("...ij,...j->...i", quat_matrix(q), x), v)
    return d_q, d_v


def quat_multiply_jacobian(p, q):
    p = np.asarray(p, float)
    q = np.asarray(q, float)
    return (complex_step(lambda x: hamilton(x, q), p), complex_step(lambda x: hamilton(p, x), q))


def quat_rate(q, omega, frame="body"):
    q = np.asarray(q, float)
    o = np.concatenate([np.zeros((*np.shape(omega)[:-1], 1)), np.asarray(omega, float)], -1)
    return 0.5 * (hamilton(q, o) if frame == "body" else hamilton(o, q))


# ---------------------------------------------------------------------------
# SO(3) Jacobians by their series, in mpmath


def _mp_hat(r):
    x, y, z = (mp.mpf(float(c)) for c in r)
    return mp.matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])


def so3_jacobian_mp(r, which: str, dps: int = 40):
    """One 3x3 Jacobian of the float vector r as a float64 array:
    which in {"right", "left", "right_inverse", "left_inverse"}."""
    with mp.workdps(dps):
        k = _mp_hat(r)
        if which.startswith("right"):
            k = -k
        term = mp.eye(3)
        total = mp.eye(3)
        n = 1
        while True:
            term = term * k / (n + 1)
            total += term
            n += 1
            if mp.mnorm(term, 1) < mp.mpf(10) ** (-dps) and n > 3:
                break
        if which.endswith("inverse"):
            total = mp.inverse(total)
        return np.array([[float(total[i, j]) for j in range(3)] for i in range(3)])
