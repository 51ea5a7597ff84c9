"""Component frames in body axes and the order of the component tree.

Body axes O_f: x forward, y starboard, z down. Each component carries three unit
vectors in body axes: ``span`` along its r.a (root to tip), ``aft`` the chordwise
direction in which offsets are positive (aft on a lifting surface, starboard on a
fuselage beam), and ``normal`` the direction of positive bending (up on a wing). The
triad is right-handed on one side of the aircraft and left-handed on the other; that is
what makes the same sign rules hold on a left and a right wing (docs/theory.md, Axes).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexloads.model.schema import Aircraft, Component

_DIRECTION = {
    "forward": (1.0, 0.0, 0.0),
    "aft": (-1.0, 0.0, 0.0),
    "right": (0.0, 1.0, 0.0),
    "left": (0.0, -1.0, 0.0),
    "up": (0.0, 0.0, -1.0),
    "down": (0.0, 0.0, 1.0),
}


@dataclass(frozen=True)
class Axes:
    """Unit vectors of a component frame, in body axes.

    Attributes
    ----------
    span : ndarray, shape (3,)
        Along the r.a, root to tip.
    aft : ndarray, shape (3,)
        Chordwise, the direction of positive offsets.
    normal : ndarray, shape (3,)
        Positive bending deflection.
    """

    span: NDArray[np.float64]
    aft: NDArray[np.float64]
    normal: NDArray[np.float64]

    @property
    def twist(self) -> NDArray[np.float64]:
        """Rotation axis of positive (nose-up) twist: normal × aft, so the leading edge rises."""
        return np.cross(self.normal, self.aft)

    @property
    def bending_rotation(self) -> NDArray[np.float64]:
        """Rotation axis of a positive bending slope: span × normal, tip toward the normal."""
        return np.cross(self.span, self.normal)

    @property
    def lateral_bending_rotation(self) -> NDArray[np.float64]:
        """Rotation axis of a positive lateral bending slope: span × aft."""
        return np.cross(self.span, self.aft)


def component_axes(component: Component) -> Axes:
    """The frame of a component from its axis, normal, sweep, dihedral and incidence.

    Parameters
    ----------
    component : Component
        A validated component.

    Returns
    -------
    Axes
        The frame in body axes.
    """
    return frame_axes(
        component.kind,
        component.axis,
        component.normal_direction,
        component.sweep_deg,
        component.dihedral_deg,
        component.incidence_deg,
    )


def frame_axes(
    kind: str,
    axis: str,
    normal: str,
    sweep_deg: float = 0.0,
    dihedral_deg: float = 0.0,
    incidence_deg: float = 0.0,
) -> Axes:
    """A component frame from its directions and angles (the rule of `component_axes`).

    Sweep turns the r.a toward ``aft`` about the normal, dihedral then toward the
    normal, and incidence turns the section nose up about the r.a.

    Parameters
    ----------
    kind : str
        Component kind; a fuselage's chordwise axis is starboard.
    axis, normal : str
        Directions ("forward", "aft", "right", "left", "up", "down") of the r.a and the
        bending normal before the angles.
    sweep_deg, dihedral_deg, incidence_deg : float, optional
        Angles (deg).

    Returns
    -------
    Axes
        The frame in body axes.
    """
    span = np.array(_DIRECTION[axis])
    normal_vector = np.array(_DIRECTION[normal])
    if kind == "fuselage":
        aft = np.array(_DIRECTION["right"])
    else:
        aft = np.cross(span, normal_vector)
        if aft @ np.array(_DIRECTION["aft"]) < 0.0:
            aft = -aft
    if abs(aft @ span) > 1e-12 or abs(aft @ normal_vector) > 1e-12:
        # A fuselage laid along y or z: take the third direction, starboard-leaning.
        aft = np.cross(span, normal_vector)
    sweep, dihedral, incidence = np.radians([sweep_deg, dihedral_deg, incidence_deg])
    span, aft = (
        np.cos(sweep) * span + np.sin(sweep) * aft,
        -np.sin(sweep) * span + np.cos(sweep) * aft,
    )
    span, normal_vector = (
        np.cos(dihedral) * span + np.sin(dihedral) * normal_vector,
        -np.sin(dihedral) * span + np.cos(dihedral) * normal_vector,
    )
    aft, normal_vector = (
        np.cos(incidence) * aft - np.sin(incidence) * normal_vector,
        np.sin(incidence) * aft + np.cos(incidence) * normal_vector,
    )
    return Axes(span=span, aft=aft, normal=normal_vector)


def tree_order(aircraft: Aircraft) -> list[Component]:
    """Components ordered so that every parent comes before its children.

    Parameters
    ----------
    aircraft : Aircraft
        A validated model (its tree has no cycles).

    Returns
    -------
    list of Component
        Roots first, in file order, then their descendants.
    """
    placed: list[Component] = []
    names: set[str] = set()
    pending = list(aircraft.components)
    while pending:
        ready = [c for c in pending if c.parent is None or c.parent in names]
        for c in ready:
            placed.append(c)
            names.add(c.name)
        pending = [c for c in pending if c.name not in names]
    return placed


def descendants(aircraft: Aircraft, name: str) -> list[str]:
    """A component and every component attached to it, directly or not.

    Parameters
    ----------
    aircraft : Aircraft
        A validated model.
    name : str
        Name of the component.

    Returns
    -------
    list of str
        `name` first, then its descendants in tree order.
    """
    keep = {name}
    for c in tree_order(aircraft):
        if c.parent in keep:
            keep.add(c.name)
    return [c.name for c in tree_order(aircraft) if c.name in keep]
