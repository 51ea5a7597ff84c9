"""Trim: closed-form two-surface aircraft, equilibrium, the paper's trends, the command."""

import json

import numpy as np
import pytest
from models import two_surface_aircraft

from flexloads.atmosphere import isa
from flexloads.cli import main
from flexloads.dynamics.eom import build_flight_model, generalized_forces
from flexloads.dynamics.trim import TrimCondition, TrimError, is_mirror_symmetric, trim
from flexloads.mass_properties import mass_properties
from flexloads.model import load_model
from flexloads.model.variants import with_elastic_axis_offset
from flexloads.model.writing import model_to_toml


def test_rigid_two_surface_aircraft_trims_as_in_closed_form():
    aircraft, wing, tail = two_surface_aircraft()
    model = build_flight_model(aircraft)
    V, h = 120.0, 3000.0
    result = trim(model, TrimCondition(V, h, free=("pitch", "elevator", "elastic")))
    # Hand calculation for the same strips: lifts L_w + L_t = W with moments about the
    # c.g. L_w Δx_w + L_t Δx_t = 0, L = q S (a (θ + i) + dcl δ). The a.c. lies on the r.a.
    props = mass_properties(model.structure.M0)
    W = props.mass * model.gravity
    q = isa(h).dynamic_pressure(V)
    S_w, S_t = 2 * wing["length"] * wing["chord"], 2 * tail["length"] * tail["chord"]
    dx_w, dx_t = wing["x"] - props.cg[0], tail["x"] - props.cg[0]
    L_w = W * dx_t / (dx_t - dx_w)
    L_t = W - L_w
    theta = L_w / (q * S_w * wing["slope"]) - np.radians(wing["incidence"])
    delta = (L_t / (q * S_t) - tail["slope"] * (theta + np.radians(tail["incidence"]))) / 1.8
    assert result.values["pitch"] == pytest.approx(np.degrees(theta), rel=1e-6)
    assert result.values["elevator"] == pytest.approx(np.degrees(delta), rel=1e-6)

    # Lift equals weight: the aerodynamic force balances gravity exactly.
    def forces(part):
        return generalized_forces(model, result.angles, result.V, result.q, result.controls,
                                  result.density, parts=(part,))  # fmt: skip

    (F_aero, M_aero, _), (F_grav, M_grav, _) = forces("aero"), forces("gravity")
    np.testing.assert_allclose(F_aero, -F_grav, atol=1e-8 * W)
    np.testing.assert_allclose(M_aero, -M_grav, atol=1e-8 * W)


@pytest.fixture(scope="module")
def twinjet_cases():
    results = {}
    for case, y in ((1, -0.030), (2, 0.0), (3, 0.030)):
        model = build_flight_model(with_elastic_axis_offset(load_model("twinjet"), y))
        results[case] = (model, trim(model, TrimCondition(250.0, 7620.0)))
    return results


def test_trimmed_twinjet_is_in_equilibrium(twinjet_cases):
    model, result = twinjet_cases[1]
    weight = model.structure.M0[0, 0] * model.gravity
    F, M, Q = generalized_forces(model, result.angles, result.V, result.q, result.controls,
                                 result.density)  # fmt: skip
    # Level flight, Ω = 0 and s = 0: Σ forces and moments vanish and K q = Q.
    assert np.abs(F).max() < 1e-8 * weight and np.abs(M).max() < 1e-8 * weight
    K = model.structure.K[6:, 6:]
    np.testing.assert_allclose(K @ result.q, Q, atol=1e-8 * np.abs(Q).max())
    assert np.abs(result.q).max() > 0  # it did deform


def test_twinjet_case_1_trims_near_the_papers_values(twinjet_cases):
    # Sec. IV.A: u⁽⁰⁾ = [1.55°, 0, 0, 76.4 %], θ⁽⁰⁾ = 0.55° (the model is calibrated to it).
    _, result = twinjet_cases[1]
    v = result.values
    assert v["pitch"] == pytest.approx(0.55, abs=0.05)
    assert v["elevator"] == pytest.approx(1.55, abs=0.05)
    assert v["throttle"] == pytest.approx(0.764, abs=0.01)
    assert abs(v["aileron"]) < 1e-6 and abs(v["rudder"]) < 1e-6


def _tip(model, result, name):
    deflection, twist = model.structure.beam(name).deflection_and_twist(result.q)
    return deflection[-1], np.degrees(twist[-1])


def test_papers_trends_as_the_elastic_axis_moves_aft(twinjet_cases):
    # Figs. 4-5: from case 1 (e.a 30 mm ahead) to case 3 (30 mm behind), the elevator
    # falls, the tip twists of wing and tail rise, the pitch changes by under 0.1°.
    values = [twinjet_cases[c][1].values for c in (1, 2, 3)]
    elevator = [v["elevator"] for v in values]
    pitch = [v["pitch"] for v in values]
    assert elevator[0] > elevator[1] > elevator[2]
    assert max(pitch) - min(pitch) < 0.1
    assert max(v["throttle"] for v in values) - min(v["throttle"] for v in values) < 0.01
    for name in ("right_wing", "right_tail"):
        twist = [_tip(*twinjet_cases[c], name)[1] for c in (1, 2, 3)]
        assert twist[0] < twist[1] < twist[2], (name, twist)


def test_trim_that_cannot_converge_names_the_residual():
    model = build_flight_model(load_model("twinjet"))
    with pytest.raises(TrimError, match="residual F_z"):
        trim(model, TrimCondition(30.0, 7620.0))  # far too slow to fly


def test_trim_command_prints_one_json_document(capsys):
    assert main(["trim", "twinjet", "--ea-offset", "-0.03", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["converged"] is True
    assert set(document["controls"]) == {"elevator_deg", "aileron_deg", "rudder_deg", "throttle"}
    wing = document["components"]["right_wing"]
    assert len(wing["station_m"]) == len(wing["deflection_m"]) == len(wing["twist_deg"]) == 20
    assert wing["deflection_m"][-1] > 0  # the wing bends up


def test_trim_command_reports_a_failed_trim_in_one_line(capsys):
    assert main(["trim", "twinjet", "--airspeed", "30"]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "did not converge" in err


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["trim", "twinjet", "--altitude", "25000"], "outside"),
        (["trim", "twinjet", "--airspeed", "-5"], "airspeed"),
        (["trim", "cantilever"], "no component has aerodynamic strips"),
    ],
)
def test_trim_command_bad_input(argv, needle, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and needle in err


def test_climb_needs_the_thrust_of_weight_times_sin_gamma(twinjet_model, twinjet_trim):
    model = twinjet_model
    weight = model.structure.M0[0, 0] * model.gravity
    level = twinjet_trim
    climb = trim(model, TrimCondition(250.0, 7620.0, flight_path_deg=2.0))
    thrust = model.engine_max.sum()
    extra = (climb.values["throttle"] - level.values["throttle"]) * thrust
    # Drag changes a little with the lift W cos γ; the rest is W sin γ.
    assert extra == pytest.approx(weight * np.sin(np.radians(2.0)), rel=0.02)


def test_fixed_throttle_with_free_flight_path_finds_the_climb_angle():
    model = build_flight_model(load_model("twinjet"))
    climb = trim(model, TrimCondition(250.0, 7620.0, flight_path_deg=2.0))
    found = trim(model, TrimCondition(250.0, 7620.0, free=("pitch", "elevator", "flight_path",
                                                           "elastic"),
                                      fixed={"throttle": climb.values["throttle"]}))  # fmt: skip
    assert found.values["flight_path"] == pytest.approx(2.0, abs=1e-6)
    assert found.values["pitch"] == pytest.approx(climb.values["pitch"], abs=1e-6)


def test_pull_up_lift_is_load_factor_times_weight(twinjet_model, twinjet_trim):
    model = twinjet_model
    weight = model.structure.M0[0, 0] * model.gravity
    result = trim(model, TrimCondition(250.0, 7620.0, load_factor=2.5))
    F, _, _ = generalized_forces(model, result.angles, result.V, result.q, result.controls,
                                 result.density, parts=("aero", "thrust"))  # fmt: skip
    # Body z is down; along the flight path's normal the aerodynamic force is −n W.
    theta = np.radians(result.values["pitch"])
    normal = -np.sin(theta) * F[0] + np.cos(theta) * F[2]
    assert -normal == pytest.approx(2.5 * weight, rel=1e-3)
    level = twinjet_trim
    tip = [model.structure.beam("right_wing").deflection_and_twist(r.q)[0][-1]
           for r in (level, result)]  # fmt: skip
    assert tip[1] > 2.0 * tip[0]  # the wing bends about n times as much


def test_a_response_command_that_cannot_trim_says_so_in_one_line_with_status_1(capsys):
    # gust, turbulence and linearize share the trim step (cli.common.trim_level_flight).
    assert main(["gust", "twinjet", "--airspeed", "30"]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "twinjet" in err and "Traceback" not in err


def _moved_tail_station(aircraft, shift=0.08):
    # The slightly asymmetric aircraft: one right-tail station 8 cm outboard.
    components = list(aircraft.components)
    i = [c.name for c in components].index("right_tail")
    station = list(components[i].sections.station)
    station[5] += shift
    sections = components[i].sections.model_copy(update={"station": tuple(station)})
    components[i] = components[i].model_copy(update={"sections": sections})
    return aircraft.model_copy(update={"components": tuple(components)})


def _left_wing_incidence(aircraft, change_deg):
    components = list(aircraft.components)
    i = [c.name for c in components].index("left_wing")
    incidence = components[i].incidence_deg + change_deg
    components[i] = components[i].model_copy(update={"incidence_deg": incidence})
    return aircraft.model_copy(update={"components": tuple(components)})


def test_mirror_symmetry_is_found_in_the_structure_and_in_the_aerodynamics():
    twinjet = load_model("twinjet")
    assert is_mirror_symmetric(build_flight_model(twinjet))
    assert is_mirror_symmetric(build_flight_model(two_surface_aircraft(stiffness=3e6)[0]))
    assert not is_mirror_symmetric(build_flight_model(_moved_tail_station(twinjet)))
    # the structure symmetric, one wing's strips not: only the equations of motion see it
    assert not is_mirror_symmetric(build_flight_model(_left_wing_incidence(twinjet, 0.01)))


def test_an_asymmetric_aircraft_trims_with_its_lateral_variables_freed():
    model = build_flight_model(_moved_tail_station(load_model("twinjet")))
    weight = model.structure.M0[0, 0] * model.gravity
    result = trim(model, TrimCondition(250.0, 7620.0))
    assert result.freed == ("bank",)  # aileron and rudder are free by default
    F, M, _ = generalized_forces(model, result.angles, result.V, result.q, result.controls,
                                 result.density)  # fmt: skip
    # in equilibrium, the lateral force and moments included
    assert np.abs(F).max() < 1e-8 * weight and np.abs(M).max() < 1e-8 * weight
    assert result.values["bank"] != 0.0
    # With bank held at zero it cannot: the message says what to free.
    with pytest.raises(TrimError, match=r"residual F_y .*free bank to balance it"):
        trim(model, TrimCondition(250.0, 7620.0, fixed={"bank": 0.0}))


def test_a_symmetric_aircraft_trims_with_bank_fixed_as_before(twinjet_model, twinjet_trim):
    model = twinjet_model
    result = twinjet_trim
    assert result.freed == () and result.values["bank"] == 0.0
    # the same solve as with bank fixed explicitly (the trim before lateral freeing)
    fixed = trim(model, TrimCondition(250.0, 7620.0, fixed={"bank": 0.0}))
    assert result.values == fixed.values
    np.testing.assert_array_equal(result.q, fixed.q)


def test_the_commands_say_when_the_trim_freed_lateral_variables(tmp_path, capsys):
    path = tmp_path / "asymmetric.toml"
    path.write_text(model_to_toml(_moved_tail_station(load_model("twinjet"))))
    assert main(["trim", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["freed"] == ["bank"]
    assert main(["trim", str(path)]) == 0
    assert "bank (the model is not mirror-symmetric)" in capsys.readouterr().out
    # gust, turbulence and linearize trim through cli.common: one note on stderr
    assert main(["linearize", str(path), "--json"]) == 0
    captured = capsys.readouterr()
    assert "bank freed in the trim" in captured.err and len(captured.err.splitlines()) == 1
    assert main(["trim", "twinjet", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["freed"] == []
