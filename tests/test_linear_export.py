"""``flexloads linearize``: the first-order model written to netCDF and .npz, full and reduced,
and the atomic writers' guarantees."""

import json
import os
import stat

import numpy as np
import pytest
import xarray as xr

from flexloads.cli import main
from flexloads.control.lqr import lqr_gain, paper_weights
from flexloads.dynamics.eom import build_flight_model
from flexloads.dynamics.linearize import linearize
from flexloads.dynamics.trim import TrimCondition, trim
from flexloads.files import atomic_destination
from flexloads.model import load_model


def test_linearize_command_writes_the_library_matrices_to_netcdf(tmp_path, capsys):
    path = tmp_path / "twinjet.nc"
    assert main(["linearize", "twinjet", "--out", str(path), "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["states"] == 76 and document["degrees_of_freedom"] == 38
    assert document["open_loop"]["zero_roots"] == 4  # position and heading
    assert document["closed_loop"]["largest_real_part"] < 0
    model = build_flight_model(load_model("twinjet"))
    result = trim(model, TrimCondition(250.0, 7620.0))
    linear = linearize(model, result)
    data = xr.open_dataset(path)
    np.testing.assert_allclose(data.A.values, linear.A, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(data.E.values, linear.E, rtol=1e-12, atol=1e-12)
    G = lqr_gain(linear.A, linear.B, *paper_weights(linear))
    np.testing.assert_allclose(data.G.values, G, rtol=1e-8, atol=1e-10 * np.abs(G).max())
    assert list(data.state.values[:6]) == ["R_x", "R_y", "R_z", "roll", "pitch", "yaw"]
    assert data.state.values[-1].startswith("p:")
    # What δx is about: the trim and its drift along the path (x = x0 + drift·t + δx).
    np.testing.assert_allclose(data.x0.values, linear.x0)
    np.testing.assert_allclose(data.drift.values[:3], linear.drift[:3])
    assert float(data.strip_delay.min()) == 0.0 and float(data.strip_delay.max()) > 0.01
    assert data.attrs["lqr_q_rigid"] == 250.0 and "ea_offset_m" not in data.attrs


def test_linearize_command_reduces_to_the_papers_24_dof(tmp_path, capsys):
    path = tmp_path / "reduced.npz"
    assert main(["linearize", "twinjet", "--asf", "18", "--out", str(path), "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["degrees_of_freedom"] == 24 and document["states"] == 48
    with np.load(path) as data:
        assert data["A"].shape == (48, 48) and data["E"].shape[0] == 48
        assert np.all(np.linalg.eigvals(data["A"] - data["B"] @ data["G"]).real < 0)
        assert list(data["states"][6:8]) == ["q:ASF 7", "q:ASF 8"]
        assert data["expand"].shape == (76, 48) and float(data["airspeed_m_s"]) == 250.0
    # a plain file's permissions under the process's umask, not mkstemp's private 0600
    umask = os.umask(0o022)
    os.umask(umask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
    assert not list(tmp_path.glob(".*.tmp"))


@pytest.mark.parametrize(
    ("argv", "needle"),
    [(["--out", "matrices.mat"], "--out"), (["--asf", "0"], "--asf"), (["--asf", "99"], "--asf")],
)
def test_linearize_command_rejects_bad_options_in_one_line(argv, needle, tmp_path, capsys):
    argv = [a if a != "matrices.mat" else str(tmp_path / a) for a in argv]
    assert main(["linearize", "twinjet", *argv]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1


def test_an_interrupted_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "result.nc"
    path.write_text("finished case")
    with pytest.raises(KeyboardInterrupt), atomic_destination(path) as temporary:
        with open(temporary, "w") as stream:
            stream.write("half")
        raise KeyboardInterrupt
    assert path.read_text() == "finished case"
    assert list(tmp_path.iterdir()) == [path]


def test_lqr_weights_are_settable_and_change_the_gain(tmp_path, capsys):
    paper, heavier = tmp_path / "paper.npz", tmp_path / "heavier.npz"
    assert main(["linearize", "twinjet", "--asf", "6", "--out", str(paper)]) == 0
    argv = ["linearize", "twinjet", "--asf", "6", "--lqr-q", "2500", "--out", str(heavier)]
    assert main(argv) == 0
    capsys.readouterr()
    with np.load(paper) as a, np.load(heavier) as b:
        # More weight on the displacements: a larger gain on them.
        assert np.abs(b["G"][:, :6]).max() > 1.5 * np.abs(a["G"][:, :6]).max()


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--lqr-q", "-1"], "--lqr-q"),
        (["--lqr-r", "1e5,1e5,1e5"], "--lqr-r"),
        (["--lqr-r", "1e5,x,1e5,1e6"], "--lqr-r"),
        (["--lqr-r", "1e5,0,1e5,1e6"], "--lqr-r"),
    ],
)
def test_bad_lqr_weights_get_one_line(argv, needle, capsys):
    assert main(["gust", "twinjet", "--time", "0.1", *argv]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1


@pytest.fixture
def twinjet_case(twinjet_model, twinjet_trim, twinjet_linear):
    # The session's trimmed, linearized twin-jet (tests/conftest.py), read only.
    return twinjet_model, twinjet_trim, twinjet_linear


def test_linear_model_exports(tmp_path, twinjet_case):
    import control

    from flexloads.dynamics.reduction import reduce_linear_model
    from flexloads.export import to_statespace
    from flexloads.modes import reduce_model, solve_modes
    from flexloads.results import save_linear_model

    model, result, linear = twinjet_case
    names = model.structure.coordinate_names
    save_linear_model(linear, tmp_path / "twinjet.npz", names)
    saved = np.load(tmp_path / "twinjet.npz")
    np.testing.assert_array_equal(saved["A"], linear.A)
    for name in ("B", "E", "E_lateral", "x0", "u0", "drift"):
        np.testing.assert_array_equal(saved[name], getattr(linear, name))
    system = to_statespace(model, linear)
    assert isinstance(system, control.StateSpace)
    assert system.ninputs == 4 + 2 * linear.E.shape[1] and system.nstates == 76
    # The same system: python-control's poles are A's eigenvalues.
    np.testing.assert_allclose(np.sort_complex(system.poles()),
                               np.sort_complex(np.linalg.eigvals(linear.A)), atol=1e-6)  # fmt: skip
    # The reduced model exports too (the paper's 24 DOF).
    basis = reduce_model(model.structure, solve_modes(model.structure, count=18), 18).basis
    reduced = reduce_linear_model(model, result, linear, basis)
    small = to_statespace(model, linear, reduced, gust_columns=False)
    assert small.nstates == 48 and small.ninputs == 4


def test_signal_names_are_what_python_control_accepts():
    import control

    from flexloads.outputs import signal_name, signal_names

    cases = {"q:wing.torsion.2": "q_wing_torsion_2", "tip_deflection/right_wing":
             "tip_deflection_right_wing", "q:ASF 7": "q_ASF_7", "p:Omega_x": "p_Omega_x",
             "pitch": "pitch", "w_12": "w_12", "a..b__c": "a_b_c"}  # fmt: skip
    for name, expected in cases.items():
        assert signal_name(name) == expected
    # The raw names are what python-control refuses: the reason for the map.
    one = (np.eye(1), np.eye(1), np.eye(1), np.zeros((1, 1)))
    with pytest.raises(ValueError, match="not allowed"):
        control.ss(*one, inputs=["q:wing.torsion.2"])
    assert signal_name("-roll") == "roll"  # a leading '-' is a sign in its connection specs
    with pytest.raises(ValueError, match="both become"):
        signal_names(["q:a.b", "q:a_b"])
    with pytest.raises(ValueError, match="no signal name"):
        signal_name("::")


def test_statespace_signals_are_named_and_indexable(twinjet_case):
    import control

    from flexloads.export import to_statespace
    from flexloads.outputs import output_matrix
    from flexloads.spectral import frequency_response

    model, _, linear = twinjet_case
    system = to_statespace(model, linear)
    assert system.state_labels[:6] == ["R_x", "R_y", "R_z", "roll", "pitch", "yaw"]
    assert "q_right_wing_torsion_2" in system.state_labels
    assert system.state_labels[-1] == "p_fin_torsion_2"
    assert system.input_labels[:5] == ["elevator", "aileron", "rudder", "throttle", "w_0"]
    assert system.input_labels[-1] == f"w_lateral_{linear.E.shape[1] - 1}"
    assert "tip_twist_right_wing" in system.output_labels
    # Indexing by name picks the registry's rows: the elevator output is the input in deg,
    # the pitch rate's response to one strip's gust is the spectra's H (no delay, one strip).
    elevator = system["elevator", "elevator"]
    assert elevator.D[0, 0] == pytest.approx(np.degrees(1.0)) and not np.any(elevator.C)
    channel = system["pitch_rate", "w_3"]
    omega = np.array([0.5, 3.0, 20.0])
    matrix = output_matrix(model, linear.x0)
    H = frequency_response(linear.A, linear.E[:, [3]], matrix.C[[matrix.names.index("pitch_rate")]],
                           np.zeros(1), omega, method="solve")  # fmt: skip
    ours = control.frequency_response(channel, omega)
    np.testing.assert_allclose(np.squeeze(ours.complex), H[:, 0], rtol=1e-9)


def test_cli_and_library_write_one_npz_layout(tmp_path, capsys, twinjet_case, twinjet_gain):
    from flexloads.dynamics.gust_inputs import strip_delays_along_path
    from flexloads.results import save_linear_model

    model, result, linear = twinjet_case
    path = tmp_path / "cli.npz"
    assert main(["linearize", "twinjet", "--out", str(path)]) == 0
    capsys.readouterr()
    G = twinjet_gain
    names, delays = model.structure.coordinate_names, strip_delays_along_path(model, result)
    library = save_linear_model(linear, tmp_path / "library.npz", names, gain=G,
                                strip_delay=delays)  # fmt: skip
    with np.load(path) as cli, np.load(library) as ours:
        arrays = set(ours.files)
        assert arrays <= set(cli.files)
        # The CLI adds only its case description (the attributes) to the library's layout.
        assert set(cli.files) - arrays == {"model", "airspeed_m_s", "altitude_m", "lqr_q_rigid",
                                           "lqr_r", "perturbation"}  # fmt: skip
        for name in arrays - {"G"}:
            np.testing.assert_array_equal(cli[name], ours[name], err_msg=name)
