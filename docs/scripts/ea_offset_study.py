"""The paper's e.a-position study in the dynamic response, and what drives it.

Run from the repository root: ``python docs/scripts/ea_offset_study.py``. Writes
docs/img/ea_offset_dynamics.png and prints the tables pasted into docs/dynamics.md.

For e.a offsets y from -0.3 to +0.3 m (Table 2's cases are -0.03, 0, +0.03) the twin-jet is
trimmed, linearized, put under the paper's LQR and flown through the paper's gust (5 m/s,
4 s; direct method). Four variants:

- ``paper study``: the e.a alone moves (Table 2), bending energy on the e.a curvature;
- ``paper energy``: the same with the paper's strain energy (bending on the r.a curvature);
- ``aero arm only``: the section c.g. moves with the e.a, so only the a.c.-to-e.a arm changes;
- ``inertia only``: the strips' a.c. moves with the e.a, so only the c.g.-to-e.a arm changes;
- ``whole section``: c.g. and a.c. move with the e.a: the wing is moved aft, not changed.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from flexloads.control.lqr import lqr_gain, paper_weights
from flexloads.dynamics.eom import build_flight_model
from flexloads.dynamics.linearize import linearize
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.gust import OneMinusCosineGust, front_ahead_of
from flexloads.model import load_model
from flexloads.model.variants import with_elastic_axis_offset
from flexloads.response import fly_gust, peak_responses
from flexloads.simulate import simulate_two_step

ROOT = Path(__file__).resolve().parents[2]
OFFSETS = (-0.3, -0.1, -0.03, 0.0, 0.03, 0.1, 0.3)
VARIANTS = ("paper study", "paper energy", "aero arm only", "inertia only", "whole section")
QUANTITIES = {
    "pitch": ("peak pitch", "deg"),
    "wing_deflection": ("wing-tip deflection", "m"),
    "wing_twist": ("wing-tip twist", "deg"),
    "tail_twist": ("tail-tip twist", "deg"),
}


def variant(base, offset: float, name: str):
    """The twin-jet with its wings' and tails' e.a at `offset`, per variant."""
    if name == "paper energy":
        return with_elastic_axis_offset(base.model_copy(update={"strain_energy": "paper"}), offset)
    carry = {"aero arm only": ("cg",), "inertia only": ("ac",),
             "whole section": ("cg", "ac")}.get(name, ())  # fmt: skip
    return with_elastic_axis_offset(base, offset, carry=carry)


def case(aircraft, paper_procedure: bool = False) -> dict[str, float]:
    """Peaks of the LQR-controlled response to the paper's gust (direct method)."""
    model = build_flight_model(aircraft)
    result = trim(model, TrimCondition(250.0, 7620.0))
    linear = linearize(model, result)
    gain = lqr_gain(linear.A, linear.B, *paper_weights(linear))
    front = front_ahead_of(model.strips.position)
    gust = OneMinusCosineGust.lasting(5.0, 4.0, 250.0, front=front)
    dt = 0.005
    times = np.arange(0.0, 8.0 + dt / 2, dt)
    tips = peak_responses(fly_gust(model, result, linear, gust, times, gain=gain))
    out = {
        "pitch": tips["peaks"]["pitch"],
        "wing_deflection": tips["tips"]["right_wing"]["deflection_m"],
        "wing_twist": tips["tips"]["right_wing"]["twist_deg"],
        "tail_twist": tips["tips"]["right_tail"]["twist_deg"],
    }
    if paper_procedure:
        two = simulate_two_step(model, result, linear, gust, times, gain=gain)
        out["first_order_pitch"] = float(np.degrees(np.abs(two.first_order[:, 4]).max()))
    return out


def main() -> None:
    """Run the study, print the tables and draw the figure."""
    base = load_model("twinjet")
    results = {name: [case(variant(base, y, name)) for y in OFFSETS] for name in VARIANTS}
    table_cases = {y: case(variant(base, y, "paper study"), paper_procedure=True)
                   for y in (-0.03, 0.0, 0.03)}  # fmt: skip

    print("| case | y (m) | peak pitch (deg) | θ⁽¹⁾ peak, paper's procedure (deg) | "
          "wing-tip deflection (m) | wing-tip twist (deg) | tail-tip twist (deg) |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    for number, (y, r) in enumerate(table_cases.items(), start=1):
        cells = [f"{y:+.3f}", f"{r['pitch']:.4f}", f"{r['first_order_pitch']:.4f}"]
        cells += [f"{r[key]:.5f}" for key in ("wing_deflection", "wing_twist", "tail_twist")]
        print(f"| {number} | " + " | ".join(cells) + " |")
    print()
    print("Change from y = -0.03 to +0.03 m, per variant (relative):")
    print("| variant | " + " | ".join(label for label, _ in QUANTITIES.values()) + " |")
    print("|---|" + "---|" * len(QUANTITIES))
    i_minus, i_plus = OFFSETS.index(-0.03), OFFSETS.index(0.03)
    for name in VARIANTS:
        cells = []
        for key in QUANTITIES:
            a, b = results[name][i_minus][key], results[name][i_plus][key]
            cells.append(f"{b / a - 1:+.2%}")
        print(f"| {name} | " + " | ".join(cells) + " |")

    fig, axes = plt.subplots(1, len(QUANTITIES), figsize=(14, 3.6), constrained_layout=True)
    for ax, (key, (label, unit)) in zip(axes, QUANTITIES.items(), strict=True):
        for name in VARIANTS:
            values = np.array([r[key] for r in results[name]])
            ax.plot(OFFSETS, values, marker="o", label=name)
        ax.axvspan(-0.03, 0.03, color="0.9", zorder=0)
        ax.set_xlabel("e.a offset y (m, + aft of the r.a)")
        ax.set_title(f"{label} ({unit})")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Twin-jet, paper's gust (5 m/s, 4 s), LQR: peaks against the e.a position "
                 "(shaded: Table 2's cases)")  # fmt: skip
    out = ROOT / "docs" / "img" / "ea_offset_dynamics.png"
    fig.savefig(out, dpi=110)
    print(f"\nwrote {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
