"""Cell-linked-list neighbour search producing a CSR neighbour list.

The list is built once per configuration (owned + ghost particles, stored as
``[owned | ghost]``) and reused by every kernel of a step: on this machine a pair loop over a
prebuilt CSR list runs several times faster than one that searches cells on the fly
(``shared/MEASURED_HINTS.md``, re-measured in ``benchmarks/heat_step.py``).

Rows exist only for owned particles (``0 <= a < n_rows``); columns index any local particle,
owned or ghost.  A particle is not its own neighbour: kernels that need the self term
(the Shepard sum, Eq. 4.23) add it explicitly.  A row lists its neighbours in ascending local
index (owned, then ghosts), so that a run repeats bit for bit, the pair loops read the
particle arrays in address order, and a matrix row built from it is already sorted by column
on one rank (``parsph.solvers.csr.merge_row`` then skips its sort).  The search is one serial pass
(one thread per MPI rank is how parsph runs) into a buffer that grows by doubling.
"""
import numpy as np

from ..jit import njit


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


@njit
def _search(x, n_rows, cell, start, order, nc0, nc1, nc2, reach, r2, capacity):
    """One pass over the particles in cell order, appending the neighbours of every row.

    Positions are first copied in cell order so that the candidates of a cell run are read
    contiguously; cells have the edge r_max / ``reach``, so the stencil spans ``2 reach + 1``
    cells per axis and few candidates fail the distance test.  Before each row the buffer grows
    (doubling) unless it has room for the largest candidate count of any stencil; the rows are
    then written out in local order, each in ascending local index (below)."""
    n = x.shape[0]
    xs = np.empty((n, 3))
    for q in range(n):
        j = order[q]
        xs[q, 0] = x[j, 0]
        xs[q, 1] = x[j, 1]
        xs[q, 2] = x[j, 2]
    counts = np.zeros(n_rows, np.int64)
    first = np.zeros(n_rows, np.int64)
    # the most candidates a row can have bounds what it can add: the largest stencil run
    margin = 0
    for c0 in range(nc0):
        for c1 in range(nc1):
            for c2 in range(nc2):
                m = 0
                for d0 in range(max(c0 - reach, 0), min(c0 + reach + 1, nc0)):
                    for d1 in range(max(c1 - reach, 0), min(c1 + reach + 1, nc1)):
                        base = (d0 * nc1 + d1) * nc2
                        m += start[base + min(c2 + reach + 1, nc2)] - start[base + max(c2 - reach, 0)]
                margin = max(margin, m)
    buf = np.empty(max(capacity, margin), np.int32)
    k = 0
    for q in range(n):
        i = order[q]
        if i >= n_rows:       # a ghost: a column only
            continue
        if k + margin > buf.shape[0]:
            grown = np.empty(2 * buf.shape[0] + margin, np.int32)
            grown[:k] = buf[:k]
            buf = grown
        c = cell[i]
        c2_ = c % nc2
        c1_ = (c // nc2) % nc1
        c0_ = c // (nc1 * nc2)
        xi0 = xs[q, 0]
        xi1 = xs[q, 1]
        xi2 = xs[q, 2]
        k0 = k
        for d0 in range(max(c0_ - reach, 0), min(c0_ + reach + 1, nc0)):
            for d1 in range(max(c1_ - reach, 0), min(c1_ + reach + 1, nc1)):
                base = (d0 * nc1 + d1) * nc2
                lo = start[base + max(c2_ - reach, 0)]
                hi = start[base + min(c2_ + reach + 1, nc2)]
                for t in range(lo, hi):  # a run of cells along axis 2 is contiguous
                    dx = xi0 - xs[t, 0]
                    dy = xi1 - xs[t, 1]
                    dz = xi2 - xs[t, 2]
                    if dx * dx + dy * dy + dz * dz < r2 and t != q:
                        buf[k] = order[t]
                        k += 1
        counts[i] = k - k0
        first[i] = k0
    indptr = np.zeros(n_rows + 1, np.int64)
    for i in range(n_rows):
        indptr[i + 1] = indptr[i] + counts[i]
    # Rows in ascending local order.  The relation is symmetric between owned particles (the
    # distance test is exact under the swap), so row j's owned neighbours are the rows i that
    # list j: writing i into row j for i = 0, 1, ... fills them in ascending order in one pass.
    # Ghosts (local indices >= n_rows, after every owned one) follow, sorted among themselves.
    indices = np.empty(indptr[n_rows], np.int32)
    cur = indptr[:n_rows].copy()
    for i in range(n_rows):
        for t in range(first[i], first[i] + counts[i]):
            j = buf[t]
            if j < n_rows:
                indices[cur[j]] = i
                cur[j] += 1
    for i in range(n_rows):
        g0 = cur[i]
        for t in range(first[i], first[i] + counts[i]):
            j = buf[t]
            if j >= n_rows:
                indices[cur[i]] = j
                cur[i] += 1
        if cur[i] - g0 > 1:
            indices[g0:cur[i]].sort()
    return indptr, indices


def build_neighbours(x, n_rows, r_max):
    """CSR neighbour list ``(indptr, indices)`` of the first ``n_rows`` particles of ``x``.

    ``x`` is the (n, 3) array of owned followed by ghost positions; a pair (a, b) is listed
    when ``|x_a - x_b| < r_max``.  Cells have the edge ``r_max / 2`` (a 5^3 stencil, which
    tests fewer far candidates than 3^3 cells of edge r_max) unless that would make more than
    eight cells per particle (a sparse scene in a large box), in which case they grow and the
    stencil shrinks accordingly.
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    n = x.shape[0]
    if n == 0 or n_rows == 0:
        return np.zeros(n_rows + 1, np.int64), np.zeros(0, np.int32)
    lo = x.min(axis=0)
    reach = 2
    ext = np.maximum(x.max(axis=0) - lo, r_max)
    cs = float(r_max) / reach
    while np.prod(np.floor(ext / cs) + 1) > 8 * n + 64:
        cs *= 1.5
    reach = int(np.ceil(r_max / cs - 1e-12))
    nc = (np.floor(ext / cs) + 1).astype(np.int64)
    cell = _cells(x, lo, 1.0 / cs, nc[0], nc[1], nc[2])
    start, order = _bin(cell, int(np.prod(nc)))
    capacity = int(n_rows * 64)
    return _search(x, n_rows, cell, start, order, nc[0], nc[1], nc[2], reach,
                   float(r_max) ** 2, capacity)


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
