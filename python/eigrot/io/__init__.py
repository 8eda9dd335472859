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


def read(path: str | os.PathLike[str], format: str | None = None) -> Poses:
    """Read a pose file into :class:`Poses`.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    format : str, optional
        One of ``pix4d``, ``pix4d-csv``, ``metashape``, ``colmap``, ``opensfm``; detected
        from the content when None (:func:`detect_format`).

    Returns
    -------
    Poses
        Names, camera centres, OpenCV world-to-camera rotations and the file's CRS (None
        when the file does not say).

    Raises
    ------
    FormatError
        Unreadable file, or a line that is not what the format expects (``path:line:
        expected ..., got ...``).
    ValueError
        Unknown format.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "poses.txt"
    >>> _ = f.write_text("imageName X Y Z Omega Phi Kappa\\nIMG_1.JPG 10 20 30 0 0 90\\n")
    >>> p = read(f)
    >>> p.names, p.positions.tolist()
    (['IMG_1.JPG'], [[10.0, 20.0, 30.0]])
    """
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


def write(poses: Poses, path: str | os.PathLike[str], format: str, *,
          force: bool = False) -> None:
    """Write ``poses`` to ``path`` in ``format`` (one of :data:`WRITE_FORMATS`), atomically.

    The file is written to a temporary file beside ``path`` and renamed onto it: a
    failure leaves nothing (or the old file) behind. An existing ``path`` is a
    FileExistsError unless ``force``. Positions are written in ``poses.crs`` as they are
    (see :func:`reproject`); pix4d, colmap and opensfm refuse longitude, latitude.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = Poses.from_opk(["IMG_1.JPG"], [[10.0, 20.0, 30.0]], [[0.0, 0.0, 0.0]])
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "images.txt"
    >>> write(p, f, "colmap")
    >>> f.read_text().splitlines()[-2]    # nadir: 180 deg about x in OpenCV axes; t = -R C
    '1 0.0 1.0 0.0 0.0 -10.0 20.0 30.0 1 IMG_1.JPG'
    """
    if format not in WRITERS:
        raise ValueError(f"eigrot.io.write: unknown format {format!r}; expected one of "
                         f"{', '.join(WRITERS)}")
    if format in ("pix4d", "colmap", "opensfm") and _is_geographic(poses.crs):
        raise ValueError(f"eigrot.io.write: {format} needs metric positions, got longitude, "
                         f"latitude ({poses.crs}); reproject to a projected CRS first (--crs)")
    with atomic_open(path, force=force) as f:
        WRITERS[format](poses, f)


def __getattr__(name: str) -> object:  # the parts needing the photo extra, on first use
    if name in ("read_photos", "photos_to_poses", "PhotoMetadata"):
        from . import _photos

        return getattr(_photos, name)
    if name == "reproject":
        from ._reproject import reproject

        return reproject
    raise AttributeError(f"module 'eigrot.io' has no attribute {name!r}")
