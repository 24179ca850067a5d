"""Command line: ``python -m parsph CASE.py``, ``python -m parsph info CASE.py``,
``python -m parsph study CASE.py``.  See ``python -m parsph --help``."""
import argparse
import os
import sys
import traceback

HELP = """\
Run a parsph scene, print it, or run its resolution study.

  mpirun -n N python -m parsph CASE.py [options] [PETSc options]
  python -m parsph info CASE.py [--set NAME=VALUE ...] [--ranks N]
  mpirun -n N python -m parsph study CASE.py [--out DIR] [--set NAME=VALUE ...]

A case file declares a scene (particle blocks, physics, numerics, run control and the
metrics it reports); the framework runs it and writes results/<case>/ (or --out DIR):
run.log, particles.xdmf + particles_*.h5 (open the .xdmf in ParaView), checkpoints/
(step_*.h5 and latest.h5) and summary.json.

Arguments this parser does not know are handed to PETSc when a declared physics needs a
solver, e.g. -ppe_ksp_type cg -ppe_pc_type gamg; they win over the case's defaults.

Exit status: 0 done, 1 failure during the run, 2 bad input (nothing written),
143 stopped by SIGTERM after writing a checkpoint (restart with --restart).
"""


def _parser():
    # add_help=False: a registered -h would swallow PETSc options such as -heat_ksp_type
    p = argparse.ArgumentParser(prog="python -m parsph", description=HELP, add_help=False,
                                allow_abbrev=False,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--help", action="help", help="show this help and exit (also: -h alone)")
    p.add_argument("case", metavar="CASE.py", help="the case file (a scene declaration)")
    p.add_argument("--out", metavar="DIR", help="results folder (default results/<case>)")
    p.add_argument("--set", metavar="NAME=VALUE", action="append", default=[],
                   help="override a case parameter or scene setting, e.g. --set dx=2.5e-5 "
                        "(repeatable)")
    p.add_argument("--end-time", type=float, metavar="T", help="simulated end time [s]")
    p.add_argument("--max-steps", type=int, metavar="N",
                   help="stop once the run has made N steps in all (restarts count the steps before)")
    p.add_argument("--restart", metavar="CHECKPOINT",
                   help="continue from a checkpoint file, or from RESULTS_DIR/checkpoints/latest.h5 "
                        "when given a results folder; any rank count")
    p.add_argument("--quiet", action="store_true", help="no progress lines (warnings only)")
    p.add_argument("--ranks", type=int, default=None,
                   help="(info) rank count for the per-rank memory estimate")
    return p


def _split_petsc(unknown):
    """Unknown arguments must look like PETSc options (-name [value])."""
    from .errors import InputError

    for tok in unknown:
        if tok.startswith("--"):
            raise InputError("command line", "known options (see --help) or PETSc options "
                             "(-prefix_name value)", repr(tok))
    if unknown and not unknown[0].startswith("-"):
        raise InputError("command line", "one case file", f"extra argument {unknown[0]!r}")
    return unknown


def _prepare(args, comm):
    """Everything checked before any file is written; returns (prepared, error message)."""
    from .case import build_scene, load_module, parse_sets
    from .errors import InputError
    from .simulation import Prepared

    try:
        mod = load_module(args.case)
        scene, params = build_scene(mod, parse_sets(args.set), args.case)
        if args.end_time is not None:
            if not args.end_time > 0:
                raise InputError("--end-time", "a time > 0", args.end_time)
            scene.end_time = args.end_time
        if args.max_steps is not None:
            if args.max_steps < 0:
                raise InputError("--max-steps", "a step count >= 0", args.max_steps)
            scene.max_steps = args.max_steps
        prep = Prepared(scene, params, args.case, args.restart)
        prep.module = mod
        err = None
    except InputError as exc:
        prep, err = None, str(exc)
    errors = comm.allgather(err)
    first = next((e for e in errors if e is not None), None)
    return (None if first else prep), first


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help") or "--help" in argv or argv[-1] == "-h":
        _parser().print_help()
        return 0
    command = "run"
    if argv[0] in ("info", "study", "run"):
        command, argv = argv[0], argv[1:]
    try:
        args, unknown = _parser().parse_known_args(argv)
    except SystemExit as exc:  # argparse's own usage errors: exit status 2, returned
        return int(exc.code or 0)

    from mpi4py import MPI

    from .errors import InputError, SimulationError
    from .solvers.options import set_command_line

    comm = MPI.COMM_WORLD
    rank = comm.Get_rank()
    try:
        set_command_line(_split_petsc(unknown))
    except InputError as exc:
        if rank == 0:
            print(f"parsph: error: {exc}", file=sys.stderr)
        return 2
    prep, err = _prepare(args, comm)
    if err:
        if rank == 0:
            print(f"parsph: error: {err}", file=sys.stderr)
        return 2
    if command == "info":
        if rank == 0:
            print(prep.describe(ranks=args.ranks or comm.Get_size()))
        return 0
    if command == "study":
        from .study import run_study

        return run_study(prep, args, comm)
    return run_prepared(prep, args, comm, argv)


def run_prepared(prep, args, comm, argv, out_dir=None):
    """Run a checked scene; returns the exit status."""
    from .errors import SimulationError
    from .io.log import close_logging, setup_logging
    from .simulation import SIGTERM_EXIT, Simulation

    rank = comm.Get_rank()
    out_dir = out_dir or args.out or os.path.join("results", prep.scene.name)
    if rank == 0:
        os.makedirs(os.path.join(out_dir, "checkpoints"), exist_ok=True)
    comm.Barrier()
    log = setup_logging(rank, out_dir, quiet=args.quiet)
    try:
        sim = Simulation(prep, comm, out_dir, quiet=args.quiet, argv=["python -m parsph"] + argv)
        summary = sim.run()
        if rank == 0:
            log.info(f"results: {os.path.abspath(out_dir)}")
        status = summary["status"] if rank == 0 else None
        status = comm.bcast(status, root=0)
        return SIGTERM_EXIT if status == "interrupted" else 0
    except SimulationError as exc:
        log.error(f"parsph: run failed: {exc}")
        return 1
    except Exception:  # noqa: BLE001 - a rank that fails alone must not leave the others hanging
        log.error("parsph: unexpected failure:\n" + traceback.format_exc())
        if comm.Get_size() > 1:
            comm.Abort(1)
        return 1
    finally:
        close_logging()


if __name__ == "__main__":
    sys.exit(main())
