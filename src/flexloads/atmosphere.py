"""The International Standard Atmosphere (ISO 2533:1975, ICAO Doc 7488) up to 20 km.

Troposphere to 11 km geopotential with a lapse of −6.5 K/km, isothermal stratosphere at
216.65 K from 11 km to 20 km.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SEA_LEVEL_TEMPERATURE = 288.15  # K
SEA_LEVEL_PRESSURE = 101325.0  # Pa
SEA_LEVEL_DENSITY = 1.225  # kg/m³
GAS_CONSTANT = 287.05287  # J/(kg·K), dry air
GAMMA = 1.4
G0 = 9.80665  # m/s², standard gravity
LAPSE_RATE = -0.0065  # K/m, troposphere
TROPOPAUSE = 11000.0  # m, geopotential
CEILING = 20000.0  # m, geopotential: the top of the model
EARTH_RADIUS = 6356766.0  # m, the radius that defines geopotential altitude (ISO 2533)


@dataclass(frozen=True)
class Atmosphere:
    """Air at one altitude.

    Attributes
    ----------
    altitude : float
        Geopotential altitude (m).
    temperature : float
        Static temperature (K).
    pressure : float
        Static pressure (Pa).
    density : float
        Density (kg/m³).
    speed_of_sound : float
        Speed of sound (m/s).
    """

    altitude: float
    temperature: float
    pressure: float
    density: float
    speed_of_sound: float

    def dynamic_pressure(self, airspeed: float) -> float:
        """½ ρ V² (Pa) at true airspeed `airspeed` (m/s).

        Parameters
        ----------
        airspeed : float
            True airspeed (m/s).

        Returns
        -------
        float
            Dynamic pressure (Pa).
        """
        return 0.5 * self.density * airspeed**2

    def equivalent_airspeed(self, airspeed: float) -> float:
        """EAS = TAS·√(ρ/ρ₀) (m/s).

        Parameters
        ----------
        airspeed : float
            True airspeed (m/s).

        Returns
        -------
        float
            Equivalent airspeed (m/s).
        """
        return airspeed * float(np.sqrt(self.density / SEA_LEVEL_DENSITY))

    def true_airspeed(self, equivalent: float) -> float:
        """TAS = EAS·√(ρ₀/ρ) (m/s): the inverse of `equivalent_airspeed`.

        CS-25 gives its design gust velocities in EAS; the strips feel the TAS.

        Parameters
        ----------
        equivalent : float
            Equivalent airspeed (m/s).

        Returns
        -------
        float
            True airspeed (m/s).
        """
        return equivalent / float(np.sqrt(self.density / SEA_LEVEL_DENSITY))


def air_density(altitude: float, density: float | None = None) -> float:
    """The air density of a run: `density` where given, else ISA's at `altitude`.

    Parameters
    ----------
    altitude : float
        Geopotential altitude (m), 0 to 20 km.
    density : float, optional
        A density that overrides the atmosphere (kg/m³), e.g. a flutter sweep's.

    Returns
    -------
    float
        Density (kg/m³).
    """
    return isa(altitude).density if density is None else float(density)


def _troposphere(h: float) -> tuple[float, float]:
    T = SEA_LEVEL_TEMPERATURE + LAPSE_RATE * h
    return T, SEA_LEVEL_PRESSURE * (T / SEA_LEVEL_TEMPERATURE) ** (
        -G0 / (LAPSE_RATE * GAS_CONSTANT)
    )


def isa(altitude: float, *, geometric: bool = False) -> Atmosphere:
    """ISA properties at an altitude between 0 and 20 km (geopotential).

    Parameters
    ----------
    altitude : float
        Geopotential altitude (m), 0 to 20 000; flight levels and the paper's 7620 m are
        geopotential.
    geometric : bool, optional
        Read `altitude` as geometric height instead, H = r₀ z / (r₀ + z).

    Returns
    -------
    Atmosphere
        Temperature, pressure, density and speed of sound.

    Raises
    ------
    ValueError
        Outside 0 to 20 km (or not finite).
    """
    h = float(altitude)
    if geometric:
        h = EARTH_RADIUS * h / (EARTH_RADIUS + h)
    if not np.isfinite(h) or not 0.0 <= h <= CEILING:
        raise ValueError(f"altitude {altitude} m is outside the ISA model's 0 to {CEILING:g} m")
    T, p = _troposphere(min(h, TROPOPAUSE))
    if h > TROPOPAUSE:  # isothermal above the tropopause
        p = p * np.exp(-G0 * (h - TROPOPAUSE) / (GAS_CONSTANT * T))
    rho = p / (GAS_CONSTANT * T)
    return Atmosphere(
        altitude=h,
        temperature=T,
        pressure=float(p),
        density=float(rho),
        speed_of_sound=float(np.sqrt(GAMMA * GAS_CONSTANT * T)),
    )
