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

and the ratios of the one-by-one time to the batch's. Then on the reduced twin-jet
(`flexloads.dynamics.reduction.reduce_linear_model`, the 18 lowest elastic shape functions,
48 states, the paper's LQR designed on it, the same outputs and load rows through the
expansion Ψ):

- `run_gust_batch` for 1000 distinct gradients, and its rate in floating-point operations
  of the recursion and load products (2 (n² + m n) per case and step) against numpy's own
  matrix-product rate measured in the same run (a 1000 × 1000 product, best of three);
- `scipy.integrate.solve_ivp` (RK45, rtol 1e-6, atol 1e-9, steps of at most the sample
  step) one case at a time for 5 cases, the same outputs' extremes, scaled to 1000.

The trim, linearization, gain and load rows are built once, outside the timings, as all
paths share them.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
from scipy.integrate import solve_ivp

from flexloads.control.lqr import lqr_gain, paper_weights
from flexloads.dynamics.eom import build_flight_model
from flexloads.dynamics.linearize import LinearModel, linearize
from flexloads.dynamics.reduction import reduce_linear_model
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.envelope.engine import _penetration, _unit_gusts, run_gust_batch
from flexloads.gust import OneMinusCosineGust
from flexloads.loads.stations import default_stations
from flexloads.model import load_model
from flexloads.modes import reduce_model, solve_modes
from flexloads.outputs import response_outputs, station_load_outputs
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
    reduced_twinjet(model, point, linear, monitored)


def matmul_rate() -> float:
    """Numpy's own matrix-product rate (flop/s): a 1000 × 1000 product, best of three."""
    rng = np.random.default_rng(0)
    a, b = rng.standard_normal((2, 1000, 1000))
    return 2.0 * 1000**3 / _best(lambda: a @ b)


def reduced_twinjet(model, point, linear, monitored) -> None:
    """The reduced twin-jet: 1000 gradients batched, its flop rate, solve_ivp one by one."""
    modes = solve_modes(model.structure, count=18)
    basis = reduce_model(model.structure, modes, 18).basis
    reduced = reduce_linear_model(model, point, linear, basis)
    small = LinearModel(A=reduced.A, B=reduced.B, E=reduced.E, E_lateral=reduced.E_lateral,
                        x0=linear.x0, u0=linear.u0, drift=linear.drift)  # fmt: skip
    gain = lqr_gain(small.A, small.B, *paper_weights(small))
    # The outputs of x = Ψ x_r: a full-order gain G with G Ψ = G_r closes D into C.
    Psi = reduced.expand
    full = response_outputs(model, linear, gain @ np.linalg.pinv(Psi), extra=monitored.outputs)
    outputs = dataclasses.replace(full, C=full.C @ Psi)
    n, m = small.state_size, len(outputs.names)
    print(f"twin-jet reduced (18 ASF): {n} states, {m} outputs "
          f"({len(monitored.outputs)} load rows)")  # fmt: skip
    gusts = [OneMinusCosineGust(5.0, h) for h in np.linspace(9.0, 107.0, 1000)]
    batch = _best(lambda: run_gust_batch(model, point, small, gusts, TIMES, gain=gain,
                                         outputs=outputs), repeats=3)  # fmt: skip
    rate = matmul_rate()
    flops = 2.0 * (n * n + m * n) * len(gusts) * len(TIMES)
    print(f"batch, 1000 distinct gradients: {batch:8.3f} s "
          f"({1e3 * batch / len(gusts):.2f} ms a case)")  # fmt: skip
    print(f"  recursion + load products: {flops / 1e9:.2f} Gflop, "
          f"{flops / batch / 1e9:.1f} Gflop/s = {flops / batch / rate:.2f} of numpy's matrix "
          f"product ({rate / 1e9:.1f} Gflop/s)")  # fmt: skip

    closed = small.A - small.B @ gain
    x_path, speed = _penetration(model, point)
    lead = float(x_path.max())
    delays = (lead - x_path) / speed
    dt = float(TIMES[1] - TIMES[0])

    def one(gust):
        h, front = np.array([gust.gradient]), np.array([gust.front])

        def rhs(t, x):
            w = _unit_gusts(np.array([t]), delays, lead, speed, h, front)[0, :, 0]
            return closed @ x + small.E @ (gust.amplitude * w)

        path = solve_ivp(rhs, (TIMES[0], TIMES[-1]), np.zeros(n), t_eval=TIMES, rtol=1e-6,
                         atol=1e-9, max_step=dt)  # fmt: skip
        w = gust.amplitude * _unit_gusts(TIMES, delays, lead, speed, h, front)[:, :, 0]
        y = outputs.C @ path.y + outputs.F @ w.T
        return y.max(axis=1), y.min(axis=1)

    five = gusts[:: len(gusts) // 5][:5]
    single = _best(lambda: [one(g) for g in five], repeats=1) / len(five)
    print(f"solve_ivp (RK45) one by one: {1e3 * single:.0f} ms a case (5 timed); 1000 scaled: "
          f"{1000 * single:.1f} s, batch {1000 * single / batch:.0f}x faster")  # fmt: skip


if __name__ == "__main__":
    with limit_blas_threads():
        main()
