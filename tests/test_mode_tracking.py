"""flexloads.mode_tracking: modes followed through a frequency crossing by their shapes."""

import numpy as np
import pytest
import scipy.linalg

from flexloads.mode_tracking import mac_matrix, track_modes


def _crossing_system(p):
    # Three modes with fixed M-orthogonal shapes Φ and stiffnesses linear in p: modes 0
    # and 1 cross at p = 0.5, mode 2 stays above. K = M Φ diag(ω²) Φᵀ M with Φᵀ M Φ = I.
    rng = np.random.default_rng(3)
    A = rng.normal(size=(5, 5))
    M = A @ A.T + 5 * np.eye(5)
    Phi = scipy.linalg.eigh(rng.normal(size=(5, 5)) + rng.normal(size=(5, 5)).T, M)[1][:, :3]
    omega2 = np.array([1.0 + p, 2.0 - p, 4.0])
    K = M @ Phi @ np.diag(omega2) @ Phi.T @ M
    return K, M, Phi


def test_mac_is_one_for_parallel_zero_for_orthogonal_and_phase_blind():
    _, M, Phi = _crossing_system(0.0)
    macs = mac_matrix(Phi, Phi * np.array([2.0, -3.0, 0.5]), M)
    np.testing.assert_allclose(macs, np.eye(3), atol=1e-12)
    complex_shapes = Phi * np.exp(1j * np.array([0.3, 2.0, -1.0]))
    np.testing.assert_allclose(mac_matrix(Phi, complex_shapes, M), np.eye(3), atol=1e-12)


def test_modes_followed_through_a_crossing():
    previous, followed = None, []
    for p in np.linspace(0.0, 1.0, 10):
        K, M, _ = _crossing_system(p)
        lam, X = scipy.linalg.eigh(K, M, subset_by_index=[2, 4])  # sorted by size
        if previous is not None:
            order, macs = track_modes(previous, X, M)
            np.testing.assert_allclose(macs, 1.0, atol=1e-9)
            lam, X = lam[order], X[:, order]
        followed.append(lam)
        previous = X
    followed = np.array(followed)
    p = np.linspace(0.0, 1.0, 10)
    # Each column keeps its own mode: ω² = 1 + p, 2 − p, 4 through the crossing at
    # p = 0.5 (not a point: a double root there has no unique shapes), where sorting by
    # size alone would have swapped the first two after it.
    np.testing.assert_allclose(followed[:, :2], np.c_[1.0 + p, 2.0 - p], atol=1e-9)
    np.testing.assert_allclose(followed[:, 2], 4.0, atol=1e-9)


def test_subset_followed_and_too_few_shapes_refused():
    _, M, Phi = _crossing_system(0.0)
    shuffled = Phi[:, [2, 0, 1]]
    order, macs = track_modes(Phi[:, [1]], shuffled, M)
    assert order.tolist() == [2]
    np.testing.assert_allclose(macs, [1.0])
    with pytest.raises(ValueError, match="3 modes to follow but only 2 shapes"):
        track_modes(Phi, Phi[:, :2], M)
