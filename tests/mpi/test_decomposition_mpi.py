"""The slab decomposition on two ranks: balance, ghosts against brute force, migration."""
import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import prepare_case
from parsph.decomposition import SlabDecomposition
from tests.helpers import HEAT_CUBE, PERIODIC_HEAT


def _layout(case, sets=None):
    comm = MPI.COMM_WORLD
    prep = prepare_case(case, comm, sets=sets)
    s = prep.scene
    lo, hi = s.domain_bounds(prep.generated["x"])
    p = prep.initial_particles(comm.rank, comm.size)
    d = SlabDecomposition(comm, lo, hi, s.periodic, s.slab_axis, s.r_max, s.rebalance_threshold)
    d.distribute(p)
    return prep, p, d


def _expected_ghosts(prep, d, rank):
    """Brute force: every particle or periodic image within r_max of the slab, not owned."""
    x = prep.generated["x"]
    gid = np.arange(len(x))
    L = d.length
    out = set()
    c = d._edges()
    ax = d.axis
    shifts = [np.array(s) for s in np.ndindex(3, 3, 3)]
    for s in shifts:
        s = s - 1
        if any(s[k] != 0 and k not in d.periodic for k in range(3)):
            continue
        y = x + s * L
        near = (y[:, ax] >= c[rank] - d.r) & (y[:, ax] <= c[rank + 1] + d.r)
        for k in range(3):
            if s[k] != 0:
                near &= (y[:, k] >= d.lo[k] - d.r) & (y[:, k] <= d.hi[k] + d.r)
        if not s.any():
            near &= ~((x[:, ax] >= c[rank]) & (x[:, ax] < c[rank + 1]))
        for g, yy in zip(gid[near], y[near]):
            out.add((int(g), *np.round(yy, 9)))
    return out


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(120)
@pytest.mark.parametrize("case", [HEAT_CUBE, PERIODIC_HEAT], ids=["walls", "periodic"])
def test_ghosts_match_brute_force(case):
    comm = MPI.COMM_WORLD
    prep, p, d = _layout(case, {"dx": 0.125} if case == HEAT_CUBE else None)
    n = comm.allreduce(p.n_own)
    assert n == len(prep.generated["x"])                      # nothing lost or duplicated
    gids = comm.allgather(p.owned("gid").tolist())
    flat = [g for part in gids for g in part]
    assert len(flat) == len(set(flat)) == n
    # each rank's owned particles lie in its slab
    xa = p.owned("x")[:, d.axis]
    assert np.all((xa >= d._edges()[comm.rank]) & (xa < d._edges()[comm.rank + 1]))
    # balanced by count to within one lattice layer
    counts = comm.allgather(p.n_own)
    layers = np.unique(np.round(prep.generated["x"][:, d.axis] / prep.scene.dx), return_counts=True)[1]
    assert max(counts) - min(counts) <= layers.max()
    d.require(p, ["gid"])
    got = {(int(g), *np.round(y, 9)) for g, y in zip(p["gid"][p.n_own:], p["x"][p.n_own:])}
    assert got == _expected_ghosts(prep, d, comm.rank)


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(120)
def test_migration_keeps_ids_and_rebalances():
    comm = MPI.COMM_WORLD
    prep, p, d = _layout(HEAT_CUBE, {"dx": 0.125})
    T0 = dict(zip(p.owned("gid").tolist(), p.owned("T").tolist()))
    T0 = {k: v for part in comm.allgather(T0) for k, v in part.items()}
    # shift every particle by a third of the domain along the slab axis (periodic wrap is not
    # declared here, so particles just move into the other slab)
    p.owned("x")[:, d.axis] += 0.3
    d.update(p)
    assert comm.allreduce(p.n_own) == len(T0)
    # values travel with their particles
    for g, t in zip(p.owned("gid"), p.owned("T")):
        assert T0[int(g)] == t
    xa = p.owned("x")[:, d.axis]
    assert np.all((xa >= d._edges()[comm.rank]) & (xa < d._edges()[comm.rank + 1]))
    assert d.stats["migrated"] > 0
    assert d.imbalance(p.n_own) <= d.threshold + 0.05  # re-balanced (lattice-layer granularity)


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(120)
def test_refresh_only_requested_fields():
    comm = MPI.COMM_WORLD
    prep, p, d = _layout(HEAT_CUBE, {"dx": 0.125})
    d.require(p, ["gid"])
    before = dict(d.stats["refreshed_fields"])
    p.owned("T")[:] = p.owned("gid") * 1.0
    d.require(p, ["T"])
    d.require(p, ["T"])          # fresh already: no second exchange
    after = d.stats["refreshed_fields"]
    assert after.get("T", 0) - before.get("T", 0) == 1
    assert "cp" not in after and "rho" not in after  # never asked for
    assert np.array_equal(p["T"][p.n_own:], p["gid"][p.n_own:] * 1.0)
    d.invalidate(["T"])
    d.require(p, ["T"])
    assert d.stats["refreshed_fields"]["T"] - before.get("T", 0) == 2


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(300, method="thread")
def test_escaped_particles_one_vs_two_ranks(shared_tmp):
    """Liquid spills off a plate (tests/cases/spill.py) and leaves the domain on the right-hand
    rank only.  With the pressure preconditioner reused (-ppe_pc_refresh 5) the rank whose row
    count did not change must still rebuild it with the other (a collective), or the run hangs;
    the same particles leave, at the same steps, as on one rank."""
    from parsph.solvers.options import petsc
    from tests.helpers import ROOT, by_gid, latest, one_and_two

    opts = petsc().Options()
    opts["ppe_pc_refresh"] = "5"
    try:
        s1, s2 = one_and_two(ROOT / "tests" / "cases" / "spill.py", shared_tmp,
                             end_time=0.25)
    finally:
        opts.delValue("ppe_pc_refresh")
    if MPI.COMM_WORLD.rank != 0:
        return
    assert s2["ranks"] == 2 and min(s2["decomposition"]["owned"]) > 0
    assert s1["particles_escaped"] > 0
    assert s2["particles_escaped"] == s1["particles_escaped"]
    assert s2["steps"] == s1["steps"]
    g1, x1 = by_gid(latest(shared_tmp, "one"), "gid", "x")
    g2, x2 = by_gid(latest(shared_tmp, "two"), "gid", "x")
    assert np.array_equal(g1, g2)                  # the same particles remain
    # the solver's tolerance (rtol 1e-8) over the steps, as in test_flow_mpi
    assert np.abs(x1 - x2).max() < 1e-6
