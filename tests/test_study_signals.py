"""`flexloads run` stopped between cases: no partial results file, and a re-run completes.

The study's results file is written once, atomically, after the last case
(`flexloads.files`): a signal after the first case's progress line must leave neither it
nor its temporary, and end with one line and 128 + the signal's number.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from pydantic import BaseModel, field_serializer

from flexloads import interrupts

CONSOLE = [sys.executable, "-c", "from flexloads.console import run; run()"]
# Two e.a positions: the second case needs a trim of its own, so that the signal sent at
# the first case's "done" line arrives while the second is being computed.
STUDY = """
name = "stopped"
model = "twinjet"

[[case]]
name = "first"
kind = "gust"
ea_offset = -0.03
time = 0.2
dt = 0.01

[[case]]
name = "second"
kind = "gust"
ea_offset = 0.03
time = 0.2
dt = 0.01
"""


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_between_cases_leaves_no_results_file_and_a_rerun_completes(
    signum: int, tmp_path: Path
) -> None:
    study = tmp_path / "study.toml"
    study.write_text(STUDY, encoding="utf-8")
    out = tmp_path / "results"
    argv = [*CONSOLE, "run", str(study), "--out", str(out)]
    process = subprocess.Popen(argv, cwd=tmp_path, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)  # fmt: skip
    watchdog = threading.Timer(120.0, process.kill)  # a hung run fails, never blocks
    watchdog.start()
    try:
        seen = []
        assert process.stderr is not None
        for line in process.stderr:
            seen.append(line)
            if line.startswith("[1/2] first: done"):
                process.send_signal(signum)
                break
        else:
            pytest.fail(f"no progress line of the first case: {''.join(seen)}")
        # The rest through the same reader: communicate() reads the pipe beneath it and
        # would lose what the line iteration above had buffered (half a line).
        err = process.stderr.read()
        rest = process.stdout.read() if process.stdout is not None else ""
        process.wait(timeout=120)
    finally:
        watchdog.cancel()
    assert process.returncode == 128 + signum, err
    after = [line for line in err.splitlines() if not line.startswith("[")]
    assert len(after) == 1 and after[0].startswith("flexloads: "), err
    assert "Traceback" not in err and "results written" not in rest
    assert not list(tmp_path.rglob("*.nc")) and not list(tmp_path.rglob("*.tmp"))
    # Nothing half-done blocks the next run: it completes and writes the whole file.
    again = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stderr
    assert [p.name for p in out.iterdir()] == ["stopped.nc"]
    assert "[2/2] second: done" in again.stderr


class _Signalled(BaseModel):
    value: float = 1.0

    @field_serializer("value")
    def _signal_while_serializing(self, value: float) -> float:
        os.kill(os.getpid(), signal.SIGTERM)  # the handler runs inside pydantic's callback
        return value


def test_a_signal_inside_a_pydantic_callback_still_stops_the_run() -> None:
    # Raised there, `Interrupted` would come out as a PydanticSerializationError (the
    # study's e.a variant dumps the model: a run stopped there exited 1 with a traceback);
    # the handler waits until pydantic has returned, then raises it.
    restore = interrupts.install()
    try:
        with pytest.raises(interrupts.Interrupted) as stopped:
            dumped = _Signalled().model_dump()
            assert dumped == {"value": 1.0}
            deadline = time.monotonic() + 5.0
            while time.monotonic() < deadline:  # the retry comes within milliseconds
                time.sleep(0.001)
        assert stopped.value.signum == signal.SIGTERM
    finally:
        restore()
