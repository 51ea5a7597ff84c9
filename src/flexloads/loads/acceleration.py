"""Station loads by mode acceleration (MAM): retained shape functions plus residual flexibility.

With N retained elastic shape functions Φ_r (M(0)-normalized, eigenvalues Λ_r) and the
generalized forces f over V = [V_f, Ω_f, s] (aerodynamics, gravity, thrust and whatever
inertial forces of the retained motion the caller counts), the deflection is

    q_MAM = Φ_r η + G_res f,        G_res = G − Φ_r Λ_r⁻¹ Φ_rᵀ = Σ_truncated φ_t φ_tᵀ / λ_t,

η the retained coordinates (their dynamic part) and G_res f the quasi-static response of
the truncated shape functions (residual flexibility). G is the flexibility of the
structure: K⁻¹ on a clamped component's coordinates; for the free aircraft, with inertia
relief, G = Aᵀ K_c⁺ A, A = I − M(0) Φ_R Φ_Rᵀ projecting f orthogonal to the rigid-body
modes Φ_R (the rigid-body inertia balances the resultant) and K_c⁺ the inverse of K with
the body axes held. The loads are those the deflection carries through the stiffness
(MDM, `flexloads.loads.displacement`). Since Φ_tᵀ M(0) Φ_r = Φ_tᵀ M(0) Φ_R = 0, the linear
inertia M(0) V̇ of the retained and rigid-body motion adds nothing to G_res f: the applied
forces suffice for a linear structure with modal damping. In a static problem,
η = Λ_r⁻¹ Φ_rᵀ f and q_MAM = G f, the exact static deflection, whatever N.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexloads.loads.displacement import displacement_loads
from flexloads.loads.summation import StationLoads
from flexloads.modes import Modes, clamped_coordinates
from flexloads.structure import Structure


@dataclass(frozen=True)
class ModeAcceleration:
    """Retained shape functions and the residual flexibility of the truncated ones.

    Attributes
    ----------
    shapes : ndarray, shape (6 + n, N)
        Retained elastic shape functions over V = [V_f, Ω_f, s], dᵀ M(0) d = 1.
    eigenvalues : ndarray, shape (N,)
        Their eigenvalues λ = ω² (rad²/s²).
    flexibility : ndarray, shape (6 + n, 6 + n)
        G: the static deflection G f under generalized forces f (m/N and the like); with
        inertia relief for the free aircraft.
    residual : ndarray, shape (6 + n, 6 + n)
        G_res = G − Φ_r Λ_r⁻¹ Φ_rᵀ, the flexibility of the truncated shape functions.
    clamped : str or None
        Component clamped at its root, or None for the free aircraft.
    """

    shapes: NDArray[np.float64]
    eigenvalues: NDArray[np.float64]
    flexibility: NDArray[np.float64]
    residual: NDArray[np.float64]
    clamped: str | None

    def static_coordinates(self, force: ArrayLike) -> NDArray[np.float64]:
        """Retained coordinates in static equilibrium, η = Λ_r⁻¹ Φ_rᵀ f.

        Parameters
        ----------
        force : array_like, shape (6 + n,)
            Generalized forces over V (N, N·m and the elastic coordinates' units).

        Returns
        -------
        ndarray, shape (N,)
            Retained coordinates η.
        """
        return (self.shapes.T @ np.asarray(force, dtype=float)) / self.eigenvalues

    def deflection(self, eta: ArrayLike, force: ArrayLike) -> NDArray[np.float64]:
        """Elastic coordinates by mode acceleration, q = Φ_r η + G_res f (elastic part).

        Parameters
        ----------
        eta : array_like, shape (N,)
            Retained coordinates (their dynamic response).
        force : array_like, shape (6 + n,)
            Generalized forces over V at the same instant.

        Returns
        -------
        ndarray, shape (n,)
            Elastic coordinates q.
        """
        V = self.shapes @ np.asarray(eta, dtype=float)
        V = V + self.residual @ np.asarray(force, dtype=float)
        return V[6:]


def mode_acceleration(structure: Structure, modes: Modes, count: int) -> ModeAcceleration:
    """Residual flexibility of the shape functions beyond the `count` lowest.

    Parameters
    ----------
    structure : Structure
        The full-order structure the modes were solved for.
    modes : Modes
        Its shape functions (`flexloads.modes.solve_modes`), of the free aircraft or of a
        clamped component; only the `count` lowest elastic ones are used.
    count : int
        Number N of retained elastic shape functions.

    Returns
    -------
    ModeAcceleration
        The retained shapes, the flexibility G and the residual G_res.
    """
    available = modes.shapes.shape[1] - modes.n_rigid
    if not 1 <= count <= available:
        raise ValueError(f"count must be between 1 and {available}, got {count}")
    K, M0 = structure.K, structure.M0
    ndof = K.shape[0]
    G = np.zeros((ndof, ndof))
    if modes.n_rigid:
        # Body axes held: the elastic block of K alone is regular.
        G[6:, 6:] = np.linalg.inv(K[6:, 6:])
        rigid = modes.shapes[:, : modes.n_rigid]
        A = np.eye(ndof) - M0 @ rigid @ rigid.T
        G = A.T @ G @ A
    else:
        keep = 6 + clamped_coordinates(structure, modes.clamped) if modes.clamped else None
        if keep is None:
            raise ValueError("modes have no rigid-body modes and name no clamped component")
        G[np.ix_(keep, keep)] = np.linalg.inv(K[np.ix_(keep, keep)])
    G = 0.5 * (G + G.T)
    shapes = modes.shapes[:, modes.n_rigid : modes.n_rigid + count]
    lam = modes.eigenvalues[modes.n_rigid : modes.n_rigid + count]
    residual = G - (shapes / lam) @ shapes.T
    return ModeAcceleration(
        shapes=shapes,
        eigenvalues=lam,
        flexibility=G,
        residual=0.5 * (residual + residual.T),
        clamped=modes.clamped,
    )


def acceleration_loads(
    structure: Structure,
    mam: ModeAcceleration,
    eta: ArrayLike,
    force: ArrayLike,
    stations: dict[str, ArrayLike] | None = None,
    slope_step: float = 1e-5,
) -> dict[str, StationLoads]:
    """Station loads of every component by mode acceleration (MAM).

    Parameters
    ----------
    structure : Structure
        The full-order structure.
    mam : ModeAcceleration
        Retained shape functions and residual flexibility (`mode_acceleration`).
    eta : array_like, shape (N,)
        Retained coordinates at the instant (the dynamic part).
    force : array_like, shape (6 + n,)
        Generalized forces over V = [V_f, Ω_f, s] at the instant: aerodynamics, gravity,
        thrust (N, N·m and the elastic coordinates' units), plus any inertial forces of
        the retained motion beyond M(0) V̇ (which the residual flexibility annihilates).
    stations : dict of str to array_like, optional
        Stations (m) per component, as in `displacement_loads`.
    slope_step : float, optional
        Step of the central difference that gives the shear, a fraction of the length (-).

    Returns
    -------
    dict of str to StationLoads
        Per component the MDM loads (``shear``, ``bending``, ``torsion_ea`` and, on a beam
        that bends laterally, ``lateral_shear``, ``lateral_bending``; N, N·m) of the
        deflection Φ_r η + G_res f.
    """
    q = mam.deflection(eta, force)
    return displacement_loads(structure, q, stations, slope_step)


__all__ = ["ModeAcceleration", "acceleration_loads", "mode_acceleration"]
