"""Shared test set-up: where the test data lives, the numba cache, the thread count.

Everything the tests read is inside the repository (``tests/data/``, see its README): the real
DualSPHysics 5.4 fixture files, the reference data and the DualSPHysics reference case files.
"""
import os
import sys
from pathlib import Path

# One on-disk numba cache for the whole suite and the subprocesses it starts (they inherit the
# environment). It lives with the virtual environment, whose numba it belongs to. Set before
# anything imports numba, which reads it once.
os.environ.setdefault("NUMBA_CACHE_DIR", str(Path(sys.prefix) / "var" / "pydsph-numba-cache"))

import numba  # noqa: E402
import pytest  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
DATA = REPO / "tests" / "data"
FIXTURES = DATA / "fixtures"
REFDATA = DATA / "refdata"
CASES = DATA / "cases"
EXAMPLES = REPO / "examples"


@pytest.fixture(scope="session")
def fixtures_dir() -> Path:
    return FIXTURES


@pytest.fixture(scope="session")
def refdata_dir() -> Path:
    return REFDATA


@pytest.fixture(autouse=True)
def _thread_count_unchanged():
    """An in-process run that sets the thread count must put it back (numba's is process-wide, so a
    leak would make later tests depend on the order they run in)."""
    before = numba.get_num_threads()
    yield
    after = numba.get_num_threads()
    numba.set_num_threads(before)
    assert after == before, f"the test left numba's thread count at {after} (was {before})"


def two_threads() -> None:
    """Skip unless numba can run 2 threads here; set the count to 2 (restored by the autouse fixture)."""
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip(f"needs 2 threads; NUMBA_NUM_THREADS is {numba.config.NUMBA_NUM_THREADS}")
    numba.set_num_threads(2)
    assert numba.get_num_threads() == 2
