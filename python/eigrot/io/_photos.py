"""Drone photos' metadata: EXIF GPS position and DJI's XMP gimbal and flight angles.

Only the metadata is read, never the pixels: Pillow's ``Image.open`` parses the
file's header segments (JPEG APP1 EXIF and XMP, TIFF tags) lazily and
``getexif()`` does not decode the image.

Tags (sources: the EXIF 2.3 standard, CIPA DC-008, for the GPS IFD; DJI's XMP
namespace ``http://www.dji.com/drone-dji/1.0/`` as DJI's drones write it):

* position: GPS IFD ``GPSLatitude`` / ``GPSLatitudeRef`` (N/S),
  ``GPSLongitude`` / ``GPSLongitudeRef`` (E/W), degrees-minutes-seconds
  rationals; ``GPSAltitude`` (metres) with ``GPSAltitudeRef`` (1 = below sea
  level), else DJI's ``drone-dji:AbsoluteAltitude``;
* camera attitude: ``drone-dji:GimbalYawDegree``, ``GimbalPitchDegree`` (-90 at
  nadir), ``GimbalRollDegree``: DJI's Z-Y-X angles in NED of a camera whose zero
  attitude looks forward (converted by
  ``eigrot.photogrammetry.dji_gimbal_to_ypr``);
* aircraft attitude (kept, not used for the camera): ``FlightYawDegree``,
  ``FlightPitchDegree``, ``FlightRollDegree``.

The XMP packet is parsed with defusedxml (no entity expansion, no external
entities); the angles may be attributes of ``rdf:Description`` (DJI's way) or
child elements.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, SupportsFloat

import numpy as np

from ._errors import FormatError, MissingTagsError, require
from ._poses import Poses

if TYPE_CHECKING:
    from typing import Optional

    from typing_extensions import TypeAlias

    #: read_photo's result: (lon, lat, alt) or None, gimbal angles or None, flight
    #: angles (NaN where absent), what is missing.
    _PhotoTags: TypeAlias = tuple[Optional[list[float]], Optional[list[float]], list[float], str]

__all__ = ["PhotoMetadata", "read_photo", "read_photos", "photos_to_poses", "find_photos"]

PHOTO_EXTENSIONS = (".jpg", ".jpeg", ".tif", ".tiff")
_DJI_NS = "http://www.dji.com/drone-dji/1.0/"
_GIMBAL = ("GimbalYawDegree", "GimbalPitchDegree", "GimbalRollDegree")
_FLIGHT = ("FlightYawDegree", "FlightPitchDegree", "FlightRollDegree")
_GPS_IFD = 0x8825
_XMP_TIFF_TAG = 700


@dataclass
class PhotoMetadata:
    """What the photos say, as arrays (one row per photo that has all tags).

    ``names`` (file names), ``paths``, ``lonlat_alt`` ``(N, 3)`` (degrees east,
    degrees north, metres), ``gimbal`` ``(N, 3)`` (DJI yaw, pitch, roll in
    degrees), ``flight`` ``(N, 3)`` (degrees; NaN where absent), and ``missing``:
    ``(path, what is missing)`` for each photo left out.
    """

    names: list[str]
    paths: list[str]
    lonlat_alt: np.ndarray
    gimbal: np.ndarray
    flight: np.ndarray
    missing: list[tuple[str, str]] = field(default_factory=list)


def find_photos(inputs: Iterable[str]) -> list[str]:
    """The photo files of ``inputs`` (files as given; folders: their JPEG / TIFF files, sorted)."""
    out: list[str] = []
    for p in inputs:
        p = os.fspath(p)
        if os.path.isdir(p):
            with os.scandir(p) as it:
                found = sorted(e.path for e in it
                               if e.is_file() and e.name.lower().endswith(PHOTO_EXTENSIONS))
            out.extend(found)
        elif os.path.exists(p):
            out.append(p)
        else:
            raise FormatError(p, "no such file or folder")
    return out


def _dms(value: Iterable[SupportsFloat], ref: object, path: str, what: str) -> float:
    try:
        d, m, s = (float(v) for v in value)
    except (TypeError, ValueError, ZeroDivisionError):
        raise FormatError(path, f"EXIF {what}: expected degrees, minutes, seconds, got "
                          f"{value!r}") from None
    deg = d + m / 60.0 + s / 3600.0
    if isinstance(ref, bytes):
        ref = ref.decode("ascii", "replace")
    return -deg if str(ref).strip().upper() in ("S", "W") else deg


def _xmp_angles(packet: bytes, path: str) -> dict[str, float]:
    ET = require("defusedxml.ElementTree", "reading DJI XMP tags")
    try:
        root = ET.fromstring(packet.strip(b"\x00 \n\r\t"))
    except Exception as e:  # ParseError, or defusedxml's refusal of entities
        raise FormatError(path, f"unreadable XMP packet ({type(e).__name__}: {e})") from None
    wanted = set(_GIMBAL + _FLIGHT + ("AbsoluteAltitude",))
    found: dict[str, float] = {}
    for el in root.iter():
        for key, val in el.attrib.items():
            if key.startswith("{" + _DJI_NS + "}"):
                local = key[len(_DJI_NS) + 2:]
                if local in wanted:
                    found[local] = _angle(val, path, local)
        if el.tag.startswith("{" + _DJI_NS + "}"):
            local = el.tag[len(_DJI_NS) + 2:]
            if local in wanted and el.text is not None:
                found[local] = _angle(el.text, path, local)
    return found


def _angle(text: str, path: str, tag: str) -> float:
    try:
        return float(text.strip())
    except ValueError:
        raise FormatError(path, f"XMP drone-dji:{tag}: expected a number of degrees, got "
                          f"{text!r}") from None


def read_photo(path: str) -> _PhotoTags:
    """``(lon, lat, alt) or None, gimbal angles or None, flight angles (NaN if absent), why``.

    Raises FormatError for a file that is not a readable image or whose tags are garbled.
    """
    Image = require("PIL.Image", "reading photos")
    try:
        im = Image.open(path, formats=("JPEG", "TIFF"))
    except (OSError, SyntaxError, ValueError) as e:  # UnidentifiedImageError is an OSError
        raise FormatError(path, f"cannot read as a photo ({type(e).__name__}: {e})") from None
    with im:
        try:
            exif = im.getexif()
            gps = exif.get_ifd(_GPS_IFD)
        except Exception as e:
            raise FormatError(path, f"unreadable EXIF ({type(e).__name__}: {e})") from None
        xmp = im.info.get("xmp")
        if xmp is None and hasattr(im, "tag_v2"):
            xmp = im.tag_v2.get(_XMP_TIFF_TAG)
    if isinstance(xmp, str):
        xmp = xmp.encode("utf-8")
    missing: list[str] = []
    fix = False  # a usable EXIF latitude and longitude
    lat = lon = math.nan
    alt: float | None = None
    if 2 in gps and 4 in gps:
        lat = _dms(gps[2], gps.get(1, "N"), path, "GPSLatitude")
        lon = _dms(gps[4], gps.get(3, "E"), path, "GPSLongitude")
        if 6 in gps:
            try:
                alt = float(gps[6])
            except (TypeError, ValueError, ZeroDivisionError):
                raise FormatError(path, f"EXIF GPSAltitude: expected metres, got "
                                  f"{gps[6]!r}") from None
            ref = gps.get(5, 0)
            if (ref[0] if isinstance(ref, bytes) and ref else ref) == 1:
                alt = -alt
        if not (math.isfinite(lat) and math.isfinite(lon)):  # e.g. 0/0 rationals: no fix
            missing.append("valid EXIF GPS position (not a number)")
        elif abs(lat) > 90 or abs(lon) > 180:
            raise FormatError(path, "EXIF GPS position: expected latitude in [-90, 90] and "
                              f"longitude in [-180, 180] degrees, got {lat!r}, {lon!r}")
        else:
            fix = True
    else:
        missing.append("EXIF GPSLatitude/GPSLongitude")
    angles = _xmp_angles(xmp, path) if xmp else {}
    if fix and alt is None:  # no EXIF altitude: DJI's XMP has it too
        alt = angles.get("AbsoluteAltitude", float("nan"))
        if not math.isfinite(alt):
            missing.append("EXIF GPSAltitude (nor XMP drone-dji:AbsoluteAltitude)")
    gimbal = [angles[k] for k in _GIMBAL] if all(k in angles for k in _GIMBAL) else None
    if gimbal is None:
        missing.append("XMP drone-dji:GimbalYaw/Pitch/RollDegree")
    flight = [angles.get(k, float("nan")) for k in _FLIGHT]
    pos = None
    if fix and alt is not None:
        if math.isfinite(alt):
            pos = [lon, lat, alt]
        elif not any(m.startswith("EXIF GPSAltitude") for m in missing):
            missing.append("valid EXIF GPSAltitude (not a number)")
    return pos, gimbal, flight, ", ".join(missing)


def _read_chunk(paths: list[str]) -> list[_PhotoTags]:
    return [read_photo(p) for p in paths]


def _default_workers(n: int) -> int:
    if n < 1000:  # a pool's start-up (importing Pillow per process) is not worth it
        return 1
    return max(1, min(8, os.cpu_count() or 1))


def read_photos(paths: Sequence[str], *,
                progress: Callable[[Iterable[_PhotoTags]], Iterable[_PhotoTags]] | None = None,
                workers: int | None = None) -> PhotoMetadata:
    """Read the metadata of ``paths``; photos lacking tags go to ``missing`` (not an error).

    ``progress`` wraps the iteration over the photos (e.g. ``tqdm.tqdm``); unreadable
    files raise FormatError (the first in ``paths`` order). ``workers`` processes parse
    the files (default: one for fewer than 1000 photos, else up to 8, one per core):
    the parsing is Python code in Pillow and defusedxml, so processes, not threads.
    """
    paths = [os.fspath(p) for p in paths]
    nw = _default_workers(len(paths)) if workers is None else max(1, int(workers))
    pool = None
    if nw > 1:
        import concurrent.futures
        import itertools

        size = max(16, min(256, len(paths) // (nw * 8) or 1))
        chunks = [paths[i:i + size] for i in range(0, len(paths), size)]
        pool = concurrent.futures.ProcessPoolExecutor(nw)
        results: Iterable[_PhotoTags] = itertools.chain.from_iterable(
            pool.map(_read_chunk, chunks))
    else:
        results = map(read_photo, paths)
    it = progress(results) if progress is not None else results
    names, kept, pos, gim, fl, missing = [], [], [], [], [], []
    try:
        for i, (xyz, g, f, why) in enumerate(it):  # to the end: a progress bar completes
            p = paths[i]
            if xyz is None or g is None:
                missing.append((p, "no " + why))
                continue
            names.append(os.path.basename(p))
            kept.append(p)
            pos.append(xyz)
            gim.append(g)
            fl.append(f)
    finally:
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
    return PhotoMetadata(names, kept, np.asarray(pos, dtype=np.float64).reshape(-1, 3),
                         np.asarray(gim, dtype=np.float64).reshape(-1, 3),
                         np.asarray(fl, dtype=np.float64).reshape(-1, 3), missing)


def photos_to_poses(meta: PhotoMetadata, crs: str, *, skip_missing: bool = False) -> Poses:
    """Poses in the projected ``crs``: positions projected, DJI gimbal angles to omega-phi-kappa.

    Per photo: ``ypr = dji_gimbal_to_ypr(gimbal)``, ``gamma = grid_convergence(lon, lat,
    crs)``, ``opk = ypr_to_opk(ypr, convergence=gamma)`` (eigrot.photogrammetry, batched),
    and the position projected with pyproj (``always_xy``: easting, northing; the height
    passes through). Photos in ``meta.missing`` raise MissingTagsError unless
    ``skip_missing``.
    """
    if meta.missing and not skip_missing:
        raise MissingTagsError(meta.missing)
    from ._reproject import transformer

    lon, lat, alt = meta.lonlat_alt.T
    tr = transformer("EPSG:4326", crs)
    if len(meta.names):
        e, n = tr.transform(lon, lat)
        e, n = np.asarray(e, dtype=np.float64), np.asarray(n, dtype=np.float64)
        opk = _gimbal_to_opk(meta.gimbal, lon, lat, crs)
    else:
        e = n = np.empty(0)
        opk = np.empty((0, 3))
    positions = np.stack([e, n, alt], axis=-1)
    return Poses.from_opk(meta.names, positions, opk, degrees=False, crs=crs,
                          extras={"photo_path": list(meta.paths),
                                  "dji_flight_ypr_degrees": meta.flight.tolist()})


def _gimbal_to_opk(gimbal_deg: np.ndarray, lon: np.ndarray, lat: np.ndarray, crs: str
                   ) -> np.ndarray:
    """Omega-phi-kappa (radians) of DJI gimbal angles (degrees) at (lon, lat) in ``crs``.

    The intermediate yaw-pitch-roll of a camera looking at the horizon (DJI gimbal pitch
    0) sits at pitch 90, where ZYX angles lock: the rotation is still exact there, so that
    step does not warn; the omega-phi-kappa written out do (matrix_to_opk's policy).
    """
    from eigrot import photogrammetry as pg

    g = np.radians(gimbal_deg)
    ypr = pg.dji_gimbal_to_ypr(g[:, 0], g[:, 1], g[:, 2], gimbal="ignore")
    gamma = np.radians(pg.grid_convergence(lon, lat, crs, degrees=True))  # lon, lat: degrees
    return pg.ypr_to_opk(ypr, convergence=gamma)
