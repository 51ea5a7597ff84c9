"""Peak loads at monitoring stations, and the loads correlated with each peak.

For every station and load component of a response: the largest and the smallest total
load (1-g + incremental) over the time history, the time of each, its 1-g and incremental
parts, and the *correlated loads*, every load at that station at the instant one of them
peaks. Plotted load against load (bending against torsion), the correlated loads of all
peaks are the corners of the "potato" a design case must cover (docs/loads.md,
"Monitoring stations and peak loads").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from flexloads.loads.summation import LOAD_UNITS

EXTREMES = ("max", "min")


@dataclass(frozen=True)
class Peaks:
    """Extremes of loads over a time history (immutable).

    Shapes use ``s`` stations, ``k`` load components and the two extremes (max, min).

    Attributes
    ----------
    index : ndarray of int, shape (s, k, 2)
        Time step of each extreme, the first one where it is reached; −1 for a load that
        is NaN throughout (a load the component does not have).
    time : ndarray, shape (s, k, 2)
        Time of each extreme (s); NaN where `index` is −1.
    total : ndarray, shape (s, k, 2)
        The total load at the extreme (N, N·m).
    one_g : ndarray, shape (s, k, 2)
        Its 1-g part (N, N·m).
    incremental : ndarray, shape (s, k, 2)
        Its incremental part (N, N·m).
    correlated : ndarray, shape (s, k, 2, k)
        ``correlated[i, j, e, l]``: total load ``l`` at station ``i`` at the instant load
        ``j`` reaches extreme ``e`` (N, N·m); the diagonal ``l = j`` is `total`.
    """

    index: NDArray[np.int64]
    time: NDArray[np.float64]
    total: NDArray[np.float64]
    one_g: NDArray[np.float64]
    incremental: NDArray[np.float64]
    correlated: NDArray[np.float64]


def find_peaks(time: ArrayLike, one_g: ArrayLike, incremental: ArrayLike) -> Peaks:
    """The extremes of the total load at every station, with their correlated loads.

    Parameters
    ----------
    time : array_like, shape (n,)
        Times of the history (s), n >= 1.
    one_g : array_like, shape (s, k)
        The 1-g loads (N, N·m); NaN for a load a station does not have.
    incremental : array_like, shape (n, s, k)
        The incremental loads over time (N, N·m).

    Returns
    -------
    Peaks
        Extremes of ``one_g + incremental`` along time, per station and load.

    Raises
    ------
    ValueError
        For an empty history or shapes that do not agree.
    """
    t = np.asarray(time, dtype=float)
    base = np.asarray(one_g, dtype=float)
    inc = np.asarray(incremental, dtype=float)
    if t.ndim != 1 or t.size == 0:
        raise ValueError(f"time: must be a non-empty 1-D array, got shape {t.shape}")
    if base.ndim != 2 or inc.shape != (t.size, *base.shape):
        raise ValueError(
            f"incremental: shape {inc.shape} must be (time, station, load) = "
            f"({t.size}, {base.shape[0] if base.ndim == 2 else '?'}, ...) with one_g {base.shape}"
        )
    total = base[None] + inc
    present = ~np.all(np.isnan(total), axis=0)  # (s, k)
    # NaN steps never win; a load NaN throughout gets index -1 below.
    high = np.where(np.isnan(total), -np.inf, total).argmax(axis=0)
    low = np.where(np.isnan(total), np.inf, total).argmin(axis=0)
    index = np.stack([high, low], axis=-1)  # (s, k, 2)
    index = np.where(present[..., None], index, -1)
    s, k = base.shape
    stations = np.arange(s)[:, None, None]
    step = np.maximum(index, 0)
    loads = np.arange(k)[None, :, None]
    missing = index < 0
    peak_total = np.where(missing, np.nan, total[step, stations, loads])
    peak_inc = np.where(missing, np.nan, inc[step, stations, loads])
    peak_1g = np.where(missing, np.nan, np.broadcast_to(base[:, :, None], index.shape))
    # correlated[i, j, e, l] = total[index[i, j, e], i, l]
    correlated = total[step[..., None], stations[..., None], np.arange(k)]
    correlated = np.where(missing[..., None], np.nan, correlated)
    return Peaks(
        index=index.astype(np.int64),
        time=np.where(missing, np.nan, t[step]),
        total=peak_total,
        one_g=peak_1g,
        incremental=peak_inc,
        correlated=correlated,
    )


def peak_loads(dataset: xr.Dataset) -> xr.Dataset:
    """Peak loads of a response Dataset's monitoring stations.

    Parameters
    ----------
    dataset : xarray.Dataset
        A response with ``load_1g(station, load)`` and ``load_incremental(time, station,
        load)`` (``flexloads.response.fly_gust(..., stations=...)``); ``load_total`` is
        their sum. Its ``station_component`` and ``station_m`` coordinates are kept.

    Returns
    -------
    xarray.Dataset
        Dimensions ``station``, ``load``, ``extreme`` (``"max"``, ``"min"``) and
        ``correlated_load`` (the loads again). Variables ``peak_total``, ``peak_1g``,
        ``peak_incremental`` (station, load, extreme), ``peak_time`` (s) and
        ``correlated_load_at_peak`` (station, load, extreme, correlated_load): the total
        of each load at the instant another peaks. Loads in N or N m: the coordinates
        ``load_units`` (along ``load``) and ``correlated_load_units`` say which (the
        variables' ``units_coordinate`` attribute names it).

    Raises
    ------
    ValueError
        When the Dataset has no station loads.
    """
    for name in ("load_1g", "load_incremental"):
        if name not in dataset:
            raise ValueError(f"the response has no {name} (fly it with stations=...)")
    one_g = dataset["load_1g"].transpose("station", "load")
    inc = dataset["load_incremental"].transpose("time", "station", "load")
    peaks = find_peaks(dataset["time"].values, one_g.values, inc.values)
    loads = [str(v) for v in dataset["load"].values]
    units = [LOAD_UNITS[name] for name in loads]
    dims = ("station", "load", "extreme")
    coords: dict[str, object] = {
        "station": dataset["station"].values,
        "load": loads,
        "extreme": list(EXTREMES),
        "correlated_load": loads,
        "load_units": ("load", units),
        "correlated_load_units": ("correlated_load", units),
    }
    for name in ("station_component", "station_m"):
        if name in dataset.coords:
            coords[name] = ("station", dataset[name].values, dict(dataset[name].attrs))
    # One unit per load, not per variable: a coordinate along the load names it.
    by_load = {"units": "N or N m, by load (the load_units coordinate)",
               "units_coordinate": "load_units"}  # fmt: skip
    out = xr.Dataset(
        {
            "peak_total": (dims, peaks.total, {**by_load, "long_name": "total load"}),
            "peak_1g": (dims, peaks.one_g, {**by_load, "long_name": "1-g part"}),
            "peak_incremental": (
                dims,
                peaks.incremental,
                {**by_load, "long_name": "incremental part"},
            ),
            "peak_time": (dims, peaks.time, {"units": "s", "long_name": "time of the extreme"}),
            "correlated_load_at_peak": (
                (*dims, "correlated_load"),
                peaks.correlated,
                {
                    "units": "N or N m, by correlated load (the correlated_load_units coordinate)",
                    "units_coordinate": "correlated_load_units",
                    "long_name": "total of each load when one peaks",
                },
            ),
        },
        coords=coords,
    )
    return out
