"""The inner loop of the batched gust engine: unit 1-cosine solutions of one direction.

`advance` takes the exact zero-order-hold recursion x_{j+1} = Φ x_j + Γ w(t_j + dt/2),
y_j = C x_j + F w(t_j) of one flight point and direction (`flexloads.envelope.engine`) for
many unit-amplitude 1-cosine gusts at once and returns, per case and output, the max and
min over the samples, the first sample of each and the correlated outputs there. The cases
run in chunks of `CHUNK` columns, each chunk over the whole span in blocks of steps, and
each block of a chunk is one of three kinds:

- before the chunk's gusts arrive: x = 0 and w = 0, every output is exactly 0 at every
  sample — nothing is computed;
- while a gust of the chunk is on a strip ("busy"): the recursion step by step (one
  n × n by n × chunk product a step), the states of the block stored, the outputs one
  (m × n) by (n × block·chunk) product;
- after (and between) the gusts: the free response from the block's first state is
  lifted, y_{k+j} = C Φ^j x_k, one (chunk × n) by (n × m) product a sample with the
  precomputed (C Φ^j)^T, and x_{k+b} = Φ^b x_k, with no step-by-step recursion.

A block's outputs are laid out (sample, case, output) and reduced to the max and min of each
(case, output) and the first sample of each; the correlated outputs at a running extreme are
read from the last `RING_SLOTS` blocks, kept, when the block holding it is about to be
overwritten, or at the end of the chunk — never for an extreme overtaken meanwhile.

Gust inputs without a per-strip loop: a strip at delay τ_k = (max x − x_k) / V sees
w_k = (1 − cos(θ − ω τ_k)) / 2 with θ = ω t + π (max x − front) / H, ω = π V / H, while
0 ≤ s_k ≤ 2H. The strips inside are one run of the strips sorted by delay, and Σ_k M_k w_k
(M = Γ or F) over them is a difference of running sums of M_k, M_k cos ωτ_k and M_k sin ωτ_k
(formed once a chunk) with two scalars, cos θ and sin θ, per (step, case). Strips of equal
delay (the two sides of the aircraft) are one.

Everything between the matrix products runs compiled (`flexloads.envelope.kernel`, numba),
in the same loop over data still in the processor's cache; the products are BLAS calls.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

# Cases advanced together (columns of one matrix product): a chunk's block of outputs,
# m × steps × CHUNK, stays within the processor's cache.
CHUNK = 64
# Steps of one block at most: the lifted free-response matrix is (m · MAX_STEPS) × n.
MAX_STEPS = 32
# Blocks of outputs kept until the correlated outputs at the extremes they hold are read:
# three blocks of 64 cases × 32 samples × 95 outputs (4.7 MB); on the twin-jet sweep 2 to 4
# were fastest (0.265 s against 0.289 s with 10, 0.331 s with 30) on this machine (2 MiB of
# L2 cache a core, a large shared L3).
RING_SLOTS = 3


@dataclass(frozen=True)
class Extremes:
    """Running extremes of m outputs over the samples, for c cases (one of max or min).

    Attributes
    ----------
    value : ndarray, shape (c, m)
        The extreme so far.
    index : ndarray of int, shape (c, m)
        Its first sample.
    at : ndarray, shape (c, m, p)
        The correlated outputs at that sample.
    """

    value: NDArray[np.float64]
    index: NDArray[np.int_]
    at: NDArray[np.float64]


@dataclass(frozen=True)
class Work:
    """What a batch advanced, in case-steps (one case over one sample), and its products.

    Attributes
    ----------
    recursed : int
        Case-steps advanced step by step (a gust on the aircraft in their block).
    lifted : int
        Case-steps of the free response, lifted (one product a block).
    skipped : int
        Case-steps before the gusts arrive: exactly zero, not computed.
    flops : float
        Floating-point operations of the matrix products executed: 2 (n² + m n) per
        recursed case-step, 2 m n per lifted one and 2 n² per lifted block and case, and
        the lifting's own, 2 m n² per step of a block and 2 n³ per product of Φ's powers.
    """

    recursed: int = 0
    lifted: int = 0
    skipped: int = 0
    flops: float = 0.0

    def __add__(self, other: Work) -> Work:
        """The work of both.

        Parameters
        ----------
        other : Work
            Another batch's.

        Returns
        -------
        Work
            The sums.
        """
        return Work(self.recursed + other.recursed, self.lifted + other.lifted,
                    self.skipped + other.skipped, self.flops + other.flops)  # fmt: skip


@dataclass(frozen=True)
class Discrete:
    """One direction's discrete system and outputs on one time grid.

    Attributes
    ----------
    Phi : ndarray, shape (n, n)
        State transition over a step.
    Gamma : ndarray, shape (n, k)
        Input matrix of the held strip gusts (per m/s at each of k strips).
    C : ndarray, shape (m, n)
        Output rows of the states.
    F : ndarray, shape (m, k)
        Output rows of the strip gusts.
    dt : float
        Step (s).
    """

    Phi: NDArray[np.float64]
    Gamma: NDArray[np.float64]
    C: NDArray[np.float64]
    F: NDArray[np.float64]
    dt: float


def advance(
    system: Discrete,
    n_samples: int,
    delays: NDArray[np.float64],
    lead: float,
    speed: float,
    gradients: NDArray[np.float64],
    fronts: NDArray[np.float64],
    picked: NDArray[np.int_],
    max_steps: int = MAX_STEPS,
    into: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
    ring_slots: int = RING_SLOTS,
    scale: NDArray[np.float64] | None = None,
    offset: NDArray[np.float64] | None = None,
) -> tuple[Extremes, Extremes, Work]:
    """Max and min of every output of unit 1-cosine gusts over samples 0 … n_samples − 1.

    Parameters
    ----------
    system : Discrete
        Φ, Γ, C, F and the step.
    n_samples : int
        Samples t_j = j dt, j = 0 … n_samples − 1.
    delays : ndarray, shape (k,)
        Penetration delay of each strip, (max x − x_k) / V (s).
    lead : float
        Inertial x of the foremost strip at t = 0 (m).
    speed : float
        Penetration speed V (m/s).
    gradients, fronts : ndarray, shape (c,)
        Gradient H (m) and front (inertial x at t = 0, m) of each case.
    picked : ndarray of int, shape (p,)
        The correlated outputs (rows of C).
    max_steps : int, optional
        Steps of a block at most (≥ 1).
    into : pair of ndarray, shape (c, m, p), optional
        Arrays to hold the correlated outputs at the max and at the min (every element is
        written: the first block improves on ±inf everywhere); default new ones.
    ring_slots : int, optional
        Blocks of outputs kept (≥ 1) until the correlated outputs at the extremes they hold
        are read: memory and speed, not results.
    scale, offset : ndarray, shapes (c,) and (p,), optional
        Where given, the correlated outputs are written as offset + scale × unit value
        (amplitude and 1-g value: total loads) as they are read, not in a pass after;
        the extremes and their samples stay those of the unit solutions.

    Returns
    -------
    maximum, minimum : Extremes
        Over the samples, per case and output, shapes (c, m) and (c, m, p).
    work : Work
        The case-steps recursed, lifted and skipped, and the flops of the products.
    """
    # Imported here: numba loads (and the kernel's cached machine code with it) only where
    # a sweep runs, not with every command.
    from flexloads.envelope.kernel import advance_chunk

    n, m, c, p = system.Phi.shape[0], system.C.shape[0], len(gradients), len(picked)
    # The compiled reduction skips what does not compare (NaN): refused here, not reduced.
    for name, matrix in (("Phi", system.Phi), ("Gamma", system.Gamma), ("C", system.C),
                         ("F", system.F), ("delays", delays)):  # fmt: skip
        if not np.all(np.isfinite(matrix)):
            raise ValueError(f"{name} has non-finite values: no extremes to take")
    if len(delays) and float(np.min(delays)) < 0.0:  # the foremost strip is at delay 0
        raise ValueError("delays must be 0 or more (the foremost strip's is 0)")
    at_max, at_min = (np.empty((c, m, p)), np.empty((c, m, p))) if into is None else into
    high = Extremes(np.full((c, m), -np.inf), np.zeros((c, m), dtype=np.int64), at_max)
    low = Extremes(np.full((c, m), np.inf), np.zeros((c, m), dtype=np.int64), at_min)
    steps = max(1, min(max_steps, n_samples))
    # The lifted free response: (C Φ^j)^T for j < steps, each row block from the one before
    # (m n² a step), and Φ^b only for the two block lengths there are, by squaring.
    rows = np.empty((steps, m, n))
    rows[0] = system.C
    for j in range(1, steps):
        np.matmul(rows[j - 1], system.Phi, out=rows[j])
    lifted_rows = np.ascontiguousarray(rows.transpose(0, 2, 1))
    last = n_samples - steps * ((n_samples - 1) // steps)
    (block_power, last_power), power_products = _powers(system.Phi, (steps, last))
    power_T = np.ascontiguousarray(np.stack([block_power.T, last_power.T]))
    setup_flops = 2.0 * (m * n * n * (steps - 1) + n**3 * power_products)
    # The strips by delay, strips of equal delay as one (`merge_equal_delays`).
    tau, merge = merge_equal_delays(delays)
    Gamma_T = np.array((system.Gamma @ merge).T, dtype=np.float64, order="C")
    F_T = np.array((system.F @ merge).T, dtype=np.float64, order="C")
    # Fresh, writable, C-ordered float64 copies (small): the compiled loop then has one
    # signature whatever the caller's arrays (read-only, Fortran-ordered, float32).
    Phi_T = np.array(system.Phi.T, dtype=np.float64, order="C")
    C_T = np.array(system.C.T, dtype=np.float64, order="C")
    columns = np.array(picked, dtype=np.int64, order="C")
    gradients = np.array(gradients, dtype=np.float64, order="C")
    fronts = np.array(fronts, dtype=np.float64, order="C")
    factor = np.array(np.ones(c) if scale is None else scale, dtype=np.float64, order="C")
    base = np.array(np.zeros(p) if offset is None else offset, dtype=np.float64, order="C")
    if factor.shape != (c,) or base.shape != (p,):
        raise ValueError(f"scale and offset must have shapes ({c},) and ({p},)")
    # Chunks of equal size, at most CHUNK: 71 cases as 36 + 35, not 64 + 7 (a chunk's
    # products are as wide as its cases, and narrow ones run at a fraction of the rate).
    width = -(-c // -(-c // CHUNK))
    # Reused by every chunk: the ring of the last blocks' outputs and the running sums.
    ring = np.empty((max(1, ring_slots), steps * width * m))
    strips = len(tau)
    sums = (np.empty((strips + 1, n)), np.empty((width, strips + 1, n)),
            np.empty((width, strips + 1, n)), np.empty((strips + 1, m)),
            np.empty((width, strips + 1, m)), np.empty((width, strips + 1, m)))  # fmt: skip
    recursed = lifted = skipped = blocks = 0
    for lo in range(0, c, width):
        k = slice(lo, min(lo + width, c))
        size = k.stop - k.start
        counts = advance_chunk(Phi_T, C_T, power_T, lifted_rows, Gamma_T, F_T, tau,
                               float(lead), float(speed), gradients[k], fronts[k],
                               float(system.dt), int(n_samples), steps, columns, ring,
                               sums, factor[k], base, high.value[k], high.at[k], high.index[k],
                               low.value[k], low.at[k], low.index[k])  # fmt: skip
        recursed += size * counts[0]
        lifted += size * counts[1]
        skipped += size * counts[2]
        blocks += size * counts[3]
    flops = 2.0 * ((n * n + m * n) * recursed + m * n * lifted + n * n * blocks) + setup_flops
    return high, low, Work(recursed, lifted, skipped, flops)


def _powers(
    Phi: NDArray[np.float64], exponents: tuple[int, ...]
) -> tuple[list[NDArray[np.float64]], int]:
    # Φ^e for each e ≥ 1 by binary powering (the squarings shared), and the products made.
    top = max(exponents)
    squares = [Phi]
    while 2 ** len(squares) <= top:
        squares.append(squares[-1] @ squares[-1])
    products = len(squares) - 1
    out = []
    for e in exponents:
        power = None
        for bit, square in enumerate(squares):
            if e >> bit & 1:
                if power is None:
                    power = square
                else:
                    power = power @ square
                    products += 1
        assert power is not None
        out.append(power)
    return out, products


def merge_equal_delays(
    delays: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The distinct penetration delays, increasing, and the strips' columns summed onto them.

    Strips of equal delay (the two sides of a symmetric aircraft) see the same gust at
    every instant, so the columns of any input or output matrix M for them add: M w = (M S)
    w', exactly, with w' the gust at each distinct delay.

    Parameters
    ----------
    delays : ndarray, shape (k,)
        Each strip's penetration delay (s).

    Returns
    -------
    tau : ndarray, shape (k',)
        The distinct delays, increasing (s).
    merge : ndarray, shape (k, k')
        S: 1 where strip i has delay tau[j], else 0.
    """
    tau, strip_of = np.unique(np.asarray(delays, dtype=np.float64), return_inverse=True)
    merge = np.zeros((len(delays), len(tau)))
    merge[np.arange(len(delays)), strip_of] = 1.0
    return tau, merge
