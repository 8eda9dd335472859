"""eigrot.io: camera pose files and drone photos' metadata, in one in-memory form.

Readers and writers for Pix4D (external camera parameters text, image geolocation
CSV), Metashape (reference CSV, omega-phi-kappa), COLMAP (``images.txt``) and
OpenSfM / OpenDroneMap (``reconstruction.json``), and a reader of DJI drone photos'
EXIF GPS position and XMP gimbal angles. Every reader returns a :class:`Poses`
(names, positions, world-to-camera rotations as arrays, CRS) and every writer takes
one. The conventions of each format and their sources are in
``eigrot.io._formats``' docstring; the command line over this is ``eigrot``.

Not imported by ``import eigrot``. The text formats need numpy alone; photos need
Pillow and defusedxml, map projections pyproj: ``pip install "eigrot[photo]"``.

Examples
--------
>>> import os, tempfile
>>> from eigrot import io
>>> p = io.Poses.from_opk(["a.jpg"], [[1.0, 2.0, 3.0]], [[0.0, 0.0, 90.0]], degrees=True)
>>> d = tempfile.mkdtemp()
>>> io.write(p, os.path.join(d, "images.txt"), "colmap")
>>> q = io.read(os.path.join(d, "images.txt"))          # format detected
>>> q.opk(degrees=True).round(9) + 0.0
array([[ 0.,  0., 90.]])
"""

from __future__ import annotations

import os

from ._atomic import atomic_open
from ._errors import FormatError, MissingTagsError
from ._formats import READERS, WRITERS, _is_geographic, detect_format
from ._poses import PATB_TO_OPENCV, Poses

__all__ = [
    "Poses",
    "PATB_TO_OPENCV",
    "FormatError",
    "MissingTagsError",
    "READ_FORMATS",
    "WRITE_FORMATS",
    "detect_format",
    "read",
    "write",
    "reproject",
    "read_photos",
    "photos_to_poses",
]

#: Format names :func:`read` accepts ("photos" is a folder or list of JPEG / TIFF files).
READ_FORMATS = (*READERS, "photos")
#: Format names :func:`write` accepts.
WRITE_FORMATS = tuple(WRITERS)


def read(path: str | os.PathLike, format: str | None = None) -> Poses:
    """Read a pose file (``format`` one of :data:`READ_FORMATS`, detected if None)."""
    path = os.fspath(path)
    if format is None:
        format = detect_format(path)
    if format == "photos":
        raise ValueError("eigrot.io.read: photos carry geographic positions and gimbal angles, "
                         "not poses: use read_photos and photos_to_poses (with a CRS)")
    if format not in READERS:
        raise ValueError(f"eigrot.io.read: unknown format {format!r}; expected one of "
                         f"{', '.join(READERS)}")
    return READERS[format](path)


def write(poses: Poses, path: str | os.PathLike, format: str, *, force: bool = False) -> None:
    """Write ``poses`` atomically (nothing or the whole file; no overwrite unless ``force``)."""
    if format not in WRITERS:
        raise ValueError(f"eigrot.io.write: unknown format {format!r}; expected one of "
                         f"{', '.join(WRITERS)}")
    if format in ("pix4d", "colmap", "opensfm") and _is_geographic(poses.crs):
        raise ValueError(f"eigrot.io.write: {format} needs metric positions, got longitude, "
                         f"latitude ({poses.crs}); reproject to a projected CRS first (--crs)")
    with atomic_open(path, force=force) as f:
        WRITERS[format](poses, f)


def __getattr__(name: str):  # the parts that need the photo extra, imported on first use
    if name in ("read_photos", "photos_to_poses", "PhotoMetadata"):
        from . import _photos

        return getattr(_photos, name)
    if name == "reproject":
        from ._reproject import reproject

        return reproject
    raise AttributeError(f"module 'eigrot.io' has no attribute {name!r}")
