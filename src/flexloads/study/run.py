"""Running a study: each case to a Dataset, the study to one results file.

`run_case` is one case from trimmed state to Dataset; `run_study` runs every case, sharing
the flight model, trim and linearization between cases of the same e.a offset and flight
condition (computed once), and `study_dataset` gathers the cases into one Dataset with
the study's provenance (docs/studies.md, "The results file"). `write_results` writes it
atomically; `flexloads.results.open_results` reads it back (imported here under the
same name).
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from flexloads import __version__
from flexloads.atmosphere import air_density, isa
from flexloads.control.lqr import LQRError, lqr_gain, lqr_weights
from flexloads.dynamics.eom import FlightModel, build_flight_model, gust_points
from flexloads.dynamics.linearize import LinearModel, linearize
from flexloads.dynamics.trim import TrimError, TrimResult, trim
from flexloads.envelope.engine import peak_step_error
from flexloads.envelope.timestep import StepRule, gust_step
from flexloads.gust import (
    OneMinusCosineGust,
    continuous_turbulence_intensity,
    discrete_gust,
    front_ahead_of,
)
from flexloads.loads.stations import MonitoringStation
from flexloads.model import ModelError
from flexloads.model.variants import with_elastic_axis_offset
from flexloads.outputs import STATION_LOADS, StationLoadOutputs, station_load_outputs
from flexloads.response import (
    UnstableCaseError,
    fly_gust,
    turbulence_dataset,
    unbounded_gust_problem,
)
from flexloads.results import open_results, station_coordinates, write_netcdf
from flexloads.stability.flutter import (
    SweepStartsUnstableError,
    aeroelastic_matrices,
    stability_sweep,
)
from flexloads.stability.free_aircraft import free_aircraft_sweep
from flexloads.stability.pk import pk_sweep, strip_aerodynamics
from flexloads.stability.roots import flutter_g, root_scale, undamped_roots, unstable_roots
from flexloads.structure import StructureError, build_structure
from flexloads.study.schema import Case, StudyFile, at_most, study_from_document
from flexloads.study.shapes import asf_dataset, trim_shape_dataset

Progress = Callable[[int, int, str, str], None]
# Each stage of each case at INFO; the library adds no handler (the application's choice).
logger = logging.getLogger(__name__)
# Separates a case's name from a variable's in the prefixed layout (case names hold no "__"
# at their end only by chance, so the separator is doubled: NAME_PATTERN allows single "_").
SEPARATOR = "__"
__all__ = ["Shared", "case_from_settings", "case_settings", "case_view", "flutter_case", "gust_of",
           "open_results", "run_case", "run_study", "settings", "study_dataset",
           "study_from_results", "summary", "write_results"]  # fmt: skip
TRIM_VARIABLES = {"pitch": "deg", "elevator": "deg", "throttle": "1", "bank": "deg",
                  "aileron": "deg", "rudder": "deg", "flight_path": "deg"}  # fmt: skip


@dataclass
class Shared:
    """Flight models, trims and linearizations computed once per variant and condition.

    Attributes
    ----------
    models : dict
        `model_key` (the e.a offset in m or None, with the case's aerodynamics where it
        sets them) to its `FlightModel`.
    trims : dict
        ``(ea_offset, airspeed, altitude)`` to its `TrimResult`.
    linears : dict
        The same keys to the `LinearModel` about that trim.
    loads : dict
        The same keys, the stations (name, component, station in m), the recovery method
        and (MAM) the retained count to their `StationLoadOutputs` about that trim.
    shapes : dict
        The trim keys to `flexloads.study.shapes.trim_shape_dataset` of that trim.
    asf : dict
        ``(model key, retained)`` to `flexloads.study.shapes.asf_dataset` of that model
        (the structure's modes: the same for every trim of the model).
    """

    models: dict[float | tuple | None, FlightModel] = field(default_factory=dict)
    trims: dict[tuple, TrimResult] = field(default_factory=dict)
    linears: dict[tuple, LinearModel] = field(default_factory=dict)
    loads: dict[tuple, StationLoadOutputs] = field(default_factory=dict)
    shapes: dict[tuple, xr.Dataset] = field(default_factory=dict)
    asf: dict[tuple, xr.Dataset] = field(default_factory=dict)


def model_key(case: Case) -> float | tuple | None:
    """The key of a case's flight model in `Shared`: its e.a offset and aerodynamics.

    Parameters
    ----------
    case : Case
        The case.

    Returns
    -------
    float or None or tuple
        ``ea_offset`` (m, or None) with the model's own aerodynamics, else
        ``(ea_offset, aerodynamics)``.
    """
    return case.ea_offset if case.aerodynamics is None else (case.ea_offset, case.aerodynamics)


def _flight_model(study: StudyFile, case: Case, shared: Shared) -> FlightModel:
    key = model_key(case)
    if key not in shared.models:
        aircraft = study.aircraft
        if case.ea_offset is not None:
            aircraft = with_elastic_axis_offset(aircraft, case.ea_offset)  # checked on load
        if case.aerodynamics is not None:
            aircraft = aircraft.with_aerodynamics(case.aerodynamics)
        try:
            structure = build_structure(aircraft)
        except StructureError as exc:
            raise ModelError(str(study.model_path), exc.field, exc.problem) from None
        if all(c.strips is None for c in aircraft.components):
            raise ModelError(str(study.model_path), "components", "no component has strips")
        shared.models[key] = build_flight_model(aircraft, structure)
    return shared.models[key]


def trim_key(case: Case, study: StudyFile) -> tuple:
    """The key of a case's trim in `Shared`: cases with equal keys share one trim.

    Parameters
    ----------
    case : Case
        The case.
    study : StudyFile
        Its study.

    Returns
    -------
    tuple
        ``(ea_offset, airspeed, altitude)`` for level 1-g flight (every gust and turbulence
        case), followed by the trim case's flight path, load factor, free and held
        variables where they differ from it, and by ``"aerodynamics", kind`` where the
        case sets its own.
    """
    key: tuple = (case.ea_offset, *study.condition(case))
    condition = (case.flight_path, case.load_factor, case.free, tuple(sorted(case.fix.items())))
    if condition != (0.0, 1.0, None, ()):
        key = (*key, *condition)
    return key if case.aerodynamics is None else (*key, "aerodynamics", case.aerodynamics)


def run_case(
    case: Case,
    study: StudyFile,
    shared: Shared | None = None,
    stage: Callable[[str], None] | None = None,
    *,
    station_loads: bool = True,
    extra_stations: Sequence[MonitoringStation] = (),
) -> xr.Dataset:
    """One case of a study, from the model to its Dataset.

    Parameters
    ----------
    case : Case
        The case (one of ``study.cases``).
    study : StudyFile
        The study it belongs to (model, flight condition, stations).
    shared : Shared, optional
        Models, trims and linearizations already computed; filled with this case's.
    stage : callable, optional
        Called with each stage's name (``"model"``, ``"trim"``, ``"linearize"``,
        ``"load rows"``, the case's kind) as it starts; the trim, linearization and load
        rows only when `shared` does not already hold them.
    station_loads : bool, optional
        False: no monitoring-station loads (no load rows, no ``load_*`` variables), as
        `flexloads gust` and `flexloads turbulence` without ``--loads`` or ``--station``.
    extra_stations : sequence of MonitoringStation, optional
        Stations after the case's own, from the one simulation (`flexloads loads --out`:
        every section of every beam, which a study file does not name).

    Returns
    -------
    xarray.Dataset
        ``trim``: the trim variables ``trim_<name>`` (deg, throttle 1) and ``load_1g``
        (station, load). ``gust``: `flexloads.response.fly_gust`'s Dataset with the
        monitoring stations' loads, plus the trim variables. ``turbulence``:
        `flexloads.response.turbulence_dataset`'s, plus the trim variables. Attributes:
        the case's description, method and control; a gust case whose step is coarser
        than the engine's for its gust (`Case.time_step_note`), or fails the check against
        half of it (`flexloads.envelope.engine.peak_step_error`), has ``time_step_note``
        with the estimate, logged on this module's logger where the check fails (a
        WARNING for a step given coarser than the engine's, else INFO); a gust case
        without station loads (``station_loads=False``) whose loop has a growing root has
        ``unstable_note``, logged as a WARNING.

    Raises
    ------
    flexloads.dynamics.trim.TrimError
        When the condition does not trim.
    flexloads.response.UnstableCaseError
        A gust case with station loads whose loop (A, or A − B G) has a growing root
        (`flexloads.response.unbounded_gust_problem`): its loads would grow without
        bound; refused before it is flown, the message naming the case.
    """
    shared = Shared() if shared is None else shared
    report = stage or (lambda _: None)
    airspeed, altitude = study.condition(case)
    key = trim_key(case, study)
    report("model")
    model = _flight_model(study, case, shared)
    if case.kind == "flutter":
        report("flutter")
        return flutter_case(case, model, altitude, study.source)
    if key not in shared.trims:
        report("trim")
        shared.trims[key] = trim(model, case.trim_condition(airspeed, altitude))
    result = shared.trims[key]
    if key not in shared.linears:
        report("linearize")
        shared.linears[key] = linearize(model, result)
    linear = shared.linears[key]
    stations = (*study.stations[case.name], *extra_stations)
    where = tuple((s.name, s.component, float(s.station_m)) for s in stations)
    monitors = []
    for method in case.loads if station_loads else ():
        retained = case.retained if method == "mam" else None
        if (key, where, method, retained) not in shared.loads:
            # The rows are derivatives about the trim (~1 s): the same for every case about it.
            report("load rows")
            shared.loads[key, where, method, retained] = station_load_outputs(
                model, result, linear, stations, method, case.retained
            )
        monitors.append(shared.loads[key, where, method, retained])
    monitored = monitors[0] if monitors else None
    gain = None
    if case.controller.lqr:
        Q, R = lqr_weights(linear.state_size, case.controller.q_rigid, case.controller.r)
        gain = lqr_gain(linear.A, linear.B, Q, R)
    attrs = {"model": model.aircraft.name, "airspeed_m_s": airspeed, "altitude_m": altitude,
             "aerodynamics": model.aircraft.aerodynamics}  # fmt: skip
    if case.ea_offset is not None:
        attrs["ea_offset_m"] = case.ea_offset
    report(case.kind)
    if case.kind == "gust":
        gust, description = gust_of(case, model, airspeed, altitude)
        dt = case.gust_time_step(airspeed)
        note = case.time_step_note(airspeed)
        closed = linear.A if gain is None else linear.A - linear.B @ gain
        unbounded = unbounded_gust_problem(
            closed, gain is None, "the gust loads" if monitors else "the response"
        )
        if unbounded is not None and monitors:  # loads that grow to the last sample: refused
            raise UnstableCaseError(f"case {case.name}: {unbounded}")
        if unbounded is not None:  # a plain time history: the growth is the answer, said
            logger.warning("case %s: %s", case.name, unbounded)
            attrs["unstable_note"] = unbounded
        # Whole steps covering the span (never short of it); 1e-9 absorbs round-off.
        steps = math.ceil(case.time / dt - 1e-9)
        times = np.asarray(dt * np.arange(steps + 1), dtype=np.float64)
        if unbounded is None:
            # Every gust case's step checked as the engine checks its own: the peaks against
            # dt / 2 on the linear model (milliseconds). Said in the file where the step is
            # coarser than the engine's or the check fails; a WARNING where a step given
            # coarser than the engine's fails it.
            rule = StepRule()
            coarse = note is not None
            error = peak_step_error(model, result, linear, gust, dt, float(times[-1]), gain,
                                    monitored)  # fmt: skip
            if coarse or error > rule.tolerance:
                H = case.gust_gradient(airspeed)
                engine = gust_step(H, airspeed, rule=rule)
                # A given step coarser than the engine's: its step is the advice; the
                # engine's own step failing its check (a model whose modes need finer): half.
                advice = (f"leave dt out or give at most {at_most(engine):g} s" if coarse
                          else f"give dt at most {at_most(dt / 2.0):g} s")  # fmt: skip
                rows = "loads" if monitored else "outputs"
                note = note or (f"dt = {dt:g} s (at or below the engine's first step for the "
                                f"{H:g} m gust)")  # fmt: skip
                note += f"; its peak {rows} checked against dt/2: estimated {error:.1e} off"
                if error > rule.tolerance:  # beyond the engine's own tolerance: said
                    note += f", more than the engine's {rule.tolerance:.0e}: {advice}"
                    # A WARNING for a step the user gave coarser than the engine's; the
                    # default's own shortfall (a model whose modes need a finer step than
                    # the gust's) is kept and logged at INFO: the default is not halved.
                    level = logging.WARNING if coarse else logging.INFO
                    logger.log(level, "case %s: %s", case.name, note)
                attrs["time_step_note"] = note  # kept in the file either way
        dataset = fly_gust(model, result, linear, gust, times, method=case.method, gain=gain,
                           attrs=attrs | {"case": description},
                           load_outputs=monitors or None)  # fmt: skip
    elif case.kind == "turbulence":
        settings = case.turbulence
        intensity = settings.intensity
        if intensity is None:
            fg = 1.0 if settings.fg is None else settings.fg
            intensity = continuous_turbulence_intensity(altitude, fg)
        description = f"{settings.direction} von Kármán turbulence, U_sigma {intensity:.3f} m/s TAS"
        description += f", {settings.admittance.replace('_', '-')} gust admittance"
        dataset = turbulence_dataset(model, result, linear, intensity, gain=gain,
                                     direction=settings.direction,
                                     gust_admittance=settings.admittance,
                                     attrs=attrs | {"case": description},
                                     load_outputs=monitors or None)  # fmt: skip
    else:
        dataset = xr.Dataset(
            attrs=attrs
            | {
                "case": "trim in steady level flight",
                "control": "LQR" if gain is not None else "open loop",
            }
        )
        if monitored is not None:
            units = "N or N m, by load (the units coordinate)"
            coords = station_coordinates(monitored.stations, STATION_LOADS, monitored.units)
            dataset = dataset.assign_coords(coords).assign(
                load_1g=(("station", "load"), monitored.one_g,
                         {"units": units, "long_name": "station load in 1-g trim",
                          "method": monitored.method,
                          "description": "trim loads by SFM (docs/loads.md)"}))  # fmt: skip
    for name, unit in TRIM_VARIABLES.items():
        if name in result.values:
            dataset[f"trim_{name}"] = ((), float(result.values[name]),
                                       {"units": unit, "long_name": f"trim {name}"})  # fmt: skip
    residual = {"units": "1", "long_name": "trim residual, of the weight"}
    dataset["trim_residual"] = ((), float(result.residual), residual)
    dataset = dataset.merge(_retained_variables(monitors), combine_attrs="override")
    return _with_shapes(dataset, case, model, result, key, shared, report)


def _with_shapes(
    dataset: xr.Dataset,
    case: Case,
    model: FlightModel,
    result: TrimResult,
    key: tuple,
    shared: Shared,
    report: Callable[[str], None],
) -> xr.Dataset:
    # The figure data of the report's Figs. 5-7 (docs/report.md): the static shape at this
    # case's trim and the model's lowest elastic ASF, each computed once (~0.2 s per trim).
    if key not in shared.shapes:
        report("shapes")
        shared.shapes[key] = trim_shape_dataset(model, result)
    asf_key = (model_key(case), case.retained)
    if asf_key not in shared.asf:
        shared.asf[asf_key] = asf_dataset(model, retained=case.retained)
    return xr.merge([dataset, shared.shapes[key], shared.asf[asf_key]], compat="no_conflicts",
                    join="outer", combine_attrs="override")  # fmt: skip


def _retained_variables(monitors: list[StationLoadOutputs]) -> xr.Dataset:
    # MAM's retained count and the natural frequencies of its retained elastic ASF (named
    # apart from flexloads.study.shapes' asf_* of the model's shapes: a different count).
    mam = next((m.mam for m in monitors if m.mam is not None), None)
    if mam is None:
        return xr.Dataset()
    count = len(mam.eigenvalues)
    frequencies = np.sqrt(np.maximum(mam.eigenvalues, 0.0)) / (2 * np.pi)  # λ = ω²
    return xr.Dataset(
        {"load_retained": ((), count, {"units": "1", "long_name": "elastic aircraft shape "
                                       "functions retained by MAM"}),
         "retained_asf_frequency": (("retained_asf",), frequencies,
                                    {"units": "Hz", "long_name": "natural frequency of each "
                                     "elastic aircraft shape function MAM retains (free "
                                     "aircraft)"})},
        coords={"retained_asf": ("retained_asf", np.arange(1, count + 1),
                                 {"units": "1", "long_name": "retained elastic ASF number, "
                                  "lowest frequency first"})},
    )  # fmt: skip


def flutter_case(
    case: Case, model: FlightModel, altitude: float, source: str = "study"
) -> xr.Dataset:
    """A flutter case's V-g and V-f data: restrained, one component clamped, or free.

    ``flutter.method = "eigenvalues"``: the roots of the state matrix (quasi-steady or
    lag-augmented strips); ``"pk"`` (restrained or clamped): the p-k matched roots with
    Theodorsen's strips (`flexloads.stability.pk.pk_sweep` on
    `flexloads.stability.pk.strip_aerodynamics`), one root per structural mode.

    Parameters
    ----------
    case : Case
        A ``flutter`` case (its ``flutter`` table, and ``controller`` weights with
        ``flutter.lqr``).
    model : FlightModel
        The flight model (with the case's e.a offset).
    altitude : float
        ISA altitude (m): the density (unless ``flutter.density``) and the speed of sound.
    source : str, optional
        The study file, named in an error.

    Returns
    -------
    xarray.Dataset
        Coordinates ``speed`` (m/s TAS) and ``flutter_mode`` (the tracked roots, in the
        order `flexloads.mode_tracking` follows them; both roots of a complex pair);
        ``flutter_damping`` (speed, flutter_mode): g = 2 Re λ / |Im λ| (units 1, positive
        unstable, NaN for a real root; `flexloads.stability.roots.flutter_g`),
        ``flutter_frequency`` (Hz) = |Im λ| / 2π, ``flutter_growth_rate`` Re λ (1/s),
        ``flutter_angular_frequency`` Im λ (rad/s, signed), ``flutter_undamped`` (speed;
        1 where a root is undamped: `flexloads.stability.roots.undamped_roots`);
        scalars ``flutter_speed`` (m/s; NaN when none in the range) and
        ``flutter_frequency_at_onset`` (Hz; NaN likewise). Restrained or clamped: the onset
        refined between speeds (`flexloads.stability.flutter.stability_sweep`, or p-k's
        root finding), ``flutter_density`` (kg/m³), and ``divergence_speed`` (m/s, NaN
        none; eigenvalues only) or ``flutter_converged`` (speed, flutter_mode; p-k: 1 where
        the matched point converged). Free aircraft
        (`flexloads.stability.free_aircraft.free_aircraft_sweep`): ``flutter_speed`` is the
        lowest speed of the sweep with an unstable root (not refined), its frequency that
        of the unstable root with the largest real part there (0 for a real root), and
        ``flutter_trimmed`` (speed; 1 where it trimmed, 0 where not: NaN roots there), the
        untrimmed speeds and reasons as attributes ``untrimmed_m_s``, ``untrimmed_reasons``.

    Raises
    ------
    flexloads.dynamics.trim.TrimError
        Free aircraft: when no speed of the sweep trims ("no trim at V1, V2 m/s (why)").
    ModelError
        Free aircraft with the LQR: weights that give no gain. Restrained or clamped: a
        sweep already unstable at its lowest speed (field ``case[NAME].flutter.speed_min``).
    """
    settings = case.flutter
    air = isa(altitude)
    speeds = settings.speeds(air.speed_of_sound)
    attrs: dict[str, Any] = {"model": model.aircraft.name, "altitude_m": altitude}
    if case.ea_offset is not None:
        attrs["ea_offset_m"] = case.ea_offset
    extra: dict[str, tuple]
    if settings.free:
        try:
            free = free_aircraft_sweep(model, speeds, altitude, closed_loop=settings.lqr,
                                       lqr_rigid=case.controller.q_rigid,
                                       lqr_controls=case.controller.r)  # fmt: skip
        except LQRError as exc:
            raise ModelError(source, f"case[{case.name}].controller", str(exc)) from None
        if len(free.failed) == len(speeds):  # good input, no answer anywhere
            listed = ", ".join(f"{V:g}" for V, _ in free.failed)
            raise TrimError(f"no trim at {listed} m/s ({free.failed[0][1]})")
        eigenvalues, onset = free.eigenvalues, free.unstable_from
        undamped_at = np.asarray(free.undamped_at, dtype=float)
        if free.failed:  # the gap: NaN rows in the data, the speeds and reasons here
            attrs["untrimmed_m_s"] = [V for V, _ in free.failed]
            attrs["untrimmed_reasons"] = " | ".join(f"{V:g} m/s: {why}" for V, why in free.failed)
        onset_frequency = math.nan
        if onset is not None:
            row = eigenvalues[int(np.argmin(np.abs(speeds - onset)))]
            live = row[unstable_roots(row, root_scale(row))]
            onset_frequency = float(abs(live[np.argmax(live.real)].imag) / (2 * np.pi))
        loop = "closed loop (LQR)" if settings.lqr else "open loop"
        attrs |= {"case": f"free aircraft trimmed at every speed, {loop}",
                  "control": "LQR" if settings.lqr else "open loop"}  # fmt: skip
        extra = {"flutter_trimmed": (("speed",), free.trimmed.astype(float),
                                     {"units": "1", "long_name": "1 where the aircraft trimmed "
                                      "at that speed, 0 where not (its roots NaN)"})}  # fmt: skip
    else:
        density = air_density(altitude, settings.density)
        where = (f"{settings.component} clamped at its root" if settings.component
                 else "restrained aircraft")  # fmt: skip
        matrices = aeroelastic_matrices(model, settings.component)
        extra = {"flutter_density": ((), density, {"units": "kg/m^3", "long_name": "air "
                                     "density of the sweep"})}  # fmt: skip
        try:
            if settings.method == "pk":
                # Theodorsen's strips on the structure's modes, each matched (pk_sweep).
                forces = strip_aerodynamics(model, settings.component)
                pk = pk_sweep(matrices.M, matrices.C, matrices.K, forces, speeds, density)
                eigenvalues, onset = pk.eigenvalues, pk.flutter_speed
                at_onset = pk.flutter_frequency_hz
                onset_frequency = math.nan if at_onset is None else float(at_onset)
                undamped_at = np.asarray(
                    [
                        V
                        for V, row in zip(speeds, eigenvalues, strict=True)
                        if undamped_roots(row, root_scale(row)).any()
                    ]
                )
                described = f"p-k sweep (Theodorsen strips) of the {where}"
                extra["flutter_converged"] = (
                    ("speed", "flutter_mode"),
                    pk.converged.astype(float),
                    {"units": "1", "long_name": "1 where the p-k matched point converged, else 0"},
                )
            else:
                sweep = stability_sweep(matrices, speeds, density)
                eigenvalues, onset = sweep.eigenvalues, sweep.flutter_speed
                undamped_at = sweep.undamped_at
                onset_frequency = (
                    math.nan if onset is None else float(sweep.flutter_frequency_hz or 0)
                )
                described = f"V-g sweep of the {where}"
                divergence = math.nan if sweep.divergence_speed is None else sweep.divergence_speed
                extra["divergence_speed"] = (
                    (),
                    divergence,
                    {
                        "units": "m/s",
                        "long_name": "lowest divergence speed (TAS; NaN: none in the range)",
                    },
                )
        except SweepStartsUnstableError as exc:
            raise ModelError(source, f"case[{case.name}].flutter.speed_min", exc.problem) from None
        attrs |= {"case": f"{described} at {density:.4f} kg/m^3", "control": "open loop",
                  "density_kg_m3": density, "flutter_method": settings.method}  # fmt: skip
    dims = ("speed", "flutter_mode")
    data = {
        "flutter_damping": (dims, flutter_g(eigenvalues),
                            {"units": "1", "long_name": "damping g = 2 Re(lambda)/|Im(lambda)| "
                             "of the root (V-g; positive unstable, NaN for a real root)"}),
        "flutter_frequency": (dims, np.abs(eigenvalues.imag) / (2 * np.pi),
                              {"units": "Hz", "long_name": "frequency |Im(lambda)|/(2 pi) of "
                               "the root (V-f)"}),
        "flutter_growth_rate": (dims, eigenvalues.real,
                                {"units": "1/s", "long_name": "real part of the root, "
                                 "positive unstable"}),
        "flutter_angular_frequency": (dims, eigenvalues.imag,
                                      {"units": "rad/s", "long_name": "imaginary part of the "
                                       "root (signed: the pair's two roots apart)"}),
        "flutter_undamped": (("speed",), np.isin(speeds, undamped_at).astype(float),
                             {"units": "1", "long_name": "1 where a root is undamped (neutral "
                              "within round-off, not flutter), else 0"}),
        "flutter_speed": ((), math.nan if onset is None else float(onset),
                          {"units": "m/s", "long_name": "flutter speed, TAS (NaN: none in "
                           "the range)"}),
        "flutter_frequency_at_onset": ((), onset_frequency,
                                       {"units": "Hz", "long_name": "frequency of the root "
                                        "turning unstable at flutter_speed (NaN: none)"}),
        **extra,
    }  # fmt: skip
    coords = {
        "speed": ("speed", speeds, {"units": "m/s", "long_name": "true airspeed of the sweep"}),
        "flutter_mode": ("flutter_mode", np.arange(eigenvalues.shape[1]),
                         {"units": "1", "long_name": "tracked root of the sweep"}),
    }  # fmt: skip
    return xr.Dataset(data, coords=coords, attrs=attrs)


def gust_of(
    case: Case, model: FlightModel, airspeed: float, altitude: float
) -> tuple[OneMinusCosineGust, str]:
    """A gust case's gust field, its front ahead of the aircraft, and its description.

    Parameters
    ----------
    case : Case
        A ``gust`` case.
    model : FlightModel
        The flight model (its strips place the gust front).
    airspeed : float
        True airspeed (m/s).
    altitude : float
        ISA altitude (m), for CS-25's design gust in EAS.

    Returns
    -------
    gust : OneMinusCosineGust
        The field: the amplitude and gradient given, one lasting ``duration`` s at the
        airspeed (4 s when neither is given), or CS-25.341(a)'s U_ds (EAS, turned to TAS).
    description : str
        One line on it.
    """
    settings = case.gust
    # Ahead of where the strips meet the gust: unsteady strips at their leading edge.
    return discrete_gust(settings.amplitude, front_ahead_of(gust_points(model)), airspeed,
                         altitude, gradient=settings.gradient,
                         duration=4.0 if settings.duration is None else settings.duration,
                         cs25=settings.cs25, fg=1.0 if settings.fg is None else settings.fg,
                         direction=settings.direction)  # fmt: skip


def run_study(study: StudyFile, progress: Progress | None = None) -> xr.Dataset:
    """Run every case of a study and gather them (`study_dataset`).

    Parameters
    ----------
    study : StudyFile
        The validated study (`flexloads.study.load_study`).
    progress : callable, optional
        ``progress(i, n, case_name, stage)`` as each stage of case i (from 1) of n starts,
        and with stage ``"done"`` when it ends. Each is also logged at INFO on this
        module's logger as ``[i/n] case_name: stage`` (no handler added here).

    Returns
    -------
    xarray.Dataset
        The results (`study_dataset`).
    """
    shared = Shared()
    results: dict[str, xr.Dataset] = {}
    n = len(study.cases)
    for i, case in enumerate(study.cases, start=1):

        def stage(name: str, i: int = i, case: Case = case) -> None:
            logger.info("[%d/%d] %s: %s", i, n, case.name, name)
            if progress is not None:
                progress(i, n, case.name, name)

        results[case.name] = run_case(case, study, shared, stage)
        stage("done")
    return study_dataset(study, results)


def _flat(prefix: str, value: Any, out: dict[str, Any]) -> None:
    # Nested settings as flat JSON values: tables joined by "_", None left out.
    if isinstance(value, dict):
        for key, item in value.items():
            _flat(f"{prefix}_{key}" if prefix else key, item, out)
    elif value is None:
        return
    elif isinstance(value, list | tuple):
        out[prefix] = list(value)
    else:
        out[prefix] = value


def _attribute(value: Any) -> Any:
    # A setting as a netCDF attribute: bools as 0/1, numbers' lists as arrays.
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, list):
        if all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
            return np.asarray(value, dtype=float)
        return ",".join(str(v) for v in value)
    return value


def case_settings(case: Case, study: StudyFile) -> dict[str, Any]:
    """Every setting of a case, flat, as a program reads it back from the results file.

    Parameters
    ----------
    case : Case
        The case.
    study : StudyFile
        Its study (the flight condition a case without its own takes).

    Returns
    -------
    dict
        JSON values: ``kind``, ``airspeed`` (m/s TAS), ``altitude`` (m), ``ea_offset``
        (m, where given), ``aerodynamics`` (where given; ``turbulence_admittance`` and
        ``flutter_method`` always with their kinds), ``controller_lqr`` (bool),
        ``controller_q_rigid``, ``controller_r`` (4 numbers), ``stations`` (names, where
        given), and by kind ``method``, ``time``, ``dt`` (s; the step used, given or not),
        ``gust_*`` or ``turbulence_*``, ``loads`` (the recovery methods) and with MAM
        ``retained``, ``flutter_*`` (flutter), and for a trim ``flight_path`` (deg),
        ``load_factor``, ``free`` and ``fix_<name>``; a key left at None is absent, and
        so is a CS-25 gust's unused ``gust_amplitude``.
        `case_from_settings` turns them back into the case.
    """
    data = case.model_dump(mode="json")
    data.pop("name")
    data["airspeed"], data["altitude"] = study.condition(case)
    if case.kind != "gust":
        for key in ("gust", "method", "time", "dt"):
            data.pop(key)
    else:
        data["dt"] = case.gust_time_step(data["airspeed"])  # the step used, given or not
        if case.gust.cs25:
            data["gust"].pop("amplitude")  # U_ds is CS-25's: the amplitude is not used
    if case.kind != "turbulence":
        data.pop("turbulence")
    if case.kind != "flutter":
        data.pop("flutter")
    else:
        data.pop("airspeed")  # swept
        if not case.flutter.lqr:
            data.pop("controller")  # its weights unused; refused when given
        else:
            data["controller"].pop("lqr")  # flutter.lqr closes the loop
    if case.kind != "trim":
        for key in ("flight_path", "load_factor", "free", "fix"):
            data.pop(key)
    if case.kind not in ("gust", "turbulence"):
        data.pop("loads")
    if case.kind not in ("gust", "turbulence") or "mam" not in case.loads:
        data.pop("retained")  # only MAM reads it: given without it, a study is refused
    out: dict[str, Any] = {}
    _flat("", data, out)
    return out


def case_from_settings(name: str, stored: dict[str, Any]) -> dict[str, Any]:
    """A case's ``[[case]]`` table rebuilt from its flat settings (`case_settings`).

    Parameters
    ----------
    name : str
        The case's name.
    stored : dict
        Its settings as a results file stores them (``settings(dataset)[name]``).

    Returns
    -------
    dict
        The table, nested as a study file writes it (``controller``, ``gust``,
        ``turbulence`` sub-tables), for `flexloads.study.schema.study_from_document`.
    """
    table: dict[str, Any] = {"name": name}
    for key, value in stored.items():
        group, _, rest = key.partition("_")
        if group in ("controller", "gust", "turbulence", "flutter", "fix") and rest:
            table.setdefault(group, {})[rest] = value
        else:
            table[key] = value
    return table


def study_from_results(dataset: xr.Dataset, folder: str | Path) -> StudyFile:
    """The study a results Dataset was made by, from what the file stores alone.

    The model file's text (``model_file``) is written to ``FOLDER/<model name>.toml``,
    and every case is rebuilt from its stored settings (``settings_json``), so that the
    study runs again without the original files.

    Parameters
    ----------
    dataset : xarray.Dataset
        A study's results (`open_results`).
    folder : str or Path
        Where the model file is written (made if missing).

    Returns
    -------
    StudyFile
        The study: its cases in the stored order, each with its stored settings.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    model = folder / f"{dataset.attrs['model_name']}.toml"
    model.write_text(dataset.attrs["model_file"], encoding="utf-8")
    every = settings(dataset)
    document = {
        "name": dataset.attrs["study_name"],
        "description": dataset.attrs.get("study_description", ""),
        "model": model.name,
        "case": [case_from_settings(n, every[n]) for n in dataset.attrs["cases"].split(",")],
    }
    source = f"{dataset.attrs['study_name']} (stored settings)"
    return study_from_document(document, dataset.attrs["study_file"], source, folder)


def _stackable(datasets: list[xr.Dataset]) -> bool:
    # One case dimension when every case has the same variables on the same dimensions
    # and the same coordinates apart from time (times may differ in length: same step).
    first = datasets[0]
    for other in datasets[1:]:
        if set(first.data_vars) != set(other.data_vars):
            return False
        if any(first[v].dims != other[v].dims for v in first.data_vars):
            return False
        for name in set(first.coords) | set(other.coords):
            if name == "time":
                continue
            if name not in first.coords or name not in other.coords:
                return False
            if not first[name].equals(other[name]):
                return False
        if "time" in first.dims:
            a, b = first.time.values, other.time.values
            short = min(a.size, b.size)
            if not np.array_equal(a[:short], b[:short]):
                return False
    return True


def _units_coordinates_renamed(data: xr.Dataset, renames: dict[Any, str]) -> xr.Dataset:
    # A variable's units_coordinate names a coordinate: renamed with it (CF-style units of
    # each element, flexloads.results.cf_problems).
    data = data.copy(deep=False)  # new Variable objects: the caller's attrs stay as they are
    for variable in data.variables.values():
        named = variable.attrs.get("units_coordinate")
        if named in renames:
            variable.attrs = {**variable.attrs, "units_coordinate": renames[named]}
    return data


def study_dataset(study: StudyFile, results: dict[str, xr.Dataset]) -> xr.Dataset:
    """One Dataset of a study's cases, with its provenance.

    Parameters
    ----------
    study : StudyFile
        The study.
    results : dict of str to xarray.Dataset
        Each case's Dataset (`run_case`), by case name, in the study's order.

    Returns
    -------
    xarray.Dataset
        ``layout = "case"``: when every case has the same variables on the same
        dimensions and coordinates (times of the same step, of any length), they are
        stacked along a ``case`` dimension, NaN past the end of a shorter case's time.
        ``layout = "prefixed"``: otherwise every variable, dimension and coordinate of a
        case is named ``<case>__<name>`` (a ``units_coordinate`` attribute too). Attributes:
        ``title``,
        ``history``, ``flexloads_version``, ``study_name``, ``study_file`` (its text),
        ``model_file`` (the model's text), ``model_sha256``, ``cases`` (comma-separated),
        ``settings_json`` (every case's settings as JSON) and each setting as
        ``<case>__<key>`` (`case_settings`), with ``<case>__description``,
        ``<case>__control``, ``<case>__method`` and (a gust whose step was noted,
        `run_case`) ``<case>__time_step_note``, (an unstable gust without station loads)
        ``<case>__unstable_note``, from the case's own Dataset.
    """
    names = list(results)
    datasets = [results[name] for name in names]
    attrs: dict[str, Any] = {}
    settings = {}
    for case in study.cases:
        if case.name not in results:
            continue
        one = case_settings(case, study)
        settings[case.name] = one
        for key, value in one.items():
            attrs[f"{case.name}{SEPARATOR}{key}"] = _attribute(value)
        own = results[case.name].attrs
        kept = (("case", "description"), ("control", "control"), ("method", "method"),
                ("time_step_note", "time_step_note"),
                ("unstable_note", "unstable_note"))  # fmt: skip
        for key, target in kept:
            if key in own:
                attrs[f"{case.name}{SEPARATOR}{target}"] = str(own[key])
    bare = [d.drop_attrs(deep=False) for d in datasets]
    if _stackable(bare):
        # "drop_conflicts": the variables keep their units (the Datasets' own attrs are gone)
        combined = xr.concat(bare, dim="case", join="outer", data_vars="all",
                             coords="minimal", compat="equals", combine_attrs="drop_conflicts",
                             ).assign_coords(case=list(names))  # fmt: skip
        layout = "case"
    else:
        parts = []
        for name, data in zip(names, bare, strict=True):
            renames = {k: f"{name}{SEPARATOR}{k}" for k in (*data.variables, *data.dims)}
            parts.append(_units_coordinates_renamed(data.rename(renames), renames))
        combined = xr.merge(parts, compat="no_conflicts", combine_attrs="drop_conflicts")
        layout = "prefixed"
    now = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    combined.attrs = {
        # No Conventions here: flexloads.results.write_netcdf sets it, and only when every
        # variable has a long_name and a parseable unit (its cf_problems finds nothing).
        "title": f"flexloads study {study.name}",
        "history": f"{now} flexloads {__version__}: flexloads run {study.source}",
        "source": f"flexloads {__version__}",
        "flexloads_version": __version__,
        "layout": layout,
        "study_name": study.name,
        "study_description": study.study.description,
        "study_file": study.text,
        "study_source": study.source,
        "model_name": study.aircraft.name,
        "model_path": str(study.model_path),
        "model_file": study.model_text,
        "model_sha256": study.model_sha256,
        "cases": ",".join(names),
        "settings_json": json.dumps(settings),
        **attrs,
    }
    return combined


def write_results(dataset: xr.Dataset, folder: str | Path) -> Path:
    """Write a study's Dataset to ``FOLDER/<study name>.nc``, atomically.

    Parameters
    ----------
    dataset : xarray.Dataset
        `study_dataset`'s result.
    folder : str or Path
        The folder (made if missing).

    Returns
    -------
    Path
        The file written.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    return write_netcdf(dataset, folder / f"{dataset.attrs['study_name']}.nc")


def settings(dataset: xr.Dataset) -> dict[str, dict[str, Any]]:
    """Each case's settings (`case_settings`) as stored in a results Dataset.

    Parameters
    ----------
    dataset : xarray.Dataset
        A study's results.

    Returns
    -------
    dict of str to dict
        Case name to its settings.
    """
    return json.loads(dataset.attrs["settings_json"])


def case_view(dataset: xr.Dataset, name: str) -> xr.Dataset:
    """One case of a results Dataset, in either layout, with its own variable names.

    Parameters
    ----------
    dataset : xarray.Dataset
        A study's results.
    name : str
        A case's name.

    Returns
    -------
    xarray.Dataset
        That case's variables; in the ``case`` layout, times past its own end dropped.
    """
    if dataset.attrs.get("layout") == "case":
        one = dataset.sel(case=name, drop=True)
        if "time" in one.dims:
            stored = settings(dataset)[name]
            end = float(stored.get("time", math.inf))
            if "dt" in stored:  # the span's whole steps (run_case): its last sample
                end = float(stored["dt"]) * math.ceil(end / float(stored["dt"]) - 1e-9)
            one = one.sel(time=one.time <= end * (1 + 1e-12))
        return one
    prefix = f"{name}{SEPARATOR}"
    kept = [k for k in dataset.variables if str(k).startswith(prefix)]
    one = dataset[kept]
    renames = {k: str(k)[len(prefix) :] for k in (*one.variables, *one.dims)}
    return _units_coordinates_renamed(one.rename(renames), renames)


def summary(dataset: xr.Dataset) -> list[dict[str, Any]]:
    """Per case: trim pitch, elevator and throttle, peak wing-root bending, tip deflection.

    Parameters
    ----------
    dataset : xarray.Dataset
        A study's results.

    Returns
    -------
    list of dict
        ``case``, ``kind``, ``pitch_deg``, ``elevator_deg``, ``throttle``,
        ``wing_root_bending_Nm`` (the largest |total| bending at the first ``*wing@root``
        station over time; the 1-g value for a trim case; NaN without one) and
        ``tip_deflection_m`` (the largest |incremental| tip deflection of the first
        component named ``*wing``; NaN for a trim or turbulence case).
    """
    rows = []
    every = settings(dataset)
    for name in dataset.attrs["cases"].split(","):
        one = case_view(dataset, name)
        row: dict[str, Any] = {"case": name, "kind": every[name]["kind"]}
        for key, var in (("pitch_deg", "trim_pitch"), ("elevator_deg", "trim_elevator"),
                         ("throttle", "trim_throttle")):  # fmt: skip
            row[key] = float(one[var]) if var in one else math.nan
        row["wing_root_bending_Nm"] = math.nan
        row["tip_deflection_m"] = math.nan
        if "station" in one.coords:
            roots = [str(s) for s in one.station.values if str(s).endswith("wing@root")]
            source = "load_total" if "load_total" in one else "load_1g"
            if roots and source in one:
                bending = one[source].sel(station=roots[0], load="bending")
                row["wing_root_bending_Nm"] = float(np.nanmax(np.abs(bending.values)))
        if "tip_deflection" in one and "component" in one.coords:
            wings = [str(c) for c in one.component.values if str(c).endswith("wing")]
            if wings:
                values = one["tip_deflection"].sel(component=wings[0]).values
                row["tip_deflection_m"] = float(np.nanmax(np.abs(values)))
        rows.append(row)
    return rows
