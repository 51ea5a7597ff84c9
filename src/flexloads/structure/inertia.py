"""Mass nodes and the mass matrix M(q) of Eq. (1).

Each section is a node at its c.g. and each point mass a node of its own. With
V = [V_f, Ω_f, s] the node velocity in body axes is
v_n = V_f + Ω_f × (r_n + Φ_n q) + Φ_n s and its angular velocity ω_n = Ω_f + Θ_n s
(docs/theory.md), so T = ½ Σ m_n v_n·v_n + ω_nᵀ J_n ω_n = ½ Vᵀ M(q) V with
M(q) = Σ m_n A_nᵀ A_n + B_nᵀ J_n B_n, A_n = [I, −(r_n + Φ_n q)~, Φ_n], B_n = [0, I, Θ_n].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexloads.model.schema import Aircraft
from flexloads.structure.beams import Beam, skew


@dataclass(frozen=True)
class Nodes:
    """Lumped masses of the aircraft with their kinematics.

    Attributes
    ----------
    position : ndarray, shape (N, 3)
        Undeformed c.g. of each node, body axes (m).
    mass : ndarray, shape (N,)
        Mass (kg).
    inertia : ndarray, shape (N, 3, 3)
        Rotary inertia about the node's c.g., body axes (kg·m²).
    Phi : ndarray, shape (N, 3, n_elastic)
        Elastic displacement per unit q, δ_n = Φ_n q (m).
    Theta : ndarray, shape (N, 3, n_elastic)
        Elastic rotation per unit q, θ_n = Θ_n q (rad).
    component : tuple of str
        Component of each node ("" for a point mass carried by the body axes).
    station : ndarray, shape (N,)
        Station of the carrying section (m).
    label : tuple of str
        "section" or the point mass's name.
    """

    position: NDArray[np.float64]
    mass: NDArray[np.float64]
    inertia: NDArray[np.float64]
    Phi: NDArray[np.float64]
    Theta: NDArray[np.float64]
    component: tuple[str, ...]
    station: NDArray[np.float64]
    label: tuple[str, ...]


def _local_inertia(beam: Beam) -> NDArray[np.float64]:
    # Section inertias are given about span, chord and normal axes through the c.g.
    a = beam.axes
    frame = np.stack([a.span, a.aft, a.normal])  # rows: local axes in body coordinates
    diagonal = np.stack(
        [beam.column("inertia_span"), beam.column("inertia_chord"), beam.column("inertia_normal")],
        axis=1,
    )
    return np.einsum("ia,ni,ib->nab", frame, diagonal, frame)


def build_nodes(aircraft: Aircraft, beams: tuple[Beam, ...]) -> Nodes:
    """The mass nodes of every section and point mass.

    Parameters
    ----------
    aircraft : Aircraft
        The validated model.
    beams : tuple of Beam
        Its discretized beams (`flexloads.structure.beams.discretize`).

    Returns
    -------
    Nodes
        All nodes, the sections of each beam in order, then the point masses.
    """
    by_name = {b.name: b for b in beams}
    n_elastic = beams[0].n_elastic
    parts = []
    for b in beams:
        a = b.axes
        cg = (
            b.origin
            + b.station[:, None] * a.span
            + b.column("cg_offset")[:, None] * a.aft
            + b.column("cg_offset_normal")[:, None] * a.normal
        )
        Phi, Theta = b.point_motion(b.station, cg)
        n = len(b.station)
        parts.append(
            (
                cg,
                b.column("mass"),
                _local_inertia(b),
                Phi,
                Theta,
                (b.name,) * n,
                b.station,
                ("section",) * n,
            )
        )
    for p in aircraft.point_masses:
        position = np.array(p.position)[None]
        if p.component is None:
            Phi = np.zeros((1, 3, n_elastic))
            Theta = np.zeros((1, 3, n_elastic))
        else:
            Phi, Theta = by_name[p.component].point_motion(np.array([p.station]), position)
        parts.append(
            (
                position,
                np.array([p.mass]),
                np.diag(p.inertia)[None],
                Phi,
                Theta,
                (p.component or "",),
                np.array([p.station]),
                (p.name,),
            )
        )
    columns = list(zip(*parts, strict=True))
    return Nodes(
        position=np.concatenate(columns[0]),
        mass=np.concatenate(columns[1]),
        inertia=np.concatenate(columns[2]),
        Phi=np.concatenate(columns[3]),
        Theta=np.concatenate(columns[4]),
        component=sum(columns[5], ()),
        station=np.concatenate(columns[6]),
        label=sum(columns[7], ()),
    )


def mass_matrix(nodes: Nodes, q: ArrayLike | None = None) -> NDArray[np.float64]:
    """The mass matrix M(q) of the generalized velocities V = [V_f, Ω_f, s] (Eq. (1)).

    Parameters
    ----------
    nodes : Nodes
        The mass nodes.
    q : array_like, shape (n_elastic,), optional
        Elastic coordinates; default zero, which gives M(0).

    Returns
    -------
    ndarray, shape (6 + n_elastic, 6 + n_elastic)
        Symmetric mass matrix (kg, kg·m, kg·m² blocks).
    """
    N, _, n_e = nodes.Phi.shape
    position = nodes.position
    if q is not None:
        # q may be complex (complex-step derivatives): keep its type.
        position = position + nodes.Phi @ np.asarray(q)
    A = np.zeros((N, 3, 6 + n_e), dtype=position.dtype)
    A[:, :, 0:3] = np.eye(3)
    A[:, :, 3:6] = -skew(position)
    A[:, :, 6:] = nodes.Phi
    B = np.zeros((N, 3, 6 + n_e))
    B[:, :, 3:6] = np.eye(3)
    B[:, :, 6:] = nodes.Theta
    # Two matrix products over all nodes at once (BLAS), no loop over nodes.
    weighted_A = (nodes.mass[:, None, None] * A).reshape(3 * N, -1)
    JB = (nodes.inertia @ B).reshape(3 * N, -1)
    M = A.reshape(3 * N, -1).T @ weighted_A + B.reshape(3 * N, -1).T @ JB
    return 0.5 * (M + M.T)
