"""Static aeroelasticity of a component clamped at its root, or of the restrained aircraft:
the aerodynamic stiffness, the static deformation, and the divergence dynamic pressure.

With the rigid body held, strip forces depend on the elastic coordinates through the
twist (angle of attack) and the displaced geometry: Q(q) = Q₀ + q_dyn A q + O(q²). The
static deformation solves K q = Q(q); divergence is the lowest dynamic pressure at which
K − q_dyn A becomes singular, the smallest positive real μ of K x = μ A x.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from flexloads.derivatives import complex_step_jacobian
from flexloads.dynamics.eom import FlightModel, generalized_forces
from flexloads.stability.roots import real_roots, root_scale, unstable_roots
from flexloads.structure.geometry import descendants


def component_coordinates(model: FlightModel, component: str | None) -> NDArray[np.int_]:
    """Indices in q of a component's coordinates and its descendants' (all if None).

    Parameters
    ----------
    model : FlightModel
        The flight model.
    component : str or None
        Component clamped at its root, or None for every elastic coordinate.

    Returns
    -------
    ndarray of int
        Sorted indices into q.
    """
    if component is None:
        return np.arange(model.n_elastic)
    names = descendants(model.aircraft, component)
    idx: list[int] = []
    for b in model.structure.beams:
        if b.name in names:
            for dof in (b.dofs.bending, b.dofs.lateral, b.dofs.torsion):
                if dof is not None:
                    idx.extend(range(dof.start, dof.stop))
    return np.array(sorted(idx))


def _held_velocity(model: FlightModel, airspeed: float, alpha: float) -> NDArray:
    V = np.zeros(6 + model.n_elastic)
    V[0:3] = airspeed * np.array([np.cos(alpha), 0.0, np.sin(alpha)])
    return V


def _aero_Q(model, V, q, density):
    return generalized_forces(model, np.zeros(3), V, q, np.zeros(4), density, parts=("aero",))[2]


def aerodynamic_stiffness(
    model: FlightModel, component: str | None = None, airspeed: float = 100.0
) -> NDArray[np.float64]:
    """A = ∂Q/∂q per unit dynamic pressure, at zero angle of attack, by complex step.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    component : str, optional
        Component clamped at its root (with its descendants); default all elastic
        coordinates with the rigid body held.
    airspeed : float, optional
        Airspeed (m/s) of the linearization; A does not depend on it for quasi-steady strips.

    Returns
    -------
    ndarray, shape (m, m)
        Aerodynamic stiffness over the component's coordinates (per Pa).
    """
    idx = component_coordinates(model, component)
    V = _held_velocity(model, airspeed, 0.0)
    density = 1.0
    dynamic_pressure = 0.5 * density * airspeed**2
    A = complex_step_jacobian(
        lambda q: _aero_Q(model, V, q, density)[idx], np.zeros(model.n_elastic), idx
    )
    return A / dynamic_pressure


@dataclass(frozen=True)
class Divergence:
    """The divergence of a clamped component or of the restrained aircraft.

    Attributes
    ----------
    dynamic_pressure : float
        Divergence dynamic pressure (Pa); inf when there is none.
    speed : float
        True airspeed at the given density (m/s).
    density : float
        Air density (kg/m³).
    component : str or None
        The clamped component, None for the restrained aircraft.
    shape : ndarray, shape (n,)
        The divergence mode over all elastic coordinates (zero elsewhere).
    """

    dynamic_pressure: float
    speed: float
    density: float
    component: str | None
    shape: NDArray[np.float64]


def divergence(model: FlightModel, density: float, component: str | None = None) -> Divergence:
    """Divergence dynamic pressure: the smallest positive real μ of K x = μ A x.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    density : float
        Air density (kg/m³), for the speed.
    component : str, optional
        Component clamped at its root; default the whole aircraft with its rigid body held.

    Returns
    -------
    Divergence
        Dynamic pressure, speed and mode.
    """
    idx = component_coordinates(model, component)
    K = model.structure.K[6:, 6:][np.ix_(idx, idx)]
    A = aerodynamic_stiffness(model, component)
    # A x = ν K x with ν = 1/μ: K is positive definite, A may be anything.
    nu, X = scipy.linalg.eig(A, K)
    # ν is real, and positive, above the round-off of the largest one (the one tolerance of
    # the stability criteria): a ν of round-off, A x ≈ 0, is no divergence at a huge speed.
    scale = root_scale(nu, floor=0.0)
    candidates = np.where(real_roots(nu, scale) & unstable_roots(nu, scale), nu.real, 0.0)
    shape = np.zeros(model.n_elastic)
    if not np.any(candidates > 0):
        return Divergence(np.inf, np.inf, density, component, shape)
    j = int(np.argmax(candidates))
    q_D = 1.0 / candidates[j]
    shape[idx] = np.real(X[:, j]) / np.abs(np.real(X[:, j])).max()
    return Divergence(q_D, float(np.sqrt(2.0 * q_D / density)), density, component, shape)


def static_deformation(
    model: FlightModel,
    airspeed: float,
    density: float,
    alpha_deg: float = 0.0,
    component: str | None = None,
    iterations: int = 50,
    tolerance: float = 1e-12,
) -> NDArray[np.float64]:
    """Static aeroelastic deformation with the rigid body held: K q = Q(q).

    Parameters
    ----------
    model : FlightModel
        The flight model.
    airspeed : float
        Airspeed (m/s).
    density : float
        Air density (kg/m³).
    alpha_deg : float, optional
        Angle of attack of the held body (deg).
    component : str, optional
        Component clamped at its root; default all elastic coordinates.
    iterations : int, optional
        Newton iterations allowed.
    tolerance : float, optional
        Relative size of the last Newton step that ends the iteration.

    Returns
    -------
    ndarray, shape (n,)
        Elastic coordinates (zero outside the component).

    Raises
    ------
    RuntimeError
        Above the divergence pressure, or when Newton's method does not converge.
    """
    idx = component_coordinates(model, component)
    V = _held_velocity(model, airspeed, np.radians(alpha_deg))
    K = model.structure.K[6:, 6:][np.ix_(idx, idx)]
    q = np.zeros(model.n_elastic)
    for _ in range(iterations):
        residual = K @ q[idx] - _aero_Q(model, V, q, density)[idx]
        J = K - complex_step_jacobian(lambda x: _aero_Q(model, V, x, density)[idx], q, idx)
        step = np.linalg.solve(J, -residual)
        q[idx] += step
        if np.linalg.norm(step) <= tolerance * max(float(np.linalg.norm(q[idx])), 1e-300):
            return q
    raise RuntimeError("static aeroelastic solve did not converge (above divergence?)")
