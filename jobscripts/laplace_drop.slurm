#!/bin/bash
# The Laplace pressure jump (cases/validation/laplace_drop.py, thesis Secs. 6.1.2.1, 6.2.3.1) at
# the thesis's fine resolutions r0/dx = 20, 30, 40 (33,552 / 113,104 / 268,096 particles), to
# t = 1 s as the thesis (its figures average the pressure over 0.8-1.0 s).  Modelled on
# jobscripts/parsph.slurm (see it and jobscripts/README.md for checkpoints, SIGTERM, requeueing).
#
#     METHOD=young_laplace RES=20 sbatch jobscripts/laplace_drop.slurm
#     METHOD=csf RES=40 sbatch --time=48:00:00 jobscripts/laplace_drop.slurm
#
# Size and cost (estimates from r0/dx = 10 on the project's VM, one rank: 4,224 particles,
# h = 2.5 dx, 0.28 s per step with -ppe_pc_refresh 10, 804 steps to 0.1 s):
#   * the capillary limit of Eq. 4.66 sets dt ~ dx^1.5: 8,000 steps to 1 s at r0/dx = 10,
#     23,000 at 20, 42,000 at 30, 64,000 at 40;
#   * a step costs about 70 us per particle on one core (YL, h = 2.5 dx; CSF at h = 2 dx about
#     half): at r0/dx = 20 on 16 ranks about 0.15 s per step, 1 h to 1 s; at 40 on 64 ranks
#     about 0.3 s per step, 5-6 h.
# The thesis: YL 13.6 % (10) -> 2.5 % (40); CSF 18.0 % (10) -> 1.0 % (40).
#
#SBATCH --job-name=laplace_drop
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=16
#SBATCH --cpus-per-task=1
#SBATCH --time=12:00:00
#SBATCH --signal=TERM@300
#SBATCH --output=%x-%j.out
#SBATCH --open-mode=append
#SBATCH --requeue

# ---- edit these ------------------------------------------------------------
CASE=cases/validation/laplace_drop.py
METHOD=${METHOD:-young_laplace}      # young_laplace or csf
RES=${RES:-20}                       # r0 / dx
END=${END:-1.0}                      # simulated time [s]
OUT=results/laplace_drop_${METHOD}_${RES}
VENV=${VENV:-$HOME/parsph/.venv}
# -----------------------------------------------------------------------------

set -uo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 NUMBA_NUM_THREADS=1

SETS=(--set method="$METHOD" --set resolution="$RES" --set end_time="$END"
      --set samples=50 --set checkpoint_wall=3600)

RESTART=()
if [[ -f "$OUT/checkpoints/latest.h5" ]]; then
    RESTART=(--restart "$OUT/checkpoints/latest.h5")
    echo "laplace_drop.slurm: restarting from $OUT/checkpoints/latest.h5"
fi

echo "laplace_drop.slurm: job ${SLURM_JOB_ID:-?}, ${SLURM_NTASKS:-?} ranks, $METHOD at" \
     "r0/dx = $RES, results $OUT, started $(date -Is)"

rc=0
srun "$VENV/bin/python" -m parsph "$CASE" --out "$OUT" "${SETS[@]}" -ppe_pc_refresh 10 \
    ${RESTART[@]+"${RESTART[@]}"} "$@" || rc=$?

echo "laplace_drop.slurm: parsph exited with status $rc at $(date -Is)"
if [[ $rc -eq 143 && "${REQUEUE:-0}" == 1 && -n "${SLURM_JOB_ID:-}" ]]; then
    scontrol requeue "$SLURM_JOB_ID"
fi
exit "$rc"
