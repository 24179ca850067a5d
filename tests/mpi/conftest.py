"""Two-rank tests: a temporary folder shared by all ranks, and a collective clean-up."""
import gc
import shutil
import tempfile
from pathlib import Path

import pytest
from mpi4py import MPI

# PetscInitialize is collective over COMM_WORLD: initialise PETSc on every rank before a test
# runs a one-rank (COMM_SELF) comparison on rank 0 alone, or that rank would wait for the others.
try:
    from parsph.solvers.options import petsc

    petsc()
except ImportError:  # petsc4py is optional; tests that need it skip themselves
    pass


@pytest.fixture
def shared_tmp():
    comm = MPI.COMM_WORLD
    path = tempfile.mkdtemp(prefix="parsph-mpi-") if comm.rank == 0 else None
    path = Path(comm.bcast(path, root=0))
    yield path
    comm.Barrier()
    if comm.rank == 0:
        shutil.rmtree(path, ignore_errors=True)


@pytest.fixture(autouse=True)
def _collective_cleanup():
    yield
    gc.collect()
    MPI.COMM_WORLD.Barrier()
