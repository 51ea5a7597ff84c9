"""`flexloads envelope --out DIR` checks the paths it will write before any task runs:
``DIR/<name>.chunks`` a file, ``DIR/<name>.nc`` or the default report ``DIR/<name>.html``
a folder are refused in one line naming the path and the problem, exit 2, and the sweep
(`run_tasks`) is never started. And the example of docs/command-line.md ("`flexloads
envelope`") runs as written and gives the numbers the page quotes."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from flexloads.cli import envelope_commands, main
from flexloads.results import open_results

DOCS = Path(__file__).resolve().parents[1] / "docs" / "command-line.md"

STUDY = """
name = "paths"
model = "twinjet"
stations = ["right_wing@root"]
[gusts]
gradients = [9.0]
[[flight_point]]
name = "p"
altitude = 7620.0
vc = 250.0
"""


class SweepStarted(BaseException):
    """Raised by the stand-in for run_tasks (a BaseException: the CLI does not catch it)."""


@pytest.fixture
def sweep(monkeypatch: pytest.MonkeyPatch) -> list[Path]:
    started: list[Path] = []

    def run_tasks(tasks, run, chunks, **kwargs):  # the sweep's entry, recorded, never run
        started.append(Path(chunks))
        raise SweepStarted

    monkeypatch.setattr(envelope_commands, "run_tasks", run_tasks)
    return started


def _study(tmp_path: Path) -> Path:
    path = tmp_path / "paths.toml"
    path.write_text(STUDY, encoding="utf-8")
    return path


def _refused(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def test_clean_paths_reach_the_sweep(tmp_path, sweep) -> None:
    # the control: the stand-in is where the command starts its work
    with pytest.raises(SweepStarted):
        main(["envelope", str(_study(tmp_path)), "--out", str(tmp_path / "out"), "--report"])
    assert sweep == [tmp_path / "out" / "paths.chunks"]


def test_a_file_where_the_chunks_folder_goes_is_refused_up_front(tmp_path, sweep, capsys) -> None:
    chunks = tmp_path / "out" / "paths.chunks"
    chunks.parent.mkdir()
    chunks.write_text("not a folder", encoding="utf-8")
    err = _refused(["envelope", str(_study(tmp_path)), "--out", str(tmp_path / "out")], capsys)
    assert f"{chunks} is a file, not a folder" in err and "--out" in err, err
    assert "manifest.json" not in err and "File exists" not in err, err
    assert sweep == [] and chunks.read_text(encoding="utf-8") == "not a folder"


@pytest.mark.parametrize("suffix", [".nc", ".html"])
def test_a_folder_where_a_result_file_goes_is_refused_up_front(tmp_path, sweep, capsys,
                                                              suffix) -> None:  # fmt: skip
    target = tmp_path / "out" / f"paths{suffix}"
    target.mkdir(parents=True)
    err = _refused(["envelope", str(_study(tmp_path)), "--out", str(tmp_path / "out"),
                    "--report"], capsys)  # fmt: skip
    assert f"{target} is a folder" in err and "--out" in err, err
    assert sweep == [] and target.is_dir()


def test_the_command_line_pages_example_runs_as_written(tmp_path) -> None:
    text = DOCS.read_text(encoding="utf-8")
    section = text[text.index("## `flexloads envelope`") :]
    section = section[: section.index("\n## ", 1)]
    (block,) = re.findall(r"^```bash\n(.*?)^```", section, flags=re.DOTALL | re.MULTILINE)
    assert shutil.which("flexloads"), "the console script is installed with the package"
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    done = subprocess.run(["bash", "-e", "-c", block], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300)  # fmt: skip
    assert done.returncode == 0, done.stderr
    out = tmp_path / "out"
    assert (out / "small.html").is_file() and (out / "small.chunks" / "manifest.json").is_file()
    assert "envelope: cases 4/4 (100 %), 4 resumed" in done.stderr, done.stderr
    # the numbers the page quotes, from the file
    envelope = open_results(out / "small.nc")
    loads = [str(v) for v in envelope["load"].values]
    high, low = envelope["envelope_load"].values[0, loads.index("bending")]
    assert f"{low:.6g}" == "-307953" and f"{high:.6g}" == "163365"
    assert [str(c) for c in envelope["envelope_case"].values[0, loads.index("bending")]] == [
        "model_cruise_VC_H60_up", "model_cruise_VC_H60_down"]  # fmt: skip
    assert int(np.sum(envelope["hull_noise"].values)) == 3
    assert "−307953 N m (`model_cruise_VC_H60_down`) to 163365 N m" in section.replace("\n", " ")
