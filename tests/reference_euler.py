"""Reference Euler / omega-phi-kappa quaternions and helpers, from the definitions.

Independent of eigrot (never imports it): quaternions of Euler angles are the
literal Hamilton products of the elementary quaternions
``q_a(t) = (cos t/2, sin t/2 e_a)`` (``e_x = i`` etc.), taken in the same order
as the matrices of ``reference.euler_to_matrix`` (intrinsic ``q1 q2 q3``,
extrinsic ``q3 q2 q1``); the passive form is the conjugate (its matrix is the
transpose). The products use ``reference.quat_multiply`` (exact, rounded once).
"""

from __future__ import annotations

import math

import numpy as np
import reference as ref

__all__ = [
    "elementary_quat",
    "euler_to_quat",
    "opk_to_quat",
    "is_proper",
    "singular_values",
    "canonical_angles",
    "ALL_SEQUENCES",
]

#: The 24 forms: 12 extrinsic (lower case) and 12 intrinsic (upper case).
ALL_SEQUENCES = tuple(ref.SEQUENCES) + tuple(s.upper() for s in ref.SEQUENCES)

_UNIT = {"x": 1, "y": 2, "z": 3}


def elementary_quat(axis: str, t: float) -> np.ndarray:
    """``(cos t/2, sin t/2 e_axis)``, scalar first."""
    q = [math.cos(0.5 * t), 0.0, 0.0, 0.0]
    q[_UNIT[axis.lower()]] = math.sin(0.5 * t)
    return np.array(q)


def euler_to_quat(angles, seq: str, passive: bool = False) -> np.ndarray:
    """Unit quaternion of Euler angles as a Hamilton product (sign not canonicalised)."""
    if len(seq) != 3 or not (seq.isupper() or seq.islower()) or seq.lower() not in ref.SEQUENCES:
        raise ValueError(f"bad sequence {seq!r}")
    t = [float(a) for a in angles]
    qs = [elementary_quat(a, x) for a, x in zip(seq.lower(), t)]
    if seq.isupper():
        q = ref.quat_multiply(ref.quat_multiply(qs[0], qs[1]), qs[2])
    else:
        q = ref.quat_multiply(ref.quat_multiply(qs[2], qs[1]), qs[0])
    return ref.quat_conjugate(q) if passive else q


def opk_to_quat(opk) -> np.ndarray:
    """Quaternion of ``M_z(kappa) M_y(phi) M_x(omega)``: the conjugate of
    ``q_x(omega) q_y(phi) q_z(kappa)`` (M_a(t) = R_a(-t))."""
    omega, phi, kappa = (float(a) for a in opk)
    return ref.quat_multiply(
        ref.quat_multiply(elementary_quat("z", -kappa), elementary_quat("y", -phi)),
        elementary_quat("x", -omega),
    )


def is_proper(seq: str) -> bool:
    """Proper Euler sequence (first axis repeated)."""
    return seq[0].lower() == seq[2].lower()


def singular_values(seq: str) -> tuple:
    """Middle angles at which ``seq`` is in gimbal lock."""
    return (0.0, math.pi) if is_proper(seq) else (math.pi / 2, -math.pi / 2)


def canonical_angles(rng: np.random.Generator, n: int, seq: str, margin: float = 0.05):
    """n angle triples inside the canonical ranges, at least ``margin`` rad away
    from gimbal lock and from the +-pi ends of the outer ranges."""
    a = np.empty((n, 3))
    a[:, 0] = rng.uniform(-math.pi + margin, math.pi - margin, n)
    a[:, 2] = rng.uniform(-math.pi + margin, math.pi - margin, n)
    if is_proper(seq):
        a[:, 1] = rng.uniform(margin, math.pi - margin, n)
    else:
        a[:, 1] = rng.uniform(-math.pi / 2 + margin, math.pi / 2 - margin, n)
    return a
