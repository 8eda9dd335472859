#!/usr/bin/env python
"""Max errors of eigrot, scipy and Eigen against an mpmath reference (issue #14).

Usage::

    python benchmarks/accuracy.py            # 20000 samples per case (~16 min of CPU)
    python benchmarks/accuracy.py --quick    # 500 samples per case (~40 s of CPU; CI scale)
    python benchmarks/accuracy.py --ops matrix_to_quat,quat_rotate --dtypes float64

For every operation and input regime (random; near identity, from 1e-15 rad;
near a half turn; non-unit quaternions; for Euler angles at, near and far from
gimbal lock), float64 and float32, the same inputs go to

* eigrot (the public function; float32 in, float32 out),
* scipy (``Rotation.from_X(...).as_Y()``; scipy computes in float64, so its
  float32 rows are a float64 computation rounded to float32),
* Eigen (its Geometry module, through ``benchmarks/cpp/eigen_helper.cpp``, a
  small shared library built here with g++ on first use and loaded with
  ctypes; float32 rows computed in float, as an Eigen user's ``Quaternionf``),

and their outputs are compared with a reference computed from the same inputs
in mpmath at 30 significant digits, vectorised over numpy object arrays. The
reference of a ``matrix_to_*`` function is the conversion of the nearest
rotation (polar factor) of the input matrix; angles, axes and vectors are
compared with the operation's representative where it is unique, up to sign
where it is not (q and -q; the axis of a half turn); Euler angles as
rotations (the matrix of the returned angles against the nearest rotation of
the input), since scipy's and Eigen's ranges differ from eigrot's.

Errors: matrices and quaternions, the max absolute entry error (both are
unit-sized; near identity the quaternion's vector part relative to its norm);
rotation vectors, |r - r_ref| / |r_ref|; axis-angle, the larger of the axis
error and the relative angle error; vectors, |v' - v'_ref| / |v|.

The table (markdown) goes to benchmarks/results/accuracy.md and with every
worst input, the machine and the date to accuracy.json (``--out DIR`` to change
the directory; ``--quick`` writes accuracy_quick.*). The docs' accuracy chart
(docs/figures/accuracy_chart.py) is drawn from accuracy.json.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import os
import platform
import subprocess
import sys
import time
import warnings
from pathlib import Path

import eigrot
import mpmath as mp
import numpy as np
import scipy
from scipy.spatial.transform import Rotation

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
from bench import machine_info  # noqa: E402  (benchmarks/bench.py: one machine record)

mp.mp.dps = 30

# ---------------------------------------------------------------- mpmath, vectorised
_mpf = np.frompyfunc(mp.mpf, 1, 1)
_sqrt = np.frompyfunc(mp.sqrt, 1, 1)
_sin = np.frompyfunc(mp.sin, 1, 1)
_cos = np.frompyfunc(mp.cos, 1, 1)
_atan2 = np.frompyfunc(mp.atan2, 2, 1)
_tofloat = np.frompyfunc(float, 1, 1)


def M(a):
    """float array -> object array of exact mpf values."""
    return _mpf(np.asarray(a, dtype=np.float64))


def F(a):
    return _tofloat(a).astype(np.float64)


LD = np.longdouble


def L(a):
    """mpf object array -> long double (hi + lo in double, then rounded to
    the 64-bit mantissa: within 1e-19 relative of the mpmath value)."""
    hi = F(a)
    lo = F(a - M(hi))
    return hi.astype(LD) + lo.astype(LD)


def mp_norm(v):
    return _sqrt(sum(v[..., k] * v[..., k] for k in range(v.shape[-1])))


def mp_normalize(q):
    return q / mp_norm(q)[..., None]


def mp_canonical(q):
    """Sign with w > 0 (else the first non-zero of x, y, z positive)."""
    f = F(q)
    flip = np.zeros(len(f), bool)
    undecided = np.ones(len(f), bool)
    for k in range(4):
        flip |= undecided & (f[:, k] < 0)
        undecided &= f[:, k] == 0
    out = q.copy()
    out[flip] = -q[flip]
    return out


def mp_quat_matrix(q):
    """Matrix of q / |q| (Hamilton, active)."""
    w, x, y, z = (q[:, k] for k in range(4))
    n = w * w + x * x + y * y + z * z
    m = np.empty((len(q), 3, 3), object)
    m[:, 0, 0] = (w * w + x * x - y * y - z * z) / n
    m[:, 1, 1] = (w * w - x * x + y * y - z * z) / n
    m[:, 2, 2] = (w * w - x * x - y * y + z * z) / n
    m[:, 0, 1] = 2 * (x * y - w * z) / n
    m[:, 1, 0] = 2 * (x * y + w * z) / n
    m[:, 0, 2] = 2 * (x * z + w * y) / n
    m[:, 2, 0] = 2 * (x * z - w * y) / n
    m[:, 1, 2] = 2 * (y * z - w * x) / n
    m[:, 2, 1] = 2 * (y * z + w * x) / n
    return m


def mp_matmul(a, b):
    out = np.empty(np.broadcast_shapes(a.shape, b.shape), object)
    for i in range(3):
        for j in range(3):
            out[:, i, j] = (
                a[:, i, 0] * b[:, 0, j] + a[:, i, 1] * b[:, 1, j] + a[:, i, 2] * b[:, 2, j]
            )
    return out


def mp_nearest_rotation(m, steps=3):
    """Polar factor by Newton's iteration X <- (X + X^-T) / 2 (quadratic:
    three steps from a float32 matrix reach far below 1e-30)."""
    x = m.copy()
    for _ in range(steps):
        cof = np.empty_like(x)
        for i in range(3):
            for j in range(3):
                i1, i2, j1, j2 = (i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3
                cof[:, i, j] = x[:, i1, j1] * x[:, i2, j2] - x[:, i1, j2] * x[:, i2, j1]
        det = x[:, 0, 0] * cof[:, 0, 0] + x[:, 0, 1] * cof[:, 0, 1] + x[:, 0, 2] * cof[:, 0, 2]
        x = (x + cof / det[:, None, None]) / 2
    return x


def mp_matrix_quat(r):
    """Canonical unit quaternion of an exact rotation (largest radicand)."""
    m = r
    rad = np.stack(
        [
            1 + m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2],
            1 + m[:, 0, 0] - m[:, 1, 1] - m[:, 2, 2],
            1 - m[:, 0, 0] + m[:, 1, 1] - m[:, 2, 2],
            1 - m[:, 0, 0] - m[:, 1, 1] + m[:, 2, 2],
        ],
        axis=1,
    )
    k = np.argmax(F(rad), axis=1)
    q = np.empty((len(r), 4), object)
    d21, d02, d10 = m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]
    s01, s02, s12 = m[:, 0, 1] + m[:, 1, 0], m[:, 0, 2] + m[:, 2, 0], m[:, 1, 2] + m[:, 2, 1]
    cols = {
        0: (None, d21, d02, d10),
        1: (d21, None, s01, s02),
        2: (d02, s01, None, s12),
        3: (d10, s02, s12, None),
    }
    for kk, parts in cols.items():
        sel = k == kk
        if not sel.any():
            continue
        s = _sqrt(rad[sel, kk]) * 2  # 4 |component|
        for c, p in enumerate(parts):
            q[sel, c] = s / 4 if p is None else p[sel] / s
    return mp_canonical(mp_normalize(q))


def mp_axis_angle_quat(axis, angle):
    u = axis / mp_norm(axis)[:, None]
    h = angle / 2
    s = _sin(h)
    q = np.empty((len(axis), 4), object)
    q[:, 0] = _cos(h)
    for k in range(3):
        q[:, 1 + k] = s * u[:, k]
    return mp_canonical(q)


def mp_rotvec_quat(r):
    n = mp_norm(r)
    zero = F(n) == 0
    q = np.empty((len(r), 4), object)
    h = n / 2
    q[:, 0] = _cos(h)
    f = np.where(zero, mp.mpf(0.5), _sin(h) / np.where(zero, mp.mpf(1), n))
    for k in range(3):
        q[:, 1 + k] = f * r[:, k]
    return mp_canonical(q)


def mp_quat_axis_angle(q):
    """Axis and angle in [0, pi] of any non-zero q (canonical sign first)."""
    q = mp_canonical(q)
    v = q[:, 1:]
    nv = mp_norm(v)
    angle = 2 * _atan2(nv, q[:, 0])
    zero = F(nv) == 0
    axis = v / np.where(zero, mp.mpf(1), nv)[:, None]
    axis[zero] = [mp.mpf(1), mp.mpf(0), mp.mpf(0)]
    return axis, angle


def mp_elementary(axis, t):
    c, s = _cos(t), _sin(t)
    m = np.empty((len(t), 3, 3), object)
    m[:] = mp.mpf(0)
    b, d = (axis + 1) % 3, (axis + 2) % 3
    m[:, axis, axis] = mp.mpf(1)
    m[:, b, b], m[:, b, d], m[:, d, b], m[:, d, d] = c, -s, s, c
    return m


def mp_euler_matrix(angles, seq):
    """scipy's rule: upper case intrinsic R_a1 R_a2 R_a3, lower case extrinsic R_a3 R_a2 R_a1."""
    ax = ["xyz".index(c.lower()) for c in seq]
    r = [mp_elementary(ax[k], angles[:, k]) for k in range(3)]
    if seq.isupper():
        return mp_matmul(mp_matmul(r[0], r[1]), r[2])
    return mp_matmul(mp_matmul(r[2], r[1]), r[0])


def mp_euler_quat(angles, seq):
    """Product of the elementary quaternions (cos(t/2), sin(t/2) e_axis), in
    the order of mp_euler_matrix; canonical sign."""
    ax = ["xyz".index(c.lower()) for c in seq]
    qs = []
    for k in range(3):
        q = np.empty((len(angles), 4), object)
        q[:] = mp.mpf(0)
        q[:, 0] = _cos(angles[:, k] / 2)
        q[:, 1 + ax[k]] = _sin(angles[:, k] / 2)
        qs.append(q)
    if seq.isupper():
        r = mp_multiply(mp_multiply(qs[0], qs[1]), qs[2])
    else:
        r = mp_multiply(mp_multiply(qs[2], qs[1]), qs[0])
    return mp_canonical(r)


def mp_rotate(q, v):
    return np.einsum("nij,nj->ni", mp_quat_matrix(q), v)


def mp_multiply(p, q):
    pw, px, py, pz = (p[:, k] for k in range(4))
    qw, qx, qy, qz = (q[:, k] for k in range(4))
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        axis=1,
    )


# ---------------------------------------------------------------- errors (per sample)
# The outputs are compared in long double (64-bit mantissa) with the mpmath
# reference rounded to long double: the measurement itself is exact to ~1e-19
# relative, three orders below the errors measured, and fully vectorised.
def _ld(out):
    return np.asarray(out).astype(LD)


def err_abs(out, ref):
    d = np.abs(_ld(out) - ref).reshape(len(ref), -1)
    return np.max(d, axis=1).astype(np.float64)


def err_quat(out, ref, relvec=False):
    """q and -q are the same rotation: the smaller of the two distances."""
    o = _ld(out)
    if relvec:  # vector part relative to its norm (near identity)
        sgn = np.where(np.sum(o * ref, axis=1) < 0, -1.0, 1.0).astype(LD)[:, None]
        dv = np.sqrt(np.sum((o[:, 1:] * sgn - ref[:, 1:]) ** 2, axis=1))
        return (dv / np.sqrt(np.sum(ref[:, 1:] ** 2, axis=1))).astype(np.float64)
    return np.minimum(err_abs(o, ref), err_abs(-o, ref))


def _norm(a):
    return np.sqrt(np.sum(a * a, axis=1))


def err_rel_vec(out, ref, scale=None, half_turn=None):
    """|out - ref| / |ref| (or / scale); at a half turn also against -ref."""
    o = _ld(out)
    d = _norm(o - ref)
    if half_turn is not None and half_turn.any():
        d = np.where(half_turn, np.minimum(d, _norm(o + ref)), d)
    s = _norm(ref) if scale is None else LD(scale)
    return (d / np.where(s == 0, 1, s)).astype(np.float64)


def err_axis_angle(axis, angle, ref_axis, ref_angle):
    half = ref_angle > np.pi - 1e-6
    a = _ld(axis)
    ea = err_abs(a, ref_axis)
    if half.any():
        ea = np.where(half, np.minimum(ea, err_abs(-a, ref_axis)), ea)
    eang = np.abs(_ld(angle) - ref_angle) / np.where(ref_angle == 0, 1, ref_angle)
    return np.maximum(ea, eang.astype(np.float64))


def ld_euler_matrix(a, seq):
    """The matrix of Euler angles in long double (sinl / cosl: ~1e-19)."""
    a = _ld(a)
    ax = ["xyz".index(c.lower()) for c in seq]
    r = []
    for k in range(3):
        c, s = np.cos(a[:, k]), np.sin(a[:, k])
        m = np.zeros((len(a), 3, 3), LD)
        i, b, d = ax[k], (ax[k] + 1) % 3, (ax[k] + 2) % 3
        m[:, i, i] = 1
        m[:, b, b], m[:, b, d], m[:, d, b], m[:, d, d] = c, -s, s, c
        r.append(m)
    if seq.isupper():
        return r[0] @ r[1] @ r[2]
    return r[2] @ r[1] @ r[0]


def err_euler(angles, seq, ref_rot):
    """Compared as rotations: the matrix of the returned angles against the
    nearest rotation of the input (both in long double)."""
    return err_abs(ld_euler_matrix(angles, seq), ref_rot)


# ---------------------------------------------------------------- Eigen helper
class Eigen:
    def __init__(self):
        src = HERE / "cpp" / "eigen_helper.cpp"
        build = ROOT / "build" / "accuracy"
        lib = build / "libeigen_helper.so"
        if not lib.exists() or lib.stat().st_mtime < src.stat().st_mtime:
            build.mkdir(parents=True, exist_ok=True)
            inc = Path("/usr/include/eigen3")
            if not (inc / "Eigen").is_dir():
                prefix = subprocess.run(
                    [sys.executable, "-m", "cmeel", "cmake"],
                    capture_output=True,
                    text=True,
                    check=True,
                ).stdout.strip()
                inc = Path(prefix) / "include" / "eigen3"
            cmd = [
                "g++",
                "-std=c++17",
                "-O2",
                "-shared",
                "-fPIC",
                "-isystem",
                str(inc),
                str(src),
                "-o",
                str(lib),
            ]
            subprocess.run(cmd, check=True)
        self.lib = ctypes.CDLL(str(lib))
        self.lib.eigen_op.restype = ctypes.c_int
        p = ctypes.c_void_p
        self.lib.eigen_op.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_long, p, p, p] + [
            ctypes.c_int
        ] * 3

    def __call__(self, op, a, b=None, width=9, axes=(0, 1, 2)):
        a = np.ascontiguousarray(a)
        dt = a.dtype
        b = None if b is None else np.ascontiguousarray(b, dtype=dt)
        out = np.empty((len(a), width), dt)
        rc = self.lib.eigen_op(
            op.encode(),
            int(dt == np.float32),
            len(a),
            a.ctypes.data,
            None if b is None else b.ctypes.data,
            out.ctypes.data,
            *axes,
        )
        if rc != 0:
            raise ValueError(f"eigen_helper: unknown op {op}")
        return out


# ---------------------------------------------------------------- inputs
def rand_axis(rng, n):
    u = rng.standard_normal((n, 3))
    return u / np.linalg.norm(u, axis=1)[:, None]


def regime_angles(rng, regime, n):
    if regime == "random":
        return rng.uniform(0, np.pi, n)
    if regime == "near identity":
        return 10.0 ** rng.uniform(-15, -1, n)
    if regime == "near half turn":
        return np.pi - 10.0 ** rng.uniform(-15, -1, n)
    raise ValueError(regime)


def quats(rng, regime, n):
    if regime in ("random", "non-unit"):
        q = rng.standard_normal((n, 4))
        q /= np.linalg.norm(q, axis=1)[:, None]
        if regime == "non-unit":
            q *= (10.0 ** rng.uniform(-3, 3, n))[:, None]
    else:
        t = regime_angles(rng, regime, n)
        q = np.concatenate(
            [np.cos(t / 2)[:, None], np.sin(t / 2)[:, None] * rand_axis(rng, n)], axis=1
        )
    return q * rng.choice([-1.0, 1.0], n)[:, None]


def matrices(rng, regime, n):
    return Rotation.from_quat(quats(rng, regime, n), scalar_first=True).as_matrix()


EULER_SEQS = ["XYZ", "zyx", "ZXZ", "yzy"]
EULER_REGIMES = [
    "random",
    "at lock",
    "lock + 1e-16..1e-13",
    "lock + 1e-13..1e-8",
    "lock + 1e-8..1e-4",
]


def euler_angles(rng, regime, seq, n):
    proper = seq[0].lower() == seq[2].lower()
    a = rng.uniform(-np.pi, np.pi, (n, 3))
    if regime == "random":
        a[:, 1] = rng.uniform(0, np.pi, n) if proper else rng.uniform(-np.pi / 2, np.pi / 2, n)
        return a
    if regime == "at lock":
        d = np.zeros(n)
    else:
        lo, hi = {
            "lock + 1e-16..1e-13": (-16, -13),
            "lock + 1e-13..1e-8": (-13, -8),
            "lock + 1e-8..1e-4": (-8, -4),
        }[regime]
        d = 10.0 ** rng.uniform(lo, hi, n)
    top = rng.random(n) < 0.5
    if proper:
        a[:, 1] = np.where(top, np.pi - d, d)
    else:
        a[:, 1] = np.where(top, np.pi / 2 - d, -np.pi / 2 + d)
    return a


def eigen_axes(seq):
    """Eigen's eulerAngles(i, j, k) is intrinsic; an extrinsic sequence is the
    intrinsic one reversed, with the angles reversed."""
    ax = tuple("xyz".index(c.lower()) for c in seq)
    return (ax, False) if seq.isupper() else (ax[::-1], True)


# ---------------------------------------------------------------- the cases
def scipy_q(q):
    return Rotation.from_quat(np.asarray(q, np.float64), scalar_first=True)


def scipy_m(m):
    return Rotation.from_matrix(np.asarray(m, np.float64))


def split_aa(rv):
    ang = np.linalg.norm(rv, axis=1)
    axis = rv / np.where(ang == 0, 1.0, ang)[:, None]
    axis[ang == 0] = [1.0, 0.0, 0.0]
    return axis, ang


def cases(args):
    """Yields (op, regime, dtype, inputs, ref_fn, {lib: fn}, err_fn)."""
    E = Eigen()

    want = set(args.ops.split(",")) if args.ops else None

    def on(op):
        return want is None or op in want

    for dt in args.dtypes:
        f32 = dt == "float32"
        cast = (
            (lambda a: np.asarray(a, np.float32)) if f32 else (lambda a: np.asarray(a, np.float64))
        )
        sc = cast  # scipy's float64 result, rounded to the dtype
        # Newton steps to the polar factor: the deviation d (1e-16 / 1e-7) goes
        # to ~d^2 per step; one (float32: two) step reaches below 1e-28.
        steps = 2 if f32 else 1
        seed = 0
        for regime in ["random", "near identity", "near half turn", "non-unit"]:
            seed += 1
            rng = np.random.default_rng([14, seed, int(f32)])
            q = cast(quats(rng, regime, args.n))
            qm = M(q)
            nearid = regime == "near identity"
            qe = (
                cast(q / np.linalg.norm(np.asarray(q, np.float64), axis=1)[:, None])
                if regime == "non-unit"
                else q
            )
            if on("quat_to_matrix"):
                ref = L(mp_quat_matrix(qm))
                yield (
                    "quat_to_matrix",
                    regime,
                    dt,
                    lambda out, ref=ref: err_abs(out, ref),
                    {
                        "eigrot": lambda: eigrot.quat_to_matrix(q),
                        "scipy": lambda: sc(scipy_q(q).as_matrix()),
                        "Eigen": lambda: E("quat_to_matrix", qe, width=9).reshape(-1, 3, 3),
                    },
                )
            if on("quat_to_axis_angle") or on("quat_to_rotvec"):
                ra, rang = mp_quat_axis_angle(qm)
                rrv, ra, rang = L(ra * rang[:, None]), L(ra), L(rang)
                half = rang > np.pi - 1e-6
                if on("quat_to_axis_angle"):
                    yield (
                        "quat_to_axis_angle",
                        regime,
                        dt,
                        lambda out, ra=ra, rang=rang: err_axis_angle(*out, ra, rang),
                        {
                            "eigrot": lambda: eigrot.quat_to_axis_angle(q),
                            "scipy": lambda: tuple(map(sc, split_aa(scipy_q(q).as_rotvec()))),
                            "Eigen": lambda: (lambda o: (o[:, :3], o[:, 3]))(
                                E("quat_to_axis_angle", qe, width=4)
                            ),
                        },
                    )
                if on("quat_to_rotvec"):
                    yield (
                        "quat_to_rotvec",
                        regime,
                        dt,
                        lambda out, r=rrv, h=half: err_rel_vec(out, r, half_turn=h),
                        {
                            "eigrot": lambda: eigrot.quat_to_rotvec(q),
                            "scipy": lambda: sc(scipy_q(q).as_rotvec()),
                            "Eigen": lambda: E("quat_to_rotvec", qe, width=3),
                        },
                    )
            if on("quat_rotate"):
                v = cast(rand_axis(rng, args.n))
                ref = L(mp_rotate(qm, M(v)))
                yield (
                    "quat_rotate",
                    regime,
                    dt,
                    lambda out, ref=ref: err_rel_vec(out, ref, scale=1.0),
                    {
                        "eigrot": lambda v=v: eigrot.quat_rotate(q, v),
                        "scipy": lambda v=v: sc(scipy_q(q).apply(np.asarray(v, np.float64))),
                        "Eigen": lambda v=v: E("quat_rotate", qe, v, width=3),
                    },
                )
            if on("quat_multiply") and regime != "non-unit":
                p = cast(quats(rng, "random", args.n))
                ref = L(mp_multiply(M(p), qm))
                yield (
                    "quat_multiply",
                    regime,
                    dt,
                    lambda out, ref=ref: err_abs(out, ref),
                    {
                        "eigrot": lambda p=p: eigrot.quat_multiply(p, q),
                        "scipy": lambda p=p: sc(
                            (scipy_q(p) * scipy_q(q)).as_quat(scalar_first=True)
                        ),
                        "Eigen": lambda p=p: E("quat_multiply", p, q, width=4),
                    },
                )
            if on("matrix_to_quat") or on("matrix_to_axis_angle") or on("matrix_to_rotvec"):
                if regime == "non-unit":
                    continue
                m = cast(matrices(rng, regime, args.n))
                rot = mp_nearest_rotation(M(m), steps)
                rq = mp_matrix_quat(rot)
                rq_l = L(rq)
                if on("matrix_to_quat"):
                    yield (
                        "matrix_to_quat",
                        regime,
                        dt,
                        lambda out, r=rq_l, rel=nearid: err_quat(out, r, relvec=rel),
                        {
                            "eigrot": lambda m=m: eigrot.matrix_to_quat(m),
                            "scipy": lambda m=m: sc(scipy_m(m).as_quat(scalar_first=True)),
                            "Eigen": lambda m=m: E("matrix_to_quat", m, width=4),
                        },
                    )
                ra, rang = mp_quat_axis_angle(rq)
                rrv, ra, rang = L(ra * rang[:, None]), L(ra), L(rang)
                half = rang > np.pi - 1e-6
                if on("matrix_to_axis_angle"):
                    yield (
                        "matrix_to_axis_angle",
                        regime,
                        dt,
                        lambda out, ra=ra, rang=rang: err_axis_angle(*out, ra, rang),
                        {
                            "eigrot": lambda m=m: eigrot.matrix_to_axis_angle(m),
                            "scipy": lambda m=m: tuple(map(sc, split_aa(scipy_m(m).as_rotvec()))),
                            "Eigen": lambda m=m: (lambda o: (o[:, :3], o[:, 3]))(
                                E("matrix_to_axis_angle", m, width=4)
                            ),
                        },
                    )
                if on("matrix_to_rotvec"):
                    yield (
                        "matrix_to_rotvec",
                        regime,
                        dt,
                        lambda out, r=rrv, h=half: err_rel_vec(out, r, half_turn=h),
                        {
                            "eigrot": lambda m=m: eigrot.matrix_to_rotvec(m),
                            "scipy": lambda m=m: sc(scipy_m(m).as_rotvec()),
                            "Eigen": lambda m=m: E("matrix_to_rotvec", m, width=3),
                        },
                    )
        for regime in ["random", "near identity", "near half turn"]:
            seed += 1
            rng = np.random.default_rng([14, seed, int(f32)])
            axis = cast(rand_axis(rng, args.n))
            ang = regime_angles(rng, regime, args.n)
            if regime == "random":
                ang = ang * rng.choice([-1.0, 1.0], args.n)
            ang = cast(ang)
            rv = cast(np.asarray(axis, np.float64) * np.asarray(ang, np.float64)[:, None])
            rqa = mp_axis_angle_quat(M(axis), M(ang))
            rqr = mp_rotvec_quat(M(rv))
            rqa_l, rqr_l = L(rqa), L(rqr)
            if on("axis_angle_to_matrix"):
                ref = L(mp_quat_matrix(rqa))
                yield (
                    "axis_angle_to_matrix",
                    regime,
                    dt,
                    lambda out, ref=ref: err_abs(out, ref),
                    {
                        "eigrot": lambda axis=axis, ang=ang: eigrot.axis_angle_to_matrix(axis, ang),
                        "scipy": lambda axis=axis, ang=ang: sc(
                            Rotation.from_rotvec(
                                np.asarray(axis, np.float64) * np.asarray(ang, np.float64)[:, None]
                            ).as_matrix()
                        ),
                        "Eigen": lambda axis=axis, ang=ang: E(
                            "axis_angle_to_matrix", axis, ang, width=9
                        ).reshape(-1, 3, 3),
                    },
                )
            if on("axis_angle_to_quat"):
                yield (
                    "axis_angle_to_quat",
                    regime,
                    dt,
                    lambda out, r=rqa_l, rel=regime == "near identity": err_quat(
                        out, r, relvec=rel
                    ),
                    {
                        "eigrot": lambda axis=axis, ang=ang: eigrot.axis_angle_to_quat(axis, ang),
                        "scipy": lambda axis=axis, ang=ang: sc(
                            Rotation.from_rotvec(
                                np.asarray(axis, np.float64) * np.asarray(ang, np.float64)[:, None]
                            ).as_quat(scalar_first=True)
                        ),
                        "Eigen": lambda axis=axis, ang=ang: E(
                            "axis_angle_to_quat", axis, ang, width=4
                        ),
                    },
                )
            if on("rotvec_to_matrix"):
                ref = L(mp_quat_matrix(rqr))
                yield (
                    "rotvec_to_matrix",
                    regime,
                    dt,
                    lambda out, ref=ref: err_abs(out, ref),
                    {
                        "eigrot": lambda rv=rv: eigrot.rotvec_to_matrix(rv),
                        "scipy": lambda rv=rv: sc(
                            Rotation.from_rotvec(np.asarray(rv, np.float64)).as_matrix()
                        ),
                        "Eigen": lambda rv=rv: E("rotvec_to_matrix", rv, width=9).reshape(-1, 3, 3),
                    },
                )
            if on("rotvec_to_quat"):
                yield (
                    "rotvec_to_quat",
                    regime,
                    dt,
                    lambda out, r=rqr_l, rel=regime == "near identity": err_quat(
                        out, r, relvec=rel
                    ),
                    {
                        "eigrot": lambda rv=rv: eigrot.rotvec_to_quat(rv),
                        "scipy": lambda rv=rv: sc(
                            Rotation.from_rotvec(np.asarray(rv, np.float64)).as_quat(
                                scalar_first=True
                            )
                        ),
                        "Eigen": lambda rv=rv: E("rotvec_to_quat", rv, width=4),
                    },
                )
        for seq in EULER_SEQS:
            axes, rev = eigen_axes(seq)
            for regime in EULER_REGIMES:
                seed += 1
                if not any(
                    on(f)
                    for f in (
                        "euler_to_matrix",
                        "matrix_to_euler",
                        "euler_to_quat",
                        "quat_to_euler",
                    )
                ):
                    continue
                rng = np.random.default_rng([14, seed, int(f32)])
                a = cast(euler_angles(rng, regime, seq, args.n))
                if on("euler_to_matrix") and regime in ("random", "at lock"):
                    ref = L(mp_euler_matrix(M(a), seq))
                    a_e = a[:, ::-1] if rev else a
                    yield (
                        f"euler_to_matrix[{seq}]",
                        regime,
                        dt,
                        lambda out, ref=ref: err_abs(out, ref),
                        {
                            "eigrot": lambda a=a, seq=seq: eigrot.euler_to_matrix(a, seq),
                            "scipy": lambda a=a, seq=seq: sc(
                                Rotation.from_euler(seq, np.asarray(a, np.float64)).as_matrix()
                            ),
                            "Eigen": lambda a_e=a_e, axes=axes: E(
                                "euler_to_matrix", a_e, width=9, axes=axes
                            ).reshape(-1, 3, 3),
                        },
                    )
                if on("euler_to_quat") and regime in ("random", "at lock"):
                    ref = L(mp_euler_quat(M(a), seq))
                    a_e = a[:, ::-1] if rev else a
                    yield (
                        f"euler_to_quat[{seq}]",
                        regime,
                        dt,
                        lambda out, ref=ref: err_quat(out, ref),
                        {
                            "eigrot": lambda a=a, seq=seq: eigrot.euler_to_quat(a, seq),
                            "scipy": lambda a=a, seq=seq: sc(
                                Rotation.from_euler(seq, np.asarray(a, np.float64)).as_quat(
                                    scalar_first=True
                                )
                            ),
                            "Eigen": lambda a_e=a_e, axes=axes: E(
                                "euler_to_quat", a_e, width=4, axes=axes
                            ),
                        },
                    )
                if on("quat_to_euler"):
                    qq = cast(
                        Rotation.from_euler(seq, np.asarray(a, np.float64)).as_quat(
                            scalar_first=True
                        )
                    )
                    qrot = L(mp_quat_matrix(M(qq)))

                    def eig_q2e(qq=qq, axes=axes, rev=rev):
                        o = E("quat_to_euler", qq, width=3, axes=axes)
                        return o[:, ::-1] if rev else o

                    def scipy_q2e(qq=qq, seq=seq):
                        with warnings.catch_warnings():
                            warnings.simplefilter("ignore")
                            return sc(scipy_q(qq).as_euler(seq))

                    yield (
                        f"quat_to_euler[{seq}]",
                        regime,
                        dt,
                        lambda out, rot=qrot, seq=seq: err_euler(out, seq, rot),
                        {
                            "eigrot": lambda qq=qq, seq=seq: eigrot.quat_to_euler(
                                qq, seq, gimbal="ignore"
                            ),
                            "scipy": scipy_q2e,
                            "Eigen": eig_q2e,
                        },
                    )
                if on("matrix_to_euler"):
                    m = cast(Rotation.from_euler(seq, np.asarray(a, np.float64)).as_matrix())
                    rot = L(mp_nearest_rotation(M(m), steps))

                    def eig_m2e(m=m, axes=axes, rev=rev):
                        o = E("matrix_to_euler", m, width=3, axes=axes)
                        return o[:, ::-1] if rev else o

                    def scipy_m2e(m=m, seq=seq):
                        with warnings.catch_warnings():
                            warnings.simplefilter("ignore")
                            return sc(scipy_m(m).as_euler(seq))

                    yield (
                        f"matrix_to_euler[{seq}]",
                        regime,
                        dt,
                        lambda out, rot=rot, seq=seq: err_euler(out, seq, rot),
                        {
                            "eigrot": lambda m=m, seq=seq: eigrot.matrix_to_euler(
                                m, seq, gimbal="ignore"
                            ),
                            "scipy": scipy_m2e,
                            "Eigen": eig_m2e,
                        },
                    )


# ---------------------------------------------------------------- main
DEFAULT_N = 20000


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="500 samples per case (CI scale)")
    ap.add_argument(
        "--n", type=int, default=None, help="samples per case (default 20000; --quick 500)"
    )
    ap.add_argument("--ops", default="", help="comma-separated operations (default: all)")
    ap.add_argument("--dtypes", default="float64,float32")
    ap.add_argument(
        "--out", default=str(HERE / "results"), help="directory for accuracy.md / accuracy.json"
    )
    args = ap.parse_args(argv)
    # 20000 by default: the max over 4000 samples of two libraries running the same
    # steps (eigrot's and Eigen's quat_to_rotvec of non-unit quaternions) differed by
    # 1.20x, more than the 1.1x the table allows, and by 1.04x over 20000.
    args.n = args.n or (500 if args.quick else DEFAULT_N)
    args.dtypes = args.dtypes.split(",")
    t0 = time.time()
    rows = []
    for op, regime, dt, errf, fns in cases(args):
        row = {"op": op, "regime": regime, "dtype": dt, "n": args.n}
        for lib, fn in fns.items():
            out = fn()
            e = errf(out)
            i = int(np.argmax(e))
            row[lib] = float(e[i])
            row[lib + "_worst_index"] = i
        eps = float(np.finfo(dt).eps)
        best = min(row["scipy"], row["Eigen"])
        row["eigrot_over_best"] = row["eigrot"] / best if best > 0 else float("inf")
        # "Where all are within about 1 ulp, that is enough" (issue #14).
        row["ok"] = bool(row["eigrot"] <= 1.1 * best or row["eigrot"] <= eps)
        rows.append(row)
        print(
            f"{op:28s} {regime:22s} {dt}  eigrot {row['eigrot']:.2e}  scipy {row['scipy']:.2e}  "
            f"Eigen {row['Eigen']:.2e}  {'ok' if row['ok'] else 'WORSE'}",
            flush=True,
        )
    elapsed = time.time() - t0
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    meta = {
        "n_per_case": args.n,
        "mpmath_dps": mp.mp.dps,
        "seconds": round(elapsed, 1),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "eigrot": getattr(eigrot, "__version__", "?"),
        # The machine (CPU, cores, eigrot's SIMD path) as bench.py records it for
        # latest.json, and when: the docs' accuracy chart shows both.
        "machine": machine_info(),
        "date": time.strftime("%Y-%m-%d %H:%M:%S %z"),
    }
    stem = "accuracy_quick" if args.quick else "accuracy"
    if args.ops or args.n != (500 if args.quick else DEFAULT_N) or len(args.dtypes) != 2:
        stem += "_partial"
    (out / f"{stem}.json").write_text(json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
    lines = [
        f"Max error against mpmath ({mp.mp.dps} digits), {args.n} samples per case "
        f"(scipy {scipy.__version__}, numpy {np.__version__}); ratio = eigrot / the better of scipy and Eigen; "
        "ok: eigrot <= 1.1x the better, or within 1 ulp (eps of the dtype).",
        "",
        "| operation | regime | dtype | eigrot | scipy | Eigen | eigrot / best | |",
        "| --- | --- | --- | ---: | ---: | ---: | ---: | --- |",
    ]
    for r in rows:
        lines.append(
            f"| {r['op']} | {r['regime']} | {r['dtype']} | {r['eigrot']:.2g} | {r['scipy']:.2g} | {r['Eigen']:.2g} | "
            f"{r['eigrot_over_best']:.2f} | {'ok' if r['ok'] else '**worse**'} |"
        )
    n_bad = sum(not r["ok"] for r in rows)
    lines += [
        "",
        f"{len(rows)} cases, {n_bad} where eigrot is worse than the better of scipy and Eigen by > 1.1x "
        f"and above 1 ulp; {elapsed:.0f} s.",
    ]
    (out / f"{stem}.md").write_text("\n".join(lines) + "\n")
    print(f"\n{len(rows)} cases, {n_bad} worse; {elapsed:.0f} s; wrote {out / stem}.md / .json")
    return 0


if __name__ == "__main__":
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    sys.exit(main())
