"""Interrupted runs: SIGKILL, then resume; Ctrl-C on a local cluster; nothing lost, nothing twice.

A subprocess runs `run_tasks` over the twin-jet gust tasks of `envelope_tasks`, each call
leaving a file in a log folder (so that calls are counted across processes) and pausing a
little (so that the signal lands mid-run). After the signal every chunk file left must be
complete, a resumed run must call exactly the tasks without one, and its Datasets must be
identical to an uninterrupted run's.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import envelope_tasks as et
import psutil
import pytest
import xarray as xr
from dask_cluster import worker_environment

from flexloads.cli import main
from flexloads.envelope.execution import MANIFEST, run_tasks
from flexloads.results import open_results

COUNT = 5
TASKS = et.tasks(COUNT)
# The script a test runs: run_tasks as the command line runs it (flexloads.interrupts
# installed, one line and 128 + the signal's number on Ctrl-C or SIGTERM).
SCRIPT = """
import sys
from flexloads import interrupts
from flexloads.envelope.execution import format_progress, run_tasks
import envelope_tasks as et

if __name__ == "__main__":
    folder, log, workers = sys.argv[1], sys.argv[2], int(sys.argv[3]) or None
    restore = interrupts.install()
    try:
        run_tasks(et.tasks({count}, log=log, pause_s={pause}), et.run_gust_task, folder,
                  identity=et.IDENTITY, workers=workers,
                  progress=lambda p: print(format_progress(p), file=sys.stderr, flush=True))
    except interrupts.Interrupted as exc:
        print(f"flexloads: {{interrupts.message(exc.signum)}}", file=sys.stderr)
        sys.exit(128 + exc.signum)
    finally:
        restore()
"""
WAIT_S = 120.0  # s at most for a subprocess on a loaded machine (a hang fails the test)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The Datasets of an uninterrupted run in this process."""
    return run_tasks(TASKS, et.run_gust_task, tmp_path_factory.mktemp("reference"),
                     identity=et.IDENTITY)  # fmt: skip


def _start(tmp_path: Path, workers: int, pause_s: float) -> tuple[subprocess.Popen, Path, Path]:
    script = tmp_path / "sweep.py"
    script.write_text(SCRIPT.format(count=COUNT, pause=pause_s), encoding="utf-8")
    folder, log = tmp_path / "run", tmp_path / "log"
    log.mkdir()
    process = subprocess.Popen([sys.executable, str(script), str(folder), str(log), str(workers)],
                               cwd=tmp_path, env=worker_environment(), stderr=subprocess.PIPE,
                               text=True, start_new_session=True)  # fmt: skip
    return process, folder, log


def _calls(log: Path) -> list[str]:
    return sorted(p.name.split(".", 1)[0] for p in log.iterdir())


def _chunks(folder: Path) -> list[str]:
    return sorted(p.stem for p in folder.glob("*.nc"))


def _resume_and_check(folder: Path, reference: list[xr.Dataset], tmp_path: Path) -> None:
    # Every chunk left is complete (the resume takes it), the others are run once each.
    left = _chunks(folder)
    log = tmp_path / "resume_log"
    log.mkdir()
    found = run_tasks(et.tasks(COUNT, log=str(log)), et.run_gust_task, folder,
                      identity=et.IDENTITY, resume=True)  # fmt: skip
    assert _calls(log) == sorted(set(t.key for t in TASKS) - set(left))
    for a, b in zip(reference, found, strict=True):
        xr.testing.assert_identical(a, b)
    xr.testing.assert_identical(et.envelope(reference), et.envelope(found))
    # every case exactly once in the merged result
    cases = [str(c) for d in found for c in d["case"].values]
    assert len(cases) == len(set(cases)) == sum(t.n_cases for t in TASKS)


def test_sigkill_mid_run_then_resume_gives_every_case_once_and_the_same(reference, tmp_path):
    process, folder, log = _start(tmp_path, workers=0, pause_s=0.3)
    try:
        deadline = time.monotonic() + WAIT_S
        while len(_chunks(folder)) < 2:  # two tasks written, the third under way
            assert process.poll() is None and time.monotonic() < deadline, "run ended early"
            time.sleep(0.02)
        process.kill()  # SIGKILL: no handler, no cleanup
        process.wait(timeout=WAIT_S)
    finally:
        if process.poll() is None:
            process.kill()
        assert process.stderr is not None
        process.stderr.close()
    killed_at = _chunks(folder)
    assert 2 <= len(killed_at) < COUNT and (folder / MANIFEST).exists()
    assert set(killed_at) <= set(_calls(log))  # each chunk file is of a finished call
    _resume_and_check(folder, reference, tmp_path)


def test_ctrl_c_on_a_local_cluster_shuts_it_down_and_leaves_complete_chunks(reference, tmp_path):
    # A terminal's Ctrl-C: SIGINT to the whole process group, the worker included (one:
    # each worker costs a second or more of start-up; the two-worker runs are in
    # tests/test_envelope_dask.py).
    process, folder, _ = _start(tmp_path, workers=1, pause_s=0.5)
    seen = []
    children: set[int] = set()
    try:
        assert process.stderr is not None
        for line in process.stderr:
            seen.append(line)
            if line.startswith("cases ") and not line.startswith("cases 0/"):
                children = {p.pid for p in psutil.Process(process.pid).children(recursive=True)}
                os.killpg(process.pid, signal.SIGINT)
                break
        else:
            pytest.fail(f"no progress after the first task: {''.join(seen)}")
        # The rest through the same reader (communicate() would lose what it buffered).
        err = process.stderr.read()
        process.communicate(timeout=WAIT_S)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == 128 + signal.SIGINT, err
    assert err.splitlines() == ["flexloads: interrupted (SIGINT)"], err  # no worker traceback
    assert len(children) >= 2  # the worker and multiprocessing's resource tracker
    deadline = time.monotonic() + 10.0
    while any(psutil.pid_exists(p) and psutil.Process(p).status() != psutil.STATUS_ZOMBIE
              for p in children) and time.monotonic() < deadline:  # fmt: skip
        time.sleep(0.1)
    alive = [p for p in children if psutil.pid_exists(p)]
    assert not [p for p in alive if psutil.Process(p).status() != psutil.STATUS_ZOMBIE]
    assert not list(folder.glob(".*.tmp"))
    assert 1 <= len(_chunks(folder)) < COUNT
    _resume_and_check(folder, reference, tmp_path)


def test_the_command_line_resumes_a_killed_envelope_run(tmp_path, capsys):
    # flexloads envelope SIGKILLed after its first chunk, then --resume: the chunk kept as
    # it was, the other task run, the envelope file of an uninterrupted run.
    study = tmp_path / "small.toml"
    study.write_text(et.CLI_STUDY, encoding="utf-8")
    out = tmp_path / "out"
    chunks = out / "small.chunks"
    argv = [sys.executable, "-c", "from flexloads.console import run; run()", "envelope",
            str(study), "--out", str(out)]  # fmt: skip
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)  # fmt: skip
    try:
        deadline = time.monotonic() + WAIT_S
        while not list(chunks.glob("*.nc")):
            assert process.poll() is None and time.monotonic() < deadline, "run ended early"
            time.sleep(0.02)
        process.kill()
        process.wait(timeout=WAIT_S)
    finally:
        if process.poll() is None:
            process.kill()
    kept = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in chunks.glob("*.nc")}
    assert len(kept) == 1 and not (out / "small.nc").exists()
    capsys.readouterr()
    assert main(["envelope", str(study), "--out", str(out), "--resume"]) == 0
    err = capsys.readouterr().err
    assert "envelope: cases 2/4 (50 %), 2 resumed" in err.splitlines()[0], err
    for name, stamp in kept.items():  # not written again
        path = chunks / name
        assert (path.stat().st_ino, path.stat().st_mtime_ns) == stamp
    assert len(list(chunks.glob("*.nc"))) == 2
    xr.testing.assert_identical(et.cli_reference(),
                                et.comparable(open_results(out / "small.nc")))  # fmt: skip
    # Another study in the same folder: --resume refuses it in one line, exit status 2.
    study.write_text(et.CLI_STUDY.replace("[30.0]", "[40.0]"), encoding="utf-8")
    assert main(["envelope", str(study), "--out", str(out), "--resume"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == [f"flexloads: {chunks / MANIFEST}: run: cannot resume: the folder holds "
                   "chunks of another run (the study, a model or the cases differ); use "
                   "another folder or leave out --resume"], err  # fmt: skip
