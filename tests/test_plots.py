"""flexloads.plots on a real results file: what each figure draws is the file's numbers,
its axes carry the file's units, and no pyplot state is touched."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from matplotlib.figure import Figure

from flexloads import plots
from flexloads.study import load_study, open_results, run_study, write_results
from flexloads.study.run import case_view

# A gust case and a trim case at another e.a offset: the "prefixed" layout, two offsets.
STUDY = """
name = "plots"
model = "twinjet"

[[case]]
name = "gust_aft"
kind = "gust"
ea_offset = 0.03
method = "paper"
time = 0.3
dt = 0.01
gust = { gradient = 30.0 }

[[case]]
name = "trim_fwd"
kind = "trim"
ea_offset = -0.03
"""


@pytest.fixture(scope="module")
def results(tmp_path_factory: pytest.TempPathFactory) -> xr.Dataset:
    folder = tmp_path_factory.mktemp("plots")
    path = folder / "plots.toml"
    path.write_text(STUDY, encoding="utf-8")
    return open_results(write_results(run_study(load_study(path)), folder))


def _lines(ax) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    return {ln.get_label(): (np.asarray(ln.get_xdata()), np.asarray(ln.get_ydata()))
            for ln in ax.get_lines()}  # fmt: skip


def _panel(figure: Figure, title: str, ylabel: str):
    return next(a for a in figure.axes if a.get_title() == title and a.get_ylabel() == ylabel)


def test_the_response_figure_draws_each_variable_with_its_units(results) -> None:
    figure = plots.response_figure(results)
    assert isinstance(figure, Figure)
    one = case_view(results, "gust_aft")
    axes = [ax for ax in figure.axes if ax.get_visible()]
    by_label = {ax.get_ylabel(): ax for ax in axes}
    # units read back from the file (study_dataset once dropped every variable's attrs)
    assert {"pitch (deg)", "pitch rate (deg/s)", "plunge velocity (m/s)",
            "elevator (deg)", "throttle"} <= set(by_label)  # fmt: skip
    x, y = _lines(by_label["pitch (deg)"])["gust_aft"]
    np.testing.assert_array_equal(x, one["time"].values)
    np.testing.assert_array_equal(y, one["pitch"].values)
    assert all(ax.get_xlabel() == "time (s)" for ax in axes)
    # the trim case has no time history: one line per panel
    assert all(len(ax.get_lines()) == 1 for ax in axes)


def test_tips_and_root_loads_are_the_files_increments(results) -> None:
    figure = plots.tips_and_root_loads_figure(results)
    one = case_view(results, "gust_aft")
    assert len(figure.axes) == 3 * 5
    ax = _panel(figure, "right wing", "root bending increment (N m)")
    _, y = _lines(ax)["gust_aft"]
    expected = one["load_incremental"].sel(station="right_wing@root", load="bending").values
    np.testing.assert_array_equal(y, expected)
    ax = _panel(figure, "right tail", "tip deflection (m)")
    np.testing.assert_array_equal(
        _lines(ax)["gust_aft"][1], one["tip_deflection"].sel(component="right_tail").values
    )


def test_the_correlated_loads_hold_the_instant_of_peak_bending(results) -> None:
    figure = plots.correlated_loads_figure(results)
    (ax,) = figure.axes
    assert ax.get_xlabel() == "bending (N m)" and ax.get_ylabel() == "torsion (N m)"
    one = case_view(results, "gust_aft")
    # independent of flexloads.loads.peaks: the total at the step of the least bending
    total = (one["load_1g"] + one["load_incremental"]).sel(station="right_wing@root")
    k = int(np.argmin(total.sel(load="bending").values))
    point = (float(total.sel(load="bending")[k]), float(total.sel(load="torsion")[k]))
    px, py = _lines(ax)["gust_aft"]
    assert np.any(np.isclose(px, point[0], rtol=1e-12) & np.isclose(py, point[1], rtol=1e-12))
    # the history line goes through every instant
    history = ax.get_lines()[0]
    np.testing.assert_array_equal(history.get_xdata(), total.sel(load="bending").values)


def test_the_trim_figure_plots_each_offset(results) -> None:
    assert plots.ea_offsets(results) == {"gust_aft": 0.03, "trim_fwd": -0.03}
    figure = plots.trim_figure(results)
    pitch = next(ax for ax in figure.axes if ax.get_ylabel() == "pitch (deg)")
    (line,) = pitch.get_lines()
    np.testing.assert_allclose(line.get_xdata(), [-30.0, 30.0])
    expected = [float(case_view(results, n)["trim_pitch"]) for n in ("trim_fwd", "gust_aft")]
    np.testing.assert_array_equal(line.get_ydata(), expected)


def test_the_trim_figure_refuses_one_offset(results) -> None:
    one = results.copy()
    one.attrs["settings_json"] = one.attrs["settings_json"].replace("-0.03", "0.03")
    assert not plots.varies_ea_offset(one)
    with pytest.raises(ValueError, match="ea_offset"):
        plots.trim_figure(one)


def test_png_is_a_png(results) -> None:
    data = plots.png(plots.correlated_loads_figure(results))
    assert data[:8] == b"\x89PNG\r\n\x1a\n"


def test_plots_leave_no_pyplot_state(tmp_path: Path) -> None:
    # pyplot keeps a registry of open figures; the module must not load it at all
    code = (
        "import sys, flexloads.plots, flexloads.report; print('matplotlib.pyplot' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
