"""Model variants for the e.a study: what moves with the elastic axis, against closed forms."""

import numpy as np
import pytest
from models import uniform_beam

from flexloads.dynamics.eom import build_flight_model
from flexloads.model import parse_model
from flexloads.model.variants import with_elastic_axis_offset
from flexloads.modes import solve_modes
from flexloads.stability.divergence import divergence
from flexloads.structure import build_structure

L, C, A, GJ, EI, AC = 6.0, 1.5, 2 * np.pi, 4.0e5, 2.0e6, -0.3


def _wing():
    data = uniform_beam(sections=120, bending=6, torsion=10, EI=EI, GJ=GJ, cg_offset=0.1)
    component = data["components"][0]
    # Strips at their own stations (not the sections'), the a.c. 0.3 m ahead of the r.a.
    component["strips"] = {"station": np.linspace(0.05, L - 0.05, 40).tolist(), "chord": C,
                           "ac_offset": AC, "lift_slope": A}  # fmt: skip
    return parse_model(data)


def _divergence_pressure(aircraft):
    return divergence(build_flight_model(aircraft), 1.225, "wing").dynamic_pressure


@pytest.mark.parametrize("offset", [-0.1, 0.05, 0.2])
def test_moving_the_ea_alone_follows_the_classical_divergence_pressure(offset):
    # q_D = (π/2)² GJ / (a e c L²), e the a.c.'s distance ahead of the e.a (docs/validation.md).
    e = offset - AC
    q_D = (np.pi / 2) ** 2 * GJ / (A * e * C * L**2)
    moved = with_elastic_axis_offset(_wing(), offset, kinds=("wing",))
    # The first torsion function is the exact mode; measured 2e-9.
    assert _divergence_pressure(moved) == pytest.approx(q_D, rel=1e-6)


def test_carrying_the_ac_keeps_the_aerodynamic_arm_and_the_divergence_pressure():
    base = _divergence_pressure(with_elastic_axis_offset(_wing(), 0.0, kinds=("wing",)))
    for offset in (-0.1, 0.2):
        carried = with_elastic_axis_offset(_wing(), offset, kinds=("wing",), carry=("ac",))
        assert _divergence_pressure(carried) == pytest.approx(base, rel=1e-10)


def test_carrying_cg_and_ac_moves_the_whole_section_and_keeps_clamped_frequencies():
    # e.a, c.g. and a.c. shifted together: the clamped wing is the same wing, its r.a moved.
    def frequencies(aircraft):
        return solve_modes(build_structure(aircraft), clamped="wing").frequencies_hz

    base = frequencies(_wing())
    both = with_elastic_axis_offset(_wing(), 0.15, kinds=("wing",), carry=("cg", "ac"))
    np.testing.assert_allclose(frequencies(both), base, rtol=1e-8)
    ea_only = with_elastic_axis_offset(_wing(), 0.15, kinds=("wing",))
    assert np.max(np.abs(frequencies(ea_only) / base - 1)) > 1e-3


def test_carry_names_what_it_moves():
    with pytest.raises(ValueError, match="carry"):
        with_elastic_axis_offset(_wing(), 0.1, carry=("mass",))
