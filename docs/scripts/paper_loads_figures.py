"""Our counterparts of the paper's Figs. 11-14: root loads and tip motions of the twin-jet
through the paper's gust, the three e.a positions of Table 2, SFM against MDM and MAM.

Run from the repository root: ``python docs/scripts/paper_loads_figures.py`` (about 60 s
of one core's time). Writes docs/img/paper_loads_fig11.png (root shear increment of the right
wing, right tail and aft fuselage by SFM, MDM and MAM, three cases) and
docs/img/paper_loads_fig12_14.png (tip deflections and twists, root shear, bending and
torsion of the right wing, aft fuselage and right tail), and prints the tables of
docs/loads.md, "The paper's Figs. 11-14". With ``--refine`` (about 45 s): case 2 through
the short gust with 2, 4 and 8 shape functions per DOF, full-order MDM against SFM.

Each case: trim at 250 m/s, 7620 m; the full-order linear model (32 shape functions);
the paper's LQR (Q = 250 I, R = diag[1e5, 1e5, 1e5, 1e6]) and procedure (zero order
rigid, then the first order under the LQR; ``fly_gust(method="paper")``). Two readings
of the paper's "5 m/s over 4 s" gust: *literal*, the gust lasts 4 s (H = 500 m), 8 s
flown; *short*, H = 30 m and the 4 s are the simulated time. Loads are increments about
the 1-g trim, at the roots:

- SFM: ``load_incremental`` of ``fly_gust(..., load_method="sfm")``;
- MDM (all 32): ``load_method="mdm"``, Eq. (26) on the response's elastic coordinates;
- MDM(18): δq projected on the paper's 18 lowest elastic aircraft shape functions,
  ξ = Φ_rᵀ M(0) [0; δq] (what a model reduced to them would carry), here;
- MAM(18): ``load_method="mam", load_retained=18``: the same 18 plus the residual
  flexibility of the other 14 under the incremental generalized forces (inertia relief).

Torsion is compared about the e.a, T_e = T − y S with each method's own shear (the
Dataset's torsion is about the r.a; docs/loads.md, sign convention).
"""

from __future__ import annotations

import sys
import time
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
from flexloads.loads import displacement_loads
from flexloads.loads.acceleration import mode_acceleration
from flexloads.loads.stations import resolve_stations
from flexloads.model import load_model, parse_model
from flexloads.model.variants import with_elastic_axis_offset
from flexloads.modes import solve_modes
from flexloads.response import fly_gust

ROOT = Path(__file__).resolve().parents[2]
CASES = {1: -0.030, 2: 0.0, 3: 0.030}  # Table 2, positive aft of the r.a
COMPONENTS = ("right_wing", "aft_fuselage", "right_tail")
LOADS = ("shear", "bending", "torsion")
RETAINED = 18  # the paper's 18 ASF (24 DOF)
DT = 0.005
READINGS = {  # name: (gust gradient H in m, time flown in s)
    "literal": (0.5 * 250.0 * 4.0, 8.0),
    "short": (30.0, 4.0),
}
REFINE = (2, 4, 8)  # shape functions per DOF, for ``--refine``


def mdm_matrices(structure, modes) -> tuple[np.ndarray, np.ndarray]:
    """Root MDM(32) and MDM(18) loads as matrices on δq, each (components, 3 loads, n).

    Eq. (26) column by column (MDM is linear in q); for MDM(18) δq is first projected on
    the 18 lowest elastic aircraft shape functions, Φ_r Φ_rᵀ M(0) [0; δq]. Loads shear,
    bending, torsion about the e.a.
    """
    root = {c: [0.0] for c in COMPONENTS}

    def on(q):
        loads = displacement_loads(structure, q, root)
        return np.array([loads[c].values[0, :3] for c in COMPONENTS])

    C = np.stack([on(e) for e in np.eye(structure.n_elastic)], axis=-1)
    shapes = mode_acceleration(structure, modes, RETAINED).shapes
    return C, C @ (shapes @ shapes.T @ structure.M0[:, 6:])[6:]


def fly(offset: float, reading: str, base=None) -> dict:
    """One case through one reading of the gust; root loads by every method, tip motions.

    `base` is the aircraft before the e.a is moved (default the bundled twin-jet).
    """
    aircraft = with_elastic_axis_offset(base or load_model("twinjet"), offset)
    model = build_flight_model(aircraft)
    result = trim(model, TrimCondition(250.0, 7620.0))
    linear = linearize(model, result)
    G = lqr_gain(linear.A, linear.B, *paper_weights(linear))
    H, duration = READINGS[reading]
    gust = OneMinusCosineGust(5.0, H, front=front_ahead_of(model.strips.position))
    times = np.arange(0.0, duration + DT / 2, DT)
    stations = resolve_stations(aircraft, [f"{c}@root" for c in COMPONENTS])
    names = [s.name for s in stations]
    # Torsion about the e.a, T_e = T − y S (each method's own shear), to set against MDM's.
    y = np.array([offset if c != "aft_fuselage" else 0.0 for c in COMPONENTS])
    out, d = {}, None
    for method, key in (("sfm", "sfm"), ("mdm", "mdm"), ("mam", "mam18")):
        d = fly_gust(model, result, linear, gust, times, method="paper", gain=G,
                     stations=stations, load_method=method, load_retained=RETAINED)  # fmt: skip
        inc = d.load_incremental.sel(station=names)
        loads = np.stack([inc.sel(load=k).values for k in LOADS], axis=-1)  # (k, comp, load)
        out[key] = loads
        out[f"{key}_ea"] = loads.copy()
        out[f"{key}_ea"][..., 2] = loads[..., 2] - y * loads[..., 0]
        if method == "sfm":
            one_g = d.load_1g.sel(station=names)
            out["one_g"] = np.stack([one_g.sel(load=k).values for k in LOADS], axis=-1)
    S = model.structure
    full, truncated = mdm_matrices(S, solve_modes(S))
    out["mdm18"] = np.einsum("clj,kj->kcl", truncated, d.elastic.values)
    # A cross-check of load_method="mdm": the same Eq. (26), built here column by column.
    here = np.einsum("clj,kj->kcl", full, d.elastic.values)
    assert np.abs(here - out["mdm_ea"]).max() < 1e-9 * np.abs(here).max()
    out["time"] = times
    out["tips"] = {
        c: {"deflection": d.tip_deflection.sel(component=c).values,
            "twist": d.tip_twist.sel(component=c).values}
        for c in COMPONENTS
    }  # fmt: skip
    return out


def _span(x: np.ndarray) -> str:
    return f"{x.max():+.4g} / {x.min():+.4g}"


def _gap(a: np.ndarray, b: np.ndarray) -> float:
    # Largest |a − b| over the history, relative to the largest |b|.
    return float(np.abs(a - b).max() / np.abs(b).max())


def report(data: dict) -> None:
    """Print the tables of docs/loads.md."""
    for reading in READINGS:
        # The zero order is rigid: these tip motions are the first order's.
        print(f"\n## {reading} gust: tip motions (max / min over the history, about trim)")
        print("| case | wing tip (m) | wing twist (deg) | aft-fus. tip (m) | tail tip (m) "
              "| tail twist (deg) |")  # fmt: skip
        print("|---|---|---|---|---|---|")
        for case in CASES:
            t = data[reading, case]["tips"]
            cells = [_span(t["right_wing"]["deflection"]), _span(t["right_wing"]["twist"]),
                     _span(t["aft_fuselage"]["deflection"]), _span(t["right_tail"]["deflection"]),
                     _span(t["right_tail"]["twist"])]  # fmt: skip
            print(f"| {case} | " + " | ".join(cells) + " |")
        print(f"\n## {reading} gust: root load increments, SFM max / min (N, N m)")
        print("| case | " + " | ".join(f"{c} {k}" for c in COMPONENTS for k in LOADS) + " |")
        print("|---" * 10 + "|")
        for case in CASES:
            s = data[reading, case]["sfm"]
            print(f"| {case} | " + " | ".join(_span(s[:, i, j]) for i in range(3)
                                             for j in range(3)) + " |")  # fmt: skip
        print(f"\n## {reading} gust: root shear, peak |increment| (N) and gaps to SFM")
        print("| case | component | SFM | MDM all | MDM(18) | MAM(18) | gap all | gap 18 "
              "| gap MAM | bending gap all | torsion_ea gap all |")  # fmt: skip
        print("|---" * 11 + "|")
        for case in CASES:
            r = data[reading, case]
            for i, c in enumerate(COMPONENTS):
                s = r["sfm"][:, i, 0]
                peaks = [np.abs(r[m][:, i, 0]).max() for m in ("sfm", "mdm", "mdm18", "mam18")]
                gaps = [_gap(r[m][:, i, 0], s) for m in ("mdm", "mdm18", "mam18")]
                gaps.append(_gap(r["mdm"][:, i, 1], r["sfm"][:, i, 1]))
                # The aft fuselage carries no torsion in symmetric flight (SFM: 1e-8 N m).
                torsion = r["sfm_ea"][:, i, 2]
                big = np.abs(torsion).max() > 1e-3
                twist = _gap(r["mdm_ea"][:, i, 2], torsion) if big else None
                cells = [f"{p:,.0f}" for p in peaks] + [f"{g:.0%}" for g in gaps]
                cells.append("—" if twist is None else f"{twist:.0%}")
                print(f"| {case} | {c} | " + " | ".join(cells) + " |")


def _nil(ax, title: str) -> None:
    # The fuselage neither twists nor carries torsion in symmetric flight (round-off, 1e-11).
    ax.text(0.5, 0.5, "nil in symmetric flight\n(round-off, below 1e-10)", ha="center",
            va="center", transform=ax.transAxes)  # fmt: skip
    ax.set_title(title, fontsize=9)


def figures(data: dict) -> None:
    """Draw the two figures."""
    colours = {1: "C0", 2: "C1", 3: "C2"}
    fig, axes = plt.subplots(2, 3, figsize=(15, 7.5), constrained_layout=True)
    for row, reading in enumerate(READINGS):
        for i, c in enumerate(COMPONENTS):
            ax = axes[row, i]
            for case in CASES:
                r = data[reading, case]
                t = r["time"]
                ax.plot(t, r["sfm"][:, i, 0] / 1e3, color=colours[case], lw=1.2,
                        label=f"SFM, case {case}")  # fmt: skip
                ax.plot(t, r["mdm"][:, i, 0] / 1e3, color=colours[case], ls="--", lw=1,
                        label=f"MDM (32), case {case}")  # fmt: skip
                if case == 2:
                    ax.plot(t, r["mdm18"][:, i, 0] / 1e3, color="0.4", ls=":", lw=1,
                            label="MDM(18), case 2")  # fmt: skip
                    ax.plot(t, r["mam18"][:, i, 0] / 1e3, color="k", ls="-.", lw=0.8,
                            label="MAM(18), case 2")  # fmt: skip
            ax.set_title(f"{reading} gust: {c.replace('_', ' ')} root shear increment (kN)",
                         fontsize=9)  # fmt: skip
            ax.set_xlabel("time (s)")
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, ncol=2)
    fig.suptitle("Twin-jet, the paper's gust, LQR and procedure: root shear by SFM, MDM "
                 "and MAM (our Fig. 11)")  # fmt: skip
    fig.savefig(ROOT / "docs" / "img" / "paper_loads_fig11.png", dpi=90)

    fig, axes = plt.subplots(3, 5, figsize=(19, 9.5), constrained_layout=True)
    styles = {"literal": "-", "short": "--"}
    for i, c in enumerate(COMPONENTS):
        panels = [("deflection", "tip deflection (m)"), ("twist", "tip twist (deg)")]
        for j, (key, title) in enumerate(panels):
            ax = axes[i, j]
            if c == "aft_fuselage" and key == "twist":
                _nil(ax, f"{c.replace('_', ' ')}: {title}")
                continue
            for reading in READINGS:
                for case in CASES:
                    r = data[reading, case]
                    ax.plot(r["time"], r["tips"][c][key], color=colours[case],
                            ls=styles[reading], lw=1,
                            label=f"case {case}, {reading}")  # fmt: skip
            ax.set_title(f"{c.replace('_', ' ')}: {title}", fontsize=9)
        for j, k in enumerate(LOADS):
            ax = axes[i, 2 + j]
            if c == "aft_fuselage" and k == "torsion":
                _nil(ax, f"{c.replace('_', ' ')}: root torsion increment")
                continue
            for reading in READINGS:
                for case in CASES:
                    r = data[reading, case]
                    ax.plot(r["time"], r["sfm"][:, i, j] / 1e3, color=colours[case],
                            ls=styles[reading], lw=1)  # fmt: skip
            unit = "kN" if k == "shear" else "kN m"
            ax.set_title(f"{c.replace('_', ' ')}: root {k} increment, SFM ({unit})", fontsize=9)
        for ax in axes[i]:
            ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Twin-jet, the paper's gust (solid: literal 4-s gust; dashed: H = 30 m, 4 s "
                 "flown): tip motions and root loads about the trim (our Figs. 12-14)")  # fmt: skip
    fig.savefig(ROOT / "docs" / "img" / "paper_loads_fig12_14.png", dpi=80)


def refinement() -> None:
    """Case 2, short gust: full-order MDM against SFM with p shape functions per DOF."""
    base = load_model("twinjet")
    print("\n## case 2, short gust: peak |increment| SFM / MDM (N, N m), gap, p per DOF")
    print("| p | " + " | ".join(f"{c} {k}" for c in COMPONENTS for k in LOADS[:2]) + " |")
    print("|---" * 7 + "|")
    for p in REFINE:
        data = base.model_dump(mode="python", exclude_none=True)
        data["shape_functions"] = {"bending": p, "torsion": p}
        r = fly(0.0, "short", parse_model(data, "twinjet"))
        cells = []
        for i in range(len(COMPONENTS)):
            for j in range(2):
                peaks = [np.abs(r[m][:, i, j]).max() for m in ("sfm", "mdm")]
                gap = _gap(r["mdm"][:, i, j], r["sfm"][:, i, j])
                cells.append(f"{peaks[0]:,.0f} / {peaks[1]:,.0f} ({gap:.0%})")
        print(f"| {p} | " + " | ".join(cells) + " |")


def main() -> None:
    """Fly the six cases, print the tables, draw the figures; ``--refine``: the p study."""
    start = time.perf_counter()
    if "--refine" in sys.argv[1:]:
        refinement()
        print(f"\nin {time.perf_counter() - start:.0f} s")
        return
    data = {(reading, case): fly(offset, reading) for reading in READINGS
            for case, offset in CASES.items()}  # fmt: skip
    report(data)
    figures(data)
    print(f"\nwrote docs/img/paper_loads_fig11.png, docs/img/paper_loads_fig12_14.png "
          f"in {time.perf_counter() - start:.0f} s")  # fmt: skip


if __name__ == "__main__":
    main()
