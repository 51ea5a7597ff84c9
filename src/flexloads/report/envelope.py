"""One self-contained HTML page of an envelope file (`flexloads envelope`, docs/report.md).

Everything comes from the envelope file alone (docs/envelope.md, "The envelope file"): the
study's settings from its attributes and per-case variables, the envelope table from
``envelope_*``, the correlated-loads ("potato") plots and their vertex tables from the
hulls (``hull_*``). Figures are base64 PNG ``data:`` URIs; each hull vertex carries its
case as the title of an image-map area (shown on hover).
"""

from __future__ import annotations

import base64
import html
import math
from pathlib import Path

import numpy as np
import xarray as xr

from flexloads import plots
from flexloads.envelope.hull import ENVELOPE_NOISE, noise_hulls, rounding_noise
from flexloads.files import write_text_atomically
from flexloads.report.html import (
    _figure_html,
    _table,
    number,
    page_html,
    provenance_html,
    scale_of,
    shown,
)

# What a page needs of the file; a file holding ``envelope_load`` but not these is refused.
ENVELOPE_VARIABLES = ("envelope_load", "envelope_case", "envelope_time", "envelope_correlated",
                      "case_name", "case_kind", "hull_x", "hull_y", "hull_case",
                      "hull_instant", "hull_size")  # fmt: skip
# The variable that would say which cases were scaled from another's solution (linearity).
SHARED_VARIABLE = "case_shared"
NOISE_CASE = "(rounding noise)"
DPI = 100
# A potato plot at its own size (the image map's areas are in its pixels), scrolled
# sideways in a narrow window rather than scaled.
POTATO_STYLE = "figure.potato { overflow-x: auto; } figure.potato img { max-width: none; }\n"


def is_envelope(dataset: xr.Dataset) -> bool:
    """Whether a Dataset is an envelope file (it holds ``envelope_load``).

    Parameters
    ----------
    dataset : xarray.Dataset
        A netCDF file read back.

    Returns
    -------
    bool
        True for a file of `flexloads envelope` (complete or not: see `missing`).
    """
    return "envelope_load" in dataset.data_vars


def missing_variables(envelope: xr.Dataset) -> list[str]:
    """The variables of `ENVELOPE_VARIABLES` and the coordinates a page needs that a file lacks.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file.

    Returns
    -------
    list of str
        Their names, in the order of `ENVELOPE_VARIABLES`, then the coordinates
        (``station``, ``load``, ``load_units``, ``extreme``, ``correlated``, ``pair``,
        ``hull_x_load``, ``hull_y_load``, ``hull_x_units``, ``hull_y_units``).
    """
    coords = ("station", "load", "load_units", "extreme", "correlated", "pair",
              "hull_x_load", "hull_y_load", "hull_x_units", "hull_y_units")  # fmt: skip
    return ([k for k in ENVELOPE_VARIABLES if k not in envelope.data_vars]
            + [k for k in coords if k not in envelope.coords])  # fmt: skip


def _largest_of_units(envelope: xr.Dataset) -> dict[str, float]:
    values = np.asarray(envelope["envelope_load"].values, dtype=float)
    units = envelope["load_units"].values.astype(str)
    return {u: scale_of(values[:, units == u]) for u in set(units)}


def envelope_rows(envelope: xr.Dataset) -> list[list[str]]:
    """The envelope table: one row per station, load and extreme the station has.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file.

    Returns
    -------
    list of list of str
        Per row: station, load (units), ``max`` or ``min``, the envelope value, its case,
        its time (s; ``–`` for a continuous case) and the five correlated loads at that
        instant (``correlated`` order). Numbers to six digits; a value at most
        `flexloads.ENVELOPE_NOISE` of the largest envelope load of its unit (every
        station; both extremes of the row within it:
        `flexloads.envelope.hull.rounding_noise`) is rounding noise: shown ``0``, its case
        as ``(rounding noise)`` (the file keeps it); correlated loads against the largest
        of their own unit.
    """
    loads = [str(v) for v in envelope["load"].values]
    units = [str(v) for v in envelope["load_units"].values]
    of_unit = dict(zip(loads, units, strict=True))
    correlated = [str(v) for v in envelope["correlated"].values]
    largest = _largest_of_units(envelope)
    values = envelope["envelope_load"].values
    # as the command's table: the row (max and min) is noise or neither is
    noise = rounding_noise(values, units, ENVELOPE_NOISE)
    rows = []
    for s, station in enumerate(envelope["station"].values):
        for i, load in enumerate(loads):
            for e, extreme in enumerate(envelope["extreme"].values):
                value = float(values[s, i, e])
                if math.isnan(value):
                    continue
                scale = largest[units[i]]
                case = (NOISE_CASE if noise[s, i]
                        else str(envelope["envelope_case"].values[s, i, e]))  # fmt: skip
                time = float(envelope["envelope_time"].values[s, i, e])
                at = envelope["envelope_correlated"].values[s, i, e]
                rows.append([str(station), f"{load} ({units[i]})", str(extreme),
                             shown(value, scale), case, number(time),
                             *(shown(float(at[c]), largest.get(of_unit.get(name, ""), 0.0))
                               for c, name in enumerate(correlated))])  # fmt: skip
    return rows


def envelope_header(envelope: xr.Dataset) -> list[str]:
    """The header of `envelope_rows`.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file.

    Returns
    -------
    list of str
        station, load, extreme, value, case, time (s), then each correlated load with its
        units.
    """
    of_unit = dict(zip([str(v) for v in envelope["load"].values],
                       [str(v) for v in envelope["load_units"].values], strict=True))  # fmt: skip
    return ["station", "load", "extreme", "value", "case", "time (s)",
            *(f"correlated {c} ({of_unit.get(str(c), '')})"
              for c in envelope["correlated"].values)]  # fmt: skip


def _distinct(envelope: xr.Dataset, variable: str) -> list[str]:
    if variable not in envelope:
        return []
    seen: dict[str, None] = {}
    for value in envelope[variable].values:
        if isinstance(value, float | np.floating):
            if math.isnan(value):
                continue
            seen[f"{value:.12g}"] = None
        else:
            seen[str(value)] = None
    return list(seen)


def study_rows(envelope: xr.Dataset) -> list[list[str]]:
    """The study's settings as the envelope file stores them.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file.

    Returns
    -------
    list of list of str
        (setting, value): study and model names, the model file's SHA-256, mass cases,
        flight points (each with its altitude (m), true airspeed (m/s) and design speed,
        from the cases), control, the gust gradients H (m), directions, the monitoring
        stations, the number of cases (``n_cases``, and by kind), and which cases were
        shared by linearity (`SHARED_VARIABLE`; else that the file does not say).
    """
    attrs = envelope.attrs
    rows = [["study", str(attrs.get("study_name", ""))],
            ["description", str(attrs.get("study_description", ""))],
            ["model", str(attrs.get("model_name", ""))],
            ["model file SHA-256", str(attrs.get("model_sha256", ""))],
            ["mass cases", str(attrs.get("mass_cases", ""))]]  # fmt: skip
    points = []
    # a flight point of the attribute is a case's point and speed (``low_VC``)
    names = []
    if "case_point" in envelope:
        speeds = (envelope["case_speed"].values if "case_speed" in envelope
                  else [""] * envelope.sizes["case"])  # fmt: skip
        names = [f"{p}_{v}" if v else str(p)
                 for p, v in zip(envelope["case_point"].values, speeds, strict=True)]  # fmt: skip
    for point in str(attrs.get("flight_points", "")).split(","):
        where = [k for k, n in enumerate(names) if n == point]
        if where and all(k in envelope for k in ("case_altitude", "case_airspeed")):
            altitude = float(envelope["case_altitude"].values[where[0]])
            airspeed = float(envelope["case_airspeed"].values[where[0]])
            points.append(f"{point} ({number(altitude)} m, {number(airspeed)} m/s TAS)")
        elif point:
            points.append(point)
    rows.append(["flight points", "; ".join(points)])
    rows.append(["control", str(attrs.get("control", ""))])
    rows.append(["gust gradients H (m)", ", ".join(_distinct(envelope, "case_gradient"))])
    rows.append(["gust directions", ", ".join(_distinct(envelope, "case_direction"))])
    rows.append(["monitoring stations", ", ".join(str(s) for s in envelope["station"].values)])
    kinds = [str(k) for k in envelope["case_kind"].values]
    by_kind = ", ".join(f"{kinds.count(k)} {k}" for k in dict.fromkeys(kinds))
    rows.append(["cases", f"{attrs.get('n_cases', len(kinds))} ({by_kind})"])
    rows.append(["shared by linearity", shared_cases(envelope)])
    return rows


def shared_cases(envelope: xr.Dataset) -> str:
    """Which cases were scaled from another case's solution, as the file says.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file.

    Returns
    -------
    str
        ``"k of n: name, name, …"`` from `SHARED_VARIABLE` (nonzero: shared), or that the
        file does not record it.
    """
    if SHARED_VARIABLE not in envelope:
        return f"not recorded in the file (no {SHARED_VARIABLE})"
    flags = np.asarray(envelope[SHARED_VARIABLE].values).astype(bool)
    names = [str(n) for n, f in zip(envelope["case_name"].values, flags, strict=True) if f]
    return f"{len(names)} of {flags.size}" + (f": {', '.join(names)}" if names else "")


def vertex_rows(envelope: xr.Dataset, station: int, pair: int) -> list[list[str]]:
    """The hull vertices of one station and pair: number, x, y, case and instant.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file.
    station, pair : int
        Indices along ``station`` and ``pair``.

    Returns
    -------
    list of list of str
        Per vertex (counter-clockwise, as stored): its number from 1, x and y (six digits,
        N or N m), its case and the extreme it was taken at.
    """
    x, y, case, instant = plots.hull_vertices(envelope, station, pair)
    return [[str(k + 1), number(float(x[k])), number(float(y[k])), case[k], instant[k]]
            for k in range(x.size)]  # fmt: skip


def _pairs_view(envelope: xr.Dataset, keep: list[int]) -> xr.Dataset:
    # potato_figure draws every pair of the Dataset it is given; the clouds' support points
    # (case_support_*) are read by the pair's place among all pairs
    # (flexloads.envelope.sweep.hull_points), so they keep every pair, under another name.
    if len(keep) == envelope.sizes["pair"]:
        return envelope
    supports = [k for k in envelope.data_vars
                if str(k).startswith("case_support") and "pair" in envelope[k].dims]  # fmt: skip
    view = envelope.drop_vars(supports).isel(pair=keep)
    for k in supports:
        variable = envelope[k].variable
        dims = tuple("every_pair" if d == "pair" else d for d in variable.dims)
        view[k] = xr.Variable(dims, variable.values, variable.attrs)
    return view


def _potato_html(envelope: xr.Dataset, station: int) -> str:
    name = str(envelope["station"].values[station])
    figure = plots.potato_figure(envelope, station)
    data = base64.b64encode(plots.png(figure, DPI)).decode("ascii")
    identifier = f"potato-{station}"
    areas = "".join(
        f'<area shape="circle" coords="{px},{py},5" title="{html.escape(title, quote=True)}" '
        f'alt="{html.escape(title, quote=True)}">'
        for px, py, title in plots.vertex_pixels(figure, envelope, station, DPI))  # fmt: skip
    drawn = " and ".join(f"({x}, {y})" for x, y in zip(envelope["hull_x_load"].values,
                                                         envelope["hull_y_load"].values,
                                                         strict=True))  # fmt: skip
    caption = (f"Correlated loads at {name}: the convex hulls of the {drawn} loads over "
               "every case, the envelope's max and min marked with their cases (hover a "
               "vertex for its case)")  # fmt: skip
    alt = html.escape(caption, quote=True)
    return (f'<figure id="figure-{identifier}" class="potato">'
            f'<img src="data:image/png;base64,{data}" alt="{alt}" usemap="#map-{identifier}">'
            f'<map name="map-{identifier}">{areas}</map>'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")  # fmt: skip


def build_envelope_report(envelope: xr.Dataset) -> str:
    """The report of an envelope file as one self-contained HTML page.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file (`flexloads.results.open_results`) holding `ENVELOPE_VARIABLES`.

    Returns
    -------
    str
        The page: the study's settings (table ``study``, `study_rows`), the envelope
        (``envelope``, `envelope_rows`), per station its potato plot (PNG, base64, an
        image map titling each hull vertex) and its vertices per pair
        (``hull-<station index>-<pair>``, `vertex_rows`) — a pair with a load of rounding
        noise (`flexloads.envelope.hull.noise_hulls`) neither plotted nor tabled, a line
        saying so instead (``p.noise``) —, the named cases' histories
        (`flexloads.plots.envelope_history_figure`) where the file has them, the
        provenance and the study file's text.
    """
    title = f"flexloads envelope {envelope.attrs.get('study_name', '')}"
    parts = [f"<h1>{html.escape(title)}</h1>"]
    parts.append('<h2 id="section-study">Study</h2>')
    parts.append(_table("study", ["setting", "value"], study_rows(envelope), numeric=2))
    parts.append('<h2 id="section-envelope">Envelope</h2>')
    parts.append("<p>The largest max and smallest min of the total load (1-g + increment) "
                 "over every case at each monitoring station, the case and time of each "
                 "and the station's loads at that instant (correlated loads). A "
                 "continuous-turbulence case has no time (–). Loads at most "
                 f"{ENVELOPE_NOISE:g} of the largest of their unit are rounding "
                 "noise: 0, no case.</p>")  # fmt: skip
    parts.append(_table("envelope", envelope_header(envelope), envelope_rows(envelope),
                        numeric=3))  # fmt: skip
    parts.append('<h2 id="section-potatoes">Correlated loads</h2>')
    pairs = [str(p) for p in envelope["pair"].values]
    noise = noise_hulls(envelope, ENVELOPE_NOISE)
    for s, station in enumerate(envelope["station"].values):
        parts.append(f"<h3>{html.escape(str(station))}</h3>")
        keep = [p for p in range(len(pairs)) if not noise[s, p]]
        if keep:
            parts.append(_potato_html(_pairs_view(envelope, keep), s))
        for p in range(len(pairs)):
            if noise[s, p]:
                parts.append(f'<p class="noise">{html.escape(str(station))}, '
                             f"{html.escape(pairs[p])}: a load of the pair is rounding noise "
                             f"(at most {ENVELOPE_NOISE:g} of the largest of its unit): "
                             "no hull, no cases.</p>")  # fmt: skip
        for p in keep:
            pair = pairs[p]
            x_load = str(envelope["hull_x_load"].values[p])
            y_load = str(envelope["hull_y_load"].values[p])
            header = ["vertex", f"{x_load} ({envelope['hull_x_units'].values[p]})",
                      f"{y_load} ({envelope['hull_y_units'].values[p]})", "case", "at"]  # fmt: skip
            rows = vertex_rows(envelope, s, p)
            parts.append(f"<details><summary>{html.escape(str(station))}, {html.escape(pair)}"
                         f": {len(rows)} hull vertices</summary>")  # fmt: skip
            parts.append(_table(f"hull-{s}-{pair}", header, rows, numeric=1))
            parts.append("</details>")
    if "history_load_total" in envelope and envelope.sizes.get("history", 0):
        parts.append('<h2 id="section-histories">Named cases</h2>')
        parts.append(_figure_html("histories", "Total loads of the named cases over time at "
                                  "every monitoring station (by fly_gust), each case's max "
                                  "and min of the sweep marked",
                                  plots.envelope_history_figure(envelope)))  # fmt: skip
    attributes = ("title", "history", "source", "flexloads_version", "study_name",
                  "model_name", "model_path", "model_sha256", "n_cases")  # fmt: skip
    parts.extend(provenance_html(envelope, attributes))
    return page_html(title, parts, POTATO_STYLE)


def write_envelope_report(path: str | Path, envelope: xr.Dataset) -> Path:
    """Write an envelope file's report (`build_envelope_report`) atomically.

    Parameters
    ----------
    path : str or Path
        The HTML file (its folder made if missing).
    envelope : xarray.Dataset
        An envelope file.

    Returns
    -------
    Path
        The file written.
    """
    page = build_envelope_report(envelope)
    write_text_atomically(path, page)
    return Path(path)
