"""Bad input on several ranks: every rank returns 2, none hangs, nothing is written.

Run with ``mpirun -n 2 python -m pytest --with-mpi tests/mpi``.  ``parsph.__main__.main`` is
called in-process on every rank; the checks end with a collective agreement (an allgather of
each rank's error), so a rank whose input is good does not go on to the first step alone.
The rank-dependent cases below check exactly that: without the agreement the good rank would
start the run and wait for ever in its first collective.  The timeout uses the thread method:
a rank blocked inside an MPI call never runs a SIGALRM handler, so only a watchdog thread
that ends the process turns such a hang into a failure.
"""
import os
import shutil
import tempfile

import pytest

MPI = pytest.importorskip("mpi4py.MPI")
from parsph.__main__ import main  # noqa: E402

COMM = MPI.COMM_WORLD

# the small good case (L = 1, dx = 1/8, as in cases/validation/heat_cube.py); {physics} and
# {walls} are what a bad case changes; ``rank`` is this rank, for the rank-dependent cases
TEMPLATE = '''\
import math

import numpy as np
from mpi4py import MPI

from parsph import Box, Scene, materials

PARAMETERS = dict(L=1.0, dx=1.0 / 8, h_over_dx=1.2, end_time=0.01)


def build(p):
    rank = MPI.COMM_WORLD.Get_rank()
    L = p.L
    w = math.ceil(2.0 * p.h_over_dx - 1e-9) * p.dx
    unit = materials.Constant("unit", rho=1.0, cp=1.0, k=1.0)
    scene = Scene("bad_input_mpi", physics={physics}, dx=p.dx, h_over_dx=p.h_over_dx,
                  end_time=p.end_time, domain=((-w, -w, -w), (L + w, L + w, L + w)))
    cube = Box((0, 0, 0), (L, L, L))
    scene.add("body", cube, species="solid", material=unit,
              T=lambda x: np.prod(np.sin(math.pi * x / L), axis=1))
    scene.add("walls", {walls}, species="wall", material=unit, T=0.0)
    return scene
'''
GOOD = dict(physics='["heat"]', walls="Box((-w, -w, -w), (L + w, L + w, L + w)) - cube")

# id -> (template change, extra arguments, words rank 0's one message must hold)
BAD = {
    "unknown physics": (dict(physics='["heat", "magnetism"]'), [], ["physics", "magnetism"]),
    "overlapping blocks": (dict(walls="Box((-w, -w, -w), (L + w, L + w, L + w))"), [],
                           ["blocks 'body' and 'walls'", "do not overlap"]),
    "restart: garbage file": ({}, ["--restart", "{garbage}"], ["--restart", "garbage.h5"]),
    "restart: missing file": ({}, ["--restart", "{missing}"], ["--restart", "nothere.h5"]),
    # bad on one rank only: the other ranks' input is good and they must still stop
    "unknown physics on the last rank only": (
        dict(physics='["heat"] if rank < MPI.COMM_WORLD.Get_size() - 1 else ["magnetism"]'), [],
        ["physics", "magnetism"]),
    "overlap on rank 0 only": (
        dict(walls="Box((-w, -w, -w), (L + w, L + w, L + w)) - (cube if rank else Box((0, 0, 0), (L / 2, L, L)))"),
        [], ["blocks 'body' and 'walls'"]),
}


@pytest.fixture
def shared_dir():
    """A temporary folder made by rank 0 and known to every rank."""
    path = tempfile.mkdtemp(prefix="parsph_mpi_") if COMM.Get_rank() == 0 else None
    path = COMM.bcast(path, root=0)
    yield path
    COMM.Barrier()
    if COMM.Get_rank() == 0:
        shutil.rmtree(path, ignore_errors=True)


def _write_case(shared_dir, **change):
    path = os.path.join(shared_dir, "case.py")
    if COMM.Get_rank() == 0:
        with open(path, "w") as f:
            f.write(TEMPLATE.format(**dict(GOOD, **change)))
        with open(os.path.join(shared_dir, "garbage.h5"), "wb") as f:
            f.write(b"not an HDF5 file\n" * 64)
    COMM.Barrier()  # the file exists for every rank before any reads it
    return path


def _run_everywhere(argv, capsys):
    """main(argv) on every rank; every rank gets every rank's exit status and rank 0's stderr."""
    capsys.readouterr()
    rc = main(argv)
    err = capsys.readouterr().err
    return COMM.allgather(rc), COMM.allgather(err)


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(120, method="thread")
def test_good_case_is_accepted(shared_dir, capsys):
    """The template is good input on every rank (so each bad case fails for its one change)."""
    case = _write_case(shared_dir)
    out = os.path.join(shared_dir, "out")
    rcs, errs = _run_everywhere(["info", case, "--out", out], capsys)
    assert rcs == [0] * COMM.Get_size()
    assert errs == [""] * COMM.Get_size()
    assert not any(COMM.allgather(os.path.exists(out)))  # info writes nothing either


@pytest.mark.mpi(min_size=2)
@pytest.mark.timeout(120, method="thread")
@pytest.mark.parametrize("name", list(BAD))
def test_bad_input_on_every_rank(name, shared_dir, capsys):
    change, extra, words = BAD[name]
    case = _write_case(shared_dir, **change)
    files = {"{garbage}": os.path.join(shared_dir, "garbage.h5"),
             "{missing}": os.path.join(shared_dir, "nothere.h5")}
    out = os.path.join(shared_dir, "out", "nested")
    argv = [case, "--out", out, "--max-steps", "2", "--quiet"] + [files.get(a, a) for a in extra]
    rcs, errs = _run_everywhere(argv, capsys)
    assert rcs == [2] * COMM.Get_size()  # every rank stops with the bad-input status
    # one message, from rank 0 only, naming what was wrong and what was expected
    lines = [ln for ln in errs[0].splitlines() if ln.strip()]
    assert len(lines) == 1, errs[0]
    assert lines[0].startswith("parsph: error: ") and "expected" in lines[0]
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert all(e == "" for e in errs[1:]), errs
    # nothing written, as seen from every rank
    assert not any(COMM.allgather(os.path.exists(os.path.dirname(out))))
    assert COMM.allgather(sorted(os.listdir(shared_dir))) == [["case.py", "garbage.h5"]] * COMM.Get_size()
