"""``python -m eigrot``: where the installed C++ headers and CMake config are.

``--includes`` prints the include directory, ``--cmakedir`` the directory of
``eigrotConfig.cmake`` (for ``-Deigrot_DIR=...``), ``--version`` the version.
"""

from __future__ import annotations

import argparse
import sys

from ._paths import get_cmake_dir, get_include


def _version() -> str:
    try:
        from importlib.metadata import version

        return version("eigrot")
    except Exception:  # not installed as a distribution (e.g. a source tree on sys.path)
        from . import _core

        return str(_core.__version__)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m eigrot",
        description="Print where eigrot's C++ headers and CMake package config are installed.",
    )
    parser.add_argument(
        "--includes",
        action="store_true",
        help="the include directory (for -I; holds eigrot/eigrot.hpp)",
    )
    parser.add_argument(
        "--cmakedir",
        action="store_true",
        help="the directory of eigrotConfig.cmake (for -Deigrot_DIR=...)",
    )
    parser.add_argument("--version", action="store_true", help="the version of eigrot")
    args = parser.parse_args(argv)
    if not (args.includes or args.cmakedir or args.version):
        parser.print_help()
        return 1
    if args.version:
        print(_version())
    if args.includes:
        print(get_include())
    if args.cmakedir:
        print(get_cmake_dir())
    return 0


if __name__ == "__main__":
    sys.exit(main())
