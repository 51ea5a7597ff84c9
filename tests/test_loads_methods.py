"""Station loads by SFM, MDM and MAM as linear outputs, and on nonlinear histories
(docs/loads.md, "Choosing a method")."""

import numpy as np
import pytest

from flexloads.dynamics.eom import generalized_forces, velocities
from flexloads.dynamics.gust_inputs import strip_gust_inputs
from flexloads.dynamics.linearize import strip_wind
from flexloads.gust import OneMinusCosineGust, front_ahead_of
from flexloads.loads import displacement_loads
from flexloads.loads.acceleration import acceleration_loads, mode_acceleration
from flexloads.loads.linear import retained_projector
from flexloads.loads.stations import MonitoringStation
from flexloads.modes import solve_modes
from flexloads.outputs import STATION_LOADS, station_load_outputs
from flexloads.response import NONLINEAR_ATOL, NONLINEAR_RTOL, fly_gust
from flexloads.simulate import simulate_linear, simulate_nonlinear

STATIONS = (
    MonitoringStation("wing_root", "right_wing", 0.0),
    MonitoringStation("tail_root", "right_tail", 0.0),
    MonitoringStation("aft_root", "aft_fuselage", 0.0),
    MonitoringStation("wing_mid", "right_wing", 3.1),
)
# MDM's own (torsion about the e.a; no lateral loads on a surface): what displacement_loads
# gives, in the order of STATION_LOADS with torsion_ea in the torsion slot.
MDM_COLUMNS = ("shear", "bending", "torsion_ea", "lateral_shear", "lateral_bending")
# Root loads of the twin-jet in 1-g trim by full-order MDM, docs/loads.md (N, N m).
TRIM_MDM = {
    "wing_root": {"shear": -5233.0, "bending": -71610.0, "torsion": 21181.0},
    "tail_root": {"shear": -375.0, "bending": -1371.0, "torsion": -170.0},
    "aft_root": {"shear": 9140.0, "bending": 51635.0},
}


def _mdm(structure, q):
    # displacement_loads itself at the stations, by (station, load) as the Dataset has them.
    per = {}
    for s in STATIONS:
        per.setdefault(s.component, []).append(s.station_m)
    got = displacement_loads(structure, q, per)
    out = np.full((len(STATIONS), len(STATION_LOADS)), np.nan)
    for k, s in enumerate(STATIONS):
        loads = got[s.component]
        i = list(loads.station).index(s.station_m)
        for j, name in enumerate(MDM_COLUMNS):
            if name in loads.names:
                out[k, j] = loads[name][i]
    return out


def _mam(structure, mam, V_q, force):
    per = {}
    for s in STATIONS:
        per.setdefault(s.component, []).append(s.station_m)
    eta = mam.shapes.T @ structure.M0 @ np.concatenate([np.zeros(6), V_q])
    got = acceleration_loads(structure, mam, eta, force, per)
    out = np.full((len(STATIONS), len(STATION_LOADS)), np.nan)
    for k, s in enumerate(STATIONS):
        loads = got[s.component]
        i = list(loads.station).index(s.station_m)
        for j, name in enumerate(MDM_COLUMNS):
            if name in loads.names:
                out[k, j] = loads[name][i]
    return out


def _relative(got, expected):
    # Largest difference at each station relative to its largest load (of any kind and
    # time): the lateral loads of a symmetric flight are round-off, not a scale.
    axes = tuple(i for i in range(expected.ndim) if i != expected.ndim - 2)
    scale = np.nanmax(np.abs(expected), axis=axes)
    return np.nanmax(np.abs(got - expected), axis=axes) / scale


def _forces(model, x, u, density, wind=None, t=0.0):
    R, angles, q, p = model.unpack(x)
    V = velocities(model, q, p)
    return np.concatenate(generalized_forces(model, angles, V, q, u, density, R, t, wind))


def _gust(model, amplitude, gradient):
    front = front_ahead_of(model.strips.position[:, 0])
    return OneMinusCosineGust(amplitude, gradient, front=front)


@pytest.fixture(scope="module")
def modes(twinjet_model):
    return solve_modes(twinjet_model.structure)


def test_mdm_rows_are_displacement_loads_of_the_response_q(
    twinjet_model, twinjet_trim, twinjet_linear, twinjet_gain
):
    # MDM is linear in q: the rows on the response's own elastic coordinates give exactly
    # displacement_loads of q0 + δq, and the 1-g loads are those of the trim deformation.
    times = np.arange(0.0, 0.4, 0.01)
    got = fly_gust(twinjet_model, twinjet_trim, twinjet_linear, _gust(twinjet_model, 5.0, 20.0),
                   times, gain=twinjet_gain, stations=STATIONS, load_method="mdm")  # fmt: skip
    S, q0 = twinjet_model.structure, twinjet_trim.q
    base = _mdm(S, q0)
    assert _relative(got["load_1g"].values, base).max() < 1e-10
    expected = np.array([_mdm(S, q0 + dq) for dq in got["elastic"].values]) - base
    assert _relative(got["load_incremental"].values, expected).max() < 1e-10
    assert np.nanmin(np.nanmax(np.abs(expected), axis=(0, 2))) > 10.0  # a real increment
    for name in ("load_1g", "load_incremental", "load_total"):
        assert got[name].attrs["method"] == "mdm"


def test_mam_rows_are_acceleration_loads_on_the_same_history(
    twinjet_model, twinjet_trim, twinjet_linear, twinjet_gain, modes
):
    # The MAM rows are the first-order part of acceleration_loads evaluated on the history
    # with the exact generalized forces f(x0 + δx, u0 + δu, w): their difference is second
    # order, so it falls as the amplitude, relative to the increment (0.5 and 0.25 m/s).
    model, result, linear = twinjet_model, twinjet_trim, twinjet_linear
    S = model.structure
    mam = mode_acceleration(S, modes, 18)
    times = np.arange(0.0, 0.4, 0.01)
    errors = []
    for amplitude in (0.5, 0.25):
        gust = _gust(model, amplitude, 20.0)
        got = fly_gust(model, result, linear, gust, times, gain=twinjet_gain, stations=STATIONS,
                       load_method="mam")  # fmt: skip
        # The response's own states (rebuilt from the same linear solve) and inputs.
        dt = times[1] - times[0]
        w_half = strip_gust_inputs(model, result, gust, times + dt / 2)
        dx = simulate_linear(linear.A - linear.B @ twinjet_gain, linear.E, w_half, dt)
        np.testing.assert_allclose(dx[:, 6 : 6 + model.n_elastic], got["elastic"].values,
                                   atol=1e-14)  # fmt: skip
        du = -dx @ twinjet_gain.T
        w = strip_gust_inputs(model, result, gust, times)
        base = _mam(S, mam, result.q, _forces(model, linear.x0, linear.u0, result.density))
        assert _relative(got["load_1g"].values, base).max() < 1e-10
        exact = np.array([
            _mam(S, mam, linear.x0[6 : 6 + model.n_elastic] + x[6 : 6 + model.n_elastic],
                 _forces(model, linear.x0 + x, linear.u0 + u, result.density, strip_wind(wk)))
            for x, u, wk in zip(dx, du, w, strict=True)
        ]) - base  # fmt: skip
        errors.append(_relative(got["load_incremental"].values, exact))
    errors = np.array(errors)
    print("MAM rows against acceleration_loads, per station, 0.5 and 0.25 m/s:", errors)
    assert errors[1].max() < 1e-3
    assert np.all(errors[0] / errors[1] > 1.7)  # second order: halves with the amplitude


def test_mam_on_a_nonlinear_history_is_acceleration_loads(
    twinjet_model, twinjet_trim, twinjet_linear, modes
):
    # fly_gust(method="nonlinear", load_method="mam") against acceleration_loads on the
    # nonlinear solution's own states, forces at each sample from generalized_forces.
    model, result, linear = twinjet_model, twinjet_trim, twinjet_linear
    times = np.arange(0.0, 0.2, 0.02)
    gust = _gust(model, 4.0, 15.0)
    got = fly_gust(model, result, linear, gust, times, method="nonlinear", stations=STATIONS,
                   load_method="mam")  # fmt: skip
    solution = simulate_nonlinear(model, linear.x0, linear.u0, result.density, times, wind=gust,
                                  jacobian=linear.A, drift=linear.drift, rtol=NONLINEAR_RTOL,
                                  atol=NONLINEAR_ATOL)  # fmt: skip
    S, n = model.structure, model.n_elastic
    mam = mode_acceleration(S, modes, 18)
    expected = np.array([
        _mam(S, mam, x[6 : 6 + n], _forces(model, x, linear.u0, result.density, gust, t))
        for t, x in zip(times, solution.states, strict=True)
    ])  # fmt: skip
    assert _relative(got["load_total"].values, expected).max() < 1e-10
    assert got["load_total"].attrs["method"] == "mam"


def test_mam_with_every_mode_retained_is_mdm(twinjet_model, twinjet_trim, twinjet_linear):
    # No truncated function, no residual flexibility: MAM's rows and 1-g are MDM's.
    n = twinjet_model.n_elastic
    mdm = station_load_outputs(twinjet_model, twinjet_trim, twinjet_linear, STATIONS, "mdm")
    mam = station_load_outputs(twinjet_model, twinjet_trim, twinjet_linear, STATIONS, "mam", n)
    scale = np.abs(mdm.rows.C).max(axis=1, keepdims=True) + 1e-300
    assert np.abs(mam.rows.C - mdm.rows.C).max() / scale.max() < 1e-9
    for part in ("D", "F", "F_lateral"):
        assert np.abs(getattr(mam.rows, part)).max() < 1e-9 * np.abs(mdm.rows.C).max()
    np.testing.assert_allclose(mam.one_g, mdm.one_g, rtol=1e-9, atol=1e-6)


def test_one_g_of_mdm_and_mam_are_the_trim_numbers(twinjet_model, twinjet_trim, twinjet_linear):
    # docs/loads.md, "Convergence on the twin-jet": full-order MDM, and MAM for any N.
    for method, retained in (("mdm", 18), ("mam", 18), ("mam", 4)):
        got = station_load_outputs(twinjet_model, twinjet_trim, twinjet_linear, STATIONS,
                                   method, retained)  # fmt: skip
        for k, s in enumerate(STATIONS):
            for name, value in TRIM_MDM.get(s.name, {}).items():
                got_value = got.one_g[k, STATION_LOADS.index(name)]
                assert abs(got_value - value) <= 0.5, (method, s, name)


def test_quasi_static_gust_mam_is_closer_to_full_order_than_truncated_mdm(
    twinjet_model, twinjet_trim, twinjet_linear, twinjet_gain, modes
):
    # A 1-cosine gust of H = 2000 m (16 s at 250 m/s): the aircraft rides it nearly
    # statically, so the residual flexibility restores what truncation to N = 18 drops.
    # Largest error over 6-10 s, the gust's middle (docs/loads.md, "Choosing a method").
    model, result, linear = twinjet_model, twinjet_trim, twinjet_linear
    times = np.arange(0.0, 16.0, 0.02)
    gust = _gust(model, 5.0, 2000.0)
    got = fly_gust(model, result, linear, gust, times, gain=twinjet_gain, stations=STATIONS,
                   load_method="mam")  # fmt: skip
    full = fly_gust(model, result, linear, gust, times, gain=twinjet_gain, stations=STATIONS,
                    load_method="mdm")  # fmt: skip
    mam = mode_acceleration(model.structure, modes, 18)
    P = retained_projector(mam, model.structure.M0)
    S = model.structure
    truncated = np.array([_mdm(S, P @ dq) for dq in got["elastic"].values])
    middle = (times >= 6.0) & (times <= 10.0)  # the gust's slow middle, away from its ends
    checks = [("wing_root", "bending"), ("wing_root", "shear"), ("aft_root", "bending"),
              ("aft_root", "shear")]  # fmt: skip
    for station, load in checks:
        k, j = [s.name for s in STATIONS].index(station), STATION_LOADS.index(load)
        reference = full["load_incremental"].values[middle, k, j]
        mam_error = np.abs(got["load_incremental"].values[middle, k, j] - reference).max()
        mdm_error = np.abs(truncated[middle, k, j] - reference).max()
        size = np.abs(reference).max()
        print(station, load, size, mam_error, mdm_error)
        if station == "aft_root":
            # Truncation matters here (the fuselage functions left out): MAM removes it.
            # Measured: bending 4.5 against 49.1 N m, shear 2.8 against 21.5 N (of 282, 179).
            assert mam_error < 0.2 * mdm_error, (station, load, mam_error, mdm_error)
        else:
            # Wing root: MDM(18) is converged (0.04 %, 0.3 %); MAM's remainder, the
            # retained motion's dynamics, is as small (0.08 %, 0.5 %): measured, not better.
            assert max(mam_error, mdm_error) < 0.01 * size, (station, load, mam_error, mdm_error)
