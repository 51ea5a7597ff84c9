"""What every sub-command shares: the parser class, option checks and model loading."""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

import numpy as np
import xarray as xr

from flexloads.control.lqr import PAPER_Q_RIGID, PAPER_R, LQRError, lqr_gain, lqr_weights
from flexloads.dynamics.eom import FlightModel, build_flight_model
from flexloads.dynamics.trim import TrimCondition, TrimResult, trim
from flexloads.loads.linear import LOAD_METHODS, RETAINED_DEFAULT
from flexloads.loads.peaks import EXTREMES
from flexloads.loads.stations import MonitoringStation, resolve_stations
from flexloads.model import ModelError, bundled_models, load_model
from flexloads.model.schema import Aircraft
from flexloads.model.variants import with_elastic_axis_offset
from flexloads.structure import Structure, StructureError, build_structure
from flexloads.study.schema import StudyFile, study_from_document

DEFAULT_MODEL = "twinjet"
EXIT_BAD_INPUT = 2
# Share of the memory the system reports available that one run may plan to fill: the rest
# is for the model's matrices, the solvers' work arrays and everything else running.
MEMORY_FRACTION = 0.5

# An option's value that starts with "-" but is a number, a MIN:MAX:COUNT range or a
# comma-separated list of numbers (1e-3, -.5, -5:400:80, -inf): argparse's own test knows
# neither exponents nor ranges, and would take "-3e-2" for an option.
_NUMBER = r"(?:(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|inf(?:inity)?|nan)"
NEGATIVE_NUMBER = re.compile(rf"^-{_NUMBER}(?:[:,][-+]?{_NUMBER})*$", re.IGNORECASE)


class Bounded:
    """An argparse ``type=``: a number parsed and refused outside a physical range.

    Parameters
    ----------
    low, high : float
        The range, in the option's unit.
    unit : str, optional
        The unit, written after the range (``"m/s"``); empty for a number without one.
    low_open, high_open : bool, optional
        Whether the range excludes `low` (``high``): ``(0, 50]`` for a positive amplitude.
    integer : bool, optional
        Whether the value is a whole number.

    Examples
    --------
    >>> Bounded(0, 50, "m/s", low_open=True).text
    '(0, 50] m/s'
    """

    def __init__(
        self,
        low: float,
        high: float,
        unit: str = "",
        *,
        low_open: bool = False,
        high_open: bool = False,
        integer: bool = False,
    ) -> None:
        self.low, self.high, self.unit = low, high, unit
        self.low_open, self.high_open, self.integer = low_open, high_open, integer
        self.__name__ = "integer" if integer else "number"  # argparse names the type by it

    @property
    def text(self) -> str:
        """The range as written in help texts and errors, e.g. ``[9, 500] m``."""
        interval = (f"{'(' if self.low_open else '['}{self.low:g}, "
                    f"{self.high:g}{')' if self.high_open else ']'}")  # fmt: skip
        return f"{interval} {self.unit}".rstrip()

    def __call__(self, text: str) -> float:
        """Parse one option value.

        Parameters
        ----------
        text : str
            The value as given on the command line.

        Returns
        -------
        float or int
            The value, in range.

        Raises
        ------
        argparse.ArgumentTypeError
            When it is not a number or lies outside the range; argparse puts the option's
            name before the message.
        """
        try:
            value = int(text) if self.integer else float(text)
        except ValueError:
            kind = "a whole number" if self.integer else "a number"
            raise argparse.ArgumentTypeError(f"{text!r} is not {kind} in {self.text}") from None
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        if not (above and below):  # NaN fails both
            raise argparse.ArgumentTypeError(f"{text} is outside {self.text}")
        return value


class BoundedList:
    """An argparse ``type=``: `count` comma-separated numbers, each in one range.

    Parameters
    ----------
    count : int
        How many numbers.
    each : Bounded
        The range of every one.
    """

    def __init__(self, count: int, each: Bounded) -> None:
        self.count, self.each = count, each
        self.__name__ = "list"

    def __call__(self, text: str) -> tuple[float, ...]:
        """Parse the list.

        Parameters
        ----------
        text : str
            The value as given, e.g. ``"1,1,1,0.01"``.

        Returns
        -------
        tuple of float
            The numbers, each in range.

        Raises
        ------
        argparse.ArgumentTypeError
            On a wrong count or a number out of range.
        """
        parts = [part.strip() for part in text.split(",")]
        if len(parts) != self.count:
            raise argparse.ArgumentTypeError(
                f"{text!r}: give {self.count} comma-separated numbers, each in {self.each.text}"
            )
        return tuple(self.each(part) for part in parts)


# The physical range of every numeric option, in one place (and in every help text).
AIRSPEED = Bounded(1.0, 340.3, "m/s")  # up to Mach 1 at sea level; Mach < 1 checked at altitude
ALTITUDE = Bounded(0.0, 20000.0, "m")  # the ISA model's range (flexloads.atmosphere)
EA_OFFSET = Bounded(-5.0, 5.0, "m")
FLIGHT_PATH = Bounded(-90.0, 90.0, "deg")
LOAD_FACTOR = Bounded(-4.0, 10.0)
GUST_AMPLITUDE = Bounded(-50.0, 50.0, "m/s")
GUST_GRADIENT = Bounded(5.0, 1000.0, "m")
GUST_DURATION = Bounded(0.03, 60.0, "s")  # and V·T/2 within GUST_GRADIENT (checked)
FLIGHT_PROFILE_FACTOR = Bounded(0.0, 1.0, low_open=True)
INTENSITY = Bounded(0.0, 50.0, "m/s", low_open=True)
SIMULATED_TIME = Bounded(0.0, 600.0, "s", low_open=True)
TIME_STEP = Bounded(1e-5, 1.0, "s")
LQR_WEIGHT = Bounded(1e-12, 1e12)
MODE_COUNT = Bounded(1, 1000, integer=True)
ASF_COUNT = Bounded(1, 1000, integer=True)  # and at most the model's elastic DOF (checked)
FIX_ANGLE_LIMIT = 90.0  # deg, a trim angle held by --fix
FIX_THROTTLE_LIMIT = 1.5  # the trim's own upper bound on the throttle (flexloads.dynamics.trim)


def held_value(text: str) -> tuple[str, float]:
    """An argparse ``type=`` for ``trim --fix NAME=VALUE``: a trim variable held at a value.

    Parameters
    ----------
    text : str
        ``NAME=VALUE``: an angle in deg within ±`FIX_ANGLE_LIMIT`, or the throttle as a
        fraction from 0 to `FIX_THROTTLE_LIMIT`. Whether NAME is a trim variable is the
        trim's to say (`flexloads.dynamics.trim.TrimCondition`).

    Returns
    -------
    tuple of (str, float)
        The name and the value.

    Raises
    ------
    argparse.ArgumentTypeError
        When it is not NAME=NUMBER or the number is out of range.
    """
    name, _, value = text.partition("=")
    name = name.strip()
    if name == "throttle":
        limits = Bounded(0.0, FIX_THROTTLE_LIMIT)
    else:
        limits = Bounded(-FIX_ANGLE_LIMIT, FIX_ANGLE_LIMIT, "deg")
    if not name or not value.strip():
        raise argparse.ArgumentTypeError(f"{text!r} is not NAME=NUMBER")
    try:
        return name, limits(value.strip())
    except argparse.ArgumentTypeError as exc:
        raise argparse.ArgumentTypeError(f"{name}: {exc}") from None


class CommandParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit status 2.

    A value that starts with ``-`` but is a number (``-3e-2``), a range (``-5:400:80``) or a
    list of numbers is taken as a value, not as an option.
    """

    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]
        self._negative_number_matcher = NEGATIVE_NUMBER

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
    names = ", ".join(bundled_models())
    if required:
        parser.add_argument("model", help=f"model file or bundled name: {names}")
    else:
        parser.add_argument("model", nargs="?", default=DEFAULT_MODEL,
                            help=f"model file or bundled name: {names} "
                            f"(default {DEFAULT_MODEL})")  # fmt: skip


def check_options(args: argparse.Namespace) -> None:
    """Check the options that depend on each other, and that ``--out`` can be written.

    Each number was already checked against its own range when parsed (`Bounded`); this
    is what one option alone cannot say, checked before any model is loaded: here what
    several sub-commands share, then the sub-command's own ``args.check`` (set by the
    module that registers it), which also checks its ``--out``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of any sub-command.

    Raises
    ------
    ModelError
        On the first bad option, naming it.
    """
    if getattr(args, "clamped", False) and not args.component:
        raise ModelError("command line", "--clamped", "needs --component NAME")
    if getattr(args, "component", None) and not getattr(args, "clamped", False):
        raise ModelError("command line", "--component", "is only used with --clamped")
    density = getattr(args, "density", None)
    if density is not None and not density > 0:  # NaN too; its range is its option's own
        raise ModelError("command line", "--density", f"must be positive, got {density:g}")
    weighted = (getattr(args, "lqr_q", None), getattr(args, "lqr_r", None)) != (None, None)
    if weighted and getattr(args, "open_loop", False):
        raise ModelError("command line", "--lqr-q/--lqr-r", "are not used with --open-loop")
    own_check = getattr(args, "check", None)
    if own_check is not None:
        own_check(args)
    elif getattr(args, "out", None) is not None:
        check_output_file(args.out)


def check_output_folder(out: str) -> Path:
    """Create the ``--out`` folder if missing and probe that a file can be made in it.

    Parameters
    ----------
    out : str
        The folder given.

    Returns
    -------
    Path
        The folder.

    Raises
    ------
    ModelError
        Naming ``--out`` and the folder, when it is empty, a file, or cannot be written.
    """
    if not out.strip():
        raise ModelError("command line", "--out", "is empty")
    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise ModelError("command line", "--out", f"{out} is a file: give a folder")
    _probe_folder(folder, out)
    return folder


def check_output_file(out: str, suffixes: Sequence[str] | None = None) -> Path:
    """Check an ``--out`` file before the run: its suffix, its folder, and that it is writable.

    Parameters
    ----------
    out : str
        The file given.
    suffixes : sequence of str, optional
        The suffixes accepted (``(".nc",)``); any when not given.

    Returns
    -------
    Path
        The file.

    Raises
    ------
    ModelError
        Naming ``--out`` and the file: empty, a folder, a device or other special file, a
        wrong suffix, or a folder where no file can be made.
    """
    if not out.strip():
        raise ModelError("command line", "--out", "is empty")
    path = Path(out)
    if path.is_dir():
        raise ModelError("command line", "--out", f"{out} is a folder: give a file name")
    if path.exists() and not path.is_file():
        # Renaming a result onto /dev/full or a pipe would replace the device, not write it.
        raise ModelError("command line", "--out", f"{out} is not a regular file")
    if suffixes and path.suffix not in suffixes:
        raise ModelError("command line", "--out", f"{path.name}: give a "
                         f"{' or '.join(suffixes)} file")  # fmt: skip
    _probe_folder(path.parent, out)
    return path


def _probe_folder(folder: Path, out: str) -> None:
    # Create the folder, then a file in it: permissions, a read-only file system or a path
    # through a regular file all show here, not after the run.
    existing = next(p for p in (folder.absolute(), *folder.absolute().parents) if p.exists())
    if not existing.is_dir():
        raise ModelError("command line", "--out", f"{out}: {existing} is a file, not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder, prefix=".flexloads-probe."):
            pass
    except OSError as exc:
        raise ModelError("command line", "--out", f"{out}: {exc.strerror or exc}") from None


def available_memory() -> int:
    """The memory the system reports available to a new allocation, bytes.

    Returns
    -------
    int
        ``MemAvailable`` of ``/proc/meminfo`` where there is one, else the free physical
        pages.
    """
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def check_memory(needed: float, options: str, what: str) -> None:
    """Refuse a run whose arrays would not fit in `MEMORY_FRACTION` of the available memory.

    Parameters
    ----------
    needed : float
        Estimated bytes the run's arrays take.
    options : str
        The options that set the size, to name in the error (``"--time/--dt"``).
    what : str
        What takes the memory, in words (``"160001 samples of 76 states"``).

    Raises
    ------
    ModelError
        When `needed` exceeds the limit.
    """
    limit = MEMORY_FRACTION * available_memory()
    if needed > limit:
        raise ModelError("command line", options, f"{what} need about {_bytes(needed)}, more "
                         f"than {MEMORY_FRACTION:.0%} of the {_bytes(limit / MEMORY_FRACTION)} "
                         "of memory available")  # fmt: skip


def _bytes(size: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if size < 1024:
            return f"{size:.3g} {unit}"
        size /= 1024
    return f"{size:.3g} TiB"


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
    """The flight model of ``args.model``, with ``--ea-offset`` and ``--aerodynamics``
    applied if given.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``model``, optionally ``ea_offset`` and ``aerodynamics``).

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
    if getattr(args, "aerodynamics", None) is not None:
        # The case's choice over the model file's: the model a command checks its memory
        # and stations on, and hands run_case, is the one the case runs.
        aircraft = aircraft.with_aerodynamics(args.aerodynamics)
    return build_flight_model(aircraft, structure)


def add_lqr_arguments(parser: argparse.ArgumentParser) -> None:
    """``--lqr-q`` and ``--lqr-r``: the weights of Eq. (18), the paper's by default.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A sub-command's parser.
    """
    parser.add_argument("--lqr-q", type=LQR_WEIGHT, metavar="Q",
                        help=f"LQR weight on the rigid-body displacements, in {LQR_WEIGHT.text} "
                        f"(default {PAPER_Q_RIGID:g}, the paper's)")  # fmt: skip
    parser.add_argument("--lqr-r", type=BoundedList(4, LQR_WEIGHT), metavar="R,R,R,R",
                        help="LQR weights on elevator,aileron,rudder,throttle, each in "
                        f"{LQR_WEIGHT.text} (default {','.join(f'{r:g}' for r in PAPER_R)}, "
                        "the paper's)")  # fmt: skip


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
        `flexloads.control.lqr.lqr_weights`.
    """
    rigid = PAPER_Q_RIGID if args.lqr_q is None else args.lqr_q
    controls = PAPER_R if args.lqr_r is None else args.lqr_r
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
    parser.add_argument("--airspeed", type=AIRSPEED, default=250.0,
                        help=f"true airspeed, in {AIRSPEED.text} and below Mach 1 "
                        "(default 250)")  # fmt: skip
    add_altitude_argument(parser)
    add_ea_offset_argument(parser)


AERODYNAMICS = ("quasi_steady", "unsteady")  # the model file's `aerodynamics` choices


def add_aerodynamics_argument(parser: argparse.ArgumentParser) -> None:
    """``--aerodynamics``: the case's strip aerodynamics (the study case key ``aerodynamics``).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A sub-command's parser (``gust``, ``turbulence``, ``loads``, ``trim``, ``flutter``).
    """
    parser.add_argument("--aerodynamics", choices=AERODYNAMICS, default=None,
                        help="strip aerodynamics of the case: quasi-steady, or unsteady "
                        "(Wagner and Küssner lags, apparent mass; docs/aerodynamics.md); "
                        "default the model file's")  # fmt: skip


def add_altitude_argument(parser: argparse.ArgumentParser) -> None:
    """``--altitude``: geopotential altitude of the ISA, 7620 m by default.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A sub-command's parser.
    """
    parser.add_argument("--altitude", type=ALTITUDE, default=7620.0,
                        help=f"ISA altitude, in {ALTITUDE.text} (default 7620)")  # fmt: skip


def add_ea_offset_argument(parser: argparse.ArgumentParser) -> None:
    """``--ea-offset``: the elastic axis of wings and tails moved to this offset.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A sub-command's parser.
    """
    parser.add_argument("--ea-offset", type=EA_OFFSET, metavar="M",
                        help="elastic axis of wings and tails, m aft of the r.a, in "
                        f"{EA_OFFSET.text} (default: the model's)")  # fmt: skip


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
    result = trim(model, condition)
    if result.freed:  # the user asked for level flight: say what else had to move
        print(
            f"flexloads: note: {', '.join(result.freed)} freed in the trim (the model is "
            "not mirror-symmetric)",
            file=sys.stderr,
        )
    return result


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


# Station loads cost the complex-step load rows, about 1.1 s per case on the twin-jet
# whatever the number of stations (benchmarks/bench_loads.py): gust and turbulence compute
# them only when asked (--loads or --station).
STATION_LOADS_COST = "about 1 s more per case on the twin-jet"


def add_station_argument(parser: argparse.ArgumentParser, default: str) -> None:
    """``--station NAME|COMPONENT:STATION`` (repeatable), checked by `check_station_specs`.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A sub-command's parser (``loads``, ``gust``, ``turbulence``).
    default : str
        What the sub-command does without ``--station``, for the help.
    """
    parser.add_argument(
        "--station",
        action="append",
        metavar="NAME|COMPONENT:STATION",
        help="a monitoring station: a name (the model file's, or a default one such as "
        "right_wing@root or right_wing@0.25) or COMPONENT:STATION_M, m along its r.a from "
        f"its root; repeat for more ({default})",
    )


def add_load_method_arguments(parser: argparse.ArgumentParser, option: str) -> None:
    """The load recovery method (``args.load_method``) and MAM's ``--retained``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A sub-command's parser.
    option : str
        The method's option: ``--method`` on ``loads``, ``--load-method`` on ``gust`` and
        ``turbulence`` (whose ``--method`` is the time integration's).
    """
    parser.add_argument(option, dest="load_method", choices=LOAD_METHODS, default=None,
                        help="how the station loads are recovered: summation of forces (sfm, "
                        "the default), mode displacement (mdm) or mode acceleration (mam); "
                        "docs/loads.md")  # fmt: skip
    parser.add_argument("--retained", type=ASF_COUNT, metavar="N",
                        help="with mam: the elastic aircraft shape functions whose dynamics "
                        f"are kept, at most the model's elastic coordinates (default "
                        f"{RETAINED_DEFAULT})")  # fmt: skip


def check_load_method(args: argparse.Namespace, option: str, used: bool = True) -> None:
    """What the load-method options alone cannot say, before any model is read.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``load_method``, ``retained``).
    option : str
        The method's option, to name (``--method`` or ``--load-method``).
    used : bool, optional
        Whether the command computes station loads at all (``gust`` without ``--loads``
        or ``--station`` does not).

    Raises
    ------
    ModelError
        ``option`` without station loads, or ``--retained`` without ``mam``.
    """
    if args.load_method is not None and not used:
        raise ModelError("command line", option, "is only used with --loads or --station")
    if args.retained is not None and args.load_method != "mam":
        raise ModelError("command line", "--retained", f"is only used with {option} mam")


def load_method_of(args: argparse.Namespace, model: FlightModel) -> dict[str, Any]:
    """Keyword arguments ``load_method`` and ``load_retained`` of a response function.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``load_method``, ``retained``).
    model : FlightModel
        The flight model (its elastic coordinates bound ``--retained``).

    Returns
    -------
    dict
        For `flexloads.response.fly_gust` and `turbulence_dataset`.

    Raises
    ------
    ModelError
        MAM retaining more shape functions than the model has elastic coordinates.
    """
    method = args.load_method or "sfm"
    retained = RETAINED_DEFAULT if args.retained is None else args.retained
    if method == "mam" and retained > model.n_elastic:
        given = "--retained" if args.retained is not None else "--retained (default)"
        raise ModelError("command line", given, f"{retained} is more than the model's "
                         f"{model.n_elastic} elastic coordinates")  # fmt: skip
    return {"load_method": method, "load_retained": retained}


def check_station_specs(specs: Sequence[str] | None) -> None:
    """The form of each ``--station``, before any model is read.

    A name can only be checked against the model (`resolve_stations`); here an empty spec
    or a ``COMPONENT:STATION_M`` whose station is not a number of 0 m or more.

    Parameters
    ----------
    specs : sequence of str or None
        The ``--station`` values.

    Raises
    ------
    ModelError
        ``command line: --station: ...``, naming the spec.
    """
    for spec in specs or ():
        if not spec.strip():
            raise ModelError("command line", "--station", "is empty")
        if ":" not in spec:
            continue  # a name: only the model can say whether it is one
        component, _, number = spec.rpartition(":")
        try:
            station = float(number)
        except ValueError:
            station = math.nan
        if not component or not math.isfinite(station) or station < 0.0:
            raise ModelError(
                "command line",
                "--station",
                f"{spec!r}: not COMPONENT:STATION_M with a station of 0 m or more",
            )


def stations_of(args: argparse.Namespace) -> tuple[MonitoringStation, ...] | None:
    """The monitoring stations a command asks for, checked against the model file alone.

    Reads the model file only (no structure is built), so that an unknown station or one
    outside its beam is refused before any work.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments: ``model``, ``station`` (list or None) and, where the command has
        it, ``loads`` (False: no station loads unless ``--station`` is given).

    Returns
    -------
    tuple of MonitoringStation or None
        The ``--station`` ones in order, or the defaults and the model file's; None where
        the command has ``--loads``, not given, and no ``--station``.
    """
    if not args.station and getattr(args, "loads", True) is False:
        return None
    return resolve_stations(load_model(args.model), args.station)


def peak_document(peaks: xr.Dataset) -> list[dict[str, Any]]:
    """The peaks of `flexloads.loads.peaks.peak_loads` as JSON-ready records.

    Parameters
    ----------
    peaks : xarray.Dataset
        Peak loads (station, load, extreme, correlated_load).

    Returns
    -------
    list of dict
        One record per station: ``name``, ``component``, ``station_m`` (m) and ``loads``,
        for each load the station has: ``units`` and, for ``max`` and ``min``, ``total``,
        ``one_g``, ``incremental`` (N or N m), ``time_s`` (s) and ``correlated`` (each
        load's total at that instant).
    """
    loads = [str(v) for v in peaks["load"].values]
    units = [str(v) for v in peaks["load_units"].values]
    records = []
    for i, name in enumerate(peaks["station"].values):
        entry: dict[str, Any] = {"name": str(name)}
        if "station_component" in peaks.coords:
            entry["component"] = str(peaks["station_component"].values[i])
            entry["station_m"] = float(peaks["station_m"].values[i])
        per_load: dict[str, Any] = {}
        for j, load in enumerate(loads):
            times = peaks["peak_time"].values[i, j]
            if not np.isfinite(times).all():
                continue  # a load this component does not have
            record: dict[str, Any] = {"units": units[j]}
            for e, extreme in enumerate(EXTREMES):
                correlated = peaks["correlated_load_at_peak"].values[i, j, e]
                record[extreme] = {
                    "total": float(peaks["peak_total"].values[i, j, e]),
                    "one_g": float(peaks["peak_1g"].values[i, j, e]),
                    "incremental": float(peaks["peak_incremental"].values[i, j, e]),
                    "time_s": float(times[e]),
                    "correlated": {
                        other: float(correlated[k])
                        for k, other in enumerate(loads)
                        if math.isfinite(correlated[k])
                    },
                }
            per_load[load] = record
        entry["loads"] = per_load
        records.append(entry)
    return records


def peak_table(peaks: xr.Dataset) -> str:
    """The peaks as a table, two lines (max, min) per station and load it has.

    Parameters
    ----------
    peaks : xarray.Dataset
        Peak loads (`flexloads.loads.peaks.peak_loads`).

    Returns
    -------
    str
        The table: station, load, extreme, 1-g, incremental and total (N or N m, the unit
        column), time (s).
    """
    lines = [
        f"{'station':<24} {'load':<16} {'':3} {'1-g':>12} {'incremental':>12} "
        f"{'total':>12} {'time (s)':>9}  unit"
    ]
    for record in peak_document(peaks):
        for load, entry in record["loads"].items():
            for extreme in EXTREMES:
                peak = entry[extreme]
                lines.append(
                    f"{record['name']:<24} {load:<16} {extreme:3} {peak['one_g']:>12.5g} "
                    f"{peak['incremental']:>12.5g} {peak['total']:>12.5g} "
                    f"{peak['time_s']:>9.4f}  {entry['units']}"
                )
    return "\n".join(lines)


def design_document(dataset: xr.Dataset) -> list[dict[str, Any]]:
    """The station loads of a turbulence Dataset as JSON-ready records (CS-25.341(b)).

    Parameters
    ----------
    dataset : xarray.Dataset
        `flexloads.response.turbulence_dataset` with stations: ``load_1g``,
        ``load_A_bar``, ``load_N0``, ``load_design_increment`` and ``load_design``.

    Returns
    -------
    list of dict
        One record per station: ``name``, ``component``, ``station_m`` (m) and ``loads``,
        for each load the station has: ``units``, ``one_g`` (N or N m), ``A_bar`` (per
        m/s), ``design_increment`` = U_σ·Ā, ``max`` and ``min`` = 1-g ± U_σ·Ā, ``N0_hz``
        (None where it is not finite).
    """
    loads = [str(v) for v in dataset["load"].values]
    units = [str(v) for v in dataset["load_units"].values]
    design = dataset["load_design"].transpose("bound", "station", "load").values
    records = []
    for i, name in enumerate(dataset["station"].values):
        per_load: dict[str, Any] = {}
        for j, load in enumerate(loads):
            one_g = float(dataset["load_1g"].values[i, j])
            if not math.isfinite(one_g):
                continue  # a load this component does not have
            per_load[load] = {
                "units": units[j],
                "one_g": one_g,
                "A_bar": float(dataset["load_A_bar"].values[i, j]),
                "design_increment": float(dataset["load_design_increment"].values[i, j]),
                "max": float(design[0, i, j]),
                "min": float(design[1, i, j]),
                "N0_hz": finite_or_none(float(dataset["load_N0"].values[i, j])),
            }
        records.append({"name": str(name),
                        "component": str(dataset["station_component"].values[i]),
                        "station_m": float(dataset["station_m"].values[i]),
                        "loads": per_load})  # fmt: skip
    return records


def design_table(dataset: xr.Dataset) -> str:
    """The turbulence design loads as a table, one line per station and load it has.

    Parameters
    ----------
    dataset : xarray.Dataset
        A turbulence Dataset with stations (`design_document`).

    Returns
    -------
    str
        The table: station, load, 1-g, U_sigma·A-bar, design max and min (N or N m, the
        unit column) and N0 (Hz).
    """
    lines = [
        f"{'station':<24} {'load':<16} {'1-g':>12} {'U_sigma*A-bar':>13} {'design max':>12} "
        f"{'design min':>12} {'N0 (Hz)':>8}  unit"
    ]
    for record in design_document(dataset):
        for load, entry in record["loads"].items():
            n0 = "-" if entry["N0_hz"] is None else f"{entry['N0_hz']:.3f}"
            lines.append(
                f"{record['name']:<24} {load:<16} {entry['one_g']:>12.5g} "
                f"{entry['design_increment']:>13.5g} {entry['max']:>12.5g} "
                f"{entry['min']:>12.5g} {n0:>8}  {entry['units']}"
            )
    return "\n".join(lines)


# A study key (the last of a one-case study's error field, or the "key: " its problem
# starts with) to the option that set it.
_OPTION_OF = {"airspeed": "--airspeed", "altitude": "--altitude", "ea_offset": "--ea-offset",
              "time": "--time", "dt": "--dt", "method": "--method", "amplitude": "--amplitude",
              "gradient": "--gradient", "duration": "--duration", "cs25": "--cs25",
              "fg": "--fg", "direction": "--lateral", "intensity": "--intensity",
              "q_rigid": "--lqr-q", "r": "--lqr-r", "stations": "--station",
              "loads": "--load-method", "retained": "--retained", "speed_min": "--speeds",
              "speed_max": "--speeds", "count": "--speeds", "component": "--component",
              "density": "--density", "free": "--free", "lqr": "--lqr", "fix": "--fix",
              "fixed": "--fix", "flight_path": "--flight-path",
              "load_factor": "--load-factor",
              "aerodynamics": "--aerodynamics", "admittance": "--gust-admittance"}  # fmt: skip


def one_case_study(args: argparse.Namespace, case: dict[str, Any]) -> StudyFile:
    """The one-case study a command's flags make: flags and study files cannot disagree.

    The same validation as a study file's (`flexloads.study.schema.study_from_document`),
    with the problem named by the option that set it.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``model``: a path, relative to the working folder, or a bundled
        model's name).
    case : dict
        The ``[[case]]`` table (``name``, ``kind`` and the settings the flags give).

    Returns
    -------
    StudyFile
        The study of that one case.

    Raises
    ------
    ModelError
        ``command line``, the option and the problem, as one line; or the model file's own.
    """
    document = {"name": case["name"], "model": str(args.model), "case": [case]}
    text = json.dumps(document)  # the study's provenance: the flags as a document
    try:
        return study_from_document(document, text, "command line", Path.cwd())
    except ModelError as exc:
        if exc.source != "command line":
            raise  # the model file's own error names the model file
        key = exc.field.rsplit(".", 1)[-1].split("[", 1)[0]
        problem = exc.problem
        head, sep, rest = problem.partition(": ")
        head = head.rsplit(".", 1)[-1]  # "case[gust].dt" of a check across the study
        if sep and head in _OPTION_OF:
            key, problem = head, rest
        option = _OPTION_OF.get(key, exc.field)
        if key == "method" and case.get("kind") == "flutter":
            option = "--flutter-method"  # flutter.method, not the gust's time integration
        raise ModelError("command line", option, problem) from None


def case_stages(args: argparse.Namespace, name: str) -> Callable[[str], None]:
    """The stage callback a command passes `flexloads.study.run.run_case` for its one case.

    Each stage goes to the command's display (``args.display``, set by `flexloads.cli.main`)
    as case 1 of 1 (`flexloads.cli.progress.Display.command_stage`): a live bar on a
    terminal, nothing off one, and with ``-v`` a plain line per stage. The command calls it
    with ``"done"`` once the case has run. Without a display (a command's run function
    called directly), nothing.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments, with ``display`` when run by `flexloads.cli.main`.
    name : str
        The case's name (``gust``, ``trim``, ...).

    Returns
    -------
    callable
        ``stage(stage_name)``.
    """
    display = getattr(args, "display", None)

    def stage(stage_name: str) -> None:
        if display is not None:
            display.command_stage(1, 1, name, stage_name)

    return stage
