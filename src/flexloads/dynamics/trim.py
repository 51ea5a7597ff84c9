"""Trim: the zero-order steady state with its static aeroelastic deformation (Sec. IV.A).

A steady flight condition makes every momentum rate of Eq. (14) vanish: with V_f from the
airspeed and flight path, Ω_f from the pitch rate and s = 0,

    F = 0,   −Ṽ p_V + M = 0,   ∂T/∂q − K q + Q = 0      (p = M(q) V)

The free variables — by default pitch angle, elevator, aileron, rudder, throttle and the
elastic coordinates q, which makes the static deformation part of the solution — are found
by a bounded least-squares solve of these residuals (the modern form of the paper's
quadratic-cost optimization). Which variables are free and the values of the fixed ones
form the trim table: a climb is a flight-path angle, a pull-up a load factor.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares

from flexloads.atmosphere import isa
from flexloads.dynamics.eom import FlightModel, generalized_forces, momentum_rates
from flexloads.dynamics.kinematics import rotation_to_body
from flexloads.structure.inertia import mass_matrix

MACH_LIMIT = 1.0

# Rigid and control trim variables, in the order of the unknown vector; angles in degrees.
VARIABLES = ("pitch", "bank", "elevator", "aileron", "rudder", "throttle", "flight_path")
DEFAULT_FREE = ("pitch", "elevator", "aileron", "rudder", "throttle", "elastic")
_BOUNDS = {
    "pitch": (-30.0, 30.0),
    "bank": (-80.0, 80.0),
    "elevator": (-30.0, 30.0),
    "aileron": (-30.0, 30.0),
    "rudder": (-30.0, 30.0),
    "throttle": (0.0, 1.5),
    "flight_path": (-30.0, 30.0),
}
RESIDUAL_NAMES = ("F_x", "F_y", "F_z", "M_x", "M_y", "M_z")


class TrimError(RuntimeError):
    """The trim did not converge; the message names the residual that stayed large."""


@dataclass(frozen=True)
class TrimCondition:
    """The steady flight condition and the trim table.

    Attributes
    ----------
    airspeed : float
        True airspeed (m/s).
    altitude : float
        Geopotential altitude (m), for the ISA density.
    flight_path_deg : float
        Flight-path angle, positive climbing (deg).
    load_factor : float
        Normal load factor n of a steady symmetric pull-up, pitch rate (n − 1) g / V (-).
    free : tuple of str
        Variables solved for: any of ``pitch, bank, elevator, aileron, rudder, throttle,
        flight_path`` and ``elastic`` (the static deformation). With ``flight_path`` free
        and the throttle fixed, the trim finds the climb angle a throttle setting gives.
    fixed : dict of str to float
        Values of variables that are not free (deg, throttle as a fraction); default 0.
    tolerance : float
        Largest residual accepted, forces relative to the weight and moments relative to
        the weight times 1 m (-).
    """

    airspeed: float
    altitude: float
    flight_path_deg: float = 0.0
    load_factor: float = 1.0
    free: tuple[str, ...] = DEFAULT_FREE
    fixed: dict[str, float] = field(default_factory=dict)
    tolerance: float = 1e-8

    def __post_init__(self) -> None:
        unknown = set(self.free) - set(VARIABLES) - {"elastic"}
        if unknown:
            raise ValueError(f"free: unknown trim variable(s) {sorted(unknown)}")
        unknown = set(self.fixed) - set(VARIABLES)
        if unknown:
            raise ValueError(f"fixed: unknown trim variable(s) {sorted(unknown)}")
        if not (np.isfinite(self.airspeed) and self.airspeed > 0.0):
            raise ValueError(f"airspeed must be positive, got {self.airspeed}")
        for name in ("altitude", "flight_path_deg", "load_factor", "tolerance"):
            if not np.isfinite(getattr(self, name)):
                raise ValueError(f"{name} must be finite, got {getattr(self, name)}")
        for name, value in self.fixed.items():
            if not np.isfinite(value):
                raise ValueError(f"fixed: {name} must be finite, got {value}")
        # Quasi-steady strip theory is subsonic; far beyond it the trim only wanders.
        mach = self.airspeed / isa(self.altitude).speed_of_sound
        if mach >= MACH_LIMIT:
            where = f"{self.airspeed:g} m/s is Mach {mach:.2f} at {self.altitude:g} m"
            raise ValueError(f"airspeed {where}: strip theory here is for Mach < {MACH_LIMIT:g}")


@dataclass(frozen=True)
class TrimResult:
    """A trimmed, statically deformed aircraft.

    Attributes
    ----------
    condition : TrimCondition
        What was trimmed.
    values : dict of str to float
        Every trim variable: pitch, bank, elevator, aileron, rudder, flight_path (deg),
        throttle (-).
    q : ndarray, shape (n,)
        Static elastic coordinates.
    V : ndarray, shape (6 + n,)
        Velocities [V_f, Ω_f, s = 0] in body axes.
    density : float
        Air density (kg/m³).
    residual : float
        Largest scaled residual at the solution (-).
    residuals : dict of str to float
        Each rigid-body residual, forces in N and moments in N·m.
    controls : ndarray, shape (4,)
        [elevator, aileron, rudder] (rad) and throttle, as the equations take them.
    """

    condition: TrimCondition
    values: dict[str, float]
    q: NDArray[np.float64]
    V: NDArray[np.float64]
    density: float
    residual: float
    residuals: dict[str, float]
    controls: NDArray[np.float64]

    @property
    def angles(self) -> NDArray[np.float64]:
        """Euler angles [roll, pitch, yaw] (rad)."""
        return np.radians([self.values["bank"], self.values["pitch"], 0.0])


def _velocities(
    model: FlightModel, condition: TrimCondition, angles: NDArray, flight_path_deg: float
) -> NDArray:
    gamma = np.radians(flight_path_deg)
    phi = angles[0]
    # Inertial velocity along the flight path (z down: climbing is −z), into body axes.
    v_inertial = condition.airspeed * np.array([np.cos(gamma), 0.0, -np.sin(gamma)])
    V_f = rotation_to_body(angles) @ v_inertial
    pitch_rate = (condition.load_factor - 1.0) * model.gravity / condition.airspeed
    # A steady pull-up turns about the horizontal axis normal to the flight path.
    Omega = pitch_rate * np.array([0.0, np.cos(phi), -np.sin(phi)])
    V = np.zeros(6 + model.n_elastic)
    V[0:3], V[3:6] = V_f, Omega
    return V


def _controls(values: dict[str, float]) -> NDArray:
    # The equations take [elevator, aileron, rudder] in radians and the throttle.
    angles = np.radians([values["elevator"], values["aileron"], values["rudder"]])
    return np.array([*angles, values["throttle"]])


def steady_residual(
    model: FlightModel,
    condition: TrimCondition,
    values: dict[str, float],
    q: NDArray,
    density: float,
) -> NDArray:
    """The momentum rates of a candidate steady state (zero at trim).

    Parameters
    ----------
    model : FlightModel
        The flight model.
    condition : TrimCondition
        The flight condition.
    values : dict of str to float
        Trim variables (deg, throttle as a fraction).
    q : ndarray, shape (n,)
        Elastic coordinates.
    density : float
        Air density (kg/m³).

    Returns
    -------
    ndarray, shape (6 + n,)
        [F, −Ṽp_V − Ω̃p_Ω + M, ∂T/∂q − Kq + Q] (N, N·m, generalized).
    """
    angles = np.radians([values["bank"], values["pitch"], 0.0])
    V = _velocities(model, condition, angles, values["flight_path"])
    controls = _controls(values)
    p = mass_matrix(model.structure.nodes, q) @ V
    F, M, Q = generalized_forces(model, angles, V, q, controls, density)
    return momentum_rates(model, q, V, p, F, M, Q)


def trim(model: FlightModel, condition: TrimCondition) -> TrimResult:
    """Trim the aircraft in steady flight with its static aeroelastic deformation.

    Parameters
    ----------
    model : FlightModel
        The flight model (with aerodynamics and engines).
    condition : TrimCondition
        Flight condition and trim table.

    Returns
    -------
    TrimResult
        The trim variables, static deformation and residuals.

    Raises
    ------
    TrimError
        When the residual stays above the tolerance; the message names the residual.
    """
    density = isa(condition.altitude).density
    n = model.n_elastic
    weight = model.structure.M0[0, 0] * model.gravity
    rigid_free = [v for v in VARIABLES if v in condition.free]
    base = {v: float(condition.fixed.get(v, 0.0)) for v in VARIABLES}
    base["flight_path"] = float(condition.fixed.get("flight_path", condition.flight_path_deg))
    if "throttle" in rigid_free:
        base["throttle"] = 0.5
    elastic = "elastic" in condition.free

    def unpack(z: NDArray) -> tuple[dict[str, float], NDArray]:
        values = dict(base)
        values.update(zip(rigid_free, z[: len(rigid_free)], strict=True))
        q = z[len(rigid_free) :] if elastic else np.zeros(n)
        return values, q

    def residual(z: NDArray) -> NDArray:
        values, q = unpack(z)
        return steady_residual(model, condition, values, q, density) / weight

    z0 = np.array([base[v] for v in rigid_free] + ([0.0] * n if elastic else []))
    low = [_BOUNDS[v][0] for v in rigid_free] + ([-np.inf] * n if elastic else [])
    high = [_BOUNDS[v][1] for v in rigid_free] + ([np.inf] * n if elastic else [])
    solution = least_squares(
        residual, z0, bounds=(low, high), method="trf", x_scale="jac",
        xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=200 * (len(z0) + 1),
    )  # fmt: skip
    values, q = unpack(solution.x)
    r = residual(solution.x)
    if not elastic:
        r = r[:6]  # a rigid trim leaves the structure's equations unbalanced by design
    worst = int(np.argmax(np.abs(r)))
    largest = float(np.abs(r[worst]))
    if largest > condition.tolerance:
        names = list(RESIDUAL_NAMES) + list(model.structure.coordinate_names[6:])
        raise TrimError(
            f"trim did not converge: residual {names[worst]} stayed at {largest:.3g} of the "
            f"weight (tolerance {condition.tolerance:g}; free: {', '.join(condition.free)})"
        )
    angles = np.radians([values["bank"], values["pitch"], 0.0])
    V = _velocities(model, condition, angles, values["flight_path"])
    raw = steady_residual(model, condition, values, q, density)
    controls = _controls(values)
    return TrimResult(
        condition=condition,
        values=values,
        q=q,
        V=V,
        density=density,
        residual=largest,
        residuals=dict(zip(RESIDUAL_NAMES, (float(v) for v in raw[:6]), strict=True)),
        controls=controls,
    )
