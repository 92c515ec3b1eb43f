"""The one place for the fluid stage's numba flags, its cache guard and its thread setup.

* ``JIT`` / ``JIT_PARALLEL``: decorator keyword sets. ``fastmath`` is restricted to
  ``reassoc, contract, arcp``: ``fastmath=True`` would add ``nnan``, which makes ``isnan``
  constant-false and silently disables the NaN health guard.
* numba's on-disk cache (``cache=True``) keys a compiled function on the file that holds it, not
  on the files of its callees (``kernels.py``, ``physics.py``). :func:`_invalidate_stale_cache`
  keeps a hash of all numba sources of this package next to the cache and wipes the package's
  cache files when any of them changed, so an edit of a formula can never run stale machine code.
* :func:`set_threads` honours a thread count (Snakemake does not set ``NUMBA_NUM_THREADS``) and
  returns the count numba really uses.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba

FASTMATH = {"reassoc", "contract", "arcp"}
JIT = dict(cache=True, nogil=True, fastmath=FASTMATH, error_model="numpy")
JIT_PARALLEL = dict(JIT, parallel=True)

# the modules whose njit functions form one call graph (a change to any of them invalidates all)
NUMBA_SOURCES = ("kernels.py", "physics.py", "sph_loops.py", "_jit.py")


def _invalidate_stale_cache() -> None:
    here = Path(__file__).resolve().parent
    cache_dir = here / "__pycache__"
    h = hashlib.sha256()
    for name in NUMBA_SOURCES:
        p = here / name
        if p.exists():
            h.update(name.encode())
            h.update(p.read_bytes())
    digest = h.hexdigest()
    stamp = cache_dir / "fluid_stage_numba_sources.sha256"
    try:
        if stamp.exists() and stamp.read_text().strip() == digest:
            return
        cache_dir.mkdir(exist_ok=True)
        for f in cache_dir.iterdir():
            if f.suffix in (".nbi", ".nbc") and f.name.split(".")[0] in {
                    n[:-3] for n in NUMBA_SOURCES}:
                try:
                    f.unlink()
                except OSError:
                    pass
        tmp = stamp.with_name(stamp.name + f".{os.getpid()}")
        tmp.write_text(digest)
        os.replace(tmp, stamp)
    except OSError:  # read-only install: numba then falls back to its own cache locations
        pass


_invalidate_stale_cache()


def prefer_workqueue_threading_layer() -> str:
    """Use numba's ``workqueue`` threading layer in a process that runs the fluid stage as a
    program (its CLI and the SPH/flume benchmarks call it, nothing calls it on import), unless
    NUMBA_THREADING_LAYER is set; return the layer chosen.

    Why: with the default OpenMP layer a loaded machine (more runnable threads than cores, as on
    a shared box) makes every parallel region wait for a descheduled worker; measured at 40k
    particles, 2 threads, load ~7: 113 ms per step with omp vs 42-55 ms with workqueue (by
    hand); beside one busy job 2 threads run at 0.80 of 1 thread's speed with omp and 0.95 with
    workqueue (``python -m benchmarks layers --stage sph``).

    The DEM does not use it: its two parallel regions per substep are short (~0.1 ms on the
    3,351-grain bed of ``config/paper.yaml``, 2 threads, this 2-core machine), and the
    workqueue's sleeping workers make it 2.7x slower on a quiet machine, while next to one
    other busy 1-thread job OpenMP is 1.5x slower (a 5k bed with fluid forcing, medians of 3
    rounds: ``python -m benchmarks layers --stage dem``, docs/validation/threading_layers_dem.json). Snakemake does not oversubscribe the cores it is given, so the sediment CLI keeps
    numba's default; on a shared machine set NUMBA_THREADING_LAYER=workqueue.

    The layer is process-wide and fixed at the first parallel launch; workqueue forbids nested
    parallel launches (neither stage has any). The result does not depend on the layer: both
    stages split their loops into the same blocks for a given thread count
    (``tests/test_dem_contact.py``).
    """
    if "NUMBA_THREADING_LAYER" not in os.environ:
        numba.config.THREADING_LAYER = "workqueue"
    return numba.config.THREADING_LAYER


def set_threads(n_threads: int | None) -> int:
    """Use ``n_threads`` numba threads (None: numba's default); return the count in use."""
    if n_threads is not None:
        n = int(n_threads)
        if n < 1:
            raise ValueError(f"threads = {n_threads!r}: allowed an integer >= 1")
        n = min(n, numba.config.NUMBA_NUM_THREADS)
        numba.set_num_threads(n)
    return numba.get_num_threads()


@numba.njit(**JIT_PARALLEL)
def _thread_ids(out):
    for i in numba.prange(out.size):
        out[i] = numba.get_thread_id()


def distinct_threads_seen(n_items: int = 4096) -> int:
    """How many distinct threads a prange loop really used (PyMPDATA-style start-up check)."""
    import numpy as np
    ids = np.full(n_items, -1, dtype=np.int64)
    _thread_ids(ids)
    return int(np.unique(ids).size)
