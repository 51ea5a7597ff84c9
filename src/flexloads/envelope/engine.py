"""The batched gust-case engine: all 1-cosine cases of one flight point advance together.

The linear closed loop δẋ = (A − B G) δx + E w is discretized once, exactly for inputs held
over each step (`flexloads.simulate.discretize`), the input sampled at the middle of the
step as `flexloads.response.fly_gust` does. The cases advance in chunks of columns, block
of steps by block (`flexloads.envelope.recursion`): skipped before their gusts arrive, step
by step (one matrix–matrix product a step) while a gust is on the aircraft, the free
response lifted to one product a block otherwise; the strip gust inputs come from the
penetration delays by running sums over the strips in delay order; the outputs y = C δx + F w (D
closed into C, `flexloads.outputs.response_outputs`) are matrix products of each block,
reduced at once to running extremes: memory grows with cases × outputs, not with time.

Linearity: cases that differ only in amplitude (and sign) share one solution — the engine
solves each distinct (gradient, front, direction) at unit amplitude and scales the
extremes, a negative amplitude swapping max and min.

Correlated values: at the sample of each extreme of each output the engine keeps the
values of a chosen set of "correlated" outputs (by default every station load row), taken
from the block that holds each extreme that lasts (a chunk of cases keeps its last
`recursion.RING_SLOTS` blocks and reads a block's extremes as it leaves them), so that
memory grows with
cases × outputs × correlated outputs, never with time steps. An optional constant offset
per output (the trim's 1-g loads, `one_g_offset`) makes the extremes those of the total
load; amplitude and sign scale the increment only.

`run_gust_batch` runs a batch on the caller's time grid; `run_gust_sweep` chooses the step
and span of every gust (`flexloads.envelope.timestep`), runs one batch per distinct step,
checks the step against half of it (halving it until the peak loads agree, or refusing)
and records the step of each case and its estimated error.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from flexloads.dynamics.eom import FlightModel
from flexloads.dynamics.gust_inputs import strips_in_flight
from flexloads.dynamics.linearize import LinearModel
from flexloads.dynamics.trim import TrimResult
from flexloads.envelope.recursion import CHUNK, MAX_STEPS, Discrete, Work, advance
from flexloads.envelope.timestep import StepRule, gust_span, gust_step, ringing_frequencies
from flexloads.gust import OneMinusCosineGust
from flexloads.outputs import OutputMatrix, StationLoadOutputs, response_outputs
from flexloads.simulate import discretize

# Smallest peak a step check measures a change against, in the output's SI unit (1 mm,
# 1 mrad, 1 mN, 1e-3 deg, ...): below it a change is not a load.
PEAK_FLOOR = 1e-3


class StepNotConvergedError(ValueError):
    """A batch's time step whose peak loads do not settle as it is halved (no answer there).

    `run_gust_sweep` halves a batch's step until its peak loads agree with half of it, at
    most `StepRule.refinements` times, and otherwise refuses with this error; the envelope
    sweep adds the flight point and mass case to its message. The command line takes it,
    as a trim that did not converge, for good input without an answer (one line, exit
    status 1).
    """


# Elements of the largest temporary array of a block (rows × steps × chunk), an upper
# bound: blocks are at most `recursion.MAX_STEPS` steps; the outputs of the last
# `recursion.RING_SLOTS` blocks are kept (until the correlated rows at the extremes they
# hold are read), at most that many times this.
BLOCK_ELEMENTS = 4_000_000


@dataclass(frozen=True)
class BatchResult:
    """Extremes of every output over every gust case of one flight point, one time grid.

    Attributes
    ----------
    names, units : tuple of str
        The outputs (`flexloads.outputs.OutputMatrix`), station loads ``load/<station>/<load>``
        among them; m of them.
    times : ndarray, shape (k,)
        Sample times (s), shared by every case.
    maximum, minimum : ndarray, shape (n_cases, m)
        Largest and smallest value of each output over the samples, per case (output
        units): ``offset`` + amplitude × unit solution, the total where ``offset`` holds the
        1-g values, the increment about the trim where it is zero.
    index_of_max, index_of_min : ndarray of int, shape (n_cases, m)
        The sample of each extreme (the first, on a tie).
    solution : ndarray of int, shape (n_cases,)
        The distinct solution each case is scaled from (0 … n_solutions − 1).
    source : ndarray of int, shape (n_solutions,)
        For each distinct solution, the first case that asked for it.
    offset : ndarray, shape (m,)
        The constant added to every output (its 1-g value for a total; zeros: increments).
    correlated_names : tuple of str
        The p correlated outputs, a subset of `names` (default: every ``load/`` row).
    correlated_at_max, correlated_at_min : ndarray, shape (n_cases, m, p)
        ``correlated_at_max[i, j, q]``: the value of correlated output q (offset included)
        at the sample ``index_of_max[i, j]`` of case i, i.e. at the instant output j is
        largest; likewise at its minimum. Where q is j itself it equals the extreme.
    work : Work
        Case-steps recursed, lifted and skipped, and the flops of the products
        (`flexloads.envelope.recursion.Work`).
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    times: NDArray[np.float64]
    maximum: NDArray[np.float64]
    minimum: NDArray[np.float64]
    index_of_max: NDArray[np.int_]
    index_of_min: NDArray[np.int_]
    solution: NDArray[np.int_]
    source: NDArray[np.int_]
    offset: NDArray[np.float64]
    correlated_names: tuple[str, ...]
    correlated_at_max: NDArray[np.float64]
    correlated_at_min: NDArray[np.float64]
    work: Work = field(default_factory=Work)

    @property
    def shared(self) -> NDArray[np.bool_]:
        """Per case, shape (n_cases,): True where its extremes are another case's scaled."""
        return self.source[self.solution] != np.arange(len(self.solution))

    @property
    def n_solutions(self) -> int:
        """How many distinct solutions the batch advanced."""
        return len(self.source)

    @property
    def time_of_max(self) -> NDArray[np.float64]:
        """Time (s) of each maximum, shape (n_cases, m)."""
        return self.times[self.index_of_max]

    @property
    def time_of_min(self) -> NDArray[np.float64]:
        """Time (s) of each minimum, shape (n_cases, m)."""
        return self.times[self.index_of_min]


def one_g_offset(names: Sequence[str], load_outputs: StationLoadOutputs) -> NDArray[np.float64]:
    """The 1-g offset of each output: the trim's station load on ``load/`` rows, else 0.

    Parameters
    ----------
    names : sequence of str
        The outputs (m), e.g. `OutputMatrix.names` or `BatchResult.names`.
    load_outputs : StationLoadOutputs
        The station load rows and their 1-g values (`StationLoadOutputs.one_g`, N or N m).

    Returns
    -------
    ndarray, shape (m,)
        ``one_g`` of each ``load/<station>/<load>`` row of `load_outputs`; 0 for every
        other output (its extremes stay increments about the trim).

    Raises
    ------
    ValueError
        Where a load row of `load_outputs` has no finite 1-g value.
    """
    position = {name: j for j, name in enumerate(names)}
    offset = np.zeros(len(names))
    for (station, load), row in np.ndenumerate(load_outputs.index):
        if row < 0:
            continue
        name = load_outputs.outputs[row].name
        value = float(load_outputs.one_g[station, load])
        if not np.isfinite(value):
            raise ValueError(f"one_g of {name} is not finite: {value}")
        if name in position:
            offset[position[name]] = value
    return offset


def run_gust_batch(
    model: FlightModel,
    trim: TrimResult,
    linear: LinearModel,
    gusts: Sequence[OneMinusCosineGust],
    times: NDArray[np.float64],
    gain: NDArray[np.float64] | None = None,
    outputs: OutputMatrix | None = None,
    load_outputs: StationLoadOutputs | None = None,
    block_elements: int = BLOCK_ELEMENTS,
    correlated: Sequence[str] | None = None,
    offset: NDArray[np.float64] | None = None,
    into: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
) -> BatchResult:
    """Extremes of the outputs of many 1-cosine gust cases about one trim, all at once.

    The same linear response as ``fly_gust(..., method="direct")`` case by case.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    trim : TrimResult
        The trimmed state.
    linear : LinearModel
        Its linearization.
    gusts : sequence of OneMinusCosineGust
        The cases (n_cases ≥ 1), vertical or lateral.
    times : ndarray, shape (k,)
        Equally spaced sample times from 0 (s), k ≥ 2.
    gain : ndarray, shape (4, 12 + 2n), optional
        LQR gain G, δu = −G δx; default open loop.
    outputs : OutputMatrix, optional
        The outputs to reduce; default `response_outputs(model, linear, gain, extra)` with
        the station loads of `load_outputs` as `extra`. Its D must be closed into C (as
        `response_outputs` returns it with a gain).
    load_outputs : StationLoadOutputs, optional
        Station load rows (`flexloads.outputs.station_load_outputs`) for the default
        `outputs`.
    block_elements : int, optional
        Largest temporary array of a block of steps, in elements; the last
        `flexloads.envelope.recursion.RING_SLOTS` blocks of outputs are kept (memory, not
        results).
    correlated : sequence of str, optional
        Names (of the outputs) whose values are kept at every extreme of every output;
        default every ``load/`` output; ``()`` for none. Result memory: 16 n_cases m p
        bytes — sweep very many cases in chunks of cases.
    offset : ndarray, shape (m,), optional
        A constant per output added to amplitude × unit solution before the extremes are
        taken, e.g. `one_g_offset` for total loads (1-g + increment); default zeros.
    into : pair of ndarray, shape (n_cases, m, p), optional
        Arrays (C-contiguous float64) to hold `correlated_at_max` and `correlated_at_min`,
        e.g. slices of a larger sweep's, written in place; default new ones.

    Returns
    -------
    BatchResult
        Per case and output the max and min, their samples and the correlated values
        there (in `into` where given); which cases shared.

    Raises
    ------
    ValueError
        With no gust, fewer than two samples, unequal steps, an unknown correlated name,
        or an offset of the wrong shape or not finite, or `into` of the wrong shape.
    """
    if len(gusts) == 0:
        raise ValueError("run_gust_batch needs at least one gust")
    times = np.asarray(times, dtype=float)
    if times.ndim != 1 or len(times) < 2:
        raise ValueError("times must be a 1-D array of at least two samples")
    dt = float(times[1] - times[0])
    if not (dt > 0.0 and np.allclose(np.diff(times), dt, rtol=1e-9, atol=0.0)):
        raise ValueError("times must be equally spaced and increasing")
    if times[0] != 0.0:  # the recursion starts from the trim at t = 0, as fly_gust's
        raise ValueError(f"times must start at 0, not {times[0]:g} s")
    if outputs is None:
        extra = () if load_outputs is None else load_outputs.outputs
        outputs = response_outputs(model, linear, gain, extra=extra)
    names = tuple(outputs.names)
    m = len(names)
    if correlated is None:
        correlated = tuple(name for name in names if name.startswith("load/"))
    unknown = sorted(set(correlated) - set(names))
    if unknown:
        raise ValueError(f"correlated: not among the outputs: {', '.join(unknown)}")
    picked = np.array([names.index(name) for name in correlated], dtype=int)
    offset = np.zeros(m) if offset is None else np.asarray(offset, dtype=float)
    if offset.shape != (m,) or not np.all(np.isfinite(offset)):
        raise ValueError(f"offset must be {m} finite values, one per output")
    shape = (len(gusts), m, len(picked))
    if into is not None and any(
        a.shape != shape or a.dtype != np.float64 or not a.flags.c_contiguous for a in into
    ):
        raise ValueError(f"into must be two C-contiguous float64 arrays of shape {shape}")
    G = np.zeros((4, linear.state_size)) if gain is None else np.asarray(gain, dtype=float)
    closed = linear.A - linear.B @ G

    solution, source = _distinct(gusts)
    distinct = [_key(gusts[i]) for i in source]

    x_path, speed = _penetration(model, trim)
    amplitude = np.array([float(g.amplitude) for g in gusts])
    up = amplitude >= 0.0
    # Every case its own solution, none upside down: the correlated values are written as
    # totals (1-g + amplitude × unit) by the inner loop as it reads them, not in passes over
    # the n_cases × m × p arrays after.
    own = len(source) == len(gusts) and bool(up.all())
    parts = []
    work = Work()
    # The unit solutions straight into `into` where nothing is to be scaled or reordered.
    direct = into is not None and len(source) == len(gusts)
    for direction in ("vertical", "lateral"):
        chosen = [j for j, key in enumerate(distinct) if key[2] == direction]
        if not chosen:
            continue
        alone = direct and len(chosen) == len(distinct)
        lateral = direction == "lateral"
        E = linear.E_lateral if lateral else linear.E
        F = outputs.F_lateral if lateral else outputs.F
        # The exponential of [A E; 0 0] with a column per strip, as fly_gust's: the rounding
        # noise of outputs that are 0 in exact arithmetic (the plunge in a lateral gust)
        # stays fly_gust's (2e-13 m/s; 6e-13 with the strips of equal delay merged first).
        Phi, Gamma = discretize(closed, E, dt)
        gradients = np.array([distinct[j][0] for j in chosen])
        fronts = np.array([distinct[j][1] for j in chosen])
        scale = amplitude[source[chosen]] if own else None
        high, low, done = _advance(Phi, Gamma, outputs.C, F, times, x_path, speed, gradients,
                                   fronts,
                                   block_elements, picked, into if alone else None, scale,
                                   offset[picked] if own else None)  # fmt: skip
        parts.append((chosen, high, low))
        work += done
    if len(parts) == 1:  # one direction: the arrays as they come, no copies
        _, (unit_max, unit_arg_max, unit_at_max), (unit_min, unit_arg_min, unit_at_min) = parts[0]
    else:
        unit_max, unit_arg_max, unit_at_max = (np.concatenate([part[1][i] for part in parts])
                                               for i in range(3))  # fmt: skip
        unit_min, unit_arg_min, unit_at_min = (np.concatenate([part[2][i] for part in parts])
                                               for i in range(3))  # fmt: skip
        back = np.argsort(np.concatenate([part[0] for part in parts]))
        unit_max, unit_arg_max, unit_at_max = unit_max[back], unit_arg_max[back], unit_at_max[back]
        unit_min, unit_arg_min, unit_at_min = unit_min[back], unit_arg_min[back], unit_at_min[back]

    # A negative amplitude turns the unit solution upside down: its min becomes the max.
    # The offset is not scaled: total = 1-g + amplitude × unit increment.
    a2, u2 = amplitude[:, None], up[:, None]
    maximum = offset + a2 * np.where(u2, unit_max[solution], unit_min[solution])
    minimum = offset + a2 * np.where(u2, unit_min[solution], unit_max[solution])
    index_of_max = np.where(u2, unit_arg_max[solution], unit_arg_min[solution])
    index_of_min = np.where(u2, unit_arg_min[solution], unit_arg_max[solution])
    if own:  # the inner loop wrote them as totals
        at_max, at_min = unit_at_max, unit_at_min
        if into is not None and at_max is not into[0]:
            into[0][...], into[1][...] = at_max, at_min
            at_max, at_min = into
    else:
        at_max = _scaled(unit_at_max, unit_at_min, solution, amplitude, offset[picked])
        at_min = _scaled(unit_at_min, unit_at_max, solution, amplitude, offset[picked])
        if into is not None:
            into[0][...], into[1][...] = at_max, at_min
            at_max, at_min = into
    return BatchResult(names=names, units=tuple(outputs.units), times=times,
                       maximum=maximum, minimum=minimum, index_of_max=index_of_max,
                       index_of_min=index_of_min, solution=solution,
                       source=source, offset=offset,
                       correlated_names=tuple(correlated), correlated_at_max=at_max,
                       correlated_at_min=at_min, work=work)  # fmt: skip


@dataclass(frozen=True)
class SweepResult:
    """Extremes of every output over gust cases each run at the step chosen for its gust.

    Attributes
    ----------
    names, units : tuple of str
        The m outputs (as `BatchResult`).
    maximum, minimum : ndarray, shape (n_cases, m)
        Largest and smallest value of each output per case (``offset`` included).
    time_of_max, time_of_min : ndarray, shape (n_cases, m)
        The time of each extreme (s; the first sample, on a tie).
    offset : ndarray, shape (m,)
        The constant added to every output (1-g values for totals; zeros: increments).
    correlated_names : tuple of str
        The p correlated outputs.
    correlated_at_max, correlated_at_min : ndarray, shape (n_cases, m, p)
        The correlated outputs (``offset`` included) at the instant of each extreme.
    step : ndarray, shape (n_cases,)
        The time step each case ran at (s): `flexloads.envelope.timestep.gust_step`, halved
        as long as the check of its batch asked.
    step_error : ndarray, shape (n_cases,)
        The estimated error of the peak loads of the case's batch at that step, relative to
        each load's peak: 4/3 of the largest change from that step to half of it on the
        batch's shortest and longest gust (Richardson, the error being of second order).
    span : ndarray, shape (n_cases,)
        The last sample time of each case's grid (s): at least its `gust_span`, the
        longest of the cases sharing its step.
    group : ndarray of int, shape (n_cases,)
        The batch each case ran in (one per distinct step, by increasing step).
    solution : ndarray of int, shape (n_cases,)
        The distinct solution each case is scaled from (0 … n_solutions − 1).
    source : ndarray of int, shape (n_solutions,)
        For each distinct solution, the first case that asked for it.
    work : Work
        Summed over the batches.
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    maximum: NDArray[np.float64]
    minimum: NDArray[np.float64]
    time_of_max: NDArray[np.float64]
    time_of_min: NDArray[np.float64]
    offset: NDArray[np.float64]
    correlated_names: tuple[str, ...]
    correlated_at_max: NDArray[np.float64]
    correlated_at_min: NDArray[np.float64]
    step: NDArray[np.float64]
    step_error: NDArray[np.float64]
    span: NDArray[np.float64]
    group: NDArray[np.int_]
    solution: NDArray[np.int_]
    source: NDArray[np.int_]
    work: Work = field(default_factory=Work)

    @property
    def shared(self) -> NDArray[np.bool_]:
        """Per case, shape (n_cases,): True where its extremes are another case's scaled."""
        return self.source[self.solution] != np.arange(len(self.solution))

    @property
    def n_solutions(self) -> int:
        """How many distinct solutions were advanced."""
        return len(self.source)


def run_gust_sweep(
    model: FlightModel,
    trim: TrimResult,
    linear: LinearModel,
    gusts: Sequence[OneMinusCosineGust],
    gain: NDArray[np.float64] | None = None,
    outputs: OutputMatrix | None = None,
    load_outputs: StationLoadOutputs | None = None,
    correlated: Sequence[str] | None = None,
    offset: NDArray[np.float64] | None = None,
    rule: StepRule | None = None,
    block_elements: int = BLOCK_ELEMENTS,
) -> SweepResult:
    """Extremes of many 1-cosine gust cases about one trim, each at a step fit for its gust.

    Each gust gets its step (`gust_step`: steps across 2H / V and across the periods of the
    closed loop's ringing modes the gust excites) and span (`gust_span`: arrival, passage
    and `rule.decay`); the cases sharing a step run as one `run_gust_batch` on a grid from 0
    to the longest of their spans. Each batch's step is checked: its shortest and longest
    gust run again at half the step, and while their peak loads (the ``load/`` outputs,
    else all) differ by more than 3/4 of `rule.tolerance` the batch runs again at half the
    step. Every case's extremes are those of ``fly_gust`` on its grid.

    Parameters
    ----------
    model : FlightModel
        The flight model.
    trim : TrimResult
        The trimmed state.
    linear : LinearModel
        Its linearization.
    gusts : sequence of OneMinusCosineGust
        The cases (n_cases ≥ 1), vertical or lateral.
    gain : ndarray, shape (4, 12 + 2n), optional
        LQR gain G, δu = −G δx; default open loop.
    outputs : OutputMatrix, optional
        The outputs (as `run_gust_batch`).
    load_outputs : StationLoadOutputs, optional
        Station load rows for the default `outputs`.
    correlated : sequence of str, optional
        Outputs kept at every extreme (as `run_gust_batch`; default every ``load/`` row).
    offset : ndarray, shape (m,), optional
        Constant per output, e.g. `one_g_offset` for total loads; default zeros.
    rule : StepRule, optional
        How steps and spans are chosen; default `StepRule()`.
    block_elements : int, optional
        Largest temporary array of a block of steps, in elements.

    Returns
    -------
    SweepResult
        Per case and output the extremes, their times and the correlated values there; the
        step and span of each case; which cases shared a solution.

    Raises
    ------
    ValueError
        As `run_gust_batch`, for a gust of non-positive gradient.
    StepNotConvergedError
        Where the peak loads have not converged after `rule.refinements` halvings of the
        step (a ValueError).
    """
    if len(gusts) == 0:
        raise ValueError("run_gust_sweep needs at least one gust")
    rule = StepRule() if rule is None else rule
    if outputs is None:
        extra = () if load_outputs is None else load_outputs.outputs
        outputs = response_outputs(model, linear, gain, extra=extra)
    G = np.zeros((4, linear.state_size)) if gain is None else np.asarray(gain, dtype=float)
    frequencies = ringing_frequencies(linear.A - linear.B @ G, rule.damping_limit)
    x_path, speed = _penetration(model, trim)
    lead, length = float(x_path.max()), float(x_path.max() - x_path.min())
    step = np.array([gust_step(float(g.gradient), speed, frequencies, rule) for g in gusts])
    wanted = np.array([gust_span(float(g.gradient), float(g.front) - lead, speed, length, rule)
                       for g in gusts])  # fmt: skip

    n, m = len(gusts), len(outputs.names)
    maximum, minimum = np.empty((n, m)), np.empty((n, m))
    time_of_max, time_of_min = np.empty((n, m)), np.empty((n, m))
    span, group = np.empty(n), np.empty(n, dtype=int)
    accepted, step_error = np.empty(n), np.empty(n)
    rows = [j for j, name in enumerate(outputs.names) if name.startswith("load/")]
    # The cases by step (stable): each batch's correlated values go straight into a
    # contiguous run of rows; put back in the order of the cases at the end (no copy where
    # they came by step already, e.g. gradients in increasing order).
    by_step = np.argsort(step, kind="stable")
    ordered = bool(np.array_equal(by_step, np.arange(n)))
    at_max: NDArray[np.float64] | None = None
    at_min: NDArray[np.float64] | None = None
    result: BatchResult | None = None
    work = Work()
    lo = 0
    for g, rung in enumerate(np.unique(step)):
        members = by_step[lo : lo + int(np.count_nonzero(step == rung))]
        hi = lo + len(members)
        ends = _ends(gusts, members)
        probe = [gusts[i] for i in ends]
        positions = [int(np.flatnonzero(members == i)[0]) for i in ends]
        end = float(wanted[members].max())
        dt, error = float(rung), np.inf
        # The batch at dt, then its shortest and longest gust at dt / 2: accepted when their
        # peaks agree (`_step_error`), else the batch again at dt / 2.
        for _ in range(rule.refinements + 1):
            times = dt * np.arange(math.ceil(end / dt - 1e-9) + 1, dtype=np.float64)
            into = None if at_max is None or at_min is None else (at_max[lo:hi], at_min[lo:hi])
            result = run_gust_batch(model, trim, linear, [gusts[int(i)] for i in members],
                                    times, gain=gain, outputs=outputs,
                                    block_elements=block_elements, correlated=correlated,
                                    offset=offset, into=into)  # fmt: skip
            if at_max is None or at_min is None:  # now that p is known
                p = len(result.correlated_names)
                at_max, at_min = np.empty((n, m, p)), np.empty((n, m, p))
                at_max[lo:hi], at_min[lo:hi] = result.correlated_at_max, result.correlated_at_min
            work += result.work
            coarse = (
                result.maximum[positions] - result.offset,
                result.minimum[positions] - result.offset,
            )
            error, checked = _step_error(model, trim, linear, probe, dt, end, gain, outputs,
                                         rows or list(range(m)), coarse)  # fmt: skip
            work += checked
            if error <= rule.tolerance:
                break
            dt /= 2.0
        else:
            gradients = ", ".join(f"{g.gradient:g}" for g in probe)
            raise StepNotConvergedError(f"gust step not converged: the peak loads of gradients "
                                        f"{gradients} m still change by {error:.1e} at "
                                        f"{2e3 * dt:.4g} ms")  # fmt: skip
        accepted[members], step_error[members] = dt, error
        maximum[members], minimum[members] = result.maximum, result.minimum
        time_of_max[members], time_of_min[members] = result.time_of_max, result.time_of_min
        span[members], group[members] = times[-1], g
        lo = hi
    assert result is not None and at_max is not None and at_min is not None
    if not ordered:
        back = np.argsort(by_step)
        at_max, at_min = at_max[back], at_min[back]
    # A distinct (gradient, front, direction) has one step, so its solution is in one batch;
    # numbered here in the order of the cases, as `run_gust_batch` numbers them.
    solution, source = _distinct(gusts)
    return SweepResult(names=result.names, units=result.units, maximum=maximum,
                       minimum=minimum, time_of_max=time_of_max, time_of_min=time_of_min,
                       offset=result.offset, correlated_names=result.correlated_names,
                       correlated_at_max=at_max, correlated_at_min=at_min, step=accepted,
                       step_error=step_error, span=span, group=group, solution=solution,
                       source=source,
                       work=work)  # fmt: skip


def peak_step_error(
    model: FlightModel,
    trim: TrimResult,
    linear: LinearModel,
    gust: OneMinusCosineGust,
    dt: float,
    end: float,
    gain: NDArray[np.float64] | None = None,
    load_outputs: StationLoadOutputs | None = None,
) -> float:
    """The estimated error of one gust case's peak loads at the step dt, against dt / 2.

    The check `run_gust_sweep` makes of each batch's step, for a step given by the user:
    the case on the grid 0, dt, … covering `end` and on the grid of dt / 2, its peak
    increments compared, 4/3 of the change (second order: e(dt) ≈ 4/3 [y(dt) − y(dt/2)]),
    each row against the largest of its peak, 1 % of the largest of its unit and
    `PEAK_FLOOR` (rows of rounding noise are not measured). Rows: the station loads where
    given, else every response output. An estimate, not a bound (it assumes the error
    second order in dt).

    Parameters
    ----------
    model : FlightModel
        The flight model.
    trim : TrimResult
        The trimmed state.
    linear : LinearModel
        Its linearization.
    gust : OneMinusCosineGust
        The case's gust.
    dt : float
        The step (s).
    end : float
        The span (s).
    gain : ndarray, shape (4, 12 + 2n), optional
        LQR gain; default open loop.
    load_outputs : StationLoadOutputs, optional
        Station load rows (the rows measured); default none (every response output).

    Returns
    -------
    float
        The largest estimated relative error of a peak (dimensionless).
    """
    extra = () if load_outputs is None else load_outputs.outputs
    outputs = response_outputs(model, linear, gain, extra=extra)
    rows = [j for j, name in enumerate(outputs.names) if name.startswith("load/")]
    times = dt * np.arange(math.ceil(end / dt - 1e-9) + 1, dtype=np.float64)
    coarse = run_gust_batch(model, trim, linear, [gust], times, gain=gain, outputs=outputs,
                            correlated=())  # fmt: skip
    error, _ = _step_error(model, trim, linear, [gust], dt, end, gain, outputs,
                           rows or list(range(len(outputs.names))),
                           (coarse.maximum, coarse.minimum), by_unit=True)  # fmt: skip
    return error


def _ends(gusts: Sequence[OneMinusCosineGust], members: NDArray[np.int_]) -> list[int]:
    # The batch's shortest and longest gust (one case where they are the same).
    gradients = [float(gusts[int(i)].gradient) for i in members]
    ends = [int(members[int(np.argmin(gradients))]), int(members[int(np.argmax(gradients))])]
    return ends[:1] if _key(gusts[ends[0]]) == _key(gusts[ends[1]]) else ends


def _step_error(
    model: FlightModel,
    trim: TrimResult,
    linear: LinearModel,
    probe: list[OneMinusCosineGust],
    dt: float,
    end: float,
    gain: NDArray[np.float64] | None,
    outputs: OutputMatrix,
    rows: list[int],
    coarse: tuple[NDArray[np.float64], NDArray[np.float64]],
    by_unit: bool = False,
) -> tuple[float, Work]:
    # The estimated peak error at dt of the probe cases, whose peaks (increments) at dt are
    # `coarse`: 4/3 of the change to dt/2 (second order: e(dt) ≈ 4/3 [y(dt) − y(dt/2)]),
    # each row against max(its peak, 1 % of the largest: rows of rounding noise are not
    # measured); and the work of the run at dt/2. By unit (`peak_step_error`): the largest
    # of the row's unit, and at least `PEAK_FLOOR` (an output of rounding noise alone in
    # its unit, the plunge in a lateral gust, 1e-13 m/s). The sweep keeps the largest of
    # all its rows: by unit, its batches of the reduced twin-jet would halve more (mean
    # step 3.36 → 3.16 ms, 39 % more case-steps), the load rows in N against their own.
    times = (dt / 2.0) * np.arange(math.ceil(end / (dt / 2.0) - 1e-9) + 1, dtype=np.float64)
    fine = run_gust_batch(model, trim, linear, probe, times, gain=gain, outputs=outputs,
                          correlated=())  # fmt: skip
    high, low = fine.maximum[:, rows], fine.minimum[:, rows]
    peak = np.maximum(np.abs(high), np.abs(low))  # (probes, rows)
    if by_unit:
        units = np.array(outputs.units)[rows]
        largest = np.stack([peak[:, units == u].max(axis=1) for u in units], axis=1)
        scale = np.maximum(np.maximum(peak, 0.01 * largest), PEAK_FLOOR)
    else:
        scale = np.maximum(peak, 0.01 * peak.max(axis=1, keepdims=True))
    change = np.maximum(np.abs(coarse[0][:, rows] - high), np.abs(coarse[1][:, rows] - low))
    return 4.0 / 3.0 * float((change / scale).max()), fine.work


def _key(gust: OneMinusCosineGust) -> tuple[float, float, str]:
    # What a unit-amplitude solution depends on: amplitude and sign only scale it.
    return (float(gust.gradient), float(gust.front), gust.direction)


def _distinct(gusts: Sequence[OneMinusCosineGust]) -> tuple[NDArray[np.int_], NDArray[np.int_]]:
    # Per case its distinct solution, numbered in the order of first request; per solution
    # that first case.
    keys: dict[tuple[float, float, str], int] = {}
    solution = np.empty(len(gusts), dtype=int)
    source: list[int] = []
    for i, gust in enumerate(gusts):
        key = _key(gust)
        if key not in keys:
            keys[key] = len(source)
            source.append(i)
        solution[i] = keys[key]
    return solution, np.array(source, dtype=int)


def _scaled(
    same: NDArray[np.float64],
    mirrored: NDArray[np.float64],
    solution: NDArray[np.int_],
    amplitude: NDArray[np.float64],
    offset: NDArray[np.float64],
) -> NDArray[np.float64]:
    # offset + amplitude × the unit values: `same` for a positive amplitude, `mirrored` (the
    # other extreme's) for a negative one; in place, the (n_cases, m, p) array made once.
    up = amplitude >= 0.0
    values = np.empty((len(solution), *same.shape[1:]))
    values[up] = same[solution[up]]
    values[~up] = mirrored[solution[~up]]
    values *= amplitude[:, None, None]
    values += offset
    return values


def _penetration(model: FlightModel, trim: TrimResult) -> tuple[NDArray[np.float64], float]:
    # The inertial x of each strip at t = 0 and the speed along x: a strip meets the frozen
    # field at s = x_k + V_x t − front, i.e. with the delay τ_k = (max x − x_k) / V_x —
    # the positions `flexloads.dynamics.gust_inputs.strip_gust_inputs` evaluates.
    inertial, velocity = strips_in_flight(model, trim)
    return inertial[:, 0], float(velocity[0])


def _unit_gusts(
    t: NDArray[np.float64],
    delays: NDArray[np.float64],
    lead: float,
    speed: float,
    gradients: NDArray[np.float64],
    fronts: NDArray[np.float64],
) -> NDArray[np.float64]:
    # Unit 1-cosine at every (time, strip, case): s = V_x (t − τ_k) + max x − front. Strip
    # by strip, for one-case references (benchmarks/envelope.py's solve_ivp); the engine
    # itself sums the strips from running sums (`flexloads.envelope.kernel`).
    s = speed * (t[:, None, None] - delays[None, :, None]) + (lead - fronts)[None, None, :]
    H = gradients[None, None, :]
    inside = (s >= 0.0) & (s <= 2.0 * H)
    return np.where(inside, 0.5 * (1.0 - np.cos(np.pi * s / H)), 0.0)


def _advance(
    Phi: NDArray[np.float64],
    Gamma: NDArray[np.float64],
    C: NDArray[np.float64],
    F: NDArray[np.float64],
    times: NDArray[np.float64],
    x_path: NDArray[np.float64],
    speed: float,
    gradients: NDArray[np.float64],
    fronts: NDArray[np.float64],
    block_elements: int,
    picked: NDArray[np.int_],
    into: tuple[NDArray[np.float64], NDArray[np.float64]] | None,
    scale: NDArray[np.float64] | None,
    base: NDArray[np.float64] | None,
) -> tuple[tuple[NDArray, NDArray, NDArray], tuple[NDArray, NDArray, NDArray], Work]:
    # Unit-amplitude solutions of one direction, each a column; returns for the max and the
    # min: the (c, m) extremes, their samples and the (c, m, p) correlated values there
    # (base + scale × unit where those are given); and the work done.
    n, m = Phi.shape[0], C.shape[0]
    lead = float(x_path.max())
    delays = (lead - x_path) / speed
    dt = float(times[1] - times[0])
    steps = max(1, min(MAX_STEPS, block_elements // (max(m, n, len(delays)) * CHUNK)))
    # Columns in order of the gust's arrival and length, so that a chunk's gusts are on the
    # aircraft in the same blocks and it is idle (lifted, or skipped) in the others.
    order = np.lexsort((gradients, fronts))
    ordered = np.array_equal(order, np.arange(len(order)))
    high, low, work = advance(Discrete(Phi, Gamma, C, F, dt), len(times), delays, lead, speed,
                              gradients[order], fronts[order], picked, steps,
                              into if ordered else None,
                              scale=None if scale is None else scale[order],
                              offset=base)  # fmt: skip
    if ordered:  # already in order: no copies
        return (high.value, high.index, high.at), (low.value, low.index, low.at), work
    back = np.argsort(order)
    return ((high.value[back], high.index[back], high.at[back]),
            (low.value[back], low.index[back], low.at[back]), work)  # fmt: skip
