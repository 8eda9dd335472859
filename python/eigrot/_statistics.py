"""Rotation statistics: the mean of rotations, vector alignment, random rotations.

The two reductions run in two steps in C++ (``eigrot/statistics.hpp``): an
accumulate step that adds up a few sums per set (in double, for float32 input
too) and a finish step that turns them into the result (Eigen's
``SelfAdjointEigenSolver`` for the mean, ``JacobiSVD`` for the alignment). The
sums of disjoint chunks add up to the sums of their union, so a tree
reduction (dask) can sum :func:`_quat_mean_sums` / :func:`_align_vectors_sums`
over chunks and finish once with :func:`_quat_mean_finish` /
:func:`_align_vectors_finish`.
"""

from __future__ import annotations

import math
import operator
import sys
from typing import TYPE_CHECKING, Any, Literal, Union, cast, overload

import numpy as np

from . import _core, _lazy
from ._util import flag as _flag

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, DTypeLike, NDArray
    from typing_extensions import TypeAlias

    # align_vectors' results: (q, rssd) or (q, rssd, sensitivity); rssd a numpy
    # scalar for one set of pairs.
    _Rssd: TypeAlias = Union[NDArray[np.floating], np.floating]
    _Align2: TypeAlias = tuple[NDArray[np.floating], _Rssd]
    _Align3: TypeAlias = tuple[NDArray[np.floating], _Rssd, NDArray[np.floating]]

__all__ = ["align_vectors", "quat_mean", "random_quat"]

#: Entries of the packed quaternion-mean sums (C++ ``kQuatMeanSums``): the upper
#: triangle of ``K = sum_i w_i q_i q_i^T / |q_i|^2`` over (w, x, y, z), then the
#: number of negative weights.
QUAT_MEAN_SUMS: int = int(_core._QUAT_MEAN_SUMS)
#: Entries of the packed align_vectors sums (C++ ``kAlignSums``, documented there).
ALIGN_SUMS: int = int(_core._ALIGN_SUMS)
_TRACE = (0, 4, 7, 9)

_F64: np.dtype[Any] = np.dtype(np.float64)
# numpy's names as module globals: `np.ndarray` in a function is an attribute
# lookup that Python cannot specialise (numpy's module has a __getattr__),
# about a twentieth of a microsecond each at N = 1
_ndarray = np.ndarray
_float64 = np.float64
# numpy.random.Generator, looked up on random_quat's first call with numpy.random
# loaded (a Generator argument implies it): `import eigrot` must not load it
_Generator: Any = None


def _asarray(fn: str, name: str, x: object) -> np.ndarray:
    """np.asarray with the error naming the function and the argument (the
    dtype itself is checked by the extension, which names them too)."""
    if x is None:
        raise TypeError(f"{fn}: argument '{name}' must be an array of real numbers, got None")
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{fn}: argument '{name}' must be an array of real numbers, got a string")
    try:
        return np.asarray(x)
    except (TypeError, ValueError) as e:
        raise ValueError(
            f"{fn}: argument '{name}' could not be read as an array ({type(x).__name__}): {e}"
        ) from None


def _index_str(flat: int, shape: tuple[int, ...]) -> str:
    if not shape:
        return "()"
    return str(tuple(int(i) for i in np.unravel_index(flat, shape)))


def _axes(fn: str, axis: object, nb: int, batch: tuple[int, ...]) -> tuple[int, ...]:
    """numpy's rule for `axis` over the nb batch axes: None = all, an int or a
    tuple of ints, negative counting from the end, no repeats."""
    if axis is None:
        return tuple(range(nb))
    items = axis if isinstance(axis, tuple) else (axis,)
    out = []
    for a in items:
        if isinstance(a, (bool, np.bool_)):
            raise TypeError(f"{fn}: argument 'axis' must be None, an int or a tuple of ints, "
                            f"got {axis!r}")
        try:
            i = operator.index(a)
        except TypeError:
            raise TypeError(f"{fn}: argument 'axis' must be None, an int or a tuple of ints, "
                            f"got {axis!r}") from None
        if not -nb <= i < nb:
            raise np.exceptions.AxisError(
                f"{fn}: axis {i} is out of bounds for the batch shape {batch} of 'q' "
                f"({nb} batch axes)")
        out.append(i % nb)
    if len(set(out)) != len(out):
        raise ValueError(f"{fn}: argument 'axis' repeats an axis: {axis!r}")
    return tuple(sorted(out))


# ---------------------------------------------------------------------------
# Mean


def _quat_mean_sums(q: ArrayLike, weights: ArrayLike | None = None, axis: object = None
                    ) -> np.ndarray:
    """Packed additive sums of :func:`quat_mean` (private; for tree reductions).

    Returns an array of shape ``(*kept_batch_axes, QUAT_MEAN_SUMS)``: sums of
    disjoint sets add up element by element; :func:`_quat_mean_finish` turns
    them into means. Raises for zero quaternions; negative weights are
    counted in the sums and reported by the finish step.
    """
    fn = "quat_mean"
    qa = q if type(q) is np.ndarray else _asarray(fn, "q", q)
    if qa.ndim < 1 or qa.shape[-1] != 4:
        raise ValueError(f"{fn}: argument 'q' must have shape (..., 4), got shape {qa.shape}")
    batch = qa.shape[:-1]
    if weights is None and axis is None and qa.size:  # the mean of all: no regrouping
        return _core._quat_mean_sums(qa.reshape(qa.size // 4, 4), None)
    wa = None
    if weights is not None:
        if type(weights) in (int, float):  # a Python scalar does not decide the precision
            f32 = qa.dtype.kind == "f" and qa.dtype.itemsize <= 4
            wa = np.asarray(weights, np.float32 if f32 else np.float64)
        else:
            wa = _asarray(fn, "weights", weights)
        try:
            full = np.broadcast_shapes(batch, wa.shape)
        except ValueError:
            raise ValueError(f"{fn}: the batch shapes of the arguments do not broadcast: 'q' "
                             f"{batch}, 'weights' {wa.shape}") from None
        if full != batch:
            qa = np.broadcast_to(qa, (*full, 4))
            batch = full
        wa = np.broadcast_to(wa, batch)
    nb = len(batch)
    axes = _axes(fn, axis, nb, batch)
    keep = [i for i in range(nb) if i not in axes]
    kept = tuple(batch[i] for i in keep)
    m = math.prod(batch[i] for i in axes)
    if m == 0 and math.prod(kept) != 0:
        raise ValueError(f"{fn}: the mean of no rotations is undefined (argument 'q' has batch "
                         f"shape {batch}, the reduced axes {axes} are empty)")
    perm = (*keep, *axes)
    qg = qa.transpose(*perm, nb).reshape(*kept, m, 4)
    wg = None if wa is None else wa.transpose(*perm).reshape(*kept, m)
    return _core._quat_mean_sums(qg, wg)


def _quat_mean_finish(sums: ArrayLike, *, out: NDArray[np.floating] | None = None
                      ) -> NDArray[np.floating]:
    """Means from packed sums (private; see :func:`_quat_mean_sums`).

    Raises ``ValueError`` for negative weights and for sets whose weights are
    all zero."""
    fn = "quat_mean"
    s = np.asarray(sums)
    if s.ndim == 1 and _core._quat_mean_sums_ok(s):  # one mean that passes the tests below
        return _core._quat_mean_finish(s, out)
    neg = s[..., 10] > 0
    if np.any(neg):
        raise ValueError(f"{fn}: argument 'weights' must be >= 0, got {int(s[..., 10].sum())} "
                         "negative weight(s)")
    tr = s[..., _TRACE[0]] + s[..., _TRACE[1]] + s[..., _TRACE[2]] + s[..., _TRACE[3]]
    zero = tr == 0
    if np.any(zero):
        first = int(np.flatnonzero(zero)[0])
        raise ValueError(
            f"{fn}: argument 'weights' is all zero for {int(zero.sum())} of {zero.size} "
            f"mean(s) (first at index {_index_str(first, zero.shape)}): the mean is undefined")
    return _core._quat_mean_finish(s, out)


def quat_mean(q: ArrayLike, weights: ArrayLike | None = None, *, axis: object = None,
              out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Weighted mean of rotations: the chordal L2 mean, by Markley's method.

    The mean ``q`` minimises ``sum_i w_i |R(q_i) - R(q)|_F^2`` (the squared
    Frobenius distances of the rotation matrices). It is the unit eigenvector
    of the largest eigenvalue of ``K = sum_i w_i q_i q_i^T / |q_i|^2``
    (Markley, Cheng, Crassidis, Oshman, "Averaging quaternions", 2007), the
    same as scipy's ``Rotation.mean``. It does not depend on the signs of the
    ``q_i`` (``q`` and ``-q`` are the same rotation).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions ``[w, x, y, z]``. They need not be unit: each counts as
        ``q / |q|`` (as scipy normalises them), so that only ``weights`` decide
        the influence of a rotation. A zero quaternion is a ``ValueError``.
    weights : array_like, optional
        Non-negative weights (default: all equal). Their shape broadcasts
        against the batch shape ``q.shape[:-1]`` (scipy's rule is the special
        case of weights broadcastable to it); the axes refer to the broadcast
        batch shape. Negative weights, and weights that are all zero
        for a mean, are a ``ValueError``. An infinite weight gives NaN.
    axis : None, int or tuple of ints, optional
        The batch axes to average over, as in numpy (``None``: all of them;
        negative values count from the last batch axis; ``()``: none, each
        rotation is its own mean).
    out : ndarray, optional
        Where to write the result (shape ``(*kept_axes, 4)``, exact dtype).

    Returns
    -------
    ndarray, shape ``(*kept_axes, 4)``
        Unit quaternions with canonical sign (``w >= 0``). Where the largest
        eigenvalue is repeated (e.g. two rotations half a turn apart, equal
        weights) the mean is not unique and one minimiser is returned.
        NaN in (quaternions or weights) gives NaN for that mean.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = eigrot.rotvec_to_quat([[0, 0, 0.1], [0, 0, 0.3]])
    >>> m = eigrot.quat_mean(q)
    >>> np.round(eigrot.quat_to_rotvec(m), 12) + 0.0
    array([0. , 0. , 0.2])
    >>> eigrot.quat_mean(np.ones((5, 3, 4)), axis=0).shape
    (3, 4)
    """
    if type(q) is _ndarray and weights is None and axis is None and out is None:
        # one mean of a float ndarray: sums, checks and finish in one C++ call
        # (the same kernels); None where the general path below must decide
        r = _core._quat_mean_one(q)
        if r is not None:
            return r
    # (an ndarray without weights is no dask input: no test, the N = 1 cost)
    if not (type(q) is np.ndarray and weights is None) and _lazy.any_lazy(q, weights):
        return _lazy.quat_mean(q, weights, axis, out)  # dask: a tree reduction of the same sums
    return _quat_mean_finish(_quat_mean_sums(q, weights, axis), out=out)


# ---------------------------------------------------------------------------
# align_vectors


def _pair_arrays(fn: str, a: ArrayLike, b: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """a and b as (..., N, 3) arrays (a single vector (3,) is one pair), with
    errors that say which shape was expected (N taken from the other one)."""
    if (type(a) is np.ndarray and type(b) is np.ndarray and a.shape[-1:] == (3,)
            and b.shape[-1:] == (3,)):  # well-formed ndarrays: the result below, directly
        aa = a[None] if a.ndim == 1 else a
        ba = b[None] if b.ndim == 1 else b
        if aa.shape[-2] == ba.shape[-2]:
            return aa, ba
    arrs = {"a": _asarray(fn, "a", a), "b": _asarray(fn, "b", b)}

    def n_of(x: np.ndarray) -> int | None:
        return x.shape[-2] if x.ndim >= 2 and x.shape[-1] == 3 else (
            1 if x.shape == (3,) else None)

    for name, other in (("a", "b"), ("b", "a")):
        x = arrs[name]
        if x.ndim < 1 or x.shape[-1] != 3:
            n = n_of(arrs[other])
            if n is None and x.ndim >= 2:
                n = x.shape[-2]
            want = f"(..., {n}, 3)" if n is not None else "(..., N, 3)"
            raise ValueError(f"{fn}: argument '{name}' must have shape {want} (N vectors per "
                             f"set, or (3,) for one), got shape {x.shape}")
    aa, ba = (x[None] if x.ndim == 1 else x for x in (arrs["a"], arrs["b"]))
    if aa.shape[-2] != ba.shape[-2]:
        raise ValueError(f"{fn}: arguments 'a' and 'b' must hold the same number N of vectors: "
                         f"'a' has shape {arrs['a'].shape}, 'b' {arrs['b'].shape} (expected "
                         f"'b' of shape (..., {aa.shape[-2]}, 3) for this 'a', or 'a' of shape "
                         f"(..., {ba.shape[-2]}, 3) for this 'b')")
    return aa, ba


def _align_vectors_sums(a: ArrayLike, b: ArrayLike, weights: ArrayLike | None = None
                        ) -> np.ndarray:
    """Packed additive sums of :func:`align_vectors` (private; for tree reductions).

    Shape ``(*batch, ALIGN_SUMS)``; sums of disjoint sets of pairs add up
    element by element; :func:`_align_vectors_finish` turns them into results.
    """
    aa, ba = _pair_arrays("align_vectors", a, b)
    return _core._align_vectors_sums(aa, ba, weights)


def _check_align_sums(s: np.ndarray, return_sensitivity: bool) -> None:
    fn = "align_vectors"
    if s.ndim == 1 and _core._align_sums_ok(s, return_sensitivity):
        return  # one set that passes (the errors come from the tests below)
    if np.any(s[..., 13] > 0):
        raise ValueError(f"{fn}: argument 'weights' must be >= 0, got {int(s[..., 13].sum())} "
                         "negative weight(s)")
    ninf = s[..., 12]
    if np.any(ninf > 1):
        raise ValueError(f"{fn}: argument 'weights' may hold at most one infinite weight per set "
                         f"of vectors, got {int(ninf.max())}")
    primary = (ninf == 1) | (s[..., 11] == 1)
    if return_sensitivity and np.any(primary):
        raise ValueError(f"{fn}: return_sensitivity=True is not available with an infinite "
                         "weight or a single vector pair (the sensitivity matrix has no meaning "
                         "there)")
    if np.any(primary):
        pa = np.where((ninf == 1)[..., None], s[..., 14:17], s[..., 20:23])
        pb = np.where((ninf == 1)[..., None], s[..., 17:20], s[..., 23:26])
        zero = primary & (np.all(pa == 0, axis=-1) | np.all(pb == 0, axis=-1))
        if np.any(zero):
            raise ValueError(f"{fn}: cannot align a zero vector: the primary pair (the one of "
                             "infinite weight, or the only pair) has a zero vector in 'a' or 'b'")


def _align_vectors_finish(sums: ArrayLike, return_sensitivity: bool = False
                          ) -> _Align2 | _Align3:
    """(q, rssd[, sensitivity]) from packed sums (private; see
    :func:`_align_vectors_sums`). The rssd here comes from the sums,
    ``sqrt(max(0, sum w (|a|^2 + |b|^2) - 2 tr(R^T B)))``, which cancels when
    the vectors align (about sqrt(rounding) instead of 0); :func:`align_vectors`
    computes it from the vectors instead."""
    s = np.asarray(sums)
    _check_align_sums(s, return_sensitivity)
    return _core._align_vectors_finish(s, return_sensitivity)


@overload
def align_vectors(a: ArrayLike, b: ArrayLike, weights: ArrayLike | None = None, *,
                  return_sensitivity: Literal[False] = False) -> _Align2: ...
@overload
def align_vectors(a: ArrayLike, b: ArrayLike, weights: ArrayLike | None = None, *,
                  return_sensitivity: Literal[True]) -> _Align3: ...
@overload
def align_vectors(a: ArrayLike, b: ArrayLike, weights: ArrayLike | None = None, *,
                  return_sensitivity: bool = False) -> _Align2 | _Align3: ...
def align_vectors(a: ArrayLike, b: ArrayLike, weights: ArrayLike | None = None, *,
                  return_sensitivity: bool = False) -> _Align2 | _Align3:
    """Rotation that best aligns vectors ``b`` to vectors ``a`` (Wahba's problem).

    The same meaning and behaviour as scipy's ``Rotation.align_vectors`` (1.17):
    the rotation ``R`` minimises ``1/2 sum_i w_i |a_i - R b_i|^2``, so that
    ``quat_rotate(q, b)`` best matches ``a``, solved with the SVD of
    ``B = sum_i w_i a_i b_i^T`` (Kabsch / Markley). The lengths of the vectors
    act as implicit weights (normalise them first to weigh all pairs equally).

    Special cases, as in scipy:

    * a single pair (N = 1): the shortest rotation taking ``b`` to ``a``;
    * one infinite weight: that pair is aligned exactly (shortest rotation),
      then the rotation about it that best aligns the others is added; its
      own contribution to ``rssd`` is 0;
    * anti-parallel primary vectors: a half turn about ``e_i x a`` with
      ``i`` the index of the smallest ``|a_i|`` (scipy's choice).

    Parameters
    ----------
    a, b : array_like, shape (..., N, 3) or (3,)
        The vectors in frames A and B, N pairs per set; batch shapes
        broadcast (each set is aligned on its own).
    weights : array_like, shape (..., N), optional
        Non-negative weights (default all 1); at most one ``inf`` per set.
    return_sensitivity : bool, optional
        Also return scipy's sensitivity matrix (an error for N = 1 or an
        infinite weight, as in scipy).

    Returns
    -------
    q : ndarray, shape (..., 4)
        Unit quaternions (canonical sign).
    rssd : ndarray, shape (...)
        ``sqrt(sum_i w_i |a_i - R b_i|^2)`` (infinite-weight pairs excluded),
        computed from the vectors after the fit.
    sensitivity : ndarray, shape (..., 3, 3)
        Only with ``return_sensitivity=True``: ``mean(w) / zeta (kappa I +
        B B^T)`` (Markley 1993; see scipy's documentation for its use as a
        covariance).

    Raises
    ------
    ValueError
        For negative weights, more than one infinite weight in a set, a zero
        vector in the primary pair, or bad shapes.

    Notes
    -----
    Unlike scipy, NaN in the input gives NaN results rather than an error.
    Degenerate sets (all vectors parallel, or zero) have no unique answer;
    one of the optimal rotations is returned (the identity for no
    information at all, as scipy).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> a = [[0, 1, 0], [0, 1, 1], [0, 1, 1]]
    >>> b = [[1, 0, 0], [1, 1.1, 0], [1, 0.9, 0]]
    >>> q, rssd = eigrot.align_vectors(a, b)
    >>> np.round(eigrot.quat_to_matrix(q), 12) + 0.0
    array([[0., 0., 1.],
           [1., 0., 0.],
           [0., 1., 0.]])
    >>> round(float(rssd), 12)
    0.141421356237
    """
    fn = "align_vectors"
    if (weights is None and type(a) is _ndarray and type(b) is _ndarray
            and (return_sensitivity is False or return_sensitivity is True)):
        # one set of float ndarrays: sums, checks, finish and rssd in one C++ call
        # (the same kernels); None where the general path below must decide
        r = _core._align_vectors_one(a, b, return_sensitivity)
        if r is not None:
            return r
    _flag(fn, "return_sensitivity", return_sensitivity)
    if (not (type(a) is np.ndarray and type(b) is np.ndarray and weights is None)
            and _lazy.any_lazy(a, b, weights)):  # dask: a tree reduction of the same sums
        return _lazy.align_vectors(a, b, weights, bool(return_sensitivity))
    aa, ba = _pair_arrays(fn, a, b)
    s = _core._align_vectors_sums(aa, ba, weights)
    _check_align_sums(s, bool(return_sensitivity))
    res = _core._align_vectors_finish(s, bool(return_sensitivity))
    q = res[0]
    rssd = _core._align_vectors_rssd(aa, ba, weights, q)
    if len(res) == 3:  # return_sensitivity
        return q, rssd, res[2]
    return q, rssd


# ---------------------------------------------------------------------------
# Random rotations


def random_quat(shape: int | tuple[int, ...] = (), *,
                rng: (int | np.random.SeedSequence | np.random.BitGenerator
                      | np.random.Generator | np.random.RandomState | None) = None,
                dtype: DTypeLike = np.float64) -> NDArray[np.floating]:
    """Uniformly distributed random rotations (Haar measure on SO(3)).

    Shoemake's method (Graphics Gems III, 1992): three uniform numbers in
    [0, 1) per rotation from ``rng`` become a quaternion uniform on the unit
    3-sphere, in C++. The angle of the rotation then has the density
    ``(1 - cos t) / pi`` on [0, pi] and its axis is uniform on the sphere.

    Parameters
    ----------
    shape : int or tuple of ints, optional
        Batch shape of the result (default: one rotation).
    rng : numpy.random.Generator, int, SeedSequence or None, optional
        The generator, or a seed for ``numpy.random.default_rng`` (the same
        seed gives the same rotations). ``None``: fresh OS entropy.
    dtype : float32 or float64, optional
        The result's dtype (the uniforms are drawn in it).

    Returns
    -------
    ndarray, shape ``(*shape, 4)``
        Unit quaternions ``[w, x, y, z]`` with canonical sign (``w >= 0``).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = eigrot.random_quat((2, 3), rng=42)
    >>> q.shape, bool(np.allclose(eigrot.quat_norm(q), 1))
    ((2, 3, 4), True)
    >>> bool(np.all(eigrot.random_quat(5, rng=7) == eigrot.random_quat(5, rng=7)))
    True
    """
    fn = "random_quat"
    global _Generator
    if _Generator is None and "numpy.random" in sys.modules:
        _Generator = sys.modules["numpy.random"].Generator
    if (type(rng) is _Generator and type(shape) is tuple and not shape
            and (dtype is _float64 or dtype is _F64)):
        # one float64 rotation: the three uniforms gen.random(3) would draw, taken
        # from the bit generator in C++ (the same stream; the call was 2/3 of the cost)
        return _core._random_quat_one(cast("np.random.Generator", rng))
    # The common arguments (the default dtype, shape () or a non-negative int)
    # without the general checks below: at N = 1 those were a third of the call.
    if dtype is np.float64 or dtype is _F64:
        dt = _F64
    else:
        try:
            dt = np.dtype(dtype)
        except TypeError:
            raise TypeError(f"{fn}: argument 'dtype' must be float32 or float64, got {dtype!r}"
                            ) from None
        if dt not in (np.dtype(np.float32), _F64):
            raise TypeError(f"{fn}: argument 'dtype' must be float32 or float64, got {dt}")
    if type(shape) is tuple and shape == ():
        dims: tuple[int, ...] = ()
    elif type(shape) is int and shape >= 0:
        dims = (shape,)
    else:
        items = shape if isinstance(shape, tuple) else (shape,)
        try:
            if any(isinstance(d, (bool, np.bool_)) for d in items):
                raise TypeError
            dims = tuple(operator.index(d) for d in items)
        except TypeError:
            raise TypeError(f"{fn}: argument 'shape' must be an int or a tuple of ints, got "
                            f"{shape!r}") from None
        if any(d < 0 for d in dims):
            raise ValueError(f"{fn}: argument 'shape' must not be negative, got {shape!r}")
    if isinstance(rng, np.random.Generator):
        gen = rng
    elif isinstance(rng, np.random.RandomState):
        return _core._quat_from_uniforms(rng.random_sample((*dims, 3)).astype(dt))
    else:
        try:
            gen = np.random.default_rng(rng)
        except (TypeError, ValueError) as e:
            raise TypeError(f"{fn}: argument 'rng' must be a numpy Generator, a seed or None, "
                            f"got {rng!r} ({e})") from None
    # float32 uniforms drawn in float32 (numpy's typing wants the literal type)
    u = (gen.random((*dims, 3), dtype=np.float64) if dt is _F64 or dt != np.dtype(np.float32)
         else gen.random((*dims, 3), dtype=np.float32))
    return _core._quat_from_uniforms(u)
