"""Benchmark: the cost of station-load recovery on the twin-jet, per time step and station.

Run: ``python benchmarks/bench_loads.py``. Prints wall times (best of five):

- building the summation matrices (once per model);
- SFM at every station of every component for one state (one time step), against the
  right-hand side of the equations of motion it needs anyway for ẋ;
- MDM for one state;

and the per-station cost. Also prints the trim root loads by SFM and MDM.
"""

from __future__ import annotations

import time

import numpy as np

from flexloads.dynamics.eom import build_flight_model, rhs
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.loads import build_load_model, displacement_loads, summation_loads, trim_loads
from flexloads.model import load_model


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


if __name__ == "__main__":
    main()
