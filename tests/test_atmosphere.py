"""ISA against the standard's tabulated values."""

import pytest

from flexloads.atmosphere import air_density, isa

# ISA check values (ICAO Doc 7488 / ISO 2533 tables).
# The 7000 m and 8000 m rows are by geometric height, the others geopotential.
TABLE = [
    # altitude m, geometric?, T K, p Pa, rho kg/m³, a m/s
    (0.0, False, 288.15, 101325.0, 1.2250, 340.29),
    (7000.0, True, 242.70, 41105.0, 0.5900, 312.31),
    (7620.0, False, 238.62, 37600.0, 0.5490, 309.67),
    (8000.0, True, 236.22, 35651.0, 0.5258, 308.11),
    (11000.0, False, 216.65, 22632.0, 0.36392, 295.07),
    (15000.0, False, 216.65, 12045.0, 0.19367, 295.07),
    (20000.0, False, 216.65, 5474.9, 0.08803, 295.07),
]


@pytest.mark.parametrize(("h", "geometric", "T", "p", "rho", "a"), TABLE)
def test_isa_matches_the_standard_table(h, geometric, T, p, rho, a):
    air = isa(h, geometric=geometric)
    assert air.temperature == pytest.approx(T, abs=0.01)
    assert air.pressure == pytest.approx(p, rel=1e-3)
    assert air.density == pytest.approx(rho, rel=1e-3)
    assert air.speed_of_sound == pytest.approx(a, abs=0.02)


def test_paper_flight_condition_derived_quantities():
    # From those values: 250 m/s at 7620 m is Mach 0.807, q = 17.15 kPa, EAS 167.4 m/s.
    air = isa(7620.0)
    assert 250.0 / air.speed_of_sound == pytest.approx(0.807, abs=5e-4)
    assert air.dynamic_pressure(250.0) == pytest.approx(17150.0, rel=1e-3)
    assert air.equivalent_airspeed(250.0) == pytest.approx(167.4, abs=0.1)


def test_eas_and_tas_convert_both_ways_by_the_isa_density():
    # 7620 m: ρ = 0.5490 kg/m³, so 250 m/s TAS is 250·√(0.5490/1.225) = 167.4 m/s EAS.
    air = isa(7620.0)
    assert air.density == pytest.approx(0.5490, rel=1e-3)  # as the table's check
    assert air.true_airspeed(167.4) == pytest.approx(250.0, abs=0.1)
    assert air.true_airspeed(air.equivalent_airspeed(250.0)) == pytest.approx(250.0, rel=1e-14)
    sea_level = isa(0.0)
    assert sea_level.density == pytest.approx(1.225, rel=1e-4)
    assert sea_level.true_airspeed(100.0) == pytest.approx(100.0, rel=1e-4)


def test_density_given_overrides_isa():
    assert air_density(7620.0) == isa(7620.0).density
    assert air_density(7620.0, 1.1) == 1.1


@pytest.mark.parametrize("h", [-1.0, 20001.0, float("nan")])
def test_altitude_outside_the_model_is_refused(h):
    with pytest.raises(ValueError, match="outside"):
        isa(h)
