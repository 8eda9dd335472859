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

__version__: str = _core.__version__

__all__ = sorted(
    [*_q_all, *_aa_all, *_m_all, *_e_all, "GimbalLockError", "GimbalLockWarning", "get_cmake_dir",
     "get_include", "__version__",
     *_d_all]  # derivatives (issue #16)
)
