"""Reading drone photos' metadata (eigrot.io.read_photos): photos per second.

Generates N tiny JPEGs (default 10,000; 16 x 12 pixels) carrying EXIF GPS and a DJI
XMP packet as a DJI drone writes them (tests/io_photos.py), then times reading their
metadata (position, gimbal and flight angles) and, separately, the conversion of all
of them to poses in UTM (batched: dji_gimbal_to_ypr, grid_convergence, ypr_to_opk,
pyproj), when eigrot.photogrammetry is there. The files are fresh in the page cache,
so this measures the parsing, not the disk. Not a test (no timed assertions).

    python benchmarks/io_photos.py [--n 10000] [--dir DIR] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import pathlib
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))
import io_photos  # noqa: E402
from eigrot import io  # noqa: E402


def _cpu() -> float:
    """CPU seconds of this process and its finished children (the worker processes)."""
    import resource

    a, b = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return a.ru_utime + a.ru_stime + b.ru_utime + b.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10_000, help="number of photos (default 10000)")
    ap.add_argument("--dir", help="folder for the photos (default: a temporary folder)")
    ap.add_argument("--repeat", type=int, default=3, help="timed reads (best is reported)")
    args = ap.parse_args()
    d = args.dir or tempfile.mkdtemp(prefix="eigrot-photos-")
    os.makedirs(d, exist_ok=True)
    rng = np.random.default_rng(0)
    paths = sorted(str(p) for p in pathlib.Path(d).glob("DJI_*.JPG"))
    if len(paths) < args.n:
        t0 = time.perf_counter()
        lat = 54.53 + rng.uniform(-0.01, 0.01, args.n)
        lon = 18.55 + rng.uniform(-0.01, 0.01, args.n)
        yaw = rng.uniform(-180, 180, args.n)
        for i in range(args.n):
            io_photos.make_photo(os.path.join(d, f"DJI_{i:05d}.JPG"), lat=lat[i], lon=lon[i],
                                 alt=120.0, gimbal=(yaw[i], -89.9, 0.0), flight=(yaw[i], 2, 1),
                                 size=(16, 12))
        print(f"generated {args.n} photos in {time.perf_counter() - t0:.1f} s ({d})")
        paths = sorted(str(p) for p in pathlib.Path(d).glob("DJI_*.JPG"))
    paths = paths[: args.n]
    for workers in (1, None):
        best, cpu_best = float("inf"), float("inf")
        for _ in range(args.repeat):
            r0 = _cpu()
            t0 = time.perf_counter()
            meta = io.read_photos(paths, workers=workers)
            dt = time.perf_counter() - t0
            best, cpu_best = min(best, dt), min(cpu_best, _cpu() - r0)
        assert len(meta.names) == len(paths) and not meta.missing
        label = "1 process" if workers == 1 else f"default ({io._photos._default_workers(len(paths))} processes)"
        print(f"read_photos, {label}: {len(paths)} photos in {best:.2f} s wall, {cpu_best:.2f} s CPU "
              f"({len(paths) / best:,.0f} photos/s wall; best of {args.repeat}; "
              f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")
    try:
        import eigrot.photogrammetry  # noqa: F401
    except ImportError:
        print("photos_to_poses: skipped (eigrot.photogrammetry not available)")
        return
    t0 = time.perf_counter()
    poses = io.photos_to_poses(meta, "EPSG:32634")
    dt = time.perf_counter() - t0
    print(f"photos_to_poses (EPSG:32634): {len(poses)} poses in {dt:.3f} s")


if __name__ == "__main__":
    main()
