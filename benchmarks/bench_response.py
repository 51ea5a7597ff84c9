"""Benchmark: one gust case and one turbulence case of the twin-jet, stage by stage.

Run: ``python benchmarks/bench_response.py``. Prints wall times (best of three) and ratios
against baselines measured in the same run:

- the turbulence frequency response by modal decomposition against one linear solve per
  frequency (the former implementation), on the same grid;
- the gust dataset's first-order rates (one velocity Jacobian) against the exact map
  V = M(q)⁻¹p applied sample by sample.

These are the per-case costs a batched load-case engine multiplies by its case count.
"""

from __future__ import annotations

import time

import numpy as np

from flexloads.control.lqr import lqr_gain, paper_weights
from flexloads.dynamics.eom import build_flight_model
from flexloads.dynamics.gust_inputs import strip_delays_along_path, strip_gust_inputs
from flexloads.dynamics.linearize import linearize
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.gust import OneMinusCosineGust, front_ahead_of
from flexloads.model import load_model
from flexloads.outputs import output_histories, response_outputs
from flexloads.results import gust_response_dataset
from flexloads.simulate import simulate_linear
from flexloads.spectral import frequency_grid, frequency_response


def _best_of(fn, repeat=3):
    best, result = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t0)
    return best, result


def main() -> None:
    """Time each stage and print the ratios."""
    t_build, model = _best_of(lambda: build_flight_model(load_model("twinjet")))
    condition = TrimCondition(250.0, 7620.0)
    t_trim, result = _best_of(lambda: trim(model, condition))
    t_linear, linear = _best_of(lambda: linearize(model, result))
    t_lqr, gain = _best_of(lambda: lqr_gain(linear.A, linear.B, *paper_weights(linear)))
    closed = linear.A - linear.B @ gain
    print(f"twin-jet: {linear.state_size} states, {linear.E.shape[1]} strips")
    print(f"  build {t_build:8.3f} s   trim {t_trim:8.3f} s   linearize {t_linear:8.3f} s   "
          f"LQR {t_lqr:8.3f} s")  # fmt: skip

    # Gust: 8 s at 5 ms, the paper's gust.
    dt = 0.005
    times = np.arange(0.0, 8.0 + dt / 2, dt)
    front = front_ahead_of(model.strips.position)
    gust = OneMinusCosineGust.lasting(5.0, 4.0, 250.0, front=front)
    t_inputs, w = _best_of(lambda: strip_gust_inputs(model, result, gust, times + dt / 2))
    t_sim, states = _best_of(lambda: simulate_linear(closed, linear.E, w, dt))
    controls, at_origin = -states @ gain.T, w[:, 0]

    def dataset(exact):
        n, names = model.n_elastic, model.structure.coordinate_names[6:]
        outputs = output_histories(model, linear.x0, states, controls, exact=exact)
        return gust_response_dataset(times, outputs, states[:, 6 : 6 + n], names, at_origin, {})

    t_first, _ = _best_of(lambda: dataset(False))
    t_exact, _ = _best_of(lambda: dataset(True), repeat=1)
    print(f"gust, {len(times)} samples: strip inputs {t_inputs:.3f} s, ZOH simulation "
          f"{t_sim:.3f} s, dataset {t_first:.3f} s")  # fmt: skip
    print(f"  dataset rates, exact map per sample / one Jacobian: {t_exact / t_first:8.1f}x")

    # Turbulence: the default grid, every named output.
    C = response_outputs(model, linear, gain).C
    delays = strip_delays_along_path(model, result)
    omega = frequency_grid(closed)
    t_modal, modal = _best_of(lambda: frequency_response(closed, linear.E, C, delays, omega))
    t_solve, solved = _best_of(
        lambda: frequency_response(closed, linear.E, C, delays, omega, method="solve"), repeat=1
    )
    agreement = float(np.abs(modal - solved).max() / np.abs(solved).max())
    print(f"turbulence, {len(omega)} frequencies x {C.shape[0]} outputs: modal {t_modal:.3f} s, "
          f"solve per frequency {t_solve:.3f} s")  # fmt: skip
    print(f"  solve per frequency / modal: {t_solve / t_modal:8.1f}x (agree to {agreement:.1e})")


if __name__ == "__main__":
    main()
