"""Atomic file writing: a crash or an interrupt leaves the old file or the new one, never
half of one.

The new contents go to a temporary file beside the destination, renamed onto it when
complete (an atomic rename on POSIX). A Python exception, Ctrl-C, or a SIGTERM (which the
``flexloads`` command turns into an exit, `flexloads.interrupts`) also removes the temporary
file, at any point of its life: signals are held off while it is created and removed. A
SIGKILL or a power cut can leave one behind, named ``.NAME.XXXX.tmp``, never in place of a
result. An error while writing names the destination.
"""

from __future__ import annotations

import errno
import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from flexloads import interrupts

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

    Raises
    ------
    OSError
        With the destination as its ``filename``: a folder, a device, a folder that cannot
        be made or written, a full disk.
    """
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(21, "is a folder, not a file", str(path))
    if path.exists() and not path.is_file():
        # The rename would replace a device or a pipe (/dev/full), not write into it.
        raise OSError(errno.EINVAL, "is not a regular file", str(path))
    temporary = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        # Signals held off until the name is known, so that the cleanup below sees it.
        with interrupts.deferred():
            handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.",
                                                 suffix=".tmp")  # fmt: skip
            os.close(handle)
        yield temporary
        # mkstemp makes the file private (0600); give it the permissions of a plain file.
        os.chmod(temporary, 0o666 & ~_UMASK)
        with open(temporary, "rb+") as stream:
            os.fsync(stream.fileno())
        # A signal held back (it came inside a finalizer) stops the run here, not after.
        interrupts.check()
        os.replace(temporary, path)
    except BaseException as exc:
        if temporary is not None:
            with interrupts.deferred():  # a second signal must not stop the cleanup
                Path(temporary).unlink(missing_ok=True)
        if isinstance(exc, OSError) and exc.filename != str(path):
            # Name the destination, not the temporary file (or nothing: a full disk).
            raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from exc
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
            # allow_pickle named (numpy's default): else the stubs read **arrays as filling it
            np.savez(stream, allow_pickle=True, **arrays)
    return path
