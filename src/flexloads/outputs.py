"""Named physical outputs of the first-order model: y = C δx.

The states [R_f, θ_f, q, p] are not what a loads engineer reads; this module maps them,
linearized about the trim, to the attitude angles, body rates, the LQR's control
deflections and the deflection and twist at every component's tip, each with its unit.
The frequency-domain analyses (`flexloads.spectral`) need exactly such a C.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexloads.dynamics.eom import FlightModel, velocity_jacobian
from flexloads.dynamics.linearize import LinearModel

CONTROL_NAMES = ("elevator", "aileron", "rudder", "throttle")


@dataclass(frozen=True)
class OutputMatrix:
    """Linear outputs y = C δx with names and units.

    Attributes
    ----------
    names : tuple of str
        Output names: ``pitch``, ``roll_rate``, ``elevator``,
        ``tip_deflection/right_wing``, ``tip_twist/right_wing``, ...
    units : tuple of str
        Unit of each output (deg, deg/s, m/s, m, 1).
    C : ndarray, shape (m, 12 + 2n)
        Output matrix.
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    C: NDArray[np.float64]

    def row(self, name: str) -> NDArray[np.float64]:
        """The row of C of one output.

        Parameters
        ----------
        name : str
            Output name.

        Returns
        -------
        ndarray, shape (12 + 2n,)
            Its row.
        """
        return self.C[self.names.index(name)]


def response_outputs(
    model: FlightModel, linear: LinearModel, gain: NDArray[np.float64] | None = None
) -> OutputMatrix:
    """Output matrix of attitude, rates, controls and tip motions about the trim.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    linear : LinearModel
        Its linearization (the trimmed state x0).
    gain : ndarray, shape (4, 12 + 2n), optional
        Feedback gain G; with it the control outputs δu = −G δx are included.

    Returns
    -------
    OutputMatrix
        Names, units and C.
    """
    n = model.n_elastic
    size = 12 + 2 * n
    names: list[str] = []
    units: list[str] = []
    rows: list[NDArray[np.float64]] = []
    deg = np.degrees(1.0)

    def add(name: str, unit: str, row: NDArray[np.float64]) -> None:
        names.append(name)
        units.append(unit)
        rows.append(np.asarray(row, dtype=float))

    for i, name in enumerate(("roll", "pitch", "yaw")):
        add(name, "deg", deg * np.eye(size)[3 + i])
    dV = velocity_jacobian(model, linear.x0)
    add("plunge_velocity", "m/s", dV[2])
    for i, name in enumerate(("roll_rate", "pitch_rate", "yaw_rate")):
        add(name, "deg/s", deg * dV[3 + i])
    if gain is not None:
        for j, name in enumerate(CONTROL_NAMES):
            add(name, "1" if name == "throttle" else "deg", -gain[j] * (1.0 if j == 3 else deg))
    for beam in model.structure.beams:
        tip = np.array([beam.component.length])
        translation, rotation = beam.point_motion(tip, beam.origin + tip[:, None] * beam.axes.span)
        deflection = np.zeros(size)
        twist = np.zeros(size)
        deflection[6 : 6 + n] = translation[0].T @ beam.axes.normal
        twist[6 : 6 + n] = deg * (rotation[0].T @ beam.axes.twist)
        add(f"tip_deflection/{beam.name}", "m", deflection)
        add(f"tip_twist/{beam.name}", "deg", twist)
    return OutputMatrix(names=tuple(names), units=tuple(units), C=np.array(rows))
