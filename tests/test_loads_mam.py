"""Station loads by mode acceleration (MAM), docs/loads.md "Mode acceleration"."""

from __future__ import annotations

import numpy as np
import pytest

from flexloads.dynamics.eom import generalized_forces
from flexloads.loads import displacement_loads
from flexloads.loads.acceleration import acceleration_loads, mode_acceleration
from flexloads.modes import solve_modes
from tests.test_loads import CG, MASS, TIP_MASS, L, _clamped

NAMES = ("shear", "bending", "torsion_ea")


def _gravity(model):
    n = model.n_elastic
    F, M, Q = generalized_forces(
        model, np.zeros(3), np.zeros(6 + n), np.zeros(n), np.zeros(4), 1.0, parts=("gravity",)
    )
    return np.concatenate([F, M, Q])


@pytest.fixture(scope="module")
def beam():
    # Fine sections so that the 8 functions per DOF, not the quadrature, limit the loads.
    model = _clamped(bending=8, torsion=8, sections=240, tip=True)
    return model, _gravity(model), solve_modes(model.structure, clamped="wing")


def _errors(loads, r, g):
    w, W = MASS * g, TIP_MASS * g
    exact = {
        "shear": w * (L - r) + W,
        "bending": w * (L - r) ** 2 / 2 + W * (L - r),
        "torsion_ea": w * CG * (L - r),
    }
    return {k: np.abs(loads[k] - exact[k]).max() / np.abs(exact[k]).max() for k in NAMES}


def test_mam_beats_mdm_and_reaches_the_discretization_error_in_statics(beam):
    model, f, modes = beam
    S = model.structure
    r = np.linspace(0.0, 5.0, 11)
    # The discretization error: MDM on the exact static solution of the full-order model.
    q_exact = np.linalg.solve(S.K[6:, 6:], f[6:])
    floor = _errors(displacement_loads(S, q_exact, {"wing": r})["wing"], r, model.gravity)
    for count in (1, 2, 4):
        mam = mode_acceleration(S, modes, count)
        eta = mam.static_coordinates(f)
        mdm = displacement_loads(S, (mam.shapes @ eta)[6:], {"wing": r})["wing"]
        e_mdm = _errors(mdm, r, model.gravity)
        e_mam = _errors(acceleration_loads(S, mam, eta, f, {"wing": r})["wing"], r, model.gravity)
        for name in NAMES:
            # Measured (docs/loads.md): MDM 9.6-44 % at N <= 4, MAM 0.19-5.1 % for any N.
            assert e_mam[name] < e_mdm[name] / 1.8
            assert e_mam[name] == pytest.approx(floor[name], rel=1e-6)
        # The static limit is exact: the MAM deflection is K⁻¹ f whatever N.
        np.testing.assert_allclose(
            mam.deflection(eta, f), q_exact, rtol=0, atol=1e-12 * np.abs(q_exact).max()
        )
    assert floor["bending"] < 3e-3 and floor["torsion_ea"] < 0.03 and floor["shear"] < 0.06


def test_mam_equals_mdm_when_every_mode_is_retained(beam):
    model, f, modes = beam
    S = model.structure
    count = modes.shapes.shape[1]
    mam = mode_acceleration(S, modes, count)
    assert np.abs(mam.residual).max() < 1e-12 * np.abs(mam.flexibility).max()
    # Any retained motion, not only the static one: the residual part is then nil.
    eta = np.random.default_rng(1).standard_normal(count) * 1e-3
    mdm = displacement_loads(S, (mam.shapes @ eta)[6:])["wing"]
    got = acceleration_loads(S, mam, eta, f)["wing"]
    np.testing.assert_allclose(got.values, mdm.values, rtol=0, atol=1e-9 * np.abs(mdm.values).max())


def test_residual_flexibility_is_the_truncated_modes_and_ignores_retained_inertia(beam):
    model, _, modes = beam
    S = model.structure
    mam = mode_acceleration(S, modes, 3)
    rest = modes.shapes[:, 3:]
    spectral = (rest / modes.eigenvalues[3:]) @ rest.T
    np.testing.assert_allclose(mam.residual, spectral, rtol=0, atol=1e-10 * np.abs(spectral).max())
    # G M(0) Φ_r = Φ_r Λ_r⁻¹ (M-orthogonality): the retained inertia has no residual part.
    scale = np.abs(mam.shapes / mam.eigenvalues).max()
    assert np.abs(mam.residual @ S.M0 @ mam.shapes).max() < 1e-12 * scale


def test_free_aircraft_inertia_relief():
    model = _clamped(bending=8, torsion=8, sections=120, tip=True)
    S, f = model.structure, _gravity(model)
    free = solve_modes(S)
    mam = mode_acceleration(S, free, 2)
    # Flexibility with inertia relief = Σ over the elastic modes of φ φᵀ / λ.
    E = free.shapes[:, 6:]
    spectral = (E / free.eigenvalues[6:]) @ E.T
    np.testing.assert_allclose(
        mam.flexibility, spectral, rtol=0, atol=1e-10 * np.abs(spectral).max()
    )
    # Nor does the rigid-body inertia: G_res M(0) Φ_R = 0.
    scale = np.abs(mam.shapes / mam.eigenvalues).max()
    assert np.abs(mam.residual @ S.M0 @ free.shapes[:, :6]).max() < 1e-12 * scale
    # Gravity alone on a free body is balanced by its rigid-body inertia (free fall): no
    # internal loads, whereas the clamped beam carries its weight.
    got = acceleration_loads(S, mam, mam.static_coordinates(f), f)["wing"]
    clamped = mode_acceleration(S, solve_modes(S, clamped="wing"), 2)
    held = acceleration_loads(S, clamped, clamped.static_coordinates(f), f)["wing"]
    assert np.abs(got.values).max() < 1e-12 * np.abs(held.values).max()
    assert held["bending"][0] > 0.9 * (MASS * L**2 / 2 + TIP_MASS * L) * model.gravity


def test_retained_count_out_of_range_is_refused(beam):
    model, _, modes = beam
    with pytest.raises(ValueError, match="count must be between 1 and 16"):
        mode_acceleration(model.structure, modes, 17)
