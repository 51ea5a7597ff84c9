"""Write ``twinjet_untuned.toml``: the paper's twin-jet business aircraft as a flexloads model.

Run from the repository root::

    python examples/twinjet/make_untuned.py

The reference paper ("Modified Inertially Coupled Equations of Motion for Flexible Aircraft
with Coupled Vibrations", Sec. IV) gives only the overall data of its example aircraft
(Table 1: span, root chords, mass and inertias) and the frequencies of its first 20
aircraft shape functions (Table 3); the structural data themselves are in its reference
[2], which we do not have. This script reconstructs a plausible aircraft of that size in
the seven-beam layout of the paper's Fig. 1, in four steps:

1. geometry: a rear-engined twin-jet of the Citation class (16.7 m span, 15.4 m long,
   two engines on pylons on the aft fuselage), every number below with its rationale;
2. a nominal mass budget from typical business-jet group-weight fractions (Raymer,
   "Aircraft Design: A Conceptual Approach", Ch. 15 statistical group weights; Roskam,
   "Airplane Design" Part V, business-jet data). The fractions are approximate (±30 %);
3. a calibration: five numbers of the budget (wing fuel, centre-tank fuel, nose avionics
   mass, engine height and wing height) are solved by Newton's method on the exact mass
   properties, so that mass, Ixx, Iyy, Izz and Ixz equal Table 1;
4. stiffness: tapered EI, GJ, EI_lateral distributions whose scale constants (top of the
   file) were set by hand in a few passes with ``flexloads modes`` to put the first
   elastic aircraft shape functions near Table 3. ``flexloads tune`` then matches Table 3
   closely and produces the shipped model from this untuned one.

Conventions are those of flexloads (docs/model-file.md): body axes x forward, y starboard,
z down, origin O_f at the fore/aft fuselage juncture; chordwise offsets positive aft of the
r.a on every lifting surface. The model is an exact mirror image left/right, so Ixy = 0
exactly (Table 1's 0.8072 kg·m² is essentially zero, 4e-5 of Ixx).

Sign of Ixz. flexloads reports Ixz = Σ m (x − x_cg)(z − z_cg) with z down. A rear-engined
aircraft, with engines, fin and tailplane above and aft of the c.g., a low wing and the
nose equipment low, gives a positive value; the paper's −4241.35 kg·m² has the same
magnitude and the opposite sign, which is what the same aircraft gives with z up, or with
Ixz quoted as the tensor entry −Σ m x z. A negative Ixz in our axes would need the mass aft
of the c.g. to sit below it (engines under the tail cone), which is not this aircraft, so
the calibration targets Ixz = +4241.35 kg·m².

What the budget implies. Table 1 is a compact aircraft: radii of gyration (Ixx/m)^½ =
1.88 m, i.e. 0.225 of the semi-span, and (Σ m Δx²/m)^½ = 3.23 m along a 15.4 m fuselage;
its vertical spread (Σ m Δz²/m)^½ = 0.66 m is large for a 1.6 m wide fuselage. Hence: wing
structure concentrated inboard, a light fuel state in the outer wing with much of the fuel
in the wing centre box under the cabin, the wing low (a box below the cabin floor, in a
belly fairing) and the engines high on their pylons.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from flexloads.mass_properties import mass_properties
from flexloads.model import parse_model
from flexloads.model.writing import model_to_toml
from flexloads.structure import build_structure
from flexloads.structure.geometry import frame_axes

HERE = Path(__file__).resolve().parent
OUTPUT = HERE / "twinjet_untuned.toml"
N_SECTIONS = 20  # sections per beam, a lumped mass at the middle of each equal strip

# --- Table 1 of the paper: the calibration targets -----------------------------------------
TARGET = {
    "mass": 5884.23,  # kg
    "Ixx": 20708.91,  # kg·m²
    "Iyy": 64003.38,
    "Izz": 79590.5,
    "Ixz": 4241.35,  # |Ixz| of Table 1, with our sign (see the module docstring)
}

# --- Stiffness scale constants (set by hand against Table 3; `flexloads tune` refines) ----
# Root (or full-section) values; the spanwise laws are in `fuselage` and `surface`.
# Orders of magnitude: a wing box 1.6 m wide, 0.46 m deep, 3 mm equivalent skins gives
# EI ≈ 2.7e7 and GJ ≈ 3.3e7 N·m² at the root; a 0.8 m radius aluminium shell with 2-3 mm
# equivalent skin-stringer thickness EI ≈ 1e9 N·m². Table 3 wants a wing torsion (53 Hz)
# nine times its bending (5.9 Hz), hence GJ/EI ≈ 3 on the wing, and a fuselage torsion
# (38 Hz) that the cut-outs (doors, windows) bring down to GJ/EI ≈ 0.25.
FUSELAGE_EI = 6.0e8  # N·m², vertical bending of the full 0.80 m radius section
FUSELAGE_EI_LATERAL = 5.6e8  # N·m², lateral bending of the full section
FUSELAGE_GJ = 1.5e8  # N·m², torsion of the full section
# The aft fuselage of a rear-engined jet is weakened in bending by the engine-pylon
# cut-outs and the tail cone; 0.3 of the forward shell's bending stiffness puts its modes
# with the tailplane at Table 3's 12-15 Hz (the paper's 5th and 6th shape functions).
AFT_FUSELAGE_BENDING_FACTOR = 0.3
WING_EI = 1.45e7  # N·m², wing root, bending normal to the wing plane
WING_GJ = 4.6e7  # N·m², wing root torsion
WING_TAPER_EXPONENT = 2.5  # EI, GJ ∝ chord^this · (t/c)²
TAIL_EI = 4.5e5  # N·m², horizontal tail root
TAIL_GJ = 3.7e5  # N·m², horizontal tail root torsion
FIN_EI = 4.0e6  # N·m², fin root (lateral bending)
FIN_GJ = 5.0e6  # N·m², fin root torsion

# --- Geometry ------------------------------------------------------------------------------
# Fuselage: 15.4 m overall (Citation Encore 14.8 m, CJ3 15.6 m), O_f 5.8 m aft of the nose,
# 0.3 m ahead of the wing root leading edge. Circular section of 0.80 m radius (1.6 m
# exterior width); a 2.4 m nose cone, and a tail cone from aft station 4.6 m tapering to
# 0.22 m radius at the tip.
FORE_LENGTH = 5.8  # m, O_f to the nose
AFT_LENGTH = 9.6  # m, O_f to the tail-cone tip
RADIUS = 0.80  # m
NOSE_CONE = 2.4  # m
TAIL_CONE_START = 4.6  # m, aft station where the tail cone begins
TAIL_TIP_RADIUS = 0.22  # m

# Wing: low wing, root of the r.a at y = 0.80 m (the fuselage half-width), its height below
# the fuselage axis calibrated (about 0.8 m: the 0.46 m deep root box passes under the
# cabin floor in a belly fairing); r.a along the 40 % chord line, 15° sweep, 2.5° dihedral,
# 2° incidence. Its length puts the tip of the r.a at y = 8.35 m: span 16.7 m (Table 1).
WING_ROOT_XY = (-1.55, 0.80)  # m; root leading edge 0.40·3.287 = 1.31 m ahead, x = −0.24
WING_SWEEP = 15.0  # deg, of the 40 % chord line
WING_DIHEDRAL = 2.5  # deg
WING_INCIDENCE = 2.0  # deg
WING_SEMISPAN = 8.35  # m, y of the r.a tip
WING_ROOT_CHORD = 3.287  # m, Table 1
WING_TAPER = 0.35  # tip/root chord: tip chord 1.15 m, aspect ratio 7.6
WING_TC = (0.14, 0.11)  # thickness/chord at root and tip
FUEL_SPAN = 0.70  # fraction of the wing r.a that holds fuel (integral tanks)

# Horizontal tail: on the tail cone at aft station 8.75 m, "the root of horizontal tail,
# that is the aft fuselage tail" (paper, Sec. IV.C); span 6.0 m, 30° sweep of the 40 %
# chord line, root chord 1.6263 m (Table 1), taper 0.45, −1° incidence.
TAIL_ROOT = (-8.75, 0.25, -0.40)
TAIL_SWEEP = 30.0
TAIL_DIHEDRAL = 0.0
TAIL_INCIDENCE = -1.0
TAIL_SEMISPAN = 3.0
TAIL_ROOT_CHORD = 1.6263
TAIL_TAPER = 0.45
TAIL_TC = (0.11, 0.10)

# Fin: on top of the tail cone at aft station 7.3 m; r.a (40 % chord) 3.2 m long at 35°
# sweep, so 2.62 m high; root chord 2.4 m, taper 0.6.
FIN_ROOT = (-7.3, 0.0, -0.50)
FIN_SWEEP = 35.0
FIN_LENGTH = 3.2
FIN_ROOT_CHORD = 2.4
FIN_TAPER = 0.6
FIN_TC = (0.12, 0.11)

RA_CHORD_FRACTION = 0.40  # r.a of every lifting surface: the 40 % chord line

# Engines: 3,000-3,400 lbf class turbofans (PW535 class, about 320 kg dry) with nacelle,
# pylon, thrust reverser and engine systems; c.g. 5.4 m aft of O_f (nacelle inlet behind
# the wing trailing edge), 1.40 m out from the fuselage axis; the pylon height is
# calibrated.
ENGINE_MASS = 420.0  # kg each
ENGINE_X, ENGINE_Y = -5.4, 1.40  # m
ENGINE_INERTIA = (45.0, 310.0, 310.0)  # kg·m², a 0.45 m radius, 2.8 m long cylinder

# --- Nominal mass budget (kg); reference MTOW ≈ 7,000 kg -----------------------------------
# Structure (fractions of MTOW, approximate):
WING_STRUCTURE = 255.0  # per side, 7.3 % MTOW for both, flaps and ailerons included
TAIL_STRUCTURE = 45.0  # per side, 1.3 % MTOW for both, elevators included
FIN_STRUCTURE = 110.0  # 1.6 % MTOW, with rudder and dorsal fin
FUSELAGE_STRUCTURE = 850.0  # 12.1 % MTOW: shell, frames, floor, windows, doors, and ...
CENTRE_SECTION = 250.0  # ... of it the centre fuselage: wing carry-through frames, keel, wells
CENTRE = (-0.3, -3.5)  # x (m) over which the centre-section mass is spread, 0.45 m low
MAIN_GEAR = 95.0  # per side, retracted into the wing root; with the nose gear 3.4 % MTOW
NOSE_GEAR = 50.0
# Propulsion: 2 × 420 kg = 12 % MTOW.
# Systems and equipment (about 14 % MTOW with the calibrated nose bay):
FURNISHINGS = 380.0  # cabin interior, spread over the cabin sections, 0.15 m below the axis
CABIN = (2.3, -3.6)  # x (m) of the cabin's front and rear ends, 5.9 m
COCKPIT = 100.0  # flight controls, instrument panel and seats
SYSTEMS_AFT = 280.0  # tail-cone bay: electrical, batteries, ECS, hydraulics
# Operational items:
CREW = 180.0  # two pilots
PAYLOAD = 540.0  # six passengers (90 kg with carry-on), two per row at PAYLOAD_X
PAYLOAD_X = (1.4, 0.0, -1.4)
BAGGAGE = 80.0  # aft cabin baggage

# --- Aerodynamics (quasi-steady strips) -------------------------------------------------------
# One strip per section, its chord normal to the r.a (c·cos Λ, so that chord × width is the
# planform area) and its aerodynamic centre on the quarter-chord line, 0.15 c_n ahead of the
# 40 % chord r.a (paper, Fig. 6: the a.c. ahead of the r.a). Strip theory has no 3D effects
# of its own, so each surface's strips carry its 3D lift-curve slope at M = 0.807 (250 m/s at
# 7620 m) from the DATCOM/Helmbold formula a = 2πA / (2 + √(4 + A²β²(1 + tan²Λ/β²))),
# β = √(1 − M²): wing A = 7.6, Λ = 15°: 6.4/rad; tail A = 5.5, Λ = 30°: 5.0/rad times
# (1 − dε/dα) ≈ 0.6 for the wing's downwash: 3.0/rad; fin (A ≈ 1.3 with the end plate of
# the fuselage) 2.5/rad. Profile drag c_d0 = 0.008 (turbulent flat plate and form factor of
# a 12 % section at Re ≈ 2e7), induced drag 1/(π e A), e = 0.8. The fuselage has no strips:
# its drag is left out, so the throttle carries only the lifting surfaces' drag.
WING_LIFT_SLOPE = 6.4  # 1/rad
# WING_CL0, TAIL_CL0 and MAX_THRUST are set so that the paper's case 1 (e.a 30 mm ahead of
# the r.a) trims at its u⁽⁰⁾ = [1.55°, 0, 0, 76.4 %], θ⁽⁰⁾ = 0.55° (Sec. IV.A): three numbers
# for three targets, found by Newton's method on `flexloads trim`. Each is plausible by
# itself: the wing's c_l at zero angle, −0.061 at 2° incidence, is a lightly cambered
# section washed out by half a degree; the tail's −0.112 is a −2.1° tail setting.
WING_CL0 = -0.0987
# Wing and fuselage together: the section's nose-down moment, less the fuselage's nose-up
# (Munk) moment, which has no strips of its own. Small, so that the tail carries an up-load
# in trim as in the paper (its tail tip deflects 0.168 m up).
WING_CM_AC = 0.02
TAIL_LIFT_SLOPE = 3.0  # 1/rad, downwash included
TAIL_CL0 = 0.0223
FIN_LIFT_SLOPE = 2.5  # 1/rad
CD0 = 0.008
WING_INDUCED = 1.0 / (math.pi * 0.8 * 7.6)
AC_FRACTION = 0.25  # a.c. at the quarter chord
# Controls as strip increments per radian (plain flaps of 25-30 % chord, thin-aerofoil
# effectiveness τ ≈ 0.5): elevator over the tail span, aileron over the outer 40 % of the
# wing (antisymmetric), rudder over the fin.
ELEVATOR = {"span": (0.05, 0.95), "dcl": 0.5 * TAIL_LIFT_SLOPE, "dcm": -0.4}
AILERON = {"span": (0.55, 0.95), "dcl": 0.45 * WING_LIFT_SLOPE, "dcm": -0.4}
RUDDER = {"span": (0.05, 0.90), "dcl": 0.5 * FIN_LIFT_SLOPE, "dcm": -0.4}
# Two turbofans of the class (about 15 kN at sea level) keep a third or less of their
# thrust at 7620 m and M 0.8; 3.6 kN each at full throttle there (with the fuselage drag
# left out) trims at the paper's 76.4 %.
MAX_THRUST = 3522.7  # N per engine at the flight condition

# The five calibrated numbers with their nominal (starting) values. The calibration gives
# 355 kg per wing, 735 kg in the centre box (about 0.9 m³, what a 1.6 m wide, 1.6 m long,
# 0.4 m deep box holds), 239 kg in the nose bay, the engine c.g. 0.83 m above the axis
# (just above the 0.71 m crown line there: high-set pylons) and the wing root r.a 0.79 m
# below it.
NOMINAL = {
    "wing_fuel": 350.0,  # kg per wing (integral tanks over the inner 70 % of the span)
    "centre_fuel": 700.0,  # kg in the wing centre box under the cabin floor
    "systems_fore": 200.0,  # kg, nose bay: avionics racks, weather radar, nose baggage
    "engine_z": -0.70,  # m, engine c.g. height (z down)
    "wing_z": 0.70,  # m, wing root height (z down)
}
# Plausible ranges: the script stops if the calibration leaves them.
BOUNDS = {
    "wing_fuel": (100.0, 900.0),
    "centre_fuel": (0.0, 1000.0),
    "systems_fore": (50.0, 350.0),
    "engine_z": (-0.95, -0.30),
    "wing_z": (0.50, 0.85),
}


def frame(kind, axis, sweep=0.0, dihedral=0.0, incidence=0.0):
    """Span, aft and normal unit vectors in body axes: flexloads' own rule."""
    normal = "right" if kind == "vertical_tail" else "up"
    axes = frame_axes(kind, axis, normal, sweep, dihedral, incidence)
    return axes.span, axes.aft, axes.normal


@dataclass
class Beam:
    """One component: its placement and its section columns (arrays, one entry per section)."""

    name: str
    kind: str
    parent: str | None
    parent_station: float
    origin: tuple[float, float, float]
    axis: str
    length: float
    sweep: float = 0.0
    dihedral: float = 0.0
    incidence: float = 0.0
    columns: dict = field(default_factory=dict)
    strips: dict | None = None

    @property
    def axes(self):
        return frame(self.kind, self.axis, self.sweep, self.dihedral, self.incidence)

    def point(self, station, aft=0.0, normal=0.0):
        """Body-axes position of a point at `station` with chordwise and normal offsets."""
        span, a, n = self.axes
        return np.array(self.origin) + station * span + aft * a + normal * n

    def mirrored(self, name):
        """The left-hand twin of a right-hand beam: the same numbers, y negated."""
        x, y, z = self.origin
        return Beam(
            name,
            self.kind,
            self.parent,
            self.parent_station,
            (x, -y, z),
            "left",
            self.length,
            self.sweep,
            self.dihedral,
            self.incidence,
            dict(self.columns),
            None if self.strips is None else dict(self.strips),
        )


@dataclass
class PointMass:
    name: str
    mass: float
    position: np.ndarray
    component: str | None
    station: float
    inertia: tuple[float, float, float] = (0.0, 0.0, 0.0)


def strips(length):
    """Section stations at the middle of N_SECTIONS equal strips, and the strip length."""
    h = length / N_SECTIONS
    return (np.arange(N_SECTIONS) + 0.5) * h, h


def fuselage_radius(x):
    """Fuselage radius (m) at body-axes x (m): elliptic-ish nose cone, conical tail cone."""
    from_nose = FORE_LENGTH - x
    behind = -x - TAIL_CONE_START
    r = np.full_like(x, RADIUS)
    nose = from_nose < NOSE_CONE
    r[nose] = RADIUS * (1.0 - (1.0 - from_nose[nose] / NOSE_CONE) ** 2) ** 0.45
    cone = behind > 0.0
    r[cone] = RADIUS - (RADIUS - TAIL_TIP_RADIUS) * behind[cone] / (AFT_LENGTH - TAIL_CONE_START)
    return np.maximum(r, 0.15)


def spread(x, h, per_metre, x_from, x_to):
    """Mass of each strip (centres x, length h) from per_metre kg/m spread over [x_to, x_from]."""
    lo, hi = min(x_from, x_to), max(x_from, x_to)
    return per_metre * np.clip(np.minimum(x + h / 2, hi) - np.maximum(x - h / 2, lo), 0.0, None)


def fuselage(name, axis, length, shell_per_radius):
    """A fuselage beam.

    - Shell mass per unit length ∝ radius (its perimeter); the centre-section structure and
      the cabin furnishings spread over their stretches, below the axis (cg_offset_normal).
    - Rotary inertias of a thin shell, m r² about the axis and m r²/2 + m h²/12 across it
      (h the strip length), applied to the whole section mass.
    - Bending and torsion stiffness ∝ r^2.5: a shell's r³·t with the equivalent skin-
      stringer thickness growing as r^-0.5 toward the nose and tail cones (cut-outs, local
      loads), never below 4 % of the full section's.
    """
    r, h = strips(length)
    x = r if axis == "forward" else -r
    radius = fuselage_radius(x)
    shell = shell_per_radius * radius * h
    centre = spread(x, h, CENTRE_SECTION / (CENTRE[0] - CENTRE[1]), *CENTRE)
    cabin = spread(x, h, FURNISHINGS / (CABIN[0] - CABIN[1]), *CABIN)
    mass = shell + centre + cabin
    stiff = np.maximum((radius / RADIUS) ** 2.5, 0.04)
    bending = AFT_FUSELAGE_BENDING_FACTOR * stiff if axis == "aft" else stiff
    columns = {
        "station": r,
        "mass": mass,
        "cg_offset_normal": (-0.45 * centre - 0.15 * cabin) / mass,
        "inertia_span": mass * radius**2,
        "inertia_chord": mass * (0.5 * radius**2 + h**2 / 12.0),
        "inertia_normal": mass * (0.5 * radius**2 + h**2 / 12.0),
        "EI": FUSELAGE_EI * bending,
        "EI_lateral": FUSELAGE_EI_LATERAL * bending,
        "GJ": FUSELAGE_GJ * stiff,
    }
    return Beam(name, "fuselage", None, 0.0, (0.0, 0.0, 0.0), axis, length, columns=columns)


def surface(
    name,
    kind,
    root,
    axis,
    reach,
    angles,
    planform,
    structure_mass,
    cg_fraction,
    stiffness,
    exponent=3.0,
    fuel=0.0,
    aero=None,
):
    """A right-hand (or vertical) lifting surface with its r.a on the 40 % chord line.

    `reach` is how far the r.a reaches along its unswept axis direction (for a wing, the y
    of the tip minus that of the root); `angles` (sweep, dihedral, incidence) in degrees;
    `planform` (root chord, taper, (t/c root, t/c tip)); `stiffness` (EI, GJ) at the root.
    Local streamwise chord c tapers linearly along the span; chordwise offsets are measured
    normal to the r.a, along c_n = c·cos(sweep).

    - Structure mass per strip ∝ c² (the box material grows inboard with the bending
      moment), its c.g. at `cg_fraction` (root, tip) of the chord, linear along the span.
    - Fuel per strip ∝ c²·(t/c) (the tank section between the spars) over the inner
      FUEL_SPAN of the r.a, its c.g. at 40 % chord, on the r.a.
    - inertia_span (pitch of the section about its c.g.): m (0.25 c_n)² for the structure,
      m (0.15 c_n)² for the fuel; inertia_chord m (h²/12 + (0.05 c)²); inertia_normal
      their sum (a lamina).
    - EI and GJ ∝ c^exponent (t/c)²: exponent 3 is a box of width ∝ c and depth ∝ t
      with skins of one thickness; a lower one, outboard skins at minimum gauge, thicker
      than the bending moment there needs.
    """
    sweep = angles[0]
    root_chord, taper, tc = planform
    length = reach / float(frame(kind, axis, *angles)[0] @ frame(kind, axis)[0])
    r, h = strips(length)
    eta = r / length
    chord = root_chord * (1.0 - (1.0 - taper) * eta)
    chord_n = chord * math.cos(math.radians(sweep))
    thickness = tc[0] + (tc[1] - tc[0]) * eta
    structure = structure_mass * chord**2 / np.sum(chord**2)
    tank = np.where(eta < FUEL_SPAN, chord**2 * thickness, 0.0)
    fuel_mass = fuel * tank / tank.sum()
    mass = structure + fuel_mass
    fraction = cg_fraction[0] + (cg_fraction[1] - cg_fraction[0]) * eta
    inertia_span = structure * (0.25 * chord_n) ** 2 + fuel_mass * (0.15 * chord_n) ** 2
    inertia_chord = mass * (h**2 / 12.0 + (0.05 * chord) ** 2)
    shape = (chord / root_chord) ** exponent * (thickness / tc[0]) ** 2
    columns = {
        "station": r,
        "mass": mass,
        "cg_offset": structure * (fraction - RA_CHORD_FRACTION) * chord_n / mass,
        "inertia_span": inertia_span,
        "inertia_chord": inertia_chord,
        "inertia_normal": inertia_span + inertia_chord,
        "EI": stiffness[0] * shape,
        "GJ": stiffness[1] * shape,
    }
    strips_ = None
    if aero is not None:
        strips_ = {
            "station": r,
            "chord": chord_n,
            "ac_offset": (AC_FRACTION - RA_CHORD_FRACTION) * chord_n,
            **aero,
        }
    return Beam(name, kind, "aft_fuselage", -root[0], root, axis, length, *angles, columns, strips_)


def build(values):
    """The seven beams and the point masses, for the calibrated `values` (see NOMINAL)."""
    # Shell mass per metre ∝ radius over both fuselage beams together.
    girth = sum(
        fuselage_radius(sign * strips(length)[0]).sum() * strips(length)[1]
        for sign, length in ((1.0, FORE_LENGTH), (-1.0, AFT_LENGTH))
    )
    shell = (FUSELAGE_STRUCTURE - CENTRE_SECTION) / girth
    fore = fuselage("fore_fuselage", "forward", FORE_LENGTH, shell)
    aft = fuselage("aft_fuselage", "aft", AFT_LENGTH, shell)
    wing_root = (*WING_ROOT_XY, values["wing_z"])
    wing = surface(
        "right_wing",
        "wing",
        wing_root,
        "right",
        WING_SEMISPAN - WING_ROOT_XY[1],
        (WING_SWEEP, WING_DIHEDRAL, WING_INCIDENCE),
        (WING_ROOT_CHORD, WING_TAPER, WING_TC),
        WING_STRUCTURE,
        (0.45, 0.41),  # c.g. of the tip section close to the r.a (paper, Fig. 6)
        (WING_EI, WING_GJ),
        exponent=WING_TAPER_EXPONENT,
        fuel=values["wing_fuel"],
        aero={
            "lift_slope": WING_LIFT_SLOPE,
            "cl0": WING_CL0,
            "cm_ac": WING_CM_AC,
            "cd0": CD0,
            "cd_induced": WING_INDUCED,
        },
    )
    tail = surface(
        "right_tail",
        "horizontal_tail",
        TAIL_ROOT,
        "right",
        TAIL_SEMISPAN - TAIL_ROOT[1],
        (TAIL_SWEEP, TAIL_DIHEDRAL, TAIL_INCIDENCE),
        (TAIL_ROOT_CHORD, TAIL_TAPER, TAIL_TC),
        TAIL_STRUCTURE,
        # Tip c.g. more than 30 mm aft of the r.a (elevator, balance weights aft).
        (0.46, 0.47),
        (TAIL_EI, TAIL_GJ),
        aero={"lift_slope": TAIL_LIFT_SLOPE, "cl0": TAIL_CL0, "cd0": CD0},
    )
    fin = surface(
        "fin",
        "vertical_tail",
        FIN_ROOT,
        "up",
        FIN_LENGTH * math.cos(math.radians(FIN_SWEEP)),
        (FIN_SWEEP, 0.0, 0.0),
        (FIN_ROOT_CHORD, FIN_TAPER, FIN_TC),
        FIN_STRUCTURE,
        (0.44, 0.43),  # rudder aft
        (FIN_EI, FIN_GJ),
        aero={"lift_slope": FIN_LIFT_SLOPE, "cd0": CD0},
    )
    beams = [
        fore,
        aft,
        wing,
        wing.mirrored("left_wing"),
        tail,
        tail.mirrored("left_tail"),
        fin,
    ]

    def carried(name, mass, x, z, inertia=(0.0, 0.0, 0.0)):
        # On the fuselage axis at x, carried by the fuselage section there.
        beam = "fore_fuselage" if x > 0.0 else "aft_fuselage"
        return PointMass(name, mass, np.array([x, 0.0, z]), beam, abs(x), inertia)

    payload = (PAYLOAD / 3.0,) * 3
    points = [
        carried("nose_avionics", values["systems_fore"], 4.6, 0.10, (10.0, 15.0, 15.0)),
        carried("nose_gear", NOSE_GEAR, 4.1, 0.45),
        carried("cockpit", COCKPIT, 3.3, 0.10, (20.0, 15.0, 20.0)),
        carried("crew", CREW, 2.9, 0.05, (20.0, 10.0, 15.0)),
        *(
            carried(f"passengers_{i + 1}", m, x, -0.05, (0.15 * m, 0.05 * m, 0.15 * m))
            for i, (m, x) in enumerate(zip(payload, PAYLOAD_X, strict=True))
        ),
        carried("baggage", BAGGAGE, -3.2, 0.20, (5.0, 5.0, 5.0)),
        # Fuel in the wing centre box, at the wing's r.a, between the fuselage sides.
        carried("centre_tank_fuel", values["centre_fuel"], WING_ROOT_XY[0], values["wing_z"]),
        carried("tail_cone_systems", SYSTEMS_AFT, -7.0, -0.05, (15.0, 25.0, 25.0)),
    ]
    # Main gear retracted: 1.0 m out along the wing r.a, trunnion behind the rear spar
    # (0.30 c aft of the r.a), wheel 0.35 m below the wing plane.
    gear_station = 1.0
    gear_chord = WING_ROOT_CHORD * (1.0 - (1.0 - WING_TAPER) * gear_station / wing.length)
    gear = wing.point(gear_station, aft=0.30 * gear_chord, normal=-0.35)
    for side, sign in (("right", 1.0), ("left", -1.0)):
        points.append(
            PointMass(
                f"{side}_main_gear",
                MAIN_GEAR,
                gear * np.array([1.0, sign, 1.0]),
                f"{side}_wing",
                gear_station,
            )
        )
    for side, sign in (("right", 1.0), ("left", -1.0)):
        position = np.array([ENGINE_X, sign * ENGINE_Y, values["engine_z"]])
        points.append(
            PointMass(
                f"{side}_engine", ENGINE_MASS, position, "aft_fuselage", -ENGINE_X, ENGINE_INERTIA
            )
        )
    return beams, points


# --- Mass properties and calibration -------------------------------------------------------
def summary(values):
    """Mass properties of the model file these `values` write, by `flexloads mass`'s rule."""
    beams, points = build(values)
    aircraft = parse_model(model_data(beams, points))
    props = mass_properties(build_structure(aircraft).M0)
    return {"mass": props.mass, **props.moments, "cg": props.cg}


def calibrate():
    """Newton's method on the five calibrated numbers, relative residuals, FD Jacobian."""
    names = list(NOMINAL)
    steps = np.array([1.0, 1.0, 1.0, 0.01, 0.01])

    def residual(u):
        got = summary(dict(zip(names, u, strict=True)))
        return np.array([got[k] / TARGET[k] - 1.0 for k in TARGET])

    u = np.array([NOMINAL[k] for k in names])
    for _ in range(50):
        f = residual(u)
        # The file holds 6 significant digits: the residual cannot fall much below 1e-6.
        if np.max(np.abs(f)) < 2e-6:
            break
        jac = np.column_stack(
            [(residual(u + s * e) - f) / s for s, e in zip(steps, np.eye(5), strict=True)]
        )
        u = u - 0.8 * np.linalg.solve(jac, f)
    else:
        raise RuntimeError(f"calibration did not converge: residuals {f}")
    values = dict(zip(names, u, strict=True))
    for k, (lo, hi) in BOUNDS.items():
        if not lo <= values[k] <= hi:
            raise RuntimeError(f"calibrated {k} = {values[k]:.4g} outside [{lo}, {hi}]")
    return values


# --- The model file --------------------------------------------------------------------------
def number(v):
    """`v` at 6 significant digits: the precision the model file carries (no −0.0)."""
    return float(f"{float(v):.6g}") + 0.0


def vector(values):
    return [number(v) for v in values]


def budget(values):
    """The mass budget by group (kg), with the calibrated numbers in."""
    systems = values["systems_fore"] + COCKPIT + FURNISHINGS + SYSTEMS_AFT
    groups = {
        "wing structure": 2 * WING_STRUCTURE,
        "horizontal tail structure": 2 * TAIL_STRUCTURE,
        "fin structure": FIN_STRUCTURE,
        "fuselage structure": FUSELAGE_STRUCTURE,
        "landing gear": 2 * MAIN_GEAR + NOSE_GEAR,
        "engines, nacelles, pylons": 2 * ENGINE_MASS,
        "systems and equipment": systems,
        "crew": CREW,
        "payload and baggage": PAYLOAD + BAGGAGE,
        "fuel (wings + centre box)": 2 * values["wing_fuel"] + values["centre_fuel"],
    }
    return {**groups, "total": sum(groups.values())}


def model_data(beams, points):
    """The model as the nested tables of a model file (docs/model-file.md)."""
    data = {
        "name": "twinjet",
        "description": "Twin-jet business aircraft of the reference paper, reconstructed",
        "shape_functions": {"bending": 2, "torsion": 2},
        # 1 % of critical in every elastic aircraft shape function (the header says why).
        "damping": {"kind": "modal", "ratio": 0.01},
        "components": [],
        "controls": [],
        "engines": [],
        "point_masses": [],
    }
    for b in beams:
        component = {"name": b.name, "kind": b.kind}
        if b.parent is not None:
            component |= {"parent": b.parent, "parent_station": number(b.parent_station)}
        component |= {"origin": vector(b.origin), "axis": b.axis}
        angles = {"sweep_deg": b.sweep, "dihedral_deg": b.dihedral, "incidence_deg": b.incidence}
        component |= {key: number(v) for key, v in angles.items() if v}
        component["length"] = number(b.length)
        component["sections"] = {key: vector(v) for key, v in b.columns.items()}
        if b.kind != "fuselage":
            component["sections"]["ea_offset"] = 0.0  # the study of Table 2 varies it
        if b.strips is not None:
            component["strips"] = {
                key: number(v) if np.ndim(v) == 0 else vector(v) for key, v in b.strips.items()
            }
        data["components"].append(component)
    lengths = {b.name: b.length for b in beams}
    for name, spec, surfaces in (
        ("elevator", ELEVATOR, (("right_tail", 1), ("left_tail", 1))),
        ("aileron", AILERON, (("right_wing", 1), ("left_wing", -1))),
        ("rudder", RUDDER, (("fin", 1),)),
    ):
        surfaces_ = [
            {"component": c, "stations": vector(f * lengths[c] for f in spec["span"]),
             "dcl": number(spec["dcl"]), "dcm": number(spec["dcm"]), "sign": number(sign)}
            for c, sign in surfaces
        ]  # fmt: skip
        data["controls"].append({"name": name, "surfaces": surfaces_})
    for p in points:
        if p.name.endswith("_engine"):
            data["engines"].append({
                "name": p.name, "position": vector(p.position), "direction": [1.0, 0.0, 0.0],
                "max_thrust": number(MAX_THRUST), "component": p.component,
                "station": number(p.station),
            })  # fmt: skip
    for p in points:
        point = {"name": p.name, "mass": number(p.mass), "position": vector(p.position)}
        if p.component is not None:
            point |= {"component": p.component, "station": number(p.station)}
        if any(p.inertia):
            point["inertia"] = vector(p.inertia)
        data["point_masses"].append(point)
    return data


def header(values, props):
    """The comment at the top of the file: what it is, how it was made, what it matches."""
    out = [
        "The twin-jet business aircraft of the reference paper (Sec. IV, Tables 1 and 3),",
        "reconstructed as a flexloads model: UNTUNED.",
        "",
        "GENERATED by examples/twinjet/make_untuned.py: do not edit by hand, edit the script",
        "and run `python examples/twinjet/make_untuned.py` from the repository root.",
        "The shipped model is produced from this file by `flexloads tune`, which adjusts the",
        "stiffness to the frequencies of the paper's Table 3.",
        "",
        "Body axes: x forward, y starboard, z down, origin O_f at the fore/aft fuselage",
        "juncture. SI units (docs/model-file.md): stations m, mass kg per section, offsets m",
        "(cg_offset aft of the r.a, cg_offset_normal along the normal), inertias kg·m²,",
        "EI, EI_lateral and GJ N·m²; ea_offset = 0 (e.a on the r.a; the study of Table 2",
        "varies it).",
        "",
        "Structural damping: 1 % of critical in every elastic aircraft shape function, the",
        "lower end of the 1-2 % usual for a riveted metal airframe (the paper gives none).",
        "The lower end because less damping gives the larger gust response and the lower",
        'flutter speed. Set kind = "none" for the undamped structure.',
        "",
        "Mass properties (flexloads mass) against the paper's Table 1:",
    ]
    for key in ("mass", "Ixx", "Iyy", "Izz", "Ixy", "Ixz"):
        target = {**TARGET, "Ixy": 0.8072, "Ixz": -4241.35}[key]
        unit = "kg" if key == "mass" else "kg·m²"
        out.append(f"  {key:<4} {props[key] + 0.0:12.2f} {unit:<5} (Table 1: {target})")
    out += [
        "Ixz = Σ m (x − x_cg)(z − z_cg) with z down: positive for this rear-engined aircraft;",
        "the paper's value has the same magnitude and the opposite sign convention.",
        "Ixy = 0: the model is an exact mirror image left/right.",
        f"Calibrated: wing fuel {values['wing_fuel']:.1f} kg per wing, centre-box fuel "
        f"{values['centre_fuel']:.1f} kg,",
        f"nose avionics {values['systems_fore']:.1f} kg, engine c.g. z = "
        f"{values['engine_z']:.3f} m, wing root z = {values['wing_z']:.3f} m.",
        "Mass budget (kg):",
        *(f"  {k:<27} {v:8.1f}" for k, v in budget(values).items()),
    ]
    return "\n".join(out)


def main(output: Path = OUTPUT) -> None:
    """Write the untuned model to `output` (default: beside this script) and report it."""
    values = calibrate()
    beams, points = build(values)
    props = summary(values)
    text = model_to_toml(parse_model(model_data(beams, points)), header(values, props))
    output.write_text(text, encoding="utf-8")
    print(f"wrote {output}")
    for key in TARGET:
        print(f"  {key:<4} {props[key]:12.3f}  target {TARGET[key]}")
    print("  c.g. " + ", ".join(f"{v:.4f}" for v in props["cg"]) + " m")
    print("  calibrated " + ", ".join(f"{k} = {v:.4g}" for k, v in values.items()))
    for k, v in budget(values).items():
        print(f"  {k:<27} {v:8.1f} kg")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else OUTPUT)
