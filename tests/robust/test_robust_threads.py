"""Threads: many threads calling every function at once on shared inputs get
exactly the single-threaded results (the GIL is released inside the kernels)."""

from __future__ import annotations

import os
import threading

import numpy as np
import pytest
from specs import inputs, outputs, param

N_THREADS = 8
# calls per thread (.ci/sanitize.sh lowers it: at -O0 under ASan each call is slow)
N_CALLS = int(os.environ.get("EIGROT_TEST_THREAD_CALLS", "40"))
# a thread still running after this long counts as hung (.ci/sanitize.sh raises it: at
# -O0 under ASan the kernels are tens of times slower)
HANG_SECONDS = float(os.environ.get("EIGROT_TEST_HANG_SECONDS", "120"))
# elements per call of test_threads_shared_inputs (.ci/sanitize.sh lowers it: at -O0 under
# ASan 2000 elements of quat_mean or align_vectors took 70-80 s per test, and a fifth of
# them still keeps every kernel running while the other threads start)
N_BATCH = int(os.environ.get("EIGROT_TEST_THREAD_BATCH", "2000"))


def _run_threads(target):
    errors = []
    barrier = threading.Barrier(N_THREADS)

    def wrap(k):
        try:
            barrier.wait()
            target(k)
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    ts = [threading.Thread(target=wrap, args=(k,)) for k in range(N_THREADS)]
    for t in ts:
        t.start()
    for t in ts:
        t.join(timeout=HANG_SECONDS)
        assert not t.is_alive(), "a thread hung"
    if errors:
        raise errors[0]


@pytest.mark.parametrize("spec", param())
def test_threads_shared_inputs(spec):
    rng = np.random.default_rng(3)
    x = inputs(spec, (N_BATCH,), rng)  # big enough that kernels run while others start
    x_ro = []
    for v in x:
        v = v.copy()
        v.setflags(write=False)
        x_ro.append(v)
    # one broadcasting variant too (exercises the broadcast-copy path)
    # (50 x 40 elements for the default N_BATCH of 2000)
    xb = [v[:, None][: N_BATCH // 40] if i == 0 else v[None, : N_BATCH // 50]
          for i, v in enumerate(x_ro)]
    expect = [np.array(o, copy=True) for o in outputs(spec.call(*x_ro), spec)]
    expect_b = [np.array(o, copy=True) for o in outputs(spec.call(*xb), spec)]
    f32 = [v.astype(np.float32) for v in x_ro]
    expect32 = [np.array(o, copy=True) for o in outputs(spec.call(*f32), spec)]
    outs = {}

    def work(k):
        for j in range(N_CALLS):
            if j % 3 == 0:
                got, exp = spec.call(*x_ro), expect
            elif j % 3 == 1:
                got, exp = spec.call(*xb), expect_b
            else:
                got, exp = spec.call(*f32), expect32
            for o, e in zip(outputs(got, spec), exp):
                np.testing.assert_array_equal(o, e)
        if spec.takes_out:
            out = np.empty_like(expect[0])
            outs[k] = out
            spec.call(*x_ro, out=out)

    _run_threads(work)
    for out in outs.values():
        np.testing.assert_array_equal(out, expect[0])


@pytest.mark.parametrize("spec", param(pred=lambda s: s.refuses is not None))
def test_threads_errors(spec):
    """Errors raised concurrently carry their own counts and indices."""
    def work(k):
        x = inputs(spec, (100,), np.random.default_rng(k))
        if spec.refuses == "zero_quat":
            i = [a.kind for a in spec.args].index("quat")
            x[i][k::N_THREADS + 1] = 0
        elif spec.refuses in ("zero_axis", "zero_vec"):
            x[0][k::N_THREADS + 1] = 0
            x[1][:] = 1.0
        else:
            x[0][k::N_THREADS + 1] *= -1
        n = len(range(k, 100, N_THREADS + 1))
        for _ in range(N_CALLS // 4):
            with pytest.raises(ValueError, match=rf"\({n} of 100, first at index \({k},\)\)"):
                spec.call(*x)

    _run_threads(work)
