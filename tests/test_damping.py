"""Modal damping: the same ratio in every elastic shape function, none in the rigid body.

Checked on the full-order matrices against an independent eigen-solution: the damped
eigenvalues of M s̈ + C ṡ + K s = 0 as a first-order system, not the modes C was built from.
"""

import numpy as np
import pytest
import scipy.linalg
from models import bundled_document, uniform_beam, with_damping

from flexloads.model import parse_model
from flexloads.modes import reduce_model, solve_modes
from flexloads.structure import build_structure

RATIO = 0.02


@pytest.fixture(scope="module")
def twinjet():
    aircraft = parse_model(with_damping(bundled_document("twinjet"), "modal", ratio=RATIO))
    return build_structure(aircraft)


@pytest.fixture(scope="module")
def cantilever():
    damping = {"kind": "modal", "ratio": RATIO}
    return build_structure(parse_model({**uniform_beam(), "damping": damping}))


def _damped_ratios(M, C, K):
    """Damping ratios of the oscillatory roots of M ẍ + C ẋ + K x = 0, and their count
    of zero roots."""
    m = M.shape[0]
    A = np.block([[np.zeros((m, m)), np.eye(m)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])  # fmt: skip
    lam = scipy.linalg.eigvals(A)
    scale = np.abs(lam).max()
    zero = np.abs(lam) < 1e-9 * scale
    upper = lam[~zero & (lam.imag > 0)]
    return -upper.real / np.abs(upper), int(zero.sum()), int((~zero).sum())


def _check_modal(C, shapes, omega, n_rigid):
    modal = shapes.T @ C @ shapes
    expected = np.zeros(len(omega))
    expected[n_rigid:] = 2.0 * RATIO * omega[n_rigid:]
    scale = expected.max()
    np.testing.assert_allclose(np.diag(modal), expected, rtol=1e-9, atol=1e-11 * scale)
    off = modal - np.diag(np.diag(modal))
    assert np.abs(off).max() < 1e-10 * scale


def test_free_twinjet_shape_functions_are_all_damped_at_the_ratio(twinjet):
    modes = solve_modes(twinjet)
    omega = 2.0 * np.pi * modes.frequencies_hz
    _check_modal(twinjet.C, modes.shapes, omega, 6)


def test_free_twinjet_damped_eigenvalues_have_the_ratio(twinjet):
    ratios, n_zero, n_nonzero = _damped_ratios(twinjet.M0, twinjet.C, twinjet.K)
    n = twinjet.n_elastic
    # Six rigid-body DOFs: 12 zero roots (a displacement and a velocity each).
    assert (n_zero, n_nonzero, len(ratios)) == (12, 2 * n, n)
    np.testing.assert_allclose(ratios, RATIO, rtol=1e-7)


def test_rigid_body_momentum_is_untouched(twinjet):
    # The damping force C V has no rigid-body component, and a rigid motion (s = 0, any
    # V_f, Omega_f) or a rigid-body mode feels none.
    assert np.all(twinjet.C[:6, :] == 0.0) and np.all(twinjet.C[:, :6] == 0.0)
    rigid = solve_modes(twinjet, count=1).shapes[:, :6]
    assert np.abs(twinjet.C @ rigid).max() == 0.0
    # Positive semi-definite: dissipation only.
    assert np.linalg.eigvalsh(twinjet.C).min() > -1e-12 * np.abs(twinjet.C).max()


def test_reduced_free_model_keeps_the_ratio(twinjet):
    modes = solve_modes(twinjet, count=18)
    reduced = reduce_model(twinjet, modes, 18)
    ratios, n_zero, _ = _damped_ratios(reduced.M, reduced.C, reduced.K)
    assert n_zero == 12 and len(ratios) == 18
    np.testing.assert_allclose(ratios, RATIO, rtol=1e-7)


@pytest.mark.parametrize("which", ["cantilever", "twinjet"])
def test_clamped_component_shape_functions_have_the_ratio(which, cantilever, twinjet):
    structure, component = {"cantilever": (cantilever, "wing"),
                            "twinjet": (twinjet, "right_wing")}[which]  # fmt: skip
    modes = solve_modes(structure, clamped=component)
    omega = 2.0 * np.pi * modes.frequencies_hz
    reduced = reduce_model(structure, modes, len(omega))
    _check_modal(reduced.C, np.eye(len(omega)), omega, 0)
    # The held system itself, independently of the modes.
    from flexloads.modes import clamped_coordinates

    idx = clamped_coordinates(structure, component)
    sub = np.ix_(6 + idx, 6 + idx)
    ratios, n_zero, _ = _damped_ratios(structure.M0[sub], structure.held_damping(idx),
                                       structure.K[sub])  # fmt: skip
    assert n_zero == 0 and len(ratios) == len(idx)
    np.testing.assert_allclose(ratios, RATIO, rtol=1e-7)


def test_free_cantilever_shape_functions_have_the_ratio(cantilever):
    ratios, n_zero, _ = _damped_ratios(cantilever.M0, cantilever.C, cantilever.K)
    assert n_zero == 12 and len(ratios) == cantilever.n_elastic
    np.testing.assert_allclose(ratios, RATIO, rtol=1e-7)


def test_stiffness_proportional_damping_is_beta_k_on_the_elastic_block():
    beta = 1e-3
    s = build_structure(parse_model({**uniform_beam(), "damping": {
        "kind": "stiffness_proportional", "beta": beta}}))  # fmt: skip
    np.testing.assert_array_equal(s.C[6:, 6:], beta * s.K[6:, 6:])
    idx = np.arange(s.n_elastic)
    np.testing.assert_array_equal(s.held_damping(idx), beta * s.K[6:, 6:])


def test_clamped_flutter_matrices_carry_the_ratio_at_zero_airspeed(twinjet):
    from flexloads.dynamics.eom import build_flight_model
    from flexloads.stability.flutter import aeroelastic_matrices

    model = build_flight_model(twinjet.aircraft)
    for component in ("right_wing", None):  # a clamped wing, the restrained aircraft
        m = aeroelastic_matrices(model, component)
        ratios, n_zero, _ = _damped_ratios(m.M, m.C, m.K)
        assert n_zero == 0 and len(ratios) == m.M.shape[0]
        np.testing.assert_allclose(ratios, RATIO, rtol=1e-7)
