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
import contextlib
import os
import shlex
import signal
import sys
from collections.abc import Iterator, Sequence

import flexloads.cli.envelope_commands as envelope_commands
import flexloads.cli.report_commands as report_commands
import flexloads.cli.run_commands as run_commands
from flexloads import __version__, interrupts
from flexloads.cli import flight_commands, loads_commands, response_commands, structure_commands
from flexloads.cli.common import DEFAULT_MODEL, EXIT_BAD_INPUT, CommandParser, check_options
from flexloads.cli.progress import Display, level_of
from flexloads.dynamics.trim import TrimError
from flexloads.envelope.engine import StepNotConvergedError
from flexloads.model import ModelError
from flexloads.response import UnstableCaseError
from flexloads.results import command_line
from flexloads.threads import limit_blas_threads

__all__ = ["DEFAULT_MODEL", "EXIT_BAD_INPUT", "build_parser", "main"]

LOG_LEVELS = ("DEBUG", "INFO", "WARNING", "ERROR")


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
        "With no sub-command: the main job, `flexloads run` on the bundled paper study "
        "(the reference paper's Sec. IV example; results to ./paper_study.nc).",
    )
    parser.add_argument("--version", action="version", version=f"flexloads {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=CommandParser)
    for group in (structure_commands, flight_commands, response_commands, loads_commands):
        group.register(sub)
    run_commands.register(sub)  # flexloads run: a study file (flexloads.study)
    report_commands.register(sub)  # flexloads report: a results file to HTML
    envelope_commands.register(sub)  # flexloads envelope: a CS-25 gust envelope study
    for command in sub.choices.values():  # after the list: every sub-command's
        _add_output_options(command)
    return parser


def _add_output_options(command: argparse.ArgumentParser) -> None:
    # What every sub-command shows on stderr: docs/command-line.md.
    shown = command.add_mutually_exclusive_group()
    shown.add_argument("-q", "--quiet", action="store_true",
                       help="print nothing but errors (no progress, no table)")  # fmt: skip
    shown.add_argument("-v", "--verbose", action="count", default=0,
                       help="show the library's log records: -v its stages (INFO), "
                       "-vv everything (DEBUG)")  # fmt: skip
    shown.add_argument("--log-level", choices=LOG_LEVELS, type=str.upper, metavar="LEVEL",
                       help=f"show log records from LEVEL up: {', '.join(LOG_LEVELS)}")  # fmt: skip


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``flexloads`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0 on success, 2 for bad input (a model file or an option, named in
        one line on stderr), 1 for good input without an answer there (no trim, an unstable
        case asked for a spectrum), 128 + the signal's number when stopped by Ctrl-C
        (130) or SIGTERM (143).
    """
    # Ctrl-C and a batch scheduler's SIGTERM end the run with one line: files being
    # written are removed, finished ones stay (flexloads.files, flexloads.interrupts).
    restore = interrupts.install()
    try:
        # One BLAS thread: flexloads' dense problems are small, and on a busy 2-core machine
        # two threads made them 4-17 times slower (benchmarks/bench_threads.py).
        with limit_blas_threads():
            status = _main(argv)
        interrupts.check()  # a signal held back inside a finalizer still ends the run
        return status
    except interrupts.Interrupted as exc:
        print(f"flexloads: {interrupts.message(exc.signum)}", file=sys.stderr)
        return 128 + exc.signum  # the status Interrupted exits with
    except KeyboardInterrupt:  # a SIGINT before the handler was in place
        print(f"flexloads: {interrupts.message(signal.SIGINT)}", file=sys.stderr)
        return 128 + signal.SIGINT
    finally:
        restore()


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except interrupts.Interrupted:
        raise
    except SystemExit as exc:  # --help, --version, or a bad option (one line printed)
        return exc.code if isinstance(exc.code, int) else EXIT_BAD_INPUT
    if args.command is None:
        args = parser.parse_args(["run"])  # the main job: the bundled paper study
    words = sys.argv[1:] if argv is None else list(argv)
    level = level_of(args.quiet, args.verbose, args.log_level)
    try:
        check_options(args)
        with Display(level) as display, command_line(shlex.join(["flexloads", *words])):
            args.display = display  # `run` feeds it the stages of its cases
            with _silenced(args.quiet):
                return args.run(args)
    except ModelError as exc:
        print(f"flexloads: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (TrimError, UnstableCaseError, StepNotConvergedError) as exc:  # no answer there
        print(f"flexloads: {args.model}: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # the reader (head, less) closed the pipe: not an error
        sys.stderr.close()
        return 0
    except OSError as exc:  # writing --out: a full disk, a folder made read-only meanwhile
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"flexloads: {where}{exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


@contextlib.contextmanager
def _silenced(quiet: bool) -> Iterator[None]:
    # --quiet: a sub-command's tables and file names go nowhere; errors (stderr) still show.
    if not quiet:
        yield
        return
    with open(os.devnull, "w", encoding="utf-8") as sink, contextlib.redirect_stdout(sink):
        yield
