"""No leaks: a bounded loop of many calls per function (successful calls,
refused calls and out= calls) keeps tracemalloc and the process RSS flat.

Two loops: one under tracemalloc (which slows every allocation 3-5x: 1500
traced loops were a third of the suite's time) for leaked Python objects, and
one without it for the process RSS (memory that tracemalloc does not see)."""

from __future__ import annotations

import gc
import resource
import tracemalloc

import numpy as np
import pytest
from specs import inputs, param

N_CALLS = 500  # loops for the RSS
N_TRACED = 400  # loops under tracemalloc
# Over N_TRACED loops the unleaky calls grow tracemalloc's count by at most ~2 kB
# (measured over every function: 0.2-1.8 kB); one leaked object of the smallest
# kind (24 bytes) per loop is 9.6 kB.
TRACED_LIMIT = 8_000


def _rss_kib() -> int:
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * resource.getpagesize() // 1024
    except OSError:  # not Linux: peak RSS is the best there is
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def _bad_input(spec, x):
    """The same call made to fail: a wrong trailing shape, or a refused value."""
    y = list(x)
    if spec.refuses == "zero_quat":
        i = [a.kind for a in spec.args].index("quat")
        y[i] = y[i].copy()
        y[i][0] = 0
    elif spec.refuses == "not_rotation":
        y[0] = -y[0]
    elif spec.args[0].core:
        y[0] = np.ones((*np.shape(y[0])[:-1], 7))  # wrong trailing shape
    else:
        y[0] = "bad"  # elementary_matrix's angle: not numbers
    return y


@pytest.mark.parametrize("spec", param())
def test_memory_flat(spec):
    rng = np.random.default_rng(5)
    x = inputs(spec, (16,), rng)
    xl = [v.tolist() for v in inputs(spec, (3,), rng)]
    xb = [v.astype(">f4") for v in x]
    bad = _bad_input(spec, x)
    out = np.empty_like(np.asarray(spec.call(*x) if not spec.two_outputs else 0.0))

    def loop(n):
        for _ in range(n):
            spec.call(*x)
            spec.call(*xl)
            spec.call(*xb)
            if len(x) > 1:
                spec.call(x[0][:, None], x[1][None, :4], *[v[:1] for v in x[2:]])  # broadcast copy
            if spec.takes_out:
                spec.call(*x, out=out)
                try:
                    spec.call(*x, out=out[:1])
                except ValueError:
                    pass
            try:
                spec.call(*bad)
            except (ValueError, TypeError):
                pass

    loop(100)  # warm up caches and interned strings
    gc.collect()
    tracemalloc.start()
    snap0 = tracemalloc.take_snapshot()
    loop(N_TRACED)
    gc.collect()
    snap1 = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in snap1.compare_to(snap0, "filename"))
    assert grown < TRACED_LIMIT, f"tracemalloc grew by {grown} bytes over {N_TRACED} loops"
    gc.collect()
    rss0 = _rss_kib()
    loop(N_CALLS)
    gc.collect()
    rss1 = _rss_kib()
    # A leaked buffer of 3 kB per loop (memory that tracemalloc does not see) grows the
    # RSS by ~1.5 MiB (checked with malloc'd buffers); the unleaky calls grew it by at
    # most 64 KiB over 500-1500 loops (measured over every function, most by 0).
    assert rss1 - rss0 < 1024, f"RSS grew by {rss1 - rss0} KiB over {N_CALLS} loops"
