#!/bin/bash
# parsph Slurm job template. Copy it, edit the #SBATCH lines and the three
# variables below, then submit:
#
#     sbatch parsph.slurm                                  # plain run
#     sbatch parsph.slurm --end-time 0.02 --set laser.power=200
#     sbatch parsph.slurm -ppe_pc_type bjacobi             # PETSc options
#     REQUEUE=1 sbatch parsph.slurm                        # resubmit itself until done
#
# Arguments after the script name go to `python -m parsph` unchanged: parsph
# options (--set NAME=VALUE, --end-time T, --max-steps N, --quiet) and PETSc
# options. PETSc solves have options prefixes (ppe_ for the pressure Poisson
# equation, heat_ for the heat equation); options given here win over the
# case file's defaults.
#
# Checkpoint on SIGTERM, and restart:
#   * --signal=TERM@120 makes Slurm send SIGTERM to every rank 120 s before the
#     time limit. parsph then writes a checkpoint,
#     $OUT/checkpoints/step_NNNNNNNN.h5 and $OUT/checkpoints/latest.h5, and
#     exits with status 143. Raise the 120 s if writing a checkpoint of your
#     problem takes longer.
#   * When this script starts and $OUT/checkpoints/latest.h5 exists, the run
#     continues from it (--restart), so submitting the same script again picks
#     up where the last job stopped. Delete $OUT (or change OUT) to start over.
#   * With REQUEUE=1 in the environment at submission, a run stopped by SIGTERM
#     (status 143) puts this job back in the queue itself (scontrol requeue);
#     the requeued job restarts from latest.h5. Other failures are not requeued.
#
#SBATCH --job-name=parsph
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=16
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --signal=TERM@120
#SBATCH --output=%x-%j.out
#SBATCH --open-mode=append
#SBATCH --requeue

# ---- edit these ------------------------------------------------------------
CASE=cases/validation/heat_cube.py   # case file (relative to the submit dir)
OUT=results/heat_cube                # results directory of this run
VENV=$HOME/parsph/.venv              # virtual environment with parsph installed
# -----------------------------------------------------------------------------

set -uo pipefail

# Load the modules your site needs for MPI / PETSc / HDF5, e.g.
# module load openmpi petsc

cd "${SLURM_SUBMIT_DIR:-.}"

# One thread per rank: hypre (OpenMP), BLAS and numba would otherwise start
# threads on cores that belong to other ranks.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 NUMBA_NUM_THREADS=1

RESTART=()
if [[ -f "$OUT/checkpoints/latest.h5" ]]; then
    RESTART=(--restart "$OUT/checkpoints/latest.h5")
    echo "parsph.slurm: restarting from $OUT/checkpoints/latest.h5"
fi

echo "parsph.slurm: job ${SLURM_JOB_ID:-?} on ${SLURM_JOB_NUM_NODES:-?} node(s)," \
     "${SLURM_NTASKS:-?} ranks, case $CASE, results $OUT, started $(date -Is)"

rc=0
srun "$VENV/bin/python" -m parsph "$CASE" --out "$OUT" ${RESTART[@]+"${RESTART[@]}"} "$@" || rc=$?

echo "parsph.slurm: parsph exited with status $rc at $(date -Is)"

# 0 finished, 1 runtime failure, 2 bad input, 143 stopped by SIGTERM after
# writing its checkpoint.
if [[ $rc -eq 143 && "${REQUEUE:-0}" == 1 && -n "${SLURM_JOB_ID:-}" ]]; then
    echo "parsph.slurm: checkpoint written; requeueing job $SLURM_JOB_ID"
    scontrol requeue "$SLURM_JOB_ID"
fi

exit "$rc"
