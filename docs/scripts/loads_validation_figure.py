"""Statics convergence of the load recovery on a clamped beam: docs/validation.md.

Run from the repository root: ``python docs/scripts/loads_validation_figure.py`` (about
4 s on one core). Writes docs/img/loads_statics_convergence.png and prints the errors
and the fitted rates.

The clamped uniform beam of tests/test_loads.py and tests/test_loads_mam.py (6 m,
30 kg/m, c.g. 0.1 m aft of the r.a) at rest under gravity; closed form w(L − r) (+ W),
w(L − r)²/2 (+ W(L − r)), w·0.1·(L − r), W the 20 kg tip mass. Errors: the largest along
r = 0…5 m relative to the closed form's largest value.

- Left: full-order MDM with p shape functions per DOF (480 sections, no tip mass, so
  that the functions limit it), p = 1, 2, 4, 8, 12, and the rate fitted from p = 4 to 12.
- Right: MDM(N) and MAM(N) with N retained shape functions of the clamped beam (8 per
  DOF, 240 sections, tip mass), N = 1…16; SFM is exact (1e-12) throughout.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))  # tests.models builds the beam of the tests

from flexloads.dynamics.eom import build_flight_model, generalized_forces
from flexloads.loads import displacement_loads
from flexloads.loads.acceleration import acceleration_loads, mode_acceleration
from flexloads.model import parse_model
from flexloads.modes import solve_modes
from tests.models import uniform_beam

L, MASS, TIP_MASS, CG = 6.0, 30.0, 20.0, 0.1
NAMES = ("shear", "bending", "torsion_ea")
PER_DOF = (1, 2, 4, 8, 12)
R = np.linspace(0.0, 5.0, 11)


def beam(functions: int, sections: int, tip: bool):
    """The clamped beam of the tests, with `functions` shape functions per DOF."""
    data = uniform_beam(bending=functions, torsion=functions, sections=sections, cg_offset=CG)
    if tip:
        data["point_masses"] = [{"name": "tip", "mass": TIP_MASS, "position": [0.0, L, 0.0],
                                 "component": "wing", "station": L}]  # fmt: skip
    return build_flight_model(parse_model(data))


def gravity(model) -> np.ndarray:
    """Generalized gravity forces over V = [V_f, Ω_f, s] of the beam at rest."""
    n = model.n_elastic
    F, M, Q = generalized_forces(model, np.zeros(3), np.zeros(6 + n), np.zeros(n), np.zeros(4),
                                 1.0, parts=("gravity",))  # fmt: skip
    return np.concatenate([F, M, Q])


def errors(loads, g: float, tip: bool) -> dict:
    """Largest error of each load along R relative to the closed form's largest value."""
    w, W = MASS * g, (TIP_MASS * g if tip else 0.0)
    exact = {"shear": w * (L - R) + W, "bending": w * (L - R) ** 2 / 2 + W * (L - R),
             "torsion_ea": w * CG * (L - R)}  # fmt: skip
    return {k: float(np.abs(loads[k] - exact[k]).max() / np.abs(exact[k]).max()) for k in NAMES}


def refinement() -> dict:
    """Full-order MDM error for p functions per DOF, p in PER_DOF."""
    out = {}
    for p in PER_DOF:
        model = beam(p, 480, tip=False)
        f = gravity(model)
        q = np.linalg.solve(model.structure.K[6:, 6:], f[6:])
        out[p] = errors(displacement_loads(model.structure, q, {"wing": R})["wing"],
                        model.gravity, tip=False)  # fmt: skip
    return out


def truncation() -> tuple[dict, dict]:
    """MDM(N) and MAM(N) errors for N retained shape functions of the clamped beam."""
    model = beam(8, 240, tip=True)
    S, f = model.structure, gravity(model)
    modes = solve_modes(S, clamped="wing")
    total = modes.shapes.shape[1] - modes.n_rigid
    mdm, mam = {}, {}
    for N in range(1, total + 1):
        m = mode_acceleration(S, modes, N)
        eta = m.static_coordinates(f)
        mdm[N] = errors(displacement_loads(S, (m.shapes @ eta)[6:], {"wing": R})["wing"],
                        model.gravity, tip=True)  # fmt: skip
        mam[N] = errors(acceleration_loads(S, m, eta, f, {"wing": R})["wing"], model.gravity,
                        tip=True)  # fmt: skip
    return mdm, mam


def main() -> None:
    """Compute, print and draw."""
    start = time.perf_counter()
    ref = refinement()
    mdm, mam = truncation()
    print("full-order MDM error, p functions per DOF (480 sections):")
    for p, e in ref.items():
        print(f"  p = {p:2d}: " + ", ".join(f"{k} {v:.3%}" for k, v in e.items()))
    rates = {}
    for k in NAMES:
        ps = np.array([p for p in PER_DOF if p >= 4])
        rates[k] = float(-np.polyfit(np.log(ps), np.log([ref[p][k] for p in ps]), 1)[0])
    print("fitted rate, error ~ p^-rate (p = 4..12): "
          + ", ".join(f"{k} {v:.2f}" for k, v in rates.items()))  # fmt: skip
    print("MDM(N) / MAM(N), 8 per DOF, 240 sections, tip mass:")
    for N in mdm:
        print(f"  N = {N:2d}: " + ", ".join(f"{k} {mdm[N][k]:.3%} / {mam[N][k]:.3%}"
                                           for k in NAMES))  # fmt: skip

    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.6), constrained_layout=True)
    for i, k in enumerate(NAMES):
        a.loglog(PER_DOF, [ref[p][k] for p in PER_DOF], "o-", color=f"C{i}",
                 label=f"{k} (rate {rates[k]:.2f})")  # fmt: skip
    p = np.array(PER_DOF, dtype=float)
    a.loglog(p, 0.4 / p, "k:", lw=0.8, label="p⁻¹")
    a.loglog(p, 0.1 / p**2, "k--", lw=0.8, label="p⁻²")
    a.set_xlabel("shape functions per DOF p (full order, 480 sections)")
    a.set_ylabel("largest error / largest exact load")
    a.set_title("MDM against the closed form; SFM exact (1e-12)", fontsize=10)
    a.legend(fontsize=8)
    a.grid(alpha=0.3, which="both")
    Ns = list(mdm)
    for i, k in enumerate(NAMES):
        b.semilogy(Ns, [mdm[N][k] for N in Ns], "o-", color=f"C{i}", label=f"MDM(N) {k}")
        b.semilogy(Ns, [mam[N][k] for N in Ns], "s--", mfc="none", color=f"C{i}",
                   label=f"MAM(N) {k}")  # fmt: skip
    b.set_xlabel("retained shape functions N (8 per DOF, 240 sections, tip mass)")
    b.set_title("MDM(N) and MAM(N): MAM sits at the full-order error for every N", fontsize=10)
    b.legend(fontsize=7, ncol=2)
    b.grid(alpha=0.3, which="both")
    fig.suptitle("Clamped uniform beam under gravity (tests/test_loads.py, test_loads_mam.py)")
    out = ROOT / "docs" / "img" / "loads_statics_convergence.png"
    fig.savefig(out, dpi=90)
    print(f"wrote {out.relative_to(ROOT)} in {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
