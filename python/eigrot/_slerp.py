"""``eigrot.Slerp``: scipy's ``Slerp`` on eigrot's kernels, with opt-in extrapolation."""

from __future__ import annotations

import numpy as np

from . import _core
from ._rotation import Rotation, _float_array, _new

__all__ = ["Slerp"]


class Slerp:
    """Spherical linear interpolation of rotations (scipy's ``Slerp``).

    Between consecutive key rotations ``r_i`` at ``times[i]`` the rotation
    turns at constant angular velocity about a fixed axis:
    ``r(t) = r_i * exp(alpha * log(r_i^-1 r_{i+1}))`` with
    ``alpha = (t - t_i) / (t_{i+1} - t_i)`` (the shortest way).

    Parameters
    ----------
    times : array_like, shape (N,)
        Strictly increasing times of the key rotations (kept in float64, also
        for float32 rotations: timestamps need the precision).
    rotations : Rotation, shape (N,)
        At least two key rotations.
    extrapolate : bool, default False
        eigrot extra: times before the first (after the last) key continue the
        first (last) interval's motion instead of raising ``ValueError``.

    Examples
    --------
    >>> from eigrot import Rotation, Slerp
    >>> s = Slerp([0, 1], Rotation.from_euler("z", [[0], [90]], degrees=True))
    >>> s(0.5).as_euler("zyx", degrees=True).round(10) + 0.0
    array([45.,  0.,  0.])
    >>> s2 = Slerp([0, 1], Rotation.from_euler("z", [[0], [90]], degrees=True), extrapolate=True)
    >>> s2(2.0).as_euler("zyx", degrees=True).round(10) + 0.0
    array([180.,   0.,   0.])
    """

    __slots__ = ("times", "timedelta", "rotations", "rotvecs", "extrapolate")

    def __init__(self, times: object, rotations: Rotation, *, extrapolate: bool = False) -> None:
        if not isinstance(rotations, Rotation):
            raise TypeError("Slerp: `rotations` must be a `Rotation` instance")
        if rotations.single or len(rotations) <= 1:
            raise ValueError("Slerp: `rotations` must be a sequence of at least 2 rotations")
        if len(rotations.shape) > 1:
            raise ValueError("Slerp: rotations with more than 1 leading dimension are not "
                             f"supported, got shape {rotations.shape}")
        t = _float_array(times, "Slerp", "times").astype(np.float64)
        if t.ndim != 1:
            raise ValueError("Slerp: expected times to be specified in a 1 dimensional array, "
                             f"got {t.ndim} dimensions")
        if t.shape[0] != len(rotations):
            raise ValueError("Slerp: expected the number of rotations to equal the number of "
                             f"timestamps, got {len(rotations)} rotations and {t.shape[0]} "
                             "timestamps")
        dt = np.diff(t)
        if np.any(dt <= 0) or np.any(np.isnan(dt)):
            raise ValueError("Slerp: times must be in strictly increasing order")
        self.times = t
        self.timedelta = dt
        self.rotations = rotations[:-1]
        self.rotvecs = (self.rotations.inv() * rotations[1:]).as_rotvec()
        self.extrapolate = bool(extrapolate)

    def __call__(self, times: object) -> Rotation:
        """The interpolated rotations at ``times`` (a scalar gives one rotation).

        Raises ``ValueError`` for times outside ``[times[0], times[-1]]``
        unless the interpolator was made with ``extrapolate=True``.
        """
        t = _float_array(times, "Slerp.__call__", "times").astype(np.float64, copy=False)
        if t.ndim > 1:
            raise ValueError("Slerp.__call__: `times` must be at most 1-dimensional, got "
                             f"shape {t.shape}")
        single = t.ndim == 0
        t = np.atleast_1d(t)
        n = len(self.timedelta)
        ind = np.searchsorted(self.times, t) - 1
        ind[t == self.times[0]] = 0
        bad = (ind < 0) | (ind > n - 1)
        if np.any(bad):
            if not self.extrapolate:
                raise ValueError(
                    f"Slerp.__call__: interpolation times must be within the range "
                    f"[{self.times[0]}, {self.times[-1]}], both inclusive (or build the "
                    "Slerp with extrapolate=True)")
            ind = np.clip(ind, 0, n - 1)
        alpha = (t - self.times[ind]) / self.timedelta[ind]
        q0 = self.rotations._q[ind]
        rv = self.rotvecs[ind] * alpha[:, None].astype(self.rotvecs.dtype)
        q = _core.quat_multiply(q0, _core.rotvec_to_quat(rv, None), None)
        if single:
            q = q[0]
        return _new(q)
