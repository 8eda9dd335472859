"""Modified Rodrigues parameters (MRP) and Gibbs vectors (classical Rodrigues parameters).

For the rotation by ``theta`` about the unit axis ``n``, unit quaternion
``q = (w, v) = (cos(theta/2), sin(theta/2) n)``:

* MRP ``p = v / (1 + w) = tan(theta/4) n``, the shadow set with ``|p| <= 1``
  (``w >= 0``), exactly as scipy's ``Rotation.as_mrp`` (at ``|p| = 1``, a half
  turn, ``p = v`` of the quaternion as given, as scipy). Any ``p`` converts
  back; ``|p| > 1`` through its shadow ``-p / |p|^2``.
* Gibbs vector ``g = v / w = tan(theta/2) n`` (Cayley parameters, used in
  photogrammetric adjustment). A half turn (``w = 0``) has no finite Gibbs
  vector: its components are ``+-inf`` where ``v`` is non-zero and 0 where it
  is zero, with the signs of the canonical quaternion; never NaN from finite
  input. Infinite components convert back to the half turn about the
  direction of the infinite ones (the axis of a half turn with several
  non-zero components is then known only up to the signs).

Quaternions returned are unit and canonical (``w >= 0``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import _core
from ._lazy import core_signature, defer

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import ArrayLike, NDArray

__all__ = [
    "gibbs_to_matrix",
    "gibbs_to_quat",
    "matrix_to_gibbs",
    "matrix_to_mrp",
    "mrp_to_matrix",
    "mrp_to_quat",
    "quat_to_gibbs",
    "quat_to_mrp",
]


@core_signature("(4)->(3)")
def quat_to_mrp(q: ArrayLike, *, out: NDArray[np.floating] | None = None
                ) -> NDArray[np.floating]:
    """Modified Rodrigues parameters ``v / (1 + w)`` (shadow set, ``|p| <= 1``).

    Any non-zero quaternion (normalised first; ``q`` and ``-q`` give the same
    MRP). Equal to scipy's ``Rotation.from_quat(q).as_mrp()``.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> q = eigrot.axis_angle_to_quat([0, 0, 1], np.pi)  # half turn: |p| = 1
    >>> np.round(eigrot.quat_to_mrp(q), 12) + 0.0
    array([0., 0., 1.])
    """
    try:
        return _core.quat_to_mrp(q, out)
    except _core.LazyArrayInput:
        return defer(quat_to_mrp, locals())


@core_signature("(3)->(4)")
def mrp_to_quat(mrp: ArrayLike, *, out: NDArray[np.floating] | None = None
                ) -> NDArray[np.floating]:
    """Unit quaternion ``(1 - |p|^2, 2 p) / (1 + |p|^2)`` of MRP ``p``, canonical sign.

    Any ``p``: ``|p| > 1`` is converted through its shadow (no overflow for
    huge ``p``; infinite ``p`` is the identity, the limit of the shadow).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> np.round(eigrot.mrp_to_quat([0.0, 0, 1]), 12) + 0.0
    array([0., 0., 0., 1.])
    """
    try:
        return _core.mrp_to_quat(mrp, out)
    except _core.LazyArrayInput:
        return defer(mrp_to_quat, locals())


@core_signature("(3,3)->(3)")
def matrix_to_mrp(M: ArrayLike, *, check: bool = True,
                  out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """MRP (shadow set, ``|p| <= 1``) of rotation matrices.

    Through :func:`matrix_to_quat` (Shepperd's method); ``check`` as there.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> p = eigrot.matrix_to_mrp(eigrot.elementary_matrix("x", np.pi / 2))
    >>> np.round(p, 6) + 0.0  # tan(pi/8) about x
    array([0.414214, 0.      , 0.      ])
    """
    try:
        return _core.matrix_to_mrp(M, check, out)
    except _core.LazyArrayInput:
        return defer(matrix_to_mrp, locals())


@core_signature("(3)->(3,3)")
def mrp_to_matrix(mrp: ArrayLike, *, out: NDArray[np.floating] | None = None
                  ) -> NDArray[np.floating]:
    """Rotation matrices of MRP ``p`` (any ``p``, as :func:`mrp_to_quat`).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> M = eigrot.mrp_to_matrix([np.tan(np.pi / 8), 0, 0])
    >>> np.allclose(M, eigrot.elementary_matrix("x", np.pi / 2))
    True
    """
    try:
        return _core.mrp_to_matrix(mrp, out)
    except _core.LazyArrayInput:
        return defer(mrp_to_matrix, locals())


@core_signature("(4)->(3)")
def quat_to_gibbs(q: ArrayLike, *, out: NDArray[np.floating] | None = None
                  ) -> NDArray[np.floating]:
    """Gibbs vector ``v / w = tan(theta/2) n`` of any non-zero quaternion.

    Scale invariant, the same for ``q`` and ``-q``. A half turn (``w = 0``)
    gives ``+-inf`` components where ``v`` is non-zero and 0 elsewhere (signs
    of the canonical quaternion); never NaN from finite input.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> eigrot.quat_to_gibbs([2.0, 0, 2.0, 0])  # 90 degrees about y
    array([0., 1., 0.])
    >>> eigrot.quat_to_gibbs([0.0, 0, 0, -1.0])  # half turn about z
    array([ 0.,  0., inf])
    """
    try:
        return _core.quat_to_gibbs(q, out)
    except _core.LazyArrayInput:
        return defer(quat_to_gibbs, locals())


@core_signature("(3)->(4)")
def gibbs_to_quat(gibbs: ArrayLike, *, out: NDArray[np.floating] | None = None
                  ) -> NDArray[np.floating]:
    """Unit quaternion ``(1, g) / sqrt(1 + |g|^2)`` of Gibbs vector ``g`` (``w > 0``).

    Infinite components give the half turn about the direction of the infinite
    ones (``w = 0``, canonical sign); huge finite ``g`` do not overflow.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> np.round(eigrot.gibbs_to_quat([0.0, 1.0, 0.0]), 6)  # 90 degrees about y
    array([0.707107, 0.      , 0.707107, 0.      ])
    >>> eigrot.gibbs_to_quat([0.0, 0.0, -np.inf])
    array([0., 0., 0., 1.])
    """
    try:
        return _core.gibbs_to_quat(gibbs, out)
    except _core.LazyArrayInput:
        return defer(gibbs_to_quat, locals())


@core_signature("(3,3)->(3)")
def matrix_to_gibbs(M: ArrayLike, *, check: bool = True,
                    out: NDArray[np.floating] | None = None) -> NDArray[np.floating]:
    """Gibbs vectors of rotation matrices (through :func:`matrix_to_quat`; ``check`` as there).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> g = eigrot.matrix_to_gibbs(eigrot.elementary_matrix("z", np.pi / 2))
    >>> np.round(g, 12) + 0.0
    array([0., 0., 1.])
    """
    try:
        return _core.matrix_to_gibbs(M, check, out)
    except _core.LazyArrayInput:
        return defer(matrix_to_gibbs, locals())


@core_signature("(3)->(3,3)")
def gibbs_to_matrix(gibbs: ArrayLike, *, out: NDArray[np.floating] | None = None
                    ) -> NDArray[np.floating]:
    """Rotation matrices of Gibbs vectors (infinite components: half turns).

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> np.allclose(eigrot.gibbs_to_matrix([0, 0, 1.0]), eigrot.elementary_matrix("z", np.pi / 2))
    True
    """
    try:
        return _core.gibbs_to_matrix(gibbs, out)
    except _core.LazyArrayInput:
        return defer(gibbs_to_matrix, locals())
