"""Independent reference for Davenport angles (never calls eigrot): the
product of axis rotations by Rodrigues' formula, as defined by Davenport
(1973) and scipy's ``from_davenport``."""

from __future__ import annotations

import math

import numpy as np


def axis_rotation(n, t):
    """I + sin(t) K + (1 - cos(t)) K^2, K = [n / |n|]_x."""
    u = np.asarray(n, float)
    u = u / np.linalg.norm(u)
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + math.sin(t) * K + (1 - math.cos(t)) * (K @ K)


def davenport_matrix(axes, angles, intrinsic):
    """Extrinsic R3 R2 R1, intrinsic R1 R2 R3, R_k about row k of axes."""
    R = [axis_rotation(axes[k], angles[k]) for k in range(3)]
    return R[0] @ R[1] @ R[2] if intrinsic else R[2] @ R[1] @ R[0]


def random_axes(rng):
    """n1 random, n2 random perpendicular to n1, n3 random perpendicular to n2."""
    n1 = rng.normal(size=3)
    n2 = np.cross(n1, rng.normal(size=3))
    n3 = np.cross(n2, rng.normal(size=3))
    return np.stack([n1 * rng.uniform(0.5, 2), n2 * rng.uniform(0.5, 2), n3 * rng.uniform(0.5, 2)])
