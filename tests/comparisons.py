"""Comparisons between solution methods, shared by tests and docs/scripts."""

from __future__ import annotations

import numpy as np

from flexloads.dynamics.gust_inputs import strip_gust_inputs
from flexloads.gust import OneMinusCosineGust
from flexloads.simulate import simulate_linear, simulate_nonlinear, simulate_two_step


def gust_errors_against_nonlinear(model, result, linear, amplitudes, dt=0.002, time=0.5):
    """Relative error of the direct (b) and the paper's (a) responses against the nonlinear
    one (c), for each gust amplitude."""
    times = np.arange(0.0, time + dt / 2, dt)
    errors = {"direct": [], "paper": []}
    for amplitude in amplitudes:
        gust = OneMinusCosineGust(amplitude, 20.0, front=10.0)
        # the input held over each step is sampled at its middle: second order in dt
        w = strip_gust_inputs(model, result, gust, times + dt / 2)
        direct = simulate_linear(linear.A, linear.E, w, dt)
        paper = simulate_two_step(model, result, linear, gust, times, gust_inputs=w).total
        nonlinear = simulate_nonlinear(
            model, linear.x0, linear.u0, result.density, times, wind=gust,
            jacobian=linear.A, rtol=1e-9, atol=1e-9,
        )  # fmt: skip
        reference = nonlinear.states - linear.x0 - np.outer(times, linear.drift)
        size = np.linalg.norm(reference)
        errors["direct"].append(np.linalg.norm(reference - direct) / size)
        errors["paper"].append(np.linalg.norm(reference - paper) / size)
    return {name: np.array(values) for name, values in errors.items()}
