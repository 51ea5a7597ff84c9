"""Station loads in a response: linear output rows against SFM on the nonlinear history,
the spectra against a sinusoidal gust flown in time, and 1-g + incremental (docs/loads.md)."""

import numpy as np
import pytest
from test_response import AIRSPEED, _FrozenSine

from flexloads.dynamics.gust_inputs import strip_gust_inputs
from flexloads.gust import OneMinusCosineGust, front_ahead_of, von_karman_psd
from flexloads.loads import build_load_model, trim_loads
from flexloads.loads.stations import MonitoringStation
from flexloads.outputs import (
    STATION_LOADS,
    output_histories,
    response_outputs,
    signal_name,
    station_load_outputs,
)
from flexloads.response import NONLINEAR_ATOL, NONLINEAR_RTOL, fly_gust, turbulence_dataset
from flexloads.simulate import simulate_linear, simulate_nonlinear

# Wing root shear and bending, the aft fuselage's root (the tail and fin on it) and the
# tail's root; one point along the wing that is not a section station.
STATIONS = (
    MonitoringStation("wing_root", "right_wing", 0.0),
    MonitoringStation("aft_root", "aft_fuselage", 0.0),
    MonitoringStation("tail_root", "right_tail", 0.0),
    MonitoringStation("wing_mid", "right_wing", 3.1),
)
# Not the tail-root bending and torsion: their second-order parts are 2.5e-6 and 4e-5 of
# their increments at 1 m/s, and by 4 m/s a higher-order part is as large (docs/loads.md).
CHECKED = [("wing_root", "shear"), ("wing_root", "bending"), ("wing_root", "torsion"),
           ("aft_root", "shear"), ("aft_root", "bending"), ("tail_root", "shear"),
           ("wing_mid", "bending")]  # fmt: skip


@pytest.fixture(scope="module")
def monitored(twinjet_model, twinjet_trim, twinjet_linear):
    return station_load_outputs(twinjet_model, twinjet_trim, twinjet_linear, STATIONS)


def _gust(model, amplitude):
    return OneMinusCosineGust(amplitude, 20.0, front=front_ahead_of(model.strips.position[:, 0]))


def _pick(values, station, load):
    return values[..., [s.name for s in STATIONS].index(station), STATION_LOADS.index(load)]


def test_linear_rows_against_sfm_on_the_nonlinear_history(
    twinjet_model, twinjet_trim, twinjet_linear, twinjet_gain, monitored
):
    # fly_gust(method="nonlinear") recovers its loads by SFM on the nonlinear solution; the
    # linear rows y = C δx + D δu + F w evaluated on the same solution differ from them by
    # the second-order terms only, so their difference relative to the increment halves
    # with the gust amplitude. Closed loop, so that the D rows enter.
    model, result, linear, gain = twinjet_model, twinjet_trim, twinjet_linear, twinjet_gain
    times = np.arange(0.0, 0.5, 0.01)
    errors = {key: [] for key in CHECKED}
    for amplitude in (4.0, 2.0, 1.0):
        gust = _gust(model, amplitude)
        data = fly_gust(model, result, linear, gust, times, method="nonlinear", gain=gain,
                        stations=STATIONS)  # fmt: skip
        # The same integration as fly_gust's, for the states the rows are applied to.
        solution = simulate_nonlinear(model, linear.x0, linear.u0, result.density, times,
                                      wind=gust, jacobian=linear.A - linear.B @ gain, gain=gain,
                                      drift=linear.drift, rtol=NONLINEAR_RTOL,
                                      atol=NONLINEAR_ATOL)  # fmt: skip
        dx = solution.states - linear.x0 - np.outer(times, linear.drift)
        w = strip_gust_inputs(model, result, gust, times)
        rows = output_histories(model, linear.x0, dx, -dx @ gain.T, w, extra=monitored.outputs)
        start = len(rows.names) - len(monitored.outputs)
        by_rows = monitored.arrange(rows.values[:, start:], monitored.index)
        sfm = data.load_incremental.values
        for key in CHECKED:
            increment = np.abs(_pick(sfm, *key)).max()
            assert increment > 0.0, key
            errors[key].append(np.abs(_pick(by_rows, *key) - _pick(sfm, *key)).max() / increment)
    for key, (e4, e2, e1) in errors.items():
        # Measured (docs/loads.md): wing-root bending 1.1e-4 of the increment at 1 m/s.
        assert e1 < 1e-2, (key, e1)
        assert e4 / e2 == pytest.approx(2.0, rel=0.15), (key, errors[key])
        assert e2 / e1 == pytest.approx(2.0, rel=0.15), (key, errors[key])


@pytest.mark.parametrize("frequency_hz", [0.3, 6.0])
def test_wing_root_bending_spectrum_matches_a_sinusoidal_gust_flown_in_time(
    twinjet_model, twinjet_trim, twinjet_linear, twinjet_gain, monitored, frequency_hz
):
    # As tests/test_response.py does for the pitch: the time-domain simulator flies a
    # frozen sinusoidal field through every strip, and the steady amplitude of the
    # wing-root bending moment (C δx + F w, the controls closed) must be |H(ω)| of the
    # spectra, which enter Ā = σ_y/σ_w.
    model, result, linear, gain = twinjet_model, twinjet_trim, twinjet_linear, twinjet_gain
    omega = 2 * np.pi * frequency_hz
    spectra = turbulence_dataset(model, result, linear, 1.0, gain=gain, omega=np.array([omega]),
                                 stations=STATIONS)  # fmt: skip
    gust_psd = von_karman_psd(omega / AIRSPEED) / AIRSPEED
    psd = spectra.load_psd.sel(station="wing_root", load="bending").values[0]
    H = np.sqrt(psd / gust_psd)
    dt = 0.002
    times = np.arange(0.0, 40.0 + 10.0 / frequency_hz, dt)
    field = _FrozenSine(omega / AIRSPEED)
    held = strip_gust_inputs(model, result, field, times + dt / 2)
    states = simulate_linear(linear.A - linear.B @ gain, linear.E, held, dt)
    outputs = response_outputs(model, linear, gain, extra=monitored.outputs)
    row = outputs.names.index("load/wing_root/bending")
    w = strip_gust_inputs(model, result, field, times)
    y = states @ outputs.C[row] + w @ outputs.F[row]
    last = slice(len(times) - round(10 / frequency_hz / dt), None)
    basis = np.column_stack([np.cos(omega * times[last]), np.sin(omega * times[last])])
    coefficients, *_ = np.linalg.lstsq(basis, y[last], rcond=None)
    # 5e-3: the ZOH step and what is left of the transients, as for the pitch.
    assert np.hypot(*coefficients) == pytest.approx(H, rel=5e-3)
    # The design load is the 1-g load ± U_σ Ā.
    design = spectra.load_design.sel(station="wing_root", load="bending").values
    one_g = float(spectra.load_1g.sel(station="wing_root", load="bending"))
    A_bar = float(spectra.load_A_bar.sel(station="wing_root", load="bending"))
    np.testing.assert_allclose(design, [one_g + A_bar, one_g - A_bar], rtol=1e-12)


@pytest.mark.parametrize("method", ["direct", "paper", "nonlinear"])
def test_increment_is_zero_before_the_gust_and_1g_is_the_trim_loads(
    twinjet_model, twinjet_trim, twinjet_linear, method
):
    model, result, linear = twinjet_model, twinjet_trim, twinjet_linear
    times = np.arange(0.0, 0.05, 0.01)
    data = fly_gust(model, result, linear, _gust(model, 2.0), times, method=method,
                    stations=STATIONS)  # fmt: skip
    # The 1-g part against trim_loads of a load model of every component (default stations
    # plus the mid-wing one), not the stations-only one the response builds.
    full = build_load_model(model, {"right_wing": [0.0, 3.1]})
    one_g = trim_loads(full, result)
    for k, s in enumerate(STATIONS):
        got = one_g[s.component]
        at = int(np.argmin(np.abs(got.station - s.station_m)))
        assert got.station[at] == s.station_m
        for j, load in enumerate(STATION_LOADS):
            value = data.load_1g.values[k, j]
            if load in got.names:
                assert value == pytest.approx(got[load][at], rel=1e-12, abs=1e-9), (s, load)
            else:
                assert np.isnan(value), (s, load)
    biggest = np.nanmax(np.abs(data.load_1g.values))
    # Every strip is in still air at t = 0: nothing has changed yet.
    assert np.nanmax(np.abs(data.load_incremental.values[0])) < 1e-7 * biggest
    assert np.nanmax(np.abs(data.load_incremental.values[-1])) > 1e-3 * biggest
    np.testing.assert_array_equal(data.load_total.values,
                                  data.load_1g.values + data.load_incremental.values)  # fmt: skip
    assert list(data.units.values) == ["N", "N m", "N m", "N", "N m"]
    assert list(data.station_component.values) == [s.component for s in STATIONS]


def test_station_load_outputs_are_rows_of_their_stations_only(monitored, twinjet_linear):
    # The rows' trim values are the 1-g loads; lateral loads only where the beam has them.
    np.testing.assert_allclose(monitored.arrange(monitored.rows.y0, monitored.sfm_index),
                               monitored.one_g, rtol=1e-9, atol=1e-6, equal_nan=True)  # fmt: skip
    assert set(monitored.loads.cuts) == {s.component for s in STATIONS}
    names = [o.name for o in monitored.outputs]
    assert "load/aft_root/lateral_bending" in names and "load/wing_root/lateral_shear" not in names
    assert all(signal_name(n).startswith("load_") for n in names)
    with pytest.raises(ValueError, match="repeated"):
        station_load_outputs(monitored.loads.model, None, twinjet_linear, STATIONS[:1] * 2)


def test_python_control_export_carries_the_station_loads(twinjet_model, twinjet_linear, monitored):
    pytest.importorskip("control")
    from flexloads.export import to_statespace

    system = to_statespace(twinjet_model, twinjet_linear, extra=monitored.outputs)
    name = signal_name("load/wing_root/bending")
    assert name == "load_wing_root_bending" and name in system.output_labels
    k = system.output_labels.index(name)
    elevator = system.input_labels.index("elevator")
    assert system.D[k, elevator] == monitored.rows.D[monitored.sfm_index[0, 1], 0]
    np.testing.assert_array_equal(system.C[k], monitored.rows.C[monitored.sfm_index[0, 1]])
    assert (
        system.D[k, system.input_labels.index("w_0")]
        == monitored.rows.F[monitored.sfm_index[0, 1], 0]
    )
