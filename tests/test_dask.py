"""eigrot on dask arrays: every array function, lazily and chunk by chunk.

Driven by the robustness battery's table (tests/robust/specs.py): every public
array function with a row there is called on chunked dask arrays (ragged and
empty chunks, core axes split across chunks) and compared bit for bit with the
same call on the numpy arrays, on dask's threaded scheduler and on a
distributed cluster of two worker processes started here (loopback only).
"""

from __future__ import annotations

import re
import warnings

import eigrot
import numpy as np
import pytest
from eigrot import _lazy
from robust import specs

da = pytest.importorskip("dask.array")
dask = pytest.importorskip("dask")

# Reductions and the Rotation objects have their own lazy paths (below / none).
ARRAY_SPECS = [s for s in specs.available()]


def _as_tuple(r):
    return r if isinstance(r, tuple) else (r,)


def _chunked(x: np.ndarray, batch_chunks: tuple) -> da.Array:
    """x as a dask array with the given chunks along the batch axes and the core
    axes split in two where they can be (so that merging them is exercised)."""
    core = x.shape[len(batch_chunks):]
    core_chunks = tuple((1, d - 1) if d > 1 else (d,) for d in core)
    return da.from_array(x, chunks=batch_chunks + core_chunks)


# ---------------------------------------------------------------------------
# The signature table and the battery's table agree.


#: functions with a lazy path of their own: reductions (tree reductions of sums) and
#: scans along an axis (chunk after chunk); they have no per-element core signature
OWN_LAZY_PATH = {"quat_mean", "align_vectors", "quat_continuous", "unwrap_euler"}


@pytest.mark.parametrize("spec", specs.param(pred=lambda s: s.name not in OWN_LAZY_PATH))
def test_every_array_function_has_its_core_signature(spec):
    sig = getattr(spec.func, "__eigrot_signature__", None)
    assert sig is not None, f"{spec.name} has no core_signature"
    # the battery's array arguments (it may pass some as fixed values) are among the
    # signature's, with the same core shapes
    for arg in spec.args:
        assert arg.name in sig.args, (spec.name, arg.name, sig.args)
        core = sig.ins[sig.args.index(arg.name)]
        assert len(core) == len(arg.core)
        assert all(c is None or c == a for c, a in zip(core, arg.core)), (spec.name, core)
    # the results' core shapes, with the signature's named sizes ("(n)->(3,3,n)": n is
    # the angles' count) bound from the battery's arguments
    lhs, rhs = sig.text.replace(" ", "").split("->")
    groups = [[d for d in g.split(",") if d] for g in re.findall(r"\(([^()]*)\)", lhs)]
    sizes: dict[str, int] = {}
    for arg in spec.args:
        for d, a in zip(groups[sig.args.index(arg.name)], arg.core):
            if not d.isdigit():
                sizes[d] = a
    outs = tuple(tuple(int(d) if d.isdigit() else sizes[d] for d in g.split(",") if d)
                 for g in re.findall(r"\(([^()]*)\)", rhs))
    assert outs == spec.out, spec.name
    assert eigrot._lazy.signatures()[spec.name] is sig


def test_signature_registry_covers_the_public_api():
    import eigrot.photogrammetry

    names = set(_lazy.signatures())
    assert names <= set(eigrot.__all__) | set(eigrot.photogrammetry.__all__)
    assert {s.name for s in ARRAY_SPECS} - OWN_LAZY_PATH <= names


# ---------------------------------------------------------------------------
# Every function: lazy result == eager result.


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("spec", specs.param(ARRAY_SPECS))
def test_lazy_equals_eager(spec, dtype):
    rng = np.random.default_rng(abs(hash(spec.name)) % 2**32)
    batch = (7, 5)
    chunks = ((3, 0, 4), (2, 3))  # ragged, with an empty chunk
    xs = [x.astype(dtype) for x in specs.inputs(spec, batch, rng)]
    lazy = spec.call(*[_chunked(x, chunks) for x in xs])
    eager = spec.call(*xs)
    for lz, eg in zip(_as_tuple(lazy), _as_tuple(eager)):
        assert isinstance(lz, da.Array), spec.name
        assert lz.dtype == eg.dtype and lz.shape == eg.shape
        assert lz.chunks[:2] == chunks  # batch chunks kept
        assert all(len(c) == 1 for c in lz.chunks[2:])  # core axes one chunk
        got = lz.compute(scheduler="threads")
        if spec.name in ("align_vectors", "quat_mean"):
            # tree reductions add the chunks' sums in another order: equal to rounding
            tol = 1e-5 if dtype == np.float32 else 1e-13
            np.testing.assert_allclose(got, eg, rtol=tol, atol=tol)
        else:
            np.testing.assert_array_equal(got, eg)


def test_broadcasting_between_dask_and_numpy():
    rng = np.random.default_rng(1)
    p = rng.normal(size=(6, 1, 4))
    q = rng.normal(size=(3, 4))
    lazy = eigrot.quat_multiply(da.from_array(p, chunks=(2, 1, 4)), q)
    assert lazy.shape == (6, 3, 4)
    np.testing.assert_array_equal(lazy.compute(), eigrot.quat_multiply(p, q))
    # a Python float does not decide the precision, lazily either
    axis = da.from_array(rng.normal(size=(5, 3)).astype(np.float32), chunks=2)
    r = eigrot.axis_angle_to_quat(axis, 0.5)
    assert r.dtype == np.float32
    np.testing.assert_array_equal(r.compute(), eigrot.axis_angle_to_quat(axis.compute(), 0.5))


def test_keywords_pass_through():
    rng = np.random.default_rng(2)
    a = rng.uniform(-80, 80, size=(9, 3))
    lazy = eigrot.euler_to_matrix(da.from_array(a, chunks=4), "ZYX", degrees=True, passive=True)
    np.testing.assert_array_equal(lazy.compute(),
                                  eigrot.euler_to_matrix(a, "ZYX", degrees=True, passive=True))
    M = eigrot.euler_to_matrix(a, "ZYX", degrees=True)
    lazy = eigrot.matrix_to_euler(da.from_array(M, chunks=(4, 3, 3)), "ZYX", degrees=True)
    np.testing.assert_allclose(lazy.compute(), a, atol=1e-10)


# ---------------------------------------------------------------------------
# Errors and warnings.


def test_bad_non_array_arguments_fail_at_once():
    M = da.from_array(np.tile(np.eye(3), (4, 1, 1)), chunks=(2, 3, 3))
    with pytest.raises(ValueError, match="matrix_to_euler.*seq"):
        eigrot.matrix_to_euler(M, "xyq")
    with pytest.raises(ValueError, match="matrix_to_euler: argument 'gimbal'"):
        eigrot.matrix_to_euler(M, "xyz", gimbal="loud")
    with pytest.raises(ValueError, match=r"quat_to_matrix: argument 'q' must have shape"):
        eigrot.quat_to_matrix(da.zeros((4, 3), chunks=2))


def test_chunk_errors_surface_at_compute_with_eigrots_message():
    q = np.tile([1.0, 0, 0, 0], (6, 1))
    q[4] = 0.0
    lazy = eigrot.quat_to_matrix(da.from_array(q, chunks=(3, 4)))  # building is fine
    with pytest.raises(ValueError, match="quat_to_matrix: zero-norm quaternion in argument 'q'"):
        lazy.compute()


def test_out_with_dask_is_a_clear_error():
    q = da.ones((4, 4), chunks=2)
    with pytest.raises(ValueError, match="quat_normalize: out= cannot be used with dask"):
        eigrot.quat_normalize(q, out=da.zeros((4, 4)))
    with pytest.raises(ValueError, match="quat_normalize: out= cannot be used with dask"):
        eigrot.quat_normalize(q, out=np.zeros((4, 4)))


def _locked_matrices(n):
    a = np.tile(np.deg2rad([10.0, 90.0, 30.0]), (n, 1))  # phi = 90: locked for xyz
    a[::2, 1] = 0.3  # every other one far from lock
    return eigrot.euler_to_matrix(a, "xyz")


def test_gimbal_warning_once_per_compute_with_the_total():
    M = _locked_matrices(12)  # 6 locked, in 4 chunks
    lazy = eigrot.matrix_to_euler(da.from_array(M, chunks=(3, 3, 3)), "xyz")
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        got = lazy.compute(scheduler="threads")
    msgs = [x for x in w if issubclass(x.category, eigrot.GimbalLockWarning)]
    assert len(msgs) == 1, [str(m.message) for m in msgs]
    assert "6 of 12 rotations" in str(msgs[0].message)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        np.testing.assert_array_equal(got, eigrot.matrix_to_euler(M, "xyz"))
    # computing again warns again (once)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        lazy.compute(scheduler="threads")
    assert sum(issubclass(x.category, eigrot.GimbalLockWarning) for x in w) == 1


def test_gimbal_raise_and_ignore_lazily():
    M = da.from_array(_locked_matrices(6), chunks=(2, 3, 3))
    with pytest.raises(eigrot.GimbalLockError, match="matrix_to_euler"):
        eigrot.matrix_to_euler(M, "xyz", gimbal="raise").compute()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        eigrot.matrix_to_euler(M, "xyz", gimbal="ignore").compute()
        eigrot.quat_to_opk(eigrot.matrix_to_quat(M), gimbal="ignore").compute()


def test_no_gimbal_warning_when_nothing_is_locked():
    M = da.from_array(eigrot.euler_to_matrix(np.full((5, 3), 0.2), "xyz"), chunks=(2, 3, 3))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        eigrot.matrix_to_euler(M, "xyz").compute()


# ---------------------------------------------------------------------------
# A distributed cluster: two worker processes on loopback, torn down at the end.


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       host="127.0.0.1", dashboard_address=None,
                                       silence_logs=40)
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


@pytest.mark.parametrize("name", ["quat_multiply", "matrix_to_opk", "matrix_to_axis_angle",
                                  "euler_to_quat", "quat_rotate"])
def test_on_a_distributed_cluster(client, name):
    spec = next(s for s in ARRAY_SPECS if s.name == name)
    rng = np.random.default_rng(7)
    xs = specs.inputs(spec, (40,), rng)
    lazy = spec.call(*[_chunked(x, ((10, 0, 17, 13),)) for x in xs])
    got = dask.compute(*_as_tuple(lazy))  # the client is the default scheduler
    for g, e in zip(got, _as_tuple(spec.call(*xs))):
        np.testing.assert_array_equal(g, e)
    assert len(client.scheduler_info()["workers"]) == 2


def test_distributed_errors_reach_the_client(client):
    q = np.tile([1.0, 0, 0, 0], (8, 1))
    q[5] = 0
    with pytest.raises(ValueError, match="quat_to_matrix: zero-norm quaternion"):
        client.compute(eigrot.quat_to_matrix(da.from_array(q, chunks=(4, 4)))).result()


def test_zarr_example_runs_in_bounded_memory(tmp_path):
    """examples/dask_zarr_opk.py at a small N: it checks its result against the
    eager call itself and prints each worker's peak RSS."""
    pytest.importorskip("zarr")
    import subprocess
    import sys
    from pathlib import Path

    ex = Path(__file__).resolve().parents[1] / "examples" / "dask_zarr_opk.py"
    r = subprocess.run([sys.executable, str(ex), "--n", "4e5", "--chunk", "1e5",
                        "--dir", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.count("peak RSS") == 2
    assert "M rotations/s" in r.stdout


# ---------------------------------------------------------------------------
# Reductions: tree reductions of additive sums, the numpy result to rounding.


def _same_rotation(q1, q2, atol):
    d = np.abs(np.sum(np.asarray(q1, float) * np.asarray(q2, float), axis=-1))
    np.testing.assert_allclose(d, 1.0, atol=atol)


@pytest.mark.parametrize("axis", [None, 0, 1, (0, 1)])
def test_quat_mean_as_a_tree_reduction(axis):
    rng = np.random.default_rng(11)
    q = rng.normal(size=(30, 6, 4)) * 0.05 + [1.0, 0.2, -0.1, 0.3]
    w = rng.uniform(0, 2, size=(30, 6))
    lq = da.from_array(q, chunks=((8, 0, 7, 15), (4, 2), (2, 2)))
    lazy = eigrot.quat_mean(lq, w, axis=axis)
    assert isinstance(lazy, da.Array)
    eager = eigrot.quat_mean(q, w, axis=axis)
    got = lazy.compute(scheduler="threads")
    assert got.shape == eager.shape and got.dtype == eager.dtype
    _same_rotation(got, eager, 1e-14)
    # the graph sums partial sums: more chunks than one task's worth
    assert len(lazy.__dask_graph__()) > 8


def test_quat_mean_lazy_errors_and_dtypes():
    q = da.from_array(np.tile([1.0, 0, 0, 0], (6, 1)), chunks=(2, 4))
    with pytest.raises(ValueError, match="quat_mean: argument 'weights' is all zero"):
        eigrot.quat_mean(q, np.zeros(6)).compute()
    with pytest.raises(ValueError, match="quat_mean: argument 'q' must have shape"):
        eigrot.quat_mean(da.ones((5, 3), chunks=2))
    with pytest.raises(ValueError, match="quat_mean: out= cannot be used with dask"):
        eigrot.quat_mean(q, out=np.zeros(4))
    r = eigrot.quat_mean(q.astype(np.float32))
    assert r.dtype == np.float32 and r.compute().dtype == np.float32


@pytest.mark.parametrize("sens", [False, True])
def test_align_vectors_as_a_tree_reduction(sens):
    rng = np.random.default_rng(12)
    R = eigrot.rotvec_to_matrix([0.3, -1.0, 2.0])
    b = rng.normal(size=(3, 50, 3))
    a = b @ R.T + rng.normal(scale=0.01, size=b.shape)
    w = rng.uniform(0.5, 2, size=(3, 50))
    la = da.from_array(a, chunks=((2, 1), (20, 0, 30), (3,)))
    res = eigrot.align_vectors(la, b, da.from_array(w, chunks=(1, 25)),
                               return_sensitivity=sens)
    eager = eigrot.align_vectors(a, b, w, return_sensitivity=sens)
    got = dask.compute(*res, scheduler="threads")
    _same_rotation(got[0], eager[0], 1e-13)
    np.testing.assert_allclose(got[1], eager[1], rtol=1e-10)
    if sens:
        np.testing.assert_allclose(got[2], eager[2], rtol=1e-9, atol=1e-15)


def test_align_vectors_lazy_with_an_infinite_weight():
    rng = np.random.default_rng(13)
    a, b = rng.normal(size=(40, 3)), rng.normal(size=(40, 3))
    w = np.ones(40)
    w[23] = np.inf
    q, rssd = eigrot.align_vectors(da.from_array(a, chunks=(10, 3)), b, w)
    qe, re = eigrot.align_vectors(a, b, w)
    _same_rotation(q.compute(), qe, 1e-13)
    np.testing.assert_allclose(rssd.compute(), re, rtol=1e-10)


def test_reductions_on_the_cluster(client):
    rng = np.random.default_rng(14)
    q = rng.normal(size=(1000, 4))
    lazy = eigrot.quat_mean(da.from_array(q, chunks=(130, 4)))
    _same_rotation(lazy.compute(), eigrot.quat_mean(q), 1e-14)
