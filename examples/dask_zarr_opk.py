"""Convert quaternions stored in a zarr array on disk to omega-phi-kappa, on a cluster.

The quaternions never sit in one process's memory: dask reads them chunk by
chunk from the zarr store, each of two worker processes runs eigrot's kernel
on its chunks, and the angles are written to a second zarr store. The peak
resident memory of each worker is printed at the end: it stays at a few
chunks' worth, whatever N is.

    pip install "eigrot[dask]" zarr
    python examples/dask_zarr_opk.py                 # N = 1e8 (3.2 GB of float64 on disk)
    python examples/dask_zarr_opk.py --n 2e6 --chunk 250000

Needs dask[array], distributed and zarr; runs on loopback only.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import sys
import tempfile
import time
from typing import cast


def peak_rss_mib() -> float:
    """Peak resident set size of this process in MiB (Linux: ru_maxrss is KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=float, default=1e8, help="number of quaternions (default 1e8)")
    ap.add_argument("--chunk", type=float, default=2e6, help="quaternions per chunk (2e6)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--dir", default=None, help="where to put the zarr stores (a temp dir)")
    ap.add_argument("--keep", action="store_true", help="keep the zarr stores")
    args = ap.parse_args(argv)
    n, chunk = int(args.n), int(args.chunk)

    import dask.array as da
    import eigrot
    from distributed import Client, LocalCluster

    root = args.dir or tempfile.mkdtemp(prefix="eigrot-dask-")
    src, dst = os.path.join(root, "quats.zarr"), os.path.join(root, "opk.zarr")
    cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=None, silence_logs=40)
    client = Client(cluster)
    try:
        t0 = time.perf_counter()
        # Random rotations, written chunk by chunk (normalised Gaussians are uniform on SO(3)).
        q = da.random.default_rng(42).standard_normal((n, 4), chunks=(chunk, 4))
        q.to_zarr(src, overwrite=True)
        t1 = time.perf_counter()

        quats = da.from_zarr(src)
        # Lazy: a dask array in, a dask array out (eigrot's functions are typed with their
        # eager numpy result; the cast says which one this is).
        opk = cast(da.Array, eigrot.quat_to_opk(quats, degrees=True, gimbal="ignore"))
        opk.to_zarr(dst, overwrite=True)
        t2 = time.perf_counter()

        check = da.from_zarr(dst)[:5].compute()
        ref = eigrot.quat_to_opk(quats[:5].compute(), degrees=True, gimbal="ignore")
        assert (check == ref).all(), "lazy result differs from the eager one"
        rss = client.run(peak_rss_mib)
        print(f"N = {n:.3g} quaternions in chunks of {chunk:.3g} on {args.workers} workers")
        print(f"  wrote the input store        {t1 - t0:7.2f} s")
        print(f"  quat_to_opk, zarr -> zarr    {t2 - t1:7.2f} s  "
              f"({n / (t2 - t1) / 1e6:.1f} M rotations/s)")
        for addr, mib in sorted(rss.items()):
            print(f"  worker {addr}: peak RSS {mib:8.1f} MiB")
        print(f"  (the input alone is {n * 32 / 2**20:.0f} MiB of float64)")
        print("first angles (deg):", check[0])
    finally:
        client.close()
        cluster.close()
        if not args.keep and args.dir is None:
            shutil.rmtree(root, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
