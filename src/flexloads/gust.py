"""Gusts: the 1-cosine discrete gust, the CS-25.341(a) design gust and continuous
turbulence (CS-25.341(b), von Kármán).

A discrete gust is a frozen field in inertial axes: the aircraft flies along +x and a
strip at inertial x has penetrated s = x − x_front into it, so every strip meets the gust
at its own time (the penetration delay). Figures from CS-25.341 (metric); their checks
are in docs/validation.md.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexloads.atmosphere import isa

FT = 0.3048  # m
GRADIENT_RANGE = (9.0, 107.0)  # m, CS-25.341(a)(1)
# U_ref (EAS) against altitude, V_B to V_C: CS-25.341(a)(5)(i), metric. The table ends at
# 60 000 ft: the input layers (command line, study files) refuse a CS-25 gust above it.
U_REF_ALTITUDE_RANGE = (0.0, 18288.0)  # m
DESIGN_SPEEDS = ("VC", "VD")  # CS-25.341(a)(5): U_ref at V_C (and V_B), half of it at V_D
_U_REF_ALTITUDE = np.array([U_REF_ALTITUDE_RANGE[0], 4572.0, U_REF_ALTITUDE_RANGE[1]])
_U_REF = np.array([17.07, 13.41, 6.36])
# U_σref (TAS) against altitude: CS-25.341(b)(3)(ii).
_U_SIGMA_ALTITUDE = np.array([0.0, 7315.0])
_U_SIGMA = np.array([27.43, 24.08])
VON_KARMAN_SCALE = 762.0  # m, L of CS-25.341(b)(2)


def reference_gust_velocity(altitude: float, speed: Literal["VC", "VD"] = "VC") -> float:
    """U_ref of CS-25.341(a)(5): EAS reference gust velocity at an altitude.

    Parameters
    ----------
    altitude : float
        Altitude (m), 0 to 18 288 (60 000 ft).
    speed : {"VC", "VD"}
        Design speed: from V_B to V_C the full value, at V_D half of it.

    Returns
    -------
    float
        U_ref (m/s EAS): 17.07 at sea level, 13.41 at 4572 m, 6.36 at 18 288 m, linear
        between.
    """
    if speed not in DESIGN_SPEEDS:
        raise ValueError(f"design speed must be 'VC' or 'VD', got {speed!r}")
    if not 0.0 <= altitude <= _U_REF_ALTITUDE[-1]:
        raise ValueError(f"altitude {altitude} m is outside 0 to 18288 m")
    value = float(np.interp(altitude, _U_REF_ALTITUDE, _U_REF))
    return value if speed == "VC" else 0.5 * value


def flight_profile_alleviation(
    altitude: float, max_operating_altitude: float, mlw: float, mtow: float, mzfw: float
) -> float:
    """F_g of CS-25.341(a)(6): the flight-profile alleviation factor.

    Parameters
    ----------
    altitude : float
        Altitude (m).
    max_operating_altitude : float
        Z_mo (m).
    mlw, mtow, mzfw : float
        Maximum landing, take-off and zero-fuel masses (kg).

    Returns
    -------
    float
        F_g = ½(F_gz + F_gm) at sea level, F_gz = 1 − Z_mo/76 200, F_gm = √(R₂ tan(π R₁/4)),
        R₁ = MLW/MTOW, R₂ = MZFW/MTOW; rising linearly to 1 at Z_mo.
    """
    R1, R2 = mlw / mtow, mzfw / mtow
    F_gz = 1.0 - max_operating_altitude / 76200.0
    F_gm = float(np.sqrt(R2 * np.tan(np.pi * R1 / 4.0)))
    sea_level = 0.5 * (F_gz + F_gm)
    if altitude >= max_operating_altitude:
        return 1.0
    return sea_level + (1.0 - sea_level) * altitude / max_operating_altitude


def design_gust_velocity(reference: float, alleviation: float, gradient: float) -> float:
    """U_ds = U_ref · F_g · (H / 107)^(1/6) of CS-25.341(a)(4).

    Parameters
    ----------
    reference : float
        U_ref (m/s EAS).
    alleviation : float
        F_g (-).
    gradient : float
        Gust gradient H, 9 to 107 m.

    Returns
    -------
    float
        Design gust velocity (m/s EAS).
    """
    low, high = GRADIENT_RANGE
    if not low <= gradient <= high:
        raise ValueError(f"gust gradient {gradient} m is outside CS-25's {low:g} to {high:g} m")
    return reference * alleviation * (gradient / 107.0) ** (1.0 / 6.0)


FRONT_CLEARANCE = 1.0  # m, between the foremost strip and a discrete gust's front at t = 0


def front_ahead_of(strip_x: ArrayLike, clearance: float = FRONT_CLEARANCE) -> float:
    """Where to put a discrete gust's front at t = 0: just ahead of the foremost strip.

    Every strip then starts in still air, so a response starts from the trimmed state and
    its first instants are quiet, and the gust meets each strip at its own time (the
    nose first). Strip positions are usually the undeformed layout in body axes; the
    trimmed aircraft's pitch and elastic deflection move the strips by centimetres, so
    a front placed exactly at the foremost strip could already be inside it. The 1 m
    clearance keeps every strip clear of it and costs only 1 m / V of still air before
    the gust arrives (4 ms at 250 m/s); a larger value only delays the response.

    Parameters
    ----------
    strip_x : array_like, shape (n,) or (n, 3)
        Inertial x of the strips at t = 0 (m), or their positions, x in the first column
        (e.g. ``FlightModel.strips.position``).
    clearance : float, optional
        Distance ahead of the foremost strip (m), 1 m by default.

    Returns
    -------
    float
        The front's inertial x (m), for `OneMinusCosineGust.front`.
    """
    x = np.asarray(strip_x, dtype=float)
    x = x[:, 0] if x.ndim == 2 else x
    return float(x.max()) + clearance


@dataclass(frozen=True)
class OneMinusCosineGust:
    """A discrete 1-cosine gust, U(s) = (U/2)(1 − cos(π s / H)) for 0 ≤ s ≤ 2H.

    Attributes
    ----------
    amplitude : float
        Peak velocity U (m/s TAS), up for a vertical gust, to starboard for a lateral one.
    gradient : float
        Gust gradient H, half its length (m).
    front : float
        Inertial x of the gust's front at t = 0 (m); the aircraft flies along +x.
    direction : {"vertical", "lateral"}
        Which way the air moves.
    """

    amplitude: float
    gradient: float
    front: float = 0.0
    direction: Literal["vertical", "lateral"] = "vertical"

    def __post_init__(self) -> None:
        if not np.isfinite(self.amplitude):
            raise ValueError(f"gust amplitude must be finite, got {self.amplitude}")
        if not (np.isfinite(self.gradient) and self.gradient > 0.0):
            raise ValueError(f"gust gradient must be positive, got {self.gradient}")
        if self.direction not in ("vertical", "lateral"):
            raise ValueError(f"gust direction must be vertical or lateral, got {self.direction}")

    @classmethod
    def lasting(cls, amplitude: float, duration: float, airspeed: float, **kwargs):
        """The gust that lasts `duration` at `airspeed`: 2H = V·T (the paper's 5 m/s over 4 s).

        Parameters
        ----------
        amplitude : float
            Peak velocity (m/s).
        duration : float
            Time to fly through the whole gust (s).
        airspeed : float
            True airspeed (m/s).
        **kwargs
            ``front`` and ``direction``.

        Returns
        -------
        OneMinusCosineGust
            The gust.
        """
        return cls(amplitude, 0.5 * airspeed * duration, **kwargs)

    def velocity(self, distance: ArrayLike) -> NDArray[np.float64]:
        """Gust velocity at penetration distances s (m), zero outside 0 ≤ s ≤ 2H.

        Parameters
        ----------
        distance : array_like
            Penetration s (m).

        Returns
        -------
        ndarray
            U(s) (m/s).
        """
        s = np.asarray(distance)  # complex-step safe: no cast to float
        inside = (np.real(s) >= 0.0) & (np.real(s) <= 2.0 * self.gradient)
        return np.where(
            inside, 0.5 * self.amplitude * (1.0 - np.cos(np.pi * s / self.gradient)), 0.0
        )

    def __call__(self, positions: NDArray, t: float) -> NDArray:
        """Inertial air velocity at inertial `positions` (n, 3); the field is frozen.

        Parameters
        ----------
        positions : ndarray, shape (n, 3)
            Inertial positions (m).
        t : float
            Time (s); unused, the field is frozen.

        Returns
        -------
        ndarray, shape (n, 3)
            Air velocity, inertial axes (m/s): −U along z (up) or +U along y.
        """
        s = positions[:, 0] - self.front
        u = self.velocity(s)
        out = np.zeros(positions.shape, dtype=positions.dtype)
        if self.direction == "vertical":
            out[:, 2] = -u
        else:
            out[:, 1] = u
        return out


def continuous_turbulence_intensity(altitude: float, alleviation: float = 1.0) -> float:
    """U_σ = F_g · U_σref of CS-25.341(b)(3): the turbulence intensity (m/s TAS).

    Parameters
    ----------
    altitude : float
        Altitude (m).
    alleviation : float, optional
        F_g (-).

    Returns
    -------
    float
        27.43 m/s at sea level, linear to 24.08 at 7315 m, constant above; times F_g.
    """
    return alleviation * float(np.interp(altitude, _U_SIGMA_ALTITUDE, _U_SIGMA))


def von_karman_psd(
    frequency: ArrayLike, sigma: float = 1.0, scale: float = VON_KARMAN_SCALE
) -> NDArray[np.float64]:
    """One-sided von Kármán PSD of vertical turbulence against spatial frequency.

    Φ(Ω) = σ² (L/π) [1 + (8/3)(1.339 L Ω)²] / [1 + (1.339 L Ω)²]^(11/6)

    Parameters
    ----------
    frequency : array_like
        Spatial frequency Ω (rad/m); Ω = ω / V.
    sigma : float, optional
        RMS gust velocity (m/s).
    scale : float, optional
        Scale of turbulence L (m), 762 m in CS-25.

    Returns
    -------
    ndarray
        Φ(Ω) (m²/s² per rad/m); its integral over 0 ≤ Ω < ∞ is σ².
    """
    x = (1.339 * scale * np.asarray(frequency, dtype=float)) ** 2
    return sigma**2 * scale / np.pi * (1.0 + 8.0 / 3.0 * x) / (1.0 + x) ** (11.0 / 6.0)


def strip_delays(strip_x: NDArray[np.float64], airspeed: float) -> NDArray[np.float64]:
    """Time for a frozen gust to travel from the foremost strip to each strip (s).

    Parameters
    ----------
    strip_x : ndarray, shape (n,)
        Inertial x of the strips, along the flight path (m).
    airspeed : float
        Airspeed (m/s).

    Returns
    -------
    ndarray, shape (n,)
        τ_k ≥ 0 (s).
    """
    x = np.asarray(strip_x, dtype=float)
    return (x.max() - x) / airspeed


def discrete_gust(
    amplitude: float,
    front: float,
    airspeed: float,
    altitude: float,
    gradient: float | None = None,
    duration: float = 4.0,
    cs25: bool | Literal["VC", "VD"] = False,
    fg: float = 1.0,
    direction: Literal["vertical", "lateral"] = "vertical",
) -> tuple[OneMinusCosineGust, str]:
    """The 1-cosine gust a case asks for, and one line describing it.

    One definition for the command line and the study files: the amplitude and gradient
    given, or a gust lasting `duration` at the airspeed (the paper's 5 m/s over 4 s), or
    CS-25.341(a)'s design gust U_ds at `gradient` (EAS, turned to TAS at `altitude`).

    Parameters
    ----------
    amplitude : float
        Peak gust velocity, TAS (m/s); not used with `cs25`.
    front : float
        Inertial x of the gust front at t = 0 (m), e.g. `front_ahead_of` the strips.
    airspeed : float
        True airspeed (m/s), for a gust given by its `duration`.
    altitude : float
        ISA altitude (m), for CS-25's reference gust velocity and the EAS-to-TAS factor.
    gradient : float, optional
        Gust gradient H, half the gust's length (m); needed with `cs25`.
    duration : float, optional
        Time to cross the gust (s) when no gradient is given.
    cs25 : bool or {"VC", "VD"}, optional
        CS-25.341(a)'s U_ds = U_ref F_g (H/107)^(1/6) instead of `amplitude`, U_ref at
        the design speed named: True or "VC" the full value (V_B to V_C), "VD" half of it
        (CS-25.341(a)(5)(ii), V_D). False: `amplitude`.
    fg : float, optional
        Flight-profile alleviation factor F_g, with `cs25`.
    direction : {"vertical", "lateral"}, optional
        Upward or to starboard.

    Returns
    -------
    gust : OneMinusCosineGust
        The field.
    description : str
        One line on it, with U_ds in EAS and TAS for a CS-25 gust.

    Raises
    ------
    ValueError
        A CS-25 gust without a gradient, with one outside 9-107 m, above 18 288 m or at a
        design speed other than "VC" or "VD".
    """
    if cs25 is not False:
        speed = "VC" if cs25 is True else cs25
        if speed not in DESIGN_SPEEDS:
            raise ValueError(f"cs25 must be True, False, 'VC' or 'VD', got {cs25!r}")
        if gradient is None:
            raise ValueError("a CS-25 gust needs its gradient H (9 to 107 m)")
        eas = design_gust_velocity(reference_gust_velocity(altitude, speed), fg, gradient)
        tas = isa(altitude).true_airspeed(eas)
        gust = OneMinusCosineGust(tas, gradient, front=front, direction=direction)
        at = "" if speed == "VC" else " at V_D (U_ref halved)"
        return gust, (f"CS-25 design gust{at}, U_ds {eas:.3f} m/s EAS ({tas:.3f} TAS), "
                      f"H {gradient:g} m")  # fmt: skip
    if gradient is not None:
        gust = OneMinusCosineGust(amplitude, gradient, front=front, direction=direction)
    else:
        gust = OneMinusCosineGust.lasting(amplitude, duration, airspeed, front=front,
                                          direction=direction)  # fmt: skip
    return gust, f"{direction} 1-cosine gust {amplitude:g} m/s, gradient {gust.gradient:g} m"
