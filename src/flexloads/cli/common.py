"""What every sub-command shares: the parser class, option checks and model loading."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import NoReturn

import numpy as np

from flexloads.atmosphere import isa
from flexloads.dynamics.eom import FlightModel, build_flight_model
from flexloads.dynamics.linearize import PAPER_Q_RIGID, PAPER_R, LQRError, lqr_gain, lqr_weights
from flexloads.dynamics.trim import TrimCondition, TrimResult, trim
from flexloads.model import ModelError, load_model
from flexloads.model.schema import Aircraft
from flexloads.model.variants import with_elastic_axis_offset
from flexloads.structure import Structure, StructureError, build_structure

DEFAULT_MODEL = "twinjet"
EXIT_BAD_INPUT = 2


class CommandParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit status 2."""

    def error(self, message: str) -> NoReturn:
        """Print one line naming the problem and exit with status 2.

        Parameters
        ----------
        message : str
            argparse's description of the problem.

        Raises
        ------
        SystemExit
            Always, with status 2.
        """
        # One line, not argparse's usage block.
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: {message} (see {self.prog} --help)\n")


def add_model_argument(parser: argparse.ArgumentParser, required: bool = False) -> None:
    """The positional MODEL argument: a model file or a bundled model's name.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A sub-command's parser.
    required : bool, optional
        Whether it must be given; otherwise it defaults to the bundled twin-jet.
    """
    if required:
        parser.add_argument("model", help="model file or bundled name")
    else:
        parser.add_argument("model", nargs="?", default=DEFAULT_MODEL,
                            help=f"model file or bundled name ({DEFAULT_MODEL})")  # fmt: skip


def check_options(args: argparse.Namespace) -> None:
    """Check the numbers of a command line: finite, in range, and options that go together.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of any sub-command.

    Raises
    ------
    ModelError
        On the first bad option, naming it.
    """
    numbers = ("airspeed", "altitude", "flight_path", "load_factor", "amplitude", "time", "dt",
               "density", "gradient", "duration", "ea_offset", "fg", "intensity",
               "lqr_q")  # fmt: skip
    for name in numbers:
        value = getattr(args, name, None)
        if value is not None and not np.isfinite(value):
            raise ModelError("command line", f"--{name.replace('_', '-')}", "must be finite")
    for name in ("airspeed", "density", "gradient", "duration", "time", "dt"):
        value = getattr(args, name, None)
        if value is not None and not value > 0:
            raise ModelError("command line", f"--{name}", f"must be positive, got {value:g}")
    altitude = getattr(args, "altitude", None)
    if altitude is not None:
        try:
            isa(altitude)
        except ValueError as exc:
            raise ModelError("command line", "--altitude", str(exc)) from None
    if hasattr(args, "clamped") and args.command in ("flutter", "divergence"):
        if args.clamped and not args.component:
            raise ModelError("command line", "--clamped", "needs --component NAME")
        if args.component and not args.clamped:
            raise ModelError("command line", "--component", "is only used with --clamped")
    out = getattr(args, "out", None)
    if out is not None:  # before any computation is spent on a result that cannot be written
        folder_wanted = args.command in ("gust", "turbulence")
        if not out.strip():
            raise ModelError("command line", "--out", "is empty")
        if folder_wanted and Path(out).exists() and not Path(out).is_dir():
            raise ModelError("command line", "--out", f"{out} is a file: give a folder")
        if not folder_wanted and Path(out).is_dir():
            raise ModelError("command line", "--out", f"{out} is a folder: give a file name")
        if args.command == "flutter" and Path(out).suffix != ".nc":
            raise ModelError("command line", "--out", f"{Path(out).name}: give a .nc file")
    if hasattr(args, "lqr_r"):
        lqr_weights_of(args, 6)  # checked before any trim is spent on a bad weight
        weighted = (args.lqr_q, args.lqr_r) != (None, None)
        if weighted and getattr(args, "open_loop", False):
            raise ModelError("command line", "--lqr-q/--lqr-r", "are not used with --open-loop")
        if weighted and args.command == "flutter" and not (args.free and args.lqr):
            raise ModelError("command line", "--lqr-q/--lqr-r", "are used with --free --lqr only")
    if args.command == "flutter":
        if args.lqr and not args.free:
            raise ModelError("command line", "--lqr", "is for the free aircraft: add --free")
        if args.free and args.density is not None:
            raise ModelError("command line", "--density", "the free aircraft trims in ISA: "
                             "give --altitude")  # fmt: skip
    if args.command in ("gust", "turbulence") and args.fg is not None:
        if args.command == "gust" and not args.cs25:
            raise ModelError("command line", "--fg", "is only used with --cs25")
        if not 0 < args.fg <= 1:
            raise ModelError("command line", "--fg", f"F_g lies in (0, 1], got {args.fg:g}")


def load_structure(model: str) -> tuple[Aircraft, Structure]:
    """Load a model and build its structure; a structural error becomes a ModelError.

    Parameters
    ----------
    model : str
        Model file or bundled name.

    Returns
    -------
    aircraft : Aircraft
        The validated model.
    structure : Structure
        Its structural matrices.
    """
    aircraft = load_model(model)
    try:
        return aircraft, build_structure(aircraft)
    except StructureError as exc:
        raise ModelError(model, exc.field, exc.problem) from None


def load_flight_model(args: argparse.Namespace) -> FlightModel:
    """The flight model of ``args.model``, with ``--ea-offset`` applied if given.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``model``, optionally ``ea_offset``).

    Returns
    -------
    FlightModel
        Structure and strips ready for trim and linearization.
    """
    aircraft, structure = load_structure(args.model)
    if getattr(args, "ea_offset", None) is not None:
        try:
            aircraft = with_elastic_axis_offset(aircraft, args.ea_offset)
        except ValueError as exc:
            raise ModelError("command line", "--ea-offset", str(exc)) from None
        structure = build_structure(aircraft)
    if not aircraft.components or all(c.strips is None for c in aircraft.components):
        raise ModelError(args.model, "components", "no component has aerodynamic strips")
    return build_flight_model(aircraft, structure)


def add_lqr_arguments(parser: argparse.ArgumentParser) -> None:
    """``--lqr-q`` and ``--lqr-r``: the weights of Eq. (18), the paper's by default.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A sub-command's parser.
    """
    parser.add_argument("--lqr-q", type=float,
                        help=f"Q on the rigid-body displacements ({PAPER_Q_RIGID:g})")  # fmt: skip
    parser.add_argument("--lqr-r", help="R on elevator,aileron,rudder,thrust "
                        f"({','.join(f'{r:g}' for r in PAPER_R)})")  # fmt: skip


def lqr_weights_of(args: argparse.Namespace, state_size: int) -> tuple[np.ndarray, np.ndarray]:
    """Q and R from ``--lqr-q`` and ``--lqr-r`` (the paper's where not given).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments.
    state_size : int
        Number of states of the model the gain is for.

    Returns
    -------
    Q, R : ndarray
        `flexloads.dynamics.linearize.lqr_weights`.
    """
    rigid = PAPER_Q_RIGID if args.lqr_q is None else args.lqr_q
    controls = PAPER_R
    if args.lqr_r is not None:
        try:
            controls = tuple(float(r) for r in args.lqr_r.split(","))
        except ValueError:
            raise ModelError(
                "command line", "--lqr-r", f"{args.lqr_r!r}: give four numbers"
            ) from None
    try:
        return lqr_weights(state_size, rigid, controls)  # type: ignore[arg-type]
    except ValueError as exc:
        option = "--lqr-q" if "rigid" in str(exc) else "--lqr-r"
        raise ModelError("command line", option, str(exc)) from None


def lqr_gain_of(args: argparse.Namespace, A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """The LQR gain of Eq. (18) with the command line's weights.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``--lqr-q``, ``--lqr-r``).
    A : ndarray, shape (s, s)
        State matrix.
    B : ndarray, shape (s, 4)
        Control matrix.

    Returns
    -------
    ndarray, shape (4, s)
        G, u = −G x.
    """
    try:
        return lqr_gain(A, B, *lqr_weights_of(args, A.shape[0]))
    except LQRError as exc:
        raise ModelError("command line", "--lqr-q/--lqr-r", str(exc)) from None


def add_flight_condition(parser: argparse.ArgumentParser) -> None:
    """``--airspeed``, ``--altitude`` and ``--ea-offset``: the flight condition of a case.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A sub-command's parser.
    """
    parser.add_argument("--airspeed", type=float, default=250.0, help="m/s TAS (250)")
    parser.add_argument("--altitude", type=float, default=7620.0, help="m (7620)")
    parser.add_argument("--ea-offset", type=float, help="e.a of wings and tails, m aft of r.a")


def trim_level_flight(args: argparse.Namespace, model: FlightModel) -> TrimResult:
    """Trim in steady level flight at ``--airspeed`` and ``--altitude``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments.
    model : FlightModel
        The flight model.

    Returns
    -------
    TrimResult
        The trimmed state; a `TrimError` propagates to `flexloads.cli.main` (exit 1).
    """
    try:
        condition = TrimCondition(airspeed=args.airspeed, altitude=args.altitude)
    except ValueError as exc:
        raise ModelError("command line", "--airspeed", str(exc)) from None
    return trim(model, condition)


def finite_or_none(value: float) -> float | None:
    """A number for a JSON document: ``None`` where it is not finite (JSON has no inf, NaN).

    Parameters
    ----------
    value : float
        The number.

    Returns
    -------
    float or None
        It, or None.
    """
    return float(value) if np.isfinite(value) else None
