"""Station loads: summation of forces (SFM) and mode displacement (MDM), docs/loads.md."""

from __future__ import annotations

import numpy as np
import pytest

from flexloads.dynamics.eom import (
    build_flight_model,
    generalized_forces,
    rhs,
    velocities,
    velocity_jacobian,
)
from flexloads.dynamics.kinematics import rotation_to_body
from flexloads.dynamics.linearize import linearize
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.gust import OneMinusCosineGust
from flexloads.loads import (
    build_load_model,
    displacement_loads,
    node_accelerations,
    summation_loads,
    total_load,
    trim_loads,
)
from flexloads.model import load_model, parse_model
from flexloads.simulate import simulate_nonlinear
from tests.models import two_surface_aircraft, uniform_beam

L, MASS, TIP, TIP_MASS, CG = 6.0, 30.0, 6.0, 20.0, 0.1


def _clamped(bending=6, torsion=6, sections=60, tip=True, **extra):
    data = uniform_beam(bending=bending, torsion=torsion, sections=sections, cg_offset=CG, **extra)
    if tip:
        data["point_masses"] = [{"name": "tip", "mass": TIP_MASS, "position": [0.0, TIP, 0.0],
                                 "component": "wing", "station": TIP}]  # fmt: skip
    return build_flight_model(parse_model(data))


def _static(model):
    # Clamped at the body axes and at rest: K q = Q of gravity, nothing accelerates.
    n = model.n_elastic
    _, _, Q = generalized_forces(model, np.zeros(3), np.zeros(6 + n), np.zeros(n), np.zeros(4),
                                 1.0, parts=("gravity",))  # fmt: skip
    q = np.linalg.solve(model.structure.K[6:, 6:], Q)
    x = np.zeros(model.state_size)
    x[6 : 6 + n] = q
    return x, q


def test_sfm_gives_the_exact_static_diagrams_of_a_clamped_beam():
    model = _clamped()
    x, _ = _static(model)
    g = model.gravity
    r = np.array([0.0, 0.03, 0.05, 0.1, 1.234, 3.0, 5.95, 5.99, 6.0])
    loads = build_load_model(model, {"wing": r})
    got = summation_loads(loads, x, np.zeros_like(x), np.zeros(4), 1.0)["wing"]
    # Uniform weight w per metre, its c.g. CG aft of the r.a (a nose-up torque w CG per
    # metre), and a tip mass on the r.a at the tip, which the tip station still carries.
    w, W = MASS * g, TIP_MASS * g
    np.testing.assert_allclose(got["shear"], w * (L - r) + W, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(
        got["bending"], w * (L - r) ** 2 / 2 + W * (L - r), rtol=1e-12, atol=1e-9
    )
    np.testing.assert_allclose(got["torsion"], w * CG * (L - r), rtol=1e-12, atol=1e-9)


def test_free_tip_loads_vanish_and_the_cut_moves_with_the_beam():
    model = _clamped(tip=False)
    x, _ = _static(model)
    loads = build_load_model(model)
    got = summation_loads(loads, x, np.zeros_like(x), np.zeros(4), 1.0)["wing"]
    assert got.station[0] == 0.0 and got.station[-1] == L
    assert np.all(np.abs(got.values[-1]) < 1e-9)
    # Bending is about the deformed cut point: gravity is parallel to the deflection, so
    # the diagram is that of the undeformed beam (a cut point left undeformed would not
    # change it either; the torsion about the e.a, offset here, tells the two apart).
    np.testing.assert_allclose(got["bending"], MASS * model.gravity * (L - got.station) ** 2 / 2,
                               rtol=1e-12, atol=1e-9)  # fmt: skip


def test_torsion_about_the_ea_and_the_ra_differ_by_offset_times_shear():
    y = 0.12
    model = _clamped(ea_offset=y, k=3.0e4)
    x, _ = _static(model)
    got = summation_loads(build_load_model(model), x, np.zeros_like(x), np.zeros(4), 1.0)["wing"]
    np.testing.assert_allclose(got["torsion"] - got["torsion_ea"], y * got["shear"],
                               rtol=1e-10, atol=1e-9)  # fmt: skip
    # The weight's c.g. lies CG − y aft of the e.a: the torque about it is w (CG − y) per metre.
    w, W = MASS * model.gravity, TIP_MASS * model.gravity
    r = got.station
    expected = w * (CG - y) * (L - r) - y * W
    np.testing.assert_allclose(got["torsion_ea"], expected, rtol=1e-9, atol=1e-6)


@pytest.mark.parametrize("strain_energy", ["elastic_axis", "paper"])
def test_mdm_converges_to_sfm_on_a_clamped_beam_in_static_equilibrium(strain_energy):
    # A fine discretization so that the shape functions, not the sections, limit MDM.
    r = np.linspace(0.0, 5.0, 11)
    errors = {}
    for count in (2, 4, 8):
        model = _clamped(bending=count, torsion=count, sections=240, tip=False,
                         strain_energy=strain_energy)  # fmt: skip
        x, q = _static(model)
        sfm = summation_loads(build_load_model(model, {"wing": r}), x, np.zeros_like(x),
                              np.zeros(4), 1.0)["wing"]  # fmt: skip
        mdm = displacement_loads(model.structure, q, {"wing": r})["wing"]
        errors[count] = {
            name: np.abs(mdm[name] - sfm[name]).max() / np.abs(sfm[name]).max()
            for name in ("shear", "bending", "torsion_ea")
        }
    # Measured (docs/loads.md): bending falls as N^-2, shear and torsion as N^-1.
    assert errors[8]["bending"] < errors[4]["bending"] / 3.0 < errors[2]["bending"] / 9.0
    assert errors[8]["bending"] < 3e-3
    for name in ("shear", "torsion_ea"):
        assert errors[8][name] < errors[4][name] / 1.7 < errors[2][name] / 2.9
        assert errors[8][name] < 0.06


def test_mdm_bending_sign_follows_the_convention():
    # A cantilever drooping under its weight has its upper fibre in tension: positive.
    model = _clamped(tip=False)
    _, q = _static(model)
    mdm = displacement_loads(model.structure, q)["wing"]
    assert mdm["bending"][0] > 0.0 and mdm["shear"][1] > 0.0


@pytest.fixture(scope="module")
def twinjet():
    model = build_flight_model(load_model("twinjet"))
    result = trim(model, TrimCondition(250.0, 7620.0))
    return model, result, build_load_model(model)


def _perturbed(model, result, seed=3):
    rng = np.random.default_rng(seed)
    x = model.state_from_velocities(np.zeros(3), result.angles, result.q, result.V)
    n = model.n_elastic
    x[6 : 6 + n] += 1e-2 * rng.standard_normal(n)
    x[6 + n :] += 1e2 * rng.standard_normal(6 + n)
    return x


def test_velocity_rates_and_node_accelerations_are_the_time_derivatives(twinjet):
    model, result, _ = twinjet
    x = _perturbed(model, result)
    xdot = rhs(model, 0.0, x, result.controls, result.density)
    # V̇ against the velocity Jacobian applied to ẋ.
    from flexloads.loads.summation import velocity_rates

    _, Vdot = velocity_rates(model, x, xdot)
    np.testing.assert_allclose(Vdot, velocity_jacobian(model, x) @ xdot, rtol=1e-9,
                               atol=1e-9 * np.abs(Vdot).max())  # fmt: skip
    # a_n against d/dt of the inertial velocity C(θ)ᵀ v_n along ẋ, by complex step.
    nodes = model.structure.nodes

    def inertial_velocity(z):
        _, angles, q, p = model.unpack(z)
        V = velocities(model, q, p)
        v = V[0:3] + np.cross(V[3:6], nodes.position + nodes.Phi @ q) + nodes.Phi @ V[6:]
        return (v @ rotation_to_body(angles)).ravel()

    h = 1e-30
    expected = np.imag(inertial_velocity(x + 1j * h * xdot)) / h
    a, _, _ = node_accelerations(model, x, xdot)
    got = (a @ rotation_to_body(model.unpack(x)[1])).ravel()
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


def _balance(loads, x, xdot, controls, density, t=0.0, wind=None):
    got = summation_loads(loads, x, xdot, controls, density, t, wind)
    biggest = max(np.abs(v.values).max() for v in got.values())
    fore, aft = got["fore_fuselage"], got["aft_fuselage"]
    assert fore.station[0] == 0.0 and aft.station[0] == 0.0
    # Both fuselage halves start at O_f: their root loads, everything attached included,
    # are what one half passes to the other and balance.
    assert np.abs(fore.force[0] + aft.force[0]).max() < 1e-9 * biggest
    assert np.abs(fore.moment[0] + aft.moment[0]).max() < 1e-9 * biggest
    for v in got.values():
        assert np.abs(v.values[-1]).max() < 1e-9 * biggest, v.component
    F, M = total_load(loads, x, xdot, controls, density, t, wind)
    assert np.abs(F).max() < 1e-9 * biggest and np.abs(M).max() < 1e-9 * biggest
    return got, biggest


def test_free_aircraft_balances_in_trim_and_through_a_gust(twinjet):
    model, result, loads = twinjet
    x0 = model.state_from_velocities(np.zeros(3), result.angles, result.q, result.V)
    xdot = rhs(model, 0.0, x0, result.controls, result.density)
    got, biggest = _balance(loads, x0, xdot, result.controls, result.density)
    # Trim: the wings lift upward, so their root shear is negative.
    assert got["right_wing"]["shear"][0] < -0.1 * biggest
    np.testing.assert_allclose(got["left_wing"].values, got["right_wing"].values, rtol=1e-9,
                               atol=1e-9 * biggest)  # fmt: skip
    linear = linearize(model, result)
    gust = OneMinusCosineGust(5.0, 15.0, front=0.0)
    times = np.array([0.0, 0.04, 0.08])
    # The balance holds at any state: a loose tolerance keeps the integration short.
    solution = simulate_nonlinear(model, linear.x0, linear.u0, result.density, times, wind=gust,
                                  jacobian=linear.A, drift=linear.drift, rtol=1e-6,
                                  atol=1e-8)  # fmt: skip
    moved = 0.0
    for t, x in zip(times, solution.states, strict=True):
        xdot = rhs(model, t, x, result.controls, result.density, gust)
        now, _ = _balance(loads, x, xdot, result.controls, result.density, t, gust)
        moved = max(moved, abs(now["right_wing"]["bending"][0] - got["right_wing"]["bending"][0]))
    assert moved > 1e-3 * biggest  # the gust does load the wing


def test_pull_up_wing_root_loads_by_hand():
    aircraft, wing, _ = two_surface_aircraft()
    model = build_flight_model(aircraft)
    V, n_load = 120.0, 2.5
    # No thrust: the pitch rate tilts the tail's lift, so the path angle γ balances F_x.
    free = ("pitch", "elevator", "elastic", "flight_path")
    result = trim(model, TrimCondition(V, 3000.0, load_factor=n_load, free=free))
    got = trim_loads(build_load_model(model, {"right_wing": [0.0, 2.0]}), result)["right_wing"]
    # By hand: strips and masses at the middles of 20 equal lengths; the a.c. and c.g. on
    # the r.a, at x = 0 where the pitch rate adds no velocity. Each strip lifts
    # q c Δ a (α + i), α = θ − γ, normal to the flight path; in the pull-up every mass
    # accelerates at (n − 1) g normal to the path, and weighs m g along the vertical. The
    # section normal is turned by α + i from the path's normal and θ + i from the vertical.
    count = 20
    h = wing["length"] / count
    station = (np.arange(count) + 0.5) * h
    theta, gamma, incidence = np.radians(
        [result.values["pitch"], result.values["flight_path"], wing["incidence"]]
    )
    alpha = theta - gamma
    lift = 0.5 * result.density * V**2 * wing["chord"] * h * wing["slope"] * (alpha + incidence)
    mass = 5.0
    normal_load = (lift - (n_load - 1) * mass * model.gravity) * np.cos(alpha + incidence) - (
        mass * model.gravity * np.cos(theta + incidence)
    )
    for k, r in enumerate((0.0, 2.0)):
        arm = np.where(station > r, station - r, 0.0)
        fraction = np.clip((station + h / 2 - r) / h, 0.0, 1.0)  # the cut at 2.0 takes a third
        arm = np.where(fraction < 1.0, (station + h / 2 - r) / 2, arm) * (fraction > 0)
        net = normal_load * fraction
        assert got["shear"][k] == pytest.approx(-net.sum(), rel=1e-7)
        assert got["bending"][k] == pytest.approx(-(net * arm).sum(), rel=1e-7)
    # Nearly "outboard lift minus n times outboard weight": γ is small.
    assert abs(gamma) < np.radians(1.0)
    outboard = -count * (lift - n_load * mass * model.gravity) * np.cos(alpha + incidence)
    assert got["shear"][0] == pytest.approx(outboard, rel=1e-2)
    # Signs as the convention says: net lift up outboard, negative shear and bending.
    assert got["shear"][0] < 0.0 and got["bending"][0] < 0.0


def test_stations_outside_a_beam_are_refused():
    model = _clamped(tip=False)
    with pytest.raises(ValueError, match=r"stations\[wing\]"):
        build_load_model(model, {"wing": [7.0]})
    with pytest.raises(ValueError, match="unknown component"):
        build_load_model(model, {"tail": [1.0]})


def test_linear_load_rows_match_sfm_on_the_linear_history(twinjet):
    from flexloads.dynamics.gust_inputs import strip_gust_inputs
    from flexloads.loads.linear import linear_loads
    from flexloads.simulate import simulate_linear

    model, result, loads = twinjet
    linear = linearize(model, result)
    rows = linear_loads(loads, linear, result.density)
    assert rows.C.shape == (len(rows.y0), model.state_size) and len(set(rows.labels)) == len(
        rows.y0
    )
    dt = 0.01
    times = np.arange(0.0, 0.4, dt)
    errors = []
    for amplitude in (1.0, 0.5):
        gust = OneMinusCosineGust(amplitude, 30.0, front=10.0)
        w_held = strip_gust_inputs(model, result, gust, times + dt / 2)
        # An elevator pulse with the gust, so that the D rows are exercised too.
        u = np.zeros((len(times), 4))
        u[(times > 0.1) & (times < 0.2), 0] = np.radians(0.2) * amplitude
        inputs = np.hstack([w_held, u])
        dx = simulate_linear(linear.A, np.hstack([linear.E, linear.B]), inputs, dt)
        w = strip_gust_inputs(model, result, gust, times)
        y = rows.y0 + dx @ rows.C.T + u @ rows.D.T + w @ rows.F.T
        exact = []
        for k in range(len(times)):
            x, controls = linear.x0 + dx[k], linear.u0 + u[k]
            wind = _column_wind(w[k])
            xdot = rhs(model, 0.0, x, controls, result.density, wind)
            got = summation_loads(loads, x, xdot, controls, result.density, 0.0, wind)
            exact.append(np.concatenate([got[c].values.T.ravel() for c in loads.cuts]))
        increment = np.abs(y - rows.y0).max()
        errors.append(np.abs(y - np.array(exact)).max() / increment)
    # First order: the relative difference halves with the amplitude (measured 3.4e-4 at
    # 1 m/s with the pulse, docs/loads.md).
    assert errors[0] < 1e-3
    assert errors[1] == pytest.approx(errors[0] / 2, rel=0.1)


def _column_wind(w):
    # Upward gust w_k at strip k, the input of the linear model's E.
    def wind(positions, t):
        out = np.zeros(positions.shape, dtype=np.result_type(positions, w))
        out[:, 2] = -w
        return out

    return wind
