"""The log goes to the results folder; warnings of other ranks arrive there tagged with their rank."""
import pytest
from mpi4py import MPI

from parsph.io.log import close_logging, setup_logging


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(60)
def test_warnings_of_other_ranks_are_tagged_in_run_log(shared_tmp):
    comm = MPI.COMM_WORLD
    log = setup_logging(comm.rank, str(shared_tmp), quiet=True)
    log.info(f"info from rank {comm.rank}")
    log.warning(f"warning from rank {comm.rank}")
    close_logging()
    comm.Barrier()
    if comm.rank == 0:
        text = (shared_tmp / "run.log").read_text()
        assert "[rank 0] INFO info from rank 0" in text
        assert "[rank 1] WARNING warning from rank 1" in text
        # other ranks do not flood the log with their INFO lines
        assert "info from rank 1" not in text
