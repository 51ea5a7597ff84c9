"""Envelope sweeps: flight points × mass cases × CS-25 gusts, run and merged into one envelope.

A sweep is a list of `FlightPointTask`: one flight point (altitude, airspeed, V_C or V_D)
of one mass case (a model variant), with all its discrete-gust cases — every gradient, up
and down — at CS-25.341(a)'s design gust velocity

    U_ds = U_ref · F_g · (H / 107)^(1/6)                       (CS-25.341(a)(4))

(EAS, flown as TAS at the altitude), U_ref halved at V_D (CS-25.341(a)(5)(iii)).
`run_flight_point` trims and linearizes the flight point once, runs every gust of it through
the batched engine (`flexloads.envelope.engine`) and returns a partial envelope Dataset:
per case, station, load and extreme ({max, min} of the total load, 1-g + increment) its
value, time and the correlated loads at that instant. `merge_envelopes` puts partial
envelopes together in the order of the cases, whatever order they were computed in, and
`envelope_dataset` reduces them over the cases: the envelope, the case of each extreme and
the correlated-loads hulls (docs/envelope.md, "The envelope file").
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field, fields
from typing import Literal

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from flexloads.atmosphere import isa
from flexloads.control.lqr import LQRError, lqr_gain, lqr_weights
from flexloads.dynamics.eom import FlightModel, build_flight_model, gust_points
from flexloads.dynamics.gust_inputs import strip_delays_along_path
from flexloads.dynamics.linearize import LinearModel, linearize
from flexloads.dynamics.trim import TrimCondition, TrimError, TrimResult, trim
from flexloads.envelope.engine import (
    BatchResult,
    StepNotConvergedError,
    SweepResult,
    one_g_offset,
    run_gust_batch,
    run_gust_sweep,
)
from flexloads.envelope.hull import ENVELOPE_NOISE, load_hull, without_noise_hulls
from flexloads.envelope.timestep import StepRule
from flexloads.gust import (
    VON_KARMAN_SCALE,
    OneMinusCosineGust,
    design_gust_velocity,
    front_ahead_of,
    reference_gust_velocity,
)
from flexloads.loads.stations import MonitoringStation
from flexloads.model import ModelError
from flexloads.model.schema import Aircraft
from flexloads.outputs import (
    STATION_LOADS,
    OutputMatrix,
    StationLoadOutputs,
    response_outputs,
    station_load_outputs,
)
from flexloads.response import UnstableCaseError, fly_gust, unbounded_gust_problem
from flexloads.spectral import frequency_grid, frequency_response, load_covariance
from flexloads.stability.roots import root_scale, undamped_roots, unstable_roots
from flexloads.structure import build_structure

Speed = Literal["VC", "VD"]
EXTREMES = ("max", "min")
# The two pairs of every hull: (x, y) loads at one station.
HULL_PAIRS: tuple[tuple[str, str], ...] = (("bending", "torsion"), ("shear", "bending"))
# Directions θ (deg) of the combined outputs cos θ x/s_x + sin θ y/s_y whose max and min
# add support points of each pair's hull between the loads' own extremes (0° and 90°).
SUPPORT_ANGLES: tuple[float, ...] = (22.5, 45.0, 67.5, 112.5, 135.0, 157.5)
SUPPORTS: tuple[str, ...] = tuple(f"{e} {a:g}deg" for a in SUPPORT_ANGLES for e in EXTREMES)
# Largest correlated-load result of one engine call (bytes): the cases of a flight point go
# to the engine in calls of at most this much.
RESULT_BYTES = 64_000_000
LOAD_UNITS = {"shear": "N", "bending": "N m", "torsion": "N m", "lateral_shear": "N",
              "lateral_bending": "N m"}  # fmt: skip


@dataclass(frozen=True)
class GustCase:
    """One discrete-gust case of a flight point: CS-25's design gust at one gradient.

    Attributes
    ----------
    name : str
        Its name in the envelope (``<mass>_<point>_<VC|VD>_H<gradient>_<up|down>``).
    index : int
        Its place among all the sweep's cases (0 …): the order of the merged envelope.
    gradient : float
        Gust gradient H (m), 9 to 107.
    sign : int
        +1 up, −1 down.
    reference : float
        U_ref (m/s EAS) at the altitude and speed (halved at V_D).
    alleviation : float
        F_g (-).
    design_eas : float
        U_ds = U_ref F_g (H/107)^(1/6) (m/s EAS), positive.
    amplitude : float
        The gust flown: ± U_ds turned to TAS at the altitude (m/s), signed.
    """

    name: str
    index: int
    gradient: float
    sign: int
    reference: float
    alleviation: float
    design_eas: float
    amplitude: float

    @property
    def direction(self) -> str:
        """``"up"`` or ``"down"``."""
        return "up" if self.sign > 0 else "down"


@dataclass(frozen=True)
class TurbulenceCase:
    """The continuous-turbulence case of a flight point: the design loads P₁g ± U_σ Ā.

    Attributes
    ----------
    name : str
        Its name in the envelope (``<mass>_<point>_<VC|VD>_turbulence``).
    index : int
        Its place among all the sweep's cases.
    intensity : float
        U_σ (m/s TAS): CS-25.341(b)(3)'s U_σref F_g, half of it at V_D, or the study's.
    """

    name: str
    index: int
    intensity: float


@dataclass(frozen=True)
class FlightPointTask:
    """One flight point of one mass case with all its gust cases: a unit of work.

    Picklable (a `dask.distributed` worker runs it) and self-contained: `run_flight_point`
    needs nothing else.

    Attributes
    ----------
    key : str
        Stable name of the task (the mass case, the point and a hash of everything it
        computes from): a resumed sweep recognizes its finished chunks by it.
    mass_case : str
        The mass case's name.
    point : str
        The flight point's name.
    aircraft : Aircraft
        The mass case's model.
    airspeed : float
        True airspeed (m/s).
    altitude : float
        ISA altitude (m).
    speed : {"VC", "VD"}
        Which design speed the airspeed is (U_ref is halved at V_D).
    cases : tuple of GustCase
        The gust cases, in the sweep's order.
    stations : tuple of MonitoringStation
        Where the loads are kept.
    times : ndarray, shape (k,), or None
        Sample times from 0 (s), equally spaced, shared by every case; None: each gust's
        own step and span (`flexloads.envelope.engine.run_gust_sweep`).
    lqr : bool
        Close the LQR loop of Eq. (18).
    q_rigid : float
        LQR weight on the rigid-body displacements.
    r : tuple of 4 float
        LQR weights on elevator, aileron, rudder, throttle.
    histories : tuple of str
        Names of the cases whose time histories are kept (through `fly_gust`).
    turbulence : TurbulenceCase or None
        The flight point's continuous-turbulence case, after its discrete ones.
    """

    key: str
    mass_case: str
    point: str
    aircraft: Aircraft
    airspeed: float
    altitude: float
    speed: Speed
    cases: tuple[GustCase, ...]
    stations: tuple[MonitoringStation, ...]
    times: NDArray[np.float64] | None = field(repr=False)
    lqr: bool = True
    q_rigid: float = 250.0
    r: tuple[float, float, float, float] = (1e5, 1e5, 1e5, 1e6)
    histories: tuple[str, ...] = ()
    turbulence: TurbulenceCase | None = None

    @property
    def n_cases(self) -> int:
        """Number of cases of the task: its discrete gusts and its turbulence case."""
        return len(self.cases) + (self.turbulence is not None)


@dataclass(frozen=True)
class FlightPoint:
    """A flight point of a sweep: where and how fast, and which design speed that is.

    Attributes
    ----------
    name : str
        Its name, part of every case name.
    altitude : float
        ISA altitude (m), 0 to 18 288 (CS-25's U_ref).
    airspeed : float
        True airspeed (m/s).
    speed : {"VC", "VD"}
        The design speed the airspeed is.
    alleviation : float
        F_g at this altitude (-).
    """

    name: str
    altitude: float
    airspeed: float
    speed: Speed
    alleviation: float = 1.0


def gust_name(mass_case: str, point: FlightPoint, gradient: float, sign: int) -> str:
    """The name of a sweep's gust case.

    Parameters
    ----------
    mass_case : str
        The mass case's name.
    point : FlightPoint
        The flight point.
    gradient : float
        Gust gradient H (m); a fraction's point is written ``p`` (H12p5).
    sign : int
        +1 up, −1 down.

    Returns
    -------
    str
        ``<mass>_<point>_<VC|VD>_H<gradient>_<up|down>``.
    """
    h = f"{gradient:g}".replace(".", "p")
    return f"{mass_case}_{point.name}_{point.speed}_H{h}_{'up' if sign > 0 else 'down'}"


def cs25_gust_cases(
    mass_case: str, point: FlightPoint, gradients: Sequence[float], signs: Sequence[int], start: int
) -> tuple[GustCase, ...]:
    """The CS-25.341(a) discrete gusts of one flight point.

    Parameters
    ----------
    mass_case : str
        The mass case's name (for the case names).
    point : FlightPoint
        The flight point: its altitude and design speed give U_ref, its F_g the alleviation.
    gradients : sequence of float
        Gust gradients H (m), each in [9, 107].
    signs : sequence of int
        +1 (up) and/or −1 (down).
    start : int
        Index of the first case in the whole sweep.

    Returns
    -------
    tuple of GustCase
        Gradient by gradient, each sign in the order given: U_ds (EAS) and its TAS.
    """
    reference = reference_gust_velocity(point.altitude, point.speed)
    to_tas = isa(point.altitude).true_airspeed(1.0)
    cases: list[GustCase] = []
    for gradient in gradients:
        u_ds = design_gust_velocity(reference, point.alleviation, float(gradient))
        for sign in signs:
            cases.append(GustCase(gust_name(mass_case, point, float(gradient), sign),
                                  start + len(cases), float(gradient), int(sign), reference,
                                  point.alleviation, u_ds, sign * u_ds * to_tas))  # fmt: skip
    return tuple(cases)


def sweep_tasks(
    mass_cases: Sequence[tuple[str, Aircraft]],
    points: Sequence[FlightPoint],
    gradients: Sequence[float],
    signs: Sequence[int],
    stations: Callable[[Aircraft], tuple[MonitoringStation, ...]],
    times: Callable[[FlightPoint], NDArray[np.float64] | None],
    lqr: bool = True,
    q_rigid: float = 250.0,
    r: tuple[float, float, float, float] = (1e5, 1e5, 1e5, 1e6),
    histories: Sequence[str] = (),
    turbulence: Callable[[FlightPoint], float] | None = None,
) -> tuple[FlightPointTask, ...]:
    """Expand a sweep into its tasks: every mass case at every flight point.

    Parameters
    ----------
    mass_cases : sequence of (str, Aircraft)
        Name and model of each mass case.
    points : sequence of FlightPoint
        The flight points.
    gradients : sequence of float
        Gust gradients H (m), in [9, 107].
    signs : sequence of int
        +1 (up) and/or −1 (down).
    stations : callable
        The monitoring stations of a mass case's model.
    times : callable
        The sample times (s) of a flight point, or None for each gust's own step and span.
    lqr : bool, optional
        Close the LQR loop.
    q_rigid : float, optional
        LQR rigid-body weight.
    r : tuple of 4 float, optional
        LQR control weights.
    histories : sequence of str, optional
        Case names whose time histories are kept.
    turbulence : callable, optional
        U_σ (m/s TAS) of a flight point: each gets a continuous-turbulence case; default
        none.

    Returns
    -------
    tuple of FlightPointTask
        Mass case by mass case, point by point; case indices run on across the tasks.
    """
    tasks: list[FlightPointTask] = []
    start = 0
    wanted = set(histories)
    for mass_name, aircraft in mass_cases:
        # The model's repr: every value, floats exactly (its JSON dump warns on the tuples
        # a validated model holds as lists).
        model_hash = hashlib.sha256(repr(aircraft).encode()).hexdigest()
        where = stations(aircraft)
        for point in points:
            cases = cs25_gust_cases(mass_name, point, gradients, signs, start)
            start += len(cases)
            continuous = None
            if turbulence is not None:
                continuous = TurbulenceCase(f"{mass_name}_{point.name}_{point.speed}_turbulence",
                                            start, float(turbulence(point)))  # fmt: skip
                start += 1
            grid = times(point)
            sample = None if grid is None else np.asarray(grid, dtype=float)
            # Each gust's own grid: the rule that chooses it is part of what the task computes.
            chosen = repr(StepRule()) if sample is None else sample.tolist()
            settings = {"model": model_hash, "point": asdict(point),
                        "cases": [asdict(c) for c in cases],
                        "stations": [asdict(s) for s in where], "times": chosen,
                        "lqr": lqr, "q_rigid": q_rigid, "r": list(r),
                        "turbulence": continuous and asdict(continuous)}  # fmt: skip
            digest = hashlib.sha256(json.dumps(settings, sort_keys=True).encode()).hexdigest()
            kept = tuple(c.name for c in cases if c.name in wanted)
            tasks.append(FlightPointTask(
                key=f"{mass_name}__{point.name}_{point.speed}__{digest[:12]}",
                mass_case=mass_name, point=point.name, aircraft=aircraft,
                airspeed=point.airspeed, altitude=point.altitude, speed=point.speed,
                cases=cases, stations=where, times=sample, lqr=lqr, q_rigid=q_rigid, r=r,
                histories=kept, turbulence=continuous))  # fmt: skip
    return tuple(tasks)


@dataclass(frozen=True)
class PreparedPoint:
    """What every gust case of a flight point shares: computed once per flight point.

    Attributes
    ----------
    model : FlightModel
        The mass case's flight model.
    trim : TrimResult
        The trimmed state.
    linear : LinearModel
        Its linearization.
    loads : StationLoadOutputs
        The stations' load rows and 1-g loads about the trim.
    gain : ndarray or None
        The LQR gain G (4 × states), None for open loop.
    """

    model: FlightModel
    trim: TrimResult
    linear: LinearModel
    loads: StationLoadOutputs
    gain: NDArray[np.float64] | None


def prepare_flight_point(task: FlightPointTask) -> PreparedPoint:
    """Build, trim and linearize a task's flight point, with its load rows and LQR gain.

    Parameters
    ----------
    task : FlightPointTask
        The flight point.

    Returns
    -------
    PreparedPoint
        Everything its gust cases share.

    Raises
    ------
    flexloads.dynamics.trim.TrimError
        When the flight point does not trim.
    """
    model = build_flight_model(task.aircraft, build_structure(task.aircraft))
    trimmed = trim(model, TrimCondition(airspeed=task.airspeed, altitude=task.altitude))
    linear = linearize(model, trimmed)
    loads = station_load_outputs(model, trimmed, linear, task.stations)
    gain = None
    if task.lqr:
        Q, R = lqr_weights(linear.state_size, task.q_rigid, task.r)
        gain = lqr_gain(linear.A, linear.B, Q, R)
    return PreparedPoint(model, trimmed, linear, loads, gain)


def task_gusts(task: FlightPointTask, model: FlightModel) -> list[OneMinusCosineGust]:
    """The gust fields of a task's cases, their fronts just ahead of the aircraft.

    Parameters
    ----------
    task : FlightPointTask
        The flight point.
    model : FlightModel
        Its flight model: the front is placed `flexloads.gust.front_ahead_of` the points
        where the strips sample the gust (`flexloads.dynamics.eom.gust_points`: the a.c.,
        the leading edge of unsteady strips), so that every strip starts in still air.

    Returns
    -------
    list of OneMinusCosineGust
        Vertical 1-cosine gusts of the cases' amplitudes (m/s TAS) and gradients.
    """
    front = front_ahead_of(gust_points(model))
    return [OneMinusCosineGust(c.amplitude, c.gradient, front=front) for c in task.cases]


def flight_point_name(task: FlightPointTask) -> str:
    """The words that name a task's flight point and mass case in its errors.

    Parameters
    ----------
    task : FlightPointTask
        The flight point.

    Returns
    -------
    str
        E.g. ``flight point high (7620 m, 250 m/s TAS, VC), mass case full``.
    """
    return (f"flight point {task.point} ({task.altitude:g} m, {task.airspeed:g} m/s TAS, "
            f"{task.speed}), mass case {task.mass_case}")  # fmt: skip


def closed_loop(point: PreparedPoint) -> NDArray[np.float64]:
    """The state matrix the gusts of a flight point are flown with: A, or A − B G.

    Parameters
    ----------
    point : PreparedPoint
        The flight point.

    Returns
    -------
    ndarray, shape (n, n)
        1/s.
    """
    return point.linear.A if point.gain is None else point.linear.A - point.linear.B @ point.gain


def run_flight_point(task: FlightPointTask) -> xr.Dataset:
    """One flight point's partial envelope: every gust case in one batch.

    Parameters
    ----------
    task : FlightPointTask
        The flight point and its cases.

    Returns
    -------
    xarray.Dataset
        `partial_envelope` of the batch, with the named cases' histories.

    Raises
    ------
    flexloads.dynamics.trim.TrimError
        When the flight point does not trim.
    flexloads.response.UnstableCaseError
        When its loop has a growing root (discrete gusts) or a growing or undamped one
        (continuous turbulence); `StepNotConvergedError` when the engine's step does not
        converge. Each one line naming the flight point and mass case first
        (`flight_point_name`), picklable with its type (a dask worker's error comes back
        as it was raised).
    flexloads.model.ModelError
        When the study's LQR weights give no gain there (bad input: exit status 2 at the
        command line), named by the flight point and ``controller``.
    """
    try:
        return partial_envelope(task, prepare_flight_point(task))
    except (TrimError, UnstableCaseError, StepNotConvergedError) as exc:
        # The same type, the flight point's words first: one line whatever the cause said.
        raise type(exc)(" ".join(f"{flight_point_name(task)}: {exc}".splitlines())) from None
    except LQRError as exc:  # the study's weights, as a study case's (flexloads.study.run)
        raise ModelError(flight_point_name(task), "controller", str(exc)) from None


def partial_envelope(task: FlightPointTask, point: PreparedPoint) -> xr.Dataset:
    """The per-case extremes of the total loads of a flight point (a partial envelope).

    Parameters
    ----------
    task : FlightPointTask
        The flight point and its cases.
    point : PreparedPoint
        Its model, trim, linearization, load rows and gain (`prepare_flight_point`).

    Returns
    -------
    xarray.Dataset
        On (case, station, load, extreme, correlated): ``case_load`` (total load at each
        case's extreme, N or N m), ``case_time`` (s), ``case_correlated`` (the station's
        total loads at that instant), ``case_load_1g``; the cases' settings along ``case``;
        ``history_load_total`` of the named cases (docs/envelope.md, "The envelope file").

    Raises
    ------
    flexloads.response.UnstableCaseError
        Before any gust is flown, when the loop has a growing root
        (`unbounded_gust_problem`): every extreme would be at the last sample.
    """
    loads = point.loads
    problem = unbounded_gust_problem(closed_loop(point), point.gain is None)
    if problem is not None:  # before any gust is flown: the extremes would be at the end
        raise UnstableCaseError(problem)
    gusts = task_gusts(task, point.model)
    batch = _extremes(point, gusts, task.times)
    step, span = batch.step, batch.span
    one_g = loads.one_g  # (s, 5)
    total, correlated = batch.value, batch.correlated
    cases = task.cases
    coords = _station_coords(loads.stations)
    data = {
        "case_load": (("case", "station", "load", "extreme"), total,
                      {"long_name": "total load (1-g + increment) at each case's extreme",
                       "units": "N or N m, by load (load_units)"}),
        "case_time": (("case", "station", "load", "extreme"), batch.time,
                      {"long_name": "time of each case's extreme", "units": "s"}),
        "case_correlated": (("case", "station", "load", "extreme", "correlated"), correlated,
                            {"long_name": "total loads at the station at the instant of the "
                             "extreme (correlated loads)",
                             "units": "N or N m, by correlated load (load_units)"}),
        "case_load_1g": (("case", "station", "load"),
                         np.broadcast_to(one_g, (len(cases), *one_g.shape)).copy(),
                         {"long_name": "1-g load of the case's trim", "units": "N or N m"}),
    }  # fmt: skip
    data.update(_support_variables(batch.support, batch.scale))
    data.update(_case_variables(task, step, span))
    data["case_shared"] = (("case",), batch.shared.astype(np.int8), SHARED_ATTRS)
    dataset = xr.Dataset(data, coords=coords)
    if task.turbulence is not None:
        dataset = xr.concat([dataset, _turbulence_case(task, point, coords)], dim="case",
                            data_vars="all", coords="minimal", compat="override",
                            join="exact")  # fmt: skip
    if task.histories:
        dataset = dataset.merge(_histories(task, point, gusts, step, span))
    return dataset


SHARED_ATTRS = {"long_name": "1 where the case's extremes are another case's solution scaled "
                "by its amplitude and sign (linearity), 0 where it was solved",
                "units": "1"}  # fmt: skip


@dataclass(frozen=True)
class _Extremes:
    value: NDArray[np.float64]  # (case, station, load, extreme): total loads, NaN: none
    time: NDArray[np.float64]  # the same, s
    correlated: NDArray[np.float64]  # (case, station, load, extreme, correlated): totals
    step: NDArray[np.float64]  # (case,): the time step of each case, s
    span: NDArray[np.float64]  # (case,): its last sample time, s
    support: NDArray[np.float64]  # (case, station, pair, support, 2): (x, y) at each
    shared: NDArray[np.bool_]  # (case,): scaled from another case's solution (linearity)
    scale: NDArray[np.float64]  # (station, pair, 2): s_x, s_y of the combined outputs


def _extremes(point: PreparedPoint, gusts: list[OneMinusCosineGust],
              times: NDArray[np.float64] | None) -> _Extremes:  # fmt: skip
    # The station loads' total extremes (1-g + increment) and the station's loads at their
    # instants, from one batch of the engine.
    loads = point.loads
    rows = _load_rows(response_outputs(point.model, point.linear, point.gain,
                                       extra=loads.outputs))  # fmt: skip
    scale = support_scales(loads, rows)
    outputs, combined = _with_supports(loads, rows, scale)
    names = tuple(outputs.names)
    kept = [o.name for o in loads.outputs]
    offset = one_g_offset(names, loads) + combined
    # The engine keeps every correlated load at every extreme of every output (16 m p bytes
    # a case): cases go to it in calls of a bounded size.
    per_call = max(1, RESULT_BYTES // (16 * len(names) * len(kept)))
    parts = [_reduced(point, gusts[lo : lo + per_call], times, outputs, kept, offset, scale)
             for lo in range(0, len(gusts), per_call)]  # fmt: skip
    joined = {f.name: np.concatenate([getattr(part, f.name) for part in parts])
              for f in fields(_Extremes) if f.name != "scale"}  # fmt: skip
    return _Extremes(**joined, scale=scale)


def _reduced(point: PreparedPoint, gusts: list[OneMinusCosineGust],
             times: NDArray[np.float64] | None, outputs: OutputMatrix, kept: list[str],
             offset: NDArray[np.float64], scale: NDArray[np.float64]) -> _Extremes:  # fmt: skip
    # One call of the engine over some of the cases, its results placed by station and load.
    loads = point.loads
    batch: BatchResult | SweepResult
    if times is None:
        batch = run_gust_sweep(point.model, point.trim, point.linear, gusts,
                               gain=point.gain, outputs=outputs, correlated=kept,
                               offset=offset)  # fmt: skip
        step, span = batch.step, batch.span
    else:
        batch = run_gust_batch(point.model, point.trim, point.linear, gusts, times,
                               gain=point.gain, outputs=outputs, correlated=kept,
                               offset=offset)  # fmt: skip
        step = np.full(len(gusts), float(times[1] - times[0]))
        span = np.full(len(gusts), float(times[-1]))
    column = {name: j for j, name in enumerate(batch.names)}
    position = {name: q for q, name in enumerate(batch.correlated_names)}
    n, (n_station, n_load) = len(gusts), loads.index.shape
    value = np.full((n, n_station, n_load, 2), np.nan)
    time = np.full((n, n_station, n_load, 2), np.nan)
    correlated = np.full((n, n_station, n_load, 2, n_load), np.nan)
    for k in range(n_station):
        rows = loads.index[k]
        present = [i for i in range(n_load) if rows[i] >= 0]
        row_names = {i: loads.outputs[rows[i]].name for i in present}
        q = [position[row_names[i]] for i in present]
        for i in present:
            j = column[row_names[i]]
            for e, (extreme, when, at) in enumerate((
                    (batch.maximum, batch.time_of_max, batch.correlated_at_max),
                    (batch.minimum, batch.time_of_min, batch.correlated_at_min))):  # fmt: skip
                value[:, k, i, e] = extreme[:, j]
                time[:, k, i, e] = when[:, j]
                correlated[:, k, i, e, present] = at[:, j, q]
    # The loads of each pair at the max and min of its combined outputs.
    support = np.full((n, n_station, len(HULL_PAIRS), len(SUPPORTS), 2), np.nan)
    for k in range(n_station):
        for p, pair in enumerate(HULL_PAIRS):
            if not np.isfinite(scale[k, p]).all():
                continue
            qx, qy = (position[loads.outputs[loads.index[k, STATION_LOADS.index(a)]].name]
                      for a in pair)  # fmt: skip
            for d, angle in enumerate(SUPPORT_ANGLES):
                j = column[_support_name(loads, k, p, angle)]
                for e, at in enumerate((batch.correlated_at_max, batch.correlated_at_min)):
                    support[:, k, p, 2 * d + e, 0] = at[:, j, qx]
                    support[:, k, p, 2 * d + e, 1] = at[:, j, qy]
    return _Extremes(value, time, correlated, step, span, support, batch.shared, scale)


def support_scales(loads: StationLoadOutputs, rows: OutputMatrix) -> NDArray[np.float64]:
    """The scales s_x, s_y of the combined outputs of each station's hull pairs.

    s is the load's direct response to a 1 m/s vertical gust on every strip at once,
    Σ_k |F_k| (N or N m per m/s): loads of different units and sizes then weigh alike in
    cos θ x/s_x + sin θ y/s_y. Any positive scales give true support points; these only
    spread them evenly. A load with no strips outboard of its cut (Σ |F| = 0) gets 1.

    Parameters
    ----------
    loads : StationLoadOutputs
        The stations' load rows.
    rows : OutputMatrix
        The load rows as outputs (their F).

    Returns
    -------
    ndarray, shape (s, 2, 2)
        Per station and pair of `HULL_PAIRS`, (s_x, s_y); NaN where the station lacks a
        load of the pair.
    """
    column = {name: j for j, name in enumerate(rows.names)}
    out = np.full((loads.index.shape[0], len(HULL_PAIRS), 2), np.nan)
    for k in range(loads.index.shape[0]):
        for p, pair in enumerate(HULL_PAIRS):
            index = [loads.index[k, STATION_LOADS.index(a)] for a in pair]
            if min(index) < 0:
                continue
            for axis, i in enumerate(index):
                size = float(np.abs(rows.F[column[loads.outputs[i].name]]).sum())
                out[k, p, axis] = size if size > 0.0 else 1.0
    return out


def _support_name(loads: StationLoadOutputs, k: int, p: int, angle: float) -> str:
    return f"support/{loads.stations[k].name}/{p}/{angle:g}"


def _with_supports(
    loads: StationLoadOutputs, rows: OutputMatrix, scale: NDArray[np.float64]
) -> tuple[OutputMatrix, NDArray[np.float64]]:
    # The load rows followed by the combined rows cos θ x/s_x + sin θ y/s_y of every pair,
    # and the combined rows' 1-g offsets (the load rows' are `one_g_offset`'s).
    column = {name: j for j, name in enumerate(rows.names)}
    names, weights, offsets = [], [], []
    for k in range(loads.index.shape[0]):
        for p, pair in enumerate(HULL_PAIRS):
            if not np.isfinite(scale[k, p]).all():
                continue
            index = [loads.index[k, STATION_LOADS.index(a)] for a in pair]
            js = [column[loads.outputs[i].name] for i in index]
            one_g = [loads.one_g[k, STATION_LOADS.index(a)] for a in pair]
            for angle in SUPPORT_ANGLES:
                c, s_ = np.cos(np.radians(angle)), np.sin(np.radians(angle))
                w = np.zeros(len(rows.names))
                w[js[0]] += c / scale[k, p, 0]
                w[js[1]] += s_ / scale[k, p, 1]
                names.append(_support_name(loads, k, p, angle))
                weights.append(w)
                offsets.append(c * one_g[0] / scale[k, p, 0] + s_ * one_g[1] / scale[k, p, 1])
    W = np.array(weights).reshape(len(names), len(rows.names))
    combined = OutputMatrix(
        names=rows.names + tuple(names), units=rows.units + ("1",) * len(names),
        descriptions=rows.descriptions + ("combined load of a hull pair",) * len(names),
        C=np.vstack([rows.C, W @ rows.C]), D=np.vstack([rows.D, W @ rows.D]),
        F=np.vstack([rows.F, W @ rows.F]),
        F_lateral=np.vstack([rows.F_lateral, W @ rows.F_lateral]))  # fmt: skip
    return combined, np.concatenate([np.zeros(len(rows.names)), offsets])


def _load_rows(full: OutputMatrix) -> OutputMatrix:
    # Only the station loads: the engine's results grow with outputs × correlated outputs.
    keep = [j for j, name in enumerate(full.names) if name.startswith("load/")]
    return OutputMatrix(names=tuple(full.names[j] for j in keep),
                        units=tuple(full.units[j] for j in keep),
                        descriptions=tuple(full.descriptions[j] for j in keep),
                        C=full.C[keep], D=full.D[keep], F=full.F[keep],
                        F_lateral=full.F_lateral[keep])  # fmt: skip


def _station_coords(stations: tuple[MonitoringStation, ...]) -> dict[str, tuple]:
    return {
        "station": ("station", [s.name for s in stations]),
        "station_component": ("station", [s.component for s in stations],
                              {"long_name": "component carrying the station"}),
        "station_m": ("station", np.array([float(s.station_m) for s in stations]),
                      {"long_name": "station along the component's r.a from its root",
                       "units": "m"}),
        "load": ("load", list(STATION_LOADS)),
        "load_units": ("load", [LOAD_UNITS[n] for n in STATION_LOADS],
                       {"long_name": "unit of each load"}),
        "extreme": ("extreme", list(EXTREMES)),
        "correlated": ("correlated", list(STATION_LOADS),
                       {"long_name": "correlated load at the same station"}),
        "support": ("support", list(SUPPORTS),
                    {"long_name": "max or min of the combined output at angle θ"}),
        "axis": ("axis", ["x", "y"], {"long_name": "axis of a hull pair"}),
        **_hull_coords(),
        **_scale_units(),
    }  # fmt: skip


def _support_variables(support: NDArray[np.float64],
                       scale: NDArray[np.float64]) -> dict[str, tuple]:  # fmt: skip
    # The pairs' loads at the max and min of each combined output, and the scales.
    n = support.shape[0]
    dims = ("case", "station", "pair", "support")
    return {
        "case_support_x": (dims, support[..., 0],
                           {"long_name": "load on x (hull_x_load) at the max or min of the "
                            "combined output cos θ x/s_x + sin θ y/s_y",
                            "units": "N or N m, by pair (hull_x_units)",
                              "units_coordinate": "hull_x_units"}),
        "case_support_y": (dims, support[..., 1],
                           {"long_name": "load on y (hull_y_load) there",
                            "units": "N or N m, by pair (hull_y_units)",
                              "units_coordinate": "hull_y_units"}),
        "case_support_scale": (("case", "station", "pair", "axis"),
                               np.broadcast_to(scale, (n, *scale.shape)).copy(),
                               {"long_name": "s_x, s_y of the combined outputs: sum of |F| "
                                "over the strips (N or N m per m/s)",
                                "units": "N s/m or N s, by pair and axis (support_scale_units)",
                                "units_coordinate": "support_scale_units"}),
    }  # fmt: skip


def _case_variables(task: FlightPointTask, step: NDArray[np.float64],
                    span: NDArray[np.float64]) -> dict[str, tuple]:  # fmt: skip
    # The settings of each discrete case along ``case``: enough to fly it again.
    cases = task.cases
    return _settings(task, {
        "name": [c.name for c in cases], "index": [c.index for c in cases],
        "kind": ["discrete"] * len(cases), "gradient": [c.gradient for c in cases],
        "direction": [c.direction for c in cases], "u_ref": [c.reference for c in cases],
        "fg": [c.alleviation for c in cases], "u_ds": [c.design_eas for c in cases],
        "amplitude": [c.amplitude for c in cases], "u_sigma": [np.nan] * len(cases),
        "dt": list(step), "span": list(span)})  # fmt: skip


def _settings(task: FlightPointTask, values: dict[str, list]) -> dict[str, tuple]:
    # Per-case variables: ``values`` holds each case's own, the task the shared ones.
    n = len(values["name"])
    meaning = {
        "name": {"long_name": "case name"},
        "index": {"long_name": "place of the case in the sweep", "units": "1"},
        "kind": {"long_name": "discrete (1-cosine) or continuous (turbulence) gust"},
        "gradient": {"long_name": "gust gradient H", "units": "m"},
        "direction": {"long_name": "gust direction (up, down; continuous: both bounds)"},
        "u_ref": {"long_name": "reference gust velocity U_ref (EAS), CS-25.341(a)(5)",
                  "units": "m/s"},
        "fg": {"long_name": "flight-profile alleviation factor F_g", "units": "1"},
        "u_ds": {"long_name": "design gust velocity U_ds (EAS), CS-25.341(a)(4)",
                 "units": "m/s"},
        "amplitude": {"long_name": "gust amplitude flown (TAS, up positive)", "units": "m/s"},
        "u_sigma": {"long_name": "turbulence intensity U_sigma (TAS), CS-25.341(b)(3)",
                    "units": "m/s"},
        "dt": {"long_name": "time step", "units": "s"},
        "span": {"long_name": "time simulated", "units": "s"},
    }  # fmt: skip
    out: dict[str, tuple] = {}
    for key, column in values.items():
        data = np.array(column) if key not in ("name", "kind", "direction") else list(column)
        out[f"case_{key}"] = (("case",), data, meaning[key])
    out |= {
        "case_mass": (("case",), [task.mass_case] * n, {"long_name": "mass case"}),
        "case_point": (("case",), [task.point] * n, {"long_name": "flight point"}),
        "case_speed": (("case",), [task.speed] * n,
                       {"long_name": "design speed (VC or VD; U_ref halved at VD)"}),
        "case_airspeed": (("case",), np.full(n, task.airspeed),
                          {"long_name": "true airspeed", "units": "m/s"}),
        "case_altitude": (("case",), np.full(n, task.altitude),
                          {"long_name": "ISA altitude", "units": "m"}),
    }  # fmt: skip
    return out


def _turbulence_case(task: FlightPointTask, point: PreparedPoint,
                     coords: dict[str, tuple]) -> xr.Dataset:  # fmt: skip
    # The flight point's continuous-turbulence case as one more case of the partial envelope.
    assert task.turbulence is not None
    case = task.turbulence
    design = continuous_design_loads(point, case.intensity)
    one_g = point.loads.one_g
    data = {
        "case_load": (("case", "station", "load", "extreme"), design.value[None],
                      {"long_name": "total load (1-g + increment) at each case's extreme",
                       "units": "N or N m, by load (load_units)"}),
        "case_time": (("case", "station", "load", "extreme"), np.full((1, *design.value.shape),
                                                                       np.nan),
                      {"long_name": "time of each case's extreme", "units": "s"}),
        "case_correlated": (("case", "station", "load", "extreme", "correlated"),
                            design.correlated[None],
                            {"long_name": "total loads at the station at the instant of the "
                             "extreme (correlated loads)",
                             "units": "N or N m, by correlated load (load_units)"}),
        "case_load_1g": (("case", "station", "load"), one_g[None].copy(),
                         {"long_name": "1-g load of the case's trim", "units": "N or N m"}),
    }  # fmt: skip
    data |= _support_variables(design.support[None], design.scale)
    data["case_shared"] = (("case",), np.zeros(1, dtype=np.int8), SHARED_ATTRS)
    data |= _settings(task, {
        "name": [case.name], "index": [case.index], "kind": ["continuous"],
        "gradient": [np.nan], "direction": ["both"], "u_ref": [np.nan], "fg": [np.nan],
        "u_ds": [np.nan], "amplitude": [np.nan], "u_sigma": [case.intensity],
        "dt": [np.nan], "span": [np.nan]})  # fmt: skip
    return xr.Dataset(data, coords=coords)


@dataclass(frozen=True)
class ContinuousDesign:
    """Continuous-turbulence design loads at the monitoring stations (CS-25.341(b)).

    Attributes
    ----------
    value : ndarray, shape (s, 5, 2)
        P₁g + U_σ Ā (max) and P₁g − U_σ Ā (min) of each station load (N or N m; NaN where
        none).
    correlated : ndarray, shape (s, 5, 2, 5)
        The station's loads that go with each: P₁g,y ± U_σ ρ_xy Ā_y = P₁g,y ± U_σ Σ_xy / Ā_x
        (AMC 25.341(b): the correlated design loads, Σ the loads' covariance per unit σ_w²).
    a_bar : ndarray, shape (s, 5)
        Ā = σ_load / σ_w (N or N m per m/s).
    support : ndarray, shape (s, 2, 12, 2)
        Per station and pair of `HULL_PAIRS`, the (x, y) of the design ellipse
        P₁g + U_σ Σ^½ u (|u| = 1) where the combined outputs of `SUPPORTS` are largest
        and smallest: P₁g ± U_σ Σ d / √(dᵀ Σ d), d = (cos θ / s_x, sin θ / s_y).
    scale : ndarray, shape (s, 2, 2)
        The s_x, s_y of `support_scales`.
    """

    value: NDArray[np.float64]
    correlated: NDArray[np.float64]
    a_bar: NDArray[np.float64]
    support: NDArray[np.float64]
    scale: NDArray[np.float64]


def continuous_design_loads(point: PreparedPoint, intensity: float) -> ContinuousDesign:
    """The design loads P₁g ± U_σ Ā and their correlated loads, vertical von Kármán turbulence.

    The covariance of the station loads per unit σ_w², Σ = ∫ Re(H* Hᵀ) Φ_w dω over
    `flexloads.spectral.frequency_grid` (trapezoids), H the loads' frequency response
    (`flexloads.spectral.frequency_response`, quasi-steady strips) and Φ_w the von Kármán
    PSD (L = 762 m); Ā = √diag Σ, as `flexloads.response.turbulence_dataset` gives it.

    Parameters
    ----------
    point : PreparedPoint
        The flight point.
    intensity : float
        U_σ (m/s TAS).

    Returns
    -------
    ContinuousDesign
        The design loads, their correlated loads and Ā.

    Raises
    ------
    flexloads.response.UnstableCaseError
        If the loop has an unstable or undamped root (the spectrum would be unbounded).
    """
    loads = point.loads
    outputs = _load_rows(response_outputs(point.model, point.linear, point.gain,
                                          extra=loads.outputs))  # fmt: skip
    closed = point.linear.A if point.gain is None else point.linear.A - point.linear.B @ point.gain
    roots = np.linalg.eigvals(closed).astype(np.complex128)
    size = root_scale(roots)
    bad = roots[unstable_roots(roots, size) | undamped_roots(roots, size)]
    if bad.size:
        worst = bad[np.argmax(bad.real)]
        raise UnstableCaseError(f"the loop has the root {worst.real:+.4g} ± "
                                f"{abs(worst.imag):.4g}i 1/s: no turbulence spectrum")  # fmt: skip
    airspeed = float(np.linalg.norm(point.trim.V[:3]))
    omega = frequency_grid(closed)
    H = frequency_response(closed, point.linear.E, outputs.C,
                           strip_delays_along_path(point.model, point.trim), omega,
                           F=outputs.F)  # fmt: skip
    covariance = load_covariance(H, omega, airspeed, VON_KARMAN_SCALE)  # (m, m)
    a_bar_rows = np.sqrt(np.diag(covariance))
    column = {name: j for j, name in enumerate(outputs.names)}
    n_station, n_load = loads.index.shape
    one_g = loads.one_g
    value = np.full((n_station, n_load, 2), np.nan)
    correlated = np.full((n_station, n_load, 2, n_load), np.nan)
    a_bar = np.full((n_station, n_load), np.nan)
    for k in range(n_station):
        present = [i for i in range(n_load) if loads.index[k, i] >= 0]
        rows = [column[loads.outputs[loads.index[k, i]].name] for i in present]
        for i, j in zip(present, rows, strict=True):
            a_bar[k, i] = a_bar_rows[j]
            value[k, i] = one_g[k, i] + intensity * a_bar_rows[j] * np.array([1.0, -1.0])
            # ρ_xy Ā_y = Σ_xy / Ā_x: the others' loads at the design value of this one.
            along = covariance[j, rows] / a_bar_rows[j] if a_bar_rows[j] > 0 else np.nan
            correlated[k, i, 0, present] = one_g[k, present] + intensity * along
            correlated[k, i, 1, present] = one_g[k, present] - intensity * along
    scale = support_scales(loads, outputs)
    support = np.full((n_station, len(HULL_PAIRS), len(SUPPORTS), 2), np.nan)
    for k in range(n_station):
        for p, pair in enumerate(HULL_PAIRS):
            if not np.isfinite(scale[k, p]).all():
                continue
            at = [STATION_LOADS.index(a) for a in pair]
            js = [column[loads.outputs[loads.index[k, i]].name] for i in at]
            block = covariance[np.ix_(js, js)]
            for d, angle in enumerate(SUPPORT_ANGLES):
                direction = np.array([np.cos(np.radians(angle)) / scale[k, p, 0],
                                      np.sin(np.radians(angle)) / scale[k, p, 1]])  # fmt: skip
                reach = block @ direction / np.sqrt(direction @ block @ direction)
                support[k, p, 2 * d] = one_g[k, at] + intensity * reach
                support[k, p, 2 * d + 1] = one_g[k, at] - intensity * reach
    return ContinuousDesign(value, correlated, a_bar, support, scale)


def _histories(task: FlightPointTask, point: PreparedPoint, gusts: list[OneMinusCosineGust],
               step: NDArray[np.float64], span: NDArray[np.float64]) -> xr.Dataset:  # fmt: skip
    # The named cases flown one by one (fly_gust) on the grid the engine ran each on, their
    # total station loads kept; shorter grids padded with NaN.
    chosen = [i for i, c in enumerate(task.cases) if c.name in task.histories]
    # The engine's grid of a case: dt · (0 … count), its span dt · count.
    grids: list[NDArray[np.float64]] = [
        float(step[i]) * np.arange(round(float(span[i]) / float(step[i])) + 1, dtype=np.float64)
        for i in chosen]  # fmt: skip
    if task.times is not None:
        grids = [task.times for _ in chosen]
    k = max(len(g) for g in grids)
    values = np.full((len(chosen), k, len(task.stations), len(STATION_LOADS)), np.nan)
    times = np.full((len(chosen), k), np.nan)
    for row, (i, grid) in enumerate(zip(chosen, grids, strict=True)):
        flown = fly_gust(point.model, point.trim, point.linear, gusts[i], grid,
                         gain=point.gain, load_outputs=point.loads)  # fmt: skip
        values[row, : len(grid)] = flown["load_total"].values
        times[row, : len(grid)] = grid
    return xr.Dataset({
        "history_load_total": (("history", "sample", "station", "load"), values,
                               {"long_name": "total load (1-g + increment) of a named case, "
                                "by fly_gust", "units": "N or N m, by load (load_units)"}),
        "history_time": (("history", "sample"), times, {"long_name": "time", "units": "s"}),
    }, coords={"history": ("history", [task.cases[i].name for i in chosen],
                           {"long_name": "case whose time history is kept"})})  # fmt: skip


def merge_envelopes(partials: Sequence[xr.Dataset]) -> xr.Dataset:
    """Partial envelopes put together along ``case``, in the sweep's order of the cases.

    Parameters
    ----------
    partials : sequence of xarray.Dataset
        `partial_envelope` Datasets (any order, each case once).

    Returns
    -------
    xarray.Dataset
        The cases' variables concatenated and sorted by ``case_index``; the histories
        along ``history`` padded with NaN to the longest.

    Raises
    ------
    ValueError
        With no partial, stations that differ, or a case present twice.
    """
    if not partials:
        raise ValueError("merge_envelopes needs at least one partial envelope")
    # Encodings read back from chunk files (string lengths) do not hold for the merge.
    partials = [_without_encoding(p) for p in partials]
    first = partials[0]
    for other in partials[1:]:
        if not np.array_equal(other["station"].values, first["station"].values):
            raise ValueError("partial envelopes over different monitoring stations")
    case_vars = [v for v in first.data_vars if "case" in first[v].dims]
    by_case = xr.concat([p[case_vars] for p in partials], dim="case", data_vars="all",
                        coords="minimal", compat="override", join="exact")  # fmt: skip
    order = np.argsort(by_case["case_index"].values, kind="stable")
    by_case = by_case.isel(case=order)
    index = by_case["case_index"].values
    if np.any(np.diff(index) == 0):
        raise ValueError("a case appears in two partial envelopes")
    with_history = [p for p in partials if "history" in p.dims]
    if with_history:
        longest = max(p.sizes["sample"] for p in with_history)
        padded = [p[["history_load_total", "history_time"]]
                  .pad(sample=(0, longest - p.sizes["sample"]), constant_values=np.nan)
                  for p in with_history]  # fmt: skip
        histories = xr.concat(padded, dim="history")
        wanted = [n for n in by_case["case_name"].values if n in set(histories["history"].values)]
        by_case = by_case.merge(histories.sel(history=wanted), compat="override", join="outer")
    return by_case


def _without_encoding(dataset: xr.Dataset) -> xr.Dataset:
    copy = dataset.copy()
    for variable in copy.variables.values():
        variable.encoding = {}
    return copy


def envelope_dataset(merged: xr.Dataset, attrs: dict[str, str] | None = None) -> xr.Dataset:
    """The envelope over every case, its cases and times, correlated loads and hulls.

    Parameters
    ----------
    merged : xarray.Dataset
        The sweep's cases (`merge_envelopes`).
    attrs : dict, optional
        Global attributes (provenance).

    Returns
    -------
    xarray.Dataset
        `merged` plus ``envelope_load``, ``envelope_case``, ``envelope_time``,
        ``envelope_correlated`` on (station, load, extreme[, correlated]) and the hulls
        ``hull_x``, ``hull_y``, ``hull_case``, ``hull_instant``, ``hull_size`` on
        (station, pair, vertex) (docs/envelope.md, "The envelope file").
    """
    values = merged["case_load"].values  # (case, s, 5, 2)
    n_case = values.shape[0]
    # The largest max and the smallest min; among equal values the first case.
    signed = np.where(np.arange(2) == 0, values, -values)  # max: as is, min: negated
    filled = np.where(np.isnan(signed), -np.inf, signed)
    best = np.argmax(filled, axis=0)  # (s, 5, 2)
    absent = np.all(np.isnan(values), axis=0)
    s_i, l_i, e_i = np.indices(best.shape)
    names = merged["case_name"].values.astype(str)
    env = np.where(absent, np.nan, values[best, s_i, l_i, e_i])
    env_time = np.where(absent, np.nan, merged["case_time"].values[best, s_i, l_i, e_i])
    env_case = np.where(absent, "", names[best])
    corr = merged["case_correlated"].values[best, s_i, l_i, e_i]  # (s, 5, 2, 5)
    corr = np.where(absent[..., None], np.nan, corr)
    dims = ("station", "load", "extreme")
    out = merged.assign({
        "envelope_load": (dims, env, {"long_name": "envelope of the total load (1-g + "
                                      "increment) over all cases",
                                      "units": "N or N m, by load (load_units)"}),
        "envelope_case": (dims, env_case, {"long_name": "case of the envelope value"}),
        "envelope_time": (dims, env_time, {"long_name": "time of the envelope value in its case",
                                           "units": "s"}),
        "envelope_correlated": ((*dims, "correlated"), corr,
                                {"long_name": "total loads at the station at the instant of "
                                 "the envelope value (correlated loads)",
                                 "units": "N or N m, by correlated load (load_units)"}),
    })  # fmt: skip
    out = out.assign_coords(_hull_coords()).assign(_hull_variables(merged))
    out.attrs.update(attrs or {})
    out.attrs.setdefault("Conventions", "CF-1.8")
    out.attrs["n_cases"] = n_case
    # A hull with a load of rounding noise on an axis is no result: no vertices, flagged.
    return without_noise_hulls(out, ENVELOPE_NOISE)


def hull_points(merged: xr.Dataset, station: int, pair: tuple[str, str]) -> tuple[
        NDArray[np.float64], NDArray[np.float64], NDArray[np.str_], NDArray[np.str_]]:  # fmt: skip
    """The correlated (x, y) points of one station that its hull is taken over.

    Every case contributes, in this order, the station's loads at the instants of its
    extremes (max and min of each of its 5 loads: 10 points) and the pair's loads at the max
    and min of each combined output of `SUPPORTS` (12 points); absent loads give NaN
    points, which the hull leaves out.

    Parameters
    ----------
    merged : xarray.Dataset
        The sweep's cases (`merge_envelopes`).
    station : int
        Index along ``station``.
    pair : (str, str)
        One of `HULL_PAIRS`, e.g. ``("bending", "torsion")``.

    Returns
    -------
    x, y : ndarray, shape (p,)
        The points (N or N m), case by case.
    case : ndarray of str, shape (p,)
        The case of each point.
    instant : ndarray of str, shape (p,)
        At which extreme of that case it was taken, e.g. ``"max torsion"`` or
        ``"min 45deg bending_torsion"``.
    """
    load = list(merged["correlated"].values)
    p = HULL_PAIRS.index(tuple(pair))  # type: ignore[arg-type]
    corr = merged["case_correlated"].values[:, station]  # (case, 5, 2, 5)
    n_case = corr.shape[0]
    at_x = corr[..., load.index(pair[0])].reshape(n_case, -1)
    at_y = corr[..., load.index(pair[1])].reshape(n_case, -1)
    support_x = merged["case_support_x"].values[:, station, p]  # (case, 12)
    support_y = merged["case_support_y"].values[:, station, p]
    x = np.concatenate([at_x, support_x], axis=1).ravel()
    y = np.concatenate([at_y, support_y], axis=1).ravel()
    names = merged["case_name"].values.astype(str)
    labels = ([f"{e} {name}" for name in load for e in EXTREMES]
              + [f"{label} {pair[0]}_{pair[1]}" for label in SUPPORTS])  # fmt: skip
    case = np.repeat(names, len(labels))
    instant = np.tile(labels, n_case)
    return x, y, case, instant


def _hull_variables(merged: xr.Dataset) -> dict[str, tuple]:
    n_station = merged.sizes["station"]
    hulls = [[load_hull(*hull_points(merged, s, pair)[:2]) for pair in HULL_PAIRS]
             for s in range(n_station)]  # fmt: skip
    size = max(1, max(h.size for row in hulls for h in row))
    shape = (n_station, len(HULL_PAIRS), size)
    hx, hy = np.full(shape, np.nan), np.full(shape, np.nan)
    hcase = np.full(shape, "", dtype=object)
    hinstant = np.full(shape, "", dtype=object)
    hsize = np.zeros(shape[:2], dtype=np.int32)
    for s in range(n_station):
        for p, pair in enumerate(HULL_PAIRS):
            hull = hulls[s][p]
            _, _, case, instant = hull_points(merged, s, pair)
            v = hull.size
            hx[s, p, :v], hy[s, p, :v] = hull.x, hull.y
            hcase[s, p, :v], hinstant[s, p, :v] = case[hull.source], instant[hull.source]
            hsize[s, p] = v
    dims = ("station", "pair", "vertex")
    return {
        "hull_x": (dims, hx, {"long_name": "hull vertex: load on x (hull_x_load)",
                              "units": "N or N m, by pair (hull_x_units)",
                              "units_coordinate": "hull_x_units"}),
        "hull_y": (dims, hy, {"long_name": "hull vertex: load on y (hull_y_load)",
                              "units": "N or N m, by pair (hull_y_units)",
                              "units_coordinate": "hull_y_units"}),
        "hull_case": (dims, hcase.astype(str), {"long_name": "case of the hull vertex"}),
        "hull_instant": (dims, hinstant.astype(str),
                         {"long_name": "extreme of that case at which the vertex was taken"}),
        "hull_size": (("station", "pair"), hsize,
                      {"long_name": "number of vertices (the rest of vertex is NaN)",
                       "units": "1"}),
    }  # fmt: skip


def _hull_coords() -> dict[str, tuple]:
    return {
        "pair": ("pair", [f"{a}_{b}" for a, b in HULL_PAIRS],
                 {"long_name": "load pair of the hull (x_y)"}),
        "hull_x_load": ("pair", [a for a, _ in HULL_PAIRS], {"long_name": "load on x"}),
        "hull_y_load": ("pair", [b for _, b in HULL_PAIRS], {"long_name": "load on y"}),
        "hull_x_units": ("pair", [LOAD_UNITS[a] for a, _ in HULL_PAIRS],
                         {"long_name": "unit of the load on x"}),
        "hull_y_units": ("pair", [LOAD_UNITS[b] for _, b in HULL_PAIRS],
                         {"long_name": "unit of the load on y"}),
    }  # fmt: skip


def _scale_units() -> dict[str, tuple]:
    # The unit of each s_x, s_y (case_support_scale): its load's per m/s (N/(m/s) = N s/m).
    per = {"N": "N s/m", "N m": "N s"}
    return {
        "support_scale_units": (
            ("pair", "axis"),
            [[per[LOAD_UNITS[a]], per[LOAD_UNITS[b]]] for a, b in HULL_PAIRS],
            {"long_name": "unit of the scale s of each pair and axis"},
        )
    }
