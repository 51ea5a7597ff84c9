"""One instability criterion for every sweep: a root is unstable when its real part is above
round-off relative to the size of the roots; undamped (neutral) modes are never flutter."""

import numpy as np
import pytest
from models import uniform_beam

from flexloads.atmosphere import isa
from flexloads.dynamics.eom import build_flight_model
from flexloads.model import load_model, parse_model
from flexloads.model.schema import Damping
from flexloads.stability.flutter import aeroelastic_matrices, stability_sweep
from flexloads.stability.roots import (
    ROUNDOFF_TOLERANCE,
    damping_ratio,
    flutter_g,
    neutral_roots,
    undamped_roots,
    unstable_roots,
)


def _pair(sigma, omega):
    return np.array([sigma + 1j * omega, sigma - 1j * omega])


def test_round_off_neutral_is_not_unstable_but_damping_ratio_1e_6_is():
    # The twin-jet's largest root (787 1/s) sets the scale; a 2 Hz mode beside it.
    omega = 2 * np.pi * 2.0
    fast = _pair(-10.0, 785.0)
    zeta = 1e-6
    sigma = zeta * omega / np.sqrt(1 - zeta**2)
    for sign, expected in ((+1, True), (-1, False)):
        roots = np.concatenate([fast, _pair(sign * sigma, omega)])
        assert unstable_roots(roots)[2:].all() == expected
        assert not undamped_roots(roots)[2:].any()
        np.testing.assert_allclose(damping_ratio(roots)[2:], -sign * zeta, rtol=1e-9)
    for noise in (1e-13, -1e-13, 5e-16 * 787):  # round-off of the restrained twin-jet
        roots = np.concatenate([fast, _pair(noise, omega)])
        assert not unstable_roots(roots).any()
        assert undamped_roots(roots)[2:].all() and not neutral_roots(roots).any()


def test_zero_real_and_spiral_roots_in_one_convention():
    # The free twin-jet at 150 m/s: four zero roots, the spiral at 2.4e-7 of the largest.
    scale = 1337.0
    roots = np.array([0.0, 1e-14, -2.4e-7 * scale, 3.0, -5.0, -1.0 + 1e-20j, scale + 0j])
    assert neutral_roots(roots).tolist() == [True, True] + [False] * 5
    # the spiral, diverging at the same size, is unstable; real roots have zeta = -sign(sigma)
    assert unstable_roots(-roots)[2] and not unstable_roots(roots)[2]
    zeta = damping_ratio(roots)
    assert np.isnan(zeta[:2]).all()
    np.testing.assert_allclose(zeta[2:], [1.0, -1.0, 1.0, 1.0, -1.0])
    assert np.isnan(flutter_g(roots)).all()  # g is for oscillations only
    assert flutter_g(_pair(-1.0, 4.0)).tolist() == [-0.5, -0.5]
    assert 1e4 * 6.7e-16 < ROUNDOFF_TOLERANCE < 2.4e-7 / 1e3  # round-off, spiral: margins


def _undamped(aircraft):
    return aircraft.model_copy(update={"damping": Damping()})


def test_undamped_restrained_twinjet_has_no_flutter_below_mach_1():
    # Fuselage modes without strips and without structural damping stay at σ = ±1e-13.
    model = build_flight_model(_undamped(load_model("twinjet")))
    air = isa(7620.0)
    speeds = np.linspace(5.0, 0.95 * air.speed_of_sound, 60)
    sweep = stability_sweep(aeroelastic_matrices(model), speeds, air.density)
    assert sweep.flutter_speed is None and sweep.divergence_speed is None
    assert len(sweep.undamped_at) == len(speeds)  # reported as undamped instead
    assert np.nanmax(np.abs(sweep.eigenvalues.real[:, :])) > 0
    g = sweep.damping
    assert np.all(np.isnan(g) | (g <= 2 * ROUNDOFF_TOLERANCE * 800 / 6.0))


def cantilever_with_strips(ac_offset=0.0):
    """The bundled cantilever (6 m, 30 kg/m) with 1 m strips, a.c. `ac_offset` aft of the e.a."""
    data = uniform_beam()
    station = data["components"][0]["sections"]["station"]
    data["components"][0]["strips"] = {"station": station, "chord": 1.0,
                                       "ac_offset": ac_offset, "lift_slope": 2 * np.pi}  # fmt: skip
    return parse_model(data)


def test_cantilever_with_strips_on_the_elastic_axis_has_no_flutter():
    # a.c. on the e.a and c.g. on it: no aerodynamic coupling of bending and torsion, so no
    # flutter (nor divergence, q A has no torsion stiffness term); in-plane modes undamped.
    model = build_flight_model(cantilever_with_strips())
    matrices = aeroelastic_matrices(model, "wing")
    sweep = stability_sweep(matrices, np.linspace(5.0, 400.0, 80), 1.225)
    assert sweep.flutter_speed is None and sweep.divergence_speed is None


def test_cantilever_with_the_ac_well_ahead_of_the_ea_diverges_where_the_eigenvalues_say():
    # a.c. 0.25 m ahead of the e.a: divergence at q_D = GJ (π/2L)² / (e c a q) exactly for a
    # uniform wing in strips (Bisplinghoff), against the sweep's onset of a real root.
    model = build_flight_model(cantilever_with_strips(ac_offset=-0.25))
    matrices = aeroelastic_matrices(model, "wing")
    sweep = stability_sweep(matrices, np.linspace(5.0, 400.0, 80), 1.225)
    q_D = 4.0e5 * (np.pi / 12.0) ** 2 / (0.25 * 1.0 * 2 * np.pi)
    V_D = np.sqrt(2 * q_D / 1.225)
    assert sweep.divergence_speed == pytest.approx(V_D, rel=2e-3)
    lam = np.linalg.eigvals(matrices.state_matrix(sweep.divergence_speed, 1.225))
    assert np.abs(lam).min() < 1e-6 * np.abs(lam).max()  # a root through zero
