import sys
from pathlib import Path

import numpy as np
import pytest

from flexloads.threads import limit_blas_threads

# The test helpers (exact solutions, model builders) live beside the tests.
sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture(autouse=True, scope="session")
def _blas_threads_for_small_problems():
    # The suite's dense problems are small: one BLAS thread, as flexloads.threads picks
    # (a full pool made the suite 4x slower on a loaded 2-core machine, issue 9).
    with limit_blas_threads():
        yield


# The twin-jet trimmed at the paper's condition, its linearization and the paper's LQR gain,
# built once for the whole session: a dozen test modules read them, and each rebuild costs
# about a second. The results are frozen dataclasses; their arrays are made read-only here,
# so a test that wrote into them would fail instead of changing what the next test reads.
PAPER_AIRSPEED = 250.0  # m/s
PAPER_ALTITUDE = 7620.0  # m


def _read_only(result):
    for value in vars(result).values():
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
    return result


@pytest.fixture(scope="session")
def twinjet_model():
    """The bundled twin-jet's `FlightModel`."""
    from flexloads.dynamics.eom import build_flight_model
    from flexloads.model import load_model

    return build_flight_model(load_model("twinjet"))


@pytest.fixture(scope="session")
def twinjet_trim(twinjet_model):
    """Its `TrimResult` in level flight at 250 m/s and 7620 m (the paper's Sec. IV.A)."""
    from flexloads.dynamics.trim import TrimCondition, trim

    return _read_only(trim(twinjet_model, TrimCondition(PAPER_AIRSPEED, PAPER_ALTITUDE)))


@pytest.fixture(scope="session")
def twinjet_linear(twinjet_model, twinjet_trim):
    """Its `LinearModel` about that trim (76 states)."""
    from flexloads.dynamics.linearize import linearize

    return _read_only(linearize(twinjet_model, twinjet_trim))


@pytest.fixture(scope="session")
def twinjet_gain(twinjet_linear):
    """The LQR gain G (4 × 76) of the paper's Eq. (18) weights on that linear model."""
    from flexloads.control.lqr import lqr_gain, paper_weights

    gain = lqr_gain(twinjet_linear.A, twinjet_linear.B, *paper_weights(twinjet_linear))
    gain.flags.writeable = False
    return gain
