"""Results as xarray Datasets with named dimensions and units, written atomically as netCDF."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from flexloads.dynamics.eom import FlightModel, velocities, velocity_jacobian
from flexloads.dynamics.linearize import LinearModel
from flexloads.files import atomic_destination, write_npz


def gust_response_dataset(
    model: FlightModel,
    times: NDArray[np.float64],
    reference: NDArray[np.float64],
    perturbation: NDArray[np.float64],
    controls: NDArray[np.float64],
    gust_velocity: NDArray[np.float64],
    attrs: dict,
    exact_velocities: bool = False,
) -> xr.Dataset:
    """The first-order gust response as a Dataset.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    times : ndarray, shape (k,)
        Times (s).
    reference : ndarray, shape (12 + 2n,)
        The trimmed state the perturbation is about.
    perturbation : ndarray, shape (k, 12 + 2n)
        δx about the reference trajectory.
    controls : ndarray, shape (k, 4)
        Control perturbations δu: elevator, aileron, rudder (rad), throttle (-).
    gust_velocity : ndarray, shape (k,)
        Upward gust velocity at O_f's strip-free reference point (m/s), for plotting.
    attrs : dict
        Description of the case (stored as attributes).
    exact_velocities : bool, optional
        Velocities V = M(q)⁻¹ p − V₀ evaluated at every sample (for a nonlinear solution);
        default their first-order part, δV = (∂V/∂x) δx, consistent with a linear solution.

    Returns
    -------
    xarray.Dataset
        Variables roll/pitch/yaw, their rates, controls, elastic coordinates, and the
        deflection and twist at the tip of every component, with units.
    """
    n = model.n_elastic
    q = perturbation[:, 6 : 6 + n]
    if exact_velocities:
        # V = M(q)⁻¹ p at every sample: the nonlinear method's own velocities.
        _, _, q0, p0 = model.unpack(reference)
        V0 = velocities(model, q0, p0)
        V = np.array([velocities(model, q0 + dq, p0 + dp) - V0
                      for dq, dp in zip(q, perturbation[:, 6 + n :], strict=True)])  # fmt: skip
    else:
        # First order: one Jacobian for every sample.
        V = perturbation @ velocity_jacobian(model, reference).T
    names = [b.name for b in model.structure.beams]
    tip_deflection, tip_twist = [], []
    for beam in model.structure.beams:
        # Linear in q: one map per beam (Beam.deflection_and_twist's), applied to every sample.
        tip = np.array([beam.component.length])
        translation, rotation = beam.point_motion(tip, beam.origin + tip[:, None] * beam.axes.span)
        tip_deflection.append(q @ (translation[0].T @ beam.axes.normal))
        tip_twist.append(np.degrees(q @ (rotation[0].T @ beam.axes.twist)))
    deg = np.degrees
    data = {
        "roll": (("time",), deg(perturbation[:, 3]), {"units": "deg"}),
        "pitch": (("time",), deg(perturbation[:, 4]), {"units": "deg"}),
        "yaw": (("time",), deg(perturbation[:, 5]), {"units": "deg"}),
        "roll_rate": (("time",), deg(V[:, 3]), {"units": "deg/s"}),
        "pitch_rate": (("time",), deg(V[:, 4]), {"units": "deg/s"}),
        "yaw_rate": (("time",), deg(V[:, 5]), {"units": "deg/s"}),
        "plunge_velocity": (("time",), V[:, 2], {"units": "m/s", "axis": "body z, down"}),
        "elevator": (("time",), deg(controls[:, 0]), {"units": "deg"}),
        "aileron": (("time",), deg(controls[:, 1]), {"units": "deg"}),
        "rudder": (("time",), deg(controls[:, 2]), {"units": "deg"}),
        "throttle": (("time",), controls[:, 3], {"units": "1"}),
        "elastic": (("time", "coordinate"), q, {"units": "1"}),
        "tip_deflection": (("component", "time"), np.array(tip_deflection),
                           {"units": "m", "positive": "up, along the normal"}),
        "tip_twist": (("component", "time"), np.array(tip_twist),
                      {"units": "deg", "positive": "nose up"}),
        "gust_velocity": (("time",), gust_velocity, {"units": "m/s", "positive": "up"}),
    }  # fmt: skip
    coords = {
        "time": ("time", times, {"units": "s"}),
        "component": ("component", names),
        "coordinate": ("coordinate", list(model.structure.coordinate_names[6:])),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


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


def state_names(coordinate_names: tuple[str, ...] | list[str]) -> list[str]:
    """Names of the state [R_f, θ_f, q, p] for generalized coordinates with these names.

    Parameters
    ----------
    coordinate_names : sequence of str
        The 6 + n generalized velocities' names (``V_x``, ..., then the elastic ones).

    Returns
    -------
    list of str
        ``R_x, R_y, R_z, roll, pitch, yaw``, then ``q:<elastic>``, then ``p:<coordinate>``.
    """
    names = list(coordinate_names)
    return (["R_x", "R_y", "R_z", "roll", "pitch", "yaw"]
            + [f"q:{c}" for c in names[6:]] + [f"p:{c}" for c in names])  # fmt: skip


def linear_model_dataset(
    A: NDArray[np.float64],
    B: NDArray[np.float64],
    E: NDArray[np.float64],
    E_lateral: NDArray[np.float64],
    states: list[str],
    gain: NDArray[np.float64] | None = None,
    attrs: dict | None = None,
) -> xr.Dataset:
    """A first-order model δẋ = A δx + B δu + E w + E_lat w_lat as a labelled Dataset.

    Parameters
    ----------
    A : ndarray, shape (s, s)
        State matrix.
    B : ndarray, shape (s, 4)
        Control matrix (elevator, aileron, rudder in rad; throttle).
    E, E_lateral : ndarray, shape (s, k)
        Gust matrices per strip (per m/s upward; to starboard).
    states : list of str
        State names, `state_names` for the full model.
    gain : ndarray, shape (4, s), optional
        Feedback gain G (u = −G δx).
    attrs : dict, optional
        Case description.

    Returns
    -------
    xarray.Dataset
        Variables A (state, state_in), B (state, control), E and E_lateral (state, strip),
        and G (control, state_in) if given.
    """
    controls = ["elevator", "aileron", "rudder", "throttle"]
    data = {
        "A": (("state", "state_in"), A, {"units": "SI, per second"}),
        "B": (("state", "control"), B, {"units": "per rad (surfaces), per unit throttle"}),
        "E": (("state", "strip"), E, {"units": "per m/s of upward gust"}),
        "E_lateral": (("state", "strip"), E_lateral, {"units": "per m/s of lateral gust"}),
    }
    if gain is not None:
        data["G"] = (("control", "state_in"), gain, {"meaning": "u = -G x"})
    coords = {"state": states, "state_in": states, "control": controls,
              "strip": np.arange(E.shape[1])}  # fmt: skip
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


def save_linear_model(linear: LinearModel, path: str) -> None:
    """Write A, B, E, x0, u0 and the drift to a NumPy ``.npz`` file, atomically.

    Parameters
    ----------
    linear : LinearModel
        The linear model.
    path : str
        Destination (``.npz``).
    """
    write_npz(path, A=linear.A, B=linear.B, E=linear.E, E_lateral=linear.E_lateral,
              x0=linear.x0, u0=linear.u0, drift=linear.drift)  # fmt: skip
