"""The table of public functions that the robustness battery runs against.

One row (:class:`Spec`) per public function: its array arguments with their
trailing ("core") shapes and the kind of values they hold, the fixed
non-array arguments it needs, the core shapes of its outputs, whether it takes
``out=`` and ``check=``, which inputs it must refuse, and a straightforward
numpy computation of the same thing (``ref``) or a checker of the result
(``verify``) for conversions whose output is only defined up to a convention.

Functions that are not in this build of eigrot (the Euler and omega-phi-kappa
functions before that branch lands) are listed too; :func:`available` drops
them, so adding them to eigrot switches their tests on without editing this
file.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Callable

import eigrot
import numpy as np

# ---------------------------------------------------------------------------
# Straightforward numpy implementations (float64, vectorised over the batch).


def q_mul(p, q):
    pw, px, py, pz = np.moveaxis(np.asarray(p, float), -1, 0)
    qw, qx, qy, qz = np.moveaxis(np.asarray(q, float), -1, 0)
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        -1,
    )


def q_conj(q):
    return np.asarray(q, float) * np.array([1.0, -1, -1, -1])


def q_norm(q):
    return np.linalg.norm(np.asarray(q, float), axis=-1)


def q_normalize(q):
    q = np.asarray(q, float)
    # scale by the largest component first so that 1e300 and 1e-300 work
    m = np.max(np.abs(q), axis=-1, keepdims=True)
    q = q / np.where(m > 0, m, 1.0)
    return q / q_norm(q)[..., None]


def q_inv(q):
    q = np.asarray(q, float)
    return q_conj(q) / (q_norm(q) ** 2)[..., None]


def q_dot(p, q):
    return np.sum(np.asarray(p, float) * np.asarray(q, float), axis=-1)


def q_to_m(q):
    w, x, y, z = np.moveaxis(q_normalize(q), -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def q_rotate(q, v):
    return np.einsum("...ij,...j->...i", q_to_m(q), np.asarray(v, float))


def skew(u):
    x, y, z = np.moveaxis(u, -1, 0)
    o = np.zeros_like(x)
    return np.stack(
        [np.stack([o, -z, y], -1), np.stack([z, o, -x], -1), np.stack([-y, x, o], -1)], -2
    )


def aa_to_m(axis, angle):
    """Rodrigues: I + sin(t) K + (1 - cos(t)) K^2 with K = [u]_x, u = axis / |axis|."""
    axis = np.asarray(axis, float)
    angle = np.asarray(angle, float)
    n = np.linalg.norm(axis, axis=-1, keepdims=True)
    u = np.divide(axis, n, out=np.zeros_like(axis + 0 * angle[..., None]), where=n > 0)
    K = skew(u)
    t = angle[..., None, None]
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * (K @ K)


def aa_to_q(axis, angle):
    axis = np.asarray(axis, float)
    angle = np.asarray(angle, float)
    n = np.linalg.norm(axis, axis=-1, keepdims=True)
    u = np.divide(axis, n, out=np.zeros_like(axis + 0 * angle[..., None]), where=n > 0)
    h = angle[..., None] / 2
    return np.concatenate([np.cos(h), np.sin(h) * u], -1)


def rv_to_m(r):
    r = np.asarray(r, float)
    t = np.linalg.norm(r, axis=-1)
    return aa_to_m(np.where(t[..., None] > 0, r, [1.0, 0, 0]), t)


def rv_to_q(r):
    r = np.asarray(r, float)
    t = np.linalg.norm(r, axis=-1)
    return aa_to_q(np.where(t[..., None] > 0, r, [1.0, 0, 0]), t)


def elementary(axis, t, passive=False):
    t = np.asarray(t, float)
    u = {"x": [1.0, 0, 0], "y": [0, 1.0, 0], "z": [0, 0, 1.0]}[axis]
    M = aa_to_m(np.broadcast_to(u, (*t.shape, 3)), t)
    return np.swapaxes(M, -1, -2) if passive else M


def rotation_deviation(M):
    M = np.asarray(M, float)
    Mt = np.swapaxes(M, -1, -2)
    cof = np.stack(
        [np.cross(M[..., 1, :], M[..., 2, :]), np.cross(M[..., 2, :], M[..., 0, :]),
         np.cross(M[..., 0, :], M[..., 1, :])], -2)
    d = [np.abs(M @ Mt - np.eye(3)), np.abs(Mt @ M - np.eye(3)), np.abs(cof - M)]
    return np.max(np.stack([x.reshape(*x.shape[:-2], 9) for x in d], -1), axis=(-1, -2))


def nearest_rotation(M):
    U, _, Vt = np.linalg.svd(np.asarray(M, float))
    d = np.sign(np.linalg.det(U @ Vt))
    D = np.ones((*d.shape, 3))
    D[..., 2] = d
    return (U * D[..., None, :]) @ Vt


def random_quats(rng, shape):
    q = rng.normal(size=(*shape, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def random_rotations(rng, shape):
    return q_to_m(random_quats(rng, shape))


# ---------------------------------------------------------------------------
# Checkers for conversions whose output is only defined by a convention.

def same_quat(a, b, tol):
    """q and -q are the same rotation."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    d = np.minimum(np.abs(a - b).max(-1, initial=0), np.abs(a + b).max(-1, initial=0))
    assert np.all(d <= tol), f"quaternions differ by {np.max(d, initial=0)}"


def check_quat_of(M, q, tol):
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1, atol=tol)
    assert np.all(q[..., 0] >= 0), "not canonical: w < 0"
    np.testing.assert_allclose(q_to_m(q), M, atol=tol)


def check_axis_angle_of(M, out, tol):
    axis, angle = out
    assert np.all((angle >= 0) & (angle <= np.pi + tol)), "angle outside [0, pi]"
    np.testing.assert_allclose(aa_to_m(axis, angle), M, atol=tol)


def check_rotvec_of(M, r, tol):
    assert np.all(np.linalg.norm(r, axis=-1) <= np.pi + tol)
    np.testing.assert_allclose(rv_to_m(r), M, atol=tol)


def check_nearest(M, R, tol):
    """R is a rotation and no farther from M (Frobenius) than numpy's SVD answer;
    with repeated singular values the nearest rotation is not unique."""
    M = np.asarray(M, float)
    R = np.asarray(R, float)
    assert np.all(rotation_deviation(R) <= max(tol, 1e-12) * 10), "not a rotation"
    d = np.linalg.norm(R - M, axis=(-2, -1))
    d_ref = np.linalg.norm(nearest_rotation(M) - M, axis=(-2, -1))
    assert np.all(d <= d_ref + tol * (1 + d_ref)), f"farther than the SVD answer: {d} > {d_ref}"


def _scipy_euler_to_m(angles, seq):
    from scipy.spatial.transform import Rotation

    a = np.asarray(angles, float)
    flat = a.reshape(-1, a.shape[-1])  # 3 angles, or 1-2 for scipy's short sequences
    return Rotation.from_euler(seq, flat).as_matrix().reshape(*a.shape[:-1], 3, 3)


def euler_to_m(angles, seq, passive=False):
    M = _scipy_euler_to_m(angles, seq)
    return np.swapaxes(M, -1, -2) if passive else M


def opk_to_m(opk):
    return euler_to_m(opk, "XYZ", passive=True)


# --- statistics (algebra2) ---------------------------------------------------
# The reductions fit the table as elementwise functions: quat_mean with
# axis=() averages over no axis (each rotation is its own mean: the shapes,
# dtypes, layouts, NaN and out= rules are those of the reduction's kernels,
# groups of one); align_vectors with a fixed N = 5 pairs per set (core
# (5, 3)), batched over the leading axes. The reductions proper (axis=None /
# int / tuple, weights, N = 1, infinite weights, errors) and random_quat,
# which takes a shape rather than arrays, are tested explicitly in
# tests/test_statistics.py.

def _canonical(q):
    q = q_normalize(q)
    return np.where(q[..., :1] < 0, -q, q)


def _check_align(inputs, res, tol):
    """(q, rssd) minimises sum |a - R b|^2 (no worse than numpy's Kabsch:
    degenerate sets have several minimisers) and rssd^2 is that sum."""
    a, b = (np.asarray(x, float) for x in inputs)
    q, rssd = (np.asarray(x, float) for x in res)
    H = np.swapaxes(b, -1, -2) @ a
    U, _, Vt = np.linalg.svd(H)
    V = np.swapaxes(Vt, -1, -2)
    d = np.sign(np.linalg.det(V @ np.swapaxes(U, -1, -2)))
    D = np.ones((*d.shape, 3))
    D[..., 2] = d
    R_ref = (V * D[..., None, :]) @ np.swapaxes(U, -1, -2)
    R = q_to_m(q)
    loss = np.sum((a - b @ np.swapaxes(R, -1, -2)) ** 2, axis=(-1, -2))
    loss_ref = np.sum((a - b @ np.swapaxes(R_ref, -1, -2)) ** 2, axis=(-1, -2))
    size = 1 + np.sum(a * a + b * b, axis=(-1, -2))
    assert np.all(loss <= loss_ref + 10 * tol * size), f"not optimal: {loss} > {loss_ref}"
    np.testing.assert_allclose(rssd**2, loss, rtol=10 * tol, atol=10 * tol * size.max(initial=1))



# ---------------------------------------------------------------------------
# algebra (issue 15, algebra1): numpy references of the algebra functions


def _vnorm(v):
    """|v| over the last axis without underflow/overflow (scaled by the largest)."""
    m = np.max(np.abs(v), axis=-1)
    ms = np.where(m > 0, m, 1.0)
    with np.errstate(invalid="ignore", over="ignore"):
        return m * np.linalg.norm(v / ms[..., None], axis=-1)


def _polar(q):
    """|q|, phi = atan2(|v|, w) and the unit axis u (x for v = 0) of general q."""
    q = np.asarray(q, float)
    n = _vnorm(q[..., 1:])
    u = np.where((n > 0)[..., None], q[..., 1:] / np.where(n > 0, n, 1.0)[..., None],
                 [1.0, 0, 0])
    return _vnorm(q), np.arctan2(n, q[..., 0]), u


def q_exp(q):
    q = np.asarray(q, float)
    n = _vnorm(q[..., 1:])
    e = np.exp(q[..., 0])
    f = np.where(n > 0, np.sin(n) / np.where(n > 0, n, 1.0), 1.0)
    return np.concatenate([(e * np.cos(n))[..., None], (e * f)[..., None] * q[..., 1:]], -1)


def q_log(q):
    r, phi, u = _polar(q)
    return np.concatenate([np.log(r)[..., None], phi[..., None] * u], -1)


def q_pow(q, t):
    r, phi, u = _polar(q)
    t = np.asarray(t, float)
    a = t * phi
    rt = r**t
    return np.concatenate([(rt * np.cos(a))[..., None], (rt * np.sin(a))[..., None] * u], -1)


def q_slerp(p, q, t):
    p, q = q_normalize(p), q_normalize(q)
    q = np.where((q_dot(p, q) < 0)[..., None], -q, q)
    r = q_mul(q_conj(p), q)
    _, phi, u = _polar(r)
    a = np.asarray(t, float) * phi
    rt = np.concatenate([np.cos(a)[..., None], np.sin(a)[..., None] * u], -1)
    return q_mul(p, rt)


def q_angle(p, q):
    r = q_mul(q_conj(q_normalize(p)), q_normalize(q))
    return 2 * np.arctan2(_vnorm(r[..., 1:]), np.abs(r[..., 0]))


def m_angle(a, b):
    """atan2(sin, cos) of R = A^T B: sin from its skew part, cos from its trace."""
    R = np.swapaxes(np.asarray(a, float), -1, -2) @ np.asarray(b, float)
    s = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0],
                  R[..., 1, 0] - R[..., 0, 1]], -1)
    return np.arctan2(_vnorm(s) / 2, (np.trace(R, axis1=-2, axis2=-1) - 1) / 2)


def q_canonical(q):
    q = np.asarray(q, float)
    w, x, y, z = np.moveaxis(q, -1, 0)
    flip = (w < 0) | ((w == 0) & ((x < 0) | ((x == 0) & ((y < 0) | ((y == 0) & (z < 0))))))
    return np.where(flip[..., None], -q, q) + 0.0


def q_continuous(q):
    """Along axis 0; NaN and zero quaternions are not used as the reference."""
    q = np.array(q, float)
    if q.ndim == 1 or q.shape[0] == 0:
        return q
    out = q.copy()
    ref = out[0].copy()
    have = np.sum(ref * ref, -1) > 0
    for i in range(1, q.shape[0]):
        flip = have & (np.sum(ref * q[i], -1) < 0)
        out[i] = np.where(flip[..., None], -q[i], q[i])
        ok = np.sum(out[i] * out[i], -1) > 0
        ref = np.where(ok[..., None], out[i], ref)
        have = have | ok
    return out


def check_between(inputs, q, tol):
    u, v = (np.asarray(a, float) for a in inputs[:2])
    q = np.asarray(q, float)
    un = u / _vnorm(u)[..., None]
    vn = v / _vnorm(v)[..., None]
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", q_to_m(q), un), vn, atol=tol * 10)
    assert np.all(q[..., 0] >= 0)
    c = np.cross(un, vn)
    ang = np.arctan2(_vnorm(c), np.sum(un * vn, -1))
    np.testing.assert_allclose(2 * np.arctan2(_vnorm(q[..., 1:]), q[..., 0]), ang,
                               atol=max(tol, 1e-7) * 10)


def q_to_mrp(q):
    q = q_normalize(q)
    q = np.where((q[..., :1] < 0), -q, q)
    return q[..., 1:] / (1 + q[..., :1])


def mrp_to_q(p):
    p = np.asarray(p, float)
    n2 = np.sum(p * p, -1, keepdims=True)
    with np.errstate(all="ignore"):
        s = np.where(n2 > 1, -p / n2, p)  # the shadow set
        s2 = np.sum(s * s, -1, keepdims=True)
        q = np.concatenate([1 - s2, 2 * s], -1) / (1 + s2)
    return q_canonical(q)


def q_to_gibbs(q):
    c = q_canonical(q)
    with np.errstate(all="ignore"):
        return np.where(c[..., 1:] == 0, 0.0, c[..., 1:] / c[..., :1])


def gibbs_to_q(g):
    g = np.asarray(g, float)
    return q_normalize(np.concatenate([np.ones((*g.shape[:-1], 1)), g], -1))


def _check_vec3_of(to_q):
    def verify(inputs, res, tol):
        np.testing.assert_allclose(q_to_m(to_q(res)), inputs[0], atol=tol)
    return verify

# --- Davenport angles, unwrap_euler (algebra2) --------------------------------
# The axes are a fixed argument (not one of the arrays the battery varies):
# a set that is no Euler sequence (the third axis oblique).
DAV_AXES = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.6, 0.8]])


def davenport_m(angles, intrinsic=False):
    a = np.asarray(angles, float)
    R = [aa_to_m(np.broadcast_to(DAV_AXES[k], (*a.shape[:-1], 3)), a[..., k]) for k in range(3)]
    return R[0] @ R[1] @ R[2] if intrinsic else R[2] @ R[1] @ R[0]


def _check_unwrap(inputs, res, tol):
    """Each output triple is the same rotation as its input; the first is unchanged."""
    a = np.asarray(inputs[0], float)
    r = np.asarray(res, float)
    np.testing.assert_allclose(euler_to_m(r, "xyz"), euler_to_m(a, "xyz"), atol=tol)
    if a.ndim > 1 and a.shape[0] > 0:
        np.testing.assert_allclose(r[0], a[0], atol=tol)


# ---------------------------------------------------------------------------
# The table.


@dataclass(frozen=True)
class Arg:
    """One array argument: its name (as error messages spell it), its core
    shape, and the kind of valid values to feed it."""

    name: str
    core: tuple[int, ...]
    kind: str  # quat | vec | axis | angle | matrix | rotvec | angles | t


@dataclass(frozen=True)
class Spec:
    name: str
    args: tuple[Arg, ...]
    out: tuple[tuple[int, ...], ...]  # core shapes of the outputs (one or two)
    takes_out: bool = True
    out_bool: bool = False
    has_check: bool = False
    #: positional arguments before the arrays (elementary_matrix's axis) and after them (seq)
    before: tuple[Any, ...] = ()
    after: tuple[Any, ...] = ()
    kwargs: dict[str, Any] = field(default_factory=dict)
    #: what the function must refuse: "zero_quat", "zero_axis", "not_rotation", "zero_vec"
    refuses: str | None = None
    #: numpy reference of the result (float64), or None
    ref: Callable[..., Any] | None = None
    #: verify(inputs, result, tol) for outputs defined by a convention
    verify: Callable[..., None] | None = None
    #: the result is a quaternion (compare up to sign)
    quat_out: bool = False
    #: has string parameter for an Euler sequence / gimbal handling
    seq: bool = False
    gimbal: bool = False
    #: result depends on the rotation only, so scaling input quaternions/axes
    #: by any positive factor leaves it unchanged
    scale_invariant: bool = False
    #: the module holding the function (photogrammetry: a subpackage)
    module: str = "eigrot"
    #: names of the last array arguments, which are keyword-only (convergence=)
    keyword_args: tuple[str, ...] = ()
    #: each element's result depends on that element only (not so for a scan along an
    #: axis such as quat_continuous: computing it on chunks gives another result)
    elementwise: bool = True

    @property
    def func(self):
        return getattr(_module(self.module), self.name)

    @property
    def two_outputs(self) -> bool:
        return len(self.out) == 2

    def call(self, *arrays, **kw):
        if self.keyword_args:  # photogrammetry: convergence= is keyword-only
            k = len(arrays) - len(self.keyword_args)
            kw = {**dict(zip(self.keyword_args, arrays[k:])), **kw}
            arrays = arrays[:k]
        return self.func(*self.before, *arrays, *self.after, **{**self.kwargs, **kw})

    def with_(self, **changes) -> Spec:
        return dataclasses.replace(self, **changes)


# ---------------------------------------------------------------------------
# derivatives (issue #16): numpy references (tests/reference_derivatives.py,
# which never calls eigrot, and straightforward closed forms)


def _rd():
    import reference_derivatives

    return reference_derivatives


def d_vee(S):
    S = np.asarray(S, float)
    return 0.5 * np.stack([S[..., 2, 1] - S[..., 1, 2], S[..., 0, 2] - S[..., 2, 0],
                           S[..., 1, 0] - S[..., 0, 1]], -1)


def d_so3(r, which):
    """Closed forms of Sola et al. (eqs. 143-146), with two series terms below 1e-4."""
    r = np.asarray(r, float)
    t = np.linalg.norm(r, axis=-1)[..., None, None]
    small = t < 1e-4
    ts = np.where(small, 1.0, t)
    K = skew(r)
    with np.errstate(all="ignore"):
        if which.endswith("inverse"):
            a = np.full_like(t, 0.5)
            b = np.where(small, 1 / 12 + t**2 / 720,
                         1 / ts**2 - (1 + np.cos(ts)) / (2 * ts * np.sin(ts)))
        else:
            a = np.where(small, 0.5 - t**2 / 24, (1 - np.cos(ts)) / ts**2)
            b = np.where(small, 1 / 6 - t**2 / 120, (ts - np.sin(ts)) / ts**3)
    sign = -1.0 if which in ("right", "left_inverse") else 1.0
    return np.eye(3) + sign * a * K + b * (K @ K)


def d_euler_rates(a, w):
    E = _rd().euler_rate_matrix(a, "xyz")
    return np.linalg.solve(E, np.asarray(w, float)[..., None])[..., 0]


def d_angular_velocity(q, qd):
    q = np.asarray(q, float)
    p = q_mul(q_conj(q), qd) / (q_norm(q) ** 2)[..., None]
    return 2 * p[..., 1:]


def d_quat_integrate(q, w):
    r = q_mul(q, rv_to_q(np.asarray(w, float) * 0.25))
    m = np.max(np.abs(r), axis=-1, keepdims=True)
    r = r / np.where(m > 0, m, 1.0)
    return r / q_norm(r)[..., None]


def _check_pair(ref):
    """verify() for two-output Jacobians: each output against ref(*inputs)."""
    def verify(inputs, res, tol):
        for o, e in zip(res, ref(*inputs)):
            np.testing.assert_allclose(o, e, rtol=tol, atol=tol)

    return verify


TR = Arg("r", (3,), "tangent")
EAD = Arg("angles", (3,), "angles_d")
W = Arg("omega", (3,), "vec")

Q = Arg("q", (4,), "quat")
P = Arg("p", (4,), "quat")
V = Arg("v", (3,), "vec")
AX = Arg("axis", (3,), "axis")
ANG = Arg("angle", (), "angle")
M = Arg("M", (3, 3), "matrix")
RV = Arg("rotvec", (3,), "rotvec")
EA = Arg("angles", (3,), "angles")
OPK = Arg("opk", (3,), "angles")


def _v(f):
    """verify() from a checker on (M, result): inputs[0] is the matrix."""
    return lambda inputs, res, tol: f(np.asarray(inputs[0], float), res, tol)


def _vq(f):
    """verify() for quaternion inputs: compare against the quaternion's matrix."""
    return lambda inputs, res, tol: f(q_to_m(inputs[0]), res, tol)


def _check_euler(seq, passive=False):
    def verify(inputs, res, tol):
        np.testing.assert_allclose(euler_to_m(res, seq, passive), inputs[0], atol=tol)

    return verify


def _check_euler_q(seq):
    def verify(inputs, res, tol):
        np.testing.assert_allclose(euler_to_m(res, seq), q_to_m(inputs[0]), atol=tol)

    return verify


def _check_opk(inputs, res, tol):
    np.testing.assert_allclose(opk_to_m(res), inputs[0], atol=tol)


def _check_opk_q(inputs, res, tol):
    np.testing.assert_allclose(opk_to_m(res), q_to_m(inputs[0]), atol=tol)


SPECS: list[Spec] = [
    # quaternion algebra
    Spec("quat_multiply", (P, Q), ((4,),), ref=q_mul),
    Spec("quat_conjugate", (Q,), ((4,),), ref=q_conj),
    Spec("quat_inverse", (Q,), ((4,),), refuses="zero_quat", ref=q_inv),
    Spec("quat_norm", (Q,), ((),), ref=q_norm),
    Spec("quat_normalize", (Q,), ((4,),), refuses="zero_quat", ref=q_normalize,
         scale_invariant=True),
    Spec("quat_dot", (P, Q), ((),), ref=q_dot),
    Spec("quat_rotate", (Q, V), ((3,),), refuses="zero_quat", ref=q_rotate,
         scale_invariant=True),
    Spec("quat_to_matrix", (Q,), ((3, 3),), refuses="zero_quat", ref=q_to_m,
         scale_invariant=True),
    Spec("matrix_to_quat", (M,), ((4,),), has_check=True, refuses="not_rotation",
         verify=_v(check_quat_of), quat_out=True),
    Spec("wxyz_to_xyzw", (Q,), ((4,),), ref=lambda q: np.roll(np.asarray(q, float), -1, -1)),
    Spec("xyzw_to_wxyz", (Q,), ((4,),), ref=lambda q: np.roll(np.asarray(q, float), 1, -1)),
    # axis-angle and rotation vectors
    Spec("axis_angle_to_matrix", (AX, ANG), ((3, 3),), refuses="zero_axis", ref=aa_to_m,
         scale_invariant=True),
    Spec("axis_angle_to_quat", (AX, ANG), ((4,),), refuses="zero_axis", ref=aa_to_q,
         quat_out=True, scale_invariant=True),
    Spec("matrix_to_axis_angle", (M,), ((3,), ()), takes_out=False, has_check=True,
         refuses="not_rotation", verify=_v(check_axis_angle_of)),
    Spec("quat_to_axis_angle", (Q,), ((3,), ()), takes_out=False, refuses="zero_quat",
         verify=_vq(check_axis_angle_of), scale_invariant=True),
    Spec("rotvec_to_matrix", (RV,), ((3, 3),), ref=rv_to_m),
    Spec("rotvec_to_quat", (RV,), ((4,),), ref=rv_to_q, quat_out=True),
    Spec("matrix_to_rotvec", (M,), ((3,),), has_check=True, refuses="not_rotation",
         verify=_v(check_rotvec_of)),
    Spec("quat_to_rotvec", (Q,), ((3,),), refuses="zero_quat", verify=_vq(check_rotvec_of),
         scale_invariant=True),
    # matrices
    Spec("elementary_matrix", (ANG,), ((3, 3),), before=("y",),
         ref=lambda t: elementary("y", t)),
    Spec("is_rotation_matrix", (M,), ((),), out_bool=True,
         ref=lambda m: rotation_deviation(m) <= eigrot.ROTATION_ATOL),
    Spec("orthonormalize", (M,), ((3, 3),), verify=lambda inp, res, tol: check_nearest(
        inp[0], res, tol)),
    # Euler angles and omega-phi-kappa (skipped until eigrot has them)
    Spec("euler_to_matrix", (EA,), ((3, 3),), after=("zyx",), seq=True,
         ref=lambda a: euler_to_m(a, "zyx")),
    Spec("euler_to_quat", (EA,), ((4,),), after=("XZX",), seq=True, quat_out=True,
         verify=lambda inp, res, tol: np.testing.assert_allclose(
             q_to_m(res), euler_to_m(inp[0], "XZX"), atol=tol)),
    # 1- and 2-axis sequences (scipy's "z", "XY"; issue 15/16)
    Spec("euler_to_matrix", (Arg("angles", (2,), "angles"),), ((3, 3),), after=("XY",),
         seq=True, ref=lambda a: euler_to_m(a, "XY")),
    # (1 axis takes a 0-d scalar as one rotation, which this table's shape rows refuse:
    # tested in tests/test_davenport.py and tests/test_derivatives.py instead)
    Spec("euler_to_quat", (Arg("angles", (2,), "angles"),), ((4,),), after=("zy",), seq=True,
         quat_out=True, verify=lambda inp, res, tol: np.testing.assert_allclose(
             q_to_m(res), euler_to_m(inp[0], "zy"), atol=tol)),
    Spec("matrix_to_euler", (M,), ((3,),), after=("xyz",), seq=True, gimbal=True,
         has_check=True, refuses="not_rotation", verify=_check_euler("xyz"),
         kwargs={"gimbal": "ignore"}),
    Spec("quat_to_euler", (Q,), ((3,),), after=("ZYZ",), seq=True, gimbal=True,
         refuses="zero_quat", verify=_check_euler_q("ZYZ"), kwargs={"gimbal": "ignore"},
         scale_invariant=True),
    Spec("opk_to_matrix", (OPK,), ((3, 3),), ref=opk_to_m),
    Spec("opk_to_quat", (OPK,), ((4,),), quat_out=True,
         verify=lambda inp, res, tol: np.testing.assert_allclose(
             q_to_m(res), opk_to_m(inp[0]), atol=tol)),
    Spec("matrix_to_opk", (M,), ((3,),), gimbal=True, has_check=True, refuses="not_rotation",
         verify=_check_opk, kwargs={"gimbal": "ignore"}),
    Spec("quat_to_opk", (Q,), ((3,),), gimbal=True, refuses="zero_quat", verify=_check_opk_q,
         kwargs={"gimbal": "ignore"}, scale_invariant=True),
    Spec("is_gimbal_lock", (M,), ((),), after=("xyz",), seq=True, takes_out=False,
         out_bool=True),
    # --- statistics (algebra2); see the comment above _canonical
    Spec("quat_mean", (Q,), ((4,),), kwargs={"axis": ()}, refuses="zero_quat", ref=_canonical,
         quat_out=True, scale_invariant=True),
    Spec("align_vectors", (Arg("a", (5, 3), "vecs"), Arg("b", (5, 3), "vecs")), ((4,), ()),
         takes_out=False, verify=_check_align),
    # algebra (issue 15, algebra1)
    Spec("quat_slerp", (P, Q, Arg("t", (), "t")), ((4,),), refuses="zero_quat", ref=q_slerp,
         scale_invariant=True),
    Spec("quat_power", (Q, Arg("t", (), "t")), ((4,),), refuses="zero_quat", ref=q_pow),
    Spec("quat_exp", (Q,), ((4,),), ref=q_exp),
    Spec("quat_log", (Q,), ((4,),), refuses="zero_quat", ref=q_log),
    Spec("quat_angle", (P, Q), ((),), refuses="zero_quat", ref=q_angle, scale_invariant=True),
    Spec("matrix_angle", (Arg("A", (3, 3), "matrix"), Arg("B", (3, 3), "matrix")), ((),),
         has_check=True, refuses="not_rotation",
         # verify, not ref: for inputs that are rotations only up to rounding (float16) the
         # kernel's nearest-rotation quaternions and this trace formula differ at that level
         verify=lambda inp, res, tol: np.testing.assert_allclose(res, m_angle(*inp[:2]),
                                                                 atol=tol)),
    Spec("quat_between", (Arg("u", (3,), "axis"), Arg("v", (3,), "axis")), ((4,),),
         refuses="zero_vec", verify=check_between, scale_invariant=True),
    Spec("quat_canonical", (Q,), ((4,),), ref=q_canonical),
    Spec("quat_continuous", (Q,), ((4,),), ref=q_continuous, elementwise=False),
    Spec("quat_to_mrp", (Q,), ((3,),), refuses="zero_quat", ref=q_to_mrp, scale_invariant=True),
    Spec("mrp_to_quat", (Arg("mrp", (3,), "vec"),), ((4,),), ref=mrp_to_q, quat_out=True),
    Spec("mrp_to_matrix", (Arg("mrp", (3,), "vec"),), ((3, 3),), ref=lambda p: q_to_m(mrp_to_q(p))),
    Spec("matrix_to_mrp", (M,), ((3,),), has_check=True, refuses="not_rotation",
         verify=_check_vec3_of(mrp_to_q)),
    Spec("quat_to_gibbs", (Q,), ((3,),), refuses="zero_quat", ref=q_to_gibbs,
         scale_invariant=True),
    Spec("gibbs_to_quat", (Arg("gibbs", (3,), "vec"),), ((4,),), ref=gibbs_to_q, quat_out=True),
    Spec("gibbs_to_matrix", (Arg("gibbs", (3,), "vec"),), ((3, 3),),
         ref=lambda g: q_to_m(gibbs_to_q(g))),
    Spec("matrix_to_gibbs", (M,), ((3,),), has_check=True, refuses="not_rotation",
         verify=_check_vec3_of(gibbs_to_q)),
    # --- Davenport angles, unwrap_euler (algebra2); see DAV_AXES
    Spec("davenport_to_matrix", (EA,), ((3, 3),), before=(DAV_AXES,), ref=davenport_m),
    Spec("davenport_to_quat", (EA,), ((4,),), before=(DAV_AXES,), quat_out=True,
         verify=lambda inp, res, tol: np.testing.assert_allclose(
             q_to_m(res), davenport_m(inp[0]), atol=tol)),
    Spec("matrix_to_davenport", (M,), ((3,),), after=(DAV_AXES,), has_check=True,
         refuses="not_rotation", kwargs={"gimbal": "ignore"},
         verify=lambda inp, res, tol: np.testing.assert_allclose(
             davenport_m(res), inp[0], atol=tol)),
    Spec("quat_to_davenport", (Q,), ((3,),), after=(DAV_AXES,), refuses="zero_quat",
         kwargs={"gimbal": "ignore"}, scale_invariant=True,
         verify=lambda inp, res, tol: np.testing.assert_allclose(
             davenport_m(res), q_to_m(inp[0]), atol=tol)),
    Spec("unwrap_euler", (EA,), ((3,),), after=("xyz",), seq=True, takes_out=False,
         verify=_check_unwrap),
    # --- derivatives (issue #16)
    Spec("so3_hat", (V,), ((3, 3),), ref=skew),
    Spec("so3_vee", (Arg("S", (3, 3), "matrix"),), ((3,),), ref=d_vee),
    Spec("so3_right_jacobian", (TR,), ((3, 3),), ref=lambda r: d_so3(r, "right")),
    Spec("so3_left_jacobian", (TR,), ((3, 3),), ref=lambda r: d_so3(r, "left")),
    Spec("so3_right_jacobian_inverse", (TR,), ((3, 3),),
         ref=lambda r: d_so3(r, "right_inverse")),
    Spec("so3_left_jacobian_inverse", (TR,), ((3, 3),),
         ref=lambda r: d_so3(r, "left_inverse")),
    Spec("euler_jacobian", (EAD,), ((3, 3, 3),), after=("zyx",), seq=True,
         ref=lambda a: _rd().euler_jacobian(a, "zyx")),
    Spec("euler_jacobian", (Arg("angles", (2,), "angles_d"),), ((3, 3, 2),), after=("zx",),
         seq=True, ref=lambda a: _rd().euler_jacobian(a, "zx")),
    Spec("opk_jacobian", (Arg("opk", (3,), "angles_d"),), ((3, 3, 3),),
         ref=lambda a: _rd().opk_jacobian_wolf(a)),
    Spec("quat_to_matrix_jacobian", (Q,), ((3, 3, 4),), refuses="zero_quat",
         ref=lambda q: _rd().quat_to_matrix_jacobian(q)),
    Spec("quat_rotate_jacobian", (Q, V), ((3, 4), (3, 3)), takes_out=False,
         refuses="zero_quat", verify=_check_pair(lambda q, v: _rd().quat_rotate_jacobian(q, v))),
    Spec("quat_multiply_jacobian", (P, Q), ((4, 4), (4, 4)), takes_out=False,
         verify=_check_pair(lambda p, q: _rd().quat_multiply_jacobian(p, q))),
    Spec("euler_rate_matrix", (EAD,), ((3, 3),), after=("ZXZ",), seq=True,
         ref=lambda a: _rd().euler_rate_matrix(a, "ZXZ")),
    Spec("euler_rates", (EAD, W), ((3,),), after=("xyz",), seq=True,
         kwargs={"gimbal": "ignore"}, ref=d_euler_rates),
    Spec("quat_rate", (Q, W), ((4,),), ref=lambda q, w: _rd().quat_rate(q, w)),
    Spec("angular_velocity", (Q, Arg("q_dot", (4,), "quat")), ((3,),), refuses="zero_quat",
         ref=d_angular_velocity),
    Spec("quat_integrate", (Q, W), ((4,),), after=(0.25,), refuses="zero_quat",
         ref=d_quat_integrate, scale_invariant=True),
]

# photogrammetry (eigrot.photogrammetry): the array functions. grid_convergence is
# Python-only (pyproj does the projection) and tested in tests/test_photogrammetry.py.
_PG = "eigrot.photogrammetry"
YPR = Arg("ypr", (3,), "angles")
CONV = Arg("convergence", (), "angle")
R_CAM = Arg("R", (3, 3), "matrix")
_F_CV = np.diag([1.0, -1.0, -1.0])
_S_NED = np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, -1]])


def _rz(t):
    return euler_to_m(np.stack([np.asarray(t, float), 0 * t, 0 * t], -1), "ZYX")


def _check_ypr_to_opk(inputs, res, tol):
    ypr, g = inputs
    c_eb = _rz(g) @ _S_NED @ euler_to_m(ypr, "ZYX") @ _S_NED
    np.testing.assert_allclose(euler_to_m(res, "XYZ"), c_eb, atol=tol)


def _check_opk_to_ypr(inputs, res, tol):
    opk, g = inputs
    c_nb = _S_NED @ _rz(-np.asarray(g, float)) @ euler_to_m(opk, "XYZ") @ _S_NED
    np.testing.assert_allclose(euler_to_m(res, "ZYX"), c_nb, atol=tol)


_DJI_ROLL = 0.25


def _check_dji(inputs, res, tol):
    a = np.stack(np.broadcast_arrays(*[np.asarray(x, float) for x in inputs],
                                     np.asarray(_DJI_ROLL)), -1)
    want = euler_to_m(a, "ZYX") @ euler_to_m(np.array([0.0, np.pi / 2, 0]), "ZYX")
    np.testing.assert_allclose(euler_to_m(res, "ZYX"), want, atol=tol)


def _check_camera_opk(inputs, res, tol):
    np.testing.assert_allclose(_F_CV @ opk_to_m(res), inputs[0], atol=tol)


SPECS += [
    Spec("ypr_to_opk", (YPR, CONV), ((3,),), module=_PG, kwargs={"gimbal": "ignore"},
         keyword_args=("convergence",),
         verify=_check_ypr_to_opk),
    Spec("opk_to_ypr", (OPK, CONV), ((3,),), module=_PG, kwargs={"gimbal": "ignore"},
         keyword_args=("convergence",),
         verify=_check_opk_to_ypr),
    # (the battery's two-argument tests: roll is a fixed Python float after yaw, pitch)
    Spec("dji_gimbal_to_ypr", (Arg("yaw", (), "angle"), Arg("pitch", (), "angle")), ((3,),),
         module=_PG, after=(_DJI_ROLL,), kwargs={"gimbal": "ignore"}, verify=_check_dji),
    Spec("opk_to_camera_matrix", (OPK,), ((3, 3),), module=_PG,
         ref=lambda o: _F_CV @ opk_to_m(o)),
    Spec("camera_matrix_to_opk", (R_CAM,), ((3,),), module=_PG, gimbal=True, has_check=True,
         refuses="not_rotation", verify=_check_camera_opk, kwargs={"gimbal": "ignore"}),
    Spec("flip_camera_axes", (R_CAM,), ((3, 3),), module=_PG,
         ref=lambda R: _F_CV @ np.asarray(R, float)),
    # (check=False: the battery feeds float16 matrices, beyond the 1e-4 rotation test)
    Spec("camera_center", (R_CAM, Arg("t", (3,), "vec")), ((3,),), module=_PG,
         kwargs={"check": False},
         ref=lambda R, t: -np.einsum("...ji,...j->...i", np.asarray(R, float), t)),
    Spec("camera_translation", (R_CAM, Arg("C", (3,), "vec")), ((3,),), module=_PG,
         kwargs={"check": False},
         ref=lambda R, C: -np.einsum("...ij,...j->...i", np.asarray(R, float), C)),
]
# end photogrammetry

ALL_NAMES = [s.name for s in SPECS]


def _module(name: str):
    import importlib

    return importlib.import_module(name)


def _has(s: Spec) -> bool:
    return hasattr(_module(s.module), s.name)


def available() -> list[Spec]:
    return [s for s in SPECS if _has(s)]


def param(specs=None, pred=lambda s: True):
    """pytest.param list over the table, Euler rows skipped when absent."""
    import pytest

    out = []
    for s in SPECS if specs is None else specs:
        if not pred(s):
            continue
        marks = [] if _has(s) else [
            pytest.mark.skip(reason=f"eigrot.{s.name} not in this build yet")]
        out.append(pytest.param(s, id=s.name, marks=marks))
    return out


# ---------------------------------------------------------------------------
# Valid values of each kind.


def values(kind: str, shape: tuple[int, ...], rng, n_angles: int = 3) -> np.ndarray:
    """Valid float64 inputs of a kind with batch shape `shape` (Euler angles:
    n_angles per rotation, 1 or 2 for scipy's short sequences)."""
    if kind == "quat":
        q = rng.normal(size=(*shape, 4))
        return q * rng.uniform(0.5, 2.0, size=(*shape, 1))  # not unit: kernels must cope
    if kind in ("vec", "rotvec"):
        return rng.uniform(-3, 3, size=(*shape, 3))
    if kind == "vecs":  # align_vectors' sets of 5 vectors (statistics, algebra2)
        return rng.uniform(-3, 3, size=(*shape, 5, 3))
    if kind == "axis":
        return rng.normal(size=(*shape, 3)) + 0.1
    if kind == "angle":
        return rng.uniform(-4, 4, size=shape)
    if kind == "t":  # algebra (issue 15, algebra1): interpolation parameters and exponents
        return rng.uniform(-1.5, 2.5, size=shape)
    if kind == "matrix":
        return random_rotations(rng, shape)
    if kind == "angles":
        return rng.uniform(-1.4, 1.4, size=(*shape, n_angles))
    # derivatives (issue #16): inputs like rotation vectors / Euler angles whose
    # outputs are Jacobians or rates, not rotations (own kinds, so that the
    # rotation checks of the "rotvec" / "angles" kinds do not apply)
    if kind == "tangent":
        return rng.uniform(-3, 3, size=(*shape, 3))
    if kind == "angles_d":
        return rng.uniform(-1.4, 1.4, size=(*shape, n_angles))
    raise ValueError(kind)


def inputs(spec: Spec, shape: tuple[int, ...], rng) -> list[np.ndarray]:
    return [values(a.kind, shape, rng, a.core[-1] if a.kind in ("angles", "angles_d") else 3)
            for a in spec.args]


def outputs(res, spec: Spec) -> tuple:
    return tuple(res) if spec.two_outputs else (res,)


def expected_shapes(spec: Spec, batch: tuple[int, ...]) -> list[tuple[int, ...]]:
    return [(*batch, *c) for c in spec.out]


def core_str(core: tuple[int, ...]) -> str:
    return "(..." + "".join(f", {d}" for d in core) + ")"


# ---------------------------------------------------------------------------
# Calling with the inputs-unchanged check, and comparing with the reference.


def _snapshot(x):
    if isinstance(x, np.ndarray):
        return (x, x.copy(), x.flags.writeable)
    return None


def call_checked(spec: Spec, *arrays, **kw):
    """spec.call(...), then assert no array argument was modified (values,
    and writeability), whether the call returned or raised."""
    snaps = [_snapshot(a) for a in arrays]
    try:
        return spec.call(*arrays, **kw)
    finally:
        for s in snaps:
            if s is not None:
                a, copy, w = s
                assert a.flags.writeable == w, f"{spec.name} changed an input's flags"
                np.testing.assert_array_equal(a, copy, err_msg=f"{spec.name} modified an input")


def assert_matches(spec: Spec, inputs64, res, tol):
    """res (a result of spec) equals the numpy reference to `tol`."""
    if spec.ref is not None:
        exp = spec.ref(*inputs64)
        if spec.out_bool:
            np.testing.assert_array_equal(res, exp)
        elif spec.quat_out:
            same_quat(res, exp, tol)
        else:
            np.testing.assert_allclose(res, exp, rtol=tol, atol=tol)
    elif spec.verify is not None:
        spec.verify(inputs64, res, tol)


def result_dtype(spec: Spec, f32: bool):
    if spec.out_bool:
        return np.dtype(bool)
    return np.dtype(np.float32 if f32 else np.float64)
