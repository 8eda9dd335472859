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

import re
from typing import TYPE_CHECKING, Callable

import numpy as np

import eigrot

from ._errors import require
from ._poses import Poses

if TYPE_CHECKING:
    from pyproj import CRS, Transformer

    #: ``f(x, y, z) -> (x, y, z)``: coordinates from one CRS to another (arrays).
    _XYZ = Callable[[np.ndarray, np.ndarray, np.ndarray],
                    tuple[np.ndarray, np.ndarray, np.ndarray]]

__all__ = ["check_crs", "transformer", "reproject", "topocentric_crs"]

_TOPO_RE = re.compile(r"^\+proj=topocentric \+lat_0=(\S+) \+lon_0=(\S+) \+h_0=(\S+) "
                      r"\+ellps=WGS84$")


def topocentric_crs(lat: float, lon: float, alt: float) -> str:
    """The CRS tag of a local east-north-up frame at (lat, lon, alt) on WGS84 (OpenSfM's).

    OpenSfM and OpenDroneMap keep their reconstructions in this frame, at the
    ``reference_lla`` of reconstruction.json; PROJ's ``topocentric`` conversion from
    geocentric (ECEF) coordinates is the same frame.
    """
    return (f"+proj=topocentric +lat_0={float(lat)!r} +lon_0={float(lon)!r} "
            f"+h_0={float(alt)!r} +ellps=WGS84")


def _topo_pipeline(crs: str) -> Transformer | None:
    """pyproj Transformer from EPSG:4979 degrees to the topocentric frame ``crs``, or None."""
    m = _TOPO_RE.match(crs.strip())
    if m is None:
        return None
    pyproj = require("pyproj", "map projections (--crs)")
    lat, lon, h = m.groups()
    t: Transformer = pyproj.Transformer.from_pipeline(
        "+proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad "
        f"+step +proj=cart +ellps=WGS84 +step +proj=topocentric +ellps=WGS84 +lat_0={lat} "
        f"+lon_0={lon} +h_0={h}")
    return t


def check_crs(crs: str) -> CRS | None:
    """A pyproj CRS for ``crs`` (EPSG code, WKT, PROJ string) or ValueError saying it is unknown.

    A topocentric frame (:func:`topocentric_crs`) gives None (it is not a pyproj CRS).
    """
    pyproj = require("pyproj", "map projections (--crs)")
    if _TOPO_RE.match(crs.strip()):
        return None
    try:
        c: CRS = pyproj.CRS.from_user_input(crs)
    except pyproj.exceptions.CRSError as e:
        raise ValueError(f"unknown CRS {crs!r} ({str(e).splitlines()[0]})") from None
    return c


def transformer(src: str, dst: str) -> Transformer:
    """pyproj Transformer from ``src`` to ``dst`` in x = east / longitude, y = north order."""
    pyproj = require("pyproj", "map projections (--crs)")
    a, b = check_crs(src), check_crs(dst)
    t: Transformer = pyproj.Transformer.from_crs(a, b, always_xy=True)
    return t


def _transform_fn(src: str, dst: str) -> _XYZ:
    """``f(x, y, z) -> (x, y, z)`` from ``src`` to ``dst``; topocentric frames via EPSG:4979."""
    ts, td = _topo_pipeline(src), _topo_pipeline(dst)
    if ts is None and td is None:
        direct: _XYZ = transformer(src, dst).transform
        return direct
    steps: list[_XYZ] = []
    if ts is not None:
        steps.append(lambda x, y, z: ts.transform(x, y, z, direction="INVERSE"))
        if td is None:
            steps.append(transformer("EPSG:4979", dst).transform)
    else:
        steps.append(transformer(src, "EPSG:4979").transform)
    if td is not None:
        steps.append(td.transform)

    def f(x: np.ndarray, y: np.ndarray, z: np.ndarray
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        for step in steps:
            x, y, z = step(x, y, z)
        return x, y, z

    return f


def reproject(poses: Poses, crs: str) -> Poses:
    """``poses`` with positions and rotations expressed in ``crs`` (needs ``poses.crs``).

    Positions by pyproj; each world-to-camera rotation turned by the polar factor of
    the local Jacobian (module docstring), all cameras in one call.

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot.io import Poses
    >>> p = Poses.from_opk(["a"], [[18.5465, 54.531775, 100.0]], [[0.0, 0.0, 0.0]],
    ...                    crs="EPSG:4326")          # nadir, image top to true north
    >>> q = reproject(p, "EPSG:32634")
    >>> np.round(q.opk(degrees=True), 4) + 0.0       # kappa = the meridian convergence
    array([[ 0.    ,  0.    , -1.9986]])
    """
    if poses.crs is None:
        raise ValueError("reproject: the poses have no CRS (the file did not say); give the "
                         "input's CRS")
    src = check_crs(poses.crs)
    dst = check_crs(crs)
    if (src is not None and src == dst) or poses.crs.strip() == crs.strip():
        return Poses(poses.names, poses.positions, poses.rotations, crs, dict(poses.extras))
    fn = _transform_fn(poses.crs, crs)
    n = len(poses)
    if n == 0:
        return Poses([], np.empty((0, 3)), np.empty((0, 3, 3)), crs, dict(poses.extras))
    X = poses.positions
    h = np.array([1e-5, 1e-5, 1.0]) if src is not None and src.is_geographic else np.ones(3)
    # 7 points per camera: the centre, then +-h along each axis (one pyproj call)
    pts = np.repeat(X[None], 7, axis=0)
    for k in range(3):
        pts[1 + 2 * k, :, k] += h[k]
        pts[2 + 2 * k, :, k] -= h[k]
    flat = pts.reshape(-1, 3)
    out = np.stack([np.asarray(c, dtype=np.float64)
                    for c in fn(flat[:, 0], flat[:, 1], flat[:, 2])], axis=-1)
    out = out.reshape(7, n, 3)
    if not np.all(np.isfinite(out[:, np.isfinite(X).all(axis=1)])):
        raise ValueError(f"reproject: some positions cannot be expressed in {crs!r} "
                         "(outside the projection's area?)")
    J = np.stack([(out[1 + 2 * k] - out[2 + 2 * k]) / (2 * h[k]) for k in range(3)],
                 axis=-1)  # J[n, :, k] = d X_B / d X_A[k]
    Q = eigrot.orthonormalize(J)
    R = np.einsum("nij,nkj->nik", poses.rotations, Q)
    return Poses(poses.names, out[0], R, crs, dict(poses.extras))
