"""Structural damping matrix of the elastic coordinates.

``modal`` damping gives every elastic aircraft shape function of the free aircraft (the
free-free modes of [K − λ M(0)] d = 0) the same ratio ζ and leaves the six rigid-body
modes undamped:

    C = M Φ_e diag(2 ζ ω_i) Φ_eᵀ M,

Φ_e the M(0)-normalized elastic modes. The elastic modes are M-orthogonal to the rigid
body (whose modes have s = 0), so the rigid rows of M Φ_e vanish: C has rigid rows and
columns zero and its elastic block is C_ss = M̃ D diag(2ζω) Dᵀ M̃, with
M̃ = M_ss − M_sr M_rr⁻¹ M_rs (the mass of the elastic coordinates with the rigid-body
momentum held at zero) and D the M̃-normalized eigenvectors of (K_ss, M̃). All n modes of
the full-order model are used, so the form is exact for every one of them, the
highest included: no mode is left undamped and none gets more than ζ.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from flexloads.model.schema import Damping


def modal_damping_block(
    K: NDArray[np.float64], M: NDArray[np.float64], ratio: float
) -> NDArray[np.float64]:
    """C = M D diag(2ζω) Dᵀ M for the modes of (K, M): the ratio ζ in every one.

    Parameters
    ----------
    K : ndarray, shape (m, m)
        Symmetric positive semi-definite stiffness.
    M : ndarray, shape (m, m)
        Symmetric positive definite mass.
    ratio : float
        Damping ratio ζ (-).

    Returns
    -------
    ndarray, shape (m, m)
        Symmetric damping matrix; Dᵀ C D = diag(2ζω) for the M-normalized modes D.
    """
    if ratio == 0.0 or K.shape[0] == 0:
        return np.zeros_like(K)
    lam, D = scipy.linalg.eigh(K, M)
    # A zero-frequency mode (a mechanism) gets no damping, as the rigid body.
    omega = np.sqrt(np.clip(lam, 0.0, None))
    MD = M @ D
    C = (MD * (2.0 * ratio * omega)) @ MD.T
    return 0.5 * (C + C.T)


def elastic_mass(M0: NDArray[np.float64]) -> NDArray[np.float64]:
    """Mass of the elastic coordinates with the rigid-body momentum held at zero.

    Parameters
    ----------
    M0 : ndarray, shape (6 + n, 6 + n)
        Mass matrix at q = 0 over V = [V_f, Ω_f, s].

    Returns
    -------
    ndarray, shape (n, n)
        M̃ = M_ss − M_sr M_rr⁻¹ M_rs (kg-like units of M_ss); the free aircraft's elastic
        modes are the eigenvectors of (K_ss, M̃).
    """
    M_rr, M_rs, M_ss = M0[:6, :6], M0[:6, 6:], M0[6:, 6:]
    M_tilde = M_ss - M_rs.T @ np.linalg.solve(M_rr, M_rs)
    return 0.5 * (M_tilde + M_tilde.T)


def damping_matrix(
    K: NDArray[np.float64], M0: NDArray[np.float64], setting: Damping
) -> NDArray[np.float64]:
    """Damping matrix C of the free aircraft over V = [V_f, Ω_f, s].

    Internal dissipation depends on the elastic velocities s alone (a Rayleigh function
    ½ sᵀ C_ss s), so it puts no force on the rigid-body momenta: rigid rows and columns
    are zero. ``modal`` damping is exact for the free aircraft (module docstring).

    Parameters
    ----------
    K : ndarray, shape (6 + n, 6 + n)
        Stiffness matrix.
    M0 : ndarray, shape (6 + n, 6 + n)
        Mass matrix at q = 0 (rigid block M_rr positive definite).
    setting : Damping
        The model's damping setting.

    Returns
    -------
    ndarray, shape (6 + n, 6 + n)
        Symmetric positive semi-definite damping (N·s/m per unit s).
    """
    C = np.zeros_like(K)
    if setting.kind == "stiffness_proportional":
        C[6:, 6:] = setting.beta * K[6:, 6:]
    elif setting.kind == "modal" and setting.ratio > 0.0:
        C[6:, 6:] = modal_damping_block(K[6:, 6:], elastic_mass(M0), setting.ratio)
    return C


def held_damping_matrix(
    K: NDArray[np.float64],
    M0: NDArray[np.float64],
    setting: Damping,
    coordinates: ArrayLike,
) -> NDArray[np.float64]:
    """Damping of some elastic coordinates with the rigid body and all others held.

    For a component clamped at its root (or the restrained aircraft) the shape functions
    are the modes of (K, M(0)) restricted to its coordinates, not the free aircraft's:
    ``modal`` damping is rebuilt from them, so that each of them has the ratio ζ.
    ``stiffness_proportional`` is the same restriction of β K either way.

    Parameters
    ----------
    K : ndarray, shape (6 + n, 6 + n)
        Stiffness matrix.
    M0 : ndarray, shape (6 + n, 6 + n)
        Mass matrix at q = 0.
    setting : Damping
        The model's damping setting.
    coordinates : array_like of int, shape (m,)
        Indices into s (0-based, elastic coordinates only) of the coordinates that move.

    Returns
    -------
    ndarray, shape (m, m)
        Damping over those coordinates (N·s/m per unit s).
    """
    idx = 6 + np.asarray(coordinates, dtype=int)
    sub = np.ix_(idx, idx)
    if setting.kind == "stiffness_proportional":
        return setting.beta * K[sub]
    if setting.kind == "modal" and setting.ratio > 0.0:
        return modal_damping_block(K[sub], M0[sub], setting.ratio)
    return np.zeros((len(idx), len(idx)))
