"""Strip aerodynamics, quasi-steady (docs/trim.md) and unsteady (docs/aerodynamics.md).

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

from flexloads.aero.lags import UnsteadySettings, lagged
from flexloads.model.schema import SURFACE_NAMES, Aircraft
from flexloads.structure import Structure
from flexloads.structure.beams import quadrature_weights
from flexloads.vectors import cross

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
    velocity = V_f + cross(Omega, position) + strips.Phi @ s
    rotation = strips.Theta @ q
    aft = strips.aft + cross(rotation, strips.aft)
    normal = strips.normal + cross(rotation, strips.normal)
    twist = strips.twist + cross(rotation, strips.twist)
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


def _skew(v: NDArray) -> NDArray:
    # Cross-product matrices of a stack of vectors (n, 3) -> (n, 3, 3): skew(a) b = a × b.
    out = np.zeros((*v.shape[:-1], 3, 3), dtype=v.dtype)
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def deformed_axes(
    strips: StripGeometry, q: NDArray | None = None
) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """The a.c. points and section axes of the strips turned by the elastic rotation Θ q.

    Parameters
    ----------
    strips : StripGeometry
        The strips.
    q : ndarray, shape (n_elastic,), optional
        Elastic coordinates; None: the undeformed strips.

    Returns
    -------
    position, aft, normal, twist : ndarray, shape (n, 3)
        a.c. points r + Φ q (m) and unit section axes a + (Θ q) × a, body axes.
    """
    if q is None:
        return strips.position, strips.aft, strips.normal, strips.twist
    rotation = strips.Theta @ q
    return (
        strips.position + strips.Phi @ q,
        strips.aft + cross(rotation, strips.aft),
        strips.normal + cross(rotation, strips.normal),
        strips.twist + cross(rotation, strips.twist),
    )


def chord_point_jacobians(
    strips: StripGeometry, fraction: float, q: NDArray | None = None
) -> tuple[NDArray, NDArray]:
    """Velocity and angular velocity of a chord point per unit V = [V_f, Ω_f, s].

    The point lies `fraction` of the chord aft of the a.c. (the a.c. at the quarter chord:
    0.25 is mid-chord, 0.5 the three-quarter chord), on the strip deformed by q
    (`deformed_axes`): v = V_f + Ω_f × (r + Φ q + l) + Φ s + (Θ s) × l, l the lever
    along the deformed chord, ω = Ω_f + Θ s.

    Parameters
    ----------
    strips : StripGeometry
        The strips.
    fraction : float
        Distance aft of the a.c., in chords (-).
    q : ndarray, shape (n_elastic,), optional
        Elastic coordinates; None: the undeformed strips.

    Returns
    -------
    J_v : ndarray, shape (n, 3, 6 + n_elastic)
        v = J_v V, body axes (m/s).
    J_w : ndarray, shape (n, 3, 6 + n_elastic)
        ω = J_w V, body axes (rad/s).
    """
    n, n_e = len(strips.station), strips.Phi.shape[2]
    position, aft, _, _ = deformed_axes(strips, q)
    lever = (fraction * strips.chord)[:, None] * aft
    point = position + lever
    J_v = np.zeros((n, 3, 6 + n_e), dtype=point.dtype)
    J_w = np.zeros((n, 3, 6 + n_e), dtype=point.dtype)
    J_v[:, :, 0:3] = np.eye(3)
    J_v[:, :, 3:6] = -_skew(point)  # Ω × r = −r̃ Ω
    J_v[:, :, 6:] = strips.Phi - _skew(lever) @ strips.Theta  # Φ s + (Θ s) × lever
    J_w[:, :, 3:6] = np.eye(3)
    J_w[:, :, 6:] = strips.Theta
    return J_v, J_w


def apparent_mass_per_strip(strips: StripGeometry) -> tuple[NDArray, NDArray]:
    """Each strip's apparent mass and pitch inertia per unit air density.

    Thin-airfoil theory's non-circulatory lift −π ρ b² ḧ_mid and moment −π ρ b⁴/8 α̈
    (b = c/2; Theodorsen, NACA Report 496, 1935, L and M_α with a = 0) over the strip's
    width Δy. The one place these terms are formed: `apparent_mass_matrix`,
    `ApparentMassTerms.loads` and the velocity terms of `unsteady_strip_loads` use them.

    Parameters
    ----------
    strips : StripGeometry
        The strips.

    Returns
    -------
    mass : ndarray, shape (n,)
        π b² Δy (m³; times ρ: kg).
    inertia : ndarray, shape (n,)
        π b⁴/8 Δy (m⁵; times ρ: kg·m²), about mid-chord.
    """
    b = 0.5 * strips.chord
    return np.pi * b**2 * strips.width, np.pi * b**4 / 8.0 * strips.width


@dataclass(frozen=True)
class ApparentMassTerms:
    """The strips' apparent mass on one (deformed) geometry, per unit air density.

    Attributes
    ----------
    mass, inertia : ndarray, shape (n,)
        `apparent_mass_per_strip` (m³, m⁵).
    plunge : ndarray, shape (n, 6 + n_elastic)
        Mid-chord normal velocity n·v_mid per unit V (m/s per unit V).
    pitch : ndarray, shape (n, 6 + n_elastic)
        Pitch rate t·ω per unit V (rad/s per unit V).
    normal, twist : ndarray, shape (n, 3)
        Section normal n and twist axis t, body axes.
    lever : ndarray, shape (n, 3)
        a.c. to mid-chord, body axes (m).
    """

    mass: NDArray
    inertia: NDArray
    plunge: NDArray
    pitch: NDArray
    normal: NDArray
    twist: NDArray
    lever: NDArray

    def matrix(self) -> NDArray:
        """M_a / ρ = Σ Δy [π b² J_vᵀ n nᵀ J_v + π b⁴/8 J_ωᵀ t tᵀ J_ω].

        Returns
        -------
        ndarray, shape (6 + n_elastic, 6 + n_elastic)
            Generalized apparent mass per unit density (m³: times ρ, kg, kg·m, kg·m²).
        """
        return self.plunge.T @ (self.mass[:, None] * self.plunge) + self.pitch.T @ (
            self.inertia[:, None] * self.pitch
        )

    def loads(self, V_dot: NDArray, density: float) -> tuple[NDArray, NDArray]:
        """Each strip's share of the apparent-mass force −ρ M_a V̇.

        Parameters
        ----------
        V_dot : ndarray, shape (6 + n_elastic,)
            dV/dt (m/s², rad/s², 1/s²).
        density : float
            Air density (kg/m³).

        Returns
        -------
        force : ndarray, shape (n, 3)
            −ρ π b² Δy n (n·a_mid), acting at mid-chord (N).
        moment : ndarray, shape (n, 3)
            Its moment about the a.c. plus −ρ π b⁴/8 Δy t (t·α̈) (N·m). Through the
            strip kinematics (Φ, Θ, the deformed a.c.) they generalize to −ρ M_a V̇.
        """
        force = -(density * self.mass * (self.plunge @ V_dot))[:, None] * self.normal
        pitch = -(density * self.inertia * (self.pitch @ V_dot))[:, None] * self.twist
        return force, cross(self.lever, force) + pitch


def apparent_mass_terms(strips: StripGeometry, q: NDArray | None = None) -> ApparentMassTerms:
    """The strips' apparent-mass terms on the strips deformed by q.

    Parameters
    ----------
    strips : StripGeometry
        The strips.
    q : ndarray, shape (n_elastic,), optional
        Elastic coordinates; None: the undeformed strips.

    Returns
    -------
    ApparentMassTerms
        Per-strip masses, their kinematics (J at mid-chord of the deformed strip) and axes.
    """
    J_v, J_w = chord_point_jacobians(strips, 0.25, q)
    _, aft, normal, twist = deformed_axes(strips, q)
    mass, inertia = apparent_mass_per_strip(strips)
    return ApparentMassTerms(
        mass=mass, inertia=inertia,
        plunge=np.einsum("ni,nia->na", normal, J_v),  # normal velocity per V
        pitch=np.einsum("ni,nia->na", twist, J_w),  # pitch rate per V
        normal=normal, twist=twist, lever=(0.25 * strips.chord)[:, None] * aft,
    )  # fmt: skip


def apparent_mass_matrix(strips: StripGeometry, q: NDArray | None = None) -> NDArray:
    """Generalized apparent mass of the strips per unit air density (m³ per (kg/m³)·kg).

    Thin-airfoil theory's non-circulatory lift −π ρ b² ḧ_mid at mid-chord and moment
    −π ρ b⁴/8 α̈ (`apparent_mass_per_strip`) are the inertia of an added mass: M_a = Σ Δy
    [π b² J_vᵀ n nᵀ J_v + π b⁴/8 J_wᵀ t tᵀ J_w], J at mid-chord of the strip deformed
    by q (`chord_point_jacobians`), n its normal and t its twist axis.

    Parameters
    ----------
    strips : StripGeometry
        The strips.
    q : ndarray, shape (n_elastic,), optional
        Elastic coordinates; None: the undeformed strips, M_a(0).

    Returns
    -------
    ndarray, shape (6 + n_elastic, 6 + n_elastic)
        M_a / ρ (m³): multiply by the density for kg, kg·m, kg·m².
    """
    return apparent_mass_terms(strips, q).matrix()


@dataclass(frozen=True)
class UnsteadyStripState:
    """The unsteady strips' inputs and outputs at one instant.

    Attributes
    ----------
    force, moment, position : ndarray, shape (n, 3)
        As `strip_loads`: force at and moment about the deformed a.c. (N, N·m), and its
        position (m), body axes.
    c_motion, c_gust : ndarray, shape (n,)
        Quasi-steady circulatory lift coefficients of the motion and controls (input of
        Wagner's lags) and of the gust (input of Küssner's lags) (-).
    clock : ndarray, shape (n,)
        2 U / c, reduced time per second (1/s).
    """

    force: NDArray
    moment: NDArray
    position: NDArray
    c_motion: NDArray
    c_gust: NDArray
    clock: NDArray


def unsteady_strip_loads(
    strips: StripGeometry,
    settings: UnsteadySettings,
    V_f: NDArray,
    Omega: NDArray,
    q: NDArray,
    s: NDArray,
    deflection: NDArray,
    density: float,
    wind: NDArray | None = None,
    lag: NDArray | None = None,
) -> UnsteadyStripState:
    """Strip loads with Wagner and Küssner lags and the velocity apparent-mass terms.

    Circulatory lift coefficient (docs/aerodynamics.md):

        c_l = c_l0 + L_W[a α_m + Σ dcl δ] + L_K[a α_g]

    with α_m the motion's angle at the three-quarter chord (its pitch-rate downwash ω c/2
    included when `settings.pitch_rate_downwash`), α_g the gust's increment to it, and L_W,
    L_K the lags of `flexloads.aero.lags` (identity at rest, `lag` None). The lift acts at
    the a.c. normal to the relative wind as in `strip_loads`, drag and c_m as there. With
    `settings.apparent_mass` the non-circulatory π ρ b² U α̇ acts at the three-quarter chord
    (α̇ the section's pitch rate) and the transport part −π ρ b² n·(Ω × v) of the mid-chord
    acceleration at mid-chord; the part in the rates of V is the added mass of
    `apparent_mass_matrix`, on the left-hand side of the equations of motion.

    Parameters
    ----------
    strips : StripGeometry
        The strips.
    settings : UnsteadySettings
        Lag functions and switches.
    V_f, Omega : ndarray, shape (3,)
        Body velocity (m/s) and angular velocity (rad/s) of O_f, body axes.
    q, s : ndarray, shape (n_elastic,)
        Elastic coordinates and velocities.
    deflection : ndarray, shape (3,)
        Control deflections [elevator, aileron, rudder] (rad).
    density : float
        Air density (kg/m³).
    wind : ndarray, shape (n, 3), optional
        Air velocity at each strip's a.c. (gust), body axes (m/s).
    lag : ndarray, shape (n, lags_per_strip), optional
        Lag states [Wagner, Küssner] per strip; None: at rest (quasi-steady lift).

    Returns
    -------
    UnsteadyStripState
        Loads, lag inputs and the reduced-time clock.
    """
    position, aft, normal, twist = deformed_axes(strips, q)
    velocity = V_f + cross(Omega, position) + strips.Phi @ s
    omega = Omega + strips.Theta @ s  # the section's angular velocity
    half = (0.5 * strips.chord)[:, None] * aft  # a.c. to three-quarter chord
    w = -velocity if wind is None else wind - velocity
    w_a = np.sum(w * aft, axis=1)
    w_n = np.sum(w * normal, axis=1)
    speed2 = w_a**2 + w_n**2
    speed = np.sqrt(speed2)
    # Motion alone at the three-quarter chord, then with the gust: α_g is the difference.
    w34 = -velocity - cross(omega, half) if settings.pitch_rate_downwash else -velocity
    alpha_m = np.arctan(np.sum(w34 * normal, axis=1) / np.sum(w34 * aft, axis=1))
    if wind is None:
        alpha_g = np.zeros_like(alpha_m)
    else:
        w34_total = w34 + wind
        alpha_t = np.arctan(np.sum(w34_total * normal, axis=1) / np.sum(w34_total * aft, axis=1))
        alpha_g = alpha_t - alpha_m
    c_motion = strips.lift_slope * alpha_m + strips.dcl @ deflection
    c_gust = strips.lift_slope * alpha_g
    if lag is None:
        cl = strips.cl0 + c_motion + c_gust
    else:
        n_w = settings.wagner.terms
        cl = (
            strips.cl0
            + lagged(settings.wagner, c_motion, lag[:, :n_w])
            + lagged(settings.kussner, c_gust, lag[:, n_w:])
        )
    cd = strips.cd0 + strips.cd_induced * cl**2
    cm = strips.cm_ac + strips.dcm @ deflection
    qS = 0.5 * density * speed2 * strips.area
    lift_dir = (-w_n[:, None] * aft + w_a[:, None] * normal) / speed[:, None]
    drag_dir = (w_a[:, None] * aft + w_n[:, None] * normal) / speed[:, None]
    force = qS[:, None] * (cl[:, None] * lift_dir + cd[:, None] * drag_dir)
    moment = (qS * strips.chord * cm)[:, None] * twist
    U = -np.sum(velocity * aft, axis=1)  # chordwise airspeed of the motion
    if settings.apparent_mass:
        m_a = density * apparent_mass_per_strip(strips)[0]  # apparent mass per strip (kg)
        pitch_rate = np.sum(omega * twist, axis=1)
        f_rate = (m_a * U * pitch_rate)[:, None] * normal  # π ρ b² U α̇ at 3/4 chord
        v_mid = velocity + cross(omega, 0.5 * half)
        transport = np.sum(cross(Omega, v_mid) * normal, axis=1)
        f_transport = -(m_a * transport)[:, None] * normal  # at mid-chord
        force = force + f_rate + f_transport
        moment = moment + cross(half, f_rate) + cross(0.5 * half, f_transport)
    return UnsteadyStripState(
        force=force, moment=moment, position=position, c_motion=c_motion, c_gust=c_gust,
        clock=2.0 * U / strips.chord,
    )  # fmt: skip
