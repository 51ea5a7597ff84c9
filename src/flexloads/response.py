"""Response cases: a trimmed, linearized aircraft through a discrete gust or turbulence.

The step of the pipeline after linearization: one case in, one labelled Dataset out.

- `fly_gust`: the time histories of the first-order response to a discrete gust, by one of
  the three solution procedures (the direct linear system, the paper's two-step one, the
  nonlinear equations), with or without the LQR.
- `turbulence_dataset`: continuous turbulence in the frequency domain (CS-25.341(b)): the
  PSD, Ā and N₀ of every named output (`flexloads.outputs`) and the design increments
  U_σ·Ā.
- `peak_responses` and `control_limit_report`: what a loads engineer reads first.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from flexloads.dynamics.eom import FlightModel
from flexloads.dynamics.gust_inputs import strip_delays_along_path, strip_gust_inputs
from flexloads.dynamics.linearize import LinearModel
from flexloads.dynamics.trim import TrimResult
from flexloads.gust import VON_KARMAN_SCALE, OneMinusCosineGust
from flexloads.loads.linear import LOAD_METHODS, RETAINED_DEFAULT
from flexloads.model.schema import Aircraft
from flexloads.outputs import (
    STATION_LOADS,
    StationLoadOutputs,
    output_histories,
    response_outputs,
    station_load_outputs,
)
from flexloads.results import gust_response_dataset, output_variables, station_coordinates
from flexloads.simulate import simulate_linear, simulate_nonlinear, simulate_two_step
from flexloads.spectral import turbulence_response
from flexloads.stability.roots import root_scale, undamped_roots, unstable_roots

if TYPE_CHECKING:
    from flexloads.loads.stations import MonitoringStation

Method = Literal["direct", "paper", "nonlinear"]


class UnstableCaseError(ValueError):
    """The linear system of a frequency-domain case has a root in the right half-plane."""


def growing_root(closed: NDArray[np.float64]) -> complex | None:
    """The fastest-growing root of a loop, by the one criterion, or None when none grows.

    `flexloads.stability.roots.unstable_roots` at `root_scale`: a root whose real part is
    within round-off of zero (the free aircraft's position and heading, exactly 0) is
    neutral, not growing.

    Parameters
    ----------
    closed : ndarray, shape (n, n)
        The loop's state matrix (1/s): A open loop, A − B G closed.

    Returns
    -------
    complex or None
        The unstable root of largest real part (1/s).
    """
    roots = np.linalg.eigvals(closed).astype(np.complex128)
    growing = roots[unstable_roots(roots, root_scale(roots))]
    return None if not growing.size else complex(growing[np.argmax(growing.real)])


def unbounded_gust_problem(closed: NDArray[np.float64], open_loop: bool,
                           what: str = "the gust loads") -> str | None:  # fmt: skip
    """Why a loop's discrete-gust loads have no bound, or None when none of its roots grows.

    Parameters
    ----------
    closed : ndarray, shape (n, n)
        The loop's state matrix (1/s).
    open_loop : bool
        Whether it is the open loop (for the words).
    what : str, optional
        What grows, for the words.

    Returns
    -------
    str or None
        ``the open loop is unstable (root +8.359 ± 11.81i 1/s): the gust loads would grow
        without bound``.
    """
    worst = growing_root(closed)
    if worst is None:
        return None
    loop = "open" if open_loop else "closed"
    return (f"the {loop} loop is unstable (root {worst.real:+.4g} ± {abs(worst.imag):.4g}i "
            f"1/s): {what} would grow without bound")  # fmt: skip


METHODS: tuple[str, ...] = ("direct", "paper", "nonlinear")
PEAK_NAMES = ("pitch", "roll", "pitch_rate", "roll_rate", "elevator", "aileron", "rudder",
              "throttle")  # fmt: skip
# Nonlinear integration tolerances of the gust cases (relative, absolute).
NONLINEAR_RTOL, NONLINEAR_ATOL = 1e-6, 1e-8


def fly_gust(
    model: FlightModel,
    trim: TrimResult,
    linear: LinearModel,
    gust: OneMinusCosineGust,
    times: NDArray[np.float64],
    method: Method = "direct",
    gain: NDArray[np.float64] | None = None,
    attrs: dict[str, Any] | None = None,
    stations: Sequence[MonitoringStation] | None = None,
    load_method: str = "sfm",
    load_retained: int = RETAINED_DEFAULT,
    load_outputs: StationLoadOutputs | Sequence[StationLoadOutputs] | None = None,
) -> xr.Dataset:
    """First-order response of the trimmed aircraft to a discrete gust.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    trim : TrimResult
        The trimmed state.
    linear : LinearModel
        Its linearization.
    gust : OneMinusCosineGust
        The gust field (vertical or lateral).
    times : ndarray, shape (k,)
        Equally spaced sample times from 0 (s).
    method : {"direct", "paper", "nonlinear"}
        ``direct``: the linear coupled system with the gust as input, exact ZOH;
        ``paper``: Eqs. (15)-(20), zero-order rigid response then the first order;
        ``nonlinear``: the full equations, Radau (rtol 1e-6, atol 1e-8).
    gain : ndarray, shape (4, 12 + 2n), optional
        LQR gain G, u = −G δx (in the paper's procedure on the first order only);
        default open loop.
    attrs : dict, optional
        Case description stored with the result.
    stations : sequence of MonitoringStation, optional
        Monitoring stations (`flexloads.loads.stations`) whose loads the result carries.
    load_method : {"sfm", "mdm", "mam"}, optional
        How the station loads are recovered (docs/loads.md, "Choosing a method"):
        summation of forces, mode displacement or mode acceleration.
    load_retained : int, optional
        MAM: the number of retained elastic aircraft shape functions (default 18).
    load_outputs : StationLoadOutputs or sequence of them, optional
        The stations' load rows already built about this trim and linearization
        (`flexloads.outputs.station_load_outputs`), used instead of `stations`,
        `load_method` and `load_retained`: cases about one trim share them (~1 s each).
        Several (one per recovery method, the same stations): one simulation carries
        every method's rows (`load_variables`).

    Returns
    -------
    xarray.Dataset
        `flexloads.results.gust_response_dataset`'s variables, of the total response; with
        ``method="paper"`` also ``<name>_zero_order`` and ``<name>_first_order`` for pitch,
        roll, their rates, the plunge velocity and the tip deflections and twists. With
        `stations`: ``load_1g`` (station, load), ``load_incremental`` and ``load_total``
        = 1-g + incremental (time, station, load), in N or N m (the ``units`` coordinate
        along ``load``; NaN for a load the component does not have). The increments are
        the linear output rows y = C δx + D δu + F w for ``direct`` and ``paper``, and
        the method on the nonlinear history itself, minus the 1-g loads, for
        ``nonlinear``; the three ``load_*`` variables carry a ``method`` attribute (``sfm``,
        ``mdm`` or ``mam``) and the 1-g loads are the method's own. With several
        `load_outputs`, those three are the first's, and ``load_1g_by_method``
        (load_method, station, load) and ``load_incremental_by_method`` (load_method,
        time, station, load) hold every method's, coordinate ``load_method`` (their names,
        in the given order); a method's total is the sum of the two (not stored: at the
        paper study's 8 s it would be a third of the results file).
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if load_method not in LOAD_METHODS:
        raise ValueError(f"load method must be one of {LOAD_METHODS}, got {load_method!r}")
    times = np.asarray(times, dtype=float)
    dt = float(times[1] - times[0])
    G = np.zeros((4, linear.state_size)) if gain is None else np.asarray(gain, dtype=float)
    closed = linear.A - linear.B @ G
    lateral = gust.direction == "lateral"
    if method == "direct":
        w = strip_gust_inputs(model, trim, gust, times + dt / 2)
        perturbation = simulate_linear(closed, linear.E_lateral if lateral else linear.E, w, dt)
        seen = perturbation
    elif method == "paper":
        if lateral:
            raise ValueError("the paper's procedure is for vertical gusts: use direct or nonlinear")
        two = simulate_two_step(model, trim, linear, gust, times, gain=G)
        perturbation = two.total
        seen = two.first_order  # u⁽¹⁾ = −G x⁽¹⁾ (Eq. (16))
    else:
        solution = simulate_nonlinear(
            model, linear.x0, linear.u0, trim.density, times, wind=gust, jacobian=closed,
            gain=None if gain is None else G, drift=linear.drift, rtol=NONLINEAR_RTOL,
            atol=NONLINEAR_ATOL,
        )  # fmt: skip
        perturbation = solution.states - linear.x0 - np.outer(times, linear.drift)
        seen = perturbation
    controls = -seen @ G.T
    w = strip_gust_inputs(model, trim, gust, times)
    vertical, sideways = (None, w) if lateral else (w, None)
    case = {"method": method, "control": "open loop" if gain is None else "LQR"}
    case.update(attrs or {})
    n = model.n_elastic
    names = model.structure.coordinate_names[6:]
    monitors = _monitors(model, trim, linear, stations, load_method, load_retained,
                         load_outputs)  # fmt: skip
    # Nonlinear: the loads come from the method on the solution, not from the linear rows.
    extra: tuple = ()
    if method != "nonlinear":
        extra = tuple(o for monitored in monitors for o in monitored.outputs)
    outputs = output_histories(model, linear.x0, perturbation, controls, vertical, sideways,
                               exact=method == "nonlinear", extra=extra)  # fmt: skip
    dataset = gust_response_dataset(times, outputs, perturbation[:, 6 : 6 + n], names, w[:, 0],
                                    case)  # fmt: skip
    if monitors:
        increments = []
        start = len(outputs.names) - len(extra)  # each method's rows, in order, after these
        for monitored in monitors:
            if method == "nonlinear":
                full_controls = linear.u0 + controls
                exact = monitored.history(times, solution.states, full_controls, trim.density,
                                          gust)  # fmt: skip
                increments.append(monitored.arrange(exact, monitored.sfm_index) - monitored.one_g)
            else:
                count = len(monitored.outputs)
                rows = outputs.values[:, start : start + count]
                increments.append(monitored.arrange(rows, monitored.index))
                start += count
        first = monitors[0]
        dataset = dataset.assign_coords(
            station_coordinates(first.stations, STATION_LOADS, first.units)
        ).assign(_gust_load_variables(monitors, increments, method))
    if method == "paper":
        # The two orders apart, as the paper plots them: the zero-order rigid plunge and pitch
        # rates (Figs. 8-9), the first-order angles (Fig. 10) and tip motions (Figs. 12-14).
        # The gust enters the zero order (Eq. (15)); the controls the first (Eq. (16)).
        parts = {"zero_order": (two.zero_order, np.zeros_like(controls), vertical),
                 "first_order": (two.first_order, controls, None)}  # fmt: skip
        kept = ("pitch", "roll", "pitch_rate", "roll_rate", "plunge_velocity", "tip_deflection",
                "tip_twist")  # fmt: skip
        for order, (states, inputs, gust_part) in parts.items():
            values = output_histories(model, linear.x0, states, inputs, gust_part)
            variables, _ = output_variables(values)
            for name in kept:
                dims, data, variable_attrs = variables[name]
                labelled = variable_attrs | {"order": order.replace("_", " ")}
                dataset[f"{name}_{order}"] = (dims, data, labelled)
    return dataset


def _monitors(
    model: FlightModel,
    trim: TrimResult,
    linear: LinearModel,
    stations: Sequence[MonitoringStation] | None,
    load_method: str,
    load_retained: int,
    load_outputs: StationLoadOutputs | Sequence[StationLoadOutputs] | None,
) -> tuple[StationLoadOutputs, ...]:
    # The load rows a case carries: those given (one or several methods), else built.
    if isinstance(load_outputs, StationLoadOutputs):
        return (load_outputs,)
    if load_outputs is not None:
        monitors = tuple(load_outputs)
        if not monitors:
            raise ValueError("load_outputs: give at least one, or None")
        first = monitors[0]
        for other in monitors[1:]:
            if [s.name for s in other.stations] != [s.name for s in first.stations]:
                raise ValueError("load_outputs: every method's rows must be at the same stations")
        methods = [m.method for m in monitors]
        if len(set(methods)) != len(methods):
            raise ValueError(f"load_outputs: a method repeated in {methods}")
        return monitors
    if stations is None:
        return ()
    return (station_load_outputs(model, trim, linear, stations, load_method, load_retained),)


def load_variables(
    per_method: list[dict[str, tuple]],
    methods: Sequence[str],
    unstacked: Collection[str] = (),
) -> dict[str, tuple]:
    """The station-load variables of one or several recovery methods, as a Dataset takes them.

    Parameters
    ----------
    per_method : list of dict
        Per method (in `methods`' order), its variables ``name: (dims, values, attrs)``,
        the same names and dimensions for every method; each ``attrs`` has a ``long_name``.
    methods : sequence of str
        The methods' names (``sfm``, ``mdm``, ``mam``).
    unstacked : collection of str, optional
        Names kept as the first method's only, with no ``<name>_by_method`` (a sum of
        others that would only make the file larger).

    Returns
    -------
    dict
        The first method's variables under their own names; with more than one method,
        also ``<name>_by_method`` over a leading ``load_method`` dimension (every method's
        values, in order) for each name not in `unstacked`, and the ``load_method``
        coordinate.
    """
    first = dict(per_method[0])
    if len(per_method) < 2:
        return first
    out = dict(first)
    for name, (dims, _, attrs) in first.items():
        if name in unstacked:
            continue
        every = np.stack([np.asarray(one[name][1], dtype=float) for one in per_method])
        labelled = {k: v for k, v in attrs.items() if k not in ("method", "description")}
        labelled["long_name"] = f"{attrs['long_name']}, by each method along load_method"
        out[f"{name}_by_method"] = (("load_method", *dims), every, labelled)
    out["load_method"] = ("load_method", list(methods),
                          {"long_name": "load recovery method (docs/loads.md)"})  # fmt: skip
    return out


def _gust_load_variables(
    monitors: tuple[StationLoadOutputs, ...],
    increments: list[NDArray[np.float64]],
    method: str,
) -> dict[str, tuple]:
    # load_1g, load_incremental and load_total of a gust Dataset, per method.
    units = "N or N m, by load (the units coordinate)"
    per_method = []
    for monitored, incremental in zip(monitors, increments, strict=True):
        by = monitored.method.upper()
        source = (f"{by} on the nonlinear history, minus load_1g" if method == "nonlinear"
                  else f"linear output rows C dx + D du + F w by {by}")  # fmt: skip
        source = f"increment about the trim: {source}"
        attrs = {"units": units, "method": monitored.method}
        per_method.append({
            "load_1g": (("station", "load"), monitored.one_g,
                        attrs | {"long_name": "station load in 1-g trim",
                                 "description": f"trim loads by {by} (docs/loads.md)"}),
            "load_incremental": (("time", "station", "load"), incremental,
                                 attrs | {"long_name": "station load increment about the trim",
                                          "description": source}),
            "load_total": (("time", "station", "load"), monitored.one_g + incremental,
                           attrs | {"long_name": "station load, trim plus increment",
                                    "description": "load_1g + load_incremental"}),
        })  # fmt: skip
    # load_total = load_1g + load_incremental: by method, the sum of the two stored ones.
    return load_variables(per_method, [m.method for m in monitors], unstacked=("load_total",))


def peak_responses(dataset: xr.Dataset) -> dict[str, Any]:
    """Largest absolute first-order responses of a gust case.

    Parameters
    ----------
    dataset : xarray.Dataset
        A `fly_gust` result.

    Returns
    -------
    dict
        ``peaks``: pitch, roll (deg), their rates (deg/s), controls (deg, throttle -), and
        for the paper's procedure the first-order pitch and roll (deg) apart;
        ``tips``: per component the peak tip deflection (m) and twist (deg).
    """
    names = list(PEAK_NAMES)
    if "pitch_first_order" in dataset:  # the paper's procedure: its Fig. 10 quantities too
        names += ["pitch_first_order", "roll_first_order"]
    peaks = {name: float(np.abs(dataset[name]).max()) for name in names}
    tips = {
        str(c): {
            "deflection_m": float(np.abs(dataset.tip_deflection.sel(component=c)).max()),
            "twist_deg": float(np.abs(dataset.tip_twist.sel(component=c)).max()),
        }
        for c in dataset.component.values
    }
    return {"peaks": peaks, "tips": tips}


def control_limit_report(
    aircraft: Aircraft, dataset: xr.Dataset, trim_deflections: dict[str, float] | None = None
) -> dict[str, Any]:
    """Control deflections and rates of a gust case against the surfaces' limits.

    Parameters
    ----------
    aircraft : Aircraft
        The model (each control's ``limit_deg`` and ``rate_limit_deg_s``).
    dataset : xarray.Dataset
        A `fly_gust` result: the deflections the controller asks for, about the trim.
    trim_deflections : dict of str to float, optional
        The trim's own deflections (deg) by control name (`TrimResult.values`); the limit
        applies to trim plus perturbation. Default zero.

    Returns
    -------
    dict
        Per control: ``peak_deg`` (of the perturbation), ``total_peak_deg`` (trim plus
        perturbation, the one the limit applies to), ``limit_deg``, ``peak_rate_deg_s``,
        ``rate_limit_deg_s`` and ``exceeded``.
    """
    times = dataset.time.values
    trim_deflections = trim_deflections or {}
    out: dict[str, dict[str, Any]] = {}
    for control in aircraft.controls:
        deflection = dataset[control.name].values
        total = float(trim_deflections.get(control.name, 0.0)) + deflection
        rate = np.abs(np.gradient(deflection, times)) if len(times) > 1 else np.zeros(1)
        peak, peak_rate = float(np.abs(deflection).max()), float(rate.max())
        total_peak = float(np.abs(total).max())
        out[control.name] = {
            "peak_deg": peak,
            "total_peak_deg": total_peak,
            "limit_deg": control.limit_deg,
            "peak_rate_deg_s": peak_rate,
            "rate_limit_deg_s": control.rate_limit_deg_s,
            "exceeded": total_peak > control.limit_deg or peak_rate > control.rate_limit_deg_s,
        }
    return out


def turbulence_dataset(
    model: FlightModel,
    trim: TrimResult,
    linear: LinearModel,
    intensity: float,
    gain: NDArray[np.float64] | None = None,
    direction: Literal["vertical", "lateral"] = "vertical",
    omega: NDArray[np.float64] | None = None,
    scale: float = VON_KARMAN_SCALE,
    attrs: dict[str, Any] | None = None,
    stations: Sequence[MonitoringStation] | None = None,
    load_method: str = "sfm",
    load_retained: int = RETAINED_DEFAULT,
    load_outputs: StationLoadOutputs | Sequence[StationLoadOutputs] | None = None,
    gust_admittance: Literal["quasi_steady", "sears"] = "quasi_steady",
) -> xr.Dataset:
    """Continuous-turbulence response of every named output (CS-25.341(b)).

    A von Kármán field frozen in space, reaching each strip at its own time; the
    frequency response of `response_outputs` about the trim, open or closed loop.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    trim : TrimResult
        The trimmed state.
    linear : LinearModel
        Its linearization.
    intensity : float
        U_σ, the design turbulence intensity (m/s TAS), e.g.
        `flexloads.gust.continuous_turbulence_intensity`.
    gain : ndarray, shape (4, 12 + 2n), optional
        LQR gain; default open loop (then the controls are not among the outputs).
    direction : {"vertical", "lateral"}
        Turbulence component.
    omega : ndarray, optional
        Frequencies (rad/s); default `flexloads.spectral.turbulence_response`'s grid.
    scale : float, optional
        Scale of turbulence L (m), 762 m in CS-25.
    attrs : dict, optional
        Case description stored with the result.
    stations : sequence of MonitoringStation, optional
        Monitoring stations (`flexloads.loads.stations`) whose loads the result carries.
    load_method : {"sfm", "mdm", "mam"}, optional
        How the station loads are recovered (docs/loads.md, "Choosing a method"); the
        ``load_*`` variables carry it as their ``method`` attribute.
    load_retained : int, optional
        MAM: the number of retained elastic aircraft shape functions (default 18).
    load_outputs : StationLoadOutputs or sequence of them, optional
        The stations' load rows already built about this trim and linearization
        (`flexloads.outputs.station_load_outputs`), used instead of `stations`,
        `load_method` and `load_retained`: cases about one trim share them (~1 s each).
        Several (one per recovery method, the same stations): one frequency response
        carries every method's rows.
    gust_admittance : {"quasi_steady", "sears"}, optional
        Each strip's lift per unit gust over frequency: 1, or Sears' S(k) at its quarter
        chord, k = ωb/V with b its semichord (`flexloads.spectral.turbulence_response`,
        docs/pk-flutter.md). Stored as the attribute ``gust_admittance``.

    Raises
    ------
    UnstableCaseError
        If the (open or closed loop) system has a root with a positive or zero real part
        (unstable or undamped, `flexloads.stability.roots.unstable_roots` and
        `undamped_roots`). Zero roots (`neutral_roots`: position, heading) are allowed:
        they do not enter the outputs.

    Returns
    -------
    xarray.Dataset
        ``psd`` (output, omega) per unit σ_w², ``A_bar`` (output per m/s), ``N0`` (Hz) and
        ``design_increment`` = U_σ·Ā (output units), with an ``units`` coordinate on the
        outputs. With `stations`, over (station, load) (coordinate ``load_units``: N or
        N m; NaN for a load the component does not have): ``load_1g``, ``load_psd``
        (omega, station, load), ``load_A_bar`` (per m/s), ``load_N0`` (Hz),
        ``load_design_increment`` = U_σ·Ā and ``load_design`` (bound, station, load) =
        load_1g ± U_σ·Ā, ``bound`` = ("upper", "lower"). With several `load_outputs`
        these are the first method's, and each also as ``<name>_by_method`` over a
        leading ``load_method`` dimension (`load_variables`).
    """
    if not (np.isfinite(intensity) and intensity > 0):
        raise ValueError(f"turbulence intensity must be positive, got {intensity}")
    if direction not in ("vertical", "lateral"):
        raise ValueError(f"direction must be vertical or lateral, got {direction!r}")
    if load_method not in LOAD_METHODS:
        raise ValueError(f"load method must be one of {LOAD_METHODS}, got {load_method!r}")
    monitors = _monitors(model, trim, linear, stations, load_method, load_retained,
                         load_outputs)  # fmt: skip
    extra = tuple(o for monitored in monitors for o in monitored.outputs)
    outputs = response_outputs(model, linear, gain, extra=extra)
    named = len(outputs.names) - len(extra)  # the registry's; then the station loads
    closed = linear.A if gain is None else linear.A - linear.B @ gain
    roots = np.linalg.eigvals(closed).astype(np.complex128)  # real roots give a real array
    # Neutral roots (position, heading: |λ| ≈ 0, as in the stability sweeps) do not enter
    # the outputs; every other root must be damped, or its spectrum is unbounded.
    # Not `scale`: that name is the turbulence scale length L of this function's arguments.
    root_size = root_scale(roots)
    unstable = unstable_roots(roots, root_size)
    undamped = roots[unstable | undamped_roots(roots, root_size)]
    if undamped.size:
        worst = undamped[np.argmax(undamped.real)]
        loop = "open" if gain is None else "closed"
        root = f"{worst.real:+.4g} ± {abs(worst.imag):.4g}i 1/s"
        state = "unstable" if unstable.any() else "undamped"
        raise UnstableCaseError(f"the {loop} loop is {state}: root {root}")
    airspeed = float(np.linalg.norm(trim.V[:3]))
    delays = strip_delays_along_path(model, trim)
    E = linear.E_lateral if direction == "lateral" else linear.E
    F = outputs.F_lateral if direction == "lateral" else outputs.F
    result = turbulence_response(closed, E, outputs.C, delays, airspeed, omega=omega,
                                 scale=scale, F=F, gust_admittance=gust_admittance,
                                 semichords=model.strips.chord / 2)  # fmt: skip
    case = {"direction": direction, "control": "open loop" if gain is None else "LQR",
            "gust_admittance": gust_admittance,
            "intensity_m_s": float(intensity), "scale_m": float(scale),
            "airspeed_m_s": airspeed}  # fmt: skip
    case.update(attrs or {})
    units = list(outputs.units[:named])
    coords = {"output": ("output", list(outputs.names[:named])),
              "units": ("output", units, {"long_name": "unit of each output"}),
              "A_bar_units": ("output", [unit_product(u, 1, PER_GUST_VELOCITY) for u in units],
                              {"long_name": "unit of A_bar of each output"}),
              "psd_units": ("output", [unit_product(u, 2, PSD_PER_SIGMA_SQUARED)
                                       for u in units],
                            {"long_name": "unit of the psd of each output"}),
              "omega": ("omega", result.omega, {"units": "rad/s",
                                                "long_name": "angular frequency"})}  # fmt: skip
    data = {
        "psd": (
            ("omega", "output"),
            result.psd[:, :named],
            {"units": "the output's squared per rad/s, per (m/s)² of sigma_w²",
             "units_coordinate": "psd_units",
             "long_name": "power spectral density of the output per unit sigma_w^2"},
        ),
        "A_bar": (
            ("output",),
            result.A_bar[:named],
            {"units": "the output's (units coordinate) per m/s", "units_coordinate": "A_bar_units",
             "long_name": "A-bar of the output (CS-25.341(b))"},
        ),
        "N0": (("output",), result.N0[:named], {"units": "Hz"}),
        "N0_tail_share": (
            ("output",),
            result.N0_tail_share[:named],
            {
                "units": "1",
                "meaning": "share of the integral of omega^2 PSD in "
                "the grid's top octave; not small: N0 not converged",
            },
        ),
        "design_increment": (
            ("output",),
            intensity * result.A_bar[:named],
            {"units": "the output's (units coordinate)", "units_coordinate": "units",
             "long_name": "design increment U_sigma A_bar of the output"},
        ),
    }  # fmt: skip
    if monitors:
        first = monitors[0]
        coords |= station_coordinates(first.stations, STATION_LOADS, first.units,
                                      units_name="load_units")  # fmt: skip
        coords["bound"] = ("bound", ["upper", "lower"])
        coords["load_A_bar_units"] = (
            "load",
            [unit_product(u, 1, PER_GUST_VELOCITY) for u in first.units],
            {"long_name": "unit of load_A_bar of each load"},
        )
        coords["load_psd_units"] = ("load", [unit_product(u, 2, PSD_PER_SIGMA_SQUARED)
                                             for u in first.units],
                                    {"long_name": "unit of load_psd of each load"})  # fmt: skip
        per_method, start = [], named
        for monitored in monitors:  # each method's rows, in order, after the registry's
            per_method.append(_turbulence_load_variables(monitored, result, start, intensity))
            start += len(monitored.outputs)
        data |= load_variables(per_method, [m.method for m in monitors])
    return xr.Dataset(data, coords=coords, attrs=case)


def unit_product(unit: str, power: int, extra: dict[str, int]) -> str:
    """A unit raised to a power and multiplied by others, as one parseable unit string.

    Parameters
    ----------
    unit : str
        A product and quotient of symbols (``deg/s``, ``N m``, ``1``), each at most
        one ``/``.
    power : int
        Its power (2 for a PSD).
    extra : dict of str to int
        Further symbols and their powers (``{"s": 1, "m": -1}``: per m/s).

    Returns
    -------
    str
        The symbols with their net integer powers, ``^k`` for k not 1 (``deg^2 s^3
        m^-2``), ``1`` when every power cancels: what `flexloads.results.is_unit` reads,
        with no ``/`` whose reach is ambiguous.
    """
    numerator, _, denominator = unit.partition("/")
    powers: dict[str, int] = {}
    for sign, part in ((1, numerator), (-1, denominator)):
        for symbol in part.split():
            if symbol != "1":
                powers[symbol] = powers.get(symbol, 0) + sign * power
    for symbol, k in extra.items():
        powers[symbol] = powers.get(symbol, 0) + k
    factors = [s if k == 1 else f"{s}^{k}" for s, k in powers.items() if k != 0]
    return " ".join(factors) or "1"


# Ā is an output per m/s of U_σ; the PSD per unit σ_w² is output² per rad/s per (m/s)².
PER_GUST_VELOCITY = {"s": 1, "m": -1}
PSD_PER_SIGMA_SQUARED = {"s": 3, "m": -2, "rad": -1}


def _turbulence_load_variables(
    monitored: StationLoadOutputs, result: Any, start: int, intensity: float
) -> dict[str, tuple]:
    # The station loads' spectra and CS-25.341(b) design loads P = P_1g ± U_σ Ā, of one
    # method, whose rows are the outputs from `start` on.
    stop = start + len(monitored.outputs)

    def arranged(values: NDArray[np.float64]) -> NDArray[np.float64]:
        return monitored.arrange(values[..., start:stop], monitored.index)

    units = "N or N m, by load (the load_units coordinate)"
    increment = intensity * arranged(result.A_bar)
    design = np.stack([monitored.one_g + increment, monitored.one_g - increment])
    by = {"method": monitored.method, "units_coordinate": "load_units"}
    return {
        "load_1g": (("station", "load"), monitored.one_g,
                    by | {"units": units, "long_name": "station load in 1-g trim",
                          "description": f"trim loads by {monitored.method.upper()} "
                                         "(docs/loads.md)"}),
        "load_psd": (("omega", "station", "load"), arranged(result.psd),
                     by | {"units": "the load's squared per rad/s, per (m/s)² of sigma_w²",
                           "units_coordinate": "load_psd_units",
                           "long_name": "power spectral density of the station load"}),
        "load_A_bar": (("station", "load"), arranged(result.A_bar),
                       by | {"units": "the load's (load_units coordinate) per m/s",
                             "units_coordinate": "load_A_bar_units",
                             "long_name": "A-bar of the station load (CS-25.341(b))"}),
        "load_N0": (("station", "load"), arranged(result.N0),
                    {"method": monitored.method, "units": "Hz",
                     "long_name": "characteristic frequency N0 of the station load"}),
        "load_design_increment": (("station", "load"), increment,
                                  by | {"units": units, "description": "U_sigma A_bar",
                                        "long_name": "design increment of the station load"}),
        "load_design": (("bound", "station", "load"), design,
                        by | {"units": units,
                              "long_name": "design station load (CS-25.341(b))",
                              "description": "load_1g ± U_sigma A_bar (CS-25.341(b))"}),
    }  # fmt: skip
