"""Every case of an envelope study has its own name: the names are how `histories` asks for
a case and how ``envelope_case`` and ``hull_case`` report one, so two gradients that would
give one name are refused (one line naming the file, the field and both values, exit 2)."""

from __future__ import annotations

from pathlib import Path

import pytest

from flexloads.cli import main
from flexloads.study.envelope_study import envelope_tasks, load_envelope_study

STUDY = """
model = "twinjet"
stations = ["right_wing@root"]
[gusts]
gradients = {gradients}
[[flight_point]]
name = "p"
altitude = 7620.0
vc = 250.0
"""


def _study(tmp_path: Path, gradients: str) -> Path:
    path = tmp_path / "names.toml"
    path.write_text(STUDY.format(gradients=gradients), encoding="utf-8")
    return path


def _refusal(path: Path, capsys: pytest.CaptureFixture[str]) -> str:
    assert main(["envelope", str(path), "--out", str(path.parent / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert not (path.parent / "out" / "names.nc").exists()
    return err


def test_a_gradient_typed_twice_within_a_micrometre_is_refused(tmp_path, capsys) -> None:
    # 50 and 50.0000001 m: both named model_p_VC_H50_down by gust_name's 6 digits
    err = _refusal(_study(tmp_path, "[9.0, 50.0, 50.0000001]"), capsys)
    assert str(tmp_path / "names.toml") in err and "gusts.gradients" in err
    assert "50.0" in err and "50.0000001" in err, err  # both values, every digit typed


def test_gradients_that_share_their_names_six_digits_are_refused(tmp_path, capsys) -> None:
    # 2e-5 m apart (not one gust by the 1e-6 m rule) yet both H50p0001: still ambiguous
    err = _refusal(_study(tmp_path, "[50.0001, 50.00012]"), capsys)
    assert "gusts.gradients" in err and "50.0001" in err and "50.00012" in err, err
    assert "model_p_VC_H50p0001_up" in err, err


def test_distinct_gradients_give_distinct_stable_names(tmp_path) -> None:
    # 12.5 and 12.5001 m are 1e-4 m apart and differ within 6 digits: two cases, two names
    study = load_envelope_study(_study(tmp_path, "[12.5, 12.5001, 107.0]"))
    names = [c.name for task in envelope_tasks(study) for c in task.cases]
    assert len(names) == 6 and len(set(names)) == 6, names
    assert "model_p_VC_H12p5_up" in names and "model_p_VC_H12p5_down" in names
    assert "model_p_VC_H12p5001_up" in names and "model_p_VC_H107_down" in names
    # stable: the same study gives the same names
    again = [c.name for task in envelope_tasks(load_envelope_study(tmp_path / "names.toml"))
             for c in task.cases]  # fmt: skip
    assert again == names
