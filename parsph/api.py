"""Running cases from Python (scripts, benchmarks, tests) with an explicit communicator.

    from parsph.api import run_case
    summary = run_case("cases/validation/heat_cube.py", out="results/x", sets={"dx": 0.0625})

``run_case`` goes through the same checks and the same run as the command line; it returns the
summary dict on rank 0 (``None`` on the other ranks) and raises :class:`parsph.InputError` for
bad input and :class:`parsph.SimulationError` when the run fails.
"""
import json
import os
from types import SimpleNamespace

from .errors import InputError, SimulationError


def _args(case, out, sets, end_time, max_steps, restart, quiet, set_texts=()):
    items = [f"{k}={v!r}" for k, v in (sets or {}).items()] + list(set_texts or ())
    return SimpleNamespace(case=str(case), out=out, set=items, end_time=end_time,
                           max_steps=max_steps, restart=restart, quiet=quiet, ranks=None)


def _command_line(args, out_dir):
    """The ``python -m parsph`` arguments that make the same run (summary.json's ``command``)."""
    argv = [args.case]
    for item in args.set:
        argv += ["--set", item]
    for flag, value in (("--end-time", args.end_time), ("--max-steps", args.max_steps),
                        ("--restart", args.restart)):
        if value is not None:
            argv += [flag, str(value)]
    return argv + ["--out", out_dir]


def prepare_case(case, comm=None, sets=None, end_time=None, max_steps=None, restart=None):
    """The checked scene (:class:`parsph.simulation.Prepared`) of a case file."""
    from mpi4py import MPI

    from .__main__ import _prepare

    comm = comm or MPI.COMM_WORLD
    prep, err = _prepare(_args(case, None, sets, end_time, max_steps, restart, True), comm)
    if err:
        raise InputError.from_message(err)
    return prep


def run_case(case, comm=None, out=None, sets=None, end_time=None, max_steps=None, restart=None,
             quiet=True, set_texts=None):
    """Run ``case``; ``sets`` maps names to Python values, ``set_texts`` is a list of
    ``NAME=VALUE`` texts read as the command line's ``--set`` reads them (for drivers that
    pass their own command line on)."""
    from mpi4py import MPI

    from .__main__ import _prepare, run_prepared

    comm = comm or MPI.COMM_WORLD
    args = _args(case, out, sets, end_time, max_steps, restart, quiet, set_texts)
    prep, err = _prepare(args, comm)
    if err:
        raise InputError.from_message(err)
    out_dir = out or os.path.join("results", prep.scene.name)
    rc = run_prepared(prep, args, comm, _command_line(args, out_dir), out_dir=out_dir)
    if rc == 1:
        raise SimulationError(f"run of {case} failed (see {out_dir}/run.log)")
    if comm.Get_rank() != 0:
        return None
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    summary["exit_status"] = rc
    return summary
