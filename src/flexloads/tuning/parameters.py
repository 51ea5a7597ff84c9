"""Scale factors on a model: applying them, and the matrices they multiply.

K is linear in EI, EI_lateral, GJ and k, and M(0) is linear in the masses and rotary
inertias, so with non-overlapping factors p_j

    K(p) = K(1) + Σ_j (p_j − 1) K_j,    M(p) = M(1) + Σ_j (p_j − 1) M_j,

K_j and M_j being the contribution of what factor j scales. Eigenvalue sensitivities are
then exact: ∂λ/∂p_j = dᵀ (K_j − λ M_j) d for an M-normalized mode d.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexloads.model.loading import ModelError, parse_model
from flexloads.model.schema import Aircraft
from flexloads.structure import build_structure
from flexloads.tuning.targets import Parameter

_SECTION_COLUMNS = {
    "EI": ("EI",),
    "EI_lateral": ("EI_lateral",),
    "GJ": ("GJ",),
    "k": ("k",),
    "mass": ("mass", "inertia_span", "inertia_chord", "inertia_normal"),
}


def _selected(parameter: Parameter, station: Sequence[float]) -> list[bool]:
    if parameter.stations is None:
        return [True] * len(station)
    low, high = parameter.stations
    return [low <= r <= high for r in station]


def check_parameters(aircraft: Aircraft, parameters: Sequence[Parameter], source: str) -> None:
    """Check that every factor names existing items and that no two overlap.

    Parameters
    ----------
    aircraft : Aircraft
        The model to tune.
    parameters : sequence of Parameter
        The factors.
    source : str
        Targets file name, for errors.

    Raises
    ------
    ModelError
        Naming the parameter and the problem.
    """
    components = {c.name: c for c in aircraft.components}
    masses = {p.name for p in aircraft.point_masses}
    owner: dict[tuple[str, str, int], str] = {}
    for p in parameters:
        where = f"parameters[{p.name}]"
        for name in p.point_masses:
            if name not in masses:
                raise ModelError(source, f"{where}.point_masses", f"no point mass {name!r}")
            key = ("point_mass", name, 0)
            if key in owner:
                raise ModelError(source, where, f"overlaps parameter {owner[key]!r} on {name!r}")
            owner[key] = p.name
        for name in p.components:
            if name not in components:
                raise ModelError(source, f"{where}.components", f"no component {name!r}")
            c = components[name]
            if p.property == "EI_lateral" and c.kind != "fuselage":
                raise ModelError(source, where, f"{name!r} is not a fuselage: no EI_lateral")
            chosen = _selected(p, c.sections.station)
            if not any(chosen):
                raise ModelError(source, f"{where}.stations", f"selects no section of {name!r}")
            for i, flag in enumerate(chosen):
                for column in _SECTION_COLUMNS[p.property]:
                    key = (name, column, i)
                    if flag and key in owner:
                        raise ModelError(
                            source, where, f"overlaps parameter {owner[key]!r} on {name!r}"
                        )
                    if flag:
                        owner[key] = p.name


def _scaled_document(
    aircraft: Aircraft, parameters: Sequence[Parameter], factors: Sequence[float]
) -> dict[str, Any]:
    data = copy.deepcopy(aircraft.model_dump(mode="python", exclude_none=True))
    components = {c["name"]: c for c in data["components"]}
    masses = {p["name"]: p for p in data["point_masses"]}
    for p, factor in zip(parameters, factors, strict=True):
        for name in p.components:
            sections = components[name]["sections"]
            chosen = _selected(p, sections["station"])
            for column in _SECTION_COLUMNS[p.property]:
                values = list(sections[column])
                sections[column] = [
                    v * factor if f else v for v, f in zip(values, chosen, strict=True)
                ]
        for name in p.point_masses:
            masses[name]["mass"] *= factor
            masses[name]["inertia"] = [v * factor for v in masses[name]["inertia"]]
    return data


def apply_factors(
    aircraft: Aircraft, parameters: Sequence[Parameter], factors: Sequence[float]
) -> Aircraft:
    """The model with every factor applied to what it scales.

    Parameters
    ----------
    aircraft : Aircraft
        The model.
    parameters : sequence of Parameter
        The factors' definitions.
    factors : sequence of float
        Their values (-), one per parameter.

    Returns
    -------
    Aircraft
        A new, validated model.
    """
    return parse_model(_scaled_document(aircraft, parameters, factors), aircraft.name)


@dataclass(frozen=True)
class ParameterMatrices:
    """K(1), M(1) and the parts K_j, M_j each factor multiplies.

    Attributes
    ----------
    K, M : ndarray, shape (6 + n, 6 + n)
        Stiffness and mass matrix M(0) of the model at all factors 1.
    K_parts, M_parts : ndarray, shape (n_parameters, 6 + n, 6 + n)
        ∂K/∂p_j and ∂M/∂p_j.
    """

    K: NDArray[np.float64]
    M: NDArray[np.float64]
    K_parts: NDArray[np.float64]
    M_parts: NDArray[np.float64]

    def at(self, factors: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """K(p) and M(p).

        Parameters
        ----------
        factors : ndarray, shape (n_parameters,)
            Factor values p (-).

        Returns
        -------
        K, M : ndarray, shape (6 + n, 6 + n)
            The matrices at p.
        """
        shift = np.asarray(factors, dtype=float) - 1.0
        return (
            self.K + np.tensordot(shift, self.K_parts, axes=1),
            self.M + np.tensordot(shift, self.M_parts, axes=1),
        )


def parameter_matrices(aircraft: Aircraft, parameters: Sequence[Parameter]) -> ParameterMatrices:
    """Assemble K, M(0) and their derivatives with respect to each factor.

    Parameters
    ----------
    aircraft : Aircraft
        The model (all factors 1).
    parameters : sequence of Parameter
        The factors.

    Returns
    -------
    ParameterMatrices
        The matrices; exact because K and M are linear in what the factors scale.

    Raises
    ------
    ModelError
        For parameters that name unknown items or overlap (see `check_parameters`).
    """
    check_parameters(aircraft, parameters, "<parameters>")
    base = build_structure(aircraft)
    K_parts, M_parts = [], []
    for j in range(len(parameters)):
        doubled = np.ones(len(parameters))
        doubled[j] = 2.0
        other = build_structure(apply_factors(aircraft, parameters, doubled.tolist()))
        K_parts.append(other.K - base.K)
        M_parts.append(other.M0 - base.M0)
    return ParameterMatrices(base.K, base.M0, np.array(K_parts), np.array(M_parts))
