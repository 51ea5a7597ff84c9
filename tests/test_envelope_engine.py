"""The batched gust engine against fly_gust case by case, and its amplitude sharing."""

import numpy as np
import pytest

from flexloads.envelope.engine import run_gust_batch
from flexloads.gust import OneMinusCosineGust
from flexloads.loads.stations import MonitoringStation
from flexloads.outputs import station_load_outputs
from flexloads.response import fly_gust

STATIONS = (
    MonitoringStation("wing_root", "right_wing", 0.0),
    MonitoringStation("wing_mid", "right_wing", 3.1),
)
TIMES = np.arange(0.0, 1.5, 0.005)
# The 1e-10 is relative to each output's own peak; an output that stays below 1e-6 of the
# largest peak of its unit is rounding noise of a symmetric response (the roll rate in a
# vertical gust, 1e-11 of the pitch rate) and is held to 1e-10 of that largest peak; no scale
# is below FLOOR (SI units: 1 mm, 1 mrad, 1 mN, …) — the plunge velocity in a lateral gust,
# 2e-13 m/s, is noise with no larger output of its unit (zero in exact arithmetic; the
# engine's strip sums, grouped otherwise than fly_gust's, give it 1.05e-14 m/s apart).
NOISE, FLOOR = 1e-6, 1e-3


def _scales(dataset, names, units):
    # Per output the scale its 1e-10 is relative to (above).
    peaks = np.array([np.abs(_history(dataset, name)).max() for name in names])
    unit_peak = {u: max(p for p, v in zip(peaks, units, strict=True) if v == u) for u in set(units)}
    return np.array([max(p if p > NOISE * unit_peak[u] else unit_peak[u], FLOOR)
                     for p, u in zip(peaks, units, strict=True)])  # fmt: skip


def _batch_scale(result):
    # As _scales, from a batch: an output's peak over the cases, or its unit's for noise.
    peaks = np.maximum(np.abs(result.maximum), np.abs(result.minimum)).max(axis=0)
    units = np.array(result.units)
    unit_peak = np.array([peaks[units == u].max() for u in units])
    return np.maximum(np.where(peaks > NOISE * unit_peak, peaks, unit_peak), FLOOR)


@pytest.fixture(scope="module")
def monitored(twinjet_model, twinjet_trim, twinjet_linear):
    return station_load_outputs(twinjet_model, twinjet_trim, twinjet_linear, STATIONS)


def _history(dataset, name):
    # One output's time history out of a fly_gust Dataset.
    if name.startswith("load/"):
        _, station, load = name.split("/")
        return dataset["load_incremental"].sel(station=station, load=load).values
    if "/" in name:
        quantity, component = name.split("/", 1)
        return dataset[quantity].sel(component=component).values
    return dataset[name].values


def test_batch_matches_fly_gust_one_by_one(
    twinjet_model, twinjet_trim, twinjet_linear, twinjet_gain, monitored
):
    gusts = [OneMinusCosineGust(a, h, front=f)
             for a, h, f in ((5.0, 9.0, 0.0), (-7.5, 30.0, -20.0), (3.0, 60.0, 0.0),
                             (-4.0, 107.0, 10.0))]  # fmt: skip
    result = run_gust_batch(twinjet_model, twinjet_trim, twinjet_linear, gusts, TIMES,
                            gain=twinjet_gain, load_outputs=monitored)  # fmt: skip
    assert not result.shared.any() and result.n_solutions == len(gusts)
    assert any(n.startswith("load/wing_mid/") for n in result.names)
    for i, gust in enumerate(gusts):
        dataset = fly_gust(twinjet_model, twinjet_trim, twinjet_linear, gust, TIMES,
                           gain=twinjet_gain, load_outputs=monitored)  # fmt: skip
        scales = _scales(dataset, result.names, result.units)
        for j, name in enumerate(result.names):
            history = _history(dataset, name)
            assert history.shape == TIMES.shape
            scale = scales[j]
            for extreme, index, reference in (
                (result.maximum, result.index_of_max, history.max()),
                (result.minimum, result.index_of_min, history.min()),
            ):
                assert abs(extreme[i, j] - reference) <= 1e-10 * scale, (name, i)
                # The time is defined only where the output moves off rounding noise.
                if abs(reference) > 1e-3 * scale:
                    assert history[index[i, j]] == pytest.approx(reference, rel=1e-10)
                    assert (
                        abs(
                            result.times[index[i, j]]
                            - TIMES[np.flatnonzero(np.abs(history - reference) <= 1e-10 * scale)[0]]
                        )
                        <= 1e-12
                    ), (name, i)


def test_amplitude_copies_share_one_solution(
    twinjet_model, twinjet_trim, twinjet_linear, twinjet_gain, monitored
):
    amplitudes = (5.0, -5.0, 12.0, -0.5)
    copies = [OneMinusCosineGust(a, 40.0) for a in amplitudes]
    shared = run_gust_batch(twinjet_model, twinjet_trim, twinjet_linear, copies, TIMES,
                            gain=twinjet_gain, load_outputs=monitored)  # fmt: skip
    assert shared.n_solutions == 1
    np.testing.assert_array_equal(shared.shared, [False, True, True, True])
    # Each copy solved on its own: a batch of one, nothing to share.
    for i, gust in enumerate(copies):
        alone = run_gust_batch(twinjet_model, twinjet_trim, twinjet_linear, [gust], TIMES,
                               gain=twinjet_gain, load_outputs=monitored)  # fmt: skip
        scale = np.maximum(np.abs(alone.maximum[0]), np.abs(alone.minimum[0])) + 1e-300
        assert np.all(np.abs(shared.maximum[i] - alone.maximum[0]) <= 1e-12 * scale)
        assert np.all(np.abs(shared.minimum[i] - alone.minimum[0]) <= 1e-12 * scale)
        moving = np.minimum(np.abs(alone.maximum[0]), np.abs(alone.minimum[0])) > 1e-6 * scale
        np.testing.assert_array_equal(shared.index_of_max[i][moving], alone.index_of_max[0][moving])
        np.testing.assert_array_equal(shared.index_of_min[i][moving], alone.index_of_min[0][moving])
    # A down gust's max is the up gust's min, mirrored.
    np.testing.assert_allclose(shared.maximum[1], -shared.minimum[0], rtol=1e-14, atol=0)


def test_small_blocks_give_the_same_extremes(twinjet_model, twinjet_trim, twinjet_linear):
    gusts = [OneMinusCosineGust(5.0, h) for h in (12.0, 50.0, 90.0)]
    whole = run_gust_batch(twinjet_model, twinjet_trim, twinjet_linear, gusts, TIMES)
    blocked = run_gust_batch(twinjet_model, twinjet_trim, twinjet_linear, gusts, TIMES,
                             block_elements=1)  # fmt: skip
    # Blocks of one step are step-by-step recursion only; longer idle blocks are the lifted
    # free response C Φ^j x_k: the same to rounding, against each output's peak (outputs of
    # rounding noise against their unit's, as `_batch_scale`); 1.0e-12 measured (the pitch
    # rate: Φ^j formed by products, the lightly damped modes carrying its rounding).
    scale = _batch_scale(whole)
    # Every (case, sample) is accounted once: recursed, lifted or skipped; blocks of one step
    # lift nothing a step-by-step recursion would not (each is Φ x), gusts from t = 0 skip none.
    for result in (whole, blocked):
        work = result.work
        assert work.recursed + work.lifted + work.skipped == len(gusts) * len(TIMES)
        assert work.recursed > 0 and work.lifted > 0 and work.skipped == 0
    assert np.all(np.abs(blocked.maximum - whole.maximum) <= 1e-11 * scale)
    assert np.all(np.abs(blocked.minimum - whole.minimum) <= 1e-11 * scale)


def test_lateral_gust_matches_fly_gust(twinjet_model, twinjet_trim, twinjet_linear):
    gust = OneMinusCosineGust(4.0, 25.0, direction="lateral")
    result = run_gust_batch(twinjet_model, twinjet_trim, twinjet_linear,
                            [OneMinusCosineGust(5.0, 25.0), gust], TIMES)  # fmt: skip
    assert result.n_solutions == 2
    dataset = fly_gust(twinjet_model, twinjet_trim, twinjet_linear, gust, TIMES)
    scales = _scales(dataset, result.names, result.units)
    for j, name in enumerate(result.names):
        history = _history(dataset, name)
        scale = scales[j]
        assert abs(result.maximum[1, j] - history.max()) <= 1e-10 * scale, name
        assert abs(result.minimum[1, j] - history.min()) <= 1e-10 * scale, name


def test_bad_times_are_refused(twinjet_model, twinjet_trim, twinjet_linear):
    with pytest.raises(ValueError, match="at least one gust"):
        run_gust_batch(twinjet_model, twinjet_trim, twinjet_linear, [], TIMES)
    with pytest.raises(ValueError, match="equally spaced"):
        run_gust_batch(twinjet_model, twinjet_trim, twinjet_linear,
                       [OneMinusCosineGust(5.0, 20.0)], np.array([0.0, 0.1, 0.3]))  # fmt: skip
    # The recursion starts from the trim at t = 0: a grid from 0.5 s would report the
    # response of a gust met at 0 s at times 0.5 s late.
    with pytest.raises(ValueError, match="start at 0"):
        run_gust_batch(twinjet_model, twinjet_trim, twinjet_linear,
                       [OneMinusCosineGust(5.0, 20.0)], 0.5 + TIMES)  # fmt: skip


def test_cases_out_of_order_and_idle_chunks_match_each_case_alone(
    twinjet_model, twinjet_trim, twinjet_linear
):
    # More cases than one chunk of columns, shuffled, with fronts far enough apart that some
    # chunks have no gust on the aircraft in some blocks: each case's extremes are those of
    # the case run alone (its inputs formed with no other case beside it).
    from flexloads.envelope.recursion import CHUNK

    rng = np.random.default_rng(13)
    count = CHUNK + 9
    gradients = rng.uniform(9.0, 107.0, count)
    fronts = rng.choice([0.0, 150.0, 300.0], count)
    gusts = [OneMinusCosineGust(5.0, h, front=f) for h, f in zip(gradients, fronts, strict=True)]
    batch = run_gust_batch(twinjet_model, twinjet_trim, twinjet_linear, gusts, TIMES,
                           block_elements=15_000)  # fmt: skip
    scale = _batch_scale(batch)
    # 1e-11: a column's rounding depends on the kernel BLAS picks for a product's width (one
    # column alone is a matrix-vector product); measured up to 2e-12 of the scale here, the
    # lightly damped modes carrying it over ~300 steps. Against fly_gust it is 1e-10 (below).
    for i in rng.choice(count, 4, replace=False):
        alone = run_gust_batch(twinjet_model, twinjet_trim, twinjet_linear, [gusts[i]], TIMES)
        assert np.all(np.abs(batch.maximum[i] - alone.maximum[0]) <= 1e-11 * scale)
        assert np.all(np.abs(batch.minimum[i] - alone.minimum[0]) <= 1e-11 * scale)
    # A gust whose front starts 300 m ahead (inertial x; the aircraft flies along +x, its
    # foremost strip at x = -1.1 m) reaches the aircraft only after 1.2 s.
    late = np.flatnonzero(fronts == 300.0)[0]
    assert np.abs(batch.maximum[late]).max() > 1e-3  # it did reach the aircraft
    assert batch.work.skipped > 0  # blocks before the far fronts arrive: not computed
    dataset = fly_gust(twinjet_model, twinjet_trim, twinjet_linear, gusts[late], TIMES)
    scales = _scales(dataset, batch.names, batch.units)
    for j, name in enumerate(batch.names):
        history = _history(dataset, name)
        assert abs(batch.maximum[late, j] - history.max()) <= 1e-10 * scales[j], name
        assert abs(batch.minimum[late, j] - history.min()) <= 1e-10 * scales[j], name
