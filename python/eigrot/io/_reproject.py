"""Poses from one CRS to another: positions by pyproj, rotations by the local axes' turn.

A world-to-camera rotation ``R_A`` in CRS A (axes east, north, up of A's grid at the
camera) becomes ``R_B = R_A Q^T`` in CRS B, with ``Q`` the rotation that takes A's
local axes to B's at the camera: the polar (nearest-rotation) factor of the
Jacobian ``J = d X_B / d X_A``, taken by central differences of pyproj's transform
(1 m, or 1e-5 degree for a geographic CRS). For two conformal map projections ``J``
is a turn about the vertical by the difference of their grid convergences times
the scale factors (horizontal, and 1 vertically); for a geographic CRS the axes
are the local east, north, up (J's rows or columns are orthogonal, of different
lengths). In both cases ``J = Q D`` or ``D Q`` with D diagonal and positive, and
the polar factor is exactly Q. ``eigrot.orthonormalize`` does the polar factor for all
cameras in one call.
"""

from __future__ import annotations

import numpy as np

import eigrot

from ._errors import require
from ._poses import Poses

__all__ = ["check_crs", "transformer", "reproject"]


def check_crs(crs: str):
    """A pyproj CRS for ``crs`` (EPSG code, WKT, PROJ string) or ValueError saying it is unknown."""
    pyproj = require("pyproj", "map projections (--crs)")
    try:
        return pyproj.CRS.from_user_input(crs)
    except pyproj.exceptions.CRSError as e:
        raise ValueError(f"unknown CRS {crs!r} ({str(e).splitlines()[0]})") from None


def transformer(src: str, dst: str):
    """pyproj Transformer from ``src`` to ``dst`` in x = east / longitude, y = north order."""
    pyproj = require("pyproj", "map projections (--crs)")
    a, b = check_crs(src), check_crs(dst)
    return pyproj.Transformer.from_crs(a, b, always_xy=True)


def reproject(poses: Poses, crs: str) -> Poses:
    """``poses`` with positions and rotations expressed in ``crs`` (needs ``poses.crs``)."""
    if poses.crs is None:
        raise ValueError("reproject: the poses have no CRS (the file did not say); give the "
                         "input's CRS")
    src = check_crs(poses.crs)
    dst = check_crs(crs)
    if src == dst:
        return Poses(poses.names, poses.positions, poses.rotations, crs, dict(poses.extras))
    tr = transformer(poses.crs, crs)
    n = len(poses)
    if n == 0:
        return Poses([], [], [], crs, dict(poses.extras))
    X = poses.positions
    h = np.array([1e-5, 1e-5, 1.0]) if src.is_geographic else np.ones(3)
    # 7 points per camera: the centre, then +-h along each axis (one pyproj call)
    pts = np.repeat(X[None], 7, axis=0)
    for k in range(3):
        pts[1 + 2 * k, :, k] += h[k]
        pts[2 + 2 * k, :, k] -= h[k]
    flat = pts.reshape(-1, 3)
    out = np.stack([np.asarray(c, dtype=np.float64)
                    for c in tr.transform(flat[:, 0], flat[:, 1], flat[:, 2])], axis=-1)
    out = out.reshape(7, n, 3)
    if not np.all(np.isfinite(out[:, np.isfinite(X).all(axis=1)])):
        raise ValueError(f"reproject: some positions cannot be expressed in {crs!r} "
                         "(outside the projection's area?)")
    J = np.stack([(out[1 + 2 * k] - out[2 + 2 * k]) / (2 * h[k]) for k in range(3)],
                 axis=-1)  # J[n, :, k] = d X_B / d X_A[k]
    Q = eigrot.orthonormalize(J)
    R = np.einsum("nij,nkj->nik", poses.rotations, Q)
    return Poses(poses.names, out[0], R, crs, dict(poses.extras))
