"""The one place that holds numba's settings for parsph.

Every kernel is compiled with :func:`njit` from this module, so the flags are set once:

* ``cache=True``: compiled kernels are stored on disk (``__pycache__`` beside the source, or
  ``NUMBA_CACHE_DIR``), so a test suite or a second run does not recompile them.
* ``NUMBA_DISABLE_JIT=1`` in the environment makes every kernel run as plain Python (numba
  honours it itself); a test runs a small case that way so kernels stay debuggable.
* ``parallel``: kernels that loop over particles use :data:`prange`, so a rank may use several
  threads where that pays.  With one thread per MPI rank (``NUMBA_NUM_THREADS=1``, what the
  Makefile sets) the parallel back end costs nothing and gained about 2 % over plain ``@njit``
  with numba 0.56 here (``benchmarks/heat_step.py`` measures both).  There is deliberately no
  switch for it: numba's on-disk cache does not key on the compile flags, so a switch would
  silently load whichever variant was cached first.
"""
import os

import numba

JIT_DISABLED = bool(int(os.environ.get("NUMBA_DISABLE_JIT", "0") or 0))

prange = numba.prange


def njit(*args, parallel=False, **kwargs):
    """``numba.njit`` with parsph's flags (on-disk cache, no fastmath).

    ``parallel=True`` compiles :data:`prange` loops with numba's parallel back end.
    """
    opts = dict(cache=True, nogil=True, fastmath=False, error_model="numpy")
    opts["parallel"] = bool(parallel)
    opts.update(kwargs)
    if args and callable(args[0]):
        return numba.njit(**opts)(args[0])
    return numba.njit(*args, **opts)
