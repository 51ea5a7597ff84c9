"""The paper's strain-energy form on a uniform cantilever: the e.a offset as a root effect.

Run from the repository root: ``python docs/scripts/paper_energy_convergence.py``. Prints
the table in docs/theory.md ("What the offset does in the paper's form").

The bundled uniform cantilever (6 m, 30 kg/m, EI = 2e6 N·m², GJ = 4e5 N·m², 60 sections)
with its e.a and c.g. moved together 0.1 m aft of the r.a — the same physical beam, the r.a
drawn elsewhere — is clamped and solved with 2 to 32 shape functions per DOF in both
strain-energy forms, and again on 240 sections to separate the lumping error. The exact
first bending frequency is (1.8751²/2π)·√(EI/(m L⁴)).
"""

from __future__ import annotations

import numpy as np

from flexloads.model import parse_model
from flexloads.modes import solve_modes
from flexloads.structure import build_structure

COUNTS = (2, 4, 8, 16, 32)
OFFSET = 0.1  # m


def cantilever(form: str, n: int, sections: int, offset: float = OFFSET, gj: float = 4.0e5):
    """The bundled cantilever's beam on `sections` sections, `n` functions per DOF, e.a and
    c.g. at `offset` aft of the r.a (m), in strain-energy form `form`."""
    h = 6.0 / sections
    return parse_model({
        "name": "cantilever",
        "strain_energy": form,
        "shape_functions": {"bending": n, "torsion": n},
        "components": [{
            "name": "wing", "kind": "wing", "origin": [0.0, 0.0, 0.0], "axis": "right",
            "length": 6.0,
            "sections": {
                "station": [(i + 0.5) * h for i in range(sections)],
                "mass": 30.0 * h, "inertia_span": 2.0 * h, "EI": 2.0e6, "GJ": gj,
                "ea_offset": offset, "cg_offset": offset,
            },
        }],
    })  # fmt: skip


def first_bending_hz(aircraft) -> float:
    """First clamped bending frequency (Hz)."""
    modes = solve_modes(build_structure(aircraft), clamped=aircraft.components[0].name)
    return float(next(f for f, lab in zip(modes.frequencies_hz, modes.labels, strict=True)
                      if lab.deformation == "bending"))  # fmt: skip


def main() -> None:
    """Print the first bending frequency per form, section count and function count."""
    exact = 1.8751040687**2 / (2.0 * np.pi) * np.sqrt(2.0e6 / (30.0 * 6.0**4))
    print(f"exact first bending: {exact:.4f} Hz; e.a and c.g. {OFFSET} m aft of the r.a")
    print("| form | sections | " + " | ".join(f"n = {n}" for n in COUNTS) + " |")
    print("|---|---|" + "---|" * len(COUNTS))
    for form in ("elastic_axis", "paper"):
        for sections in (60, 240):
            row = [first_bending_hz(cantilever(form, n, sections)) for n in COUNTS]
            print(f"| {form} | {sections} | " + " | ".join(f"{f:.4f}" for f in row) + " |")
    print("\npaper form, 60 sections, drop from the exact value at n = 2, 8, 32 (Hz):")
    for gj in (4.0e5, 4.0e6):
        for y in (0.1, 0.05):
            paper = [cantilever("paper", n, 60, y, gj) for n in (2, 8, 32)]
            drops = [exact - first_bending_hz(a) for a in paper]
            print(f"  GJ = {gj:.0e} N·m², y = {y} m: " + ", ".join(f"{d:.4f}" for d in drops))


if __name__ == "__main__":
    main()
