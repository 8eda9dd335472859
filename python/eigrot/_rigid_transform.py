"""``eigrot.RigidTransform``: scipy's ``RigidTransform`` (1.16-1.17) on eigrot's kernels.

A rigid transform ``x -> R x + t`` is stored as eigrot's unit quaternion
``[w, x, y, z]`` of ``R`` and the translation ``t`` (arrays ``(*shape, 4)`` and
``(*shape, 3)``); composition, inversion and ``apply`` are quaternion kernels
(``quat_multiply``, ``quat_rotate``), never a Python loop per transform.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from . import _core
from ._rotation import Rotation, _as_float, _float_array, _new, _shape_arg, _shape_error

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable, Iterator

    from numpy.typing import ArrayLike, DTypeLike

__all__ = ["RigidTransform"]

_object_new = object.__new__


def _tf(q: np.ndarray, t: np.ndarray) -> RigidTransform:
    tf = _object_new(RigidTransform)
    tf._q = q
    tf._t = t
    return tf


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _exp_translation(rv: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``V(w) v`` with ``V = I + (1 - cos a)/a^2 [w]x + (a - sin a)/a^3 [w]x^2``
    (SE(3) left Jacobian of SO(3)); Taylor series below a = 1e-3, as scipy."""
    a = np.sqrt(np.sum(rv * rv, axis=-1, keepdims=True))
    small = a < 1e-3
    sa = np.where(small, 1.0, a)
    k1 = np.where(small, 0.5 - a**2 / 24 + a**4 / 720, (1.0 - np.cos(a)) / sa**2)
    k2 = np.where(small, 1 / 6 - a**2 / 120 + a**4 / 5040, (a - np.sin(a)) / sa**3)
    wv = _cross(rv, v)
    res: np.ndarray = v + k1 * wv + k2 * _cross(rv, wv)
    return res


def _log_translation(rv: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``V(w)^-1 t = t - [w]x t / 2 + k [w]x^2 t``, ``k = (1 - (a/2) cot(a/2)) / a^2``."""
    a = np.sqrt(np.sum(rv * rv, axis=-1, keepdims=True))
    small = a < 1e-3
    sa = np.where(small, 1.0, a)
    k = np.where(small, 1 / 12 + a**2 / 720 + a**4 / 30240,
                 (1 - 0.5 * sa / np.tan(0.5 * sa)) / sa**2)
    wt = _cross(rv, t)
    res: np.ndarray = t - 0.5 * wt + k * _cross(rv, wt)
    return res


class RigidTransform:
    """Rigid transforms (rotation and translation) in 3 dimensions, scipy's API.

    ``apply(x) = R x + t``; ``a * b`` applies ``b`` first. Construct with the
    ``from_*`` methods or ``RigidTransform(matrix)`` (4x4 homogeneous matrices).

    Parameters
    ----------
    matrix : array_like, shape (..., 4, 4)
        Homogeneous matrices; the last row must be exactly ``[0, 0, 0, 1]``.
    normalize : bool, default True
        Replace a non-orthogonal rotation block by the nearest rotation
        (scipy's meaning); ``False`` takes the block as a rotation.
    copy : bool, default True
        Accepted for scipy's signature (the data are always converted).

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot import RigidTransform, Rotation
    >>> tf = RigidTransform.from_components([1, 2, 3], Rotation.from_euler("z", 90, degrees=True))
    >>> tf.apply([1, 0, 0]).round(12) + 0.0
    array([1., 3., 3.])
    >>> (tf * tf.inv()).as_matrix().round(12) + 0.0
    array([[1., 0., 0., 0.],
           [0., 1., 0., 0.],
           [0., 0., 1., 0.],
           [0., 0., 0., 1.]])
    """

    __slots__ = ("_q", "_t", "__weakref__")

    def __init__(self, matrix: ArrayLike, normalize: bool = True, copy: bool = True) -> None:
        q, t = _from_matrix(matrix, normalize, "RigidTransform")
        self._q = q
        self._t = t

    def __repr__(self) -> str:
        m = f"{self.as_matrix()!r}".splitlines()
        m[1:] = [" " * 27 + line for line in m[1:]]
        return "RigidTransform.from_matrix(" + "\n".join(m) + ")"

    # ---------------------------------------------------------------- constructors
    @staticmethod
    def from_matrix(matrix: ArrayLike) -> RigidTransform:
        """From homogeneous matrices ``(..., 4, 4)`` (rotation block made orthogonal).

        Examples
        --------
        >>> import numpy as np
        >>> from eigrot import RigidTransform
        >>> m = np.eye(4); m[:3, 3] = [1, 2, 3]
        >>> RigidTransform.from_matrix(m).translation
        array([1., 2., 3.])
        """
        return _tf(*_from_matrix(matrix, True, "RigidTransform.from_matrix"))

    @staticmethod
    def from_rotation(rotation: Rotation) -> RigidTransform:
        """A pure rotation.

        Examples
        --------
        >>> from eigrot import RigidTransform, Rotation
        >>> RigidTransform.from_rotation(Rotation.identity(2)).shape
        (2,)
        """
        if not isinstance(rotation, Rotation):
            raise TypeError("RigidTransform.from_rotation: expected `rotation` to be a "
                            f"`Rotation` instance, got {type(rotation)}")
        q = rotation._q.copy()
        return _tf(q, np.zeros(q.shape[:-1] + (3,), dtype=q.dtype))

    @staticmethod
    def from_translation(translation: ArrayLike) -> RigidTransform:
        """A pure translation ``(..., 3)``.

        Examples
        --------
        >>> from eigrot import RigidTransform
        >>> RigidTransform.from_translation([1, 2, 3]).apply([0, 0, 0])
        array([1., 2., 3.])
        """
        t = _float_array(translation, "RigidTransform.from_translation", "translation")
        if t.ndim == 0 or t.shape[-1] != 3:
            raise _shape_error("RigidTransform.from_translation", "translation", "(..., 3)", t)
        q = np.zeros(t.shape[:-1] + (4,), dtype=t.dtype)
        q[..., 0] = 1
        return _tf(q, np.array(t, copy=True))

    @staticmethod
    def from_components(translation: ArrayLike, rotation: Rotation) -> RigidTransform:
        """Rotate first, then translate: ``x -> R x + t`` (shapes broadcast).

        Examples
        --------
        >>> from eigrot import RigidTransform, Rotation
        >>> tf = RigidTransform.from_components([0, 0, 1], Rotation.from_rotvec([0, 0, 1.0]))
        >>> tf.as_components()[0]
        array([0., 0., 1.])
        """
        fn = "RigidTransform.from_components"
        if not isinstance(rotation, Rotation):
            raise TypeError(f"{fn}: expected `rotation` to be a `Rotation` instance, "
                            f"got {type(rotation)}")
        t = _float_array(translation, fn, "translation")
        if t.ndim == 0 or t.shape[-1] != 3:
            raise _shape_error(fn, "translation", "(..., 3)", t)
        q = rotation._q
        try:
            shape = np.broadcast_shapes(t.shape[:-1], q.shape[:-1])
        except ValueError:
            raise ValueError(f"{fn}: cannot broadcast {t.shape[:-1]} translations to "
                             f"{q.shape[:-1]} rotations") from None
        dt = np.result_type(t, q)
        return _tf(np.array(np.broadcast_to(q, shape + (4,)), dtype=dt),
                   np.array(np.broadcast_to(t, shape + (3,)), dtype=dt))

    @staticmethod
    def from_exp_coords(exp_coords: ArrayLike) -> RigidTransform:
        """From exponential coordinates ``[rotvec, v]`` ``(..., 6)`` of se(3):
        ``R = exp([w]x)``, ``t = V(w) v``.

        Examples
        --------
        >>> from eigrot import RigidTransform
        >>> RigidTransform.from_exp_coords([0, 0, 0, 1, 2, 3]).translation
        array([1., 2., 3.])
        """
        e = _float_array(exp_coords, "RigidTransform.from_exp_coords", "exp_coords")
        if e.ndim == 0 or e.shape[-1] != 6:
            raise _shape_error("RigidTransform.from_exp_coords", "exp_coords", "(..., 6)", e)
        rv = e[..., :3]
        return _tf(_core.rotvec_to_quat(rv, None), _exp_translation(rv, e[..., 3:]))

    @staticmethod
    def from_dual_quat(dual_quat: ArrayLike, *, scalar_first: bool = False) -> RigidTransform:
        """From unit dual quaternions ``(..., 8)`` = ``[real, dual]`` (each scalar
        last unless ``scalar_first``); normalised first, as scipy.

        Examples
        --------
        >>> from eigrot import RigidTransform
        >>> tf = RigidTransform.from_translation([2, 0, 0])
        >>> RigidTransform.from_dual_quat(tf.as_dual_quat()).translation.round(12) + 0.0
        array([2., 0., 0.])
        """
        fn = "RigidTransform.from_dual_quat"
        d = _float_array(dual_quat, fn, "dual_quat")
        if d.ndim == 0 or d.shape[-1] != 8:
            raise _shape_error(fn, "dual_quat", "(..., 8)", d)
        real, dual = d[..., :4], d[..., 4:]
        if scalar_first:
            real = np.roll(real, -1, axis=-1)
            dual = np.roll(dual, -1, axis=-1)
        real, dual = _normalize_dual(real, dual)
        qr = _core.xyzw_to_wxyz(real)
        qd = _core.xyzw_to_wxyz(dual)
        t = 2.0 * _core.quat_multiply(qd, _core.quat_conjugate(qr, None), None)[..., 1:]
        return _tf(qr, np.ascontiguousarray(t))

    @staticmethod
    def identity(num: int | None = None, *, shape: int | tuple[int, ...] | None = None
                 ) -> RigidTransform:
        """The identity transform (one, ``num``, or an array of ``shape``).

        Examples
        --------
        >>> from eigrot import RigidTransform
        >>> RigidTransform.identity(3).shape
        (3,)
        """
        s = _shape_arg("RigidTransform.identity", num, shape)
        s = () if s is None else s
        q = np.zeros(s + (4,))
        q[..., 0] = 1.0
        return _tf(q, np.zeros(s + (3,)))

    @staticmethod
    def concatenate(transforms: RigidTransform | Iterable[RigidTransform]) -> RigidTransform:
        """Concatenate along the first axis (single transforms count as shape (1,)).

        Examples
        --------
        >>> from eigrot import RigidTransform
        >>> RigidTransform.concatenate([RigidTransform.identity()] * 2).shape
        (2,)
        """
        if isinstance(transforms, RigidTransform):
            return _tf(transforms._q.copy(), transforms._t.copy())
        tfs = list(transforms)
        if not all(isinstance(x, RigidTransform) for x in tfs):
            raise TypeError("RigidTransform.concatenate: input must contain RigidTransform "
                            "objects only")
        if not tfs:
            raise IndexError("RigidTransform.concatenate: got no transforms to concatenate")
        return _tf(np.concatenate([np.atleast_2d(x._q) for x in tfs]),
                   np.concatenate([np.atleast_2d(x._t) for x in tfs]))

    # ---------------------------------------------------------------- conversions
    def as_matrix(self) -> np.ndarray:
        """Homogeneous matrices ``(..., 4, 4)``.

        Examples
        --------
        >>> from eigrot import RigidTransform
        >>> RigidTransform.from_translation([1, 2, 3]).as_matrix()[:3, 3]
        array([1., 2., 3.])
        """
        q = self._q
        m = np.zeros(q.shape[:-1] + (4, 4), dtype=q.dtype)
        m[..., :3, :3] = _core.quat_to_matrix(q, None)
        m[..., :3, 3] = self._t
        m[..., 3, 3] = 1.0
        return m

    def as_components(self) -> tuple[np.ndarray, Rotation]:
        """``(translation, rotation)``: ``x -> rotation.apply(x) + translation``."""
        return self.translation, self.rotation

    def as_exp_coords(self) -> np.ndarray:
        """Exponential coordinates ``[rotvec, v]`` ``(..., 6)``, ``v = V(w)^-1 t``.

        Examples
        --------
        >>> from eigrot import RigidTransform
        >>> RigidTransform.from_translation([1, 2, 3]).as_exp_coords()
        array([0., 0., 0., 1., 2., 3.])
        """
        rv = _core.quat_to_rotvec(self._q, None)
        return np.concatenate([rv, _log_translation(rv, self._t)], axis=-1)

    def as_dual_quat(self, *, scalar_first: bool = False) -> np.ndarray:
        """Unit dual quaternions ``(..., 8)`` ``[real, dual]``, ``dual = t real / 2``
        (each scalar last unless ``scalar_first``).

        Examples
        --------
        >>> from eigrot import RigidTransform
        >>> RigidTransform.from_translation([2, 0, 0]).as_dual_quat()
        array([0., 0., 0., 1., 1., 0., 0., 0.])
        """
        q = self._q
        tq = np.zeros(q.shape[:-1] + (4,), dtype=q.dtype)
        tq[..., 1:] = self._t
        d = 0.5 * _core.quat_multiply(tq, q, None)
        if scalar_first:
            return np.concatenate([q, d], axis=-1)
        return np.concatenate([_core.wxyz_to_xyzw(q), _core.wxyz_to_xyzw(d)], axis=-1)

    @property
    def rotation(self) -> Rotation:
        """The rotation part (a copy)."""
        return _new(self._q.copy())

    @property
    def translation(self) -> np.ndarray:
        """The translation part ``(..., 3)`` (a copy)."""
        return self._t.copy()

    # ---------------------------------------------------------------- algebra
    def apply(self, vector: ArrayLike, inverse: bool = False) -> np.ndarray:
        """``R x + t`` (or ``R^T (x - t)`` with ``inverse=True``); shapes broadcast.

        Examples
        --------
        >>> from eigrot import RigidTransform
        >>> RigidTransform.from_translation([1, 0, 0]).apply([[0, 0, 0], [1, 1, 1]])
        array([[1., 0., 0.],
               [2., 1., 1.]])
        """
        v = _as_float(vector, "RigidTransform.apply", "vector")
        if v.ndim == 0 or v.shape[-1] != 3:
            raise _shape_error("RigidTransform.apply", "vector", "(..., 3)", v)
        try:
            if inverse:
                return _core.quat_rotate(_core.quat_conjugate(self._q, None), v - self._t, None)
            out = _core.quat_rotate(self._q, v, None)
            out += self._t
            return out
        except ValueError:
            raise ValueError(f"RigidTransform.apply: cannot broadcast {self.shape} transforms "
                             f"to {v.shape[:-1]} vectors") from None

    def __mul__(self, other: RigidTransform) -> RigidTransform:
        """Composition: ``(a * b).apply(x) == a.apply(b.apply(x))``."""
        if not isinstance(other, RigidTransform):
            return NotImplemented
        try:
            q = _core.quat_multiply(self._q, other._q, None)
            t = _core.quat_rotate(self._q, other._t, None)
        except ValueError:
            raise ValueError(f"RigidTransform.__mul__: cannot broadcast {self.shape} transforms "
                             f"in first to {other.shape} transforms in second object") from None
        t += self._t
        return _tf(q, t)

    def __pow__(self, n: float) -> RigidTransform:
        """``n``-th power through the exponential coordinates (``n`` a scalar)."""
        if isinstance(n, np.ndarray) and n.ndim != 0:  # scipy: TypeError here
            raise TypeError("RigidTransform.__pow__: the exponent must be a scalar, "
                            f"got an array of shape {n.shape}")
        if n == 0:
            return RigidTransform.identity(shape=self.shape)._astype(self._q.dtype)
        if n == -1:
            return self.inv()
        if n == 1:
            return _tf(self._q.copy(), self._t.copy())
        return RigidTransform.from_exp_coords(self.as_exp_coords() * n)

    def inv(self) -> RigidTransform:
        """The inverse transform ``x -> R^T (x - t)``."""
        qc = _core.quat_conjugate(self._q, None)
        t = _core.quat_rotate(qc, self._t, None)
        np.negative(t, out=t)
        return _tf(qc, t)

    def mean(self, weights: ArrayLike | None = None,
             axis: None | int | tuple[int, ...] = None) -> RigidTransform:
        """Mean: chordal L2 mean of the rotations, (weighted) mean of the translations."""
        from ._rotation_extras import mean

        fn = "RigidTransform.mean"
        q, t = self._q, self._t
        if q.ndim == 1:
            q, t = q[None], t[None]
        if q.shape[0] == 0:
            raise ValueError(f"{fn}: the mean of an empty transform set is undefined")
        w = None
        if weights is not None:
            w = _float_array(weights, fn, "weights")
            if np.any(w < 0):
                raise ValueError(f"{fn}: `weights` must be non-negative")
            if w.shape != q.shape[:-1]:
                raise ValueError(f"{fn}: expected `weights` to match the transform shape, got "
                                 f"shape {w.shape} for {q.shape[:-1]} transforms")
        qm = mean(q, w, axis, fn)
        nd = q.ndim - 1
        ax = tuple(range(nd)) if axis is None else ((axis,) if isinstance(axis, int) else axis)
        ax = tuple(sorted({a % nd for a in ax}))
        if w is None:
            tm = np.mean(t, axis=ax) if ax else t.copy()
        else:
            tm = np.sum(t * w[..., None], axis=ax) / np.sum(w[..., None], axis=ax)
        return _tf(qm, np.ascontiguousarray(tm, dtype=q.dtype))

    # ---------------------------------------------------------------- container
    @property
    def single(self) -> bool:
        """Whether this holds one transform."""
        return self._q.ndim == 1

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the array of transforms (``()`` for one)."""
        return self._q.shape[:-1]

    @property
    def dtype(self) -> np.dtype:
        """float64 or float32 (eigrot extra)."""
        return self._q.dtype

    def astype(self, dtype: DTypeLike) -> RigidTransform:
        """The same transforms in float32 or float64 (eigrot extra)."""
        dt = np.dtype(dtype)
        if dt not in (np.dtype(np.float32), np.dtype(np.float64)):
            raise TypeError(f"RigidTransform.astype: dtype must be float32 or float64, got {dt}")
        return self._astype(dt)

    def _astype(self, dt: np.dtype) -> RigidTransform:
        return _tf(self._q.astype(dt), self._t.astype(dt))

    def __len__(self) -> int:
        if self._q.ndim == 1:
            raise TypeError("Single transform has no len")
        return len(self._q)

    def __getitem__(self, indexer: object) -> RigidTransform:
        if self._q.ndim == 1:
            raise TypeError("Single transform is not subscriptable.")
        idx = (*indexer, slice(None)) if isinstance(indexer, tuple) else (indexer, slice(None))
        return _tf(np.array(self._q[idx], copy=True), np.array(self._t[idx], copy=True))

    def __setitem__(self, indexer: object, value: RigidTransform) -> None:
        if self._q.ndim == 1:
            raise TypeError("Single transform is not subscriptable.")
        if not isinstance(value, RigidTransform):
            raise TypeError("value must be a RigidTransform object")
        idx = (*indexer, slice(None)) if isinstance(indexer, tuple) else (indexer, slice(None))
        self._q[idx] = value._q
        self._t[idx] = value._t

    def __iter__(self) -> Iterator[RigidTransform]:
        if self._q.ndim == 1:
            raise TypeError("Single transform is not iterable.")
        for i in range(self._q.shape[0]):
            yield _tf(self._q[i].copy(), self._t[i].copy())

    def __reduce__(self) -> tuple[Callable[[np.ndarray, np.ndarray], RigidTransform],
                                  tuple[np.ndarray, np.ndarray]]:
        return (_from_parts, (self._q, self._t))


def _from_parts(q: np.ndarray, t: np.ndarray) -> RigidTransform:
    return _tf(np.array(q, copy=True), np.array(t, copy=True))


def _from_matrix(matrix: object, normalize: bool, fn: str) -> tuple[np.ndarray, np.ndarray]:
    m = _float_array(matrix, fn, "matrix")
    if m.ndim < 2 or m.shape[-2:] != (4, 4):
        raise _shape_error(fn, "matrix", "(..., 4, 4)", m)
    last_ok = np.all(m[..., 3, :] == np.array([0, 0, 0, 1.0]), axis=-1)
    if not np.all(last_ok):
        idx: tuple[int, ...] = (() if last_ok.ndim == 0 else
                                tuple(int(i[0]) for i in np.nonzero(~last_ok)))
        raise ValueError(f"{fn}: expected the last row of transformation matrix {idx} to be "
                         f"exactly [0, 0, 0, 1], got {m[idx][3]}")
    R = m[..., :3, :3]
    if normalize:
        q = Rotation.from_matrix(R)._q
    else:
        q = _core.matrix_to_quat(R, False, None)
    return q, np.array(m[..., :3, 3], copy=True)


def _normalize_dual(real: np.ndarray, dual: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """scipy's dual-quaternion normalisation: unit real part (a zero one becomes
    the identity), dual part made orthogonal to it."""
    n = np.sqrt(np.sum(real * real, axis=-1, keepdims=True))
    zero = n == 0.0
    real = np.where(zero, np.array([0.0, 0.0, 0.0, 1.0], dtype=real.dtype), real)
    n = np.where(zero, 1.0, n)
    real = real / n
    dual = dual / n
    dual = dual - np.sum(real * dual, axis=-1, keepdims=True) * real
    return np.ascontiguousarray(real), np.ascontiguousarray(dual)
