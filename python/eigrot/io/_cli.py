"""The ``eigrot`` command: a thin layer over eigrot.io (arguments, progress, exit codes).

Exit codes: 0 done; 1 bad input (unreadable or malformed file, photos lacking tags,
unknown CRS, existing output without --force); 2 bad command line (argparse).
Every error is one line on stderr, ``eigrot: error: ...``; the output file is
written atomically or not at all.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, TextIO

from . import (
    READ_FORMATS,
    WRITE_FORMATS,
    FormatError,
    MissingTagsError,
    detect_format,
    read,
    write,
)

if TYPE_CHECKING:
    from ._photos import _PhotoTags

EXAMPLES = """\
examples:
  # a folder of DJI photos to Pix4D external camera parameters in UTM zone 34N
  eigrot photos DCIM/100MEDIA -o poses.txt --to pix4d --crs EPSG:32634

  # the same photos as a COLMAP images.txt (world-to-camera quaternions)
  eigrot photos DCIM/100MEDIA -o images.txt --to colmap --crs EPSG:32634

  # Pix4D's file to a Metashape reference CSV (input format detected)
  eigrot convert poses.txt -o reference.csv --to metashape --crs EPSG:32634

  # OpenDroneMap's reconstruction.json (topocentric at reference_lla) to Pix4D in UTM
  eigrot convert opensfm/reconstruction.json -o poses.txt --to pix4d --crs EPSG:32634

  # a COLMAP model to OpenSfM, overwriting the output
  eigrot convert sparse/0/images.txt --from colmap -o reconstruction.json --to opensfm --force

formats: pix4d (imageName X Y Z Omega Phi Kappa text), pix4d-csv (image geolocation
CSV), metashape (reference CSV, omega-phi-kappa), colmap (images.txt), opensfm
(reconstruction.json); photos (JPEG / TIFF with EXIF GPS and DJI XMP, input only).
"""


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="eigrot",
        description="Convert camera orientations between photogrammetry tools, and drone "
                    "photos' metadata to pose files.",
        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", metavar="{convert,photos}")
    sub.required = True

    def common(sp: argparse.ArgumentParser) -> None:
        sp.add_argument("-o", "--output", required=True, help="the file to write")
        sp.add_argument("--to", required=True, choices=WRITE_FORMATS, metavar="FORMAT",
                        help=f"output format: {', '.join(WRITE_FORMATS)}")
        sp.add_argument("--force", action="store_true", help="overwrite an existing output")
        sp.add_argument("-q", "--quiet", action="store_true",
                        help="no progress bar and no summary")

    c = sub.add_parser("convert", help="convert a pose file to another tool's format",
                       description="Convert a pose file to another tool's format.",
                       epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    c.add_argument("input", metavar="INPUT", help="the pose file to read")
    c.add_argument("--from", dest="from_", choices=[f for f in READ_FORMATS if f != "photos"],
                   metavar="FORMAT", help="input format (detected from the content if omitted)")
    c.add_argument("--crs", help="CRS of the output (EPSG:..., WKT or PROJ); the input is "
                   "reprojected when its file names another CRS, else taken to be in it")
    c.add_argument("--input-crs", help="CRS of the input's positions when its file does not say")
    common(c)

    ph = sub.add_parser("photos", help="drone photos (EXIF GPS, DJI XMP gimbal) to a pose file",
                        description="Read drone photos' GPS position and DJI gimbal angles "
                        "(metadata only) and write their poses in a projected CRS.",
                        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    ph.add_argument("inputs", nargs="+", metavar="DIR_OR_FILES",
                    help="photo files, or folders of JPEG / TIFF photos")
    ph.add_argument("--crs", required=True,
                    help="projected CRS of the output (EPSG:..., WKT or PROJ string)")
    ph.add_argument("--skip-missing", action="store_true",
                    help="list and skip photos without GPS or gimbal tags (else an error)")
    common(ph)
    return p


def _progress(quiet: bool, total: int, desc: str
              ) -> Callable[[Iterable[_PhotoTags]], Iterable[_PhotoTags]] | None:
    if quiet or not sys.stderr.isatty():
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return lambda it: tqdm(it, total=total, desc=desc, unit="photo", file=sys.stderr)


def _check_output(path: str, force: bool) -> None:
    if not force and os.path.lexists(path):
        raise FileExistsError(f"{path}: exists (use --force to overwrite)")
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        raise FileNotFoundError(f"{path}: no such folder {d!r}")


def _convert(args: argparse.Namespace) -> str:
    from ._reproject import check_crs, reproject

    _check_output(args.output, args.force)
    for c in (args.crs, args.input_crs):
        if c is not None:
            check_crs(c)
    if args.from_ is None and detect_format(args.input) == "photos":
        raise ValueError(f"{args.input}: photos, not a pose file: use "
                         f"'eigrot photos {args.input} -o {args.output} --to {args.to} "
                         "--crs EPSG:...'")
    poses = read(args.input, args.from_)
    if args.input_crs is not None:
        if poses.crs is None:
            poses.crs = args.input_crs
        elif check_crs(poses.crs) != check_crs(args.input_crs):
            raise ValueError(f"{args.input}: the file says its CRS is {poses.crs}, "
                             f"--input-crs says {args.input_crs}")
    if args.crs is not None:
        if poses.crs is None:
            poses.crs = args.crs
        else:
            poses = reproject(poses, args.crs)
    write(poses, args.output, args.to, force=args.force)
    return f"wrote {len(poses)} poses to {args.output} ({args.to})"


def _photos(args: argparse.Namespace) -> str:
    from ._photos import find_photos, photos_to_poses, read_photos
    from ._reproject import check_crs

    _check_output(args.output, args.force)
    crs = check_crs(args.crs)
    if crs is None or not crs.is_projected:  # None: a topocentric frame
        kind = ("topocentric" if crs is None else
                "geographic" if crs.is_geographic else "non-projected")
        raise ValueError(f"--crs {args.crs}: expected a projected CRS (easting, northing in "
                         f"metres), got a {kind} one")
    paths = find_photos(args.inputs)
    if not paths:
        raise FormatError(" ".join(args.inputs), "no JPEG or TIFF photos found")
    meta = read_photos(paths, progress=_progress(args.quiet, len(paths), "reading photos"))
    if meta.missing:
        if not args.skip_missing:
            raise MissingTagsError(meta.missing)
        for p, why in meta.missing:
            print(f"eigrot: skipped {p}: {why}", file=sys.stderr)
        if not meta.names:
            raise MissingTagsError(meta.missing)
    poses = photos_to_poses(meta, args.crs, skip_missing=True)
    write(poses, args.output, args.to, force=args.force)
    skipped = f", skipped {len(meta.missing)}" if meta.missing else ""
    return f"wrote {len(poses)} poses to {args.output} ({args.to}{skipped})"


def _one_line_warning(message: Warning | str, category: type[Warning], filename: str,
                      lineno: int, file: TextIO | None = None, line: str | None = None) -> None:
    print(f"eigrot: warning: {' '.join(str(message).split())}", file=file or sys.stderr)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    import warnings

    try:
        with warnings.catch_warnings():
            warnings.showwarning = _one_line_warning  # e.g. GimbalLockWarning, one line
            msg = _convert(args) if args.command == "convert" else _photos(args)
    except (FormatError, MissingTagsError, ValueError, OSError, ImportError) as e:
        text = " ".join(str(e).split())  # one line
        print(f"eigrot: error: {text}", file=sys.stderr)
        return 1
    if not args.quiet:
        print(msg, file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
