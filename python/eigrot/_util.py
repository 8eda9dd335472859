"""Helpers shared by the public modules (private)."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = ["flag", "radians_in"]


def flag(fn: str, name: str, value: object) -> None:
    """Accept a boolean keyword's value: True, False, a numpy bool, 0 or 1.

    Anything else is a ``TypeError`` naming the function and the argument:
    ``degrees=None`` would otherwise read as False, and ``"no"`` as True. (The
    flags the extension takes, ``check`` and ``passive``, are checked there
    the same way.)
    """
    if value is True or value is False:
        return
    import numpy as np

    if isinstance(value, np.bool_) or (type(value) is int and value in (0, 1)):
        return
    raise TypeError(f"{fn}: argument '{name}' must be True or False, got {value!r}")


def radians_in(angle: ArrayLike, degrees: bool) -> ArrayLike:
    """Degrees to radians for ``degrees=True``, keeping the dtype contract.

    Integers and bools become float64 and float16 becomes float32 first
    (``np.deg2rad`` alone would compute int8, bool and float16 in float16, so
    90 degrees would come out as 1.5703, and ints would give float32). Python
    floats and ints stay Python floats (they do not decide the precision).
    Anything that is not real numbers is passed through unchanged so that
    ``_core`` raises its error naming the function and the argument.
    """
    if not degrees:
        return angle
    import math

    import numpy as np

    if isinstance(angle, (int, float)) and not isinstance(angle, np.generic):
        return math.radians(angle)
    if hasattr(angle, "__dask_graph__"):
        return angle  # lazy: the extension defers the call, converted chunk by chunk
    try:
        a = np.asarray(angle)
    except (TypeError, ValueError):
        return angle
    if a.dtype.kind in "biu":
        a = a.astype(np.float64)
    elif a.dtype.kind != "f":
        return angle
    elif a.dtype.itemsize < 4:  # float16: convert in float32, as without degrees
        a = a.astype(np.float32)
    r = np.deg2rad(a)
    # numpy scalars stay scalars; arrays (0-d included) stay arrays, as without degrees
    return r if isinstance(angle, np.generic) else np.asarray(r)
