"""Results as xarray Datasets with named dimensions and units, written atomically as netCDF."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from flexloads.dynamics.linearize import LinearModel
from flexloads.dynamics.reduction import ReducedLinearModel
from flexloads.files import atomic_destination, write_npz
from flexloads.outputs import CONTROL_NAMES, OutputHistories, state_names

__all__ = ["gust_response_dataset", "linear_model_dataset", "output_variables",
           "save_linear_model", "stability_dataset", "state_names", "station_coordinates",
           "write_netcdf"]  # fmt: skip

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


def write_netcdf(dataset: xr.Dataset, path: str | Path) -> Path:
    """Write a Dataset to netCDF so that an interruption leaves no half-written file.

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

    Returns
    -------
    xarray.Dataset
        The layout above.
    """
    full_names = list(coordinate_names)
    names = full_names
    system: LinearModel | ReducedLinearModel = linear
    if reduced is not None:
        system = reduced
        retained = reduced.basis.shape[1] - 6
        names = full_names[:6] + [f"ASF {6 + k + 1}" for k in range(retained)]
    states = state_names(names)
    data = {
        "A": (("state", "state_in"), system.A, {"units": "SI, per second"}),
        "B": (("state", "control"), system.B, {"units": "per rad (surfaces), per unit throttle"}),
        "E": (("state", "strip"), system.E, {"units": "per m/s of upward gust"}),
        "E_lateral": (("state", "strip"), system.E_lateral, {"units": "per m/s of lateral gust"}),
        "x0": (("full_state",), linear.x0, {"meaning": "trimmed state"}),
        "drift": (("full_state",), linear.drift, {"meaning": "dx0/dt along the flight path"}),
        "u0": (("control",), linear.u0, {"meaning": "trimmed controls (rad, throttle 1)"}),
    }
    if gain is not None:
        data["G"] = (("control", "state_in"), gain, {"meaning": "u = -G x"})
    if strip_delay is not None:
        meaning = "gust penetration delay from the foremost strip"
        data["strip_delay"] = (("strip",), strip_delay, {"units": "s", "meaning": meaning})
    if reduced is not None:
        expand = {"meaning": "dx = expand @ x_r"}
        data["expand"] = (("full_state", "state_in"), reduced.expand, expand)
    coords = {"state": states, "state_in": states, "control": list(CONTROL_NAMES),
              "strip": np.arange(system.E.shape[1]),
              "full_state": state_names(full_names)}  # fmt: skip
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
        "sigma": (dims, lam.real, {"units": "1/s"}),
        "omega": (dims, lam.imag, {"units": "rad/s"}),
        "frequency_hz": (dims, omega / (2 * np.pi), {"units": "Hz"}),
        "damping_ratio": (dims, zeta, {"units": "1", "meaning": "-sigma/|lambda|"}),
        "g": (dims, g, {"units": "1", "meaning": "2 sigma/|omega|, positive unstable"}),
    }
    coords = {"airspeed": ("airspeed", np.asarray(airspeed, dtype=float), {"units": "m/s"}),
              "root": np.arange(lam.shape[1])}  # fmt: skip
    return xr.Dataset(data, coords=coords, attrs=dict(attrs or {}))


def save_linear_model(
    linear: LinearModel,
    path: str | Path,
    coordinate_names: list[str] | tuple[str, ...],
    reduced: ReducedLinearModel | None = None,
    gain: NDArray[np.float64] | None = None,
    strip_delay: NDArray[np.float64] | None = None,
    attrs: dict | None = None,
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
    coordinate_names, reduced, gain, strip_delay, attrs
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
    data = linear_model_dataset(linear, coordinate_names, reduced, gain, strip_delay, attrs)
    if path.suffix == ".nc":
        return write_netcdf(data, path)
    arrays = {str(name): data[name].values for name in data.data_vars}
    arrays |= {"states": data.state.values, "full_states": data.full_state.values}
    arrays |= {key: np.array(value) for key, value in data.attrs.items()}
    return write_npz(path, **arrays)
