"""Ctrl-C and SIGTERM: one line on stderr, exit 128 + the signal, no temporary file left."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from flexloads import interrupts
from flexloads.files import atomic_destination
from flexloads.results import write_netcdf

CONSOLE = [sys.executable, "-c", "from flexloads.console import run; run()"]


def _interrupt(argv, signum, delay, cwd):
    # Start the console script, signal it after `delay` s, give it 60 s to end.
    process = subprocess.Popen([*CONSOLE, *argv], cwd=cwd, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)  # fmt: skip
    time.sleep(delay)
    process.send_signal(signum)
    try:
        out, err = process.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        process.kill()
        raise
    return process.returncode, out, err


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
@pytest.mark.parametrize("delay", [0.25, 0.6, 1.5, 3.0])
def test_a_signal_at_any_point_gives_one_line_and_128_plus_its_number(signum, delay, tmp_path):
    # During the imports (0.25 s: numpy, scipy, xarray take a second), the model and trim,
    # the integration, the writing. (Before the interpreter has read flexloads.console, a
    # few tens of ms, Python's own handlers are in place.)
    status, out, err = _interrupt(["gust", "twinjet", "--time", "2", "--out", "results"],
                                  signum, delay, tmp_path)  # fmt: skip
    lines = err.strip().splitlines()
    if "time histories written to" in out:
        # The run finished before the signal came (0), or as the interpreter shut down,
        # when Python has put the default handlers back (-signum): the file is whole.
        assert status in (0, -signum) and not err, err
        return
    assert status == 128 + signum, err
    assert len(lines) == 1 and lines[0].startswith("flexloads: "), err
    assert "Traceback" not in err and "Exception ignored" not in err
    assert not list(tmp_path.rglob(".*.tmp"))


def test_sigterm_while_files_are_written_never_goes_unheard_nor_leaves_a_temporary(tmp_path):
    # A loop of netCDF writes, signalled at spread times: each signal lands somewhere in
    # the life of a temporary file (created, written, renamed, removed).
    script = (
        "import sys, numpy as np, xarray as xr\n"
        "from flexloads import interrupts\n"
        "from flexloads.results import write_netcdf\n"
        "interrupts.install()\n"
        "data = xr.Dataset({'a': ('t', np.zeros(20000))})\n"
        "print('ready', flush=True)\n"
        "try:\n"
        "    for i in range(200000):\n"
        "        write_netcdf(data, f'out/r{i % 3}.nc')\n"
        "except interrupts.Interrupted as exc:\n"
        "    print('flexloads: ' + interrupts.message(exc.signum), file=sys.stderr)\n"
        "    sys.exit(exc.code)\n"
    )
    rng = np.random.default_rng(9)
    for delay in rng.uniform(0.0, 0.05, 8):
        process = subprocess.Popen([sys.executable, "-c", script], cwd=tmp_path,
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                   text=True)  # fmt: skip
        assert process.stdout.readline().strip() == "ready"
        time.sleep(delay)
        process.send_signal(signal.SIGTERM)
        _, err = process.communicate(timeout=60)
        assert process.returncode == 128 + signal.SIGTERM, err
        assert err.strip() == "flexloads: stopped by SIGTERM", err
        assert not list((tmp_path / "out").glob(".*.tmp"))
        for path in (tmp_path / "out").glob("*.nc"):  # what is there is whole
            with xr.open_dataset(path) as data:
                assert data.sizes["t"] == 20000


class _DiesLoudly:
    # An object whose finalizer is where the signal lands (as xarray's file manager's did).
    def __del__(self):
        os.kill(os.getpid(), signal.SIGTERM)
        for _ in range(10000):  # the handler runs between two of these bytecodes
            pass


def test_a_signal_inside_a_finalizer_is_raised_after_it_not_dropped():
    restore = interrupts.install()
    try:
        with pytest.raises(interrupts.Interrupted) as caught:
            obj = _DiesLoudly()
            del obj
            deadline = time.monotonic() + 5.0
            while time.monotonic() < deadline:
                time.sleep(0.001)
        assert caught.value.code == 128 + signal.SIGTERM
    finally:
        restore()


@pytest.mark.parametrize("other_thread", [False, True])
def test_a_signal_as_the_temporary_file_is_made_leaves_none(tmp_path, monkeypatch, other_thread):
    # other_thread: a live thread that does not block the signal (as BLAS workers do) takes
    # the kernel's delivery; Python still runs the handler in the main thread. A signal mask
    # in the main thread alone left the temporary file behind then.
    import tempfile
    import threading

    made = []
    original = tempfile.mkstemp
    idle = threading.Event()
    worker = threading.Thread(target=idle.wait, daemon=True)
    if other_thread:
        worker.start()

    def mkstemp_then_signal(*args, **kwargs):
        handle, name = original(*args, **kwargs)
        made.append(name)
        os.kill(os.getpid(), signal.SIGTERM)  # before atomic_destination knows the name
        for _ in range(10000):
            pass
        return handle, name

    monkeypatch.setattr(tempfile, "mkstemp", mkstemp_then_signal)
    restore = interrupts.install()
    try:
        with pytest.raises(interrupts.Interrupted), atomic_destination(tmp_path / "r.nc"):
            raise AssertionError("the block ran: the signal was not raised on the way in")
    finally:
        restore()
        idle.set()
    assert made and not os.path.exists(made[0])
    assert not list(tmp_path.iterdir())


def test_netcdf_is_written_through_a_file_closed_on_return(tmp_path):
    # No file manager is left for the garbage collector: the file is complete and closed
    # when write_netcdf returns.
    import gc
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        write_netcdf(xr.Dataset({"a": ("t", np.arange(4.0))}), tmp_path / "r.nc")
        gc.collect()
    with xr.open_dataset(tmp_path / "r.nc") as data:
        assert data.a.values.tolist() == [0.0, 1.0, 2.0, 3.0]


def test_a_signal_inside_the_import_machinery_is_raised_after_it_not_dropped():
    # A weakref callback of importlib's module locks runs like a finalizer: an exception
    # raised there is printed as "Exception ignored" and dropped.
    restore = interrupts.install()
    try:
        frame = sys._getframe()
        code = compile("f()", "<frozen importlib._bootstrap>", "eval")
        seen = []

        def f():
            seen.append(interrupts._in_finalizer(sys._getframe()))

        eval(code, {"f": f})
        assert seen == [True] and not interrupts._in_finalizer(frame)
    finally:
        restore()
