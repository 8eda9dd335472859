#!/usr/bin/env python
"""eigrot vs scipy.spatial.transform.Rotation vs hand-written numpy, side by side.

Usage::

    python benchmarks/bench.py            # full run (a few minutes on 2 cores)
    python benchmarks/bench.py --quick    # fewer repeats, N up to 1e5
    python benchmarks/bench.py --json out.json --ops quat_to_matrix,quat_multiply

What is timed (every row is the whole user-visible operation, arrays in and out):

* eigrot: the public function, e.g. ``eigrot.quat_to_matrix(q)``, and the same
  with a preallocated ``out=``.
* scipy: ``Rotation.from_X(...)`` followed by ``.as_Y()``, e.g.
  ``Rotation.from_quat(q, scalar_first=True).as_matrix()``; composition is
  ``(Rotation.from_quat(p) * Rotation.from_quat(q)).as_quat()`` and rotating
  vectors ``Rotation.from_quat(q).apply(v)``. The rows marked "(prebuilt)"
  time only ``r1 * r2`` / ``r.apply(v)`` on Rotation objects built beforehand.
  scipy always computes in float64, so its float32 rows are float64 work.
* numpy: a vectorised closed form written with numpy ufuncs (below, in
  ``np_*``); each one is checked against eigrot before it is timed.
* bound: numpy copying the same number of bytes the operation moves. An
  operation that reads ``a`` and writes ``b`` bytes per rotation is compared
  with ``np.copyto(dst, src)`` of ``(a + b) / 2`` bytes per rotation (read
  ``(a+b)/2``, write ``(a+b)/2``) between existing arrays ("bound", the
  target for ``out=``). The "fresh bound" (the target without ``out=``) is
  that copy plus what a fresh output costs: ``np.empty`` of the output's
  ``b`` bytes per rotation with one byte written in every 4 KiB page, so the
  allocation, page faults and zeroing are those of the real output (same
  size, hence the same malloc/mmap path and huge-page behaviour).

Each timing is repeated (7 times, 3 with --quick) after a warm-up call; every
repeat runs enough calls to last >= 50 ms (20 ms with --quick). The candidates
of one row (eigrot, eigrot out=, scipy, numpy, the bounds) are timed
round-robin, one repeat of each per round, so that load from other processes
falls on all of them alike. Reported: the
median and the minimum time per call (N = 1, in microseconds) or per rotation
(N > 1, in nanoseconds). Ratios are of medians. Results go to
benchmarks/results/latest.json unless --json says otherwise.

OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE, when set, only affect numpy's BLAS (which
none of the timed numpy code uses); they are printed with the machine info.
"""

from __future__ import annotations

import argparse
import functools
import gc
import json
import os
import platform
import statistics
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import eigrot
import numpy as np

try:
    import scipy
    from scipy.spatial.transform import Rotation as R
except ImportError:  # pragma: no cover
    R = None
    scipy = None

HERE = Path(__file__).resolve().parent
HAVE_EULER = all(hasattr(eigrot, f) for f in
                 ("euler_to_matrix", "matrix_to_euler", "opk_to_matrix", "matrix_to_opk"))

# ---------------------------------------------------------------------------
# Hand-written vectorised numpy versions (the "numpy" column).


def np_quat_to_matrix(q):
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    f = 2 / (w * w + x * x + y * y + z * z)
    xx, yy, zz = f * x * x, f * y * y, f * z * z
    xy, xz, yz = f * x * y, f * x * z, f * y * z
    wx, wy, wz = f * w * x, f * w * y, f * w * z
    M = np.empty(q.shape[:-1] + (3, 3), q.dtype)
    M[..., 0, 0] = 1 - (yy + zz)
    M[..., 0, 1] = xy - wz
    M[..., 0, 2] = xz + wy
    M[..., 1, 0] = xy + wz
    M[..., 1, 1] = 1 - (xx + zz)
    M[..., 1, 2] = yz - wx
    M[..., 2, 0] = xz - wy
    M[..., 2, 1] = yz + wx
    M[..., 2, 2] = 1 - (xx + yy)
    return M


def _canonical(q):
    return np.where(q[..., :1] < 0, -q, q)


def np_matrix_to_quat(M):
    """Shepperd's method, vectorised with one boolean mask per pivot."""
    batch = M.shape[:-2]
    M = M.reshape(-1, 3, 3)
    m00, m11, m22 = M[:, 0, 0], M[:, 1, 1], M[:, 2, 2]
    tr = m00 + m11 + m22
    k = np.argmax(np.stack([tr, m00, m11, m22], axis=-1), axis=-1)
    q = np.empty((M.shape[0], 4), M.dtype)
    for c in range(4):
        i = np.nonzero(k == c)[0]
        m = M[i]
        if c == 0:
            r = np.sqrt(1 + m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2])
            f = 0.5 / r
            q[i, 0] = 0.5 * r
            q[i, 1] = (m[:, 2, 1] - m[:, 1, 2]) * f
            q[i, 2] = (m[:, 0, 2] - m[:, 2, 0]) * f
            q[i, 3] = (m[:, 1, 0] - m[:, 0, 1]) * f
        elif c == 1:
            r = np.sqrt(1 + m[:, 0, 0] - m[:, 1, 1] - m[:, 2, 2])
            f = 0.5 / r
            q[i, 1] = 0.5 * r
            q[i, 0] = (m[:, 2, 1] - m[:, 1, 2]) * f
            q[i, 2] = (m[:, 0, 1] + m[:, 1, 0]) * f
            q[i, 3] = (m[:, 0, 2] + m[:, 2, 0]) * f
        elif c == 2:
            r = np.sqrt(1 - m[:, 0, 0] + m[:, 1, 1] - m[:, 2, 2])
            f = 0.5 / r
            q[i, 2] = 0.5 * r
            q[i, 0] = (m[:, 0, 2] - m[:, 2, 0]) * f
            q[i, 1] = (m[:, 0, 1] + m[:, 1, 0]) * f
            q[i, 3] = (m[:, 1, 2] + m[:, 2, 1]) * f
        else:
            r = np.sqrt(1 - m[:, 0, 0] - m[:, 1, 1] + m[:, 2, 2])
            f = 0.5 / r
            q[i, 3] = 0.5 * r
            q[i, 0] = (m[:, 1, 0] - m[:, 0, 1]) * f
            q[i, 1] = (m[:, 0, 2] + m[:, 2, 0]) * f
            q[i, 2] = (m[:, 1, 2] + m[:, 2, 1]) * f
    q /= np.sqrt(np.einsum("ij,ij->i", q, q))[:, None]
    return _canonical(q).reshape(batch + (4,))


def np_quat_multiply(p, q):
    pw, px, py, pz = p[..., 0], p[..., 1], p[..., 2], p[..., 3]
    qw, qx, qy, qz = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    out = np.empty(np.broadcast_shapes(p.shape, q.shape), np.result_type(p, q))
    out[..., 0] = pw * qw - px * qx - py * qy - pz * qz
    out[..., 1] = pw * qx + px * qw + py * qz - pz * qy
    out[..., 2] = pw * qy - px * qz + py * qw + pz * qx
    out[..., 3] = pw * qz + px * qy - py * qx + pz * qw
    return out


def np_quat_rotate(q, v):
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    vx, vy, vz = v[..., 0], v[..., 1], v[..., 2]
    n = w * w + x * x + y * y + z * z
    tx = 2 * (y * vz - z * vy)
    ty = 2 * (z * vx - x * vz)
    tz = 2 * (x * vy - y * vx)
    out = np.empty(np.broadcast_shapes(q.shape[:-1], v.shape[:-1]) + (3,),
                   np.result_type(q, v))
    out[..., 0] = vx + (w * tx + (y * tz - z * ty)) / n
    out[..., 1] = vy + (w * ty + (z * tx - x * tz)) / n
    out[..., 2] = vz + (w * tz + (x * ty - y * tx)) / n
    return out


def np_quat_inverse(q):
    n = np.einsum("...i,...i->...", q, q)[..., None]
    out = q / n
    out[..., 1:] *= -1
    return out


def _rodrigues(u, theta):
    c, s = np.cos(theta), np.sin(theta)
    h = np.sin(0.5 * theta)
    k = 2 * h * h
    x, y, z = u[..., 0], u[..., 1], u[..., 2]
    M = np.empty(u.shape[:-1] + (3, 3), u.dtype)
    M[..., 0, 0] = c + k * x * x
    M[..., 0, 1] = k * x * y - s * z
    M[..., 0, 2] = k * x * z + s * y
    M[..., 1, 0] = k * x * y + s * z
    M[..., 1, 1] = c + k * y * y
    M[..., 1, 2] = k * y * z - s * x
    M[..., 2, 0] = k * x * z - s * y
    M[..., 2, 1] = k * y * z + s * x
    M[..., 2, 2] = c + k * z * z
    return M


def np_rotvec_to_matrix(r):
    theta = np.sqrt(np.einsum("...i,...i->...", r, r))
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(theta[..., None] > 0, r / theta[..., None], 0)
    return _rodrigues(u.astype(r.dtype, copy=False), theta)


def np_axis_angle_to_matrix(axis, angle):
    u = axis / np.sqrt(np.einsum("...i,...i->...", axis, axis))[..., None]
    return _rodrigues(u, angle)


def np_rotvec_to_quat(r):
    theta = np.sqrt(np.einsum("...i,...i->...", r, r))
    h = 0.5 * theta
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(theta > 0, np.sin(h) / theta, 0.5).astype(r.dtype, copy=False)
    q = np.empty(r.shape[:-1] + (4,), r.dtype)
    q[..., 0] = np.cos(h)
    q[..., 1:] = f[..., None] * r
    return _canonical(q)


def np_quat_to_axis_angle(q):
    q = _canonical(q)
    v = q[..., 1:]
    nv = np.sqrt(np.einsum("...i,...i->...", v, v))
    angle = 2 * np.arctan2(nv, q[..., 0])
    with np.errstate(invalid="ignore", divide="ignore"):
        axis = np.where(nv[..., None] > 0, v / nv[..., None], np.array([1, 0, 0], q.dtype))
    return axis, angle


def np_quat_to_rotvec(q):
    axis, angle = np_quat_to_axis_angle(q)
    return axis * angle[..., None]


def np_matrix_to_rotvec(M):
    return np_quat_to_rotvec(np_matrix_to_quat(M))


def np_matrix_to_axis_angle(M):
    return np_quat_to_axis_angle(np_matrix_to_quat(M))


def np_euler_zyx_to_matrix(yaw, pitch, roll):
    """Intrinsic Z-Y'-X'' (= extrinsic x-y-z with the angles reversed), closed form."""
    cy, sy = np.cos(yaw), np.sin(yaw)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cr, sr = np.cos(roll), np.sin(roll)
    M = np.empty(np.shape(yaw) + (3, 3), np.result_type(yaw))
    M[..., 0, 0] = cp * cy
    M[..., 0, 1] = sr * sp * cy - cr * sy
    M[..., 0, 2] = cr * sp * cy + sr * sy
    M[..., 1, 0] = cp * sy
    M[..., 1, 1] = sr * sp * sy + cr * cy
    M[..., 1, 2] = cr * sp * sy - sr * cy
    M[..., 2, 0] = -sp
    M[..., 2, 1] = sr * cp
    M[..., 2, 2] = cr * cp
    return M


def np_matrix_to_euler_zyx(M):
    pitch = np.arcsin(np.clip(-M[..., 2, 0], -1, 1))
    yaw = np.arctan2(M[..., 1, 0], M[..., 0, 0])
    roll = np.arctan2(M[..., 2, 1], M[..., 2, 2])
    return yaw, pitch, roll


def np_euler_to_matrix(a, seq):
    if seq == "ZYX":
        return np_euler_zyx_to_matrix(a[..., 0], a[..., 1], a[..., 2])
    if seq == "xyz":  # extrinsic x, y, z = intrinsic Z, Y, X with the angles reversed
        return np_euler_zyx_to_matrix(a[..., 2], a[..., 1], a[..., 0])
    raise ValueError(seq)


def np_matrix_to_euler(M, seq):
    y, p, r = np_matrix_to_euler_zyx(M)
    return np.stack([y, p, r] if seq == "ZYX" else [r, p, y], axis=-1)


def np_opk_to_matrix(opk):
    """Wolf's omega-phi-kappa matrix M = M_z(kappa) M_y(phi) M_x(omega)."""
    so, co = np.sin(opk[..., 0]), np.cos(opk[..., 0])
    sp, cp = np.sin(opk[..., 1]), np.cos(opk[..., 1])
    sk, ck = np.sin(opk[..., 2]), np.cos(opk[..., 2])
    M = np.empty(opk.shape[:-1] + (3, 3), opk.dtype)
    M[..., 0, 0] = cp * ck
    M[..., 0, 1] = co * sk + so * sp * ck
    M[..., 0, 2] = so * sk - co * sp * ck
    M[..., 1, 0] = -cp * sk
    M[..., 1, 1] = co * ck - so * sp * sk
    M[..., 1, 2] = so * ck + co * sp * sk
    M[..., 2, 0] = sp
    M[..., 2, 1] = -so * cp
    M[..., 2, 2] = co * cp
    return M


def np_matrix_to_opk(M):
    omega = np.arctan2(-M[..., 2, 1], M[..., 2, 2])
    phi = np.arcsin(np.clip(M[..., 2, 0], -1, 1))
    kappa = np.arctan2(-M[..., 1, 0], M[..., 0, 0])
    return np.stack([omega, phi, kappa], axis=-1)


# ---------------------------------------------------------------------------
# The operations. Each: inputs(N, dtype, rng) -> tuple of arrays; eigrot(*a),
# eigrot_out(*a, out=o) or None; scipy(*a) or None; numpy(*a); a comparison.


def _unit_quats(n, dt, rng):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    return q.astype(dt)


def _matrices(n, dt, rng):
    return eigrot.quat_to_matrix(_unit_quats(n, np.float64, rng)).astype(dt)


def _angles3(n, dt, rng):
    a = rng.uniform(-np.pi, np.pi, size=(n, 3))
    a[:, 1] *= 0.45  # keep the middle angle away from gimbal lock
    return a.astype(dt)


def _rotvecs(n, dt, rng):
    return (rng.normal(size=(n, 3)) * 1.2).astype(dt)


def _as_matrix_from_quat(q):
    return R.from_quat(q, scalar_first=True).as_matrix()


def _same_rotation_q(a, b, tol):
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    d = np.minimum(np.abs(a - b).max(-1), np.abs(a + b).max(-1))
    assert d.max() <= tol, d.max()


def _close(a, b, tol):
    if isinstance(a, tuple):
        for x, y in zip(a, b):
            _close(x, y, tol)
        return
    np.testing.assert_allclose(np.asarray(a, np.float64), np.asarray(b, np.float64),
                               atol=tol, rtol=0)


def _gibbs_close(a, b, tol):
    """Gibbs vectors compared as the rotations they denote: near a half turn they
    reach 1e5 and more, where an error of float32 rounding in the input's w
    (~1e-7 / w relative) is the conditioning of the map, not a wrong result."""
    _same_rotation_q(np_gibbs_to_quat(np.asarray(a, np.float64)),
                     np_gibbs_to_quat(np.asarray(b, np.float64)), tol)


def _euler_close(seq):
    def cmp(a, b, tol):  # compare the rotations the angles denote
        _close(np_euler_to_matrix(np.asarray(a, np.float64), seq),
               np_euler_to_matrix(np.asarray(b, np.float64), seq), tol)
    return cmp


def _opk_close(a, b, tol):
    _close(np_opk_to_matrix(np.asarray(a, np.float64)), np_opk_to_matrix(np.asarray(b, np.float64)),
           tol)


class Op:
    def __init__(self, name, inputs, e, np_f, sp=None, out_shape=None, cmp=_close,
                 memory_bound=False, n1_scipy_10x=False, need=None, sp_prebuilt=None, note=""):
        self.name, self.inputs, self.e, self.np_f, self.sp = name, inputs, e, np_f, sp
        self.out_shape, self.cmp, self.memory_bound = out_shape, cmp, memory_bound
        self.n1_scipy_10x, self.need, self.sp_prebuilt, self.note = (
            n1_scipy_10x, need, sp_prebuilt, note)


def _e(name, *fixed, **kw):
    def call(*a, **k):
        return getattr(eigrot, name)(*a, *fixed, **kw, **k)
    call.__name__ = name
    return call


# --- statistics (algebra2): reductions over all N rotations / vector pairs ---


def np_quat_mean(q):
    """Markley's mean in numpy: eigenvector of the largest eigenvalue of sum q q^T / |q|^2."""
    q = np.asarray(q, np.float64).reshape(-1, 4)
    qn = q / np.linalg.norm(q, axis=-1, keepdims=True)
    _, v = np.linalg.eigh(qn.T @ qn)
    m = v[:, -1]
    return m if m[0] >= 0 else -m


def np_align_vectors(a, b):
    """Kabsch in numpy (the shortest arc for a single pair), rssd from the vectors."""
    a = np.asarray(a, np.float64)
    b = np.asarray(b, np.float64)
    if a.ndim == 1:  # one pair: the shortest rotation (not anti-parallel here)
        an, bn = a / np.linalg.norm(a), b / np.linalg.norm(b)
        q = np.concatenate([[1 + an @ bn], np.cross(bn, an)])
        q /= np.linalg.norm(q)
        Rm = np_quat_to_matrix(q)
        return q, np.sqrt(np.sum((a - Rm @ b) ** 2))
    U, _, Vt = np.linalg.svd(a.T @ b)
    d = np.sign(np.linalg.det(U @ Vt))
    Rm = U @ np.diag([1.0, 1.0, d]) @ Vt
    return np_matrix_to_quat(Rm), np.sqrt(np.sum((a - b @ Rm.T) ** 2))


def _align_close(a, b, tol):
    _same_rotation_q(a[0][None], b[0][None], tol)
    np.testing.assert_allclose(float(a[1]), float(b[1]), rtol=tol * 100, atol=tol)


def _sp_align(a, b):
    r, rssd = R.align_vectors(a, b)
    return r.as_quat(scalar_first=True), rssd


def _stat_ops():
    return [
        Op("quat_mean",
           lambda n, dt, g: ((_unit_quats(n, np.float64, g) * 0.3 + [1, 0, 0, 0]).astype(dt),),
           _e("quat_mean"), np_quat_mean,
           lambda q: R.from_quat(q, scalar_first=True).mean().as_quat(scalar_first=True), (4,),
           cmp=lambda a, b, tol: _same_rotation_q(np.asarray(a)[None], np.asarray(b)[None], tol),
           note="reduction: all N -> 1; scipy: from_quat(q).mean().as_quat()"),
        Op("align_vectors", lambda n, dt, g: (_rotvecs(n, dt, g), _rotvecs(n, dt, g)),
           _e("align_vectors"), np_align_vectors, _sp_align, None, cmp=_align_close,
           note="reduction: N pairs -> (q, rssd); scipy: Rotation.align_vectors(a, b)"),
    ]


def build_ops():
    ops = [
        Op("quat_to_matrix", lambda n, dt, g: (_unit_quats(n, dt, g),), _e("quat_to_matrix"),
           np_quat_to_matrix, _as_matrix_from_quat, (3, 3), memory_bound=True),
        Op("matrix_to_quat", lambda n, dt, g: (_matrices(n, dt, g),), _e("matrix_to_quat"),
           np_matrix_to_quat, lambda M: R.from_matrix(M).as_quat(scalar_first=True), (4,),
           cmp=_same_rotation_q, n1_scipy_10x=True),
    ]
    for seq in ("ZYX", "xyz"):
        kind = "intrinsic" if seq.isupper() else "extrinsic"
        ops.append(Op(f"euler_to_matrix[{seq}]", lambda n, dt, g: (_angles3(n, dt, g),),
                      _e("euler_to_matrix", seq), lambda a, s=seq: np_euler_to_matrix(a, s),
                      lambda a, s=seq: R.from_euler(s, a).as_matrix(), (3, 3),
                      n1_scipy_10x=True, need="euler", note=kind))
        ops.append(Op(f"matrix_to_euler[{seq}]", lambda n, dt, g: (_matrices(n, dt, g),),
                      _e("matrix_to_euler", seq), lambda M, s=seq: np_matrix_to_euler(M, s),
                      lambda M, s=seq: R.from_matrix(M).as_euler(s), None,
                      cmp=_euler_close(seq), need="euler", note=kind))
    ops += [
        Op("opk_to_matrix", lambda n, dt, g: (_angles3(n, dt, g),), _e("opk_to_matrix"),
           np_opk_to_matrix,
           lambda a: np.swapaxes(R.from_euler("XYZ", a).as_matrix(), -1, -2), (3, 3),
           need="euler", note="scipy: from_euler('XYZ').as_matrix() transposed (a view)"),
        Op("matrix_to_opk", lambda n, dt, g: (_matrices(n, dt, g),), _e("matrix_to_opk"),
           np_matrix_to_opk,
           lambda M: R.from_matrix(np.swapaxes(M, -1, -2)).as_euler("XYZ"), None,
           cmp=_opk_close, need="euler"),
        Op("rotvec_to_matrix", lambda n, dt, g: (_rotvecs(n, dt, g),), _e("rotvec_to_matrix"),
           np_rotvec_to_matrix, lambda r: R.from_rotvec(r).as_matrix(), (3, 3),
           n1_scipy_10x=True),
        Op("rotvec_to_quat", lambda n, dt, g: (_rotvecs(n, dt, g),), _e("rotvec_to_quat"),
           np_rotvec_to_quat, lambda r: R.from_rotvec(r).as_quat(scalar_first=True), (4,),
           cmp=_same_rotation_q, memory_bound=True),
        Op("quat_to_rotvec", lambda n, dt, g: (_unit_quats(n, dt, g),), _e("quat_to_rotvec"),
           np_quat_to_rotvec, lambda q: R.from_quat(q, scalar_first=True).as_rotvec(), (3,)),
        Op("matrix_to_rotvec", lambda n, dt, g: (_matrices(n, dt, g),), _e("matrix_to_rotvec"),
           np_matrix_to_rotvec, lambda M: R.from_matrix(M).as_rotvec(), (3,)),
        Op("axis_angle_to_matrix",
           lambda n, dt, g: (_unit_axes(n, dt, g), g.uniform(0, np.pi, n).astype(dt)),
           _e("axis_angle_to_matrix"), np_axis_angle_to_matrix,
           lambda u, t: R.from_rotvec(u * np.asarray(t)[..., None]).as_matrix(), (3, 3),
           note="scipy: from_rotvec(unit_axis * angle).as_matrix()"),
        Op("matrix_to_axis_angle", lambda n, dt, g: (_matrices(n, dt, g),),
           _e("matrix_to_axis_angle"), np_matrix_to_axis_angle, _sp_axis_angle, None,
           note="scipy: from_matrix().as_rotvec(), then norm and divide"),
        Op("quat_multiply", lambda n, dt, g: (_unit_quats(n, dt, g), _unit_quats(n, dt, g)),
           _e("quat_multiply"), np_quat_multiply, _sp_compose, (4,), cmp=_same_rotation_q,
           memory_bound=True, n1_scipy_10x=True, sp_prebuilt="compose",
           note="scipy: (from_quat(p) * from_quat(q)).as_quat()"),
        Op("quat_rotate", lambda n, dt, g: (_unit_quats(n, dt, g), _rotvecs(n, dt, g)),
           _e("quat_rotate"), np_quat_rotate,
           lambda q, v: R.from_quat(q, scalar_first=True).apply(v), (3,),
           memory_bound=True, n1_scipy_10x=True, sp_prebuilt="apply",
           note="scipy: from_quat(q).apply(v)"),
        Op("quat_inverse", lambda n, dt, g: (_unit_quats(n, dt, g),), _e("quat_inverse"),
           np_quat_inverse,
           lambda q: R.from_quat(q, scalar_first=True).inv().as_quat(scalar_first=True), (4,),
           cmp=_same_rotation_q, memory_bound=True, note="scipy: from_quat(q).inv().as_quat()"),
    ]
    # photogrammetry: the drone-to-camera chain with a convergence per photo
    ops.append(Op("ypr_to_opk[convergence]",
                  lambda n, dt, g: (_angles3(n, dt, g), g.uniform(-0.05, 0.05, n).astype(dt)),
                  _pg_ypr_to_opk, np_ypr_to_opk, sp_ypr_to_opk, (3,), cmp=_opk_close,
                  note="C_En(gamma) C_nb(ypr) C_bB to omega-phi-kappa; scipy: "
                       "(from_euler('z', gamma) * S * from_euler('ZYX', ypr) * S)"
                       ".as_euler('XYZ')"))
    # end photogrammetry
    ops += algebra_ops()  # algebra (issue 15, algebra1)
    ops += _stat_ops()  # statistics (algebra2)
    ops += deriv_ops()  # derivatives (issue #16)
    return ops


# photogrammetry: the chain C_EB = C_En C_nb C_bB (eigrot.photogrammetry)
_S_NED = np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, -1]])


def _pg_ypr_to_opk(ypr, gamma, **k):
    from eigrot import photogrammetry

    return photogrammetry.ypr_to_opk(ypr, convergence=gamma, gimbal="ignore", **k)


def np_ypr_to_opk(ypr, gamma):
    """omega-phi-kappa of C_EB = R_z(gamma) S C_nb S in numpy (Wolf's M = C_EB^T)."""
    c_nb = np_euler_zyx_to_matrix(ypr[..., 0], ypr[..., 1], ypr[..., 2])
    c, s = np.cos(gamma), np.sin(gamma)
    c_en = np.zeros(np.shape(gamma) + (3, 3), ypr.dtype)  # R_z(gamma) S
    c_en[..., 0, 0], c_en[..., 0, 1] = -s, c
    c_en[..., 1, 0], c_en[..., 1, 1] = c, s
    c_en[..., 2, 2] = -1
    c_eb = c_en @ c_nb @ _S_NED.astype(ypr.dtype)
    return np_matrix_to_opk(np.swapaxes(c_eb, -1, -2))


def sp_ypr_to_opk(ypr, gamma):
    S = R.from_matrix(_S_NED)
    g = np.asarray(gamma)[..., None]  # (N, 1): one angle per rotation
    return (R.from_euler("z", g) * S * R.from_euler("ZYX", ypr) * S).as_euler("XYZ")
# end photogrammetry


def _unit_axes(n, dt, g):
    u = g.normal(size=(n, 3))
    return (u / np.linalg.norm(u, axis=-1, keepdims=True)).astype(dt)


def _sp_axis_angle(M):
    rv = R.from_matrix(M).as_rotvec()
    angle = np.linalg.norm(rv, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return rv / angle[..., None], angle


def _sp_compose(p, q):
    return (R.from_quat(p, scalar_first=True) * R.from_quat(q, scalar_first=True)).as_quat(
        scalar_first=True)



# algebra (issue 15, algebra1): numpy forms of the algebra functions


def _np_qmul(p, q):
    return np_quat_multiply(p, q)


def _np_unit_pow(r, t):
    """(cos(t phi), sin(t phi) u) of unit r, phi = atan2(|v|, w)."""
    n = np.sqrt(np.sum(r[..., 1:] ** 2, -1))
    phi = np.arctan2(n, r[..., 0])
    a = t * phi
    with np.errstate(invalid="ignore", divide="ignore"):
        f = np.where(n > 0, np.sin(a) / n, 0.0)
    return np.concatenate([np.cos(a)[..., None], f[..., None] * r[..., 1:]], -1)


def np_quat_slerp(p, q, t):
    p = p / np.linalg.norm(p, axis=-1, keepdims=True)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    q = np.where(np.sum(p * q, -1, keepdims=True) < 0, -q, q)
    r = _np_qmul(p * np.array([1, -1, -1, -1], p.dtype), q)
    return _np_qmul(p, _np_unit_pow(r, t))


def np_quat_power(q, t):
    n = np.linalg.norm(q, axis=-1)
    return (n ** t)[..., None] * _np_unit_pow(q / n[..., None], t)


def np_quat_angle(p, q):
    r = _np_qmul(p * np.array([1, -1, -1, -1], p.dtype), q)
    return 2 * np.arctan2(np.linalg.norm(r[..., 1:], axis=-1), np.abs(r[..., 0]))


def np_quat_to_mrp(q):
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    q = np.where(q[..., :1] < 0, -q, q)
    return q[..., 1:] / (1 + q[..., :1])


def np_mrp_to_quat(p):
    n2 = np.sum(p * p, -1, keepdims=True)
    s = np.where(n2 > 1, -p / n2, p)
    s2 = np.sum(s * s, -1, keepdims=True)
    return np.concatenate([1 - s2, 2 * s], -1) / (1 + s2)


def np_quat_to_gibbs(q):
    return q[..., 1:] / q[..., :1]


def np_gibbs_to_quat(g):
    q = np.concatenate([np.ones(g.shape[:-1] + (1,), g.dtype), g], -1)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _sp_slerp(p, q, t):
    # what scipy's Slerp computes between two keys: p * Exp(t * Log(p^-1 q)), for N pairs
    rp = R.from_quat(p, scalar_first=True)
    rv = (rp.inv() * R.from_quat(q, scalar_first=True)).as_rotvec()
    return (rp * R.from_rotvec(rv * np.asarray(t)[..., None])).as_quat(scalar_first=True)


def _sp_gibbs(q):
    x = R.from_quat(q, scalar_first=True).as_quat(canonical=True)
    return x[..., :3] / x[..., 3:]


def _canon_quats(n, dt, rng):
    q = _unit_quats(n, dt, rng)
    return np.where(q[..., :1] < 0, -q, q)


def _mrps(n, dt, rng):
    return np_quat_to_mrp(_unit_quats(n, np.float64, rng)).astype(dt)


def _gibbs(n, dt, rng):
    return np_quat_to_gibbs(_canon_quats(n, np.float64, rng)).astype(dt)


def algebra_ops():
    t037 = 0.37
    return [
        Op("quat_slerp", lambda n, dt, g: (_unit_quats(n, dt, g), _unit_quats(n, dt, g),
                                           g.uniform(0, 1, n).astype(dt)),
           _e("quat_slerp"), np_quat_slerp, _sp_slerp, (4,), cmp=_same_rotation_q,
           note="scipy: p * from_rotvec(t * (p.inv() * q).as_rotvec()), what Slerp computes"),
        Op("quat_power", lambda n, dt, g: (_canon_quats(n, dt, g),),
           _e("quat_power", t037), lambda q: np_quat_power(q, t037),
           lambda q: (R.from_quat(q, scalar_first=True) ** t037).as_quat(scalar_first=True),
           (4,), cmp=_same_rotation_q, note="t = 0.37 (scipy's __pow__ takes one exponent)"),
        Op("quat_angle", lambda n, dt, g: (_unit_quats(n, dt, g), _unit_quats(n, dt, g)),
           _e("quat_angle"), np_quat_angle,
           lambda p, q: (R.from_quat(p, scalar_first=True).inv()
                         * R.from_quat(q, scalar_first=True)).magnitude(), (),
           note="scipy: (from_quat(p).inv() * from_quat(q)).magnitude()"),
        Op("quat_to_mrp", lambda n, dt, g: (_unit_quats(n, dt, g),), _e("quat_to_mrp"),
           np_quat_to_mrp, lambda q: R.from_quat(q, scalar_first=True).as_mrp(), (3,)),
        Op("mrp_to_quat", lambda n, dt, g: (_mrps(n, dt, g),), _e("mrp_to_quat"),
           np_mrp_to_quat, lambda p: R.from_mrp(p).as_quat(scalar_first=True), (4,),
           cmp=_same_rotation_q),
        Op("matrix_to_mrp", lambda n, dt, g: (_matrices(n, dt, g),), _e("matrix_to_mrp"),
           lambda M: np_quat_to_mrp(np_matrix_to_quat(M)), lambda M: R.from_matrix(M).as_mrp(),
           (3,)),
        Op("mrp_to_matrix", lambda n, dt, g: (_mrps(n, dt, g),), _e("mrp_to_matrix"),
           lambda p: np_quat_to_matrix(np_mrp_to_quat(p)), lambda p: R.from_mrp(p).as_matrix(),
           (3, 3)),
        Op("quat_to_gibbs", lambda n, dt, g: (_unit_quats(n, dt, g),), _e("quat_to_gibbs"),
           np_quat_to_gibbs, _sp_gibbs, (3,), cmp=_gibbs_close,
           note="scipy: from_quat(q).as_quat(canonical=True), then v / w"),
        Op("gibbs_to_quat", lambda n, dt, g: (_gibbs(n, dt, g),), _e("gibbs_to_quat"),
           np_gibbs_to_quat,
           lambda x: R.from_quat(np.concatenate([x, np.ones(x.shape[:-1] + (1,))], -1)
                                 ).as_quat(scalar_first=True), (4,), cmp=_same_rotation_q,
           note="scipy: from_quat([g, 1]).as_quat() (normalises)"),
        Op("matrix_to_gibbs", lambda n, dt, g: (_matrices(n, dt, g),), _e("matrix_to_gibbs"),
           lambda M: np_quat_to_gibbs(np_matrix_to_quat(M)),
           lambda M: _sp_gibbs(R.from_matrix(M).as_quat(scalar_first=True)), (3,),
           cmp=_gibbs_close, note="scipy: from_matrix(M).as_quat(canonical=True), then v / w"),
        Op("gibbs_to_matrix", lambda n, dt, g: (_gibbs(n, dt, g),), _e("gibbs_to_matrix"),
           lambda x: np_quat_to_matrix(np_gibbs_to_quat(x)),
           lambda x: R.from_quat(np.concatenate([x, np.ones(x.shape[:-1] + (1,))], -1)
                                 ).as_matrix(), (3, 3),
           note="scipy: from_quat([g, 1]).as_matrix()"),
    ]

# ---------------------------------------------------------------------------
# derivatives (issue #16): vectorised numpy versions of the same closed forms,
# the rows, and their targets (N = 1e6: >= 10x faster than numpy and within
# 2x of the bound for moving their bytes).


def np_hat(v):
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    o = np.zeros_like(x)
    return np.stack([np.stack([o, -z, y], -1), np.stack([z, o, -x], -1),
                     np.stack([-y, x, o], -1)], -2)


def np_euler_jacobian_zyx(a):
    """dM/dt_k = [s_k]_x M, intrinsic Z-Y-X: s_1 = e_z, s_2 = R_z(t1) e_y, s_3 = M e_x."""
    M = np_euler_zyx_to_matrix(a[..., 0], a[..., 1], a[..., 2])
    s1 = np.zeros_like(a)
    s1[..., 2] = 1
    s2 = np.zeros_like(a)
    s2[..., 0] = -np.sin(a[..., 0])
    s2[..., 1] = np.cos(a[..., 0])
    s3 = M[..., :, 0]
    return np.stack([np_hat(s) @ M for s in (s1, s2, s3)], -1)


def np_opk_jacobian(opk):
    """Wolf's partial derivatives of M = M_z(kappa) M_y(phi) M_x(omega)."""
    so, co = np.sin(opk[..., 0]), np.cos(opk[..., 0])
    sp, cp = np.sin(opk[..., 1]), np.cos(opk[..., 1])
    sk, ck = np.sin(opk[..., 2]), np.cos(opk[..., 2])
    M = np_opk_to_matrix(opk)
    J = np.zeros(opk.shape[:-1] + (3, 3, 3), opk.dtype)
    J[..., :, 1, 0] = -M[..., :, 2]
    J[..., :, 2, 0] = M[..., :, 1]
    J[..., 0, 0, 1] = -sp * ck
    J[..., 0, 1, 1] = so * cp * ck
    J[..., 0, 2, 1] = -co * cp * ck
    J[..., 1, 0, 1] = sp * sk
    J[..., 1, 1, 1] = -so * cp * sk
    J[..., 1, 2, 1] = co * cp * sk
    J[..., 2, 0, 1] = cp
    J[..., 2, 1, 1] = so * sp
    J[..., 2, 2, 1] = -co * sp
    J[..., 0, :, 2] = M[..., 1, :]
    J[..., 1, :, 2] = -M[..., 0, :]
    return J


def np_quat_to_matrix_jacobian(q):
    """dR/dq_k = 2 (G_k - q_k R) / |q|^2 (G_k = dF/dq_k / 2, F = |q|^2 R)."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    n = w * w + x * x + y * y + z * z
    R = np_quat_to_matrix(q)
    G = [np.stack([np.stack(r, -1) for r in rows], -2) for rows in (
        [[w, -z, y], [z, w, -x], [-y, x, w]], [[x, y, z], [y, -x, -w], [z, w, -x]],
        [[-y, x, w], [x, y, z], [-w, z, -y]], [[-z, -w, x], [w, -z, y], [x, y, z]])]
    f = (2 / n)[..., None, None]
    return np.stack([(G[k] - q[..., k, None, None] * R) * f for k in range(4)], -1)


def np_so3_right_jacobian(r):
    """I - (1 - cos t)/t^2 K + (t - sin t)/t^3 K^2 (series below t = 1e-4)."""
    t = np.sqrt(np.einsum("...i,...i->...", r, r))[..., None, None]
    small = t < 1e-4
    ts = np.where(small, 1.0, t)
    a = np.where(small, 0.5 - t * t / 24, (1 - np.cos(ts)) / (ts * ts))
    b = np.where(small, 1 / 6 - t * t / 120, (ts - np.sin(ts)) / (ts * ts * ts))
    K = np_hat(r)
    return (np.eye(3) - a * K + b * (K @ K)).astype(r.dtype, copy=False)


DERIV_OPS = ("euler_jacobian[ZYX]", "opk_jacobian", "quat_to_matrix_jacobian",
             "so3_right_jacobian")


def deriv_ops():
    return [
        Op("euler_jacobian[ZYX]", lambda n, dt, g: (_angles3(n, dt, g),),
           _e("euler_jacobian", "ZYX"), np_euler_jacobian_zyx, None, (3, 3, 3),
           note="27 values per rotation"),
        Op("opk_jacobian", lambda n, dt, g: (_angles3(n, dt, g),), _e("opk_jacobian"),
           np_opk_jacobian, None, (3, 3, 3), note="27 values per rotation; numpy: Wolf's partials"),
        Op("quat_to_matrix_jacobian", lambda n, dt, g: (_unit_quats(n, dt, g),),
           _e("quat_to_matrix_jacobian"), np_quat_to_matrix_jacobian, None, (3, 3, 4),
           note="36 values per rotation"),
        Op("so3_right_jacobian", lambda n, dt, g: (_rotvecs(n, dt, g),), _e("so3_right_jacobian"),
           np_so3_right_jacobian, None, (3, 3), note="9 values per rotation"),
    ]


def check_deriv_targets(records):
    t = []
    big_n = max((r["N"] for r in records if r["dtype"] == "float64"), default=0)
    for r in records:
        if r["op"] not in DERIV_OPS or r["dtype"] != "float64" or r["N"] != big_n or big_n < 2:
            continue
        e, npy = r["eigrot"]["median"], r["numpy"]["median"]
        fb, b = r["bound_fresh"]["median"], r["bound"]["median"]
        t.append({"what": f"N={big_n:g}: {r['op']} >= 10x faster than numpy", "met": npy >= 10 * e,
                  "detail": f"numpy/e {npy / e:.1f}x ({e:.1f} vs {npy:.1f} ns)"})
        t.append({"what": f"N={big_n:g}: {r['op']} <= 2x fresh bound (no out=)",
                  "met": e <= 2 * fb, "detail": f"{e:.1f} vs {fb:.1f} ns: {e / fb:.2f}x"})
        if "eigrot_out" in r:
            eo = r["eigrot_out"]["median"]
            t.append({"what": f"N={big_n:g}: {r['op']} out= <= 2x copy bound", "met": eo <= 2 * b,
                      "detail": f"{eo:.1f} vs {b:.1f} ns: {eo / b:.2f}x"})
    return t


# ---------------------------------------------------------------------------
# N = 1e6 targets of the wave's algebra (issue #15): slerp, power, MRP and Gibbs
# conversions >= 10x faster than scipy's equivalents or within 1.5x of the memory
# bound of their bytes (the fresh bound: a call without out=); the mean and the
# alignment of 1e6 rotations / vector pairs >= 5x faster than scipy's.

ALGEBRA_10X_OPS = ("quat_slerp", "quat_power", "quat_to_mrp", "mrp_to_quat", "matrix_to_mrp",
                   "mrp_to_matrix", "quat_to_gibbs", "gibbs_to_quat", "matrix_to_gibbs",
                   "gibbs_to_matrix")
ALGEBRA_5X_OPS = ("quat_mean", "align_vectors")


def check_algebra_targets(records):
    t = []
    big_n = max((r["N"] for r in records if r["dtype"] == "float64"), default=0)
    for r in records:
        if r["dtype"] != "float64" or r["N"] != big_n or big_n < 2 or "scipy" not in r:
            continue
        e, sp = r["eigrot"]["median"], r["scipy"]["median"]
        if r["op"] in ALGEBRA_10X_OPS:
            fb = r["bound_fresh"]["median"]
            t.append({"what": f"N={big_n:g}: {r['op']} >= 10x faster than scipy or <= 1.5x "
                              "fresh bound",
                      "met": sp >= 10 * e or e <= 1.5 * fb,
                      "detail": f"scipy/e {sp / e:.1f}x, e/fresh bound {e / fb:.2f}"})
        elif r["op"] in ALGEBRA_5X_OPS:
            t.append({"what": f"N={big_n:g}: {r['op']} >= 5x faster than scipy",
                      "met": sp >= 5 * e, "detail": f"scipy/e {sp / e:.1f}x"})
    return t


# ---------------------------------------------------------------------------
# N = 1 of the wave's algebra functions (issue #15: "N = 1 each at most 1 us per
# call"), each next to scipy's equivalent where scipy has one (--algebra-n1).


def algebra_n1_rows():
    """(name, eigrot call, scipy call or None, note) for one rotation each."""
    g = np.random.default_rng(5)
    p, q = _unit_quats(2, np.float64, g)
    q = np.where(q[:1] < 0, -q, q)
    A, B = _matrices(2, np.float64, g)
    u, v = g.normal(size=(2, 3))
    mrp, gib = np_quat_to_mrp(q), np_quat_to_gibbs(q)
    ang = np.array([0.3, -0.4, 1.1])
    ang2 = ang[:2]  # (sliced once: a slice per call cost the rows 0.2 us of their own)
    axes = np.eye(3)[[2, 1, 0]]
    dav = eigrot.quat_to_davenport(q, axes)
    series = np.array([[0.1, 0.2, 3.1], [0.1, 0.2, -3.1]])
    rng = np.random.default_rng(1)
    rows = [
        ("quat_slerp", lambda: eigrot.quat_slerp(p, q, 0.3), lambda: _sp_slerp(p, q, 0.3),
         "scipy: p * from_rotvec(t (p^-1 q).as_rotvec())"),
        ("quat_power", lambda: eigrot.quat_power(q, 0.37),
         lambda: (R.from_quat(q, scalar_first=True) ** 0.37).as_quat(scalar_first=True), ""),
        ("quat_exp", lambda: eigrot.quat_exp(p), None, "no scipy equivalent"),
        ("quat_log", lambda: eigrot.quat_log(p), None, "no scipy equivalent"),
        ("quat_angle", lambda: eigrot.quat_angle(p, q),
         lambda: (R.from_quat(p, scalar_first=True).inv()
                  * R.from_quat(q, scalar_first=True)).magnitude(), ""),
        ("matrix_angle", lambda: eigrot.matrix_angle(A, B),
         lambda: (R.from_matrix(A).inv() * R.from_matrix(B)).magnitude(), ""),
        ("quat_between", lambda: eigrot.quat_between(u, v),
         lambda: R.align_vectors(v, u)[0].as_quat(scalar_first=True),
         "scipy: align_vectors of the one pair"),
        ("quat_canonical", lambda: eigrot.quat_canonical(p),
         lambda: R.from_quat(p, scalar_first=True).as_quat(canonical=True), ""),
        ("quat_to_mrp", lambda: eigrot.quat_to_mrp(q),
         lambda: R.from_quat(q, scalar_first=True).as_mrp(), ""),
        ("mrp_to_quat", lambda: eigrot.mrp_to_quat(mrp),
         lambda: R.from_mrp(mrp).as_quat(scalar_first=True), ""),
        ("matrix_to_mrp", lambda: eigrot.matrix_to_mrp(A), lambda: R.from_matrix(A).as_mrp(), ""),
        ("mrp_to_matrix", lambda: eigrot.mrp_to_matrix(mrp), lambda: R.from_mrp(mrp).as_matrix(),
         ""),
        ("quat_to_gibbs", lambda: eigrot.quat_to_gibbs(q), lambda: _sp_gibbs(q), ""),
        ("gibbs_to_quat", lambda: eigrot.gibbs_to_quat(gib),
         lambda: R.from_quat(np.append(gib, 1.0)).as_quat(scalar_first=True), ""),
        ("matrix_to_gibbs", lambda: eigrot.matrix_to_gibbs(A),
         lambda: _sp_gibbs(R.from_matrix(A).as_quat(scalar_first=True)), ""),
        ("gibbs_to_matrix", lambda: eigrot.gibbs_to_matrix(gib),
         lambda: R.from_quat(np.append(gib, 1.0)).as_matrix(), ""),
        ("davenport_to_quat", lambda: eigrot.davenport_to_quat(axes, dav),
         lambda: R.from_davenport(axes, "extrinsic", dav).as_quat(scalar_first=True), ""),
        ("quat_to_davenport", lambda: eigrot.quat_to_davenport(q, axes),
         lambda: R.from_quat(q, scalar_first=True).as_davenport(axes, "extrinsic"), ""),
        ("davenport_to_matrix", lambda: eigrot.davenport_to_matrix(axes, dav),
         lambda: R.from_davenport(axes, "extrinsic", dav).as_matrix(), ""),
        ("matrix_to_davenport", lambda: eigrot.matrix_to_davenport(A, axes),
         lambda: R.from_matrix(A).as_davenport(axes, "extrinsic"), ""),
        ("euler_to_matrix[z]", lambda: eigrot.euler_to_matrix(0.3, "z"),
         lambda: R.from_euler("z", 0.3).as_matrix(), "1-axis sequence"),
        ("euler_to_quat[XY]", lambda: eigrot.euler_to_quat(ang2, "XY"),
         lambda: R.from_euler("XY", ang2).as_quat(scalar_first=True), "2-axis sequence"),
        ("euler_jacobian[XY]", lambda: eigrot.euler_jacobian(ang2, "XY"), None, ""),
        ("quat_mean", lambda: eigrot.quat_mean(q),
         lambda: R.from_quat(q, scalar_first=True).mean().as_quat(scalar_first=True),
         "of one quaternion"),
        ("align_vectors", lambda: eigrot.align_vectors(u, v),
         lambda: R.align_vectors(u, v), "one pair"),
        ("unwrap_euler", lambda: eigrot.unwrap_euler(series, "xyz"), None,
         "a series of 2 triples"),
        ("quat_continuous", lambda: eigrot.quat_continuous(q), None, ""),
        ("random_quat", lambda: eigrot.random_quat(rng=rng),
         lambda: R.random(rng=rng).as_quat(scalar_first=True), "rng a Generator"),
    ]
    return rows


def run_algebra_n1(repeats, min_time, use_scipy):
    """Print and return the N = 1 table of algebra_n1_rows (us per call)."""
    print("\n## N = 1, the wave's algebra functions: us per call, median (min); "
          "target <= 1 us (issue #15)")
    # Controls, timed before and after the rows: on a loaded machine every call is
    # slower, and e/ctl (eigrot over the wave-1 quat_to_matrix of one quaternion,
    # a thin binding) says how far a row is from the cost of the call machinery.
    q1 = np.array([0.5, 0.5, 0.5, 0.5])
    ctl = {"control: np.add(q, q)": lambda: np.add(q1, q1),
           "control: quat_to_matrix": lambda: eigrot.quat_to_matrix(q1)}
    c0 = timeit_many(ctl, repeats, min_time)
    print(f"{'operation':22s} {'eigrot':>15s} {'scipy':>15s} {'scipy/e':>8s} {'e/ctl':>6s}  "
          "target  note")
    recs = []
    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name, fe, fs, note in algebra_n1_rows():
            cand = {"eigrot": fe}
            if use_scipy and fs is not None:
                cand["scipy"] = fs
            res = timeit_many(cand, repeats, min_time)
            e = res["eigrot"]
            sp = res.get("scipy")
            rec = {"op": name, "eigrot": {"median": e[0] * 1e6, "min": e[1] * 1e6}, "note": note}
            sps = "-"
            ratio = "-"
            if sp is not None:
                rec["scipy"] = {"median": sp[0] * 1e6, "min": sp[1] * 1e6}
                sps = f"{sp[0] * 1e6:6.2f} ({sp[1] * 1e6:5.2f})"
                ratio = f"{sp[0] / e[0]:7.1f}x"
            met = e[0] * 1e6 <= 1.0
            rec["met"] = met
            rows.append((name, e, sps, ratio, met, note))
            recs.append(rec)
    c1 = timeit_many(ctl, repeats, min_time)
    ctl_t = (c0["control: quat_to_matrix"][0] + c1["control: quat_to_matrix"][0]) / 2
    for (name, e, sps, ratio, met, note), rec in zip(rows, recs):
        rec["e_over_control"] = e[0] / ctl_t
        print(f"{name:22s} {e[0] * 1e6:6.2f} ({e[1] * 1e6:5.2f}) {sps:>15s} {ratio:>8s} "
              f"{e[0] / ctl_t:6.1f}  {'met' if met else 'NOT MET':7s} {note}")
    for k in ctl:
        m = (c0[k][0] + c1[k][0]) / 2
        print(f"{k:22s} {m * 1e6:6.2f} (before {c0[k][0] * 1e6:.2f}, after {c1[k][0] * 1e6:.2f})")
        recs.append({"op": k, "eigrot": {"median": m * 1e6}})
    return recs


# ---------------------------------------------------------------------------
# Timing


def _calibrate(f, min_time):
    """After a warm-up call, the number of calls of f() (at most 1e6) that
    take at least min_time, and the seconds they took."""
    f()
    loops = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(loops):
            f()
        dt = time.perf_counter() - t0
        if dt >= min_time or loops >= 10**6:
            return loops, dt
        loops = min(10**6, loops * max(2, int(1.3 * min_time / max(dt, 1e-9)) + 1))


def timeit(f, repeats, min_time):
    """Median and min seconds per call of f()."""
    loops, dt = _calibrate(f, min_time)
    ts = [dt / loops]
    for _ in range(repeats - 1):
        t0 = time.perf_counter()
        for _ in range(loops):
            f()
        ts.append((time.perf_counter() - t0) / loops)
    return statistics.median(ts), min(ts), loops


def timeit_many(fs, repeats, min_time):
    """Like timeit for several callables, interleaved: each repeat round times
    every callable once, so load from other processes hits all of them alike."""
    loops = {k: _calibrate(f, min_time)[0] for k, f in fs.items()}
    ts = {k: [] for k in fs}
    for _ in range(repeats):
        for k, f in fs.items():
            n = loops[k]
            t0 = time.perf_counter()
            for _ in range(n):
                f()
            ts[k].append((time.perf_counter() - t0) / n)
    return {k: (statistics.median(v), min(v)) for k, v in ts.items()}


def _nbytes(arrs):
    return sum(np.asarray(a).nbytes for a in (arrs if isinstance(arrs, tuple) else (arrs,)))


def machine_info():
    info = {"python": sys.version.split()[0], "numpy": np.__version__,
            "scipy": scipy.__version__ if scipy else None, "eigrot": eigrot.__version__,
            "platform": platform.platform(), "cores": os.cpu_count()}
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            k, _, v = line.partition(":")
            if k.strip() in ("Model name", "Core(s) per socket", "Socket(s)", "CPU(s)"):
                info[k.strip()] = v.strip()
    except Exception:  # noqa: BLE001
        pass
    try:
        from eigrot import _core
        info["eigrot_simd"] = _core._simd()
    except (ImportError, AttributeError):
        info["eigrot_simd"] = "generic"
    info["env"] = {k: v for k, v in os.environ.items()
                   if k.startswith(("OPENBLAS_", "OMP_", "MKL_"))}
    return info


def import_time(runs):
    """Seconds that `import mod` adds after numpy, median over fresh interpreters.

    As a user's installed package imports: from bytecode caches. A first, untimed
    import writes them (PYTHONDONTWRITEBYTECODE is lifted for the children: with it
    set and an editable install, every run would compile eigrot's sources again,
    ~100 ms that no installed wheel pays)."""
    code = ("import time, numpy; t = time.perf_counter(); import {m}; "
            "print(time.perf_counter() - t)")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    res = {}
    for mod in ("eigrot", "scipy.spatial.transform"):
        ts = []
        subprocess.run([sys.executable, "-c", f"import {mod}"], capture_output=True, env=env)
        for _ in range(runs):
            out = subprocess.run([sys.executable, "-c", code.format(m=mod)],
                                 capture_output=True, text=True, env=env)
            if out.returncode == 0:
                ts.append(float(out.stdout.strip().splitlines()[-1]))
        res[mod] = {"median": statistics.median(ts), "min": min(ts)} if ts else None
    return res


def thread_test(n, repeats):
    """Wall time of two threads converting one batch each, vs one thread one
    batch: the best (min) of at least 9 repeats each, as the machine is shared.
    Two controls that release the GIL: hashlib (compute-bound: the two cores)
    and a numpy copy of 96 bytes per element (memory-bound: what two threads
    get of the memory bandwidth; a kernel near memory speed cannot do better)."""
    import hashlib

    rng = np.random.default_rng(7)
    res = {}
    blob = b"x" * (n * 8)
    repeats = max(repeats, 9)

    def sha(x, out=None):  # control: hashlib releases the GIL for big buffers
        hashlib.sha256(x).digest()

    def copy(x, out=None):  # control: numpy releases the GIL for large copies
        if out is None:
            return np.empty_like(x)
        np.copyto(out, x)
        return out

    for name, mk, f in [
        ("control: hashlib.sha256", lambda: blob, sha),
        ("control: numpy copy", lambda: np.ones(n * 12, np.float64), copy),
        ("rotvec_to_matrix", lambda: _rotvecs(n, np.float64, rng), eigrot.rotvec_to_matrix),
        ("matrix_to_quat", lambda: _matrices(n, np.float64, rng), eigrot.matrix_to_quat),
        ("quat_to_matrix", lambda: _unit_quats(n, np.float64, rng), eigrot.quat_to_matrix),
    ]:
        a, b = mk(), mk()
        oa, ob = f(a), f(b)

        def one():
            f(a, out=oa)

        def two():
            t = threading.Thread(target=f, args=(b,), kwargs={"out": ob})
            t.start()
            f(a, out=oa)
            t.join()

        t1 = timeit(one, repeats, 0.0)[1]
        c0, w0 = time.process_time(), time.perf_counter()
        t2 = timeit(two, repeats, 0.0)[1]
        cpu_per_wall = (time.process_time() - c0) / (time.perf_counter() - w0)
        res[name] = {"one_thread_s": t1, "two_threads_s": t2, "ratio": t2 / t1,
                     "cpu_per_wall_two": cpu_per_wall}
    return res


# ---------------------------------------------------------------------------


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="3 repeats, N up to 1e5")
    ap.add_argument("--json", default=str(HERE / "results" / "latest.json"))
    ap.add_argument("--ops", default="", help="comma-separated operation names (prefixes)")
    ap.add_argument("--sizes", default="", help="comma-separated N, e.g. 1,1000,1000000")
    ap.add_argument("--dtypes", default="float64,float32")
    ap.add_argument("--repeats", type=int, default=0)
    ap.add_argument("--no-scipy", action="store_true")
    ap.add_argument("--objects", choices=("yes", "no", "only"), default="yes",
                    help="rows of the Rotation / RigidTransform objects (issue 17): with the "
                         "other rows (yes), not at all (no), or alone (only)")
    ap.add_argument("--markdown", metavar="JSON", help="print README tables from a results file")
    ap.add_argument("--simd", choices=("default", "generic", "avx2"), default="default",
                    help="the instruction set of eigrot's kernels: the best this CPU has "
                         "(default), or force the portable SSE2 build (generic) or AVX2")
    ap.add_argument("--algebra-n1", action="store_true",
                    help="only the N = 1 table of the wave's algebra functions next to scipy "
                         "(issue #15's 1 us target)")
    args = ap.parse_args(argv)
    if args.markdown:
        return markdown(json.loads(Path(args.markdown).read_text()))

    repeats = args.repeats or (3 if args.quick else 7)
    min_time = 0.02 if args.quick else 0.05
    if args.algebra_n1:
        recs = run_algebra_n1(repeats, min_time, R is not None and not args.no_scipy)
        if args.json:
            p = Path(args.json)
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(json.dumps({"machine": machine_info(), "algebra_n1": recs,
                                     "date": time.strftime("%Y-%m-%d %H:%M:%S %z")}, indent=1))
        return None
    sizes = ([int(float(s)) for s in args.sizes.split(",")] if args.sizes
             else [1, 1000, 100_000] if args.quick else [1, 1000, 1_000_000])
    dtypes = [np.dtype(d) for d in args.dtypes.split(",")]
    use_scipy = R is not None and not args.no_scipy
    ops = build_ops()
    if args.ops:
        pref = args.ops.split(",")
        ops = [o for o in ops if any(o.name.startswith(p) for p in pref)]

    if args.simd != "default":
        from eigrot import _core
        _core._set_simd(args.simd)
    info = machine_info()
    print(f"# eigrot {eigrot.__version__} benchmark - {info.get('Model name', '?')}, "
          f"{info.get('cores')} cores; python {info['python']}, numpy {info['numpy']}, "
          f"scipy {info['scipy']}")
    if info["env"]:
        print(f"# environment: {info['env']} (affects numpy's BLAS only; no timed code uses it)")
    print(f"# eigrot kernels: {info['eigrot_simd']} (see --simd)")
    print(f"# {repeats} repeats, >= {min_time * 1e3:.0f} ms each; median (min); "
          "N=1: us per call, N>1: ns per rotation")
    if not HAVE_EULER:
        print("# NOTE: this eigrot has no euler_to_matrix/matrix_to_euler/opk_to_matrix/"
              "matrix_to_opk yet: the Euler and omega-phi-kappa rows are skipped.")

    if args.objects == "only":
        obj_sizes = sorted({min(sizes), max(sizes)})
        obj_records, obj_targets = run_objects(obj_sizes, dtypes, repeats, min_time, use_scipy)
        print("\n## import time after numpy (fresh interpreters)")
        imp = import_time(3 if args.quick else 7)
        for k, v in imp.items():
            if v:
                print(f"  import {k:26s} {v['median'] * 1e3:8.1f} ms (min {v['min'] * 1e3:.1f})")
        if args.json:
            p = Path(args.json)
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(json.dumps({"machine": info, "objects": obj_records,
                                     "object_targets": obj_targets, "import_time_s": imp,
                                     "date": time.strftime("%Y-%m-%d %H:%M:%S %z")}, indent=1))
            print(f"\nwrote {p}")
        return None

    records = []

    # Warm up (CPU frequency, lazy imports, first-call caches) before the first row.
    t_end = time.perf_counter() + 0.5
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    while time.perf_counter() < t_end:
        eigrot.quat_to_matrix(q0)
        if R is not None:
            R.from_quat(q0, scalar_first=True).as_matrix()

    gc_was = gc.isenabled()
    gc.disable()
    try:
        for dt in dtypes:
            for n in sizes:
                rng = np.random.default_rng(12345)
                print(f"\n## {dt.name}, N = {n:g}")
                hdr = (f"{'operation':26s} {'eigrot':>15s} {'eigrot out=':>15s} {'scipy':>15s}"
                       f" {'numpy':>15s} {'bound':>9s} {'fresh bnd':>9s} {'e/scipy':>8s}"
                       f" {'e/numpy':>8s} {'e/fresh':>8s} {'out/bnd':>8s}")
                print(hdr)
                for op in ops:
                    if op.need == "euler" and not HAVE_EULER:
                        continue
                    a = op.inputs(max(n, 1), dt, rng)
                    if n == 1:
                        a = tuple(x[0] for x in a)
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        r_e = op.e(*a)
                        r_n = op.np_f(*a)
                    tol = 1e-9 if dt == np.float64 else 2e-4
                    op.cmp(r_e, r_n, tol)  # the numpy version must be right
                    if isinstance(r_e, tuple) or not isinstance(r_e, np.ndarray):
                        assert all(np.asarray(x).dtype == dt for x in
                                   (r_e if isinstance(r_e, tuple) else (r_e,)))
                    else:
                        assert r_e.dtype == dt, (op.name, r_e.dtype)
                    row = {"op": op.name, "dtype": dt.name, "N": n, "note": op.note}
                    per = 1e6 if n == 1 else 1e9 / n
                    fs = {"eigrot": lambda: op.e(*a)}
                    out = None
                    if op.out_shape is not None:
                        out = np.empty(np.shape(r_e), r_e.dtype)
                        try:
                            op.e(*a, out=out)
                            fs["eigrot_out"] = lambda: op.e(*a, out=out)
                        except TypeError:
                            pass
                    if use_scipy and op.sp is not None:
                        a64 = tuple(np.asarray(x, np.float64) for x in a)
                        r_s = op.sp(*a64)
                        op.cmp(r_e, r_s, 1e-9 if dt == np.float64 else 2e-4)
                        fs["scipy"] = lambda: op.sp(*a64)
                        if op.sp_prebuilt:
                            r1 = R.from_quat(a64[0], scalar_first=True)
                            if op.sp_prebuilt == "compose":
                                r2 = R.from_quat(a64[1], scalar_first=True)
                                fs["scipy_prebuilt"] = lambda: r1 * r2
                            else:
                                fs["scipy_prebuilt"] = lambda: r1.apply(a64[1])
                    fs["numpy"] = lambda: op.np_f(*a)
                    if n > 1:
                        per_rot = (_nbytes(a) + _nbytes(r_e)) // n
                        out_per = _nbytes(r_e) // n
                        row["bytes_per_rotation"] = per_rot
                        row["out_bytes_per_rotation"] = out_per
                        half = (per_rot + 1) // 2
                        src = np.ones(n * half, np.uint8)
                        dst = np.empty_like(src)

                        def copy_existing(src=src, dst=dst):
                            np.copyto(dst, src)

                        def copy_fresh(src=src, dst=dst, nb=n * out_per):
                            np.copyto(dst, src)
                            np.empty(nb, np.uint8)[::4096].fill(0)

                        fs["bound"] = copy_existing
                        fs["bound_fresh"] = copy_fresh
                    row.update(timeit_many(fs, repeats, min_time))
                    for k in ("eigrot", "eigrot_out", "scipy", "scipy_prebuilt", "numpy",
                              "bound", "bound_fresh"):
                        if k in row:
                            row[k] = {"median": row[k][0] * per, "min": row[k][1] * per}
                    records.append(row)
                    _print_row(row)
                    if "scipy_prebuilt" in row:
                        _print_row({"op": f"  {op.name} (prebuilt)", "eigrot": row["eigrot"],
                                    "eigrot_out": row.get("eigrot_out"),
                                    "scipy": row["scipy_prebuilt"]})
    finally:
        if gc_was:
            gc.enable()

    print("\n## import time after numpy (fresh interpreters, median of 7)")
    imp = import_time(3 if args.quick else 7)
    for k, v in imp.items():
        if v:
            print(f"  import {k:26s} {v['median'] * 1e3:8.1f} ms (min {v['min'] * 1e3:.1f})")

    n_thr = 200_000 if args.quick else 2_000_000
    print(f"\n## two threads, one batch of {n_thr:g} each, vs one thread one batch (out=)")
    thr = thread_test(n_thr, repeats)
    for k, v in thr.items():
        print(f"  {k:24s} one {v['one_thread_s'] * 1e3:7.1f} ms, two {v['two_threads_s'] * 1e3:7.1f}"
              f" ms: ratio {v['ratio']:.2f} (2.0 = serialised, 1.0 = perfect); "
              f"CPU/wall with two {v['cpu_per_wall_two']:.2f}")
    print("  (best of >= 9 each; if the hashlib control, which releases the GIL, is also near"
          " 2.0 and CPU/wall stays near 1, the machine gave this process only one core: rerun"
          " when idle; the numpy-copy control shows what two threads get of the memory"
          " bandwidth, the limit of the kernels that run near memory speed)")

    obj_records, obj_targets = [], []
    if args.objects == "yes":
        obj_records, obj_targets = run_objects(sorted({min(sizes), max(sizes)}), dtypes,
                                               repeats, min_time, use_scipy)

    targets = check_targets(records, imp, thr)
    print("\n## targets (float64; issue #4)")
    for t in targets:
        print(f"  [{'met' if t['met'] else 'NOT MET'}] {t['what']}: {t['detail']}")

    result = {"machine": info, "repeats": repeats, "min_time_s": min_time, "sizes": sizes,
              "have_euler": HAVE_EULER, "units": "N=1: microseconds per call; N>1: "
              "nanoseconds per rotation", "records": records, "import_time_s": imp,
              "threads": thr, "targets": targets,
              "objects": obj_records, "object_targets": obj_targets,
              "date": time.strftime("%Y-%m-%d %H:%M:%S %z")}
    if args.json:
        p = Path(args.json)
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(json.dumps(result, indent=1))
        print(f"\nwrote {p}")
    return result


# ---------------------------------------------------------------------------
# Rotation objects (issue 17): eigrot.Rotation / RigidTransform vs scipy's
# classes and vs eigrot's functional API doing the same work, side by side.

#: (name, one-rotation speed class vs scipy: 10 = ">= 10x", 3 = ">= 3x", 0 = none)
OBJECT_TARGETS = {"from_quat": 10, "from_euler": 10, "from_matrix": 10, "as_matrix": 3,
                  "as_euler": 3, "apply": 10, "mul": 10, "inv": 10}


def object_rows(n, dt, rng):
    """(name, eigrot callable, scipy callable or None, functional callable) per method.

    The functional column is the same work in eigrot's array API (what the
    method costs over its kernels is the object's overhead)."""
    from eigrot import RigidTransform as ET
    from eigrot import Rotation as E

    q = _unit_quats(n, dt, rng)
    qx = eigrot.wxyz_to_xyzw(q)
    a = _angles3(n, dt, rng)
    M = eigrot.quat_to_matrix(q)
    rv = _rotvecs(n, dt, rng)
    v = _rotvecs(n, dt, rng)
    t = _rotvecs(n, dt, rng)
    if n == 1:
        q, qx, a, M, rv, v, t = (x[0] for x in (q, qx, a, M, rv, v, t))
    e1, e2 = E.from_quat(qx), E.from_quat(eigrot.wxyz_to_xyzw(_unit_quats(max(n, 1), dt, rng))
                                          [0 if n == 1 else slice(None)])
    te = ET.from_components(t, e1)
    def f64(x):
        return np.asarray(x, np.float64)

    # scipy computes in float64: give it float64 arrays made beforehand
    qx64, q64, a64, M64, rv64, v64 = (f64(x) for x in (qx, q, a, M, rv, v))
    s1 = s2 = ts = None
    if R is not None:
        from scipy.spatial.transform import RigidTransform as ST

        s1, s2 = R.from_quat(qx64), R.from_quat(f64(e2.as_quat()))
        ts = ST.from_components(f64(t), s1)
    qq, q2 = e1._q, e2._q
    rows = [
        ("from_quat", lambda: E.from_quat(qx), s1 and (lambda: R.from_quat(qx64)),
         lambda: eigrot.quat_normalize(eigrot.xyzw_to_wxyz(qx))),
        ("from_quat(scalar_first)", lambda: E.from_quat(q, scalar_first=True),
         s1 and (lambda: R.from_quat(q64, scalar_first=True)), lambda: eigrot.quat_normalize(q)),
        ("from_euler", lambda: E.from_euler("xyz", a), s1 and (lambda: R.from_euler("xyz", a64)),
         lambda: eigrot.euler_to_quat(a, "xyz")),
        ("from_matrix", lambda: E.from_matrix(M), s1 and (lambda: R.from_matrix(M64)),
         lambda: (eigrot.is_rotation_matrix(M, atol=1e-12 if dt == np.float64 else 1e-6),
                  eigrot._core.matrix_to_quat(M, False, None))),
        ("from_matrix(assume_valid)", lambda: E.from_matrix(M, assume_valid=True),
         s1 and (lambda: R.from_matrix(M64, assume_valid=True)),
         lambda: eigrot.matrix_to_quat(M, check=False)),
        ("from_rotvec", lambda: E.from_rotvec(rv), s1 and (lambda: R.from_rotvec(rv64)),
         lambda: eigrot.rotvec_to_quat(rv)),
        ("as_quat", lambda: e1.as_quat(), s1 and (lambda: s1.as_quat()),
         lambda: eigrot.wxyz_to_xyzw(qq)),
        ("as_matrix", lambda: e1.as_matrix(), s1 and (lambda: s1.as_matrix()),
         lambda: eigrot.quat_to_matrix(qq)),
        ("as_rotvec", lambda: e1.as_rotvec(), s1 and (lambda: s1.as_rotvec()),
         lambda: eigrot.quat_to_rotvec(qq)),
        ("as_euler", lambda: e1.as_euler("xyz"), s1 and (lambda: s1.as_euler("xyz")),
         lambda: eigrot.quat_to_euler(qq, "xyz")),
        ("apply", lambda: e1.apply(v), s1 and (lambda: s1.apply(v64)),
         lambda: eigrot.quat_rotate(qq, v)),
        ("apply(inverse)", lambda: e1.apply(v, inverse=True),
         s1 and (lambda: s1.apply(v64, inverse=True)),
         lambda: eigrot.quat_rotate(eigrot.quat_conjugate(qq), v)),
        ("mul", lambda: e1 * e2, s1 and (lambda: s1 * s2), lambda: eigrot.quat_multiply(qq, q2)),
        ("inv", lambda: e1.inv(), s1 and (lambda: s1.inv()), lambda: eigrot.quat_conjugate(qq)),
        ("magnitude", lambda: e1.magnitude(), s1 and (lambda: s1.magnitude()),
         lambda: eigrot.quat_to_axis_angle(qq)),
        ("pow(0.5)", lambda: e1**0.5, s1 and (lambda: s1**0.5),
         lambda: eigrot.rotvec_to_quat(eigrot.quat_to_rotvec(qq) * 0.5)),
        ("RigidTransform.apply", lambda: te.apply(v), (lambda: ts.apply(v64)) if ts is not None else None,
         lambda: eigrot.quat_rotate(qq, v) + t),
        ("RigidTransform.mul", lambda: te * te, (lambda: ts * ts) if ts is not None else None,
         lambda: (eigrot.quat_multiply(qq, qq), eigrot.quat_rotate(qq, t) + t)),
        ("RigidTransform.inv", lambda: te.inv(), (lambda: ts.inv()) if ts is not None else None,
         lambda: (lambda c: (c, -eigrot.quat_rotate(c, t)))(eigrot.quat_conjugate(qq))),
    ]
    return rows


def _timeit_many_cpu(fs, repeats, min_time, raw=False):
    """timeit_many on this thread's CPU time (time.thread_time): on a shared
    machine the wall clock also counts the time other processes hold the core,
    which for microsecond calls swamps the differences being measured.
    With raw=True, the lists of seconds per call instead of (median, min)."""
    loops = {k: _calibrate(f, min_time)[0] for k, f in fs.items()}
    ts = {k: [] for k in fs}
    for _ in range(repeats):
        for k, f in fs.items():
            n = loops[k]
            t0 = time.thread_time()
            for _ in range(n):
                f()
            ts[k].append((time.thread_time() - t0) / n)
    if raw:
        return ts
    return {k: (statistics.median(v), min(v)) for k, v in ts.items()}


# N = 1 object rows are timed in this many passes over all methods, each pass
# `repeats` interleaved repeats: this host slows by up to 2x for seconds at a time
# (other guests on the physical core, which thread CPU time does not exclude), so
# one method's repeats taken back to back can all fall in one slow phase.
OBJECT_N1_PASSES = 5


def _time_objects_n1(rows, repeats, min_time):
    """{name: ({candidate: (median, min)}, quiet estimate)} in seconds per call for
    the N = 1 rows [(name, {candidate: callable})], timed in OBJECT_N1_PASSES passes.

    Every round also times a fixed control (np.dot of two 4-vectors), which measures
    the host's speed at that moment. The quiet estimate is the median of the eigrot
    method's time over the control's in the same round, times the control's fastest
    time anywhere in the run: the method's cost at the host's quietest speed."""
    c4 = np.array([0.1, 0.2, 0.3, 0.9])
    control = functools.partial(np.dot, c4, c4)
    raw = {name: {k: [] for k in (*cands, "control")} for name, cands in rows}
    for _ in range(OBJECT_N1_PASSES):
        for name, cands in rows:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                got = _timeit_many_cpu({**cands, "control": control}, repeats, min_time,
                                       raw=True)
            for k, v in got.items():
                raw[name][k] += v
    c_min = min(min(t["control"]) for t in raw.values())
    out = {}
    for name, t in raw.items():
        ctrl = t.pop("control")
        est = statistics.median(e / c for e, c in zip(t["eigrot"], ctrl)) * c_min
        out[name] = ({k: (statistics.median(v), min(v)) for k, v in t.items()}, est)
    return out


def run_objects(sizes, dtypes, repeats, min_time, use_scipy):
    """Print and return the Rotation-object rows and their targets (issue 17).

    N = 1 rows are CPU time per call (thread_time), N > 1 rows wall time."""
    records = []
    for dt in dtypes:
        for n in sizes:
            rng = np.random.default_rng(777)
            print(f"\n## Rotation objects, {dt.name}, N = {n:g} (eigrot.Rotation vs scipy's "
                  "Rotation vs eigrot's functional API for the same work; "
                  f"{'CPU time per call' if n == 1 else 'wall time per rotation'})")
            print(f"{'method':26s} {'eigrot obj':>15s} {'scipy obj':>15s} {'functional':>15s}"
                  f" {'scipy/obj':>9s} {'obj/func':>9s}" + ("  quiet est." if n == 1 else ""))
            per = 1e6 if n == 1 else 1e9 / n
            rows = []
            for name, fe, fs, ff in object_rows(n, dt, rng):
                cands = {"eigrot": fe, "functional": ff}
                if use_scipy and fs is not None:
                    cands["scipy"] = fs
                rows.append((name, cands))
            timed = _time_objects_n1(rows, repeats, min_time) if n == 1 else {}
            for name, cands in rows:
                if n == 1:
                    res, est = timed[name]
                else:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore")
                        res = timeit_many(cands, repeats, min_time)
                row = {"op": name, "dtype": dt.name, "N": n,
                       "clock": "thread CPU time" if n == 1 else "wall"}
                for k, (med, lo) in res.items():
                    row[k] = {"median": med * per, "min": lo * per}
                if n == 1:
                    row["eigrot"]["quiet_estimate"] = est * per
                records.append(row)
                sp = row.get("scipy")
                print(f"{name:26s} {_fmt(row['eigrot'], n == 1)} {_fmt(sp, n == 1)} "
                      f"{_fmt(row['functional'], n == 1)} "
                      f"{(sp['median'] / row['eigrot']['median']) if sp else float('nan'):9.1f} "
                      f"{row['eigrot']['median'] / row['functional']['median']:9.2f}"
                      + (f"  {est * per:10.2f}" if n == 1 else ""))
    targets = []
    for r in records:
        if r["dtype"] != "float64":
            continue
        e, f = r["eigrot"]["median"], r["functional"]["median"]
        if r["N"] == 1 and r["op"] in OBJECT_TARGETS:
            # The absolute target on the quiet-host estimate (_time_objects_n1); the
            # ratios to scipy stay median to median, timed in the same rounds.
            q = r["eigrot"]["quiet_estimate"]
            targets.append({"what": f"objects N=1: {r['op']} <= 1.5 us (quiet-host estimate)",
                            "met": q <= 1.5,
                            "detail": f"{q:.2f} us (median {e:.2f}, fastest {r['eigrot']['min']:.2f})"})
            need = OBJECT_TARGETS[r["op"]]
            if "scipy" in r:
                ratio = r["scipy"]["median"] / e
                targets.append({"what": f"objects N=1: {r['op']} >= {need}x faster than scipy",
                                "met": ratio >= need, "detail": f"{ratio:.1f}x"})
        if r["N"] > 1:
            targets.append({"what": f"objects N={r['N']:g}: {r['op']} within 1.2x of the "
                                    "functional API", "met": e <= 1.2 * f,
                            "detail": f"{e / f:.2f}x ({e:.1f} vs {f:.1f} ns)"})
    print("\n## targets (Rotation objects, float64; issue #17; timings on a shared machine)")
    for t in targets:
        print(f"  [{'met' if t['met'] else 'NOT MET'}] {t['what']}: {t['detail']}")
    return records, targets
# --- end rotation objects ---


def _fmt(v, n1):
    if not v:
        return f"{'-':>15s}"
    m, lo = v["median"], v["min"]
    if n1:
        return f"{m:7.2f} ({lo:5.2f})"
    return f"{m:7.1f} ({lo:5.1f})" if m < 1000 else f"{m:7.0f} ({lo:5.0f})"


def _ratio(a, b):
    return f"{a['median'] / b['median']:8.3f}" if a and b else f"{'-':>8s}"


def _print_row(row):
    n1 = row.get("N", 2) == 1
    b = row.get("bound")
    bf = row.get("bound_fresh")
    print(f"{row['op']:26s} {_fmt(row.get('eigrot'), n1)} {_fmt(row.get('eigrot_out'), n1)} "
          f"{_fmt(row.get('scipy'), n1)} {_fmt(row.get('numpy'), n1)} "
          f"{(b['median'] if b else float('nan')):9.1f} {(bf['median'] if bf else float('nan')):9.1f}"
          f" {_ratio(row.get('eigrot'), row.get('scipy'))} {_ratio(row.get('eigrot'), row.get('numpy'))}"
          f" {_ratio(row.get('eigrot'), bf)} {_ratio(row.get('eigrot_out'), b)}")


def check_targets(records, imp, thr):
    t = []
    f64 = [r for r in records if r["dtype"] == "float64"]
    one = [r for r in f64 if r["N"] == 1]
    if one:
        worst = max(one, key=lambda r: r["eigrot"]["median"])
        t.append({"what": "N=1: every function <= 1 us per call (median)",
                  "met": worst["eigrot"]["median"] <= 1.0,
                  "detail": f"slowest {worst['op']} {worst['eigrot']['median']:.2f} us"})
        ops10 = {o.name: o for o in build_ops() if o.n1_scipy_10x}
        for r in one:
            if r["op"] in ops10 and "scipy" in r:
                ratio = r["scipy"]["median"] / r["eigrot"]["median"]
                t.append({"what": f"N=1: {r['op']} >= 10x faster than scipy", "met": ratio >= 10,
                          "detail": f"{ratio:.1f}x ({r['eigrot']['median']:.2f} vs "
                                    f"{r['scipy']['median']:.2f} us)"})
    big_n = max((r["N"] for r in f64), default=0)
    big = [r for r in f64 if r["N"] == big_n and big_n > 1]
    mb = {o.name for o in build_ops() if o.memory_bound}
    for r in big:
        e = r["eigrot"]["median"]
        # 5x faster than scipy and than numpy (Euler / omega-phi-kappa to matrix:
        # 20x than scipy), each unless that factor would beat the fresh bound,
        # where within 1.5x of the bound suffices.
        need_sp = 20 if r["op"].startswith(("euler_to_matrix", "opk_to_matrix")) else 5
        fb = r["bound_fresh"]["median"]

        def meets(other, factor, e=e, fb=fb):
            return e * factor <= other or (other / factor < fb and e <= 1.5 * fb)

        ok = all(meets(r[k]["median"], need_sp if k == "scipy" else 5)
                 for k in ("scipy", "numpy") if k in r)
        sp = f"scipy/e {r['scipy']['median'] / e:.1f}x, " if "scipy" in r else ""
        t.append({"what": f"N={big_n:g}: {r['op']} >= {need_sp}x faster than scipy and 5x than "
                          "numpy (or <= 1.5x fresh bound)", "met": ok,
                  "detail": f"{sp}numpy/e {r['numpy']['median'] / e:.1f}x, "
                            f"e/fresh bound {e / fb:.2f}"})
        if r["op"] in mb:
            t.append({"what": f"N={big_n:g}: {r['op']} <= 1.5x fresh bound (no out=)",
                      "met": e <= 1.5 * fb, "detail": f"{e:.1f} vs {fb:.1f} ns: {e / fb:.2f}x"})
            if "eigrot_out" in r:
                eo, b = r["eigrot_out"]["median"], r["bound"]["median"]
                t.append({"what": f"N={big_n:g}: {r['op']} out= <= 1.5x copy bound",
                          "met": eo <= 1.5 * b, "detail": f"{eo:.1f} vs {b:.1f} ns: {eo / b:.2f}x"})
            r32 = [x for x in records if x["dtype"] == "float32" and x["N"] == big_n
                   and x["op"] == r["op"]]
            if r32:
                for k in ("eigrot", "eigrot_out"):
                    if k in r and k in r32[0]:
                        s = r[k]["median"] / r32[0][k]["median"]
                        t.append({"what": f"N={big_n:g}: {r['op']}{' out=' if k != 'eigrot' else ''}"
                                          " float32 >= 1.5x faster than float64",
                                  "met": s >= 1.5, "detail": f"{s:.2f}x"})
    t += check_deriv_targets(records)  # derivatives (issue #16)
    t += check_algebra_targets(records)  # algebra at N = 1e6 (issue #15)
    if imp.get("eigrot"):
        ms = imp["eigrot"]["median"] * 1e3
        t.append({"what": "import eigrot <= 20 ms after numpy", "met": ms <= 20,
                  "detail": f"{ms:.1f} ms"})
    ctl = thr.get("control: hashlib.sha256", {}).get("ratio", 0)
    mem = thr.get("control: numpy copy", {}).get("ratio", 0)
    for k, v in thr.items():
        if k.startswith("control"):
            continue
        note = (f" (control hashlib {ctl:.2f}x: only one core free, inconclusive)"
                if ctl >= 1.6 else
                f" (control numpy copy {mem:.2f}x: memory bandwidth shared)" if mem >= 1.6 else "")
        t.append({"what": f"two threads ({k}) clearly < 2x one thread", "met": v["ratio"] < 1.6,
                  "detail": f"{v['ratio']:.2f}x{note}"})
    return t


def markdown(res):
    """The headline tables of benchmarks/README.md from a results file."""
    recs = res["records"]

    def get(r, k):
        return r[k]["median"] if k in r else None

    def f(v, nd=2):
        if v is None:
            return "-"
        return f"{v:.{nd}f}" if v < 100 else f"{v:.0f}"

    one = [r for r in recs if r["dtype"] == "float64" and r["N"] == 1]
    print("float64, N = 1 (us per call, median):\n")
    print("| operation | eigrot | eigrot out= | scipy | scipy prebuilt | numpy | scipy / eigrot |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in one:
        e, s = get(r, "eigrot"), get(r, "scipy")
        print(f"| {r['op']} | {f(e)} | {f(get(r, 'eigrot_out'))} | {f(s, 1)} | "
              f"{f(get(r, 'scipy_prebuilt'), 1)} | {f(get(r, 'numpy'), 1)} | "
              f"{f(s / e, 0) if s else '-'}x |")
    big = max(r["N"] for r in recs)
    for dt in ("float64", "float32"):
        rows = [r for r in recs if r["dtype"] == dt and r["N"] == big]
        if not rows:
            continue
        print(f"\n{dt}, N = {big:g} (ns per rotation, median):\n")
        print("| operation | eigrot | eigrot out= | scipy | numpy | bound | fresh bound |"
              " eigrot / fresh bound | out= / bound |")
        print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
        for r in rows:
            e, eo, b, bf = (get(r, k) for k in ("eigrot", "eigrot_out", "bound", "bound_fresh"))
            print(f"| {r['op']} | {f(e, 1)} | {f(eo, 1)} | {f(get(r, 'scipy'), 0)} | "
                  f"{f(get(r, 'numpy'), 1)} | {f(b, 1)} | {f(bf, 1)} | {f(e / bf)} | "
                  f"{f(eo / b) if eo else '-'} |")
    return res


if __name__ == "__main__":
    main()
