"""Results files say what they hold, CF-style, and `flexloads run --report` builds the report.

A real `flexloads run --time 0.5 --report` on the bundled paper study, read back from disk:
every variable and coordinate has a ``long_name``, every numeric one a unit string that
pint and UDUNITS read (`flexloads.results.is_unit`, its grammar tested in
tests/test_response.py, against pint where installed), or a coordinate naming each
element's unit; the dataset has Conventions,
history and the flexloads version. The report beside it is one self-contained HTML page
naming every case.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from flexloads import __version__
from flexloads.cli import main
from flexloads.results import (
    cf_attributes,
    cf_problems,
    command_line,
    is_unit,
    open_results,
    stability_dataset,
    write_netcdf,
)


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    # One run for the module (~10 s on one core): the file and its report.
    out = tmp_path_factory.mktemp("run")
    assert main(["run", "--out", str(out), "--time", "0.5", "--report", "--quiet"]) == 0
    return out


def _unit_of_each_element(dataset: xr.Dataset, name: str) -> list[str] | None:
    # The `units_coordinate` convention: the unit of each entry along one dimension.
    coordinate = dataset[name].attrs.get("units_coordinate")
    if coordinate is None or coordinate not in dataset.coords:
        return None
    units = dataset[coordinate]
    assert units.ndim == 1 and units.dims[0] in dataset[name].dims, name
    return [str(u) for u in units.values]


def _checked_units(data: xr.Dataset) -> int:
    # Every variable named, every numeric one with a unit (its own, or each element's by
    # its units_coordinate) that the tests' whitelist grammar reads; the count checked.
    checked = 0
    for name, variable in data.variables.items():
        assert str(variable.attrs.get("long_name", "")).strip(), f"{name}: no long_name"
        if variable.dtype.kind in "OUS":  # case, station and load names: no unit
            continue
        units = variable.attrs.get("units")
        assert units is not None, f"{name}: no units"
        if not is_unit(str(units)):
            each = _unit_of_each_element(data, str(name))
            assert each is not None, f"{name}: units {units!r}"
            assert all(is_unit(u) for u in each), (name, each)
        checked += 1
    return checked


def test_every_variable_of_a_run_results_file_is_named_and_has_a_parseable_unit(paper_run):
    data = open_results(paper_run / "paper_study.nc")
    checked = _checked_units(data)
    # The file holds what the study computes: loads, responses, trims, times.
    assert checked >= 30 and {"load_total", "pitch", "trim_pitch", "time"} <= set(data.variables)
    assert data.load_total.attrs["units_coordinate"] == "units"
    assert list(data.units.values) == ["N", "N m", "N m", "N", "N m"]
    assert data.attrs["Conventions"].startswith("CF-")
    assert data.attrs["flexloads_version"] == __version__
    assert re.match(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ flexloads .*: flexloads run",
                    data.attrs["history"])  # fmt: skip
    assert cf_problems(data) == []


TURBULENCE = """
name = "turb"
model = "twinjet"

[[case]]
name = "spectra"
kind = "turbulence"
loads = ["sfm", "mdm"]

[[case]]
name = "level"
kind = "trim"
"""


def test_a_turbulence_results_file_is_cf_complete(tmp_path):
    # The spectra's units differ by output: each element's unit is a coordinate's value.
    study = tmp_path / "turb.toml"
    study.write_text(TURBULENCE, encoding="utf-8")
    assert main(["run", str(study), "--out", str(tmp_path), "--quiet"]) == 0
    data = open_results(tmp_path / "turb.nc")
    assert data.attrs["layout"] == "prefixed" and cf_problems(data) == []
    assert data.attrs["Conventions"].startswith("CF-")  # set on writing, not by the study
    assert _checked_units(data) >= 20
    one = "spectra__"
    for name, coordinate in (("A_bar", "A_bar_units"), ("psd", "psd_units"),
                             ("design_increment", "units"), ("load_A_bar", "load_A_bar_units"),
                             ("load_psd", "load_psd_units"),
                             ("load_design_increment", "load_units")):  # fmt: skip
        assert data[one + name].attrs["units_coordinate"] == one + coordinate, name
    # The units follow from the output's: A-bar per m/s, the PSD squared per rad/s per
    # (m/s)^2; a pitch rate's A-bar is deg/s per m/s, deg/m.
    units = dict(zip(data[one + "output"].values, data[one + "A_bar_units"].values, strict=True))
    assert units["pitch_rate"] == "deg m^-1" and units["pitch"] == "deg s m^-1"
    psd = dict(zip(data[one + "load"].values, data[one + "load_psd_units"].values, strict=True))
    # (N m)^2 s^3 m^-2 rad^-1: the metres cancel.
    assert psd["bending"] == "N^2 s^3 rad^-1" and psd["shear"] == "N^2 s^3 m^-2 rad^-1"


def test_run_report_is_one_self_contained_page_naming_every_case(paper_run):
    page = (paper_run / "paper_study.html").read_text(encoding="utf-8")
    assert page.lstrip().lower().startswith("<!doctype html")
    assert page.count("<html") == 1 and page.rstrip().endswith("</html>")
    # Self-contained: images inline, nothing fetched (no src/href to http or a file).
    sources = re.findall(r"""(?:src|href)\s*=\s*["']([^"']*)""", page)
    assert sources and all(s.startswith(("data:", "#")) for s in sources), sources[:5]
    assert "<img" in page and not re.search(r"url\(\s*['\"]?(?!data:)", page)
    cases = open_results(paper_run / "paper_study.nc").attrs["cases"].split(",")
    assert len(cases) == 6
    for case in cases:
        assert case in page, case
    # The results file alone draws the paper's Figs. 5-7 (run_case stores their data).
    for figure in ("static-twist", "tip-section", "asf"):
        assert f'id="figure-{figure}"' in page, figure


def test_run_report_to_a_named_file_and_a_bad_one(tmp_path, capsys):
    study = tmp_path / "one.toml"
    study.write_text('name = "one"\nmodel = "twinjet"\n[[case]]\nname = "level"\nkind = "trim"\n',
                     encoding="utf-8")  # fmt: skip
    # A bad --report is refused before any work, naming the option.
    assert main(["run", str(study), "--out", str(tmp_path), "--report", "r.txt"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("flexloads: command line: --report:") and len(err.splitlines()) == 1
    assert not list(tmp_path.glob("*.nc"))
    target = tmp_path / "pages" / "level.html"
    assert main(["run", str(study), "--out", str(tmp_path), "--report", str(target)]) == 0
    out = capsys.readouterr().out
    assert f"report written to {target}" in out and "results written to" in out
    assert "level" in target.read_text(encoding="utf-8")


def test_metadata_is_filled_not_guessed(tmp_path, caplog) -> None:
    bare = xr.Dataset({"a": ("t", np.zeros(3))}, coords={"t": ("t", np.arange(3.0))})
    filled = cf_attributes(bare)
    assert bare.attrs == {} and bare.a.attrs == {}  # the Dataset given is not changed
    # No unit is invented: a and t stay without one, so the file claims no Conventions.
    assert "units" not in filled.a.attrs and "Conventions" not in filled.attrs
    assert set(cf_problems(filled)) == {"a: no long_name", "a: no units", "t: no long_name",
                                        "t: no units", "dataset: no Conventions"}  # fmt: skip
    with caplog.at_level(logging.INFO, logger="flexloads.results"):
        written = write_netcdf(bare, tmp_path / "bare.nc")  # written all the same
    assert "bare.nc: not CF-complete: a: no units" in caplog.text
    assert "Conventions" not in open_results(written).attrs
    # A complete one: the command line of `command_line` goes into its history.
    sweep = stability_dataset(np.array([10.0, 20.0]), np.array([[-1 + 2j], [-0.5 + 2j]]))
    with command_line("flexloads flutter wing --out vg.nc"):
        back = open_results(write_netcdf(sweep, tmp_path / "vg.nc"))
    assert cf_problems(back) == []
    assert back.attrs["history"].endswith("flexloads flutter wing --out vg.nc")
    assert back.sigma.attrs["long_name"] == "real part of the root"


@pytest.mark.parametrize(
    ("argv", "written"),
    [(["flutter", "wing", "--component", "wing", "--clamped", "--altitude", "0",
       "--speeds", "5:300:8", "--out", "vg.nc"], "vg.nc"),
     (["trim", "twinjet", "--loads", "--out", "loads.nc"], "loads.nc")],
)  # fmt: skip
def test_other_commands_out_files_are_cf_complete(argv, written, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main([*argv, "--quiet"]) == 0
    data = open_results(Path(written))
    assert cf_problems(data) == []
    assert data.attrs["history"].endswith("flexloads " + " ".join([*argv, "--quiet"]))


def test_a_units_coordinate_over_several_dimensions_is_read_entry_by_entry():
    # A variable whose unit differs by pair and by axis names a 2-D units coordinate over
    # its own dimensions: complete when every entry is a unit, not when one is not, nor
    # when the coordinate runs along a dimension the variable does not have.
    values = np.ones((3, 2, 2))
    units = np.array([["N s", "N s"], ["N s/m", "N s"]])
    good = xr.Dataset(
        {"scale": (("case", "pair", "axis"), values,
                   {"long_name": "scale", "units": "by pair and axis",
                    "units_coordinate": "scale_units"})},
        coords={"scale_units": (("pair", "axis"), units, {"long_name": "units"})},
    )  # fmt: skip
    assert not [p for p in cf_problems(good) if p.startswith("scale:")]
    bad = good.assign_coords(scale_units=(("pair", "axis"), [["N s", "furlong"], ["N", "N"]],
                                          {"long_name": "units"}))  # fmt: skip
    assert [p for p in cf_problems(bad) if p.startswith("scale:")]
    elsewhere = good.assign_coords(scale_units=(("other", "axis"), units, {"long_name": "u"}))
    assert [p for p in cf_problems(elsewhere) if p.startswith("scale:")]
