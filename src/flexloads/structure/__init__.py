"""The structural model: beams, mass nodes, M(q), K and C in full order."""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from flexloads.model.schema import Aircraft
from flexloads.structure.beams import Beam, discretize
from flexloads.structure.damping import damping_matrix, held_damping_matrix
from flexloads.structure.inertia import Nodes, build_nodes, mass_matrix
from flexloads.structure.stiffness import stiffness_matrix

RIGID_NAMES = ("V_x", "V_y", "V_z", "Omega_x", "Omega_y", "Omega_z")

# A structure may take at most this fraction of the memory available when it is built:
# the modes, the flight model and the response need room of their own.
MEMORY_FRACTION = 0.5


class StructureError(ValueError):
    """A model that validates but cannot make a usable structure (e.g. a massless DOF).

    Parameters
    ----------
    field : str
        The part of the model at fault, e.g. ``components[wing].sections``.
    problem : str
        What is wrong.
    """

    def __init__(self, field: str, problem: str) -> None:
        self.field = field
        self.problem = problem
        super().__init__(f"{field}: {problem}")


@dataclass(frozen=True)
class Structure:
    """Full-order structural model of an aircraft.

    Attributes
    ----------
    aircraft : Aircraft
        The model it was built from.
    beams : tuple of Beam
        Discretized beams in tree order.
    nodes : Nodes
        Mass nodes with their kinematics.
    M0 : ndarray, shape (6 + n, 6 + n)
        Mass matrix at q = 0 (Eq. (1)).
    K : ndarray, shape (6 + n, 6 + n)
        Stiffness matrix (Eq. (11)); rigid rows and columns are zero.
    C : ndarray, shape (6 + n, 6 + n)
        Damping matrix of the free aircraft; rigid rows and columns are zero (see
        `held_damping` for a clamped component).
    """

    aircraft: Aircraft
    beams: tuple[Beam, ...]
    nodes: Nodes
    M0: NDArray[np.float64]
    K: NDArray[np.float64]
    C: NDArray[np.float64]

    @property
    def n_elastic(self) -> int:
        """Number of elastic coordinates n."""
        return self.beams[0].n_elastic

    @property
    def coordinate_names(self) -> tuple[str, ...]:
        """Names of the entries of V = [V_f, Ω_f, s], e.g. ``right_wing.torsion.2``."""
        names = [""] * self.n_elastic
        for b in self.beams:
            d = b.dofs
            dofs = (("bending", d.bending), ("lateral", d.lateral), ("torsion", d.torsion))
            for label, dof in dofs:
                if dof is None:
                    continue
                for j, i in enumerate(range(dof.start, dof.stop)):
                    names[i] = f"{b.name}.{label}.{j + 1}"
        return RIGID_NAMES + tuple(names)

    def beam(self, name: str) -> Beam:
        """The beam of component `name`.

        Parameters
        ----------
        name : str
            Component name.

        Returns
        -------
        Beam
            The discretized beam.
        """
        for b in self.beams:
            if b.name == name:
                return b
        raise KeyError(name)

    def held_damping(self, coordinates: ArrayLike) -> NDArray[np.float64]:
        """Damping of some elastic coordinates with the rigid body and the others held.

        `C` is the free aircraft's; a component clamped at its root (or the restrained
        aircraft) has shape functions of its own, and ``modal`` damping gives each of
        them the model's ratio (`flexloads.structure.damping.held_damping_matrix`).

        Parameters
        ----------
        coordinates : array_like of int, shape (m,)
            Indices into s (0-based) of the coordinates that move.

        Returns
        -------
        ndarray, shape (m, m)
            Damping over those coordinates (N·s/m per unit s).
        """
        return held_damping_matrix(self.K, self.M0, self.aircraft.damping, coordinates)

    def mass_matrix(self, q: ArrayLike | None = None) -> NDArray[np.float64]:
        """M(q) (Eq. (1)); q = 0 gives `M0`.

        Parameters
        ----------
        q : array_like, shape (n,), optional
            Elastic coordinates.

        Returns
        -------
        ndarray, shape (6 + n, 6 + n)
            The mass matrix.
        """
        return mass_matrix(self.nodes, q)


def _check_mass_matrix(M0: NDArray[np.float64], beams: tuple[Beam, ...]) -> None:
    # A coordinate with no inertia makes M(0) singular and every later stage meaningless.
    lam, vectors = np.linalg.eigh(M0)
    if lam[0] > 1e-12 * lam[-1]:
        return
    null = vectors[:, 0]
    if np.linalg.norm(null[6:]) < 1e-3 * np.linalg.norm(null):
        raise StructureError("point_masses", "the aircraft has no mass to move rigidly")
    j = 6 + int(np.argmax(np.abs(null[6:])))
    for b in beams:
        d = b.dofs
        for label, dof in (("bending", d.bending), ("lateral bending", d.lateral),
                           ("torsion", d.torsion)):  # fmt: skip
            if dof is not None and dof.start <= j - 6 < dof.stop:
                raise StructureError(
                    f"components[{b.name}].sections",
                    f"no inertia in {label}: the mass matrix M(0) is singular (give rotary "
                    "inertias or c.g. offsets, and at least as many sections as shape "
                    "functions)",
                )
    raise StructureError("components", "the mass matrix M(0) is singular")


def _check_stiffness(
    K: NDArray[np.float64], M0: NDArray[np.float64], beams: tuple[Beam, ...]
) -> None:
    # Each beam clamped at its root must be stiff in every shape it can take: a shape with
    # no strain energy (shape functions the section quadrature cannot tell apart) would be
    # an elastic mode at 0 Hz. M0 is positive definite here, so are its principal blocks.
    for b in beams:
        d = b.dofs
        blocks = [(key, dof) for key, dof in (("bending", d.bending), ("bending", d.lateral),
                  ("torsion", d.torsion)) if dof is not None]  # fmt: skip
        idx = np.concatenate([np.arange(6 + dof.start, 6 + dof.stop) for _, dof in blocks])
        sub = np.ix_(idx, idx)
        lam, vectors = scipy.linalg.eigh(K[sub], M0[sub])
        if lam[0] > 1e-12 * lam[-1]:
            continue
        keys = [key for key, dof in blocks for _ in range(dof.start, dof.stop)]
        key = keys[int(np.argmax(np.abs(vectors[:, 0])))]
        raise StructureError(
            f"components[{b.name}].shape_functions.{key}",
            f"a combination of the {key} shape functions has no strain energy at the "
            f"{len(b.station)} sections (an elastic mode at 0 Hz): use fewer shape "
            "functions or more sections",
        )


def model_size(aircraft: Aircraft) -> tuple[int, int]:
    """Mass nodes and elastic coordinates of a model, counted without assembling it.

    Parameters
    ----------
    aircraft : Aircraft
        A validated model.

    Returns
    -------
    nodes : int
        Number of mass nodes N (one per section, one per point mass).
    elastic : int
        Number of elastic coordinates n.
    """
    nodes = sum(len(c.sections.station) for c in aircraft.components)
    nodes += len(aircraft.point_masses)
    elastic = 0
    for c in aircraft.components:
        counts = aircraft.shape_function_counts(c)
        elastic += counts.bending * (2 if c.kind == "fuselage" else 1) + counts.torsion
    return nodes, elastic


def estimate_memory(aircraft: Aircraft) -> int:
    """Peak memory of building the structure and solving its modes, from its size alone.

    The node kinematics Φ_n, Θ_n, the products that assemble M(0) and the reflection
    y → −y of the modes are arrays of 3 N (6 + n) numbers (up to 13 of them at the peak),
    the dense matrices and their eigen-solutions (6 + n)²: the memory grows as N·n, as the
    square of the number of components. Measured with tracemalloc on the twin-jet, the
    test aircraft and uniform-beam models of 10 to 160 components
    (`tests/test_structure_invariants.py`), this estimate lies between 1.4 and 3 times the
    peak.

    Parameters
    ----------
    aircraft : Aircraft
        A validated model.

    Returns
    -------
    int
        Bytes.
    """
    nodes, elastic = model_size(aircraft)
    dof = 6 + elastic
    return 8 * (16 * 3 * nodes * dof + 16 * dof * dof)


def available_memory() -> int | None:
    """Memory available to this process now, or None where it cannot be found.

    Returns
    -------
    int or None
        Bytes: ``MemAvailable`` of /proc/meminfo on Linux, else the free physical pages.
    """
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, OSError, ValueError):
        return None


def _check_memory(aircraft: Aircraft) -> None:
    # Refuse before allocating: a model too large would otherwise end in a MemoryError or
    # the system's out-of-memory killer, after minutes of swapping.
    needed, available = estimate_memory(aircraft), available_memory()
    if available is None or needed <= MEMORY_FRACTION * available:
        return
    nodes, elastic = model_size(aircraft)
    raise StructureError(
        "components",
        f"{len(aircraft.components)} components, {nodes} mass nodes and {elastic} elastic "
        f"coordinates need about {needed / 1e9:.3g} GB to assemble, more than "
        f"{MEMORY_FRACTION:.0%} of the {available / 1e9:.3g} GB available: use fewer "
        "components, sections or shape functions (docs/model-file.md, Sizes)",
    )


def build_structure(aircraft: Aircraft) -> Structure:
    """Assemble the full-order structural model.

    Parameters
    ----------
    aircraft : Aircraft
        A validated model.

    Returns
    -------
    Structure
        Beams, nodes, M(0), K and C.

    Raises
    ------
    StructureError
        When M(0) is singular (a coordinate that carries no inertia), or a beam has a
        shape with no strain energy (more shape functions than its sections resolve),
        or when it would need more than `MEMORY_FRACTION` of the available memory.
    """
    _check_memory(aircraft)
    beams = discretize(aircraft)
    nodes = build_nodes(aircraft, beams)
    M0 = mass_matrix(nodes)
    K = stiffness_matrix(beams, aircraft.strain_energy)
    _check_mass_matrix(M0, beams)
    _check_stiffness(K, M0, beams)
    C = damping_matrix(K, M0, aircraft.damping)
    return Structure(aircraft=aircraft, beams=beams, nodes=nodes, M0=M0, K=K, C=C)


__all__ = [
    "MEMORY_FRACTION",
    "RIGID_NAMES",
    "Beam",
    "Nodes",
    "Structure",
    "StructureError",
    "available_memory",
    "build_structure",
    "estimate_memory",
    "model_size",
]
