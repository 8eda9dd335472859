"""Grid (meridian) convergence of a projected CRS, from pyproj (optional dependency)."""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from types import ModuleType

    from pyproj import Proj

from .._lazy import any_lazy, core_signature, defer
from .._util import flag as _flag

__all__ = ["grid_convergence"]

_INSTALL = 'pip install "eigrot[geo]"'


def _pyproj() -> ModuleType:
    try:
        import pyproj
    except ImportError as e:  # pragma: no cover - exercised with pyproj hidden
        raise ImportError(
            "eigrot.photogrammetry.grid_convergence (and the lon=, lat=, crs= arguments) need "
            f"pyproj, an optional dependency of eigrot: {_INSTALL}"
        ) from e
    mod: ModuleType = pyproj  # (Any to a type checker in an environment without pyproj)
    return mod


@functools.lru_cache(maxsize=32)
def _proj_cached(crs: object) -> Proj:
    return _make_proj(crs)


def _make_proj(crs: object) -> Proj:
    pyproj = _pyproj()
    fn = "grid_convergence"
    try:
        c = pyproj.CRS.from_user_input(crs)
    except (pyproj.exceptions.CRSError, TypeError, ValueError) as e:
        raise ValueError(
            f"{fn}: argument 'crs' must be a projected CRS (an EPSG code such as 'EPSG:32634' "
            f"or 32634, WKT, a PROJ string or a pyproj.CRS), got {crs!r}: {e}"
        ) from None
    if not c.is_projected:
        kind = "geographic" if c.is_geographic else (c.type_name or "not projected")
        raise ValueError(
            f"{fn}: argument 'crs' must be a projected CRS (easting, northing), got a {kind} "
            f"CRS ({c.name}); grid convergence is defined for map projections only"
        )
    proj: Proj = pyproj.Proj(c)
    return proj


def _proj(crs: object) -> Proj:
    try:
        return _proj_cached(crs)
    except TypeError:  # unhashable (a dict of PROJ parameters, ...)
        return _make_proj(crs)


def _real(fn: str, name: str, x: object) -> np.ndarray:
    try:
        a = np.asarray(x)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{fn}: argument '{name}' could not be read as an array: {e}") from None
    if a.dtype.kind not in "biuf":
        raise TypeError(
            f"{fn}: argument '{name}' must hold real numbers, got an array of dtype {a.dtype}"
        )
    return a


@core_signature("(),()->()")
def grid_convergence(
    lon: ArrayLike, lat: ArrayLike, crs: object, *, degrees: bool = False
) -> np.ndarray:
    """Grid (meridian) convergence of a projected CRS at geographic coordinates.

    The angle gamma from grid north to true north, counter-clockwise
    positive, so that true north is the grid direction ``(-sin gamma, cos
    gamma)``: the ``gamma`` of ``C_En = R_z(gamma) S`` in the chain of
    :mod:`eigrot.photogrammetry`. It is pyproj's ``meridian_convergence``:
    for Transverse Mercator (UTM, Gauss-Krueger) ``gamma ~ (lon - lon0)
    sin(lat)`` near the central meridian ``lon0``, positive east of it in the
    northern hemisphere and negative west of it.

    Needs pyproj (``pip install "eigrot[geo]"``).

    Parameters
    ----------
    lon, lat : array_like
        Geodetic longitude and latitude on the CRS's own datum (WGS 84 for
        the EPSG:326xx / 327xx UTM zones), in radians (degrees if
        ``degrees=True``); they broadcast against each other. ``lat`` must
        be in [-90, 90] degrees and ``lon`` finite; NaN gives NaN.
    crs : str, int or pyproj.CRS
        A projected CRS: EPSG code (``"EPSG:32634"`` or ``32634``), WKT,
        PROJ string or anything ``pyproj.CRS.from_user_input`` takes
        (compound CRS with a projected horizontal part too).
    degrees : bool, optional
        ``lon``, ``lat`` and the result are in degrees.

    Returns
    -------
    ndarray
        gamma, with the broadcast shape of ``lon`` and ``lat`` (a 0-d array
        for scalars); float32 when both are float32, float64 otherwise.

    Raises
    ------
    ImportError
        Without pyproj.
    ValueError
        For a latitude outside [-90, 90] degrees, an infinite longitude, an
        unknown CRS or one that is not projected (e.g. EPSG:4326).

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot.photogrammetry import grid_convergence
    >>> g = grid_convergence(18.546, 54.532, "EPSG:32634", degrees=True)
    >>> round(float(g), 4)   # (18.546 - 21) sin(54.532) = -1.9985: the closed form, nearly
    -1.999
    """
    if any_lazy(lon, lat):  # pyproj would compute a dask array whole: chunk by chunk
        return defer(grid_convergence, locals())
    fn = "grid_convergence"
    if degrees is not False:
        _flag(fn, "degrees", degrees)
    lo = _real(fn, "lon", lon)
    la = _real(fn, "lat", lat)
    f32 = all(a.dtype.kind == "f" and a.dtype.itemsize <= 4 for a in (lo, la))
    dt = np.float32 if f32 else np.float64
    try:
        lo, la = np.broadcast_arrays(lo.astype(np.float64), la.astype(np.float64))
    except ValueError:
        raise ValueError(
            f"{fn}: arguments 'lon' and 'lat' do not broadcast: shapes {np.shape(lon)} and "
            f"{np.shape(lat)}"
        ) from None
    if not degrees:
        lo, la = np.rad2deg(lo), np.rad2deg(la)
    bad = ~np.isnan(la) & ~(np.abs(la) <= 90.0)
    if bad.any():
        i = tuple(int(k) for k in np.argwhere(bad)[0])
        unit = "" if degrees else " (radians: |lat| <= pi/2)"
        v = float(la[i] if degrees else np.deg2rad(la[i]))
        unit = "" if degrees else " (|lat| <= pi/2 rad)"
        raise ValueError(
            f"{fn}: argument 'lat' must be a latitude in [-90, 90] degrees{unit}, got {v!r} "
            f"({int(bad.sum())} of {bad.size}, first at index {i})"
        )
    bad = np.isinf(lo)
    if bad.any():
        i = tuple(int(k) for k in np.argwhere(bad)[0])
        raise ValueError(
            f"{fn}: argument 'lon' must be finite, got an infinite longitude "
            f"({int(bad.sum())} of {bad.size}, first at index {i})"
        )
    p = _proj(crs)
    nan = np.isnan(lo) | np.isnan(la)
    if lo.size == 0:
        return np.zeros(lo.shape, dt)
    f = p.get_factors(np.where(nan, 0.0, lo), np.where(nan, 0.0, la), errcheck=False)
    g = np.asarray(f.meridian_convergence, dtype=np.float64).reshape(lo.shape)
    outside = ~nan & ~np.isfinite(g)
    if outside.any():
        i = tuple(int(k) for k in np.argwhere(outside)[0])
        raise ValueError(
            f"{fn}: the point (lon, lat) = ({float(lo[i])!r}, {float(la[i])!r}) degrees is outside "
            f"the domain of argument 'crs' ({p.crs.name}) ({int(outside.sum())} of "
            f"{outside.size}, first at index {i})"
        )
    g = np.where(nan, np.nan, g)
    if not degrees:
        g = np.deg2rad(g)
    return np.asarray(g, dtype=dt)
