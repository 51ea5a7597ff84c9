"""Flutter and divergence of a clamped wing in quasi-steady strips: the sweep against
direct eigenvalue solutions at the speeds it finds."""

import json

import numpy as np
import pytest
from models import uniform_beam

from flexloads.cli import main
from flexloads.dynamics.eom import build_flight_model
from flexloads.model import parse_model
from flexloads.stability.divergence import divergence
from flexloads.stability.flutter import aeroelastic_matrices, stability_sweep

DENSITY = 1.02


def goland_with_strips():
    # The Goland wing (e.a 33 %, c.g. 43 % chord) with quasi-steady strips, a.c. at 25 %.
    chord, m, x_alpha = 1.8288, 35.71, 0.1 * 1.8288
    data = uniform_beam(length=6.096, sections=60, mass_per_length=m, EI=9.77e6, GJ=0.987e6,
                        polar_inertia=8.64 - m * x_alpha**2, cg_offset=x_alpha, bending=4,
                        torsion=4)  # fmt: skip
    r = data["components"][0]["sections"]["station"]
    strips = {"station": r, "chord": chord, "ac_offset": -0.08 * chord, "lift_slope": 2 * np.pi}
    data["components"][0]["strips"] = strips
    return data


@pytest.fixture(scope="module")
def sweep():
    model = build_flight_model(parse_model(goland_with_strips()))
    matrices = aeroelastic_matrices(model, "wing")
    return model, matrices, stability_sweep(matrices, np.linspace(5.0, 400.0, 80), DENSITY)


def test_flutter_speed_is_where_the_direct_solution_has_a_neutral_oscillatory_root(sweep):
    _, matrices, result = sweep
    V_F = result.flutter_speed
    assert V_F is not None and 5.0 < V_F < 400.0
    lam = np.linalg.eigvals(matrices.state_matrix(V_F, DENSITY))
    critical = lam[np.argmax(lam.real)]
    assert abs(critical.real) < 1e-8 * abs(critical.imag)
    assert abs(critical.imag) / (2 * np.pi) == pytest.approx(result.flutter_frequency_hz)
    below = np.linalg.eigvals(matrices.state_matrix(0.99 * V_F, DENSITY))
    above = np.linalg.eigvals(matrices.state_matrix(1.01 * V_F, DENSITY))
    assert below.real.max() < 0 < above.real.max()
    # Coalescence flutter of bending and torsion: between the first two frequencies.
    f = np.sort(np.abs(np.linalg.eigvals(matrices.state_matrix(1.0, DENSITY)).imag))[::2]
    assert f[0] / (2 * np.pi) < result.flutter_frequency_hz < f[1] / (2 * np.pi)


def test_divergence_speed_of_the_sweep_is_the_static_one(sweep):
    model, _, result = sweep
    static = divergence(model, DENSITY, "wing")
    assert result.divergence_speed == pytest.approx(static.speed, rel=1e-9)
    assert result.flutter_speed < result.divergence_speed


def test_modes_are_tracked_through_the_sweep(sweep):
    _, _, result = sweep
    # Tracked frequencies change smoothly from speed to speed, each relative to its own
    # frequency (a reordering would jump by the gap between two modes).
    # Below flutter: past it, a mode heading for divergence loses its frequency, as it should.
    f = result.frequency_hz[result.airspeed < 0.9 * result.flutter_speed]
    oscillatory = f[0] > 0.1
    change = np.abs(np.diff(f[:, oscillatory], axis=0)) / f[0, oscillatory]
    assert change.max() < 0.1


def test_flutter_command_json(tmp_path, capsys, sweep):
    from test_model_errors import write_model

    path = write_model(goland_with_strips(), tmp_path)
    argv = ["flutter", str(path), "--component", "wing", "--clamped", "--density", "1.02",
            "--altitude", "0", "--speeds", "5:330:40", "--json"]  # fmt: skip
    assert main(argv) == 0
    document = json.loads(capsys.readouterr().out)
    # the same flutter speed as the library's sweep (refined by bisection either way)
    assert document["flutter_speed_m_s"] == pytest.approx(sweep[2].flutter_speed, rel=1e-8)
    assert len(document["airspeed_m_s"]) == 40 == len(document["damping"])
    assert main(["flutter", str(path), "--speeds", "bad"]) == 2


def test_free_aircraft_sweep_tracks_the_trimmed_eigenvalues(twinjet_model, twinjet_linear):
    from flexloads.stability.free_aircraft import free_aircraft_sweep

    model = twinjet_model
    speeds = np.array([240.0, 245.0, 250.0])
    result = free_aircraft_sweep(model, speeds, 7620.0)
    direct = np.linalg.eigvals(twinjet_linear.A)
    np.testing.assert_allclose(np.sort_complex(result.eigenvalues[-1]), np.sort_complex(direct),
                               atol=1e-8 * np.abs(direct).max())  # fmt: skip
    assert result.unstable_from is None  # the twin-jet is stable over this range
    # Tracked: each column's frequency moves smoothly with airspeed (the short period's
    # ∝ V, 2 % a step), by less than the 5 % that a swap of two modes would jump.
    f = np.abs(result.eigenvalues.imag)
    oscillatory = f[0] > 1.0
    change = np.abs(np.diff(f[:, oscillatory], axis=0)) / f[0, oscillatory]
    assert change.max() < 0.05


def test_free_sweep_command_writes_v_g_and_v_f_data(tmp_path, capsys):
    import xarray as xr

    path = tmp_path / "free.nc"
    argv = ["flutter", "twinjet", "--free", "--lqr", "--lqr-q", "500", "--speeds",
            "240:250:2", "--json", "--out", str(path)]  # fmt: skip
    assert main(argv) == 0, capsys.readouterr().err
    document = json.loads(capsys.readouterr().out)
    data = xr.open_dataset(path)
    assert data.sigma.shape == (2, 76) and document["out"] == str(path)
    # V-g and V-f from the same roots: ζ = −σ/|λ|, f = |ω|/2π; stable closed loop: ζ > 0.
    lam = data.sigma.values + 1j * data.omega.values
    np.testing.assert_allclose(data.frequency_hz, np.abs(lam.imag) / (2 * np.pi))
    np.testing.assert_allclose(data.damping_ratio, -lam.real / np.abs(lam))
    assert np.all(data.damping_ratio > 0)
    assert np.allclose(np.array(document["frequency_hz"]), data.frequency_hz.values)
    assert document["unstable_from_m_s"] is None


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--free", "--lqr-q", "500"], "--free --lqr only"),
        (["--lqr", "--lqr-r", "1,1,1,1"], "--free --lqr only"),
        (["--out", "sweep.txt"], ".nc"),
        (["--lqr"], "add --free"),
        (["--free", "--density", "0.5"], "--density"),
        (["--free", "--lqr", "--lqr-q", "inf"], "outside"),
    ],
)
def test_flutter_command_rejects_misplaced_options(argv, needle, capsys):
    assert main(["flutter", "twinjet", *argv]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1


def test_stability_dataset_g_is_the_flutter_sweeps_own(sweep):
    # Two implementations of g = 2σ/|ω| (positive unstable): the V-g file and the sweep.
    from flexloads.results import stability_dataset

    _, _, result = sweep
    data = stability_dataset(result.airspeed, result.eigenvalues)
    oscillatory = np.isfinite(result.damping) & (np.abs(result.eigenvalues.imag) > 0)
    np.testing.assert_allclose(data.g.values[oscillatory], result.damping[oscillatory],
                               rtol=1e-12)  # fmt: skip
    # Past the flutter speed one root has g > 0, below it none.
    below = result.airspeed < result.flutter_speed
    assert np.nanmax(data.g.values[below]) < 0 < np.nanmax(data.g.values[~below])


def test_free_sweep_reports_an_lqr_failure_as_such(capsys):
    argv = ["flutter", "twinjet", "--free", "--lqr", "--lqr-q", "1e-12", "--lqr-r",
            "1e12,1e12,1e12,1e12", "--speeds", "240:250:2"]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "--lqr-q/--lqr-r: no LQR gain" in err and len(err.strip().splitlines()) == 1


def test_free_sweep_keeps_the_speeds_that_trim_and_reports_the_gap(tmp_path, capsys):
    import xarray as xr

    from flexloads.dynamics.linearize import linearize
    from flexloads.dynamics.trim import TrimCondition, trim
    from flexloads.model import load_model

    # 60 m/s at 7620 m is below what the twin-jet can trim (F_z stays at 3 % of the weight).
    path = tmp_path / "gap.nc"
    argv = ["flutter", "twinjet", "--free", "--speeds", "60:90:2", "--json", "--out", str(path)]
    assert main(argv) == 0, capsys.readouterr().err
    document = json.loads(capsys.readouterr().out)
    assert [gap["airspeed_m_s"] for gap in document["untrimmed"]] == [60.0]
    assert "did not converge" in document["untrimmed"][0]["reason"]
    assert document["largest_real_part"][0] is None
    assert all(f is None for f in document["frequency_hz"][0])
    data = xr.open_dataset(path)
    assert np.isnan(data.sigma.values[0]).all()
    assert np.atleast_1d(data.attrs["untrimmed_m_s"]).tolist() == [60.0]
    # the speed that trims is kept, with the eigenvalues of its own trim
    model = build_flight_model(load_model("twinjet"))
    direct = np.linalg.eigvals(linearize(model, trim(model, TrimCondition(90.0, 7620.0))).A)
    lam = data.sigma.values[1] + 1j * data.omega.values[1]
    np.testing.assert_allclose(np.sort_complex(lam), np.sort_complex(direct),
                               atol=1e-8 * np.abs(direct).max())  # fmt: skip
    # no speed at all trims: no answer there, exit 1, one line
    assert main(["flutter", "twinjet", "--free", "--speeds", "30:60:2"]) == 1
    err = capsys.readouterr().err
    assert "no trim at 30, 60 m/s" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["flutter", "--speeds", "5:1e30:80"], "Mach"),  # was divergence at 7.4e17 m/s
        (["flutter", "--speeds", "5:400:80"], "Mach 1.29 at 7620 m"),
        (["flutter", "--altitude", "0", "--speeds", "5:341:80"], "Mach 1 at 0 m"),
        (["flutter", "--speeds", "5:300:100000"], "COUNT must be from 2 to 2000"),
        (["flutter", "--speeds", "5:300:1"], "COUNT"),
        (["flutter", "--speeds", "0:300:10"], "MIN must be positive"),
        (["flutter", "--speeds", "300:5:10"], "MAX must exceed MIN"),
        (["flutter", "--speeds", "5:nan:10"], "MAX"),
        (["divergence", "--density", "1e30"], "--density"),  # was V_D = 0.0 m/s
        (["divergence", "--density", "0"], "--density"),
        (["flutter", "--density", "1.6"], "outside (0, 1.5] kg/m³"),
    ],
)
def test_sweep_ranges_are_refused_before_any_work(argv, needle, capsys):
    # The model does not exist: the option is refused before the model is even read.
    assert main([argv[0], "no_such_model.toml", *argv[1:]]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1


def test_divergence_beyond_mach_1_is_none_below_mach_1(capsys):
    # The restrained twin-jet's K x = μ A x has a real root at 17.8 km/s: no answer of strips.
    assert main(["divergence", "twinjet", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["speed_m_s"] is None and document["result"] == "none below Mach 1"
    assert main(["divergence", "twinjet"]) == 0
    assert "No divergence for the restrained aircraft below Mach 1" in capsys.readouterr().out
    # below Mach 1 a number, Mach given: e.a 1 m aft at sea level diverges at 202 m/s
    assert main(["divergence", "twinjet", "--ea-offset", "1.0", "--altitude", "0", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["result"] == "found" and 0 < document["mach"] < 1
    assert document["speed_m_s"] == pytest.approx(
        np.sqrt(2 * document["dynamic_pressure_pa"] / document["density_kg_m3"]), rel=1e-12
    )
