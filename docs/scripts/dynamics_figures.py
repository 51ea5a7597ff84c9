"""Figure of docs/dynamics.md: the linear methods converging to the nonlinear reference.

Run from the repository root: ``python docs/scripts/dynamics_figures.py``. Writes
docs/img/linear_nonlinear_convergence.png and prints the errors. The case is the one of
``tests/test_simulate.py``: a flexible two-surface aircraft at 120 m/s, 1-cosine gusts of
20 m gradient, 0.5 s, open loop.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))

from comparisons import gust_errors_against_nonlinear
from models import two_surface_aircraft

from flexloads.dynamics.eom import build_flight_model
from flexloads.dynamics.linearize import linearize
from flexloads.dynamics.trim import TrimCondition, trim

AMPLITUDES = (1.6, 0.8, 0.4, 0.2, 0.1, 0.05)


def main() -> None:
    """Compute the errors, print them and draw the figure."""
    aircraft, _, _ = two_surface_aircraft(stiffness=3e6)
    model = build_flight_model(aircraft)
    result = trim(model, TrimCondition(120.0, 3000.0, free=("pitch", "elevator", "elastic")))
    linear = linearize(model, result)
    errors = gust_errors_against_nonlinear(model, result, linear, AMPLITUDES)
    print("| gust amplitude (m/s) | direct (b) | paper's procedure (a) |")
    print("|---|---|---|")
    for i, amplitude in enumerate(AMPLITUDES):
        print(f"| {amplitude:g} | {errors['direct'][i]:.3e} | {errors['paper'][i]:.3e} |")
    fig, ax = plt.subplots(figsize=(5.5, 4.0), constrained_layout=True)
    ax.loglog(AMPLITUDES, errors["direct"], "o-", label="direct linear (b)")
    ax.loglog(AMPLITUDES, errors["paper"], "s--", label="paper's two-step procedure (a)")
    slope = errors["direct"][-1] * np.array(AMPLITUDES) / AMPLITUDES[-1]
    ax.loglog(AMPLITUDES, slope, ":", color="0.5", label="∝ amplitude")
    ax.set_xlabel("gust amplitude (m/s)")
    ax.set_ylabel("relative error against the nonlinear (c)")
    ax.set_title("Linear methods against the nonlinear equations")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    out = ROOT / "docs" / "img" / "linear_nonlinear_convergence.png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
