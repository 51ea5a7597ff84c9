"""One self-contained HTML page of a study's results: tables and embedded figures.

Everything the page shows comes from the results Dataset alone (docs/studies.md, "The
results file"): the model summary from the model file's text stored in it (parsed and
assembled again: mass and c.g. off M(0)), the study's settings from its attributes, the
trim and peak loads from its variables, the figures from `flexloads.plots`. The page loads
nothing: figures are base64 PNG ``data:`` URIs, the style sheet is inline, fonts are the
browser's own (docs/report.md).
"""

from __future__ import annotations

import base64
import hashlib
import html
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from flexloads import plots
from flexloads.files import write_text_atomically
from flexloads.loads.peaks import EXTREMES
from flexloads.mass_properties import mass_properties
from flexloads.model import parse_model
from flexloads.model.loading import parse_toml
from flexloads.structure import build_structure
from flexloads.study.run import TRIM_VARIABLES, settings

STYLE = """
body { font-family: sans-serif; margin: 2em; color: #222; max-width: 1800px; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.85em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; }
td.number { text-align: right; font-variant-numeric: tabular-nums; }
th { background: #eee; }
img { max-width: 100%; }
pre { background: #f6f6f6; padding: 0.5em; overflow-x: auto; font-size: 0.8em; }
figure { margin: 1em 0; }
"""
FIGURES: tuple[tuple[str, str, Callable[[xr.Dataset], Figure]], ...] = (
    ("trim", "Trim against the elastic-axis position (the paper's Fig. 4)", plots.trim_figure),
    ("response", "Response and controls about the trim (the paper's Fig. 10)",
     plots.response_figure),
    ("tips-and-root-loads", "Tip motions and root load increments of the wing, aft fuselage "
     "and tail (the paper's Figs. 12-14)", plots.tips_and_root_loads_figure),
    ("correlated-loads", "Correlated loads at the wing root: bending against torsion, the "
     "loads at every peak joined", plots.correlated_loads_figure),
)  # fmt: skip


def number(value: float) -> str:
    """A number as the report's tables show it: six significant digits, NaN as ``–``.

    Parameters
    ----------
    value : float
        The number.

    Returns
    -------
    str
        ``f"{value:.6g}"``, or ``"–"`` for NaN.
    """
    return "–" if math.isnan(value) else f"{value:.6g}"


def model_summary(results: xr.Dataset) -> list[tuple[str, str, str]]:
    """The model of a results file: its name, size, mass and c.g. from its stored text.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results, with the model file's text in its ``model_file`` attribute.

    Returns
    -------
    list of (str, str, str)
        Rows (quantity, value, units): name, description, components, point masses,
        structural coordinates, mass (kg), c.g. x, y, z (m, body axes: x forward, y
        starboard, z down), Ixx, Iyy, Izz, Ixz (kg m², about the c.g.), the model file's
        SHA-256 and whether it matches the stored text.

    Raises
    ------
    ModelError
        When the stored text is not a valid model file (named as the results' model).
    """
    text = str(results.attrs["model_file"])
    source = f"{results.attrs.get('model_path', 'model')} (stored in the results)"
    aircraft = parse_model(parse_toml(text, source), source)
    structure = build_structure(aircraft)
    props = mass_properties(structure.M0)
    moments = props.moments
    stored = str(results.attrs.get("model_sha256", ""))
    digest = hashlib.sha256(text.encode("utf-8")).hexdigest()
    rows = [
        ("name", aircraft.name, ""),
        ("description", aircraft.description, ""),
        ("components", str(len(aircraft.components)), ""),
        ("point masses", str(len(aircraft.point_masses)), ""),
        ("structural coordinates", str(structure.M0.shape[0] - 6), "elastic, full order"),
        ("mass", number(props.mass), "kg"),
        ("c.g. x", number(float(props.cg[0])), "m"),
        ("c.g. y", number(float(props.cg[1])), "m"),
        ("c.g. z", number(float(props.cg[2])), "m"),
        *((name, number(moments[name]), "kg m²") for name in ("Ixx", "Iyy", "Izz", "Ixz")),
        ("model file SHA-256", digest,
         "matches the stored hash" if digest == stored else f"stored: {stored or 'none'}"),
    ]  # fmt: skip
    return rows


def peak_table(one: xr.Dataset) -> xr.DataArray | None:
    """A case's largest and smallest total load at every station.

    Parameters
    ----------
    one : xarray.Dataset
        One case (`flexloads.plots.cases`). With ``load_total`` over time (a gust case):
        its extremes over time; with ``load_1g`` only (a trim case): the 1-g loads as both.

    Returns
    -------
    xarray.DataArray or None
        Over (station, load, extreme), extreme ``"max"``, ``"min"``, in N or N m (the
        case's ``units`` coordinate along ``load``); NaN for a load the component does
        not have. None for a case without station loads.
    """
    if "load_total" in one and "time" in one["load_total"].dims:
        total = one["load_total"].transpose("time", "station", "load").values
        finite = np.isfinite(total).any(axis=0)
        with np.errstate(invalid="ignore"):
            high = np.where(finite, np.nanmax(np.where(finite, total, 0.0), axis=0), np.nan)
            low = np.where(finite, np.nanmin(np.where(finite, total, 0.0), axis=0), np.nan)
        values = np.stack([high, low], axis=-1)
    elif "load_1g" in one and "time" not in one["load_1g"].dims:
        one_g = one["load_1g"].transpose("station", "load").values
        values = np.stack([one_g, one_g], axis=-1)
    else:
        return None
    return xr.DataArray(
        values,
        dims=("station", "load", "extreme"),
        coords={"station": one["station"].values, "load": one["load"].values,
                "extreme": list(EXTREMES)},
    )  # fmt: skip


def _table(identifier: str, header: list[str], rows: list[list[str]], numeric: int = 1) -> str:
    # numeric: the columns from this one on hold numbers (right-aligned)
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = []
    for row in rows:
        cells = []
        for k, cell in enumerate(row):
            if k == 0:
                cells.append(f"<th>{html.escape(cell)}</th>")
            else:
                kind = ' class="number"' if k >= numeric else ""
                cells.append(f"<td{kind}>{html.escape(cell)}</td>")
        body.append(f"<tr>{''.join(cells)}</tr>")
    return (f'<table id="{identifier}"><thead><tr>{head}</tr></thead>'
            f"<tbody>{''.join(body)}</tbody></table>")  # fmt: skip


def _setting(value: Any) -> str:
    if isinstance(value, list):
        return ", ".join(_setting(v) for v in value)
    if isinstance(value, float):
        return f"{value:.12g}"
    return str(value)


def _figure_html(identifier: str, caption: str, figure: Figure) -> str:
    data = base64.b64encode(plots.png(figure)).decode("ascii")
    alt = html.escape(caption, quote=True)
    return (f'<figure id="figure-{identifier}"><img src="data:image/png;base64,{data}" '
            f'alt="{alt}"><figcaption>{html.escape(caption)}</figcaption></figure>')  # fmt: skip


def build_report(results: xr.Dataset) -> str:
    """The report of a study's results as one self-contained HTML page.

    Parameters
    ----------
    results : xarray.Dataset
        A study's results (`flexloads.study.open_results`, either layout).

    Returns
    -------
    str
        The page: the model summary (table ``model``), the study's settings per case
        (``settings``), the trim per case (``trim``), the peak total loads per station of
        each case (``peaks-<case>``), the figures (PNG, base64), the provenance
        (``provenance``) and the study file's text. Numbers to six significant digits.

    Raises
    ------
    ModelError
        When the stored model text is not a valid model file.
    """
    names = plots.case_names(results)
    every = plots.cases(results)
    title = f"flexloads study {results.attrs.get('study_name', '')}"
    parts = [f"<h1>{html.escape(title)}</h1>"]
    description = str(results.attrs.get("study_description", ""))
    if description:
        parts.append(f"<p>{html.escape(description)}</p>")

    parts.append('<h2 id="section-model">Model</h2>')
    parts.append(_table("model", ["quantity", "value", "units"],
                        [list(row) for row in model_summary(results)], numeric=3))  # fmt: skip

    stored = settings(results)
    keys = sorted({k for case in stored.values() for k in case})
    rows = [[key, *(_setting(stored[n].get(key, "")) for n in names)] for key in keys]
    parts.append('<h2 id="section-settings">Settings</h2>')
    parts.append(_table("settings", ["setting", *names], rows, numeric=len(names) + 1))

    header = ["case"]
    for name in TRIM_VARIABLES:
        units = TRIM_VARIABLES[name]
        header.append(f"{name.replace('_', ' ')} ({units})" if units != "1" else name)
    header.append("residual")
    rows = []
    for n in names:
        one = every[n]
        cells = [number(float(one[f"trim_{v}"])) if f"trim_{v}" in one else "–"
                 for v in (*TRIM_VARIABLES, "residual")]  # fmt: skip
        rows.append([n, *cells])
    parts.append('<h2 id="section-trim">Trim</h2>')
    parts.append(_table("trim", header, rows))

    parts.append('<h2 id="section-peaks">Peak loads</h2>')
    parts.append(
        "<p>Total loads (1-g + incremental) at each monitoring station: the largest "
        "and the smallest over the case's time (a trim case: its 1-g loads).</p>"
    )
    for n in names:
        table = peak_table(every[n])
        if table is None:
            continue
        loads = [str(v) for v in table["load"].values]
        header = ["station"] + [f"{load} {extreme} ({plots.load_units(every[n], load)})"
                                for load in loads for extreme in EXTREMES]  # fmt: skip
        rows = [[str(station)] + [number(float(table.sel(station=station, load=load,
                                                         extreme=extreme)))
                                  for load in loads for extreme in EXTREMES]
                for station in table["station"].values]  # fmt: skip
        parts.append(f"<h3>{html.escape(n)}</h3>")
        parts.append(_table(f"peaks-{n}", header, rows))

    parts.append('<h2 id="section-figures">Figures</h2>')
    for identifier, caption, draw in FIGURES:
        if draw is plots.trim_figure and not plots.varies_ea_offset(results):
            continue
        try:
            figure = draw(results)
        except ValueError:  # nothing of that kind in this study (no gust case)
            continue
        parts.append(_figure_html(identifier, caption, figure))

    attributes = ("title", "history", "flexloads_version", "study_name", "study_source",
                  "model_name", "model_path", "model_sha256", "layout", "cases")  # fmt: skip
    rows = [[k, str(results.attrs[k])] for k in attributes if k in results.attrs]
    parts.append('<h2 id="section-provenance">Provenance</h2>')
    parts.append(_table("provenance", ["attribute", "value"], rows, numeric=2))
    if "study_file" in results.attrs:
        parts.append("<h3>Study file</h3>")
        parts.append(f'<pre id="study-file">{html.escape(str(results.attrs["study_file"]))}</pre>')

    # rel="icon" data:: a browser asks for /favicon.ico otherwise (a failed request)
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{html.escape(title)}</title>\n<link rel=\"icon\" href=\"data:,\">\n"
            f"<style>{STYLE}</style>\n</head>\n<body>\n" + "\n".join(parts)
            + "\n</body>\n</html>\n")  # fmt: skip


def write_report(path: str | Path, results: xr.Dataset) -> Path:
    """Write a study's report (`build_report`) atomically: an interruption leaves none.

    Parameters
    ----------
    path : str or Path
        The HTML file (its folder made if missing).
    results : xarray.Dataset
        A study's results.

    Returns
    -------
    Path
        The file written.
    """
    page = build_report(results)
    write_text_atomically(path, page)
    return Path(path)
