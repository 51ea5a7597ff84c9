"""The paper's e.a study in the dynamic response (Sec. IV.C, Figs. 10, 12-14) on the twin-jet.

The paper: first-order pitch, roll and the tip deflections and twists "reduce markedly"
when the e.a lies behind the r.a (case 3), which it puts down to the inertial terms. What
our model gives, and checks here (docs/dynamics.md, "The e.a study"):

- moving the e.a aft by 30 mm changes two arms at once: the c.g.'s (the inertial coupling)
  and the a.c.'s (the aerodynamic moment). Separated (`with_elastic_axis_offset(carry=)`),
  the inertial arm alone reduces the tip deflections and twists as the e.a moves aft — the
  paper's mechanism, in the paper's direction — while the aerodynamic arm alone increases
  the twists, as in the static trim (Fig. 5; aerodynamic force ~7x the weight at the tip).
- Together, the paper's study: pitch and wing-tip deflection fall a little (< 2 %), the
  twists grow: the aerodynamic arm wins at 250 m/s. Not the paper's "marked" drop.
"""

import numpy as np
import pytest

from flexloads.control.lqr import lqr_gain, paper_weights
from flexloads.dynamics.eom import build_flight_model
from flexloads.dynamics.linearize import linearize
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.gust import OneMinusCosineGust, front_ahead_of
from flexloads.model import load_model
from flexloads.model.variants import with_elastic_axis_offset
from flexloads.response import fly_gust, peak_responses

CASES = (-0.030, 0.0, 0.030)  # Table 2, positive aft of the r.a
CARRY = {"paper study": (), "inertia only": ("ac",), "aero arm only": ("cg",),
         "whole section": ("cg", "ac")}  # fmt: skip


def _peaks(aircraft):
    model = build_flight_model(aircraft)
    result = trim(model, TrimCondition(250.0, 7620.0))
    linear = linearize(model, result)
    gain = lqr_gain(linear.A, linear.B, *paper_weights(linear))
    front = front_ahead_of(model.strips.position)
    gust = OneMinusCosineGust.lasting(5.0, 4.0, 250.0, front=front)  # the paper's gust
    dt = 0.005  # the tip twists peak at gust entry; converged to 1e-4 at this step
    times = np.arange(0.0, 6.0 + dt / 2, dt)
    summary = peak_responses(fly_gust(model, result, linear, gust, times, gain=gain))
    return np.array([summary["peaks"]["pitch"],
                     summary["tips"]["right_wing"]["deflection_m"],
                     summary["tips"]["right_wing"]["twist_deg"],
                     summary["tips"]["right_tail"]["twist_deg"]])  # fmt: skip


@pytest.fixture(scope="module")
def study():
    base = load_model("twinjet")
    middle = _peaks(with_elastic_axis_offset(base, 0.0))  # case 2 is the same for every variant
    out = {}
    for name, carry in CARRY.items():
        ends = [
            _peaks(with_elastic_axis_offset(base, y, carry=carry)) for y in (CASES[0], CASES[2])
        ]
        out[name] = np.array([ends[0], middle, ends[1]])
    return out


PITCH, WING_DEFLECTION, WING_TWIST, TAIL_TWIST = range(4)


def _falls(values):
    return bool(np.all(np.diff(values) < 0))


def _grows(values):
    return bool(np.all(np.diff(values) > 0))


def test_inertial_arm_alone_reduces_tip_motions_as_the_ea_moves_aft(study):
    peaks = study["inertia only"]
    for quantity in (WING_DEFLECTION, WING_TWIST, TAIL_TWIST):
        assert _falls(peaks[:, quantity]), quantity
    # Not a rounding effect: case 3 against case 1, more than 3 %.
    assert np.all(peaks[2, 1:] < 0.97 * peaks[0, 1:])


def test_aerodynamic_arm_alone_increases_the_tip_twists_as_the_ea_moves_aft(study):
    peaks = study["aero arm only"]
    for quantity in (WING_TWIST, TAIL_TWIST):
        assert _grows(peaks[:, quantity]), quantity
        assert peaks[2, quantity] > 1.1 * peaks[0, quantity]


def test_in_the_papers_study_the_aerodynamic_arm_wins_on_the_twists(study):
    peaks = study["paper study"]
    # The static trend (Fig. 5) carries into the dynamic twists.
    assert _grows(peaks[:, WING_TWIST]) and _grows(peaks[:, TAIL_TWIST])
    # Pitch and wing-tip deflection go the paper's way, but far from "markedly".
    assert _falls(peaks[:, PITCH]) and _falls(peaks[:, WING_DEFLECTION])
    assert peaks[2, PITCH] > 0.98 * peaks[0, PITCH]
    assert peaks[2, WING_DEFLECTION] > 0.98 * peaks[0, WING_DEFLECTION]


def test_the_arms_effects_add_up_to_the_papers_study(study):
    # With R(e, g, a) the response against the e.a, c.g. and a.c. positions, the variants
    # measure ∂e + ∂a (inertia only), ∂e + ∂g (aero arm only) and ∂e + ∂g + ∂a (whole
    # section); to first order in y their combination is the paper study's ∂e.
    change = {name: p[2] - p[0] for name, p in study.items()}
    combined = change["inertia only"] + change["aero arm only"] - change["whole section"]
    np.testing.assert_allclose(combined[1:], change["paper study"][1:], rtol=0.05)
