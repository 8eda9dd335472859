"""Errors of eigrot.io: one line, naming the file (and line) and what was expected."""

from __future__ import annotations

import os
from types import ModuleType
from typing import Callable

__all__ = ["FormatError", "MissingTagsError", "require"]


class FormatError(ValueError):
    """A file that cannot be read as the given format (``path:line: expected ..., got ...``)."""

    def __init__(self, path: str | os.PathLike[str], message: str, line: int | None = None) -> None:
        where = os.fspath(path) if line is None else f"{os.fspath(path)}:{line}"
        super().__init__(f"{where}: {message}")
        self.path = os.fspath(path)
        self.line = line

    def __reduce__(self) -> tuple[Callable[[str, str, int | None], FormatError],
                                  tuple[str, str, int | None]]:
        # picklable, so that worker processes can raise it
        return (_rebuild_format_error, (str(self), self.path, self.line))


def _rebuild_format_error(text: str, path: str, line: int | None) -> FormatError:
    e = FormatError.__new__(FormatError)
    ValueError.__init__(e, text)
    e.path, e.line = path, line
    return e


class MissingTagsError(ValueError):
    """Photos without the GPS or gimbal tags a pose needs (``missing`` lists them)."""

    def __init__(self, missing: list[tuple[str, str]]) -> None:
        first = "; ".join(f"{p}: {why}" for p, why in missing[:3])
        more = f" (and {len(missing) - 3} more)" if len(missing) > 3 else ""
        super().__init__(f"{len(missing)} photo(s) lack the tags a pose needs: {first}{more}")
        self.missing = missing


def require(module: str, what: str) -> ModuleType:
    """Import an optional dependency of the ``photo`` extra, or say how to install it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise ImportError(
            f"eigrot.io: {what} needs the optional package {module.split('.')[0]!r}: "
            f'pip install "eigrot[photo]"'
        ) from e
