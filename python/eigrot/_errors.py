"""Exceptions and warnings of eigrot."""

from __future__ import annotations

__all__ = ["GimbalLockError", "GimbalLockWarning"]


class GimbalLockWarning(UserWarning):
    """Some rotations are at or near gimbal lock for the requested Euler sequence.

    The middle angle is within the documented band around its singular value
    (+-90 degrees for Tait-Bryan sequences, 0 or 180 degrees for proper Euler
    sequences). The returned angles still reproduce the matrix; where the
    split between the first and third angle is undetermined, the third is 0.
    """


class GimbalLockError(ValueError):
    """Raised by ``gimbal="raise"`` when a rotation is at or near gimbal lock."""
