"""The envelope study file: a CS-25 discrete-gust sweep over flight points and mass cases.

TOML, validated by pydantic like the study file (`flexloads.study.schema`, whose tables and
ranges it reuses): a model, its monitoring stations, the LQR, the gust gradients and
directions, the flight points (altitude with V_C and V_D) and the mass cases (fuel and
payload point masses scaled, an e.a offset). Errors are one line naming the file, the field
and the problem (`flexloads.model.ModelError`; exit status 2 on the command line).
`envelope_tasks` expands a study into the sweep's tasks (`flexloads.envelope.sweep`).
docs/envelope.md, "Envelope studies", lists every key.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, field_validator, model_validator

from flexloads.dynamics.eom import build_flight_model, gust_points
from flexloads.dynamics.trim import TrimCondition
from flexloads.envelope.sweep import FlightPoint, FlightPointTask, gust_name, sweep_tasks
from flexloads.envelope.timestep import StepRule, gust_span, gust_step
from flexloads.gust import (
    FRONT_CLEARANCE,
    GRADIENT_RANGE,
    continuous_turbulence_intensity,
    flight_profile_alleviation,
)
from flexloads.loads.stations import resolve_stations
from flexloads.model import ModelError, load_model
from flexloads.model.loading import parse_toml, read_toml, validate_document
from flexloads.model.mass_cases import LARGEST_FACTOR, with_point_masses_scaled
from flexloads.model.schema import Aircraft
from flexloads.model.variants import with_elastic_axis_offset
from flexloads.structure import StructureError, build_structure
from flexloads.study.schema import (
    AIRSPEED,
    EA_OFFSET,
    FLIGHT_PROFILE_FACTOR,
    INTENSITY,
    SIMULATED_TIME,
    TIME_STEP,
    Controller,
    Number,
    Table,
    bounded,
    model_file,
)

# CS-25.341(a)(1): "a sufficient number of gust gradient distances in the range 9 m to
# 107 m"; twelve, closer together at the short end where the elastic modes respond most.
CS25_GRADIENTS: tuple[float, ...] = (9.0, 15.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0,
                                     90.0, 100.0, 107.0)  # fmt: skip
U_REF_ALTITUDE = (0.0, 18288.0)  # m: CS-25.341(a)(5)'s table of U_ref
# A mass case's and a flight point's names are parts of every case name (NAME_PATTERN of
# the study file: at most 64 characters in all).
PART_PATTERN = r"^[A-Za-z][A-Za-z0-9]{0,15}$"
# Gradients closer than this are one gust typed twice (a typo), not two gusts (m): their
# responses differ by less than the engine's rounding, and their case names would be one.
SAME_GRADIENT = 1e-6


class Gusts(Table):
    """The discrete gusts of every flight point: gradients, directions, F_g, span, step."""

    gradients: tuple[Number, ...] = Field(CS25_GRADIENTS, min_length=1)
    directions: tuple[Literal["up", "down"], ...] = Field(("up", "down"), min_length=1)
    fg: float | None = bounded(FLIGHT_PROFILE_FACTOR, None, low_open=True)
    # None: each gust's own step and span (flexloads.envelope.timestep); a dt: one grid.
    time: float | None = bounded(SIMULATED_TIME, None, low_open=True)
    dt: float | None = bounded(TIME_STEP, None)

    @field_validator("gradients")
    @classmethod
    def _cs25_gradients(cls, value: tuple[float, ...]) -> tuple[float, ...]:
        low, high = GRADIENT_RANGE
        for i, h in enumerate(value):
            if not low <= h <= high:
                raise ValueError(f"entry {i} = {h:g} m lies outside CS-25's [{low:g}, {high:g}] m")
        for i, h in enumerate(value):
            for j in range(i):
                if abs(h - value[j]) <= SAME_GRADIENT:
                    # repr: every digit typed (":g" would print 50.0000001 as 50)
                    raise ValueError(f"entries {j} and {i} ({value[j]!r} and {h!r} m) are "
                                     f"within {SAME_GRADIENT:g} m of each other: the same "
                                     f"gust given twice; give it once")  # fmt: skip
        return value

    @model_validator(mode="after")
    def _time_with_dt(self) -> Gusts:
        if self.time is not None and self.dt is None:
            raise ValueError("time: only with dt (without, the step and span follow each gust)")
        return self

    @field_validator("directions")
    @classmethod
    def _distinct(cls, value: tuple[str, ...]) -> tuple[str, ...]:
        if len(set(value)) != len(value):
            raise ValueError("a direction is repeated")
        return value


class ContinuousTurbulence(Table):
    """Continuous turbulence at every flight point: its intensity, or CS-25's with F_g."""

    intensity: float | None = bounded(INTENSITY, None, low_open=True)
    fg: float | None = bounded(FLIGHT_PROFILE_FACTOR, None, low_open=True)

    @model_validator(mode="after")
    def _one_of(self) -> ContinuousTurbulence:
        if self.intensity is not None and self.fg is not None:
            raise ValueError("fg: is not used with intensity")
        return self


class Alleviation(Table):
    """CS-25.341(a)(6)'s F_g from the design masses and the maximum operating altitude."""

    max_operating_altitude: float = bounded((0.0, 20000.0), ..., low_open=True)
    mlw: float = bounded((0.0, 1e7), ..., low_open=True)
    mtow: float = bounded((0.0, 1e7), ..., low_open=True)
    mzfw: float = bounded((0.0, 1e7), ..., low_open=True)

    @model_validator(mode="after")
    def _ordered(self) -> Alleviation:
        if not self.mzfw <= self.mlw <= self.mtow:
            raise ValueError(f"masses: need mzfw ≤ mlw ≤ mtow, got {self.mzfw:g}, {self.mlw:g}, "
                             f"{self.mtow:g} kg")  # fmt: skip
        return self


class FlightPointEntry(Table):
    """An altitude with its design cruising speed V_C and, optionally, dive speed V_D."""

    name: str = Field(pattern=PART_PATTERN, strict=True)
    altitude: float = bounded(U_REF_ALTITUDE, ...)
    vc: float = bounded(AIRSPEED, ...)
    vd: float | None = bounded(AIRSPEED, None)

    @model_validator(mode="after")
    def _vd_above_vc(self) -> FlightPointEntry:
        if self.vd is not None and not self.vd > self.vc:
            raise ValueError(f"vd: {self.vd:g} m/s must be above vc {self.vc:g} m/s")
        return self


class MassCase(Table):
    """A mass case: point masses (fuel, payload) scaled, and optionally an e.a offset."""

    name: str = Field(pattern=PART_PATTERN, strict=True)
    point_masses: dict[str, Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0.0,
                                                   le=LARGEST_FACTOR)]] = Field(
        default_factory=dict)  # fmt: skip
    ea_offset: float | None = bounded(EA_OFFSET, None)


class EnvelopeStudy(Table):
    """An envelope study file."""

    name: str | None = Field(None, pattern=r"^[A-Za-z][A-Za-z0-9_]{0,63}$", strict=True)
    description: str = Field("", strict=True)
    model: str = Field(strict=True, min_length=1)
    stations: tuple[str, ...] | None = Field(None, min_length=1)
    histories: tuple[str, ...] = ()
    controller: Controller = Controller()
    gusts: Gusts = Gusts()
    alleviation: Alleviation | None = None
    turbulence: ContinuousTurbulence | None = None
    flight_point: tuple[FlightPointEntry, ...] = Field(min_length=1)
    mass_case: tuple[MassCase, ...] = ()

    @model_validator(mode="after")
    def _consistent(self) -> EnvelopeStudy:
        if self.alleviation is not None and self.gusts.fg is not None:
            raise ValueError("alleviation: give gusts.fg or an [alleviation] table, not both")
        return self


@dataclass(frozen=True)
class EnvelopeStudyFile:
    """A validated envelope study with its models (immutable).

    Attributes
    ----------
    study : EnvelopeStudy
        The validated document.
    name : str
        The study's name (its ``name`` key, else the file's stem): the envelope file's.
    source : str
        The study file as given (named in errors).
    text : str
        The study file's text.
    model_path : Path
        The model file.
    model_text : str
        The model file's text.
    mass_cases : tuple of (str, Aircraft)
        Each mass case's name and model (``model``: the model as it is, when none given).
    points : tuple of FlightPoint
        Every flight point at V_C, then at V_D where given, with its F_g.
    path_length : float or None
        With ``gusts.dt``: the longest over the mass cases of `gust_path_length` (m), the
        span of the one grid is made from it; None without ``dt``.
    """

    study: EnvelopeStudy
    name: str
    source: str
    text: str
    model_path: Path
    model_text: str
    mass_cases: tuple[tuple[str, Aircraft], ...]
    points: tuple[FlightPoint, ...]
    path_length: float | None = None

    @property
    def identity(self) -> str:
        """The texts a run is made from (study and model files), for resuming."""
        return self.text + "\n\0\n" + self.model_text


def load_envelope_study(path: str | Path) -> EnvelopeStudyFile:
    """Read and check an envelope study file.

    Parameters
    ----------
    path : str or Path
        The TOML file; its ``model`` is a path relative to its folder or a bundled model.

    Returns
    -------
    EnvelopeStudyFile
        The validated study, its mass cases' models and its flight points.

    Raises
    ------
    ModelError
        One line naming the file, the field and the problem.
    """
    source = str(path)
    data = read_toml(path, source)
    text = Path(path).read_text(encoding="utf-8")
    return envelope_study_from_document(data, text, source, Path(path).resolve().parent,
                                        Path(path).stem)  # fmt: skip


def parse_envelope_study(text: str, source: str, folder: Path,
                         default_name: str = "envelope") -> EnvelopeStudyFile:  # fmt: skip
    """Validate an envelope study given as TOML text.

    Parameters
    ----------
    text : str
        The file's text.
    source : str
        Name to report in errors.
    folder : Path
        Folder a relative model path is taken from.
    default_name : str, optional
        The study's name when it has no ``name`` key.

    Returns
    -------
    EnvelopeStudyFile
        The validated study.

    Raises
    ------
    ModelError
        For the first problem, as one line.
    """
    return envelope_study_from_document(parse_toml(text, source), text, source, folder,
                                        default_name)  # fmt: skip


def envelope_study_from_document(data: dict[str, Any], text: str, source: str, folder: Path,
                                 default_name: str = "envelope") -> EnvelopeStudyFile:  # fmt: skip
    """Validate an envelope study given as a parsed document.

    Parameters
    ----------
    data : dict
        The parsed TOML document.
    text : str
        The file's text (provenance).
    source : str
        Name to report in errors.
    folder : Path
        Folder a relative model path is taken from.
    default_name : str, optional
        The study's name when it has no ``name`` key.

    Returns
    -------
    EnvelopeStudyFile
        The validated study.

    Raises
    ------
    ModelError
        For the first problem, as one line: a schema error, a repeated name, a point mass
        that is not in the model, a flight point that cannot trim below Mach 1, a span
        shorter than a gust's passage, a ``gusts.dt`` coarser than the engine's own step
        for the shortest gust at the fastest flight point, a history that names no case.
    """
    study = validate_document(EnvelopeStudy, data, source)
    for table, entries in (("flight_point", study.flight_point), ("mass_case", study.mass_case)):
        names = [e.name for e in entries]
        for name in names:
            if names.count(name) > 1:
                raise ModelError(source, f"{table}[{name}].name", "two entries have this name")
    name = study.name or re.sub(r"\W", "_", default_name) or "envelope"
    if not re.match(r"^[A-Za-z]", name):
        name = f"envelope_{name}"
    model_path = model_file(study.model, folder, source)
    aircraft = load_model(model_path)
    mass_cases = _mass_cases(study, aircraft, source, model_path)
    for _, variant in mass_cases:
        try:
            resolve_stations(variant, study.stations)
        except ModelError as exc:
            raise ModelError(source, "stations", exc.problem) from None
    points = _points(study, source)
    length = None
    if study.gusts.dt is not None:  # only the one grid of a dt needs it before the tasks run
        length = max(gust_path_length(variant) for _, variant in mass_cases)
        _check_span(study, length, points, source)
        _check_step(study, points, source)
    _check_case_names(study, mass_cases, points, source)
    _check_histories(study, mass_cases, points, source)
    return EnvelopeStudyFile(study, name, source, text, model_path,
                             model_path.read_text(encoding="utf-8"), mass_cases,
                             points, length)  # fmt: skip


def _mass_cases(study: EnvelopeStudy, aircraft: Aircraft, source: str,
                model_path: Path) -> tuple[tuple[str, Aircraft], ...]:  # fmt: skip
    if not study.mass_case:
        return (("model", aircraft),)
    out = []
    for case in study.mass_case:
        where = f"mass_case[{case.name}]"
        try:
            variant = with_point_masses_scaled(aircraft, case.point_masses)
        except (ValueError, ModelError) as exc:
            problem = exc.problem if isinstance(exc, ModelError) else str(exc)
            raise ModelError(source, f"{where}.point_masses", problem) from None
        if case.ea_offset is not None:
            try:
                variant = with_elastic_axis_offset(variant, case.ea_offset)
            except ValueError as exc:
                raise ModelError(source, f"{where}.ea_offset", str(exc)) from None
        try:
            build_structure(variant)
        except StructureError as exc:
            raise ModelError(str(model_path), exc.field, exc.problem) from None
        out.append((case.name, variant))
    return tuple(out)


def _points(study: EnvelopeStudy, source: str) -> tuple[FlightPoint, ...]:
    points = []
    for entry in study.flight_point:
        fg = 1.0 if study.gusts.fg is None else study.gusts.fg
        if study.alleviation is not None:
            a = study.alleviation
            fg = flight_profile_alleviation(entry.altitude, a.max_operating_altitude, a.mlw,
                                            a.mtow, a.mzfw)  # fmt: skip
        for speed, airspeed in (("VC", entry.vc), ("VD", entry.vd)):
            if airspeed is None:
                continue
            try:
                TrimCondition(airspeed=airspeed, altitude=entry.altitude)
            except ValueError as exc:
                raise ModelError(source, f"flight_point[{entry.name}].{speed.lower()}",
                                 str(exc)) from None  # fmt: skip
            points.append(FlightPoint(entry.name, entry.altitude, airspeed, speed, fg))  # type: ignore[arg-type]
    return tuple(points)


def gust_path_length(aircraft: Aircraft) -> float:
    """How far apart along x the foremost and the last gust point of a model are (m).

    The gust points are where the strips sample the gust
    (`flexloads.dynamics.eom.gust_points`): the a.c. of quasi-steady strips, the leading
    edge of unsteady ones; undeformed, body axes (the trim moves them by centimetres, which
    the front's `flexloads.gust.FRONT_CLEARANCE` covers).

    Parameters
    ----------
    aircraft : Aircraft
        The model.

    Returns
    -------
    float
        max x − min x of the gust points (m).
    """
    points = gust_points(build_flight_model(aircraft, build_structure(aircraft)))
    return float(np.ptp(points[:, 0]))


def passage_span(gradient: float, airspeed: float, length: float) -> float:
    """Time from t = 0 until a gust placed just ahead of the aircraft has left it (s).

    `flexloads.envelope.timestep.gust_span` without its decay: the front's arrival over
    `flexloads.gust.FRONT_CLEARANCE` (where `flexloads.envelope.sweep.task_gusts` puts it),
    the passage over the gust points and the gust's length 2H.

    Parameters
    ----------
    gradient : float
        Gust gradient H (m).
    airspeed : float
        True airspeed (m/s).
    length : float
        `gust_path_length` of the model (m).

    Returns
    -------
    float
        (clearance + length + 2H) / V (s).
    """
    return gust_span(gradient, FRONT_CLEARANCE, airspeed, length, replace(StepRule(), decay=0.0))


def _check_span(study: EnvelopeStudy, length: float, points: tuple[FlightPoint, ...],
                source: str) -> None:  # fmt: skip
    # A span that ends while a gust is still on the aircraft misses its peaks: refused.
    if study.gusts.time is None or study.gusts.dt is None:
        return
    longest = max(study.gusts.gradients)
    slowest = min(p.airspeed for p in points)
    needed = passage_span(longest, slowest, length)
    if study.gusts.time < needed:
        raise ModelError(source, "gusts.time", f"{study.gusts.time:g} s ends before the "
                         f"{longest:g} m gust has passed the aircraft at {slowest:g} m/s "
                         f"({needed:.3f} s); give at least that, or leave it out")  # fmt: skip
    if not study.gusts.dt < study.gusts.time:
        raise ModelError(source, "gusts.dt", f"{study.gusts.dt:g} s must be below time")


def _check_step(study: EnvelopeStudy, points: tuple[FlightPoint, ...], source: str) -> None:
    # One grid for every gust runs without the engine's step check (run_gust_sweep's): a dt
    # coarser than the step the engine would start from for the shortest gust at the
    # fastest point (its steps across 2H/V) can step over that gust's peaks, or the whole
    # gust between two samples. Refused; the engine's ringing-mode criterion and its halving
    # check need the trimmed closed loop and are not applied (docs/envelope.md).
    dt = study.gusts.dt
    if dt is None:
        return
    shortest = min(study.gusts.gradients)
    fastest = max(p.airspeed for p in points)
    limit = gust_step(shortest, fastest)
    if dt > limit * (1.0 + 1e-12):
        raise ModelError(source, "gusts.dt", f"{dt:g} s is coarser than the engine's step for "
                         f"the {shortest:g} m gust at {fastest:g} m/s ({1e3 * limit:.4g} ms, "
                         f"at least {StepRule().steps_per_gust} steps across 2H/V): its peaks "
                         f"would be missed; give at most that, or leave dt out (each gust "
                         f"its own checked step)")  # fmt: skip


def _case_names(study: EnvelopeStudy, mass_cases: tuple[tuple[str, Aircraft], ...],
                points: tuple[FlightPoint, ...]) -> list[str]:  # fmt: skip
    signs = [1 if d == "up" else -1 for d in study.gusts.directions]
    return [gust_name(m, p, h, s) for m, _ in mass_cases for p in points
            for h in study.gusts.gradients for s in signs]  # fmt: skip


def _check_case_names(study: EnvelopeStudy, mass_cases: tuple[tuple[str, Aircraft], ...],
                      points: tuple[FlightPoint, ...], source: str) -> None:  # fmt: skip
    # The cases are asked for by name (histories) and reported by name (envelope_case,
    # hull_case): two cases of one name would make either ambiguous. Gradients further apart
    # than SAME_GRADIENT can still share their name's 6 significant digits (gust_name).
    signs = [1 if d == "up" else -1 for d in study.gusts.directions]
    seen: dict[str, float] = {}
    for m, _ in mass_cases:
        for p in points:
            for h in study.gusts.gradients:
                for s in signs:
                    name = gust_name(m, p, h, s)
                    if name in seen and seen[name] != h:
                        raise ModelError(source, "gusts.gradients", f"{seen[name]!r} and {h!r} "
                                         f"m give one case name, {name} (a name keeps 6 "
                                         f"significant digits of H): make them differ "
                                         f"within those")  # fmt: skip
                    if name in seen:  # the schema keeps every other part of a name unique
                        raise ModelError(source, "gusts", f"two cases are named {name}")
                    seen[name] = h
    # A continuous case's name ends in _turbulence, never _up or _down: no gust's.


def _check_histories(study: EnvelopeStudy, mass_cases: tuple[tuple[str, Aircraft], ...],
                     points: tuple[FlightPoint, ...], source: str) -> None:  # fmt: skip
    if not study.histories:
        return
    names = set(_case_names(study, mass_cases, points))
    for name in study.histories:
        if name not in names:
            example = next(iter(sorted(names)))
            raise ModelError(source, "histories", f"{name!r} is not a case of the sweep (names "
                             f"look like {example!r})")  # fmt: skip


def span_times(study: EnvelopeStudyFile, point: FlightPoint) -> NDArray[np.float64] | None:
    """The sample times of a flight point with a ``gusts.dt``; None without one.

    With ``dt``, one grid for every gust of the flight point: ``gusts.time`` long, else the
    longest gust's `flexloads.envelope.timestep.gust_span` (arrival, passage over the gust
    points, `StepRule.decay`), rounded up to a whole number of steps. Without, None: the
    engine gives each gust its own step and span (`flexloads.envelope.engine.run_gust_sweep`).

    Parameters
    ----------
    study : EnvelopeStudyFile
        The study (its ``gusts.time`` and ``gusts.dt``).
    point : FlightPoint
        The flight point (its airspeed sets the automatic span).

    Returns
    -------
    ndarray, shape (k,), or None
        0, dt, 2 dt, … to the first sample at or after the span (s); None without ``dt``.
    """
    gusts = study.study.gusts
    if gusts.dt is None:
        return None
    span = gusts.time
    if span is None:
        assert study.path_length is not None  # set with dt
        span = gust_span(max(gusts.gradients), FRONT_CLEARANCE, point.airspeed,
                         study.path_length)  # fmt: skip
    # Up, never down: a span cut short can end before a peak (the 1e-9 keeps a whole number).
    steps = math.ceil(span / gusts.dt - 1e-9)
    return np.asarray(gusts.dt * np.arange(steps + 1), dtype=np.float64)


def envelope_tasks(study: EnvelopeStudyFile) -> tuple[FlightPointTask, ...]:
    """The tasks of an envelope study: every mass case at every flight point.

    Parameters
    ----------
    study : EnvelopeStudyFile
        The validated study.

    Returns
    -------
    tuple of FlightPointTask
        In the order mass case, flight point (V_C before V_D); the cases of each in the
        order gradient, direction.
    """
    spec = study.study
    signs = [1 if d == "up" else -1 for d in spec.gusts.directions]
    turbulence = None if spec.turbulence is None else (
        lambda point: turbulence_intensity(spec.turbulence, point))  # fmt: skip
    return sweep_tasks(
        study.mass_cases, study.points, spec.gusts.gradients, signs,
        stations=lambda aircraft: resolve_stations(aircraft, spec.stations),
        times=lambda point: span_times(study, point),
        lqr=spec.controller.lqr, q_rigid=spec.controller.q_rigid, r=spec.controller.r,
        histories=spec.histories, turbulence=turbulence,
    )  # fmt: skip


def turbulence_intensity(settings: ContinuousTurbulence | None, point: FlightPoint) -> float:
    """U_σ of a flight point's continuous-turbulence case (m/s TAS).

    Parameters
    ----------
    settings : ContinuousTurbulence
        The study's ``[turbulence]`` table.
    point : FlightPoint
        The flight point (altitude, design speed, F_g).

    Returns
    -------
    float
        The table's ``intensity`` where given; else CS-25.341(b)(3)(i)'s U_σref F_g
        (27.43 m/s TAS at sea level to 24.08 m/s at 7315 m, constant above; F_g the table's
        ``fg``, else the flight point's), half of it at V_D (CS-25.341(b)(3)(ii)).
    """
    assert settings is not None
    if settings.intensity is not None:
        return settings.intensity
    fg = point.alleviation if settings.fg is None else settings.fg
    value = continuous_turbulence_intensity(point.altitude, fg)
    return value if point.speed == "VC" else 0.5 * value
