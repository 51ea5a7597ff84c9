"""Time integration: exact discretization, and the linear gust response converging to the
nonlinear one as the gust amplitude falls."""

import numpy as np
import pytest
from comparisons import gust_errors_against_nonlinear
from models import two_surface_aircraft

from flexloads.dynamics.eom import build_flight_model
from flexloads.dynamics.gust_inputs import strip_gust_inputs
from flexloads.dynamics.linearize import linearize
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.gust import OneMinusCosineGust
from flexloads.model import load_model
from flexloads.simulate import discretize, simulate_linear


def test_discretization_is_exact_for_a_held_input():
    # Damped oscillator under a constant force: x(t) in closed form.
    omega, zeta, force = 3.0, 0.1, 2.0
    A = np.array([[0.0, 1.0], [-(omega**2), -2 * zeta * omega]])
    B = np.array([[0.0], [1.0]])
    dt, n = 0.37, 20
    states = simulate_linear(A, B, np.full((n, 1), force), dt)
    t = dt * np.arange(n)
    wd = omega * np.sqrt(1 - zeta**2)
    static = force / omega**2
    decay = np.exp(-zeta * omega * t)
    exact = static * (1 - decay * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t)))
    np.testing.assert_allclose(states[:, 0], exact, atol=1e-12)
    Phi, _ = discretize(A, B, dt)
    np.testing.assert_allclose(np.linalg.eigvals(Phi), np.exp(np.linalg.eigvals(A) * dt))


@pytest.fixture(scope="module")
def flexible_two_surface():
    aircraft, _, _ = two_surface_aircraft(stiffness=3e6)
    model = build_flight_model(aircraft)
    result = trim(model, TrimCondition(120.0, 3000.0, free=("pitch", "elevator", "elastic")))
    return model, result, linearize(model, result)


def test_linear_gust_responses_converge_to_the_nonlinear_one(flexible_two_surface):
    errors = gust_errors_against_nonlinear(*flexible_two_surface, amplitudes=(0.4, 0.2, 0.1))
    for name, values in errors.items():
        # The neglected terms are quadratic: the relative error halves with the amplitude.
        np.testing.assert_allclose(values[:-1] / values[1:], 2.0, rtol=0.1, err_msg=name)
        assert values[-1] < 1e-3, name


def test_symmetric_gust_on_a_symmetric_aircraft_has_no_lateral_response(
    twinjet_model, twinjet_trim, twinjet_linear
):
    model, result, linear = twinjet_model, twinjet_trim, twinjet_linear
    dt = 0.005
    times = np.arange(0.0, 2.0, dt)
    w = strip_gust_inputs(model, result, OneMinusCosineGust(5.0, 60.0, front=20.0), times)
    states = simulate_linear(linear.A, linear.E, w, dt)
    n = model.n_elastic
    lateral = [1, 3, 5, 6 + n + 1, 6 + n + 3, 6 + n + 5]  # R_y, roll, yaw, p_Vy, p_Ωx, p_Ωz
    longitudinal = [2, 4, 6 + n + 0, 6 + n + 2, 6 + n + 4]
    scale = np.abs(states[:, longitudinal]).max(axis=0)
    assert scale.min() > 0
    assert np.abs(states[:, lateral]).max() < 1e-9 * scale.max()


def test_papers_product_of_inertia_makes_a_symmetric_gust_roll_the_aircraft_a_little():
    from flexloads.mass_properties import mass_properties
    from flexloads.model import parse_model

    data = load_model("twinjet").model_dump(mode="python", exclude_none=True)
    cg = mass_properties(build_flight_model(load_model("twinjet")).structure.M0).cg
    # 1 kg at (0.9 m, 0.9 m) from the c.g. gives Table 1's I_xy = 0.8072 kg·m² (to 1e-3).
    asymmetry = {"name": "asymmetry", "mass": 1.0, "position": [cg[0] + 0.9, 0.8968, cg[2]]}
    data["point_masses"] = [*data["point_masses"], asymmetry]
    model = build_flight_model(parse_model(data))
    assert mass_properties(model.structure.M0).moments["Ixy"] == pytest.approx(0.8072, rel=2e-3)
    # The aileron's side force on the dihedral wings is balanced by a little bank.
    free = ("pitch", "bank", "elevator", "aileron", "rudder", "throttle", "elastic")
    result = trim(model, TrimCondition(250.0, 7620.0, free=free))
    linear = linearize(model, result)
    dt = 0.005
    times = np.arange(0.0, 2.0, dt)
    w = strip_gust_inputs(model, result, OneMinusCosineGust(5.0, 60.0, front=20.0), times)
    states = simulate_linear(linear.A, linear.E, w, dt)
    roll, pitch = np.abs(states[:, 3]).max(), np.abs(states[:, 4]).max()
    assert 0.0 < roll < 1e-3 * pitch


def test_papers_two_step_procedure_matches_the_direct_method_without_control(
    flexible_two_surface,
):
    from flexloads.simulate import simulate_two_step

    model, result, linear = flexible_two_surface
    errors = []
    for dt in (0.004, 0.002):
        times = np.arange(0.0, 0.5 + dt / 2, dt)
        gust = OneMinusCosineGust(0.2, 20.0, front=10.0)
        w = strip_gust_inputs(model, result, gust, times + dt / 2)
        direct = simulate_linear(linear.A, linear.E, w, dt)
        two = simulate_two_step(model, result, linear, gust, times, gust_inputs=w)
        errors.append(np.linalg.norm(two.total - direct) / np.linalg.norm(direct))
        # The zero order carries most of the motion; the first order the elastic part.
        assert np.abs(two.zero_order[:, 6 : 6 + model.n_elastic]).max() == 0.0
    # Equal up to the time discretization (second order: a quarter per halving of dt).
    assert errors[1] < 1e-4 and errors[1] < errors[0] / 3.0


def test_undamped_unforced_reduced_model_conserves_energy_over_many_periods():
    from flexloads.modes import reduce_model, solve_modes

    structure = build_flight_model(load_model("twinjet")).structure
    reduced = reduce_model(structure, solve_modes(structure), 18)
    M, K = reduced.M, reduced.K
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), np.zeros((n, n))]])
    period = 1.0 / reduced.frequencies_hz[-1]
    dt = period / 20
    steps = 20 * 200  # 200 periods of the highest retained shape function
    rng = np.random.default_rng(3)
    x0 = np.concatenate([rng.normal(size=n) * 1e-2, rng.normal(size=n)])
    states = simulate_linear(A, np.zeros((2 * n, 1)), np.zeros((steps, 1)), dt, x0)

    def energy(x):
        return 0.5 * x[n:] @ M @ x[n:] + 0.5 * x[:n] @ K @ x[:n]

    e = np.array([energy(x) for x in states[::100]])
    np.testing.assert_allclose(e, e[0], rtol=1e-9)
