"""Davenport angles: rotations about three arbitrary axes.

The meaning of scipy's ``Rotation.from_davenport`` / ``as_davenport`` (1.17):
three unit axes ``n1, n2, n3`` (the rows of ``axes``, normalised here) with
the middle one perpendicular to the other two; extrinsic (``order="e"``,
about the fixed axes) ``M = R_n3(t3) R_n2(t2) R_n1(t1)``, intrinsic
(``order="i"``, about the moving axes) ``M = R_n1(t1) R_n2(t2) R_n3(t3)``.
Euler angles are the case of coordinate axes.

Returned angles: ``t1, t3`` in ``(-pi, pi]``, ``t2`` in ``[-l, pi - l]`` with
``l = atan2(n3 . (n1 x n2), n3 . n1)`` (scipy's choice of the sign of ``n2``
makes ``l >= 0``); at the ends of that range (gimbal lock) only a combination
of ``t1`` and ``t3`` is determined, ``t3`` is 0 and ``gimbal=`` reports it as
for Euler angles.

The axes do not decide the precision (they are parameters, like an Euler
sequence): float32 data gives float32 results with float64 axes too.

Argument order: scipy's is ``from_davenport(axes, order, angles)``; the
functional API here puts the arrays first, ``davenport_to_quat(axes, angles,
order="e")`` (design.md), and ``eigrot.Rotation`` keeps scipy's.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from . import _core
from ._euler import Gimbal, _check_gimbal
from ._euler import _angles_out as _euler_angles_out
from ._lazy import core_signature, defer
from ._util import flag as _flag
from ._util import radians_in

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "davenport_to_matrix",
    "davenport_to_quat",
    "matrix_to_davenport",
    "quat_to_davenport",
]


_WHAT = "these Davenport axes"


def _axes_for(axes: ArrayLike, data: object) -> ArrayLike:
    """The axes are parameters, like an Euler sequence: they do not decide the
    precision. With float32 (or float16) data they are used in float32, so
    that float32 in gives float32 out whatever the dtype of the axes."""
    dt = getattr(data, "dtype", None)
    if isinstance(dt, np.dtype) and dt.kind == "f" and dt.itemsize <= 4:
        try:
            a = np.asarray(axes)
        except (TypeError, ValueError):
            return axes  # _core reports it
        if a.dtype.kind in "biuf":
            return a.astype(np.float32)
    return axes


_F64 = np.dtype(np.float64)
  # float64 data: the axes as they are, without _axes_for's call (N = 1 cost)
_ndarray = np.ndarray  # the kernels' result without gimbal lock (no tuple)


def _angles_out(fn: str, res: np.ndarray | tuple[np.ndarray, int, str], gimbal: str,
                degrees: bool) -> np.ndarray:
    """eigrot's one gimbal policy (warn / raise / ignore; once per lazy compute).
    The kernels return the angles alone when no rotation is near gimbal lock,
    else (angles, count, first index)."""
    full = res if isinstance(res, tuple) else (res, 0, "")
    return _euler_angles_out(fn, full, gimbal, degrees, None, _WHAT)


@core_signature("(3)->(3,3)", args=('angles',))
def davenport_to_matrix(axes: ArrayLike, angles: ArrayLike, order: str = "e", *,
                        degrees: bool = False, out: np.ndarray | None = None) -> np.ndarray:
    """Rotation matrices of Davenport angles.

    Parameters
    ----------
    axes : array_like, shape (..., 3, 3)
        The rotation axes ``n1, n2, n3`` as rows (any length; ``n2``
        perpendicular to ``n1`` and ``n3`` to 1e-7 after normalising, else
        ``ValueError``). Batch shapes broadcast with those of ``angles``.
    angles : array_like, shape (..., 3)
        ``[t1, t2, t3]`` in radians (degrees if ``degrees=True``).
    order : {"e", "extrinsic", "i", "intrinsic"}, optional
        About the fixed axes (``R_n3(t3) R_n2(t2) R_n1(t1)``, default) or the
        moving ones (``R_n1(t1) R_n2(t2) R_n3(t3)``).
    degrees : bool, optional
    out : ndarray, shape (..., 3, 3), optional

    Returns
    -------
    ndarray, shape (..., 3, 3)
        The same as scipy's ``Rotation.from_davenport(axes, order, angles).as_matrix()``.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> axes = np.eye(3)  # x, y, z: the Euler sequence "xyz"
    >>> M = eigrot.davenport_to_matrix(axes, [0.1, 0.2, 0.3])
    >>> bool(np.allclose(M, eigrot.euler_to_matrix([0.1, 0.2, 0.3], "xyz")))
    True
    """
    try:
        if degrees is not False:
            _flag("davenport_to_matrix", "degrees", degrees)
        ax = axes if getattr(angles, "dtype", None) is _F64 else _axes_for(axes, angles)
        return _core.davenport_to_matrix(ax,
                                         radians_in(angles, degrees) if degrees else angles,
                                         order, out)
    except _core.LazyArrayInput:
        return defer(davenport_to_matrix, locals())


@core_signature("(3)->(4)", args=('angles',))
def davenport_to_quat(axes: ArrayLike, angles: ArrayLike, order: str = "e", *,
                      degrees: bool = False, out: np.ndarray | None = None) -> np.ndarray:
    """Unit quaternions (canonical sign) of Davenport angles.

    The Hamilton product of ``q_k = (cos t_k/2, sin t_k/2 n_k)`` in the order
    of the matrices (see :func:`davenport_to_matrix` for the arguments).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> axes = [[1, 0, 0], [0, 1, 0], [1, 0, 1]]  # the third axis: no coordinate axis
    >>> q = eigrot.davenport_to_quat(axes, [0.1, 0.2, 0.3], "i")
    >>> M = eigrot.davenport_to_matrix(axes, [0.1, 0.2, 0.3], "i")
    >>> bool(np.allclose(eigrot.quat_to_matrix(q), M))
    True
    """
    try:
        if degrees is not False:
            _flag("davenport_to_quat", "degrees", degrees)
        ax = axes if getattr(angles, "dtype", None) is _F64 else _axes_for(axes, angles)
        return _core.davenport_to_quat(ax,
                                       radians_in(angles, degrees) if degrees else angles, order,
                                       out)
    except _core.LazyArrayInput:
        return defer(davenport_to_quat, locals())


@core_signature("(3,3)->(3)", args=('M',), what=_WHAT)
def matrix_to_davenport(M: ArrayLike, axes: ArrayLike, order: str = "e", *,
                        degrees: bool = False, gimbal: Gimbal = "warn", check: bool = True,
                        out: np.ndarray | None = None) -> np.ndarray:
    """Davenport angles of rotation matrices (scipy's ``as_davenport``).

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
        Rotation matrices; with ``check=True`` (default) matrices that are
        clearly no rotation (deviation beyond 1e-4) are a ``ValueError``.
    axes, order
        As for :func:`davenport_to_matrix`.
    degrees : bool, optional
    gimbal : {"warn", "raise", "ignore"}, optional
        As for :func:`~eigrot.matrix_to_euler`.
    check : bool, optional
    out : ndarray, shape (..., 3), optional

    Returns
    -------
    ndarray, shape (..., 3)
        ``t1, t3`` in ``(-pi, pi]``, ``t2`` in ``[-l, pi - l]`` (module docstring).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> axes = [[0, 0, 1], [1, 0, 0], [0, 0.6, 0.8]]
    >>> M = eigrot.davenport_to_matrix(axes, [0.3, -0.2, 0.5])
    >>> np.round(eigrot.matrix_to_davenport(M, axes), 12) + 0.0
    array([ 0.3, -0.2,  0.5])
    """
    try:
        if degrees is not False:
            _flag("matrix_to_davenport", "degrees", degrees)
        if gimbal != "warn":
            _check_gimbal("matrix_to_davenport", gimbal)
        ax = axes if getattr(M, "dtype", None) is _F64 else _axes_for(axes, M)
        res = _core.matrix_to_davenport(M, ax, order, check, out)
        if type(res) is _ndarray and not degrees:  # no rotation near gimbal lock
            return res
        return _angles_out("matrix_to_davenport", res, gimbal, degrees)
    except _core.LazyArrayInput:
        return defer(matrix_to_davenport, locals())


@core_signature("(4)->(3)", args=('q',), what=_WHAT)
def quat_to_davenport(q: ArrayLike, axes: ArrayLike, order: str = "e", *, degrees: bool = False,
                      gimbal: Gimbal = "warn", out: np.ndarray | None = None) -> np.ndarray:
    """Davenport angles of quaternions (any non-zero q; see :func:`matrix_to_davenport`).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> axes = [[1, 0, 0], [0, 0, 1], [1, 0, 0]]  # "xzx"
    >>> q = eigrot.euler_to_quat([0.4, 1.0, -0.7], "xzx")
    >>> np.round(eigrot.quat_to_davenport(q, axes), 12) + 0.0
    array([ 0.4,  1. , -0.7])
    """
    try:
        if degrees is not False:
            _flag("quat_to_davenport", "degrees", degrees)
        if gimbal != "warn":
            _check_gimbal("quat_to_davenport", gimbal)
        ax = axes if getattr(q, "dtype", None) is _F64 else _axes_for(axes, q)
        res = _core.quat_to_davenport(q, ax, order, out)
        if type(res) is _ndarray and not degrees:  # no rotation near gimbal lock
            return res
        return _angles_out("quat_to_davenport", res, gimbal, degrees)
    except _core.LazyArrayInput:
        return defer(quat_to_davenport, locals())
