"""Mode labels: the coupled-mode rule (two components where neither dominates) and pairing by
the primary label."""

import numpy as np
import pytest

from flexloads.model import load_model
from flexloads.modes import COUPLED_SHARE_RATIO, ModeLabel, _label, find_label, solve_modes
from flexloads.structure import build_structure


def _split(**shares):
    """A strain-energy split from keyword shares such as H_B=0.5, F_T=0.1."""
    out = {(g, d): 0.0 for g in "FWHV" for d in ("bending", "torsion")}
    for key, value in shares.items():
        group, deformation = key.split("_")
        out[(group, {"B": "bending", "T": "torsion"}[deformation])] = value
    return out


def test_a_fifty_fifty_mode_is_labelled_by_both_components_in_order_of_share():
    group, deformation, partner = _label(_split(H_B=0.50, F_B=0.49, W_B=0.01))
    assert (group, deformation, partner) == ("H", "bending", ("F", "bending"))
    assert ModeLabel(group, deformation, "symmetric", 1, partner).text == (
        "First symmetric H-B/F-B"
    )


def test_a_ninety_ten_mode_is_labelled_by_its_dominant_component_alone():
    group, deformation, partner = _label(_split(W_B=0.9, F_B=0.1))
    assert (group, deformation, partner) == ("W", "bending", None)
    assert ModeLabel(group, deformation, "antisymmetric", 2, partner).text == (
        "Second asymmetric W-B"
    )


def test_the_partner_is_a_component_total_with_its_own_larger_deformation():
    # Fuselage 0.42 = 0.12 bending + 0.30 torsion against the fin's 0.45: coupled, and the
    # fuselage part is named by its torsion.
    group, deformation, partner = _label(_split(V_B=0.45, F_B=0.12, F_T=0.30, W_B=0.13))
    assert (group, deformation, partner) == ("V", "bending", ("F", "torsion"))


@pytest.mark.parametrize(
    ("second", "coupled"),
    [(COUPLED_SHARE_RATIO * 0.5 * 1.001, True), (COUPLED_SHARE_RATIO * 0.5 * 0.999, False)],
)
def test_the_rule_turns_at_the_share_ratio(second, coupled):
    partner = _label(_split(F_T=0.5, H_B=second))[2]
    assert (partner is not None) == coupled


def test_a_primary_label_and_its_coupled_form_name_the_same_mode():
    labels = [
        ModeLabel("W", "bending", "symmetric", 1),
        ModeLabel("H", "bending", "symmetric", 1, ("F", "bending")),
        ModeLabel("F", "bending", "symmetric", 1, ("H", "bending")),
    ]
    assert find_label(labels, "First symmetric H-B") == 1
    assert find_label(labels, "First symmetric H-B/F-B") == 1
    # The partner written in a targets file need not be the one found: it comes and goes.
    assert find_label(labels, "First symmetric F-B") == 2
    assert find_label(labels, "First symmetric F-B/W-B") == 2
    assert find_label(labels, "Second symmetric H-B") is None


def test_twinjet_tail_fuselage_pair_is_labelled_coupled_from_its_strain_energy():
    structure = build_structure(load_model("twinjet"))
    modes = solve_modes(structure, count=12)
    for j, text in ((8, "First symmetric H-B/F-B"), (11, "First symmetric F-B/H-B")):
        assert modes.labels[j].text == text
        # The split recomputed here from the K blocks of the tailplane and the fuselage.
        d = modes.shapes[:, j]
        energy = {}
        for b in structure.beams:
            group = {"horizontal_tail": "H", "fuselage": "F"}.get(b.component.kind)
            if group is None:
                continue
            idx = [6 + i for dof in (b.dofs.bending, b.dofs.lateral, b.dofs.torsion)
                   if dof is not None for i in range(dof.start, dof.stop)]  # fmt: skip
            energy[group] = energy.get(group, 0.0) + d[idx] @ (structure.K[idx] @ d)
        total = d @ structure.K @ d
        h, f = energy["H"] / total, energy["F"] / total
        assert min(h, f) / max(h, f) >= COUPLED_SHARE_RATIO
    # The first symmetric wing bending is almost all wing: one label.
    assert modes.labels[6].text == "First symmetric W-B"
    assert modes.labels[6].partner is None
    assert np.isclose(sum(modes.energy[6].values()), 1.0)
