"""A real envelope file is CF-style: long_name and a readable unit on every variable.

A small study (one flight point, two gradients, a named history, continuous turbulence)
through `flexloads envelope`; `flexloads.results.cf_problems` on the file written. Speeds
are written ``m/s`` as in every other flexloads file (`is_unit` reads what pint and UDUNITS
both read; UDUNITS' ``m s-1`` is not pint's), the loads that are N or N m by pair name
their units coordinate (``hull_x_units``, ``hull_y_units``).
``case_support_scale`` (case, station, pair, axis) has a unit per pair *and* axis (N s/m
or N s): its units coordinate ``support_scale_units`` is two-dimensional, over dimensions
of the variable, every entry a unit — what `cf_problems` reads.
"""

from __future__ import annotations

from pathlib import Path

from flexloads.cli import main
from flexloads.results import cf_problems, open_results

STUDY = """
name = "cf"
model = "twinjet"
stations = ["right_wing@root", "right_tail@root"]
histories = ["model_cruise_VC_H9_up"]
[gusts]
gradients = [9.0, 30.0, 60.0]
directions = ["up"]
[turbulence]
[[flight_point]]
name = "cruise"
altitude = 7620.0
vc = 250.0
"""


def test_an_envelope_file_has_no_cf_problems(tmp_path: Path) -> None:
    study = tmp_path / "cf.toml"
    study.write_text(STUDY, encoding="utf-8")
    assert main(["envelope", str(study), "--out", str(tmp_path), "-q"]) == 0
    data = open_results(tmp_path / "cf.nc")
    assert data.attrs["Conventions"] == "CF-1.8"
    assert data.sizes["case"] == 4 and data.sizes["history"] == 1
    assert cf_problems(data) == []
    assert data["case_support_scale"].attrs["units_coordinate"] == "support_scale_units"
    for name in ("case_u_ref", "case_u_ds", "case_amplitude", "case_u_sigma", "case_airspeed"):
        assert data[name].attrs["units"] == "m/s", name
    # The scale's units follow its loads: N/(m/s) = N s/m for shear, N m/(m/s) = N s.
    assert data["support_scale_units"].values.tolist() == [["N s", "N s"], ["N s/m", "N s"]]
    assert list(data["hull_x_units"].values) == ["N m", "N"]
