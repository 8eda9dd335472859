from . import _core  # noqa: F401
from ._euler import *  # noqa: F401,F403
from ._errors import GimbalLockError, GimbalLockWarning  # noqa: F401
