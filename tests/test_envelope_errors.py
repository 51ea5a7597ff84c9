"""Per-flight-point failures of an envelope: one line naming the flight point and mass case.

A trim that does not converge, a loop that grows and an engine step that does not converge
each end `flexloads envelope` with one line on stderr, exit status 1, naming the flight
point (its altitude, airspeed, V_C or V_D) and the mass case that failed, never a
traceback. The errors keep their type and message through pickling, as a dask worker
sends them back.
"""

from __future__ import annotations

import functools
import pickle
from pathlib import Path

import pytest

from flexloads.cli import main
from flexloads.control.lqr import LQRError
from flexloads.dynamics.trim import TrimError
from flexloads.envelope import engine
from flexloads.envelope import sweep as envelope_sweep
from flexloads.envelope.engine import StepNotConvergedError
from flexloads.envelope.sweep import run_flight_point
from flexloads.envelope.timestep import StepRule
from flexloads.response import UnstableCaseError
from flexloads.study.envelope_study import envelope_tasks, parse_envelope_study

STUDY = """
name = "two"
model = "twinjet"
stations = ["right_wing@root"]
[gusts]
gradients = [30.0]
directions = ["up"]
{points}
"""
CRUISE = '[[flight_point]]\nname = "cruise"\naltitude = 7620.0\nvc = 250.0\n'
# 20 m/s at sea level: the twin-jet cannot carry its weight (residual F_z 0.37 of it).
SLOW = '[[flight_point]]\nname = "slow"\naltitude = 0.0\nvc = 20.0\n'


def _write(tmp_path: Path, points: str) -> Path:
    path = tmp_path / "two.toml"
    path.write_text(STUDY.format(points=points), encoding="utf-8")
    return path


def _one_line(capsys) -> str:
    err = capsys.readouterr().err
    (line,) = err.strip().splitlines()  # -q: nothing but the error; no traceback
    return line


def test_a_trim_failure_names_its_flight_point(tmp_path: Path, capsys) -> None:
    path = _write(tmp_path, CRUISE + SLOW)
    assert main(["envelope", str(path), "--out", str(tmp_path / "out"), "-q"]) == 1
    line = _one_line(capsys)
    assert line.startswith(
        f"flexloads: {path}: flight point slow (0 m, 20 m/s TAS, VC), "
        "mass case model: trim did not converge: residual F_z"
    ), line


def test_a_step_that_does_not_converge_is_one_line(tmp_path: Path, capsys, monkeypatch) -> None:
    # No halving allowed and a tolerance no step meets: the engine's own refusal.
    strict = StepRule(refinements=0, tolerance=1e-12)
    monkeypatch.setattr(envelope_sweep, "run_gust_sweep",
                        functools.partial(engine.run_gust_sweep, rule=strict))  # fmt: skip
    path = _write(tmp_path, CRUISE)
    assert main(["envelope", str(path), "--out", str(tmp_path / "out"), "-q"]) == 1
    line = _one_line(capsys)
    assert line.startswith(f"flexloads: {path}: flight point cruise (7620 m, 250 m/s TAS, VC), "
                           "mass case model: gust step not converged: the peak loads of "
                           "gradients 30 m still change by"), line  # fmt: skip


def test_the_errors_survive_pickling_with_their_type(tmp_path: Path, monkeypatch) -> None:
    study = parse_envelope_study(STUDY.format(points=SLOW), "two.toml", tmp_path)
    (task,) = envelope_tasks(study)
    with pytest.raises(TrimError) as raised:
        run_flight_point(task)
    back = pickle.loads(pickle.dumps(raised.value))
    assert type(back) is TrimError and str(back) == str(raised.value)
    assert str(back).startswith("flight point slow (0 m, 20 m/s TAS, VC), mass case model: ")

    strict = StepRule(refinements=0, tolerance=1e-12)
    monkeypatch.setattr(envelope_sweep, "run_gust_sweep",
                        functools.partial(engine.run_gust_sweep, rule=strict))  # fmt: skip
    study = parse_envelope_study(STUDY.format(points=CRUISE), "two.toml", tmp_path)
    (task,) = envelope_tasks(study)
    with pytest.raises(StepNotConvergedError) as step:
        run_flight_point(task)
    back = pickle.loads(pickle.dumps(step.value))
    assert type(back) is StepNotConvergedError and str(back) == str(step.value)
    # The command line's one line and exit status 1 (good input, no answer there).
    study_file = tmp_path / "two.toml"
    study_file.write_text(STUDY.format(points=CRUISE), encoding="utf-8")
    assert main(["envelope", str(study_file), "--out", str(tmp_path / "out"), "-q"]) == 1


def test_other_engine_errors_pass_unchanged(monkeypatch, tmp_path: Path) -> None:
    # Only the engine's refusal of its step becomes a domain error; a bug stays a bug.
    def broken(*args, **kwargs):
        raise ValueError("some other problem")

    monkeypatch.setattr(envelope_sweep, "run_gust_sweep", broken)
    study = parse_envelope_study(STUDY.format(points=CRUISE), "two.toml", tmp_path)
    (task,) = envelope_tasks(study)
    with pytest.raises(ValueError, match=r"^some other problem$") as raised:
        run_flight_point(task)
    assert not isinstance(raised.value, UnstableCaseError)


def test_a_trim_failure_on_a_dask_worker_is_the_same_line(tmp_path: Path, capsys) -> None:
    # The task runs on a local cluster's worker: its TrimError comes back pickled.
    path = _write(tmp_path, SLOW)
    lines = []
    for where in ([], ["--workers", "1"]):
        out = tmp_path / f"out{len(lines)}"
        assert main(["envelope", str(path), "--out", str(out), "-q", *where]) == 1
        lines.append(_one_line(capsys))
    assert lines[0] == lines[1] and "flight point slow (0 m, 20 m/s TAS, VC)" in lines[0]


def test_no_lqr_gain_names_its_flight_point_as_bad_input(
    tmp_path: Path, capsys, monkeypatch
) -> None:
    # The Riccati solver's refusal (the study's weights): exit 2, as a study case's.
    def refuse(*args, **kwargs):
        raise LQRError("no LQR gain with these weights (Riccati: no stabilizing solution)")

    monkeypatch.setattr(envelope_sweep, "lqr_gain", refuse)
    path = _write(tmp_path, CRUISE)
    assert main(["envelope", str(path), "--out", str(tmp_path / "out"), "-q"]) == 2
    assert _one_line(capsys) == (
        "flexloads: flight point cruise (7620 m, 250 m/s TAS, VC), mass case model: "
        "controller: no LQR gain with these weights (Riccati: no stabilizing solution)"
    )


def test_the_turbulence_refusal_names_its_flight_point(tmp_path: Path, capsys, monkeypatch) -> None:
    # Its own check (growing or undamped roots), reached here by passing the discrete one:
    # the open loop with the e.a 1 m aft at 265 m/s, 3000 m.
    monkeypatch.setattr(envelope_sweep, "unbounded_gust_problem", lambda *a, **k: None)
    aft = '[[flight_point]]\nname = "fast"\naltitude = 3000.0\nvc = 265.0\n'
    text = STUDY.format(points=aft).replace("[gusts]", "[controller]\nlqr = false\n[gusts]")
    path = tmp_path / "two.toml"
    path.write_text(text + '[turbulence]\n[[mass_case]]\nname = "aft"\nea_offset = 1.0\n')
    assert main(["envelope", str(path), "--out", str(tmp_path / "out"), "-q"]) == 1
    assert _one_line(capsys).startswith(
        f"flexloads: {path}: flight point fast (3000 m, 265 m/s TAS, VC), mass case aft: "
        "the loop has the root +12.59 ± 0i 1/s: no turbulence spectrum"
    )
