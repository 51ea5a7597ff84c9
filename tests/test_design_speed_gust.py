"""A CS-25 gust at V_D on the one-case path: a study case's ``gust.cs25 = "VD"`` and the
command line's ``--cs25 --design-speed VD`` fly CS-25.341(a)(5)(ii)'s U_ref halved, as the
envelope study's V_D cases do (flexloads.envelope.sweep.cs25_gust_cases)."""

import json
from importlib.resources import files

import pytest

from flexloads.cli import build_parser, main
from flexloads.cli.common import load_flight_model, one_case_study
from flexloads.cli.response_commands import gust_case
from flexloads.gust import discrete_gust
from flexloads.model import ModelError
from flexloads.study.envelope_study import envelope_tasks, load_envelope_study
from flexloads.study.run import case_from_settings, case_settings, gust_of
from flexloads.study.schema import parse_study


def _isa_density_ratio(h: float) -> float:
    # By hand, ISA troposphere (h < 11 km): σ = (T/T0)^(g0/(R L) − 1), T = 288.15 − 0.0065 h.
    exponent = 9.80665 / (287.05287 * 0.0065) - 1.0
    return ((288.15 - 0.0065 * h) / 288.15) ** exponent


def _u_ref_by_hand(h: float) -> float:
    # CS-25.341(a)(5)(i), metric: 17.07 m/s EAS at sea level, 13.41 at 4572 m, 6.36 at 18 288 m.
    if h <= 4572.0:
        return 17.07 - (17.07 - 13.41) * h / 4572.0
    return 13.41 - (13.41 - 6.36) * (h - 4572.0) / (18288.0 - 4572.0)


@pytest.mark.parametrize("altitude", [0.0, 3048.0, 7620.0, 10000.0])
@pytest.mark.parametrize("gradient", [9.0, 30.0, 107.0])
def test_the_vd_gust_is_half_the_vc_one_and_cs25_by_hand(altitude, gradient):
    fg = 0.8
    flown = {}
    for cs25 in (True, "VC", "VD"):
        gust, description = discrete_gust(0.0, 0.0, 250.0, altitude, gradient=gradient,
                                          cs25=cs25, fg=fg)  # fmt: skip
        flown[cs25] = gust.amplitude
        assert gust.gradient == gradient
        assert ("at V_D (U_ref halved)" in description) == (cs25 == "VD")
    assert flown["VC"] == flown[True]  # true is V_C's U_ref, as before
    assert flown["VD"] == pytest.approx(0.5 * flown["VC"], rel=1e-14)
    # U_ds = U_ref F_g (H/107)^(1/6) EAS, CS-25.341(a)(4), flown TAS = EAS/√σ.
    u_ds = _u_ref_by_hand(altitude) * fg * (gradient / 107.0) ** (1.0 / 6.0)
    assert flown["VC"] == pytest.approx(u_ds / _isa_density_ratio(altitude) ** 0.5, rel=1e-6)


def test_the_study_and_the_command_line_ask_for_it_and_refuse_what_is_not_a_speed(tmp_path):
    base = 'model = "twinjet"\n[[case]]\nname = "g"\nkind = "gust"\ngust = {{ {} }}\n'
    (case,) = parse_study(base.format('cs25 = "VD", gradient = 30.0'), "s.toml", tmp_path).cases
    assert case.gust.cs25 == "VD"
    for bad, problem in (('cs25 = "vd", gradient = 30.0', "'vd': give true, false or a "
                          "design speed, 'VC' or 'VD'"),
                         ('cs25 = 1, gradient = 30.0', "1: give true"),
                         ('cs25 = "VD"', "cs25: needs gradient H"),
                         ('cs25 = "VD", gradient = 30.0, amplitude = 5.0', "amplitude: is not "
                          "used")):  # fmt: skip
        with pytest.raises(ModelError) as caught:
            parse_study(base.format(bad), "s.toml", tmp_path)
        assert problem in str(caught.value), caught.value
    parser = build_parser()
    args = parser.parse_args(["gust", "--cs25", "--gradient", "30", "--design-speed", "VD"])
    assert gust_case(args, None)["gust"]["cs25"] == "VD"
    args = parser.parse_args(["gust", "--cs25", "--gradient", "30"])
    assert gust_case(args, None)["gust"]["cs25"] is True  # VC's, the default


def test_the_command_line_refuses_a_design_speed_without_cs25(capsys):
    for argv in (["gust", "--design-speed", "VD"], ["loads", "--design-speed", "VC"],
                 ["loads", "--turbulence", "--design-speed", "VD"]):  # fmt: skip
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1 and "--design-speed" in err, err
    assert main(["gust", "--cs25", "--gradient", "30", "--design-speed", "V_D"]) == 2
    assert "invalid choice" in capsys.readouterr().err


def _envelope_case(name: str):
    study = load_envelope_study(files("flexloads.studies") / "cs25_envelope.toml")
    for task in envelope_tasks(study):
        for case in task.cases:
            if case.name == name:
                return task, case
    raise AssertionError(f"no case {name} in the bundled envelope study")


def test_the_one_case_path_reproduces_an_envelope_vd_case(tmp_path, capsys):
    # The bundled envelope's full_high_VD_H30_up: 280 m/s at 7620 m, H = 30 m, U_ref halved;
    # its case_amplitude (docs/envelope.md) is this GustCase's amplitude.
    task, envelope = _envelope_case("full_high_VD_H30_up")
    assert (task.speed, task.airspeed, task.altitude) == ("VD", 280.0, 7620.0)
    fg = f"{envelope.alleviation!r}"
    argv = ["gust", "twinjet", "--cs25", "--design-speed", "VD", "--gradient", "30",
            "--airspeed", "280", "--altitude", "7620", "--fg", fg]  # fmt: skip
    args = build_parser().parse_args(argv)
    study = one_case_study(args, gust_case(args, None))  # the command's case, as it runs
    (case,) = study.cases
    gust, description = gust_of(case, load_flight_model(args), *study.condition(case))
    assert gust.amplitude == pytest.approx(envelope.amplitude, rel=1e-12)
    assert gust.gradient == envelope.gradient == 30.0
    assert f"U_ds {envelope.design_eas:.3f} m/s EAS" in description
    # The V_C case of the same flight point, same altitude and gradient: twice the gust.
    _, at_vc = _envelope_case("full_high_VC_H30_up")
    assert at_vc.amplitude == pytest.approx(2.0 * gust.amplitude, rel=1e-12)
    # Kept in the results' settings and read back as the same case.
    stored = json.loads(json.dumps(case_settings(case, study)))  # as settings_json holds it
    assert stored["gust_cs25"] == "VD"
    assert case_from_settings("gust", stored)["gust"]["cs25"] == "VD"
    # And flown: the command says so (a short run).
    assert main([*argv, "--time", "0.05", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["gust"] == description
