"""Camera rotations and poses: omega-phi-kappa to world-to-camera matrices, the
PATB / OpenCV axis flip, projection centres and translations.

A pose is ``x_cam = R (X - C) = R X + t``: ``R`` the world-to-camera rotation,
``C`` the projection centre in world coordinates, ``t = -R C``.

=========== ===== ========= ========================= ==============================
convention  x     y         z                         used by
=========== ===== ========= ========================= ==============================
``patb``    right image top backwards (out of lens)   PATB, Pix4D, Metashape and
                                                      Wolf's omega-phi-kappa, OpenGL,
                                                      Blender, NeRF transforms
``opencv``  right image     forwards (viewing         OpenCV, COLMAP, OpenSfM,
                  bottom    direction)                OpenDroneMap, OpenMVG
=========== ===== ========= ========================= ==============================

The two differ by ``F = diag(1, -1, -1)``: ``R_opencv = F R_patb`` for
world-to-camera rotations (:func:`flip_camera_axes`), ``R_patb^T F`` for
camera-to-world ones. Wolf's object-to-image matrix :func:`eigrot.opk_to_matrix`
is the ``patb`` world-to-camera rotation.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .. import _core
from .._euler import GIMBAL_ATOL, _check_gimbal
from .._lazy import core_signature, defer
from .._util import flag as _flag
from .._util import radians_in
from ._chain import _OPK, _angles_out

__all__ = [
    "opk_to_camera_matrix",
    "camera_matrix_to_opk",
    "flip_camera_axes",
    "camera_center",
    "camera_translation",
]

Convention = Literal["opencv", "patb"]
Gimbal = Literal["warn", "raise", "ignore"]


@core_signature("(3)->(3,3)")
def opk_to_camera_matrix(
    opk: ArrayLike,
    *,
    convention: Convention = "opencv",
    degrees: bool = False,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """World-to-camera rotations ``R`` (``x_cam = R (X - C)``) of omega-phi-kappa.

    ================ ============================ ==================================
    ``convention``   camera axes                  ``R`` as stored by
    ================ ============================ ==================================
    ``"opencv"``     x right, y down, z forwards  OpenCV, COLMAP (``images.txt``),
                                                  OpenSfM, OpenDroneMap, OpenMVG
    ``"patb"``       x right, y up, z backwards   PATB, Pix4D / Metashape / Wolf's
                                                  omega-phi-kappa, OpenGL, Blender
    ================ ============================ ==================================

    ``patb``: Wolf's object-to-image matrix ``opk_to_matrix(opk)``;
    ``opencv``: ``F opk_to_matrix(opk)`` with ``F = diag(1, -1, -1)``
    (:func:`flip_camera_axes`).

    Parameters
    ----------
    opk : array_like, shape (..., 3)
        ``[omega, phi, kappa]`` in radians (degrees if ``degrees=True``).
    convention : {"opencv", "patb"}, optional
        The camera axes of the result; default ``"opencv"``.
    degrees : bool, optional
        ``opk`` is in degrees.
    out : ndarray, shape (..., 3, 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot.photogrammetry import opk_to_camera_matrix
    >>> opk_to_camera_matrix([0.0, 0, 0]) + 0.0     # nadir camera, image top north
    array([[ 1.,  0.,  0.],
           [ 0., -1.,  0.],
           [ 0.,  0., -1.]])
    >>> R = opk_to_camera_matrix([0.0, 0, 0])
    >>> (R @ [0, 0, -1.0]).tolist()   # the ground below: straight ahead (+z) for OpenCV
    [0.0, 0.0, 1.0]
    """
    try:
        fn = "opk_to_camera_matrix"
        if degrees is not False:
            _flag(fn, "degrees", degrees)
        return _core._photo_opk_to_camera_matrix(radians_in(opk, degrees), convention, out)
    except _core.LazyArrayInput:
        return defer(opk_to_camera_matrix, locals())


@core_signature("(3,3)->(3)")
def camera_matrix_to_opk(
    R: ArrayLike,
    *,
    convention: Convention = "opencv",
    degrees: bool = False,
    gimbal: Gimbal = "warn",
    check: bool = True,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Omega-phi-kappa of world-to-camera rotations (the inverse of
    :func:`opk_to_camera_matrix`).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        World-to-camera rotations in the axes of ``convention``.
    convention : {"opencv", "patb"}, optional
        Camera axes of ``R``; default ``"opencv"``.
    degrees : bool, optional
        Return degrees.
    gimbal : {"warn", "raise", "ignore"}, optional
        At phi = +-90 deg: the policy of :func:`eigrot.matrix_to_opk`.
    check : bool, optional
        Refuse (``ValueError``) matrices that are clearly no rotation
        (deviation above 1e-4, as :func:`eigrot.matrix_to_opk`).
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)
        ``[omega, phi, kappa]``.

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot.photogrammetry import camera_matrix_to_opk, opk_to_camera_matrix
    >>> R = opk_to_camera_matrix([1.0, -2.0, 30.0], degrees=True)
    >>> np.round(camera_matrix_to_opk(R, degrees=True), 10)
    array([ 1., -2., 30.])
    """
    try:
        fn = "camera_matrix_to_opk"
        if degrees is not False:
            _flag(fn, "degrees", degrees)
        _check_gimbal(fn, gimbal)
        res = _core._photo_camera_matrix_to_opk(R, convention, check, GIMBAL_ATOL, out)
        if res[1] or degrees:
            return _angles_out(fn, res, gimbal, degrees, _OPK)
        return res[0]
    except _core.LazyArrayInput:
        return defer(camera_matrix_to_opk, locals())


@core_signature("(3,3)->(3,3)")
def flip_camera_axes(
    R: ArrayLike, *, camera_to_world: bool = False, out: np.ndarray | None = None
) -> np.ndarray:
    """Swap camera axes between PATB / OpenGL / Blender and OpenCV / COLMAP / OpenSfM.

    =========================== ===== ========== ==========
    camera axes                 x     y          z
    =========================== ===== ========== ==========
    PATB, OpenGL, Blender, NeRF right up (top)   backwards
    OpenCV, COLMAP, OpenSfM     right down       forwards
    =========================== ===== ========== ==========

    The flip is ``F = diag(1, -1, -1)``, a half turn about the camera's x
    axis (its own inverse, so one function serves both directions):
    world-to-camera rotations become ``F R`` (rows 1 and 2 negated),
    camera-to-world rotations (``camera_to_world=True``: camera poses as
    Blender's ``matrix_world`` or a NeRF ``transform_matrix`` hold them)
    ``R F`` (columns 1 and 2 negated). A translation ``t`` of ``x_cam = R X +
    t`` flips as ``F t``; the centre ``C`` does not change.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotations (any; the flip is exact).
    camera_to_world : bool, optional
        ``R`` maps camera to world coordinates (default: world to camera).
    out : ndarray, shape (..., 3, 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot.photogrammetry import flip_camera_axes
    >>> flip_camera_axes(np.eye(3)) + 0.0
    array([[ 1.,  0.,  0.],
           [ 0., -1.,  0.],
           [ 0.,  0., -1.]])
    """
    try:
        return _core._photo_flip_camera_axes(R, camera_to_world, out)
    except _core.LazyArrayInput:
        return defer(flip_camera_axes, locals())


@core_signature("(3,3),(3)->(3)")
def camera_center(
    R: ArrayLike, t: ArrayLike, *, check: bool = True, out: np.ndarray | None = None
) -> np.ndarray:
    """Projection centre ``C = -R^T t`` of the pose ``x_cam = R X + t``.

    Independent of the camera convention (``C`` is where ``x_cam = 0``):
    COLMAP's ``images.txt`` (``R`` from ``QW QX QY QZ``, ``t = TX TY TZ``) gives
    the centre this way.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        World-to-camera rotations.
    t : array_like, shape (..., 3)
        Translations; broadcast against ``R``.
    check : bool, optional
        Refuse matrices that are clearly no rotation (``R^T`` is their inverse only
        for rotations).
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot.photogrammetry import camera_center, camera_translation
    >>> R = np.diag([1.0, -1.0, -1.0])
    >>> camera_center(R, camera_translation(R, [500.0, 200.0, 120.0]))
    array([500., 200., 120.])
    """
    try:
        return _core._photo_camera_center(R, t, check, out)
    except _core.LazyArrayInput:
        return defer(camera_center, locals())


@core_signature("(3,3),(3)->(3)")
def camera_translation(
    R: ArrayLike, C: ArrayLike, *, check: bool = True, out: np.ndarray | None = None
) -> np.ndarray:
    """Translation ``t = -R C`` of the pose ``x_cam = R (X - C) = R X + t``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        World-to-camera rotations.
    C : array_like, shape (..., 3)
        Projection centres in world coordinates; broadcast against ``R``.
    check : bool, optional
        Refuse matrices that are clearly no rotation.
    out : ndarray, shape (..., 3), optional
        Array to write the result into.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot.photogrammetry import camera_translation
    >>> camera_translation(np.eye(3), [1.0, 2.0, 3.0])
    array([-1., -2., -3.])
    """
    try:
        return _core._photo_camera_translation(R, C, check, out)
    except _core.LazyArrayInput:
        return defer(camera_translation, locals())
