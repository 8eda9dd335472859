"""Derivatives of rotations: SO(3) Jacobians, dM/d(angles), quaternion
Jacobians, Euler rates, quaternion rates and their integration.

Conventions (``design.md``, "Wave 2: Derivatives"; the same in C++):

* **Tangent spaces** follow J. Sola, J. Deray and D. Atchuthan, "A micro Lie
  theory for state estimation in robotics" (2018-2021; manif uses the same):
  ``Exp(r) = rotvec_to_matrix(r)`` and, to first order in a small ``d``,
  ``Exp(r + d) = Exp(r) Exp(J_r(r) d) = Exp(J_l(r) d) Exp(r)``: the right
  Jacobian carries a perturbation acting on the right (in the body frame),
  the left Jacobian one acting on the left (in the space frame).
* **Parameter Jacobians** have the parameter as the LAST index:
  ``euler_jacobian(a, seq)[..., i, j, k] = dM_ij / d a_k`` (shape
  ``(..., 3, 3, 3)``), ``quat_to_matrix_jacobian(q)[..., i, j, k] = dR_ij /
  dq_k`` with ``k`` over ``[w, x, y, z]`` (shape ``(..., 3, 3, 4)``); vector
  functions give ordinary ``(..., outputs, inputs)`` matrices.
* **Angular velocity** of a rotation ``M(t)`` (active, ``v_space = M v_body``):
  ``frame="body"``: ``dM/dt = M [omega]_x``; ``frame="space"``:
  ``dM/dt = [omega]_x M`` (``omega_space = M omega_body``). For its
  quaternion: ``q' = q (0, omega) / 2`` (body) or ``(0, omega) q / 2`` (space).

Chaining in an adjustment. A rotation parameterised by a rotation vector
``r`` (``M = rotvec_to_matrix(r)``) has ``dM/dr_k = M so3_hat(J_r(r)[:, k])``
(``J_r = so3_right_jacobian(r)``), i.e. ``M (r + d) = M Exp(J_r d)``: a
body-frame perturbation ``delta = J_r d``. The other way, a matrix updated
on the right, ``M Exp(delta)``, has the rotation vector
``matrix_to_rotvec(M) + so3_right_jacobian_inverse(r) @ delta`` to first
order (left updates ``Exp(delta) M``: ``so3_left_jacobian_inverse``). So the
derivative of ``matrix_to_rotvec`` with respect to a right (body) perturbation
is ``J_r^-1(r)`` and with respect to a left (space) one ``J_l^-1(r)``.
"""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING, Literal

import numpy as np

from . import _core
from ._errors import GimbalLockError, GimbalLockWarning
from ._euler import GIMBAL_ATOL, Gimbal, _check_gimbal
from ._lazy import core_signature, defer, gimbal_collector
from ._util import flag as _flag
from ._util import radians_in

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "so3_hat",
    "so3_vee",
    "so3_right_jacobian",
    "so3_left_jacobian",
    "so3_right_jacobian_inverse",
    "so3_left_jacobian_inverse",
    "euler_jacobian",
    "opk_jacobian",
    "quat_to_matrix_jacobian",
    "quat_rotate_jacobian",
    "quat_multiply_jacobian",
    "euler_rate_matrix",
    "euler_rates",
    "quat_rate",
    "angular_velocity",
    "quat_integrate",
]

FrameName = Literal["body", "space"]

_DEG = math.pi / 180.0


def _space(fn: str, frame: object) -> bool:
    if frame == "body" and isinstance(frame, str):
        return False
    if frame == "space" and isinstance(frame, str):
        return True
    raise ValueError(f"{fn}: argument 'frame' must be 'body' or 'space', got {frame!r}")


def _per_degree(res: np.ndarray, factor: float) -> np.ndarray:
    np.multiply(res, factor, out=res, casting="unsafe")
    return res


# ---------------------------------------------------------------------------
# so(3)


@core_signature("(3)->(3,3)")
def so3_hat(v: ArrayLike, *, out: np.ndarray | None = None) -> np.ndarray:
    """Skew-symmetric matrices ``[v]_x`` with ``[v]_x @ w == cross(v, w)``.

    Parameters
    ----------
    v : array_like, shape (..., 3)
    out : ndarray, shape (..., 3, 3), optional
        Array to write the result into (exact shape and dtype, C-contiguous).

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``[[0, -v2, v1], [v2, 0, -v0], [-v1, v0, 0]]``.

    Examples
    --------
    >>> import eigrot
    >>> eigrot.so3_hat([1.0, 2.0, 3.0])
    array([[ 0., -3.,  2.],
           [ 3.,  0., -1.],
           [-2.,  1.,  0.]])
    """
    try:
        return _core.so3_hat(v, out)
    except _core.LazyArrayInput:
        return defer(so3_hat, locals())


@core_signature("(3,3)->(3)")
def so3_vee(S: ArrayLike, *, out: np.ndarray | None = None) -> np.ndarray:
    """The vector of the antisymmetric part of ``S``: the inverse of :func:`so3_hat`.

    ``[(S21 - S12) / 2, (S02 - S20) / 2, (S10 - S01) / 2]`` (NaN if any entry is NaN), so
    ``so3_vee(so3_hat(v)) == v`` exactly, and for any ``S`` the result is the
    ``v`` whose ``so3_hat(v)`` is nearest to ``S`` (Frobenius norm).

    Parameters
    ----------
    S : array_like, shape (..., 3, 3)
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import eigrot
    >>> eigrot.so3_vee(eigrot.so3_hat([1.0, 2.0, 3.0]))
    array([1., 2., 3.])
    """
    try:
        return _core.so3_vee(S, out)
    except _core.LazyArrayInput:
        return defer(so3_vee, locals())


_SO3_NOTES = """With ``t = |r|`` and ``K = so3_hat(r)`` (Sola et al., eqs. 143-146)::

        J_r    = I - (1 - cos t)/t^2 K + (t - sin t)/t^3 K^2
        J_l    = I + (1 - cos t)/t^2 K + (t - sin t)/t^3 K^2
        J_r^-1 = I + K/2 + (1/t^2 - (1 + cos t)/(2 t sin t)) K^2
        J_l^-1 = I - K/2 + (1/t^2 - (1 + cos t)/(2 t sin t)) K^2

    so ``J_l(r) = J_r(-r) = J_r(r).T``. Below ``t = 1`` the coefficients come
    from their Taylor series (no 0/0 at ``r = 0``, where all four are the
    identity), above it from the closed forms with ``K / t`` (no overflow for
    huge ``r``); every entry is accurate to ~1e-15 relative to the size of the
    terms at any ``t`` (float32: computed in double, then rounded).
    ``J_r`` and ``J_l`` are singular at ``t = 2 pi k`` (``k >= 1``,
    ``det J_r = (sin(t/2) / (t/2))^2``), so the inverses do not exist there:
    their entries grow like ``1 / |t - 2 pi k|`` and are finite but huge
    (~1e16 at the float64 nearest to ``2 pi``; never NaN, as ``sin(t/2)`` is
    never exactly 0 in floating point). Rotation vectors from
    :func:`matrix_to_rotvec` have ``t <= pi``, where the inverses are well
    conditioned."""


@core_signature("(3)->(3,3)")
def so3_right_jacobian(r: ArrayLike, *, out: np.ndarray | None = None) -> np.ndarray:
    """Right Jacobians ``J_r(r)`` of the exponential map of SO(3).

    ``Exp(r + d) = Exp(r) @ Exp(J_r(r) @ d)`` to first order in ``d`` (the
    perturbation on the right, in the body frame), with ``Exp =
    rotvec_to_matrix``. So ``d rotvec_to_matrix(r) / dr_k = M @ so3_hat(J_r[:, k])``.
    {so3_notes}

    Parameters
    ----------
    r : array_like, shape (..., 3)
        Rotation vectors (any length; see above about ``2 pi``).
    out : ndarray, shape (..., 3, 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> r, d = np.array([0.3, -1.2, 2.0]), np.array([1e-7, -2e-7, 3e-7])
    >>> lhs = eigrot.rotvec_to_matrix(r + d)
    >>> rhs = eigrot.rotvec_to_matrix(r) @ eigrot.rotvec_to_matrix(eigrot.so3_right_jacobian(r) @ d)
    >>> bool(np.abs(lhs - rhs).max() < 1e-13)
    True
    >>> eigrot.so3_right_jacobian(np.zeros(3))
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    try:
        return _core.so3_right_jacobian(r, out)
    except _core.LazyArrayInput:
        return defer(so3_right_jacobian, locals())


@core_signature("(3)->(3,3)")
def so3_left_jacobian(r: ArrayLike, *, out: np.ndarray | None = None) -> np.ndarray:
    """Left Jacobians ``J_l(r) = J_r(-r)`` of the exponential map of SO(3).

    ``Exp(r + d) = Exp(J_l(r) @ d) @ Exp(r)`` to first order in ``d`` (the
    perturbation on the left, in the space frame).
    {so3_notes}

    Parameters
    ----------
    r : array_like, shape (..., 3)
        Rotation vectors.
    out : ndarray, shape (..., 3, 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> r = np.array([0.3, -1.2, 2.0])
    >>> bool(np.allclose(eigrot.so3_left_jacobian(r), eigrot.so3_right_jacobian(-r), atol=1e-15))
    True
    """
    try:
        return _core.so3_left_jacobian(r, out)
    except _core.LazyArrayInput:
        return defer(so3_left_jacobian, locals())


@core_signature("(3)->(3,3)")
def so3_right_jacobian_inverse(r: ArrayLike, *, out: np.ndarray | None = None) -> np.ndarray:
    """Inverse right Jacobians ``J_r(r)^-1``.

    ``matrix_to_rotvec(Exp(r) @ Exp(delta)) = r + J_r^-1(r) @ delta`` to first
    order (for ``|r| < pi``): the derivative of the rotation vector with
    respect to a right (body-frame) perturbation of the matrix, the Jacobian
    to chain from a matrix to its rotation vector in an adjustment.
    {so3_notes}

    Parameters
    ----------
    r : array_like, shape (..., 3)
        Rotation vectors.
    out : ndarray, shape (..., 3, 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> r, delta = np.array([0.3, -1.2, 2.0]), np.array([1e-7, 2e-7, -1e-7])
    >>> M = eigrot.rotvec_to_matrix(r) @ eigrot.rotvec_to_matrix(delta)
    >>> step = eigrot.matrix_to_rotvec(M) - r
    >>> bool(np.abs(step - eigrot.so3_right_jacobian_inverse(r) @ delta).max() < 1e-13)
    True
    """
    try:
        return _core.so3_right_jacobian_inverse(r, out)
    except _core.LazyArrayInput:
        return defer(so3_right_jacobian_inverse, locals())


@core_signature("(3)->(3,3)")
def so3_left_jacobian_inverse(r: ArrayLike, *, out: np.ndarray | None = None) -> np.ndarray:
    """Inverse left Jacobians ``J_l(r)^-1 = J_r(-r)^-1``.

    ``matrix_to_rotvec(Exp(delta) @ Exp(r)) = r + J_l^-1(r) @ delta`` to first
    order (for ``|r| < pi``): the derivative of the rotation vector with
    respect to a left (space-frame) perturbation of the matrix.
    {so3_notes}

    Parameters
    ----------
    r : array_like, shape (..., 3)
        Rotation vectors.
    out : ndarray, shape (..., 3, 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> r = np.array([0.3, -1.2, 2.0])
    >>> J = eigrot.so3_left_jacobian(r) @ eigrot.so3_left_jacobian_inverse(r)
    >>> bool(np.allclose(J, np.eye(3), atol=1e-15))
    True
    """
    try:
        return _core.so3_left_jacobian_inverse(r, out)
    except _core.LazyArrayInput:
        return defer(so3_left_jacobian_inverse, locals())


# ---------------------------------------------------------------------------
# Euler angles and omega-phi-kappa


@core_signature("(n)->(3,3,n)")
def euler_jacobian(
    angles: ArrayLike,
    seq: str,
    *,
    passive: bool = False,
    degrees: bool = False,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Partial derivatives of :func:`euler_to_matrix` with respect to the angles.

    ``J[..., i, j, k] = dM_ij / d angles_k`` for ``M = euler_to_matrix(angles,
    seq, passive=passive)``: the parameter is the last index, so
    ``J[..., k]`` is the 3x3 matrix ``dM / d angles_k``. All 24 forms (12
    sequences, intrinsic and extrinsic), active or passive. Computed as
    ``dM/dt_k = [s_k]_x M`` with ``s_k`` the rotation axis of angle ``k`` in
    the space frame (the columns of ``euler_rate_matrix(angles, seq,
    frame="space")``); passive: the transposes. scipy's 1- and 2-axis
    sequences (``"z"``, ``"XY"``) have as many angles and parameter columns:
    ``J`` is ``(..., 3, 3, 1)`` or ``(..., 3, 3, 2)``.

    Parameters
    ----------
    angles : array_like, shape (..., n)
        Euler angles in radians (degrees if ``degrees=True``), n = 3, or the
        number of axes of a short sequence (a scalar for one axis).
    seq : str
        Axis sequence (see :func:`euler_to_matrix`).
    passive : bool, optional
        Differentiate the passive (transposed) matrix.
    degrees : bool, optional
        ``angles`` are in degrees, and the derivatives are per degree.
    out : ndarray, shape (..., 3, 3, n), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3, 3, n)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> a, h = np.array([0.3, -0.4, 1.1]), 1e-6
    >>> J = eigrot.euler_jacobian(a, "ZYX")
    >>> num = (eigrot.euler_to_matrix(a + [0, h, 0], "ZYX")
    ...        - eigrot.euler_to_matrix(a - [0, h, 0], "ZYX")) / (2 * h)
    >>> bool(np.abs(J[..., 1] - num).max() < 1e-9)
    True
    >>> eigrot.euler_jacobian([0.3, -0.4], "XY").shape
    (3, 3, 2)
    """
    try:
        if degrees is not False:
            _flag("euler_jacobian", "degrees", degrees)
        res = _core.euler_jacobian(radians_in(angles, degrees) if degrees else angles, seq,
                                    passive, out)
        return _per_degree(res, _DEG) if degrees else res
    except _core.LazyArrayInput:
        return defer(euler_jacobian, locals())


@core_signature("(3)->(3,3,3)")
def opk_jacobian(
    opk: ArrayLike, *, degrees: bool = False, out: np.ndarray | None = None
) -> np.ndarray:
    """Partial derivatives of Wolf's ``M = M_z(kappa) M_y(phi) M_x(omega)``.

    ``J[..., i, j, k] = dm_(i+1)(j+1) / d opk_k`` for ``M = opk_to_matrix(opk)``
    (``k``: 0 omega, 1 phi, 2 kappa), equal to ``euler_jacobian(opk, "XYZ",
    passive=True)``. They reproduce the partial derivatives used to linearise
    the collinearity equations in Wolf, *Elements of Photogrammetry*
    (appendix D), with ``so = sin omega``, ``co = cos omega`` etc.::

        dm_i1/domega = 0,   dm_i2/domega = -m_i3,   dm_i3/domega = m_i2

        dM/dphi = [[-sp ck,  so cp ck, -co cp ck],
                   [ sp sk, -so cp sk,  co cp sk],
                   [ cp,     so sp,    -co sp   ]]

        dm_1j/dkappa = m_2j,   dm_2j/dkappa = -m_1j,   dm_3j/dkappa = 0

    Parameters
    ----------
    opk : array_like, shape (..., 3)
        ``[omega, phi, kappa]`` in radians (degrees if ``degrees=True``).
    degrees : bool, optional
        ``opk`` is in degrees, and the derivatives are per degree.
    out : ndarray, shape (..., 3, 3, 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3, 3, 3)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> opk = np.array([0.1, -0.2, 0.7])
    >>> M, J = eigrot.opk_to_matrix(opk), eigrot.opk_jacobian(opk)
    >>> bool(np.allclose(J[:, 1, 0], -M[:, 2]) and np.allclose(J[0, :, 2], M[1, :]))
    True
    >>> bool(np.isclose(J[2, 0, 1], np.cos(opk[1])))   # dm31/dphi = cos(phi)
    True
    """
    try:
        if degrees is not False:
            _flag("opk_jacobian", "degrees", degrees)
        res = _core.opk_jacobian(radians_in(opk, degrees), out)
        return _per_degree(res, _DEG) if degrees else res
    except _core.LazyArrayInput:
        return defer(opk_jacobian, locals())


@core_signature("(3)->(3,3)")
def euler_rate_matrix(
    angles: ArrayLike,
    seq: str,
    *,
    frame: FrameName = "body",
    degrees: bool = False,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """The matrix ``E`` with ``omega = E @ d(angles)/dt``.

    ``omega`` is the angular velocity of ``M = euler_to_matrix(angles, seq)``
    (active) in ``frame``: ``"body"``, ``dM/dt = M [omega]_x``, or
    ``"space"``, ``dM/dt = [omega]_x M``. The columns of ``E`` are the
    rotation axes of the three angles in that frame; the middle one is a unit
    vector orthogonal to the other two, and ``det E = +-cos(t2)``
    (Tait-Bryan) or ``+-sin(t2)`` (proper Euler), 0 at gimbal lock.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Euler angles in radians (degrees if ``degrees=True``).
    seq : str
        Axis sequence (see :func:`euler_to_matrix`).
    frame : {"body", "space"}, optional
        The frame of ``omega``.
    degrees : bool, optional
        ``angles`` are in degrees and the angle rates in degrees per unit
        time (``omega`` stays in radians per unit time).
    out : ndarray, shape (..., 3, 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> np.round(eigrot.euler_rate_matrix([0.0, 0.0, 0.0], "ZYX"), 12) + 0.0   # body rates
    array([[0., 0., 1.],
           [0., 1., 0.],
           [1., 0., 0.]])
    """
    try:
        if degrees is not False:
            _flag("euler_rate_matrix", "degrees", degrees)
        res = _core.euler_rate_matrix(radians_in(angles, degrees), seq,
                                      _space("euler_rate_matrix", frame), out)
        return _per_degree(res, _DEG) if degrees else res
    except _core.LazyArrayInput:
        return defer(euler_rate_matrix, locals())


@core_signature("(3),(3)->(3)")
def euler_rates(
    angles: ArrayLike,
    omega: ArrayLike,
    seq: str,
    *,
    frame: FrameName = "body",
    degrees: bool = False,
    gimbal: Gimbal = "warn",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Euler angle rates ``E^-1 @ omega`` from an angular velocity.

    The inverse of :func:`euler_rate_matrix` (same ``frame`` convention), by
    Cramer's rule with the exact ``det E``. The middle rate is always
    determined (``e2 . omega``); the first and third are ill-conditioned near
    gimbal lock (middle angle at +-90 degrees for Tait-Bryan, 0 or 180 degrees
    for proper Euler sequences), where only their sum or difference is
    determined, and NaN where ``E`` is singular to working precision
    (``|det E| <= 4 eps``, e.g. ``t2 = pi/2`` rounded) rather than huge
    numbers. Rotations within :data:`GIMBAL_ATOL` of lock are reported
    according to ``gimbal``, as by :func:`matrix_to_euler`.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Euler angles in radians (degrees if ``degrees=True``).
    omega : array_like, shape (..., 3)
        Angular velocities in ``frame``, radians per unit time.
    seq : str
        Axis sequence (see :func:`euler_to_matrix`).
    frame : {"body", "space"}, optional
        The frame of ``omega``.
    degrees : bool, optional
        ``angles`` are in degrees, and the rates are returned in degrees per
        unit time.
    gimbal : {"warn", "raise", "ignore"}, optional
        Near gimbal lock: one :class:`~eigrot.GimbalLockWarning` per call
        (default), :class:`~eigrot.GimbalLockError`, or nothing.
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    GimbalLockError
        With ``gimbal="raise"``, if any rotation is within the band.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> a, rates = np.array([0.3, 0.2, -0.5]), np.array([0.1, -0.2, 0.3])
    >>> omega = eigrot.euler_rate_matrix(a, "XYZ") @ rates
    >>> np.round(eigrot.euler_rates(a, omega, "XYZ"), 12)
    array([ 0.1, -0.2,  0.3])
    >>> eigrot.euler_rates([0.3, np.pi / 2, 0.0], [1.0, 0, 0], "XYZ", gimbal="ignore")
    array([nan,  0., nan])
    """
    try:
        if degrees is not False:
            _flag("euler_rates", "degrees", degrees)
        _check_gimbal("euler_rates", gimbal)
        rates, count, first = _core.euler_rates(radians_in(angles, degrees), omega, seq,
                                                _space("euler_rates", frame), GIMBAL_ATOL, out)
        if count and gimbal != "ignore":
            total = rates.size // 3
            msg = (
                f"euler_rates: {count} of {total} rotation{'s' if total != 1 else ''} within "
                f"{GIMBAL_ATOL:g} rad of gimbal lock for sequence {seq!r} "
                f"(first at index {first}); "
                "the first and third rates are ill-conditioned there (NaN where the rate matrix "
                "is singular to working precision)"
            )
            if gimbal == "raise":
                raise GimbalLockError(msg)
            collector = gimbal_collector()
            if collector is not None:  # a chunk of a lazy call: counted, warned once (_lazy)
                collector.append(int(count))
            else:
                warnings.warn(msg, GimbalLockWarning, stacklevel=2)
        return _per_degree(rates, 1.0 / _DEG) if degrees else rates
    except _core.LazyArrayInput:
        return defer(euler_rates, locals())


# ---------------------------------------------------------------------------
# Quaternions


@core_signature("(4)->(3,3,4)")
def quat_to_matrix_jacobian(q: ArrayLike, *, out: np.ndarray | None = None) -> np.ndarray:
    """Partial derivatives of :func:`quat_to_matrix` with respect to ``q``.

    ``J[..., i, j, k] = dR_ij / dq_k``, ``k`` over ``[w, x, y, z]``, of
    ``R(q) = quat_to_matrix(q)`` as defined, which normalises: ``R(q) =
    F(q) / |q|^2`` with ``F`` quadratic, so ``dR/dq_k = (dF/dq_k - 2 q_k R) /
    |q|^2`` and ``J @ q = 0`` (scaling ``q`` does not change ``R``). For a
    unit ``q`` constrained to the unit sphere, project: only tangent
    directions ``dq . q = 0`` matter.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions, scalar first.
    out : ndarray, shape (..., 3, 3, 4), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3, 3, 4)

    Raises
    ------
    ValueError
        For a zero quaternion (with the count and the first index).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = np.array([0.9, 0.1, -0.3, 0.2])
    >>> J = eigrot.quat_to_matrix_jacobian(q)
    >>> J.shape
    (3, 3, 4)
    >>> bool(np.abs(J @ q).max() < 1e-15)
    True
    """
    try:
        return _core.quat_to_matrix_jacobian(q, out)
    except _core.LazyArrayInput:
        return defer(quat_to_matrix_jacobian, locals())


@core_signature("(4),(3)->(3,4),(3,3)")
def quat_rotate_jacobian(q: ArrayLike, v: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Partial derivatives of :func:`quat_rotate` ``(q, v) -> R(q) v``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions, scalar first (``R(q)`` normalises, as
        :func:`quat_to_matrix`).
    v : array_like, shape (..., 3)
        Vectors. ``q`` and ``v`` broadcast.

    Returns
    -------
    d_q : ndarray, shape (..., 3, 4)
        ``d_q[..., i, k] = d(R v)_i / dq_k``, ``k`` over ``[w, x, y, z]``.
    d_v : ndarray, shape (..., 3, 3)
        ``d(R v) / dv = R(q)``.

    Raises
    ------
    ValueError
        For a zero quaternion.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q, v = np.array([0.9, 0.1, -0.3, 0.2]), np.array([1.0, 2.0, 3.0])
    >>> d_q, d_v = eigrot.quat_rotate_jacobian(q, v)
    >>> d_q.shape, d_v.shape
    ((3, 4), (3, 3))
    >>> bool(np.allclose(d_v, eigrot.quat_to_matrix(q)))
    True
    """
    try:
        return _core.quat_rotate_jacobian(q, v)
    except _core.LazyArrayInput:
        return defer(quat_rotate_jacobian, locals())


@core_signature("(4),(4)->(4,4),(4,4)")
def quat_multiply_jacobian(p: ArrayLike, q: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Partial derivatives of the Hamilton product :func:`quat_multiply` ``(p, q) -> p q``.

    ``p q = L(p) q = R(q) p`` with the left- and right-multiplication
    matrices (rows and columns over ``[w, x, y, z]``)::

        L(p) = [[pw, -px, -py, -pz],     R(q) = [[qw, -qx, -qy, -qz],
                [px,  pw, -pz,  py],             [qx,  qw,  qz, -qy],
                [py,  pz,  pw, -px],             [qy, -qz,  qw,  qx],
                [pz, -py,  px,  pw]]             [qz,  qy, -qx,  qw]]

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions (any, zero included; the product is bilinear). They broadcast.

    Returns
    -------
    d_p : ndarray, shape (..., 4, 4)
        ``d(p q) / dp = R(q)``.
    d_q : ndarray, shape (..., 4, 4)
        ``d(p q) / dq = L(p)``.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> p, q = np.array([0.9, 0.1, -0.3, 0.2]), np.array([0.5, 0.5, -0.5, 0.5])
    >>> d_p, d_q = eigrot.quat_multiply_jacobian(p, q)
    >>> bool(np.allclose(d_q @ q, eigrot.quat_multiply(p, q)))
    True
    >>> bool(np.allclose(d_p @ p, eigrot.quat_multiply(p, q)))
    True
    """
    try:
        return _core.quat_multiply_jacobian(p, q)
    except _core.LazyArrayInput:
        return defer(quat_multiply_jacobian, locals())


@core_signature("(4),(3)->(4)")
def quat_rate(
    q: ArrayLike, omega: ArrayLike, *, frame: FrameName = "body", out: np.ndarray | None = None
) -> np.ndarray:
    """Quaternion time derivatives for an angular velocity.

    ``frame="body"``: ``q' = q (0, omega) / 2``; ``"space"``:
    ``q' = (0, omega) q / 2`` (see the module conventions: for unit ``q`` these
    are the derivatives of the quaternion of ``M(t)`` with ``dM/dt = M
    [omega]_x`` or ``[omega]_x M``). Linear in ``q``: any ``q``, zero included.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions, scalar first.
    omega : array_like, shape (..., 3)
        Angular velocities (radians per unit time). ``q`` and ``omega`` broadcast.
    frame : {"body", "space"}, optional
    out : ndarray, shape (..., 4), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import eigrot
    >>> eigrot.quat_rate([1.0, 0, 0, 0], [0.0, 0, 2.0])
    array([0., 0., 0., 1.])
    """
    try:
        return _core.quat_rate(q, omega, _space("quat_rate", frame), out)
    except _core.LazyArrayInput:
        return defer(quat_rate, locals())


@core_signature("(4),(4)->(3)")
def angular_velocity(
    q: ArrayLike, q_dot: ArrayLike, *, frame: FrameName = "body",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Angular velocities from quaternions and their time derivatives.

    ``frame="body"``: ``omega = 2 vec(q^-1 q')``; ``"space"``:
    ``omega = 2 vec(q' q^-1)``. For any non-zero ``q`` this is the angular
    velocity of the rotation ``q / |q|`` (the scalar part, ``d log|q| / dt``,
    is dropped); for unit ``q`` it inverts :func:`quat_rate`.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions, scalar first.
    q_dot : array_like, shape (..., 4)
        Their time derivatives. ``q`` and ``q_dot`` broadcast.
    frame : {"body", "space"}, optional
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        For a zero quaternion.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q, w = np.array([0.9, 0.1, -0.3, 0.2]), np.array([0.4, -1.0, 2.0])
    >>> q = q / np.linalg.norm(q)
    >>> np.round(eigrot.angular_velocity(q, eigrot.quat_rate(q, w)), 12)
    array([ 0.4, -1. ,  2. ])
    """
    try:
        return _core.angular_velocity(q, q_dot, _space("angular_velocity", frame), out)
    except _core.LazyArrayInput:
        return defer(angular_velocity, locals())


@core_signature("(4),(3),()->(4)")
def quat_integrate(
    q: ArrayLike, omega: ArrayLike, dt: ArrayLike, *, frame: FrameName = "body",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Advance quaternions by ``dt`` under a constant angular velocity.

    ``frame="body"``: ``q Exp(omega dt)``; ``"space"``: ``Exp(omega dt) q``, with
    ``Exp(phi) = (cos(|phi|/2), sin(|phi|/2) phi / |phi|)``: the exact solution
    of :func:`quat_rate`'s equation for constant ``omega`` (no truncation
    error, whatever ``dt``). The result is normalised (so ``|q|`` stays 1 to
    rounding over any number of steps) but its sign is not canonicalised, so
    a trajectory stays continuous.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions, scalar first.
    omega : array_like, shape (..., 3)
        Angular velocities (radians per unit time).
    dt : array_like, shape (...)
        Time steps. ``q``, ``omega`` and ``dt`` broadcast.
    frame : {"body", "space"}, optional
    out : ndarray, shape (..., 4), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        For a zero quaternion.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = eigrot.quat_integrate([1.0, 0, 0, 0], [0.0, 0.0, np.pi], 0.5)  # 90 deg about z
    >>> np.round(q, 12)
    array([0.70710678, 0.        , 0.        , 0.70710678])
    """
    try:
        return _core.quat_integrate(q, omega, dt, _space("quat_integrate", frame), out)
    except _core.LazyArrayInput:
        return defer(quat_integrate, locals())


for _f in (so3_right_jacobian, so3_left_jacobian, so3_right_jacobian_inverse,
           so3_left_jacobian_inverse):
    _f.__doc__ = (_f.__doc__ or "").replace("{so3_notes}", _SO3_NOTES)
del _f
