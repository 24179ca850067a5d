"""PPE cost against size: the hydrostatic column at several resolutions, several solvers.

    OMP_NUM_THREADS=1 mpirun -n P .venv/bin/python benchmarks/ppe_scaling.py \\
        [--dx 0.05 0.025 0.0125] [--steps 4] [--solvers bcgs:hypre bcgs:jacobi cg:gamg] [--out FILE]

For every resolution and solver (KSP:PC, set as ``-ppe_ksp_type`` / ``-ppe_pc_type``; KSP:PC:N
also keeps the preconditioner for up to N solves, ``-ppe_pc_refresh N``) it runs
``--steps`` steps of ``cases/validation/hydrostatic.py`` and reports, from the run's summary:
particles, PPE iterations (mean and max per solve), solve and assembly time per step, time per
step, the communication share and the hypervisor steal of the run.  A solver that fails (CG on
this non-symmetric matrix) is reported as such.  Prints a markdown table; ``--out`` writes JSON.
"""
import argparse
import json
import os
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

CASE = os.path.join(ROOT, "cases", "validation", "hydrostatic.py")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, nargs="+", default=[0.05, 0.025, 0.0125])
    ap.add_argument("--steps", type=int, default=4)
    ap.add_argument("--solvers", nargs="+", default=["bcgs:hypre", "bcgs:jacobi", "cg:gamg"])
    ap.add_argument("--out")
    args = ap.parse_args()

    from mpi4py import MPI

    from parsph import SimulationError
    from parsph.api import run_case
    from parsph.solvers.options import petsc, set_command_line

    petsc()
    comm = MPI.COMM_WORLD
    rows = []
    tmp = comm.bcast(tempfile.mkdtemp(prefix="ppe-") if comm.rank == 0 else None, root=0)
    for dx in args.dx:
        for solver in args.solvers:
            ksp, pc, *extra = solver.split(":")
            opts = ["-ppe_ksp_type", ksp, "-ppe_pc_type", pc]
            if extra:   # KSP:PC:N keeps the preconditioner for up to N solves
                opts += ["-ppe_pc_refresh", extra[0]]
            set_command_line(opts)
            out = os.path.join(tmp, f"{dx:g}-{solver.replace(':', '-')}")
            try:
                s = run_case(CASE, comm, out=out, sets={"dx": dx, "end_time": 100.0},
                             max_steps=args.steps)
                failed = None
            except SimulationError as exc:
                s, failed = None, "the pressure solve diverged (see the run.log)"
            if comm.rank != 0:
                continue
            if failed:
                rows.append({"dx": dx, "solver": solver, "failed": failed})
                print(f"dx={dx:g} {solver}: failed ({failed})", flush=True)
                continue
            f = s["terms"]["flow"]
            t = s["timers"]
            # a step: the flow's own time and what it calls (neighbours, halo, migration)
            step_s = max(sum(r.get(k, {}).get("own_seconds", 0.0) for k in
                             ("flow", "neighbours", "halo", "migrate", "ghost_plan")) for r in t)
            row = {"dx": dx, "solver": solver, "ranks": s["ranks"], "particles": s["particles"],
                   "liquid": s["particles_by_species"].get("liquid", 0), "steps": s["steps"],
                   "iterations_mean": f["iterations_mean"], "iterations_max": f["iterations_max"],
                   "solve_ms": 1e3 * f["solve_s"] / f["solves"],
                   "assemble_ms": 1e3 * f["assemble_s"] / f["solves"],
                   "step_ms": 1e3 * step_s / s["steps"], "comm_share": s["comm_share"],
                   "steal_percent": s["steal_percent"], "pc_builds": f.get("pc_builds"),
                   "pc_reused": f.get("pc_reused")}
            rows.append(row)
            print(f"dx={dx:g} {solver}: {row['particles']} particles, {row['iterations_mean']:.1f} it, "
                  f"solve {row['solve_ms']:.0f} ms, step {row['step_ms']:.0f} ms", flush=True)
    if comm.rank == 0:
        print()
        print(f"| ranks | dx | particles | solver | PPE it (mean / max) | solve [ms] | assemble [ms] "
              f"| step [ms] | comm share | steal [%] |")
        print("|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|")
        for r in rows:
            if "failed" in r:
                print(f"| {comm.size} | {r['dx']:g} | | {r['solver']} | failed: {r['failed']} | | | | | |")
                continue
            print(f"| {r['ranks']} | {r['dx']:g} | {r['particles']:,} | {r['solver']} | "
                  f"{r['iterations_mean']:.1f} / {r['iterations_max']} | {r['solve_ms']:.0f} | "
                  f"{r['assemble_ms']:.0f} | {r['step_ms']:.0f} | {r['comm_share']:.3f} | "
                  f"{r['steal_percent']:.1f} |")
        if args.out:
            with open(args.out, "w") as fh:
                json.dump(rows, fh, indent=2)


if __name__ == "__main__":
    main()
