"""Uniform cantilevers against closed-form beam theory, and Rayleigh-Ritz convergence."""

import numpy as np
from exact_beams import coupled_cantilever_frequencies
from models import uniform_beam

from flexloads.model import load_model, parse_model
from flexloads.modes import solve_modes
from flexloads.structure import build_structure

# Clamped-free βL (Blevins 1979, Table 8-1).
BETA_L = np.array([1.87510407, 4.69409113, 7.85475744])


def _of_deformation(modes, deformation):
    pairs = zip(modes.frequencies_hz, modes.labels, strict=True)
    return [f for f, label in pairs if label.deformation == deformation]


def _clamped_frequencies(model, count):
    structure = build_structure(model)
    name = model.components[0].name
    modes = solve_modes(structure, clamped=name, count=count)
    return modes, modes.frequencies_hz


def test_bundled_cantilever_matches_closed_form_bending_and_torsion():
    # Data of the bundled model: L = 6 m, m = 30 kg/m, EI = 2e6, GJ = 4e5, I_α = 2 kg·m.
    L, m, EI, GJ, I_alpha = 6.0, 30.0, 2.0e6, 4.0e5, 2.0
    modes, f = _clamped_frequencies(load_model("cantilever"), 8)
    bending = (BETA_L / L) ** 2 * np.sqrt(EI / m) / (2 * np.pi)
    torsion = (2 * np.arange(1, 4) - 1) * np.pi / (2 * L) * np.sqrt(GJ / I_alpha) / (2 * np.pi)
    computed_b = [
        fi for fi, lab in zip(f, modes.labels, strict=True) if lab.deformation == "bending"
    ]
    computed_t = [
        fi for fi, lab in zip(f, modes.labels, strict=True) if lab.deformation == "torsion"
    ]
    np.testing.assert_allclose(computed_b[:3], bending, rtol=5e-3)
    np.testing.assert_allclose(computed_t[:3], torsion, rtol=5e-3)
    # In fact far closer than the 0.5 % asked: the lumped midpoint rule errs by O(h²).
    np.testing.assert_allclose(computed_b[:3], bending, rtol=2e-5)
    np.testing.assert_allclose(computed_t[:3], torsion, rtol=2e-5)


def test_lumped_discretization_converges_as_sections_are_added():
    errors = []
    for sections in (10, 20, 40):
        _, f = _clamped_frequencies(parse_model(uniform_beam(sections=sections, torsion=1)), 1)
        exact = (BETA_L[0] / 6.0) ** 2 * np.sqrt(2.0e6 / 30.0) / (2 * np.pi)
        errors.append(abs(f[0] / exact - 1.0))
    # Second order: halving the section length quarters the error.
    assert errors[1] < errors[0] / 3.5 and errors[2] < errors[1] / 3.5


def _offset_cg_beam(n):
    # A uniform wing with its c.g. 0.18 m aft of the e.a: inertial bending-torsion coupling.
    return parse_model(
        uniform_beam(length=6.096, sections=200, mass_per_length=35.71, EI=9.77e6, GJ=0.987e6,
                     polar_inertia=8.64, cg_offset=0.18288, bending=n, torsion=n)
    )  # fmt: skip


def test_coupled_frequencies_converge_from_above_as_shape_functions_are_added():
    m, x_alpha, I_cg = 35.71, 0.18288, 8.64
    exact = coupled_cantilever_frequencies(
        3, L=6.096, m=m, I_alpha=I_cg + m * x_alpha**2, EI=9.77e6, GJ=0.987e6, S=m * x_alpha
    ) / (2 * np.pi)
    history = np.array([_clamped_frequencies(_offset_cg_beam(n), 3)[1] for n in range(2, 8)])
    # Nested Ritz subspaces: every frequency falls (or stays) as functions are added ...
    assert np.all(np.diff(history, axis=0) <= 1e-12 * history[1:])
    # ... and stays above the exact value, up to the O(h²) error of 200 lumped sections.
    assert np.all(history >= exact * (1.0 - 1e-5))
    np.testing.assert_allclose(history[-1], exact, rtol=5e-3)
    assert history[0, 2] / exact[2] - 1.0 > 10 * (history[-1, 2] / exact[2] - 1.0)


def test_free_free_beam_matches_closed_form():
    # The same beam unclamped (held by nothing but the free body axes at its root):
    # its elastic modes are those of a free-free beam, βL = 4.7300, 7.8532 (Blevins 1979,
    # Table 8-1).
    # Clamped-free functions plus the rigid-body DOF span the free-free shapes slowly.
    model = parse_model(uniform_beam(sections=240, bending=12, torsion=2))
    modes = solve_modes(build_structure(model), count=6)
    bending = _of_deformation(modes, "bending")
    exact = (np.array([4.73004074, 7.85320462]) / 6.0) ** 2 * np.sqrt(2.0e6 / 30.0) / (2 * np.pi)
    np.testing.assert_allclose(bending[:2], exact, rtol=1e-4)
