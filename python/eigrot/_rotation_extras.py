"""The less frequent ``Rotation`` methods (private): mean, align_vectors,
Davenport angles, reduce and the rotation groups.

Loaded on first use, to keep ``import eigrot`` small. Every function works on
whole arrays (numpy and eigrot's kernels); none loops over rotations.
"""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING

import numpy as np

from . import _core
from ._errors import GimbalLockWarning
from ._rotation import Rotation, _float_array, _new
from ._statistics import align_vectors as _align_vectors_kernel
from ._statistics import quat_mean as _quat_mean

if TYPE_CHECKING:
    from ._rotation import _AlignResult, _ReduceResult

__all__ = ["align_vectors", "as_davenport", "create_group", "mean", "reduce"]


# ------------------------------------------------------------------ mean
def mean(q: np.ndarray, weights: object, axis: object, fn: str) -> np.ndarray:
    """Markley's chordal L2 mean: the eigenvector of the largest eigenvalue of
    ``sum_i w_i q_i q_i^T`` (over ``axis``, all batch axes by default)."""
    nd = q.ndim - 1
    if q.ndim == 1:
        q = q[None]
        nd = 1
        single = True
    else:
        single = False
    if q.shape[0] == 0:
        raise ValueError(f"{fn}: the mean of an empty rotation set is undefined")
    all_axes = tuple(range(nd))
    if axis is None:
        ax = all_axes
    elif isinstance(axis, (int, np.integer)):
        ax = (int(axis),)
    elif isinstance(axis, tuple):
        ax = axis
    else:
        raise ValueError(f"{fn}: `axis` must be None, int, or tuple of ints, got {axis!r}")
    if ax != () and (min(ax) < -nd or max(ax) > nd - 1):
        raise ValueError(f"{fn}: axis {ax} is out of bounds for rotations of shape {q.shape[:-1]}")
    ax = tuple(sorted({a % nd for a in ax}))
    w = None
    if weights is not None:
        w = _float_array(weights, fn, "weights").astype(q.dtype, copy=False)
        if single and w.ndim != 1:  # scipy: one rotation is a (1,) set here
            raise ValueError(f"{fn}: expected `weights` to be 1 dimensional, got {w.shape}")
        if np.any(w < 0):
            raise ValueError(f"{fn}: `weights` must be non-negative")
        try:
            np.broadcast_shapes(q.shape[:-1], w.shape)
        except ValueError:
            raise ValueError(f"{fn}: expected `weights` to be broadcastable to the rotation "
                             f"shape, got shape {w.shape} for {q.shape[:-1]} rotations") from None
    # Markley's eigenvector method in eigrot's kernel (axis counts batch axes)
    m = np.ascontiguousarray(_quat_mean(q, w, axis=ax))
    if single and m.ndim == 2 and m.shape[0] == 1:
        m = m.reshape(4)
    return m


# ------------------------------------------------------------------ align_vectors
def align_vectors(a: object, b: object, weights: object, return_sensitivity: bool
                  ) -> _AlignResult:
    """scipy's Kabsch / Markley solution of Wahba's problem, on whole arrays."""
    fn = "Rotation.align_vectors"
    a0 = _float_array(a, fn, "a")
    b0 = _float_array(b, fn, "b")
    dt = np.result_type(a0, b0)
    A = np.atleast_2d(a0).astype(dt, copy=False)
    B = np.atleast_2d(b0).astype(dt, copy=False)
    if A.shape[-1] != 3:
        raise ValueError(f"{fn}: expected input `a` to have shape (3,) or (N, 3), got {a0.shape}")
    if B.shape[-1] != 3:
        raise ValueError(f"{fn}: expected input `b` to have shape (3,) or (N, 3), got {b0.shape}")
    if A.shape != B.shape:
        raise ValueError(f"{fn}: expected inputs `a` and `b` to have the same shapes, got "
                         f"{a0.shape} and {b0.shape}")
    if A.ndim > 2:
        raise ValueError(f"{fn}: expected inputs `a` and `b` to have shape (3,) or (N, 3), "
                         f"got {a0.shape} and {b0.shape}")
    N = A.shape[0]
    if weights is None:
        w = np.ones(N, dtype=dt)
    else:
        w = _float_array(weights, fn, "weights").astype(dt, copy=False)
        if w.ndim != 1:
            raise ValueError(f"{fn}: expected `weights` to be 1 dimensional, got shape {w.shape}")
        if N > 1 and w.shape[0] != N:
            raise ValueError(f"{fn}: expected `weights` to have one value per vector, got "
                             f"{w.shape[0]} values and {N} vectors")
        if np.any(w < 0):
            raise ValueError(f"{fn}: `weights` may not contain negative values")
    inf = np.array([True]) if N == 1 else np.isinf(w)
    n_inf = int(np.sum(inf))
    if n_inf > 1:
        raise ValueError(f"{fn}: only one infinite weight is allowed")
    if n_inf == 1 and return_sensitivity:
        raise ValueError(f"{fn}: cannot return the sensitivity matrix with an infinite "
                         "weight or one vector pair")
    if n_inf == 1:
        i = int(np.argmax(inf))
        if not (np.any(A[i] != 0) and np.any(B[i] != 0)):
            raise ValueError(f"{fn}: cannot align zero length primary vectors")
    else:
        # scipy's warning for a degenerate (e.g. all parallel) set of vectors
        sv = np.linalg.svd((w[:, None] * A).T @ B, compute_uv=False)
        if sv[1] + sv[2] < 1e-16 * sv[0]:
            warnings.warn("Optimal rotation is not uniquely or poorly defined for the given "
                          "sets of vectors.", UserWarning, stacklevel=3)
    res = _align_vectors_kernel(A, B, None if weights is None else w,
                                return_sensitivity=bool(return_sensitivity))
    r = _new(np.ascontiguousarray(res[0]))
    if len(res) == 3:  # return_sensitivity
        return (r, res[1], res[2])
    return (r, res[1])


# ------------------------------------------------------------------ Davenport
def as_davenport(rot: Rotation, axes: object, order: str, degrees: bool,
                 suppress_warnings: bool) -> np.ndarray:
    """scipy's Davenport angles (Shuster and Markley's lambda construction)."""
    fn = "Rotation.as_davenport"
    if order in ("e", "extrinsic"):
        extrinsic = True
    elif order in ("i", "intrinsic"):
        extrinsic = False
    else:
        raise ValueError(f"{fn}: argument 'order' must be 'e'/'extrinsic' or "
                         f"'i'/'intrinsic', got {order!r}")
    ax = _float_array(axes, fn, "axes").astype(rot.dtype, copy=False)
    if ax.ndim < 2 or ax.shape[-2] != 3:
        raise ValueError(f"{fn}: expected 3 axes, got {ax.shape}")
    if ax.shape[-1] != 3:
        raise ValueError(f"{fn}: axes must be vectors of length 3, got shape {ax.shape}")
    try:
        np.broadcast_shapes(ax.shape[:-2], rot.shape)
    except ValueError:
        raise ValueError(f"{fn}: expected `axes` to match the number of rotations, got "
                         f"{ax.shape} axes and {rot.shape} rotations") from None
    ax = ax / np.linalg.norm(ax, axis=-1, keepdims=True)
    d01 = np.sum(ax[..., 0, :] * ax[..., 1, :], axis=-1)
    d12 = np.sum(ax[..., 1, :] * ax[..., 2, :], axis=-1)
    if np.any((d01 >= 1e-7) | (d12 >= 1e-7)):
        raise ValueError(f"{fn}: consecutive axes must be orthogonal")
    n1, n2, n3 = ax[..., 0, :], ax[..., 1, :], ax[..., 2, :]
    if not extrinsic:
        n1, n3 = n3, n1
    q = rot.as_quat()  # xyzw, scipy's formulas below
    n_cross = np.cross(n1, n2)
    lamb = np.arctan2(np.sum(n3 * n_cross, axis=-1), np.sum(n3 * n1, axis=-1))
    mask = lamb < 0
    n2 = np.where(mask[..., None], -n2, n2)
    lamb = np.where(mask, -lamb, lamb)
    n_cross = np.where(mask[..., None], -n_cross, n_cross)
    ql = np.concatenate([np.sin(lamb / 2)[..., None] * n2, np.cos(lamb / 2)[..., None]], axis=-1)
    qt = _xyzw_mul(ql, q)
    a = qt[..., 3]
    b = np.sum(qt[..., :3] * n1, axis=-1)
    c = np.sum(qt[..., :3] * n2, axis=-1)
    d = np.sum(qt[..., :3] * n_cross, axis=-1)
    angles = _get_angles(extrinsic, lamb, a, b, c, d, suppress_warnings)
    angles[..., 1] = np.where(mask, -angles[..., 1], angles[..., 1])
    if degrees:
        angles = np.rad2deg(angles)
    return angles


def _xyzw_mul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product in scalar-last layout, through the kernel."""
    return _core.wxyz_to_xyzw(_core.quat_multiply(_core.xyzw_to_wxyz(p), _core.xyzw_to_wxyz(q),
                                                  None))


def _get_angles(extrinsic: bool, lamb: np.ndarray, a: np.ndarray, b: np.ndarray,
                c: np.ndarray, d: np.ndarray, suppress_warnings: bool) -> np.ndarray:
    eps = 1e-7
    half_sum = np.arctan2(b, a)
    half_diff = np.arctan2(d, c)
    angles = np.zeros(a.shape + (3,), dtype=a.dtype)
    angles[..., 1] = 2 * np.arctan2(np.hypot(c, d), np.hypot(a, b))
    first, third = (0, 2) if extrinsic else (2, 0)
    case1 = np.abs(angles[..., 1]) <= eps
    case2 = np.abs(angles[..., 1] - np.pi) <= eps
    case0 = ~(case1 | case2)
    if not suppress_warnings and np.any(~case0):
        warnings.warn("Rotation.as_davenport: gimbal lock detected; the third angle is set "
                      "to zero since it is not possible to determine all angles uniquely.",
                      GimbalLockWarning, stacklevel=4)
    angles[..., 0] = np.where(case1, 2 * half_sum, 2 * half_diff * (-1 if extrinsic else 1))
    angles[..., first] = np.where(case0, half_sum - half_diff, angles[..., first])
    a3 = np.where(case0, half_sum + half_diff, angles[..., third])
    angles[..., 1] = angles[..., 1] - lamb
    angles[..., third] = a3
    return (angles + np.pi) % (2 * np.pi) - np.pi


# ------------------------------------------------------------------ reduce
def reduce(rot: Rotation, left: Rotation | None, right: Rotation | None,
           return_indices: bool) -> Rotation | _ReduceResult:
    """scipy's reduction: for each p the l, r maximising |w(l p r)| (the
    smallest magnitude), all pairs at once."""
    if left is None and right is None:
        out = _new(rot._q.copy())
        return (out, None, None) if return_indices else out
    single = rot.single
    p = np.atleast_2d(rot._q)  # wxyz
    L = np.atleast_2d(left._q) if left is not None else np.array([[1.0, 0, 0, 0]])
    R = np.atleast_2d(right._q) if right is not None else np.array([[1.0, 0, 0, 0]])
    # w of l p r for all (l, p, r) = l (p r): |L . (p r)^| via the product matrix
    pr = _core.quat_multiply(p[:, None, :], R[None, :, :], None)  # (P, R, 4)
    lpr_w = np.abs(_core.quat_multiply(L[:, None, None, :], pr[None], None)[..., 0])  # (L, P, R)
    lpr_w = np.moveaxis(lpr_w, 1, 0).reshape(p.shape[0], -1)  # (P, L*R)
    best = np.argmax(lpr_w, axis=1)
    li, ri = best // R.shape[0], best % R.shape[0]
    q = _core.quat_multiply(L[li], _core.quat_multiply(p, R[ri], None), None)
    if single:
        q = q[0]
    out = _new(np.ascontiguousarray(q))
    if return_indices:
        return (out, li if left is not None else None, ri if right is not None else None)
    return out


# ------------------------------------------------------------------ groups
_GOLDEN = (1 + math.sqrt(5)) / 2


def _tetrahedral() -> np.ndarray:
    c = 0.5
    g2 = np.array([[c, -c, -c, +c], [c, -c, +c, +c], [c, +c, -c, +c], [c, +c, +c, +c],
                   [c, -c, -c, -c], [c, -c, +c, -c], [c, +c, -c, -c], [c, +c, +c, -c]])
    return np.concatenate((np.eye(4), g2))


def create_group(group: object, axis: object = "Z") -> Rotation:
    """scipy's rotation groups (same elements in the same order)."""
    if not isinstance(group, str):
        raise ValueError("Rotation.create_group: `group` argument must be a string")
    permitted = ["x", "y", "z", "X", "Y", "Z"]
    if axis not in permitted:
        raise ValueError("Rotation.create_group: `axis` must be one of " + ", ".join(permitted))
    if group in ("I", "O", "T"):
        symbol, order = group, 1
    elif group[:1] in ("C", "D") and group[1:].isdigit():
        symbol, order = group[:1], int(group[1:])
    else:
        raise ValueError("Rotation.create_group: `group` must be one of 'I', 'O', 'T', 'Dn', 'Cn'")
    if order < 1:
        raise ValueError("Rotation.create_group: group order must be positive")
    k = "xyz".index(str(axis).lower())
    if symbol == "T":
        return Rotation.from_quat(_tetrahedral())
    if symbol == "O":
        c = math.sqrt(2) / 2
        g2 = np.array([[+c, 0, 0, +c], [0, +c, 0, +c], [0, 0, +c, +c], [0, 0, -c, +c],
                       [0, -c, 0, +c], [-c, 0, 0, +c], [0, +c, +c, 0], [0, -c, +c, 0],
                       [+c, 0, +c, 0], [-c, 0, +c, 0], [+c, +c, 0, 0], [-c, +c, 0, 0]])
        return Rotation.from_quat(np.concatenate((_tetrahedral(), g2)))
    if symbol == "I":
        a, b, c = 0.5, 0.5 / _GOLDEN, _GOLDEN / 2
        g2 = np.array([
            [+a, +b, +c, 0], [+a, +b, -c, 0], [+a, +c, 0, +b], [+a, +c, 0, -b],
            [+a, -b, +c, 0], [+a, -b, -c, 0], [+a, -c, 0, +b], [+a, -c, 0, -b],
            [+a, 0, +b, +c], [+a, 0, +b, -c], [+a, 0, -b, +c], [+a, 0, -b, -c],
            [+b, +a, 0, +c], [+b, +a, 0, -c], [+b, +c, +a, 0], [+b, +c, -a, 0],
            [+b, -a, 0, +c], [+b, -a, 0, -c], [+b, -c, +a, 0], [+b, -c, -a, 0],
            [+b, 0, +c, +a], [+b, 0, +c, -a], [+b, 0, -c, +a], [+b, 0, -c, -a],
            [+c, +a, +b, 0], [+c, +a, -b, 0], [+c, +b, 0, +a], [+c, +b, 0, -a],
            [+c, -a, +b, 0], [+c, -a, -b, 0], [+c, -b, 0, +a], [+c, -b, 0, -a],
            [+c, 0, +a, +b], [+c, 0, +a, -b], [+c, 0, -a, +b], [+c, 0, -a, -b],
            [0, +a, +c, +b], [0, +a, +c, -b], [0, +a, -c, +b], [0, +a, -c, -b],
            [0, +b, +a, +c], [0, +b, +a, -c], [0, +b, -a, +c], [0, +b, -a, -c],
            [0, +c, +b, +a], [0, +c, +b, -a], [0, +c, -b, +a], [0, +c, -b, -a]])
        return Rotation.from_quat(np.concatenate((_tetrahedral(), g2)))
    thetas = np.linspace(0, 2 * np.pi, order, endpoint=False)
    rv = np.vstack([thetas, np.zeros(order), np.zeros(order)]).T
    cyc = np.roll(rv, k, axis=1)
    if symbol == "C":
        return Rotation.from_rotvec(cyc)
    g1 = Rotation.from_rotvec(cyc).as_rotvec()
    th = np.linspace(0, np.pi, order, endpoint=False)
    rv2 = np.pi * np.vstack([np.zeros(order), np.cos(th), np.sin(th)]).T
    return Rotation.from_rotvec(np.concatenate((g1, np.roll(rv2, k, axis=1))))

