"""Euler angles in all 12 sequences, and omega-phi-kappa.

Conventions (``design.md``; the same as scipy's ``Rotation``):

* ``seq`` is three letters from x, y, z with no two neighbours equal: the
  Tait-Bryan sequences ``xyz xzy yxz yzx zxy zyx`` and the proper Euler
  sequences ``xyx xzx yxy yzy zxz zyz``. Upper case is intrinsic (about the
  moving axes, ``M = R_a1(t1) R_a2(t2) R_a3(t3)``), lower case extrinsic
  (about the fixed axes, ``M = R_a3(t3) R_a2(t2) R_a1(t1)``), with the active
  elementary rotations ``R_x(t) = [[1,0,0],[0,c,-s],[0,s,c]]`` and so on.
* ``passive=True`` is the transpose: the product of the passive elementary
  matrices ``M_a(t) = R_a(t)^T`` (the axes rotate, not the vector).
* omega-phi-kappa is photogrammetry's object-to-image matrix
  ``M = M_z(kappa) M_y(phi) M_x(omega)`` (Wolf, *Elements of Photogrammetry*),
  which is ``euler_to_matrix([omega, phi, kappa], "XYZ", passive=True)``.
* Returned angles are canonical: first and third in ``(-pi, pi]``, the middle
  one in ``[-pi/2, pi/2]`` (Tait-Bryan) or ``[0, pi]`` (proper Euler).

Gimbal lock. When the middle angle reaches its singular value (+-90 degrees
for Tait-Bryan, 0 or 180 degrees for proper Euler sequences) only the sum or
difference of the outer angles is determined. The conversions to angles
always return a triple that reproduces the matrix to rounding, at any distance
from the singularity; where the split is undetermined to working precision
the third angle is 0 and the first carries the sum or difference. Rotations
whose middle angle is within :data:`GIMBAL_ATOL` of the singular value are
reported according to ``gimbal``: ``"warn"`` (default) emits one
:class:`~eigrot.GimbalLockWarning` per call, ``"raise"`` raises
:class:`~eigrot.GimbalLockError`, ``"ignore"`` is silent.
"""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING, Literal

import numpy as np

from . import _core
from ._errors import GimbalLockError, GimbalLockWarning
from ._lazy import core_signature, defer, gimbal_collector
from ._util import flag as _flag
from ._util import radians_in

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "GIMBAL_ATOL",
    "euler_to_matrix",
    "matrix_to_euler",
    "euler_to_quat",
    "quat_to_euler",
    "opk_to_matrix",
    "matrix_to_opk",
    "opk_to_quat",
    "quat_to_opk",
    "is_gimbal_lock",
]

#: Half-width (radians of the middle angle) of the band around gimbal lock in
#: which conversions to angles report a rotation (``gimbal=``) and
#: :func:`is_gimbal_lock` returns True.
#:
#: Why 1e-6 rad (about 0.2 arc seconds): at a distance d from the singularity
#: the outer angles' sensitivity to the matrix entries is about 1/d. At
#: d = 1e-6 the float64 rounding of a computed matrix (1e-16) already moves
#: each outer angle by ~1e-10 rad, and a matrix known to six significant
#: digits (1e-6, e.g. read from a text file) cannot be told apart from an
#: exactly locked one, so its outer angles may be off by any amount while
#: their sum or difference is fine. Outside the band float64 matrices give
#: the individual outer angles to better than 1e-10 rad. (For float32 data,
#: whose rounding is 6e-8, the outer angles near the band edge are only good
#: to ~0.1 rad; use :func:`is_gimbal_lock` with a larger ``atol`` there.)
#: Inside the band the returned angles are still exact in the sense that
#: they reproduce the matrix; the report is about their conditioning.
GIMBAL_ATOL: float = float(_core.GIMBAL_ATOL)

_GIMBAL_VALUES = ("warn", "raise", "ignore")

Gimbal = Literal["warn", "raise", "ignore"]


def _check_gimbal(fn: str, gimbal: object) -> None:
    if not (isinstance(gimbal, str) and gimbal in _GIMBAL_VALUES):
        raise ValueError(
            f"{fn}: argument 'gimbal' must be one of 'warn', 'raise' or 'ignore', got {gimbal!r}"
        )


def _angles_out(fn: str, res: tuple[np.ndarray, int, str], gimbal: str, degrees: bool,
                seq: str | None, what: str | None = None) -> np.ndarray:
    """Turn the kernel's (angles, n_gimbal, first_index) into the result (the
    callers return the angles themselves when there is nothing to do: a call on
    one rotation costs a few hundred nanoseconds, this function a fifth of it).
    seq: the sequence, None for omega-phi-kappa; what: the angles' description in the
    message instead (photogrammetry's yaw-pitch-roll)."""
    angles, count, first = res
    if what is None:
        what = f"sequence {seq!r}" if seq is not None else "omega-phi-kappa (phi = +-90 deg)"
    if count and gimbal != "ignore":
        total = angles.size // 3
        msg = (
            f"{fn}: {count} of {total} rotation{'s' if total != 1 else ''} "
            f"within {GIMBAL_ATOL:g} rad of gimbal lock for {what} (first at index {first}); "
            "only the sum or difference of the first and third angle is well determined "
            "there (the angles returned still reproduce the rotation; where the split is "
            "undetermined the third angle is 0)"
        )
        if gimbal == "raise":
            raise GimbalLockError(msg)
        collector = gimbal_collector()
        if collector is not None:  # a chunk of a lazy call: counted, warned once (_lazy)
            collector.append(int(count))
        else:
            # stacklevel 3: the user's line, which called the public function that called us.
            warnings.warn(msg, GimbalLockWarning, stacklevel=3)
    if degrees:
        np.rad2deg(angles, out=angles)
    return angles


@core_signature("(n)->(3,3)")
def euler_to_matrix(
    angles: ArrayLike,
    seq: str,
    *,
    passive: bool = False,
    degrees: bool = False,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Rotation matrices of Euler angles.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        ``[t1, t2, t3]``, the angles of the first, second and third rotation of
        ``seq``, in radians (degrees if ``degrees=True``); ``(..., 1)`` or
        ``(..., 2)`` for a sequence of one or two axes (one axis: also a scalar).
    seq : str
        Axis sequence, e.g. ``"xyz"`` (extrinsic, lower case) or ``"ZYX"``
        (intrinsic, upper case); any of the 12 sequences in either case.
        Also scipy's 1- and 2-axis sequences (``"z"``, ``"XY"``): ``angles``
        then has shape ``(..., 1)`` or ``(..., 2)`` (a scalar for one axis);
        the matrix is the product of that many elementary rotations.
    passive : bool, optional
        Return the passive form, the transpose of the active matrix.
    degrees : bool, optional
        ``angles`` are in degrees.
    out : ndarray, shape (..., 3, 3), optional
        Array to write the result into (exact shape and dtype, C-contiguous).

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Intrinsic: ``R_a1(t1) R_a2(t2) R_a3(t3)``; extrinsic:
        ``R_a3(t3) R_a2(t2) R_a1(t1)``; the same as scipy's
        ``Rotation.from_euler(seq, angles).as_matrix()``. float32 in, float32 out.

    Raises
    ------
    ValueError
        For a bad sequence string or a trailing shape other than 3.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> M = eigrot.euler_to_matrix([90, 0, 0], "xyz", degrees=True)
    >>> np.round(M, 12) + 0.0
    array([[ 1.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    >>> eigrot.euler_to_matrix(np.zeros((5, 2, 3)), "ZYX").shape
    (5, 2, 3, 3)
    """
    try:
        if degrees is not False:
            _flag("euler_to_matrix", "degrees", degrees)
        return _core.euler_to_matrix(radians_in(angles, degrees) if degrees else angles, seq,
                                     passive, out)
    except _core.LazyArrayInput:
        return defer(euler_to_matrix, locals())


@core_signature("(3,3)->(3)")
def matrix_to_euler(
    M: ArrayLike,
    seq: str,
    *,
    passive: bool = False,
    degrees: bool = False,
    gimbal: Gimbal = "warn",
    check: bool = True,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Euler angles of rotation matrices.

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
        Rotation matrices (active unless ``passive=True``).
    seq : str
        Axis sequence, e.g. ``"xyz"`` (extrinsic) or ``"ZYX"`` (intrinsic).
    passive : bool, optional
        ``M`` is the passive form (the transpose of the active matrix).
    degrees : bool, optional
        Return degrees instead of radians.
    gimbal : {"warn", "raise", "ignore"}, optional
        What to do when some rotations are within :data:`GIMBAL_ATOL` of gimbal
        lock: emit one :class:`~eigrot.GimbalLockWarning` for the call saying how
        many (default), raise :class:`~eigrot.GimbalLockError`, or nothing.
    check : bool, optional
        Reject matrices that are clearly no rotation (reflections, scaled or
        garbage matrices: ``M M^T - I`` or ``cof(M) - M`` beyond 1e-4, which
        lets rounding-level deviations such as 1e-6 through). ``False`` skips
        the test; such matrices then give meaningless but finite angles.
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)
        ``[t1, t2, t3]`` with ``t1, t3`` in ``(-pi, pi]`` and ``t2`` in
        ``[-pi/2, pi/2]`` (Tait-Bryan) or ``[0, pi]`` (proper Euler), such that
        ``euler_to_matrix(angles, seq, passive=passive)`` reproduces ``M`` to
        rounding, also at and near gimbal lock (at lock, to working precision,
        ``t3 = 0`` and ``t1`` carries the sum or difference).

    Raises
    ------
    ValueError
        Bad sequence, bad ``gimbal``, wrong shape, or (with ``check``) a matrix
        that is no rotation.
    GimbalLockError
        With ``gimbal="raise"``, if any rotation is within the band.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> M = eigrot.euler_to_matrix([10, 20, 30], "ZYX", degrees=True)
    >>> np.round(eigrot.matrix_to_euler(M, "ZYX", degrees=True), 10)
    array([10., 20., 30.])

    At gimbal lock only ``t1 - t3`` is determined here; ``t3`` becomes 0:

    >>> M = eigrot.euler_to_matrix([50, 90, 20], "ZYX", degrees=True)
    >>> np.round(eigrot.matrix_to_euler(M, "ZYX", degrees=True, gimbal="ignore"), 10) + 0.0
    array([30., 90.,  0.])
    """
    try:
        if degrees is not False:
            _flag("matrix_to_euler", "degrees", degrees)
        _check_gimbal("matrix_to_euler", gimbal)
        res = _core.matrix_to_euler(M, seq, passive, check, GIMBAL_ATOL, out)
        if res[1] or degrees:
            return _angles_out("matrix_to_euler", res, gimbal, degrees, seq)
        return res[0]
    except _core.LazyArrayInput:
        return defer(matrix_to_euler, locals())


@core_signature("(n)->(4)")
def euler_to_quat(
    angles: ArrayLike,
    seq: str,
    *,
    passive: bool = False,
    degrees: bool = False,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Unit quaternions ``[w, x, y, z]`` of Euler angles.

    The Hamilton product of the elementary quaternions
    ``(cos t/2, sin t/2 e_axis)`` in the order of the matrices of
    :func:`euler_to_matrix` (conjugated for ``passive=True``), so
    ``quat_to_matrix(euler_to_quat(a, seq)) == euler_to_matrix(a, seq)``.
    Canonical sign: ``w >= 0``.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Angles in radians (degrees if ``degrees=True``); ``(..., 1)`` or
        ``(..., 2)`` for a sequence of one or two axes (one axis: also a scalar).
    seq : str
        Axis sequence (see :func:`euler_to_matrix`), also of 1 or 2 axes.
    passive : bool, optional
        The quaternion of the passive (transposed) matrix.
    degrees : bool, optional
        ``angles`` are in degrees.
    out : ndarray, shape (..., 4), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> np.round(eigrot.euler_to_quat([0, 0, 180], "xyz", degrees=True), 12) + 0.0
    array([0., 0., 0., 1.])
    """
    try:
        if degrees is not False:
            _flag("euler_to_quat", "degrees", degrees)
        return _core.euler_to_quat(radians_in(angles, degrees) if degrees else angles, seq,
                                   passive, out)
    except _core.LazyArrayInput:
        return defer(euler_to_quat, locals())


@core_signature("(4)->(3)")
def quat_to_euler(
    q: ArrayLike,
    seq: str,
    *,
    passive: bool = False,
    degrees: bool = False,
    gimbal: Gimbal = "warn",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Euler angles of quaternions ``[w, x, y, z]`` (any non-zero norm).

    The angles of the rotation matrix of ``q`` (see :func:`matrix_to_euler`
    for ranges, gimbal lock and ``gimbal``).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions, scalar first; ``q`` and ``-q`` give the same angles.
    seq : str
        Axis sequence (see :func:`euler_to_matrix`).
    passive : bool, optional
        Angles of the passive form.
    degrees : bool, optional
        Return degrees.
    gimbal : {"warn", "raise", "ignore"}, optional
        See :func:`matrix_to_euler`.
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        For a zero quaternion (with the count and the first index), a bad
        sequence or a bad ``gimbal``.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = eigrot.euler_to_quat([30, -40, 50], "XYZ", degrees=True)
    >>> np.round(eigrot.quat_to_euler(q, "XYZ", degrees=True), 10)
    array([ 30., -40.,  50.])
    """
    try:
        if degrees is not False:
            _flag("quat_to_euler", "degrees", degrees)
        _check_gimbal("quat_to_euler", gimbal)
        res = _core.quat_to_euler(q, seq, passive, GIMBAL_ATOL, out)
        if res[1] or degrees:
            return _angles_out("quat_to_euler", res, gimbal, degrees, seq)
        return res[0]
    except _core.LazyArrayInput:
        return defer(quat_to_euler, locals())


@core_signature("(3)->(3,3)")
def opk_to_matrix(
    opk: ArrayLike, *, degrees: bool = False, out: np.ndarray | None = None
) -> np.ndarray:
    """Object-to-image rotation matrices of omega-phi-kappa.

    ``M = M_z(kappa) M_y(phi) M_x(omega)`` with the passive elementary
    matrices ``M_x(t) = [[1,0,0],[0,cos t, sin t],[0,-sin t, cos t]]`` etc.
    (Wolf, *Elements of Photogrammetry*): ``m11 = cos phi cos kappa``,
    ``m21 = -cos phi sin kappa``, ``m31 = sin phi``,
    ``m32 = -sin omega cos phi``, ``m33 = cos omega cos phi``. Equal to
    ``euler_to_matrix(opk, "XYZ", passive=True)``.

    Parameters
    ----------
    opk : array_like, shape (..., 3)
        ``[omega, phi, kappa]`` in radians (degrees if ``degrees=True``).
    degrees : bool, optional
        ``opk`` is in degrees.
    out : ndarray, shape (..., 3, 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> M = eigrot.opk_to_matrix([0, 30, 0], degrees=True)
    >>> round(float(M[2, 0]), 12)   # m31 = sin(phi)
    0.5
    """
    try:
        if degrees is not False:
            _flag("opk_to_matrix", "degrees", degrees)
        return _core.opk_to_matrix(radians_in(opk, degrees), out)
    except _core.LazyArrayInput:
        return defer(opk_to_matrix, locals())


@core_signature("(3,3)->(3)")
def matrix_to_opk(
    M: ArrayLike,
    *,
    degrees: bool = False,
    gimbal: Gimbal = "warn",
    check: bool = True,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Omega-phi-kappa of object-to-image matrices.

    atan2 for all three angles, so no quadrant is lost and nothing is lost
    near phi = 90 degrees: ``phi = atan2(m31, hypot(m11, m21))`` in
    ``[-pi/2, pi/2]``, ``kappa = atan2(-m21, m11)`` and omega in
    ``(-pi, pi]``, computed as ``(omega + kappa) - kappa`` from the well
    conditioned entries (equal to ``atan2(-m32, m33)`` away from phi = +-90
    degrees, and still reproducing ``M`` near and at it). At phi = +-90 degrees
    to working precision kappa is 0 and omega carries omega +- kappa.

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
        Object-to-image matrices ``M_z(kappa) M_y(phi) M_x(omega)``.
    degrees : bool, optional
        Return degrees.
    gimbal : {"warn", "raise", "ignore"}, optional
        Report rotations with phi within :data:`GIMBAL_ATOL` of +-90 degrees
        (see :func:`matrix_to_euler`).
    check : bool, optional
        Reject matrices that are clearly no rotation (see :func:`matrix_to_euler`).
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)
        ``[omega, phi, kappa]``.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> M = eigrot.opk_to_matrix([120, -10, -150], degrees=True)
    >>> np.round(eigrot.matrix_to_opk(M, degrees=True), 10)
    array([ 120.,  -10., -150.])
    """
    try:
        if degrees is not False:
            _flag("matrix_to_opk", "degrees", degrees)
        _check_gimbal("matrix_to_opk", gimbal)
        res = _core.matrix_to_opk(M, check, GIMBAL_ATOL, out)
        if res[1] or degrees:
            return _angles_out("matrix_to_opk", res, gimbal, degrees, None)
        return res[0]
    except _core.LazyArrayInput:
        return defer(matrix_to_opk, locals())


@core_signature("(3)->(4)")
def opk_to_quat(
    opk: ArrayLike, *, degrees: bool = False, out: np.ndarray | None = None
) -> np.ndarray:
    """Unit quaternions ``[w, x, y, z]`` of omega-phi-kappa (of :func:`opk_to_matrix`).

    Parameters
    ----------
    opk : array_like, shape (..., 3)
        ``[omega, phi, kappa]`` in radians (degrees if ``degrees=True``).
    degrees : bool, optional
        ``opk`` is in degrees.
    out : ndarray, shape (..., 4), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 4)
        Canonical sign (``w >= 0``).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> np.round(eigrot.opk_to_quat([0, 0, 60], degrees=True), 7)   # M_z(60) = R_z(-60)
    array([ 0.8660254,  0.       ,  0.       , -0.5      ])
    """
    try:
        if degrees is not False:
            _flag("opk_to_quat", "degrees", degrees)
        return _core.opk_to_quat(radians_in(opk, degrees), out)
    except _core.LazyArrayInput:
        return defer(opk_to_quat, locals())


@core_signature("(4)->(3)")
def quat_to_opk(
    q: ArrayLike,
    *,
    degrees: bool = False,
    gimbal: Gimbal = "warn",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Omega-phi-kappa of quaternions ``[w, x, y, z]`` (of their matrices).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions, scalar first.
    degrees : bool, optional
        Return degrees.
    gimbal : {"warn", "raise", "ignore"}, optional
        See :func:`matrix_to_opk`.
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)
        ``[omega, phi, kappa]``.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = eigrot.opk_to_quat([5, 10, 15], degrees=True)
    >>> np.round(eigrot.quat_to_opk(q, degrees=True), 10)
    array([ 5., 10., 15.])
    """
    try:
        if degrees is not False:
            _flag("quat_to_opk", "degrees", degrees)
        _check_gimbal("quat_to_opk", gimbal)
        res = _core.quat_to_opk(q, GIMBAL_ATOL, out)
        if res[1] or degrees:
            return _angles_out("quat_to_opk", res, gimbal, degrees, None)
        return res[0]
    except _core.LazyArrayInput:
        return defer(quat_to_opk, locals())


@core_signature("(3,3)->()")
def is_gimbal_lock(
    M: ArrayLike, seq: str, *, passive: bool = False, atol: float = GIMBAL_ATOL
) -> np.ndarray | np.bool_:
    """Whether the middle Euler angle of M is within ``atol`` of gimbal lock.

    The singular values are +-pi/2 for Tait-Bryan and 0 or pi for proper Euler
    sequences. The distance is computed without cancellation
    (``atan2(|cos t2|, |sin t2|)`` from the matrix entries), so tiny ``atol``
    are meaningful. For omega-phi-kappa use ``seq="XYZ", passive=True``.

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
        Rotation matrices (not checked).
    seq : str
        Axis sequence (see :func:`euler_to_matrix`).
    passive : bool, optional
        ``M`` is the passive form.
    atol : float, optional
        Half-width of the band in radians (default :data:`GIMBAL_ATOL`), >= 0.

    Returns
    -------
    ndarray of bool, shape (...)
        A numpy bool for a single matrix.

    Examples
    --------
    >>> import eigrot
    >>> M = eigrot.euler_to_matrix([[10, 90, 20], [10, 45, 20]], "xyz", degrees=True)
    >>> eigrot.is_gimbal_lock(M, "xyz")
    array([ True, False])
    """
    try:
        return _core.is_gimbal_lock(M, seq, passive, float(atol), None)
    except _core.LazyArrayInput:
        return defer(is_gimbal_lock, locals())
