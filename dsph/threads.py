"""The numba thread count of one tool or solver run, put back when the run ends.

numba's thread count is process-wide: a run called in-process (tests, scripts) must not change
the count of whatever runs after it.
"""
from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numba


@contextmanager
def thread_count(n: int | None = None) -> Iterator[int]:
    """Run with ``n`` threads (0: all, NUMBA_NUM_THREADS; None: as now, for a run that may set
    the count later, e.g. a tool's ``-threads:n``); at most NUMBA_NUM_THREADS. Yields the count
    in use and restores the previous one on exit."""
    before = numba.get_num_threads()
    limit = numba.config.NUMBA_NUM_THREADS
    if n is not None:
        numba.set_num_threads(min(n, limit) if n > 0 else limit)
    try:
        yield numba.get_num_threads()
    finally:
        numba.set_num_threads(before)
