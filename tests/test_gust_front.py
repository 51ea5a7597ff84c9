"""flexloads.gust.front_ahead_of: a discrete gust placed so that every strip starts in still air."""

import numpy as np

from flexloads.gust import OneMinusCosineGust, front_ahead_of


def test_front_one_metre_ahead_of_the_foremost_strip_and_all_strips_start_in_still_air():
    positions = np.array([[3.0, 0.0, 0.0], [-7.5, 4.0, 0.1], [5.25, -1.0, 0.0]])
    front = front_ahead_of(positions)
    assert front == 6.25
    assert front_ahead_of(positions[:, 0]) == front
    assert front_ahead_of(positions, clearance=0.0) == 5.25
    gust = OneMinusCosineGust(5.0, 20.0, front=front)
    np.testing.assert_array_equal(gust(positions, 0.0), 0.0)
    # Flying at 250 m/s the foremost strip meets the front after 1 m / 250 m/s = 4 ms.
    moved = positions + np.array([250.0 * 0.0041, 0.0, 0.0])
    assert np.abs(gust(moved, 0.0)).max() > 0.0
    assert np.abs(gust(positions + np.array([250.0 * 0.0039, 0.0, 0.0]), 0.0)).max() == 0.0
