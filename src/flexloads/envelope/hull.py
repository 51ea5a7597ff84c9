"""Correlated-loads hulls ("potato plots"): the convex hull of load pairs, each vertex named.

At a monitoring station, the pairs (bending, torsion) or (shear, bending) that the cases
reach at the same instant form a cloud; the structure must carry every point of its
convex hull (a combined stress is linear in the loads, so its extreme over the cloud is at
a vertex). `load_hull` returns the vertices counter-clockwise, each with the index of the
point (and so the case) it came from.

A load that stays at rounding level over every case (a fin's in a vertical gust of a
symmetric aircraft, ~1e-6 N m against the wing's 1e6) has no physical extremes: its cases
and instants are those of round-off and move between engine versions. `rounding_noise` is
the one test of that (the envelope table's, the report's and the command's); a hull with
such a load on an axis is no result, and `without_noise_hulls` takes its vertices out of
an envelope file and flags it (``hull_noise``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import ConvexHull, QhullError

# A load whose envelope stays within this fraction of the largest envelope load of its unit
# at any station (a fin's in a vertical gust of a symmetric aircraft, ~1e-7 N m against
# 3e5 N m) is rounding noise (`rounding_noise`).
ENVELOPE_NOISE = 1e-9


@dataclass(frozen=True)
class Hull:
    """The convex hull of a set of points in a plane.

    Attributes
    ----------
    x, y : ndarray, shape (v,)
        The vertices, counter-clockwise from the one of smallest x (then smallest y), in
        the points' units.
    source : ndarray of int, shape (v,)
        For each vertex, the index of the point it is (the first such point on a tie).
    """

    x: NDArray[np.float64]
    y: NDArray[np.float64]
    source: NDArray[np.int_]

    @property
    def size(self) -> int:
        """Number of vertices v."""
        return len(self.x)


def load_hull(x: ArrayLike, y: ArrayLike) -> Hull:
    """The convex hull of the points (x_i, y_i), NaN points left out.

    Degenerate clouds are kept, not refused: one distinct point gives one vertex, points on
    a line the two ends of the segment.

    Parameters
    ----------
    x, y : array_like, shape (p,)
        The points (e.g. bending moment in N m and torsion in N m at one station).

    Returns
    -------
    Hull
        The vertices counter-clockwise and the index of the point each one is; empty
        when every point has a NaN.
    """
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    if x.shape != y.shape:
        raise ValueError(f"x and y must have the same size, got {x.size} and {y.size}")
    valid = np.flatnonzero(np.isfinite(x) & np.isfinite(y))
    # Distinct points, each represented by its first occurrence: a tie names the first case.
    pairs = np.stack([x[valid], y[valid]], axis=1)
    _, first = np.unique(pairs, axis=0, return_index=True)
    keep = valid[np.sort(first)]
    if keep.size == 0:
        empty = np.empty(0)
        return Hull(empty, empty, np.empty(0, dtype=int))
    vertices = _vertices(x[keep], y[keep])
    chosen = keep[vertices]
    # Counter-clockwise from the vertex of smallest (x, y): the same order whatever the
    # order of the points, so that merged sweeps give the same file.
    start = int(np.lexsort((y[chosen], x[chosen]))[0])
    chosen = np.roll(chosen, -start)
    return Hull(x[chosen].copy(), y[chosen].copy(), chosen)


def _vertices(x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.int_]:
    # Indices of the hull's vertices among distinct points, counter-clockwise.
    if len(x) == 1:
        return np.array([0])
    # Qhull works in the points' own scale: normalize each axis so that a torsion 100 times
    # smaller than the bending is not taken for a flat cloud.
    span_x = float(np.ptp(x)) or 1.0
    span_y = float(np.ptp(y)) or 1.0
    scaled = np.stack([(x - x.min()) / span_x, (y - y.min()) / span_y], axis=1)
    if len(x) >= 3:
        try:
            return np.asarray(ConvexHull(scaled).vertices, dtype=int)  # counter-clockwise in 2-D
        except QhullError:
            pass  # all on one line: the segment's ends below
    # Collinear: the two ends along the line's direction.
    direction = scaled[-1] - scaled[0]
    for k in range(1, len(x)):
        if np.any(scaled[k] != scaled[0]):
            direction = scaled[k] - scaled[0]
            break
    along = scaled @ direction
    low, high = int(np.argmin(along)), int(np.argmax(along))
    return np.array([low, high]) if low != high else np.array([low])


def rounding_noise(envelope_load: ArrayLike, load_units: ArrayLike,
                   fraction: float) -> NDArray[np.bool_]:  # fmt: skip
    """Which loads of which stations are rounding noise over the whole envelope.

    A load is rounding noise at a station when its envelope max and min are both at most
    `fraction` of the largest magnitude of any envelope load of the same unit (N or N m)
    at any station: the comparison is with loads of the same kind, so a torsion that is
    small but physical beside a large bending is not taken for noise.

    Parameters
    ----------
    envelope_load : array_like, shape (s, l, 2)
        The envelope's max and min of each station's loads (N or N m); NaN where a
        station lacks a load.
    load_units : array_like of str, shape (l,)
        The unit of each load (``"N"``, ``"N m"``).
    fraction : float
        The noise level, a fraction of the largest load of the unit
        (`ENVELOPE_NOISE`).

    Returns
    -------
    ndarray of bool, shape (s, l)
        True where the load is rounding noise; False where it is absent (all NaN).
    """
    values = np.abs(np.asarray(envelope_load, dtype=float))
    units = np.asarray(load_units).astype(str)
    noise = np.zeros(values.shape[:2], dtype=bool)
    for unit in set(units):
        column = values[:, units == unit]  # (s, loads of the unit, 2)
        finite = np.isfinite(column)
        if not finite.any():
            continue
        largest = float(np.max(column[finite]))
        # NaN (absent) never compares as noise: a station's largest of an absent load is NaN
        peak = np.max(np.where(finite, column, -np.inf), axis=2)
        noise[:, units == unit] = np.isfinite(peak) & (peak <= fraction * largest)
    return noise


def noise_hulls(envelope: xr.Dataset, fraction: float) -> NDArray[np.bool_]:
    """Which hulls of an envelope file have a load that is rounding noise on an axis.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file (``envelope_load``, ``load``, ``load_units``, ``hull_x_load``,
        ``hull_y_load``).
    fraction : float
        The noise level of `rounding_noise`.

    Returns
    -------
    ndarray of bool, shape (station, pair)
        True where the pair's x or y load is `rounding_noise` at the station.
    """
    noise = rounding_noise(envelope["envelope_load"].values, envelope["load_units"].values,
                           fraction)  # fmt: skip
    loads = [str(v) for v in envelope["load"].values]
    pairs = zip(envelope["hull_x_load"].values, envelope["hull_y_load"].values, strict=True)
    columns = [(loads.index(str(x)), loads.index(str(y))) for x, y in pairs]
    return np.stack([noise[:, i] | noise[:, j] for i, j in columns], axis=1)


NOISE_ATTRS = {
    "long_name": "1 where the pair's hull is left out (hull_size 0): a load of the pair is "
    "rounding noise at the station, its vertices' cases and instants those of round-off",
    "units": "1",
    "flag_values": np.array([0, 1], dtype=np.int8),
    "flag_meanings": "result rounding_noise",
}


def without_noise_hulls(envelope: xr.Dataset, fraction: float) -> xr.Dataset:
    """An envelope file with its hulls of rounding noise taken out and flagged.

    Where `noise_hulls` holds, the hull has no vertices (``hull_size`` 0, ``hull_x`` and
    ``hull_y`` NaN, ``hull_case`` and ``hull_instant`` empty) and ``hull_noise`` is 1; the
    ``vertex`` dimension is cut to the largest hull left. Applying it twice changes nothing.

    Parameters
    ----------
    envelope : xarray.Dataset
        An envelope file (`flexloads.envelope.sweep.envelope_dataset`).
    fraction : float
        The noise level of `rounding_noise` (`ENVELOPE_NOISE`).

    Returns
    -------
    xarray.Dataset
        A new Dataset; `envelope` is not changed. ``hull_noise`` on (station, pair), int8,
        with ``noise_fraction`` = `fraction`.
    """
    noise = noise_hulls(envelope, fraction)
    out = envelope.copy()
    size = np.where(noise, 0, envelope["hull_size"].values).astype(envelope["hull_size"].dtype)
    blank = noise[..., None]
    for name, empty in (("hull_x", np.nan), ("hull_y", np.nan), ("hull_case", ""),
                        ("hull_instant", "")):  # fmt: skip
        values = envelope[name].values
        out[name] = (envelope[name].dims, np.where(blank, empty, values).astype(values.dtype),
                     envelope[name].attrs)  # fmt: skip
    out["hull_size"] = (envelope["hull_size"].dims, size, envelope["hull_size"].attrs)
    out["hull_noise"] = (("station", "pair"), noise.astype(np.int8),
                         {**NOISE_ATTRS, "noise_fraction": fraction})  # fmt: skip
    return out.isel(vertex=slice(0, max(1, int(size.max(initial=0)))))
