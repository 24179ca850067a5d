"""The cell-linked-list CSR neighbour search (``build_neighbours`` / ``NeighbourList``) against a
scipy cKDTree reference with a brute-force strict-distance filter."""
import numpy as np
import pytest
from scipy.spatial import cKDTree

from parsph.kernels import NeighbourList, build_neighbours


def reference_rows(x, n_rows, r_max):
    """Rows of the exact list: all b != a with |x_a - x_b| < r_max (strict), a < n_rows.

    cKDTree (inclusive radius, slightly enlarged) proposes candidates; the distance is then
    recomputed exactly as the kernel does it, ((dx*dx + dy*dy) + dz*dz) < r_max**2, so that
    pairs at exactly r_max are decided the same way by both.
    """
    tree = cKDTree(x)
    cand = tree.query_ball_point(x[:n_rows], r_max * (1 + 1e-9))
    rows = []
    r2 = float(r_max) ** 2
    for a, bs in enumerate(cand):
        bs = np.asarray([b for b in bs if b != a], dtype=np.int64)
        d = x[a] - x[bs]
        keep = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2] < r2
        rows.append(set(bs[keep].tolist()))
    return rows


def as_rows(indptr, indices):
    return [set(indices[indptr[a]:indptr[a + 1]].tolist()) for a in range(len(indptr) - 1)]


def check_csr(x, n_rows, r_max, indptr, indices):
    assert indptr.dtype == np.int64 and indices.dtype == np.int32
    assert indptr.shape == (n_rows + 1,)           # rows only for the first n_rows
    assert indptr[0] == 0 and np.all(np.diff(indptr) >= 0)
    assert indices.shape == (indptr[-1],)
    # every row strictly ascending (owned, then ghosts; docs/sph.md): so also no duplicates,
    # which a set comparison alone would hide
    for a in range(n_rows):
        row = indices[indptr[a]:indptr[a + 1]]
        assert np.all(np.diff(row) > 0), (a, row)
    assert as_rows(indptr, indices) == reference_rows(x, n_rows, r_max)


def jittered_cloud(n_side, dx, jitter, seed):
    rng = np.random.default_rng(seed)
    g = np.arange(n_side) * dx
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    x = x + rng.uniform(-jitter, jitter, x.shape) * dx
    return x[rng.permutation(len(x))]          # local order unrelated to the cell order


def test_random_cloud_with_ghosts_matches_kdtree():
    """Owned particles in x < 0.7, ghosts (beyond n_rows) in x >= 0.7: ghosts appear as columns
    but have no rows; the row sets equal the reference; two builds are bit-identical."""
    dx = 0.1
    x = jittered_cloud(12, dx, 0.35, seed=11)
    owned = x[:, 0] < 0.7
    x = np.concatenate([x[owned], x[~owned]])
    n_rows = int(owned.sum())
    r_max = 2.4 * dx
    assert 500 < n_rows < len(x) - 300
    indptr, indices = build_neighbours(x, n_rows, r_max)
    check_csr(x, n_rows, r_max, indptr, indices)
    assert indices.max() >= n_rows                 # ghosts are listed as neighbours
    # about 4/3 pi 2.4^3 = 58 neighbours in the bulk: the test is not run on a trivial list
    assert np.diff(indptr).max() > 40
    indptr2, indices2 = build_neighbours(x.copy(), n_rows, r_max)
    assert np.array_equal(indptr, indptr2) and np.array_equal(indices, indices2)
    nl = NeighbourList(x, n_rows, r_max)
    assert np.array_equal(nl.indptr, indptr) and np.array_equal(nl.indices, indices)
    assert nl.n_pairs == len(indices) and np.array_equal(nl.counts(), np.diff(indptr))
    assert nl.nbytes() == indptr.nbytes + indices.nbytes


def test_list_is_symmetric_among_rows():
    """With every particle a row, b in row a <=> a in row b (the pair loops of the Laplacian
    rely on it for conservation)."""
    x = jittered_cloud(9, 0.1, 0.4, seed=5)
    indptr, indices = build_neighbours(x, len(x), 0.24)
    rows = as_rows(indptr, indices)
    for a, row in enumerate(rows):
        for b in row:
            assert a in rows[b]


def test_strict_cutoff_at_exact_distance():
    """Pairs at exactly r_max are excluded.  Positions are multiples of 0.25 and r_max = 0.5, so
    every distance and square is exact in binary: no tolerance is involved."""
    g = np.arange(6) * 0.25
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    indptr, indices = build_neighbours(x, len(x), 0.5)
    check_csr(x, len(x), 0.5, indptr, indices)
    d = np.linalg.norm(x[indices] - x[np.repeat(np.arange(len(x)), np.diff(indptr))], axis=1)
    assert d.max() < 0.5
    # the interior point has 6 at 0.25, 12 at 0.354, 8 at 0.433; those 6 at 0.5 are not listed
    a = int(np.flatnonzero(np.all(x == 0.5, axis=1))[0])
    assert indptr[a + 1] - indptr[a] == 26
    indptr, indices = build_neighbours(x, len(x), 0.5000001)
    assert indptr[a + 1] - indptr[a] == 32


def test_sparse_cloud_in_big_box_grows_cells():
    """Two small clumps 10^4 r_max apart plus scattered singles: with cells of edge r_max the
    grid would have ~1e12 cells for a few hundred particles, so the cell size must grow
    (``8 n + 64`` rule; without it the cell table cannot even be allocated, so the test fails
    rather than just running slowly); the list must still equal the reference."""
    rng = np.random.default_rng(7)
    r_max = 0.05
    clump_a = rng.uniform(0.0, 0.15, (150, 3))
    clump_b = rng.uniform(0.0, 0.15, (150, 3)) + 500.0
    singles = rng.uniform(0.0, 500.15, (40, 3))
    pair = np.array([[250.0, 250.0, 250.0], [250.0, 250.0, 250.04]])     # an isolated close pair
    x = np.concatenate([clump_a, singles, pair, clump_b])
    n_rows = len(x) - 50                         # the last 50 of clump_b are ghosts
    ext = x.max(axis=0) - x.min(axis=0)
    assert np.prod(np.floor(ext / r_max) + 1) > 8 * len(x) + 64   # the growth path is taken
    indptr, indices = build_neighbours(x, n_rows, r_max)
    check_csr(x, n_rows, r_max, indptr, indices)
    i = len(clump_a) + len(singles)
    assert as_rows(indptr, indices)[i] == {i + 1}
    assert indptr[-1] > 3000                      # the clumps are dense enough to have pairs


def test_degenerate_inputs():
    """No rows, no particles, one particle, a flat (2-D) cloud: well-formed, empty or exact."""
    x = jittered_cloud(4, 0.1, 0.3, seed=1)
    indptr, indices = build_neighbours(x, 0, 0.2)
    assert indptr.shape == (1,) and indices.shape == (0,)
    indptr, indices = build_neighbours(np.zeros((0, 3)), 0, 0.2)
    assert indptr.shape == (1,) and indices.shape == (0,)
    indptr, indices = build_neighbours(np.zeros((1, 3)), 1, 0.2)
    assert indptr.tolist() == [0, 0] and indices.shape == (0,)
    flat = x.copy()
    flat[:, 2] = 0.0
    indptr, indices = build_neighbours(flat, len(flat), 0.2)
    check_csr(flat, len(flat), 0.2, indptr, indices)


@pytest.mark.parametrize("r_max", [0.11, 0.3, 0.75])
def test_cutoffs_relative_to_spacing(r_max):
    """Cut-offs below, at and far above the cell spacing of a jittered cloud."""
    x = jittered_cloud(8, 0.1, 0.5, seed=int(r_max * 100))
    n_rows = len(x) - 100
    indptr, indices = build_neighbours(x, n_rows, r_max)
    check_csr(x, n_rows, r_max, indptr, indices)


@pytest.mark.parametrize("ordered", [True, False])
def test_merge_row_on_ordered_and_unordered_rows(ordered):
    """``merge_row`` (parsph.solvers.csr) gives the stable sort's row, duplicates summed in their
    order, both on its shortcut (entries after the first already ascending, as the rows built
    from this neighbour list are on one rank) and on rows that need the sort; a duplicate of
    the first entry (a particle reached through its own periodic image) is merged too."""
    from parsph.solvers.csr import merge_row
    rng = np.random.default_rng(3)
    d = 500                                       # the first entry (the diagonal's column)
    rest = np.sort(np.concatenate([rng.choice(np.r_[0:d, d + 1:1000], 40, replace=False), [d]]))
    if not ordered:
        rest = rng.permutation(rest)
    cols = np.concatenate([[d], rest]).astype(np.int64)
    vals = rng.random(cols.size)
    order = np.argsort(cols, kind="mergesort")
    want_c, want_v = [], []
    for c, v in zip(cols[order], vals[order]):
        if want_c and want_c[-1] == c:
            want_v[-1] += v
        else:
            want_c.append(int(c))
            want_v.append(v)
    c2, v2 = np.concatenate([[-1], cols]), np.concatenate([[0.0], vals])   # the row starts at 1
    m = merge_row(c2, v2, 1, c2.size)
    assert m == len(want_c) == cols.size - 1      # the duplicate of d merged
    assert c2[1:1 + m].tolist() == want_c
    assert np.array_equal(v2[1:1 + m], np.array(want_v))
    assert c2[0] == -1                            # nothing outside the row touched
