"""Sub-commands on the structure alone: ``modes``, ``mass`` and ``tune``."""

from __future__ import annotations

import argparse
import dataclasses
import json
from typing import Any

from flexloads.cli.common import MODE_COUNT, add_model_argument, load_structure
from flexloads.files import write_text_atomically
from flexloads.mass_properties import mass_properties
from flexloads.model import ModelError
from flexloads.model.writing import model_to_toml
from flexloads.modes import solve_modes
from flexloads.tuning import load_targets, tune


def register(sub: Any) -> None:
    """Add ``modes``, ``mass`` and ``tune`` to the sub-command parsers.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``flexloads`` command's sub-parsers.
    """
    modes = sub.add_parser(
        "modes",
        help="aircraft shape functions (a table like Table 3)",
        description="The vibration modes of the free aircraft (six rigid-body modes, then the "
        "elastic ones), or of one component clamped at its root. Prints each mode's frequency "
        "and predominant shape (--json: one JSON document, with the strain-energy shares); "
        "writes no file.",
    )
    add_model_argument(modes)
    modes.add_argument("--count", type=MODE_COUNT, default=20, metavar="N",
                       help=f"elastic modes to list, in {MODE_COUNT.text} and at most the "
                       "model's elastic DOF (default 20)")  # fmt: skip
    modes.add_argument("--component", help="component to clamp at its root (with --clamped)")
    modes.add_argument("--clamped", action="store_true", help="clamp --component at its root")
    modes.add_argument("--json", action="store_true", help="print one JSON document")
    modes.set_defaults(run=_run_modes)

    mass = sub.add_parser(
        "mass",
        help="mass, c.g. and inertia about the c.g.",
        description="The undeformed aircraft's mass (kg), centre of gravity (m, body axes) and "
        "inertia about the c.g. (kg·m²). Prints them (--json: one JSON document, its units "
        "under 'units'); writes no file.",
    )
    add_model_argument(mass)
    mass.add_argument("--json", action="store_true", help="print one JSON document")
    mass.set_defaults(run=_run_mass)

    tune_cmd = sub.add_parser(
        "tune",
        help="scale stiffness and mass to match frequencies",
        description="Scale stiffness and mass, within bounds, so that the model's frequencies "
        "match measured ones (a ground-vibration test). Prints each target before and after "
        "and the factors (--json: one JSON document); with --out, writes the tuned model "
        "file.",
    )
    add_model_argument(tune_cmd, required=True)
    tune_cmd.add_argument("--targets", required=True, help="targets file (TOML)")
    tune_cmd.add_argument(
        "--out", metavar="FILE.toml", help="write the tuned model file here (its folder is made)"
    )
    tune_cmd.add_argument("--json", action="store_true", help="print one JSON document")
    tune_cmd.set_defaults(run=_run_tune)


def _modes_document(model_name: str, modes: Any) -> dict[str, Any]:
    entries = []
    for i, (label, f) in enumerate(zip(modes.labels, modes.frequencies_hz, strict=True)):
        entries.append(
            {
                "index": i + 1,
                "frequency_hz": float(f),
                "shape": label.text,
                "rigid": label.group == "rigid",
                "group": label.group,
                "deformation": label.deformation,
                "symmetry": label.symmetry,
                "order": label.order,
                "strain_energy_fraction": {
                    f"{g}-{d}": round(v, 6) for (g, d), v in modes.energy[i].items() if v
                },
            }
        )
    return {"model": model_name, "clamped": modes.clamped, "modes": entries}


def _run_modes(args: argparse.Namespace) -> int:
    if args.clamped and not args.component:
        raise ModelError("command line", "--clamped", "needs --component NAME")
    if args.component and not args.clamped:
        raise ModelError("command line", "--component", "is only used with --clamped")
    aircraft, structure = load_structure(args.model)
    if args.component and args.component not in [c.name for c in aircraft.components]:
        names = ", ".join(c.name for c in aircraft.components)
        raise ModelError(
            "command line", "--component", f"no component {args.component!r} ({names})"
        )
    available = structure.n_elastic if args.component is None else None
    count = args.count if available is None else min(args.count, available)
    modes = solve_modes(structure, clamped=args.component if args.clamped else None, count=count)
    document = _modes_document(aircraft.name, modes)
    if args.json:
        print(json.dumps(document, indent=2))
        return 0
    where = f"{args.component} clamped at its root" if modes.clamped else "free aircraft"
    print(f"Aircraft shape functions of {aircraft.name} ({where})")
    print(f"{'ASF':>4}  {'frequency (Hz)':>14}  predominant shape")
    for entry in document["modes"]:
        print(f"{entry['index']:>4}  {entry['frequency_hz']:>14.3f}  {entry['shape']}")
    return 0


def _run_mass(args: argparse.Namespace) -> int:
    aircraft, structure = load_structure(args.model)
    props = mass_properties(structure.M0)
    moments = props.moments
    if args.json:
        document = {
            "model": aircraft.name,
            "mass": props.mass,
            "cg": [float(x) for x in props.cg],
            "inertia": moments,
            # Units of the keys above; the c.g. in body axes x forward, y starboard, z down.
            "units": {"mass": "kg", "cg": "m", "inertia": "kg m2"},
            "axes": "body: x forward, y starboard, z down; inertia about the c.g.",
        }
        print(json.dumps(document, indent=2))
        return 0
    print(f"Mass properties of {aircraft.name} (body axes: x forward, y starboard, z down)")
    print(f"  mass    {props.mass:14.3f} kg")
    cg = "  ".join(f"{axis} = {v:.4f} m" for axis, v in zip("xyz", props.cg, strict=True))
    print(f"  c.g.    {cg}")
    for name, value in moments.items():
        print(f"  {name:<6}  {value + 0.0:14.3f} kg·m²")
    print("  (products of inertia Ixy = Σ m·x·y about the c.g.)")
    return 0


def _run_tune(args: argparse.Namespace) -> int:
    aircraft, _ = load_structure(args.model)
    spec = load_targets(args.targets)
    result = tune(aircraft, spec, source=str(args.targets))
    if args.out:
        comment = (
            f"Generated by: flexloads tune {args.model} --targets {args.targets}\n"
            "Edit the model before tuning, not this file; run the command again to rebuild it."
        )
        write_text_atomically(args.out, model_to_toml(result.aircraft, comment))
    if args.json:
        document = {
            "model": aircraft.name,
            "factors": result.factors,
            "at_bound": list(result.at_bound),
            "cost": result.cost,
            "evaluations": result.evaluations,
            "targets": [dataclasses.asdict(t) for t in result.targets],
            "out": str(args.out) if args.out else None,
        }
        print(json.dumps(document, indent=2))
        return 0
    print(f"Tuning {aircraft.name} to {len(spec.targets)} frequencies, {result.evaluations} "
          "eigen-solutions")  # fmt: skip
    print(f"{'target (Hz)':>12} {'before':>9} {'after':>9} {'error':>8}  mode (after)")
    for t in result.targets:
        error = t.after_hz / t.target_hz - 1.0
        print(f"{t.target_hz:>12.3f} {t.before_hz:>9.3f} {t.after_hz:>9.3f} {error:>8.2%}  "
              f"{t.mode_after}: {t.label_after} (MAC {t.mac:.2f})")  # fmt: skip
    print("factors:")
    for p, value in zip(spec.parameters, result.factors.values(), strict=True):
        flag = "  (at a bound)" if p.name in result.at_bound else ""
        print(f"  {p.name:<24} {value:10.5f}  bounds [{p.bounds[0]:g}, {p.bounds[1]:g}]{flag}")
    if args.out:
        print(f"tuned model written to {args.out}")
    return 0
