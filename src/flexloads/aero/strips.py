"""Quasi-steady strip aerodynamics (docs/trim.md).

Each strip is a two-dimensional section at its aerodynamic centre. The air's velocity
relative to the a.c., w = wind − v, with v = V_f + Ω_f × (r + Φ q) + Φ s the a.c.'s own
velocity (rigid plunge and pitch rate, elastic velocity), is resolved in the deformed
section plane (aft and normal axes turned by the elastic rotation Θ q):

    α = arctan(w_n / w_a),  q_loc = ½ ρ (w_a² + w_n²)
    c_l = c_l0 + a α + Σ dcl δ,  c_d = c_d0 + k_i c_l²,  c_m = c_m,ac + Σ dcm δ

Lift acts normal to the in-plane relative wind, drag along it, the moment q_loc c² c_m
about the twist axis (nose up). The spanwise component of w is ignored, as strip theory
does. Written with arctan rather than arctan2 so that complex-step differentiation works
(w_a > 0 in flight).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexloads.model.schema import SURFACE_NAMES, Aircraft
from flexloads.structure import Structure
from flexloads.structure.beams import quadrature_weights

CONTROL_NAMES = SURFACE_NAMES  # the columns of the control increments dcl, dcm


@dataclass(frozen=True)
class StripGeometry:
    """All strips of the aircraft with their kinematics and coefficients.

    Attributes
    ----------
    component : tuple of str
        Component of each strip.
    station, width, chord : ndarray, shape (n,)
        Station along the r.a, width along it and chord (m).
    position : ndarray, shape (n, 3)
        Undeformed a.c. point, body axes (m).
    aft, normal, twist : ndarray, shape (n, 3)
        Undeformed section axes in body axes (twist: nose-up rotation axis).
    Phi, Theta : ndarray, shape (n, 3, n_elastic)
        Elastic displacement and rotation of the a.c. point per unit q.
    lift_slope, cl0, cm_ac, cd0, cd_induced : ndarray, shape (n,)
        Section coefficients (1/rad or -).
    dcl, dcm : ndarray, shape (n, 3)
        Coefficient increments per radian of [elevator, aileron, rudder] (sign included).
    """

    component: tuple[str, ...]
    station: NDArray[np.float64]
    width: NDArray[np.float64]
    chord: NDArray[np.float64]
    position: NDArray[np.float64]
    aft: NDArray[np.float64]
    normal: NDArray[np.float64]
    twist: NDArray[np.float64]
    Phi: NDArray[np.float64]
    Theta: NDArray[np.float64]
    lift_slope: NDArray[np.float64]
    cl0: NDArray[np.float64]
    cm_ac: NDArray[np.float64]
    cd0: NDArray[np.float64]
    cd_induced: NDArray[np.float64]
    dcl: NDArray[np.float64]
    dcm: NDArray[np.float64]

    @property
    def area(self) -> NDArray[np.float64]:
        """Strip areas chord × width (m²)."""
        return self.chord * self.width


def build_strips(aircraft: Aircraft, structure: Structure) -> StripGeometry:
    """Strip geometry, kinematics and coefficients of every lifting surface.

    Parameters
    ----------
    aircraft : Aircraft
        The validated model.
    structure : Structure
        Its structural model (for the beams' kinematics).

    Returns
    -------
    StripGeometry
        All strips; empty arrays when the model has no aerodynamics.
    """
    n_e = structure.n_elastic
    parts: dict[str, list] = {k: [] for k in StripGeometry.__dataclass_fields__}
    for beam in structure.beams:
        strips = beam.component.strips
        if strips is None:
            continue
        r = np.array(strips.station)
        n = len(r)
        a = beam.axes
        point = beam.origin + r[:, None] * a.span + np.array(strips.ac_offset)[:, None] * a.aft
        Phi, Theta = beam.point_motion(r, point)
        width = (
            quadrature_weights(r, beam.component.length)
            if strips.width is None
            else np.array(strips.width)
        )
        dcl = np.zeros((n, len(CONTROL_NAMES)))
        dcm = np.zeros((n, len(CONTROL_NAMES)))
        for control in aircraft.controls:
            j = CONTROL_NAMES.index(control.name)
            for surface in control.surfaces:
                if surface.component != beam.name:
                    continue
                inside = (r >= surface.stations[0]) & (r <= surface.stations[1])
                dcl[inside, j] += surface.sign * surface.dcl
                dcm[inside, j] += surface.sign * surface.dcm
        values = {
            "component": [beam.name] * n,
            "station": r,
            "width": width,
            "chord": np.array(strips.chord),
            "position": point,
            "aft": np.repeat(a.aft[None], n, axis=0),
            "normal": np.repeat(a.normal[None], n, axis=0),
            "twist": np.repeat(a.twist[None], n, axis=0),
            "Phi": Phi,
            "Theta": Theta,
            "lift_slope": np.array(strips.lift_slope),
            "cl0": np.array(strips.cl0),
            "cm_ac": np.array(strips.cm_ac),
            "cd0": np.array(strips.cd0),
            "cd_induced": np.array(strips.cd_induced),
            "dcl": dcl,
            "dcm": dcm,
        }
        for key, value in values.items():
            parts[key].append(value)
    empty = {
        "position": (0, 3), "aft": (0, 3), "normal": (0, 3), "twist": (0, 3),
        "Phi": (0, 3, n_e), "Theta": (0, 3, n_e), "dcl": (0, 3), "dcm": (0, 3),
    }  # fmt: skip
    out: dict[str, Any] = {}
    for key, chunks in parts.items():
        if key == "component":
            out[key] = tuple(name for chunk in chunks for name in chunk)
        elif chunks:
            out[key] = np.concatenate(chunks)
        else:
            out[key] = np.zeros(empty.get(key, (0,)))
    return StripGeometry(**out)


def strip_loads(
    strips: StripGeometry,
    V_f: NDArray,
    Omega: NDArray,
    q: NDArray,
    s: NDArray,
    deflection: NDArray,
    density: float,
    wind: NDArray | None = None,
) -> tuple[NDArray, NDArray, NDArray]:
    """Aerodynamic force and moment on every strip, body axes.

    Parameters
    ----------
    strips : StripGeometry
        The strips.
    V_f, Omega : ndarray, shape (3,)
        Body velocity (m/s) and angular velocity (rad/s) of O_f, body axes.
    q, s : ndarray, shape (n_elastic,)
        Elastic coordinates and velocities.
    deflection : ndarray, shape (3,)
        Control deflections [elevator, aileron, rudder] (rad).
    density : float
        Air density (kg/m³).
    wind : ndarray, shape (n, 3), optional
        Air velocity at each strip (gust), body axes (m/s).

    Returns
    -------
    force : ndarray, shape (n, 3)
        Force on each strip, applied at its deformed a.c. (N).
    moment : ndarray, shape (n, 3)
        Pitching moment about the a.c. (N·m).
    position : ndarray, shape (n, 3)
        Deformed a.c. positions, body axes (m).
    """
    position = strips.position + strips.Phi @ q
    velocity = V_f + np.cross(Omega, position) + strips.Phi @ s
    rotation = strips.Theta @ q
    aft = strips.aft + np.cross(rotation, strips.aft)
    normal = strips.normal + np.cross(rotation, strips.normal)
    twist = strips.twist + np.cross(rotation, strips.twist)
    w = -velocity if wind is None else wind - velocity
    w_a = np.sum(w * aft, axis=1)
    w_n = np.sum(w * normal, axis=1)
    speed2 = w_a**2 + w_n**2
    speed = np.sqrt(speed2)
    alpha = np.arctan(w_n / w_a)
    cl = strips.cl0 + strips.lift_slope * alpha + strips.dcl @ deflection
    cd = strips.cd0 + strips.cd_induced * cl**2
    cm = strips.cm_ac + strips.dcm @ deflection
    qS = 0.5 * density * speed2 * strips.area
    lift_dir = (-w_n[:, None] * aft + w_a[:, None] * normal) / speed[:, None]
    drag_dir = (w_a[:, None] * aft + w_n[:, None] * normal) / speed[:, None]
    force = qS[:, None] * (cl[:, None] * lift_dir + cd[:, None] * drag_dir)
    moment = (qS * strips.chord * cm)[:, None] * twist
    return force, moment, position
