"""Sub-commands on the response to the atmosphere: ``gust`` and ``turbulence``."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from flexloads.cli.common import (
    FLIGHT_PROFILE_FACTOR,
    GUST_AMPLITUDE,
    GUST_DURATION,
    GUST_GRADIENT,
    INTENSITY,
    SIMULATED_TIME,
    STATION_LOADS_COST,
    TIME_STEP,
    add_aerodynamics_argument,
    add_flight_condition,
    add_load_method_arguments,
    add_lqr_arguments,
    add_model_argument,
    add_station_argument,
    case_stages,
    check_load_method,
    check_memory,
    check_output_folder,
    check_station_specs,
    design_document,
    design_table,
    finite_or_none,
    load_flight_model,
    load_method_of,
    lqr_gain_of,
    one_case_study,
    peak_document,
    peak_table,
    stations_of,
)
from flexloads.dynamics.eom import FlightModel
from flexloads.dynamics.linearize import LinearModel
from flexloads.dynamics.trim import TrimResult
from flexloads.gust import (
    DESIGN_SPEEDS,
    GRADIENT_RANGE,
    U_REF_ALTITUDE_RANGE,
)
from flexloads.loads.peaks import peak_loads
from flexloads.model import ModelError
from flexloads.outputs import STATION_LOADS
from flexloads.response import (
    METHODS,
    control_limit_report,
    growing_root,
    peak_responses,
)
from flexloads.results import write_netcdf
from flexloads.study.run import Shared, model_key, run_case
from flexloads.study.schema import at_least, at_most, duration_range

CS25_LOW, CS25_HIGH = GRADIENT_RANGE  # m, CS-25.341(a)(1)
N0_TAIL_LIMIT = 0.05  # share of ∫ω²Φ in the grid's top octave above which N₀ is flagged


def register(sub: Any) -> None:
    """Add ``gust`` and ``turbulence`` to the sub-command parsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``flexloads`` command's sub-parsers.
    """
    gust = sub.add_parser(
        "gust",
        help="response to a 1-cosine gust",
        description="Trim, linearize and fly the aircraft through a 1-cosine gust (the "
        "paper's 5 m/s over 4 s by default, or CS-25.341(a)'s design gust). Prints the peak "
        "responses about the trim, the tip motions and the control deflections and rates "
        "against their limits (--json: one JSON document); with --out, writes the time "
        "histories to FOLDER/gust_response.nc. With --loads or --station, also the loads at "
        "monitoring stations and their peaks (as flexloads loads).",
    )
    add_model_argument(gust)
    add_gust_arguments(gust)
    _add_case_arguments(gust)
    gust.add_argument(
        "--method",
        choices=METHODS,
        default="direct",
        help="linear coupled system (direct, the default), the paper's zero/first-order "
        "procedure, or the nonlinear equations",
    )
    add_time_arguments(gust)
    add_loads_arguments(gust)
    gust.add_argument("--json", action="store_true", help="print one JSON document")
    gust.add_argument(
        "--out",
        metavar="FOLDER",
        help="write FOLDER/gust_response.nc (the folder is made if missing)",
    )
    gust.set_defaults(run=_run_gust, check=_check_gust)

    turbulence = sub.add_parser(
        "turbulence",
        help="continuous turbulence (CS-25.341(b)): A-bar, N0, U_sigma*A-bar",
        description="Trim and linearize the aircraft, then its frequency-domain response to "
        "von Kármán turbulence (CS-25.341(b)). Prints A-bar, N0 and U_sigma*A-bar of every "
        "output (--json: one JSON document); with --out, writes the spectra to "
        "FOLDER/turbulence_response.nc. With --loads or --station, also the loads at "
        "monitoring stations: 1-g, A-bar, N0 and the design loads 1-g ± U_sigma*A-bar.",
    )
    add_model_argument(turbulence)
    turbulence.add_argument("--lateral", action="store_true", help="lateral turbulence")
    turbulence.add_argument("--fg", type=FLIGHT_PROFILE_FACTOR, metavar="F_G",
                            help="flight-profile alleviation factor F_g, in "
                            f"{FLIGHT_PROFILE_FACTOR.text} (default 1)")  # fmt: skip
    turbulence.add_argument("--intensity", type=INTENSITY, metavar="U_SIGMA",
                            help=f"U_sigma, m/s TAS, in {INTENSITY.text} (default: CS-25's "
                            "at the altitude × F_g)")  # fmt: skip
    _add_case_arguments(turbulence)
    add_admittance_argument(turbulence)
    add_loads_arguments(turbulence)
    turbulence.add_argument("--json", action="store_true", help="print one JSON document")
    turbulence.add_argument("--out", metavar="FOLDER",
                            help="write FOLDER/turbulence_response.nc (the folder is made if "
                            "missing)")  # fmt: skip
    turbulence.set_defaults(run=_run_turbulence, check=_check_turbulence)


def add_gust_arguments(parser: argparse.ArgumentParser) -> None:
    """The gust's options: ``--amplitude``, ``--gradient`` or ``--duration``, ``--cs25``,
    ``--design-speed``, ``--lateral`` and ``--fg`` (read by `gust_case`).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A sub-command's parser (``gust``, ``loads``).
    """
    parser.add_argument("--amplitude", type=GUST_AMPLITUDE, default=5.0, metavar="U",
                        help=f"peak gust velocity, m/s TAS, in {GUST_AMPLITUDE.text}, negative "
                        "down (or to port) (default 5)")  # fmt: skip
    size = parser.add_mutually_exclusive_group()
    size.add_argument("--gradient", type=GUST_GRADIENT, metavar="H",
                      help=f"gust gradient H (half its length), in {GUST_GRADIENT.text}; "
                      f"with --cs25 in [{CS25_LOW:g}, {CS25_HIGH:g}] m")  # fmt: skip
    size.add_argument("--duration", type=GUST_DURATION, default=4.0, metavar="T",
                      help=f"time to cross the gust, in {GUST_DURATION.text} (default 4); "
                      "the gradient it makes at the airspeed, H = V*T/2, must lie in "
                      f"--gradient's {GUST_GRADIENT.text}")  # fmt: skip
    parser.add_argument("--cs25", action="store_true",
                        help="CS-25.341(a)'s design gust velocity U_ds = U_ref F_g "
                        "(H/107)^(1/6) for --gradient, at an --altitude up to "
                        f"{U_REF_ALTITUDE_RANGE[1]:g} m (60 000 ft, where CS-25.341(a)(5)'s "
                        "U_ref ends)")  # fmt: skip
    parser.add_argument("--design-speed", choices=DESIGN_SPEEDS, default=None,
                        help="with --cs25: the design speed whose U_ref is taken, VC (the "
                        "default: V_B to V_C) or VD (half of it, CS-25.341(a)(5)(ii)); "
                        "--airspeed is the speed flown either way. A V_D case of an "
                        "envelope study (docs/envelope.md) is --cs25 --design-speed VD "
                        "--airspeed V_D")  # fmt: skip
    parser.add_argument("--lateral", action="store_true", help="a lateral gust (on the fin)")
    parser.add_argument("--fg", type=FLIGHT_PROFILE_FACTOR, metavar="F_G",
                        help=f"flight-profile alleviation factor F_g with --cs25, in "
                        f"{FLIGHT_PROFILE_FACTOR.text} (default 1)")  # fmt: skip


def add_admittance_argument(parser: argparse.ArgumentParser, extra: str = "") -> None:
    """``--gust-admittance``: the strips' lift response to the turbulence's gust velocity
    (the study key ``turbulence.admittance``).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``turbulence`` or ``loads`` parser.
    extra : str, optional
        Words put before the help (``"with --turbulence: "``).
    """
    parser.add_argument("--gust-admittance", choices=GUST_ADMITTANCES, default=None,
                        help=f"{extra}the strips' gust admittance in the turbulence spectra: "
                        "quasi-steady (the default), or Sears' function S(k) "
                        "(docs/pk-flutter.md)")  # fmt: skip


def add_loads_arguments(parser: argparse.ArgumentParser) -> None:
    """``--loads`` and ``--station`` of ``gust`` and ``turbulence`` (`stations_of` reads them).

    Station loads are off by default: their rows cost a second linearization of sorts
    (`STATION_LOADS_COST`), which a case that asks for motions only should not pay.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``gust`` or ``turbulence`` parser.
    """
    parser.add_argument("--loads", action="store_true",
                        help="also the loads at the default monitoring stations and the model "
                        f"file's (off by default: {STATION_LOADS_COST})")  # fmt: skip
    add_station_argument(parser, "implies --loads; default with --loads: the defaults and "
                         "the model file's")  # fmt: skip
    add_load_method_arguments(parser, "--load-method")


def add_time_arguments(parser: argparse.ArgumentParser) -> None:
    """``--time`` and ``--dt`` of a time-domain response (checked by `_check_gust`).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A sub-command's parser (``gust``, ``loads``).
    """
    parser.add_argument("--time", type=SIMULATED_TIME, default=8.0, metavar="S",
                        help=f"time simulated, in {SIMULATED_TIME.text} (default 8)")  # fmt: skip
    parser.add_argument("--dt", type=TIME_STEP, default=None, metavar="S",
                        help=f"time step, in {TIME_STEP.text}, below --time (default a study "
                        "case's: 0.005, finer for a short gust, docs/studies.md); one that "
                        "puts fewer than 10 steps across the gust, or a run whose time "
                        "histories would fill more than half the available memory, is "
                        "refused")  # fmt: skip


def _check_gust(args: argparse.Namespace) -> None:
    # What one option alone cannot say, before any model is loaded (cli.common.check_options).
    if args.dt is not None and not args.dt < args.time:
        raise ModelError("command line", "--dt", f"{args.dt:g} s must be below --time "
                         f"{args.time:g} s")  # fmt: skip
    if args.fg is not None and not args.cs25:
        raise ModelError("command line", "--fg", "is only used with --cs25")
    if args.design_speed is not None and not args.cs25:
        raise ModelError("command line", "--design-speed", "is only used with --cs25")
    top = U_REF_ALTITUDE_RANGE[1]
    if args.cs25 and args.altitude > top:  # gust.reference_gust_velocity's table ends there
        raise ModelError("command line", "--altitude", f"{args.altitude:g} m is above {top:g} m "
                         "(60 000 ft), where CS-25.341(a)(5)'s U_ref ends: a --cs25 gust "
                         f"needs an altitude in [0, {top:g}] m")  # fmt: skip
    if args.cs25 and args.gradient is None:
        raise ModelError("command line", "--cs25", f"needs --gradient H ({CS25_LOW:g} to "
                         f"{CS25_HIGH:g} m)")  # fmt: skip
    if args.gradient is None:  # a gust lasting --duration: H = V·T/2 in --gradient's range
        H = 0.5 * args.airspeed * args.duration
        if not GUST_GRADIENT.low <= H <= GUST_GRADIENT.high:
            shortest, longest = duration_range(args.airspeed)
            raise ModelError("command line", "--duration", f"{args.duration:g} s at "
                             f"--airspeed {args.airspeed:g} m/s is a gradient H = V*T/2 = "
                             f"{H:.4g} m, outside --gradient's {GUST_GRADIENT.text}; give a "
                             f"duration in [{at_least(shortest):g}, {at_most(longest):g}] s "
                             "at this "
                             "airspeed, or --gradient")  # fmt: skip
    if args.out is not None:
        check_output_folder(args.out)
    if hasattr(args, "loads"):  # gust; loads checks its own
        check_station_specs(args.station)
        check_load_method(args, "--load-method", args.loads or bool(args.station))


def _check_turbulence(args: argparse.Namespace) -> None:
    if args.intensity is not None and args.fg is not None:
        raise ModelError("command line", "--fg", "is not used with --intensity")
    if args.out is not None:
        check_output_folder(args.out)
    check_station_specs(args.station)
    check_load_method(args, "--load-method", args.loads or bool(args.station))


GUST_ADMITTANCES = ("quasi_steady", "sears")  # the study's turbulence.admittance choices


def _add_case_arguments(parser: argparse.ArgumentParser) -> None:
    add_flight_condition(parser)
    add_aerodynamics_argument(parser)
    parser.add_argument("--open-loop", action="store_true", help="no LQR feedback")
    add_lqr_arguments(parser)


def gust_memory(model: FlightModel, samples: int) -> float:
    """Bytes a gust run's arrays take, an upper estimate made before any trim.

    Parameters
    ----------
    model : FlightModel
        The flight model (s = ``model.state_size`` states: 12 + 2n, plus the lag states of
        unsteady strips; n elastic coordinates, m strips, c components).
    samples : int
        Time samples k.

    Returns
    -------
    float
        8 k (6 s + 2 m + 2 (6 + n) + 6 c + 16) bytes: the state histories (the response,
        the forcing ``E w``, the paper's orders apart, the file's copy), the strip gust
        inputs, the velocities, the tip motions and the controls, all float64.
    """
    states = model.state_size  # the lag states too: 476 on the unsteady twin-jet, not 76
    strips = len(model.strips.position)
    components = len(model.structure.beams)
    per_sample = 6 * states + 2 * strips + 2 * (6 + model.n_elastic) + 6 * components + 16
    return 8.0 * samples * per_sample


def _controller(args: argparse.Namespace) -> dict[str, Any]:
    # --open-loop, --lqr-q and --lqr-r as a study case's controller table.
    table: dict[str, Any] = {"lqr": not args.open_loop}
    if args.lqr_q is not None:
        table["q_rigid"] = args.lqr_q
    if args.lqr_r is not None:
        table["r"] = list(args.lqr_r)
    return table


def _common_case(args: argparse.Namespace, kind: str, stations: tuple | None) -> dict[str, Any]:
    # The settings every response command shares, as a study case's keys.
    case: dict[str, Any] = {"name": kind, "kind": kind, "airspeed": args.airspeed,
                            "altitude": args.altitude, "controller": _controller(args)}  # fmt: skip
    if args.ea_offset is not None:
        case["ea_offset"] = args.ea_offset
    if args.aerodynamics is not None:
        case["aerodynamics"] = args.aerodynamics
    if stations is not None:
        if args.station:
            case["stations"] = list(args.station)
        case["loads"] = [args.load_method or "sfm"]
        if args.retained is not None:
            case["retained"] = args.retained
    return case


def run_one(
    args: argparse.Namespace,
    case: dict[str, Any],
    model: FlightModel,
    stations: tuple | None,
    extra_stations: tuple = (),
) -> tuple[xr.Dataset, TrimResult, LinearModel, np.ndarray | None]:
    """A command's flags as a one-case study, run by the library's `run_case`.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``model``, ``ea_offset``, ``open_loop``, ``lqr_q``, ``lqr_r``).
    case : dict
        The ``[[case]]`` table the flags make (`gust_case`, `turbulence_case`).
    model : FlightModel
        The flight model, built already (with ``--ea-offset``): not built again.
    stations : tuple or None
        The stations asked for (`flexloads.cli.common.stations_of`); None: no station loads.
    extra_stations : tuple of MonitoringStation, optional
        Stations after those (`flexloads loads --out`'s sections).

    Returns
    -------
    dataset : xarray.Dataset
        The case's Dataset (`flexloads.study.run.run_case`).
    trim : TrimResult
        Its trim.
    linear : LinearModel
        Its linearization.
    gain : ndarray or None
        The LQR gain (None open loop).
    """
    study = one_case_study(args, case)
    (only,) = study.cases
    shared = Shared()
    shared.models[model_key(only)] = model  # built with --ea-offset and --aerodynamics
    stage = case_stages(args, only.name)  # a bar on a terminal (a gust: seconds)
    dataset = run_case(only, study, shared, stage, station_loads=stations is not None,
                       extra_stations=extra_stations)  # fmt: skip
    stage("done")
    key = (only.ea_offset, *study.condition(only))
    result, linear = shared.trims[key], shared.linears[key]
    if result.freed:  # the user asked for level flight: say what else had to move
        print(f"flexloads: note: {', '.join(result.freed)} freed in the trim (the model is "
              "not mirror-symmetric)", file=sys.stderr)  # fmt: skip
    gain = None if args.open_loop else lqr_gain_of(args, linear.A, linear.B)
    return dataset, result, linear, gain


def gust_case(args: argparse.Namespace, stations: tuple | None) -> dict[str, Any]:
    """The ``[[case]]`` table of a gust from the gust options (``gust``, ``loads``).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments: the flight condition, the controller, `add_gust_arguments`' and
        `add_time_arguments`' options, and with `stations` the load method.
    stations : tuple or None
        The stations asked for; None: no station loads.

    Returns
    -------
    dict
        ``kind = "gust"``, named ``gust``, for `flexloads.cli.common.one_case_study`.

    Raises
    ------
    ModelError
        ``--cs25`` without ``--gradient``.
    """
    if args.cs25 and args.gradient is None:
        raise ModelError("command line", "--cs25", "needs --gradient H (9 to 107 m)")
    # --design-speed names the U_ref of a CS-25 gust: the study's cs25 = "VC" | "VD".
    cs25 = (args.design_speed or True) if args.cs25 else False
    gust: dict[str, Any] = {"cs25": cs25,
                            "direction": "lateral" if args.lateral else "vertical"}  # fmt: skip
    if not args.cs25:
        gust["amplitude"] = args.amplitude  # with --cs25, U_ds is CS-25's
    if args.gradient is not None:
        gust["gradient"] = args.gradient
    else:
        gust["duration"] = args.duration
    if args.fg is not None:
        gust["fg"] = args.fg
    case = _common_case(args, "gust", stations) | {"time": args.time, "gust": gust}
    if args.dt is not None:  # else the study's step for the gust (Case.gust_time_step)
        case["dt"] = args.dt
    return case


def gust_samples(args: argparse.Namespace, case: dict[str, Any]) -> int:
    """Time samples of a gust case as the library will fly it, before any model is built.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments (``model``).
    case : dict
        The gust's ``[[case]]`` table (`gust_case`).

    Returns
    -------
    int
        ceil(time / dt) + 1, dt the case's step (given, or the study's default for its
        gust), as `flexloads.study.run.run_case` makes the time grid.
    """
    study = one_case_study(args, case)
    (only,) = study.cases
    dt = only.gust_time_step(study.condition(only)[0])
    return math.ceil(only.time / dt - 1e-9) + 1  # run_case's whole steps covering the span


def turbulence_case(args: argparse.Namespace, stations: tuple | None) -> dict[str, Any]:
    """The ``[[case]]`` table of continuous turbulence from the options (``turbulence``,
    ``loads --turbulence``).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments: the flight condition, the controller, ``lateral``,
        ``intensity``, ``fg`` and with `stations` the load method.
    stations : tuple or None
        The stations asked for; None: no station loads.

    Returns
    -------
    dict
        ``kind = "turbulence"``, named ``turbulence``.
    """
    turbulence: dict[str, Any] = {"direction": "lateral" if args.lateral else "vertical"}
    if args.intensity is not None:
        turbulence["intensity"] = args.intensity
    if args.fg is not None:
        turbulence["fg"] = args.fg
    if args.gust_admittance is not None:
        turbulence["admittance"] = args.gust_admittance
    return _common_case(args, "turbulence", stations) | {"turbulence": turbulence}


def _run_gust(args: argparse.Namespace) -> int:
    stations = stations_of(args)  # the model file alone: bad stations before any work
    model = load_flight_model(args)
    if args.method == "paper" and args.lateral:
        raise ModelError("command line", "--lateral", "use --method direct or nonlinear")
    case = gust_case(args, stations) | {"method": args.method}
    samples = gust_samples(args, case)  # the study's checks of the step too, named by option
    needed = gust_memory(model, samples)
    what = f"{samples} samples of {model.state_size} states"
    if stations:
        # The output history, load_incremental, load_total and the file's copy, float64.
        needed += 8.0 * 4 * samples * len(STATION_LOADS) * len(stations)
        what += f" and {len(stations)} stations"
    check_memory(needed, "--time/--dt", what)
    if stations:
        load_method_of(args, model)  # --retained against the model, named as an option
    dataset, result, linear, gain = run_one(args, case, model, stations)
    description = str(dataset.attrs["case"])
    peaks = None if stations is None else peak_loads(dataset)
    summary = peak_responses(dataset)
    limits = control_limit_report(model.aircraft, dataset, result.values)
    worst = growing_root(linear.A if gain is None else linear.A - linear.B @ gain)
    written = None
    if args.out:
        written = str(write_netcdf(dataset, Path(args.out) / "gust_response.nc"))
    if args.json:
        document = {"gust": description, "method": args.method, **summary,
                    "control_limits": limits, "stable": worst is None,
                    "out": written}  # fmt: skip
        if peaks is not None:
            document["stations"] = peak_document(peaks)
        print(json.dumps(document, indent=2))
        return 0
    print(f"{description}; {args.method} method, {dataset.attrs['control']}")
    if worst is not None:
        print(f"WARNING: the linear system is unstable (root {worst.real:+.4g} ± "
              f"{abs(worst.imag):.4g}i 1/s): the response grows without bound")  # fmt: skip
    print("peak responses about the trim (absolute):")
    for name, value in summary["peaks"].items():
        unit = dataset[name].attrs["units"]
        print(f"  {name:<17} {value:12.5f} {unit}")
    print(f"{'component':>16} {'tip deflection (m)':>19} {'tip twist (deg)':>16}")
    for name, tip in summary["tips"].items():
        print(f"{name:>16} {tip['deflection_m']:>19.5f} {tip['twist_deg']:>16.5f}")
    for name, entry in limits.items():
        flag = "  EXCEEDED" if entry["exceeded"] else ""
        deflection = (f"peak {entry['peak_deg']:.3f} deg, with the trim "
                      f"{entry['total_peak_deg']:.3f} of ±{entry['limit_deg']:g}")  # fmt: skip
        rate = f"rate {entry['peak_rate_deg_s']:.3f} deg/s of ±{entry['rate_limit_deg_s']:g}"
        print(f"  {name:<9} {deflection}, {rate}{flag}")
    if peaks is not None:
        print("peak loads at the monitoring stations (docs/loads.md):")
        print(peak_table(peaks))
    if written:
        print(f"time histories written to {written}")
    return 0


def _run_turbulence(args: argparse.Namespace) -> int:
    stations = stations_of(args)  # the model file alone: bad stations before any work
    model = load_flight_model(args)
    if stations:
        load_method_of(args, model)  # --retained against the model, named as an option
    case = turbulence_case(args, stations)
    dataset, _, _, _ = run_one(args, case, model, stations)
    intensity = float(dataset.attrs["intensity_m_s"])
    description = str(dataset.attrs["case"])
    written = None
    if args.out:
        written = str(write_netcdf(dataset, Path(args.out) / "turbulence_response.nc"))
    rows = [
        {"output": str(name), "units": str(unit), "A_bar": float(a), "N0_hz": finite_or_none(n0),
         "N0_converged": bool(share < N0_TAIL_LIMIT), "design_increment": float(d)}
        for name, unit, a, n0, share, d in zip(
            dataset.output.values, dataset.units.values, dataset.A_bar.values,
            dataset.N0.values, dataset.N0_tail_share.values, dataset.design_increment.values,
            strict=True)
    ]  # fmt: skip
    if args.json:
        document = {"case": description, "control": dataset.attrs["control"],
                    "intensity_m_s": intensity, "outputs": rows, "out": written}  # fmt: skip
        if stations is not None:
            document["stations"] = design_document(dataset)
        print(json.dumps(document, indent=2))
        return 0
    print(f"{description}; {dataset.attrs['control']}")
    print(f"{'output':>28} {'A-bar (per m/s)':>16} {'N0 (Hz)':>9} {'U_sigma*A-bar':>14}  unit")
    for row in rows:
        n0 = "-" if row["N0_hz"] is None else f"{row['N0_hz']:.3f}"
        n0 += "" if row["N0_converged"] else "?"
        print(f"{row['output']:>28} {row['A_bar']:>16.5g} {n0:>9} "
              f"{row['design_increment']:>14.5g}  {row['units']}")  # fmt: skip
    if not all(row["N0_converged"] for row in rows):
        print(f"?: more than {N0_TAIL_LIMIT:.0%} of the integral of ω²Φ lies in the top octave "
              "of the grid: that N0 is not converged")  # fmt: skip
    if stations is not None:
        print("design loads at the monitoring stations, 1-g ± U_sigma*A-bar (docs/loads.md):")
        print(design_table(dataset))
    if written:
        print(f"spectra written to {written}")
    return 0
