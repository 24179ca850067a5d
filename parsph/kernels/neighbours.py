"""Cell-linked-list neighbour search producing a CSR neighbour list.

The list is built once per configuration (owned + ghost particles, stored as
``[owned | ghost]``) and reused by every kernel of a step: on this machine a pair loop over a
prebuilt CSR list runs several times faster than one that searches cells on the fly
(``shared/MEASURED_HINTS.md``, re-measured in ``benchmarks/heat_step.py``).

Rows exist only for owned particles (``0 <= a < n_rows``); columns index any local particle,
owned or ghost.  A particle is not its own neighbour: kernels that need the self term
(the Shepard sum, Eq. 4.23) add it explicitly.  The order of a row is deterministic (cell
order, then local order) so that a run repeats bit for bit.
"""
import numpy as np

from ..jit import njit, prange


@njit
def _cells(x, lo, inv_cs, nc0, nc1, nc2):
    n = x.shape[0]
    cell = np.empty(n, np.int64)
    for i in range(n):
        c0 = int((x[i, 0] - lo[0]) * inv_cs)
        c1 = int((x[i, 1] - lo[1]) * inv_cs)
        c2 = int((x[i, 2] - lo[2]) * inv_cs)
        c0 = min(max(c0, 0), nc0 - 1)
        c1 = min(max(c1, 0), nc1 - 1)
        c2 = min(max(c2, 0), nc2 - 1)
        cell[i] = (c0 * nc1 + c1) * nc2 + c2
    return cell


@njit
def _bin(cell, ncells):
    n = cell.shape[0]
    start = np.zeros(ncells + 1, np.int64)
    for i in range(n):
        start[cell[i] + 1] += 1
    for c in range(ncells):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(n, np.int64)
    for i in range(n):
        c = cell[i]
        order[fill[c]] = i
        fill[c] += 1
    return start, order


@njit(parallel=True)
def _count(x, n_rows, cell, start, order, nc0, nc1, nc2, r2):
    counts = np.zeros(n_rows, np.int64)
    for i in prange(n_rows):
        c = cell[i]
        c2_ = c % nc2
        c1_ = (c // nc2) % nc1
        c0_ = c // (nc1 * nc2)
        k = 0
        for d0 in range(max(c0_ - 1, 0), min(c0_ + 2, nc0)):
            for d1 in range(max(c1_ - 1, 0), min(c1_ + 2, nc1)):
                for d2 in range(max(c2_ - 1, 0), min(c2_ + 2, nc2)):
                    cc = (d0 * nc1 + d1) * nc2 + d2
                    for p in range(start[cc], start[cc + 1]):
                        j = order[p]
                        if j == i:
                            continue
                        dx = x[i, 0] - x[j, 0]
                        dy = x[i, 1] - x[j, 1]
                        dz = x[i, 2] - x[j, 2]
                        if dx * dx + dy * dy + dz * dz < r2:
                            k += 1
        counts[i] = k
    return counts


@njit(parallel=True)
def _fill(x, n_rows, cell, start, order, nc0, nc1, nc2, r2, indptr, indices):
    for i in prange(n_rows):
        c = cell[i]
        c2_ = c % nc2
        c1_ = (c // nc2) % nc1
        c0_ = c // (nc1 * nc2)
        k = indptr[i]
        for d0 in range(max(c0_ - 1, 0), min(c0_ + 2, nc0)):
            for d1 in range(max(c1_ - 1, 0), min(c1_ + 2, nc1)):
                for d2 in range(max(c2_ - 1, 0), min(c2_ + 2, nc2)):
                    cc = (d0 * nc1 + d1) * nc2 + d2
                    for p in range(start[cc], start[cc + 1]):
                        j = order[p]
                        if j == i:
                            continue
                        dx = x[i, 0] - x[j, 0]
                        dy = x[i, 1] - x[j, 1]
                        dz = x[i, 2] - x[j, 2]
                        if dx * dx + dy * dy + dz * dz < r2:
                            indices[k] = j
                            k += 1


def build_neighbours(x, n_rows, r_max):
    """CSR neighbour list ``(indptr, indices)`` of the first ``n_rows`` particles of ``x``.

    ``x`` is the (n, 3) array of owned followed by ghost positions; a pair (a, b) is listed
    when ``|x_a - x_b| < r_max``.  Cells have the edge ``r_max`` unless that would make more
    than eight cells per particle (a sparse scene in a large box), in which case they grow.
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    n = x.shape[0]
    if n == 0 or n_rows == 0:
        return np.zeros(n_rows + 1, np.int64), np.zeros(0, np.int32)
    lo = x.min(axis=0)
    ext = np.maximum(x.max(axis=0) - lo, r_max)
    cs = float(r_max)
    while np.prod(np.floor(ext / cs) + 1) > 8 * n + 64:
        cs *= 1.5
    nc = (np.floor(ext / cs) + 1).astype(np.int64)
    cell = _cells(x, lo, 1.0 / cs, nc[0], nc[1], nc[2])
    start, order = _bin(cell, int(np.prod(nc)))
    r2 = float(r_max) ** 2
    counts = _count(x, n_rows, cell, start, order, nc[0], nc[1], nc[2], r2)
    indptr = np.zeros(n_rows + 1, np.int64)
    np.cumsum(counts, out=indptr[1:])
    indices = np.empty(indptr[-1], np.int32)
    _fill(x, n_rows, cell, start, order, nc[0], nc[1], nc[2], r2, indptr, indices)
    return indptr, indices


class NeighbourList:
    """The CSR neighbour list of one particle configuration, shared by all kernels of a step."""

    def __init__(self, x, n_rows, r_max):
        self.r_max = float(r_max)
        self.n_rows = int(n_rows)
        self.indptr, self.indices = build_neighbours(x, n_rows, r_max)

    @property
    def n_pairs(self):
        return int(self.indptr[-1])

    def counts(self):
        return np.diff(self.indptr)

    def nbytes(self):
        return self.indptr.nbytes + self.indices.nbytes
