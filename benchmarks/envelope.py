"""Benchmark: the batched gust engine against one case at a time, every ratio in one run.

Run: ``python benchmarks/envelope.py [--quick] [--json FILE]`` (results: docs/performance.md).

The paper's flight point of the twin-jet (250 m/s, 7620 m), the paper's LQR, loads at every
default monitoring station (`flexloads.loads.stations.default_stations`), CS-25 design gusts
(`flexloads.gust.discrete_gust` with ``cs25=True``) whose gradients are distinct and evenly
spread over 9 … 107 m, fronts 1 m ahead of the aircraft. Every case runs at the step and
span chosen for its gust (`flexloads.envelope.engine.run_gust_sweep`); the extremes are of
the total loads (1-g + increment, `one_g_offset`) with all load rows correlated at every
extreme. Trim, linearization, gain and load rows are built once, outside the timings, as
every path shares them. Wall time is the best of the repeats; CPU time (of this process)
beside it, since the machine is shared.

Models: the reduced twin-jet (`flexloads.dynamics.reduction.reduce_linear_model`, the 18
lowest elastic shape functions, 48 states, the LQR designed on it, outputs through the
expansion Ψ); the full order (76 states); a refined model with four times the shape
functions (bending = torsion = 8 per beam instead of 2: 268 states).

Printed (and written to ``--json``):

- numpy's own matrix-product rate, a 1000 × 1000 float64 product, at 1 and 2 BLAS threads;
- the engine at 1000 cases on each model (and 100 and 10 000 on the reduced one, the
  10 000 in chunks of 1000 whose envelopes are merged, as a sweep would), at 1 and 2 BLAS
  threads, its flop rate (the products it executed, `BatchResult.work`) over numpy's;
- `scipy.integrate.solve_ivp` (RK45, rtol 1e-6, atol 1e-9, steps of at most the case's
  step, samples at the case's grid) one case at a time for a few gradients spread over the
  range, scaled to the cases, and the ratio;
- `flexloads.response.fly_gust` (direct) one case at a time on the full order, the same
  way, with the largest difference of its peaks from the engine's;
- the old fixed grid (5 ms over 2 s, `run_gust_batch`) on the reduced model, for the
  numbers of docs/envelope.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np
from scipy.integrate import solve_ivp
from threadpoolctl import threadpool_limits

from flexloads.control.lqr import lqr_gain, paper_weights
from flexloads.dynamics.eom import build_flight_model
from flexloads.dynamics.linearize import LinearModel, linearize
from flexloads.dynamics.reduction import reduce_linear_model
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.envelope.engine import (
    _penetration,
    _unit_gusts,
    one_g_offset,
    run_gust_batch,
    run_gust_sweep,
)
from flexloads.gust import discrete_gust, front_ahead_of
from flexloads.loads.stations import default_stations
from flexloads.model import load_model
from flexloads.model.schema import ShapeFunctionCounts
from flexloads.modes import reduce_model, solve_modes
from flexloads.outputs import response_outputs, station_load_outputs
from flexloads.response import fly_gust

AIRSPEED, ALTITUDE = 250.0, 7620.0  # m/s, m: the paper's flight point


@dataclasses.dataclass
class Point:
    """One model at the flight point, everything the paths share."""

    name: str
    model: object
    trim: object
    linear: LinearModel
    gain: np.ndarray
    outputs: object
    offset: np.ndarray
    full: LinearModel | None = None  # the full-order model fly_gust needs
    monitored: object = None


def _timed(run, repeats: int) -> tuple[float, float, object]:
    # Best wall time, the CPU time of that repeat, and the last result.
    best, cpu, result = np.inf, np.inf, None
    for _ in range(repeats):
        wall0, cpu0 = time.perf_counter(), time.process_time()
        result = run()
        wall = time.perf_counter() - wall0
        if wall < best:
            best, cpu = wall, time.process_time() - cpu0
    return best, cpu, result


def matmul_rate(threads: int) -> float:
    """Numpy's own float64 matrix-product rate (flop/s): 1000 × 1000, best of five."""
    rng = np.random.default_rng(0)
    a, b = rng.standard_normal((2, 1000, 1000))
    with threadpool_limits(limits=threads, user_api="blas"):
        wall, _, _ = _timed(lambda: a @ b, 5)
    return 2.0 * 1000**3 / wall


def products_alone(p: Point, work, threads: int) -> tuple[float, float, float]:
    """The engine's state and output products replayed alone, at their shapes and counts
    (`work`): chunks of 64 cases, blocks of 32 steps (the free response one (64 × n)·(n × m)
    product a sample); returns (wall s, flop/s, numpy's rate beside it)."""
    from flexloads.envelope.recursion import CHUNK, MAX_STEPS

    n, m = p.linear.state_size, len(p.outputs.names)
    rng = np.random.default_rng(1)
    x = rng.standard_normal((CHUNK, n))
    Phi_T, C_T = rng.standard_normal((n, n)), rng.standard_normal((n, m))
    lifted = rng.standard_normal((MAX_STEPS, n, m))
    powers = rng.standard_normal((n, n))
    states = rng.standard_normal((CHUNK * MAX_STEPS, n))
    blocks_lifted = round(work.lifted / (CHUNK * MAX_STEPS))
    steps_recursed = round(work.recursed / CHUNK)
    blocks_recursed = round(steps_recursed / MAX_STEPS)

    def run():
        for _ in range(blocks_lifted):
            np.matmul(x, lifted)
            x @ powers
        for _ in range(steps_recursed):
            x @ Phi_T
        for _ in range(blocks_recursed):
            states @ C_T

    wall, rate = np.inf, 0.0
    for _ in range(3):
        rate = max(rate, matmul_rate(threads))
        with threadpool_limits(limits=threads, user_api="blas"):
            wall = min(wall, _timed(run, 1)[0])
    flops = (
        2.0
        * CHUNK
        * (
            blocks_lifted * (MAX_STEPS * m * n + n * n)
            + steps_recursed * n * n
            + blocks_recursed * MAX_STEPS * m * n
        )
    )
    return wall, flops / wall, rate


def _gusts(model, point, count: int):
    # CS-25 design gusts at `count` distinct gradients, fronts 1 m ahead of the aircraft.
    x_path, _ = _penetration(model, point)
    front = front_ahead_of(x_path)
    return [discrete_gust(0.0, front, AIRSPEED, ALTITUDE, gradient=float(h), cs25=True)[0]
            for h in np.linspace(9.0, 107.0, count)]  # fmt: skip


def build(refine: bool = False) -> tuple[Point, Point]:
    """The full-order (or refined) point, and the reduced point (from the full order)."""
    aircraft = load_model("twinjet")
    if refine:
        aircraft = aircraft.model_copy(
            update={"shape_functions": ShapeFunctionCounts(bending=8, torsion=8)}
        )
    model = build_flight_model(aircraft)
    point = trim(model, TrimCondition(AIRSPEED, ALTITUDE))
    linear = linearize(model, point)
    gain = lqr_gain(linear.A, linear.B, *paper_weights(linear))
    monitored = station_load_outputs(model, point, linear, default_stations(aircraft))
    outputs = response_outputs(model, linear, gain, extra=monitored.outputs)
    offset = one_g_offset(outputs.names, monitored)
    full = Point("refined" if refine else "full order", model, point, linear, gain, outputs,
                 offset, linear, monitored)  # fmt: skip
    if refine:
        return full, full
    modes = solve_modes(model.structure, count=18)
    basis = reduce_model(model.structure, modes, 18).basis
    reduced = reduce_linear_model(model, point, linear, basis)
    small = LinearModel(A=reduced.A, B=reduced.B, E=reduced.E, E_lateral=reduced.E_lateral,
                        x0=linear.x0, u0=linear.u0, drift=linear.drift)  # fmt: skip
    small_gain = lqr_gain(small.A, small.B, *paper_weights(small))
    # The outputs of x = Ψ x_r: a full-order gain G with G Ψ = G_r closes D into C.
    Psi = reduced.expand
    closed = response_outputs(model, linear, small_gain @ np.linalg.pinv(Psi),
                              extra=monitored.outputs)  # fmt: skip
    small_outputs = dataclasses.replace(closed, C=closed.C @ Psi)
    return full, Point("reduced (18 ASF)", model, point, small, small_gain, small_outputs,
                       one_g_offset(small_outputs.names, monitored))  # fmt: skip


def sweep(p: Point, gusts, correlated=None):
    """The engine on `gusts` at `p`: total loads, correlated rows (default all loads)."""
    return run_gust_sweep(p.model, p.trim, p.linear, gusts, gain=p.gain, outputs=p.outputs,
                          correlated=correlated, offset=p.offset)  # fmt: skip


def solve_ivp_one(p: Point, gust, dt: float, end: float):
    """One case by RK45 on the case's grid: the outputs' extremes (increments)."""
    closed = p.linear.A - p.linear.B @ p.gain
    x_path, speed = _penetration(p.model, p.trim)
    lead = float(x_path.max())
    delays = (lead - x_path) / speed
    h, front = np.array([gust.gradient]), np.array([gust.front])
    times = dt * np.arange(round(end / dt) + 1)

    def rhs(t, x):
        w = _unit_gusts(np.array([t]), delays, lead, speed, h, front)[0, :, 0]
        return closed @ x + p.linear.E @ (gust.amplitude * w)

    path = solve_ivp(rhs, (0.0, times[-1]), np.zeros(p.linear.state_size), t_eval=times,
                     rtol=1e-6, atol=1e-9, max_step=dt)  # fmt: skip
    w = gust.amplitude * _unit_gusts(times, delays, lead, speed, h, front)[:, :, 0]
    y = p.outputs.C @ path.y + p.outputs.F @ w.T
    return y.max(axis=1), y.min(axis=1)


def one_by_one(p: Point, gusts, result, picks: int, how: str) -> tuple[float, float, float]:
    """Mean wall and CPU time a case one at a time (`how`: solve_ivp or fly_gust) over
    `picks` cases spread over the gradients, and the largest difference of its peaks from
    the engine's (relative to each load row's peak)."""
    chosen = np.linspace(0, len(gusts) - 1, picks).round().astype(int)
    loads = [j for j, name in enumerate(result.names) if name.startswith("load/")]
    wall, cpu, worst = 0.0, 0.0, 0.0
    for i in chosen:
        dt, end = float(result.step[i]), float(result.span[i])
        start, cpu0 = time.perf_counter(), time.process_time()
        if how == "solve_ivp":
            high, low = solve_ivp_one(p, gusts[i], dt, end)
            high, low = high + p.offset, low + p.offset
        else:
            times = dt * np.arange(round(end / dt) + 1)
            data = fly_gust(p.model, p.trim, p.full, gusts[i], times, gain=p.gain,
                            load_outputs=p.monitored)  # fmt: skip
            total = data["load_total"].values.reshape(len(times), -1)
            order = [_row(p.monitored, name) for name in np.array(result.names)[loads]]
            high, low = np.full(len(result.names), np.nan), np.full(len(result.names), np.nan)
            high[loads], low[loads] = total[:, order].max(axis=0), total[:, order].min(axis=0)
        wall += time.perf_counter() - start
        cpu += time.process_time() - cpu0
        peak = np.maximum(np.abs(result.maximum[i, loads] - p.offset[loads]),
                          np.abs(result.minimum[i, loads] - p.offset[loads]))  # fmt: skip
        scale = np.maximum(peak, 1e-3 * peak.max())
        error = np.maximum(np.abs(high[loads] - result.maximum[i, loads]),
                           np.abs(low[loads] - result.minimum[i, loads])) / scale  # fmt: skip
        worst = max(worst, float(error.max()))
    return wall / picks, cpu / picks, worst


def _row(monitored, name: str) -> int:
    # The flat (station, load) position of a load row in a gust Dataset's load_total.
    from flexloads.outputs import STATION_LOADS

    _, station, load = name.split("/")
    names = [s.name for s in monitored.stations]
    return names.index(station) * len(STATION_LOADS) + STATION_LOADS.index(load)


def report(out: dict, key: str, run: dict, timing: tuple[float, float, float]) -> None:
    """Print and keep one one-by-one timing against the engine's run of the same cases."""
    wall, cpu, worst = timing
    cases = run["cases"]
    out[key] = {"s_a_case": wall, "cpu_s_a_case": cpu, "ratio": wall * cases / run["wall_s"],
                "cpu_ratio": cpu * cases / run["cpu_s"],
                "largest_peak_difference": worst}  # fmt: skip
    print(f"{key}: {1e3 * wall:.0f} ms a case ({1e3 * cpu:.0f} ms CPU); {cases} cases "
          f"{cases * wall:.1f} s: the engine {out[key]['ratio']:.0f}x faster in wall time, "
          f"{out[key]['cpu_ratio']:.0f}x in CPU time (peaks within {worst:.1e})")  # fmt: skip


def engine_run(p: Point, count: int, threads: int, repeats: int, rates: dict) -> dict:
    """The engine on `count` cases at `threads` BLAS threads: times and flop rate."""
    gusts = _gusts(p.model, p.trim, count)
    # numpy's rate measured between the repeats, best of all: the machine's load changes
    # within a run, and a ratio means something only for rates measured side by side.
    wall, cpu, result, rate = np.inf, np.inf, None, 0.0
    for _ in range(repeats):
        rate = max(rate, matmul_rate(threads))
        with threadpool_limits(limits=threads, user_api="blas"):
            one_wall, one_cpu, result = _timed(lambda: sweep(p, gusts), 1)
        if one_wall < wall:
            wall, cpu = one_wall, one_cpu
    rate = max(rate, matmul_rate(threads))
    rates = rates | {threads: rate}
    work = result.work
    row = {"model": p.name, "states": p.linear.state_size, "outputs": len(result.names),
           "cases": count, "threads": threads, "wall_s": wall, "cpu_s": cpu,
           "batches": int(result.group.max()) + 1,
           "case_steps": work.recursed + work.lifted + work.skipped,
           "recursed": work.recursed, "lifted": work.lifted, "skipped": work.skipped,
           "gflop": work.flops / 1e9, "gflop_per_s": work.flops / wall / 1e9,
           "matmul_gflop_per_s": rate / 1e9,
           "of_matmul": work.flops / wall / rates[threads],
           "of_matmul_cpu": work.flops / cpu / rates[threads],
           "mean_step_ms": 1e3 * float(result.step.mean()),
           "largest_step_error": float(result.step_error.max())}  # fmt: skip
    print(f"{p.name:17s} {count:6d} cases, {threads} thread(s): {wall:7.3f} s wall "
          f"({cpu:6.3f} s CPU, {1e3 * wall / count:.3f} ms a case), {row['batches']} batches, "
          f"{row['case_steps'] / count:.0f} steps a case ({work.recursed / count:.0f} "
          f"recursed, {work.lifted / count:.0f} lifted, {work.skipped / count:.0f} skipped), "
          f"{row['gflop']:.2f} Gflop at {row['gflop_per_s']:.1f} Gflop/s = "
          f"{row['of_matmul']:.3f} of numpy's ({row['of_matmul_cpu']:.3f} by CPU time); "
          f"steps estimated within {row['largest_step_error']:.1e}")  # fmt: skip
    return row | {"result": result, "gusts": gusts}


def chunked(p: Point, count: int, chunk: int, repeats: int) -> dict:
    """`count` cases in chunks of `chunk`, each chunk's envelope over its cases merged."""

    def run():
        high = np.full(len(p.outputs.names), -np.inf)
        low = np.full(len(p.outputs.names), np.inf)
        gusts = _gusts(p.model, p.trim, count)
        for lo in range(0, count, chunk):
            result = sweep(p, gusts[lo : lo + chunk])
            high = np.maximum(high, result.maximum.max(axis=0))
            low = np.minimum(low, result.minimum.min(axis=0))
        return high, low

    with threadpool_limits(limits=1, user_api="blas"):
        wall, cpu, _ = _timed(run, repeats)
    print(f"{p.name:17s} {count:6d} cases in chunks of {chunk}, 1 thread: {wall:7.3f} s wall "
          f"({cpu:6.3f} s CPU, {1e3 * wall / count:.3f} ms a case)")  # fmt: skip
    return {"model": p.name, "cases": count, "chunk": chunk, "wall_s": wall, "cpu_s": cpu}


def main() -> None:
    """Every measurement of the module docstring, in one run."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer cases and repeats")
    parser.add_argument("--json", help="write the numbers to this file")
    args = parser.parse_args()
    repeats = 1 if args.quick else 3
    out: dict = {"load_average": list(np.round(__import__("os").getloadavg(), 2))}
    rates = {t: matmul_rate(t) for t in (1, 2)}
    out["matmul_gflop_per_s"] = {t: r / 1e9 for t, r in rates.items()}
    print(f"numpy 1000 x 1000 matrix product: {rates[1] / 1e9:.1f} Gflop/s at 1 thread, "
          f"{rates[2] / 1e9:.1f} at 2")  # fmt: skip
    full, reduced = build()
    # The engine's compiled inner loop (flexloads.envelope.kernel) is compiled, or loaded
    # from numba's cache, at its first call in a process: timed here, outside the repeats.
    start = time.perf_counter()
    sweep(reduced, _gusts(reduced.model, reduced.trim, 2))
    out["first_call_s"] = time.perf_counter() - start
    print(f"first call (the inner loop compiled or loaded from numba's cache, 2 cases): "
          f"{out['first_call_s']:.2f} s")  # fmt: skip
    runs = []
    for threads in (1, 2):
        runs.append(engine_run(reduced, 1000, threads, repeats, rates))
    for count in (100,) if args.quick else (100, 10_000):
        if count == 10_000:
            out["chunked"] = chunked(reduced, count, 1000, 1)
        else:
            runs.append(engine_run(reduced, count, 1, repeats, rates))
    base = runs[0]
    wall, rate, numpy_rate = products_alone(reduced, base["result"].work, 1)
    out["products_alone_reduced"] = {"wall_s": wall, "gflop_per_s": rate / 1e9,
                                     "matmul_gflop_per_s": numpy_rate / 1e9,
                                     "of_matmul": rate / numpy_rate}  # fmt: skip
    print(f"  its products alone (replayed at their shapes): {wall:.3f} s, {rate / 1e9:.1f} "
          f"Gflop/s = {rate / numpy_rate:.2f} of numpy's 1000 x 1000 product "
          f"({numpy_rate / 1e9:.1f} Gflop/s beside it)")  # fmt: skip
    report(
        out,
        "solve_ivp_reduced",
        base,
        one_by_one(reduced, base["gusts"], base["result"], 3 if args.quick else 5, "solve_ivp"),
    )
    fixed = [g for g in base["gusts"]]
    times = np.arange(0.0, 2.0, 0.005)
    with threadpool_limits(limits=1, user_api="blas"):
        wall, cpu, _ = _timed(lambda: run_gust_batch(
            reduced.model, reduced.trim, reduced.linear, fixed, times, gain=reduced.gain,
            outputs=reduced.outputs, offset=reduced.offset), repeats)  # fmt: skip
    out["fixed_grid_reduced"] = {"wall_s": wall, "cpu_s": cpu}
    print(f"reduced, 1000 cases on the old fixed grid (5 ms, 2 s): {wall:.3f} s wall "
          f"({cpu:.3f} s CPU)")  # fmt: skip

    runs.append(engine_run(full, 1000, 1, repeats, rates))
    top = runs[-1]
    for how in ("fly_gust", "solve_ivp"):
        report(
            out,
            f"{how}_full",
            top,
            one_by_one(full, top["gusts"], top["result"], 3 if args.quick else 5, how),
        )
    if not args.quick:
        refined, _ = build(refine=True)
        runs.append(engine_run(refined, 1000, 1, 1, rates))
        report(
            out,
            "solve_ivp_refined",
            runs[-1],
            one_by_one(refined, runs[-1]["gusts"], runs[-1]["result"], 2, "solve_ivp"),
        )
    out["runs"] = [{k: v for k, v in r.items() if k not in ("result", "gusts")} for r in runs]
    out["load_average_after"] = list(np.round(__import__("os").getloadavg(), 2))
    print(f"load average before {out['load_average']}, after {out['load_average_after']}")
    if args.json:
        with open(args.json, "w") as stream:
            json.dump(out, stream, indent=1)


if __name__ == "__main__":
    main()
