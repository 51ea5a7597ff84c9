"""The flexloads command: tables, JSON documents and exit statuses."""

import json
import subprocess
import sys

import numpy as np
import pytest

from flexloads.cli import main


def _run(argv, capsys):
    status = main(argv)
    out, err = capsys.readouterr()
    return status, out, err


def test_modes_json_lists_rigid_body_modes_first_then_the_elastic_ones(capsys):
    status, out, _ = _run(["modes", "cantilever", "--count", "5", "--json"], capsys)
    assert status == 0
    modes = json.loads(out)["modes"]
    assert len(modes) == 11
    assert [m["index"] for m in modes] == list(range(1, 12))
    assert all(m["rigid"] and m["frequency_hz"] == 0.0 for m in modes[:6])
    elastic = [m["frequency_hz"] for m in modes[6:]]
    assert elastic == sorted(elastic) and elastic[0] > 0
    assert modes[6]["shape"] == "First W-B"


def test_clamped_component_modes_are_the_cantilever_ones(capsys):
    argv = ["modes", "cantilever", "--component", "wing", "--clamped", "--json", "--count", "2"]
    status, out, _ = _run(argv, capsys)
    assert status == 0
    document = json.loads(out)
    assert document["clamped"] == "wing"
    first = document["modes"][0]
    # 1.8751² √(EI/m) / (2π L²) for the bundled cantilever.
    expected = 1.87510407**2 * np.sqrt(2.0e6 / 30.0) / (2 * np.pi * 36.0)
    assert first["frequency_hz"] == pytest.approx(expected, rel=1e-4)
    assert first["shape"] == "First W-B"


def test_modes_table_has_a_row_per_mode(capsys):
    status, out, _ = _run(["modes", "cantilever", "--count", "3"], capsys)
    assert status == 0
    rows = [line for line in out.splitlines() if line.strip()[:1].isdigit()]
    assert len(rows) == 9 and "First W-B" in rows[6]


def test_no_sub_command_runs_the_main_job(capsys, monkeypatch):
    # The main job is `flexloads run` on the bundled study (~15 s: tests/test_readme.py runs
    # it for real); here only that bare `flexloads` is that command.
    import flexloads.cli.run_commands as run_commands

    seen = []
    monkeypatch.setattr(run_commands, "_run", lambda args: seen.append(args) or 0)
    status, _, _ = _run([], capsys)
    assert status == 0 and len(seen) == 1
    assert (seen[0].command, seen[0].study, seen[0].out, seen[0].time) == ("run", None, ".", None)


def test_mass_json_gives_mass_cg_and_inertia(capsys):
    status, out, _ = _run(["mass", "cantilever", "--json"], capsys)
    assert status == 0
    document = json.loads(out)
    assert document["mass"] == pytest.approx(180.0)
    assert document["cg"] == pytest.approx([0.0, 3.0, 0.0])
    assert set(document["inertia"]) == {"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"}
    # 60 equal lumped masses over 6 m: m L²/12 (1 − 1/60²) about the c.g.
    assert document["inertia"]["Ixx"] == pytest.approx(180.0 * 36.0 / 12.0 * (1 - 1 / 3600))


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["modes", "cantilever", "--clamped"], "--clamped"),
        (["modes", "cantilever", "--component", "wing"], "--component"),
        (["modes", "cantilever", "--component", "tail", "--clamped"], "no component 'tail'"),
        (["modes", "cantilever", "--count", "0"], "--count"),
        (["modes", "cantilever", "--count", "many"], "--count"),
        (["frobnicate"], "invalid choice"),
    ],
)
def test_bad_command_line_gets_one_line_and_status_2(argv, needle, capsys):
    with pytest.raises(SystemExit) as exit_info:
        status = main(argv)
        raise SystemExit(status)
    _, err = capsys.readouterr()
    assert exit_info.value.code == 2
    assert len(err.strip().splitlines()) == 1 and needle in err


def test_installed_command_runs_end_to_end():
    result = subprocess.run(
        [sys.executable, "-m", "flexloads.cli", "mass", "cantilever", "--json"],
        capture_output=True, text=True, check=False, timeout=120,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["mass"] == pytest.approx(180.0)
