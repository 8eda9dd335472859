"""``eigrot.Rotation``: a drop-in for ``scipy.spatial.transform.Rotation`` (1.17).

The class follows scipy's public API name for name, argument for argument and
default for default, so that ``from eigrot import Rotation`` is all a scipy
user changes. That includes scipy's quaternion order at the boundary
(``from_quat`` / ``as_quat`` are scalar *last* unless ``scalar_first=True``).
Inside, a rotation is eigrot's unit quaternion ``[w, x, y, z]`` (an array of
shape ``(*shape, 4)``, float64 or float32) and every operation is one call of
eigrot's batched kernels: no Python loop over rotations.

Deliberate differences from scipy (the README's table lists them, each has a
``test_difference_*`` test in ``tests/test_rotation_scipy.py``): float32 stays
float32; NaN in gives NaN out instead of a "zero norm" error; ``from_rotvec``
of a vector longer than pi (``from_mrp``: longer than 1) gives the canonical
quaternion (``w >= 0``); near
gimbal lock ``as_euler`` returns the accurate split of the outer angles (scipy
zeroes the third within its 1e-7 rad band); a tuple index ``r[i, j]`` and
``r[...]`` mean what they mean in numpy; composition is not renormalised.

Extras beyond scipy: :attr:`Rotation.dtype`, :meth:`Rotation.astype`,
:meth:`Rotation.from_opk` / :meth:`Rotation.as_opk`,
:meth:`Rotation.from_axis_angle` / :meth:`Rotation.as_axis_angle` and
``as_euler(..., gimbal="warn" | "raise" | "ignore")``.
"""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING

import numpy as np

from . import _core
from ._errors import GimbalLockError, GimbalLockWarning

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable, Iterator
    from typing import Any, Union

    from numpy.typing import ArrayLike, DTypeLike, NDArray
    from typing_extensions import TypeAlias

    # Rotation.align_vectors: (rotation, rssd[, sensitivity (3, 3)]), rssd a numpy
    # scalar for one set of pairs; Rotation.reduce with return_indices: (reduced,
    # left indices or None, right indices or None).
    _AlignResult: TypeAlias = Union[
        tuple["Rotation", Union[NDArray[np.floating], np.floating]],
        tuple["Rotation", Union[NDArray[np.floating], np.floating], NDArray[np.floating]]]
    _ReduceResult: TypeAlias = tuple["Rotation", Union[np.ndarray, None],
                                     Union[np.ndarray, None]]

__all__ = ["Rotation"]

_ndarray = np.ndarray
_f64 = np.dtype(np.float64)
_f32 = np.dtype(np.float32)

# the kernels, bound once (attribute look-ups cost per call)
_xyzw_to_wxyz = _core.xyzw_to_wxyz
_wxyz_to_xyzw = _core.wxyz_to_xyzw
_normalize = _core.quat_normalize
_multiply = _core.quat_multiply
_conjugate = _core.quat_conjugate
_rotate = _core.quat_rotate
_q2m = _core.quat_to_matrix
_m2q = _core.matrix_to_quat
_q2rv = _core.quat_to_rotvec
_rv2q = _core.rotvec_to_quat
_e2q = _core.euler_to_quat
_q2e = _core.quat_to_euler
_is_rot = _core.is_rotation_matrix
_m2q_if_rot = _core.matrix_to_quat_if_rotation
_q2aa = _core.quat_to_axis_angle
_canon = _core.quat_canonical  # algebra1
_q2mrp = _core.quat_to_mrp
_mrp2q = _core.mrp_to_quat
_qangle = _core.quat_angle

#: scipy's gimbal-lock band for ``as_euler`` (radians of the middle angle):
#: ``Rotation.as_euler`` warns where scipy warns.
SCIPY_GIMBAL_EPS = 1e-7
#: from_matrix: matrices within this of a rotation (is_rotation_matrix's atol, float64 /
#: float32) are converted as they are; the others become their nearest rotation.
_ORTHO_ATOL64, _ORTHO_ATOL32 = 1e-12, 1e-6

_SEQ3 = frozenset(
    a + b + c for a in "xyz" for b in "xyz" for c in "xyz" if a != b and b != c
)
_SEQ3 = _SEQ3 | frozenset(s.upper() for s in _SEQ3)


def _float_array(x: object, fn: str, name: str) -> np.ndarray:
    """``x`` as a real float array (float32 kept, float16 -> float32, the rest
    float64). Complex, strings and objects raise ``ValueError``, as in scipy."""
    if type(x) is _ndarray:
        a = x
    else:
        try:
            a = np.asarray(x)
        except (TypeError, ValueError) as e:
            raise ValueError(
                f"{fn}: argument {name!r} must be an array of real numbers: {e}") from None
    k = a.dtype.kind
    if k == "f":
        if a.dtype.itemsize < 4:
            return a.astype(np.float32)
        if a.dtype.itemsize > 8:
            return a.astype(np.float64)
        return a
    if k in "biu":
        return a.astype(np.float64)
    if k in "OUS":
        try:
            return a.astype(np.float64)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{fn}: argument {name!r} must be an array of real numbers, "
                             f"got dtype {a.dtype}: {e}") from None
    raise ValueError(
        f"{fn}: argument {name!r} must be an array of real numbers, got dtype {a.dtype}")


def _as_float(x: object, fn: str, name: str) -> np.ndarray:
    """Fast path of :func:`_float_array` for float32 / float64 ndarrays."""
    if type(x) is _ndarray and (x.dtype is _f64 or x.dtype is _f32):
        return x
    return _float_array(x, fn, name)


def _shape_error(fn: str, name: str, expected: str, a: np.ndarray) -> ValueError:
    return ValueError(f"{fn}: argument {name!r} must have shape {expected}, got {a.shape}")


def _check_seq(fn: str, seq: object, max_axes: int = 3) -> str:
    """scipy's sequence rules (and its exception type, ValueError)."""
    if not isinstance(seq, str):  # scipy: TypeError (len() of a non-string)
        raise TypeError(f"{fn}: argument 'seq' must be a string of axes, got {seq!r}")
    n = len(seq)
    if max_axes == 3 and n == 3 and seq in _SEQ3:
        return seq
    if max_axes == 3 and n == 3 or max_axes == -3:
        if n != 3:
            raise ValueError(f"{fn}: expected 3 axes, got {seq!r}")
    elif n < 1 or n > 3:
        raise ValueError(f"{fn}: expected a non-empty string of up to 3 axes, got {seq!r}")
    if not (all(c in "xyz" for c in seq) or all(c in "XYZ" for c in seq)):
        raise ValueError(
            f"{fn}: expected axes from ['x', 'y', 'z'] (extrinsic) or ['X', 'Y', 'Z'] "
            f"(intrinsic), not mixed, got {seq!r}"
        )
    if any(seq[i] == seq[i + 1] for i in range(n - 1)):
        raise ValueError(f"{fn}: expected consecutive axes to be different, got {seq!r}")
    return seq


def _flag(fn: str, name: str, value: object) -> bool:
    if value is True or value is False:
        return value
    if isinstance(value, np.bool_) or (type(value) is int and value in (0, 1)):
        return bool(value)
    raise TypeError(f"{fn}: argument {name!r} must be True or False, got {value!r}")


def _new(q: np.ndarray) -> Rotation:
    r = _object_new(Rotation)
    r._q = q
    return r


def _shape_arg(fn: str, num: object, shape: object) -> tuple[int, ...] | None:
    if num is not None and shape is not None:
        raise ValueError(f"{fn}: only one of `num` or `shape` can be specified")
    if num is not None:
        return (num,)  # type: ignore[return-value]
    if shape is None:
        return None
    if isinstance(shape, (int, np.integer)):
        return (int(shape),)
    return tuple(shape)  # type: ignore[arg-type]


class Rotation:
    """Rotations in 3 dimensions, scipy's ``Rotation`` on eigrot's kernels.

    Create one with the ``from_*`` constructors (``Rotation.from_quat``,
    ``from_matrix``, ``from_rotvec``, ``from_mrp``, ``from_euler``,
    ``from_davenport``, and eigrot's ``from_opk`` / ``from_axis_angle``),
    ``identity`` or ``random``; read it back with the ``as_*`` methods. A
    ``Rotation`` holds one rotation (``single``, ``shape == ()``) or an
    N-dimensional array of them (``shape``), broadcasting like numpy in
    ``*``, ``apply`` and ``approx_equal``.

    Parameters
    ----------
    quat : array_like, shape (..., 4)
        Quaternions, scalar last ``[x, y, z, w]`` unless ``scalar_first``.
    normalize : bool, default True
        Normalise the quaternions (scipy's meaning; eigrot's kernels
        normalise on use either way).
    copy : bool, default True
        Accepted for scipy's signature; the quaternions are always copied (into
        eigrot's scalar-first layout).
    scalar_first : bool, default False
        ``quat`` is ``[w, x, y, z]``.

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot import Rotation
    >>> r = Rotation.from_euler("z", 90, degrees=True)
    >>> np.round(r.apply([1.0, 0.0, 0.0]), 12) + 0.0
    array([0., 1., 0.])
    >>> (r * r).magnitude().round(12)
    np.float64(3.14159265359)
    >>> Rotation.from_quat(np.zeros((5, 2, 4)) + [0, 0, 0, 1]).shape
    (5, 2)
    """

    __slots__ = ("_q", "__weakref__")

    def __init__(self, quat: ArrayLike, normalize: bool = True, copy: bool = True,
                 scalar_first: bool = False) -> None:
        self._q = _from_quat_array(quat, scalar_first, normalize, "Rotation")

    # ------------------------------------------------------------ constructors
    @staticmethod
    def from_quat(quat: ArrayLike, *, scalar_first: bool = False) -> Rotation:
        """Initialise from quaternions (scalar last ``[x, y, z, w]`` unless
        ``scalar_first=True``), normalised; shape ``(..., 4)``.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.from_quat([0, 0, 1, 1]).as_rotvec().round(6)
        array([0.      , 0.      , 1.570796])
        """
        q = None
        if scalar_first is False:
            try:  # the kernel takes what _as_float does; else the checks below
                q = _xyzw_to_wxyz(quat)
            except (TypeError, ValueError):
                pass
        if q is None:
            a = _as_float(quat, "Rotation.from_quat", "quat")
            if a.ndim == 0 or a.shape[-1] != 4:
                raise _shape_error("Rotation.from_quat", "quat", "(..., 4)", a)
        try:
            if q is not None:
                _normalize(q, q)
            elif scalar_first is False:
                q = _xyzw_to_wxyz(a)
                _normalize(q, q)
            else:
                q = _normalize(a, None)
        except ValueError as e:
            raise ValueError(
                f"Rotation.from_quat: found zero norm quaternions in `quat` ({e})") from None
        r = _object_new(Rotation)
        r._q = q
        return r

    @staticmethod
    def from_matrix(matrix: ArrayLike, *, assume_valid: bool = False) -> Rotation:
        """Initialise from rotation matrices, shape ``(..., 3, 3)``.

        As scipy: a matrix that is not orthogonal (beyond rounding) is replaced
        by the nearest rotation matrix (Frobenius norm, by SVD); one with a
        determinant <= 0 is a ``ValueError``. ``assume_valid=True`` skips both
        checks (for matrices known to be rotations).

        Examples
        --------
        >>> import numpy as np
        >>> from eigrot import Rotation
        >>> Rotation.from_matrix(np.eye(3) * 2).as_matrix()
        array([[1., 0., 0.],
               [0., 1., 0.],
               [0., 0., 1.]])
        """
        if assume_valid is False:
            # One kernel call for the common case, matrices that are rotations; for
            # bad input (the kernel raises) and the others, the checks below.
            try:
                q = _m2q_if_rot(matrix, _ORTHO_ATOL64, _ORTHO_ATOL32)
            except (TypeError, ValueError):
                q = None
            if q is not None:
                r = _object_new(Rotation)
                r._q = q
                return r
        m = _as_float(matrix, "Rotation.from_matrix", "matrix")
        if m.ndim < 2 or m.shape[-2:] != (3, 3):
            raise _shape_error("Rotation.from_matrix", "matrix", "(..., 3, 3)", m)
        if assume_valid is True:
            return _new(_m2q(m, False, None))
        ok = _is_rot(m, _ORTHO_ATOL64 if m.dtype is _f64 else _ORTHO_ATOL32, None)
        if (ok if m.ndim == 2 else ok.all()):  # a numpy bool for one matrix
            r = _object_new(Rotation)
            r._q = _m2q(m, False, None)
            return r
        return _new(_from_matrix_fix(m, ok))

    @staticmethod
    def from_rotvec(rotvec: ArrayLike, degrees: bool = False) -> Rotation:
        """Initialise from rotation vectors (axis times angle), shape ``(..., 3)``.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.from_rotvec([0, 0, 90], degrees=True).as_quat().round(6)
        array([0.      , 0.      , 0.707107, 0.707107])
        """
        a = _as_float(rotvec, "Rotation.from_rotvec", "rotvec")
        if a.ndim == 0 or a.shape[-1] != 3:
            raise _shape_error("Rotation.from_rotvec", "rotvec", "(..., 3)", a)
        if degrees:
            a = np.deg2rad(a)
        r = _object_new(Rotation)
        r._q = _rv2q(a, None)
        return r

    @staticmethod
    def from_mrp(mrp: ArrayLike) -> Rotation:
        """Initialise from modified Rodrigues parameters ``p = u tan(theta / 4)``.

        ``q = [1 - |p|^2, 2 p] / (1 + |p|^2)`` (scalar first; eigrot's
        :func:`~eigrot.mrp_to_quat`, canonical sign), shape ``(..., 3)``.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.from_mrp([0, 0, 1]).magnitude().round(12)
        np.float64(3.14159265359)
        """
        p = _as_float(mrp, "Rotation.from_mrp", "mrp")
        if p.ndim == 0 or p.shape[-1] != 3:
            raise _shape_error("Rotation.from_mrp", "mrp", "(..., 3)", p)
        return _new(_mrp2q(p, None))

    @staticmethod
    def from_euler(seq: str, angles: ArrayLike, degrees: bool = False) -> Rotation:
        """Initialise from Euler angles.

        Parameters
        ----------
        seq : str
            1 to 3 axes, lower case extrinsic (``"xyz"``), upper case intrinsic
            (``"ZYX"``); no two neighbours equal.
        angles : float or array_like, shape (..., len(seq))
            Radians unless ``degrees``. For one axis a scalar or ``(1,)`` gives
            one rotation (scipy's rule).
        degrees : bool, default False

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.from_euler("ZYX", [90, 0, 0], degrees=True).as_matrix().round(12) + 0.0
        array([[ 0., -1.,  0.],
               [ 1.,  0.,  0.],
               [ 0.,  0.,  1.]])
        """
        if type(seq) is str and seq in _SEQ3:
            if degrees is False:
                # The kernel takes what _as_float does (lists, ints, float32 kept);
                # for what it refuses, the checks below raise scipy's exception.
                try:
                    q = _e2q(angles, seq, False, None)
                except (TypeError, ValueError):
                    pass
                else:
                    r = _object_new(Rotation)
                    r._q = q
                    return r
            a = _as_float(angles, "Rotation.from_euler", "angles")
            if a.ndim == 0 or a.shape[-1] != 3:
                raise ValueError(
                    "Rotation.from_euler: expected the last dimension of `angles` to match the "
                    f"number of axes of {seq!r} (3), got shape {a.shape}")
            if degrees:
                a = np.deg2rad(a)
            r = _object_new(Rotation)
            r._q = _e2q(a, seq, False, None)
            return r
        _check_seq("Rotation.from_euler", seq, 2)
        n = len(seq)
        a = _float_array(angles, "Rotation.from_euler", "angles")
        if a.ndim == 0:
            a = a.reshape(1)
        if a.shape[-1] != n:
            raise ValueError(
                "Rotation.from_euler: expected the last dimension of `angles` to match the "
                f"number of axes of {seq!r} ({n}), got shape {a.shape}")
        if degrees:
            a = np.deg2rad(a)
        # the kernels take 1- and 2-axis sequences (eigrot::EulerAxes)
        return _new(_e2q(a, seq, False, None))

    @staticmethod
    def from_davenport(axes: ArrayLike, order: str, angles: ArrayLike | float,
                       degrees: bool = False) -> Rotation:
        """Initialise from Davenport angles about 1 to 3 arbitrary axes.

        Consecutive axes must be orthogonal. ``order`` is ``"e"`` /
        ``"extrinsic"`` or ``"i"`` / ``"intrinsic"``. The product of the
        elementary rotations ``exp(angle_i axis_i)``, as scipy.

        Examples
        --------
        >>> import numpy as np
        >>> from eigrot import Rotation
        >>> r = Rotation.from_davenport(np.eye(3), "e", [10, 20, 30], degrees=True)
        >>> bool(r.approx_equal(Rotation.from_euler("xyz", [10, 20, 30], degrees=True)))
        True
        """
        fn = "Rotation.from_davenport"
        if order in ("e", "extrinsic"):
            extrinsic = True
        elif order in ("i", "intrinsic"):
            extrinsic = False
        else:
            raise ValueError(f"{fn}: argument 'order' must be 'e'/'extrinsic' or "
                             f"'i'/'intrinsic', got {order!r}")
        ax = _float_array(axes, fn, "axes")
        an = _float_array(angles, fn, "angles")
        if ax.ndim == 0 or ax.shape[-1] != 3:
            raise ValueError(f"{fn}: axes must be vectors of length 3, got shape {ax.shape}")
        if ax.ndim == 1:
            ax = ax[None, :]
        if an.ndim == 0:
            an = an.reshape(1)
        n = ax.shape[-2]
        if n < 1 or n > 3:
            raise ValueError(f"{fn}: expected up to 3 axes, got {n}")
        norm = np.linalg.norm(ax, axis=-1, keepdims=True)
        ax = ax / norm
        if n > 1:
            bad = np.abs(np.sum(ax[..., 0, :] * ax[..., 1, :], axis=-1)) > 1e-7
            if n > 2:
                bad |= np.abs(np.sum(ax[..., 1, :] * ax[..., 2, :], axis=-1)) > 1e-7
            if np.any(bad):
                raise ValueError(f"{fn}: consecutive axes must be orthogonal")
        if degrees:
            an = np.deg2rad(an)
        if an.shape[-1] != n:
            raise ValueError(f"{fn}: expected `angles` to match the number of axes, got "
                             f"{an.shape} angles and {ax.shape} axes")
        single = an.ndim == 1 and ax.ndim == 2
        rv = an[..., :, None] * ax  # (..., n, 3)
        qs = _rv2q(rv, None)  # (..., n, 4)
        q = qs[..., 0, :]
        for i in range(1, n):  # over the (at most 3) axes, not over rotations
            qi = qs[..., i, :]
            q = _multiply(qi, q, None) if extrinsic else _multiply(q, qi, None)
        if single:
            q = q.reshape(4)
        return _new(np.ascontiguousarray(q))

    @staticmethod
    def from_opk(opk: ArrayLike, degrees: bool = False) -> Rotation:
        """Initialise from photogrammetry's omega-phi-kappa (eigrot extra).

        ``opk`` is ``(..., 3)`` ``[omega, phi, kappa]`` of the object-to-image
        matrix ``M = M_z(kappa) M_y(phi) M_x(omega)`` (:func:`eigrot.opk_to_matrix`);
        the rotation's matrix is ``M``.

        Examples
        --------
        >>> import numpy as np, eigrot
        >>> from eigrot import Rotation
        >>> r = Rotation.from_opk([10, 20, 30], degrees=True)
        >>> bool(np.allclose(r.as_matrix(), eigrot.opk_to_matrix([10, 20, 30], degrees=True)))
        True
        """
        from ._euler import opk_to_quat

        return _new(opk_to_quat(_as_float(opk, "Rotation.from_opk", "opk"), degrees=degrees))

    @staticmethod
    def from_axis_angle(axis: ArrayLike, angle: ArrayLike, degrees: bool = False) -> Rotation:
        """Initialise from axes ``(..., 3)`` (normalised) and angles ``(...)``
        (eigrot extra; :func:`eigrot.axis_angle_to_quat`).

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.from_axis_angle([0, 0, 2], 90, degrees=True).as_rotvec().round(6)
        array([0.      , 0.      , 1.570796])
        """
        from ._axis_angle import axis_angle_to_quat

        return _new(axis_angle_to_quat(_as_float(axis, "Rotation.from_axis_angle", "axis"),
                                       angle, degrees=degrees))

    @staticmethod
    def identity(num: int | None = None, *, shape: int | tuple[int, ...] | None = None
                 ) -> Rotation:
        """The identity rotation: one (default), ``num`` of them, or an array of ``shape``.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.identity(shape=(2, 3)).shape
        (2, 3)
        """
        s = _shape_arg("Rotation.identity", num, shape)
        q = np.zeros((() if s is None else s) + (4,))
        q[..., 0] = 1.0
        return _new(q)

    @staticmethod
    def random(num: int | None = None, rng: np.random.Generator | int | None = None, *,
               shape: tuple[int, ...] | None = None, random_state: object = None) -> Rotation:
        """Uniformly distributed random rotations.

        scipy's sampler exactly (normalised standard normal 4-vectors, scalar
        last) with scipy's seeding rules, so a seed gives the same rotations as
        scipy: ``rng=`` by keyword goes through ``numpy.random.default_rng``;
        given by position (or as ``random_state=``) an int seeds the legacy
        ``numpy.random.RandomState``, scipy's transitional behaviour.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.random(5, rng=0).shape
        (5,)
        """
        return _random(num, rng, shape, random_state, False)

    @staticmethod
    def concatenate(rotations: Rotation | Iterable[Rotation]) -> Rotation:
        """Concatenate rotations along the first axis (single ones count as shape (1,)).

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.concatenate([Rotation.identity(), Rotation.identity(3)]).shape
        (4,)
        """
        if isinstance(rotations, Rotation):
            return _new(rotations._q.copy())
        rots = list(rotations)
        if not all(isinstance(x, Rotation) for x in rots):
            raise TypeError("Rotation.concatenate: input must contain Rotation objects only")
        if not rots:
            raise IndexError("Rotation.concatenate: got no rotations to concatenate")
        return _new(np.concatenate([x._q[None] if x._q.ndim == 1 else x._q for x in rots]))

    @staticmethod
    def align_vectors(a: ArrayLike, b: ArrayLike, weights: ArrayLike | None = None,
                      return_sensitivity: bool = False) -> _AlignResult:
        """The rotation that best maps vectors ``b`` onto ``a`` (Wahba's problem).

        Returns ``(rotation, rssd)`` or ``(rotation, rssd, sensitivity)``, with
        scipy's meaning: ``rotation.apply(b)`` best matches ``a`` in the weighted
        least-squares sense; an infinite weight makes that pair exact.

        Examples
        --------
        >>> import numpy as np
        >>> from eigrot import Rotation
        >>> r0 = Rotation.from_euler("xyz", [10, 20, 30], degrees=True)
        >>> b = np.eye(3)
        >>> r, rssd = Rotation.align_vectors(r0.apply(b), b)
        >>> bool(r.approx_equal(r0, atol=1e-10)), bool(rssd < 1e-10)
        (True, True)
        """
        from ._rotation_extras import align_vectors

        return align_vectors(a, b, weights, return_sensitivity)

    # ------------------------------------------------------------ conversions
    def as_quat(self, canonical: bool = False, *, scalar_first: bool = False) -> np.ndarray:
        """Quaternions, scalar last ``[x, y, z, w]`` unless ``scalar_first=True``.

        ``canonical=True``: ``w >= 0`` (at ``w = 0`` the first non-zero of
        x, y, z positive). Otherwise the stored representative: the one given
        to ``from_quat``, or for the other constructors eigrot's canonical one.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.from_quat([0, 0, 0, -1]).as_quat(canonical=True) + 0.0
        array([0., 0., 0., 1.])
        """
        q = self._q
        if canonical:
            q = _canon(q, None)
            if scalar_first:
                return q
        elif scalar_first:
            return q.copy()
        return _wxyz_to_xyzw(q)

    def as_matrix(self) -> np.ndarray:
        """Rotation matrices ``(..., 3, 3)`` (active: ``v' = M @ v``).

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.from_rotvec([0, 0, 3.141592653589793]).as_matrix().round(12) + 0.0
        array([[-1.,  0.,  0.],
               [ 0., -1.,  0.],
               [ 0.,  0.,  1.]])
        """
        return _q2m(self._q, None)

    def as_rotvec(self, degrees: bool = False) -> np.ndarray:
        """Rotation vectors ``(..., 3)``, angle in ``[0, pi]``.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.from_euler("x", 30, degrees=True).as_rotvec(degrees=True).round(12)
        array([30.,  0.,  0.])
        """
        rv = _q2rv(self._q, None)
        if degrees:
            np.rad2deg(rv, out=rv)
        return rv

    def as_mrp(self) -> np.ndarray:
        """Modified Rodrigues parameters ``(..., 3)``, the shadow set with ``|p| <= 1``.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.from_rotvec([0, 0, 3.141592653589793]).as_mrp().round(12)
        array([0., 0., 1.])
        """
        return _q2mrp(self._q, None)

    def as_euler(self, seq: str, degrees: bool = False, *, suppress_warnings: bool = False,
                 gimbal: str = "warn") -> np.ndarray:
        """Euler angles ``(..., 3)`` for a three-axis sequence.

        First and third angle in ``(-pi, pi]``, the middle one in
        ``[-pi/2, pi/2]`` (Tait-Bryan) or ``[0, pi]`` (proper Euler); the angles
        always reproduce the rotation, also near gimbal lock.

        Parameters
        ----------
        seq : str
            Three axes, e.g. ``"xyz"`` (extrinsic) or ``"ZYX"`` (intrinsic).
        degrees : bool, default False
        suppress_warnings : bool, default False
            scipy's switch: no warning for gimbal lock (same as ``gimbal="ignore"``).
        gimbal : {"warn", "raise", "ignore"}, default "warn"
            eigrot extra: what to do when rotations are within 1e-7 rad (scipy's
            band) of gimbal lock: one :class:`~eigrot.GimbalLockWarning` (a
            ``UserWarning``) per call, :class:`~eigrot.GimbalLockError` (a
            ``ValueError``), or nothing.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> r = Rotation.from_euler("ZYX", [10, 20, 30], degrees=True)
        >>> r.as_euler("ZYX", degrees=True).round(10)
        array([10., 20., 30.])
        """
        if not (type(seq) is str and seq in _SEQ3):
            _check_seq("Rotation.as_euler", seq, -3)
        if gimbal != "warn" and gimbal not in ("raise", "ignore"):
            raise ValueError("Rotation.as_euler: argument 'gimbal' must be one of 'warn', "
                             f"'raise' or 'ignore', got {gimbal!r}")
        a, count, first = _q2e(self._q, seq, False, SCIPY_GIMBAL_EPS, None)
        if count:
            _gimbal_report("Rotation.as_euler", gimbal, suppress_warnings, count, a, first,
                           f"sequence {seq!r}")
        if degrees:
            np.rad2deg(a, out=a)
        return a

    def as_davenport(self, axes: ArrayLike, order: str, degrees: bool = False, *,
                     suppress_warnings: bool = False) -> np.ndarray:
        """Davenport angles ``(..., 3)`` about three axes (consecutive ones orthogonal).

        Examples
        --------
        >>> import numpy as np
        >>> from eigrot import Rotation
        >>> r = Rotation.from_euler("xyz", [10, 20, 30], degrees=True)
        >>> r.as_davenport(np.eye(3), "e", degrees=True).round(10)
        array([10., 20., 30.])
        """
        from ._rotation_extras import as_davenport

        return as_davenport(self, axes, order, degrees, suppress_warnings)

    def as_opk(self, degrees: bool = False, *, gimbal: str = "warn") -> np.ndarray:
        """Omega-phi-kappa ``(..., 3)`` of the rotation's matrix (eigrot extra;
        :func:`eigrot.quat_to_opk`, gimbal band :data:`eigrot.GIMBAL_ATOL`).

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.from_opk([1, 2, 3], degrees=True).as_opk(degrees=True).round(10)
        array([1., 2., 3.])
        """
        from ._euler import quat_to_opk

        return quat_to_opk(self._q, degrees=degrees, gimbal=gimbal)  # type: ignore[arg-type]

    def as_axis_angle(self, degrees: bool = False
                      ) -> tuple[np.ndarray, NDArray[np.floating] | np.floating]:
        """``(axis (..., 3), angle (...))``, angle in ``[0, pi]`` (eigrot extra).

        Examples
        --------
        >>> from eigrot import Rotation
        >>> axis, angle = Rotation.from_rotvec([0, 0, -1.0]).as_axis_angle()
        >>> axis, round(float(angle), 12)
        (array([ 0.,  0., -1.]), 1.0)
        """
        from ._axis_angle import quat_to_axis_angle

        return quat_to_axis_angle(self._q, degrees=degrees)

    # ------------------------------------------------------------ algebra
    def apply(self, vectors: ArrayLike, inverse: bool = False) -> np.ndarray:
        """Rotate vectors ``(..., 3)``; rotations and vectors broadcast (numpy rules).

        ``inverse=True`` applies the inverse rotation.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> r = Rotation.from_euler("z", 90, degrees=True)
        >>> r.apply([1, 0, 0], inverse=True).round(12) + 0.0
        array([ 0., -1.,  0.])
        """
        q = _conjugate(self._q, None) if inverse else self._q
        try:  # the kernel takes what _as_float does; else the checks below
            return _rotate(q, vectors, None)
        except (TypeError, ValueError):
            pass
        v = _as_float(vectors, "Rotation.apply", "vectors")
        if v.ndim == 0 or v.shape[-1] != 3:
            raise _shape_error("Rotation.apply", "vectors", "(..., 3)", v)
        try:
            return _rotate(q, v, None)
        except ValueError:
            raise ValueError(f"Rotation.apply: cannot broadcast {self.shape} rotations to "
                             f"{v.shape[:-1]} vectors") from None

    def __mul__(self, other: Rotation) -> Rotation:
        """Composition ``self * other``: apply ``other`` first, then ``self``.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> a = Rotation.from_euler("z", 30, degrees=True)
        >>> (a * a).as_euler("zyx", degrees=True).round(10) + 0.0
        array([60.,  0.,  0.])
        """
        if not isinstance(other, Rotation):
            return NotImplemented
        try:
            q = _multiply(self._q, other._q, None)
        except ValueError:
            raise ValueError(f"Rotation.__mul__: cannot broadcast {self.shape} rotations in first "
                             f"to {other.shape} rotations in second object") from None
        # not renormalised (scipy does): the product of unit quaternions is unit to
        # rounding, and every kernel normalises on use; a second pass would cost 1.6x
        r = _object_new(Rotation)
        r._q = q
        return r

    def __pow__(self, n: float, modulus: None = None) -> Rotation:
        """``n``-th power: the rotation about the same axis by ``n`` times the angle
        (angle in ``[0, pi]`` first, so fractional powers take the short way).

        Examples
        --------
        >>> from eigrot import Rotation
        >>> (Rotation.from_rotvec([0, 0, 1.0]) ** 0.5).as_rotvec()
        array([0. , 0. , 0.5])
        """
        if modulus is not None:
            raise NotImplementedError("Rotation.__pow__: modulus not supported")
        if isinstance(n, np.ndarray):
            if n.shape == (1,):
                n = n[0]
            elif n.ndim != 0:
                raise ValueError("Rotation.__pow__: array exponent must be a scalar, "
                                 f"got shape {n.shape}")
        if n == 0:
            q = np.zeros_like(self._q)
            q[..., 0] = 1.0
            return _new(q)
        if n == -1:
            return _new(_conjugate(self._q, None))
        if n == 1:
            return _new(self._q.copy())
        rv = _q2rv(self._q, None)
        rv *= n
        return _new(_rv2q(rv, None))

    def inv(self) -> Rotation:
        """The inverse rotation (the conjugate quaternion).

        Examples
        --------
        >>> from eigrot import Rotation
        >>> r = Rotation.from_rotvec([0.1, 0.2, 0.3])
        >>> (r * r.inv()).magnitude().round(12)
        np.float64(0.0)
        """
        r = _object_new(Rotation)
        r._q = _conjugate(self._q, None)
        return r

    def magnitude(self) -> NDArray[np.floating] | np.floating:
        """Rotation angles in ``[0, pi]``, shape ``(...)`` (a numpy scalar for one).

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.from_rotvec([0, 0, 0.5]).magnitude()
        np.float64(0.5)
        """
        return _magnitude(self._q)

    def approx_equal(self, other: Rotation, atol: float | None = None, degrees: bool = False
                     ) -> np.ndarray:
        """Whether ``other`` is within ``atol`` (radians, 1e-8 by default) of ``self``
        as a rotation (``q`` and ``-q`` are equal); broadcasting.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> a = Rotation.from_quat([0, 0, 0, 1])
        >>> a.approx_equal(Rotation.from_quat([0, 0, 0, -1]))
        array([ True])
        """
        if atol is None:
            if degrees:
                warnings.warn("atol must be set to use the degrees flag, defaulting to 1e-8 "
                              "radians.", UserWarning, stacklevel=2)
            atol = 1e-8
        elif degrees:
            atol = math.radians(atol)
        try:
            ang = _qangle(self._q, other._q, None)  # geodesic angle, q ~ -q
        except ValueError:
            raise ValueError(
                "Rotation.approx_equal: expected broadcastable shapes, got "
                f"{self.shape} rotations in first and {other.shape} rotations in second object"
            ) from None
        res = np.asarray(ang < atol)
        if ang.ndim == 0:  # scipy 1.17 answers one comparison with a (1,) array
            return res.reshape(1)
        return res

    def mean(self, weights: ArrayLike | None = None,
             axis: None | int | tuple[int, ...] = None) -> Rotation:
        """Chordal L2 mean (Markley's eigenvector method), over ``axis`` (all by default).

        Examples
        --------
        >>> from eigrot import Rotation
        >>> r = Rotation.from_euler("z", [[-10], [10]], degrees=True)
        >>> r.mean().magnitude().round(12)
        np.float64(0.0)
        """
        from ._rotation_extras import mean

        return _new(mean(self._q, weights, axis, "Rotation.mean"))

    def reduce(self, left: Rotation | None = None, right: Rotation | None = None,
               return_indices: bool = False) -> Rotation | _ReduceResult:
        """Reduce with the groups ``left`` / ``right``: ``q = l * p * r`` of the
        smallest magnitude over all ``l`` in ``left`` and ``r`` in ``right``.

        Examples
        --------
        >>> import numpy as np
        >>> from eigrot import Rotation
        >>> g = Rotation.create_group("C4")
        >>> r = Rotation.from_euler("z", 100, degrees=True)
        >>> round(float(np.degrees(r.reduce(g).magnitude())), 9)
        10.0
        """
        from ._rotation_extras import reduce

        return reduce(self, left, right, return_indices)

    @classmethod
    def create_group(cls, group: str, axis: str = "Z") -> Rotation:
        """A 3D rotation group: ``"I"``, ``"O"``, ``"T"``, ``"Dn"`` or ``"Cn"`` (n >= 1)
        about ``axis`` (``"X"``, ``"Y"`` or ``"Z"``), as scipy.

        Examples
        --------
        >>> from eigrot import Rotation
        >>> Rotation.create_group("O").shape
        (24,)
        """
        from ._rotation_extras import create_group

        return create_group(group, axis)

    # ------------------------------------------------------------ container protocol
    @property
    def single(self) -> bool:
        """Whether this holds one rotation (shape ``()``)."""
        return self._q.ndim == 1

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the array of rotations (``()`` for one)."""
        return self._q.shape[:-1]

    @property
    def dtype(self) -> np.dtype:
        """float64 or float32 (eigrot extra: scipy is always float64)."""
        return self._q.dtype

    def astype(self, dtype: DTypeLike) -> Rotation:
        """The same rotations in float32 or float64 (eigrot extra).

        Examples
        --------
        >>> import numpy as np
        >>> from eigrot import Rotation
        >>> Rotation.identity().astype(np.float32).as_matrix().dtype
        dtype('float32')
        """
        dt = np.dtype(dtype)
        if dt not in (_f32, _f64):
            raise TypeError(f"Rotation.astype: dtype must be float32 or float64, got {dt}")
        return _new(self._q.astype(dt))

    def __len__(self) -> int:
        if self._q.ndim == 1:
            raise TypeError("Single rotation has no len().")
        return len(self._q)

    def __bool__(self) -> bool:
        return True

    def __getitem__(self, indexer: object) -> Rotation:
        if self._q.ndim == 1:
            raise TypeError("Single rotation is not subscriptable.")
        idx = (*indexer, slice(None)) if isinstance(indexer, tuple) else (indexer, slice(None))
        if isinstance(indexer, Rotation):
            raise TypeError("Rotation.__getitem__: cannot index with a Rotation")
        return _new(np.array(self._q[idx], copy=True))

    def __setitem__(self, indexer: object, value: Rotation) -> None:
        if self._q.ndim == 1:
            raise TypeError("Single rotation is not subscriptable.")
        if not isinstance(value, Rotation):
            raise TypeError("value must be a Rotation object")
        idx = (*indexer, slice(None)) if isinstance(indexer, tuple) else (indexer, slice(None))
        self._q[idx] = value._q

    def __iter__(self) -> Iterator[Rotation]:
        if self._q.ndim == 1:
            raise TypeError("Single rotation is not iterable.")
        for i in range(self._q.shape[0]):
            yield _new(self._q[i].copy())

    def __repr__(self) -> str:
        m = f"{self.as_matrix()!r}".splitlines()
        m[1:] = [" " * 21 + line for line in m[1:]]
        return "Rotation.from_matrix(" + "\n".join(m) + ")"

    def __reduce__(self) -> tuple[Callable[[np.ndarray], Rotation], tuple[np.ndarray]]:
        return (_from_wxyz, (self._q,))

    def __copy__(self) -> Rotation:
        return _new(self._q.copy())

    def __deepcopy__(self, memo: dict[int, object]) -> Rotation:
        return _new(self._q.copy())


_object_new = object.__new__


def _random(num: object, rng: object, shape: object, random_state: object,
            legacy: bool) -> Rotation:
    s = _shape_arg("Rotation.random", num, shape)
    if random_state is not None:
        if rng is not None:
            raise ValueError("Rotation.random: give `rng` or `random_state`, not both")
        rng, legacy = random_state, True
    gen: np.random.RandomState | np.random.Generator
    if legacy and not isinstance(rng, np.random.Generator):
        if rng is None or rng is np.random:
            gen = np.random.mtrand._rand
        elif isinstance(rng, np.random.RandomState):
            gen = rng
        else:
            gen = np.random.RandomState(rng)  # type: ignore[arg-type]
    else:
        gen = np.random.default_rng(rng)  # type: ignore[arg-type]
    sample = gen.normal(size=(() if s is None else s) + (4,))
    return Rotation.from_quat(sample)


def _random_positional(f: Callable[..., Rotation]) -> staticmethod[..., Rotation]:
    # keeps f's signature (__wrapped__)
    """scipy's ``_transition_to_rng``: ``rng`` given by position keeps the
    legacy meaning of ``random_state`` (an int seeds ``RandomState``)."""
    import functools

    @functools.wraps(f)
    def random(*args: Any, **kwargs: Any) -> Rotation:
        if len(args) >= 2:
            num, rng, *rest = args
            if rest:
                raise TypeError(f"Rotation.random takes at most 2 positional arguments, "
                                f"got {len(args)}")
            if "rng" in kwargs or "num" in kwargs:
                raise TypeError("Rotation.random: argument given by position and by name")
            return _random(num, rng, kwargs.get("shape"), kwargs.get("random_state"), True)
        return f(*args, **kwargs)

    return staticmethod(random)


# Replaced after the class body, keeping the declared (typed) signature of Rotation.random.
setattr(Rotation, "random",  # noqa: B010
        _random_positional(Rotation.__dict__["random"].__func__))


def _from_wxyz(q: np.ndarray) -> Rotation:
    """Unpickle: the stored quaternions."""
    return _new(np.array(q, copy=True))


def _from_quat_array(quat: object, scalar_first: bool, normalize: bool, fn: str) -> np.ndarray:
    a = _float_array(quat, fn, "quat")
    if a.ndim == 0 or a.shape[-1] != 4:
        raise _shape_error(fn, "quat", "(..., 4)", a)
    q = np.array(a, copy=True) if scalar_first else _xyzw_to_wxyz(a)
    if normalize:
        try:
            _normalize(q, q)
        except ValueError as e:
            raise ValueError(f"{fn}: found zero norm quaternions in `quat` ({e})") from None
    return q


def _from_matrix_fix(m: np.ndarray, ok: NDArray[np.bool_] | np.bool_) -> np.ndarray:
    """scipy's handling of matrices that are not orthogonal: a determinant <= 0
    is an error, the others become the nearest rotation (SVD)."""
    m = np.array(m, copy=True)
    bad = ~np.asarray(ok)
    with np.errstate(invalid="ignore"):  # NaN matrices: NaN out, quietly
        det = np.linalg.det(m)
    neg = (det <= 0) & bad
    if np.any(neg):
        ind = np.argwhere(np.atleast_1d(neg))[0]
        raise ValueError(
            "Rotation.from_matrix: non-positive determinant (left-handed or null coordinate "
            f"frame) in rotation matrix {tuple(int(i) for i in ind)}: "
            f"{np.atleast_3d(m)[tuple(ind)] if m.ndim > 2 else m}")
    if m.ndim == 2:
        m = _core.orthonormalize(m, None)
    else:
        m[bad] = _core.orthonormalize(m[bad], None)
    return _m2q(m, False, None)


def _magnitude(q: np.ndarray) -> NDArray[np.floating] | np.floating:
    """``2 atan2(|v|, |w|)`` in ``[0, pi]`` (the angle of quat_to_axis_angle)."""
    return _q2aa(q)[1]


def _gimbal_report(fn: str, gimbal: str, suppress: bool, count: int, angles: np.ndarray,
                   first: object, what: str) -> None:
    if gimbal not in ("warn", "raise", "ignore"):
        raise ValueError(f"{fn}: argument 'gimbal' must be one of 'warn', 'raise' or "
                         f"'ignore', got {gimbal!r}")
    if suppress or gimbal == "ignore":
        return
    total = angles.size // 3
    msg = (f"{fn}: gimbal lock detected in {count} of {total} rotation"
           f"{'s' if total != 1 else ''} for {what} (first at index {first}); only the sum "
           "or difference of the first and third angle is determined there (the angles "
           "returned reproduce the rotation; where the split is undetermined the third "
           "angle is 0)")
    if gimbal == "raise":
        raise GimbalLockError(msg)
    warnings.warn(msg, GimbalLockWarning, stacklevel=3)
