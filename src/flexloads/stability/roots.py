"""One criterion for the roots of every stability question: zero, real, unstable or undamped
within round-off, and one convention for their damping ratio."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

ROUNDOFF_TOLERANCE = 1e-10
"""Relative size below which a root, or a part of one, is zero within round-off.

Measured: the undamped elastic modes of the restrained twin-jet (no structural damping, no
strips on the fuselage) come out at |σ| ≤ 6.7e-16 max|λ| over a 5-400 m/s sweep, those of
a cantilever with strips and the a.c. on the e.a at ≤ 1.5e-16 max|λ|; the position and
heading roots of the free twin-jet exactly 0. The smallest physical values to keep: the
free twin-jet's spiral, 2.4e-7 max|λ| at 150 m/s (2 400 times above the tolerance), and a
mode of damping ratio ζ = 1e-6, σ = 1e-6 |λ|, which is resolved above 1e-4 max|λ|
(above 0.02 Hz for the twin-jet, whose max|λ| is 787 1/s restrained, 1337 1/s free, and
whose lowest elastic mode is above 1 Hz). The tolerance is 1.5e5 times the round-off
measured.
"""


def root_scale(roots: NDArray[np.complex128], floor: float = 1.0) -> float:
    """The size the round-off of a set of roots is relative to: max(max|λ|, floor).

    Parameters
    ----------
    roots : ndarray, shape (r,)
        Eigenvalues (1/s, or any unit when `floor` is 0).
    floor : float, optional
        Smallest scale (the roots' unit; 1 1/s for eigenvalues of a state matrix, so that a
        set of roots all near zero is not scaled to its own round-off).

    Returns
    -------
    float
        The scale, positive unless every root and the floor are zero.
    """
    return max(float(np.abs(roots).max(initial=0.0)), floor)


def neutral_roots(roots: NDArray[np.complex128], scale: float | None = None) -> NDArray[np.bool_]:
    """Which roots are zero within round-off: |λ| ≤ `ROUNDOFF_TOLERANCE` · scale.

    The free aircraft's position and heading appear in no force, so their columns of A are
    zero and their roots come out exactly 0; the slowest true mode of the twin-jet (the
    spiral) is 2.4e-7 of its fastest.

    Parameters
    ----------
    roots : ndarray, shape (r,)
        Eigenvalues (1/s).
    scale : float, optional
        Size of the roots (1/s); default `root_scale` (roots).

    Returns
    -------
    ndarray of bool, shape (r,)
        True where zero.
    """
    scale = root_scale(roots) if scale is None else scale
    return np.abs(roots) <= ROUNDOFF_TOLERANCE * scale


def real_roots(roots: NDArray[np.complex128], scale: float | None = None) -> NDArray[np.bool_]:
    """Which roots are real within round-off: |Im λ| ≤ `ROUNDOFF_TOLERANCE` · scale.

    Parameters
    ----------
    roots : ndarray, shape (r,)
        Eigenvalues (1/s).
    scale : float, optional
        Size of the roots; default `root_scale` (roots).

    Returns
    -------
    ndarray of bool, shape (r,)
        True where real (zero roots included).
    """
    scale = root_scale(roots) if scale is None else scale
    return np.abs(np.imag(roots)) <= ROUNDOFF_TOLERANCE * scale


def unstable_roots(roots: NDArray[np.complex128], scale: float | None = None) -> NDArray[np.bool_]:
    """The one instability criterion: Re λ > `ROUNDOFF_TOLERANCE` · scale.

    A root whose real part is within the tolerance of zero is neutral (undamped, or zero),
    not unstable: its sign is round-off.

    Parameters
    ----------
    roots : ndarray, shape (r,)
        Eigenvalues (1/s).
    scale : float, optional
        Size of the roots (1/s); default `root_scale` (roots).

    Returns
    -------
    ndarray of bool, shape (r,)
        True where the root grows.
    """
    scale = root_scale(roots) if scale is None else scale
    return np.real(roots) > ROUNDOFF_TOLERANCE * scale


def undamped_roots(roots: NDArray[np.complex128], scale: float | None = None) -> NDArray[np.bool_]:
    """Roots neither damped nor unstable, and not zero: |Re λ| ≤ `ROUNDOFF_TOLERANCE` · scale.

    An elastic mode with no structural and no aerodynamic damping (a fuselage mode without
    strips, or any mode at zero airspeed) is one: neutral, never flutter.

    Parameters
    ----------
    roots : ndarray, shape (r,)
        Eigenvalues (1/s).
    scale : float, optional
        Size of the roots (1/s); default `root_scale` (roots).

    Returns
    -------
    ndarray of bool, shape (r,)
        True where undamped.
    """
    scale = root_scale(roots) if scale is None else scale
    neutral = np.abs(np.real(roots)) <= ROUNDOFF_TOLERANCE * scale
    return neutral & ~neutral_roots(roots, scale)


def damping_ratio(roots: NDArray[np.complex128], scale: float | None = None) -> NDArray[np.float64]:
    """The damping ratio of every root, in one convention: ζ = −Re λ / |λ|.

    ζ > 0 damped, ζ < 0 growing; a real root has ζ = ±1 (+1 a decaying one, −1 a diverging
    one); a zero root (`neutral_roots`) has NaN; an undamped one 0 to round-off.

    Parameters
    ----------
    roots : ndarray, shape (...)
        Eigenvalues (1/s), any shape: the scale is taken over the last axis.
    scale : float, optional
        Size of the roots (1/s); default `root_scale` of each row.

    Returns
    -------
    ndarray, shape (...)
        ζ (-).
    """
    lam = np.asarray(roots, dtype=complex)
    if scale is None:
        size = np.maximum(np.abs(lam).max(axis=-1, keepdims=True, initial=0.0), 1.0)
    else:
        size = scale
    zero = np.abs(lam) <= ROUNDOFF_TOLERANCE * size
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(zero, np.nan, -lam.real / np.abs(lam))


def flutter_g(roots: NDArray[np.complex128], scale: float | None = None) -> NDArray[np.float64]:
    """V-g damping in the flutter convention: g = 2 Re λ / |Im λ|, positive unstable.

    NaN for the roots that are real within round-off (`real_roots`): g is a property of an
    oscillation; use `damping_ratio` (±1 there) for those.

    Parameters
    ----------
    roots : ndarray, shape (...)
        Eigenvalues (1/s); the scale is taken over the last axis.
    scale : float, optional
        Size of the roots (1/s); default `root_scale` of each row.

    Returns
    -------
    ndarray, shape (...)
        g (-).
    """
    lam = np.asarray(roots, dtype=complex)
    if scale is None:
        size = np.maximum(np.abs(lam).max(axis=-1, keepdims=True, initial=0.0), 1.0)
    else:
        size = scale
    omega = np.abs(lam.imag)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(omega <= ROUNDOFF_TOLERANCE * size, np.nan, 2 * lam.real / omega)
