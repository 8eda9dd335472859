"""Time series of Euler angles made continuous (``unwrap_euler``)."""

from __future__ import annotations

import operator
from typing import TYPE_CHECKING

import numpy as np

from . import _core
from ._lazy import any_lazy, scan_call
from ._util import flag as _flag
from ._util import radians_in

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["unwrap_euler"]

_ndarray = np.ndarray  # (a global: `np.ndarray` is an unspecialisable lookup, N = 1 cost)


def unwrap_euler(angles: ArrayLike, seq: str, *, axis: int = 0, degrees: bool = False
                 ) -> np.ndarray:
    """Make a time series of Euler triples continuous, like ``numpy.unwrap``.

    Each sample is replaced by the equivalent triple (the same rotation)
    nearest to the previous output, in the sum of squared angle changes:
    either branch, ``(a, b, c)`` or ``(a + pi, pi - b, c + pi)`` for
    Tait-Bryan sequences (``(a + pi, -b, c + pi)`` for proper Euler ones),
    with each angle moved by a multiple of 2 pi. The first sample is kept as
    it is; the output is no longer in the canonical ranges. Near gimbal lock,
    where a continuum of triples gives the same rotation, only these discrete
    choices are made (the split between the outer angles is not smoothed).
    A non-finite sample is kept and skipped (the series continues from the
    last finite one).

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Euler angles in sequence ``seq`` (radians, or degrees if ``degrees=True``).
    seq : str
        The Euler sequence (only whether it is proper or Tait-Bryan matters).
    axis : int, optional
        The time axis among the batch axes (default 0; negative counts from
        the last batch axis).
    degrees : bool, optional

    Returns
    -------
    ndarray, the shape of ``angles``

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> a = np.array([[3.1, 0.2, 0.0], [-3.1, 0.2, 0.0]])  # a jump of about 2 pi in yaw
    >>> np.round(eigrot.unwrap_euler(a, "ZYX"), 6) + 0.0
    array([[3.1      , 0.2      , 0.       ],
           [3.183185 , 0.2      , 0.       ]])
    """
    if (degrees is False and type(angles) is _ndarray and axis == 0 and type(axis) is int
            and angles.ndim == 2 and angles.shape[1] == 3):
        # one (T, 3) float series along axis 0 (the N = 1 call): the kernel directly
        return _core._unwrap_euler(angles, seq)
    fn = "unwrap_euler"
    if degrees is not False:
        _flag(fn, "degrees", degrees)
    if type(angles) is np.ndarray and not degrees:
        a = angles  # no dask array, and what np.asarray would give (the N = 1 cost)
    else:
        if any_lazy(angles):  # dask: a scan, chunk after chunk along the axis
            return scan_call(unwrap_euler, fn, angles, axis, None, 1, nonzero=False, seq=seq,
                             degrees=degrees)
        from ._statistics import _asarray

        a = _asarray(fn, "angles", radians_in(angles, degrees))
    if a.ndim < 1 or a.shape[-1] != 3:
        raise ValueError(f"{fn}: argument 'angles' must have shape (..., 3), got shape {a.shape}")
    nb = a.ndim - 1
    if type(axis) is int:
        ax = axis
    else:
        if isinstance(axis, (bool, np.bool_)):
            raise TypeError(f"{fn}: argument 'axis' must be an int, got {axis!r}")
        try:
            ax = operator.index(axis)
        except TypeError:
            raise TypeError(f"{fn}: argument 'axis' must be an int, got {axis!r}") from None
    if nb == 0:  # one sample: itself (through the kernel for the dtype and seq checks)
        one: np.ndarray = _core._unwrap_euler(a[None], seq)[0]
        return np.rad2deg(one) if degrees else one
    if not -nb <= ax < nb:
        raise np.exceptions.AxisError(
            f"{fn}: axis {ax} is out of bounds for the batch shape {a.shape[:-1]} of 'angles'")
    ax %= nb
    if ax == nb - 1:  # time is the last batch axis already (a (T, 3) series): no moves
        res = _core._unwrap_euler(a, seq)
    else:
        moved = np.moveaxis(a, ax, -2)  # (..., time, 3)
        res = _core._unwrap_euler(moved, seq)
        res = np.moveaxis(res, -2, ax)
        res = np.ascontiguousarray(res)
    if degrees:
        np.rad2deg(res, out=res)
    return res
