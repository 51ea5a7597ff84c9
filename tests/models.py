"""Small models for the tests: dictionaries for `flexloads.model.parse_model`, and parsed ones."""

from __future__ import annotations

import copy

import numpy as np

from flexloads.model import parse_model


def uniform_beam(
    *,
    name="wing",
    kind="wing",
    length=6.0,
    sections=60,
    mass_per_length=30.0,
    EI=2.0e6,
    GJ=4.0e5,
    polar_inertia=2.0,
    cg_offset=0.0,
    ea_offset=0.0,
    k=0.0,
    axis="right",
    origin=(0.0, 0.0, 0.0),
    bending=6,
    torsion=6,
    strain_energy="elastic_axis",
):
    """One uniform beam clamped to the body axes; polar inertia is about the c.g. (kg·m²/m)."""
    h = length / sections
    station = [(i + 0.5) * h for i in range(sections)]
    return {
        "name": name,
        "strain_energy": strain_energy,
        "shape_functions": {"bending": bending, "torsion": torsion},
        "components": [
            {
                "name": name,
                "kind": kind,
                "origin": list(origin),
                "axis": axis,
                "length": length,
                "sections": {
                    "station": station,
                    "mass": mass_per_length * h,
                    "inertia_span": polar_inertia * h,
                    "cg_offset": cg_offset,
                    "ea_offset": ea_offset,
                    "EI": EI,
                    "GJ": GJ,
                    "k": k,
                },
            }
        ],
    }


def _surface(name, kind, parent, station, origin, axis, length, n, m, EI, GJ, **extra):
    r = np.linspace(length / (2 * n), length - length / (2 * n), n)
    taper = 1.0 - 0.5 * r / length
    return {
        "name": name,
        "kind": kind,
        "parent": parent,
        "parent_station": station,
        "origin": list(origin),
        "axis": axis,
        "length": length,
        **extra,
        "sections": {
            "station": r.tolist(),
            "mass": (m * length / n * taper).tolist(),
            "cg_offset": (0.05 + 0.02 * r).tolist(),
            "inertia_span": (0.4 * m * length / n * taper).tolist(),
            "inertia_chord": 0.01,
            "EI": (EI * taper**3).tolist(),
            "GJ": (GJ * taper**3).tolist(),
            "ea_offset": -0.03,
        },
    }


def toy_aircraft(sections=12, bending=3, torsion=3):
    """A mirror-symmetric seven-beam aircraft in the layout of the paper's Fig. 1."""
    fuselage = {
        "EI": 4.0e7,
        "EI_lateral": 5.0e7,
        "GJ": 3.0e7,
        "inertia_span": 2.0,
        "inertia_chord": 1.0,
        "inertia_normal": 1.0,
    }
    n = sections

    def fuse(name, axis, length, m):
        r = np.linspace(length / (2 * n), length - length / (2 * n), n)
        return {
            "name": name,
            "kind": "fuselage",
            "origin": [0.0, 0.0, 0.0],
            "axis": axis,
            "length": length,
            "sections": {"station": r.tolist(), "mass": m * length / n, **fuselage},
        }

    return {
        "name": "toy",
        "shape_functions": {"bending": bending, "torsion": torsion},
        "components": [
            fuse("fore_fuselage", "forward", 6.0, 150.0),
            fuse("aft_fuselage", "aft", 7.0, 120.0),
            _surface(
                "right_wing",
                "wing",
                "aft_fuselage",
                1.0,
                (-1.0, 0.8, 0.5),
                "right",
                7.5,
                n,
                60.0,
                5.0e6,
                2.0e6,
                sweep_deg=15.0,
                dihedral_deg=3.0,
                incidence_deg=2.0,
            ),
            _surface(
                "left_wing",
                "wing",
                "aft_fuselage",
                1.0,
                (-1.0, -0.8, 0.5),
                "left",
                7.5,
                n,
                60.0,
                5.0e6,
                2.0e6,
                sweep_deg=15.0,
                dihedral_deg=3.0,
                incidence_deg=2.0,
            ),
            _surface(
                "right_tail",
                "horizontal_tail",
                "aft_fuselage",
                6.5,
                (-6.6, 0.2, -1.6),
                "right",
                2.8,
                n,
                20.0,
                8.0e5,
                4.0e5,
                sweep_deg=25.0,
            ),
            _surface(
                "left_tail",
                "horizontal_tail",
                "aft_fuselage",
                6.5,
                (-6.6, -0.2, -1.6),
                "left",
                2.8,
                n,
                20.0,
                8.0e5,
                4.0e5,
                sweep_deg=25.0,
            ),
            _surface(
                "fin",
                "vertical_tail",
                "aft_fuselage",
                6.0,
                (-6.0, 0.0, -0.4),
                "up",
                1.8,
                n,
                25.0,
                1.2e6,
                6.0e5,
                sweep_deg=35.0,
            ),
        ],
        "point_masses": [
            {
                "name": "right_engine",
                "mass": 300.0,
                "position": [-4.0, 1.3, -0.6],
                "component": "aft_fuselage",
                "station": 4.0,
                "inertia": [5.0, 20.0, 20.0],
            },
            {
                "name": "left_engine",
                "mass": 300.0,
                "position": [-4.0, -1.3, -0.6],
                "component": "aft_fuselage",
                "station": 4.0,
                "inertia": [5.0, 20.0, 20.0],
            },
            {
                "name": "payload",
                "mass": 800.0,
                "position": [0.5, 0.0, 0.2],
                "inertia": [100.0, 200.0, 200.0],
            },
        ],
    }


def mutated(model, update):
    """A deep copy of `model` with `update(copy)` applied."""
    out = copy.deepcopy(model)
    update(out)
    return out


def _lifting_surface(name, kind, y_sign, x, length, chord, slope, incidence, stiffness):
    n = 20
    r = np.linspace(length / (2 * n), length - length / (2 * n), n).tolist()
    return {
        "name": name,
        "kind": kind,
        "parent": "fuselage",
        "parent_station": -x if x < 0 else 0.0,
        "origin": [x, 0.0, 0.0],
        "axis": "right" if y_sign > 0 else "left",
        "incidence_deg": incidence,
        "length": length,
        "sections": {
            "station": r,
            "mass": 5.0,
            "inertia_span": 0.5,
            "EI": stiffness,
            "GJ": stiffness,
        },
        "strips": {"station": r, "chord": chord, "lift_slope": slope},
    }


def two_surface_aircraft(stiffness=1e14):
    """Unswept wing and tail on a fuselage, everything at z = 0, no drag, no thrust."""
    wing = dict(x=0.0, length=6.0, chord=1.5, slope=5.5, incidence=1.0)
    tail = dict(x=-6.0, length=2.0, chord=0.8, slope=3.5, incidence=-1.5)
    components = [
        {"name": "fuselage", "kind": "fuselage", "origin": [0.0, 0.0, 0.0], "axis": "aft",
         "length": 7.0,
         "sections": {"station": [0.5 + i for i in range(7)], "mass": 40.0, "EI": stiffness,
                      "EI_lateral": stiffness, "GJ": stiffness, "inertia_span": 5.0}},
    ]  # fmt: skip
    for side, sign in (("right", 1), ("left", -1)):
        components.append(
            _lifting_surface(
                f"{side}_wing",
                "wing",
                sign,
                wing["x"],
                wing["length"],
                wing["chord"],
                wing["slope"],
                wing["incidence"],
                stiffness,
            )
        )
        components.append(_lifting_surface(f"{side}_tail", "horizontal_tail", sign, tail["x"],
                                   tail["length"], tail["chord"], tail["slope"],
                                   tail["incidence"], stiffness))  # fmt: skip
    data = {
        "name": "two-surface",
        "components": components,
        # payload well forward: c.g. 0.65 m ahead of the neutral point, a stable aircraft
        "point_masses": [{"name": "payload", "mass": 900.0, "position": [2.5, 0.0, 0.0]}],
        "controls": [{"name": "elevator", "surfaces": [
            {"component": "right_tail", "stations": [0.0, 2.0], "dcl": 1.8},
            {"component": "left_tail", "stations": [0.0, 2.0], "dcl": 1.8}]}],
    }  # fmt: skip
    return parse_model(data), wing, tail


def bundled_document(name):
    """The parsed TOML of a bundled model (a dictionary for `parse_model`), a fresh copy."""
    from flexloads.model.loading import read_toml, resolve_model_path

    return read_toml(resolve_model_path(name))


def with_damping(document, kind="none", **settings):
    """A copy of a model dictionary with its ``[damping]`` table replaced."""
    return mutated(document, lambda d: d.__setitem__("damping", {"kind": kind, **settings}))


def undamped(name):
    """A bundled model parsed with ``[damping] kind = "none"``: for checks of the undamped
    structure (frequencies as neutral roots, energy conservation)."""
    return parse_model(with_damping(bundled_document(name)), f"{name} (undamped)")
