"""Axis-angle and rotation vectors.

Euler's rotation theorem: every rotation is one rotation by an angle ``theta``
about one unit axis ``u``; the rotation vector is ``theta * u``. Conversions
return canonical values: ``theta`` in ``[0, pi]``; at ``theta = 0`` the axis is
``[1, 0, 0]``; at ``theta = pi`` the axis is the one whose first non-zero
component is positive. Input axes need not be unit length (they are normalised);
a zero axis is accepted only with a zero angle (the identity).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import _core
from ._lazy import core_signature, defer
from ._util import flag as _flag
from ._util import radians_in as _deg

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import ArrayLike, NDArray

__all__ = [
    "axis_angle_to_matrix",
    "axis_angle_to_quat",
    "matrix_to_axis_angle",
    "matrix_to_rotvec",
    "quat_to_axis_angle",
    "quat_to_rotvec",
    "rotvec_to_matrix",
    "rotvec_to_quat",
]


@core_signature("(3),()->(3,3)")
def axis_angle_to_matrix(axis: ArrayLike, angle: ArrayLike, *, degrees: bool = False,
                         out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Rotation matrix of a rotation by ``angle`` about ``axis``.

    ``M = cos(t) I + sin(t) [u]x + (1 - cos(t)) u u^T`` (Rodrigues), the closed
    form of ``M_u^T R_x(t) M_u``.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axes (normalised here).
    angle : array_like, shape (...)
        Angles, right-hand rule; broadcast against the batch shape of ``axis``.
    degrees : bool, default False
        Angles in degrees instead of radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        For a zero axis with a non-zero angle (says how many, and the first index).

    Examples
    --------
    >>> import eigrot
    >>> eigrot.axis_angle_to_matrix([0, 0, 2], 90, degrees=True).round(12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    try:
        if degrees is not False:
            _flag("axis_angle_to_matrix", "degrees", degrees)
        return _core.axis_angle_to_matrix(axis, _deg(angle, degrees), out)
    except _core.LazyArrayInput:
        return defer(axis_angle_to_matrix, locals())


@core_signature("(3),()->(4)")
def axis_angle_to_quat(axis: ArrayLike, angle: ArrayLike, *, degrees: bool = False,
                       out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Quaternion ``[cos(t/2), sin(t/2) u]`` of a rotation by ``angle`` about ``axis``.

    Canonical sign (``w >= 0``). See :func:`axis_angle_to_matrix` for the arguments.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> eigrot.axis_angle_to_quat([1.0, 0, 0], np.pi)
    array([6.123234e-17, 1.000000e+00, 0.000000e+00, 0.000000e+00])
    """
    try:
        if degrees is not False:
            _flag("axis_angle_to_quat", "degrees", degrees)
        return _core.axis_angle_to_quat(axis, _deg(angle, degrees), out)
    except _core.LazyArrayInput:
        return defer(axis_angle_to_quat, locals())


@core_signature("(3,3)->(3),()")
def matrix_to_axis_angle(M: ArrayLike, *, degrees: bool = False, check: bool = True
                         ) -> tuple[NDArray[np.floating], NDArray[np.floating] | np.floating]:
    """Axis and angle of rotation matrices.

    The angle is ``2 atan2(|v|, w)`` of Shepperd's quaternion: accurate near 0
    (where ``acos((tr M - 1) / 2)`` loses half the digits) and near pi (where
    the antisymmetric part of ``M`` vanishes).

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
    degrees : bool, default False
        Return the angle in degrees.
    check : bool, default True
        Reject matrices that are clearly not rotations (see :func:`matrix_to_quat`).

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit axes; ``[1, 0, 0]`` where the angle is 0.
    angle : ndarray, shape (...)
        Angles in ``[0, pi]``.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> axis, angle = eigrot.matrix_to_axis_angle(np.diag([-1.0, 1.0, -1.0]))
    >>> axis, float(angle) == np.pi
    (array([0., 1., 0.]), True)
    """
    try:
        if degrees is not False:
            _flag("matrix_to_axis_angle", "degrees", degrees)
        axis, angle = _core.matrix_to_axis_angle(M, check)
        if degrees:
            import numpy as np

            angle = np.rad2deg(angle)
        return axis, angle
    except _core.LazyArrayInput:
        return defer(matrix_to_axis_angle, locals())


@core_signature("(4)->(3),()")
def quat_to_axis_angle(q: ArrayLike, *, degrees: bool = False
                       ) -> tuple[NDArray[np.floating], NDArray[np.floating] | np.floating]:
    """Axis and angle of quaternions (any non-zero ``q``; ``q`` and ``-q`` agree).

    Returns ``(axis, angle)`` with ``angle = 2 atan2(|v|, |w|)`` in ``[0, pi]``.

    Examples
    --------
    >>> import eigrot
    >>> axis, angle = eigrot.quat_to_axis_angle([0.0, 0.0, 0.0, -1.0])
    >>> axis, round(float(angle), 12)
    (array([0., 0., 1.]), 3.14159265359)
    """
    try:
        if degrees is not False:
            _flag("quat_to_axis_angle", "degrees", degrees)
        axis, angle = _core.quat_to_axis_angle(q)
        if degrees:
            import numpy as np

            angle = np.rad2deg(angle)
        return axis, angle
    except _core.LazyArrayInput:
        return defer(quat_to_axis_angle, locals())


@core_signature("(3)->(3,3)")
def rotvec_to_matrix(rotvec: ArrayLike, *, degrees: bool = False,
                     out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Rotation matrix of rotation vectors ``theta * u`` (identity for 0).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> eigrot.rotvec_to_matrix([np.pi / 2, 0, 0]).round(12) + 0.0
    array([[ 1.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    """
    try:
        if degrees is not False:
            _flag("rotvec_to_matrix", "degrees", degrees)
        return _core.rotvec_to_matrix(_deg(rotvec, degrees), out)
    except _core.LazyArrayInput:
        return defer(rotvec_to_matrix, locals())


@core_signature("(3)->(4)")
def rotvec_to_quat(rotvec: ArrayLike, *, degrees: bool = False,
                   out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Quaternion ``[cos(t/2), sin(t/2)/t * r]`` of rotation vectors (canonical sign).

    Examples
    --------
    >>> import eigrot
    >>> eigrot.rotvec_to_quat([0.0, 0.0, 0.0])
    array([1., 0., 0., 0.])
    """
    try:
        if degrees is not False:
            _flag("rotvec_to_quat", "degrees", degrees)
        return _core.rotvec_to_quat(_deg(rotvec, degrees), out)
    except _core.LazyArrayInput:
        return defer(rotvec_to_quat, locals())


@core_signature("(3,3)->(3)")
def matrix_to_rotvec(M: ArrayLike, *, degrees: bool = False, check: bool = True,
                     out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Rotation vectors ``theta * u`` of rotation matrices, ``theta`` in ``[0, pi]``.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> eigrot.matrix_to_rotvec(np.eye(3))
    array([0., 0., 0.])
    """
    try:
        if degrees is not False:
            _flag("matrix_to_rotvec", "degrees", degrees)
        r = _core.matrix_to_rotvec(M, check, out)
        if degrees:
            import numpy as np

            r = np.rad2deg(r, out=r)
        return r
    except _core.LazyArrayInput:
        return defer(matrix_to_rotvec, locals())


@core_signature("(4)->(3)")
def quat_to_rotvec(q: ArrayLike, *, degrees: bool = False,
                   out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Rotation vectors of quaternions (any non-zero ``q``), ``theta`` in ``[0, pi]``.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> eigrot.quat_to_rotvec([np.cos(0.5), 0.0, np.sin(0.5), 0.0])
    array([0., 1., 0.])
    """
    try:
        if degrees is not False:
            _flag("quat_to_rotvec", "degrees", degrees)
        r = _core.quat_to_rotvec(q, out)
        if degrees:
            import numpy as np

            r = np.rad2deg(r, out=r)
        return r
    except _core.LazyArrayInput:
        return defer(quat_to_rotvec, locals())
