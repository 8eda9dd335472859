"""Yaw-pitch-roll, DJI gimbal angles and omega-phi-kappa (the chain C_EB = C_En C_nb C_bB)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .. import _core
from .._euler import GIMBAL_ATOL, _check_gimbal
from .._euler import _angles_out as _euler_angles_out
from .._lazy import any_lazy, core_signature, defer
from .._util import flag as _flag
from .._util import radians_in

__all__ = ["ypr_to_opk", "opk_to_ypr", "dji_gimbal_to_ypr"]

Gimbal = Literal["warn", "raise", "ignore"]

_OPK = "omega-phi-kappa (phi = +-90 deg)"
_YPR = "yaw-pitch-roll (pitch = +-90 deg)"


def _angles_out(fn: str, res: tuple[np.ndarray, int, str], gimbal: str, degrees: bool,
                what: str) -> np.ndarray:
    """The kernel's (angles, n_gimbal, first_index) to the result: eigrot's one gimbal
    policy (warn / raise / ignore, warned once per lazy compute), with ``what`` named."""
    return _euler_angles_out(fn, res, gimbal, degrees, None, what)


def _convergence(fn: str, convergence: ArrayLike, lon: ArrayLike | None,
                 lat: ArrayLike | None, crs: object, degrees: bool) -> ArrayLike:
    """The convergence argument, or grid_convergence(lon, lat, crs) when crs is given."""
    if lon is None and lat is None and crs is None:
        return radians_in(convergence, degrees)
    if lon is None or lat is None or crs is None:
        missing = [n for n, v in (("lon", lon), ("lat", lat), ("crs", crs)) if v is None]
        raise ValueError(
            f"{fn}: arguments 'lon', 'lat' and 'crs' go together (the grid convergence is "
            f"computed from them); missing {', '.join(repr(m) for m in missing)}"
        )
    if not (isinstance(convergence, (int, float)) and convergence == 0):
        raise ValueError(
            f"{fn}: give either 'convergence' or 'lon', 'lat' and 'crs', not both"
        )
    from ._geo import grid_convergence

    try:
        g = grid_convergence(lon, lat, crs, degrees=degrees)
    except ValueError as e:  # the same message, naming the function called
        raise ValueError(f"{fn}: {str(e).split(': ', 1)[1]}") from None
    return np.deg2rad(g, out=g) if degrees else g


@core_signature("(3),(),(),()->(3)", args=('ypr', 'convergence', 'lon', 'lat'))
def ypr_to_opk(
    ypr: ArrayLike,
    *,
    convergence: ArrayLike = 0.0,
    camera_to_body: ArrayLike | None = None,
    lon: ArrayLike | None = None,
    lat: ArrayLike | None = None,
    crs: object = None,
    degrees: bool = False,
    gimbal: Gimbal = "warn",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Omega-phi-kappa of a camera from the yaw, pitch and roll of its carrier.

    ``C_EB = C_En C_nb C_bB = R_x(omega) R_y(phi) R_z(kappa)`` (Pix4D's
    definition; :func:`eigrot.opk_to_matrix` of the result is ``C_EB``
    transposed) with ``C_nb = R_z(yaw) R_y(pitch) R_x(roll)`` (body x forward,
    y right, z down, in north-east-down), ``C_bB`` the camera mount (default:
    looking straight down, image top towards the nose) and ``C_En = R_z(gamma)
    S`` (NED to east-north-up, turned by the grid convergence gamma). With
    ``convergence=0`` the world frame is the local east-north-up.

    Computed in C++ as ``R_z(gamma - yaw) R_x(pitch) R_y(roll) (S C_bB)`` (the
    same matrix, since ``S R_z(t) S = R_z(-t)``, ``S R_y(t) S = R_x(t)``,
    ``S R_x(t) S = R_y(t)``), then extracted like :func:`eigrot.matrix_to_opk`.

    Parameters
    ----------
    ypr : array_like, shape (..., 3)
        ``[yaw, pitch, roll]`` in radians (degrees if ``degrees=True``).
    convergence : array_like, shape (...), optional
        Grid convergence gamma at each camera (see :func:`grid_convergence`),
        broadcast against ``ypr``; default 0.
    camera_to_body : array_like, shape (..., 3, 3), optional
        ``C_bB``, the camera's PATB axes (x right, y image top, z backwards)
        in body coordinates, for cameras not looking down: e.g. a forward
        camera ``[[0, 0, -1], [1, 0, 0], [0, -1, 0]]``. Default
        ``[[0, 1, 0], [1, 0, 0], [0, 0, -1]]`` (nadir). Must be a rotation.
    lon, lat, crs : optional
        Instead of ``convergence``: the camera's longitude and latitude (in
        radians, degrees if ``degrees=True``) and a projected CRS; the
        convergence is :func:`grid_convergence` ``(lon, lat, crs)`` (needs
        pyproj).
    degrees : bool, optional
        Angles in and out (``ypr``, ``convergence``, ``lon``, ``lat``) in degrees.
    gimbal : {"warn", "raise", "ignore"}, optional
        At phi = +-90 deg (camera axis horizontal, east or west) only omega +- kappa
        is determined: the policy of :func:`eigrot.matrix_to_opk`.
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)
        ``[omega, phi, kappa]``, omega and kappa in (-pi, pi], phi in [-pi/2, pi/2].

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot.photogrammetry import ypr_to_opk
    >>> np.round(ypr_to_opk([90.0, 0, 0], degrees=True), 12) + 0.0   # nose east: kappa -90
    array([  0.,   0., -90.])
    >>> np.round(ypr_to_opk([0.0, 90, 0], degrees=True), 12) + 0.0   # nose up: omega 90
    array([90.,  0.,  0.])
    >>> np.round(ypr_to_opk([10.0, 0, 0], convergence=-2.0, degrees=True), 12) + 0.0
    array([  0.,   0., -12.])
    """
    if any_lazy(ypr, convergence, lon, lat):  # before any eager pre-processing
        return defer(ypr_to_opk, locals())
    try:
        fn = "ypr_to_opk"
        if degrees is not False:
            _flag(fn, "degrees", degrees)
        _check_gimbal(fn, gimbal)
        conv = _convergence(fn, convergence, lon, lat, crs, degrees)
        res = _core._photo_ypr_to_opk(radians_in(ypr, degrees), conv, camera_to_body,
                                       GIMBAL_ATOL, out)
        if res[1] or degrees:
            return _angles_out(fn, res, gimbal, degrees, _OPK)
        return res[0]
    except _core.LazyArrayInput:
        return defer(ypr_to_opk, locals())


@core_signature("(3),(),(),()->(3)", args=('opk', 'convergence', 'lon', 'lat'), what=_YPR)
def opk_to_ypr(
    opk: ArrayLike,
    *,
    convergence: ArrayLike = 0.0,
    camera_to_body: ArrayLike | None = None,
    lon: ArrayLike | None = None,
    lat: ArrayLike | None = None,
    crs: object = None,
    degrees: bool = False,
    gimbal: Gimbal = "warn",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Yaw, pitch and roll of the carrier from a camera's omega-phi-kappa.

    The inverse of :func:`ypr_to_opk`: ``C_nb = C_En^T C_EB C_bB^T`` as
    Z-Y-X angles, computed as ``R_z(gamma) [R_y(omega) R_x(phi) R_z(-kappa)]
    (S C_bB^T)``: the convergence is added to the yaw (wrapped to (-pi, pi]).

    Parameters
    ----------
    opk : array_like, shape (..., 3)
        ``[omega, phi, kappa]`` in radians (degrees if ``degrees=True``).
    convergence, camera_to_body, lon, lat, crs, degrees, out
        As in :func:`ypr_to_opk`.
    gimbal : {"warn", "raise", "ignore"}, optional
        At pitch = +-90 deg (nose straight up or down) only yaw +- roll is
        determined: the policy of :func:`eigrot.matrix_to_euler` (there roll is 0
        where the split is undetermined).

    Returns
    -------
    ndarray, shape (..., 3)
        ``[yaw, pitch, roll]``, yaw and roll in (-pi, pi], pitch in [-pi/2, pi/2].

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot.photogrammetry import opk_to_ypr, ypr_to_opk
    >>> opk = ypr_to_opk([125.6, 0.1, -3.0], convergence=-2.0, degrees=True)
    >>> np.round(opk_to_ypr(opk, convergence=-2.0, degrees=True), 10).tolist()
    [125.6, 0.1, -3.0]
    """
    if any_lazy(opk, convergence, lon, lat):  # before any eager pre-processing
        return defer(opk_to_ypr, locals())
    try:
        fn = "opk_to_ypr"
        if degrees is not False:
            _flag(fn, "degrees", degrees)
        _check_gimbal(fn, gimbal)
        conv = _convergence(fn, convergence, lon, lat, crs, degrees)
        res = _core._photo_opk_to_ypr(radians_in(opk, degrees), conv, camera_to_body,
                                       GIMBAL_ATOL, out)
        if res[1] or degrees:
            return _angles_out(fn, res, gimbal, degrees, _YPR)
        return res[0]
    except _core.LazyArrayInput:
        return defer(opk_to_ypr, locals())


@core_signature("(),(),()->(3)", what=_YPR)
def dji_gimbal_to_ypr(
    yaw: ArrayLike,
    pitch: ArrayLike,
    roll: ArrayLike,
    *,
    degrees: bool = False,
    gimbal: Gimbal = "warn",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Yaw, pitch and roll of the looking-down chain from DJI's gimbal angles.

    DJI writes the camera attitude into each image's XMP as
    ``drone-dji:GimbalYawDegree``, ``GimbalPitchDegree`` and
    ``GimbalRollDegree``: Z-Y-X angles in north-east-down of a camera frame
    whose zero attitude looks *forward* (x along the optical axis, y right, z
    towards the image bottom):

    ============ ===========================================================
    angle        meaning
    ============ ===========================================================
    yaw          heading of the optical axis (of the image top at nadir),
                 clockwise from true north
    pitch        elevation of the optical axis: 0 at the horizon, -90 at nadir
    roll         turn about the optical axis (+-180 at nadir on some models)
    ============ ===========================================================

    The chain of :func:`ypr_to_opk` has a camera looking *down* at zero
    attitude, so the conversion is the rotation
    ``C_nb = C_nb(dji) R_y(90 deg) = R_z(yaw) R_y(pitch + 90 deg) R_z(roll)``
    re-expressed as Z-Y-X angles. That is "pitch + 90" only for roll 0: nadir
    frames written as pitch -90, roll +-180 come out looking down with yaw +
    180 deg (not up, as adding 90 to the pitch gives).

    Parameters
    ----------
    yaw, pitch, roll : array_like
        DJI's gimbal angles in radians (degrees if ``degrees=True``, as the
        XMP has them); they broadcast against each other.
    degrees : bool, optional
        Angles in and out in degrees.
    gimbal : {"warn", "raise", "ignore"}, optional
        A horizontal frame (DJI pitch 0) is at pitch +90 deg of the chain, its
        gimbal lock (then roll is 0 and the yaw carries the rotation about
        the vertical): the policy of :func:`eigrot.matrix_to_euler`. The angles
        still give the right rotation, and :func:`ypr_to_opk` of them the
        right omega-phi-kappa.
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)
        ``[yaw, pitch, roll]`` of the chain.

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot.photogrammetry import dji_gimbal_to_ypr
    >>> np.round(dji_gimbal_to_ypr(125.6, -89.9, 0.0, degrees=True), 10).tolist()
    [125.6, 0.1, 0.0]
    >>> (np.round(dji_gimbal_to_ypr(30.0, -90.0, 180.0, degrees=True), 10) + 0.0).tolist()
    [-150.0, 0.0, 0.0]
    """
    try:
        fn = "dji_gimbal_to_ypr"
        if degrees is not False:
            _flag(fn, "degrees", degrees)
        _check_gimbal(fn, gimbal)
        res = _core._photo_dji_gimbal_to_ypr(
            radians_in(yaw, degrees), radians_in(pitch, degrees), radians_in(roll, degrees),
            GIMBAL_ATOL, out,
        )
        if res[1] or degrees:
            return _angles_out(fn, res, gimbal, degrees, _YPR)
        return res[0]
    except _core.LazyArrayInput:
        return defer(dji_gimbal_to_ypr, locals())
