"""Readers and writers of pose files; each format's convention and its source.

Every reader returns a :class:`~eigrot.io.Poses` and every writer takes one, so
any reader feeds any writer. Rotations go through eigrot's batched kernels
(one call per file, no loop per photo for the maths).

========== ============================================ =====================================
name       file                                         rotation as written
========== ============================================ =====================================
pix4d      Pix4D "calibrated external camera            omega, phi, kappa (degrees),
           parameters" text: ``imageName X Y Z Omega    ``C_EB = R_x(w) R_y(p) R_z(k)``
           Phi Kappa``, blank-separated, one header     (camera-to-world, PATB camera axes)
pix4d-csv  Pix4D image geolocation and orientation      omega, phi, kappa (degrees), as pix4d
           CSV: ``imagename,X,Y,Z,omega,phi,kappa``
           (+ optional horizontal, vertical accuracy)
metashape  Metashape reference CSV (``#Label,X,Y,Z,     omega, phi, kappa (degrees), as pix4d
           Omega,Phi,Kappa``, ``# CoordinateSystem``)
colmap     COLMAP ``images.txt``: ``IMAGE_ID QW QX QY   world-to-camera quaternion (scalar
           QZ TX TY TZ CAMERA_ID NAME`` + a POINTS2D    first) and translation, OpenCV
           line per image                               camera axes: ``x = R X + t``
opensfm    OpenSfM / OpenDroneMap ``reconstruction      world-to-camera angle-axis
           .json``: ``shots[name].rotation`` and        (rotation vector) and translation,
           ``.translation``                             OpenCV axes: ``x = R X + t``
========== ============================================ =====================================

Sources. Pix4D: its support article "Yaw, Pitch, Roll and Omega, Phi, Kappa
angles" defines omega, phi, kappa by ``R = R_x(omega) R_y(phi)
R_z(kappa)`` from the camera (x right, y up, z back) to the world (east, north,
up), the design page's chain; the text formats are in "Output files" (external
camera parameters) and "How to import and export image geolocation and
orientation files" (the CSV: comma separated, no header but an optional first
line starting with ``#``). Metashape: Agisoft support's recipe for exterior
orientation ("Camera exterior orientation", Agisoft forum, A. Pasumansky):
``R = (m * T * camera.transform * diag(1, -1, -1, 1)).rotation()``, then
``Metashape.Utils.mat2opk(R)``, i.e. the camera-to-world rotation in the same
classical camera axes (the ``diag(1, -1, -1)`` flips Metashape's internal
z-forward camera frame to x right, y up, z back) and the same omega-phi-kappa
as Pix4D, with the world axes taken as the CRS's easting, northing, up.
Caveat: that recipe's ``m = chunk.crs.localframe(...)`` is documented only as
"the transformation to LSE (local space Euclidean) coordinates at the point";
if for a projected CRS that frame is the true-north ENU rather than the grid,
Metashape's kappa differs from these by the grid convergence (0 on the
central meridian, up to ~3 deg at a UTM zone's edge): not pinned down by
Agisoft's documentation. Metashape's yaw, pitch, roll are refused: Agisoft's documentation
does not pin down their axis order and signs (its own ``ypr2mat`` and the
reference pane disagree on the rest pose). COLMAP: "Output format" in COLMAP's
documentation (``images.txt``; the quaternion and translation project from
world to camera, the centre is ``-R^T t``, camera axes x right, y down, z
forward). OpenSfM: "Reconstruction file format" in OpenSfM's documentation
(``rotation`` is the angle-axis vector of the world-to-camera rotation,
``translation`` the world-to-camera translation, same camera axes as COLMAP;
positions are in a local topocentric (east, north, up) frame at ``reference_lla``:
read as that frame's CRS tag, so ``--crs`` reprojects them; written with
``reference_lla`` when the poses are in such a frame, else as they are, without).
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Iterable
from typing import Any, TextIO

import numpy as np

import eigrot

from ._errors import FormatError
from ._poses import Poses

__all__ = ["READERS", "WRITERS", "detect_format"]

_OPK_HEADER = "imageName X Y Z Omega Phi Kappa"


# --- helpers -------------------------------------------------------------------------------
def _read_text(path: str) -> str:
    try:
        with open(path, encoding="utf-8-sig") as f:
            return f.read()
    except UnicodeDecodeError:
        raise FormatError(path, "not a text file (cannot be decoded as UTF-8)") from None
    except OSError as e:
        raise FormatError(path, f"cannot read: {e.strerror or e}") from None


def _fmt(x: float) -> str:
    """Shortest text that reads back as the same float64."""
    return repr(float(x)) if math.isfinite(x) else ("nan" if math.isnan(x) else
                                                     ("inf" if x > 0 else "-inf"))


def _numbers(path: str, line_no: int, tokens: Iterable[str], what: Iterable[str]) -> list[float]:
    out = []
    for tok, name in zip(tokens, what):
        try:
            out.append(float(tok))
        except ValueError:
            raise FormatError(path, f"expected a number for {name}, got {tok!r}",
                              line_no) from None
    return out


def _check_names(path: str, names: list[str], lines: list[int]) -> None:
    seen: dict[str, int] = {}
    for name, ln in zip(names, lines):
        if name in seen:
            raise FormatError(path, f"image {name!r} appears twice (also on line {seen[name]})",
                              ln)
        seen[name] = ln


def _opk_poses(path: str, names: list[str], lines: list[int], rows: list[list[float]],
               crs: str | None, extras: dict[str, Any] | None = None) -> Poses:
    _check_names(path, names, lines)
    arr = np.asarray(rows, dtype=np.float64).reshape(-1, 6)
    return Poses.from_opk(names, arr[:, :3], arr[:, 3:], degrees=True, crs=crs, extras=extras)


# --- Pix4D external camera parameters ------------------------------------------------------
def read_pix4d(path: str) -> Poses:
    """Pix4D ``..._calibrated_external_camera_parameters.txt`` (degrees; CRS not in the file)."""
    text = _read_text(path)
    names, lines, rows = [], [], []
    header_seen = False
    for ln, line in enumerate(text.splitlines(), 1):
        s = line.strip()
        if not s:
            continue
        if not header_seen:
            if s.split() != _OPK_HEADER.split() and s.lower().split() != \
                    _OPK_HEADER.lower().split():
                raise FormatError(path, f"expected the header {_OPK_HEADER!r}, got {s[:60]!r}",
                                  ln)
            header_seen = True
            continue
        tok = s.split()
        if len(tok) < 7:
            raise FormatError(path, f"expected 7 columns ({_OPK_HEADER}), got {len(tok)}", ln)
        # the name may hold blanks: the six numbers are the last six columns
        names.append(" ".join(tok[:-6]))
        lines.append(ln)
        rows.append(_numbers(path, ln, tok[-6:], ("X", "Y", "Z", "Omega", "Phi", "Kappa")))
    if not header_seen:
        raise FormatError(path, f"empty file: expected the header {_OPK_HEADER!r}")
    return _opk_poses(path, names, lines, rows, None)


def write_pix4d(poses: Poses, f: TextIO) -> None:
    opk = poses.opk(degrees=True)
    f.write(_OPK_HEADER + "\n")
    for name, c, a in zip(poses.names, poses.positions.tolist(), opk.tolist()):
        f.write(" ".join([name, *map(_fmt, c), *map(_fmt, a)]) + "\n")


# --- Pix4D image geolocation CSV -----------------------------------------------------------
_GEO_COLS = {
    "imagename": "name", "image": "name", "name": "name", "label": "name",
    "x": 0, "easting": 0, "longitude": 0, "lon": 0,
    "y": 1, "northing": 1, "latitude": 1, "lat": 1,
    "z": 2, "altitude": 2, "alt": 2, "height": 2,
    "omega": 3, "phi": 4, "kappa": 5,
    "yaw": "ypr", "pitch": "ypr", "roll": "ypr",
}


def read_pix4d_csv(path: str) -> Poses:
    """Pix4D image geolocation CSV with omega, phi, kappa (a ``#imagename,...`` comment first).

    Pix4D's files carry no header, only an optional comment line; this reader needs that
    comment (``#imagename,X,Y,Z,omega,phi,kappa`` as the writer puts it, or with latitude,
    longitude), since nothing else tells omega-phi-kappa from yaw-pitch-roll or latitude
    from longitude. Accuracy columns after kappa are ignored.
    """
    text = _read_text(path)
    all_lines = text.splitlines()
    first = next(((i, s.strip()) for i, s in enumerate(all_lines, 1) if s.strip()), None)
    want = "#imagename,X,Y,Z,omega,phi,kappa"
    if first is None or not first[1].startswith("#"):
        raise FormatError(path, f"expected a first comment line naming the columns ({want!r}): "
                          "without it omega-phi-kappa cannot be told from yaw-pitch-roll",
                          first[0] if first else None)
    cols = [c.strip().lower() for c in first[1].lstrip("#").split(",")]
    kinds = [_GEO_COLS.get(c.split("[")[0].strip()) for c in cols]
    if "ypr" in kinds:
        raise FormatError(path, "yaw-pitch-roll geolocation files are not read by eigrot.io "
                          "(convert the angles with eigrot.photogrammetry.ypr_to_opk first); "
                          f"expected the columns {want!r}", first[0])
    if len(kinds) < 7 or kinds[0] != "name" or kinds[1:3] not in ([0, 1], [1, 0]) or \
            kinds[3:7] != [2, 3, 4, 5]:
        raise FormatError(path, f"expected the columns {want!r}, got {first[1][:80]!r}", first[0])
    swap = kinds[1] == 1  # latitude (northing) first: store x = longitude, y = latitude
    geographic = cols[1].startswith(("lat", "lon"))
    names, lines, rows = [], [], []
    for ln, line in enumerate(all_lines, 1):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        tok = [t.strip() for t in s.split(",")]
        if len(tok) not in (7, 9):
            raise FormatError(path, "expected 7 or 9 comma-separated columns (imagename, X, Y, "
                              "Z, omega, phi, kappa[, accuracy horizontal, vertical]), got "
                              f"{len(tok)}", ln)
        names.append(tok[0])
        lines.append(ln)
        r = _numbers(path, ln, tok[1:7], cols[1:7])
        if swap:
            r[0], r[1] = r[1], r[0]
        rows.append(r)
    return _opk_poses(path, names, lines, rows, "EPSG:4326" if geographic else None)


def write_pix4d_csv(poses: Poses, f: TextIO) -> None:
    opk = poses.opk(degrees=True)
    geo = _is_geographic(poses.crs)
    f.write("#imagename,latitude,longitude,altitude,omega,phi,kappa\n" if geo else
            "#imagename,X,Y,Z,omega,phi,kappa\n")
    for name, c, a in zip(poses.names, poses.positions.tolist(), opk.tolist()):
        if geo:
            c = [c[1], c[0], c[2]]
        if "," in name:
            raise ValueError(f"write pix4d-csv: image name {name!r} holds a comma")
        f.write(",".join([name, *map(_fmt, c), *map(_fmt, a)]) + "\n")


def _is_geographic(crs: str | None) -> bool:
    if crs is None:
        return False
    if crs.upper() in ("EPSG:4326", "EPSG:4979", "WGS84", "OGC:CRS84"):
        return True
    try:
        import pyproj
    except ImportError:
        return False
    try:
        return bool(pyproj.CRS.from_user_input(crs).is_geographic)
    except pyproj.exceptions.CRSError:
        return False


# --- Metashape reference CSV ---------------------------------------------------------------
_EPSG_RE = re.compile(r"EPSG:{1,2}(\d+)", re.I)


def read_metashape(path: str) -> Poses:
    """Metashape camera reference CSV with Omega, Phi, Kappa columns (degrees).

    The header line (``#Label,X/Easting,Y/Northing,Z/Altitude,Omega,Phi,Kappa,...``, as
    Metashape writes it) names the columns; estimated values (``X_est``, ``Omega_est``, ...)
    are taken when present (the aligned poses), else the source values. A ``#
    CoordinateSystem: ... (EPSG::32634)`` comment sets the CRS. Yaw, pitch, roll are
    refused (see the module docstring).
    """
    text = _read_text(path)
    crs = None
    header = None
    names, lines, rows = [], [], []
    idx: list[int] = []
    delim: str | None = ","
    for ln, line in enumerate(text.splitlines(), 1):
        s = line.strip()
        if not s:
            continue
        if header is None:
            if not s.startswith("#"):
                raise FormatError(path, "expected a '#Label,X,Y,Z,Omega,Phi,Kappa' header "
                                  f"line before the data, got {s[:60]!r}", ln)
            body = s.lstrip("#").strip()
            if "coordinate" in body.lower().split(":")[0]:
                m = _EPSG_RE.search(body)
                if m:
                    crs = f"EPSG:{m.group(1)}"
                continue
            if not body.lower().startswith("label"):
                continue  # another comment
            delim = "," if "," in body else ("\t" if "\t" in body else None)
            cols = [c.strip().lower() for c in body.split(delim)]
            base = [c.split("/")[0].strip() for c in cols]
            if any(c in ("yaw", "pitch", "roll", "yaw_est") for c in base):
                raise FormatError(path, "Metashape yaw-pitch-roll is refused: Agisoft's "
                                  "documentation does not pin down its axis order and signs; "
                                  "export with Rotation angles: Omega, Phi, Kappa", ln)
            idx = []
            for key in ("x", "y", "z", "omega", "phi", "kappa"):
                k = base.index(f"{key}_est") if f"{key}_est" in base else \
                    (base.index(key) if key in base else -1)
                if k < 0:
                    raise FormatError(path, f"expected a column {key.capitalize()} in the "
                                      f"header, got {body[:80]!r}", ln)
                idx.append(k)
            header = cols
            continue
        if s.startswith("#"):
            continue
        tok = [t.strip() for t in s.split(delim)]
        if len(tok) < len(header):
            raise FormatError(path, f"expected {len(header)} columns ({', '.join(header)}), "
                              f"got {len(tok)}", ln)
        names.append(tok[0])
        lines.append(ln)
        rows.append(_numbers(path, ln, [tok[k] for k in idx], [header[k] for k in idx]))
    if header is None:
        raise FormatError(path, "expected a '#Label,X,Y,Z,Omega,Phi,Kappa' header line, "
                          "found none")
    return _opk_poses(path, names, lines, rows, crs)


def write_metashape(poses: Poses, f: TextIO) -> None:
    opk = poses.opk(degrees=True)
    if poses.crs is not None:
        m = _EPSG_RE.search(poses.crs)
        f.write(f"# CoordinateSystem: {('EPSG::' + m.group(1)) if m else poses.crs}\n")
    xyz = ("X/Longitude,Y/Latitude,Z/Altitude" if _is_geographic(poses.crs)
           else "X/Easting,Y/Northing,Z/Altitude")
    f.write(f"#Label,{xyz},Omega,Phi,Kappa\n")
    for name, c, a in zip(poses.names, poses.positions.tolist(), opk.tolist()):
        if "," in name:
            raise ValueError(f"write metashape: image name {name!r} holds a comma")
        f.write(",".join([name, *map(_fmt, c), *map(_fmt, a)]) + "\n")


# --- COLMAP images.txt ---------------------------------------------------------------------
_COLMAP_HEADER = """# Image list with two lines of data per image:
#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME
#   POINTS2D[] as (X, Y, POINT3D_ID)
# Number of images: {n}
"""


def read_colmap(path: str) -> Poses:
    """COLMAP ``images.txt``; each record's POINTS2D line is kept in ``extras``."""
    text = _read_text(path)
    all_lines = text.split("\n")
    names, lines, q, t, ids, cams, pts = [], [], [], [], [], [], []
    i = 0
    while i < len(all_lines):
        s = all_lines[i].strip()
        ln = i + 1
        i += 1
        if not s or s.startswith("#"):
            continue
        tok = s.split(None, 9)
        if len(tok) < 10:
            raise FormatError(path, "expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME "
                              f"(10 columns), got {len(tok)}", ln)
        try:
            image_id, camera_id = int(tok[0]), int(tok[8])
        except ValueError:
            raise FormatError(path, "expected integer IMAGE_ID and CAMERA_ID, got "
                              f"{tok[0]!r} and {tok[8]!r}", ln) from None
        v = _numbers(path, ln, tok[1:8], ("QW", "QX", "QY", "QZ", "TX", "TY", "TZ"))
        names.append(tok[9].strip())
        lines.append(ln)
        q.append(v[:4])
        t.append(v[4:])
        ids.append(image_id)
        cams.append(camera_id)
        # the POINTS2D line follows (may be empty; missing at the very end of a file)
        p = all_lines[i].strip() if i < len(all_lines) else ""
        if p and len(p.split()) % 3:
            raise FormatError(path, "expected the POINTS2D line: triples X Y POINT3D_ID, got "
                              f"{len(p.split())} values", i + 1)
        pts.append(p)
        i += 1
    _check_names(path, names, lines)
    qa = np.asarray(q, dtype=np.float64).reshape(-1, 4)
    norm = np.linalg.norm(qa, axis=1)
    bad = np.flatnonzero(norm < 1e-12)
    if bad.size:
        raise FormatError(path, "expected a rotation quaternion QW QX QY QZ, got one of norm 0",
                          lines[bad[0]])
    R = eigrot.quat_to_matrix(qa) if len(qa) else np.empty((0, 3, 3))
    return Poses.from_world_to_camera(names, R, t, extras={
        "colmap_image_id": ids, "colmap_camera_id": cams, "colmap_points2d": pts})


def write_colmap(poses: Poses, f: TextIO) -> None:
    n = len(poses)
    q = eigrot.matrix_to_quat(poses.rotations) if n else np.empty((0, 4))
    t = poses.translations()
    ex = poses.extras
    ids = ex.get("colmap_image_id") or list(range(1, n + 1))
    cams = ex.get("colmap_camera_id") or [1] * n
    pts = ex.get("colmap_points2d") or [""] * n
    f.write(_COLMAP_HEADER.format(n=n))
    for i, name in enumerate(poses.names):
        f.write(" ".join([str(ids[i]), *map(_fmt, q[i].tolist()), *map(_fmt, t[i].tolist()),
                          str(cams[i]), name]) + "\n")
        f.write(pts[i] + "\n")


# --- OpenSfM / OpenDroneMap reconstruction.json --------------------------------------------
def read_opensfm(path: str) -> Poses:
    """OpenSfM ``reconstruction.json`` (all reconstructions' shots, in file order)."""
    text = _read_text(path)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise FormatError(path, f"not valid JSON ({e.msg})", e.lineno) from None
    if isinstance(data, dict):
        data = [data]
    if not isinstance(data, list) or not all(isinstance(r, dict) and "shots" in r for r in data):
        raise FormatError(path, "expected a list of reconstructions, each with \"shots\"")
    names, R, t, shots = [], [], [], []
    ref = None
    cameras: dict[str, Any] = {}
    for k, rec in enumerate(data):
        cameras.update(rec.get("cameras", {}))
        if "reference_lla" in rec:
            if ref is None:
                ref = rec["reference_lla"]
            elif rec["reference_lla"] != ref:  # positions in two frames: not one Poses
                raise FormatError(path, f"reconstruction {k} has another reference_lla "
                                  f"({rec['reference_lla']!r}) than the first ({ref!r}): "
                                  "expected one frame for all shots")
        for name, shot in rec["shots"].items():
            try:
                r = [float(x) for x in shot["rotation"]]
                tt = [float(x) for x in shot["translation"]]
                if len(r) != 3 or len(tt) != 3:
                    raise ValueError
            except (KeyError, TypeError, ValueError):
                raise FormatError(path, f"reconstruction {k}, shot {name!r}: expected "
                                  "\"rotation\" and \"translation\", 3 numbers each") from None
            if name in names:
                raise FormatError(path, f"shot {name!r} appears twice")
            names.append(name)
            R.append(r)
            t.append(tt)
            shots.append({key: v for key, v in shot.items()
                          if key not in ("rotation", "translation")})
    Rm = eigrot.rotvec_to_matrix(np.asarray(R, dtype=np.float64).reshape(-1, 3))
    extras = {"opensfm_shot": shots, "opensfm_cameras": cameras}
    crs = None
    if ref is not None:
        extras["opensfm_reference_lla"] = ref
        try:
            from ._reproject import topocentric_crs

            crs = topocentric_crs(ref["latitude"], ref["longitude"], ref["altitude"])
        except (KeyError, TypeError, ValueError):
            raise FormatError(path, "expected \"reference_lla\" with latitude, longitude, "
                              f"altitude, got {ref!r}") from None
    return Poses.from_world_to_camera(names, Rm, t, crs=crs, extras=extras)


def write_opensfm(poses: Poses, f: TextIO) -> None:
    r = eigrot.matrix_to_rotvec(poses.rotations) if len(poses) else np.empty((0, 3))
    t = poses.translations()
    ex = poses.extras
    shots_ex = ex.get("opensfm_shot") or [{} for _ in poses.names]
    shots = {}
    for i, name in enumerate(poses.names):
        shot = {"rotation": r[i].tolist(), "translation": t[i].tolist()}
        shot.update(shots_ex[i])
        shots[name] = shot
    rec = {"cameras": ex.get("opensfm_cameras", {}), "shots": shots, "points": {}}
    from ._reproject import _TOPO_RE

    m = _TOPO_RE.match(poses.crs.strip()) if poses.crs else None
    if m is not None:  # positions in a topocentric frame: say where (OpenSfM's georeference)
        lat, lon, alt = (float(v) for v in m.groups())
        rec["reference_lla"] = {"latitude": lat, "longitude": lon, "altitude": alt}
    json.dump([rec], f, indent=2, allow_nan=True)
    f.write("\n")


READERS = {
    "pix4d": read_pix4d,
    "pix4d-csv": read_pix4d_csv,
    "metashape": read_metashape,
    "colmap": read_colmap,
    "opensfm": read_opensfm,
}
WRITERS = {
    "pix4d": write_pix4d,
    "pix4d-csv": write_pix4d_csv,
    "metashape": write_metashape,
    "colmap": write_colmap,
    "opensfm": write_opensfm,
}


def detect_format(path: str) -> str:
    """The format of a pose file from its content, or a FormatError asking for ``--from``."""
    if os.path.isdir(path):
        return "photos"
    ext = os.path.splitext(path)[1].lower()
    if ext in (".jpg", ".jpeg", ".tif", ".tiff"):
        return "photos"
    try:
        with open(path, encoding="utf-8-sig", errors="replace") as fh:
            head = fh.read(4096)
    except OSError as e:
        raise FormatError(path, f"cannot read: {e.strerror or e}") from None
    s = head.lstrip()
    first = s.splitlines()[0].strip() if s else ""
    if s.startswith("[") or s.startswith("{"):
        return "opensfm"
    if first.lower().split() == _OPK_HEADER.lower().split():
        return "pix4d"
    if "image list with two lines" in head.lower() or os.path.basename(path) == "images.txt":
        return "colmap"
    comments = [ln.lstrip("#").strip().lower() for ln in s.splitlines() if ln.startswith("#")]
    if any(c.startswith("label") for c in comments):
        return "metashape"
    if comments and comments[0].startswith(("imagename", "image,")):
        return "pix4d-csv"
    raise FormatError(path, "cannot tell the format from the content; give --from "
                      f"(one of {', '.join(READERS)})")
