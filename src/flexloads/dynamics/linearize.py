"""Linearization about a trimmed state, exactly, by complex step of the one nonlinear
right-hand side (`flexloads.dynamics.eom.rhs`); and the LQR regulator of Eq. (18).

    δẋ = A δx + B δu + E w,   x = [R_f, θ_f, q, p],  u = [δe, δa, δr, throttle]

w holds the upward gust velocity at each strip (the penetration delay lives in how w(t) is
formed from a gust field, `strip_gust_inputs`). Complex step: ∂f/∂x_j = Im f(x + i h e_j)/h
with h = 1e-30, exact to round-off, no step-size trade-off.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from flexloads.derivatives import complex_step_jacobian
from flexloads.dynamics.eom import FlightModel, rhs
from flexloads.dynamics.kinematics import rotation_to_body
from flexloads.dynamics.trim import TrimResult
from flexloads.files import write_npz
from flexloads.gust import strip_delays

# Eq. (18) weights of the paper (NOTES.md).
PAPER_Q_RIGID = 250.0
PAPER_R = (1e5, 1e5, 1e5, 1e6)


@dataclass(frozen=True)
class LinearModel:
    """The first-order model about a trimmed state (full order).

    Attributes
    ----------
    A : ndarray, shape (12 + 2n, 12 + 2n)
        State matrix ∂f/∂x.
    B : ndarray, shape (12 + 2n, 4)
        Control matrix ∂f/∂u, u = [elevator, aileron, rudder (rad), throttle].
    E : ndarray, shape (12 + 2n, n_strips)
        Gust matrix: per unit upward gust velocity at each strip (m/s).
    E_lateral : ndarray, shape (12 + 2n, n_strips)
        Gust matrix per unit lateral (starboard) gust velocity at each strip (m/s).
    x0 : ndarray, shape (12 + 2n,)
        The trimmed state.
    u0 : ndarray, shape (4,)
        The trimmed controls.
    drift : ndarray, shape (12 + 2n,)
        f(x0, u0): zero but for dR/dt, the trimmed flight along its path. The reference
        trajectory is x0 + drift·t, about which δx is the perturbation.
    """

    A: NDArray[np.float64]
    B: NDArray[np.float64]
    E: NDArray[np.float64]
    E_lateral: NDArray[np.float64]
    x0: NDArray[np.float64]
    u0: NDArray[np.float64]
    drift: NDArray[np.float64]

    @property
    def state_size(self) -> int:
        """12 + 2n."""
        return self.A.shape[0]


def trimmed_state(model: FlightModel, trim: TrimResult) -> NDArray[np.float64]:
    """The state vector of a trimmed condition, at the inertial origin.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    trim : TrimResult
        The trim.

    Returns
    -------
    ndarray, shape (12 + 2n,)
        [R_f = 0, θ_f, q, p = M(q) V].
    """
    return model.state_from_velocities(np.zeros(3), trim.angles, trim.q, trim.V)


def _strip_wind(w: NDArray, lateral: bool = False):
    # Gust w_k at strip k, whatever its position: upward (inertial −z) or to starboard (+y).
    def wind(positions: NDArray, t: float) -> NDArray:
        out = np.zeros(positions.shape, dtype=np.result_type(positions, w))
        if lateral:
            out[:, 1] = w
        else:
            out[:, 2] = -w
        return out

    return wind


def linearize(model: FlightModel, trim: TrimResult) -> LinearModel:
    """A, B and the gust matrix E of the equations about a trimmed state, by complex step.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    trim : TrimResult
        The trimmed state to linearize about.

    Returns
    -------
    LinearModel
        Full-order A, B, E.
    """
    x0 = trimmed_state(model, trim)
    u0 = trim.controls
    density = trim.density
    n_w = len(model.strips.station)
    A = complex_step_jacobian(lambda x: rhs(model, 0.0, x, u0, density), x0)
    B = complex_step_jacobian(lambda u: rhs(model, 0.0, x0, u, density), u0)
    still = np.zeros(n_w)
    E = complex_step_jacobian(
        lambda w: rhs(model, 0.0, x0, u0, density, wind=_strip_wind(w)), still
    )
    E_lateral = complex_step_jacobian(
        lambda w: rhs(model, 0.0, x0, u0, density, wind=_strip_wind(w, True)), still
    )
    drift = rhs(model, 0.0, x0, u0, density)
    return LinearModel(A=A, B=B, E=E, E_lateral=E_lateral, x0=x0, u0=u0, drift=drift)


def strip_gust_inputs(
    model: FlightModel, trim: TrimResult, gust, times: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Upward gust velocity at every strip along the trimmed straight flight path.

    Each strip's inertial position moves with the trimmed velocity, so it meets a frozen
    gust field at its own time: the penetration delay.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    trim : TrimResult
        The trimmed state (attitude, deformation, velocity).
    gust : callable
        Wind field: inertial positions (n, 3) and time to inertial air velocity.
    times : ndarray, shape (m,)
        Times (s).

    Returns
    -------
    ndarray, shape (m, n_strips)
        Gust velocity (m/s) at each strip and time: upward for a vertical gust, to
        starboard for a lateral one (``gust.direction``), the input of `E` or
        `E_lateral`.
    """
    C = rotation_to_body(trim.angles)
    body = model.strips.position + model.strips.Phi @ trim.q
    inertial = body @ C
    velocity = C.T @ trim.V[0:3]
    lateral = getattr(gust, "direction", "vertical") == "lateral"
    out = np.zeros((len(times), len(body)))
    for i, t in enumerate(times):
        air = gust(inertial + t * velocity, t)
        out[i] = air[:, 1] if lateral else -air[:, 2]
    return out


def strip_delays_along_path(model: FlightModel, trim: TrimResult) -> NDArray[np.float64]:
    """Time for a frozen gust field to travel from the foremost strip to each strip (s).

    Measured along the trimmed flight path: the aircraft flies through the field at its
    trimmed velocity, as `strip_gust_inputs` lets it.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    trim : TrimResult
        The trimmed state (attitude, deformation, velocity).

    Returns
    -------
    ndarray, shape (n_strips,)
        τ_k ≥ 0 (s), zero for the foremost strip.
    """
    C = rotation_to_body(trim.angles)
    path = C.T @ trim.V[0:3]
    speed = float(np.linalg.norm(path))
    inertial = (model.strips.position + model.strips.Phi @ trim.q) @ C
    return strip_delays(inertial @ (path / speed), speed)


def lqr_gain(
    A: NDArray[np.float64],
    B: NDArray[np.float64],
    Q: NDArray[np.float64],
    R: NDArray[np.float64],
) -> NDArray[np.float64]:
    """LQR gain G of u = −G x minimizing ∫ xᵀQx + uᵀRu dt (Eq. (18)).

    Parameters
    ----------
    A : ndarray, shape (n, n)
        State matrix.
    B : ndarray, shape (n, m)
        Control matrix.
    Q : ndarray, shape (n, n)
        State weight, positive semi-definite.
    R : ndarray, shape (m, m)
        Control weight, positive definite.

    Returns
    -------
    ndarray, shape (m, n)
        G = R⁻¹ Bᵀ P with P the stabilizing solution of the continuous Riccati equation.

    Raises
    ------
    LQRError
        If the Riccati equation has no stabilizing solution that scipy can find (weights
        many decades apart, an unstabilizable pair (A, B)).
    """
    try:
        with warnings.catch_warnings():  # scipy's casts warn on the way to a failure
            warnings.simplefilter("ignore", RuntimeWarning)
            P = scipy.linalg.solve_continuous_are(A, B, Q, R)
            return np.linalg.solve(R, B.T @ P)
    except (np.linalg.LinAlgError, ValueError) as exc:
        problem = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise LQRError(f"no LQR gain with these weights ({problem})") from None


class LQRError(ValueError):
    """The Riccati equation of the LQR has no (computable) stabilizing solution."""


def lqr_weights(
    state_size: int,
    rigid: float = PAPER_Q_RIGID,
    controls: tuple[float, float, float, float] = PAPER_R,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Weights of Eq. (18): Q on the rigid-body displacements [R_f, θ_f], R on the controls.

    Parameters
    ----------
    state_size : int
        Number of states (12 + 2n full order, 12 + 2N reduced).
    rigid : float, optional
        Q's diagonal on the six rigid-body displacements (the paper: 250), > 0.
    controls : tuple of 4 float, optional
        R's diagonal on [elevator, aileron, rudder, thrust] (the paper: 1e5, 1e5, 1e5, 1e6),
        each > 0.

    Returns
    -------
    Q, R : ndarray
        Q (state_size × state_size), zero but for the first six diagonal entries; R (4 × 4).
    """
    controls = tuple(float(c) for c in controls)
    if not (np.isfinite(rigid) and rigid > 0):
        raise ValueError(f"the rigid-body weight must be positive, got {rigid}")
    if len(controls) != 4 or not all(np.isfinite(c) and c > 0 for c in controls):
        raise ValueError(f"four positive control weights are needed, got {controls}")
    Q = np.zeros((state_size, state_size))
    Q[np.arange(6), np.arange(6)] = rigid
    return Q, np.diag(controls)


def paper_weights(linear: LinearModel) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The paper's Q = 250 I on the rigid-body displacements [R_f, θ_f] and R = diag(...).

    Parameters
    ----------
    linear : LinearModel
        The linear model (for the state size).

    Returns
    -------
    Q, R : ndarray
        Weights of Eq. (18): Q (n × n), zero but for the first six diagonal entries;
        R = diag[1e5, 1e5, 1e5, 1e6] on [elevator, aileron, rudder, thrust].
    """
    return lqr_weights(linear.state_size)


@dataclass(frozen=True)
class ReducedLinearModel:
    """The first-order model reduced to retained aircraft shape functions (Eq. (17)).

    State x_r = [R_f, θ_f, ξ, p_V, p_Ω, p_η]: q = D_e ξ and the momenta projected on the
    retained velocities, p_r = Tᵀ p with V = T v, T = blockdiag(I₆, D_e) (the paper: 6 + 18
    = 24 DOF, 48 states).

    Attributes
    ----------
    A, B, E, E_lateral : ndarray
        Reduced state, control and (vertical, lateral) gust matrices.
    expand : ndarray, shape (12 + 2n, 12 + 2N)
        Ψ: full-order perturbation x = Ψ x_r.
    basis : ndarray, shape (6 + n, 6 + N)
        T.
    """

    A: NDArray[np.float64]
    B: NDArray[np.float64]
    E: NDArray[np.float64]
    E_lateral: NDArray[np.float64]
    expand: NDArray[np.float64]
    basis: NDArray[np.float64]


def reduce_linear_model(
    model: FlightModel, trim: TrimResult, linear: LinearModel, basis: NDArray[np.float64]
) -> ReducedLinearModel:
    """Project the full-order linear model on retained shape functions (Galerkin).

    With δV = T δv and δq = D_e δξ, the momenta are δp = M(q₀) T δv + N D_e δξ where
    N = ∂(M(q) V₀)/∂q (taken by complex step); the momentum equations are projected with
    Tᵀ, the elastic kinematics with a left inverse of D_e. With every shape function
    retained the reduced model has exactly the full model's eigenvalues.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    trim : TrimResult
        The trimmed state.
    linear : LinearModel
        Its full-order linearization.
    basis : ndarray, shape (6 + n, 6 + N)
        T, e.g. `flexloads.modes.reduce_model(...).basis`.

    Returns
    -------
    ReducedLinearModel
        Reduced matrices and the expansion Ψ.
    """
    from flexloads.structure.inertia import mass_matrix

    n = model.n_elastic
    T = np.asarray(basis, dtype=float)
    D_e = T[6:, 6:]
    N_keep = D_e.shape[1]
    M = mass_matrix(model.structure.nodes, trim.q)
    # N = ∂(M(q) V0)/∂q at q0
    N = complex_step_jacobian(lambda q: mass_matrix(model.structure.nodes, q) @ trim.V, trim.q)
    M_r = T.T @ M @ T
    MT = M @ T
    # x = Ψ x_r: δp = M T M_r⁻¹ p_r + (I − M T M_r⁻¹ Tᵀ) N D_e ξ
    MT_Mr_inv = np.linalg.solve(M_r.T, MT.T).T
    size, size_r = 12 + 2 * n, 12 + 2 * N_keep
    Psi = np.zeros((size, size_r))
    Psi[0:6, 0:6] = np.eye(6)
    Psi[6 : 6 + n, 6 : 6 + N_keep] = D_e
    Psi[6 + n :, 6 : 6 + N_keep] = (np.eye(6 + n) - MT_Mr_inv @ T.T) @ N @ D_e
    Psi[6 + n :, 6 + N_keep :] = MT_Mr_inv
    W = np.zeros((size_r, size))
    W[0:6, 0:6] = np.eye(6)
    W[6 : 6 + N_keep, 6 : 6 + n] = np.linalg.pinv(D_e)
    W[6 + N_keep :, 6 + n :] = T.T
    return ReducedLinearModel(
        A=W @ linear.A @ Psi, B=W @ linear.B, E=W @ linear.E, E_lateral=W @ linear.E_lateral,
        expand=Psi, basis=T,
    )  # fmt: skip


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


def to_statespace(linear: LinearModel | ReducedLinearModel, gust_columns: bool = True):
    """The model as a python-control ``StateSpace`` with outputs the full state.

    Parameters
    ----------
    linear : LinearModel or ReducedLinearModel
        The full-order or the reduced linear model.
    gust_columns : bool, optional
        Append the per-strip gust inputs after the four controls.

    Returns
    -------
    control.StateSpace
        ẋ = A x + [B E E_lateral] [u; w; w_lateral], y = x (python-control must be
        installed).
    """
    import control  # optional: only this export needs it

    inputs = np.hstack([linear.B, linear.E, linear.E_lateral]) if gust_columns else linear.B
    n = linear.A.shape[0]
    return control.ss(linear.A, inputs, np.eye(n), np.zeros((n, inputs.shape[1])))
