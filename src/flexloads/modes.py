"""Aircraft shape functions: the eigen-solution [K − λ M(0)] d = 0, its classification
(predominant component, bending or torsion, symmetric or antisymmetric, as in Table 3 of
the paper) and the modal reduction to N retained shape functions.

On a mirror-symmetric aircraft the reflection y → −y is found as a matrix P on the
generalized coordinates and the eigenproblem is solved in its symmetric and antisymmetric
subspaces separately, so that nearly coincident symmetric and antisymmetric modes never
mix.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from flexloads.mass_properties import mass_properties
from flexloads.structure import Structure
from flexloads.structure.beams import skew
from flexloads.structure.geometry import descendants

GROUP_OF_KIND = {"fuselage": "F", "wing": "W", "horizontal_tail": "H", "vertical_tail": "V"}
_ORDINALS = ("First", "Second", "Third", "Fourth", "Fifth", "Sixth", "Seventh", "Eighth",
             "Ninth", "Tenth")  # fmt: skip
_RIGID_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
_REFLECT = np.diag([1.0, -1.0, 1.0])


# A mode is labelled by two components when the second holds at least this fraction of the
# first one's strain energy (docs/theory.md, "Labels"): the leader then has at most 54 % of the
# pair's energy, and the gap on the tuned twin-jet (0.93 and above against 0.80 and below)
# keeps the labels from flipping with small model changes.
COUPLED_SHARE_RATIO = 0.85


@dataclass(frozen=True)
class ModeLabel:
    """What a mode predominantly is.

    Attributes
    ----------
    group : str
        "F", "W", "H", "V" (fuselage, wings, horizontal tail, vertical tail) or "rigid": the
        primary component, the one holding the largest share of strain energy.
    deformation : str
        "bending", "torsion", or the rigid motion ("surge", ..., "yaw").
    symmetry : str or None
        "symmetric", "antisymmetric", or None where the aircraft has no mirror symmetry.
    order : int
        1 for the first mode of this group, deformation and symmetry, 2 for the second...
        (counted by the primary component, coupled or not).
    partner : tuple of (str, str), or None
        (group, deformation) of the second component where no component dominates (its
        strain energy at least `COUPLED_SHARE_RATIO` times the primary one's); None otherwise.
    """

    group: str
    deformation: str
    symmetry: str | None
    order: int
    partner: tuple[str, str] | None = None

    @property
    def primary_text(self) -> str:
        """The label of the primary component alone, e.g. "First symmetric H-B"."""
        if self.group == "rigid":
            return f"Rigid-body {self.deformation}"
        ordinal = _ORDINALS[self.order - 1] if self.order <= len(_ORDINALS) else f"{self.order}th"
        # Table 3 says "asymmetric" for antisymmetric.
        sym = {"symmetric": " symmetric", "antisymmetric": " asymmetric", None: ""}[self.symmetry]
        return f"{ordinal}{sym} {self.group}-{self.deformation[0].upper()}"

    @property
    def text(self) -> str:
        """The label in the words of Table 3, e.g. "First asymmetric W-B", or with both
        components where neither dominates, e.g. "First symmetric H-B/F-B"."""
        if self.partner is None:
            return self.primary_text
        group, deformation = self.partner
        return f"{self.primary_text}/{group}-{deformation[0].upper()}"


def find_label(labels: tuple[ModeLabel, ...] | list[ModeLabel], text: str) -> int | None:
    """Index of the mode a label names, by its primary component.

    "First symmetric H-B" and "First symmetric H-B/F-B" both name the mode whose primary
    label is "First symmetric H-B", whether it is coupled or not: the partner comes and goes
    as a mode's strain-energy split crosses `COUPLED_SHARE_RATIO` (in tuning, say), the
    primary label with its ordinal is unique.

    Parameters
    ----------
    labels : sequence of ModeLabel
        The labels of the modes, in order.
    text : str
        A label as `ModeLabel.text` or `ModeLabel.primary_text` writes it.

    Returns
    -------
    int or None
        0-based index into `labels`, or None where no mode has that primary label.
    """
    primary = text.split("/", 1)[0].strip()
    for i, label in enumerate(labels):
        if label.primary_text == primary:
            return i
    return None


@dataclass(frozen=True)
class Modes:
    """Eigen-solution of the structure.

    Attributes
    ----------
    eigenvalues : ndarray, shape (m,)
        λ = ω² (rad²/s²), ascending; the rigid-body modes (free aircraft) first, at zero.
    shapes : ndarray, shape (6 + n, m)
        Mode shapes over V = [V_f, Ω_f, s], normalized to dᵀ M(0) d = 1.
    labels : tuple of ModeLabel
        Classification of each mode.
    n_rigid : int
        Number of rigid-body modes (6 for the free aircraft, 0 when clamped).
    clamped : str or None
        Component clamped at its root, or None for the free aircraft.
    energy : tuple of dict
        Per mode, the fraction of its strain energy in each (group, "bending"/"torsion").
    """

    eigenvalues: NDArray[np.float64]
    shapes: NDArray[np.float64]
    labels: tuple[ModeLabel, ...]
    n_rigid: int
    clamped: str | None
    energy: tuple[dict[tuple[str, str], float], ...]

    @property
    def frequencies_hz(self) -> NDArray[np.float64]:
        """Natural frequencies (Hz); rigid-body modes exactly zero."""
        f = np.sqrt(np.clip(self.eigenvalues, 0.0, None)) / (2.0 * np.pi)
        f[: self.n_rigid] = 0.0
        return f

    @property
    def elastic_shapes(self) -> NDArray[np.float64]:
        """Shapes of the elastic modes only, shape (6 + n, m − n_rigid)."""
        return self.shapes[:, self.n_rigid :]


@dataclass(frozen=True)
class ReducedModel:
    """The structure reduced to retained aircraft shape functions.

    The free aircraft keeps V_f and Ω_f as they are and writes q = D_e ξ, D_e the
    elastic part of the N lowest elastic shape functions, so V = T [V_f, Ω_f, η] with
    T = blockdiag(I₆, D_e) (the paper: 6 + 18 = 24 DOF). A clamped component has no
    rigid part: T = D.

    Attributes
    ----------
    basis : ndarray, shape (6 + n, n_rigid + N)
        The transformation T.
    M, K, C : ndarray, shape (n_rigid + N, n_rigid + N)
        Tᵀ M(0) T, Tᵀ K T, Tᵀ C T.
    frequencies_hz : ndarray, shape (N,)
        Frequencies of the retained elastic shape functions (Hz).
    labels : tuple of ModeLabel
        Their classification.
    n_rigid : int
        6 for the free aircraft, 0 for a clamped component.
    """

    basis: NDArray[np.float64]
    M: NDArray[np.float64]
    K: NDArray[np.float64]
    C: NDArray[np.float64]
    frequencies_hz: NDArray[np.float64]
    labels: tuple[ModeLabel, ...]
    n_rigid: int

    def expand(self, reduced: NDArray[np.float64]) -> NDArray[np.float64]:
        """Full-order vectors from reduced ones, V = T v.

        Parameters
        ----------
        reduced : ndarray, shape (n_rigid + N,) or (n_rigid + N, k)
            Reduced coordinates or velocities.

        Returns
        -------
        ndarray, shape (6 + n,) or (6 + n, k)
            Full-order vectors.
        """
        return self.basis @ reduced


def node_motion_matrices(structure: Structure) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Displacement and rotation of every node per unit V-coordinate, rigid part included.

    Parameters
    ----------
    structure : Structure
        The structural model.

    Returns
    -------
    translation, rotation : ndarray, shape (N, 3, 6 + n)
        For a vector d over V, the node displacements are ``translation @ d`` (m) and
        rotations ``rotation @ d`` (rad): a rigid translation, a rigid rotation about O_f,
        plus the elastic Φ_n, Θ_n.
    """
    nodes = structure.nodes
    N = len(nodes.mass)
    translation = np.zeros((N, 3, 6 + structure.n_elastic))
    rotation = np.zeros_like(translation)
    translation[:, :, 0:3] = np.eye(3)
    translation[:, :, 3:6] = -skew(nodes.position)
    translation[:, :, 6:] = nodes.Phi
    rotation[:, :, 3:6] = np.eye(3)
    rotation[:, :, 6:] = nodes.Theta
    return translation, rotation


def reflection_matrix(structure: Structure, tol: float = 1e-8) -> NDArray[np.float64] | None:
    """The reflection y → −y as a matrix on V, from the geometry and kinematics alone.

    P maps a vector d to its mirror image: the motion of the mirror node m(n) under P d
    is the reflection of the motion of node n under d. It exists when every node has a
    mirror node of the same mass and the kinematics are mirror images; whether M(0) and
    K are symmetric too is checked by `mirror_operator`.

    Parameters
    ----------
    structure : Structure
        The structural model.
    tol : float, optional
        Relative tolerance of the checks.

    Returns
    -------
    ndarray, shape (6 + n, 6 + n) or None
        P (with P² = I), or None.
    """
    nodes = structure.nodes
    position = nodes.position
    size = max(float(np.abs(position).max()), 1.0)
    mirrored = position @ _REFLECT
    distance, partner = cKDTree(position).query(mirrored)
    if np.any(distance > 1e-9 * size) or not np.allclose(
        nodes.mass[partner], nodes.mass, rtol=1e-9
    ):
        return None
    translation, rotation = node_motion_matrices(structure)
    lever = size  # rotations weighted like displacements over the aircraft's size
    A = np.concatenate([translation[partner], lever * rotation[partner]], axis=1)
    B = np.concatenate([_REFLECT @ translation, -lever * (_REFLECT @ rotation)], axis=1)
    A2, B2 = A.reshape(-1, A.shape[-1]), B.reshape(-1, B.shape[-1])
    # Normal equations: A has full column rank (the nodes determine the coordinates).
    try:
        P = np.linalg.solve(A2.T @ A2, A2.T @ B2)
    except np.linalg.LinAlgError:
        return None
    if np.linalg.norm(A2 @ P - B2) > tol * max(float(np.linalg.norm(B2)), 1.0):
        return None
    # Normally a signed permutation: clean its round-off so that P² = I exactly.
    rounded = np.round(P)
    return np.asarray(rounded if np.allclose(P, rounded, atol=1e-6) else P, dtype=np.float64)


def mirror_operator(
    structure: Structure, reflection: NDArray[np.float64] | None = None, tol: float = 1e-8
) -> NDArray[np.float64] | None:
    """The reflection y → −y, when the whole aircraft (M(0) and K too) is mirror-symmetric.

    Parameters
    ----------
    structure : Structure
        The structural model.
    reflection : ndarray, optional
        `reflection_matrix` of the structure, if already known.
    tol : float, optional
        Relative tolerance of the symmetry checks.

    Returns
    -------
    ndarray, shape (6 + n, 6 + n) or None
        P, or None for an aircraft without mirror symmetry.
    """
    P = reflection_matrix(structure, tol) if reflection is None else reflection
    if P is None:
        return None
    for X in (structure.M0, structure.K):
        if np.linalg.norm(P.T @ X @ P - X) > tol * max(float(np.linalg.norm(X)), 1e-300):
            return None
    return P


def _eigen_by_symmetry(
    K: NDArray[np.float64], M: NDArray[np.float64], P: NDArray[np.float64] | None
) -> tuple[NDArray[np.float64], NDArray[np.float64], list[str | None]]:
    if P is None:
        lam, D = scipy.linalg.eigh(K, M)
        return lam, D, [None] * len(lam)
    # P is a signed permutation (orthogonal, symmetric): its ±1 eigenvectors split V.
    w, U = np.linalg.eigh(0.5 * (P + P.T))
    lams, shapes, syms = [], [], []
    for sign, name in ((1.0, "symmetric"), (-1.0, "antisymmetric")):
        basis = U[:, np.isclose(w, sign)]
        if basis.shape[1] == 0:
            continue
        lam, D = scipy.linalg.eigh(basis.T @ K @ basis, basis.T @ M @ basis)
        lams.append(lam)
        shapes.append(basis @ D)
        syms += [name] * len(lam)
    lam = np.concatenate(lams)
    D = np.concatenate(shapes, axis=1)
    order = np.argsort(lam, kind="stable")
    return lam[order], D[:, order], [syms[i] for i in order]


def _rigid_body_modes(M0: NDArray[np.float64]) -> NDArray[np.float64]:
    # Translations, and rotations about the c.g. along the principal axes: M-orthogonal.
    properties = mass_properties(M0)
    cg = properties.cg
    _, axes = np.linalg.eigh(properties.inertia)
    # Order the principal axes as roll, pitch, yaw by their largest body-axis component.
    axes = axes[:, np.argsort([int(np.argmax(np.abs(axes[:, i]))) for i in range(3)])]
    axes = axes * np.sign(np.diag(axes))
    n = M0.shape[0]
    D = np.zeros((n, 6))
    D[0:3, 0:3] = np.eye(3)
    for i in range(3):
        omega = axes[:, i]
        D[0:3, 3 + i] = np.cross(cg, omega)  # V = −Ω × c: rotation about the c.g.
        D[3:6, 3 + i] = omega
    return D / np.sqrt(np.einsum("ij,ik,kj->j", D, M0, D))


def _strain_energy_split(
    structure: Structure, shapes: NDArray[np.float64]
) -> list[dict[tuple[str, str], float]]:
    Kd = structure.K @ shapes
    per_coordinate = shapes * Kd  # sums to dᵀ K d per column; coupling split evenly
    out = []
    for j in range(shapes.shape[1]):
        total = per_coordinate[:, j].sum()
        split: dict[tuple[str, str], float] = {}
        for b in structure.beams:
            group = GROUP_OF_KIND[b.component.kind]
            d = b.dofs
            bending = per_coordinate[6 + d.bending.start : 6 + d.bending.stop, j].sum()
            if d.lateral is not None:
                bending += per_coordinate[6 + d.lateral.start : 6 + d.lateral.stop, j].sum()
            torsion = per_coordinate[6 + d.torsion.start : 6 + d.torsion.stop, j].sum()
            for key, value in (((group, "bending"), bending), ((group, "torsion"), torsion)):
                split[key] = split.get(key, 0.0) + (value / total if total > 0 else 0.0)
        out.append(split)
    return out


def _label(
    split: dict[tuple[str, str], float],
) -> tuple[str, str, tuple[str, str] | None]:
    groups: dict[str, float] = {}
    for (group, _), value in split.items():
        groups[group] = groups.get(group, 0.0) + value

    def deformation(group: str) -> str:
        return "bending" if split[(group, "bending")] >= split[(group, "torsion")] else "torsion"

    # Stable sort: on an exact tie the first group in the structure's beam order leads, as
    # max() chose before coupled labels existed.
    ranked = sorted(groups, key=lambda g: -groups[g])
    first = ranked[0]
    partner = None
    if len(ranked) > 1 and groups[first] > 0.0:
        second = ranked[1]
        if groups[second] >= COUPLED_SHARE_RATIO * groups[first]:
            partner = (second, deformation(second))
    return first, deformation(first), partner


def clamped_coordinates(structure: Structure, clamped: str) -> NDArray[np.int_]:
    """Indices into s of a component's coordinates and its descendants'.

    Parameters
    ----------
    structure : Structure
        The structural model.
    clamped : str
        Component clamped at its root.

    Returns
    -------
    ndarray of int, shape (m,)
        Sorted 0-based indices of the coordinates that move when it is clamped.
    """
    names = descendants(structure.aircraft, clamped)
    idx: list[int] = []
    for b in structure.beams:
        if b.name in names:
            d = b.dofs
            for dof in (d.bending, d.lateral, d.torsion):
                if dof is not None:
                    idx.extend(range(dof.start, dof.stop))
    return np.array(sorted(idx), dtype=int)


def solve_modes(
    structure: Structure,
    *,
    clamped: str | None = None,
    count: int | None = None,
    reflection: NDArray[np.float64] | None = None,
) -> Modes:
    """Aircraft shape functions of the free aircraft, or of one component clamped at its root.

    Parameters
    ----------
    structure : Structure
        The full-order structural model.
    clamped : str, optional
        Name of a component to clamp at its root; it and the components attached to it
        vibrate, everything else is held. Default: the free aircraft, whose first six
        modes are the rigid-body modes at zero frequency.
    count : int, optional
        Number of elastic modes to keep (default: all).
    reflection : ndarray, optional
        `reflection_matrix` of the structure, to save recomputing it when only M(0) and
        K change (as in tuning).

    Returns
    -------
    Modes
        Eigenvalues, M(0)-normalized shapes and their labels.
    """
    K, M0 = structure.K, structure.M0
    ndof = K.shape[0]
    if clamped is None:
        keep = np.arange(ndof)
        n_rigid = 6
    else:
        keep = 6 + clamped_coordinates(structure, clamped)
        n_rigid = 0
    P = mirror_operator(structure, reflection)
    if P is not None and clamped is not None:
        # Clamping one side breaks the symmetry unless P maps the kept set onto itself.
        sub = P[np.ix_(keep, keep)]
        P = sub if np.allclose(np.abs(sub).sum(axis=1), 1.0) else None
    lam, D_sub, symmetry = _eigen_by_symmetry(K[np.ix_(keep, keep)], M0[np.ix_(keep, keep)], P)
    D = np.zeros((ndof, len(lam)))
    D[keep] = D_sub
    if n_rigid:
        # K has exactly six zero eigenvalues; replace them by physical rigid-body modes.
        D = np.concatenate([_rigid_body_modes(M0), D[:, 6:]], axis=1)
        lam = np.concatenate([np.zeros(6), lam[6:]])
    if count is not None:
        lam, D = lam[: n_rigid + count], D[:, : n_rigid + count]
    # Sign: largest entry positive, so shapes are reproducible.
    signs = np.sign(D[np.argmax(np.abs(D), axis=0), np.arange(D.shape[1])])
    D = D * np.where(signs == 0, 1.0, signs)
    split = _strain_energy_split(structure, D)
    labels: list[ModeLabel] = []
    seen: dict[tuple[str, str, str | None], int] = {}
    for j in range(D.shape[1]):
        if j < n_rigid:
            # surge, heave, pitch are symmetric; sway, roll, yaw antisymmetric.
            sym = None if P is None else ("symmetric", "antisymmetric")[j % 2]
            labels.append(ModeLabel("rigid", _RIGID_NAMES[j], sym, 1))
            continue
        group, deformation, partner = _label(split[j])
        sym = symmetry[j] if j < len(symmetry) else None
        # Ordinals count by the primary component, so a primary label stays unique.
        key = (group, deformation, sym)
        seen[key] = seen.get(key, 0) + 1
        labels.append(ModeLabel(group, deformation, sym, seen[key], partner))
    return Modes(
        eigenvalues=lam,
        shapes=D,
        labels=tuple(labels),
        n_rigid=n_rigid,
        clamped=clamped,
        energy=tuple(split),
    )


def reduce_model(structure: Structure, modes: Modes, count: int) -> ReducedModel:
    """Reduce the structure to its `count` lowest elastic aircraft shape functions.

    Parameters
    ----------
    structure : Structure
        The full-order model the modes were solved for.
    modes : Modes
        Its eigen-solution.
    count : int
        Number N of elastic shape functions to retain (the paper: 18).

    Returns
    -------
    ReducedModel
        T, the reduced M, K, C and what the retained modes are.
    """
    available = modes.shapes.shape[1] - modes.n_rigid
    if not 1 <= count <= available:
        raise ValueError(f"count must be between 1 and {available}, got {count}")
    D = modes.shapes[:, modes.n_rigid : modes.n_rigid + count]
    if modes.n_rigid:
        T = np.zeros((D.shape[0], 6 + count))
        T[:6, :6] = np.eye(6)
        T[6:, 6:] = D[6:]
        C = T.T @ structure.C @ T
    else:
        T = D
        # A clamped component's shape functions have their own modal damping.
        idx = clamped_coordinates(structure, modes.clamped) if modes.clamped else None
        if idx is None:
            C = T.T @ structure.C @ T
        else:
            C = T[6 + idx].T @ structure.held_damping(idx) @ T[6 + idx]
    return ReducedModel(
        basis=T,
        M=T.T @ structure.M0 @ T,
        K=T.T @ structure.K @ T,
        C=C,
        frequencies_hz=modes.frequencies_hz[modes.n_rigid : modes.n_rigid + count],
        labels=modes.labels[modes.n_rigid : modes.n_rigid + count],
        n_rigid=modes.n_rigid,
    )
