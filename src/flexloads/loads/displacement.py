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
        # Broadcast over the columns of a 2-D q (the operator on unit vectors).
        c = np.interp(r, beam.station, beam.column(name))
        return c if q.ndim == 1 else c[:, None]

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


def _loads(
    structure: Structure,
    q: NDArray,
    stations: dict[str, ArrayLike] | None,
    slope_step: float,
    components: tuple[str, ...] | None = None,
) -> dict[str, StationLoads]:
    # q of shape (n,) gives loads; the identity (n, n) gives the linear operator, the values
    # then of shape (m, loads, n). The same code for both, so the two agree to round-off.
    stations = dict(stations or {})
    paper = structure.aircraft.strain_energy == "paper"
    out = {}
    for beam in structure.beams:
        if components is not None and beam.name not in components:
            continue
        L = beam.component.length
        default = np.unique(np.concatenate([[0.0], beam.station, [L]]))
        r = np.asarray(stations.get(beam.name, default), dtype=float).reshape(-1)
        bending, torsion, lateral = _moments(beam, q, r, paper)
        h = slope_step * L
        lo, hi = np.maximum(r - h, 0.0), np.minimum(r + h, L)
        step = (hi - lo) if q.ndim == 1 else (hi - lo)[:, None]
        b_lo, _, l_lo = _moments(beam, q, lo, paper)
        b_hi, _, l_hi = _moments(beam, q, hi, paper)
        cols = [-(b_hi - b_lo) / step, bending, torsion]
        names: tuple[str, ...] = MDM_NAMES
        if beam.dofs.lateral is not None:
            cols += [-(l_hi - l_lo) / step, lateral]
            names = names + MDM_LATERAL
        out[beam.name] = StationLoads(
            component=beam.name,
            station=r,
            names=names,
            units=tuple(LOAD_UNITS[n] for n in names),
            values=np.stack(cols, axis=1),
        )
    return out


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
    return _loads(structure, np.asarray(q), stations, slope_step)


def displacement_operator(
    structure: Structure,
    stations: dict[str, ArrayLike],
    slope_step: float = 1e-5,
) -> dict[str, StationLoads]:
    """The MDM loads' linear map of the elastic coordinates, at the given components only.

    MDM loads are linear in q (curvatures, twist rates and their central-difference
    slopes), so ``displacement_loads(structure, q)[c].values`` equals
    ``displacement_operator(structure, ...)[c].values @ q`` to round-off.

    Parameters
    ----------
    structure : Structure
        The structure.
    stations : dict of str to array_like
        Stations (m) of each component wanted; components left out are skipped.
    slope_step : float, optional
        As in `displacement_loads` (-).

    Returns
    -------
    dict of str to StationLoads
        Per component, ``values`` of shape (m, loads, n): N or N·m per unit elastic
        coordinate, loads as `displacement_loads` names them.
    """
    n = structure.K.shape[0] - 6
    return _loads(structure, np.eye(n), stations, slope_step, tuple(stations))


__all__ = ["displacement_loads", "displacement_operator"]
