"""Quaternion algebra and quaternion <-> matrix conversions.

Quaternions are arrays of shape ``(..., 4)`` in scalar-first order
``[s, i, j, k]`` (= ``[w, x, y, z]``) with Hamilton's algebra
``i^2 = j^2 = k^2 = ijk = -1``. A non-zero ``q`` rotates a vector ``r`` as
``r' = q r q^-1`` (``q r q*`` for unit ``q``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import _core
from ._lazy import core_signature, defer

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import ArrayLike, NDArray

__all__ = [
    "matrix_to_quat",
    "quat_conjugate",
    "quat_dot",
    "quat_inverse",
    "quat_multiply",
    "quat_norm",
    "quat_normalize",
    "quat_rotate",
    "quat_to_matrix",
    "wxyz_to_xyzw",
    "xyzw_to_wxyz",
]


@core_signature("(4),(4)->(4)")
def quat_multiply(p: ArrayLike, q: ArrayLike, *, out: NDArray[np.floating] | None = None
                  ) -> NDArray[np.floating]:
    """Hamilton product ``p q``.

    ``(p q) r (p q)^-1 = p (q r q^-1) p^-1``: the product rotates by ``q``
    first, then by ``p``, so ``quat_to_matrix(p q) = quat_to_matrix(p) @
    quat_to_matrix(q)``.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions ``[w, x, y, z]``; batch shapes broadcast.
    out : ndarray, optional
        Where to write the result (exact shape and dtype, C-contiguous).

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import eigrot
    >>> i, j = [0, 1, 0, 0], [0, 0, 1, 0]
    >>> eigrot.quat_multiply(i, j)  # ij = k
    array([0., 0., 0., 1.])
    """
    try:
        return _core.quat_multiply(p, q, out)
    except _core.LazyArrayInput:
        return defer(quat_multiply, locals())


@core_signature("(4)->(4)")
def quat_conjugate(q: ArrayLike, *, out: NDArray[np.floating] | None = None
                   ) -> NDArray[np.floating]:
    """Conjugate ``q* = [w, -x, -y, -z]``: the inverse rotation of a unit ``q``.

    Examples
    --------
    >>> import eigrot
    >>> eigrot.quat_conjugate([1.0, 2.0, 3.0, 4.0])
    array([ 1., -2., -3., -4.])
    """
    try:
        return _core.quat_conjugate(q, out)
    except _core.LazyArrayInput:
        return defer(quat_conjugate, locals())


@core_signature("(4)->(4)")
def quat_inverse(q: ArrayLike, *, out: NDArray[np.floating] | None = None
                 ) -> NDArray[np.floating]:
    """Inverse ``q^-1 = q* / |q|^2`` of any non-zero quaternion.

    Raises
    ------
    ValueError
        If some ``q`` is zero (the message gives how many and the first index).

    Examples
    --------
    >>> import eigrot
    >>> eigrot.quat_inverse([0.0, 0.0, 2.0, 0.0])
    array([ 0. , -0. , -0.5, -0. ])
    """
    try:
        return _core.quat_inverse(q, out)
    except _core.LazyArrayInput:
        return defer(quat_inverse, locals())


@core_signature("(4)->()")
def quat_norm(q: ArrayLike, *, out: NDArray[np.floating] | None = None
              ) -> NDArray[np.floating] | np.floating:
    """Norm ``|q| = sqrt(w^2 + x^2 + y^2 + z^2)``, shape ``(...)``.

    Examples
    --------
    >>> import eigrot
    >>> float(eigrot.quat_norm([1.0, 1.0, 1.0, 1.0]))
    2.0
    """
    try:
        return _core.quat_norm(q, out)
    except _core.LazyArrayInput:
        return defer(quat_norm, locals())


@core_signature("(4)->(4)")
def quat_normalize(q: ArrayLike, *, out: NDArray[np.floating] | None = None
                   ) -> NDArray[np.floating]:
    """Unit quaternion ``q / |q|``. Zero quaternions raise ``ValueError``.

    Examples
    --------
    >>> import eigrot
    >>> eigrot.quat_normalize([0.0, 3.0, 0.0, 4.0])
    array([0. , 0.6, 0. , 0.8])
    """
    try:
        return _core.quat_normalize(q, out)
    except _core.LazyArrayInput:
        return defer(quat_normalize, locals())


@core_signature("(4),(4)->()")
def quat_dot(p: ArrayLike, q: ArrayLike, *, out: NDArray[np.floating] | None = None
             ) -> NDArray[np.floating] | np.floating:
    """Four-dimensional dot product of ``p`` and ``q``, shape ``(...)``.

    For unit quaternions, ``|p . q| = cos(d/2)`` where ``d`` is the angle of
    the rotation that takes one to the other.

    Examples
    --------
    >>> import eigrot
    >>> float(eigrot.quat_dot([1.0, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]))
    0.5
    """
    try:
        return _core.quat_dot(p, q, out)
    except _core.LazyArrayInput:
        return defer(quat_dot, locals())


@core_signature("(4),(3)->(3)")
def quat_rotate(q: ArrayLike, v: ArrayLike, *, out: NDArray[np.floating] | None = None
                ) -> NDArray[np.floating]:
    """Rotate vectors: ``q v q^-1`` for any non-zero ``q`` (active rotation).

    Parameters
    ----------
    q : array_like, shape (..., 4)
    v : array_like, shape (..., 3)
        Batch shapes broadcast: one quaternion can rotate many vectors.

    Returns
    -------
    ndarray, shape (..., 3)
        Equal to ``quat_to_matrix(q) @ v``.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = eigrot.axis_angle_to_quat([0, 0, 1], np.pi / 2)  # 90 deg about z
    >>> np.round(eigrot.quat_rotate(q, [1.0, 0.0, 0.0]), 12) + 0.0
    array([0., 1., 0.])
    """
    try:
        return _core.quat_rotate(q, v, out)
    except _core.LazyArrayInput:
        return defer(quat_rotate, locals())


@core_signature("(4)->(3,3)")
def quat_to_matrix(q: ArrayLike, *, out: NDArray[np.floating] | None = None
                   ) -> NDArray[np.floating]:
    """Rotation matrix of a quaternion: ``quat_to_matrix(q) @ v == quat_rotate(q, v)``.

    Non-unit quaternions give the rotation of ``q / |q|``; zero raises
    ``ValueError``. ``q`` and ``-q`` give the same matrix.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import eigrot
    >>> eigrot.quat_to_matrix([0.0, 0.0, 0.0, 1.0])  # 180 deg about z
    array([[-1.,  0.,  0.],
           [ 0., -1.,  0.],
           [ 0.,  0.,  1.]])
    """
    try:
        return _core.quat_to_matrix(q, out)
    except _core.LazyArrayInput:
        return defer(quat_to_matrix, locals())


@core_signature("(3,3)->(4)")
def matrix_to_quat(M: ArrayLike, *, check: bool = True,
                   out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Unit quaternion of a rotation matrix, in canonical sign.

    Shepperd's method: exact for every rotation, 180 degrees included. The
    result has ``w >= 0`` (for ``w == 0``, the first non-zero of x, y, z is
    positive) and satisfies ``quat_rotate(q, v) == M @ v``.

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
    check : bool, default True
        Reject matrices that are clearly not rotations: ``ValueError`` when an
        entry of ``M M^T - I``, ``M^T M - I`` or ``cof(M) - M`` exceeds 1e-4
        (a reflection, a scaled or garbage matrix). Rounding-level deviations
        (float32 data, six digits read from text) pass and give the unit
        quaternion of the nearby rotation.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> eigrot.matrix_to_quat(np.diag([1.0, -1.0, -1.0]))  # 180 deg about x
    array([0., 1., 0., 0.])
    """
    try:
        return _core.matrix_to_quat(M, check, out)
    except _core.LazyArrayInput:
        return defer(matrix_to_quat, locals())


@core_signature("(4)->(4)")
def wxyz_to_xyzw(q: ArrayLike, *, out: NDArray[np.floating] | None = None
                 ) -> NDArray[np.floating]:
    """Scalar-first ``[w, x, y, z]`` to scalar-last ``[x, y, z, w]``.

    Scalar-last is the layout of scipy's ``Rotation.from_quat`` / ``as_quat``
    and of ``Eigen::Quaternion::coeffs()``.

    Examples
    --------
    >>> import eigrot
    >>> eigrot.wxyz_to_xyzw([1.0, 2.0, 3.0, 4.0])
    array([2., 3., 4., 1.])
    """
    try:
        return _core.wxyz_to_xyzw(q, out)
    except _core.LazyArrayInput:
        return defer(wxyz_to_xyzw, locals())


@core_signature("(4)->(4)")
def xyzw_to_wxyz(q: ArrayLike, *, out: NDArray[np.floating] | None = None
                 ) -> NDArray[np.floating]:
    """Scalar-last ``[x, y, z, w]`` to scalar-first ``[w, x, y, z]``.

    Scalar last is the order of scipy's ``Rotation.as_quat`` and of Eigen's
    ``coeffs()``; eigrot's functions take scalar first.

    Examples
    --------
    >>> import eigrot
    >>> eigrot.xyzw_to_wxyz([2.0, 3.0, 4.0, 1.0])
    array([1., 2., 3., 4.])
    """
    try:
        return _core.xyzw_to_wxyz(q, out)
    except _core.LazyArrayInput:
        return defer(xyzw_to_wxyz, locals())
