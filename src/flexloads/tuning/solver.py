"""Model updating: scale factors that make the model's frequencies match measured ones.

A bounded least-squares problem on the weighted relative frequency errors
r_i = w_i (f_i(p) / f_i* − 1), with the analytic Jacobian from the eigenvalue
sensitivities ∂λ/∂p = dᵀ(∂K/∂p − λ ∂M/∂p)d (`flexloads.tuning.parameters`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares

from flexloads.mode_tracking import mac_matrix, track_modes
from flexloads.model.loading import ModelError
from flexloads.model.schema import Aircraft
from flexloads.modes import Modes, find_label, reflection_matrix, solve_modes
from flexloads.structure import build_structure
from flexloads.tuning.parameters import (
    ParameterMatrices,
    apply_factors,
    check_parameters,
    parameter_matrices,
)
from flexloads.tuning.targets import TuningSpec


@dataclass(frozen=True)
class TargetResult:
    """How one target came out.

    Attributes
    ----------
    target_hz : float
        The measured frequency (Hz).
    before_hz, after_hz : float
        The paired mode's frequency before and after tuning (Hz).
    mode_before, mode_after : int
        Its row in ``flexloads modes`` (1-based, rigid-body modes included).
    label_after : str
        Its label after tuning.
    mac : float
        MAC between the paired modes before and after (-).
    """

    target_hz: float
    before_hz: float
    after_hz: float
    mode_before: int
    mode_after: int
    label_after: str
    mac: float


@dataclass(frozen=True)
class TuningResult:
    """The outcome of `tune`.

    Attributes
    ----------
    factors : dict of str to float
        The tuned factor of each parameter (-).
    at_bound : tuple of str
        Parameters whose factor ended on a bound.
    targets : tuple of TargetResult
        Each target before and after.
    aircraft : Aircraft
        The tuned model.
    cost : float
        ½ Σ r_i² at the solution.
    evaluations : int
        Number of eigen-solutions.
    """

    factors: dict[str, float]
    at_bound: tuple[str, ...]
    targets: tuple[TargetResult, ...]
    aircraft: Aircraft
    cost: float
    evaluations: int


def mac(a: NDArray[np.float64], b: NDArray[np.float64], M: NDArray[np.float64]) -> float:
    """Modal assurance criterion of two mode shapes, weighted by the mass matrix.

    Parameters
    ----------
    a, b : ndarray, shape (6 + n,)
        Mode shapes.
    M : ndarray, shape (6 + n, 6 + n)
        Mass matrix.

    Returns
    -------
    float
        (aᵀMb)² / ((aᵀMa)(bᵀMb)), between 0 and 1.
    """
    return float(mac_matrix(a[:, None], b[:, None], M)[0, 0])


def eigenvalue_sensitivities(
    modes: Modes, matrices: ParameterMatrices, which: NDArray[np.int_]
) -> NDArray[np.float64]:
    """∂λ/∂p_j = dᵀ(K_j − λ M_j)d for M-normalized modes.

    Parameters
    ----------
    modes : Modes
        Eigen-solution at the current factors (shapes normalized with the current M).
    matrices : ParameterMatrices
        K_j and M_j.
    which : ndarray of int
        Columns of `modes.shapes` to differentiate.

    Returns
    -------
    ndarray, shape (len(which), n_parameters)
        Sensitivities (rad²/s² per unit factor).
    """
    D = modes.shapes[:, which]
    lam = modes.eigenvalues[which]
    dK = np.einsum("ai,jab,bi->ij", D, matrices.K_parts, D)
    dM = np.einsum("ai,jab,bi->ij", D, matrices.M_parts, D)
    return dK - lam[:, None] * dM


class _Problem:
    # The least-squares residual and Jacobian, sharing one eigen-solution per point.
    def __init__(self, aircraft: Aircraft, spec: TuningSpec, source: str) -> None:
        self.spec = spec
        self.source = source
        self.structure = build_structure(aircraft)
        self.matrices = parameter_matrices(aircraft, spec.parameters)
        # The geometry is fixed, so the mirror map is too; symmetry of K and M is
        # still checked at every point (a factor on one side breaks it).
        self.reflection = reflection_matrix(self.structure)
        self.initial = self._modes(np.ones(len(spec.parameters)))
        self.reference = []  # the paired initial mode of each target
        for i, t in enumerate(spec.targets):
            self.reference.append(self._pair_initial(i, t))
        self.tracked = self.initial.shapes[:, self.reference]
        self.evaluations = 0
        self._cache: tuple[bytes, Modes, NDArray[np.int_]] | None = None

    def _modes(self, factors: NDArray[np.float64]) -> Modes:
        K, M = self.matrices.at(factors)
        structure = dataclasses.replace(self.structure, K=K, M0=M)
        return solve_modes(structure, clamped=self.spec.options.clamped, reflection=self.reflection)

    def _pair_initial(self, i: int, target) -> int:
        where = f"targets[{i}]"
        modes = self.initial
        if target.index is not None:
            if not modes.n_rigid < target.index <= len(modes.labels):
                raise ModelError(self.source, f"{where}.index",
                                 f"{target.index} is not an elastic mode (rows "
                                 f"{modes.n_rigid + 1} to {len(modes.labels)})")  # fmt: skip
            return target.index - 1
        found = find_label(modes.labels, target.mode)
        if found is None:
            raise ModelError(self.source, f"{where}.mode", f"no mode labelled {target.mode!r}")
        return found

    def paired(self, factors: NDArray[np.float64]) -> tuple[Modes, NDArray[np.int_]]:
        key = np.asarray(factors, dtype=float).tobytes()
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1], self._cache[2]
        modes = self._modes(factors)
        self.evaluations += 1
        _, M = self.matrices.at(factors)
        chosen = np.zeros(len(self.spec.targets), dtype=int)
        by_index = [i for i, t in enumerate(self.spec.targets) if t.mode is None]
        for i, t in enumerate(self.spec.targets):
            if t.mode is not None:
                # By the primary label: a coupled partner may come and go while tuning.
                found = find_label(modes.labels, t.mode)
                if found is None:
                    raise ModelError(self.source, f"targets[{i}].mode",
                                     f"the mode labelled {t.mode!r} was lost while tuning; "
                                     "pair it by index instead")  # fmt: skip
                chosen[i] = found
        if by_index:
            # Follow each mode by its shape from the last point evaluated (modes may cross),
            # one mode per target: an assignment on the MAC matrix.
            elastic = modes.shapes[:, modes.n_rigid :]
            columns, macs = track_modes(self.tracked[:, by_index], elastic, M)
            for r, c in enumerate(columns):
                i = by_index[r]
                if macs[r] < self.spec.options.min_mac:
                    raise ModelError(self.source, f"targets[{i}].index",
                                     f"no mode resembles mode {self.reference[i] + 1} any more "
                                     f"(best MAC {macs[r]:.2f})")  # fmt: skip
                chosen[i] = modes.n_rigid + c
            self.tracked = modes.shapes[:, chosen]
        which = np.array(chosen)
        self._cache = (key, modes, which)
        return modes, which

    def _weights(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        w = np.array([t.weight for t in self.spec.targets])
        f_star = np.array([t.frequency_hz for t in self.spec.targets])
        return w, f_star

    def residual(self, factors: NDArray[np.float64]) -> NDArray[np.float64]:
        modes, which = self.paired(factors)
        w, f_star = self._weights()
        return w * (modes.frequencies_hz[which] / f_star - 1.0)

    def jacobian(self, factors: NDArray[np.float64]) -> NDArray[np.float64]:
        modes, which = self.paired(factors)
        w, f_star = self._weights()
        dlam = eigenvalue_sensitivities(modes, self.matrices, which)
        lam = modes.eigenvalues[which]
        # f = √λ / 2π, so ∂f/∂p = ∂λ/∂p / (4π √λ) = f ∂λ/∂p / (2λ).
        df = modes.frequencies_hz[which][:, None] * dlam / (2.0 * lam[:, None])
        return (w / f_star)[:, None] * df


def tune(aircraft: Aircraft, spec: TuningSpec, source: str = "<targets>") -> TuningResult:
    """Find the factors that make the model's frequencies match the targets.

    Parameters
    ----------
    aircraft : Aircraft
        The model before tuning (all factors 1).
    spec : TuningSpec
        Targets, parameters and options.
    source : str, optional
        Targets file name, for errors.

    Returns
    -------
    TuningResult
        Factors, before/after frequencies and the tuned model.

    Raises
    ------
    ModelError
        For a parameter or target that does not fit the model, or a target whose mode is
        lost while tuning.
    """
    if spec.options.clamped is not None and spec.options.clamped not in [
        c.name for c in aircraft.components
    ]:
        raise ModelError(source, "options.clamped", f"no component {spec.options.clamped!r}")
    check_parameters(aircraft, spec.parameters, source)
    problem = _Problem(aircraft, spec, source)
    low = np.array([p.bounds[0] for p in spec.parameters])
    high = np.array([p.bounds[1] for p in spec.parameters])
    x0 = np.ones(len(spec.parameters))
    # A bound of exactly 1 must still leave least_squares a strictly feasible start.
    x0 = np.clip(x0, low + 1e-12 * (high - low), high - 1e-12 * (high - low))
    tol = spec.options.tolerance
    solution = least_squares(
        problem.residual, x0, jac=problem.jacobian, bounds=(low, high), method="trf",
        x_scale="jac", xtol=tol, ftol=tol, gtol=tol, max_nfev=200,
    )  # fmt: skip
    factors = solution.x
    modes_after, which_after = problem.paired(factors)
    _, M_after = problem.matrices.at(factors)
    results = []
    for t, ref, j in zip(spec.targets, problem.reference, which_after, strict=True):
        results.append(
            TargetResult(
                target_hz=t.frequency_hz,
                before_hz=float(problem.initial.frequencies_hz[ref]),
                after_hz=float(modes_after.frequencies_hz[j]),
                mode_before=ref + 1,
                mode_after=int(j) + 1,
                label_after=modes_after.labels[j].text,
                mac=mac(modes_after.shapes[:, j], problem.initial.shapes[:, ref], M_after),
            )
        )
    span = high - low
    at_bound = tuple(
        p.name
        for p, x, lo, hi, s in zip(spec.parameters, factors, low, high, span, strict=True)
        if min(x - lo, hi - x) < 1e-9 * max(s, 1.0)
    )
    return TuningResult(
        factors={p.name: float(x) for p, x in zip(spec.parameters, factors, strict=True)},
        at_bound=at_bound,
        targets=tuple(results),
        aircraft=apply_factors(aircraft, spec.parameters, factors),
        cost=float(solution.cost),
        evaluations=problem.evaluations,
    )
