"""What a command shows while it works (flexloads.cli.progress), on a terminal and off one.

Off a terminal (pipes: what scripts and the other tests see) `flexloads run` prints one
plain line per case stage and today's table, byte for byte; on a terminal (a pseudo-
terminal here) a live display, erased at the end, then a rich table; an interrupt still
ends with exactly one line and 128 + the signal. The library logs and never configures
logging: only the CLI adds a handler, for the length of a command.
"""

from __future__ import annotations

import io
import logging
import os
import pty
import re
import select
import signal
import sys
import time
from pathlib import Path

import pytest

import flexloads
from flexloads.cli import main
from flexloads.cli.progress import Display, level_of, time_left

SRC = Path(flexloads.__file__).parent
CONSOLE = [sys.executable, "-c", "from flexloads.console import run; run()"]
ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")
# Two e.a positions: the second case needs its own trim, so a signal sent when the first
# is done arrives while the second is computed.
TWO_TRIMS = """
name = "two"
model = "twinjet"

[[case]]
name = "first"
kind = "gust"
ea_offset = -0.03
time = 0.05
dt = 0.01

[[case]]
name = "second"
kind = "gust"
ea_offset = 0.03
time = 0.05
dt = 0.01
"""
WING_FLUTTER = ["flutter", "wing", "--component", "wing", "--clamped", "--altitude", "0",
                "--speeds", "5:300:8"]  # fmt: skip


def _in_a_terminal(argv, cwd, signal_after=None, signum=signal.SIGINT, timeout=120.0):
    # The console script on a pseudo-terminal (stdout and stderr both): all it wrote, and
    # its exit status; with `signal_after`, `signum` once that text has appeared.
    pid, fd = pty.fork()
    if pid == 0:  # the child: never returns
        os.chdir(cwd)
        os.environ.update(COLUMNS="100", LINES="40", TERM="xterm")
        os.execv(sys.executable, [*CONSOLE, *argv])
    output, sent, deadline = b"", False, time.monotonic() + timeout
    while time.monotonic() < deadline:
        ready, _, _ = select.select([fd], [], [], 1.0)
        if not ready:
            continue
        try:
            chunk = os.read(fd, 65536)
        except OSError:  # the child has closed the terminal
            break
        if not chunk:
            break
        output += chunk
        if signal_after is not None and not sent and signal_after.encode() in output:
            os.kill(pid, signum)
            sent = True
    else:
        os.kill(pid, signal.SIGKILL)
    _, status = os.waitpid(pid, 0)
    os.close(fd)
    return os.waitstatus_to_exitcode(status), output.decode("utf-8", "replace")


def _screen_lines(text):
    # What stays on the screen, by a small terminal: text overwrites from the cursor,
    # CR goes to the line's start, LF to the next line, ESC[nA up n lines, ESC[2K erases
    # the line; other escapes (colours, cursor shown or hidden) draw nothing.
    screen, row, col = [[]], 0, 0
    for token in re.findall(r"\x1b\[[0-9;?]*[A-Za-z]|\r|\n|[^\x1b\r\n]+|\x1b", text):
        if token == "\r":
            col = 0
        elif token == "\n":
            row, col = row + 1, 0
            if row == len(screen):
                screen.append([])
        elif token.startswith("\x1b["):
            if token.endswith("A"):
                row = max(0, row - int(token[2:-1] or 1))
            elif token == "\x1b[2K":
                screen[row] = []
        elif token != "\x1b":
            line = screen[row]
            line[col : col + len(token)] = list(token)
            col += len(token)
    lines = ["".join(line).rstrip() for line in screen]
    return [line for line in lines if line.strip()]


def test_time_left_waits_for_finished_work_then_extrapolates_its_rate() -> None:
    assert time_left(5.0, 0, 6) is None  # nothing finished: no rate yet
    assert time_left(0.2, 1, 6) is None  # under a second of work: says little
    assert time_left(12.0, 2, 6) == pytest.approx(24.0)  # 6 s a case, 4 cases left
    assert time_left(30.0, 6, 6) == 0.0


def test_quiet_verbose_and_log_level_choose_the_level() -> None:
    assert level_of(False, 0, None) == logging.WARNING
    assert level_of(False, 1, None) == logging.INFO
    assert level_of(False, 3, None) == logging.DEBUG
    assert level_of(True, 0, None) == logging.ERROR
    assert level_of(False, 0, "debug") == logging.DEBUG


def test_off_a_terminal_plain_lines_and_the_records_asked_for() -> None:
    library = logging.getLogger("flexloads.somewhere")
    stream = io.StringIO()
    with Display(logging.INFO, stream=stream, terminal=False) as display:
        display.case_stage(1, 2, "first", "trim")
        display.stage_on_terminal(1, 2, "first", "linearize")  # not a terminal: nothing
        library.info("a stage starts", extra={"progress": (1, 4)})
        library.debug("below the level")
    assert re.fullmatch(r"\[1/2\] first: trim \(\d+\.\d s\)\n"
                        r"flexloads\.somewhere: a stage starts\n", stream.getvalue())  # fmt: skip
    quiet = io.StringIO()
    with Display(logging.ERROR, stream=quiet, terminal=False) as display:
        display.case_stage(1, 2, "first", "trim")
        library.warning("not an error")
        library.error("an error")
    assert quiet.getvalue() == "flexloads.somewhere: an error\n"
    # The handler lived only as long as the display: the library is left unconfigured.
    assert logging.getLogger("flexloads").handlers == []


def test_on_a_terminal_a_live_bar_with_the_time_left_once_work_is_done() -> None:
    stream = io.StringIO()
    with Display(logging.WARNING, stream=stream, terminal=True) as display:
        display.stage_on_terminal(1, 1, "level", "trim")  # a terminal: drawn
        assert display.live and "[1/1] level: trim" in ANSI.sub("", stream.getvalue())
        display.stage_on_terminal(1, 1, "level", "done")
        assert not display.live
        display.step("sweep", "airspeed 1 of 4", 0, 4)
        assert display.live
        time.sleep(1.1)
        display.step("sweep", "airspeed 3 of 4", 2, 4)
        display._progress.refresh()  # draw now, not at the next refresh tick
        drawn = ANSI.sub("", stream.getvalue())
        assert "airspeed 3 of 4" in drawn and re.search(r"~0:0[1-2] left", drawn), drawn
        display.step("sweep", "done", 4, 4)  # every bar complete: the display stops
        assert not display.live
    # The bars erased: only the finished case's line is left on the screen.
    screen = _screen_lines(stream.getvalue())
    assert len(screen) == 1 and re.fullmatch(r"\[1/1\] level: done \(\d+\.\d s\)", screen[0])


def test_the_library_never_configures_logging() -> None:
    # Library etiquette: loggers named flexloads.<module>, no handler, no basicConfig;
    # only the command line (flexloads.cli) shows records.
    offenders = []
    for path in SRC.rglob("*.py"):
        if path.parent.name == "cli":
            continue
        text = path.read_text(encoding="utf-8")
        if re.search(r"basicConfig|addHandler|StreamHandler|getLogger\(\s*\)", text):
            offenders.append(str(path.relative_to(SRC)))
        for name in re.findall(r"getLogger\(([^)]*)\)", text):
            if name.strip() != "__name__":
                offenders.append(f"{path.relative_to(SRC)}: getLogger({name})")
    assert offenders == []
    assert logging.getLogger("flexloads").handlers == []


def test_verbose_shows_the_library_stages_and_quiet_shows_nothing(capsys) -> None:
    assert main(WING_FLUTTER) == 0
    plain = capsys.readouterr()
    assert plain.err == "" and "flutter" in plain.out
    assert main([*WING_FLUTTER, "-v"]) == 0
    verbose = capsys.readouterr()
    assert "flexloads.stability.flutter: stability sweep: 8 airspeeds" in verbose.err
    assert verbose.out == plain.out  # the records go to stderr, the table is untouched
    assert main([*WING_FLUTTER, "--quiet"]) == 0
    assert capsys.readouterr() == ("", "")
    assert main([*WING_FLUTTER, "--log-level", "debug"]) == 0
    assert "stability sweep: done" in capsys.readouterr().err


def test_a_terminal_gets_a_live_display_then_a_rich_table(tmp_path) -> None:
    study = tmp_path / "one.toml"
    study.write_text('name = "one"\nmodel = "twinjet"\n[[case]]\nname = "level"\nkind = "trim"\n',
                     encoding="utf-8")  # fmt: skip
    status, text = _in_a_terminal(["run", str(study), "--out", "out"], tmp_path)
    assert status == 0, text
    screen = _screen_lines(text)
    assert any(re.fullmatch(r"\[1/1\] level: done \(\d+\.\d s\)", line) for line in screen)
    assert "┃" in text and "level" in text  # rich's table
    assert screen[-1] == f"results written to {Path('out') / 'one.nc'}", screen
    assert "Traceback" not in text and (tmp_path / "out" / "one.nc").is_file()


@pytest.mark.parametrize(
    ("signum", "line"),
    [(signal.SIGINT, "interrupted (SIGINT)"), (signal.SIGTERM, "stopped by SIGTERM")],
)
def test_an_interrupt_on_a_terminal_ends_with_its_one_line(signum, line, tmp_path) -> None:
    study = tmp_path / "two.toml"
    study.write_text(TWO_TRIMS, encoding="utf-8")
    status, text = _in_a_terminal(["run", str(study), "--out", "out"], tmp_path,
                                  signal_after="[1/2] first: done", signum=signum)  # fmt: skip
    assert status == 128 + signum, text
    screen = _screen_lines(text)
    # The live display erased, its one line last and whole, nothing after it.
    assert screen[-1] == f"flexloads: {line}", screen[-3:]
    assert sum("flexloads:" in line for line in screen) == 1
    assert "Traceback" not in text and "results written" not in text
    assert not list(tmp_path.rglob("*.nc")) and not list(tmp_path.rglob("*.tmp"))


def test_the_plain_summary_table_keeps_its_columns_byte_for_byte(capsys) -> None:
    # Scripts parse it: the form flexloads 0.1 printed, a value a case lacks as '-'.
    from flexloads.cli.run_commands import _plain_table

    nan = float("nan")
    rows = [{"case": "ea_fwd_literal", "kind": "gust", "pitch_deg": 0.55012,
             "elevator_deg": 1.54987, "throttle": 0.76401, "wing_root_bending_Nm": 77619.123,
             "tip_deflection_m": 0.009021},
            {"case": "level", "kind": "trim", "pitch_deg": -0.1234, "elevator_deg": 2.0,
             "throttle": 1.0, "wing_root_bending_Nm": 151738.4,
             "tip_deflection_m": nan}]  # fmt: skip
    _plain_table(rows)
    assert capsys.readouterr().out == (
        "case           kind         pitch elevator throttle wing-root bending tip deflection\n"
        "                            (deg)    (deg)      (-)        peak (N m)       peak (m)\n"
        "ea_fwd_literal gust         0.550    1.550   0.7640           77619.1        0.00902\n"
        "level          trim        -0.123    2.000   1.0000            151738              -\n"
    )


# The sub-commands that run one case through the library's run_case, each as small as it
# goes: their stages drawn on a terminal, nothing off one, a plain line a stage with -v.
ONE_CASE_COMMANDS = {
    "gust": ["gust", "twinjet", "--time", "0.1", "--dt", "0.005"],
    "turbulence": ["turbulence", "twinjet"],
    "loads": ["loads", "twinjet", "--time", "0.1", "--dt", "0.005", "--station",
              "right_wing@root"],
    "trim": ["trim", "twinjet"],
    "flutter": WING_FLUTTER,
}  # fmt: skip
# The case each names (loads' gust is the gust command's case) and a stage it must report.
ONE_CASE_STAGES = {"gust": ("gust", "gust"), "turbulence": ("turbulence", "turbulence"),
                   "loads": ("gust", "load rows"), "trim": ("trim", "trim"),
                   "flutter": ("flutter", "flutter")}  # fmt: skip


def test_command_stage_draws_on_a_terminal_and_writes_lines_off_one_only_at_info() -> None:
    quiet_by_default = io.StringIO()
    with Display(logging.WARNING, stream=quiet_by_default, terminal=False) as display:
        display.command_stage(1, 1, "gust", "trim")
    assert quiet_by_default.getvalue() == ""  # a command whose stderr has always been empty
    verbose = io.StringIO()
    with Display(logging.INFO, stream=verbose, terminal=False) as display:
        display.command_stage(1, 1, "gust", "trim")
    assert re.fullmatch(r"\[1/1\] gust: trim \(\d+\.\d s\)\n", verbose.getvalue())
    silenced = io.StringIO()
    with Display(logging.ERROR, stream=silenced, terminal=True) as display:
        display.command_stage(1, 1, "gust", "trim")  # --quiet: nothing, even on a terminal
    assert silenced.getvalue() == ""
    drawn = io.StringIO()
    with Display(logging.WARNING, stream=drawn, terminal=True) as display:
        display.command_stage(1, 1, "gust", "trim")
        assert display.live and "[1/1] gust: trim" in ANSI.sub("", drawn.getvalue())


@pytest.mark.parametrize("command", list(ONE_CASE_COMMANDS))
def test_a_one_case_command_says_nothing_off_a_terminal_and_its_stages_with_v(
    command, capsys
) -> None:
    argv = ONE_CASE_COMMANDS[command]
    assert main(argv) == 0
    plain = capsys.readouterr()
    assert plain.err == "" and plain.out
    assert main([*argv, "-v"]) == 0
    verbose = capsys.readouterr()
    name, stage = ONE_CASE_STAGES[command]
    lines = verbose.err.splitlines()
    assert any(re.fullmatch(rf"\[1/1\] {name}: {stage} \(\d+\.\d s\)", line) for line in lines)
    assert re.fullmatch(rf"\[1/1\] {name}: done \(\d+\.\d s\)", lines[-1]), lines
    assert verbose.out == plain.out  # the stages go to stderr, the table is untouched


def test_a_one_case_command_draws_its_stages_on_a_terminal(tmp_path) -> None:
    status, text = _in_a_terminal(ONE_CASE_COMMANDS["gust"], tmp_path)
    assert status == 0, text
    drawn = ANSI.sub("", text)
    # Trim and linearization take ~0.4 s each: the display (10 refreshes a second) shows one.
    assert re.search(r"\[1/1\] gust: (trim|linearize|gust)", drawn), drawn
    screen = _screen_lines(text)
    # The bar erased: the finished case's line is left, then the command's report.
    assert not any(re.search(r"gust: (trim|linearize)", line) for line in screen), screen
    finished = re.compile(r"\[1/1\] gust: done \(\d+\.\d s\)")
    done = [i for i, line in enumerate(screen) if finished.fullmatch(line)]
    assert len(done) == 1 and "peak responses about the trim (absolute):" in screen[done[0] :]
    assert "Traceback" not in text
