"""Monitoring stations: the named cuts where loads are followed through a response.

A station is a point along one component's r.a (docs/loads.md, "Monitoring stations and
peak loads"). The default ones are the root of every component and, on wings and tails,
25, 50 and 75 % of the span; a model file names more in ``[[monitoring_stations]]``; the
command line picks any of those by name, or any point as ``COMPONENT:STATION_M``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from flexloads.model.loading import ModelError
from flexloads.model.schema import Aircraft

# Fractions of the span monitored on a lifting surface besides its root.
SPAN_FRACTIONS = (0.25, 0.5, 0.75)
_LIFTING = ("wing", "horizontal_tail", "vertical_tail")
_SOURCE, _OPTION = "command line", "--station"


@dataclass(frozen=True)
class MonitoringStation:
    """One monitoring station (immutable).

    Attributes
    ----------
    name : str
        Its name in results and on the command line, e.g. ``right_wing@0.25``.
    component : str
        The component whose r.a carries it.
    station_m : float
        Position along that r.a from the component's root (m).
    """

    name: str
    component: str
    station_m: float


def default_stations(aircraft: Aircraft) -> tuple[MonitoringStation, ...]:
    """The default monitoring stations of an aircraft.

    The root of every component (``COMPONENT@root``) and, on wings and tails, 25, 50 and
    75 % of the span (``COMPONENT@0.25``, ``@0.5``, ``@0.75``), in the order of the
    components in the model file. No tip: the load there is zero.

    Parameters
    ----------
    aircraft : Aircraft
        The validated model.

    Returns
    -------
    tuple of MonitoringStation
        The stations, one root per component, three more per lifting surface.
    """
    stations: list[MonitoringStation] = []
    for c in aircraft.components:
        stations.append(MonitoringStation(f"{c.name}@root", c.name, 0.0))
        if c.kind in _LIFTING:
            stations.extend(
                MonitoringStation(f"{c.name}@{f:g}", c.name, f * c.length) for f in SPAN_FRACTIONS
            )
    return tuple(stations)


def model_stations(aircraft: Aircraft) -> tuple[MonitoringStation, ...]:
    """The monitoring stations the model file names (``[[monitoring_stations]]``).

    Parameters
    ----------
    aircraft : Aircraft
        The validated model (its stations already checked to lie on their beams).

    Returns
    -------
    tuple of MonitoringStation
        The stations in the file's order; empty when it names none.
    """
    return tuple(
        MonitoringStation(m.name, m.component, m.station) for m in aircraft.monitoring_stations
    )


def _at(aircraft: Aircraft, spec: str) -> MonitoringStation:
    # COMPONENT:STATION_M; a component name may itself hold a colon, the station cannot.
    component, _, number = spec.rpartition(":")
    names = [c.name for c in aircraft.components]
    if not component or not number.strip():
        raise ModelError(
            _SOURCE, _OPTION, f"{spec!r}: neither a station name nor COMPONENT:STATION_M"
        )
    if component not in names:
        raise ModelError(
            _SOURCE,
            _OPTION,
            f"{spec!r}: unknown component {component!r} (components: {', '.join(names)})",
        )
    try:
        station = float(number)
    except ValueError:
        raise ModelError(
            _SOURCE, _OPTION, f"{spec!r}: station {number!r} is not a number (m)"
        ) from None
    length = aircraft.component(component).length
    if not math.isfinite(station) or not 0.0 <= station <= length * (1.0 + 1e-12):
        raise ModelError(
            _SOURCE,
            _OPTION,
            f"{spec!r}: station {number} m lies outside {component!r} (0 to {length:g} m)",
        )
    # "m" keeps it apart from the fraction of a default name once both are signal names
    # (right_wing:0.25 m -> right_wing_0_25m, right_wing@0.25 -> right_wing_0_25).
    return MonitoringStation(f"{component}:{station:g}m", component, min(station, length))


def resolve_stations(
    aircraft: Aircraft, specs: Sequence[str] | None, from_model: bool = True
) -> tuple[MonitoringStation, ...]:
    """The monitoring stations a case asks for.

    Parameters
    ----------
    aircraft : Aircraft
        The validated model.
    specs : sequence of str or None
        Each a station name (of the model file's stations or the defaults) or
        ``COMPONENT:STATION_M`` (a point along that component's r.a, in m from its root,
        named ``COMPONENT:STATION_Mm``). None: the default stations followed by the model
        file's.
    from_model : bool, optional
        Whether the model file's stations count (by name, and among those given for
        ``specs=None``); default True.

    Returns
    -------
    tuple of MonitoringStation
        The stations in the order asked, each name once (a repeated spec is dropped).

    Raises
    ------
    ModelError
        ``command line: --station: ...``, one line naming the spec: an unknown name or
        component, a station that is not a number or lies outside its beam, or two
        different stations under one name.
    """
    named = model_stations(aircraft) if from_model else ()
    known: dict[str, MonitoringStation] = {}
    for s in (*named, *default_stations(aircraft)):
        known.setdefault(s.name, s)  # a model file's name wins over a default one
    if specs is None:
        chosen = [*default_stations(aircraft), *named]
    else:
        chosen = []
        for spec in specs:
            if spec in known:
                chosen.append(known[spec])
            elif ":" in spec:
                chosen.append(_at(aircraft, spec))
            else:
                raise ModelError(
                    _SOURCE,
                    _OPTION,
                    f"{spec!r}: no such station (a name from the model file or the defaults, "
                    "like COMPONENT@root or COMPONENT@0.25, or COMPONENT:STATION_M)",
                )
    result: dict[str, MonitoringStation] = {}
    for s in chosen:
        if s.name in result and result[s.name] != s:
            raise ModelError(_SOURCE, _OPTION, f"{s.name!r}: two different stations have this name")
        result.setdefault(s.name, s)
    return tuple(result.values())
