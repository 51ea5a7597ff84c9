"""Discrete gusts on a loop that grows: loads refused, a plain time history warned.

The bundled twin-jet with its elastic axis 1 m aft of the reference axis (`ea_offset`),
open loop at 265 m/s TAS and 3000 m, has a real root at +12.59 1/s (and a pair at
+8.36 ± 11.81i 1/s): every gust load grows to the last sample (before the refusal the
envelope gave a wing-root shear of 1.49e8 N and `flexloads loads` a bending of 2.25e9 N m,
exit status 0). The refusal is checked against an independent reading of the same case:
its open-loop time history, whose |pitch| is largest at the last sample and 100 times the
LQR's peak. The bundled twin-jet's open loop and LQR at the bundled envelope's slowest and
fastest flight points are not refused: their four zero roots (position and heading) are
neutral.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from flexloads.cli import main
from flexloads.control.lqr import lqr_gain, lqr_weights
from flexloads.dynamics.eom import build_flight_model
from flexloads.dynamics.linearize import linearize
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.model import load_model
from flexloads.model.variants import with_elastic_axis_offset
from flexloads.response import growing_root, unbounded_gust_problem
from flexloads.results import open_results
from flexloads.stability.roots import neutral_roots, root_scale
from flexloads.structure import build_structure
from flexloads.study import run as study_run

UNSTABLE = ["--open-loop", "--ea-offset", "1.0", "--airspeed", "265", "--altitude", "3000",
            "--cs25", "--gradient", "30", "--time", "1.3"]  # fmt: skip
ENVELOPE = """
name = "aft_ea"
model = "twinjet"
stations = ["right_wing@root"]
[controller]
lqr = false
[gusts]
gradients = [30.0]
directions = ["up"]
[[flight_point]]
name = "low"
altitude = 3000.0
vc = 265.0
[[mass_case]]
name = "aft"
ea_offset = 1.0
"""


def _loops(airspeed: float, altitude: float, ea_offset: float | None = None):
    aircraft = load_model("twinjet")
    if ea_offset is not None:
        aircraft = with_elastic_axis_offset(aircraft, ea_offset)
    model = build_flight_model(aircraft, build_structure(aircraft))
    linear = linearize(model, trim(model, TrimCondition(airspeed=airspeed, altitude=altitude)))
    gain = lqr_gain(linear.A, linear.B, *lqr_weights(linear.state_size))
    return linear.A, linear.A - linear.B @ gain


def _error_lines(err: str) -> list[str]:
    return [line for line in err.splitlines() if line.startswith("flexloads:")]


def test_the_envelope_refuses_an_unstable_flight_point(tmp_path: Path, capsys) -> None:
    study = tmp_path / "aft_ea.toml"
    study.write_text(ENVELOPE, encoding="utf-8")
    status = main(["envelope", str(study), "--out", str(tmp_path / "out"), "-q"])
    err = capsys.readouterr().err
    assert status == 1, err
    (line,) = err.strip().splitlines()  # one line, no traceback
    assert line.startswith(
        f"flexloads: {study}: flight point low (3000 m, 265 m/s TAS, VC), "
        "mass case aft: the open loop is unstable (root +12.59"
    ), line
    assert line.endswith("the gust loads would grow without bound"), line
    assert not (tmp_path / "out" / "aft_ea.nc").exists()


def test_loads_of_an_unstable_case_are_refused(capsys) -> None:
    status = main(["loads", "twinjet", *UNSTABLE, "--station", "right_wing@root"])
    captured = capsys.readouterr()
    assert status == 1, captured.out
    (line,) = _error_lines(captured.err)
    assert line.startswith("flexloads: twinjet: case gust: the open loop is unstable "
                           "(root +12.59 ± 0i 1/s)"), line  # fmt: skip
    assert "grow without bound" in line and "bending" not in captured.out


def test_a_plain_unstable_time_history_is_kept_warned_and_recorded(tmp_path: Path, capsys) -> None:
    status = main(["gust", "twinjet", *UNSTABLE, "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert status == 0, err
    # The command shows the library's WARNING records on stderr, named by their logger.
    (warning,) = [line.removeprefix(f"{study_run.__name__}: ") for line in err.splitlines()
                  if line.startswith(f"{study_run.__name__}: ")]  # fmt: skip
    assert warning.startswith("case gust: the open loop is unstable (root +12.59"), warning
    assert warning.endswith("the response would grow without bound"), warning
    data = open_results(tmp_path / "gust_response.nc")
    assert data.attrs["unstable_note"] == warning.removeprefix("case gust: ")
    # Independent of the eigenvalues: the history itself. Open loop, |pitch| is largest
    # at the last sample, 100 times the LQR's peak for the same gust, whose own history has
    # decayed to a tenth of its peak by then.
    pitch = np.abs(data["pitch"].values)
    lqr_out = tmp_path / "lqr"
    lqr = UNSTABLE[1:]  # the same case with the LQR
    assert main(["gust", "twinjet", *lqr, "--out", str(lqr_out), "-q"]) == 0
    held = np.abs(open_results(lqr_out / "gust_response.nc")["pitch"].values)
    assert int(np.argmax(pitch)) == len(pitch) - 1
    assert pitch[-1] > 100 * held.max() and held[-1] < 0.1 * held.max()


# The bundled envelope's slowest and fastest flight points (V_C low, V_D high).
@pytest.mark.parametrize(("airspeed", "altitude"), [(180.0, 3048.0), (280.0, 7620.0)])
def test_the_bundled_twinjet_is_not_refused(airspeed: float, altitude: float) -> None:
    # The bundled envelope's flight points, open loop and LQR: the open loop's position and
    # heading roots are zero (neutral), which the one criterion does not count as growing.
    open_loop, closed = _loops(airspeed, altitude)
    roots = np.linalg.eigvals(open_loop)
    assert neutral_roots(roots, root_scale(roots)).sum() == 4
    assert unbounded_gust_problem(open_loop, True) is None
    assert unbounded_gust_problem(closed, False) is None


def test_the_aft_elastic_axis_grows_open_loop_only() -> None:
    # The refused point's fastest root is real, +12.59 1/s; the paper's LQR holds it.
    open_aft, closed_aft = _loops(265.0, 3000.0, ea_offset=1.0)
    worst = growing_root(open_aft)
    assert worst is not None and worst.imag == 0.0 and worst.real == pytest.approx(12.59, abs=5e-3)
    assert growing_root(closed_aft) is None
