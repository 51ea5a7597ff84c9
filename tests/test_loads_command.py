"""`flexloads loads`: the stations' peak loads through a gust, as a table, JSON and netCDF;
bad stations refused in one line before any work."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from flexloads.cli import loads_commands, main
from flexloads.loads.stations import default_stations
from flexloads.model import load_model

# A short gust, fully crossed: each run trims, linearizes and flies 101 steps.
CASE = ["--duration", "0.5", "--time", "1", "--dt", "0.01"]


def _one_error_line(err: str, *fragments: str) -> None:
    assert "Traceback" not in err
    assert err.count("\n") == 1 and err.startswith("flexloads: command line: --station: ")
    for fragment in fragments:
        assert fragment in err, err


@pytest.mark.parametrize("spec", ["wing:abc", "wing:-1", "wing:nan", ":2", " "])
def test_malformed_station_is_refused_before_the_model_is_loaded(
    spec: str, capsys: pytest.CaptureFixture[str]
):
    # The model does not exist: an error about it would mean it was read first.
    assert main(["loads", "no/such/model.toml", "--station", spec]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    _one_error_line(err)


@pytest.mark.parametrize(
    ("spec", "fragment"),
    [
        ("nowhere", "'nowhere': no such station"),
        ("right_wing:9", "lies outside 'right_wing' (0 to 7.82378 m)"),
        ("tail:1", "unknown component 'tail'"),
    ],
)
def test_unknown_station_is_refused_before_any_work(
    spec: str, fragment: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
):
    def no_structure(args):
        raise AssertionError("the structure was built before the stations were checked")

    monkeypatch.setattr(loads_commands, "load_flight_model", no_structure)
    assert main(["loads", "twinjet", "--station", "right_wing@root", "--station", spec]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    _one_error_line(err, fragment)


def test_unwritable_out_is_refused_before_the_model_is_loaded(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
):
    blocker = tmp_path / "file"
    blocker.write_text("", encoding="utf-8")
    assert main(["loads", "no/such/model.toml", "--out", str(blocker)]) == 2
    assert "--out" in capsys.readouterr().err


def test_table_lists_every_default_station(capsys: pytest.CaptureFixture[str]):
    assert main(["loads", "twinjet", *CASE]) == 0
    out = capsys.readouterr().out
    rows = [line.split() for line in out.splitlines()[2:]]
    names = [s.name for s in default_stations(load_model("twinjet"))]
    assert [row[0] for row in rows[::2]] == [
        name for name in names for _ in range(5 if "fuselage" in name else 3)
    ]
    # Each row: 1-g + incremental = total, as printed (5 significant digits).
    for row in rows:
        one_g, incremental, total = (float(v) for v in row[3:6])
        assert abs(one_g + incremental - total) <= 1e-4 * max(abs(total), abs(one_g)) + 1e-8


def test_json_peaks_are_the_extremes_of_the_written_dataset(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
):
    stations = ["right_wing@root", "right_wing:2.5", "aft_fuselage@root"]
    argv = ["loads", "twinjet", *CASE, "--json", "--out", str(tmp_path)]
    for s in stations:
        argv += ["--station", s]
    assert main(argv) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["out"] == str(tmp_path / "loads.nc")
    with xr.open_dataset(tmp_path / "loads.nc", engine="scipy") as ds:
        ds = ds.load()
    assert [r["name"] for r in document["stations"]] == ["right_wing@root", "right_wing:2.5m",
                                                         "aft_fuselage@root"]  # fmt: skip
    assert list(ds["station"].values) == [r["name"] for r in document["stations"]]
    total = ds["load_total"].transpose("time", "station", "load")
    for i, record in enumerate(document["stations"]):
        # Wings have no lateral loads; fuselage beams have all five.
        expected = 5 if record["component"] == "aft_fuselage" else 3
        assert len(record["loads"]) == expected
        for load, entry in record["loads"].items():
            history = total.sel(load=load).values[:, i]
            for extreme, pick in (("max", np.argmax), ("min", np.argmin)):
                k = int(pick(history))
                peak = entry[extreme]
                assert peak["total"] == history[k]
                assert peak["time_s"] == float(ds["time"].values[k])
                assert peak["one_g"] == float(ds["load_1g"].sel(load=load).values[i])
                assert peak["incremental"] == float(
                    ds["load_incremental"].sel(load=load).values[k, i]
                )
                at = {name: total.sel(load=name).values[k, i] for name in record["loads"]}
                assert peak["correlated"] == pytest.approx(at, rel=0, abs=0)
    assert set(ds["peak_total"].dims) == {"station", "load", "extreme"}
    assert list(ds["load_units"].values) == ["N", "N m", "N m", "N", "N m"]
