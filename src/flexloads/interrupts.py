"""Ctrl-C and SIGTERM end a run with one line and exit status 128 + the signal's number.

Python runs a signal handler between two bytecodes of the main thread, wherever that is:
also inside an object's ``__del__`` (a netCDF file manager collected by the garbage
collector), where an exception is printed as "Exception ignored" and dropped — the run
would go on and end with status 0. So the handler raises `Interrupted` only where it
propagates; inside a finalizer it records the signal and comes back a few milliseconds
later (SIGALRM). `check` raises a recorded signal at the points that must not go on past
one (before a result file is put in place, at the end of the command), and `deferred`
holds signals off across the few lines that create or remove a temporary file, so that
an interrupt never leaves one behind.
"""

from __future__ import annotations

import os
import signal
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from types import FrameType

__all__ = ["Interrupted", "check", "deferred", "install", "message"]

SIGNALS = (signal.SIGINT, signal.SIGTERM)
RETRY_S = 0.005  # s before a signal caught inside a finalizer is raised again
# Frames whose exceptions Python prints and drops: finalizers.
_UNSAFE = frozenset({"__del__", "finalize.__call__", "finalize._exitfunc"})
# The import machinery: its module-lock weakref callback drops exceptions the same way
# (seen as "Exception ignored in: <function _get_module_lock.<locals>.cb>").
_UNSAFE_FILES = frozenset(
    {"<frozen importlib._bootstrap>", "<frozen importlib._bootstrap_external>"}
)
# pydantic: an exception raised in a Python callback it runs (a validator, a serializer)
# comes out wrapped in its own error (PydanticSerializationError), not as `Interrupted`.
_UNSAFE_PACKAGES = (f"{os.sep}pydantic{os.sep}",)

_pending: int | None = None
_deferring = 0  # depth of `deferred` blocks: the handler records instead of raising


class Interrupted(SystemExit):
    """The run was stopped by a signal: exit status 128 + its number.

    Parameters
    ----------
    signum : int
        The signal (``signal.SIGINT``, ``signal.SIGTERM``).
    """

    def __init__(self, signum: int) -> None:
        super().__init__(128 + signum)
        self.signum = signum


def message(signum: int) -> str:
    """The one line printed for a signal, e.g. ``interrupted (SIGINT)``.

    Parameters
    ----------
    signum : int
        The signal.

    Returns
    -------
    str
        What happened, in words.
    """
    name = signal.Signals(signum).name
    return f"interrupted ({name})" if signum == signal.SIGINT else f"stopped by {name}"


def _in_finalizer(frame: FrameType | None) -> bool:
    while frame is not None:
        code = frame.f_code
        if code.co_name in _UNSAFE or code.co_qualname in _UNSAFE:
            return True
        if code.co_filename in _UNSAFE_FILES:
            return True
        if any(package in code.co_filename for package in _UNSAFE_PACKAGES):
            return True
        frame = frame.f_back
    return False


def _cancel_retry() -> None:
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
    except ValueError:  # not the main thread
        pass


def _handler(signum: int, frame: FrameType | None) -> None:
    global _pending
    if signum != signal.SIGALRM:
        _pending = signum
    if _pending is None:  # a stray alarm
        return
    if _deferring:  # `deferred` raises it on leaving the block
        return
    if _in_finalizer(frame):  # raising here would be dropped: try again shortly
        signal.setitimer(signal.ITIMER_REAL, RETRY_S)
        return
    _cancel_retry()
    raise Interrupted(_pending)


def install() -> Callable[[], None]:
    """Route SIGINT and SIGTERM to `Interrupted`; a no-op outside the main thread.

    Returns
    -------
    callable
        Restores the handlers there were before (and forgets a recorded signal).
    """
    previous = {}
    try:
        for signum in (*SIGNALS, signal.SIGALRM):
            previous[signum] = signal.signal(signum, _handler)
    except ValueError:  # not the main thread: signals are not ours to handle
        pass

    def restore() -> None:
        global _pending
        if previous:
            signal.setitimer(signal.ITIMER_REAL, 0.0)
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        _pending = None

    return restore


def check() -> None:
    """Raise `Interrupted` if a signal came and was held back.

    Raises
    ------
    Interrupted
        For the recorded signal.
    """
    if _pending is not None:
        _cancel_retry()  # a retry alarm left armed would kill the exiting process (SIGALRM)
        raise Interrupted(_pending)


@contextmanager
def deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM off for the block; one that came is raised on leaving it.

    A flag the handler reads, not a signal mask: a mask holds a signal off only in the
    thread that sets it, and the kernel gives a signal sent to the process to any thread
    that does not block it (a BLAS worker), after which Python runs the handler in the main
    thread all the same, inside the block.

    Yields
    ------
    None
        Inside the block the handler only records a signal.
    """
    global _deferring
    _deferring += 1
    try:
        yield
    finally:
        _deferring -= 1
        if not _deferring:
            check()
