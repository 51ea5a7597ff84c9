"""The nonlinear equations of motion in quasi-coordinates with momenta (Eqs. (13)-(14)).

State x = [R_f, θ_f, q, p] with p = M(q) V, V = [V_f, Ω_f, s] (12 + 2n entries), and
with unsteady strips (``aerodynamics = "unsteady"``) the aerodynamic lag states z
appended: x = [R_f, θ_f, q, p, z], n_strips × (Wagner + Küssner terms) more entries
(`FlightModel.state_size`, `FlightModel.lag_states`; docs/aerodynamics.md):

    dp_V/dt = −Ω̃ p_V + F
    dp_Ω/dt = −Ṽ p_V − Ω̃ p_Ω + M
    dp_s/dt = ∂T/∂q − K q − C s + Q,    ∂T/∂q = −Σ m_n Φ_nᵀ (Ω_f × v_n)
    dR/dt = C(θ)ᵀ V_f,  dθ/dt = E(θ)⁻¹ Ω_f,  dq/dt = s

With unsteady strips dz/dt are the lag equations of `flexloads.aero.lags` and the
apparent mass M_a(q) of the strips (built on the deformed strips, like the force
`strip_forces` applies) stands beside M(q) on the left-hand side: the momentum rates f
above become dp/dt = M (M + ρ M_a)⁻¹ f (`apparent_mass_rates`).

F, M, Q are the generalized forces of aerodynamics, gravity and thrust: node forces f_n
and moments m_n give F = Σ f_n, M = Σ (r_n + Φ_n q) × f_n + m_n, Q = Σ Φ_nᵀ f_n + Θ_nᵀ m_n.
This right-hand side is the single source of truth for trim, linearization and
simulation. It is written with operations that accept complex numbers, so that exact
derivatives can be taken by complex step.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexloads.aero.lags import UnsteadySettings, lag_rates, lags_at_rest
from flexloads.aero.strips import (
    StripGeometry,
    apparent_mass_matrix,
    apparent_mass_terms,
    build_strips,
    strip_loads,
    unsteady_strip_loads,
)
from flexloads.atmosphere import G0
from flexloads.derivatives import complex_step_jacobian
from flexloads.dynamics.kinematics import euler_rates, rotation_to_body
from flexloads.model.schema import Aircraft
from flexloads.structure import Structure, build_structure
from flexloads.structure.inertia import mass_matrix
from flexloads.vectors import cross

# A wind field: inertial positions (n, 3) and time (s) to inertial air velocity (n, 3).
WindField = Callable[[NDArray, float], NDArray]


@dataclass(frozen=True)
class FlightModel:
    """What the equations of motion need: structure, strips and engines.

    Attributes
    ----------
    aircraft : Aircraft
        The model.
    structure : Structure
        Full-order M(q), K, C and the mass nodes.
    strips : StripGeometry
        Aerodynamic strips.
    engine_position, engine_direction : ndarray, shape (m, 3)
        Thrust points and unit directions, body axes.
    engine_max : ndarray, shape (m,)
        Thrust at throttle 1 (N).
    engine_Phi, engine_Theta : ndarray, shape (m, 3, n)
        Motion of the thrust points with their carrying sections.
    gravity : float
        Acceleration of gravity (m/s²).
    unsteady : UnsteadySettings or None
        The lag functions of unsteady strips; None: quasi-steady strips, no lag states.
    apparent_mass : ndarray, shape (6 + n, 6 + n) or None
        M_a(0) / ρ of the undeformed strips (`flexloads.aero.strips.apparent_mass_matrix`)
        when the unsteady strips include it (m³); None: no apparent mass. `rhs` and
        `strip_forces` use M_a(q) of the deformed strips (`apparent_mass_matrix(strips,
        q)`), which this is at q = 0.
    """

    aircraft: Aircraft
    structure: Structure
    strips: StripGeometry
    engine_position: NDArray[np.float64]
    engine_direction: NDArray[np.float64]
    engine_max: NDArray[np.float64]
    engine_Phi: NDArray[np.float64]
    engine_Theta: NDArray[np.float64]
    gravity: float = G0
    unsteady: UnsteadySettings | None = None
    apparent_mass: NDArray[np.float64] | None = None

    @property
    def n_elastic(self) -> int:
        """Number of elastic coordinates n."""
        return self.structure.n_elastic

    @property
    def mechanical_size(self) -> int:
        """12 + 2n: the entries [R_f, θ_f, q, p] of the state."""
        return 12 + 2 * self.n_elastic

    @property
    def lag_size(self) -> int:
        """Number of aerodynamic lag states: n_strips × terms, 0 for quasi-steady strips."""
        if self.unsteady is None:
            return 0
        return len(self.strips.station) * self.unsteady.lags_per_strip

    @property
    def state_size(self) -> int:
        """12 + 2n, plus the lag states of unsteady strips."""
        return self.mechanical_size + self.lag_size

    def unpack(self, x: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray]:
        """Split a state into R_f, θ_f, q and p (the lag states: `lag_states`).

        Parameters
        ----------
        x : ndarray, shape (state_size,)
            State.

        Returns
        -------
        R, angles, q, p : ndarray
            Position (m), Euler angles (rad), elastic coordinates, momenta.
        """
        n = self.n_elastic
        if self.unsteady is None:
            return x[0:3], x[3:6], x[6 : 6 + n], x[6 + n :]
        return x[0:3], x[3:6], x[6 : 6 + n], x[6 + n : 12 + 2 * n]

    def lag_states(self, x: NDArray) -> NDArray | None:
        """The aerodynamic lag states of a state, per strip.

        Parameters
        ----------
        x : ndarray, shape (state_size,)
            State.

        Returns
        -------
        ndarray, shape (n_strips, lags_per_strip) or None
            [Wagner, Küssner] states of each strip (lift coefficients, -); None for
            quasi-steady strips.
        """
        if self.unsteady is None:
            return None
        shape = (len(self.strips.station), self.unsteady.lags_per_strip)
        return x[self.mechanical_size :].reshape(shape)

    def pack(
        self, R: NDArray, angles: NDArray, q: NDArray, p: NDArray, lag: NDArray | None = None
    ) -> NDArray:
        """Join R_f, θ_f, q, p and the lag states into a state.

        Parameters
        ----------
        R, angles, q, p : ndarray
            Position (m), Euler angles (rad), elastic coordinates, momenta.
        lag : ndarray, shape (n_strips, lags_per_strip), optional
            Lag states of unsteady strips; zero when not given (see `lags_at_rest` for
            the states of a steady flow).

        Returns
        -------
        ndarray, shape (state_size,)
            State.
        """
        if self.unsteady is None:
            return np.concatenate([R, angles, q, p])
        z = np.zeros(self.lag_size) if lag is None else np.ravel(lag)
        return np.concatenate([R, angles, q, p, z])

    def state_from_velocities(
        self,
        R: NDArray,
        angles: NDArray,
        q: NDArray,
        V: NDArray,
        controls: NDArray | None = None,
    ) -> NDArray:
        """The state whose momenta are p = M(q) V, its lag states at rest.

        Parameters
        ----------
        R, angles : ndarray, shape (3,)
            Position (m) and Euler angles (rad).
        q : ndarray, shape (n,)
            Elastic coordinates.
        V : ndarray, shape (6 + n,)
            [V_f, Ω_f, s] (m/s, rad/s, 1/s).
        controls : ndarray, shape (4,), optional
            Controls (rad, throttle) whose lift the Wagner states hold at rest; zero when
            not given. Unused with quasi-steady strips.

        Returns
        -------
        ndarray, shape (state_size,)
            State.
        """
        p = mass_matrix(self.structure.nodes, q) @ V
        if self.unsteady is None:
            return self.pack(R, angles, q, p)
        u = np.zeros(4) if controls is None else controls
        return self.pack(R, angles, q, p, steady_lags(self, V, q, u))


def build_flight_model(aircraft: Aircraft, structure: Structure | None = None) -> FlightModel:
    """Assemble the flight model of an aircraft.

    Parameters
    ----------
    aircraft : Aircraft
        The validated model.
    structure : Structure, optional
        Its structure, if already built.

    Returns
    -------
    FlightModel
        Structure, strips and engines.
    """
    structure = build_structure(aircraft) if structure is None else structure
    n_e = structure.n_elastic
    by_name = {b.name: b for b in structure.beams}
    positions, directions, maxima, Phis, Thetas = [], [], [], [], []
    for e in aircraft.engines:
        p = np.array(e.position)
        d = np.array(e.direction)
        positions.append(p)
        directions.append(d / np.linalg.norm(d))
        maxima.append(e.max_thrust)
        if e.component is None:
            Phis.append(np.zeros((3, n_e)))
            Thetas.append(np.zeros((3, n_e)))
        else:
            Phi, Theta = by_name[e.component].point_motion(np.array([e.station]), p[None])
            Phis.append(Phi[0])
            Thetas.append(Theta[0])
    m = len(positions)
    strips = build_strips(aircraft, structure)
    unsteady = None
    if aircraft.aerodynamics == "unsteady":
        unsteady = UnsteadySettings.from_schema(aircraft.indicial)
    apparent = apparent_mass_matrix(strips) if unsteady and unsteady.apparent_mass else None
    return FlightModel(
        aircraft=aircraft,
        structure=structure,
        strips=strips,
        engine_position=np.array(positions).reshape(m, 3),
        engine_direction=np.array(directions).reshape(m, 3),
        engine_max=np.array(maxima),
        engine_Phi=np.array(Phis).reshape(m, 3, n_e),
        engine_Theta=np.array(Thetas).reshape(m, 3, n_e),
        unsteady=unsteady,
        apparent_mass=apparent,
    )


def gust_points(model: FlightModel) -> NDArray[np.float64]:
    """Where each strip samples the gust field, undeformed, body axes (m).

    Quasi-steady strips take the gust at their a.c.; unsteady strips at their leading
    edge (a quarter chord ahead of the a.c.), where Küssner's function starts: a gust
    front reaching that point starts the strip's lift build-up.

    Parameters
    ----------
    model : FlightModel
        The flight model.

    Returns
    -------
    ndarray, shape (n_strips, 3)
        Sampling points (m), to which the elastic displacement Φ q is added.
    """
    strips = model.strips
    if model.unsteady is None:
        return strips.position
    return strips.position - (0.25 * strips.chord)[:, None] * strips.aft


def steady_lags(model: FlightModel, V: NDArray, q: NDArray, controls: NDArray) -> NDArray:
    """The lag states at rest in still air: each Wagner state holds its strip's input.

    Parameters
    ----------
    model : FlightModel
        A flight model with unsteady strips.
    V : ndarray, shape (6 + n,)
        [V_f, Ω_f, s].
    q : ndarray, shape (n,)
        Elastic coordinates.
    controls : ndarray, shape (4,)
        [elevator, aileron, rudder] (rad) and throttle.

    Returns
    -------
    ndarray, shape (n_strips, lags_per_strip)
        Wagner states equal to the motion's lift coefficient, Küssner states zero (-).
    """
    assert model.unsteady is not None, "steady_lags needs unsteady strips"
    state = unsteady_strip_loads(
        model.strips, model.unsteady, V[0:3], V[3:6], q, V[6:], controls[:3], 1.0
    )
    return lags_at_rest(model.unsteady, state.c_motion, state.c_gust)


def _generalize(position: NDArray, force: NDArray, moment: NDArray, Phi: NDArray,
                Theta: NDArray) -> tuple[NDArray, NDArray, NDArray]:  # fmt: skip
    F = force.sum(axis=0)
    M = cross(position, force).sum(axis=0) + moment.sum(axis=0)
    Q = np.einsum("nia,ni->a", Phi, force) + np.einsum("nia,ni->a", Theta, moment)
    return F, M, Q


def generalized_forces(
    model: FlightModel,
    angles: NDArray,
    V: NDArray,
    q: NDArray,
    controls: NDArray,
    density: float,
    R: NDArray | None = None,
    t: float = 0.0,
    wind: WindField | None = None,
    parts: tuple[str, ...] = ("aero", "gravity", "thrust"),
    lag: NDArray | None = None,
) -> tuple[NDArray, NDArray, NDArray]:
    """Generalized forces F, M, Q of aerodynamics, gravity and thrust.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    angles : ndarray, shape (3,)
        Euler angles (rad).
    V : ndarray, shape (6 + n,)
        [V_f, Ω_f, s].
    q : ndarray, shape (n,)
        Elastic coordinates.
    controls : ndarray, shape (4,)
        [elevator, aileron, rudder] (rad) and throttle (-).
    density : float
        Air density (kg/m³).
    R : ndarray, shape (3,), optional
        Inertial position of O_f (m), needed with `wind`.
    t : float, optional
        Time (s), passed to `wind`.
    wind : callable, optional
        Wind field, inertial positions and time to inertial air velocity (m/s).
    parts : tuple of str, optional
        Which of "aero", "gravity", "thrust" to include.
    lag : ndarray, shape (n_strips, lags_per_strip), optional
        Lag states of unsteady strips (`FlightModel.lag_states`); None: at rest, the
        quasi-steady lift. Unused with quasi-steady strips.

    Returns
    -------
    F, M : ndarray, shape (3,)
        Resultant force (N) and moment about O_f (N·m), body axes.
    Q : ndarray, shape (n,)
        Generalized elastic forces.
    """
    F, M, Q, _ = forces_and_lag_rates(model, angles, V, q, controls, density, R, t, wind,
                                       parts, lag)  # fmt: skip
    return F, M, Q


def forces_and_lag_rates(
    model: FlightModel,
    angles: NDArray,
    V: NDArray,
    q: NDArray,
    controls: NDArray,
    density: float,
    R: NDArray | None,
    t: float,
    wind: WindField | None,
    parts: tuple[str, ...],
    lag: NDArray | None,
) -> tuple[NDArray, NDArray, NDArray, NDArray | None]:
    """`generalized_forces` and, with unsteady strips and lag states, their rates dz/dt.

    Parameters
    ----------
    model, angles, V, q, controls, density, R, t, wind, parts, lag
        As `generalized_forces` (all given, none optional).

    Returns
    -------
    F, M, Q : ndarray
        As `generalized_forces`.
    dz : ndarray, shape (n_strips, lags_per_strip) or None
        Rates of the lag states; None with quasi-steady strips, without strips, without
        "aero" in `parts` or with `lag` None.
    """
    V_f, Omega, s = V[0:3], V[3:6], V[6:]
    dz = None
    C = rotation_to_body(angles)
    F = np.zeros(3, dtype=np.result_type(V, q, angles, controls))
    M = np.zeros_like(F)
    Q = np.zeros(model.n_elastic, dtype=F.dtype)
    if "aero" in parts and len(model.strips.station):
        wind_body = None
        if wind is not None:
            r_now = gust_points(model) + model.strips.Phi @ q
            inertial = (R if R is not None else np.zeros(3)) + r_now @ C
            wind_body = wind(inertial, t) @ C.T
        if model.unsteady is None:
            force, moment, position = strip_loads(
                model.strips, V_f, Omega, q, s, controls[:3], density, wind_body
            )
        else:
            state = unsteady_strip_loads(model.strips, model.unsteady, V_f, Omega, q, s,
                                         controls[:3], density, wind_body, lag)  # fmt: skip
            force, moment, position = state.force, state.moment, state.position
            if lag is not None:
                n_w = model.unsteady.wagner.terms
                dz = np.concatenate(
                    [
                        lag_rates(model.unsteady.wagner, state.c_motion, lag[:, :n_w],
                                  state.clock),
                        lag_rates(model.unsteady.kussner, state.c_gust, lag[:, n_w:],
                                  state.clock),
                    ],
                    axis=1,
                )  # fmt: skip
        dF, dM, dQ = _generalize(position, force, moment, model.strips.Phi, model.strips.Theta)
        F, M, Q = F + dF, M + dM, Q + dQ
    if "gravity" in parts:
        nodes = model.structure.nodes
        g_body = C @ np.array([0.0, 0.0, model.gravity])
        force = nodes.mass[:, None] * g_body[None, :]
        position = nodes.position + nodes.Phi @ q
        dF, dM, dQ = _generalize(position, force, np.zeros_like(force), nodes.Phi, nodes.Theta)
        F, M, Q = F + dF, M + dM, Q + dQ
    if "thrust" in parts and len(model.engine_max):
        rotation = model.engine_Theta @ q
        direction = model.engine_direction + cross(rotation, model.engine_direction)
        force = (controls[3] * model.engine_max)[:, None] * direction
        position = model.engine_position + model.engine_Phi @ q
        dF, dM, dQ = _generalize(position, force, np.zeros_like(force), model.engine_Phi,
                                 model.engine_Theta)  # fmt: skip
        F, M, Q = F + dF, M + dM, Q + dQ
    return F, M, Q, dz


def strip_forces(
    model: FlightModel,
    x: NDArray,
    xdot: NDArray,
    controls: NDArray,
    density: float,
    t: float = 0.0,
    wind: WindField | None = None,
) -> tuple[NDArray, NDArray, NDArray]:
    """The aerodynamic force and moment on every strip at a state, as `rhs` applies them.

    Quasi-steady strips: `flexloads.aero.strips.strip_loads`. Unsteady strips: the loads of
    `unsteady_strip_loads` with the state's lag states, plus each strip's share of the
    apparent-mass force −ρ M_a(q) dV/dt that `rhs` keeps on its left-hand side: −ρ π b² Δy
    n (n·a_mid) at mid-chord and −ρ π b⁴/8 Δy t (t·α̈) in pitch
    (`flexloads.aero.strips.ApparentMassTerms.loads`), with dV/dt = M⁻¹ dp/dt from `xdot`,
    on the deformed strip as `rhs`'s M_a(q). Summed into generalized forces, they give the
    momentum rates of `rhs` exactly, deformed or not (for loads by summation of forces,
    `flexloads.loads.summation`).

    Parameters
    ----------
    model : FlightModel
        The flight model.
    x, xdot : ndarray, shape (state_size,)
        State and its time derivative (`rhs`); `xdot` is read only for the apparent mass.
    controls : ndarray, shape (4,)
        [elevator, aileron, rudder] (rad) and throttle (-).
    density : float
        Air density (kg/m³).
    t : float, optional
        Time (s), passed to `wind`.
    wind : callable, optional
        Wind field, inertial positions and time to inertial air velocity (m/s).

    Returns
    -------
    force, moment, position : ndarray, shape (n_strips, 3)
        Force at and moment about the deformed a.c. (N, N·m), and its position (m), body
        axes.
    """
    R, angles, q, p = model.unpack(x)
    V = velocities(model, q, p)
    strips = model.strips
    wind_body = None
    if wind is not None:
        C = rotation_to_body(angles)
        wind_body = wind(R + (gust_points(model) + strips.Phi @ q) @ C, t) @ C.T
    if model.unsteady is None:
        return strip_loads(strips, V[0:3], V[3:6], q, V[6:], controls[:3], density, wind_body)
    state = unsteady_strip_loads(strips, model.unsteady, V[0:3], V[3:6], q, V[6:],
                                 controls[:3], density, wind_body, model.lag_states(x))  # fmt: skip
    force, moment = state.force, state.moment
    if model.apparent_mass is not None:
        # The same terms, on the same deformed strip, as the M_a(q) of `rhs`.
        V_dot = np.linalg.solve(mass_matrix(model.structure.nodes, q), model.unpack(xdot)[3])
        f_mass, m_mass = apparent_mass_terms(strips, q).loads(V_dot, density)
        force, moment = force + f_mass, moment + m_mass
    return force, moment, state.position


def apparent_mass_rates(model: FlightModel, q: NDArray, f: NDArray, density: float) -> NDArray:
    """dp/dt with the strips' apparent mass on the left-hand side: M (M + ρ M_a)⁻¹ f.

    The non-circulatory force −ρ M_a(q) dV/dt, M_a(q) on the strips deformed by q as
    `strip_forces` applies it, with dV/dt = M⁻¹ dp/dt (the rates of M(q) and M_a(q) left
    out of the acceleration: products of the elastic rate s with the velocities), gives
    (I + ρ M_a M⁻¹) dp/dt = f.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    q : ndarray, shape (n,)
        Elastic coordinates.
    f : ndarray, shape (6 + n,)
        Momentum rates without apparent mass (`momentum_rates`).
    density : float
        Air density (kg/m³).

    Returns
    -------
    ndarray, shape (6 + n,)
        dp/dt; `f` itself when the model has no apparent mass.
    """
    if model.apparent_mass is None:
        return f
    M = mass_matrix(model.structure.nodes, q)
    return M @ np.linalg.solve(M + density * apparent_mass_matrix(model.strips, q), f)


def momentum_rates(
    model: FlightModel,
    q: NDArray,
    V: NDArray,
    p: NDArray,
    F: NDArray,
    M: NDArray,
    Q: NDArray,
) -> NDArray:
    """dp/dt of Eqs. (13)-(14) for given generalized forces.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    q : ndarray, shape (n,)
        Elastic coordinates.
    V : ndarray, shape (6 + n,)
        Velocities [V_f, Ω_f, s].
    p : ndarray, shape (6 + n,)
        Momenta M(q) V.
    F, M : ndarray, shape (3,)
        Resultant force and moment, body axes.
    Q : ndarray, shape (n,)
        Generalized elastic forces.

    Returns
    -------
    ndarray, shape (6 + n,)
        [dp_V, dp_Ω, dp_s].
    """
    structure = model.structure
    nodes = structure.nodes
    V_f, Omega, s = V[0:3], V[3:6], V[6:]
    p_V, p_Omega = p[0:3], p[3:6]
    position = nodes.position + nodes.Phi @ q
    v_nodes = V_f + cross(Omega, position) + nodes.Phi @ s
    dT_dq = -np.einsum("n,nia,ni->a", nodes.mass, nodes.Phi, cross(Omega, v_nodes))
    K_ss, C_ss = structure.K[6:, 6:], structure.C[6:, 6:]
    return np.concatenate(
        [
            -cross(Omega, p_V) + F,
            -cross(V_f, p_V) - cross(Omega, p_Omega) + M,
            dT_dq - K_ss @ q - C_ss @ s + Q,
        ]
    )


def velocities(model: FlightModel, q: NDArray, p: NDArray) -> NDArray:
    """V = M(q)⁻¹ p.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    q : ndarray, shape (n,)
        Elastic coordinates.
    p : ndarray, shape (6 + n,)
        Momenta.

    Returns
    -------
    ndarray, shape (6 + n,)
        [V_f, Ω_f, s].
    """
    return np.linalg.solve(mass_matrix(model.structure.nodes, q), p)


def velocity_jacobian(model: FlightModel, x0: NDArray[np.float64]) -> NDArray[np.float64]:
    """∂V/∂x of the velocities V = M(q)⁻¹ p about a state, by complex step.

    Both δq and δp move V: with V₀ ≈ 250 m/s the term ∂(M V₀)/∂q δq is not small against δp.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    x0 : ndarray, shape (state_size,)
        The state [R_f, θ_f, q, p] (and lag states) to linearize about.

    Returns
    -------
    ndarray, shape (6 + n, state_size)
        δV = J δx (zero columns for R_f, θ_f and the lag states).
    """
    n = model.n_elastic
    _, _, q0, p0 = model.unpack(x0)
    J = np.zeros((6 + n, model.state_size))
    J[:, 6 : 12 + 2 * n] = complex_step_jacobian(lambda z: velocities(model, z[:n], z[n:]),
                                     np.concatenate([q0, p0]))  # fmt: skip
    return J


def rhs(
    model: FlightModel,
    t: float,
    x: NDArray,
    controls: NDArray,
    density: float,
    wind: WindField | None = None,
    parts: tuple[str, ...] = ("aero", "gravity", "thrust"),
) -> NDArray:
    """The right-hand side dx/dt = f(x, u, gust, t) of the nonlinear equations.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    t : float
        Time (s).
    x : ndarray, shape (state_size,)
        State [R_f, θ_f, q, p] and, with unsteady strips, the lag states.
    controls : ndarray, shape (4,)
        [elevator, aileron, rudder] (rad) and throttle (-).
    density : float
        Air density (kg/m³), held at the flight condition's.
    wind : callable, optional
        Wind (gust) field.
    parts : tuple of str, optional
        Which external forces act ("aero", "gravity", "thrust").

    Returns
    -------
    ndarray, shape (state_size,)
        dx/dt.
    """
    R, angles, q, p = model.unpack(x)
    V = velocities(model, q, p)
    if model.unsteady is None:
        F, M, Q = generalized_forces(model, angles, V, q, controls, density, R, t, wind, parts)
        dp = momentum_rates(model, q, V, p, F, M, Q)
        C = rotation_to_body(angles)
        return np.concatenate([C.T @ V[0:3], euler_rates(angles, V[3:6]), V[6:], dp])
    lag = model.lag_states(x)
    F, M, Q, dz = forces_and_lag_rates(model, angles, V, q, controls, density, R, t, wind,
                                        parts, lag)  # fmt: skip
    dp = momentum_rates(model, q, V, p, F, M, Q)
    if "aero" in parts:
        dp = apparent_mass_rates(model, q, dp, density)
    if dz is None:  # no strips, or aerodynamics left out: the lags stand still
        dz = np.zeros(model.lag_size)
    C = rotation_to_body(angles)
    return np.concatenate([C.T @ V[0:3], euler_rates(angles, V[3:6]), V[6:], dp, np.ravel(dz)])


def energy_and_momenta(model: FlightModel, x: NDArray) -> tuple[float, NDArray, NDArray]:
    """Mechanical energy T + U and the inertial linear and angular momenta.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    x : ndarray, shape (state_size,)
        State.

    Returns
    -------
    energy : float
        ½ Vᵀ M(q) V + ½ qᵀ K q (J).
    linear : ndarray, shape (3,)
        Linear momentum in inertial axes (kg·m/s).
    angular : ndarray, shape (3,)
        Angular momentum about the inertial origin, inertial axes (kg·m²/s).
    """
    R, angles, q, p = model.unpack(x)
    V = velocities(model, q, p)
    C = rotation_to_body(angles)
    energy = 0.5 * V @ p + 0.5 * q @ model.structure.K[6:, 6:] @ q
    linear = C.T @ p[0:3]
    angular = C.T @ p[3:6] + cross(R, linear)
    return float(energy), linear, angular


__all__ = [
    "FlightModel",
    "WindField",
    "apparent_mass_rates",
    "build_flight_model",
    "energy_and_momenta",
    "forces_and_lag_rates",
    "generalized_forces",
    "gust_points",
    "momentum_rates",
    "rhs",
    "steady_lags",
    "strip_forces",
    "velocities",
]
