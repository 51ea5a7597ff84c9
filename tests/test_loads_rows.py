"""SFM output rows taken apart (`flexloads.loads.linear.linear_loads`) against the complex
step of SFM composed with the equations of motion, the way they were first built."""

from __future__ import annotations

import numpy as np
import pytest

from flexloads.derivatives import complex_step_jacobian
from flexloads.dynamics.eom import build_flight_model, rhs
from flexloads.dynamics.linearize import linearize, strip_wind
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.loads import build_load_model, summation_loads
from flexloads.loads.linear import linear_loads
from tests.models import two_surface_aircraft


def _reference(loads, linear, density):
    # y(x, u, w) = SFM(x, f(x, u, w), u, w), every input by complex step: rhs and SFM
    # along all states, controls and strip gusts.
    x0, u0 = linear.x0, linear.u0

    def stack(x, u, wind=None):
        xdot = rhs(loads.model, 0.0, x, u, density, wind)
        got = summation_loads(loads, x, xdot, u, density, 0.0, wind)
        return np.concatenate([got[name].values.T.ravel() for name in loads.cuts])

    still = np.zeros(len(loads.model.strips.station))
    return {
        "y0": stack(x0, u0),
        "C": complex_step_jacobian(lambda x: stack(x, u0), x0),
        "D": complex_step_jacobian(lambda u: stack(x0, u), u0),
        "F": complex_step_jacobian(lambda w: stack(x0, u0, strip_wind(w)), still),
        "F_lateral": complex_step_jacobian(lambda w: stack(x0, u0, strip_wind(w, True)), still),
    }


def _compare(loads, linear, density):
    got = linear_loads(loads, linear, density)
    expected = _reference(loads, linear, density)
    np.testing.assert_allclose(got.y0, expected["y0"], rtol=1e-13, atol=0.0)
    blocks = {}
    for i, key in enumerate(zip(got.component, got.load, strict=True)):
        blocks.setdefault(key, []).append(i)
    units = np.array(got.units)
    for name in ("C", "D", "F", "F_lateral"):
        have, want = getattr(got, name), expected[name]
        assert have.shape == want.shape, name
        for (component, load), rows in blocks.items():
            # Relative to the block's (one load of one component) largest entry; a block
            # that is nil by symmetry (a fuselage's torsion under the elevator) holds
            # round-off only, measured against the same unit's largest entry.
            same_unit = np.abs(want[units == units[rows[0]]]).max()
            scale = max(np.abs(want[rows]).max(), 1e-3 * same_unit)
            error = np.abs(have[rows] - want[rows]).max() / scale
            assert error < 1e-9, (name, component, load, error)
    return got


def test_rows_taken_apart_equal_the_whole_complex_step_on_the_twinjet(
    twinjet_model, twinjet_trim, twinjet_linear
):
    # Every component and default station (704 rows): wings with engines, tails, fin,
    # fuselage beams with lateral loads, in level flight.
    loads = build_load_model(twinjet_model)
    got = _compare(loads, twinjet_linear, twinjet_trim.density)
    assert got.C.shape == (704, twinjet_model.state_size)


@pytest.mark.parametrize("load_factor", [2.5])
def test_rows_taken_apart_equal_the_whole_complex_step_in_a_pull_up(load_factor):
    # A pitch rate (Ω ≠ 0) brings in the transport terms of the accelerations.
    aircraft, _, _ = two_surface_aircraft()
    model = build_flight_model(aircraft)
    free = ("pitch", "elevator", "elastic", "flight_path")
    result = trim(model, TrimCondition(120.0, 3000.0, load_factor=load_factor, free=free))
    linear = linearize(model, result)
    loads = build_load_model(model, {"right_wing": [0.0, 2.0, 4.5]})
    _compare(loads, linear, result.density)
