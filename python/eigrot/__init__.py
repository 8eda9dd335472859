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

from . import _core
from ._algebra import *  # noqa: F403
from ._algebra import __all__ as _alg_all
from ._axis_angle import *  # noqa: F403
from ._axis_angle import __all__ as _aa_all

# derivatives (issue #16)
from ._derivatives import *  # noqa: F403
from ._derivatives import __all__ as _d_all
from ._errors import GimbalLockError, GimbalLockWarning  # noqa: F401
from ._euler import *  # noqa: F403
from ._euler import __all__ as _e_all
from ._matrix import *  # noqa: F403
from ._matrix import __all__ as _m_all
from ._paths import get_cmake_dir, get_include  # noqa: F401
from ._quaternion import *  # noqa: F403
from ._quaternion import __all__ as _q_all
from ._rodrigues import *  # noqa: F403
from ._rodrigues import __all__ as _rod_all

# isort: split
# --- statistics, Davenport angles, Euler time series (algebra2)
from ._davenport import *  # noqa: F403, E402
from ._davenport import __all__ as _dav_all  # noqa: E402
from ._euler_series import *  # noqa: F403, E402
from ._euler_series import __all__ as _es_all  # noqa: E402
from ._statistics import *  # noqa: F403, E402
from ._statistics import __all__ as _stat_all  # noqa: E402

# --- rotation objects (issue 17): scipy.spatial.transform drop-ins ---
_rotation_all = ["Rotation", "Slerp", "RigidTransform"]
from ._rigid_transform import RigidTransform  # noqa: E402, F401
from ._rotation import Rotation  # noqa: E402, F401
from ._slerp import Slerp  # noqa: E402, F401

# --- end rotation objects ---

__version__: str = _core.__version__

__all__ = sorted(
    [*_q_all, *_aa_all, *_m_all, *_e_all, "GimbalLockError", "GimbalLockWarning", "get_cmake_dir",
     "get_include", "__version__",
     # algebra (issue 15, algebra1)
     *_alg_all, *_rod_all,
     *_d_all]  # derivatives (issue #16)
    + _stat_all + _dav_all + _es_all  # statistics, Davenport, Euler series (algebra2)
    + _rotation_all  # rotation objects (issue 17)
)


# photogrammetry: the subpackage eigrot.photogrammetry is imported on first use
# (`import eigrot.photogrammetry`, or the attribute), so `import eigrot` stays light.
def __getattr__(name: str):
    if name == "photogrammetry":
        import importlib

        return importlib.import_module("." + name, __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
# end photogrammetry
