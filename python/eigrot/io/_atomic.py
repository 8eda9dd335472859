"""Atomic output: nothing or the whole file, and no overwrite unless asked."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from typing import TextIO

__all__ = ["atomic_open"]


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str], *, force: bool = False) -> Iterator[TextIO]:
    """Open a temporary file beside ``path`` for writing text; on success it becomes ``path``.

    The text goes to a temporary file in the same directory, flushed and fsynced, then
    renamed onto ``path`` (``os.replace``, atomic on POSIX and Windows). An exception
    inside the block removes the temporary file and leaves ``path`` as it was. Without
    ``force`` an existing ``path`` is a FileExistsError, checked before and again at the
    rename (a hard link, which fails if the name appeared meanwhile).
    """
    path = os.fspath(path)
    if not force and os.path.lexists(path):
        raise FileExistsError(f"{path}: exists (use --force / force=True to overwrite)")
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(path)}.", suffix=".tmp",
                               dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        # mkstemp makes the file 0600: give it the mode a new file gets (or the old one's)
        try:
            mode = os.stat(path).st_mode & 0o7777
        except OSError:
            mode = 0o666 & ~_umask()
        os.chmod(tmp, mode)
        if force:
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)  # fails if path appeared meanwhile
            except FileExistsError:
                raise FileExistsError(f"{path}: exists (use --force / force=True to "
                                      "overwrite)") from None
            except OSError:  # a file system without hard links
                if os.path.lexists(path):
                    raise FileExistsError(f"{path}: exists (use --force / force=True to "
                                          "overwrite)") from None
                os.replace(tmp, path)
            else:
                os.unlink(tmp)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
