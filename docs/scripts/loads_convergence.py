"""Figure and tables of docs/loads.md "Convergence on the twin-jet": SFM, MDM and MAM root loads.

Run from the repository root: ``python docs/scripts/loads_convergence.py``. Writes
docs/img/loads_convergence.png and prints the tables pasted into docs/loads.md.

The bundled twin-jet trimmed at 250 m/s, 7620 m (1 g). SFM is the reference. MDM(N): the
trim deformation q projected on the N lowest elastic aircraft shape functions,
ξ = Φ_rᵀ M(0) [0; q], the M(0)- (equivalently K-) orthogonal projection; it equals the
static solution Λ_r⁻¹ Φ_rᵀ f of the N-function model under the trim's generalized forces
f, and is the best approximation of q in the strain-energy norm. MAM(N): the same N
retained plus the residual flexibility of the rest under f (inertia relief).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from flexloads.dynamics.eom import build_flight_model, generalized_forces
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.loads import build_load_model, displacement_loads, trim_loads
from flexloads.loads.acceleration import acceleration_loads, mode_acceleration
from flexloads.model import load_model, parse_model
from flexloads.modes import solve_modes

ROOT = Path(__file__).resolve().parents[2]
COUNTS = (2, 4, 8, 12, 18, 24)  # the paper retains 18; "all" is added
COMPONENTS = ("right_wing", "right_tail", "aft_fuselage", "fin")
LOADS = ("shear", "bending", "torsion_ea")
REFINE = (1, 2, 3, 4, 6, 8)  # shape functions per DOF, for the full-order gap


def _trimmed(aircraft):
    model = build_flight_model(aircraft)
    result = trim(model, TrimCondition(250.0, 7620.0))
    return model, result


def root_loads(model, result) -> dict:
    """Root loads of COMPONENTS by SFM, full-order MDM, and MDM(N), MAM(N) for each N.

    Returns a dict: ``"sfm"``, ``"full"`` to {component: (3,) array over LOADS}, and
    ``"mdm"``, ``"mam"`` to {N: {component: (3,)}}, N in COUNTS and the total count.
    """
    S = model.structure
    root = {b.name: [0.0] for b in S.beams}

    def pick(loads):
        return {c: np.array([loads[c][k][0] for k in LOADS]) for c in COMPONENTS}

    out = {
        "sfm": pick(trim_loads(build_load_model(model, root), result)),
        "full": pick(displacement_loads(S, result.q, root)),
        "mdm": {},
        "mam": {},
    }
    modes = solve_modes(S)
    F, M, Q = generalized_forces(
        model, result.angles, result.V, result.q, result.controls, result.density
    )
    f = np.concatenate([F, M, Q])
    V = np.concatenate([np.zeros(6), result.q])
    total = modes.shapes.shape[1] - modes.n_rigid
    for N in (*COUNTS, total):
        mam = mode_acceleration(S, modes, N)
        xi = mam.shapes.T @ S.M0 @ V
        out["mdm"][N] = pick(displacement_loads(S, (mam.shapes @ xi)[6:], root))
        out["mam"][N] = pick(acceleration_loads(S, mam, mam.static_coordinates(f), f, root))
    out["labels"] = [label.text for label in modes.labels[6 : 6 + max(COUNTS)]]
    return out


def refinement() -> dict:
    """Root loads by SFM and full-order MDM with p shape functions per DOF, p in REFINE."""
    base = load_model("twinjet")
    rows = {}
    for p in REFINE:
        data = base.model_dump(mode="python", exclude_none=True)
        data["shape_functions"] = {"bending": p, "torsion": p}
        model, result = _trimmed(parse_model(data, "twinjet"))
        root = {b.name: [0.0] for b in model.structure.beams}
        sfm = trim_loads(build_load_model(model, root), result)
        mdm = displacement_loads(model.structure, result.q, root)
        rows[p] = {c: (sfm[c], mdm[c]) for c in COMPONENTS[:3]}
    return rows


def _fmt(x: float) -> str:
    return f"{x:,.0f}".replace(",", " ").replace("-", "−")


def main() -> None:
    """Compute, print the tables and draw the figure."""
    model, result = _trimmed(load_model("twinjet"))
    r = root_loads(model, result)
    counts = list(r["mdm"])
    total = counts[-1]
    print("retained shape functions 1..24:", "; ".join(r["labels"]))
    print("fin root loads, largest |value| of any method:",
          max(np.abs(r[m]["fin"]).max() for m in ("sfm", "full")))  # fmt: skip
    for c in COMPONENTS[:3]:
        print(f"\n{c}: root loads (N, N·m), SFM {', '.join(_fmt(v) for v in r['sfm'][c])}, "
              f"full-order MDM {', '.join(_fmt(v) for v in r['full'][c])}")  # fmt: skip
        print("| N | " + " | ".join(f"MDM {k} | MAM {k}" for k in LOADS) + " |")
        print("|---" * (1 + 2 * len(LOADS)) + "|")
        for N in counts:
            cells = []
            for i in range(len(LOADS)):
                cells += [_fmt(r["mdm"][N][c][i]), _fmt(r["mam"][N][c][i])]
            print(f"| {N if N != total else f'{N} (all)'} | " + " | ".join(cells) + " |")
        worst = max(
            np.abs(r["mam"][N][c] - r["full"][c]).max() / np.abs(r["full"][c]).max() for N in counts
        )
        print(f"largest |MAM(N) − MDM(all)| over N, relative: {worst:.1e}")
    print("\nfull-order gap against SFM, p functions per DOF (root; SFM / MDM):")
    print("| p | " + " | ".join(f"{c} {k}" for c in COMPONENTS[:3] for k in ("shear", "bending"))
          + " | right_wing torsion_ea |")  # fmt: skip
    print("|---" * 8 + "|")
    for p, row in refinement().items():
        cells = [f"{_fmt(row[c][0][k][0])} / {_fmt(row[c][1][k][0])}"
                 for c in COMPONENTS[:3] for k in ("shear", "bending")]  # fmt: skip
        w = row["right_wing"]
        cells.append(f"{_fmt(w[0]['torsion_ea'][0])} / {_fmt(w[1]['torsion_ea'][0])}")
        print(f"| {p} | " + " | ".join(cells) + " |")

    titles = {"shear": "root shear (kN)", "bending": "root bending (kN·m)",
              "torsion_ea": "root torsion about e.a (kN·m)"}  # fmt: skip
    x = np.arange(len(counts))
    ticks = [str(N) if N != total else f"{N} (all)" for N in counts]
    fig, axes = plt.subplots(3, 3, figsize=(11, 8.5))
    for i, c in enumerate(COMPONENTS[:3]):
        for j, k in enumerate(LOADS):
            ax = axes[i, j]
            ax.axhline(r["sfm"][c][j] / 1e3, color="k", ls="--", lw=1, label="SFM")
            ax.axhline(r["full"][c][j] / 1e3, color="0.6", ls=":", lw=1.5,
                       label="MDM, every function")  # fmt: skip
            ax.plot(x, [r["mdm"][N][c][j] / 1e3 for N in counts], "o-", label="MDM(N)")
            ax.plot(x, [r["mam"][N][c][j] / 1e3 for N in counts], "s-", mfc="none",
                    label="MAM(N)")  # fmt: skip
            ax.set_title(f"{c.replace('_', ' ')}: {titles[k]}", fontsize=9)
            ax.set_xticks(x, ticks)
            ax.grid(alpha=0.3)
    # The aft fuselage carries no torsion in symmetric flight: show its bending diagram.
    ax = axes[2, 2]
    ax.cla()
    S = model.structure
    rr = np.linspace(0.0, S.beam("aft_fuselage").component.length, 81)
    at = {"aft_fuselage": rr}
    sfm = trim_loads(build_load_model(model, at), result)["aft_fuselage"]["bending"]
    modes = solve_modes(S, count=18)
    shapes = modes.shapes[:, 6:]
    q18 = (shapes @ (shapes.T @ S.M0[:, 6:] @ result.q))[6:]
    ax.plot(rr, sfm / 1e3, "k--", lw=1, label="SFM")
    ax.plot(rr, displacement_loads(S, result.q, at)["aft_fuselage"]["bending"] / 1e3,
            color="0.6", ls=":", lw=1.5, label="MDM, every function")  # fmt: skip
    ax.plot(rr, displacement_loads(S, q18, at)["aft_fuselage"]["bending"] / 1e3, label="MDM(18)")
    ax.set_title("aft fuselage: bending along r (kN·m); wings at 1.55 m", fontsize=9)
    ax.set_xlabel("r (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    for ax in axes[-1, :2]:
        ax.set_xlabel("retained elastic shape functions N")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Twin-jet 1-g trim (250 m/s, 7620 m): root loads by SFM, MDM(N), MAM(N)")
    fig.tight_layout()
    out = ROOT / "docs" / "img" / "loads_convergence.png"
    fig.savefig(out, dpi=110)
    print("wrote", out.relative_to(ROOT))


if __name__ == "__main__":
    main()
