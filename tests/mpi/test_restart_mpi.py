"""Checkpoints restart on any rank count.

Same rank count: 50 + restart + 50 steps equals 100 straight, bit for bit.  Different rank
count: the particles are read in even blocks and migrated to their owners, and the continued
run agrees with the straight run to round-off (sums run in another order), 1e-10 relative.
"""
import numpy as np
import pytest
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import HEAT_CUBE, by_gid, rel_diff

SETS = {"dx": 0.0625}
END = 10.0


def _ck(path, step):
    return str(path / "checkpoints" / f"step_{step:08d}.h5")


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(300)
def test_two_rank_restart_is_exact(shared_tmp):
    comm = MPI.COMM_WORLD
    run_case(HEAT_CUBE, comm, out=str(shared_tmp / "a"), sets=SETS, end_time=END, max_steps=100)
    run_case(HEAT_CUBE, comm, out=str(shared_tmp / "b"), sets=SETS, end_time=END, max_steps=50)
    run_case(HEAT_CUBE, comm, out=str(shared_tmp / "b"), sets=SETS, end_time=END, max_steps=100,
             restart=_ck(shared_tmp / "b", 50))
    if comm.rank == 0:
        import h5py

        with h5py.File(shared_tmp / "a" / "checkpoints" / "latest.h5") as fa, \
                h5py.File(shared_tmp / "b" / "checkpoints" / "latest.h5") as fb:
            for k in fa.keys():
                assert np.array_equal(fa[k][:], fb[k][:]), k


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(300)
def test_restart_on_other_rank_count(shared_tmp):
    comm = MPI.COMM_WORLD
    # straight reference on two ranks, and a 50-step checkpoint of each layout
    run_case(HEAT_CUBE, comm, out=str(shared_tmp / "ref"), sets=SETS, end_time=END, max_steps=100)
    run_case(HEAT_CUBE, comm, out=str(shared_tmp / "two"), sets=SETS, end_time=END, max_steps=50)
    if comm.rank == 0:
        run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(shared_tmp / "one"), sets=SETS, end_time=END,
                 max_steps=50)
    comm.Barrier()
    # 2-rank checkpoint continued on 1 rank; 1-rank checkpoint continued on 2 ranks
    if comm.rank == 0:
        s = run_case(HEAT_CUBE, MPI.COMM_SELF, out=str(shared_tmp / "two_to_one"), sets=SETS,
                     end_time=END, max_steps=100, restart=_ck(shared_tmp / "two", 50))
        assert s["ranks"] == 1 and s["steps"] == 100
    comm.Barrier()
    s = run_case(HEAT_CUBE, comm, out=str(shared_tmp / "one_to_two"), sets=SETS, end_time=END,
                 max_steps=100, restart=_ck(shared_tmp / "one", 50))
    if comm.rank == 0:
        assert s["ranks"] == comm.size and s["steps"] == 100
        ref, = by_gid(shared_tmp / "ref" / "checkpoints" / "latest.h5", "T")
        for run in ("two_to_one", "one_to_two"):
            T, = by_gid(shared_tmp / run / "checkpoints" / "latest.h5", "T")
            assert rel_diff(ref, T) < 1e-10, run
