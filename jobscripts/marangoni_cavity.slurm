#!/bin/bash
# The heated cavity of thesis Sec. 6.2.3.6 (cases/validation/marangoni_cavity.py) at the
# thesis's finer resolutions, L/dx = 160, 320 and 640 (Fig. 6.23: 1.5 % at 80 down to 0.15 % at
# 640), with the case's free-surface threshold 0.99 (docs/marangoni.md).  Measured on the VM:
# 1.7 % at L/dx = 80, 1.5 % at 120 and 1.3 % at 160 (two ranks, 2,947 s to 0.012 s).  Modelled on jobscripts/parsph.slurm (see it and
# jobscripts/README.md for checkpoints, SIGTERM, requeueing).
#
#     LDX=160 sbatch jobscripts/marangoni_cavity.slurm
#     LDX=320 NY=14 sbatch --ntasks-per-node=64 jobscripts/marangoni_cavity.slurm
#
# Sizes from `python -m parsph info` with ny = 8: 32,384 particles at L/dx = 160 (25,600
# liquid), 115,712 at 320, 435,968 at 640 (the side walls 10 um above the liquid there: 4 and
# 8 dx; NY=14, the thesis's depth, multiplies them by 1.75).
# The step falls as dx (9.6e-6 / 6.5e-6 / 4.9e-6 / 2.5e-6 s at L/dx = 80 / 120 / 160 / 320,
# measured), so the count grows as L/dx: 1,551 steps to 0.015 s at 80, 2,308 at 120, about
# 3,000 at 160, about 6,000 at 320 (4,800 to 0.012 s) and 12,000 at 640 (an estimate).  A step
# cost 57-80 us per particle on one core of the VM (L/dx = 80 and 120, with -heat_pc_type
# jacobi), 1.2 s for L/dx = 160 and 3.7-4.5 s for 320 (ny = 8) on the VM's two ranks (steal
# 0.04 %): 320 is about 5 h on the two ranks to 0.012 s, 640 about 40 h (3.8 times the
# particles, twice the steps); on 32 / 64 ranks an hour or more, if the PPE scales as in
# docs/performance.md (not measured at these sizes).
# The time limit below suits 160 and 320; give 640 more, or let REQUEUE=1 continue it.
#
#SBATCH --job-name=marangoni_cavity
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --signal=TERM@300
#SBATCH --output=%x-%j.out
#SBATCH --open-mode=append
#SBATCH --requeue

# ---- edit these ------------------------------------------------------------
CASE=cases/validation/marangoni_cavity.py
LDX=${LDX:-160}                      # L / dx, a multiple of 8 (H = L/8)
NY=${NY:-8}                          # periodic layers along y (thesis 14; 8 = 2 r_max suffices)
END=${END:-0.015}                    # simulated time [s]: steady from about 5 ms
OUT=results/marangoni_cavity_${LDX}_ny${NY}
VENV=${VENV:-$HOME/parsph/.venv}
# -----------------------------------------------------------------------------

set -uo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 NUMBA_NUM_THREADS=1

SETS=(--set L_over_dx="$LDX" --set ny="$NY" --set end_time="$END" --set checkpoint_wall=3600)

RESTART=()
if [[ -f "$OUT/checkpoints/latest.h5" ]]; then
    RESTART=(--restart "$OUT/checkpoints/latest.h5")
    echo "marangoni_cavity.slurm: restarting from $OUT/checkpoints/latest.h5"
fi

echo "marangoni_cavity.slurm: job ${SLURM_JOB_ID:-?}, ${SLURM_NTASKS:-?} ranks, L/dx = $LDX," \
     "ny = $NY, results $OUT, started $(date -Is)"

rc=0
srun "$VENV/bin/python" -m parsph "$CASE" --out "$OUT" "${SETS[@]}" \
    -heat_pc_type jacobi -ppe_pc_refresh 10 ${RESTART[@]+"${RESTART[@]}"} "$@" || rc=$?

echo "marangoni_cavity.slurm: parsph exited with status $rc at $(date -Is)"
if [[ $rc -eq 143 && "${REQUEUE:-0}" == 1 && -n "${SLURM_JOB_ID:-}" ]]; then
    scontrol requeue "$SLURM_JOB_ID"
fi
exit "$rc"
