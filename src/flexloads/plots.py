"""Figures of a study's results: small pure functions, results Dataset in, Figure out.

Each function takes a results Dataset (`flexloads.study.open_results`, either layout of
docs/studies.md) and returns a `matplotlib.figure.Figure` built without pyplot, so that
nothing is left in a global figure registry and any backend-less process (the report, a
test) can draw; `png` renders one. Axis labels carry the units stored in the Dataset (the
variables' ``units`` attributes, the loads' ``units`` coordinate). docs/report.md lists
the figures.
"""

from __future__ import annotations

import io
from collections.abc import Sequence

import matplotlib
import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from flexloads.loads.peaks import peak_loads
from flexloads.study.run import case_view, settings

# The paper's Fig. 10 panels: the first-order response and the controls.
RESPONSE_VARIABLES = ("pitch", "roll", "pitch_rate", "plunge_velocity",
                      "elevator", "aileron", "rudder", "throttle")  # fmt: skip
# The components of the paper's Figs. 12-14.
TIP_AND_ROOT_COMPONENTS = ("right_wing", "aft_fuselage", "right_tail")
ROOT_LOADS = ("shear", "bending", "torsion")
TRIM_VARIABLES = ("trim_pitch", "trim_elevator", "trim_throttle")


def case_names(results: xr.Dataset) -> list[str]:
    """The study's case names, in order.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results.

    Returns
    -------
    list of str
        The ``cases`` attribute, split.
    """
    return [name for name in str(results.attrs["cases"]).split(",") if name]


def cases(results: xr.Dataset) -> dict[str, xr.Dataset]:
    """Every case under its own variable names (`flexloads.study.run.case_view`).

    Parameters
    ----------
    results : xarray.Dataset
        A study's results.

    Returns
    -------
    dict of str to xarray.Dataset
        Case name to its Dataset, in the study's order.
    """
    return {name: case_view(results, name) for name in case_names(results)}


def label(variable: xr.DataArray, name: str | None = None) -> str:
    """An axis label: the variable's name and its units, ``"pitch (deg)"``.

    Parameters
    ----------
    variable : xarray.DataArray
        The variable; its ``units`` attribute (absent: no units shown; ``"1"``: none).
    name : str, optional
        The name shown; default the variable's, underscores as spaces.

    Returns
    -------
    str
        The label.
    """
    shown = name if name is not None else str(variable.name).replace("_", " ")
    units = variable.attrs.get("units")
    return f"{shown} ({units})" if units and units != "1" else shown


def load_units(one: xr.Dataset, load: str) -> str:
    """The units of one load component of a case (``"N"`` or ``"N m"``).

    Parameters
    ----------
    one : xarray.Dataset
        A case's Dataset with a ``load`` dimension and a ``units`` or ``load_units``
        coordinate along it.
    load : str
        The load component (``"bending"``).

    Returns
    -------
    str
        Its units; ``""`` where the Dataset does not say.
    """
    for name in ("units", "load_units"):
        if name in one.coords and one[name].dims == ("load",):
            return str(one[name].sel(load=load).values)
    return ""


def time_cases(results: xr.Dataset, variable: str) -> dict[str, xr.Dataset]:
    """The cases with a time history of `variable` (gust cases), in order.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results.
    variable : str
        A variable on ``time``.

    Returns
    -------
    dict of str to xarray.Dataset
        Case name to its Dataset.
    """
    return {name: one for name, one in cases(results).items()
            if variable in one and "time" in one[variable].dims}  # fmt: skip


def png(figure: Figure, dpi: int = 100) -> bytes:
    """A figure rendered as PNG (Agg).

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    dpi : int, optional
        Dots per inch.

    Returns
    -------
    bytes
        The PNG file's bytes.
    """
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()


def _figure(rows: int, columns: int, width: float, height: float) -> tuple[Figure, np.ndarray]:
    figure = Figure(figsize=(width, height), layout="constrained")
    axes = np.atleast_2d(figure.subplots(rows, columns, squeeze=False))
    return figure, axes


def response_figure(results: xr.Dataset, variables: Sequence[str] = RESPONSE_VARIABLES) -> Figure:
    """The response and controls against time, one line per case (the paper's Fig. 10).

    Parameters
    ----------
    results : xarray.Dataset
        A study's results with gust cases.
    variables : sequence of str, optional
        Variables on ``time`` drawn, one panel each (those no case has are left out).
        Default: pitch, roll, pitch rate, plunge velocity, elevator, aileron, rudder,
        throttle (increments about the trim; with ``method = "paper"`` the zero plus the
        first order).

    Returns
    -------
    matplotlib.figure.Figure
        Two rows of panels.

    Raises
    ------
    ValueError
        When no case has any of the variables.
    """
    shown = [v for v in variables if time_cases(results, v)]
    if not shown:
        raise ValueError(f"no case has a time history of {', '.join(variables)}")
    columns = min(4, len(shown))
    rows = -(-len(shown) // columns)
    figure, axes = _figure(rows, columns, 3.6 * columns, 2.8 * rows)
    for ax, variable in zip(axes.flat, shown, strict=False):
        for name, one in time_cases(results, variable).items():
            ax.plot(one["time"], one[variable], label=name, linewidth=1.0)
            ax.set_ylabel(label(one[variable]))
            ax.set_xlabel(label(one["time"]))
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(shown) :]:
        ax.set_visible(False)
    axes.flat[0].legend(fontsize="small")
    figure.suptitle("Response and controls about the trim")
    return figure


def tips_and_root_loads_figure(
    results: xr.Dataset, components: Sequence[str] = TIP_AND_ROOT_COMPONENTS
) -> Figure:
    """Tip deflection and twist, root shear, bending and torsion increments per component.

    The counterparts of the paper's Figs. 12-14: one row per component, one line per case.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results with gust cases (``tip_deflection``, ``tip_twist`` over
        (component, time), ``load_incremental`` over (time, station, load)).
    components : sequence of str, optional
        Components drawn (their ``COMPONENT@root`` station for the loads); those no case
        has are left out. Default right wing, aft fuselage, right tail.

    Returns
    -------
    matplotlib.figure.Figure
        One row per component, five columns.

    Raises
    ------
    ValueError
        When no case has any of the components.
    """
    every = time_cases(results, "tip_deflection") | time_cases(results, "load_incremental")
    shown = [c for c in components
             if any(c in _values(one, "component") or f"{c}@root" in _values(one, "station")
                    for one in every.values())]  # fmt: skip
    if not shown:
        raise ValueError(f"no case has tip motions or root loads of {', '.join(components)}")
    figure, axes = _figure(len(shown), 5, 17.0, 2.7 * len(shown))
    for row, component in zip(axes, shown, strict=True):
        for name, one in every.items():
            for ax, variable in zip(row[:2], ("tip_deflection", "tip_twist"), strict=True):
                if variable in one and component in _values(one, "component"):
                    series = one[variable].sel(component=component)
                    ax.plot(one["time"], series, label=name, linewidth=1.0)
                    ax.set_ylabel(label(one[variable]))
            station = f"{component}@root"
            if "load_incremental" in one and station in _values(one, "station"):
                for ax, load in zip(row[2:], ROOT_LOADS, strict=True):
                    series = one["load_incremental"].sel(station=station, load=load)
                    ax.plot(one["time"], series, label=name, linewidth=1.0)
                    ax.set_ylabel(f"root {load} increment ({load_units(one, load)})")
        times = next(iter(every.values()))["time"]
        for ax in row:
            ax.set_title(component.replace("_", " "), fontsize="medium")
            ax.set_xlabel(label(times))
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize="small")
    figure.suptitle("Tip motions and root load increments")
    return figure


def correlated_loads_figure(
    results: xr.Dataset, station: str | None = None, x: str = "bending", y: str = "torsion"
) -> Figure:
    """Correlated loads at a station: one load against another (the "potato" plot).

    For each case the history of the total loads (1-g + incremental) as a thin line, and
    the correlated loads at every peak (`flexloads.loads.peaks.peak_loads`: both loads at
    the instant any load at the station reaches its max or min) as points, their convex
    envelope drawn through them.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results with gust cases and station loads.
    station : str, optional
        The station; default the first whose name ends in ``wing@root``.
    x, y : str, optional
        The load components on the axes; default bending and torsion.

    Returns
    -------
    matplotlib.figure.Figure
        One panel.

    Raises
    ------
    ValueError
        When no case has loads at that station.
    """
    every = {name: one for name, one in time_cases(results, "load_incremental").items()
             if "load_1g" in one}  # fmt: skip
    if station is None:
        roots = [s for one in every.values() for s in _values(one, "station")
                 if s.endswith("wing@root")]  # fmt: skip
        station = roots[0] if roots else "wing@root"
    every = {n: one for n, one in every.items() if station in _values(one, "station")}
    if not every:
        raise ValueError(f"no case has time histories of the loads at station {station}")
    figure, axes = _figure(1, 1, 6.4, 5.0)
    ax = axes[0, 0]
    colours = matplotlib.color_sequences["tab10"]
    for k, (name, one) in enumerate(every.items()):
        colour = colours[k % len(colours)]
        total = one["load_1g"] + one["load_incremental"]
        at = total.sel(station=station)
        ax.plot(at.sel(load=x), at.sel(load=y), color=colour, linewidth=0.6, alpha=0.6)
        peaks = peak_loads(one).sel(station=station)["correlated_load_at_peak"]
        px = peaks.sel(correlated_load=x).values.ravel()
        py = peaks.sel(correlated_load=y).values.ravel()
        keep = np.isfinite(px) & np.isfinite(py)
        px, py = px[keep], py[keep]
        ax.plot(px, py, "o", color=colour, markersize=4, label=name)
        if px.size >= 3:
            # the envelope in angle order about the centroid: a convex polygon of corners
            order = np.argsort(np.arctan2(py - py.mean(), px - px.mean()))
            ring = np.append(order, order[0])
            ax.plot(px[ring], py[ring], color=colour, linewidth=1.0, linestyle="--")
    units = next(iter(every.values()))
    ax.set_xlabel(f"{x} ({load_units(units, x)})")
    ax.set_ylabel(f"{y} ({load_units(units, y)})")
    ax.set_title(f"Correlated loads at {station} (total)", fontsize="medium")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    return figure


def ea_offsets(results: xr.Dataset) -> dict[str, float]:
    """Each case's elastic-axis offset from the study's settings (m, positive aft).

    Parameters
    ----------
    results : xarray.Dataset
        A study's results.

    Returns
    -------
    dict of str to float
        Case name to its ``ea_offset``; cases without one (the model as it is) absent.
    """
    return {name: float(s["ea_offset"]) for name, s in settings(results).items()
            if s.get("ea_offset") is not None}  # fmt: skip


def varies_ea_offset(results: xr.Dataset) -> bool:
    """Whether the study's cases have two or more elastic-axis offsets.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results.

    Returns
    -------
    bool
        True when `trim_figure` has something to draw.
    """
    return len(set(ea_offsets(results).values())) >= 2


def trim_figure(results: xr.Dataset, variables: Sequence[str] = TRIM_VARIABLES) -> Figure:
    """Trim values against the elastic-axis position (the paper's Fig. 4).

    Parameters
    ----------
    results : xarray.Dataset
        A study's results whose cases have two or more ``ea_offset`` values.
    variables : sequence of str, optional
        Trim variables drawn, one panel each; default pitch, elevator, throttle.

    Returns
    -------
    matplotlib.figure.Figure
        One row of panels, a point per distinct offset (cases sharing one share its trim).

    Raises
    ------
    ValueError
        When the study does not vary the e.a offset.
    """
    offsets = ea_offsets(results)
    if len(set(offsets.values())) < 2:
        raise ValueError("the study's cases do not vary ea_offset")
    every = cases(results)
    figure, axes = _figure(1, len(variables), 3.8 * len(variables), 3.2)
    for ax, variable in zip(axes[0], variables, strict=True):
        points = {offsets[n]: float(every[n][variable]) for n in offsets if variable in every[n]}
        xs = np.array(sorted(points))
        ax.plot(1e3 * xs, [points[v] for v in xs], "o-")
        some = next(every[n][variable] for n in offsets if variable in every[n])
        ax.set_ylabel(label(some, variable.removeprefix("trim_")))
        ax.set_xlabel("e.a offset from the r.a, positive aft (mm)")
        ax.grid(alpha=0.3)
    figure.suptitle("Trim against the elastic-axis position")
    return figure


def _values(one: xr.Dataset, coordinate: str) -> list[str]:
    return [str(v) for v in one[coordinate].values] if coordinate in one.coords else []
