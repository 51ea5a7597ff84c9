"""SFM, MDM and MAM root loads on the trimmed twin-jet: docs/loads.md "Convergence on the twin-jet".

The numbers quoted are those of docs/scripts/loads_convergence.py (250 m/s, 7620 m, 1 g;
two shape functions per DOF, 32 elastic aircraft shape functions).
"""

from __future__ import annotations

import numpy as np
import pytest

from flexloads.dynamics.eom import generalized_forces
from flexloads.loads import build_load_model, displacement_loads, trim_loads
from flexloads.loads.acceleration import acceleration_loads, mode_acceleration
from flexloads.modes import solve_modes

COMPONENTS = ("right_wing", "right_tail", "aft_fuselage")
LOADS = ("shear", "bending", "torsion_ea")


@pytest.fixture(scope="module")
def case(twinjet_model, twinjet_trim):
    model, result = twinjet_model, twinjet_trim
    S = model.structure
    root = {b.name: [0.0] for b in S.beams}

    def pick(loads):
        return {c: np.array([loads[c][k][0] for k in LOADS]) for c in COMPONENTS}

    F, M, Q = generalized_forces(
        model, result.angles, result.V, result.q, result.controls, result.density
    )
    f = np.concatenate([F, M, Q])
    return {
        "S": S,
        "f": f,
        "q": result.q,
        "root": root,
        "pick": pick,
        "modes": solve_modes(S),
        "sfm": pick(trim_loads(build_load_model(model, root), result)),
        "full": pick(displacement_loads(S, result.q, root)),
    }


def _mdm_and_mam(case, count):
    S, f, root, pick = case["S"], case["f"], case["root"], case["pick"]
    mam = mode_acceleration(S, case["modes"], count)
    xi = mam.shapes.T @ S.M0[:, 6:] @ case["q"]
    # The M(0)-projection of the trim deflection is the static solution of the N-function
    # model under the trim's forces (K q = Q, modes M- and K-orthogonal): MDM(N) is what a
    # truncated model carries, not an arbitrary fit.
    np.testing.assert_allclose(xi, mam.static_coordinates(f), rtol=0, atol=1e-9 * np.abs(xi).max())
    mdm = pick(displacement_loads(S, (mam.shapes @ xi)[6:], root))
    return mdm, pick(acceleration_loads(S, mam, mam.static_coordinates(f), f, root))


@pytest.mark.parametrize("count", [2, 4, 8, 12, 18, 24])
def test_mam_gives_the_full_order_loads_whatever_the_count(case, count):
    _, mam = _mdm_and_mam(case, count)
    for c in COMPONENTS:
        full = case["full"][c]
        # Measured 3e-12 at the most: the trim solves K q = Q to 2e-15 and the residual
        # flexibility (an inverse of K) amplifies that by K's conditioning; 1e-9 is that
        # round-off with room, far below the 0.3-25 % that truncation costs MDM below.
        np.testing.assert_allclose(mam[c], full, rtol=0, atol=1e-9 * np.abs(full).max())


def test_at_the_papers_count_mdm_is_truncated_and_mam_is_not(case):
    mdm, mam = _mdm_and_mam(case, 18)
    full = case["full"]

    def gap(loads, c, i):
        return abs(loads[c][i] - full[c][i]) / abs(full[c][i])

    # Measured: wing-root torsion 15 965 against 21 181 N·m (25 %; the first symmetric wing
    # torsion function is the 17th), aft-fuselage root bending 46 371 against 51 635 N·m
    # (10 %), tail-root shear +3 647 against −375 N.
    assert gap(mdm, "right_wing", 2) > 0.2
    assert gap(mdm, "aft_fuselage", 1) > 0.08
    assert mdm["right_tail"][0] > 0 > full["right_tail"][0]
    for c in COMPONENTS:
        for i, name in enumerate(LOADS):
            if c == "aft_fuselage" and name == "torsion_ea":
                continue  # nil in symmetric flight, for every method
            assert gap(mam, c, i) < 1e-9 < gap(mdm, c, i), (c, name)


def test_full_order_gap_to_sfm_is_the_shape_functions_not_truncation(case):
    sfm, full = case["sfm"], case["full"]
    mdm, _ = _mdm_and_mam(case, 18)

    def rel(a, b):
        return abs(a - b) / abs(b)

    # Wing-root bending: full-order MDM 0.95 % from SFM (−71 610 against −72 294 N·m), so
    # two functions per DOF carry a smooth wing diagram; the bound is the measurement
    # rounded up, not a tolerance on physics. Torsion 8.7 % (21 181 against 23 201).
    assert rel(full["right_wing"][1], sfm["right_wing"][1]) < 0.012
    assert rel(full["right_wing"][2], sfm["right_wing"][2]) < 0.10
    # Wing-root shear, a slope of two functions: a quarter of SFM's (−5 233 against −20 730).
    assert 0.2 < full["right_wing"][0] / sfm["right_wing"][0] < 0.3
    # Aft fuselage: with every function MDM's root bending is 63 % above SFM's (51 635
    # against 31 746 N·m), its shear of the opposite sign (+9 140 against −11 190 N): the
    # wing junction at 1.55 m puts a kink in the bending diagram that smooth functions
    # cannot carry. Truncation to 18 moves it by −5 264 N·m, a quarter of that gap.
    discretization = full["aft_fuselage"][1] - sfm["aft_fuselage"][1]
    truncation = mdm["aft_fuselage"][1] - full["aft_fuselage"][1]
    assert discretization > 0.5 * sfm["aft_fuselage"][1] > 0
    assert 0 < -truncation < 0.3 * discretization
    assert full["aft_fuselage"][0] > 0 > sfm["aft_fuselage"][0]
