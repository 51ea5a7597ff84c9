"""The ``flexloads`` command.

Every sub-command takes a model (a path or a bundled model's name), prints a human table
by default and one JSON document with ``--json``. Bad input ends with one line on stderr
naming the file, the field and the problem, and exit status 2.

One module per group of sub-commands, each registering its own parsers:
`structure_commands` (modes, mass, tune), `flight_commands` (trim, divergence, flutter),
`response_commands` (gust, turbulence); `common` holds what they share.
"""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Sequence

from flexloads import __version__
from flexloads.cli import flight_commands, response_commands, structure_commands
from flexloads.cli.common import DEFAULT_MODEL, EXIT_BAD_INPUT, CommandParser, check_options
from flexloads.dynamics.trim import TrimError
from flexloads.model import ModelError
from flexloads.response import UnstableCaseError

__all__ = ["DEFAULT_MODEL", "EXIT_BAD_INPUT", "build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``flexloads`` command.

    Returns
    -------
    argparse.ArgumentParser
        Parser with the sub-commands ``modes``, ``mass``, ``tune``, ``trim``,
        ``divergence``, ``flutter``, ``gust`` and ``turbulence``.
    """
    parser = CommandParser(
        prog="flexloads",
        description="Dynamic response and structural loads of a flexible aircraft. "
        f"With no sub-command: the modes of the bundled {DEFAULT_MODEL!r} model.",
    )
    parser.add_argument("--version", action="version", version=f"flexloads {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=CommandParser)
    for group in (structure_commands, flight_commands, response_commands):
        group.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``flexloads`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0 on success, 2 for bad input, 1 when the aircraft cannot be trimmed.
    """
    # A batch scheduler's SIGTERM ends the run like Ctrl-C: files being written are removed,
    # finished ones stay (flexloads.files).
    signal.signal(signal.SIGTERM, _exit_on_signal)
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        args = parser.parse_args(["modes"])
    if getattr(args, "count", 1) < 1:
        parser.error("--count must be at least 1")
    try:
        check_options(args)
        return args.run(args)
    except ModelError as exc:
        print(f"flexloads: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (TrimError, UnstableCaseError) as exc:  # good input, but no answer there
        print(f"flexloads: {args.model}: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # the reader (head, less) closed the pipe: not an error
        sys.stderr.close()
        return 0
    except OSError as exc:  # e.g. --out where a folder cannot be created or written
        print(f"flexloads: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


def _exit_on_signal(signum: int, frame: object) -> None:
    raise SystemExit(128 + signum)
