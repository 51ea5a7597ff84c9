"""Monitoring stations: the defaults, the model file's `[[monitoring_stations]]` and the
command line's `--station NAME|COMPONENT:STATION_M`, with one-line errors."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path
from typing import Any

import pytest

from flexloads.cli import main
from flexloads.loads.stations import MonitoringStation, default_stations, resolve_stations
from flexloads.model import ModelError, load_model, parse_model
from flexloads.model.writing import model_to_toml, to_toml

MODEL: dict[str, Any] = {
    "name": "two_beams",
    "components": [
        {
            "name": "fuselage",
            "kind": "fuselage",
            "origin": [0.0, 0.0, 0.0],
            "axis": "aft",
            "length": 10.0,
            "sections": {
                "station": [1.0, 5.0, 9.0],
                "mass": 100.0,
                "EI": 4.0e7,
                "EI_lateral": 5.0e7,
                "GJ": 3.0e7,
            },
        },
        {
            "name": "wing",
            "kind": "wing",
            "parent": "fuselage",
            "parent_station": 5.0,
            "origin": [-5.0, 0.5, 0.0],
            "axis": "right",
            "length": 6.0,
            "sections": {"station": [0.5, 2.5, 4.5, 5.5], "mass": 30.0, "EI": 2e6, "GJ": 4e5},
        },
    ],
}


def model(**extra: Any) -> dict[str, Any]:
    data = copy.deepcopy(MODEL)
    data.update(extra)
    return data


def test_defaults_are_every_root_and_quarter_spans_of_lifting_surfaces():
    aircraft = parse_model(model())
    assert default_stations(aircraft) == (
        MonitoringStation("fuselage@root", "fuselage", 0.0),
        MonitoringStation("wing@root", "wing", 0.0),
        MonitoringStation("wing@0.25", "wing", 1.5),
        MonitoringStation("wing@0.5", "wing", 3.0),
        MonitoringStation("wing@0.75", "wing", 4.5),
    )


def test_twinjet_defaults_cover_its_seven_components():
    stations = default_stations(load_model("twinjet"))
    # 2 fuselage roots; 5 lifting surfaces (2 wings, 2 tails, the fin) with 4 each.
    assert len(stations) == 2 + 5 * 4
    assert {s.component for s in stations} == {c.name for c in load_model("twinjet").components}
    assert MonitoringStation("fin@0.5", "fin", 1.6) in stations


def test_none_gives_the_defaults_then_the_model_file_stations():
    aircraft = parse_model(
        model(monitoring_stations=[{"name": "kink", "component": "wing", "station": 2.0}])
    )
    stations = resolve_stations(aircraft, None)
    assert stations[:-1] == default_stations(aircraft)
    assert stations[-1] == MonitoringStation("kink", "wing", 2.0)
    assert resolve_stations(aircraft, None, from_model=False) == default_stations(aircraft)


def test_specs_by_name_and_by_position_in_the_order_given():
    aircraft = parse_model(
        model(monitoring_stations=[{"name": "kink", "component": "wing", "station": 2.0}])
    )
    stations = resolve_stations(aircraft, ["wing:6", "kink", "fuselage@root", "kink"])
    assert stations == (
        MonitoringStation("wing:6m", "wing", 6.0),
        MonitoringStation("kink", "wing", 2.0),
        MonitoringStation("fuselage@root", "fuselage", 0.0),
    )


@pytest.mark.parametrize(
    ("spec", "fragment"),
    [
        ("nowhere", "'nowhere': no such station"),
        ("tail:1", "unknown component 'tail'"),
        ("wing:6.5", "lies outside 'wing' (0 to 6 m)"),
        ("wing:-1", "lies outside 'wing'"),
        ("wing:nan", "lies outside 'wing'"),
        ("wing:one", "'one' is not a number"),
        ("wing:", "neither a station name nor COMPONENT:STATION_M"),
        (":3", "neither a station name nor COMPONENT:STATION_M"),
    ],
)
def test_bad_spec_is_one_line_naming_it(spec, fragment):
    aircraft = parse_model(model())
    with pytest.raises(ModelError) as caught:
        resolve_stations(aircraft, [spec])
    message = str(caught.value)
    assert message.startswith("command line: --station: ")
    assert fragment in message
    assert spec in message
    assert "\n" not in message


def test_model_file_station_is_refused_by_name_of_its_key():
    bad = {
        "unknown component": (
            {"name": "s", "component": "tail", "station": 1.0},
            "monitoring_stations[s].component: unknown component 'tail'",
        ),
        "beyond its beam": (
            {"name": "s", "component": "wing", "station": 6.5},
            "monitoring_stations[s].station: 6.5 lies beyond the length 6.0 of 'wing'",
        ),
        "negative": (
            {"name": "s", "component": "wing", "station": -1.0},
            "monitoring_stations[s].station",
        ),
        "reserved character": (
            {"name": "wing@root", "component": "wing", "station": 0.0},
            "must not contain '@'",
        ),
        "slash": ({"name": "a/b", "component": "wing", "station": 0.0}, "must not contain '/'"),
        "colon": ({"name": "a:1", "component": "wing", "station": 0.0}, "must not contain ':'"),
        "unknown key": (
            {"name": "s", "component": "wing", "station": 1.0, "station_m": 1.0},
            "monitoring_stations[s].station_m: unknown key",
        ),
    }
    for what, (entry, fragment) in bad.items():
        with pytest.raises(ModelError) as caught:
            parse_model(model(monitoring_stations=[entry]), "m.toml")
        assert fragment in str(caught.value), what
        assert str(caught.value).startswith("m.toml: "), what


def test_duplicate_model_file_station_name_is_refused():
    entry = {"name": "s", "component": "wing", "station": 1.0}
    with pytest.raises(ModelError, match=r"monitoring_stations\[s\]\.name: duplicate"):
        parse_model(model(monitoring_stations=[entry, entry]))


def test_model_file_stations_round_trip_through_the_writer():
    entry = {"name": "kink", "component": "wing", "station": 2.0}
    aircraft = parse_model(model(monitoring_stations=[entry]))

    assert parse_model(tomllib.loads(model_to_toml(aircraft))) == aircraft
    # A model without stations writes none and reads back the same.
    plain = parse_model(model())
    assert parse_model(tomllib.loads(model_to_toml(plain))) == plain


def test_bad_model_file_station_exits_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
):
    path = tmp_path / "m.toml"
    entry = {"name": "s", "component": "wing", "station": 7.0}
    path.write_text(to_toml(model(monitoring_stations=[entry])), encoding="utf-8")
    assert main(["mass", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.count("\n") == 1
    assert f"{path}: monitoring_stations[s].station" in err
