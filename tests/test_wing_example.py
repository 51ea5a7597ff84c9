"""The bundled Goland wing (`wing`) and its targets file: divergence in closed form, the
same flutter as the test builder's finer wing, and a tuning that recovers known factors."""

from pathlib import Path

import numpy as np
import pytest
from test_flutter import goland_with_strips

from flexloads.dynamics.eom import build_flight_model
from flexloads.model import bundled_models, load_model, parse_model
from flexloads.stability.divergence import divergence
from flexloads.stability.flutter import aeroelastic_matrices, stability_sweep
from flexloads.tuning import load_targets, tune

ROOT = Path(__file__).resolve().parents[1]
# Goland's wing (wing.toml's header): semi-span, chord, GJ, a.c. ahead of the e.a.
L, C, GJ, E = 6.096, 1.8288, 0.987e6, 0.08 * 1.8288


def test_wing_is_bundled():
    assert "wing" in bundled_models()


def test_bundled_wing_diverges_at_the_strip_theory_value():
    # q_D = (π/2)² GJ / (a e c L²), a = 2π: the first torsion function is the exact mode.
    q_D = (np.pi / 2) ** 2 * GJ / (2 * np.pi * E * C * L**2)
    result = divergence(build_flight_model(load_model("wing")), density=1.225, component="wing")
    assert result.dynamic_pressure == pytest.approx(q_D, rel=1e-9)
    assert result.speed == pytest.approx(np.sqrt(2 * q_D / 1.225), rel=1e-9)


def test_bundled_wing_flutters_as_the_finer_goland_wing_below_divergence():
    # The 20-section file against the 60-section builder of test_flutter.py: the same wing
    # transcribed twice, so the flutter speeds differ by the discretization alone.
    speeds = np.linspace(5.0, 300.0, 60)

    def flutter(model):
        return stability_sweep(aeroelastic_matrices(model, "wing"), speeds, 1.225)

    bundled = flutter(build_flight_model(load_model("wing")))
    fine = flutter(build_flight_model(parse_model(goland_with_strips())))
    assert bundled.flutter_speed == pytest.approx(fine.flutter_speed, rel=1e-4)
    assert bundled.flutter_frequency_hz == pytest.approx(fine.flutter_frequency_hz, rel=1e-4)
    assert bundled.flutter_speed < bundled.divergence_speed


def test_tuning_the_wing_to_its_gvt_targets_recovers_the_factors_they_were_made_with():
    # examples/wing/gvt.toml holds the frequencies of the wing with EI × 0.95 and GJ × 1.06.
    spec = load_targets(ROOT / "examples" / "wing" / "gvt.toml")
    result = tune(load_model("wing"), spec)
    before = [abs(t.before_hz / t.target_hz - 1.0) for t in result.targets]
    assert min(before) > 0.005  # the targets leave the tuner something to do
    # The targets are rounded to 1 mHz: a relative 1e-4 on the frequencies.
    assert result.factors["wing_EI"] == pytest.approx(0.95, abs=1e-3)
    assert result.factors["wing_GJ"] == pytest.approx(1.06, abs=1e-3)
