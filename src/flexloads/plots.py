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
from mpl_toolkits.mplot3d import Axes3D  # type: ignore[import-untyped]  # noqa: F401  ("3d" projection)

from flexloads.envelope.hull import ENVELOPE_NOISE, rounding_noise
from flexloads.loads.peaks import peak_loads
from flexloads.study.run import case_view, settings

# The paper's Fig. 10 panels: the first-order response and the controls.
RESPONSE_VARIABLES = ("pitch", "roll", "pitch_rate", "plunge_velocity",
                      "elevator", "aileron", "rudder", "throttle")  # fmt: skip
# The components of the paper's Figs. 12-14.
TIP_AND_ROOT_COMPONENTS = ("right_wing", "aft_fuselage", "right_tail")
ROOT_LOADS = ("shear", "bending", "torsion")
TRIM_VARIABLES = ("trim_pitch", "trim_elevator", "trim_throttle")
# The lifting surfaces of the paper's Figs. 5-6.
SHAPE_COMPONENTS = ("right_wing", "right_tail")
# Fig. 6's key points: marker and name shown.
TIP_POINT_MARKERS = {"leading_edge": ("<", "l.e."), "aerodynamic_centre": ("^", "a.c."),
                     "reference_axis": ("s", "r.a"), "elastic_axis": ("o", "e.a"),
                     "centre_of_mass": ("v", "c.g."), "trailing_edge": (">", "t.e.")}  # fmt: skip
# Figs. 8-9: the zero-order (rigid-body) velocities of the paper's procedure.
RIGID_BODY_VARIABLES = ("plunge_velocity_zero_order", "pitch_rate_zero_order")
# Fig. 11: the methods compared, and how each is drawn.
METHOD_STYLES = {"sfm": "-", "mdm": "--", "mam": ":"}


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


def _case_label(results: xr.Dataset, name: str) -> str:
    # A case by its e.a offset where it has one (the paper's Table 2 cases), else its name.
    offset = ea_offsets(results).get(name)
    return name if offset is None else f"e.a {1e3 * offset:+.0f} mm ({name})"


def trim_cases(results: xr.Dataset, variable: str) -> dict[str, xr.Dataset]:
    """The cases holding `variable`, one per distinct trim (e.a offset, airspeed, altitude).

    Cases flown about the same trim (two gusts at one e.a offset) share its static shape
    and its shape functions: the first of them stands for all.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results.
    variable : str
        A variable of `flexloads.study.shapes` (``static_twist``, ``asf_frequency``).

    Returns
    -------
    dict of str to xarray.Dataset
        Case name to its Dataset, in the study's order.
    """
    stored = settings(results)
    seen: set[tuple] = set()
    out = {}
    for name, one in cases(results).items():
        if variable not in one:
            continue
        key = tuple(stored[name].get(k) for k in ("ea_offset", "airspeed", "altitude"))
        if key not in seen:
            seen.add(key)
            out[name] = one
    return out


def _nodes_of(one: xr.Dataset, component: str) -> xr.Dataset:
    return one.isel(node=np.flatnonzero(one["node_component"].values.astype(str) == component))


def static_twist_figure(
    results: xr.Dataset, components: Sequence[str] = SHAPE_COMPONENTS
) -> Figure:
    """Static twist and deflection along wing and tail at trim, per e.a case (Fig. 5).

    Parameters
    ----------
    results : xarray.Dataset
        A study's results with `flexloads.study.shapes.trim_shape_dataset`'s variables.
    components : sequence of str, optional
        Components drawn, one column each; default the right wing and right tail.

    Returns
    -------
    matplotlib.figure.Figure
        Two rows: the twist (deg) and the deflection (m) against the station (m), one
        line per distinct trim.

    Raises
    ------
    ValueError
        When no case has the static shape of any of the components.
    """
    every = trim_cases(results, "static_twist")
    shown = [c for c in components if any(c in _values(one, "node_component")
                                           for one in every.values())]  # fmt: skip
    if not shown:
        raise ValueError(f"no case has the static shape of {', '.join(components)}")
    figure, axes = _figure(2, len(shown), 4.6 * len(shown), 6.0)
    for column, component in enumerate(shown):
        for name, one in every.items():
            nodes = _nodes_of(one, component)
            for row, variable in enumerate(("static_twist", "static_deflection")):
                ax = axes[row, column]
                ax.plot(nodes["node_station"], nodes[variable], "o-", markersize=3,
                        label=_case_label(results, name))  # fmt: skip
                ax.set_ylabel(label(nodes[variable], variable.replace("static_", "static ")))
                ax.set_xlabel(label(nodes["node_station"], "station along the r.a"))
                ax.set_title(component.replace("_", " "), fontsize="medium")
                ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize="small")
    figure.suptitle("Static twist and deflection at trim")
    return figure


def tip_section_figure(results: xr.Dataset, components: Sequence[str] = SHAPE_COMPONENTS) -> Figure:
    """Key points of the tip sections at trim, deformed, per e.a case (Fig. 6).

    Parameters
    ----------
    results : xarray.Dataset
        A study's results with the ``tip_point_*`` variables of
        `flexloads.study.shapes.trim_shape_dataset`.
    components : sequence of str, optional
        Tip sections drawn, one panel each; default the right wing and right tail.

    Returns
    -------
    matplotlib.figure.Figure
        Per component: the deformed chord line from leading to trailing edge and its key
        points (`TIP_POINT_MARKERS`), chordwise offset from the undeformed r.a point
        (m, positive aft) against the offset along the undeformed normal (m, up on a wing),
        one colour per distinct trim (the undeformed section lies on the chordwise axis:
        ``tip_point_chordwise``, ``tip_point_normal``).

    Raises
    ------
    ValueError
        When no case has the tip section of any of the components.
    """
    every = trim_cases(results, "tip_point_deformed_normal")
    shown = [c for c in components
             if any(c in _values(one, "tip_component") for one in every.values())]  # fmt: skip
    if not shown:
        raise ValueError(f"no case has the tip section of {', '.join(components)}")
    figure, axes = _figure(1, len(shown), 5.6 * len(shown), 4.2)
    colours = matplotlib.color_sequences["tab10"]
    for ax, component in zip(axes[0], shown, strict=True):
        for k, (name, one) in enumerate(every.items()):
            if component not in _values(one, "tip_component"):
                continue
            tip = one.sel(tip_component=component)
            points = [str(p) for p in tip["tip_point"].values]
            colour = colours[k % len(colours)]
            case = _case_label(results, name)
            x, y = tip["tip_point_deformed_chordwise"], tip["tip_point_deformed_normal"]
            ax.plot(x, y, color=colour, linewidth=1.0, label=case)
            for j, point in enumerate(points):
                marker, _ = TIP_POINT_MARKERS.get(point, ("x", point))
                ax.plot(float(x[j]), float(y[j]), marker, color=colour, markersize=5)
        names = ", ".join(f"{TIP_POINT_MARKERS[p][1]} {TIP_POINT_MARKERS[p][0]}"
                          for p in TIP_POINT_MARKERS)  # fmt: skip
        ax.set_title(f"{component.replace('_', ' ')} tip section ({names})", fontsize="small")
        ax.set_xlabel(label(tip["tip_point_deformed_chordwise"], "chordwise, positive aft"))
        ax.set_ylabel(label(tip["tip_point_deformed_normal"], "along the normal"))
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    figure.suptitle("Tip sections at trim: key points, deformed")
    return figure


def asf_amplitude(one: xr.Dataset) -> float:
    """The drawing scale of `asf_figure`: 0.15 of the aircraft's largest extent (m).

    Parameters
    ----------
    one : xarray.Dataset
        A case with the ``node_x``, ``node_y``, ``node_z`` coordinates.

    Returns
    -------
    float
        The largest node translation drawn (the shapes are scaled to 1 m).
    """
    extent = max(float(np.ptp(one[f"node_{a}"].values)) for a in ("x", "y", "z"))
    return 0.15 * extent


def asf_figure(results: xr.Dataset, count: int = 6, amplitude: float | None = None) -> Figure:
    """The first elastic aircraft shape functions drawn on the aircraft in 3-D (Fig. 7).

    Parameters
    ----------
    results : xarray.Dataset
        A study's results with `flexloads.study.shapes.asf_dataset`'s variables; the
        first case holding them is drawn.
    count : int, optional
        Shape functions drawn (default 6, the paper's).
    amplitude : float, optional
        Largest node translation drawn (m); default `asf_amplitude`.

    Returns
    -------
    matplotlib.figure.Figure
        One 3-D panel per shape function: every component's r.a undeformed (grey) and
        displaced by amplitude × ``asf_displacement`` (colour), body x forward, y
        starboard, and height up (−z); titled with its number, frequency and label.

    Raises
    ------
    ValueError
        When no case has shape functions.
    """
    every = trim_cases(results, "asf_displacement")
    if not every:
        raise ValueError("no case has aircraft shape functions (asf_displacement)")
    name, one = next(iter(every.items()))
    shown = [int(j) for j in one["asf"].values[:count]]
    scale = asf_amplitude(one) if amplitude is None else float(amplitude)
    columns = min(3, len(shown))
    rows = -(-len(shown) // columns)
    figure = Figure(figsize=(5.0 * columns, 4.2 * rows), layout="constrained")
    components = list(dict.fromkeys(str(c) for c in one["node_component"].values))
    colours = matplotlib.color_sequences["tab10"]
    for k, j in enumerate(shown):
        ax = figure.add_subplot(rows, columns, k + 1, projection="3d")
        shape = one.sel(asf=j)
        for c, component in enumerate(components):
            nodes = _nodes_of(shape, component)
            x, y, z = (nodes[f"node_{a}"].values for a in ("x", "y", "z"))
            d = nodes["asf_displacement"].transpose("node", "axis").values
            ax.plot(x, y, -z, color="0.7", linewidth=0.8)
            ax.plot(x + scale * d[:, 0], y + scale * d[:, 1], -(z + scale * d[:, 2]),
                    color=colours[c % len(colours)], linewidth=1.5, label=component)  # fmt: skip
        frequency = shape["asf_frequency"]
        text = str(shape["asf_label"].values) if "asf_label" in shape else ""
        ax.set_title(f"ASF {j}: {float(frequency):.2f} {frequency.attrs.get('units', '')}\n"
                     f"{text}", fontsize="small")  # fmt: skip
        ax.set_xlabel(label(one["node_x"], "x"))
        ax.set_ylabel(label(one["node_y"], "y"))
        ax.set_zlabel(label(one["node_z"], "height (-z)"))
        ax.set_aspect("equal")
        ax.view_init(elev=25.0, azim=-130.0)
    figure.suptitle(f"Aircraft shape functions ({_case_label(results, name)}; largest "
                    f"translation drawn {scale:.2g} m)")  # fmt: skip
    return figure


def rigid_body_velocities_figure(
    results: xr.Dataset, variables: Sequence[str] = RIGID_BODY_VARIABLES
) -> Figure:
    """The zero-order (rigid-body) plunge and pitch velocities against time (Figs. 8-9).

    Parameters
    ----------
    results : xarray.Dataset
        A study's results with gust cases flown by the paper's procedure
        (``method = "paper"``: ``<name>_zero_order`` variables).
    variables : sequence of str, optional
        Variables on ``time``, one panel each; default the plunge velocity (m/s, body z,
        positive down) and the pitch rate (deg/s) of the zero order.

    Returns
    -------
    matplotlib.figure.Figure
        One row of panels, one line per case.

    Raises
    ------
    ValueError
        When no case has any of them.
    """
    shown = [v for v in variables if time_cases(results, v)]
    if not shown:
        raise ValueError(f"no case has a time history of {', '.join(variables)}")
    figure, axes = _figure(1, len(shown), 5.0 * len(shown), 3.4)
    for ax, variable in zip(axes[0], shown, strict=True):
        for name, one in time_cases(results, variable).items():
            ax.plot(one["time"], one[variable], label=name, linewidth=1.0)
            ax.set_ylabel(label(one[variable], variable.replace("_", " ")))
            ax.set_xlabel(label(one["time"]))
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize="small")
    figure.suptitle("Rigid-body (zero-order) plunge and pitch velocities")
    return figure


def load_methods(one: xr.Dataset) -> list[str]:
    """The load recovery methods a case holds side by side (``load_method`` coordinate).

    Parameters
    ----------
    one : xarray.Dataset
        A case.

    Returns
    -------
    list of str
        The methods of ``load_incremental_by_method`` (``sfm``, ``mdm``, ``mam``), in
        order; empty without it.
    """
    if "load_incremental_by_method" not in one or "load_method" not in one.coords:
        return []
    return [str(m) for m in one["load_method"].values]


def root_shear_methods_figure(
    results: xr.Dataset,
    components: Sequence[str] = TIP_AND_ROOT_COMPONENTS,
    load: str = "shear",
) -> Figure:
    """Root shear increments by summation of forces against mode displacement (Fig. 11).

    Parameters
    ----------
    results : xarray.Dataset
        A study's results whose gust cases hold ``load_incremental_by_method`` with both
        ``sfm`` and ``mdm`` (and ``mam`` where stored, drawn too).
    components : sequence of str, optional
        Components whose ``COMPONENT@root`` station is drawn, one panel each.
    load : str, optional
        The load component (default shear).

    Returns
    -------
    matplotlib.figure.Figure
        One panel per component: per case one colour, per method one line style
        (`METHOD_STYLES`).

    Raises
    ------
    ValueError
        When no case holds both SFM and MDM at any of the roots.
    """
    every = {name: one for name, one in time_cases(results, "load_incremental_by_method").items()
             if {"sfm", "mdm"} <= set(load_methods(one))}  # fmt: skip
    shown = [c for c in components if any(f"{c}@root" in _values(one, "station")
                                          for one in every.values())]  # fmt: skip
    if not shown:
        raise ValueError("no case holds the loads by both SFM and MDM at "
                         f"{', '.join(c + '@root' for c in components)}")  # fmt: skip
    figure, axes = _figure(1, len(shown), 5.0 * len(shown) + 2.0, 3.6)
    colours = matplotlib.color_sequences["tab10"]
    for ax, component in zip(axes[0], shown, strict=True):
        station = f"{component}@root"
        for k, (name, one) in enumerate(every.items()):
            if station not in _values(one, "station"):
                continue
            by = one["load_incremental_by_method"].sel(station=station, load=load)
            for method in load_methods(one):
                ax.plot(one["time"], by.sel(load_method=method), METHOD_STYLES.get(method, "-."),
                        color=colours[k % len(colours)], linewidth=1.0,
                        label=f"{name} {method.upper()}")  # fmt: skip
        ax.set_title(station, fontsize="medium")
        ax.set_ylabel(f"root {load} increment ({load_units(next(iter(every.values())), load)})")
        ax.set_xlabel(label(next(iter(every.values()))["time"]))
        ax.grid(alpha=0.3)
    # one legend for the panels, outside them: cases × methods make many lines
    handles, names = axes[0, 0].get_legend_handles_labels()
    figure.legend(handles, names, loc="outside right upper", fontsize="x-small")
    figure.suptitle(f"Root {load}: summation of forces against mode displacement")
    return figure


def flutter_cases(results: xr.Dataset) -> dict[str, xr.Dataset]:
    """The cases with a flutter sweep (``flutter_damping`` over ``speed``), in order.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results.

    Returns
    -------
    dict of str to xarray.Dataset
        Case name to its Dataset.
    """
    return {name: one for name, one in cases(results).items()
            if "flutter_damping" in one and "speed" in one["flutter_damping"].dims}  # fmt: skip


def flutter_figure(results: xr.Dataset) -> Figure:
    """V-g and V-f: damping and frequency of each mode against airspeed, per flutter case.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results with flutter cases: ``flutter_damping`` and
        ``flutter_frequency`` (Hz) over (speed, flutter_mode), ``speed`` (m/s); the scalar
        ``flutter_speed`` (m/s, NaN when none in the sweep) marked where finite.

    Returns
    -------
    matplotlib.figure.Figure
        One row per flutter case: V-g left, V-f right, one line per mode.

    Raises
    ------
    ValueError
        When no case is a flutter sweep.
    """
    every = flutter_cases(results)
    if not every:
        raise ValueError("no case has a flutter sweep (flutter_damping over speed)")
    figure, axes = _figure(len(every), 2, 11.0, 3.6 * len(every))
    for row, (name, one) in zip(axes, every.items(), strict=True):
        speed = one["speed"]
        keep = np.isfinite(speed.values)
        for variable, ax in zip(("flutter_damping", "flutter_frequency"), row, strict=True):
            values = one[variable].transpose("speed", "flutter_mode")
            for m, mode in enumerate(values["flutter_mode"].values):
                ax.plot(speed.values[keep], values.values[keep, m], linewidth=1.0,
                        label=str(mode))  # fmt: skip
            ax.set_ylabel(label(one[variable], variable.removeprefix("flutter_")))
            ax.set_xlabel(label(speed, "airspeed"))
            ax.set_title(name, fontsize="medium")
            ax.grid(alpha=0.3)
            if "flutter_speed" in one and np.isfinite(float(one["flutter_speed"])):
                ax.axvline(float(one["flutter_speed"]), color="k", linestyle="--",
                           linewidth=0.8, label="flutter speed")  # fmt: skip
        row[0].axhline(0.0, color="0.5", linewidth=0.6)
        row[1].legend(fontsize="x-small", ncols=2)
    figure.suptitle("V-g and V-f")
    return figure


def _method_increment(one: xr.Dataset, method: str) -> xr.DataArray | None:
    # A case's load increments by `method`: from the by-method variable, else the first
    # method's own when it is that one.
    if method in load_methods(one):
        return one["load_incremental_by_method"].sel(load_method=method)
    if "load_incremental" in one and one["load_incremental"].attrs.get("method") == method:
        return one["load_incremental"]
    return None


def retained_groups(results: xr.Dataset) -> list[dict[int, str]]:
    """Gust cases that differ only in MAM's retained ASF count, grouped.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results.

    Returns
    -------
    list of dict of int to str
        Per group of two or more counts (the cases' settings equal but for ``retained``):
        count to case name, ascending.
    """
    stored = settings(results)
    groups: dict[str, dict[int, str]] = {}
    for name, one in time_cases(results, "load_incremental").items():
        if "load_retained" not in one or _method_increment(one, "mam") is None:
            continue
        rest = {k: v for k, v in stored[name].items() if k != "retained"}
        key = repr(sorted(rest.items()))
        groups.setdefault(key, {})[int(one["load_retained"])] = name
    return [dict(sorted(g.items())) for g in groups.values() if len(g) >= 2]


def asf_convergence_figure(
    results: xr.Dataset,
    components: Sequence[str] = TIP_AND_ROOT_COMPONENTS,
    loads: Sequence[str] = ROOT_LOADS,
) -> Figure:
    """Peak root-load increments by MAM against the number of retained ASF.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results with gust cases equal but for MAM's ``retained`` count
        (`retained_groups`): ``load_retained`` and the MAM increments.
    components : sequence of str, optional
        Components whose ``COMPONENT@root`` station is drawn, one line each.
    loads : sequence of str, optional
        Load components, one panel each.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per load: the largest |increment| over time against the count, one line
        per component and group; SFM's peak (count-free) dashed where the cases hold it.

    Raises
    ------
    ValueError
        When no cases differ only in the retained count.
    """
    groups = retained_groups(results)
    if not groups:
        raise ValueError("no gust cases differ only in MAM's retained ASF count")
    every = cases(results)
    figure, axes = _figure(1, len(loads), 4.6 * len(loads), 3.6)
    colours = matplotlib.color_sequences["tab10"]
    for ax, load in zip(axes[0], loads, strict=True):
        k = 0
        for group in groups:
            counts = list(group)
            for component in components:
                station = f"{component}@root"
                first = every[group[counts[0]]]
                if station not in _values(first, "station"):
                    continue
                peaks = []
                for count in counts:
                    mam = _method_increment(every[group[count]], "mam")
                    assert mam is not None  # retained_groups kept only cases with MAM loads
                    peaks.append(float(np.nanmax(np.abs(mam.sel(station=station, load=load)))))
                if not np.isfinite(peaks).any():
                    continue
                colour = colours[k % len(colours)]
                k += 1
                ax.plot(counts, peaks, "o-", color=colour, label=f"{station} MAM")
                sfm = _method_increment(first, "sfm")
                if sfm is not None:
                    ax.axhline(float(np.nanmax(np.abs(sfm.sel(station=station, load=load)))),
                               color=colour, linestyle="--", linewidth=0.8,
                               label=f"{station} SFM")  # fmt: skip
        ax.set_xlabel("retained elastic ASF")
        ax.set_ylabel(f"peak |{load} increment| ({load_units(first, load)})")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize="x-small")
    figure.suptitle("Convergence of the root loads with the number of retained ASF (MAM)")
    return figure


# The envelope file's correlated-load pairs (docs/envelope.md, "The envelope file").


def hull_vertices(envelope: xr.Dataset, station: int, pair: int) -> tuple[
        np.ndarray, np.ndarray, list[str], list[str]]:  # fmt: skip
    """The hull of one station and pair as an envelope file stores it.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file (`flexloads envelope`, docs/envelope.md).
    station : int
        Index along ``station``.
    pair : int
        Index along ``pair`` (``bending_torsion``, ``shear_bending``).

    Returns
    -------
    x, y : ndarray, shape (hull_size,)
        The vertices, counter-clockwise (N or N m: ``hull_x_units``, ``hull_y_units``).
    case : list of str
        The case of each vertex (``hull_case``).
    instant : list of str
        The extreme of that case it was taken at (``hull_instant``).
    """
    size = int(envelope["hull_size"].values[station, pair])
    x = np.asarray(envelope["hull_x"].values[station, pair, :size], dtype=float)
    y = np.asarray(envelope["hull_y"].values[station, pair, :size], dtype=float)
    case = [str(c) for c in envelope["hull_case"].values[station, pair, :size]]
    instant = [str(i) for i in envelope["hull_instant"].values[station, pair, :size]]
    return x, y, case, instant


def envelope_extremes(envelope: xr.Dataset, station: int, pair: int) -> list[
        tuple[float, float, str, str]]:  # fmt: skip
    """The envelope's max and min of the pair's two loads, as points of the pair's plane.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file.
    station : int
        Index along ``station``.
    pair : int
        Index along ``pair``.

    Returns
    -------
    list of (float, float, str, str)
        For the x load's max and min, then the y load's: the correlated (x, y) loads at
        that instant (``envelope_correlated``, N or N m), what it is (``"max bending"``)
        and its case (``envelope_case``). Loads the station lacks are left out.
    """
    loads = [str(v) for v in envelope["load"].values]
    correlated = [str(v) for v in envelope["correlated"].values]
    extremes = [str(v) for v in envelope["extreme"].values]
    x_load = str(envelope["hull_x_load"].values[pair])
    y_load = str(envelope["hull_y_load"].values[pair])
    at = envelope["envelope_correlated"].values[station]  # (load, extreme, correlated)
    points = []
    for load in (x_load, y_load):
        for e, extreme in enumerate(extremes):
            i = loads.index(load)
            x = float(at[i, e, correlated.index(x_load)])
            y = float(at[i, e, correlated.index(y_load)])
            if np.isfinite(x) and np.isfinite(y):
                case = str(envelope["envelope_case"].values[station, i, e])
                points.append((x, y, f"{extreme} {load}", case))
    return points


def envelope_noise(envelope: xr.Dataset, station: int) -> bool:
    """Whether every envelope load of a station is rounding noise.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file.
    station : int
        Index along ``station``.

    Returns
    -------
    bool
        True when every finite ``envelope_load`` of the station is at most
        `ENVELOPE_NOISE` of the largest envelope load of its unit over all stations (a
        fin's loads in a vertical gust of a symmetric aircraft).
    """
    values = np.asarray(envelope["envelope_load"].values, dtype=float)  # (s, load, extreme)
    noise = rounding_noise(values, envelope["load_units"].values, ENVELOPE_NOISE)[station]
    absent = ~np.isfinite(values[station]).any(axis=-1)
    return bool(np.all(noise | absent))


def potato_figure(envelope: xr.Dataset, station: int) -> Figure:
    """The correlated-loads ("potato") plot of one monitoring station from an envelope file.

    One panel per ``pair`` (bending against torsion, shear against bending): the convex
    hull of the file (``hull_x``, ``hull_y``, its first ``hull_size`` vertices, closed) as
    a line with ``gid`` ``"hull"``, its vertices as points (``gid`` ``"vertices"``), the
    cloud it was taken over (`flexloads.envelope.sweep.hull_points`, grey, where the file
    has the cases) and the envelope's max and min of the pair's two loads marked
    (``gid`` ``"extremes"``) and annotated with what they are and their case. Axes in the
    file's units (``hull_x_units``, ``hull_y_units``).

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file (docs/envelope.md, "The envelope file").
    station : int
        Index along ``station``.

    Returns
    -------
    matplotlib.figure.Figure
        One row of ``pair`` panels; ``figure.axes[p]`` is pair ``p``.
    """
    from flexloads.envelope.sweep import hull_points  # the cloud: the file's cases alone

    name = str(envelope["station"].values[station])
    pairs = [str(p) for p in envelope["pair"].values]
    figure, axes = _figure(1, len(pairs), 6.0 * len(pairs), 5.2)
    cloud_ok = all(k in envelope for k in ("case_correlated", "case_support_x",
                                           "case_support_y", "case_name"))  # fmt: skip
    for p in range(len(pairs)):
        ax = axes[0, p]
        x_load = str(envelope["hull_x_load"].values[p])
        y_load = str(envelope["hull_y_load"].values[p])
        if cloud_ok:
            cx, cy, _, _ = hull_points(envelope, station, (x_load, y_load))
            ax.plot(cx, cy, ".", color="0.75", markersize=3, gid="cloud",
                    label="correlated loads of every case")  # fmt: skip
        x, y, _, _ = hull_vertices(envelope, station, p)
        if x.size:
            ring = np.append(np.arange(x.size), 0)
            ax.plot(x[ring], y[ring], "-", color="tab:blue", linewidth=1.2, gid="hull",
                    label=f"convex hull ({x.size} vertices)")  # fmt: skip
            ax.plot(x, y, "o", color="tab:blue", markersize=3.5, gid="vertices", zorder=4)
        marks = envelope_extremes(envelope, station, p)
        if marks:
            mx = [m[0] for m in marks]
            my = [m[1] for m in marks]
            ax.plot(mx, my, "s", markerfacecolor="none", markeredgecolor="tab:red",
                    markersize=8, gid="extremes", label="envelope max / min")  # fmt: skip
            for px, py, dx, dy, text in _extreme_labels(marks):
                ax.annotate(text, (px, py), fontsize="x-small", xytext=(dx, dy),
                            textcoords="offset points", ha="left" if dx >= 0 else "right",
                            va="center", arrowprops={"arrowstyle": "-", "color": "0.5",
                                        "linewidth": 0.5})  # fmt: skip
        ax.set_xlabel(f"{x_load} ({envelope['hull_x_units'].values[p]})")
        ax.set_ylabel(f"{y_load} ({envelope['hull_y_units'].values[p]})")
        ax.set_title(f"{name}: {y_load} against {x_load} (total)", fontsize="medium")
        ax.grid(alpha=0.3)
        ax.margins(x=0.35, y=0.12)  # room for the labels of the extremes
        ax.legend(fontsize="x-small", loc="best")
    if envelope_noise(envelope, station):
        figure.suptitle(f"{name}: every load is rounding noise (at most "
                        f"{ENVELOPE_NOISE:g} of the largest of its unit)",
                        fontsize="small")  # fmt: skip
    return figure


def _extreme_labels(marks: list[tuple[float, float, str, str]]) -> list[
        tuple[float, float, float, float, str]]:  # fmt: skip
    # One label per point and case (a max shear and max bending of one instant share it),
    # pushed away from the middle of the marks and stacked where labels would overlap.
    mx, my = np.array([m[0] for m in marks]), np.array([m[1] for m in marks])
    span_x = float(np.ptp(mx)) or 1.0
    span_y = float(np.ptp(my)) or 1.0
    merged: list[list] = []
    for px, py, what, case in marks:
        for one in merged:
            if (one[3] == case and abs(one[0] - px) <= 1e-3 * span_x
                    and abs(one[1] - py) <= 1e-3 * span_y):  # fmt: skip
                one[2].append(what)
                break
        else:
            merged.append([px, py, [what], case])
    middle_x, middle_y = float(mx.mean()), float(my.mean())
    out: list[tuple[float, float, float, float, str]] = []
    for px, py, whats, case in merged:
        right, up = px >= middle_x, py >= middle_y
        near = sum(1 for o in out if abs(o[0] - px) <= 0.1 * span_x
                   and abs(o[1] - py) <= 0.1 * span_y)  # fmt: skip
        dy = 22.0 * near * (1 if up else -1)
        out.append((px, py, 12.0 if right else -12.0, dy, f"{', '.join(whats)}\n{case}"))
    return out


def vertex_pixels(figure: Figure, envelope: xr.Dataset, station: int,
                  dpi: int = 100) -> list[tuple[int, int, str]]:  # fmt: skip
    """Where the hull vertices of a `potato_figure` lie in its PNG, and what each is.

    Call it after `png` (the layout is fixed when the figure is drawn).

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The station's `potato_figure`, already rendered by ``png(figure, dpi)``.
    envelope : xarray.Dataset
        The envelope file it was drawn from.
    station : int
        Index along ``station``.
    dpi : int, optional
        The dots per inch it was rendered at.

    Returns
    -------
    list of (int, int, str)
        Per vertex of every pair: its pixel column and row (from the image's top left)
        and a title: pair, vertex number, (x, y) with units, case and instant.
    """
    width, height = figure.get_size_inches() * dpi
    scale = dpi / figure.dpi
    out = []
    for p, pair in enumerate(envelope["pair"].values):
        ax = figure.axes[p]
        x, y, case, instant = hull_vertices(envelope, station, p)
        ux, uy = envelope["hull_x_units"].values[p], envelope["hull_y_units"].values[p]
        for k in range(x.size):
            px, py = ax.transData.transform((x[k], y[k])) * scale
            if not (0 <= px <= width and 0 <= py <= height):
                continue
            title = (f"{pair} vertex {k + 1}: ({x[k]:.6g} {ux}, {y[k]:.6g} {uy}) "
                     f"{case[k]}, {instant[k]}")  # fmt: skip
            out.append((round(float(px)), round(float(height - py)), title))
    return out


def envelope_history_figure(envelope: xr.Dataset, loads: Sequence[str] = ROOT_LOADS) -> Figure:
    """The named cases' total loads over time from an envelope file, their extremes marked.

    One row per named case (``history``), one panel per load: ``history_load_total`` at
    every monitoring station against ``history_time`` (a line per station, ``gid`` the
    station's name), and the case's own max and min of the sweep (``case_load`` at
    ``case_time``) as points (``gid`` ``"<station> extremes"``), which the lines reach.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file with named cases (``histories`` of the study).
    loads : sequence of str, optional
        The loads drawn; default shear, bending, torsion.

    Returns
    -------
    matplotlib.figure.Figure
        ``history`` rows × ``len(loads)`` panels.

    Raises
    ------
    ValueError
        When the file holds no history.
    """
    if "history_load_total" not in envelope or envelope.sizes.get("history", 0) == 0:
        raise ValueError("the envelope file holds no named case's history")
    names = [str(n) for n in envelope["history"].values]
    cases = [str(c) for c in envelope["case_name"].values]
    all_loads = [str(v) for v in envelope["load"].values]
    units = [str(v) for v in envelope["load_units"].values]
    stations = [str(s) for s in envelope["station"].values]
    colours = matplotlib.color_sequences["tab10"]
    figure, axes = _figure(len(names), len(loads), 4.6 * len(loads), 3.4 * len(names))
    for h, name in enumerate(names):
        time = envelope["history_time"].values[h]
        k = cases.index(name) if name in cases else None
        for c, load in enumerate(loads):
            ax = axes[h, c]
            i = all_loads.index(load)
            for s, station in enumerate(stations):
                series = envelope["history_load_total"].values[h, :, s, i]
                if not np.isfinite(series).any():
                    continue
                colour = colours[s % len(colours)]
                ax.plot(time, series, color=colour, linewidth=1.0, gid=station, label=station)
                if k is not None:
                    at = envelope["case_time"].values[k, s, i]  # (extreme,)
                    value = envelope["case_load"].values[k, s, i]
                    ax.plot(at, value, "o", color=colour, markersize=4, gid=f"{station} extremes")
            ax.set_xlabel(f"time ({envelope['history_time'].attrs.get('units', 's')})")
            ax.set_ylabel(f"{load} ({units[i]})")
            ax.set_title(f"{name}: {load} (total)", fontsize="small")
            ax.grid(alpha=0.3)
        axes[h, 0].legend(fontsize="x-small")
    return figure
