import sys
from pathlib import Path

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
