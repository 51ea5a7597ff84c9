"""Our counterparts of the paper's Figs. 8-10, 12 and 14: the gust response of the twin-jet
by the paper's procedure, for the three e.a positions of Table 2.

Run from the repository root: ``python docs/scripts/paper_response_figures.py``. Writes
docs/img/paper_response.png: the zero-order plunge velocity (Fig. 8) and pitch rate
(Fig. 9), the first-order pitch and elevator (Fig. 10), the wing-tip first-order deflection
and twist (Fig. 12) and the tail-tip first-order twist (Fig. 14). The paper's gust (5 m/s,
4 s), LQR with the paper's weights on the first order (Eq. (16)).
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
from flexloads.response import fly_gust

ROOT = Path(__file__).resolve().parents[2]
CASES = {1: -0.030, 2: 0.0, 3: 0.030}  # Table 2, positive aft of the r.a
PANELS = (
    ("plunge_velocity_zero_order", None, "zero-order plunge velocity (m/s, down) — Fig. 8"),
    ("pitch_rate_zero_order", None, "zero-order pitch rate (deg/s) — Fig. 9"),
    ("pitch_first_order", None, "first-order pitch (deg) — Fig. 10"),
    ("elevator", None, "first-order elevator (deg) — Fig. 10"),
    ("tip_deflection_first_order", "right_wing", "wing-tip deflection (m) — Fig. 12"),
    ("tip_twist_first_order", "right_wing", "wing-tip twist (deg) — Fig. 12"),
    ("tip_deflection_first_order", "right_tail", "tail-tip deflection (m) — Fig. 14"),
    ("tip_twist_first_order", "right_tail", "tail-tip twist (deg) — Fig. 14"),
)


def response(offset: float):
    """The paper's procedure on the twin-jet with its e.a at `offset`."""
    model = build_flight_model(with_elastic_axis_offset(load_model("twinjet"), offset))
    result = trim(model, TrimCondition(250.0, 7620.0))
    linear = linearize(model, result)
    gain = lqr_gain(linear.A, linear.B, *paper_weights(linear))
    front = front_ahead_of(model.strips.position)
    gust = OneMinusCosineGust.lasting(5.0, 4.0, 250.0, front=front)
    times = np.arange(0.0, 8.0 + 0.0025, 0.005)
    return fly_gust(model, result, linear, gust, times, method="paper", gain=gain)


def main() -> None:
    """Fly the three cases and draw the panels."""
    data = {case: response(offset) for case, offset in CASES.items()}
    fig, axes = plt.subplots(2, 4, figsize=(16, 7), constrained_layout=True)
    for ax, (name, component, title) in zip(axes.flat, PANELS, strict=True):
        for case, d in data.items():
            series = d[name] if component is None else d[name].sel(component=component)
            ax.plot(d.time, series, label=f"case {case} (y = {CASES[case]:+.3f} m)")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("time (s)")
        ax.grid(True, alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    fig.suptitle("Twin-jet through the paper's gust by the paper's procedure (LQR on the first "
                 "order): our Figs. 8-10, 12, 14")  # fmt: skip
    out = ROOT / "docs" / "img" / "paper_response.png"
    fig.savefig(out, dpi=100)
    for case, d in data.items():
        twist = d.tip_twist_first_order
        peaks = [float(np.abs(d.pitch_first_order).max()),
                 float(np.abs(twist.sel(component="right_wing")).max()),
                 float(np.abs(twist.sel(component="right_tail")).max())]  # fmt: skip
        print(f"case {case}: first-order pitch {peaks[0]:.4f} deg, wing-tip twist "
              f"{peaks[1]:.5f} deg, tail-tip twist {peaks[2]:.5f} deg")  # fmt: skip
    print(f"wrote {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
