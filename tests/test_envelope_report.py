"""The report of an envelope file (`flexloads report ENVELOPE.nc`): the potato plots draw the
file's hulls, the tables hold the file's numbers and case names, and in a real browser
(headless Chromium) every image decodes, nothing is logged as an error and each hover
area sits on its hull vertex in the image."""

from __future__ import annotations

import base64
import io
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from matplotlib.image import imread
from report_browser import browser, cells, render, same

from flexloads import plots
from flexloads.cli import main
from flexloads.report.envelope import NOISE_CASE, study_rows
from flexloads.results import open_results, write_netcdf

# The small sweep of tests/test_envelope_cli.py: 4 discrete gusts and one turbulence case at
# one flight point; the wing root has real loads, the fin's are rounding noise. One named
# case is flown again by fly_gust for its history.
STUDY = """
name = "small"
model = "twinjet"
stations = ["right_wing@root", "fin@root"]
histories = ["model_cruise_VC_H9_up"]
[gusts]
gradients = [9.0, 60.0]
[turbulence]
[[flight_point]]
name = "cruise"
altitude = 7620.0
vc = 250.0
"""


@pytest.fixture(scope="module")
def envelope_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("envelope_report")
    study = folder / "small.toml"
    study.write_text(STUDY, encoding="utf-8")
    assert main(["envelope", str(study), "--out", str(folder / "out")]) == 0
    return folder / "out" / "small.nc"


@pytest.fixture(scope="module")
def envelope(envelope_file: Path) -> xr.Dataset:
    return open_results(envelope_file)


@pytest.fixture(scope="module")
def page(envelope_file: Path) -> dict:
    """The report written by the command, rendered once in headless Chromium."""
    out = envelope_file.with_name("report.html")
    assert main(["report", str(envelope_file), "--out", str(out)]) == 0
    driver = browser()
    try:
        images, errors = render(driver, out)
        tables = {t: cells(driver, t) for t in driver.execute_script(
            "return [...document.querySelectorAll('table')].map(t => t.id);")}  # fmt: skip
        areas = driver.execute_script(
            "return [...document.querySelectorAll('map')].map(m => [m.name, "
            "[...m.areas].map(a => [a.coords, a.title])]);")  # fmt: skip
        sources = driver.execute_script(
            "return [...document.images].map(i => [i.useMap, i.src]);")  # fmt: skip
        # shown at their own size, so that the image map's pixels are the screen's
        widths = driver.execute_script(
            "return [...document.images].filter(i => i.useMap)"
            ".map(i => [i.width, i.naturalWidth]);")  # fmt: skip
    finally:
        driver.quit()
    return {"html": out.read_text(encoding="utf-8"), "images": images, "errors": errors,
            "tables": tables, "areas": dict(areas), "sources": sources,
            "widths": widths}  # fmt: skip


def _index(envelope: xr.Dataset, coordinate: str, name: str) -> int:
    return [str(v) for v in envelope[coordinate].values].index(name)


def test_potato_plot_draws_the_files_hull_and_envelope_extremes(envelope: xr.Dataset) -> None:
    s = _index(envelope, "station", "right_wing@root")
    figure = plots.potato_figure(envelope, s)
    for p, ax in enumerate(figure.axes):
        n = int(envelope["hull_size"].values[s, p])
        assert n >= 3
        (hull,) = [line for line in ax.get_lines() if line.get_gid() == "hull"]
        # the polygon of the file, closed: vertex 0 … n-1 and back to 0
        expect_x = np.append(
            envelope["hull_x"].values[s, p, :n], envelope["hull_x"].values[s, p, 0]
        )
        expect_y = np.append(
            envelope["hull_y"].values[s, p, :n], envelope["hull_y"].values[s, p, 0]
        )
        np.testing.assert_array_equal(hull.get_xdata(), expect_x)
        np.testing.assert_array_equal(hull.get_ydata(), expect_y)
        # Invariant: every case's max and min of the x load is a hull point, so the hull's
        # extreme x is the envelope's max and min of that load; the marks sit on them.
        x_load = str(envelope["hull_x_load"].values[p])
        i = _index(envelope, "load", x_load)
        high, low = envelope["envelope_load"].values[s, i]
        assert np.max(expect_x) == pytest.approx(high, rel=1e-12)
        assert np.min(expect_x) == pytest.approx(low, rel=1e-12)
        (marks,) = [line for line in ax.get_lines() if line.get_gid() == "extremes"]
        assert np.max(marks.get_xdata()) == pytest.approx(high, rel=1e-12)
        assert np.min(marks.get_xdata()) == pytest.approx(low, rel=1e-12)
        # the marks are annotated with the envelope's cases, axes carry the file's units
        texts = " ".join(t.get_text() for t in ax.texts)
        for e in range(2):
            assert str(envelope["envelope_case"].values[s, i, e]) in texts
        assert ax.get_xlabel() == f"{x_load} ({envelope['hull_x_units'].values[p]})"
        assert ax.get_ylabel().endswith(f"({envelope['hull_y_units'].values[p]})")


def test_history_figure_draws_the_named_case_and_reaches_its_extremes(
    envelope: xr.Dataset,
) -> None:
    figure = plots.envelope_history_figure(envelope)
    s = _index(envelope, "station", "right_wing@root")
    k = _index(envelope, "case_name", str(envelope["history"].values[0]))
    for c, ax in enumerate(figure.axes):
        i = _index(envelope, "load", plots.ROOT_LOADS[c])
        (line,) = [x for x in ax.get_lines() if x.get_gid() == "right_wing@root"]
        np.testing.assert_array_equal(
            line.get_ydata(), envelope["history_load_total"].values[0, :, s, i]
        )
        np.testing.assert_array_equal(line.get_xdata(), envelope["history_time"].values[0])
        # a second method: fly_gust's history reaches the batch engine's max and min
        history = envelope["history_load_total"].values[0, :, s, i]
        high, low = envelope["case_load"].values[k, s, i]
        scale = np.max(np.abs(history))
        assert np.nanmax(history) == pytest.approx(high, abs=1e-9 * scale)
        assert np.nanmin(history) == pytest.approx(low, abs=1e-9 * scale)
        (marks,) = [x for x in ax.get_lines() if x.get_gid() == "right_wing@root extremes"]
        np.testing.assert_array_equal(marks.get_ydata(), [high, low])


def test_the_page_renders_every_image_without_errors(page: dict, envelope: xr.Dataset) -> None:
    images = page["images"]
    # the potatoes of the stations with a hull that is not rounding noise, the histories
    plotted = int((envelope["hull_noise"].values == 0).any(axis=1).sum())
    assert plotted == 1  # the fin's hulls are rounding noise (tests/test_envelope_noise_hulls.py)
    assert len(images) == plotted + 1
    assert all(complete and width > 0 for complete, width, _ in images), images
    assert page["errors"] == []
    widths = page["widths"]
    assert len(widths) == plotted
    assert all(shown == natural for shown, natural in widths), widths
    assert all(src.startswith("data:image/png;base64,") for _, src in page["sources"])
    assert "http://" not in page["html"] and "https://" not in page["html"]


def test_envelope_table_holds_the_files_numbers_and_cases(page: dict, envelope: xr.Dataset) -> None:
    rows = page["tables"]["envelope"]
    by_key = {(r[0], r[1].split(" (")[0], r[2]): r for r in rows}
    values = envelope["envelope_load"].values
    units = envelope["load_units"].values.astype(str)
    correlated = [str(c) for c in envelope["correlated"].values]
    checked = noise = 0
    for s, station in enumerate(envelope["station"].values):
        for i, load in enumerate(envelope["load"].values):
            for e, extreme in enumerate(envelope["extreme"].values):
                value = float(values[s, i, e])
                key = (str(station), str(load), str(extreme))
                if math.isnan(value):
                    assert key not in by_key
                    continue
                row = by_key[key]
                scale = float(np.nanmax(np.abs(values[:, units == units[i]])))
                assert same(row[3], value, scale), (key, row[3], value)
                if np.nanmax(np.abs(values[s, i])) <= 1e-9 * scale:
                    assert row[3] == "0" and row[4] == NOISE_CASE
                    noise += 1
                else:
                    assert row[4] == str(envelope["envelope_case"].values[s, i, e])
                    checked += 1
                assert same(row[5], float(envelope["envelope_time"].values[s, i, e]))
                for c, name in enumerate(correlated):
                    at = float(envelope["envelope_correlated"].values[s, i, e, c])
                    c_scale = float(np.nanmax(np.abs(values[:, units == units[
                        _index(envelope, "load", name)]])))  # fmt: skip
                    assert same(row[6 + c], at, c_scale), (key, name, row[6 + c], at)
    # the wing root's 3 loads × 2 extremes are real, the fin's 3 × 2 rounding noise
    assert checked == 6 and noise == 6 and len(rows) == 12


def test_vertex_tables_and_hover_titles_name_every_vertex(page: dict, envelope: xr.Dataset) -> None:
    pairs = [str(p) for p in envelope["pair"].values]
    total = 0
    for s in range(envelope.sizes["station"]):
        titles = [t for _, t in page["areas"].get(f"map-potato-{s}", [])]
        for p, pair in enumerate(pairs):
            n = int(envelope["hull_size"].values[s, p])
            if envelope["hull_noise"].values[s, p]:  # rounding noise: no vertices, no table
                assert n == 0 and f"hull-{s}-{pair}" not in page["tables"]
                continue
            rows = page["tables"][f"hull-{s}-{pair}"]
            assert len(rows) == n
            for k, row in enumerate(rows):
                assert row[0] == str(k + 1)
                assert same(row[1], float(envelope["hull_x"].values[s, p, k]))
                assert same(row[2], float(envelope["hull_y"].values[s, p, k]))
                assert row[3] == str(envelope["hull_case"].values[s, p, k])
                assert row[4] == str(envelope["hull_instant"].values[s, p, k])
                case = row[3]
                assert any(t.startswith(f"{pair} vertex {k + 1}:") and case in t for t in titles)
            total += n
        assert len(titles) == int(envelope["hull_size"].values[s].sum())
    assert total == int(envelope["hull_size"].values.sum())


def test_hover_areas_sit_on_the_drawn_vertices(page: dict) -> None:
    # Decode each PNG and look at the pixel under each area's centre: the vertex markers
    # are tab:blue (#1f77b4), drawn on top; a misplaced map would land on white or grey.
    blue = np.array([0x1F, 0x77, 0xB4]) / 255.0
    hits = count = 0
    for use_map, src in page["sources"]:
        if not use_map:  # the histories
            continue
        image = imread(io.BytesIO(base64.b64decode(src.split(",", 1)[1])), format="png")
        for coords, _ in page["areas"][use_map.lstrip("#")]:
            column, row, _ = (int(v) for v in coords.split(","))
            count += 1
            hits += bool(np.linalg.norm(image[row, column, :3] - blue) < 0.15)
    assert count > 0 and hits == count, (hits, count)


def test_study_settings_from_the_file(page: dict, envelope: xr.Dataset) -> None:
    study = dict((r[0], r[1]) for r in page["tables"]["study"])
    assert study["gust gradients H (m)"] == "9, 60"
    assert study["cases"] == "5 (4 discrete, 1 continuous)"
    assert study["mass cases"] == envelope.attrs["mass_cases"]
    altitude = float(envelope["case_altitude"].values[0])
    airspeed = float(envelope["case_airspeed"].values[0])
    assert study["flight points"] == f"cruise_VC ({altitude:.6g} m, {airspeed:.6g} m/s TAS)"
    # The sweep records which cases were scaled from another's solution: the down gusts.
    names = envelope["case_name"].values
    down = [str(n) for n in names if str(n).endswith("_down")]
    assert study["shared by linearity"] == f"{len(down)} of 5: {', '.join(down)}"
    # a file that does not say: the page says so
    silent = envelope.drop_vars("case_shared")
    assert dict((r[0], r[1]) for r in study_rows(silent))["shared by linearity"].startswith(
        "not recorded"
    )


def test_an_incomplete_or_foreign_file_is_refused_in_one_line(
    envelope: xr.Dataset, tmp_path: Path, capsys
) -> None:
    partial = tmp_path / "partial.nc"
    write_netcdf(envelope.drop_vars(["hull_x", "hull_size"]), partial)
    assert main(["report", str(partial)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(partial) in err and "hull_x, hull_size" in err
    assert not partial.with_suffix(".html").exists()
    foreign = tmp_path / "foreign.nc"
    write_netcdf(xr.Dataset({"x": ("n", np.zeros(3), {"long_name": "x", "units": "1"})}), foreign)
    assert main(["report", str(foreign)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no attribute" in err and str(foreign) in err
