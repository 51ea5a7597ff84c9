"""The linear model for python-control: a ``StateSpace`` with named states, inputs and outputs."""

from __future__ import annotations

import numpy as np

from flexloads.dynamics.linearize import LinearModel
from flexloads.dynamics.reduction import ReducedLinearModel


def to_statespace(linear: LinearModel | ReducedLinearModel, gust_columns: bool = True):
    """The model as a python-control ``StateSpace`` with outputs the full state.

    Parameters
    ----------
    linear : LinearModel or ReducedLinearModel
        The full-order or the reduced linear model.
    gust_columns : bool, optional
        Append the per-strip gust inputs after the four controls.

    Returns
    -------
    control.StateSpace
        ẋ = A x + [B E E_lateral] [u; w; w_lateral], y = x (python-control must be
        installed).
    """
    import control  # optional: only this export needs it

    inputs = np.hstack([linear.B, linear.E, linear.E_lateral]) if gust_columns else linear.B
    n = linear.A.shape[0]
    return control.ss(linear.A, inputs, np.eye(n), np.zeros((n, inputs.shape[1])))
