"""Shared test set-up.

The parallel-equals-serial tests need two real threads. numba's pool size is fixed at import from
NUMBA_NUM_THREADS (default: the machine's cores), so on a one-core runner it is raised to 2 here,
before any test module imports numba (two threads on one core are slower, not wrong).
"""
import os

if "NUMBA_NUM_THREADS" not in os.environ and (os.cpu_count() or 1) < 2:
    os.environ["NUMBA_NUM_THREADS"] = "2"

import pytest  # noqa: E402


@pytest.fixture
def two_numba_threads():
    """numba's parallel loops on 2 threads for the test, checked, and the count restored after.

    The DEM's ``threads`` argument only sets how many blocks the work is split into; how many
    threads run them is numba's process-wide setting, which ``sediment_stage.run.run`` and
    ``prepare_bed`` (called in-process by earlier tests) leave at their own count."""
    import numba

    from sediment_stage._jit import threads_in_use
    before = numba.get_num_threads()
    numba.set_num_threads(2)
    try:
        used = threads_in_use(2)
        assert used == 2, (f"prange ran on {used} of 2 threads (threading layer "
                           f"{numba.threading_layer()}): the parallel path is not exercised")
        yield 2
    finally:
        numba.set_num_threads(before)
