"""The ``run`` sub-command: a study file (docs/studies.md) run case by case to one file."""

from __future__ import annotations

import argparse
import math
import sys
import time
from importlib import resources
from pathlib import Path
from typing import Any

from flexloads.cli.common import SIMULATED_TIME, check_output_folder
from flexloads.model import ModelError
from flexloads.study import load_study, run_study, write_results
from flexloads.study.run import summary
from flexloads.study.schema import StudyFile

PAPER_STUDY = "paper_study.toml"


def register(sub: Any) -> None:
    """Add ``run`` to the sub-command parsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``flexloads`` command's sub-parsers.
    """
    run = sub.add_parser(
        "run",
        help="run a study file (default: the paper's Sec. IV example)",
        description="Run every case of a study file (docs/studies.md): trim, linearize, "
        "gust or turbulence, loads at the monitoring stations. With no STUDY, the bundled "
        "paper study (the twin-jet's three e.a positions through the paper's 5 m/s gust "
        "under LQR, in both readings of the gust). Prints a progress line per case stage "
        "on stderr and a summary table at the end; writes the results to "
        "DIR/<study name>.nc (--out, default the current folder).",
    )
    run.add_argument("study", nargs="?", metavar="STUDY",
                     help="study file (default: the bundled paper study)")  # fmt: skip
    run.add_argument("--out", metavar="DIR", default=".",
                     help="folder of the results file (made if missing; default .)")  # fmt: skip
    run.add_argument("--time", type=SIMULATED_TIME, metavar="S",
                     help=f"simulate every gust case for S seconds instead, in "
                     f"{SIMULATED_TIME.text} (a shortened run)")  # fmt: skip
    run.add_argument("--quiet", action="store_true", help="no progress lines")
    run.set_defaults(run=_run, check=_check, model="study")


def _check(args: argparse.Namespace) -> None:
    check_output_folder(args.out)


def bundled_study_path() -> Path:
    """The bundled paper study's file.

    Returns
    -------
    Path
        ``flexloads/studies/paper_study.toml``.
    """
    return Path(str(resources.files("flexloads.studies") / PAPER_STUDY))


def _shortened(study: StudyFile, seconds: float) -> StudyFile:
    # --time: every gust case simulated for that long (its dt kept below it).
    cases = []
    for case in study.cases:
        if case.kind == "gust":
            if not case.dt < seconds:
                problem = f"{seconds:g} s is not above case {case.name}'s dt {case.dt:g} s"
                raise ModelError("command line", "--time", problem)
            case = case.model_copy(update={"time": seconds})
        cases.append(case)
    spec = study.study.model_copy(update={"case": tuple(cases)})
    return StudyFile(spec, study.name, study.source, study.text, study.model_path,
                     study.model_text, study.aircraft, study.stations)  # fmt: skip


def _run(args: argparse.Namespace) -> int:
    path = Path(args.study) if args.study else bundled_study_path()
    args.model = str(path)  # named by cli.main in a trim failure
    study = load_study(path)
    if args.time is not None:
        study = _shortened(study, args.time)
    started = time.monotonic()

    def progress(i: int, n: int, name: str, stage: str) -> None:
        if not args.quiet:
            elapsed = time.monotonic() - started
            print(f"[{i}/{n}] {name}: {stage} ({elapsed:.1f} s)", file=sys.stderr, flush=True)

    dataset = run_study(study, progress=progress)
    written = write_results(dataset, args.out)
    rows = summary(dataset)
    width = max(len("case"), *(len(r["case"]) for r in rows))
    print(f"{'case':<{width}} {'kind':<10} {'pitch':>7} {'elevator':>8} {'throttle':>8} "
          f"{'wing-root bending':>17} {'tip deflection':>14}")  # fmt: skip
    print(f"{'':<{width}} {'':<10} {'(deg)':>7} {'(deg)':>8} {'(-)':>8} {'peak (N m)':>17} "
          f"{'peak (m)':>14}")  # fmt: skip
    for r in rows:
        cells = [_cell(r["pitch_deg"], 7, ".3f"), _cell(r["elevator_deg"], 8, ".3f"),
                 _cell(r["throttle"], 8, ".4f"), _cell(r["wing_root_bending_Nm"], 17, ".6g"),
                 _cell(r["tip_deflection_m"], 14, ".5f")]  # fmt: skip
        print(f"{r['case']:<{width}} {r['kind']:<10} " + " ".join(cells))
    print(f"results written to {written}")
    return 0


def _cell(value: float, width: int, spec: str) -> str:
    return f"{'-':>{width}}" if math.isnan(value) else f"{value:>{width}{spec}}"
