"""The ``loads`` sub-command: loads at monitoring stations through a 1-cosine gust or in
continuous turbulence, and the load distributions along every beam."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import xarray as xr

from flexloads.cli.common import (
    FLIGHT_PROFILE_FACTOR,
    INTENSITY,
    add_load_method_arguments,
    add_model_argument,
    add_station_argument,
    check_load_method,
    check_memory,
    check_output_folder,
    check_station_specs,
    design_document,
    design_table,
    load_flight_model,
    load_method_of,
    peak_document,
    peak_table,
    stations_of,
)

# The gust and turbulence commands' options and case tables, imported rather than copied:
# one definition of each case, run as a one-case study by the library (run_one).
from flexloads.cli.response_commands import (
    _add_case_arguments,
    _check_gust,
    add_admittance_argument,
    add_gust_arguments,
    add_time_arguments,
    gust_case,
    gust_memory,
    gust_samples,
    run_one,
    turbulence_case,
)
from flexloads.dynamics.eom import FlightModel
from flexloads.loads import build_load_model
from flexloads.loads.peaks import peak_loads
from flexloads.loads.stations import MonitoringStation
from flexloads.model import ModelError
from flexloads.outputs import STATION_LOADS
from flexloads.results import write_netcdf

LOADS_FILE = "loads.nc"
DISTRIBUTIONS_FILE = "load_distributions.nc"
# Bytes per sample, station and load of a gust's station loads: the output history, the
# incremental and total arrays and the file's copy, float64.
_LOAD_BYTES = 8.0 * 4


def register(sub: Any) -> None:
    """Add ``loads`` to the sub-command parsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``flexloads`` command's sub-parsers.
    """
    loads = sub.add_parser(
        "loads",
        help="loads at monitoring stations through a 1-cosine gust or in turbulence",
        description="Trim, linearize and fly the aircraft through a 1-cosine gust (the "
        "options of gust). Prints the largest and smallest shear, bending moment and "
        "torsion (lateral too on a fuselage) at each monitoring station: 1-g, incremental "
        "and total, with the time of each (--json: one JSON document, with the correlated "
        "loads at each peak). With --turbulence, the continuous-turbulence case of "
        "turbulence instead (CS-25.341(b)): per station and load the 1-g load, U_sigma*A-bar, "
        "the design loads 1-g ± U_sigma*A-bar and N0. Stations: by default the root of every "
        "component, 25, 50 and 75 % of the span of wings and tails, and those of the model "
        f"file's [[monitoring_stations]]. With --out, writes the station loads to "
        f"FOLDER/{LOADS_FILE} and the loads at every section of every beam to "
        f"FOLDER/{DISTRIBUTIONS_FILE} (docs/loads.md, 'From the command line').",
    )
    add_model_argument(loads)
    add_gust_arguments(loads)
    _add_case_arguments(loads)
    add_time_arguments(loads)
    loads.add_argument("--turbulence", action="store_true",
                       help="continuous turbulence (the case of turbulence) instead of the "
                       "gust; --lateral: lateral turbulence")  # fmt: skip
    loads.add_argument("--intensity", type=INTENSITY, metavar="U_SIGMA",
                       help=f"with --turbulence: U_sigma, m/s TAS, in {INTENSITY.text} "
                       "(default: CS-25's at the altitude × --fg, F_g in "
                       f"{FLIGHT_PROFILE_FACTOR.text})")  # fmt: skip
    add_admittance_argument(loads, "with --turbulence: ")
    add_station_argument(loads, "default: the defaults and the model file's")
    add_load_method_arguments(loads, "--method")
    loads.add_argument("--json", action="store_true", help="print one JSON document")
    loads.add_argument(
        "--out",
        metavar="FOLDER",
        help=f"write FOLDER/{LOADS_FILE} and FOLDER/{DISTRIBUTIONS_FILE} (the folder is made "
        "if missing)",
    )
    loads.set_defaults(run=_run_loads, check=_check_loads)


def _check_loads(args: argparse.Namespace) -> None:
    # Before any model is loaded: the case's own checks (--dt, --fg, --out), then the form
    # of each --station; names and beams are checked against the model file next.
    if args.turbulence:
        for given, option in ((args.cs25, "--cs25"), (args.gradient is not None, "--gradient"),
                              (args.design_speed is not None, "--design-speed")):  # fmt: skip
            if given:
                raise ModelError("command line", option, "is a gust's: not used with --turbulence")
        if args.intensity is not None and args.fg is not None:
            raise ModelError("command line", "--fg", "is not used with --intensity")
        if args.out is not None:
            check_output_folder(args.out)
    else:
        for given, option in ((args.intensity, "--intensity"),
                              (args.gust_admittance, "--gust-admittance")):  # fmt: skip
            if given is not None:
                raise ModelError("command line", option, "is only used with --turbulence")
        _check_gust(args)
    check_station_specs(args.station)
    check_load_method(args, "--method")


def section_stations(model: FlightModel) -> tuple[MonitoringStation, ...]:
    """A station at every section of every beam: root, section stations, tip.

    Parameters
    ----------
    model : FlightModel
        The flight model.

    Returns
    -------
    tuple of MonitoringStation
        The default stations of `flexloads.loads.build_load_model`, component by component
        from root to tip, named ``<component>#<index>``.
    """
    cuts = build_load_model(model).cuts
    return tuple(MonitoringStation(f"{name}#{i}", name, float(r))
                 for name, cut in cuts.items() for i, r in enumerate(cut.station))  # fmt: skip


def distribution_dataset(dataset: xr.Dataset, first: int) -> xr.Dataset:
    """The load variables of the stations from `first` on, over a flat ``cut`` dimension.

    Components have different numbers of sections, so the cuts of all of them lie along
    one dimension, each with its component (``cut_component``) and station along that
    component's r.a (``cut_station_m``, m from its root), component by component from root
    to tip.

    Parameters
    ----------
    dataset : xarray.Dataset
        A gust or turbulence Dataset with station loads (the ``load_*`` variables).
    first : int
        Index along ``station`` of the first section station (`section_stations`).

    Returns
    -------
    xarray.Dataset
        Every ``load_*`` variable but ``load_psd``, ``station`` renamed ``cut``.
    """
    part = dataset.isel(station=slice(first, None))
    # Not the spectra (omega × cut × load: 51 MB on the twin-jet); loads.nc has the stations'.
    kept = [n for n in part.data_vars if str(n).startswith("load_") and n != "load_psd"]
    out = (
        part[kept]
        .drop_vars("station")
        .rename(
            {"station": "cut", "station_component": "cut_component", "station_m": "cut_station_m"}
        )
    )
    out["cut_station_m"].attrs = {"units": "m", "meaning": "along cut_component's r.a from root"}
    attrs = dict(dataset.attrs)
    attrs["layout"] = ("cut: every section of every beam, root to tip, component by component "
                       "(cut_component, cut_station_m); docs/loads.md")  # fmt: skip
    out.attrs = attrs
    return out


def _run_loads(args: argparse.Namespace) -> int:
    # The model file alone (no structure yet) says whether every station exists.
    stations = stations_of(args)
    assert stations is not None  # loads has no --loads switch: always stations
    model = load_flight_model(args)
    recovery = load_method_of(args, model)
    cuts = section_stations(model) if args.out else ()
    if args.turbulence:
        return _run_turbulence_loads(args, model, stations, cuts, recovery)
    case = gust_case(args, stations)  # the direct linear system (the study's default)
    samples = gust_samples(args, case)
    count = len(stations) + len(cuts)
    needed = gust_memory(model, samples) + _LOAD_BYTES * samples * len(STATION_LOADS) * count
    what = f"{samples} samples, {len(stations)} stations"
    if cuts:
        what += f" and {len(cuts)} sections (--out)"
    check_memory(needed, "--time/--dt", what)
    flown, _, _, _ = run_one(args, case, model, stations, extra_stations=cuts)
    description = str(flown.attrs["case"])
    dataset = flown.isel(station=slice(0, len(stations)))
    peaks = peak_loads(dataset)
    written = None
    if args.out:
        combined = dataset.merge(peaks, combine_attrs="override")
        written = str(write_netcdf(combined, Path(args.out) / LOADS_FILE))
        write_netcdf(distribution_dataset(flown, len(stations)),
                     Path(args.out) / DISTRIBUTIONS_FILE)  # fmt: skip
    if args.json:
        document = {"gust": description, "control": dataset.attrs["control"],
                    **_method_entry(recovery), "stations": peak_document(peaks), "out": written,
                    "distributions": _distributions_path(args)}  # fmt: skip
        print(json.dumps(document, indent=2))
        return 0
    print(f"{description}; {dataset.attrs['control']}; loads by {_method_text(recovery)}")
    print(peak_table(peaks))
    if written:
        print(f"station loads and their peaks written to {written}, the loads along every "
              f"beam to {_distributions_path(args)}")  # fmt: skip
    return 0


def _method_entry(recovery: dict[str, Any]) -> dict[str, Any]:
    # JSON: the method, and MAM's retained shape functions.
    entry: dict[str, Any] = {"load_method": recovery["load_method"]}
    if recovery["load_method"] == "mam":
        entry["retained"] = recovery["load_retained"]
    return entry


def _method_text(recovery: dict[str, Any]) -> str:
    method = recovery["load_method"]
    return f"MAM, {recovery['load_retained']} retained" if method == "mam" else method.upper()


def _distributions_path(args: argparse.Namespace) -> str | None:
    return str(Path(args.out) / DISTRIBUTIONS_FILE) if args.out else None


def _run_turbulence_loads(
    args: argparse.Namespace,
    model: FlightModel,
    stations: tuple[MonitoringStation, ...],
    cuts: tuple[MonitoringStation, ...],
    recovery: dict[str, Any],
) -> int:
    case = turbulence_case(args, stations)
    analysed, _, _, _ = run_one(args, case, model, stations, extra_stations=cuts)
    intensity = float(analysed.attrs["intensity_m_s"])
    description = str(analysed.attrs["case"])
    dataset = analysed.isel(station=slice(0, len(stations)))
    written = None
    if args.out:
        written = str(write_netcdf(dataset, Path(args.out) / LOADS_FILE))
        write_netcdf(distribution_dataset(analysed, len(stations)),
                     Path(args.out) / DISTRIBUTIONS_FILE)  # fmt: skip
    if args.json:
        document = {"case": description, "control": dataset.attrs["control"],
                    "intensity_m_s": intensity, **_method_entry(recovery),
                    "stations": design_document(dataset),
                    "out": written, "distributions": _distributions_path(args)}  # fmt: skip
        print(json.dumps(document, indent=2))
        return 0
    print(f"{description}; {dataset.attrs['control']}; loads by {_method_text(recovery)}")
    print(design_table(dataset))
    if written:
        print(f"station loads written to {written}, the loads along every beam to "
              f"{_distributions_path(args)}")  # fmt: skip
    return 0
