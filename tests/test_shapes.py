"""Shape functions: the closed-form roots, orthonormality, boundary conditions, derivatives."""

import numpy as np
import pytest

from flexloads.structure.shapes import bending_shapes, clamped_free_roots, torsion_shapes

# Clamped-free βL, Blevins, "Formulas for Natural Frequency and Mode Shape" (1979),
# Table 8-1.
PUBLISHED_BETA_L = [1.87510407, 4.69409113, 7.85475744, 10.99554073, 14.13716839]


def test_clamped_free_roots_match_published_values():
    roots = clamped_free_roots(8)
    np.testing.assert_allclose(roots[:5], PUBLISHED_BETA_L, rtol=0, atol=5e-9)
    # Beyond the fifth, (2n − 1)π/2 up to the asymptotic correction of order 2e^{−βL}.
    asymptote = (2 * np.arange(6, 9) - 1) * np.pi / 2
    assert np.all(np.abs(roots[5:] - asymptote) < 2.1 * np.exp(-asymptote))


@pytest.mark.parametrize("family", [bending_shapes, torsion_shapes])
def test_shape_functions_are_orthonormal_on_the_unit_interval(family):
    xi = np.linspace(0.0, 1.0, 40001)
    phi, _, _ = family(xi, 15)
    gram = np.trapezoid(phi[:, :, None] * phi[:, None, :], xi, axis=0)
    np.testing.assert_allclose(gram, np.eye(15), atol=1e-6)


@pytest.mark.parametrize("family", [bending_shapes, torsion_shapes])
def test_derivatives_match_finite_differences(family):
    xi = np.linspace(0.0, 1.0, 20001)
    phi, dphi, ddphi = family(xi, 12)
    h = xi[1] - xi[0]
    scale = np.abs(dphi).max(axis=0)
    np.testing.assert_allclose(np.gradient(phi, h, axis=0)[2:-2] / scale, dphi[2:-2] / scale,
                               atol=1e-5)  # fmt: skip
    scale = np.abs(ddphi).max(axis=0)
    np.testing.assert_allclose(np.gradient(dphi, h, axis=0)[2:-2] / scale, ddphi[2:-2] / scale,
                               atol=1e-5)  # fmt: skip


def test_bending_functions_are_clamped_at_the_root_and_free_at_the_tip():
    phi, dphi, ddphi = bending_shapes(np.array([0.0, 1.0]), 20)
    assert np.abs(phi[0]).max() < 1e-12 and np.abs(dphi[0]).max() < 1e-10
    # Zero moment at the tip, relative to the function's own curvature scale β².
    beta = clamped_free_roots(20)
    assert np.abs(ddphi[1] / beta**2).max() < 1e-10


def test_torsion_functions_vanish_at_the_root_with_zero_twist_rate_at_the_tip():
    phi, dphi, _ = torsion_shapes(np.array([0.0, 1.0]), 10)
    assert np.abs(phi[0]).max() == 0.0
    assert np.abs(dphi[1]).max() < 1e-12
