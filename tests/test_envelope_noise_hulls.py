"""Hulls of rounding noise are no result: a pair with a load that is rounding noise at its
station (the envelope table's test, `flexloads.envelope.hull.rounding_noise`) has no
vertices, no cases and ``hull_noise`` = 1 in the envelope file, and no plot and no vertex
table in the report, a line saying so instead.

The physics it rests on: the twin-jet is symmetric and the gust vertical, so the fin's loads
and the fuselage's torsion are zero but for round-off (~1e-7 N m against the wing root's
3e5 N m); the wing root's and the fuselage's vertical loads are real."""

from __future__ import annotations

import re

import numpy as np
import pytest
import xarray as xr

from flexloads.cli import main
from flexloads.envelope.hull import ENVELOPE_NOISE, rounding_noise, without_noise_hulls
from flexloads.results import open_results

STUDY = """
name = "noise"
model = "twinjet"
stations = ["right_wing@root", "fin@root", "fore_fuselage@root"]
[gusts]
gradients = [9.0, 60.0]
[[flight_point]]
name = "cruise"
altitude = 7620.0
vc = 250.0
"""
WING, FIN, FUSELAGE = 0, 1, 2
BENDING_TORSION, SHEAR_BENDING = 0, 1


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[xr.Dataset, str]:
    folder = tmp_path_factory.mktemp("noise_hulls")
    study = folder / "noise.toml"
    study.write_text(STUDY, encoding="utf-8")
    assert main(["envelope", str(study), "--out", str(folder), "--report", "--quiet"]) == 0
    return open_results(folder / "noise.nc"), (folder / "noise.html").read_text("utf-8")


def test_rounding_noise_compares_each_load_with_the_largest_of_its_unit() -> None:
    # two stations, loads in N, N m, N m: a torsion 1e-4 of the largest moment is real;
    # 2e-6 N of shear is 2.2e-11 of the largest, 1e-5 N m 3.3e-11: both noise at 1e-9
    values = np.array([[[5e4, -9e4], [3e5, -1e5], [3e1, -2e1]],
                       [[2e-6, -1e-6], [1e-5, np.nan], [np.nan, np.nan]]])  # fmt: skip
    noise = rounding_noise(values, ["N", "N m", "N m"], 1e-9)
    np.testing.assert_array_equal(noise, [[False, False, False], [True, True, False]])
    # the level decides: 2.2e-11 is noise at 1e-10, not at 1e-12
    assert rounding_noise(values, ["N", "N m", "N m"], 1e-10)[1, 0]
    assert not rounding_noise(values, ["N", "N m", "N m"], 1e-12)[1, 0]


def test_noise_hulls_have_no_vertices_and_are_flagged_in_the_file(written) -> None:
    envelope, _ = written
    loads = [str(v) for v in envelope["load"].values]
    values = envelope["envelope_load"].values
    # the physics: by symmetry the fin's loads and the fuselage's torsion are ~0 (round-off)
    largest_moment = np.nanmax(np.abs(values[:, loads.index("bending")]))
    assert largest_moment > 1e5
    assert np.nanmax(np.abs(values[FIN])) < 1e-3
    assert np.nanmax(np.abs(values[FUSELAGE, loads.index("torsion")])) < 1e-3
    expected = np.zeros((3, 2), dtype=np.int8)
    expected[FIN] = 1
    expected[FUSELAGE, BENDING_TORSION] = 1
    np.testing.assert_array_equal(envelope["hull_noise"].values, expected)
    assert envelope["hull_noise"].attrs["flag_meanings"] == "result rounding_noise"
    size = envelope["hull_size"].values
    assert (size[expected == 1] == 0).all() and (size[expected == 0] >= 3).all(), size
    for s, p in zip(*np.nonzero(expected), strict=True):
        assert set(envelope["hull_case"].values[s, p]) == {""}
        assert np.isnan(envelope["hull_x"].values[s, p]).all()
    # the real hulls still name a case at every vertex
    for s, p in zip(*np.nonzero(expected == 0), strict=True):
        cases = envelope["hull_case"].values[s, p, : size[s, p]]
        assert all(str(c).startswith("model_cruise_VC_H") for c in cases)
    # once is enough: applying it again changes nothing
    xr.testing.assert_identical(without_noise_hulls(envelope, ENVELOPE_NOISE), envelope)


def test_the_report_draws_no_noise_hull_and_says_so(written) -> None:
    _, page = written
    maps = re.findall(r'usemap="#map-potato-(\d+)"', page)
    assert maps == [str(WING), str(FUSELAGE)]  # the fin: no plot at all
    lines = re.findall(r'<p class="noise">([^<]*)</p>', page)
    assert len(lines) == 3, lines
    assert any(line.startswith("fin@root, bending_torsion:") for line in lines)
    assert any(line.startswith("fin@root, shear_bending:") for line in lines)
    assert any(line.startswith("fore_fuselage@root, bending_torsion:") for line in lines)
    tables = set(re.findall(r'<table id="([^"]+)"', page))
    assert {"hull-0-bending_torsion", "hull-0-shear_bending", "hull-2-shear_bending"} <= tables
    assert not {"hull-1-bending_torsion", "hull-1-shear_bending",
                "hull-2-bending_torsion"} & tables  # fmt: skip
    # the fuselage's figure is its one real pair: its areas are that hull's vertices only
    areas = re.search(r'<map name="map-potato-2">(.*?)</map>', page).group(1)
    titles = re.findall(r'title="([^"]*)"', areas)
    assert titles and all(t.startswith("shear_bending vertex") for t in titles), titles
    assert (
        "Correlated loads at fore_fuselage@root: the convex hulls of the (shear, bending)" in page
    )
