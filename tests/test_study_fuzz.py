"""Mutated study files: a valid study, or one line naming the file and the field, exit 2.

Random edits of a valid study file (values of any type, deleted keys, unknown keys, cases
copied under the same name) are read by `flexloads.study.load_study` and by
`flexloads run`: never a traceback, and the file itself is never run here (each would
take seconds) — only the validation that `flexloads run` does before any work.
"""

from __future__ import annotations

import copy
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flexloads.cli import main
from flexloads.model import ModelError
from flexloads.model.writing import to_toml
from flexloads.study import load_study

VALID_STUDY: dict[str, Any] = {
    "name": "fuzzed",
    "description": "every kind of case",
    "model": "twinjet",
    "flight": {"airspeed": 250.0, "altitude": 7620.0},
    "case": [
        {"name": "gust_fwd", "kind": "gust", "ea_offset": -0.03, "method": "paper",
         "time": 1.0, "dt": 0.01, "gust": {"amplitude": 5.0, "gradient": 30.0},
         "controller": {"lqr": True, "q_rigid": 1.0, "r": [1e5, 1e5, 1e5, 1e6]}},
        {"name": "cs25", "kind": "gust", "airspeed": 240.0, "altitude": 6000.0,
         "gust": {"cs25": True, "gradient": 60.0, "fg": 0.8, "direction": "vertical"}},
        {"name": "turb", "kind": "turbulence", "turbulence": {"intensity": 20.0},
         "stations": ["right_wing@root", "fin:1.6"]},
        {"name": "trim_aft", "kind": "trim", "ea_offset": 0.03,
         "stations": ["right_wing@root"]},
    ],
}  # fmt: skip

# Values a mutation writes: every TOML type, out-of-range and non-finite numbers, and the
# words a study file uses, so that mutations also land on other valid settings.
WORDS = ["twinjet", "wing", "cantilever", "gust", "trim", "turbulence", "flutter", "paper",
         "direct", "nonlinear", "lateral", "vertical", "right_wing@root", "fin:1.6",
         "right_wing@tip", "gust_fwd", "a\nb", ""]  # fmt: skip
VALUES = st.one_of(
    st.booleans(),
    st.integers(-(10**20), 10**20),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.03, 0.005, 1e-9, 30.0, 250.0, 1e30]),
    st.sampled_from(WORDS),
    st.text(max_size=8),
    st.lists(st.floats(-1e7, 1e7), max_size=5),
    st.lists(st.sampled_from(WORDS), max_size=3),
    st.dictionaries(st.sampled_from(["amplitude", "lqr", "x"]), st.integers(0, 3), max_size=2),
)


def _places(node: Any, out: list[tuple[Any, Any]]) -> list[tuple[Any, Any]]:
    # Every (container, key or index) of the document, tables and arrays alike.
    items = node.items() if isinstance(node, dict) else enumerate(node)
    for key, value in items:
        out.append((node, key))
        if isinstance(value, dict | list):
            _places(value, out)
    return out


def _mutate(document: dict[str, Any], draw: Any) -> None:
    places = _places(document, [])
    container, key = draw(st.sampled_from(places), label="place")
    action = draw(st.sampled_from(["set", "delete", "add", "copy case"]), label="action")
    if action == "set":
        container[key] = draw(VALUES, label="value")
    elif action == "delete":
        del container[key]
    elif action == "add" and isinstance(container, dict):
        container[draw(st.sampled_from(["extra", "kind", "stations", "gust", "dt"]))] = draw(
            VALUES, label="added"
        )
    elif action == "copy case" and isinstance(document.get("case"), list) and document["case"]:
        document["case"].append(copy.deepcopy(draw(st.sampled_from(document["case"]))))


def _check(text: str, capsys: pytest.CaptureFixture[str]) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mutated.toml"
        path.write_text(text, encoding="utf-8")
        try:
            study = load_study(path)
        except ModelError as exc:
            line = str(exc)
            assert "\n" not in line, f"{line!r} from\n{text}"
            assert line.startswith(f"{path}: "), f"{line!r} from\n{text}"
            assert exc.field or "TOML" in exc.problem, f"no field in {line!r} from\n{text}"
            status = main(["run", str(path), "--out", str(Path(folder) / "out")])
            err = capsys.readouterr().err
            assert status == 2, f"exit {status}: {err!r} from\n{text}"
            assert err.count("\n") == 1 and err.startswith(f"flexloads: {path}: "), err
            assert not (Path(folder) / "out").exists() or not any((Path(folder) / "out").iterdir())
            return
        # Valid: what run_study reads is there and consistent.
        assert study.cases and all(c.name in study.stations for c in study.cases), text
        assert all(study.stations[c.name] for c in study.cases), f"no stations in\n{text}"
        for case in study.cases:
            assert all(math.isfinite(v) for v in study.condition(case)), text


def test_the_valid_study_is_valid(capsys: pytest.CaptureFixture[str]) -> None:
    text = to_toml(VALID_STUDY)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "valid.toml"
        path.write_text(text, encoding="utf-8")
        assert [c.kind for c in load_study(path).cases] == ["gust", "gust", "turbulence", "trim"]
    _check(text, capsys)


@settings(
    max_examples=120,
    deadline=5000,
    # In CI the same examples every run (reproducible); locally a fresh draw each run.
    derandomize=bool(os.environ.get("CI")),
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(data=st.data())
def test_mutated_study_is_valid_or_one_line_naming_file_and_field(
    data: st.DataObject, capsys: pytest.CaptureFixture[str]
) -> None:
    document = copy.deepcopy(VALID_STUDY)
    for _ in range(data.draw(st.integers(1, 3), label="mutations")):
        _mutate(document, data.draw)
    _check(to_toml(document), capsys)
