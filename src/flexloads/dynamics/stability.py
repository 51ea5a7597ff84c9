"""Stability of the free, trimmed aircraft over an airspeed sweep: open- and closed-loop
eigenvalues of the first-order model, modes followed by their shapes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from flexloads.dynamics.eom import FlightModel
from flexloads.dynamics.linearize import PAPER_Q_RIGID, PAPER_R, linearize, lqr_gain, lqr_weights
from flexloads.dynamics.trim import TrimCondition, trim


def neutral_roots(roots: NDArray[np.complex128]) -> NDArray[np.bool_]:
    """Which roots are neutral: |λ| < 1e-9 max(|λ|, 1 1/s).

    The free aircraft's position and heading appear in no force, so their columns of A are
    zero and their roots come out exactly 0. The slowest true mode of the twin-jet (the
    spiral, 2.0e-3 1/s) is 1.5e-6 of its fastest (1337 1/s): a tolerance of 1e-6 would
    nearly take it for neutral, 1e-9 leaves three decades.

    Parameters
    ----------
    roots : ndarray, shape (r,)
        Eigenvalues (1/s).

    Returns
    -------
    ndarray of bool, shape (r,)
        True where neutral.
    """
    size = np.abs(roots)
    return size < 1e-9 * max(float(size.max(initial=0.0)), 1.0)


@dataclass(frozen=True)
class FreeAircraftSweep:
    """Eigenvalues of the trimmed aircraft against airspeed.

    Attributes
    ----------
    airspeed : ndarray, shape (k,)
        Airspeeds (m/s).
    eigenvalues : ndarray, shape (k, 12 + 2n)
        Eigenvalues, columns tracked mode by mode (1/s).
    unstable_from : float or None
        Lowest airspeed of the sweep at which a root other than the four neutral ones
        (position and heading) has a positive real part (m/s).
    """

    airspeed: NDArray[np.float64]
    eigenvalues: NDArray[np.complex128]
    unstable_from: float | None

    @property
    def frequency_hz(self) -> NDArray[np.float64]:
        """V-f data: |Im λ| / 2π of every tracked root (Hz), shape (k, 12 + 2n)."""
        return np.abs(self.eigenvalues.imag) / (2 * np.pi)

    @property
    def g(self) -> NDArray[np.float64]:
        """V-g data in the flutter convention: g = 2 Re λ / |Im λ|, positive unstable (NaN real)."""
        omega = np.abs(self.eigenvalues.imag)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(omega > 0, 2 * self.eigenvalues.real / omega, np.nan)

    @property
    def damping_ratio(self) -> NDArray[np.float64]:
        """V-g data: ζ = −Re λ / |λ| of every tracked root (NaN for a zero root)."""
        size = np.abs(self.eigenvalues)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(size > 0, -self.eigenvalues.real / size, np.nan)


def free_aircraft_sweep(
    model: FlightModel,
    airspeeds: NDArray[np.float64],
    altitude: float,
    closed_loop: bool = False,
    lqr_rigid: float = PAPER_Q_RIGID,
    lqr_controls: tuple[float, float, float, float] = PAPER_R,
) -> FreeAircraftSweep:
    """Trim, linearize and solve the eigenvalues at every airspeed.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    airspeeds : ndarray, shape (k,)
        Increasing airspeeds (m/s); each must be trimmable.
    altitude : float
        Altitude (m).
    closed_loop : bool, optional
        With the LQR of Eq. (18), recomputed at each airspeed.
    lqr_rigid : float, optional
        Q on the rigid-body displacements (the paper's 250).
    lqr_controls : tuple of 4 float, optional
        R on elevator, aileron, rudder, thrust (the paper's 1e5, 1e5, 1e5, 1e6).

    Returns
    -------
    FreeAircraftSweep
        Tracked eigenvalues and the lowest unstable airspeed of the sweep.
    """
    speeds = np.asarray(airspeeds, dtype=float)
    tracked, previous, unstable = [], None, None
    for V in speeds:
        linear = linearize(model, trim(model, TrimCondition(float(V), altitude)))
        A = linear.A
        if closed_loop:
            weights = lqr_weights(linear.state_size, lqr_rigid, lqr_controls)
            A = A - linear.B @ lqr_gain(linear.A, linear.B, *weights)
        lam, X = scipy.linalg.eig(A)
        X = X / np.linalg.norm(X, axis=0)
        if previous is not None:
            _, order = linear_sum_assignment(-(np.abs(previous.conj().T @ X) ** 2))
            lam, X = lam[order], X[:, order]
        tracked.append(lam)
        previous = X
        neutral = neutral_roots(lam)
        if unstable is None and np.any(lam.real[~neutral] > 1e-9 * np.abs(lam).max()):
            unstable = float(V)
    return FreeAircraftSweep(airspeed=speeds, eigenvalues=np.array(tracked), unstable_from=unstable)
