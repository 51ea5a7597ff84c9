"""Invariants of the assembled structure: definiteness, rigid-body modes, independence of
the reference axis, mirror symmetry, mass properties, kinetic energy and kinematics."""

import numpy as np
import pytest
import scipy.linalg
from models import bundled_document, mutated, toy_aircraft, uniform_beam

from flexloads.mass_properties import mass_properties
from flexloads.model import parse_model
from flexloads.modes import mirror_operator, node_motion_matrices, reduce_model, solve_modes
from flexloads.structure import StructureError, build_structure
from flexloads.structure.geometry import component_axes


@pytest.fixture(scope="module")
def toy():
    return build_structure(parse_model(toy_aircraft()))


def test_mass_matrix_is_symmetric_positive_definite(toy):
    M = toy.M0
    assert np.array_equal(M, M.T)
    assert np.linalg.eigvalsh(M).min() > 0.0
    Mq = toy.mass_matrix(np.random.default_rng(1).normal(size=toy.n_elastic) * 1e-2)
    assert np.array_equal(Mq, Mq.T) and np.linalg.eigvalsh(Mq).min() > 0.0


def test_stiffness_is_positive_semidefinite_with_a_six_dimensional_null_space(toy):
    K = toy.K
    assert np.array_equal(K, K.T)
    lam = np.linalg.eigvalsh(K)
    tol = 1e-10 * lam.max()
    assert lam.min() > -tol
    assert np.sum(np.abs(lam) < tol) == 6


def test_free_aircraft_has_six_zero_frequency_rigid_modes_and_positive_elastic_ones(toy):
    lam = scipy.linalg.eigh(toy.K, toy.M0, eigvals_only=True)
    assert np.all(np.abs(lam[:6]) < 1e-8 * lam[6])
    modes = solve_modes(toy, count=10)
    assert [label.group for label in modes.labels[:6]] == ["rigid"] * 6
    assert np.all(modes.frequencies_hz[:6] == 0.0) and np.all(modes.frequencies_hz[6:] > 0.5)
    # Mass-normalized and M(0)-orthogonal, rigid-body modes included.
    D = modes.shapes
    np.testing.assert_allclose(D.T @ toy.M0 @ D, np.eye(D.shape[1]), atol=1e-9)
    np.testing.assert_allclose(D.T @ toy.K @ D, np.diag(modes.eigenvalues), atol=1e-6)


def test_kinetic_energy_matches_a_node_by_node_sum(toy):
    # T = ½ Σ m v·v + ω·Jω with v = V + Ω × (r + Φq) + Φs, ω = Ω + Θs, summed node by node.
    rng = np.random.default_rng(7)
    q = 0.05 * rng.normal(size=toy.n_elastic)
    V = rng.normal(size=6 + toy.n_elastic)
    nodes = toy.nodes
    T = 0.0
    for n in range(len(nodes.mass)):
        s = V[6:]
        v = V[:3] + np.cross(V[3:6], nodes.position[n] + nodes.Phi[n] @ q) + nodes.Phi[n] @ s
        w = V[3:6] + nodes.Theta[n] @ s
        T += 0.5 * nodes.mass[n] * v @ v + 0.5 * w @ nodes.inertia[n] @ w
    np.testing.assert_allclose(0.5 * V @ toy.mass_matrix(q) @ V, T, rtol=1e-12)


def test_mass_properties_from_M0_equal_the_direct_sums_over_sections_and_point_masses():
    model = parse_model(toy_aircraft())
    props = mass_properties(build_structure(model).M0)
    # Direct: sections at their c.g. with their rotary inertias in the component frame.
    mass, first, J_origin = 0.0, np.zeros(3), np.zeros((3, 3))
    for c in model.components:
        a = component_axes(c)
        sec = c.sections
        for i, r in enumerate(sec.station):
            p = np.array(c.origin) + r * a.span + sec.cg_offset[i] * a.aft
            p = p + sec.cg_offset_normal[i] * a.normal
            m = sec.mass[i]
            local = sec.inertia_span[i], sec.inertia_chord[i], sec.inertia_normal[i]
            frame = (a.span, a.aft, a.normal)
            J_own = sum(v * np.outer(e, e) for v, e in zip(local, frame, strict=True))
            mass, first = mass + m, first + m * p
            J_origin += J_own + m * (p @ p * np.eye(3) - np.outer(p, p))
    for pm in model.point_masses:
        p = np.array(pm.position)
        mass, first = mass + pm.mass, first + pm.mass * p
        J_origin += np.diag(pm.inertia) + pm.mass * (p @ p * np.eye(3) - np.outer(p, p))
    cg = first / mass
    J_cg = J_origin - mass * (cg @ cg * np.eye(3) - np.outer(cg, cg))
    np.testing.assert_allclose(props.mass, mass, rtol=1e-13)
    np.testing.assert_allclose(props.cg, cg, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(props.inertia, J_cg, rtol=1e-11, atol=1e-9)
    # The toy is mirror-symmetric: c.g. on the plane of symmetry, no Ixy or Iyz.
    assert abs(props.cg[1]) < 1e-12
    assert abs(props.moments["Ixy"]) < 1e-9 and abs(props.moments["Iyz"]) < 1e-9


def _moved_reference_axis(data, d):
    # The r.a moved d aft: every chordwise offset shrinks by d, the root moves d aft.
    def move(m):
        c = m["components"][0]
        c["origin"] = [c["origin"][0] - d, c["origin"][1], c["origin"][2]]
        s = c["sections"]
        s["ea_offset"] = (np.asarray(s["ea_offset"]) - d).tolist()
        s["cg_offset"] = (np.asarray(s["cg_offset"]) - d).tolist()

    return mutated(data, move)


def _coupled_beam(strain_energy):
    data = uniform_beam(sections=80, bending=5, torsion=5, cg_offset=0.25,
                        strain_energy=strain_energy)  # fmt: skip
    s = data["components"][0]["sections"]
    s["ea_offset"] = np.linspace(0.10, -0.05, 80).tolist()  # an e.a that wanders
    s["inertia_chord"] = 0.02
    return data


@pytest.mark.parametrize("clamped", [True, False])
def test_isotropic_beam_frequencies_do_not_depend_on_where_the_reference_axis_lies(clamped):
    data = _coupled_beam("elastic_axis")
    f = []
    for d in (0.0, 0.37, -0.6):
        structure = build_structure(parse_model(_moved_reference_axis(data, d)))
        f.append(solve_modes(structure, clamped="wing" if clamped else None).frequencies_hz)
    n0 = 0 if clamped else 6
    for other in f[1:]:
        np.testing.assert_allclose(other[n0:], f[0][n0:], rtol=1e-8)


def test_paper_strain_energy_depends_on_the_reference_axis():
    data = _coupled_beam("paper")
    f0 = solve_modes(build_structure(parse_model(data)), clamped="wing").frequencies_hz
    f1 = solve_modes(build_structure(parse_model(_moved_reference_axis(data, 0.37))),
                     clamped="wing").frequencies_hz  # fmt: skip
    assert np.max(np.abs(f1 / f0 - 1.0)) > 1e-3
    # With the e.a on the r.a the two forms are the same model.
    on_axis = uniform_beam(sections=40, cg_offset=0.2)
    paper = mutated(on_axis, lambda m: m.update(strain_energy="paper"))
    np.testing.assert_allclose(
        solve_modes(build_structure(parse_model(paper)), clamped="wing").frequencies_hz,
        solve_modes(build_structure(parse_model(on_axis)), clamped="wing").frequencies_hz,
        rtol=1e-12,
    )


def test_mirror_symmetric_aircraft_modes_are_symmetric_or_antisymmetric(toy):
    modes = solve_modes(toy, count=24)
    translation, rotation = node_motion_matrices(toy)
    position = toy.nodes.position
    S = np.diag([1.0, -1.0, 1.0])
    partner = [int(np.argmin(np.linalg.norm(position - S @ p, axis=1))) for p in position]
    for j, label in enumerate(modes.labels):
        d = modes.shapes[:, j]
        u, th = translation @ d, rotation @ d
        sign = {"symmetric": 1.0, "antisymmetric": -1.0}[label.symmetry]
        # Displacements are polar vectors, rotations axial ones.
        np.testing.assert_allclose(u[partner], sign * u @ S, atol=1e-9 * np.abs(u).max())
        np.testing.assert_allclose(th[partner], -sign * th @ S, atol=1e-9 * np.abs(th).max())


def test_symmetry_split_solution_has_the_frequencies_of_the_plain_one(toy):
    lam = scipy.linalg.eigh(toy.K, toy.M0, eigvals_only=True)
    modes = solve_modes(toy)
    np.testing.assert_allclose(modes.eigenvalues[6:], lam[6:], rtol=1e-9)


def test_asymmetric_aircraft_has_no_mirror_operator_and_unlabelled_symmetry():
    data = toy_aircraft()
    data["point_masses"][0]["mass"] = 310.0
    structure = build_structure(parse_model(data))
    assert mirror_operator(structure) is None
    assert all(label.symmetry is None for label in solve_modes(structure, count=5).labels)


def test_child_beam_moves_rigidly_with_its_parent_section(toy):
    aft = toy.beam("aft_fuselage")
    wing = toy.beam("right_wing")
    s = wing.component.parent_station
    nodes = toy.nodes
    on_wing = np.array([c == "right_wing" for c in nodes.component])
    for coordinate in range(aft.dofs.bending.start, aft.dofs.torsion.stop):
        q = np.zeros(toy.n_elastic)
        q[coordinate] = 1.0
        t, r, ea = aft.section_motion(np.array([s]))
        delta, theta = t[0] @ q, r[0] @ q
        expected = delta + np.cross(theta, nodes.position[on_wing] - ea[0])
        np.testing.assert_allclose(nodes.Phi[on_wing] @ q, expected, atol=1e-12)
        np.testing.assert_allclose(nodes.Theta[on_wing] @ q, np.broadcast_to(theta, expected.shape),
                                   atol=1e-12)  # fmt: skip


def test_component_frames_follow_sweep_dihedral_and_incidence():
    model = parse_model(toy_aircraft())
    right, left = (component_axes(model.component(n)) for n in ("right_wing", "left_wing"))
    S = np.diag([1.0, -1.0, 1.0])
    for name in ("span", "aft", "normal"):
        np.testing.assert_allclose(getattr(left, name), S @ getattr(right, name), atol=1e-15)
    # Sweep 15° puts the tip aft (−x), dihedral 3° up (−z), incidence 2° the nose up.
    assert right.span[0] < 0 and right.span[2] < 0
    np.testing.assert_allclose(np.degrees(np.arcsin(-right.span[2])), 3.0, rtol=1e-12)
    leading_edge = -right.aft
    assert leading_edge @ np.array([0.0, 0.0, -1.0]) > 0  # nose up
    # Positive twist raises the leading edge on both wings.
    for axes in (right, left):
        rise = np.cross(axes.twist, -axes.aft) @ axes.normal
        assert rise > 0.99


def test_reduced_model_keeps_the_retained_frequencies(toy):
    modes = solve_modes(toy)
    reduced = reduce_model(toy, modes, 18)
    assert reduced.M.shape == (24, 24)
    lam = scipy.linalg.eigh(reduced.K, reduced.M, eigvals_only=True)
    np.testing.assert_allclose(lam[:6], 0.0, atol=1e-7 * lam[6])
    np.testing.assert_allclose(lam[6:], modes.eigenvalues[6:24], rtol=1e-9)
    np.testing.assert_allclose(np.sqrt(lam[6:]) / (2 * np.pi), reduced.frequencies_hz, rtol=1e-9)


def test_clamped_component_vibrates_with_its_descendants_only(toy):
    modes = solve_modes(toy, clamped="aft_fuselage", count=6)
    moving = {
        b.name
        for b in toy.beams
        if np.abs(modes.shapes[6 + b.dofs.bending.start : 6 + b.dofs.torsion.stop]).max() > 0
    }
    assert moving == {"aft_fuselage", "right_wing", "left_wing", "right_tail", "left_tail", "fin"}
    assert np.all(modes.shapes[:6] == 0.0) and modes.n_rigid == 0


def test_shape_functions_the_sections_cannot_resolve_are_refused():
    # Ten sections, ten bending functions, the last section at the tip where every
    # clamped-free curvature vanishes: K has a null shape though M(0) is regular.
    data = uniform_beam(sections=10, bending=10, torsion=2)
    data["components"][0]["sections"]["inertia_chord"] = 0.05
    regular = build_structure(parse_model(data))
    assert solve_modes(regular, count=1).frequencies_hz[6] > 1.0
    data["components"][0]["sections"]["station"][-1] = 6.0
    with pytest.raises(StructureError, match="no strain energy") as error:
        build_structure(parse_model(data))
    assert error.value.field == "components[wing].shape_functions.bending"


def test_as_many_tail_shape_functions_as_sections_give_no_zero_mode():
    document = bundled_document("twinjet")
    tail = next(c for c in document["components"] if c["name"] == "right_tail")
    tail["shape_functions"] = {"bending": 20, "torsion": 2}
    modes = solve_modes(build_structure(parse_model(document)), count=4)
    assert modes.frequencies_hz[6] > 5.0  # the first W-B, 5.76 Hz


def _many_beams(count, sections=20):
    data = uniform_beam(sections=sections, bending=2, torsion=2)
    beam = data["components"][0]
    data["components"] = [{**beam, "name": f"w{i}", "origin": [float(i), 0.0, 0.0]}
                          for i in range(count)]  # fmt: skip
    return parse_model(data)


def test_memory_estimate_bounds_the_measured_peak():
    import tracemalloc

    from flexloads.structure import estimate_memory, model_size

    for aircraft in (_many_beams(40), parse_model(toy_aircraft())):
        tracemalloc.start()
        try:
            structure = build_structure(aircraft)
            solve_modes(structure, count=10)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert model_size(aircraft) == (len(structure.nodes.mass), structure.n_elastic)
        estimate = estimate_memory(aircraft)
        assert peak <= estimate <= 3.0 * peak


def test_model_too_large_for_the_memory_is_refused_before_assembly(monkeypatch, capsys):
    import flexloads.structure as structure_module
    from flexloads.cli import main

    needed = structure_module.estimate_memory(_many_beams(300))
    monkeypatch.setattr(structure_module, "available_memory", lambda: int(1.5 * needed))
    with pytest.raises(StructureError, match="GB available") as error:
        build_structure(_many_beams(300))
    assert error.value.field == "components"
    # The twin-jet needs about 2.4 MB: refused with 4 MB available, by the CLI in one line.
    monkeypatch.setattr(structure_module, "available_memory", lambda: 4_000_000)
    assert main(["mass", "twinjet"]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert err.startswith("flexloads: twinjet: components: 7 components, 154 mass nodes")
    monkeypatch.setattr(structure_module, "available_memory", lambda: 5_000_000)
    assert main(["mass", "twinjet"]) == 0
