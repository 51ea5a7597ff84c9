"""Atomic file writing: a crash or an interrupt leaves the old file or the new one, never
half of one, and no temporary file behind."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def atomic_destination(path: str | Path) -> Iterator[str]:
    """A temporary path beside `path`, renamed onto it when the block ends without error.

    Parameters
    ----------
    path : str or Path
        The destination; its folder is created if missing.

    Yields
    ------
    str
        The temporary file to write (``.NAME.XXXX.tmp`` in the same folder, so the rename
        is atomic). On an exception it is removed and the destination left untouched.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(handle)
    try:
        yield temporary
        # mkstemp makes the file private (0600); give it the permissions of a plain file.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)
        with open(temporary, "rb+") as stream:
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def write_text_atomically(path: str | Path, text: str) -> None:
    """Write a text file atomically.

    Parameters
    ----------
    path : str or Path
        Destination.
    text : str
        Contents (UTF-8).
    """
    with atomic_destination(path) as temporary:
        Path(temporary).write_text(text, encoding="utf-8")
