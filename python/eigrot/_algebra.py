"""Quaternion exp / log / power, slerp, distances, constructions, sign continuity.

Quaternions are ``(..., 4)`` arrays ``[w, x, y, z]`` (scalar first), Hamilton
algebra. A general quaternion is ``q = |q| (cos(phi), sin(phi) u)`` with
``phi = atan2(|v|, w)`` in ``[0, pi]``; a unit one rotates by ``2 phi`` about
``u``. Functions that need a rotation refuse zero quaternions (``ValueError``
saying how many and the first index); NaN in gives NaN out.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import _core
from ._lazy import core_signature, defer, scan_call

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import ArrayLike, NDArray

__all__ = [
    "matrix_angle",
    "quat_angle",
    "quat_between",
    "quat_canonical",
    "quat_continuous",
    "quat_exp",
    "quat_log",
    "quat_power",
    "quat_slerp",
]


@core_signature("(4),(4),()->(4)")
def quat_slerp(p: ArrayLike, q: ArrayLike, t: ArrayLike, *,
               out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Spherical linear interpolation along the shortest path.

    ``slerp(p, q, t) = p (p^-1 q')^t`` for the unit quaternions of ``p`` and
    ``q`` (non-unit inputs are normalised), with ``q' = +-q`` chosen so that
    ``p . q' >= 0`` (the shorter of the two arcs). The rotation angle from
    ``p`` grows linearly with ``t``: ``quat_angle(p, slerp(p, q, t)) =
    t quat_angle(p, q)`` for ``t`` in [0, 1]. Any real ``t`` is allowed; outside
    [0, 1] the path is extrapolated along the same great circle.

    Exactly ``p / |p|`` at ``t = 0`` and exactly ``q' / |q|`` at ``t = 1``.
    Accurate for nearly equal ``p`` and ``q`` (no 0/0: the relative angle
    comes from ``atan2``). For ``p . q = 0`` (a half turn apart) both arcs are
    equally short; the one through ``p^-1 q`` as given is taken.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Non-zero quaternions ``[w, x, y, z]``.
    t : array_like, shape (...)
        Interpolation parameters; ``p``, ``q`` and ``t`` broadcast.
    out : ndarray, optional

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions (continuous in ``t``, sign not canonicalised).

    Raises
    ------
    ValueError
        If some ``p`` or ``q`` is zero (naming the argument).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = eigrot.axis_angle_to_quat([0, 0, 1], np.pi / 2)
    >>> s = eigrot.quat_slerp([1.0, 0, 0, 0], q, [0.0, 0.5, 2.0])
    >>> np.round(np.degrees(eigrot.quat_to_axis_angle(s)[1]), 9)
    array([  0.,  45., 180.])
    """
    try:
        return _core.quat_slerp(p, q, t, out)
    except _core.LazyArrayInput:
        return defer(quat_slerp, locals())


@core_signature("(4),()->(4)")
def quat_power(q: ArrayLike, t: ArrayLike, *, out: NDArray[np.floating] | None = None
               ) -> NDArray[np.floating]:
    """Principal power ``q^t = exp(t log q) = |q|^t (cos(t phi), sin(t phi) u)``.

    Any real ``t`` (fractional, negative) and any non-zero quaternion.
    ``q^0 = [1, 0, 0, 0]`` exactly; integer ``t`` give the repeated products
    ``q q ... q`` (``q^-1`` for ``t = -1``) to rounding, sign included. This
    is the power of the quaternion: ``q`` and ``-q`` (the same rotation) have
    different fractional powers. For the rotation whose angle is ``t`` times
    the angle of ``q``'s rotation about the same axis (scipy's
    ``Rotation.__pow__``), take ``quat_power(quat_canonical(q), t)``. For a
    real ``q`` with ``w < 0`` the axis is taken as ``[1, 0, 0]``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    t : array_like, shape (...)
        Exponents; broadcast against ``q``'s batch shape.
    out : ndarray, optional

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        If some ``q`` is zero.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = eigrot.axis_angle_to_quat([1, 0, 0], np.pi / 2)
    >>> h = eigrot.quat_power(q, 0.5)  # 45 degrees about x
    >>> np.allclose(eigrot.quat_multiply(h, h), q)
    True
    """
    try:
        return _core.quat_power(q, t, out)
    except _core.LazyArrayInput:
        return defer(quat_power, locals())


@core_signature("(4)->(4)")
def quat_exp(q: ArrayLike, *, out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Exponential ``exp(q) = e^w (cos|v|, sin(|v|) v / |v|)`` of general quaternions.

    ``exp([0, r / 2])`` is the unit quaternion of the rotation vector ``r``.
    ``exp(quat_log(q)) = q`` for every non-zero ``q``.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> np.round(eigrot.quat_exp([0.0, np.pi / 2, 0, 0]), 12) + 0.0
    array([0., 1., 0., 0.])
    """
    try:
        return _core.quat_exp(q, out)
    except _core.LazyArrayInput:
        return defer(quat_exp, locals())


@core_signature("(4)->(4)")
def quat_log(q: ArrayLike, *, out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Principal logarithm ``log(q) = (ln|q|, phi u)``, ``phi = atan2(|v|, w)`` in [0, pi].

    For a real ``q = (w, 0, 0, 0)``: ``(ln w, 0, 0, 0)`` when ``w > 0`` and
    ``(ln|w|, pi, 0, 0)`` when ``w < 0`` (the axis ``[1, 0, 0]`` is the
    documented choice). ``quat_log(quat_exp(q)) = q`` when ``|v| < pi``.

    Raises
    ------
    ValueError
        If some ``q`` is zero (it has no logarithm).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> np.round(eigrot.quat_log([0.0, 0.0, 2.0, 0.0]), 6)  # (ln 2, pi/2 about y)
    array([0.693147, 0.      , 1.570796, 0.      ])
    """
    try:
        return _core.quat_log(q, out)
    except _core.LazyArrayInput:
        return defer(quat_log, locals())


@core_signature("(4),(4)->()")
def quat_angle(p: ArrayLike, q: ArrayLike, *, out: NDArray[np.floating] | None = None
               ) -> NDArray[np.floating] | np.floating:
    """Angle in [0, pi] of the rotation between the rotations of ``p`` and ``q``.

    The geodesic distance on SO(3): ``2 atan2(|vec(p* q)|, |w(p* q)|)``, the
    same for ``+-p`` and ``+-q`` and for any non-zero scaling. Accurate to a
    few 1e-17 rad (absolute) also for nearly equal rotations, where
    ``2 acos(|p . q|)`` returns 0 below ~1e-8 rad.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Non-zero quaternions; batch shapes broadcast.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = eigrot.axis_angle_to_quat([0, 1, 0], 1e-12)
    >>> float(eigrot.quat_angle([1.0, 0, 0, 0], q))
    1e-12
    """
    try:
        return _core.quat_angle(p, q, out)
    except _core.LazyArrayInput:
        return defer(quat_angle, locals())


@core_signature("(3,3),(3,3)->()")
def matrix_angle(A: ArrayLike, B: ArrayLike, *, check: bool = True,
                 out: NDArray[np.floating] | None = None) -> NDArray[np.floating] | np.floating:
    """Angle in [0, pi] of the rotation ``A^T B`` between two rotation matrices.

    Computed as :func:`quat_angle` of the matrices' quaternions (Shepperd's
    method), so as accurate for nearly equal and for opposite rotations.

    Parameters
    ----------
    A, B : array_like, shape (..., 3, 3)
        Rotation matrices; batch shapes broadcast.
    check : bool, default True
        Refuse matrices that are clearly no rotation (``ValueError`` naming the
        argument when an entry of ``M M^T - I``, ``M^T M - I`` or ``cof(M) - M``
        exceeds 1e-4, as in :func:`matrix_to_quat`).

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> A = eigrot.elementary_matrix("z", 0.25)
    >>> B = eigrot.elementary_matrix("z", -0.5)
    >>> round(float(eigrot.matrix_angle(A, B)), 12)
    0.75
    """
    try:
        return _core.matrix_angle(A, B, check, out)
    except _core.LazyArrayInput:
        return defer(matrix_angle, locals())


@core_signature("(3),(3)->(4)")
def quat_between(u: ArrayLike, v: ArrayLike, *, out: NDArray[np.floating] | None = None
                 ) -> NDArray[np.floating]:
    """Shortest rotation taking the direction of ``u`` to that of ``v``.

    ``quat_rotate(q, u)`` is parallel to ``v`` (same direction); the angle is
    ``atan2(|u x v|, u . v)`` in [0, pi] about ``u x v``, and ``w >= 0``.
    Parallel vectors give the identity. Anti-parallel vectors, and nearly
    anti-parallel ones (``|u x v| <= 8 eps |u| |v|``, whose cross product is
    rounding noise), give the half turn about the deterministic axis
    ``u x e_k / |u x e_k|``, ``e_k`` the coordinate axis along which ``u`` has
    its smallest absolute component (the first on ties), in canonical sign:
    ``x -> -x`` turns about z, ``y -> -y`` about z, ``z -> -z`` about y.

    Parameters
    ----------
    u, v : array_like, shape (..., 3)
        Non-zero vectors (any lengths); batch shapes broadcast.

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        If some ``u`` or ``v`` is zero (naming the argument).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = eigrot.quat_between([1.0, 0, 0], [0, 2.0, 0])  # 90 degrees about z
    >>> np.round(eigrot.quat_rotate(q, [1.0, 0, 0]), 12) + 0.0
    array([0., 1., 0.])
    >>> eigrot.quat_between([1.0, 0, 0], [-1.0, 0, 0])
    array([0., 0., 0., 1.])
    """
    try:
        return _core.quat_between(u, v, out)
    except _core.LazyArrayInput:
        return defer(quat_between, locals())


@core_signature("(4)->(4)")
def quat_canonical(q: ArrayLike, *, out: NDArray[np.floating] | None = None
                   ) -> NDArray[np.floating]:
    """The canonical sign of the conversions: ``w >= 0``, else the first non-zero of x, y, z > 0.

    ``q`` and ``-q`` are the same rotation; this picks one (signed zeros
    become +0). Zero and NaN quaternions are returned as they are.

    Examples
    --------
    >>> import eigrot
    >>> eigrot.quat_canonical([-0.5, 0.5, -0.5, 0.5])
    array([ 0.5, -0.5,  0.5, -0.5])
    >>> eigrot.quat_canonical([0.0, 0.0, -1.0, 0.0])
    array([0., 0., 1., 0.])
    """
    try:
        return _core.quat_canonical(q, out)
    except _core.LazyArrayInput:
        return defer(quat_canonical, locals())


def quat_continuous(q: ArrayLike, *, axis: int = 0, out: NDArray[np.floating] | None = None
                    ) -> NDArray[np.floating]:
    """Flip signs along a time axis so that neighbours have a non-negative dot product.

    ``q`` and ``-q`` are the same rotation, so a series of quaternions from a
    conversion can jump between the two; interpolation and filtering need
    them continuous. The first quaternion of each series is kept, and every
    later one is negated when its dot product with the one before it (after
    flipping) is negative. A NaN or zero quaternion is copied unchanged and
    the series continues from the last usable one before it.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    axis : int, default 0
        The batch axis along which the series run (like ``numpy.unwrap``;
        negative values count from the last batch axis). A single quaternion
        (no batch axes) is returned unchanged.
    out : ndarray, optional

    Returns
    -------
    ndarray, same shape as ``q``

    Examples
    --------
    >>> import eigrot
    >>> eigrot.quat_continuous([[1.0, 0, 0, 0], [-0.9, 0.1, 0, 0], [0.8, -0.2, 0, 0]])
    array([[ 1. ,  0. ,  0. ,  0. ],
           [ 0.9, -0.1, -0. , -0. ],
           [ 0.8, -0.2,  0. ,  0. ]])
    """
    try:
        return _core.quat_continuous(q, axis, out)
    except _core.LazyArrayInput:  # dask: a scan, chunk after chunk along the axis
        return scan_call(quat_continuous, "quat_continuous", q, axis, out, 1, nonzero=True)
