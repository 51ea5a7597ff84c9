"""Benchmark: the batched gust engine against fly_gust one case at a time, same run.

Run: ``python benchmarks/bench_envelope.py``. On the full-order twin-jet (76 states) at the
paper's flight point (250 m/s, 7620 m) with the paper's LQR and loads at the default
monitoring stations (`flexloads.loads.stations.default_stations`), 2 s of response at
5 ms, prints the wall time (best of three) of:

- `flexloads.envelope.engine.run_gust_batch` for 100 and 1000 distinct gradients between
  9 and 107 m (every case a different solution), with the time per case;
- the same 100 gradients up and down (200 cases, 100 solutions: the sign copies shared);
- `flexloads.response.fly_gust` (direct) one case at a time for 10 cases with the load rows
  shared, scaled to 100 and 1000 cases;

and the ratios of the one-by-one time to the batch's. The trim, linearization, gain and
load rows are built once, outside the timings, as both paths share them.
"""

from __future__ import annotations

import time

import numpy as np

from flexloads.control.lqr import lqr_gain, paper_weights
from flexloads.dynamics.eom import build_flight_model
from flexloads.dynamics.linearize import linearize
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.envelope.engine import run_gust_batch
from flexloads.gust import OneMinusCosineGust
from flexloads.loads.stations import default_stations
from flexloads.model import load_model
from flexloads.outputs import station_load_outputs
from flexloads.response import fly_gust
from flexloads.threads import limit_blas_threads

TIMES = np.arange(0.0, 2.0, 0.005)


def _best(run, repeats: int = 3) -> float:
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    """Build the twin-jet's flight point once, then time both paths and print the ratios."""
    aircraft = load_model("twinjet")
    model = build_flight_model(aircraft)
    point = trim(model, TrimCondition(250.0, 7620.0))
    linear = linearize(model, point)
    gain = lqr_gain(linear.A, linear.B, *paper_weights(linear))
    monitored = station_load_outputs(model, point, linear, default_stations(aircraft))
    print(f"twin-jet full order: {linear.state_size} states, {model.strips.position.shape[0]} "
          f"strips, {len(monitored.outputs)} load rows, {len(TIMES)} steps")  # fmt: skip

    def batch(gusts):
        return lambda: run_gust_batch(model, point, linear, gusts, TIMES, gain=gain,
                                      load_outputs=monitored)  # fmt: skip

    times = {}
    for count in (100, 1000):
        gusts = [OneMinusCosineGust(5.0, h) for h in np.linspace(9.0, 107.0, count)]
        times[count] = _best(batch(gusts), repeats=3 if count <= 100 else 1)
        print(f"batch, {count:5d} distinct gradients: {times[count]:8.3f} s "
              f"({1e3 * times[count] / count:.2f} ms a case)")  # fmt: skip
    both = [OneMinusCosineGust(a, h) for h in np.linspace(9.0, 107.0, 100) for a in (5.0, -5.0)]
    signed = _best(batch(both))
    print(f"batch, 100 gradients up and down (200 cases, 100 solved): {signed:8.3f} s")

    ten = [OneMinusCosineGust(5.0, h) for h in np.linspace(9.0, 107.0, 10)]

    def one_by_one():
        for gust in ten:
            fly_gust(model, point, linear, gust, TIMES, gain=gain, load_outputs=monitored)

    single = _best(one_by_one) / len(ten)
    print(f"fly_gust one by one: {1e3 * single:.1f} ms a case (10 cases timed)")
    for count in (100, 1000):
        print(f"  {count:5d} cases one by one (scaled): {single * count:8.2f} s, "
              f"batch {single * count / times[count]:6.1f}x faster")  # fmt: skip


if __name__ == "__main__":
    with limit_blas_threads():
        main()
