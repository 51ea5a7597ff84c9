"""The study file: a model, a flight condition and named cases, validated by pydantic.

A study is TOML (docs/studies.md lists every key). Its errors are the model file's: one
line naming the study file, the field and the problem (`flexloads.model.ModelError`, the
same formatting through `flexloads.model.loading.validate_document`), which the command
line turns into exit status 2. Beyond the schema, `load_study` checks what needs the model:
that it exists, that every station and e.a offset fits it, that the flight condition trims
below Mach 1.
"""

from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from flexloads.atmosphere import isa
from flexloads.control.lqr import PAPER_Q_RIGID, PAPER_R
from flexloads.dynamics.trim import DEFAULT_FREE, MACH_LIMIT, TrimCondition
from flexloads.envelope.timestep import gust_step
from flexloads.gust import DESIGN_SPEEDS, GRADIENT_RANGE, U_REF_ALTITUDE_RANGE
from flexloads.loads.linear import RETAINED_DEFAULT
from flexloads.loads.stations import MonitoringStation, resolve_stations
from flexloads.model import ModelError, bundled_models, load_model
from flexloads.model.loading import (
    parse_toml,
    read_toml,
    resolve_model_path,
    validate_document,
)
from flexloads.model.schema import Aircraft
from flexloads.model.variants import with_elastic_axis_offset
from flexloads.structure import StructureError, build_structure

# The command line's ranges (flexloads.cli.common: AIRSPEED, ALTITUDE, EA_OFFSET,
# GUST_AMPLITUDE, GUST_GRADIENT, GUST_DURATION, FLIGHT_PROFILE_FACTOR, INTENSITY,
# SIMULATED_TIME, TIME_STEP, LQR_WEIGHT), repeated here because the library cannot import
# the command line; tests/test_study.py checks that the two agree.
AIRSPEED = (1.0, 340.3)  # m/s TAS
ALTITUDE = (0.0, 20000.0)  # m, the ISA model's range
EA_OFFSET = (-5.0, 5.0)  # m
GUST_AMPLITUDE = (-50.0, 50.0)  # m/s TAS
GUST_GRADIENT = (5.0, 1000.0)  # m
# s; 0.03 s: about the shortest that gives a gradient in GUST_GRADIENT's range at Mach 1
# at sea level (2 · 5 m / 340.3 m/s = 0.0294 s); a duration whose V·T/2 leaves that range
# at the case's airspeed is refused too (Study._gust_inputs)
GUST_DURATION = (0.03, 60.0)
FLIGHT_PROFILE_FACTOR = (0.0, 1.0)  # (0, 1]
INTENSITY = (0.0, 50.0)  # (0, 50] m/s TAS
SIMULATED_TIME = (0.0, 600.0)  # (0, 600] s
TIME_STEP = (1e-5, 1.0)  # s
LQR_WEIGHT = (1e-12, 1e12)
FLIGHT_PATH = (-90.0, 90.0)  # deg
LOAD_FACTOR = (-4.0, 10.0)
FIX_ANGLE_LIMIT = 90.0  # deg, a trim angle held (flexloads.cli.common.FIX_ANGLE_LIMIT)
FIX_THROTTLE_LIMIT = 1.5  # the trim's own upper bound on the throttle
FLUTTER_COUNT = (2, 2000)  # airspeeds of a sweep (flexloads.cli.flight_commands.MAX_SWEEP_SPEEDS)
DENSITY = (0.0, 1.5)  # (0, 1.5] kg/m³ (flexloads.cli.flight_commands.MAX_DENSITY)
FLUTTER_DEFAULT = (5.0, 0.95, 80)  # the CLI's sweep: 5 m/s to 0.95 of Mach 1, 80 speeds
DEFAULT_DT = 0.005  # s, a gust case's step where its gust does not need a finer one
MIN_GUST_STEPS = 10  # steps across a gust's passage 2H/V below which a dt given is refused
DEFAULT_GUST_DURATION = 4.0  # s, a gust given neither gradient nor duration (the paper's)

CaseKind = Literal["trim", "gust", "turbulence", "flutter"]
LoadMethod = Literal["sfm", "mdm", "mam"]
KINDS: tuple[str, ...] = ("trim", "gust", "turbulence", "flutter")
# A case name becomes a netCDF name (a coordinate value, or a prefix of variable names).
NAME_PATTERN = r"^[A-Za-z][A-Za-z0-9_]{0,63}$"

# A TOML number, never a boolean (a lax float takes true as 1.0) nor a string.
Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]


def at_most(limit: float, digits: int = 4) -> float:
    """A limit rounded down to `digits` significant digits: a step a message may advise.

    Rounded to nearest, "give at most 0.0005256 s" of a 0.00052556 s limit would advise a
    step just over it (warned or refused again).

    Parameters
    ----------
    limit : float
        The limit, positive (s).
    digits : int, optional
        Significant digits kept.

    Returns
    -------
    float
        The largest number of `digits` significant digits not above `limit` (to 1e-12
        of it: a limit already of that many digits is kept).
    """
    exponent = math.floor(math.log10(limit)) - digits + 1
    mantissa = math.floor(limit / 10.0**exponent * (1.0 + 1e-12))
    return float(f"{mantissa}e{exponent}")  # the decimal's nearest float, not a product's


def at_least(limit: float, digits: int = 4) -> float:
    """A lower limit rounded up to `digits` significant digits (the mirror of `at_most`).

    Parameters
    ----------
    limit : float
        The limit, positive.
    digits : int, optional
        Significant digits kept.

    Returns
    -------
    float
        The smallest number of `digits` significant digits not below `limit` (to 1e-12
        of it: a limit already of that many digits is kept).
    """
    exponent = math.floor(math.log10(limit)) - digits + 1
    mantissa = math.ceil(limit / 10.0**exponent * (1.0 - 1e-12))
    return float(f"{mantissa}e{exponent}")


def duration_range(airspeed: float) -> tuple[float, float]:
    """The gust durations T that a gust's gradient allows at an airspeed.

    A gust lasting T at V has H = V·T/2 (`flexloads.gust.OneMinusCosineGust.lasting`),
    which must lie in `GUST_GRADIENT`; T itself lies in `GUST_DURATION`.

    Parameters
    ----------
    airspeed : float
        True airspeed V (m/s), positive.

    Returns
    -------
    shortest, longest : float
        max(2 H_min / V, T_min) and min(2 H_max / V, T_max) (s).
    """
    (h_low, h_high), (t_low, t_high) = GUST_GRADIENT, GUST_DURATION
    return max(2.0 * h_low / airspeed, t_low), min(2.0 * h_high / airspeed, t_high)


def bounded(bounds: tuple[float, float], default: Any, low_open: bool = False) -> Any:
    """A pydantic field for a TOML number within its range (never a boolean nor a string).

    Parameters
    ----------
    bounds : tuple of float
        (low, high), both in the key's units.
    default : object
        The key's default (None stays allowed where the default is None; ``...``: required).
    low_open : bool, optional
        Whether the range is (low, high] rather than [low, high].

    Returns
    -------
    pydantic.fields.FieldInfo
        The field.
    """
    low, high = bounds
    if low_open:
        return Field(default, strict=True, allow_inf_nan=False, gt=low, le=high)
    return Field(default, strict=True, allow_inf_nan=False, ge=low, le=high)


class Table(BaseModel):
    """A table of a study file: immutable, unknown keys refused."""

    model_config = ConfigDict(frozen=True, extra="forbid")


class Flight(Table):
    """The flight condition of steady level flight: airspeed and altitude."""

    airspeed: float = bounded(AIRSPEED, 250.0)
    altitude: float = bounded(ALTITUDE, 7620.0)


class Controller(Table):
    """The LQR of Eq. (18): on or off, and its weights (the paper's by default)."""

    lqr: bool = Field(True, strict=True, description="close the LQR loop (false: open loop)")
    q_rigid: float = bounded(LQR_WEIGHT, PAPER_Q_RIGID)
    r: tuple[Number, Number, Number, Number] = Field(
        PAPER_R, description="weights on elevator, aileron, rudder, throttle"
    )

    @field_validator("r")
    @classmethod
    def _r_in_range(cls, value: tuple[float, ...]) -> tuple[float, ...]:
        low, high = LQR_WEIGHT
        for i, v in enumerate(value):
            if not low <= v <= high:
                raise ValueError(f"entry {i} = {v:g} lies outside [{low:g}, {high:g}]")
        return value


class Gust(Table):
    """A 1-cosine gust: amplitude and gradient or duration, or CS-25.341(a)'s design gust."""

    amplitude: float = bounded(GUST_AMPLITUDE, 5.0)
    gradient: float | None = bounded(GUST_GRADIENT, None)
    duration: float | None = bounded(GUST_DURATION, None)
    # true or "VC": CS-25.341(a)'s U_ds with U_ref at V_C (V_B to V_C); "VD": at V_D, U_ref
    # halved (CS-25.341(a)(5)(ii)), as the envelope study's V_D cases (docs/envelope.md).
    cs25: bool | Literal["VC", "VD"] = False
    fg: float | None = bounded(FLIGHT_PROFILE_FACTOR, None, low_open=True)
    direction: Literal["vertical", "lateral"] = "vertical"

    @field_validator("cs25", mode="before")
    @classmethod
    def _cs25_kind(cls, value: object) -> object:
        # One message, not pydantic's one per member of the union.
        if isinstance(value, bool) or (isinstance(value, str) and value in DESIGN_SPEEDS):
            return value
        raise ValueError(f"{value!r}: give true, false or a design speed, "
                         f"{' or '.join(repr(v) for v in DESIGN_SPEEDS)}")  # fmt: skip

    @model_validator(mode="after")
    def _consistent(self) -> Gust:
        given = self.model_fields_set
        if self.gradient is not None and self.duration is not None:
            raise ValueError("gradient and duration: give one of them, not both")
        if self.cs25 is not False:
            low, high = GRADIENT_RANGE
            if self.gradient is None:
                raise ValueError(f"cs25: needs gradient H ({low:g} to {high:g} m)")
            if not low <= self.gradient <= high:
                raise ValueError(f"gradient: {self.gradient:g} m lies outside CS-25's "
                                 f"[{low:g}, {high:g}] m")  # fmt: skip
            if "amplitude" in given:
                raise ValueError("amplitude: is not used with cs25 = true (U_ds is CS-25's)")
        elif self.fg is not None:
            raise ValueError("fg: is only used with cs25 = true")
        return self


class Turbulence(Table):
    """Continuous von Kármán turbulence (CS-25.341(b))."""

    intensity: float | None = bounded(INTENSITY, None, low_open=True)
    fg: float | None = bounded(FLIGHT_PROFILE_FACTOR, None, low_open=True)
    direction: Literal["vertical", "lateral"] = "vertical"
    # The strips' lift per unit gust over frequency: 1 (quasi-steady) or Sears' S(k) at the
    # quarter chord (flexloads.spectral.gust_admittance_factors, docs/pk-flutter.md).
    admittance: Literal["quasi_steady", "sears"] = "quasi_steady"

    @model_validator(mode="after")
    def _consistent(self) -> Turbulence:
        if self.intensity is not None and self.fg is not None:
            raise ValueError("fg: is not used with intensity")
        return self


class Flutter(Table):
    """A V-g sweep: the restrained aircraft, one component clamped, or the free aircraft.

    The speeds are true airspeeds from ``speed_min`` to ``speed_max`` (default 5 m/s to
    0.95 of Mach 1 at the altitude), ``count`` of them (default 80); the air density is
    ISA's at the case's altitude unless ``density`` is given (not for the free aircraft,
    which trims in ISA at every speed).
    """

    component: str | None = Field(None, strict=True, min_length=1,
                                  description="clamp this component at its root")  # fmt: skip
    free: bool = Field(False, strict=True, description="the free aircraft, trimmed at every speed")
    lqr: bool = Field(False, strict=True, description="free aircraft: the LQR of Eq. (18) on")
    speed_min: float | None = Field(None, strict=True, allow_inf_nan=False, gt=0.0)
    speed_max: float | None = Field(None, strict=True, allow_inf_nan=False, gt=0.0)
    count: int = Field(FLUTTER_DEFAULT[2], strict=True, ge=FLUTTER_COUNT[0], le=FLUTTER_COUNT[1])
    density: float | None = bounded(DENSITY, None, low_open=True)
    # eigenvalues: of the state matrix (quasi-steady or lag-augmented strips); pk: p-k
    # with Theodorsen's strips (flexloads.stability.pk, docs/pk-flutter.md).
    method: Literal["eigenvalues", "pk"] = "eigenvalues"

    @model_validator(mode="after")
    def _consistent(self) -> Flutter:
        if self.free and self.component is not None:
            raise ValueError("component: the free aircraft is the whole aircraft (free = true)")
        if self.lqr and not self.free:
            raise ValueError("lqr: is for the free aircraft: add free = true")
        if self.free and self.density is not None:
            raise ValueError("density: the free aircraft trims in ISA: give the altitude")
        if self.free and self.method == "pk":
            raise ValueError('method: "pk" is for a clamped component or the restrained '
                             "aircraft (free = false)")  # fmt: skip
        low, high = self.speed_min, self.speed_max
        if low is not None and high is not None and not high > low:
            raise ValueError(f"speed_max: {high:g} m/s must exceed speed_min {low:g} m/s")
        return self

    def speeds(self, speed_of_sound: float) -> NDArray[np.float64]:
        """The sweep's true airspeeds.

        Parameters
        ----------
        speed_of_sound : float
            At the case's altitude (m/s): the default top is 0.95 of Mach 1.

        Returns
        -------
        ndarray, shape (count,)
            Equally spaced, increasing (m/s TAS).
        """
        low = FLUTTER_DEFAULT[0] if self.speed_min is None else self.speed_min
        high = FLUTTER_DEFAULT[1] * MACH_LIMIT * speed_of_sound
        high = high if self.speed_max is None else self.speed_max
        return np.linspace(low, high, self.count)


# Keys that only some kinds read; anything else in a case of another kind is refused.
_KIND_KEYS = {
    "gust": {"gust", "method", "time", "dt", "loads", "retained", "controller", "stations"},
    "turbulence": {"turbulence", "loads", "retained", "controller", "stations"},
    "trim": {"controller", "stations", "flight_path", "load_factor", "free", "fix"},
    "flutter": {"flutter", "controller"},
}


class Case(Table):
    """One case of a study: its name, kind and settings (defaults: the CLI's)."""

    name: str = Field(pattern=NAME_PATTERN, strict=True)
    kind: CaseKind
    airspeed: float | None = bounded(AIRSPEED, None)
    altitude: float | None = bounded(ALTITUDE, None)
    ea_offset: float | None = bounded(EA_OFFSET, None)
    # None: the model's own (Aircraft.aerodynamics); else Aircraft.with_aerodynamics(kind).
    aerodynamics: Literal["quasi_steady", "unsteady"] | None = None
    method: Literal["direct", "paper", "nonlinear"] = "direct"
    controller: Controller = Controller()
    gust: Gust = Gust()
    turbulence: Turbulence = Turbulence()
    time: float = bounded(SIMULATED_TIME, 8.0, low_open=True)
    # None: min(DEFAULT_DT, the engine's step for the gust, flexloads.envelope.timestep);
    # a dt given is refused below MIN_GUST_STEPS across the gust (Study._gust_steps), and
    # coarser than the engine's step it runs with a warning (Case.time_step_note).
    dt: float | None = bounded(TIME_STEP, None)
    # None: the default stations; an empty list would leave the loads nothing to carry.
    stations: tuple[str, ...] | None = Field(None, min_length=1)
    # The recovery methods of the station loads, all from one simulation (docs/loads.md).
    loads: tuple[LoadMethod, ...] = Field(("sfm",), min_length=1)
    # MAM: the elastic aircraft shape functions whose dynamics are kept (the paper's 18).
    retained: int = Field(RETAINED_DEFAULT, strict=True, ge=1)

    flutter: Flutter = Flutter()
    # Trim cases: climb, pull-up and the variables solved for or held (TrimCondition).
    flight_path: float = bounded(FLIGHT_PATH, 0.0)
    load_factor: float = bounded(LOAD_FACTOR, 1.0)
    free: tuple[str, ...] | None = Field(None, min_length=1)
    fix: dict[str, Number] = Field(default_factory=dict)

    @field_validator("fix")
    @classmethod
    def _fix_in_range(cls, value: dict[str, float]) -> dict[str, float]:
        for name, v in value.items():
            low, high = (
                (0.0, FIX_THROTTLE_LIMIT)
                if name == "throttle"
                else (-FIX_ANGLE_LIMIT, FIX_ANGLE_LIMIT)
            )
            if not low <= v <= high:
                raise ValueError(f"{name}: {v:g} lies outside [{low:g}, {high:g}]")
        return value

    def gust_gradient(self, airspeed: float) -> float:
        """The gust gradient H of a gust case: its own, else half the gust's length.

        Parameters
        ----------
        airspeed : float
            True airspeed (m/s): a gust given by its duration is V·duration long.

        Returns
        -------
        float
            H (m): ``gust.gradient``, else 0.5·V·(``gust.duration`` or 4 s).
        """
        if self.gust.gradient is not None:
            return self.gust.gradient
        return 0.5 * airspeed * (DEFAULT_GUST_DURATION if self.gust.duration is None
                                 else self.gust.duration)  # fmt: skip

    def gust_time_step(self, airspeed: float) -> float:
        """The time step of a gust case: its ``dt``, else the default for its gust.

        Parameters
        ----------
        airspeed : float
            True airspeed (m/s), at which the aircraft penetrates the gust.

        Returns
        -------
        float
            dt (s): ``dt`` where given, else min(`DEFAULT_DT`, the engine's step for the
            gust, `flexloads.envelope.timestep.gust_step` (at least its steps across 2H/V)).
        """
        if self.dt is not None:
            return self.dt
        return min(DEFAULT_DT, gust_step(self.gust_gradient(airspeed), airspeed))

    def time_step_note(self, airspeed: float) -> str | None:
        """Why a gust case's step may miss its peaks: a dt coarser than the engine's step.

        A dt given is run as given down to `MIN_GUST_STEPS` across the gust's passage 2H/V
        (`Study._gust_steps`); between that and the engine's step for the gust
        (`flexloads.envelope.timestep.gust_step`, at least 120 steps across 2H/V and at
        most 5 ms) the peaks can fall between samples and the held gust and modes are
        coarser: the peak loads may be off. `flexloads.study.run.run_case` measures by how
        much (`flexloads.envelope.engine.peak_step_error`) and warns where it exceeds the
        engine's tolerance. The default step never is coarser.

        Parameters
        ----------
        airspeed : float
            True airspeed V (m/s), at which the aircraft penetrates the gust.

        Returns
        -------
        str or None
            One line (ASCII: it is a netCDF attribute) naming the dt (s), its steps across
            2H/V, the engine's step (ms) and its steps; None for a case that is not a gust,
            or whose step is at or below the engine's.
        """
        if self.kind != "gust":
            return None
        dt = self.gust_time_step(airspeed)
        H = self.gust_gradient(airspeed)
        engine = gust_step(H, airspeed)
        # A relative 1e-9: a step copied from the engine's (a results file's dt) stays quiet.
        if not dt > engine * (1.0 + 1e-9):
            return None
        passage = 2.0 * H / airspeed  # T_g = 2H/V (s)
        return (
            f"dt = {dt:g} s puts {passage / dt:.3g} steps across the {H:g} m gust (2H/V = "
            f"{passage:.4g} s at {airspeed:g} m/s), coarser than the engine's step for it, "
            f"{1e3 * engine:.4g} ms ({passage / engine:.3g} steps)"
        )

    def trim_condition(self, airspeed: float, altitude: float) -> TrimCondition:
        """The trim this case is about: level 1-g flight, or its own climb, pull-up, free
        and held variables (trim cases).

        Parameters
        ----------
        airspeed : float
            True airspeed (m/s).
        altitude : float
            ISA altitude (m).

        Returns
        -------
        TrimCondition
            With ``free`` (default the trim's own, less the held ones) and ``fixed`` = `fix`.

        Raises
        ------
        ValueError
            A condition the trim cannot take (Mach 1, an unknown variable).
        """
        free = DEFAULT_FREE if self.free is None else self.free
        free = tuple(v for v in free if v not in self.fix)
        return TrimCondition(airspeed=airspeed, altitude=altitude,
                             flight_path_deg=self.flight_path, load_factor=self.load_factor,
                             free=free, fixed=dict(self.fix))  # fmt: skip

    @field_validator("kind", mode="before")
    @classmethod
    def _known_kind(cls, value: object) -> object:
        if isinstance(value, str) and value not in KINDS:
            raise ValueError(f"{value!r} is not a case kind (one of {', '.join(KINDS)})")
        return value

    @model_validator(mode="after")
    def _consistent(self) -> Case:
        common = {"name", "kind", "altitude", "ea_offset", "aerodynamics"}
        if self.kind != "flutter":
            common.add("airspeed")  # a flutter case sweeps the airspeed
        extra = self.model_fields_set - common - _KIND_KEYS.get(self.kind, set())
        if extra:
            raise ValueError(f"{sorted(extra)[0]}: is not used by a {self.kind} case")
        if self.kind == "flutter":
            if "controller" in self.model_fields_set and not self.flutter.lqr:
                raise ValueError("controller: its weights are used with flutter.lqr = true only")
            if "lqr" in self.controller.model_fields_set:
                raise ValueError("controller.lqr: a flutter case closes the loop by flutter.lqr")
            if self.flutter.method == "pk" and self.aerodynamics == "unsteady":
                raise ValueError(
                    'aerodynamics: "unsteady" adds lag states; p-k takes '
                    "Theodorsen's C(k) on the structure: leave it out"
                )
        if len(set(self.loads)) != len(self.loads):
            raise ValueError(f"loads: a method repeated in {list(self.loads)}")
        if "retained" in self.model_fields_set and "mam" not in self.loads:
            raise ValueError('retained: is only used with "mam" in loads')
        if self.kind == "gust":
            if self.dt is not None and not self.dt < self.time:
                raise ValueError(f"dt: {self.dt:g} s must be below time {self.time:g} s")
            if self.method == "paper" and self.gust.direction == "lateral":
                raise ValueError("method: the paper's procedure is for vertical gusts")
        return self


class Study(Table):
    """A study file: a model, a default flight condition and its cases."""

    name: str | None = Field(None, pattern=NAME_PATTERN, strict=True)
    description: str = Field("", strict=True)
    model: str = Field(strict=True, min_length=1)
    flight: Flight = Flight()
    case: tuple[Case, ...] = Field(min_length=1)

    @model_validator(mode="after")
    def _gust_inputs(self) -> Study:
        # What a gust table cannot check alone, as it needs the flight condition: a
        # duration's gradient V·T/2 within the gradient's own range (0.01 s at 250 m/s
        # would fly H = 1.25 m), and a CS-25 gust at an altitude of CS-25.341(a)(5)'s U_ref
        # table (flexloads.gust.reference_gust_velocity raises above it).
        for case in self.case:
            if case.kind != "gust":
                continue
            airspeed = self.flight.airspeed if case.airspeed is None else case.airspeed
            if case.gust.gradient is None:
                H = case.gust_gradient(airspeed)
                low, high = GUST_GRADIENT
                if not low <= H <= high:
                    T = case.gust.duration
                    given = "duration" if T is not None else (
                        f"duration (default {DEFAULT_GUST_DURATION:g} s)")  # fmt: skip
                    T = DEFAULT_GUST_DURATION if T is None else T
                    shortest, longest = duration_range(airspeed)
                    raise ValueError(
                        f"case[{case.name}].gust.{given}: {T:g} s at {airspeed:g} m/s is a "
                        f"gradient H = V·T/2 = {H:.4g} m, outside the gradient's range "
                        f"[{low:g}, {high:g}] m; give a duration in [{at_least(shortest):g}, "
                        f"{at_most(longest):g}] s at this airspeed, or the gradient"
                    )
            if case.gust.cs25 is not False:
                top = U_REF_ALTITUDE_RANGE[1]
                altitude = self.flight.altitude if case.altitude is None else case.altitude
                if altitude > top:
                    field = "flight.altitude" if case.altitude is None else (
                        f"case[{case.name}].altitude")  # fmt: skip
                    raise ValueError(
                        f"{field}: {altitude:g} m is above {top:g} m (60 000 ft), where "
                        f"CS-25.341(a)(5)'s U_ref ends: case {case.name}'s CS-25 gust "
                        f"needs an altitude in [0, {top:g}] m"
                    )
        return self

    @model_validator(mode="after")
    def _gust_steps(self) -> Study:
        # The default step must fit in the span. A dt given is the user's choice down to
        # MIN_GUST_STEPS across the gust's passage 2H/V; coarser, the gust falls between
        # samples and its peaks are missed wholesale (0.5 s on a 9 m gust at 180 m/s flies
        # the 1-g load), so it is refused. Between that and the engine's own step
        # (flexloads.envelope.timestep.gust_step, 120 steps across 2H/V) it is run as given,
        # its peaks checked against dt/2 and the estimate recorded (Case.time_step_note,
        # run_case), a warning where it exceeds the engine's tolerance.
        for case in self.case:
            if case.kind != "gust":
                continue
            airspeed = self.flight.airspeed if case.airspeed is None else case.airspeed
            H = case.gust_gradient(airspeed)
            where = f"case[{case.name}].dt"
            passage = 2.0 * H / airspeed
            if case.dt is not None:
                coarsest = passage / MIN_GUST_STEPS
                if case.dt > coarsest:
                    raise ValueError(
                        f"{where}: {case.dt:g} s puts {passage / case.dt:.3g} steps across the "
                        f"{H:g} m gust (2H/V = {passage:.4g} s at {airspeed:g} m/s), its peaks "
                        f"fall between samples; give at most {at_most(coarsest):g} s "
                        f"(the engine's step for it: {1e3 * gust_step(H, airspeed):.4g} ms), "
                        "or leave dt out"
                    )
                continue
            dt = case.gust_time_step(airspeed)
            if not dt < case.time:
                raise ValueError(f"{where}: {dt:g} s (the default for the {H:g} m gust) must "
                                 f"be below time {case.time:g} s")  # fmt: skip
        return self


@dataclass(frozen=True)
class StudyFile:
    """A validated study with what it was made from (immutable).

    Attributes
    ----------
    study : Study
        The validated document.
    name : str
        The study's name (its ``name`` key, else the file's stem): the results file's name.
    source : str
        The study file as given (named in errors).
    text : str
        The study file's text.
    model_path : Path
        The model file.
    model_text : str
        The model file's text.
    aircraft : Aircraft
        The validated model.
    stations : dict of str to tuple of MonitoringStation
        Each case's monitoring stations, resolved on the model.
    """

    study: Study
    name: str
    source: str
    text: str
    model_path: Path
    model_text: str
    aircraft: Aircraft
    stations: dict[str, tuple[MonitoringStation, ...]]

    @property
    def model_sha256(self) -> str:
        """The model file's SHA-256, hex digits (its text encoded as UTF-8)."""
        return hashlib.sha256(self.model_text.encode("utf-8")).hexdigest()

    @property
    def cases(self) -> tuple[Case, ...]:
        """The cases, in the file's order."""
        return self.study.case

    def condition(self, case: Case) -> tuple[float, float]:
        """A case's flight condition: its own, else the study's ``[flight]``.

        Parameters
        ----------
        case : Case
            One of the study's cases.

        Returns
        -------
        airspeed : float
            True airspeed (m/s).
        altitude : float
            ISA altitude (m).
        """
        flight = self.study.flight
        airspeed = flight.airspeed if case.airspeed is None else case.airspeed
        altitude = flight.altitude if case.altitude is None else case.altitude
        return airspeed, altitude


def load_study(path: str | Path) -> StudyFile:
    """Read and check a study file.

    Parameters
    ----------
    path : str or Path
        The TOML study file; its ``model`` is a bundled model's name or a path relative to
        the study file's folder.

    Returns
    -------
    StudyFile
        The validated study, its model and its stations.

    Raises
    ------
    ModelError
        One line naming the study file, the field and the problem (the model file's own
        errors name the model file).
    """
    source = str(path)
    read_toml(path, source)  # a missing file or bad TOML, as one line
    text = Path(path).read_text(encoding="utf-8")
    return parse_study(text, source, Path(path).resolve().parent, Path(path).stem)


def parse_study(text: str, source: str, folder: Path, default_name: str = "study") -> StudyFile:
    """Validate a study given as TOML text.

    Parameters
    ----------
    text : str
        The study file's text.
    source : str
        Name to report in errors.
    folder : Path
        Folder that a relative model path is taken from.
    default_name : str, optional
        The study's name when it has no ``name`` key.

    Returns
    -------
    StudyFile
        The validated study.

    Raises
    ------
    ModelError
        For the first problem, as one line.
    """
    data = parse_toml(text, source)
    return study_from_document(data, text, source, folder, default_name)


def study_from_document(
    data: dict[str, Any], text: str, source: str, folder: Path, default_name: str = "study"
) -> StudyFile:
    """Validate a study given as a parsed document (the TOML file's tables as a dict).

    Parameters
    ----------
    data : dict
        The document: ``name``, ``description``, ``model``, ``[flight]``, ``[[case]]``.
    text : str
        The study file's text, kept as its provenance.
    source : str
        Name to report in errors.
    folder : Path
        Folder that a relative model path is taken from.
    default_name : str, optional
        The study's name when it has no ``name`` key.

    Returns
    -------
    StudyFile
        The validated study.

    Raises
    ------
    ModelError
        For the first problem, as one line.
    """
    study = _with_gust_steps(validate_document(Study, data, source))
    seen: set[str] = set()
    for case in study.case:
        if case.name in seen:
            raise ModelError(source, f"case[{case.name}].name", "two cases have this name")
        seen.add(case.name)
    name = study.name or re.sub(r"\W", "_", default_name) or "study"
    model_path = model_file(study.model, folder, source)
    aircraft = load_model(model_path)
    stations: dict[str, tuple[MonitoringStation, ...]] = {}
    elastic = 0  # the model's elastic coordinates, counted when a case needs them
    for case in study.case:
        where = f"case[{case.name}]"
        if case.ea_offset is not None:
            try:
                with_elastic_axis_offset(aircraft, case.ea_offset)
            except ValueError as exc:
                raise ModelError(source, f"{where}.ea_offset", str(exc)) from None
        airspeed = study.flight.airspeed if case.airspeed is None else case.airspeed
        altitude = study.flight.altitude if case.altitude is None else case.altitude
        if case.kind == "flutter":
            _check_flutter(case, aircraft, altitude, source)
            stations[case.name] = ()
            continue
        try:
            TrimCondition(airspeed=airspeed, altitude=altitude)
        except ValueError as exc:
            field = "flight.airspeed" if case.airspeed is None else f"{where}.airspeed"
            raise ModelError(source, field, str(exc)) from None
        try:
            case.trim_condition(airspeed, altitude)
        except ValueError as exc:  # an unknown free or held variable
            raise ModelError(source, where, str(exc)) from None
        try:
            stations[case.name] = resolve_stations(aircraft, case.stations)
        except ModelError as exc:
            raise ModelError(source, f"{where}.stations", exc.problem) from None
        if "mam" in case.loads:
            elastic = elastic or _elastic_count(aircraft, model_path)
            if case.retained > elastic:
                given = "retained" if "retained" in case.model_fields_set else "retained (default)"
                raise ModelError(source, f"{where}.{given}", f"{case.retained} is more than the "
                                 f"model's {elastic} elastic coordinates")  # fmt: skip
    return StudyFile(study, name, source, text, model_path,
                     model_path.read_text(encoding="utf-8"), aircraft, stations)  # fmt: skip


def _with_gust_steps(study: Study) -> Study:
    # Every gust case's dt as it runs (Case.gust_time_step): a program reading case.dt
    # reads the step used; given or not, it is "dt" in the results file's settings.
    cases = []
    for case in study.case:
        if case.kind == "gust" and case.dt is None:
            airspeed = study.flight.airspeed if case.airspeed is None else case.airspeed
            case = case.model_copy(update={"dt": case.gust_time_step(airspeed)})
        cases.append(case)
    return study.model_copy(update={"case": tuple(cases)})


def model_file(model: str, folder: Path, source: str) -> Path:
    """The model file a study names: a path relative to the study first, then a bundled one.

    Parameters
    ----------
    model : str
        The study's ``model`` key.
    folder : Path
        The study file's folder.
    source : str
        The study file, named in errors.

    Returns
    -------
    Path
        The model file.

    Raises
    ------
    ModelError
        When it is neither a file nor a bundled model's name.
    """
    candidate = Path(model) if Path(model).is_absolute() else folder / model
    if candidate.is_file():
        return candidate
    if model in bundled_models():
        return resolve_model_path(model)
    known = ", ".join(bundled_models())
    raise ModelError(source, "model", f"{model!r}: no such file (relative to the study file) "
                     f"and not a bundled model ({known})")  # fmt: skip


def _elastic_count(aircraft: Aircraft, model_path: Path) -> int:
    # The elastic coordinates n (an e.a offset moves the axis, not the count), ~10 ms.
    try:
        return build_structure(aircraft).n_elastic
    except StructureError as exc:
        raise ModelError(str(model_path), exc.field, exc.problem) from None


def _check_flutter(case: Case, aircraft: Aircraft, altitude: float, source: str) -> None:
    # What needs the model and the air: the component exists, the speeds stay below Mach 1.
    where = f"case[{case.name}].flutter"
    settings = case.flutter
    names = [c.name for c in aircraft.components]
    if settings.component is not None and settings.component not in names:
        raise ModelError(source, f"{where}.component", f"no component {settings.component!r} "
                         f"(the model has {', '.join(names)})")  # fmt: skip
    sound = isa(altitude).speed_of_sound
    limit = MACH_LIMIT * sound
    speeds = settings.speeds(sound)
    if settings.speed_max is not None and settings.speed_max >= limit:
        raise ModelError(source, f"{where}.speed_max", f"{settings.speed_max:g} m/s is Mach "
                         f"{settings.speed_max / sound:.3g} at {altitude:g} m: strip theory here "
                         f"is for Mach < {MACH_LIMIT:g} ({limit:.1f} m/s)")  # fmt: skip
    if not speeds[-1] > speeds[0]:
        raise ModelError(source, f"{where}.speed_min", f"{speeds[0]:g} m/s must be below the "
                         f"top of the sweep, {speeds[-1]:g} m/s")  # fmt: skip
