"""Linearization about trim: against finite differences and rigid-body approximations;
the LQR gain against python-control's."""

import control
import numpy as np
import pytest
from models import two_surface_aircraft

from flexloads.control.lqr import lqr_gain, paper_weights
from flexloads.dynamics.eom import build_flight_model, rhs
from flexloads.dynamics.gust_inputs import strip_gust_inputs
from flexloads.dynamics.linearize import linearize
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.gust import OneMinusCosineGust
from flexloads.mass_properties import mass_properties


@pytest.fixture(scope="module")
def twinjet(twinjet_model, twinjet_trim, twinjet_linear):
    return twinjet_model, twinjet_trim, twinjet_linear


def _central_difference(f, x0, j, h):
    # Fourth-order central difference: truncation O(h⁴), so the comparison is limited by
    # round-off (~1e-9 of the column here), not by the difference formula.
    e = np.zeros_like(x0)
    e[j] = h
    return (8 * (f(x0 + e) - f(x0 - e)) - (f(x0 + 2 * e) - f(x0 - 2 * e))) / (12 * h)


def _assert_columns_match(exact, f, x0, columns, relative):
    for j in columns:
        h = 1e-3 * max(1.0, abs(x0[j]))
        fd = _central_difference(f, x0, j, h)
        scale = max(np.abs(exact[:, j]).max(), 1e-9)
        assert np.abs(fd - exact[:, j]).max() < relative * scale, j


def test_complex_step_matrices_match_central_finite_differences(twinjet):
    # The criterion: agreement to 1e-6 relative, column by column.
    model, result, linear = twinjet
    x0, u0 = linear.x0, linear.u0
    _assert_columns_match(linear.A, lambda x: rhs(model, 0.0, x, u0, result.density), x0,
                          range(linear.state_size), 1e-6)  # fmt: skip
    _assert_columns_match(linear.B, lambda u: rhs(model, 0.0, x0, u, result.density), u0,
                          range(4), 1e-6)  # fmt: skip
    strips = np.linspace(0, linear.E.shape[1] - 1, 12).astype(int)  # wing, tail, fin strips
    for E, lateral in ((linear.E, False), (linear.E_lateral, True)):

        def f(w, lateral=lateral):
            def wind(positions, t):  # w_k at strip k: upward (inertial −z) or to starboard
                air = np.zeros(positions.shape)
                air[:, 1 if lateral else 2] = w if lateral else -w
                return air

            return rhs(model, 0.0, x0, u0, result.density, wind=wind)

        _assert_columns_match(E, f, np.zeros(E.shape[1]), strips, 1e-6)


def test_open_loop_is_stable_but_for_position_and_heading(twinjet):
    _, _, linear = twinjet
    eigenvalues = np.linalg.eigvals(linear.A)
    zero = np.abs(eigenvalues) < 1e-6
    assert zero.sum() == 4  # R_x, R_y, R_z and yaw: nothing restores them
    assert np.all(eigenvalues[~zero].real < 0)
    # The sweeps' and spectra's own test for neutral roots agrees, with room to spare: the
    # slowest true mode (the spiral, 2e-3 1/s) is far above its tolerance.
    from flexloads.stability.roots import neutral_roots

    neutral = neutral_roots(eigenvalues)
    np.testing.assert_array_equal(neutral, zero)
    assert np.abs(eigenvalues[~neutral]).min() > 1e3 * 1e-9 * np.abs(eigenvalues).max()


def test_paper_lqr_stabilizes_and_matches_python_control(twinjet):
    _, _, linear = twinjet
    Q, R = paper_weights(linear)
    G = lqr_gain(linear.A, linear.B, Q, R)
    K, _, _ = control.lqr(linear.A, linear.B, Q, R)
    np.testing.assert_allclose(G, K, rtol=1e-6, atol=1e-9 * np.abs(K).max())
    closed = np.linalg.eigvals(linear.A - linear.B @ G)
    assert np.all(closed.real < 0)


def test_rigid_two_surface_short_period_and_phugoid_match_the_approximations():
    aircraft, wing, tail = two_surface_aircraft()
    model = build_flight_model(aircraft)
    V, h = 120.0, 3000.0
    result = trim(model, TrimCondition(V, h, free=("pitch", "elevator", "elastic")))
    linear = linearize(model, result)
    eigenvalues = np.linalg.eigvals(linear.A)
    oscillatory = eigenvalues[(eigenvalues.imag > 1e-3) & (np.abs(eigenvalues) < 50.0)]
    phugoid = oscillatory[np.argmin(np.abs(oscillatory))]
    short = oscillatory[np.argmax(np.abs(oscillatory))]
    # Lanchester: without drag the phugoid frequency is √2 g / V and it is undamped. The
    # approximation leaves out the pitch dynamics; for this static margin it is 7 % high.
    assert abs(phugoid) == pytest.approx(np.sqrt(2) * model.gravity / V, rel=0.1)
    assert abs(phugoid.real) < 0.01 * phugoid.imag
    # Short period, two degrees of freedom (w, q) from the strips' own numbers:
    props = mass_properties(model.structure.M0)
    m, I_yy, x_cg = props.mass, props.inertia[1, 1], props.cg[0]
    q_dyn = 0.5 * result.density * V**2
    S_w, S_t = 2 * wing["length"] * wing["chord"], 2 * tail["length"] * tail["chord"]
    l_w, l_t = wing["x"] - x_cg, tail["x"] - x_cg  # a.c. ahead of the c.g. is positive
    Z_w = -q_dyn * (S_w * wing["slope"] + S_t * tail["slope"]) / (m * V)
    M_w = q_dyn * (S_w * wing["slope"] * l_w + S_t * tail["slope"] * l_t) / (I_yy * V)
    M_q = -q_dyn * (S_w * wing["slope"] * l_w**2 + S_t * tail["slope"] * l_t**2) / (I_yy * V)
    # λ² − (Z_w + M_q) λ + Z_w M_q − V M_w = 0
    approximate = np.roots([1.0, -(Z_w + M_q), Z_w * M_q - V * M_w])
    approximate = approximate[np.argmax(approximate.imag)]
    assert short.real == pytest.approx(approximate.real, rel=0.03)
    assert short.imag == pytest.approx(approximate.imag, rel=0.03)


def test_gust_reaches_each_strip_at_its_own_time(twinjet):
    model, result, _ = twinjet
    gust = OneMinusCosineGust(5.0, 30.0, front=20.0)
    times = np.linspace(0.0, 0.6, 61)
    w = strip_gust_inputs(model, result, gust, times)
    strips = model.strips
    first = np.array([times[np.argmax(w[:, k] > 0.01)] for k in range(w.shape[1])])
    # Farther aft strips meet it later: Δt = Δx / V (the fin and tail behind the wing).
    wing = np.array([c == "right_wing" for c in strips.component])
    tail = np.array([c == "right_tail" for c in strips.component])
    delay = first[tail].mean() - first[wing].mean()
    dx = strips.position[wing, 0].mean() - strips.position[tail, 0].mean()
    assert delay == pytest.approx(dx / 250.0, abs=0.02)
    assert w.max() == pytest.approx(5.0, rel=1e-3)


def test_reduced_model_with_every_shape_function_has_the_full_eigenvalues(twinjet):
    from flexloads.dynamics.reduction import reduce_linear_model
    from flexloads.modes import reduce_model, solve_modes

    model, result, linear = twinjet
    modes = solve_modes(model.structure)
    full = reduce_linear_model(
        model, result, linear, reduce_model(model.structure, modes, 32).basis
    )
    lam_full = np.sort_complex(np.linalg.eigvals(linear.A))
    lam_reduced = np.sort_complex(np.linalg.eigvals(full.A))
    np.testing.assert_allclose(lam_reduced, lam_full, atol=1e-7 * np.abs(lam_full).max())
    # The paper's 6 + 18 DOF: 48 states, the flight-mechanics roots within a few per cent.
    paper = reduce_linear_model(
        model, result, linear, reduce_model(model.structure, modes, 18).basis
    )
    assert paper.A.shape == (48, 48)

    def phugoid(A):
        lam = np.linalg.eigvals(A)
        return lam[(np.abs(lam) < 1.0) & (lam.imag > 1e-3)][0]

    assert abs(phugoid(paper.A)) == pytest.approx(abs(phugoid(linear.A)), rel=0.05)
