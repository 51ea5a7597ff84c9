"""A gust's inputs refused at the input layer, one line and exit status 2, before any work:
a CS-25 gust above CS-25.341(a)(5)'s U_ref table (18 288 m), and a gust duration whose
gradient H = V·T/2 lies outside the gradient's own range; command line and study file."""

from pathlib import Path

import pytest

from flexloads.cli import build_parser, main
from flexloads.cli import common as cli_common
from flexloads.gust import U_REF_ALTITUDE_RANGE, OneMinusCosineGust, reference_gust_velocity
from flexloads.model import ModelError
from flexloads.study import envelope_study, schema
from flexloads.study.schema import parse_study

TOP = 18288.0  # m, 60 000 ft: CS-25.341(a)(5)'s U_ref table ends there (6.36 m/s EAS)


@pytest.fixture
def no_model(monkeypatch):
    # A refusal at the input layer comes before any model is loaded.
    def no_work(*args, **kwargs):
        raise AssertionError("a model was loaded for a bad option")

    monkeypatch.setattr(cli_common, "load_model", no_work)


def _one_line(capsys, *words: str) -> str:
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err  # no traceback
    for word in words:
        assert word in err, err
    return err


def test_the_library_keeps_its_table_and_its_value_error():
    assert U_REF_ALTITUDE_RANGE == (0.0, TOP)
    assert reference_gust_velocity(TOP) == pytest.approx(6.36, abs=1e-12)  # the table's end
    assert reference_gust_velocity(TOP, "VD") == pytest.approx(3.18, abs=1e-12)
    with pytest.raises(ValueError, match="18288"):
        reference_gust_velocity(19000.0)  # a direct library caller still gets ValueError
    # The envelope study bounds its flight points' altitude by the same table.
    assert envelope_study.U_REF_ALTITUDE == U_REF_ALTITUDE_RANGE


@pytest.mark.parametrize("command", ["gust", "loads"])
def test_a_cs25_gust_above_the_u_ref_table_is_one_line_naming_altitude(command, no_model, capsys):
    argv = [command, "twinjet", "--cs25", "--gradient", "30", "--altitude", "19000"]
    assert main(argv) == 2
    _one_line(capsys, "command line", "--altitude", "19000 m", "18288 m")


@pytest.mark.parametrize("command", ["gust", "loads"])
def test_up_to_the_table_and_without_cs25_above_it_the_options_pass(command):
    # The option checks (cli.main runs args.check before any model): at 18 288 m a CS-25
    # gust is CS-25's; at 20 000 m a gust of given amplitude has no U_ref to look up.
    parser = build_parser()
    for argv in ([command, "--cs25", "--gradient", "30", "--altitude", f"{TOP:g}"],
                 [command, "--gradient", "30", "--altitude", "20000"]):  # fmt: skip
        args = parser.parse_args(argv)
        args.check(args)


STUDY = """model = "twinjet"
[flight]
airspeed = {airspeed}
altitude = {altitude}
[[case]]
name = "g"
kind = "gust"
{case}
"""


def _study_error(tmp_path: Path, capsys, airspeed=250.0, altitude=7620.0, case="") -> str:
    # The same file through the library (ModelError) and flexloads run (exit 2, one line).
    text = STUDY.format(airspeed=airspeed, altitude=altitude, case=case)
    path = tmp_path / "limits.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ModelError) as caught:
        parse_study(text, str(path), tmp_path)
    assert main(["run", str(path), "--out", str(tmp_path)]) == 2
    err = _one_line(capsys, str(path))
    assert str(caught.value) in err
    assert not (tmp_path / "limits.nc").exists()
    field, problem = caught.value.field, caught.value.problem
    return f"{field}: {problem}" if field else problem  # a check across the study names its own


def test_a_study_cs25_gust_above_the_table_names_the_altitude_it_took(tmp_path, capsys):
    gust = "gust = { cs25 = true, gradient = 30.0 }"
    message = _study_error(tmp_path, capsys, altitude=19000.0, case=gust)
    assert message.startswith("flight.altitude: 19000 m is above 18288 m"), message
    message = _study_error(tmp_path, capsys, case=f"altitude = 18500.0\n{gust}")
    assert message.startswith("case[g].altitude: 18500 m is above 18288 m"), message
    message = _study_error(tmp_path, capsys, altitude=19000.0,
                           case='gust = { cs25 = "VD", gradient = 30.0 }')  # fmt: skip
    assert message.startswith("flight.altitude: 19000 m"), message


def test_a_study_gust_at_the_table_or_not_cs25_above_it_is_taken(tmp_path):
    for altitude, gust in ((TOP, "gust = { cs25 = true, gradient = 30.0 }"),
                           (20000.0, "gust = { amplitude = 5.0, gradient = 30.0 }")):  # fmt: skip
        text = STUDY.format(airspeed=250.0, altitude=altitude, case=gust)
        (case,) = parse_study(text, "limits.toml", tmp_path).cases
        assert case.gust.gradient == 30.0


def test_the_duration_range_can_be_met_at_some_airspeed_at_both_ends():
    # Every duration the option's own range allows is a gradient in range at some airspeed:
    # its shortest at the top airspeed, its longest at the lowest.
    (v_low, v_high), (t_low, t_high) = schema.AIRSPEED, schema.GUST_DURATION
    h_low, h_high = schema.GUST_GRADIENT
    assert h_low <= 0.5 * v_high * t_low <= h_high
    assert h_low <= 0.5 * v_low * t_high <= h_high
    assert (cli_common.GUST_DURATION.low, cli_common.GUST_DURATION.high) == (t_low, t_high)


def _advised(message: str) -> tuple[float, float]:
    # "... give a duration in [a, b] s ..." of the message.
    interval = message.split("give a duration in [", 1)[1].split("]", 1)[0]
    low, high = (float(x) for x in interval.split(","))
    return low, high


@pytest.mark.parametrize(("airspeed", "duration", "H"),
                         [("250", "0.03", "3.75"), ("300", "0.03", "4.5"),
                          ("100", "60", "3000")])  # fmt: skip
def test_a_duration_whose_gradient_is_out_of_range_is_one_line_naming_it(
    airspeed, duration, H, no_model, capsys
):
    for command in ("gust", "loads"):
        argv = [command, "--airspeed", airspeed, "--duration", duration]
        assert main(argv) == 2
        err = _one_line(capsys, "command line", "--duration", f"H = V*T/2 = {H} m", "[5, 1000] m")
        low, high = _advised(err)
        # The advised durations are taken (rounded inward, not to nearest), and fly a
        # gradient in range: H = V·T/2 of OneMinusCosineGust.lasting.
        for T in (low, high):
            args = build_parser().parse_args([command, "--airspeed", airspeed, "--duration",
                                              f"{T:g}"])  # fmt: skip
            args.check(args)
            gradient = OneMinusCosineGust.lasting(5.0, T, float(airspeed)).gradient
            assert 5.0 <= gradient <= 1000.0


def test_the_old_shortest_duration_is_refused_by_its_range(no_model, capsys):
    # 0.01 s flew H = 1.25 m at 250 m/s, below --gradient's 5 m.
    assert main(["gust", "--duration", "0.01"]) == 2
    _one_line(capsys, "--duration", "0.01", "[0.03, 60] s")


def test_a_study_duration_whose_gradient_is_out_of_range_is_refused(tmp_path, capsys):
    message = _study_error(tmp_path, capsys, case="gust = { duration = 0.03 }")
    assert message.startswith(
        "case[g].gust.duration: 0.03 s at 250 m/s is a gradient H = V·T/2 = 3.75 m, "
        "outside the gradient's range [5, 1000] m"
    ), message
    assert _advised(message) == (0.04, 8.0)
    # The default 4 s, at 2 m/s: 4 m; named as the default.
    message = _study_error(tmp_path, capsys, case="airspeed = 2.0\ngust = { amplitude = 1.0 }")
    assert message.startswith("case[g].gust.duration (default 4 s): 4 s at 2 m/s"), message
    # A given gradient needs no duration check: 5 m at 250 m/s is taken.
    text = STUDY.format(airspeed=250.0, altitude=7620.0, case="gust = { gradient = 5.0 }")
    assert parse_study(text, "limits.toml", tmp_path).cases[0].gust.gradient == 5.0
