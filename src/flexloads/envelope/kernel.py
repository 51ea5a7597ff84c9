"""The compiled inner loop of the batched gust engine: one chunk of cases over its span.

`advance_chunk` is `flexloads.envelope.recursion.advance`'s work for one chunk of cases,
compiled by numba so that everything between the matrix products (the strip gust sums, the
block reduction to running extremes, the correlated rows read at the extremes that last)
runs in the same loop over data still in the processor's cache, with no temporaries. The products
themselves are BLAS calls (numba's ``np.dot``), the same as numpy's. What each block does
and why is described in `flexloads.envelope.recursion`.

A block is reduced to the max and min of each (case, output) and the first sample of each;
the correlated outputs at a running extreme are read only when the block holding it is about
to be overwritten (the last blocks are kept in a ring) or at the end of the chunk: an
extreme overtaken within the ring's blocks is never read. While a response grows, most
outputs beat their extreme in every block; copying the correlated outputs at each of those
(70 values each) cost more than the rest of the reduction.

The strip gust sums need no per-strip loop even while a gust enters or leaves: with the
strips sorted by penetration delay τ_k, the strips inside the gust (0 ≤ s_k ≤ 2H, s_k =
V (t − τ_k) + lead − front, decreasing in τ_k) are one run a … b − 1, and

    Σ_{a ≤ k < b} M_k w_k = (S⁰_b − S⁰_a − cos θ (Sᶜ_b − Sᶜ_a) − sin θ (Sˢ_b − Sˢ_a)) / 2

with the running sums S⁰_a = Σ_{k<a} M_k, Sᶜ_a = Σ_{k<a} M_k cos ωτ_k, Sˢ_a = Σ_{k<a} M_k sin ωτ_k
of each case (ω = π V / H), formed once a chunk: about 3 (n + m) operations a (case, sample)
instead of 2 k (n + m).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Compiled once and cached beside this module (numba's cache: a new process loads the
# machine code in 0.3 s instead of compiling again, ~8 s; recompiled when this file changes).
_compiled = njit(cache=True, nogil=True, error_model="numpy")


@_compiled
def _running_sums(M_T, tau, omega, total, cosine, sine):
    # Into total (k + 1, r) and cosine, sine (≥ c, k + 1, r): S⁰, Sᶜ, Sˢ of M (r × k, given
    # as M^T, strips by delay) for the c cases' ω.
    k, r = M_T.shape
    for i in range(r):
        total[0, i] = 0.0
    for s in range(k):
        for i in range(r):
            total[s + 1, i] = total[s, i] + M_T[s, i]
    for case in range(len(omega)):
        for i in range(r):
            cosine[case, 0, i] = 0.0
            sine[case, 0, i] = 0.0
        for s in range(k):
            wave = omega[case] * tau[s]
            cw, sw = math.cos(wave), math.sin(wave)
            for i in range(r):
                cosine[case, s + 1, i] = cosine[case, s, i] + M_T[s, i] * cw
                sine[case, s + 1, i] = sine[case, s, i] + M_T[s, i] * sw


@_compiled
def _first_strip(tau, speed, t, ahead, limit, strict):
    # The first strip (by delay) with s_k = V (t − τ_k) + ahead below `limit` (strict) or
    # at or below it: s_k falls with k, the same floating-point expression at every k,
    # whose rounding keeps it monotonic, so a bisection finds it.
    lo, hi = 0, len(tau)
    while lo < hi:
        mid = (lo + hi) // 2
        s = speed * (t - tau[mid]) + ahead
        if s < limit or (not strict and s == limit):
            hi = mid
        else:
            lo = mid + 1
    return lo


@_compiled
def _add_gust_sums(out, case, b, t0, dt, total, cosine, sine, tau, speed, ahead, H, omega, phase):
    # out[j, case] += Σ_k M_k w_k at t = t0 + j dt, j < b: the strips inside the gust are
    # one run a … b − 1 (cosine, sine: the running sums, (case, k + 1, r)); s_k grows with t,
    # so both ends only move on from one sample to the next (found by a search once).
    # Whole arrays and indices, not views: a view made per sample costs more than the sum.
    k = len(tau)
    span = 2.0 * H
    first = _first_strip(tau, speed, t0, ahead, span, False)  # the first inside: s ≤ 2H
    after = _first_strip(tau, speed, t0, ahead, 0.0, True)  # the first not yet in: s < 0
    for j in range(b):
        t = t0 + dt * j
        while first < k and not speed * (t - tau[first]) + ahead <= span:
            first += 1
        while after < k and not speed * (t - tau[after]) + ahead < 0.0:
            after += 1
        if first >= after:
            continue
        theta = omega * t + phase
        half_cos, half_sin = 0.5 * math.cos(theta), 0.5 * math.sin(theta)
        if first == 0:  # the running sums from 0 are 0: three rows, not six
            for i in range(out.shape[2]):
                out[j, case, i] += (0.5 * total[after, i] - half_cos * cosine[case, after, i]
                                    - half_sin * sine[case, after, i])  # fmt: skip
            continue
        for i in range(out.shape[2]):
            out[j, case, i] += (
                0.5 * (total[after, i] - total[first, i])
                - half_cos * (cosine[case, after, i] - cosine[case, first, i])
                - half_sin * (sine[case, after, i] - sine[case, first, i])
            )


@_compiled
def _reduce_block(y, b, start, number, high, high_index, high_pending, low, low_index, low_pending):
    # The running max and min of each (case, output) over a block's samples y (b, c, m), in
    # one pass: the block's first max and min (strictly beyond the samples before them);
    # where one beats the running one (strictly: the first of a tie across blocks is kept),
    # it and its sample replace it and the block (its number) is marked as holding it.
    c, m = y.shape[1], y.shape[2]
    top = np.empty(m)
    bottom = np.empty(m)
    top_at = np.empty(m, dtype=np.int64)
    bottom_at = np.empty(m, dtype=np.int64)
    for case in range(c):
        for i in range(m):
            top[i] = y[0, case, i]
            bottom[i] = y[0, case, i]
            top_at[i] = 0
            bottom_at[i] = 0
        for j in range(1, b):
            for i in range(m):
                v = y[j, case, i]
                above, below = v > top[i], v < bottom[i]
                top_at[i] = j if above else top_at[i]
                top[i] = v if above else top[i]
                bottom_at[i] = j if below else bottom_at[i]
                bottom[i] = v if below else bottom[i]
        for i in range(m):
            if top[i] > high[case, i]:
                high[case, i] = top[i]
                high_index[case, i] = start + top_at[i]
                high_pending[case, i] = number
            if bottom[i] < low[case, i]:
                low[case, i] = bottom[i]
                low_index[case, i] = start + bottom_at[i]
                low_pending[case, i] = number


@_compiled
def _read_pending(ring, slots, steps, number, columns, factor, base, index, pending, at):
    # The correlated outputs (base + factor × value) of the extremes held by block `number`
    # (every pending block where number < 0), read from its slot of the ring; those
    # extremes are then complete.
    c, m = pending.shape
    for case in range(c):
        for i in range(m):
            held = pending[case, i]
            if held < 0 or (number >= 0 and held != number):
                continue
            row = ((index[case, i] - held * steps) * c + case) * m
            slot = held % slots
            for q in range(len(columns)):
                at[case, i, q] = base[q] + factor[case] * ring[slot, row + columns[q]]
            pending[case, i] = -1


@_compiled
def _zero_block(start, base, high, high_index, high_pending, high_at, low, low_index,
                low_pending, low_at):  # fmt: skip
    # A block where every output is exactly 0 at every sample: its first sample is 0, where
    # the correlated outputs are `base`.
    c, m = high.shape
    for case in range(c):
        for i in range(m):
            if 0.0 > high[case, i]:
                high[case, i] = 0.0
                high_index[case, i] = start
                high_pending[case, i] = -1
                high_at[case, i, :] = base
            if 0.0 < low[case, i]:
                low[case, i] = 0.0
                low_index[case, i] = start
                low_pending[case, i] = -1
                low_at[case, i, :] = base


@_compiled
def advance_chunk(
    Phi_T,
    C_T,
    power_T,
    lifted_rows,
    Gamma_T,
    F_T,
    tau,
    lead,
    speed,
    gradients,
    fronts,
    dt,
    n_samples,
    steps,
    columns,
    ring,
    sums,
    factor,
    base,
    high,
    high_at,
    high_index,
    low,
    low_at,
    low_index,
):
    """Advance one chunk of unit 1-cosine cases over samples 0 … n_samples − 1.

    The recursion x_{j+1} = Φ x_j + Γ w(t_j + dt/2), y_j = C x_j + F w(t_j) from x_0 = 0 for
    every case of the chunk, block by block (`flexloads.envelope.recursion`); the running
    extremes are updated in place.

    Parameters
    ----------
    Phi_T : ndarray, shape (n, n)
        Φ^T, the step's state transition transposed (states are rows: x^T Φ^T).
    C_T : ndarray, shape (n, m)
        C^T, the output rows of the states transposed.
    power_T : ndarray, shape (2, n, n)
        (Φ^steps)^T and (Φ^last)^T, last = the samples of the span's last block: a lifted
        block's state carried over its b samples.
    lifted_rows : ndarray, shape (steps, n, m)
        (C Φ^j)^T for j = 0 … steps − 1: the free response's outputs over a block.
    Gamma_T, F_T : ndarray, shapes (k, n) and (k, m)
        Γ^T and F^T, rows by strip in increasing delay (per m/s at each strip).
    tau : ndarray, shape (k,)
        The strips' penetration delays, increasing (s).
    lead : float
        Inertial x of the foremost strip at t = 0 (m).
    speed : float
        Penetration speed V (m/s).
    gradients, fronts : ndarray, shape (c,)
        Each case's gradient H (m) and front (inertial x at t = 0, m).
    dt : float
        Step (s).
    n_samples, steps : int
        Samples of the span; most samples of a block (≥ 1).
    columns : ndarray of int, shape (p,)
        The correlated outputs (indices of the m outputs).
    ring : ndarray, shape (slots ≥ 1, ≥ steps c m)
        Room for the outputs of the last blocks, each (steps, c, m) (overwritten).
    sums : tuple of ndarray
        Room for the running sums of Γ and F: shapes (k + 1, n), (≥ c, k + 1, n) twice,
        (k + 1, m), (≥ c, k + 1, m) twice (overwritten).
    factor, base : ndarray, shapes (c,) and (p,)
        The correlated outputs are written as base + factor × value (1 and 0: unit values).
    high, low : ndarray, shape (c, m)
        Running max and min, updated in place (start at −inf and +inf).
    high_at, low_at : ndarray, shape (c, m, p)
        Correlated outputs at them, updated in place.
    high_index, low_index : ndarray of int64, shape (c, m)
        Their first samples, updated in place.

    Returns
    -------
    recursed, lifted, skipped, lifted_blocks : int
        Samples advanced step by step, samples of the lifted free response and samples
        before the gusts arrive (not computed), each for the whole chunk; blocks lifted.
    """
    n, m = C_T.shape
    c = len(gradients)
    slots = ring.shape[0]
    omega = np.pi * speed / gradients  # ω = π V / H (rad/s)
    phase = np.pi * (lead - fronts) / gradients  # θ(0) (rad)
    ahead = lead - fronts  # s of the foremost strip at t = 0 (m)
    latest = tau[-1]
    G_total, G_cos, G_sin, F_total, F_cos, F_sin = sums
    _running_sums(Gamma_T, tau, omega, G_total, G_cos, G_sin)
    _running_sums(F_T, tau, omega, F_total, F_cos, F_sin)
    x_T = np.zeros((c, n))
    carried = np.empty((c, n))
    states = np.empty((steps, c, n))  # (sample, case, state): each step one contiguous plane
    forced = np.empty((steps, c, n))
    states_flat = states.reshape(steps * c, n)
    # Which block holds each running extreme whose correlated outputs are still to be read
    # (−1: none).
    high_pending = np.full((c, m), -1, dtype=np.int64)
    low_pending = np.full((c, m), -1, dtype=np.int64)
    recursed = lifted = skipped = lifted_blocks = 0
    started = False
    for start in range(0, n_samples, steps):
        b = min(steps, n_samples - start)
        number = start // steps
        first, last = dt * start, dt * (start + b - 1) + dt
        # Some case with 0 ≤ s ≤ 2H at some strip within [first, last]: the foremost strip
        # the first in, the last one the last out (1e-6 m: a margin that only admits inputs
        # that are computed to zero anyway).
        busy = False
        for case in range(c):
            in_by_last = speed * last + ahead[case] >= -1e-6
            out_by_first = speed * (first - latest) + ahead[case] > 2.0 * gradients[case] + 1e-6
            if in_by_last and not out_by_first:
                busy = True
                break
        if not busy and not started:
            _zero_block(start, base, high, high_index, high_pending, high_at, low, low_index,
                        low_pending, low_at)  # fmt: skip
            skipped += b
            continue
        if number >= slots:  # its slot is the block's `slots` before: read what it holds
            _read_pending(ring, slots, steps, number - slots, columns, factor, base,
                          high_index, high_pending, high_at)  # fmt: skip
            _read_pending(ring, slots, steps, number - slots, columns, factor, base,
                          low_index, low_pending, low_at)  # fmt: skip
        y = ring[number % slots, : steps * c * m].reshape(steps, c, m)
        if busy:
            started = True
            recursed += b
            # Case by case: a case's running sums stay in the cache over the block.
            forced[:b] = 0.0
            for case in range(c):
                _add_gust_sums(forced, case, b, dt * start + dt / 2.0, dt, G_total, G_cos,
                               G_sin, tau, speed, ahead[case], gradients[case], omega[case],
                               phase[case])  # fmt: skip
            states[0] = x_T
            for j in range(b - 1):
                np.dot(states[j], Phi_T, states[j + 1])
                states[j + 1] += forced[j]
            np.dot(states[b - 1], Phi_T, x_T)
            x_T += forced[b - 1]
            y_flat = y.reshape(steps * c, m)
            np.dot(states_flat[: b * c], C_T, y_flat[: b * c])
            for case in range(c):
                _add_gust_sums(y, case, b, dt * start, dt, F_total, F_cos, F_sin, tau, speed,
                               ahead[case], gradients[case], omega[case], phase[case])  # fmt: skip
        else:
            # The free response: y_{k+j} = C Φ^j x_k, x_{k+b} = Φ^b x_k.
            for j in range(b):
                np.dot(x_T, lifted_rows[j], y[j])
            np.dot(x_T, power_T[0 if b == steps else 1], carried)
            x_T, carried = carried, x_T
            lifted += b
            lifted_blocks += 1
        _reduce_block(y, b, start, number, high, high_index, high_pending, low, low_index,
                      low_pending)  # fmt: skip
    _read_pending(ring, slots, steps, -1, columns, factor, base, high_index, high_pending,
                  high_at)  # fmt: skip
    _read_pending(ring, slots, steps, -1, columns, factor, base, low_index, low_pending,
                  low_at)  # fmt: skip
    return recursed, lifted, skipped, lifted_blocks
