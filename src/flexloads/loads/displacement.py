"""Station loads by mode displacement (MDM, paper Eq. (26)): what the deformation carries.

The strain energy of a beam (`flexloads.structure.stiffness`) per unit length is
½ [EI κ² − 2 k κ τ + GJ τ² (+ EI_l κ_l²)], κ the bending curvature (of the e.a, or of
the r.a with ``strain_energy = "paper"``), τ the twist rate and κ_l the lateral
curvature. The section moments are the energy's derivatives,

    m_b = EI κ − k τ,   m_t = GJ τ − k κ,   m_l = EI_l κ_l,

and in the sign convention of docs/loads.md bending = −m_b, torsion (about the e.a) =
m_t, lateral bending = −m_l; the shears are the bending moments' slopes, shear =
−d(bending)/dr, lateral shear = −d(lateral bending)/dr, as the paper takes them.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexloads.loads.summation import LOAD_UNITS, StationLoads
from flexloads.structure import Structure
from flexloads.structure.beams import Beam

MDM_NAMES = ("shear", "bending", "torsion_ea")
MDM_LATERAL = ("lateral_shear", "lateral_bending")


def _moments(beam: Beam, q: NDArray, r: NDArray, paper: bool) -> tuple[NDArray, NDArray, NDArray]:
    shapes = beam.shapes(r)
    _, _, ddphi_u = shapes["bending"]
    _, dphi_t, ddphi_t = shapes["torsion"]
    d = beam.dofs

    def column(name: str) -> NDArray:
        return np.interp(r, beam.station, beam.column(name))

    kappa = ddphi_u @ q[d.bending]
    tau = dphi_t @ q[d.torsion]
    if paper:
        kappa = kappa + column("ea_offset") * (ddphi_t @ q[d.torsion])
    EI, GJ, k = column("EI"), column("GJ"), column("k")
    bending = -(EI * kappa - k * tau)
    torsion = GJ * tau - k * kappa
    lateral = np.zeros_like(bending)
    if d.lateral is not None:
        kappa_l = ddphi_u @ q[d.lateral]
        if paper:
            kappa_l = kappa_l - column("ea_offset_normal") * (ddphi_t @ q[d.torsion])
        lateral = -column("EI_lateral") * kappa_l
    return bending, torsion, lateral


def displacement_loads(
    structure: Structure,
    q: ArrayLike,
    stations: dict[str, ArrayLike] | None = None,
    slope_step: float = 1e-5,
) -> dict[str, StationLoads]:
    """Station loads of every component from its elastic deformation (MDM).

    Parameters
    ----------
    structure : Structure
        The structure (its beams, their stiffness columns, the strain-energy form).
    q : array_like, shape (n,)
        Elastic coordinates.
    stations : dict of str to array_like, optional
        Stations (m) per component; default, and for a component left out, its root,
        section stations and tip.
    slope_step : float, optional
        Step of the central difference that gives the shear, as a fraction of the beam
        length (-); one-sided within a step of the root or tip.

    Returns
    -------
    dict of str to StationLoads
        Per component ``shear``, ``bending``, ``torsion_ea`` (about the e.a) and, on a
        beam that bends laterally, ``lateral_shear``, ``lateral_bending`` (N, N·m).
    """
    q = np.asarray(q)
    stations = dict(stations or {})
    paper = structure.aircraft.strain_energy == "paper"
    out = {}
    for beam in structure.beams:
        L = beam.component.length
        default = np.unique(np.concatenate([[0.0], beam.station, [L]]))
        r = np.asarray(stations.get(beam.name, default), dtype=float).reshape(-1)
        bending, torsion, lateral = _moments(beam, q, r, paper)
        h = slope_step * L
        lo, hi = np.maximum(r - h, 0.0), np.minimum(r + h, L)
        b_lo, _, l_lo = _moments(beam, q, lo, paper)
        b_hi, _, l_hi = _moments(beam, q, hi, paper)
        cols = [-(b_hi - b_lo) / (hi - lo), bending, torsion]
        names: tuple[str, ...] = MDM_NAMES
        if beam.dofs.lateral is not None:
            cols += [-(l_hi - l_lo) / (hi - lo), lateral]
            names = names + MDM_LATERAL
        out[beam.name] = StationLoads(
            component=beam.name,
            station=r,
            names=names,
            units=tuple(LOAD_UNITS[n] for n in names),
            values=np.stack(cols, axis=1),
        )
    return out


__all__ = ["displacement_loads"]
