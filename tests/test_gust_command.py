"""flexloads gust: the first-order response, its file, and the methods against each other."""

import json

import numpy as np
import pytest
import xarray as xr
from models import two_surface_aircraft

from flexloads.cli import main


def test_gust_command_writes_time_histories_and_reports_peaks(tmp_path, capsys):
    argv = ["gust", "twinjet", "--ea-offset", "-0.03", "--time", "3", "--json",
            "--out", str(tmp_path)]  # fmt: skip
    assert main(argv) == 0
    document = json.loads(capsys.readouterr().out)
    data = xr.open_dataset(document["out"])
    assert float(data.time[-1]) == pytest.approx(3.0)
    # The symmetric gust gives no lateral response (I_xy = 0): the paper, Sec. IV.C.
    assert document["peaks"]["roll"] < 1e-9 and document["peaks"]["aileron"] < 1e-9
    assert document["stable"] is True  # the paper's LQR closes a stable loop
    assert document["peaks"]["pitch"] == pytest.approx(float(np.abs(data.pitch).max()))
    # The paper's gust: 5 m/s over 4 s at 250 m/s, a gradient of 500 m.
    assert "gradient 500 m" in document["gust"]
    assert float(data.gust_velocity.max()) == pytest.approx(5.0, rel=1e-3)
    assert not list(tmp_path.glob(".*.tmp"))  # written atomically, nothing left over


def test_cs25_gust_needs_a_gradient_in_range(capsys):
    assert main(["gust", "twinjet", "--cs25"]) == 2
    assert main(["gust", "twinjet", "--cs25", "--gradient", "200"]) == 2
    assert "9 to 107" in capsys.readouterr().err


def test_direct_and_nonlinear_methods_agree_for_a_small_gust(tmp_path, capsys):
    from test_model_errors import write_model

    aircraft, _, _ = two_surface_aircraft(stiffness=3e6)
    data = aircraft.model_dump(mode="python", exclude_none=True)
    path = write_model(data, tmp_path)
    peaks = {}
    for method in ("direct", "nonlinear"):
        argv = ["gust", str(path), "--airspeed", "120", "--altitude", "3000", "--amplitude",
                "0.1", "--gradient", "20", "--time", "0.4", "--dt", "0.002", "--open-loop",
                "--method", method, "--json"]  # fmt: skip
        assert main(argv) == 0, capsys.readouterr().err
        peaks[method] = json.loads(capsys.readouterr().out)["peaks"]
    assert peaks["nonlinear"]["pitch"] == pytest.approx(peaks["direct"]["pitch"], rel=1e-2)


def test_gust_command_reports_control_deflections_and_rates_against_limits(capsys):
    argv = ["gust", "twinjet", "--cs25", "--gradient", "30", "--time", "1.5", "--json"]
    assert main(argv) == 0
    limits = json.loads(capsys.readouterr().out)["control_limits"]
    assert set(limits) == {"elevator", "aileron", "rudder"}
    elevator = limits["elevator"]
    assert 0 < elevator["peak_deg"] and elevator["limit_deg"] == 25.0
    too_fast = elevator["peak_rate_deg_s"] > elevator["rate_limit_deg_s"]
    assert elevator["exceeded"] == (elevator["peak_deg"] > 25.0 or too_fast)


def test_papers_procedure_runs_and_differs_from_direct_under_control(capsys):
    peaks = {}
    for method in ("direct", "paper"):
        assert main(["gust", "twinjet", "--method", method, "--time", "2", "--json"]) == 0
        peaks[method] = json.loads(capsys.readouterr().out)["peaks"]
    # The same physics; the controller acting on the first order alone changes the answer
    # (docs/dynamics.md: 0.995° against 1.113° over the whole gust; here 2 s of it).
    assert 0.8 * peaks["direct"]["pitch"] < peaks["paper"]["pitch"] < peaks["direct"]["pitch"]
    assert peaks["paper"]["throttle"] != pytest.approx(peaks["direct"]["throttle"], rel=0.01)


def test_lateral_gust_on_the_fin_moves_the_aircraft_laterally_only(capsys):
    argv = ["gust", "twinjet", "--lateral", "--amplitude", "3", "--gradient", "40",
            "--time", "2", "--open-loop", "--json"]  # fmt: skip
    assert main(argv) == 0
    peaks = json.loads(capsys.readouterr().out)["peaks"]
    assert peaks["roll"] > 0 and peaks["roll_rate"] > 0
    assert peaks["pitch"] < 1e-9 * peaks["roll"] + 1e-12  # mirror symmetry: no coupling


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["flutter", "--altitude", "99999"], "--altitude"),
        (["gust", "--altitude", "99999"], "--altitude"),
        (["flutter", "--density", "nan", "--speeds", "5:50:3"], "--density"),
        (["flutter", "--density", "-1", "--speeds", "5:50:3"], "--density"),
        (["trim", "--load-factor", "nan"], "--load-factor"),
        (["trim", "--fix", "pitch=nan"], "pitch: nan is outside"),
        (["gust", "--time", "inf"], "--time"),
        (["gust", "--gradient", "0"], "--gradient"),
        (["gust", "--duration", "-1"], "--duration"),
        (["gust", "--amplitude", "nan"], "--amplitude"),
        (["gust", "--cs25", "--gradient", "50", "--fg", "-1"], "--fg"),
        (["gust", "--fg", "0.5"], "only used with --cs25"),
        (["flutter", "--clamped", "--speeds", "5:50:3"], "--clamped"),
        (["divergence", "--component", "fin"], "--component"),
        (["flutter", "--speeds", "1:inf:3"], "--speeds"),
    ],
)
def test_bad_numbers_on_the_command_line_get_one_line_and_status_2(argv, needle, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and needle in err and "Traceback" not in err
