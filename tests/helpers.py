"""Shared helpers for the test suites."""
from pathlib import Path

import h5py
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
HEAT_CUBE = ROOT / "cases" / "validation" / "heat_cube.py"
PERIODIC_HEAT = ROOT / "tests" / "cases" / "periodic_heat.py"


def load_benchmark(name):
    """The module of the script ``benchmarks/<name>.py`` (scripts, not a package: loaded by
    path, as a case file is, without running their ``main``)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def by_gid(path, *fields):
    """Fields of a snapshot or checkpoint, rows sorted by global id."""
    with h5py.File(path, "r") as f:
        order = np.argsort(f["gid"][:])
        return [f[name][:][order] for name in fields]


def rel_diff(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(a)), 1e-300))


def one_and_two(case, tmp, sets=None, end_time=None, max_steps=None):
    """Run ``case`` on rank 0 alone (``tmp/one``) and then on every rank of COMM_WORLD
    (``tmp/two``): returns (one-rank summary or None off rank 0, two-rank summary or None off
    rank 0).  The checkpoints are ``tmp/{one,two}/checkpoints/latest.h5``."""
    from mpi4py import MPI

    from parsph.api import run_case

    comm = MPI.COMM_WORLD
    s1 = None
    failed = None
    if comm.rank == 0:
        try:
            s1 = run_case(case, MPI.COMM_SELF, out=str(tmp / "one"), sets=sets,
                          end_time=end_time, max_steps=max_steps)
        except BaseException as exc:   # tell the other ranks instead of leaving them waiting
            failed = exc
    if comm.bcast(failed is not None, root=0):
        if failed is not None:
            raise failed
        raise RuntimeError("the one-rank run on rank 0 failed (see rank 0's report)")
    s2 = run_case(case, comm, out=str(tmp / "two"), sets=sets, end_time=end_time,
                  max_steps=max_steps)
    return s1, s2


def latest(tmp, which):
    """The last checkpoint of the ``one`` or ``two`` run of :func:`one_and_two`."""
    return tmp / which / "checkpoints" / "latest.h5"


@pytest.fixture
def pc_reuse():
    """Keep the pressure preconditioner for up to 10 solves (-ppe_pc_refresh 10, docs/flow.md)
    during a test.  With the PPE defaults since the Jacobi sweeps it saves about a tenth of the
    solve time in a settling drop (the sessile drop at r0/dx = 6, 60 degrees, 50 ms: 9.8-10.4 s
    against 10.9-12.2 s, 41 builds instead of 188) and costs that much or more in a drop that
    moves across the substrate (docs/performance.md); the tests that use it are settling
    drops.  Import it into a test module to use it."""
    from parsph.solvers.options import petsc

    opts = petsc().Options()
    had = opts.hasName("ppe_pc_refresh")
    if not had:
        opts["ppe_pc_refresh"] = "10"
    yield
    if not had:
        opts.delValue("ppe_pc_refresh")
