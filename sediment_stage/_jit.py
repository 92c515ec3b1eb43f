"""The one place for the sediment stage's numba flags (CONVENTIONS: "one place for the JIT flags").

``fastmath`` is the safe subset: ``{"reassoc", "contract", "arcp"}``. ``fastmath=True`` would add
``nnan``, which lets LLVM fold ``isnan``/``isfinite`` to constants and silently disables the health
guards. Two flavours of the same loops exist: ``JIT_SERIAL`` (no threading runtime, used for one
thread) and ``JIT_PARALLEL`` (``prange`` over particles, one parallel region per substep).
The two flavours are two source functions (``rebuild_serial``/``rebuild_parallel``, ``advance_*``
in ``kernels.py``), not one Python function compiled twice: numba's on-disk cache keys an entry on
the function and its signature, not on its target options, so a serial and a parallel dispatcher
of one function would load each other's machine code from the cache (numba issue #6845).
"""
import logging
import math
import os

import numba
import numpy as np

log = logging.getLogger("sediment_stage")

FASTMATH = {"reassoc", "contract", "arcp"}
# error_model="numpy": no ZeroDivisionError branch on every division (x/0 gives inf/nan, which
# the health guard catches)
JIT_INNER = dict(cache=True, error_model="numpy", fastmath=FASTMATH)
# inline="always" for callees that take arrays: a non-inlined call costs NRT reference counting on
# every array argument (measured: ~500 ns per particle-substep for particle_step's ~45 arrays)
JIT_INLINE = dict(cache=True, error_model="numpy", fastmath=FASTMATH, inline="always")
JIT_SERIAL = dict(cache=True, error_model="numpy", fastmath=FASTMATH, parallel=False)
JIT_PARALLEL = dict(cache=True, error_model="numpy", fastmath=FASTMATH, parallel=True)


@numba.njit(cache=True, parallel=True)
def _thread_ids(n):
    out = np.empty(n, np.int64)
    for i in numba.prange(n):
        s = 0.0
        for k in range(20000):          # enough work per iteration for the pool to spread it
            s += math.sqrt(k + i)
        out[i] = numba.get_thread_id() + (0 if s >= 0 else 1)
    return out


def threads_in_use(n_threads):
    """How many distinct threads a prange really ran on (PyMPDATA-style start-up check)."""
    return int(np.unique(_thread_ids(64 * n_threads)).size)


def set_threads(n_threads):
    """Honour a thread count (Snakemake does not set NUMBA_NUM_THREADS); return the count used.

    With more than one thread, check that prange really spreads over them and log a warning if
    not (e.g. NUMBA_NUM_THREADS=1 in the environment or a serial threading layer)."""
    if n_threads is None:
        n_threads = int(os.environ.get("SEDIMENT_THREADS", "1"))
    requested = int(n_threads)
    if requested < 1:
        raise ValueError(f"threads = {n_threads!r}: allowed an integer >= 1 "
                         "(--threads, or SEDIMENT_THREADS in the environment)")
    n_threads = min(requested, numba.config.NUMBA_NUM_THREADS)
    if n_threads < requested:
        log.warning("--threads %d requested, numba allows %d (NUMBA_NUM_THREADS)", requested,
                    n_threads)
    numba.set_num_threads(n_threads)
    if n_threads > 1:
        used = threads_in_use(n_threads)
        if used < n_threads:
            log.warning("prange ran on %d of %d threads (threading layer %s)", used, n_threads,
                        numba.threading_layer())
    return n_threads
