"""Loads of a trimmed aircraft: the 1-g (or n-g) station loads of a `TrimResult`."""

from __future__ import annotations

import numpy as np

from flexloads.dynamics.eom import rhs
from flexloads.dynamics.trim import TrimResult
from flexloads.loads.summation import LoadModel, StationLoads, summation_loads


def trim_loads(loads: LoadModel, trim: TrimResult) -> dict[str, StationLoads]:
    """Station loads by SFM in the trimmed steady state.

    The trim is steady in body axes: the momenta do not change (ṗ = 0 to the trim's
    tolerance, taken from the equations of motion so that the free body balances
    exactly) and q̇ = s = 0. In a pull-up at load factor n the body turns at the pitch
    rate Ω = (n − 1) g / V, so every node accelerates at Ω × v_n: the inertial relief of
    the load factor.

    Parameters
    ----------
    loads : LoadModel
        Summation matrices of the trimmed model (`build_load_model`).
    trim : TrimResult
        The trimmed state.

    Returns
    -------
    dict of str to StationLoads
        Per component, the loads at its stations (N, N·m).
    """
    model = loads.model
    x = model.state_from_velocities(np.zeros(3), trim.angles, trim.q, trim.V)
    xdot = rhs(model, 0.0, x, trim.controls, trim.density)
    return summation_loads(loads, x, xdot, trim.controls, trim.density)


__all__ = ["trim_loads"]
