"""The one place that holds numba's settings for parsph.

Every kernel is compiled with :func:`njit` from this module, so the flags are set once:

* ``cache=True``: compiled kernels are stored on disk (``__pycache__`` beside the source, or
  ``NUMBA_CACHE_DIR``), so a test suite or a second run does not recompile them.
* ``NUMBA_DISABLE_JIT=1`` in the environment makes every kernel run as plain Python (numba
  honours it itself); a test runs a small case that way so kernels stay debuggable.
* ``parallel``: kernels that loop over particles use :data:`prange`. With one thread per MPI
  rank (``NUMBA_NUM_THREADS=1``) numba's parallel back end still compiles a tighter loop than
  plain ``@njit`` (see ``benchmarks/heat_step.py`` for the measured effect), so it is on by
  default; ``PARSPH_NUMBA_PARALLEL=0`` turns it off.
"""
import os

import numba

JIT_DISABLED = bool(int(os.environ.get("NUMBA_DISABLE_JIT", "0") or 0))
PARALLEL = bool(int(os.environ.get("PARSPH_NUMBA_PARALLEL", "1") or 0))

prange = numba.prange


def njit(*args, parallel=False, **kwargs):
    """``numba.njit`` with parsph's flags (on-disk cache, no fastmath).

    ``parallel=True`` asks for a prange loop; it is honoured only when
    :data:`PARALLEL` is on.
    """
    opts = dict(cache=True, nogil=True, fastmath=False, error_model="numpy")
    opts["parallel"] = bool(parallel and PARALLEL)
    opts.update(kwargs)
    if args and callable(args[0]):
        return numba.njit(**opts)(args[0])
    return numba.njit(*args, **opts)
