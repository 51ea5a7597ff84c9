"""Following modes by their shapes as a parameter changes (airspeed, a tuning factor).

Sorting eigenvalues by size swaps two modes where their frequencies cross; their shapes
barely change there. So a mode at the new point is the one whose shape is most like the
mode's shape at the last point: the modal assurance criterion (MAC), with each old mode
given a different new one by an assignment on the MAC matrix (largest total MAC), so two
old modes never claim the same new one. This module sits below `flexloads.stability` and
`flexloads.tuning`, which both use it, and imports only numpy and scipy.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

Shapes = NDArray[np.number]


def mac_matrix(
    previous: Shapes, current: Shapes, weight: Shapes | None = None
) -> NDArray[np.float64]:
    """Modal assurance criterion of every pair of columns of two sets of shapes.

    ``MAC[i, j] = |a_iᴴ W b_j|² / ((a_iᴴ W a_i)(b_jᴴ W b_j))``: 1 for parallel shapes,
    0 for W-orthogonal ones, unchanged by the scale and (complex) phase of either.

    Parameters
    ----------
    previous : ndarray, shape (n, k)
        Shapes a_i, one a column, real or complex.
    current : ndarray, shape (n, m)
        Shapes b_j, one a column.
    weight : ndarray, shape (n, n), optional
        Symmetric (Hermitian) positive definite W, e.g. the mass matrix; the identity
        when omitted.

    Returns
    -------
    ndarray, shape (k, m)
        MAC values, between 0 and 1 (-).
    """
    a = np.asarray(previous)
    b = np.asarray(current)
    Wb = b if weight is None else np.asarray(weight) @ b
    Wa = a if weight is None else np.asarray(weight) @ a
    cross = np.abs(a.conj().T @ Wb) ** 2
    norm_a = np.einsum("ai,ai->i", a.conj(), Wa).real
    norm_b = np.einsum("ai,ai->i", b.conj(), Wb).real
    return cross / (norm_a[:, None] * norm_b[None, :])


def track_modes(
    previous: Shapes, current: Shapes, weight: Shapes | None = None
) -> tuple[NDArray[np.int_], NDArray[np.float64]]:
    """Pair each previous shape with a different current shape, by the largest total MAC.

    Parameters
    ----------
    previous : ndarray, shape (n, k)
        Shapes at the last point, one a column.
    current : ndarray, shape (n, m), m >= k
        Shapes at the new point.
    weight : ndarray, shape (n, n), optional
        Weight of the MAC (`mac_matrix`); the identity when omitted.

    Returns
    -------
    order : ndarray of int, shape (k,)
        ``current[:, order[i]]`` continues ``previous[:, i]``; with m == k a permutation,
        so ``current[:, order]`` (and the eigenvalues ``lam[order]``) are the new point in
        the old columns' order.
    mac : ndarray, shape (k,)
        MAC of each pair (-): a low value says no current shape resembles that mode.

    Raises
    ------
    ValueError
        If `current` has fewer columns than `previous`.
    """
    macs = mac_matrix(previous, current, weight)
    if macs.shape[1] < macs.shape[0]:
        raise ValueError(f"{macs.shape[0]} modes to follow but only {macs.shape[1]} shapes")
    rows, columns = linear_sum_assignment(-macs)
    # linear_sum_assignment returns the rows sorted, one per previous shape (k <= m).
    return columns.astype(np.int_), macs[rows, columns]
