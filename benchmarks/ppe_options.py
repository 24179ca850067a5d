"""Set-up and solve time of PETSc option sets on one pressure matrix that a run wrote.

Write the matrix and right-hand side of a run's first pressure solve (PETSc's own viewers)::

    .venv/bin/python -m parsph CASE.py [--set ...] --max-steps 1 --out /tmp/dump \\
        -ppe_ksp_view_mat binary:/tmp/A.bin -ppe_ksp_view_rhs binary:/tmp/b.bin

then time option sets on it, one process, one thread (or under ``mpirun -n P``: the matrix is
read in P row blocks, and the times are rank 0's)::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/ppe_options.py /tmp/A.bin /tmp/b.bin \\
        [--set NAME "opt=value opt=value" ...] [--repeat 2]

Each set starts from parsph's PPE defaults (``IncompressibleFlow.PPE_DEFAULTS``: BiCGSTAB, BoomerAMG with its
options, rtol 1e-8) and overrides them; with no ``--set`` it compares the defaults, BoomerAMG
as it was before the strength threshold and the Jacobi sweeps (hybrid Gauss-Seidel, threshold
0.25: hypre's own values), hypre's defaults, and the one-level preconditioners Jacobi and block
Jacobi (ILU(0) per rank).  Reported per set: the preconditioner's set-up (a fresh build, as a
step without reuse pays it), the fastest of ``--repeat`` solves from zero, their sum, the
iterations and PETSc's converged reason, and the true relative residual.  Prints a markdown
table.  The viewers append every solve of a longer run; the first matrix is read.
"""
import argparse
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

# BoomerAMG's smoother and threshold as hypre sets them, then its coarsening too
BEFORE = ("pc_hypre_boomeramg_strong_threshold=0.25 "
          "pc_hypre_boomeramg_relax_type_all=symmetric-SOR/Jacobi")
BUILTIN = {
    "parsph defaults": "",
    "before (hybrid GS, threshold 0.25)": BEFORE,
    "hypre's defaults": BEFORE + " pc_hypre_boomeramg_coarsen_type=Falgout "
                        "pc_hypre_boomeramg_interp_type=classical "
                        "pc_hypre_boomeramg_P_max=0 pc_hypre_boomeramg_agg_nl=0",
    "Jacobi": "pc_type=jacobi",
    "block Jacobi (ILU(0))": "pc_type=bjacobi",
}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("matrix")
    ap.add_argument("rhs")
    ap.add_argument("--set", nargs=2, action="append", metavar=("NAME", "OPTIONS"),
                    help="a named option set, 'key=value key=value' without the ppe_ prefix")
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args(argv)

    from parsph.physics.flow import IncompressibleFlow
    from parsph.solvers.options import petsc

    PETSc = petsc()
    A = PETSc.Mat().load(PETSc.Viewer().createBinary(args.matrix, "r"))
    b = PETSc.Vec().load(PETSc.Viewer().createBinary(args.rhs, "r"))
    rows = A.getSize()[0]
    per_row = A.getInfo()["nz_used"] / rows
    say = PETSc.Sys.Print          # rank 0 prints (the script also runs under mpirun)
    say(f"{args.matrix}: {rows:,} rows, {per_row:.0f} entries per row, "
        f"{PETSc.COMM_WORLD.getSize()} rank(s)\n")
    say("| options | set-up [ms] | solve [ms] | sum [ms] | iterations | reason | residual |")
    say("|---|---:|---:|---:|---:|---:|---:|")
    sets = args.set or list(BUILTIN.items())
    opts = PETSc.Options()
    for i, (name, line) in enumerate(sets):
        o = {k: str(v) for k, v in IncompressibleFlow.PPE_DEFAULTS.items()}
        o.update(kv.split("=", 1) for kv in line.split())
        prefix = f"bench{i}_"
        for k, v in o.items():
            opts[prefix + k] = v
        ksp = PETSc.KSP().create()
        ksp.setOptionsPrefix(prefix)
        ksp.setOperators(A)
        ksp.setFromOptions()
        x, r = b.duplicate(), b.duplicate()
        t0 = time.perf_counter()
        ksp.setUp()
        setup = time.perf_counter() - t0
        solves = []
        for _ in range(max(1, args.repeat)):
            x.set(0.0)
            t0 = time.perf_counter()
            ksp.solve(b, x)
            solves.append(time.perf_counter() - t0)
        A.mult(x, r)
        r.aypx(-1.0, b)
        solve = min(solves)
        res = r.norm() / b.norm()
        say(f"| {name} | {1e3 * setup:.0f} | {1e3 * solve:.0f} | {1e3 * (setup + solve):.0f} "
            f"| {ksp.getIterationNumber()} | {ksp.getConvergedReason()} | {res:.1e} |")
        for obj in (ksp, x, r):
            obj.destroy()
        for k in o:
            opts.delValue(prefix + k)
    return 0


if __name__ == "__main__":
    sys.exit(main())
