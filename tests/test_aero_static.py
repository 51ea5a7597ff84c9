"""Static aeroelasticity of a uniform clamped wing in strip theory, against closed forms;
the divergence command; bad aerodynamic input."""

import json

import numpy as np
import pytest
from models import uniform_beam
from scipy.integrate import quad

from flexloads.cli import main
from flexloads.dynamics.eom import build_flight_model
from flexloads.model import parse_model
from flexloads.stability.divergence import divergence, static_deformation

L, C, E, A, GJ, EI = 6.0, 1.5, 0.3, 2 * np.pi, 4.0e5, 2.0e6


def _wing(sections=200, torsion=12, sweep=0.0):
    return build_flight_model(parse_model(_wing_data(sections, torsion, sweep)))


def test_divergence_of_a_uniform_wing_is_the_classical_value():
    # q_D = (π/2)² GJ / (a e c L²) (docs/validation.md): the first torsion function is the
    # exact mode.
    q_D = (np.pi / 2) ** 2 * GJ / (A * E * C * L**2)
    result = divergence(_wing(), density=1.225, component="wing")
    assert result.dynamic_pressure == pytest.approx(q_D, rel=1e-9)
    assert result.speed == pytest.approx(np.sqrt(2 * q_D / 1.225), rel=1e-9)


def test_sweep_back_raises_the_divergence_pressure():
    straight = divergence(_wing(sections=60), 1.225, "wing").dynamic_pressure
    swept = divergence(_wing(sections=60, sweep=20.0), 1.225, "wing").dynamic_pressure
    assert swept > 1.5 * straight


def test_static_twist_and_tip_deflection_match_the_closed_form():
    # GJ θ'' + q c a e (α₀ + θ) = 0, θ(0) = θ'(L) = 0:
    # θ(y) = α₀ [tan λL sin λy + cos λy − 1], λ² = q c a e / GJ. Lift per length
    # ℓ = q c a (α₀ + θ) bends the beam: w(L) = ∫₀ᴸ ℓ(η)(L η²/2 − η³/6) dη / EI.
    # Small α₀: the closed form is linear, strip theory here is not.
    q_D = (np.pi / 2) ** 2 * GJ / (A * E * C * L**2)
    q_dyn, alpha = 0.5 * q_D, np.radians(0.2)
    lam = np.sqrt(q_dyn * C * A * E / GJ)
    model = _wing()
    q = static_deformation(model, np.sqrt(2 * q_dyn / 1.225), 1.225, np.degrees(alpha), "wing")
    deflection, twist = model.structure.beam("wing").deflection_and_twist(q, np.array([L]))

    def theta(y):
        return alpha * (np.tan(lam * L) * np.sin(lam * y) + np.cos(lam * y) - 1.0)

    lift, _ = quad(lambda y: q_dyn * C * A * (alpha + theta(y)) * (L * y**2 / 2 - y**3 / 6), 0, L)
    assert twist[0] == pytest.approx(theta(L), rel=1e-4)
    assert deflection[0] == pytest.approx(lift / EI, rel=1e-4)


def _wing_data(sections=200, torsion=12, sweep=0.0):
    data = uniform_beam(sections=sections, bending=8, torsion=torsion, EI=EI, GJ=GJ)
    component = data["components"][0]
    component["sweep_deg"] = sweep
    r = component["sections"]["station"]
    # a.c. E ahead of the e.a (which lies on the r.a)
    component["strips"] = {"station": r, "chord": C, "ac_offset": -E, "lift_slope": A}
    return data


def test_divergence_command_json(tmp_path, capsys):
    from test_model_errors import write_model

    path = write_model(_wing_data(sections=40, torsion=4), tmp_path)
    argv = ["divergence", str(path), "--component", "wing", "--clamped", "--density", "1.0"]
    assert main([*argv, "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["component"] == "wing" and document["density_kg_m3"] == 1.0
    q_D = (np.pi / 2) ** 2 * GJ / (A * E * C * L**2)
    assert document["dynamic_pressure_pa"] == pytest.approx(q_D, rel=1e-9)
    assert document["speed_m_s"] == pytest.approx(np.sqrt(2 * q_D))
    assert main(argv) == 0 and "Divergence of the wing" in capsys.readouterr().out


def _bad(tmp_path, mutate):
    data = uniform_beam(sections=4, bending=2, torsion=2)
    c = data["components"][0]
    c["strips"] = {"station": c["sections"]["station"], "chord": 1.0}
    data["controls"] = [{"name": "aileron", "surfaces": [
        {"component": "wing", "stations": [0.0, 6.0], "dcl": 2.0}]}]  # fmt: skip
    mutate(data)
    from test_model_errors import write_model

    return write_model(data, tmp_path)


@pytest.mark.parametrize(
    ("mutate", "needle"),
    [
        (lambda d: d["components"][0]["strips"].update(station=[1.0, 2.0, 3.0, 7.0]),
         "outside the beam"),
        (lambda d: d["components"][0]["strips"].update(chord=-1.0), "chord[0]"),
        (lambda d: d["controls"][0]["surfaces"][0].update(component="tail"),
         "unknown component 'tail'"),
        (lambda d: d["controls"][0].update(name="flaperon"), "controls"),
        (lambda d: d["controls"][0]["surfaces"][0].update(stations=[6.5, 7.0]), "beyond"),
        (lambda d: d["components"][0]["strips"].update(lift_slope=0.0), "lift_slope"),
    ],
)  # fmt: skip
def test_bad_aerodynamic_input_gets_the_one_line_error(tmp_path, capsys, mutate, needle):
    path = _bad(tmp_path, mutate)
    assert main(["mass", str(path)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and needle in err and str(path) in err
