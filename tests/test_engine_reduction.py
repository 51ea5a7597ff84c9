"""The engine's block reduction against a brute-force time history of a small system.

`flexloads.envelope.recursion.advance` reduces each block of samples to its max and min per
case and output (`flexloads.envelope.kernel`), the first sample of each, and reads the
correlated outputs at each new running extreme; it sums the strips inside a gust from
running sums over the strips by delay, not strip by strip. Here a random stable system is
stepped sample by sample for every case (x_{j+1} = Φ x_j + Γ w(t_j + dt/2),
y_j = C x_j + F w(t_j), the strip gusts formed strip by strip), the whole history kept; its
max and min, their first samples and the correlated rows there are what `advance` must give,
whatever the block length and however often the kept blocks are read.
"""

import numpy as np
import pytest

from flexloads.envelope.recursion import CHUNK, Discrete, advance

N, K, DT, SAMPLES = 6, 4, 0.01, 230
SPEED, LEAD = 50.0, 3.0


def _system() -> Discrete:
    rng = np.random.default_rng(7)
    rotation, _ = np.linalg.qr(rng.standard_normal((N, N)))
    Phi = 0.97 * rotation  # stable, oscillatory
    Gamma = rng.standard_normal((N, K))
    C = rng.standard_normal((5, N))
    F = rng.standard_normal((5, K))
    # Extra rows: a copy of row 0, a row that is exactly 0 at every sample (every sample a
    # tie: the first must be kept), and one of a single strip's gust alone.
    C = np.vstack([C, C[0], np.zeros(N), np.zeros(N)])
    F = np.vstack([F, F[0], np.zeros(K), np.eye(K)[2]])
    return Discrete(Phi, Gamma, C, F, DT)


def _unit(t, delays, gradients, fronts):
    # Unit 1-cosine at each strip and case, (k, c), at the time t (s).
    s = SPEED * (t - delays[:, None]) + (LEAD - fronts)[None, :]
    inside = (s >= 0.0) & (s <= 2.0 * gradients[None, :])
    return np.where(inside, 0.5 * (1.0 - np.cos(np.pi * s / gradients[None, :])), 0.0)


def _histories(system, delays, gradients, fronts):
    # y (samples, m, cases), all cases stepped together sample by sample.
    x = np.zeros((N, len(gradients)))
    y = np.empty((SAMPLES, system.C.shape[0], len(gradients)))
    for j in range(SAMPLES):
        t = j * DT
        y[j] = system.C @ x + system.F @ _unit(t, delays, gradients, fronts)
        x = system.Phi @ x + system.Gamma @ _unit(t + DT / 2, delays, gradients, fronts)
    return y


@pytest.fixture(scope="module")
def case():
    system = _system()
    rng = np.random.default_rng(11)
    count = CHUNK + 5  # two chunks
    gradients = np.sort(rng.uniform(5.0, 30.0, count))
    # Fronts 0 m to 60 m ahead: gusts arriving after t = 0, some chunks' first blocks skipped.
    fronts = LEAD + np.sort(rng.uniform(0.0, 60.0, count))
    delays = np.array([0.0, 0.05, 0.11, 0.2])
    picked = np.array([0, 2, 3, 6])
    return system, delays, gradients, fronts, picked, _histories(system, delays, gradients,
                                                                 fronts)  # fmt: skip


@pytest.mark.parametrize("steps", [32, 7, 1])
def test_extremes_samples_and_correlated_rows_equal_the_brute_force(case, steps):
    system, delays, gradients, fronts, picked, y = case
    high, low, work = advance(system, SAMPLES, delays, LEAD, SPEED, gradients, fronts, picked,
                              steps)  # fmt: skip
    assert work.skipped > 0 and work.recursed > 0
    scale = np.abs(y).max(axis=(0, 2))  # per output, for the rounding of a batched product
    scale[scale == 0.0] = 1.0
    cases = np.arange(len(gradients))
    for extreme, reduce in ((high, np.max), (low, np.min)):
        expected = reduce(y, axis=0).T  # (c, m)
        assert np.all(np.abs(extreme.value - expected) <= 1e-12 * scale)
        # The engine's sample holds the extreme (to rounding) and nothing earlier beats it;
        # the correlated rows are the history's at that sample.
        reached = y[extreme.index, np.arange(y.shape[1])[None, :], cases[:, None]]
        assert np.all(np.abs(reached - expected) <= 1e-12 * scale)
        history_at = y[extreme.index[:, :, None], picked[None, None, :],
                       cases[:, None, None]]  # fmt: skip
        assert np.all(np.abs(extreme.at - history_at) <= 1e-12 * scale[picked])
    # Every sample of the zero row ties: its extremes are 0 at the first sample, exactly.
    for extreme in (high, low):
        assert np.all(extreme.value[:, 6] == 0.0) and np.all(extreme.index[:, 6] == 0)
        assert np.all(extreme.at[:, 6, :][:, picked == 6] == 0.0)
    # The copy of row 0 has row 0's extremes and samples.
    np.testing.assert_array_equal(high.index[:, 5], high.index[:, 0])
    np.testing.assert_array_equal(low.value[:, 5], low.value[:, 0])


def test_strips_in_any_order_give_the_same_extremes(case):
    # The kernel sums the strips inside a gust as one run of the strips sorted by delay: the
    # strips given in another order (delays, Γ and F columns permuted alike) are the same
    # aircraft, and give the brute force's extremes, samples and correlated rows.
    system, delays, gradients, fronts, picked, y = case
    order = np.array([2, 0, 3, 1])
    shuffled = Discrete(system.Phi, system.Gamma[:, order], system.C, system.F[:, order],
                        system.dt)  # fmt: skip
    high, low, _ = advance(shuffled, SAMPLES, delays[order], LEAD, SPEED, gradients, fronts,
                           picked, 7)  # fmt: skip
    scale = np.abs(y).max(axis=(0, 2))
    scale[scale == 0.0] = 1.0
    for extreme, reduce in ((high, np.max), (low, np.min)):
        assert np.all(np.abs(extreme.value - reduce(y, axis=0).T) <= 1e-12 * scale)
    reference = advance(system, SAMPLES, delays, LEAD, SPEED, gradients, fronts, picked, 7)
    np.testing.assert_array_equal(high.index, reference[0].index)
    np.testing.assert_array_equal(low.index, reference[1].index)


@pytest.mark.parametrize("slots", [1, 2, 50])
def test_correlated_rows_read_from_any_ring_are_the_history_s(case, slots):
    # The correlated outputs at a running extreme are read when the block holding it leaves
    # the ring of the last `slots` blocks (or at the chunk's end): a ring of one block reads
    # at every block, a ring longer than the span only at the end; the same values, bit for
    # bit (they are copies of the same block's outputs), and the history's.
    system, delays, gradients, fronts, picked, y = case
    high, low, _ = advance(system, SAMPLES, delays, LEAD, SPEED, gradients, fronts, picked, 7,
                           ring_slots=slots)  # fmt: skip
    reference = advance(system, SAMPLES, delays, LEAD, SPEED, gradients, fronts, picked, 7)
    for ours, theirs in zip((high, low), reference[:2], strict=True):
        np.testing.assert_array_equal(ours.index, theirs.index)
        np.testing.assert_array_equal(ours.at, theirs.at)
    scale = np.abs(y).max(axis=(0, 2))
    scale[scale == 0.0] = 1.0
    cases = np.arange(len(gradients))
    for extreme in (high, low):
        history_at = y[extreme.index[:, :, None], picked[None, None, :], cases[:, None, None]]
        assert np.all(np.abs(extreme.at - history_at) <= 1e-12 * scale[picked])


def test_correlated_rows_written_as_totals_are_offset_plus_scaled_units(case):
    # With a scale per case (the amplitude) and an offset per correlated output (its 1-g
    # value) the correlated rows are offset + scale × the unit rows, at the same samples;
    # at a sample before the gusts arrive (unit value 0) they are the offset.
    system, delays, gradients, fronts, picked, _ = case
    rng = np.random.default_rng(3)
    scale = rng.uniform(0.5, 9.0, len(gradients))
    offset = rng.standard_normal(len(picked))
    unit = advance(system, SAMPLES, delays, LEAD, SPEED, gradients, fronts, picked, 7)
    total = advance(system, SAMPLES, delays, LEAD, SPEED, gradients, fronts, picked, 7,
                    scale=scale, offset=offset)  # fmt: skip
    for u, t in zip(unit[:2], total[:2], strict=True):
        np.testing.assert_array_equal(u.value, t.value)
        np.testing.assert_array_equal(u.index, t.index)
        np.testing.assert_allclose(t.at, offset + scale[:, None, None] * u.at, rtol=1e-15,
                                   atol=1e-15 * np.abs(offset).max())  # fmt: skip
    # Row 6 of C and F is 0: every sample ties, the extreme is at sample 0, before the gusts.
    np.testing.assert_array_equal(
        total[0].at[:, 6, :], np.broadcast_to(offset, (len(gradients), len(picked)))
    )


def test_non_finite_systems_and_negative_delays_are_refused(case):
    # The compiled reduction skips what does not compare: a NaN anywhere would leave
    # finite, wrong extremes; a strip ahead of the foremost one (a negative delay) would
    # be skipped before its gust arrives. Both are refused, not reduced.
    system, delays, gradients, fronts, picked, _ = case
    Gamma = system.Gamma.copy()
    Gamma[0, 1] = np.nan
    broken = Discrete(system.Phi, Gamma, system.C, system.F, system.dt)
    with pytest.raises(ValueError, match="Gamma has non-finite values"):
        advance(broken, SAMPLES, delays, LEAD, SPEED, gradients, fronts, picked)
    with pytest.raises(ValueError, match="delays must be 0 or more"):
        advance(system, SAMPLES, delays - 0.1, LEAD, SPEED, gradients, fronts, picked)


def test_any_caller_s_arrays_reuse_the_one_compiled_signature(case):
    # The compiled loop specializes on its arguments' types and layouts: read-only,
    # Fortran-ordered or float32 arrays from a caller would each compile it again (seconds)
    # or fail to type; advance hands it fresh C-ordered float64 copies, one signature.
    from flexloads.envelope.kernel import advance_chunk

    system, delays, gradients, fronts, picked, _ = case
    reference = advance(system, SAMPLES, delays, LEAD, SPEED, gradients, fronts, picked, 7)
    signatures = len(advance_chunk.signatures)
    frozen = [np.asfortranarray(a) for a in (system.Phi, system.Gamma, system.C, system.F)]
    for a in frozen:
        a.flags.writeable = False
    odd = Discrete(*frozen, system.dt)
    read_only = gradients.copy()
    read_only.flags.writeable = False
    high, _, _ = advance(odd, SAMPLES, delays.astype(np.float32), LEAD, SPEED, read_only,
                           fronts.astype(np.float32), picked.astype(np.int32), 7)  # fmt: skip
    assert len(advance_chunk.signatures) == signatures
    np.testing.assert_array_equal(high.index, reference[0].index)
