"""Photogrammetry and cameras: drone attitudes, omega-phi-kappa, camera matrices.

Frames (the same in C++, ``<eigrot/photogrammetry.hpp>``, ``<eigrot/camera.hpp>``):

========== ===================================================================
frame      axes
========== ===================================================================
body b     x forward (nose), y right, z down
nav n      north, east, down (NED)
camera B   photogrammetric (PATB): x right, y to the image top, z backwards
           out of the lens (the camera looks along -z)
world E    east, north, up; or a projected CRS's easting, northing, up
========== ===================================================================

The chain, with every matrix mapping vectors of its right-hand frame into its
left-hand one (``v_E = C_EB v_B``)::

    C_nb = R_z(yaw) R_y(pitch) R_x(roll)              yaw-pitch-roll, NED
    C_bB = S                                          camera looking down, image top = nose
    C_En = R_z(gamma) S                               gamma: grid convergence
    C_EB = C_En C_nb C_bB = R_x(omega) R_y(phi) R_z(kappa)   (Pix4D's omega-phi-kappa)

with ``S = [[0, 1, 0], [1, 0, 0], [0, 0, -1]]``. Wolf's object-to-image matrix
:func:`eigrot.opk_to_matrix` is ``C_EB`` transposed, and the world-to-camera
rotation of a pose ``x_cam = R (X - C)`` in the PATB convention
(:func:`opk_to_camera_matrix`).

Functions: :func:`ypr_to_opk`, :func:`opk_to_ypr`, :func:`dji_gimbal_to_ypr`,
:func:`grid_convergence` (needs pyproj: ``pip install "eigrot[geo]"``),
:func:`opk_to_camera_matrix`, :func:`camera_matrix_to_opk`,
:func:`flip_camera_axes`, :func:`camera_center`, :func:`camera_translation`.
All are batched like every eigrot function (any batch shape, numpy
broadcasting, float32 kept, ``out=``), in C++ except the map projection.

Worked example (Pix4D community, "Kappa, omega, phi angles - working example"):
a DJI image with GimbalYaw 125.60, GimbalPitch -89.90, GimbalRoll 0.00 deg at
54 deg 31' 54.39" N, 18 deg 32' 47.40" E, in UTM zone 34N (EPSG:32634):

>>> import numpy as np
>>> from eigrot import photogrammetry as pg
>>> ypr = pg.dji_gimbal_to_ypr(125.60, -89.90, 0.0, degrees=True)
>>> lat = 54 + 31 / 60 + 54.39 / 3600
>>> lon = 18 + 32 / 60 + 47.40 / 3600
>>> opk = pg.ypr_to_opk(ypr, lon=lon, lat=lat, crs="EPSG:32634", degrees=True)
>>> np.round(opk, 5).tolist()
[-0.06101, -0.07923, -127.59868]

(Pix4D gives omega -0.06101, phi -0.07923, kappa -127.59868 degrees. The
grid convergence there, from pyproj, is -1.99864 degrees: kappa ~ gamma - yaw.)
"""

from __future__ import annotations

from ._camera import (
    camera_center,
    camera_matrix_to_opk,
    camera_translation,
    flip_camera_axes,
    opk_to_camera_matrix,
)
from ._chain import dji_gimbal_to_ypr, opk_to_ypr, ypr_to_opk
from ._geo import grid_convergence

__all__ = [
    "camera_center",
    "camera_matrix_to_opk",
    "camera_translation",
    "dji_gimbal_to_ypr",
    "flip_camera_axes",
    "grid_convergence",
    "opk_to_camera_matrix",
    "opk_to_ypr",
    "ypr_to_opk",
]
