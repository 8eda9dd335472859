"""eigrot on dask: throughput and the overhead per chunk, side by side with one process.

    python benchmarks/bench_dask.py            # N = 1e7 quat_to_opk, float64
    python benchmarks/bench_dask.py --n 2e6 --quick

Times ``eigrot.quat_to_opk`` on N quaternions (1) on one numpy array in one
process (the baseline: the data fits), (2) on a dask array in chunks of
several sizes on dask's threaded scheduler, and (3) on a two-worker
``distributed.LocalCluster`` (loopback) with the data generated on the
workers. Reported: rotations per second, the ratio to the one-process time,
and the overhead per chunk, ``(t_dask - t_numpy) / chunks``. Results go to
``benchmarks/results/dask.json``. What it tells users is in
benchmarks/README.md ("eigrot on dask").
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time


def best(f, repeat):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return min(ts)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=float, default=1e7)
    ap.add_argument("--quick", action="store_true", help="fewer chunk sizes and repeats")
    ap.add_argument("--no-cluster", action="store_true")
    args = ap.parse_args(argv)
    n = int(args.n)
    repeat = 2 if args.quick else 3
    sizes = [10**5, 10**6] if args.quick else [10**4, 10**5, 10**6, 4 * 10**6]
    sizes = [c for c in sizes if c <= n]

    import dask
    import dask.array as da
    import eigrot
    import numpy as np

    rows = []
    rng = np.random.default_rng(0)
    q = rng.standard_normal((n, 4))
    t_np = best(lambda: eigrot.quat_to_opk(q, gimbal="ignore"), repeat)
    rows.append({"where": "numpy, one process", "chunk": n, "chunks": 1, "seconds": t_np})
    print(f"N = {n:.3g} quat_to_opk float64")
    print(f"{'where':28s} {'chunk':>9s} {'chunks':>7s} {'M rot/s':>8s} {'x numpy':>8s} "
          f"{'us/chunk':>9s}")

    def show(r):
        r["mrot_per_s"] = n / r["seconds"] / 1e6
        r["ratio_to_numpy"] = r["seconds"] / t_np
        r["overhead_us_per_chunk"] = (r["seconds"] - t_np) / r["chunks"] * 1e6
        print(f"{r['where']:28s} {r['chunk']:9.3g} {r['chunks']:7d} {r['mrot_per_s']:8.1f} "
              f"{r['ratio_to_numpy']:8.2f} {r['overhead_us_per_chunk']:9.1f}")

    show(rows[0])
    for c in sizes:
        x = da.from_array(q, chunks=(c, 4))
        lazy = eigrot.quat_to_opk(x, gimbal="ignore")
        # compute into numpy: the same bytes out as the one-process call
        t = best(lambda: lazy.compute(scheduler="threads"), repeat)
        r = {"where": "dask threads (2)", "chunk": c, "chunks": len(x.chunks[0]), "seconds": t}
        rows.append(r)
        show(r)

    if not args.no_cluster:
        from distributed import Client, LocalCluster, wait

        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                          dashboard_address=None, silence_logs=40) as cluster, \
                Client(cluster) as client:
            for c in sizes:
                x = da.random.default_rng(1).standard_normal((n, 4), chunks=(c, 4))
                x = client.persist(x)  # the data lives on the workers, as from zarr
                client.wait_for_workers(2)
                wait(x)
                lazy = eigrot.quat_to_opk(x, gimbal="ignore").sum()  # no gather of N rows
                t = best(lambda: lazy.compute(), repeat)
                r = {"where": "distributed, 2 processes", "chunk": c,
                     "chunks": len(x.chunks[0]), "seconds": t}
                rows.append(r)
                show(r)
                del x

    out = {
        "machine": {"platform": platform.platform(), "cpus": os.cpu_count(),
                    "python": sys.version.split()[0]},
        "n": n, "rows": rows,
        "versions": {"eigrot": eigrot.__version__, "dask": dask.__version__,
                     "numpy": np.__version__},
    }
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results", "dask.json")
    with open(path + ".tmp", "w") as f:
        json.dump(out, f, indent=1)
    os.replace(path + ".tmp", path)
    print("wrote", os.path.relpath(path))
    return 0


if __name__ == "__main__":
    sys.exit(main())
