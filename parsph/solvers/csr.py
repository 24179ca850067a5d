"""Row building for the CSR matrices that :class:`~parsph.solvers.krylov.LinearSolver` takes.

A kernel that assembles a matrix from the neighbour list writes row i into a scratch slice
that starts at ``starts[i]`` (room for the diagonal and every neighbour); :func:`merge_row`
sorts the slice by global column and sums duplicates (a particle reached twice through
periodic images), and :func:`compact` packs the rows into exact CSR arrays.  The sort is stable,
so duplicates are summed in neighbour order and a matrix is the same bit for bit from run to
run.  The scratch arrays are the caller's (:class:`RowScratch`), kept from one assembly to the
next: freshly allocated, two arrays of a few tens of MB cost their first touch (page faults)
every step, which was most of the PPE assembly's time (docs/performance.md).
"""
import numpy as np

from ..jit import njit, prange


class RowScratch:
    """Scratch rows (columns of the solver's index type, float64 values) that an assembly
    kernel fills, kept between steps and grown by a quarter beyond the largest request, so that
    their memory is touched once rather than at every assembly."""

    def __init__(self):
        self.cols = np.empty(0, np.int64)
        self.vals = np.empty(0)

    def for_rows(self, indptr, index_dtype=np.int64):
        """Arrays with room for the rows of the neighbour list ``indptr`` plus a diagonal each
        (row i at ``indptr[i] + i``, the layout the module docstring describes); their contents
        are left over: a kernel writes every entry it reads.  The columns have ``index_dtype``,
        the solver's (:attr:`~parsph.solvers.krylov.LinearSolver.index_dtype`), which
        :func:`compact` passes on, so that PETSc takes the packed rows without converting them."""
        size = int(indptr[-1]) + indptr.shape[0] - 1
        if self.cols.shape[0] < size or self.cols.dtype != np.dtype(index_dtype):
            grown = int(1.25 * size) + 1024
            self.cols = np.empty(grown, index_dtype)
            self.vals = np.empty(grown)
        return self.cols, self.vals


@njit
def merge_row(cols, vals, start, stop):
    """Sort ``cols[start:stop]`` (and ``vals`` alike) by column and merge duplicate columns;
    returns the merged row's length.

    A row whose entries after the first (the diagonal, which the assembly writes first) are
    already strictly increasing, as the neighbour list's ascending rows give on one rank, only
    moves the first entry into place: the same result as the stable sort, at a fraction of its
    cost (the pinning case's PPE rows, 8,498 rows of 305 entries: the sort was 60 % of the
    assembly)."""
    ordered = True
    for s in range(start + 2, stop):
        if cols[s] <= cols[s - 1]:
            ordered = False
            break
    if ordered:
        c = cols[start]
        v = vals[start]
        t = start
        while t + 1 < stop and cols[t + 1] < c:
            cols[t] = cols[t + 1]
            vals[t] = vals[t + 1]
            t += 1
        cols[t] = c
        vals[t] = v
    else:
        order = np.argsort(cols[start:stop], kind="mergesort")
        row_c = cols[start:stop][order]
        row_v = vals[start:stop][order]
        cols[start:stop] = row_c
        vals[start:stop] = row_v
    m = start
    for s in range(start + 1, stop):
        if cols[s] == cols[m]:
            vals[m] += vals[s]
        else:
            m += 1
            cols[m] = cols[s]
            vals[m] = vals[s]
    return m + 1 - start


@njit(parallel=True)
def compact(starts, length, cols, vals):
    """(ptr, cols, vals) of the rows ``cols[starts[i] : starts[i] + length[i]]``; ``ptr`` and
    the columns have the scratch columns' integer type.  The arrays are new at every call: a
    matrix that PETSc builds on them without a copy (one rank) keeps them."""
    n = length.shape[0]
    ptr = np.zeros(n + 1, cols.dtype)
    for i in range(n):
        ptr[i + 1] = ptr[i] + length[i]
    out_c = np.empty(ptr[n], cols.dtype)
    out_v = np.empty(ptr[n])
    for i in prange(n):
        src = starts[i]
        for t in range(length[i]):
            out_c[ptr[i] + t] = cols[src + t]
            out_v[ptr[i] + t] = vals[src + t]
    return ptr, out_c, out_v
