"""Beams discretized for assembly: stations, quadrature weights, shape functions and the
small elastic motion of any section, attachment motion of the parent included.

Kinematics (docs/theory.md, paper Eqs. (3)-(9)): the elastic axis of a beam bends by
u = φ_u q_u along its normal (and, on a fuselage, by u_l = φ_u q_l laterally) and the
section twists by ψ = φ_ψ q_ψ about the e.a. The section is rigid, so its rotation is
θ = ψ·e_twist + u'·e_bend (+ u_l'·e_lat), the slope being that of the e.a. Paper
Eqs. (6)-(7) use the r.a slope z' = u' + y ψ' for the attachment rotation; the two agree
for y = 0 (the paper's fuselage) and only the e.a slope keeps the physics independent of
where the r.a is drawn (docs/theory.md). A child beam's root moves rigidly with the
parent section at its attachment station.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexloads.model.schema import Aircraft, Component
from flexloads.structure.geometry import Axes, component_axes, tree_order
from flexloads.structure.shapes import bending_shapes, torsion_shapes


def skew(v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Skew-symmetric cross-product matrices, ṽ·w = v × w.

    Parameters
    ----------
    v : ndarray, shape (..., 3)
        Vectors.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Their cross-product matrices.
    """
    v = np.asarray(v)
    out = np.zeros((*v.shape[:-1], 3, 3), dtype=np.result_type(v, float))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


@dataclass(frozen=True)
class BeamDofs:
    """Where a beam's elastic coordinates sit in the elastic vector q.

    Attributes
    ----------
    bending : slice
        Bending along the normal.
    lateral : slice or None
        Lateral bending (fuselage beams only).
    torsion : slice
        Torsion about the elastic axis.
    """

    bending: slice
    lateral: slice | None
    torsion: slice


@dataclass(frozen=True)
class Beam:
    """One component ready for assembly (all arrays read-only by convention).

    Attributes
    ----------
    component : Component
        The model component.
    axes : Axes
        Its frame in body axes.
    origin : ndarray, shape (3,)
        Root of the r.a in body axes (m).
    station : ndarray, shape (n,)
        Section stations (m).
    weight : ndarray, shape (n,)
        Quadrature weight of each section: the length of r.a it stands for (m).
    dofs : BeamDofs
        Its coordinates in q.
    n_elastic : int
        Length of the aircraft's elastic vector q.
    root_translation, root_rotation : ndarray, shape (3, n_elastic)
        Motion of the root O_i with the parent section, δ = T q, θ = R q.
    """

    component: Component
    axes: Axes
    origin: NDArray[np.float64]
    station: NDArray[np.float64]
    weight: NDArray[np.float64]
    dofs: BeamDofs
    n_elastic: int
    root_translation: NDArray[np.float64]
    root_rotation: NDArray[np.float64]

    @property
    def name(self) -> str:
        """Component name."""
        return self.component.name

    def column(self, name: str) -> NDArray[np.float64]:
        """A section column as an array, one entry per section.

        Parameters
        ----------
        name : str
            Column of the section table.

        Returns
        -------
        ndarray, shape (n,)
            Values in the documented units.
        """
        return np.asarray(self.component.sections.column(name), dtype=float)

    def shapes(
        self, station: NDArray[np.float64] | None = None
    ) -> dict[str, tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]]:
        """Shape functions and their physical derivatives along the r.a.

        Parameters
        ----------
        station : ndarray, shape (m,), optional
            Stations (m); default: the section stations.

        Returns
        -------
        dict
            ``"bending"`` and ``"torsion"``: (φ, dφ/dr, d²φ/dr²), each of shape
            (m, count), in 1, 1/m and 1/m².
        """
        r = self.station if station is None else np.asarray(station, dtype=float)
        length = self.component.length
        xi = r / length
        nb = self.dofs.bending.stop - self.dofs.bending.start
        nt = self.dofs.torsion.stop - self.dofs.torsion.start
        b, db, ddb = bending_shapes(xi, nb)
        t, dt, ddt = torsion_shapes(xi, nt)
        return {
            "bending": (b, db / length, ddb / length**2),
            "torsion": (t, dt / length, ddt / length**2),
        }

    def elastic_axis_point(self, station: NDArray[np.float64]) -> NDArray[np.float64]:
        """Undeformed position of the e.a at the given stations, body axes (m).

        The e.a offsets are interpolated linearly between sections.

        Parameters
        ----------
        station : ndarray, shape (m,)
            Stations (m).

        Returns
        -------
        ndarray, shape (m, 3)
            Positions.
        """
        r = np.asarray(station, dtype=float)
        y = np.interp(r, self.station, self.column("ea_offset"))
        y_n = np.interp(r, self.station, self.column("ea_offset_normal"))
        a = self.axes
        return self.origin + r[:, None] * a.span + y[:, None] * a.aft + y_n[:, None] * a.normal

    def section_motion(
        self, station: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Small elastic motion of the rigid sections at the given stations.

        Parameters
        ----------
        station : ndarray, shape (m,)
            Stations (m).

        Returns
        -------
        translation : ndarray, shape (m, 3, n_elastic)
            Displacement of the e.a point per unit q, body axes (m).
        rotation : ndarray, shape (m, 3, n_elastic)
            Rotation of the section per unit q, body axes (rad).
        ea_point : ndarray, shape (m, 3)
            Undeformed e.a point, body axes (m).
        """
        r = np.asarray(station, dtype=float)
        shapes = self.shapes(r)
        a = self.axes
        ea_point = self.elastic_axis_point(r)
        # The root motion carried rigidly to the e.a point: δ = δ_0 + θ_0 × (p − O_i).
        arm = skew(ea_point - self.origin)
        translation = self.root_translation[None] - arm @ self.root_rotation[None]
        rotation = np.repeat(self.root_rotation[None], len(r), axis=0)
        phi_u, dphi_u, _ = shapes["bending"]
        phi_t, _, _ = shapes["torsion"]
        d = self.dofs
        translation[:, :, d.bending] += a.normal[None, :, None] * phi_u[:, None, :]
        rotation[:, :, d.bending] += a.bending_rotation[None, :, None] * dphi_u[:, None, :]
        rotation[:, :, d.torsion] += a.twist[None, :, None] * phi_t[:, None, :]
        if d.lateral is not None:
            translation[:, :, d.lateral] += a.aft[None, :, None] * phi_u[:, None, :]
            rotation[:, :, d.lateral] += (
                a.lateral_bending_rotation[None, :, None] * dphi_u[:, None, :]
            )
        return translation, rotation, ea_point

    def deflection_and_twist(
        self, q: NDArray[np.float64], station: NDArray[np.float64] | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Deflection of the r.a along the normal and twist of the sections, parent's included.

        Parameters
        ----------
        q : ndarray, shape (n_elastic,)
            Elastic coordinates.
        station : ndarray, shape (m,), optional
            Stations (m); default the section stations.

        Returns
        -------
        deflection : ndarray, shape (m,)
            Displacement of the r.a point along the undeformed normal, positive up (m).
        twist : ndarray, shape (m,)
            Section rotation about the twist axis, positive nose up (rad).
        """
        deflection, twist = self.deflection_and_twist_maps(station)
        return deflection @ q, twist @ q

    def deflection_and_twist_maps(
        self, station: NDArray[np.float64] | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The linear maps of `deflection_and_twist`: deflection = U q, twist = T q.

        Parameters
        ----------
        station : ndarray, shape (m,), optional
            Stations (m); default the section stations.

        Returns
        -------
        U : ndarray, shape (m, n_elastic)
            Deflection of the r.a along the undeformed normal per unit q (m).
        T : ndarray, shape (m, n_elastic)
            Section twist about the twist axis per unit q (rad).
        """
        r = self.station if station is None else np.asarray(station, dtype=float)
        ra_point = self.origin + r[:, None] * self.axes.span
        translation, rotation = self.point_motion(r, ra_point)
        normal = np.einsum("mkn,k->mn", translation, self.axes.normal)
        return normal, np.einsum("mkn,k->mn", rotation, self.axes.twist)

    def point_motion(
        self, station: NDArray[np.float64], point: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Small motion of points rigidly carried by the sections at `station`.

        Parameters
        ----------
        station : ndarray, shape (m,)
            Station of the carrying section (m).
        point : ndarray, shape (m, 3)
            Undeformed positions of the points, body axes (m).

        Returns
        -------
        translation, rotation : ndarray, shape (m, 3, n_elastic)
            Φ and Θ of the points: δ = Φ q (m), θ = Θ q (rad).
        """
        translation, rotation, ea_point = self.section_motion(station)
        return translation - skew(np.asarray(point) - ea_point) @ rotation, rotation


def quadrature_weights(station: NDArray[np.float64], length: float) -> NDArray[np.float64]:
    """Length of r.a each section stands for: from midpoint to midpoint, root and tip closing.

    Parameters
    ----------
    station : ndarray, shape (n,)
        Increasing stations in [0, length] (m).
    length : float
        Beam length (m).

    Returns
    -------
    ndarray, shape (n,)
        Weights summing to `length` (m).
    """
    r = np.asarray(station, dtype=float)
    bounds = np.concatenate([[0.0], 0.5 * (r[1:] + r[:-1]), [length]])
    return np.diff(bounds)


def discretize(aircraft: Aircraft) -> tuple[Beam, ...]:
    """Every component as a `Beam`, in tree order, with its place in q.

    Parameters
    ----------
    aircraft : Aircraft
        A validated model.

    Returns
    -------
    tuple of Beam
        Parents before children; the elastic vector q is the beams' coordinates in this
        order, each beam's as [bending, lateral bending (fuselage), torsion].
    """
    order = tree_order(aircraft)
    layout: list[tuple[Component, BeamDofs]] = []
    start = 0
    for c in order:
        counts = aircraft.shape_function_counts(c)
        bending = slice(start, start + counts.bending)
        start = bending.stop
        lateral = None
        if c.kind == "fuselage":
            lateral = slice(start, start + counts.bending)
            start = lateral.stop
        torsion = slice(start, start + counts.torsion)
        start = torsion.stop
        layout.append((c, BeamDofs(bending=bending, lateral=lateral, torsion=torsion)))
    n_elastic = start

    beams: dict[str, Beam] = {}
    for c, dofs in layout:
        origin = np.array(c.origin)
        if c.parent is None:
            root_t = np.zeros((3, n_elastic))
            root_r = np.zeros((3, n_elastic))
        else:
            t, r = beams[c.parent].point_motion(np.array([c.parent_station]), origin[None])
            root_t, root_r = t[0], r[0]
        station = np.array(c.sections.station)
        beams[c.name] = Beam(
            component=c,
            axes=component_axes(c),
            origin=origin,
            station=station,
            weight=quadrature_weights(station, c.length),
            dofs=dofs,
            n_elastic=n_elastic,
            root_translation=root_t,
            root_rotation=root_r,
        )
    return tuple(beams[c.name] for c in order)
