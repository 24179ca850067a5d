"""Fixtures shared by several test modules (serial suites)."""
import pytest
from mpi4py import MPI

from parsph.api import run_case
from tests.helpers import ROOT


@pytest.fixture(scope="session")
def plateau_rayleigh_jet(tmp_path_factory):
    """The Plateau-Rayleigh jet at r0/dx = 5 (4,000 particles) through t = 4.5 t_c with the
    case's particle shifting: the thread tears (measured at 4.06 t_c) and the run goes on with
    two drops.  One run serves the stability test (tests/stability) and the tear-off
    validation (tests/validation): (summary, output folder)."""
    out = tmp_path_factory.mktemp("jet")
    s = run_case(ROOT / "cases" / "validation" / "plateau_rayleigh.py", MPI.COMM_SELF,
                 out=str(out), sets={"resolution": 5, "end_time_over_tc": 4.5})
    return s, out
