from . import _core  # noqa: F401
from ._paths import get_cmake_dir, get_include  # noqa: F401
