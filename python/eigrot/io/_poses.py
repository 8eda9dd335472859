"""The one in-memory form every reader produces and every writer takes.

A :class:`Poses` holds N camera poses as arrays:

* ``names``: the image names (unique), a list of str;
* ``positions``: ``(N, 3)`` camera centres C in ``crs`` (x east / easting,
  y north / northing, z up; for a geographic CRS: longitude, latitude in
  degrees and ellipsoidal height);
* ``rotations``: ``(N, 3, 3)`` world-to-camera rotation matrices in the
  OpenCV / COLMAP / OpenSfM camera axes (x right, y down, z forward), so that a
  world point X has camera coordinates ``x_cam = R (X - C)``;
* ``crs``: the coordinate reference system of ``positions`` ("EPSG:32634",
  WKT or PROJ string), or None when the file did not say (a local frame);
* ``extras``: what one format carries and the others cannot (COLMAP image and
  camera ids and POINTS2D lines, OpenSfM cameras and shot fields, ...), so a
  file read and written back in its own format keeps them.

Omega-phi-kappa in every format here is the photogrammetric convention of
Pix4D (design.md): ``C_EB = R_x(omega) R_y(phi) R_z(kappa)`` is the
camera-to-world rotation with the PATB camera axes (x right, y to the image
top, z backwards), and Wolf's object-to-image matrix
``eigrot.opk_to_matrix(opk) = C_EB^T`` is the world-to-camera rotation in PATB
axes. The OpenCV axes differ from PATB by the flip ``F = diag(1, -1, -1)``:
``R_opencv = F @ opk_to_matrix(opk)``. The conversions are eigrot.photogrammetry's
(``opk_to_camera_matrix``, ``camera_matrix_to_opk``, ``camera_center``,
``camera_translation``), batched: one call per file.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from eigrot import photogrammetry as pg

__all__ = ["Poses", "PATB_TO_OPENCV"]

#: The camera-axes flip between PATB (x right, y up, z back) and OpenCV
#: (x right, y down, z forward); it is its own inverse.
PATB_TO_OPENCV = np.diag([1.0, -1.0, -1.0])


@dataclass
class Poses:
    """Camera poses: names, positions (N, 3), world-to-camera rotations (N, 3, 3), CRS.

    Examples
    --------
    >>> import numpy as np
    >>> from eigrot.io import Poses
    >>> p = Poses.from_opk(["a.jpg"], [[10.0, 20.0, 30.0]], [[0.0, 0.0, 90.0]], degrees=True)
    >>> p.opk(degrees=True).round(9) + 0.0
    array([[ 0.,  0., 90.]])
    >>> p.rotations[0].round(12) + 0.0   # OpenCV axes: x_cam = R (X - C)
    array([[ 0.,  1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0., -1.]])
    """

    names: list[str]
    positions: np.ndarray
    rotations: np.ndarray
    crs: str | None = None
    extras: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.names = [str(n) for n in self.names]
        n = len(self.names)
        self.positions = np.array(self.positions, dtype=np.float64)
        self.rotations = np.array(self.rotations, dtype=np.float64)
        if n == 0:  # an empty file: accept [] for either array
            self.positions = self.positions.reshape(0, 3)
            self.rotations = self.rotations.reshape(0, 3, 3)
        if self.positions.shape != (n, 3):
            raise ValueError(f"Poses: positions must have shape ({n}, 3) for {n} names, "
                             f"got {self.positions.shape}")
        if self.rotations.shape != (n, 3, 3):
            raise ValueError(f"Poses: rotations must have shape ({n}, 3, 3) for {n} names, "
                             f"got {self.rotations.shape}")
        if len(set(self.names)) != n:
            seen: set[str] = set()
            dup = next(x for x in self.names if x in seen or seen.add(x))  # type: ignore[func-returns-value]
            raise ValueError(f"Poses: image names must be unique, {dup!r} appears twice")

    def __len__(self) -> int:
        return len(self.names)

    # --- constructors from the conventions of the formats -------------------------------
    @classmethod
    def from_opk(cls, names: Iterable[str], positions: ArrayLike, opk: ArrayLike, *,
                 degrees: bool = False, crs: str | None = None,
                 extras: dict[str, Any] | None = None) -> Poses:
        """Poses from omega-phi-kappa (Pix4D's convention, see the module docstring)."""
        R = pg.opk_to_camera_matrix(np.asarray(opk, dtype=np.float64).reshape(-1, 3),
                                    convention="opencv", degrees=degrees)
        return cls(list(names), np.asarray(positions), R, crs, dict(extras or {}))

    @classmethod
    def from_world_to_camera(cls, names: Iterable[str], R: ArrayLike, t: ArrayLike, *,
                             crs: str | None = None,
                             extras: dict[str, Any] | None = None) -> Poses:
        """Poses from OpenCV world-to-camera ``x_cam = R X + t`` (centre ``C = -R^T t``)."""
        Rm = np.asarray(R, dtype=np.float64).reshape(-1, 3, 3)
        tv = np.asarray(t, dtype=np.float64).reshape(-1, 3)
        C = pg.camera_center(Rm, tv)
        return cls(list(names), C, Rm, crs, dict(extras or {}))

    # --- views in the conventions of the formats -----------------------------------------
    def opk(self, *, degrees: bool = False) -> np.ndarray:
        """Omega-phi-kappa ``(N, 3)`` (Pix4D's convention); gimbal lock warns as matrix_to_opk."""
        if len(self) == 0:
            return np.empty((0, 3))
        return pg.camera_matrix_to_opk(self.rotations, convention="opencv", degrees=degrees)

    def translations(self) -> np.ndarray:
        """OpenCV world-to-camera translations ``t = -R C``, ``(N, 3)``."""
        if len(self) == 0:
            return np.empty((0, 3))
        return pg.camera_translation(self.rotations, self.positions)

    def select(self, index: slice | int | Sequence[int] | np.ndarray) -> Poses:
        """The poses at ``index`` (a slice, mask or index array); extras indexed alike."""
        idx = np.arange(len(self))[index]
        extras = {k: ([v[i] for i in idx] if isinstance(v, list) and len(v) == len(self) else v)
                  for k, v in self.extras.items()}
        return Poses([self.names[i] for i in idx], self.positions[idx], self.rotations[idx],
                     self.crs, extras)
