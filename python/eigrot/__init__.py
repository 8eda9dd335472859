"""eigrot: fast, unambiguous 3D rotations.

Conventions (the same in Python and C++):

* quaternions are ``(..., 4)`` arrays ``[w, x, y, z]`` (scalar first),
  Hamilton algebra, ``r' = q r q^-1``;
* a rotation matrix acts on column vectors, ``v' = M @ v`` (active); every
  representation denotes one linear operator, with no hidden transpose;
* angles are radians unless ``degrees=True``.

Every function takes any batch shape, broadcasts like numpy, keeps float32 as
float32 (float64 otherwise), accepts any memory layout and never modifies its
inputs. Functions that return one array accept ``out=``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import _core
from ._algebra import *  # noqa: F403
from ._axis_angle import *  # noqa: F403

# derivatives (issue #16)
from ._derivatives import *  # noqa: F403
from ._errors import GimbalLockError, GimbalLockWarning
from ._euler import *  # noqa: F403
from ._matrix import *  # noqa: F403
from ._paths import get_cmake_dir, get_include
from ._quaternion import *  # noqa: F403
from ._rodrigues import *  # noqa: F403

# isort: split
# --- statistics, Davenport angles, Euler time series (algebra2)
from ._davenport import *  # noqa: F403, E402
from ._euler_series import *  # noqa: F403, E402

# --- rotation objects (issue 17): scipy.spatial.transform drop-ins ---
from ._rigid_transform import RigidTransform  # noqa: E402
from ._rotation import Rotation  # noqa: E402
from ._slerp import Slerp  # noqa: E402
from ._statistics import *  # noqa: F403, E402

# --- end rotation objects ---

if TYPE_CHECKING:  # the lazy subpackages (__getattr__ below), for type checkers
    from . import io, photogrammetry  # noqa: F401  (reached through __getattr__)

__version__: str = _core.__version__

# The public names, one group per module, as a literal list that type checkers read
# (``from eigrot import *``). tests/test_init.py checks that it is the union of the
# submodules' __all__ plus the names imported here, and that every name resolves.
__all__ = [
    "__version__", "GimbalLockError", "GimbalLockWarning", "get_cmake_dir", "get_include",
    # _quaternion
    "matrix_to_quat", "quat_conjugate", "quat_dot", "quat_inverse", "quat_multiply",
    "quat_norm", "quat_normalize", "quat_rotate", "quat_to_matrix", "wxyz_to_xyzw",
    "xyzw_to_wxyz",
    # _axis_angle
    "axis_angle_to_matrix", "axis_angle_to_quat", "matrix_to_axis_angle",
    "matrix_to_rotvec", "quat_to_axis_angle", "quat_to_rotvec", "rotvec_to_matrix",
    "rotvec_to_quat",
    # _matrix
    "ROTATION_ATOL", "elementary_matrix", "is_rotation_matrix", "orthonormalize",
    # _euler
    "GIMBAL_ATOL", "euler_to_matrix", "matrix_to_euler", "euler_to_quat", "quat_to_euler",
    "opk_to_matrix", "matrix_to_opk", "opk_to_quat", "quat_to_opk", "is_gimbal_lock",
    # _algebra (issue 15, algebra1)
    "matrix_angle", "quat_angle", "quat_between", "quat_canonical", "quat_continuous",
    "quat_exp", "quat_log", "quat_power", "quat_slerp",
    # _rodrigues (algebra1)
    "gibbs_to_matrix", "gibbs_to_quat", "matrix_to_gibbs", "matrix_to_mrp", "mrp_to_matrix",
    "mrp_to_quat", "quat_to_gibbs", "quat_to_mrp",
    # _derivatives (issue #16)
    "so3_hat", "so3_vee", "so3_right_jacobian", "so3_left_jacobian",
    "so3_right_jacobian_inverse", "so3_left_jacobian_inverse", "euler_jacobian",
    "opk_jacobian", "quat_to_matrix_jacobian", "quat_rotate_jacobian",
    "quat_multiply_jacobian", "euler_rate_matrix", "euler_rates", "quat_rate",
    "angular_velocity", "quat_integrate",
    # _statistics, _davenport, _euler_series (algebra2)
    "align_vectors", "quat_mean", "random_quat",
    "davenport_to_matrix", "davenport_to_quat", "matrix_to_davenport", "quat_to_davenport",
    "unwrap_euler",
    # rotation objects (issue 17)
    "Rotation", "Slerp", "RigidTransform",
]

# The subpackages eigrot.photogrammetry and eigrot.io are imported on first use (the
# attribute, or `import eigrot.io`), so `import eigrot` stays light: eigrot.io brings
# its readers and writers (and, when used, pyproj and Pillow).
_LAZY_SUBPACKAGES = ("io", "photogrammetry")


def __getattr__(name: str) -> object:
    if name in _LAZY_SUBPACKAGES:
        import importlib

        return importlib.import_module("." + name, __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
