"""Core signatures of the array functions, and their evaluation on dask arrays.

Every public array function of eigrot is a map over batch axes: it takes
arrays whose trailing ("core") axes hold one rotation each, e.g. ``(4)`` for
a quaternion or ``(3, 3)`` for a matrix, and returns arrays of the same kind.
That is written once per function, as a numpy-style generalised-ufunc
signature given to :func:`core_signature` (``"(4),(4)->(4)"`` for
``quat_multiply``). The signature is the one piece of information that the
lazy evaluation below, the documentation and the type stubs share.

Lazy evaluation. The extension refuses dask arrays where it would otherwise
convert them with ``np.asarray`` (that would compute them, whole, in one
process): it raises ``_core.LazyArrayInput``, which each public function
turns into ``defer(function, locals())``. :func:`defer` builds the result with
:func:`dask.array.apply_gufunc` from the function itself, applied chunk by
chunk to numpy blocks: chunks along the batch axes are kept, core axes are
merged into one chunk, numpy and dask arguments broadcast as in numpy, and the
dtype rules are those of the eager call (found by calling the function on
empty inputs, which also reports bad non-array arguments at once). Errors of
a chunk (a zero quaternion, a matrix that is no rotation, ``gimbal="raise"``)
surface at compute time with eigrot's message; ``gimbal="warn"`` warns once
per compute with the total count, from the one task that adds up the
chunks' counts (on a distributed cluster that task runs on a worker, so the
warning appears in that worker's log instead). ``out=`` cannot be lazy.

Nothing here imports dask until a dask array arrives.

Types. A lazy call returns dask arrays where the eager call returns numpy
arrays, and each public function keeps one declared result type, its eager
one: :func:`defer` and the lazy helpers are typed as returning what the
function they stand in for returns (``defer(fn, ...) -> R`` for ``fn`` returning
``R``). At run time a ``dask.array.Array`` stands in for the declared
``NDArray`` (it has the same shape, dtype and array methods; ``np.asarray`` or
``.compute()`` makes it one), as with any ``__array_function__`` duck array.
dask's own functions are untyped (``untyped_calls_exclude`` in pyproject.toml).
"""

from __future__ import annotations

import functools
import re
import threading
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Callable, NamedTuple, TypeVar, cast

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

    from ._statistics import _Align2, _Align3

F = TypeVar("F", bound=Callable[..., Any])
R = TypeVar("R")

__all__ = ["CoreSignature", "core_signature", "defer", "signatures"]


class CoreSignature(NamedTuple):
    """The core shapes of a function's array arguments and results."""

    text: str
    """The signature as written, e.g. ``"(4),(4)->(4)"``."""
    args: tuple[str, ...]
    """Names of the array parameters, in the order of ``ins``."""
    ins: tuple[tuple[int | None, ...], ...]
    """Core shape of each array argument; None for a size that varies (the
    angles of ``euler_to_matrix``: as many as the sequence has axes)."""
    outs: tuple[tuple[int | None, ...], ...]
    what: str | None = None
    """For functions with a gimbal policy: the angles' description in the
    lazy call's warning (default: the Euler sequence, or omega-phi-kappa)."""


_REGISTRY: dict[str, Callable[..., Any]] = {}
_GROUP = re.compile(r"\(([^()]*)\)")


def _parse(text: str) -> tuple[tuple[tuple[int | None, ...], ...],
                               tuple[tuple[int | None, ...], ...]]:
    lhs, sep, rhs = text.replace(" ", "").partition("->")
    if not sep:
        raise ValueError(f"core_signature: no '->' in {text!r}")

    def groups(side: str) -> tuple[tuple[int | None, ...], ...]:
        found = _GROUP.findall(side)
        if ",".join(f"({g})" for g in found) != side:
            raise ValueError(f"core_signature: cannot read {side!r} in {text!r}")
        return tuple(tuple(int(d) if d.isdigit() else None for d in g.split(",") if d)
                     for g in found)

    return groups(lhs), groups(rhs)


def core_signature(text: str, args: tuple[str, ...] | None = None,
                   what: str | None = None) -> Callable[[F], F]:
    """Record ``text`` as the core signature of the decorated function.

    ``args`` names the array parameters in the signature's order; by default
    the function's first positional parameters. The function is returned
    unchanged (no wrapper: a call costs what it cost before).
    """
    ins, outs = _parse(text)

    def deco(fn: F) -> F:
        names = args
        if names is None:
            # The leading positional parameters, read off the code object: at import
            # time, for every public function (``inspect`` alone costs milliseconds).
            code = getattr(fn, "__wrapped__", fn).__code__
            names = tuple(code.co_varnames[: min(code.co_argcount, len(ins))])
        if len(names) != len(ins):
            raise ValueError(f"core_signature: {fn.__name__} has {len(ins)} core inputs in "
                             f"{text!r} but names {names!r}")
        # An attribute on the function itself (no wrapper); setattr, as functions
        # declare no such attribute for the type checker.
        setattr(fn, "__eigrot_signature__",  # noqa: B010
                CoreSignature(text, tuple(names), ins, outs, what))
        _REGISTRY[fn.__name__] = fn
        return fn

    return deco


def signatures() -> dict[str, CoreSignature]:
    """The core signature of every registered public function, by name."""
    return {name: _signature(fn) for name, fn in sorted(_REGISTRY.items())}


def _signature(fn: Callable[..., Any]) -> CoreSignature:
    sig = getattr(fn, "__eigrot_signature__", None)
    if not isinstance(sig, CoreSignature):
        raise TypeError(f"{getattr(fn, '__name__', fn)!r} has no core signature "
                        "(@core_signature)")
    return sig


# ---------------------------------------------------------------------------
# Gimbal-lock warnings of lazy calls: collected per chunk, warned once.

_tls = threading.local()


def gimbal_collector() -> list[int] | None:
    """The list into which the current thread's gimbal counts go, if any.

    The Euler extractions call this before warning: inside a lazy chunk it is
    a list (the count is appended and nothing is warned), else None.
    """
    return getattr(_tls, "gimbal", None)


def _run_chunk(fn: Callable[..., Any], names: tuple[str, ...], static: dict[str, Any],
               count_gimbal: bool, *arrays: Any) -> Any:
    kw = dict(static)
    kw.update(zip(names, arrays))
    if not count_gimbal:
        return fn(**kw)
    import numpy as np

    counts: list[int] = []
    _tls.gimbal = counts
    try:
        res = fn(**kw)
    finally:
        _tls.gimbal = None
    # The chunk's count, at its first element (the rest zeros): summed lazily.
    n = np.zeros(np.shape(res)[:-1], dtype=np.int64)
    if n.size:
        n.flat[0] = sum(counts)
    return res, n


def _warn_total(fn_name: str, what: str, total: Any, size: int) -> Any:
    import warnings

    from ._errors import GimbalLockWarning
    from ._euler import GIMBAL_ATOL

    count = int(total)
    if count:
        warnings.warn(
            f"{fn_name}: {count} of {size} rotation{'s' if size != 1 else ''} within "
            f"{GIMBAL_ATOL:g} rad of gimbal lock for {what} (a lazy call; counted over all "
            "chunks); only the sum or difference of the first and third angle is well "
            "determined there (the angles returned still reproduce the rotation; where the "
            "split is undetermined the third angle is 0)",
            GimbalLockWarning,
            stacklevel=2,
        )
    return total


def _gate(block: Any, _total: Any) -> Any:
    return block


@functools.cache
def _parameters(fn: Callable[..., Any]) -> tuple[str, ...]:
    import inspect  # only on the lazy path (dask arrays): slow to import

    return tuple(inspect.signature(fn).parameters)


def _is_lazy(x: Any) -> bool:
    return hasattr(x, "__dask_graph__") and not isinstance(x, (int, float))


def defer(fn: Callable[..., R], frame_locals: Mapping[str, object]) -> R:
    """The lazy result of ``fn`` called with the arguments in ``frame_locals``.

    Called by a public function (with its ``locals()``) when the extension met
    a dask array among its arguments. Typed as ``fn``'s result: at run time a
    dask array (or a tuple of them) stands in for the declared numpy arrays.
    """
    import numpy as np

    try:
        import dask.array as da
    except ImportError as e:  # pragma: no cover - a dask array came, so dask is there
        raise ImportError(f"{fn.__name__}: dask arrays need dask: pip install "
                          "\"eigrot[dask]\"") from e

    sig = _signature(fn)
    name = fn.__name__
    kwargs = {p: frame_locals[p] for p in _parameters(fn) if p in frame_locals}
    out = kwargs.pop("out", None)
    if out is not None:
        raise ValueError(f"{name}: out= cannot be used with dask arrays (got "
                         f"{type(out).__name__}); use the returned lazy array, or "
                         "dask.array.store into an existing array")
    # Array arguments: dask arrays and anything array-like that is not a Python
    # scalar. Python floats and ints stay out of the graph (they do not decide
    # the precision), as do None-valued optional arrays.
    lazy_names: list[str] = []
    lazy_vals: list[Any] = []  # numpy and dask arrays
    lazy_cores: list[tuple[int | None, ...]] = []
    static: dict[str, Any] = {}
    for arg, core in zip(sig.args, sig.ins):
        v = kwargs.pop(arg)
        if v is None or (isinstance(v, (int, float)) and not _is_lazy(v)):
            static[arg] = v
            continue
        if not _is_lazy(v):
            v = np.asarray(v)
        lazy_names.append(arg)
        lazy_vals.append(v)
        lazy_cores.append(core)
    static.update(kwargs)
    count_gimbal = static.get("gimbal") == "warn"

    # Probe: the eager function on empty inputs of the same dtypes and core
    # shapes gives the output dtypes and core shapes, and reports bad
    # non-array arguments (a wrong sequence string, ...) now, not at compute time.
    probe_kw = dict(static)
    for i, (arg, v, core) in enumerate(zip(lazy_names, lazy_vals, lazy_cores)):
        tail = tuple(v.shape[v.ndim - len(core):]) if v.ndim >= len(core) else None
        if tail is None or any(c is not None and c != t for c, t in zip(core, tail)):
            probe_kw[arg] = np.empty(v.shape, dtype=v.dtype)  # the eager shape error
        else:
            lazy_cores[i] = tail
            probe_kw[arg] = np.empty((0,) + tail, dtype=v.dtype)
    probe: Any = fn(**probe_kw)  # numpy arrays (or a tuple of them): R is their type
    results = probe if isinstance(probe, tuple) else (probe,)
    # Names for apply_gufunc: every core axis its own name (sizes are fixed).
    in_specs = ",".join(
        "(" + ",".join(f"i{k}_{j}" for j in range(len(core))) + ")"
        for k, core in enumerate(lazy_cores))
    out_cores = [r.shape[1:] for r in results]
    out_specs = [
        "(" + ",".join(f"o{k}_{j}" for j in range(len(core))) + ")"
        for k, core in enumerate(out_cores)]
    output_sizes = {f"o{k}_{j}": d for k, core in enumerate(out_cores)
                    for j, d in enumerate(core)}
    dtypes = [r.dtype for r in results]
    if count_gimbal:
        out_specs.append("()")
        dtypes.append(np.dtype(np.int64))
    gu_sig = in_specs + "->" + (",".join(out_specs) if len(out_specs) > 1 else out_specs[0])
    # Core axes one chunk each, batch chunks as they are (rechunked explicitly:
    # apply_gufunc's allow_rechunk may also split the batch axes).
    for i, (v, core) in enumerate(zip(lazy_vals, lazy_cores)):
        if _is_lazy(v) and len(core) and any(len(c) != 1 for c in v.chunks[v.ndim - len(core):]):
            lazy_vals[i] = v.rechunk(v.chunks[:v.ndim - len(core)] + tuple((d,) for d in core))
    chunk_fn = functools.partial(_run_chunk, fn, tuple(lazy_names), static, count_gimbal)
    res = da.apply_gufunc(
        chunk_fn, gu_sig, *lazy_vals,
        output_dtypes=dtypes if len(dtypes) > 1 else dtypes[0],
        output_sizes=output_sizes, vectorize=False,
    )
    if count_gimbal:
        *outs, counts = res
        seq = static.get("seq")
        what = sig.what or (f"sequence {seq!r}" if seq is not None
                            else "omega-phi-kappa (phi = +-90 deg)")
        # One task warns: a delayed, not a blockwise layer (dask would fuse a
        # blockwise step into every block that depends on it, warning per block).
        from dask.delayed import delayed

        total = da.from_delayed(
            delayed(_warn_total, pure=True)(name, what, counts.sum(), int(np.prod(counts.shape))),
            shape=(), dtype=np.int64)
        outs = [da.map_blocks(_gate, o, total, dtype=o.dtype) if o.ndim else o for o in outs]
        return cast(R, tuple(outs) if len(outs) > 1 else outs[0])  # dask for R
    return cast(R, res)  # dask arrays standing in for fn's declared result


# ---------------------------------------------------------------------------
# Reductions: quat_mean and align_vectors as tree reductions of additive sums.


def any_lazy(*xs: Any) -> bool:
    """Whether any argument is a dask array (the reductions test this first)."""
    return any(_is_lazy(x) for x in xs)


def _asdask(x: Any) -> Any:
    import dask.array as da
    import numpy as np

    return x if _is_lazy(x) else da.from_array(np.asarray(x), chunks=-1)


def _mean_block(axes: tuple[int, ...], nsums: int, q: Any, w: Any = None) -> Any:
    import numpy as np

    from ._statistics import _quat_mean_sums

    kept = tuple(1 if i in axes else d for i, d in enumerate(q.shape[:-1]))
    if q.size == 0:  # an empty chunk adds nothing
        return np.zeros((*kept, nsums), dtype=_mean_block_dtype(q.dtype))
    s = _quat_mean_sums(q, w, axes)
    return s.reshape(*kept, nsums)


@functools.cache
def _mean_block_dtype(dt: Any) -> Any:
    import numpy as np

    from ._statistics import _quat_mean_sums

    return _quat_mean_sums(np.ones((1, 4), dtype=dt)).dtype


def quat_mean(q: Any, weights: Any, axis: Any, out: Any) -> NDArray[np.floating]:
    """Lazy :func:`eigrot.quat_mean`: per-chunk sums, dask's tree sum, finish."""
    import dask.array as da
    import numpy as np

    from ._statistics import QUAT_MEAN_SUMS, _axes, _quat_mean_finish, quat_mean

    if out is not None:
        raise ValueError("quat_mean: out= cannot be used with dask arrays; use the returned "
                         "lazy array")
    q = _asdask(q)
    # Shapes, dtypes and the axis argument checked now, eagerly, on empty stand-ins.
    if q.ndim < 1 or q.shape[-1] != 4:
        quat_mean(np.empty(q.shape, dtype=q.dtype))  # the eager error
    dt = quat_mean(np.ones((1, 4), dtype=q.dtype)).dtype
    batch = q.shape[:-1]
    nb = len(batch)
    axes = _axes("quat_mean", axis, nb, batch)
    if any(batch[i] == 0 for i in axes):
        quat_mean(np.empty(q.shape, dtype=q.dtype), axis=axis)  # the eager error
    q = q.rechunk(q.chunks[:-1] + ((4,),))
    ind = tuple(range(nb + 1))
    args: list[Any] = [q, ind]
    if weights is not None:
        w = weights if _is_lazy(weights) else np.asarray(weights)
        try:
            w = da.broadcast_to(w, batch)
        except ValueError:
            raise ValueError(f"quat_mean: argument 'weights' of shape {w.shape} does not "
                             f"broadcast to the batch shape {batch} of 'q'") from None
        args += [w.rechunk(q.chunks[:-1]), ind[:-1]]
    adjust = {i: 1 for i in axes}
    adjust[nb] = QUAT_MEAN_SUMS
    sums = da.blockwise(functools.partial(_mean_block, axes, QUAT_MEAN_SUMS), ind, *args,
                        adjust_chunks=adjust, dtype=_mean_block_dtype(q.dtype),
                        concatenate=True)
    total = sums.sum(axis=axes) if axes else sums
    # A dask array standing in for the NDArray of eigrot.quat_mean (module docstring).
    return cast("NDArray[np.floating]",
                total.map_blocks(_quat_mean_finish, dtype=dt, chunks=total.chunks[:-1] + ((4,),)))


def _align_block(nsums: int, a: Any, b: Any, w: Any = None) -> Any:
    import numpy as np

    from ._statistics import _align_vectors_sums

    shape = a.shape[:-2] + (1, nsums)
    if a.shape[-2] == 0:
        return np.zeros(shape, dtype=np.result_type(a.dtype, b.dtype, np.float32))
    return _align_vectors_sums(a, b, w).reshape(shape)


def _align_finish(sens: bool, total: Any) -> Any:
    import numpy as np

    from ._statistics import _align_vectors_finish

    res = _align_vectors_finish(total, sens)
    parts = [res[0]]
    if len(res) == 3:  # sens: the sensitivity matrices, flattened after q
        parts.append(res[2].reshape(*res[2].shape[:-2], 9))
    return np.concatenate(parts, axis=-1)


def _rssd_block(a: Any, b: Any, q: Any, w: Any = None) -> Any:
    import numpy as np

    from . import _core

    if a.shape[-2] == 0:
        return np.zeros(a.shape[:-2] + (1,), dtype=q.dtype)
    r = np.asarray(_core._align_vectors_rssd(a, b, w, q))  # a chunk: never a scalar
    return (r * r)[..., None]


def align_vectors(a: Any, b: Any, weights: Any, return_sensitivity: bool
                  ) -> _Align2 | _Align3:
    """Lazy :func:`eigrot.align_vectors`: per-chunk sums over the pairs, dask's
    tree sum, the finish per set; rssd from a second pass over the vectors."""
    import dask.array as da
    import numpy as np

    from ._statistics import ALIGN_SUMS, _pair_arrays, align_vectors

    a, b = _asdask(a), _asdask(b)
    # Shapes and keywords checked now, on empty stand-ins of the same core shapes.
    pa = np.empty((0,) * max(a.ndim - 1, 0) + a.shape[-1:], dtype=a.dtype)
    pb = np.empty((0,) * max(b.ndim - 1, 0) + b.shape[-1:], dtype=b.dtype)
    _pair_arrays("align_vectors", pa, pb)
    if a.ndim == 1:
        a = a[None]
    if b.ndim == 1:
        b = b[None]
    if a.shape[-2] != b.shape[-2]:
        _pair_arrays("align_vectors", np.empty(a.shape), np.empty(b.shape))  # eager error
    n = a.shape[-2]
    one = np.ones((1, n if n else 1, 3))
    res_dtype = align_vectors(one.astype(a.dtype), one.astype(b.dtype),
                              return_sensitivity=False)[0].dtype
    a, b = da.broadcast_arrays(a, b)
    if weights is not None:
        w = weights if _is_lazy(weights) else np.asarray(weights)
        try:
            w = da.broadcast_to(w, a.shape[:-1])
        except ValueError:
            raise ValueError(f"align_vectors: argument 'weights' of shape {w.shape} does not "
                             f"broadcast to {a.shape[:-1]}") from None
    else:
        w = None
    a = a.rechunk(a.chunks[:-1] + ((3,),))
    b = b.rechunk(a.chunks)
    nb = a.ndim - 2
    ind = tuple(range(nb + 2))
    args: list[Any] = [a, ind, b, ind]
    if w is not None:
        w = w.rechunk(a.chunks[:-1])
        args += [w, ind[:-1]]
    sums = da.blockwise(functools.partial(_align_block, ALIGN_SUMS), ind, *args,
                        adjust_chunks={nb: 1, nb + 1: ALIGN_SUMS}, dtype=np.float64,
                        concatenate=True)
    total = sums.sum(axis=nb)  # (..., ALIGN_SUMS): the tree reduction over the pairs
    width = 4 + (9 if return_sensitivity else 0)
    packed = total.map_blocks(functools.partial(_align_finish, bool(return_sensitivity)),
                              dtype=res_dtype, chunks=total.chunks[:-1] + ((width,),))
    q = packed[..., :4]
    qi = tuple(range(nb)) + (nb + 2,)
    rargs: list[Any] = [a, ind, b, ind, q, qi]
    if w is not None:
        rargs += [w, ind[:-1]]
    sq = da.blockwise(_rssd_block, ind[:-1], *rargs, adjust_chunks={nb: 1}, dtype=res_dtype,
                      concatenate=True)
    rssd = da.sqrt(sq.sum(axis=nb))
    if return_sensitivity:
        sens = packed[..., 4:].reshape(*packed.shape[:-1], 3, 3)
        return q, rssd, sens  # dask arrays standing in for the NDArrays (module docstring)
    return q, rssd


# ---------------------------------------------------------------------------
# Scans along a batch axis (quat_continuous, unwrap_euler): each chunk continues
# from the last usable output sample of the chunks before it along that axis.


def _usable(x: Any, ncore: int, nonzero: bool) -> Any:
    """Per element of the batch: finite (and for quaternions non-zero)."""
    import numpy as np

    core_axes = tuple(range(x.ndim - ncore, x.ndim))
    ok = np.all(np.isfinite(x), axis=core_axes)
    if nonzero:
        ok &= np.any(x != 0, axis=core_axes)
    return ok


def _scan_block(fn: Callable[..., Any], axis: int, kwargs: dict[str, Any], block: Any,
                prev: Any) -> Any:
    import numpy as np

    if prev is None or block.shape[axis] == 0:
        return fn(block, axis=axis, **kwargs)
    joined = np.concatenate([prev, block], axis=axis)
    res = fn(joined, axis=axis, **kwargs)
    return np.take(res, np.arange(1, res.shape[axis]), axis=axis)


def _scan_carry(axis: int, ncore: int, nonzero: bool, out: Any, prev: Any) -> Any:
    """Each series' last usable output sample (keepdims along ``axis``); where a
    series has none in this chunk, its carry from before (or its last sample)."""
    import numpy as np

    n = out.shape[axis]
    if n == 0:
        return prev
    ok = _usable(out, ncore, nonzero)
    last = n - 1 - np.argmax(np.flip(ok, axis=axis), axis=axis)  # last True, per series
    have = np.any(ok, axis=axis)
    last = np.where(have, last, n - 1)
    idx = np.expand_dims(last, axis)
    idx = idx.reshape(idx.shape + (1,) * ncore)
    res = np.take_along_axis(out, idx, axis=axis)
    if prev is not None:
        keep = np.expand_dims(have, axis).reshape(idx.shape)
        res = np.where(keep, res, prev)
    return res


def scan(fn: Callable[..., R], x: Any, axis: int, ncore: int, *, nonzero: bool,
         **kwargs: Any) -> R:
    """Lazy ``fn(x, axis=axis, **kwargs)`` for a scan along batch axis ``axis``
    (normalised, >= 0): ``fn`` keeps the first sample of a series and continues
    from it, so chunk k is computed as ``fn([carry_{k-1}, chunk_k])[1:]`` with
    the carry the last usable (finite; non-zero for quaternions) output sample
    before it. Chunks along the other axes stay independent; along ``axis``
    they are computed in order, one chunk in memory at a time."""
    import dask.array as da
    import numpy as np
    from dask.base import tokenize
    from dask.highlevelgraph import HighLevelGraph

    probe: Any = fn(np.ones((2,) * (x.ndim - ncore) + x.shape[x.ndim - ncore:], dtype=x.dtype),
               axis=axis, **kwargs)
    core = x.ndim - ncore
    x = x.rechunk(x.chunks[:core] + tuple((d,) for d in x.shape[core:]))
    name = "eigrot-scan-" + tokenize(fn.__name__, x, axis, kwargs)
    carry = name + "-carry"
    dsk: dict[Any, Any] = {}
    for idx in np.ndindex(*x.numblocks):
        k = idx[axis]
        prev = (carry, *idx[:axis], k - 1, *idx[axis + 1:]) if k else None
        dsk[(name, *idx)] = (_scan_block, fn, axis, kwargs, (x.name, *idx), prev)
        dsk[(carry, *idx)] = (_scan_carry, axis, ncore, nonzero, (name, *idx), prev)
    graph = HighLevelGraph.from_collections(name, dsk, dependencies=[x])
    return cast(R, da.Array(graph, name, chunks=x.chunks, dtype=probe.dtype))  # dask for R


def scan_call(fn: Callable[..., R], name: str, x: Any, axis: Any, out: Any, ncore: int,
              nonzero: bool, **kwargs: Any) -> R:
    """The lazy path of a public scan function (quat_continuous, unwrap_euler):
    ``out=`` refused, the axis checked on an empty stand-in of the same batch
    rank (the eager error), then :func:`scan`."""
    import numpy as np

    if out is not None:
        raise ValueError(f"{name}: out= cannot be used with dask arrays; use the returned "
                         "lazy array")
    nb = x.ndim - ncore
    fn(np.empty((0,) * nb + tuple(x.shape[nb:]), dtype=x.dtype) if nb >= 0 else
       np.empty(x.shape, x.dtype), axis=axis, **kwargs)  # eager errors: shape, axis
    if nb <= 0:
        return cast(R, x.map_blocks(lambda b: fn(b, axis=axis, **kwargs), dtype=x.dtype))
    ax = axis + nb if axis < 0 else axis
    return scan(fn, x, ax, ncore, nonzero=nonzero, **kwargs)
