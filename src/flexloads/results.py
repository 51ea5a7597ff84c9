"""Results as xarray Datasets with named dimensions and units, written atomically as netCDF.

Every file `write_netcdf` writes is completed to CF style first (`cf_attributes`): each
variable gets a ``long_name`` (its ``description``, else the name's entry in `LONG_NAMES`)
and the dataset ``Conventions``, ``history`` and ``flexloads_version``; `cf_problems` says
what a Dataset still lacks (docs/command-line.md, "Results files").
"""

from __future__ import annotations

import logging
import re
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from flexloads import __version__
from flexloads.dynamics.linearize import LinearModel
from flexloads.dynamics.reduction import ReducedLinearModel
from flexloads.files import atomic_destination, write_npz
from flexloads.outputs import CONTROL_NAMES, OutputHistories, state_names

__all__ = ["CONVENTIONS", "LONG_NAMES", "cf_attributes", "cf_problems", "command_line",
           "gust_response_dataset", "is_unit", "linear_model_dataset", "open_results",
           "output_variables", "save_linear_model", "stability_dataset", "state_names",
           "station_coordinates", "write_netcdf"]  # fmt: skip

logger = logging.getLogger(__name__)
CONVENTIONS = "CF-1.8"
# What wrote the file, for its ``history``: the command line when the CLI runs
# (`command_line`), else this function's name.
_COMMAND: ContextVar[str | None] = ContextVar("flexloads_command", default=None)
# Variables and coordinates the writers leave without a description: their long_name.
LONG_NAMES = {
    "time": "time",
    "case": "study case",
    "component": "beam component",
    "coordinate": "elastic generalized coordinate",
    "elastic": "elastic generalized coordinates about the trim",
    "gust_velocity": "upward gust velocity at the foremost strip",
    "station": "monitoring station",
    "station_component": "component of the monitoring station",
    "station_m": "monitoring station along the component's reference axis from its root",
    "load": "station load",
    "correlated_load": "station load correlated with the peak",
    "extreme": "extreme of the time history",
    "bound": "bound of the design load",
    "load_method": "load recovery method",
    "output": "response output",
    "omega": "circular frequency",
    "trim_residual": "largest scaled residual of the trim equations",
    "airspeed": "true airspeed",
    "root": "root of the characteristic equation, tracked mode by mode",
    "state": "state of the first-order model",
    "state_in": "state of the first-order model (input side)",
    "full_state": "state of the full-order model",
    "control": "control input",
    "strip": "aerodynamic strip",
    "cut": "section of a beam (cut)",
    "cut_component": "component of the cut",
    "cut_station_m": "cut along the component's reference axis from its root",
    "psd": "power spectral density of the output per unit gust variance",
    "A_bar": "A-bar: rms output per unit rms gust velocity (CS-25.341(b))",
    "N0": "characteristic frequency N0 of the output (CS-25.341(b))",
    "N0_tail_share": "share of the N0 integral in the frequency grid's top octave",
    "design_increment": "design increment U_sigma A-bar of the output (CS-25.341(b))",
}
# The loads of flexloads.loads.summation, for a variable of one load along one component
# (attributes ``load`` and ``component``, as `flexloads trim --loads --out` writes them).
LOAD_LONG_NAMES = {
    "shear": "vertical shear force",
    "bending": "bending moment",
    "torsion": "torsion moment about the reference axis",
    "torsion_ea": "torsion moment about the elastic axis",
    "lateral_shear": "lateral shear force",
    "lateral_bending": "lateral bending moment",
}
# Unit strings pint and UDUNITS both read: their symbols for what flexloads writes,
# products by a space or '*', quotients by '/', integer powers by '^' or '**' (the
# grammar tests/test_response.py checks the output registry's units with).
_UNIT_SYMBOLS = frozenset({"1", "m", "s", "deg", "rad", "kg", "N", "Pa", "Hz"})
_FACTOR = re.compile(r"^(?P<symbol>[A-Za-z]+|1)((\^|\*\*)-?\d+)?$")
# Units of the controls u = [δe, δa, δr, throttle] (flexloads.outputs.CONTROL_NAMES).
CONTROL_UNITS = {"elevator": "rad", "aileron": "rad", "rudder": "rad", "throttle": "1"}
# The suffixes of a case's zero- and first-order histories (the paper's procedure).
_ORDERS = ("_zero_order", "_first_order")

# Outputs named load/<station>/<load> are station loads: they are laid out over (station,
# load) by `station_coordinates` and the response's own variables, not here.
LOAD_PREFIX = "load/"


def output_variables(
    outputs: OutputHistories,
) -> tuple[dict[str, tuple[tuple[str, ...], NDArray[np.float64], dict[str, str]]], list[str]]:
    """Dataset variables of output histories: ``quantity/component`` outputs grouped.

    An output named ``quantity/component`` (`flexloads.outputs.Output`) becomes one member
    of the variable ``quantity`` over (component, time); any other output is a variable
    over (time,). Each carries its ``units`` and ``description``. Station loads
    (``load/<station>/<load>``) are left out: `flexloads.response` lays them out over
    (station, load) with their 1-g values.

    Parameters
    ----------
    outputs : OutputHistories
        Names, units, descriptions and values (k, m) of the outputs.

    Returns
    -------
    variables : dict
        ``name: (dims, values, attrs)``, as `xarray.Dataset` takes them.
    components : list of str
        The component coordinate, in the outputs' order.
    """
    variables: dict[str, tuple[tuple[str, ...], NDArray[np.float64], dict[str, str]]] = {}
    grouped: dict[str, list[int]] = {}
    components: list[str] = []
    for i, name in enumerate(outputs.names):
        attrs = {"units": outputs.units[i], "description": outputs.descriptions[i]}
        if name.startswith(LOAD_PREFIX):
            continue
        if "/" in name:
            quantity, component = name.split("/", 1)
            grouped.setdefault(quantity, []).append(i)
            if component not in components:
                components.append(component)
            variables.setdefault(quantity, (("component", "time"), np.empty(0), attrs))
        else:
            variables[name] = (("time",), outputs.values[:, i], attrs)
    for quantity, columns in grouped.items():
        members = [outputs.names[i].split("/", 1)[1] for i in columns]
        if members != components:
            raise ValueError(f"output {quantity!r} is not defined for every component")
        dims, _, attrs = variables[quantity]
        variables[quantity] = (dims, outputs.values[:, columns].T, attrs)
    return variables, components


def gust_response_dataset(
    times: NDArray[np.float64],
    outputs: OutputHistories,
    elastic: NDArray[np.float64],
    coordinate_names: list[str] | tuple[str, ...],
    gust_velocity: NDArray[np.float64],
    attrs: dict,
) -> xr.Dataset:
    """The gust response as a Dataset: the values it is given, labelled.

    Parameters
    ----------
    times : ndarray, shape (k,)
        Times (s).
    outputs : OutputHistories
        Every named output at every sample (`flexloads.outputs.output_histories`).
    elastic : ndarray, shape (k, n)
        Elastic coordinates δq at every sample.
    coordinate_names : sequence of str
        Names of the n elastic coordinates.
    gust_velocity : ndarray, shape (k,)
        Upward gust velocity at the foremost strip (m/s), for plotting.
    attrs : dict
        Description of the case (stored as attributes).

    Returns
    -------
    xarray.Dataset
        One variable per output (`output_variables`: per-component outputs such as
        ``tip_deflection`` over (component, time)), ``elastic`` (time, coordinate) and
        ``gust_velocity``, with units.
    """
    data, components = output_variables(outputs)
    data["elastic"] = (("time", "coordinate"), elastic, {"units": "1"})
    data["gust_velocity"] = (("time",), gust_velocity, {"units": "m/s", "positive": "up"})
    coords = {
        "time": ("time", times, {"units": "s"}),
        "component": ("component", components),
        "coordinate": ("coordinate", list(coordinate_names)),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def station_coordinates(
    stations: tuple, load_names: tuple[str, ...], units: tuple[str, ...], units_name: str = "units"
) -> dict[str, tuple]:
    """Coordinates of station loads: ``station`` with its component and place, ``load``.

    Parameters
    ----------
    stations : tuple of MonitoringStation
        The stations (``name``, ``component``, ``station_m``).
    load_names : tuple of str
        The loads (`flexloads.outputs.STATION_LOADS`).
    units : tuple of str
        Unit of each load (N, N m).
    units_name : str, optional
        Name of the units coordinate along ``load`` (a turbulence Dataset has ``units``
        along ``output`` already, so it uses ``load_units``).

    Returns
    -------
    dict
        ``station`` (names), ``station_component``, ``station_m`` (m) along ``station``;
        ``load`` and its units along ``load``; as `xarray.Dataset` takes them.
    """
    return {
        "station": ("station", [s.name for s in stations]),
        "station_component": ("station", [s.component for s in stations]),
        "station_m": ("station", np.array([float(s.station_m) for s in stations]),
                      {"units": "m", "meaning": "along the component's r.a from its root"}),
        "load": ("load", list(load_names)),
        units_name: ("load", list(units)),
    }  # fmt: skip


def is_unit(text: str) -> bool:
    """Whether a ``units`` string is one pint and UDUNITS read (``m/s``, ``N m``, ``1``).

    Parameters
    ----------
    text : str
        The string.

    Returns
    -------
    bool
        True for products (space or ``*``) and quotients (``/``) of the symbols flexloads
        writes (``1 m s deg rad kg N Pa Hz``) with integer powers (``^2``, ``**-1``).
    """
    if not isinstance(text, str) or not text or any(not f for f in text.split("/")):
        return False
    factors = [f for part in text.split("/") for f in re.split(r"\s+|(?<!\*)\*(?!\*)", part)]
    return all((m := _FACTOR.match(f)) and m["symbol"] in _UNIT_SYMBOLS for f in factors if f)


@contextmanager
def command_line(text: str) -> Iterator[None]:
    """Record the command that writes the files of the block, for their ``history``.

    Parameters
    ----------
    text : str
        The command line, e.g. ``flexloads gust twinjet --out results/``.

    Yields
    ------
    None
        Inside the block `write_netcdf` names `text` in a file's ``history``.
    """
    token = _COMMAND.set(text)
    try:
        yield
    finally:
        _COMMAND.reset(token)


def _long_name(name: str, attrs: dict, dims: tuple) -> str | None:
    if attrs.get("description"):
        return str(attrs["description"])
    if attrs.get("load") in LOAD_LONG_NAMES and attrs.get("component"):
        return f"{LOAD_LONG_NAMES[attrs['load']]} along {attrs['component']}"
    if name in LONG_NAMES:
        return LONG_NAMES[name]
    for order in _ORDERS:
        if name.endswith(order) and name[: -len(order)] in LONG_NAMES:
            return f"{LONG_NAMES[name[: -len(order)]]}, {order[1:].replace('_', ' ')}"
    if name.endswith("units") and len(dims) == 1:
        return f"unit of each {dims[0]}"
    if name.startswith("trim_"):
        return f"trim {name[5:].replace('_', ' ')}"
    return None


def _units_coordinate(dataset: xr.Dataset, name: str) -> str | None:
    # "N or N m, by load (...)": the unit of each entry is a coordinate's value along one
    # of the variable's dimensions; the coordinate whose distinct values read so is named.
    text = str(dataset[name].attrs.get("units", ""))
    listed = text.split(", by ", 1)[0]
    for coordinate in dataset.coords:
        values = dataset[coordinate]
        if values.ndim != 1 or values.dims[0] not in dataset[name].dims:
            continue
        if values.dtype.kind not in "OUS":
            continue
        distinct = list(dict.fromkeys(str(v) for v in values.values))
        if " or ".join(distinct) == listed and all(is_unit(u) for u in distinct):
            return str(coordinate)
    return None


def _prefixless(name: str) -> str:
    # A study's "prefixed" layout names a case's variables <case>__<name>.
    return name.split("__", 1)[1] if "__" in name else name


def cf_attributes(dataset: xr.Dataset) -> xr.Dataset:
    """A copy of a Dataset with its CF-style attributes filled where they can be known.

    Each variable and coordinate without a ``long_name`` takes its ``description``, else
    its name's entry in `LONG_NAMES` (a case's ``<case>__`` prefix and the paper
    procedure's ``_zero_order``/``_first_order`` suffixes read through; ``trim_<x>`` is
    "trim x"; a 1-D ``*units`` coordinate "unit of each <dim>"). A variable whose
    ``units`` lists its entries' units by a coordinate ("N or N m, by load") gets
    ``units_coordinate`` naming it. The dataset gets ``flexloads_version``, a ``history``
    line (UTC time, flexloads version, the command of `command_line` or
    ``flexloads.results.write_netcdf``) when it has none, and ``Conventions`` when
    `cf_problems` then finds nothing missing. Nothing is guessed: a unit is never filled.

    Parameters
    ----------
    dataset : xarray.Dataset
        Any Dataset; it is not changed.

    Returns
    -------
    xarray.Dataset
        The same data with the attributes filled.
    """
    out = dataset.copy(deep=False)
    for name in out.variables:
        attrs = dict(out[name].attrs)
        if "long_name" not in attrs:
            found = _long_name(_prefixless(str(name)), attrs, out[name].dims)
            if found is not None:
                attrs["long_name"] = found
        if (
            "units" in attrs
            and not is_unit(str(attrs["units"]))
            and "units_coordinate" not in attrs
        ):
            coordinate = _units_coordinate(out, str(name))
            if coordinate is not None:
                attrs["units_coordinate"] = coordinate
        out[name].attrs = attrs
    attrs = dict(out.attrs)
    attrs.setdefault("flexloads_version", __version__)
    if "history" not in attrs:
        now = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
        command = _COMMAND.get() or "flexloads.results.write_netcdf"
        attrs["history"] = f"{now} flexloads {__version__}: {command}"
    out.attrs = attrs
    if "Conventions" not in attrs and not _variable_problems(out):
        out.attrs["Conventions"] = CONVENTIONS
    return out


def cf_problems(dataset: xr.Dataset) -> list[str]:
    """What a Dataset lacks for CF style: one line per missing or unreadable attribute.

    Every variable and coordinate needs a ``long_name``; every numeric one a ``units``
    that `is_unit` reads, or a ``units_coordinate`` naming a coordinate along some of its
    dimensions whose every value `is_unit` reads (a load in N or N m by load; a scale by
    pair and axis). Text
    variables (names, labels) need no units. The dataset needs ``Conventions`` (CF-...),
    ``history`` and ``flexloads_version``.

    Parameters
    ----------
    dataset : xarray.Dataset
        The Dataset (or a results file opened).

    Returns
    -------
    list of str
        ``"<variable>: <problem>"`` lines; empty when complete.
    """
    problems = _variable_problems(dataset)
    for key in ("history", "flexloads_version"):
        if key not in dataset.attrs:
            problems.append(f"dataset: no {key}")
    if not str(dataset.attrs.get("Conventions", "")).startswith("CF-"):
        problems.append("dataset: no Conventions")
    return problems


def _variable_problems(dataset: xr.Dataset) -> list[str]:
    problems = []
    for name in dataset.variables:
        variable = dataset[name]
        attrs = variable.attrs
        if not str(attrs.get("long_name", "")).strip():
            problems.append(f"{name}: no long_name")
        if variable.dtype.kind in "OUS":
            continue
        if "units" not in attrs:
            problems.append(f"{name}: no units")
        elif not is_unit(str(attrs["units"])):
            # A units coordinate over some of the variable's dimensions (one, or several:
            # a unit per pair and axis), every entry a unit.
            coordinate = str(attrs.get("units_coordinate", ""))
            named = dataset[coordinate] if coordinate in dataset.coords else None
            ok = (named is not None and named.ndim >= 1
                  and set(named.dims) <= set(variable.dims)
                  and all(is_unit(str(u)) for u in np.ravel(named.values)))  # fmt: skip
            if not ok:
                problems.append(f"{name}: units {attrs['units']!r} not a unit string")
    return problems


def write_netcdf(dataset: xr.Dataset, path: str | Path) -> Path:
    """Write a Dataset to netCDF so that an interruption leaves no half-written file.

    The file holds `cf_attributes`' copy: the CF-style attributes filled. What is still
    missing (`cf_problems`) is logged at INFO on the ``flexloads.results`` logger; the
    file is written all the same (``Conventions`` then absent).

    Parameters
    ----------
    dataset : xarray.Dataset
        The results.
    path : str or Path
        Destination file.

    Returns
    -------
    Path
        The file written.
    """
    path = Path(path)
    dataset = cf_attributes(dataset)
    for problem in cf_problems(dataset):
        logger.info("%s: not CF-complete: %s", path.name, problem)
    with atomic_destination(path) as temporary, open(temporary, "wb") as stream:
        # Through a file object we close ourselves: given a path, xarray keeps the file in a
        # cache that the garbage collector closes, at no set time (and an interrupt there
        # was reported as "Exception ignored" instead of stopping the run).
        dataset.to_netcdf(stream, engine="scipy")
    return path


def open_results(path: str | Path) -> xr.Dataset:
    """Read a results file back, fully in memory (the file is closed on return).

    Parameters
    ----------
    path : str or Path
        A netCDF file `write_netcdf` wrote: a study's results (`flexloads.study`,
        docs/studies.md, "The results file") or a single command's.

    Returns
    -------
    xarray.Dataset
        Its Dataset, variables and attributes as written; of a study's results,
        ``flexloads.study.run.settings(dataset)`` gives each case's settings.
    """
    with xr.open_dataset(path, engine="scipy") as opened:
        return opened.load()


def linear_model_dataset(
    linear: LinearModel,
    coordinate_names: list[str] | tuple[str, ...],
    reduced: ReducedLinearModel | None = None,
    gain: NDArray[np.float64] | None = None,
    strip_delay: NDArray[np.float64] | None = None,
    attrs: dict | None = None,
    lag_names: Sequence[str] | None = None,
) -> xr.Dataset:
    """A first-order model δẋ = A δx + B δu + E w + E_lat w_lat as a labelled Dataset.

    The one layout of a linear model on disk (`save_linear_model` writes it as netCDF or
    ``.npz``): variables ``A`` (state, state_in), ``B`` (state, control), ``E`` and
    ``E_lateral`` (state, strip), ``G`` (control, state_in) if a gain is given, ``x0`` and
    ``drift`` (full_state), ``u0`` (control), ``strip_delay`` (strip) if given and, for a
    reduced model, ``expand`` (full_state, state_in); coordinates ``state``/``state_in``
    (`flexloads.outputs.state_names` of the model written), ``full_state`` (of the full
    model), ``control`` (`flexloads.outputs.CONTROL_NAMES`) and ``strip``. The perturbation
    is about the trim and its drift: x = x0 + drift·t + δx; reduced, δx = expand @ x_r.

    Parameters
    ----------
    linear : LinearModel
        The full-order linear model (x0, u0, drift; its matrices unless `reduced`).
    coordinate_names : sequence of str
        The 6 + n generalized velocities' names (`Structure.coordinate_names`).
    reduced : ReducedLinearModel, optional
        Write this reduction's A, B, E, E_lateral and expansion instead; its elastic
        coordinates are named ``ASF 7``, ``ASF 8``, ...
    gain : ndarray, shape (4, s), optional
        Feedback gain G (u = −G δx) of the model written.
    strip_delay : ndarray, shape (k,), optional
        Gust penetration delay of each strip from the foremost (s).
    attrs : dict, optional
        Case description.
    lag_names : sequence of str, optional
        Names of the aerodynamic lag states after p (`flexloads.outputs.lag_state_names`);
        default ``z:0``, ``z:1``, ... for as many as the matrices hold beyond 12 + 2n
        (none with quasi-steady strips). A reduced model keeps every lag state.

    Returns
    -------
    xarray.Dataset
        The layout above.

    Raises
    ------
    ValueError
        When `lag_names` does not name every state beyond 12 + 2n.
    """
    full_names = list(coordinate_names)
    names = full_names
    system: LinearModel | ReducedLinearModel = linear
    if reduced is not None:
        system = reduced
        retained = reduced.basis.shape[1] - 6
        names = full_names[:6] + [f"ASF {6 + k + 1}" for k in range(retained)]
    # Unsteady strips: the lag states follow p, in the full and the reduced model alike.
    lags = linear.state_size - (12 + 2 * (len(full_names) - 6))
    if lag_names is None:
        lag_names = [f"z:{k}" for k in range(lags)]
    if len(lag_names) != lags:
        raise ValueError(f"{len(lag_names)} lag-state names for {lags} lag states")
    states = state_names(names, lag_names)
    # Matrices and states of mixed units (m, rad, momenta, lag states): a long_name each,
    # the units in words; the controls' units by element (``control_units``).
    data = {
        "A": (("state", "state_in"), system.A,
              {"units": "SI, per second",
               "long_name": "state matrix A of dx/dt = A x + B u + E w"}),
        "B": (("state", "control"), system.B,
              {"units": "per rad (surfaces), per unit throttle", "long_name": "control matrix B"}),
        "E": (("state", "strip"), system.E,
              {"units": "per m/s of upward gust", "long_name": "gust matrix E, upward gust"}),
        "E_lateral": (("state", "strip"), system.E_lateral,
                      {"units": "per m/s of lateral gust",
                       "long_name": "gust matrix E_lateral, lateral gust"}),
        "x0": (("full_state",), linear.x0,
               {"meaning": "trimmed state", "long_name": "trimmed state x0"}),
        "drift": (("full_state",), linear.drift,
                  {"meaning": "dx0/dt along the flight path",
                   "long_name": "rate of the trimmed state along the flight path"}),
        "u0": (("control",), linear.u0,
               {"meaning": "trimmed controls (rad, throttle 1)", "long_name": "trimmed controls",
                "units": "rad or 1, by control (the control_units coordinate)",
                "units_coordinate": "control_units"}),
    }  # fmt: skip
    if gain is not None:
        gain_attrs = {"meaning": "u = -G x", "long_name": "feedback gain G of u = -G x"}
        data["G"] = (("control", "state_in"), gain, gain_attrs)
    if strip_delay is not None:
        meaning = "gust penetration delay from the foremost strip"
        delay = {"units": "s", "meaning": meaning, "long_name": meaning}
        data["strip_delay"] = (("strip",), strip_delay, delay)
    if reduced is not None:
        expand = {"meaning": "dx = expand @ x_r",
                  "long_name": "expansion of the reduced state to the full one"}  # fmt: skip
        data["expand"] = (("full_state", "state_in"), reduced.expand, expand)
    coords = {"state": states, "state_in": states, "control": list(CONTROL_NAMES),
              "control_units": ("control", [CONTROL_UNITS[c] for c in CONTROL_NAMES]),
              "strip": ("strip", np.arange(system.E.shape[1]), {"units": "1"}),
              "full_state": state_names(full_names, lag_names)}  # fmt: skip
    return xr.Dataset(data, coords=coords, attrs=dict(attrs or {}))


def stability_dataset(
    airspeed: NDArray[np.float64], eigenvalues: NDArray[np.complex128], attrs: dict | None = None
) -> xr.Dataset:
    """V-g and V-f data of a stability sweep as a Dataset.

    Parameters
    ----------
    airspeed : ndarray, shape (k,)
        Airspeeds (m/s).
    eigenvalues : ndarray, shape (k, r)
        Roots at each airspeed, columns tracked mode by mode (1/s).
    attrs : dict, optional
        Case description.

    Returns
    -------
    xarray.Dataset
        ``sigma`` and ``omega`` (real and imaginary parts, 1/s and rad/s), ``frequency_hz``,
        ``damping_ratio`` ζ = −σ/|λ| and ``g`` = 2σ/|ω| (the V-g convention; NaN for real
        roots), over (airspeed, root).
    """
    lam = np.asarray(eigenvalues)
    size, omega = np.abs(lam), np.abs(lam.imag)
    with np.errstate(invalid="ignore", divide="ignore"):
        zeta = np.where(size > 0, -lam.real / size, np.nan)
        g = np.where(omega > 0, 2 * lam.real / omega, np.nan)
    dims = ("airspeed", "root")
    data = {
        "sigma": (dims, lam.real, {"units": "1/s", "long_name": "real part of the root"}),
        "omega": (dims, lam.imag, {"units": "rad/s", "long_name": "imaginary part of the root"}),
        "frequency_hz": (dims, omega / (2 * np.pi),
                         {"units": "Hz", "long_name": "frequency of the root |omega|/(2 pi)"}),
        "damping_ratio": (dims, zeta, {"units": "1", "meaning": "-sigma/|lambda|",
                                       "long_name": "damping ratio -sigma/|lambda|"}),
        "g": (dims, g, {"units": "1", "meaning": "2 sigma/|omega|, positive unstable",
                        "long_name": "structural damping g = 2 sigma/|omega| (V-g)"}),
    }  # fmt: skip
    coords = {"airspeed": ("airspeed", np.asarray(airspeed, dtype=float),
                           {"units": "m/s", "long_name": "true airspeed"}),
              "root": ("root", np.arange(lam.shape[1]), {"units": "1"})}  # fmt: skip
    return xr.Dataset(data, coords=coords, attrs=dict(attrs or {}))


def save_linear_model(
    linear: LinearModel,
    path: str | Path,
    coordinate_names: list[str] | tuple[str, ...],
    reduced: ReducedLinearModel | None = None,
    gain: NDArray[np.float64] | None = None,
    strip_delay: NDArray[np.float64] | None = None,
    attrs: dict | None = None,
    lag_names: Sequence[str] | None = None,
) -> Path:
    """Write a linear model, atomically: netCDF (``.nc``) or NumPy (``.npz``).

    Both hold `linear_model_dataset`'s layout. The ``.npz`` has one array per variable
    (``A``, ``B``, ``E``, ``E_lateral``, ``x0``, ``drift``, ``u0``, and ``G``,
    ``strip_delay``, ``expand`` where given), the state names ``states`` and
    ``full_states``, and one array per attribute.

    Parameters
    ----------
    linear : LinearModel
        The full-order linear model.
    path : str or Path
        Destination; its suffix, ``.nc`` or ``.npz``, chooses the format.
    coordinate_names, reduced, gain, strip_delay, attrs, lag_names
        As `linear_model_dataset`.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ValueError
        If the suffix is neither ``.nc`` nor ``.npz``.
    """
    path = Path(path)
    if path.suffix not in (".nc", ".npz"):
        raise ValueError(f"{path.name}: give a .npz or .nc file")
    data = linear_model_dataset(linear, coordinate_names, reduced, gain, strip_delay, attrs,
                                lag_names)  # fmt: skip
    if path.suffix == ".nc":
        return write_netcdf(data, path)
    arrays = {str(name): data[name].values for name in data.data_vars}
    arrays |= {"states": data.state.values, "full_states": data.full_state.values}
    arrays |= {key: np.array(value) for key, value in data.attrs.items()}
    return write_npz(path, **arrays)
