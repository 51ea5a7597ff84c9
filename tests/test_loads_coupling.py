"""Loads of beams with an e.a offset and material coupling k (docs/loads.md, validation).

The closed form of a coupled clamped beam under a tip force P (at the e.a, along the
section normal) and a tip torque T₀ (about the twist axis): with the strain energy
U = ½∫[EI z''² − 2k z''ψ' + GJ ψ'²] the section moments are m_b = EI κ − k τ and
m_t = GJ τ − k κ (κ = z'', τ = ψ'), and statics gives m_b(r) = P (L − r), m_t = T₀.
Inverting the 2×2 stiffness, with Δ = EI GJ − k²,

    κ(r) = [GJ P (L − r) + k T₀] / Δ,      τ(r) = [k P (L − r) + EI T₀] / Δ,

so the curvature and the twist rate are linear in r, and the tip deflection and twist
(z = z' = ψ = 0 at the clamp) are

    z(L) = [GJ P L³/3 + k T₀ L²/2] / Δ,    ψ(L) = [k P L²/2 + EI T₀ L] / Δ.

MDM must return bending = −P (L − r) and torsion about the e.a = T₀ from that
deformation whatever k: only if the stiffness and the MDM moments carry k alike.
"""

from __future__ import annotations

import numpy as np
import pytest

from flexloads.dynamics.eom import build_flight_model
from flexloads.loads import build_load_model, displacement_loads, summation_loads
from flexloads.loads.linear import displacement_matrix
from flexloads.model import load_model, parse_model
from flexloads.model.variants import with_elastic_axis_offset
from tests.models import uniform_beam
from tests.test_loads import _static

L, EI, GJ, K, Y = 6.0, 2.0e6, 4.0e5, 3.0e5, 0.12
P, T0 = 1.0e3, 4.0e2


def _beam(count, sections=240, k=K, y=Y):
    data = uniform_beam(bending=count, torsion=count, sections=sections, EI=EI, GJ=GJ, k=k,
                        ea_offset=y, cg_offset=0.1)  # fmt: skip
    return build_flight_model(parse_model(data))


def _tip_loaded(model):
    # K q = Φᵀ F + Θᵀ M of the tip force at the tip's e.a point and the tip torque.
    beam = model.structure.beams[0]
    Phi, Theta, _ = beam.section_motion(np.array([L]))
    a = beam.axes
    Q = Phi[0].T @ (P * a.normal) + Theta[0].T @ (T0 * a.twist)
    q = np.linalg.solve(model.structure.K[6:, 6:], Q)
    tip = (Phi[0] @ q) @ a.normal, (Theta[0] @ q) @ a.twist
    return q, tip


def _mdm_rows(model, q, stations):
    loads = build_load_model(model, {"wing": stations})
    names = ("shear", "bending", "torsion", "torsion_ea")
    values = (displacement_matrix(loads) @ q).reshape(len(names), len(stations))
    return dict(zip(names, values, strict=True))


def test_mdm_torsion_about_the_ra_and_the_ea_differ_by_offset_times_shear():
    # Clamped beam under its weight with y = 0.12 m and k ≠ 0: the MDM rows' torsion
    # about the r.a (built from torsion_ea and the shears) and SFM's both give T − T_e = y S.
    model = _beam(6, sections=60)
    x, q = _static(model)
    r = np.linspace(0.0, L, 13)
    mdm = _mdm_rows(model, q, r)
    np.testing.assert_allclose(mdm["torsion"] - mdm["torsion_ea"], Y * mdm["shear"],
                               rtol=1e-12, atol=1e-9)  # fmt: skip
    direct = displacement_loads(model.structure, q, {"wing": r})["wing"]
    np.testing.assert_allclose(mdm["torsion_ea"], direct["torsion_ea"], rtol=1e-12, atol=1e-9)
    sfm = summation_loads(build_load_model(model, {"wing": r}), x, np.zeros_like(x),
                          np.zeros(4), 1.0)["wing"]  # fmt: skip
    np.testing.assert_allclose(sfm["torsion"] - sfm["torsion_ea"], Y * sfm["shear"],
                               rtol=1e-10, atol=1e-9)  # fmt: skip


@pytest.mark.parametrize("offset", [0.03, -0.03])
def test_mdm_torsion_conversion_on_the_twinjet_with_an_ea_offset(offset):
    # The paper's e.a cases: every wing and tail section's e.a `offset` aft of its r.a.
    # MDM rows are linear in q, so any q tests the conversion.
    model = build_flight_model(with_elastic_axis_offset(load_model("twinjet"), offset))
    loads = build_load_model(model)
    q = np.random.default_rng(1).standard_normal(model.n_elastic) * 1e-2
    rows = displacement_matrix(loads) @ q
    start = 0
    checked = 0
    for name, cut in loads.cuts.items():
        m = len(cut.station)
        count = 6 if cut.lateral else 4
        block = rows[start : start + count * m].reshape(count, m)
        start += count * m
        if cut.beam.component.kind in ("wing", "horizontal_tail"):
            shear, torsion, torsion_ea = block[0], block[2], block[3]
            scale = np.abs(torsion_ea).max() + abs(offset) * np.abs(shear).max()
            np.testing.assert_allclose(torsion - torsion_ea, offset * shear, rtol=0,
                                       atol=1e-12 * scale)  # fmt: skip
            assert np.abs(offset * shear).max() > 1e-3 * scale, name  # the term is there
            checked += 1
    assert checked == 4


def test_mdm_of_a_coupled_beam_converges_to_the_closed_form():
    r = np.linspace(0.0, 5.0, 11)
    delta = EI * GJ - K**2
    z_tip = (GJ * P * L**3 / 3 + K * T0 * L**2 / 2) / delta
    psi_tip = (K * P * L**2 / 2 + EI * T0 * L) / delta
    errors = {}
    for count in (2, 4, 8):
        model = _beam(count)
        q, (z, psi) = _tip_loaded(model)
        got = displacement_loads(model.structure, q, {"wing": r})["wing"]
        errors[count] = {
            "bending": np.abs(got["bending"] + P * (L - r)).max() / (P * L),
            "torsion_ea": np.abs(got["torsion_ea"] - T0).max() / T0,
            "z_tip": abs(z - z_tip) / z_tip,
            "psi_tip": abs(psi - psi_tip) / psi_tip,
        }
    # The coupling matters here: without k the tip twist would be T₀ L / GJ, the tip
    # deflection P L³ / 3EI (12 % and 48 % off).
    assert abs(psi_tip - T0 * L / GJ) > 0.3 * psi_tip
    assert abs(z_tip - P * L**3 / (3 * EI)) > 0.1 * z_tip
    # Measured (docs/loads.md): the loads and the tip twist converge as N⁻¹ (the shape
    # functions have no curvature nor twist rate at the free tip, where the tip torque,
    # through k, puts both), the tip deflection as N⁻²·⁵.
    for name in errors[8]:
        assert errors[8][name] < errors[4][name] / 1.7 < errors[2][name] / 1.7**2, name
    assert errors[8]["bending"] < 0.02 and errors[8]["torsion_ea"] < 0.09
    assert errors[8]["z_tip"] < 3e-4 and errors[8]["psi_tip"] < 0.02
