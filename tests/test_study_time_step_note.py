"""A gust case's dt coarser than the engine's step: run as given, checked, warned if off.

A dt given is refused below 10 steps across the gust's passage 2H/V; between that and the
engine's step for the gust (`flexloads.envelope.timestep.gust_step`) it runs as given and is
checked as the engine checks its own steps (`flexloads.envelope.engine.peak_step_error`:
the peak loads against dt / 2). The line (``time_step_note``, ``<case>__time_step_note`` in
a study's results file) carries the estimate; beyond the engine's tolerance it is also a
WARNING on `flexloads.study.run`'s logger. The warning is checked against a second run at
the engine's step: the coarse step's peak is measurably off, so the line is not noise; a
coarse step the check finds within tolerance is quiet, and a second run agrees. A step at
or below the engine's, or the default, says nothing.
"""

from __future__ import annotations

import logging
from pathlib import Path

import pytest

from flexloads.cli import main
from flexloads.envelope.timestep import StepRule, gust_step
from flexloads.results import open_results
from flexloads.study import parse_study, run_study
from flexloads.study import run as study_run
from flexloads.study.run import Shared, run_case, write_results

V = 250.0  # m/s, the study's default airspeed
H = 9.0  # m, CS-25's shortest gust: 2H/V = 72 ms
COARSE = 0.005  # s: 14.4 steps across 2H/V, above the refusal's 10
# The engine's ladder, by hand: 5 ms × 2^(-k/4), the least k with at most 2H/V / 120
# (0.6 ms): k = ceil(4 log2(5 / 0.6)) = 13, 0.5256 ms (137 steps across 2H/V).
ENGINE = 0.005 * 2.0 ** (-13 / 4)

CASE = """
[[case]]
name = "{name}"
kind = "gust"
time = 0.3
gust = {{ gradient = 9.0 }}
stations = ["right_wing@root"]
{dt}
"""


def _study(tmp_path: Path, *cases: tuple[str, float | None]):
    text = 'name = "steps"\nmodel = "twinjet"\n' + "".join(
        CASE.format(name=name, dt="" if dt is None else f"dt = {dt!r}") for name, dt in cases
    )
    return parse_study(text, "steps.toml", tmp_path)


def _warnings(caplog: pytest.LogCaptureFixture) -> list[str]:
    return [r.getMessage() for r in caplog.records
            if r.name == study_run.__name__ and r.levelno >= logging.WARNING]  # fmt: skip


def test_the_engine_step_is_the_ladder_rung_worked_by_hand() -> None:
    assert gust_step(H, V) == pytest.approx(ENGINE, rel=1e-14)
    assert 2 * H / V / ENGINE == pytest.approx(137.0, abs=0.1)


def test_a_coarse_dt_is_warned_recorded_and_its_peak_is_off(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    study = _study(tmp_path, ("coarse", COARSE))
    with caplog.at_level(logging.WARNING, logger=study_run.__name__):
        data = run_study(study)
    (line,) = _warnings(caplog)
    # The case, the dt, its steps across 2H/V (0.072 / 0.005 = 14.4), the engine's step.
    assert line.startswith("case coarse: dt = 0.005 s puts 14.4 steps across the 9 m gust "
                           "(2H/V = 0.072 s at 250 m/s)"), line  # fmt: skip
    assert "the engine's step for it, 0.5256 ms (137 steps); its peak loads checked" in line
    assert "more than the engine's 1e-03" in line, line
    # The advice rounded down (0.52556 ms): rounded to nearest, 0.5256 ms would warn again.
    assert line.endswith("leave dt out or give at most 0.0005255 s"), line
    note = line.removeprefix("case coarse: ")
    back = open_results(write_results(data, tmp_path))  # CF-style netCDF, written atomically
    assert back.attrs["coarse__time_step_note"] == note
    assert "\n" not in note and note.isascii()

    # The warning is earned: the same case at the engine's step moves its peak by more than
    # the engine's own tolerance (1e-3 of the peak). Measured on the LQR twin-jet: the
    # right-wing root bending increment 61.04 against 61.32 kN m, 0.45 % low.
    (case,) = study.cases
    shared = Shared()
    coarse = run_case(case, study, shared)
    fine = run_case(case.model_copy(update={"dt": ENGINE}), study, shared)
    assert coarse.attrs["time_step_note"] == note
    assert "time_step_note" not in fine.attrs

    def peak(one) -> float:
        bending = one.load_incremental.sel(station="right_wing@root", load="bending")
        return float(abs(bending).max())

    shortfall = peak(coarse) / peak(fine) - 1.0
    assert -0.01 < shortfall < -StepRule().tolerance, shortfall


def test_a_step_at_or_below_the_engines_and_the_default_are_quiet(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    study = _study(tmp_path, ("engine", ENGINE), ("finer", ENGINE / 2), ("default", None))
    assert study.cases[2].dt == pytest.approx(ENGINE, rel=1e-14)  # the default is the engine's
    with caplog.at_level(logging.WARNING, logger=study_run.__name__):
        data = run_study(study)
    assert _warnings(caplog) == []
    back = open_results(write_results(data, tmp_path))
    assert not [k for k in back.attrs if k.endswith("time_step_note")]


def test_the_note_starts_just_above_the_engines_step_and_holds_to_the_refusal(
    tmp_path: Path,
) -> None:
    # No run: where the line starts and where the refusal takes over (10 steps: 7.2 ms).
    study = _study(tmp_path, ("above", ENGINE * 1.001), ("coarsest", 0.0072),
                   ("advised", 0.0005255))  # fmt: skip
    above, coarsest, advised = study.cases
    assert above.time_step_note(V) is not None and "137 steps" in str(above.time_step_note(V))
    assert "puts 10 steps" in str(coarsest.time_step_note(V))
    assert advised.time_step_note(V) is None  # the step the line advises is quiet
    # Other kinds have no step to note.
    trim = parse_study('model = "twinjet"\n[[case]]\nname = "t"\nkind = "trim"\n', "t.toml",
                       tmp_path).cases[0]  # fmt: skip
    assert trim.time_step_note(V) is None


def test_the_gust_command_prints_the_warning_exits_0_and_writes_the_note(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["gust", "twinjet", "--gradient", "9", "--time", "0.3"]
    assert main([*argv, "--dt", "0.005", "--out", str(tmp_path / "coarse")]) == 0
    err = capsys.readouterr().err
    # Off a terminal: the library's record as "logger: message", one line, by default.
    (line,) = err.splitlines()
    assert line.startswith("flexloads.study.run: case gust: dt = 0.005 s puts 14.4 steps"), err
    back = open_results(tmp_path / "coarse" / "gust_response.nc")
    assert back.attrs["time_step_note"] == line.removeprefix("flexloads.study.run: case gust: ")
    # --quiet shows errors only (flexloads.cli.progress.level_of): the warning too is hidden,
    # the file still carries it.
    assert main([*argv, "--dt", "0.005", "--quiet", "--out", str(tmp_path / "quiet")]) == 0
    assert capsys.readouterr().err == ""
    assert "time_step_note" in open_results(tmp_path / "quiet" / "gust_response.nc").attrs
    # Without --dt: the engine's step, nothing said, nothing noted.
    assert main([*argv, "--out", str(tmp_path / "default")]) == 0
    assert capsys.readouterr().err == ""
    assert "time_step_note" not in open_results(tmp_path / "default" / "gust_response.nc").attrs


def test_a_coarse_dt_the_check_finds_within_tolerance_is_recorded_not_warned(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    # 5 ms on a 30 m gust: 48 steps across 2H/V against the engine's 136 at 1.768 ms. The
    # check estimates the peaks within the engine's 1e-3 (4.6e-4 measured): no warning, the
    # estimate kept; a run at the engine's step moves the peak by less than the tolerance.
    text = CASE.format(name="c30", dt="dt = 0.005").replace("gradient = 9.0", "gradient = 30.0")
    study = parse_study('name = "s"\nmodel = "twinjet"\n' + text.replace("time = 0.3",
                                                                        "time = 1.0"),
                        "s.toml", tmp_path)  # fmt: skip
    (case,) = study.cases
    shared = Shared()
    with caplog.at_level(logging.WARNING, logger=study_run.__name__):
        coarse = run_case(case, study, shared)
    assert _warnings(caplog) == []
    note = coarse.attrs["time_step_note"]
    assert "48 steps across the 30 m gust" in note and "checked against dt/2" in note, note
    estimate = float(note.split("estimated ")[1].split(" ")[0])
    assert 0.0 < estimate <= StepRule().tolerance
    fine = run_case(case.model_copy(update={"dt": gust_step(30.0, V)}), study, shared)

    def peak(one) -> float:
        bending = one.load_incremental.sel(station="right_wing@root", load="bending")
        return float(abs(bending).max())

    assert abs(peak(coarse) / peak(fine) - 1.0) < StepRule().tolerance


def test_a_default_step_that_fails_the_check_is_kept_and_logged_not_warned(
    tmp_path: Path, caplog: pytest.LogCaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    # The engine's first step can be too coarse for a model whose modes need finer (the
    # refined model's 60 and 107 m rows, docs/envelope.md): the check then fails for a case
    # with dt left out. Forced here (the check's estimate replaced): the line says so and
    # advises half the step, in the file and at INFO (the default is the project's, not
    # the user's: no WARNING); at 1e-4 nothing is said.
    study = _study(tmp_path, ("default", None))
    (case,) = study.cases
    for estimate, said in ((5e-3, True), (1e-4, False)):
        monkeypatch.setattr(study_run, "peak_step_error", lambda *a, e=estimate: e)
        caplog.clear()
        with caplog.at_level(logging.INFO, logger=study_run.__name__):
            data = run_case(case, study, Shared())
        assert _warnings(caplog) == []
        if not said:
            assert "time_step_note" not in data.attrs
            continue
        (line,) = [r.getMessage() for r in caplog.records if "checked against" in r.getMessage()]
        assert f"dt = {ENGINE:g} s (at or below the engine's first step for the 9 m gust)" in line
        assert line.endswith("give dt at most 0.0002627 s"), line  # 0.26278 ms rounded down
        assert data.attrs["time_step_note"] == line.removeprefix("case default: ")


def test_the_default_gust_s_default_step_is_checked_and_its_shortfall_kept_not_warned(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    # Without station loads the check measures every response output (rad, m, m/s, ...),
    # each against its own peak or 1 % of the largest of its unit. The default 4-s gust at
    # its default 5 ms (open loop, 1 s): the pitch rate's peak is 1.7e-3 off the 2.5 ms
    # one (a fast component), estimated 2.3e-3 — kept in the file and logged at INFO, not
    # warned (the default is the project's step). Checked independently below: the peak
    # at 5 ms against a run at a quarter of it moves by more than the engine's 1e-3.
    study = _study(tmp_path, ("plain", None))
    (case,) = study.cases
    plain = case.model_copy(
        update={
            "stations": (),
            "loads": (),
            "dt": 0.005,
            "time": 1.0,
            "gust": case.gust.model_copy(update={"gradient": None}),
        }
    )
    with caplog.at_level(logging.INFO, logger=study_run.__name__):
        data = run_case(plain, study, Shared())
    assert _warnings(caplog) == []
    note = data.attrs["time_step_note"]
    assert note.startswith("dt = 0.005 s (at or below the engine's first step for the 500 m")
    assert "its peak outputs checked against dt/2" in note and note.endswith("0.0025 s"), note
    assert any(note in r.getMessage() and r.levelno == logging.INFO for r in caplog.records)
    fine = run_case(plain.model_copy(update={"dt": 0.00125}), study, Shared())
    coarse_peak = float(abs(data.pitch_rate).max())
    fine_peak = float(abs(fine.pitch_rate).max())
    assert abs(coarse_peak / fine_peak - 1.0) > StepRule().tolerance


def test_outputs_of_rounding_noise_raise_no_alarm(tmp_path: Path) -> None:
    # A lateral gust on the symmetric twin-jet: the plunge velocity (1e-13 m/s, the only
    # output in m/s) and the throttle (1e-15) are rounding noise whose "change" to dt/2 is
    # noise too; each row is measured against at least 1e-3 of its unit (PEAK_FLOOR), so
    # the default step's check (its real outputs estimated 1.4e-4 off) says nothing.
    argv = ["gust", "twinjet", "--lateral", "--open-loop", "--gradient", "30", "--time", "2",
            "--quiet", "--out", str(tmp_path)]  # fmt: skip
    assert main(argv) == 0
    assert "time_step_note" not in open_results(tmp_path / "gust_response.nc").attrs
