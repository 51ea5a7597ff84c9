"""Peak loads and correlated loads, on synthetic histories whose extremes are known by
construction: sinusoids of known amplitude and phase about known 1-g loads."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from flexloads.loads.peaks import find_peaks, peak_loads

LOADS = ("shear", "bending", "torsion", "lateral_shear", "lateral_bending")
OMEGA = 2.0 * np.pi / 2.0  # rad/s: a 2 s period
STEPS = 400  # per period; a multiple of 4, so that every quarter phase is a sample


def _history():
    # One period, the end left out: each load peaks once and troughs once, at a sample
    # (phases in whole steps), its neighbours lower by A (1 − cos 2π/STEPS) ≈ 1e-4 A.
    time = np.arange(STEPS) * (2.0 * np.pi / OMEGA) / STEPS
    one_g = np.array([[-2.0e5, 8.0e5, 3.0e4, np.nan, np.nan], [-1.0e4, 2.0e4, -5.0e3, 4e3, 6e3]])
    amplitude = np.array([[5e4, 3e5, 2e4, np.nan, np.nan], [2e3, 9e3, 1e3, 7e2, 3e3]])
    steps = np.array([[0, 37, 150, 0, 0], [211, 5, 90, 333, 120]])  # phase in steps
    phase = 2.0 * np.pi * steps / STEPS
    inc = amplitude * np.sin(OMEGA * time[:, None, None] + phase)
    return time, one_g, amplitude, steps, inc


def _dataset() -> xr.Dataset:
    time, one_g, _, _, inc = _history()
    stations = ["right_wing@root", "aft_fuselage@root"]
    return xr.Dataset(
        {
            "load_1g": (("station", "load"), one_g),
            "load_incremental": (("time", "station", "load"), inc),
            "load_total": (("time", "station", "load"), one_g + inc),
        },
        coords={
            "time": time,
            "station": stations,
            "load": list(LOADS),
            "station_component": ("station", ["right_wing", "aft_fuselage"]),
            "station_m": ("station", [0.0, 0.0], {"units": "m"}),
        },
    )


def test_peaks_of_sinusoids_at_the_known_phase():
    time, one_g, amplitude, steps, inc = _history()
    peaks = find_peaks(time, one_g, inc)
    # sin(ωt + φ) = 1 first at ωt = π/2 − φ (mod 2π), −1 at 3π/2 − φ: in steps, exactly.
    step_max = (STEPS // 4 - steps) % STEPS
    step_min = (3 * STEPS // 4 - steps) % STEPS
    period = 2.0 * np.pi / OMEGA
    present = ~np.isnan(one_g)
    np.testing.assert_allclose(peaks.time[..., 0][present], (step_max * period / STEPS)[present])
    np.testing.assert_allclose(peaks.time[..., 1][present], (step_min * period / STEPS)[present])
    np.testing.assert_allclose(peaks.total[..., 0][present], (one_g + amplitude)[present])
    np.testing.assert_allclose(peaks.total[..., 1][present], (one_g - amplitude)[present])
    np.testing.assert_allclose(peaks.incremental[..., 0][present], amplitude[present])
    np.testing.assert_allclose(peaks.one_g[..., 1][present], one_g[present])
    # The wing has no lateral loads: NaN throughout, no instant.
    assert np.all(peaks.index[0, 3:] == -1)
    assert np.all(np.isnan(peaks.time[0, 3:])) and np.all(np.isnan(peaks.total[0, 3:]))


def test_correlated_loads_are_the_others_at_the_instant_of_each_peak():
    _, one_g, amplitude, steps, _ = _history()
    ds = _dataset()
    out = peak_loads(ds)
    phase = 2.0 * np.pi * steps / STEPS
    for i, station in enumerate(ds["station"].values):
        for j, load in enumerate(LOADS):
            for extreme in ("max", "min"):
                t = float(out["peak_time"].sel(station=station, load=load, extreme=extreme))
                if np.isnan(one_g[i, j]):
                    assert np.isnan(t)
                    continue
                got = out["correlated_load_at_peak"].sel(
                    station=station, load=load, extreme=extreme
                )
                # From the formula at that instant, independently of the search...
                expected = one_g[i] + amplitude[i] * np.sin(OMEGA * t + phase[i])
                np.testing.assert_allclose(got.values, expected, rtol=1e-12, atol=1e-6)
                # ...and the Dataset's own total there.
                at = ds["load_total"].sel(time=t, station=station).values
                np.testing.assert_array_equal(got.values, at)
                assert got.sel(correlated_load=load) == out["peak_total"].sel(
                    station=station, load=load, extreme=extreme
                )


def test_peak_dataset_layout_and_units():
    out = peak_loads(_dataset())
    assert dict(out.sizes) == {"station": 2, "load": 5, "extreme": 2, "correlated_load": 5}
    assert list(out["extreme"].values) == ["max", "min"]
    assert list(out["load_units"].values) == ["N", "N m", "N m", "N", "N m"]
    assert out["peak_time"].attrs["units"] == "s"
    assert out["peak_total"].attrs["units_coordinate"] == "load_units"
    assert list(out["station_component"].values) == ["right_wing", "aft_fuselage"]
    np.testing.assert_allclose(out["peak_total"], out["peak_1g"] + out["peak_incremental"])
    high, low = out["peak_total"].sel(extreme="max"), out["peak_total"].sel(extreme="min")
    assert bool((high > low).sum() == np.isfinite(high).sum() == 8)


def test_a_response_without_station_loads_is_refused():
    with pytest.raises(ValueError, match="no load_1g"):
        peak_loads(xr.Dataset({"pitch": ("time", [0.0, 1.0])}, coords={"time": [0.0, 1.0]}))
