"""Elementary rotations and rotation-matrix utilities.

A rotation matrix ``M`` acts on column vectors: ``v' = M @ v`` (active). The
passive form (rotating the axes instead of the vector) is the transpose and is
asked for by name with ``passive=True``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import _core
from ._lazy import core_signature, defer
from ._util import flag as _flag
from ._util import radians_in

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import ArrayLike, NDArray

__all__ = ["ROTATION_ATOL", "elementary_matrix", "is_rotation_matrix", "orthonormalize"]

#: Default tolerance of :func:`is_rotation_matrix`: every entry of ``M M^T - I``,
#: ``M^T M - I`` and ``cof(M) - M`` within 1e-6. It accepts float64 data written
#: with 7 significant digits and float32 arithmetic, and rejects anything visibly
#: off. (The ``matrix_to_*`` conversions use a looser 1e-4 before they refuse a
#: matrix: they can convert slightly imperfect data, they only refuse garbage.)
ROTATION_ATOL = 1e-6


@core_signature("()->(3,3)", args=('angle',))
def elementary_matrix(axis: str, angle: ArrayLike, *, passive: bool = False,
                      degrees: bool = False, out: NDArray[np.floating] | None = None
                      ) -> NDArray[np.floating]:
    """Elementary rotation about a coordinate axis.

    Active (default), rotating a vector by ``t`` with the right-hand rule::

        R_x(t) = [[1, 0, 0], [0, c, -s], [0, s, c]]
        R_y(t) = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
        R_z(t) = [[c, -s, 0], [s, c, 0], [0, 0, 1]]

    Passive (``passive=True``), rotating the axes: ``M_a(t) = R_a(t)^T``, e.g.
    ``M_x(t) = [[1, 0, 0], [0, c, s], [0, -s, c]]`` (photogrammetry's form).

    Parameters
    ----------
    axis : {"x", "y", "z"}
    angle : array_like, shape (...)
    passive : bool, default False
    degrees : bool, default False

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import eigrot
    >>> eigrot.elementary_matrix("x", 90, degrees=True).round(12) + 0.0
    array([[ 1.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    >>> eigrot.elementary_matrix("x", 90, degrees=True, passive=True).round(12) + 0.0
    array([[ 1.,  0.,  0.],
           [ 0.,  0.,  1.],
           [ 0., -1.,  0.]])
    """
    try:
        if degrees is not False:
            _flag("elementary_matrix", "degrees", degrees)
        return _core.elementary_matrix(axis, radians_in(angle, degrees), passive, out)
    except _core.LazyArrayInput:
        return defer(elementary_matrix, locals())


@core_signature("(3,3)->()")
def is_rotation_matrix(M: ArrayLike, *, atol: float = ROTATION_ATOL,
                       out: NDArray[np.bool_] | None = None) -> NDArray[np.bool_] | np.bool_:
    """Which matrices are rotations, to ``atol``.

    True where rows and columns are orthonormal and each element equals its
    cofactor (so ``det M = +1``), every entry of ``M M^T - I``, ``M^T M - I``
    and ``cof(M) - M`` within ``atol``. False for NaN.

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
    atol : float, default 1e-6 (:data:`ROTATION_ATOL`)

    Returns
    -------
    bool or ndarray of bool, shape (...)

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> eigrot.is_rotation_matrix(np.stack([np.eye(3), np.diag([1.0, 1.0, -1.0])]))
    array([ True, False])
    """
    try:
        return _core.is_rotation_matrix(M, atol, out)
    except _core.LazyArrayInput:
        return defer(is_rotation_matrix, locals())


@core_signature("(3,3)->(3,3)")
def orthonormalize(M: ArrayLike, *, out: NDArray[np.floating] | None = None
                   ) -> NDArray[np.floating]:
    """Nearest rotation matrix in the Frobenius norm.

    With ``M = U S V^T`` (SVD), ``R = U diag(1, 1, det(U V^T)) V^T``: the
    orthogonal Procrustes solution restricted to ``det R = +1``.

    Examples
    --------
    >>> import numpy as np, eigrot
    >>> R = eigrot.orthonormalize(np.eye(3) * 1.1 + 1e-3)
    >>> bool(eigrot.is_rotation_matrix(R, atol=1e-12))
    True
    """
    try:
        return _core.orthonormalize(M, out)
    except _core.LazyArrayInput:
        return defer(orthonormalize, locals())
