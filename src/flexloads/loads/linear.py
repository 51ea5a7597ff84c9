"""Station loads as outputs of the linear model: y = y₀ + C δx + D δu + F w.

The rows are the exact first derivatives of SFM composed with the equations of motion,
y(x, u, w) = SFM(x, ẋ = f(x, u, w), u, w), about the trimmed state, by complex step like
A, B and E themselves (`flexloads.dynamics.linearize`): the accelerations inside are
those of δẋ = A δx + B δu + E w, and the velocity perturbation includes the δq term of
V = M(q)⁻¹ p (the reference notes on Eq. (23)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexloads.derivatives import complex_step_jacobian
from flexloads.dynamics.eom import WindField, rhs
from flexloads.dynamics.linearize import LinearModel, strip_wind
from flexloads.loads.summation import LOAD_UNITS, LoadModel, load_names, summation_loads


@dataclass(frozen=True)
class LinearLoads:
    """Output rows of every station load of a `LoadModel` about a trim.

    Attributes
    ----------
    component, load : tuple of str
        Component and load name of each row.
    station : ndarray, shape (k,)
        Station of each row (m).
    units : tuple of str
        Unit of each row.
    y0 : ndarray, shape (k,)
        Loads of the trimmed state (N, N·m).
    C : ndarray, shape (k, 12 + 2n)
        ∂y/∂x.
    D : ndarray, shape (k, 4)
        ∂y/∂u, u = [elevator, aileron, rudder (rad), throttle].
    F : ndarray, shape (k, n_strips)
        ∂y/∂w per unit upward gust velocity at each strip (m/s).
    F_lateral : ndarray, shape (k, n_strips)
        ∂y/∂w per unit starboard gust velocity at each strip (m/s).
    """

    component: tuple[str, ...]
    load: tuple[str, ...]
    station: NDArray[np.float64]
    units: tuple[str, ...]
    y0: NDArray[np.float64]
    C: NDArray[np.float64]
    D: NDArray[np.float64]
    F: NDArray[np.float64]
    F_lateral: NDArray[np.float64]

    @property
    def labels(self) -> tuple[str, ...]:
        """Signal names, ``<component>.<load>.<station index>`` (python-control accepts them)."""
        out: list[str] = []
        index: dict[tuple[str, str], int] = {}
        for c, name in zip(self.component, self.load, strict=True):
            k = index.get((c, name), 0)
            index[(c, name)] = k + 1
            out.append(f"{c}.{name}.{k}")
        return tuple(out)


def _stack(loads: LoadModel, x, u, density, wind=None) -> NDArray:
    xdot = rhs(loads.model, 0.0, x, u, density, wind)
    got = summation_loads(loads, x, xdot, u, density, 0.0, wind)
    return np.concatenate([got[name].values.T.ravel() for name in loads.cuts])


def linear_loads(loads: LoadModel, linear: LinearModel, density: float) -> LinearLoads:
    """The output rows C, D, F of every station load about the linear model's trim.

    Parameters
    ----------
    loads : LoadModel
        Summation matrices (`build_load_model`) of the same flight model.
    linear : LinearModel
        The linearization (x0, u0) to differentiate about.
    density : float
        Air density of the trim (kg/m³).

    Returns
    -------
    LinearLoads
        Rows ordered by component, then load, then station.
    """
    x0, u0 = linear.x0, linear.u0
    component, load, station, units = [], [], [], []
    for name, cut in loads.cuts.items():
        for what in load_names(cut.lateral):
            component += [name] * len(cut.station)
            load += [what] * len(cut.station)
            station.append(cut.station)
            units += [LOAD_UNITS[what]] * len(cut.station)
    still = np.zeros(len(loads.model.strips.station))
    return LinearLoads(
        component=tuple(component),
        load=tuple(load),
        station=np.concatenate(station),
        units=tuple(units),
        y0=_stack(loads, x0, u0, density),
        C=complex_step_jacobian(lambda x: _stack(loads, x, u0, density), x0),
        D=complex_step_jacobian(lambda u: _stack(loads, x0, u, density), u0),
        F=complex_step_jacobian(lambda w: _stack(loads, x0, u0, density, strip_wind(w)), still),
        F_lateral=complex_step_jacobian(
            lambda w: _stack(loads, x0, u0, density, strip_wind(w, True)), still
        ),
    )


def summation_history(
    loads: LoadModel,
    times: NDArray[np.float64],
    states: NDArray[np.float64],
    controls: NDArray[np.float64],
    density: float,
    wind: WindField | None = None,
) -> NDArray[np.float64]:
    """SFM along a solution of the equations of motion, in the order of `linear_loads`' rows.

    The exact (not linearized) loads of a nonlinear history: at each sample ẋ comes from
    `flexloads.dynamics.eom.rhs` at that state, controls and wind, so the d'Alembert
    forces are those the integrator followed.

    Parameters
    ----------
    loads : LoadModel
        Summation matrices.
    times : ndarray, shape (k,)
        Sample times (s), passed to `wind`.
    states : ndarray, shape (k, 12 + 2n)
        Full states x (not perturbations) at the samples.
    controls : ndarray, shape (k, 4)
        Full controls u at the samples (rad; throttle 1).
    density : float
        Air density (kg/m³).
    wind : callable, optional
        The wind field the solution flew through.

    Returns
    -------
    ndarray, shape (k, rows)
        Loads (N, N·m), rows ordered as `LinearLoads` (component, load, station).
    """
    out = []
    for t, x, u in zip(times, states, controls, strict=True):
        xdot = rhs(loads.model, float(t), x, u, density, wind)
        got = summation_loads(loads, x, xdot, u, density, float(t), wind)
        out.append(np.concatenate([got[name].values.T.ravel() for name in loads.cuts]))
    return np.array(out).reshape(len(times), -1)


__all__ = ["LinearLoads", "linear_loads", "summation_history"]
