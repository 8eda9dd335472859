"""Where the installed package keeps eigrot's C++ headers and CMake package config.

The wheel carries the same header-only C++ library that the extension is built
from: the headers in ``eigrot/include`` and the CMake package config in
``eigrot/share/cmake/eigrot``. A C++ project can build against them with::

    cmake -S . -B build -Deigrot_DIR="$(python -m eigrot --cmakedir)"

and ``find_package(eigrot CONFIG REQUIRED)`` / ``target_link_libraries(... eigrot::eigrot)``.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["get_cmake_dir", "get_include"]



def _data_root() -> Path:
    """The installed package directory that holds ``include`` and ``share``.

    Normally this file's own directory. In an editable install
    (``pip install -e .``) the Python sources stay in the checkout while the
    files CMake installs (the extension, the headers, the config) go to
    site-packages: there, they sit next to the compiled ``_core`` module.
    """
    here = Path(__file__).resolve().parent
    if (here / "include").is_dir():
        return here
    import importlib.util

    spec = importlib.util.find_spec("eigrot._core")
    if spec is not None and spec.origin:
        return Path(spec.origin).resolve().parent
    return here


def get_include() -> str:
    """Directory holding eigrot's C++ headers (``#include <eigrot/eigrot.hpp>``).

    Returns
    -------
    str
        The absolute path of ``eigrot/include`` inside the installed package. Pass it
        to the compiler as ``-I``; Eigen 3.4+ must be on the include path as well.

    Examples
    --------
    >>> import os, eigrot
    >>> os.path.isfile(os.path.join(eigrot.get_include(), "eigrot", "eigrot.hpp"))
    True
    """
    return str(_data_root() / "include")


def get_cmake_dir() -> str:
    """Directory holding ``eigrotConfig.cmake``, for ``-Deigrot_DIR=...``.

    Returns
    -------
    str
        The absolute path of ``eigrot/share/cmake/eigrot`` inside the installed
        package. ``find_package(eigrot CONFIG)`` then gives the target
        ``eigrot::eigrot``; the config finds Eigen on the system, or from
        ``cmeel-eigen`` in the same environment.

    Examples
    --------
    >>> import os, eigrot
    >>> os.path.isfile(os.path.join(eigrot.get_cmake_dir(), "eigrotConfig.cmake"))
    True
    """
    return str(_data_root() / "share" / "cmake" / "eigrot")
