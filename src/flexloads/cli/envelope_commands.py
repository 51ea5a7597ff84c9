"""The ``envelope`` sub-command: a CS-25 gust-loads envelope study to one envelope file.

`flexloads envelope STUDY --out DIR` expands the envelope study (docs/envelope.md) into one
task per flight point and mass case, runs them (here, on a local dask cluster with
``--workers N`` or on a running one with ``--scheduler ADDRESS``; each finished task written
at once to ``DIR/<name>.chunks/``, ``--resume`` keeps those of an interrupted run), merges
them in the sweep's order and writes ``DIR/<name>.nc``; prints a progress line per task on
stderr and the envelope table at the end.
"""

from __future__ import annotations

import argparse
import hashlib
import math
import sys
from datetime import UTC, datetime
from importlib import resources
from pathlib import Path
from typing import Any

import xarray as xr

from flexloads import __version__
from flexloads.cli.common import Bounded, check_output_file, check_output_folder
from flexloads.envelope.execution import Progress, format_progress, run_tasks
from flexloads.envelope.hull import ENVELOPE_NOISE, rounding_noise
from flexloads.envelope.sweep import envelope_dataset, merge_envelopes, run_flight_point
from flexloads.model import ModelError
from flexloads.report.envelope import write_envelope_report
from flexloads.results import open_results, write_netcdf
from flexloads.study.envelope_study import (
    EnvelopeStudyFile,
    envelope_tasks,
    load_envelope_study,
)

BUNDLED = "cs25_envelope.toml"
WORKERS = Bounded(1, 256, integer=True)
# The loads of the table (the lateral ones too where a station has them).
TABLE_LOADS = ("shear", "bending", "torsion", "lateral_shear", "lateral_bending")


def register(sub: Any) -> None:
    """Add ``envelope`` to the sub-command parsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``flexloads`` command's sub-parsers.
    """
    parser = sub.add_parser(
        "envelope",
        help="CS-25 discrete-gust loads envelope of an envelope study",
        description="Run an envelope study (docs/envelope.md): every CS-25.341(a) discrete "
        "gust (each gradient, up and down, U_ref halved at V_D) at every flight point and "
        "mass case, each flight point trimmed and linearized once and its gusts run in one "
        "batch, and with a [turbulence] table continuous turbulence (P1g ± U_sigma A_bar). "
        "Writes DIR/<study name>.nc: the envelope of the total loads (1-g + "
        "increment) at every monitoring station with the case, time and correlated loads "
        "of each extreme, every case's extremes, and the correlated-loads hulls. With no "
        "STUDY, the bundled twin-jet study (200 cases). Prints a progress line per flight "
        "point on stderr (cases done, rate, time left) and the envelope table on stdout; "
        "writes each finished flight point at once to DIR/<study name>.chunks/.",
    )
    parser.add_argument("study", nargs="?", metavar="STUDY",
                        help="envelope study file (default: the bundled twin-jet one)")  # fmt: skip
    parser.add_argument("--out", metavar="DIR", default=".",
                        help="folder of the envelope file and its chunks (default .)")  # fmt: skip
    parser.add_argument("--resume", action="store_true",
                        help="keep the finished chunks of an interrupted run in "
                        "DIR/<name>.chunks and run only the rest")  # fmt: skip
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--workers", type=WORKERS, metavar="N",
                       help=f"start a local dask cluster of N worker processes on 127.0.0.1, "
                       f"N in {WORKERS.text}")  # fmt: skip
    group.add_argument("--scheduler", metavar="ADDRESS",
                       help="send the flight points to a running dask scheduler "
                       "(tcp://host:port)")  # fmt: skip
    parser.add_argument("--report", nargs="?", const="", metavar="FILE.html",
                        help="then write the HTML report of the envelope file (as flexloads "
                        "report ENVELOPE.nc does) to FILE.html, default "
                        "DIR/<study name>.html")  # fmt: skip
    parser.set_defaults(run=_run, check=_check, model="envelope study")


def _check(args: argparse.Namespace) -> None:
    check_output_folder(args.out)
    if args.report:  # a file given: checked before the sweep, as --out is
        try:
            check_output_file(args.report, (".html",))
        except ModelError as exc:
            raise ModelError("command line", "--report", exc.problem) from None


def bundled_envelope_study() -> Path:
    """The bundled twin-jet envelope study's file.

    Returns
    -------
    Path
        ``flexloads/studies/cs25_envelope.toml``.
    """
    return Path(str(resources.files("flexloads.studies") / BUNDLED))


def _run(args: argparse.Namespace) -> int:
    path = Path(args.study) if args.study else bundled_envelope_study()
    args.model = str(path)  # named by cli.main in a trim failure
    study = load_envelope_study(path)
    out = Path(args.out)
    report = None if args.report is None else (
        Path(args.report) if args.report else out / f"{study.name}.html")  # fmt: skip
    check_output_paths(out, study.name, report)  # before any task runs
    tasks = envelope_tasks(study)

    def progress(state: Progress) -> None:
        if not getattr(args, "quiet", False):  # every sub-command's --quiet (flexloads.cli)
            print(f"envelope: {format_progress(state)}", file=sys.stderr, flush=True)

    partials = run_tasks(tasks, run_flight_point, out / f"{study.name}.chunks",
                         identity=study.identity, resume=args.resume,
                         scheduler=args.scheduler, workers=args.workers,
                         progress=progress)  # fmt: skip
    envelope = envelope_dataset(merge_envelopes(partials), _attributes(study, args))
    written = write_netcdf(envelope, out / f"{study.name}.nc")
    _print_table(envelope)
    print(f"{envelope.attrs['n_cases']} cases; envelope written to {written}")
    if report is not None:
        # From the file as written, as `flexloads report ENVELOPE.nc` builds it.
        print(f"report written to {write_envelope_report(report, open_results(written))}")
    return 0


def check_output_paths(out: Path, name: str, report: Path | None = None) -> None:
    """Refuse, before any work, output paths of a study that its run could not write.

    ``DIR/<name>.chunks`` must be a folder or absent (each finished task is written into
    it), ``DIR/<name>.nc`` and the report a regular file or absent (each replaced
    atomically at the end). `check_output_folder` has already checked ``DIR`` itself.

    Parameters
    ----------
    out : Path
        The ``--out`` folder.
    name : str
        The study's name (`EnvelopeStudyFile.name`).
    report : Path or None, optional
        The report's file, where one is asked for.

    Raises
    ------
    ModelError
        One line naming ``--out`` (``--report`` for a given report file), the path and
        the problem.
    """
    chunks = out / f"{name}.chunks"
    if chunks.exists() and not chunks.is_dir():
        raise ModelError("command line", "--out", f"{chunks} is a file, not a folder: the "
                         "run writes its finished tasks into that folder; move the file "
                         "or give another --out")  # fmt: skip
    default_report = out / f"{name}.html"
    for field, path in (("--out", out / f"{name}.nc"),
                        ("--out" if report == default_report else "--report", report)):  # fmt: skip
        if path is None or not path.exists():
            continue
        what = "a folder" if path.is_dir() else "not a regular file" if not path.is_file() else ""
        if what:
            raise ModelError("command line", field, f"{path} is {what}: the run would replace "
                             "it with its file at the end; move it or give another "
                             f"{field}")  # fmt: skip


def _attributes(study: EnvelopeStudyFile, args: argparse.Namespace) -> dict[str, Any]:
    # Provenance: what the envelope was made from, enough to run it again.
    when = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    command = " ".join(["flexloads envelope", str(args.study or BUNDLED),
                        f"--out {args.out}"])  # fmt: skip
    return {
        # Conventions: set by write_netcdf only when every variable is named and has units.
        "title": f"CS-25 discrete-gust loads envelope: {study.name}",
        "history": f"{when} flexloads {__version__}: {command}",
        "source": "flexloads envelope (docs/envelope.md)",
        "flexloads_version": __version__,
        "study_name": study.name,
        "study_description": study.study.description,
        "study_file": study.text,
        "study_source": study.source,
        "model_name": study.mass_cases[0][1].name,
        "model_path": str(study.model_path),
        "model_file": study.model_text,
        "model_sha256": hashlib.sha256(study.model_text.encode("utf-8")).hexdigest(),
        "mass_cases": ",".join(name for name, _ in study.mass_cases),
        "flight_points": ",".join(f"{p.name}_{p.speed}" for p in study.points),
        "control": "LQR" if study.study.controller.lqr else "open loop",
    }


def _print_table(envelope: xr.Dataset) -> None:
    # Per station and load: the envelope's max and min of the total load and their cases.
    # A load that stays within ENVELOPE_NOISE of the largest load of its unit (a
    # fin's in a vertical gust of a symmetric aircraft, ~1e-7 N m) is rounding noise: no
    # extreme, no case (the report's test, flexloads.envelope.hull.rounding_noise).
    values = envelope["envelope_load"].values
    units = envelope["load_units"].values.astype(str)
    noise = rounding_noise(values, units, ENVELOPE_NOISE)
    rows = []
    for k, station in enumerate(envelope["station"].values):
        for load in TABLE_LOADS:
            i = list(envelope["load"].values).index(load)
            high, low = values[k, i]
            if math.isnan(high):
                continue
            unit = units[i]
            cases = envelope["envelope_case"].values[k, i]
            if noise[k, i]:
                rows.append((str(station), f"{load} ({unit})", "0", "(rounding noise)", "0",
                             "(rounding noise)"))  # fmt: skip
                continue
            rows.append((str(station), f"{load} ({unit})", f"{high:.6g}", str(cases[0]),
                         f"{low:.6g}", str(cases[1])))  # fmt: skip
    header = ("station", "load", "max", "case of max", "min", "case of min")
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
    right = (False, False, True, False, True, False)

    def line(cells: tuple[str, ...]) -> str:
        return " ".join(c.rjust(w) if r else c.ljust(w)
                        for c, w, r in zip(cells, widths, right, strict=True)).rstrip()  # fmt: skip

    print(line(header))
    for row in rows:
        print(line(row))
