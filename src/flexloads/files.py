"""Atomic file writing: a crash or an interrupt leaves the old file or the new one, never
half of one.

The new contents go to a temporary file beside the destination, renamed onto it when
complete (an atomic rename on POSIX). A Python exception, Ctrl-C, or a SIGTERM (which the
``flexloads`` command turns into an exit) also removes the temporary file; a SIGKILL or a
power cut can leave one behind, named ``.NAME.XXXX.tmp``, never in place of a result.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

# Read once: setting the umask to read it is process-wide, not safe once threads run.
_UMASK = os.umask(0o022)
os.umask(_UMASK)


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
    if path.is_dir():
        raise IsADirectoryError(21, "is a folder, not a file", str(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.",
                                             suffix=".tmp")  # fmt: skip
    except OSError as exc:  # name the destination, not the temporary file
        raise OSError(exc.errno, exc.strerror, str(path)) from None
    os.close(handle)
    try:
        yield temporary
        # mkstemp makes the file private (0600); give it the permissions of a plain file.
        os.chmod(temporary, 0o666 & ~_UMASK)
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


def write_npz(path: str | Path, **arrays: NDArray) -> Path:
    """Write arrays to a NumPy ``.npz`` file so that an interruption leaves no half file.

    Parameters
    ----------
    path : str or Path
        Destination file (``.npz``).
    **arrays : ndarray
        The arrays, by name.

    Returns
    -------
    Path
        The file written.
    """
    path = Path(path)
    with atomic_destination(path) as temporary:
        with open(temporary, "wb") as stream:  # a file object: savez adds no ".npz"
            np.savez(stream, **arrays)
    return path
