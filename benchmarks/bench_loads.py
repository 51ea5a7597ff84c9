"""Benchmark: the cost of station-load recovery on the twin-jet, per time step and station.

Run: ``python benchmarks/bench_loads.py``. Prints wall times (best of five):

- building the summation matrices (once per model);
- SFM at every station of every component for one state (one time step), against the
  right-hand side of the equations of motion it needs anyway for ẋ;
- MDM for one state;

and the per-station cost. Also prints the trim root loads by SFM and MDM. Then, with the
default monitoring stations (`flexloads.loads.stations.default_stations`), in the same run:

- the station-load output rows (`flexloads.outputs.station_load_outputs`), per station;
- the SFM rows (`flexloads.loads.linear.linear_loads`, derivatives of SFM alone composed
  with A, B, E) against the complex step of SFM composed with the right-hand side along
  every state, control and strip gust (how they were first built), at 1 station, the 22
  default stations and every station (704 rows), and their ratio;
- SFM recovery on a history at those stations only, per time step;
- a 0.5 s gust response (direct and nonlinear) with and without the station loads, and
  their ratio.
"""

from __future__ import annotations

import time

import numpy as np

from flexloads.derivatives import complex_step_jacobian
from flexloads.dynamics.eom import build_flight_model, rhs
from flexloads.dynamics.linearize import linearize, strip_wind
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.gust import OneMinusCosineGust, front_ahead_of
from flexloads.loads import build_load_model, displacement_loads, summation_loads, trim_loads
from flexloads.loads.linear import linear_loads, summation_history
from flexloads.loads.stations import default_stations
from flexloads.loads.summation import LoadModel
from flexloads.model import load_model
from flexloads.outputs import station_load_outputs
from flexloads.response import fly_gust
from flexloads.threads import limit_blas_threads


def _best_of(fn, repeat=5):
    best, result = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t0)
    return best, result


def main() -> None:
    """Time the load recovery of the bundled twin-jet at its trim."""
    model = build_flight_model(load_model("twinjet"))
    result = trim(model, TrimCondition(250.0, 7620.0))
    x = model.state_from_velocities(np.zeros(3), result.angles, result.q, result.V)
    t_build, loads = _best_of(lambda: build_load_model(model), repeat=3)
    t_rhs, xdot = _best_of(lambda: rhs(model, 0.0, x, result.controls, result.density))
    t_sfm, sfm = _best_of(lambda: summation_loads(loads, x, xdot, result.controls, result.density))
    t_mdm, mdm = _best_of(lambda: displacement_loads(model.structure, result.q))
    stations = sum(len(v.station) for v in sfm.values())
    print(f"twin-jet: {stations} stations on {len(sfm)} components, {model.state_size} states")
    print(f"build summation matrices   {t_build * 1e3:8.2f} ms (once)")
    print(f"rhs (for xdot)             {t_rhs * 1e3:8.2f} ms per step")
    print(f"SFM, all stations          {t_sfm * 1e3:8.2f} ms per step, "
          f"{t_sfm / stations * 1e6:.2f} us per station")  # fmt: skip
    print(f"MDM, all stations          {t_mdm * 1e3:8.2f} ms per step")
    one_g = trim_loads(loads, result)
    print("trim root loads, SFM | MDM (N, N m):")
    for name, v in one_g.items():
        m = mdm[name]
        cells = [f"{key} {v[key][0]:11.1f} | {m[key][0]:11.1f}" for key in
                 ("shear", "bending", "torsion_ea")]  # fmt: skip
        print(f"  {name:14s} " + "   ".join(cells))
    _response_costs(model, result)


def _whole_complex_step(loads, linear, density):
    # The rows as first built: rhs + SFM along all states, controls and strip gusts.
    x0, u0 = linear.x0, linear.u0

    def stack(x, u, wind=None):
        xdot = rhs(loads.model, 0.0, x, u, density, wind)
        got = summation_loads(loads, x, xdot, u, density, 0.0, wind)
        return np.concatenate([got[name].values.T.ravel() for name in loads.cuts])

    still = np.zeros(len(loads.model.strips.station))
    return (complex_step_jacobian(lambda x: stack(x, u0), x0),
            complex_step_jacobian(lambda u: stack(x0, u), u0),
            complex_step_jacobian(lambda w: stack(x0, u0, strip_wind(w)), still),
            complex_step_jacobian(lambda w: stack(x0, u0, strip_wind(w, True)), still))  # fmt: skip


def _row_costs(model, result, linear, stations) -> None:
    # The SFM rows taken apart against the whole complex step, in the same run.
    wanted: dict[str, list[float]] = {}
    for s in stations:
        wanted.setdefault(s.component, []).append(s.station_m)
    some = build_load_model(model, {c: np.unique(r) for c, r in wanted.items()})
    cases = {
        "1 station (wing root)": LoadModel(model, {"right_wing": build_load_model(
            model, {"right_wing": [0.0]}).cuts["right_wing"]}),
        f"{len(stations)} default stations": LoadModel(model, {c: some.cuts[c] for c in wanted}),
        "every station": build_load_model(model),
    }  # fmt: skip
    for label, loads in cases.items():
        t_new, rows = _best_of(lambda lm=loads: linear_loads(lm, linear, result.density), 3)
        t_old, _ = _best_of(lambda lm=loads: _whole_complex_step(lm, linear, result.density), 1)
        print(f"SFM rows, {label:24s} ({len(rows.y0):4d} rows): {t_new:6.3f} s, whole complex "
              f"step {t_old:6.3f} s, ratio {t_old / t_new:5.1f}")  # fmt: skip


def _response_costs(model, result) -> None:
    # Station loads in a response: their rows once, recovery per step, and a whole case.
    linear = linearize(model, result)
    stations = default_stations(model.aircraft)
    _row_costs(model, result, linear, stations)
    t_rows, monitored = _best_of(lambda: station_load_outputs(model, result, linear, stations),
                                 repeat=2)  # fmt: skip
    count = len(monitored.rows.y0)
    print(f"station-load rows, {len(stations)} default stations ({count} SFM rows on "
          f"{len(monitored.loads.cuts)} components): {t_rows:.3f} s, "
          f"{t_rows / len(stations) * 1e3:.1f} ms per station")  # fmt: skip
    gust = OneMinusCosineGust(2.0, 20.0, front=front_ahead_of(model.strips.position[:, 0]))
    times = np.arange(0.0, 0.5, 0.01)
    x = np.tile(linear.x0, (len(times), 1))
    u = np.tile(linear.u0, (len(times), 1))
    t_rec, _ = _best_of(lambda: summation_history(monitored.loads, times, x, u, result.density,
                                                  gust), repeat=3)  # fmt: skip
    print(f"SFM recovery at those stations   {t_rec / len(times) * 1e3:8.2f} ms per step "
          f"(rhs included)")  # fmt: skip
    for method, repeat in (("direct", 3), ("nonlinear", 1)):

        def case(m=method, where=None):
            return fly_gust(model, result, linear, gust, times, method=m, stations=where)

        t_plain, _ = _best_of(case, repeat)
        t_loads, _ = _best_of(lambda m=method: case(m, stations), repeat)
        print(f"fly_gust {method:9s} 0.5 s: {t_plain:7.3f} s, with station loads "
              f"{t_loads:7.3f} s, ratio {t_loads / t_plain:5.2f}")  # fmt: skip


if __name__ == "__main__":
    with limit_blas_threads():
        main()
