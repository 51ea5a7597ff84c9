"""Gusts: CS-25.341 formulas against hand-computed values, the 1-cosine field, turbulence."""

import numpy as np
import pytest
from scipy.integrate import quad

from flexloads.gust import (
    OneMinusCosineGust,
    continuous_turbulence_intensity,
    design_gust_velocity,
    discrete_gust,
    flight_profile_alleviation,
    reference_gust_velocity,
    von_karman_psd,
)


@pytest.mark.parametrize(
    ("altitude", "expected"),
    [
        (0.0, 17.07),
        (2286.0, 15.24),  # halfway to 4572 m: (17.07 + 13.41)/2
        (4572.0, 13.41),
        (7620.0, 11.843),  # 13.41 − (13.41 − 6.36)(7620 − 4572)/(18288 − 4572) m/s EAS
        (12000.0, 9.592),  # 13.41 − 7.05·7428/13716
        (18288.0, 6.36),
    ],
)
def test_reference_gust_velocity_against_hand_values(altitude, expected):
    assert reference_gust_velocity(altitude) == pytest.approx(expected, abs=1e-3)
    assert reference_gust_velocity(altitude, "VD") == pytest.approx(expected / 2, abs=1e-3)


def test_flight_profile_alleviation_against_hand_values():
    # Z_mo = 12 497 m, MLW/MTOW = 0.9, MZFW/MTOW = 0.75:
    # F_gz = 1 − 12497/76200 = 0.83600; F_gm = √(0.75 tan(0.225π)) = 0.80035.
    args = dict(max_operating_altitude=12497.0, mlw=9000.0, mtow=10000.0, mzfw=7500.0)
    assert flight_profile_alleviation(0.0, **args) == pytest.approx(0.81818, abs=1e-5)
    assert flight_profile_alleviation(6248.5, **args) == pytest.approx(0.90909, abs=1e-5)
    assert flight_profile_alleviation(13000.0, **args) == 1.0


@pytest.mark.parametrize(("gradient", "factor"), [(107.0, 1.0), (9.0, 0.661931), (53.5, 0.890899)])
def test_design_gust_velocity_scales_with_the_sixth_root_of_the_gradient(gradient, factor):
    # (H/107)^(1/6): (9/107)^(1/6) = 0.661931, (1/2)^(1/6) = 0.890899
    assert design_gust_velocity(11.843, 0.9, gradient) == pytest.approx(11.843 * 0.9 * factor,
                                                                        rel=1e-5)  # fmt: skip


def test_gradient_outside_cs25_range_is_refused():
    with pytest.raises(ValueError, match="9 to 107"):
        design_gust_velocity(10.0, 1.0, 150.0)


def test_one_minus_cosine_profile_and_penetration():
    gust = OneMinusCosineGust(amplitude=5.0, gradient=50.0, front=100.0)
    s = np.array([-1.0, 0.0, 25.0, 50.0, 100.0, 101.0])
    np.testing.assert_allclose(gust.velocity(s), [0.0, 0.0, 2.5, 5.0, 0.0, 0.0], atol=1e-12)
    # Two strips 10 m apart meet the same gust velocity 10 m of flight apart.
    positions = np.array([[140.0, 0.0, 0.0], [130.0, 3.0, 0.0]])
    wind = gust(positions, 0.0)
    assert wind[0, 2] == pytest.approx(-5.0 * 0.5 * (1 - np.cos(np.pi * 40 / 50)))  # upward
    assert wind[1, 2] == pytest.approx(-5.0 * 0.5 * (1 - np.cos(np.pi * 30 / 50)))
    assert np.all(wind[:, :2] == 0.0)


def test_papers_gust_lasts_four_seconds_at_250_m_s():
    gust = OneMinusCosineGust.lasting(5.0, 4.0, 250.0)
    assert gust.gradient == pytest.approx(500.0)  # 2H = 1000 m
    lateral = OneMinusCosineGust(3.0, 20.0, direction="lateral")
    assert lateral(np.array([[20.0, 0.0, 0.0]]), 0.0)[0, 1] == pytest.approx(3.0)


def test_von_karman_spectrum_integrates_to_the_variance():
    total, _ = quad(lambda w: von_karman_psd(w, sigma=2.0), 0.0, np.inf, limit=500)
    # to 1e-5: CS-25 rounds the constant of the spectrum to 1.339
    assert total == pytest.approx(4.0, rel=2e-5)
    # Low frequency limit σ² L / π, and the −5/3 slope at high frequency.
    assert von_karman_psd(0.0) == pytest.approx(762.0 / np.pi)
    ratio = von_karman_psd(10.0) / von_karman_psd(20.0)
    assert ratio == pytest.approx(2 ** (5 / 3), rel=1e-3)


def test_turbulence_intensity_against_cs25():
    assert continuous_turbulence_intensity(0.0) == pytest.approx(27.43)
    assert continuous_turbulence_intensity(7315.0 / 2) == pytest.approx((27.43 + 24.08) / 2)
    assert continuous_turbulence_intensity(10000.0, alleviation=0.9) == pytest.approx(0.9 * 24.08)


def test_discrete_gust_is_the_one_gust_builder_of_the_cli_and_the_studies():
    # CS-25.341(a) at H = 107 m and F_g = 1: U_ds = U_ref, 11.84 m/s EAS at 7 620 m, flown
    # as TAS = EAS·sqrt(ρ0/ρ) (ρ = 0.5490 kg/m³ there, ISA).
    gust, text = discrete_gust(5.0, 0.0, 250.0, 7620.0, gradient=107.0, cs25=True)
    assert gust.amplitude == pytest.approx(11.84 * np.sqrt(1.225 / 0.5490), rel=2e-3)
    assert "11.84" in text and "EAS" in text
    # the paper's gust: 5 m/s lasting 4 s at 250 m/s is H = 500 m
    gust, _ = discrete_gust(5.0, 2.0, 250.0, 7620.0, duration=4.0)
    assert (gust.amplitude, gust.gradient, gust.front) == (5.0, 500.0, 2.0)
    with pytest.raises(ValueError, match="gradient"):
        discrete_gust(5.0, 0.0, 250.0, 7620.0, cs25=True)
