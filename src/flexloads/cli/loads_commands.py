"""The ``loads`` sub-command: peak loads at monitoring stations through a 1-cosine gust."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from flexloads.cli.common import add_model_argument, check_memory, load_flight_model

# Private helpers of the gust command, imported rather than copied: one definition of the
# gust case (its options, checks, trim and linearization, description).
from flexloads.cli.response_commands import (
    _add_case_arguments,
    _case_attrs,
    _check_gust,
    _gust_of,
    _linear_case,
    add_gust_arguments,
    add_time_arguments,
    gust_memory,
)
from flexloads.loads.peaks import EXTREMES, peak_loads
from flexloads.loads.stations import resolve_stations
from flexloads.model import ModelError, load_model
from flexloads.response import fly_gust
from flexloads.results import write_netcdf

LOADS_FILE = "loads.nc"


def register(sub: Any) -> None:
    """Add ``loads`` to the sub-command parsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``flexloads`` command's sub-parsers.
    """
    loads = sub.add_parser(
        "loads",
        help="peak loads at monitoring stations through a 1-cosine gust",
        description="Trim, linearize and fly the aircraft through a 1-cosine gust (the "
        "options of gust). Prints the largest and smallest shear, bending moment and "
        "torsion (lateral too on a fuselage) at each monitoring station: 1-g, incremental "
        "and total, with the time of each (--json: one JSON document, with the correlated "
        "loads at each peak). Stations: by default the root of every component, 25, 50 and "
        "75 % of the span of wings and tails, and those of the model file's "
        "[[monitoring_stations]]. With --out, writes the station loads over time and their "
        "peaks to FOLDER/loads.nc.",
    )
    add_model_argument(loads)
    add_gust_arguments(loads)
    _add_case_arguments(loads)
    add_time_arguments(loads)
    loads.add_argument(
        "--station",
        action="append",
        metavar="NAME|COMPONENT:STATION",
        help="a monitoring station: a name (the model file's, or a default one such as "
        "right_wing@root or right_wing@0.25) or COMPONENT:STATION_M, m along its r.a from "
        "its root; repeat for more (default: the defaults and the model file's)",
    )
    loads.add_argument("--json", action="store_true", help="print one JSON document")
    loads.add_argument(
        "--out",
        metavar="FOLDER",
        help=f"write FOLDER/{LOADS_FILE} (the folder is made if missing)",
    )
    loads.set_defaults(run=_run_loads, check=_check_loads)


def _check_loads(args: argparse.Namespace) -> None:
    # Before any model is loaded: the gust's own checks (--dt, --fg, --out), then the
    # form of each --station; names and beams are checked against the model file next.
    _check_gust(args)
    for spec in args.station or ():
        if not spec.strip():
            raise ModelError("command line", "--station", "is empty")
        if ":" not in spec:
            continue  # a name: only the model can say whether it is one
        component, _, number = spec.rpartition(":")
        try:
            station = float(number)
        except ValueError:
            station = math.nan
        if not component or not math.isfinite(station) or station < 0.0:
            raise ModelError(
                "command line",
                "--station",
                f"{spec!r}: not COMPONENT:STATION_M with a station of 0 m or more",
            )


def _run_loads(args: argparse.Namespace) -> int:
    # The model file alone (no structure yet) says whether every station exists.
    stations = resolve_stations(load_model(args.model), args.station)
    model = load_flight_model(args)
    samples = int(np.floor(args.time / args.dt + 0.5)) + 1
    # The gust's arrays, and load_incremental and load_total (5 loads per station).
    needed = gust_memory(model, samples) + 8.0 * samples * 2 * 5 * len(stations)
    check_memory(needed, "--time/--dt", f"{samples} samples, {len(stations)} stations")
    gust, description = _gust_of(args, model)
    result, linear, gain = _linear_case(args, model)
    times = args.dt * np.arange(samples)
    attrs = _case_attrs(args, model, description)
    dataset = fly_gust(model, result, linear, gust, times, gain=gain, attrs=attrs,
                       stations=stations)  # fmt: skip
    peaks = peak_loads(dataset)
    written = None
    if args.out:
        combined = dataset.merge(peaks, combine_attrs="override")
        written = str(write_netcdf(combined, Path(args.out) / LOADS_FILE))
    if args.json:
        document = {"gust": description, "control": dataset.attrs["control"],
                    "stations": peak_document(peaks), "out": written}  # fmt: skip
        print(json.dumps(document, indent=2))
        return 0
    print(f"{description}; {dataset.attrs['control']}")
    print(peak_table(peaks))
    if written:
        print(f"station loads and their peaks written to {written}")
    return 0


def peak_document(peaks: xr.Dataset) -> list[dict[str, Any]]:
    """The peaks of `flexloads.loads.peaks.peak_loads` as JSON-ready records.

    Parameters
    ----------
    peaks : xarray.Dataset
        Peak loads (station, load, extreme, correlated_load).

    Returns
    -------
    list of dict
        One record per station: ``name``, ``component``, ``station_m`` (m) and ``loads``,
        for each load the station has: ``units`` and, for ``max`` and ``min``, ``total``,
        ``one_g``, ``incremental`` (N or N m), ``time_s`` (s) and ``correlated`` (each
        load's total at that instant).
    """
    loads = [str(v) for v in peaks["load"].values]
    units = [str(v) for v in peaks["load_units"].values]
    records = []
    for i, name in enumerate(peaks["station"].values):
        entry: dict[str, Any] = {"name": str(name)}
        if "station_component" in peaks.coords:
            entry["component"] = str(peaks["station_component"].values[i])
            entry["station_m"] = float(peaks["station_m"].values[i])
        per_load: dict[str, Any] = {}
        for j, load in enumerate(loads):
            times = peaks["peak_time"].values[i, j]
            if not np.isfinite(times).all():
                continue  # a load this component does not have
            record: dict[str, Any] = {"units": units[j]}
            for e, extreme in enumerate(EXTREMES):
                correlated = peaks["correlated_load_at_peak"].values[i, j, e]
                record[extreme] = {
                    "total": float(peaks["peak_total"].values[i, j, e]),
                    "one_g": float(peaks["peak_1g"].values[i, j, e]),
                    "incremental": float(peaks["peak_incremental"].values[i, j, e]),
                    "time_s": float(times[e]),
                    "correlated": {
                        other: float(correlated[k])
                        for k, other in enumerate(loads)
                        if math.isfinite(correlated[k])
                    },
                }
            per_load[load] = record
        entry["loads"] = per_load
        records.append(entry)
    return records


def peak_table(peaks: xr.Dataset) -> str:
    """The peaks as a table, two lines (max, min) per station and load it has.

    Parameters
    ----------
    peaks : xarray.Dataset
        Peak loads (`flexloads.loads.peaks.peak_loads`).

    Returns
    -------
    str
        The table: station, load, extreme, 1-g, incremental and total (N or N m, the unit
        column), time (s).
    """
    lines = [
        f"{'station':<24} {'load':<16} {'':3} {'1-g':>12} {'incremental':>12} "
        f"{'total':>12} {'time (s)':>9}  unit"
    ]
    for record in peak_document(peaks):
        for load, entry in record["loads"].items():
            for extreme in EXTREMES:
                peak = entry[extreme]
                lines.append(
                    f"{record['name']:<24} {load:<16} {extreme:3} {peak['one_g']:>12.5g} "
                    f"{peak['incremental']:>12.5g} {peak['total']:>12.5g} "
                    f"{peak['time_s']:>9.4f}  {entry['units']}"
                )
    return "\n".join(lines)
