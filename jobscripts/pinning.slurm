#!/bin/bash
# Pinning of a drop at a 90-degree edge (cases/validation/pinning.py, thesis Sec. 6.2.3.5) at
# the thesis's resolution, r0/dx = 20, where the thesis's drop is held at 7.5 m/s^2.  On the
# project's VM r0/dx = 8 loses the drop at 3.75 m/s^2, r0/dx = 12 holds it at 3.75 and loses
# it at 5, and r0/dx = 16 loses it at 5 and 7.5 (docs/validation.md, "The edge, measured"):
# this run tells whether r0/dx = 20 holds any more than 12-16 do.  Modelled
# on jobscripts/parsph.slurm (see it and jobscripts/README.md for checkpoints, SIGTERM,
# requeueing).
#
#     sbatch jobscripts/pinning.slurm                    # r0/dx = 20, 7.5 m/s^2, psi = 90
#     RES=16 ACCEL=5 sbatch jobscripts/pinning.slurm
#     WIDE=1 sbatch jobscripts/pinning.slurm             # substrate 2 mm on every side
#
# Size and cost (`python -m parsph info cases/validation/pinning.py --set resolution=RES`):
# r0/dx = 20 is 46,776 particles (16,776 liquid, the thesis's count), 108 MiB, 2,269 steps to
# 100 ms by the initial step estimate (68,776 particles with WIDE=1).  Measured on the VM,
# r0/dx = 16 (29,418 particles) took 1,650 steps and 4,774 s on one core, 98 us per particle
# and step; at that rate r0/dx = 20 is about 3 core-hours, 10-20 minutes on 32 ranks if the
# solver scales (an estimate, not measured).
#
# Read the outcome in summary.json: `passed` (the centre of mass beyond the edge),
# `liquid_beyond_edge_share` (the share more than h down the vertical face) and the monitor's
# centre against time; `python benchmarks/pinning_edge.py OUT... --out DIR` makes the table
# and figure of docs/validation.md from the snapshots.
#
#SBATCH --job-name=pinning
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@300
#SBATCH --output=%x-%j.out
#SBATCH --open-mode=append
#SBATCH --requeue

# ---- edit these ------------------------------------------------------------
CASE=cases/validation/pinning.py
RES=${RES:-20}                       # r0 / dx (thesis 20)
ACCEL=${ACCEL:-7.5}                  # body acceleration along and into the plane [m/s^2]
PSI=${PSI:-90}                       # inclination of the second plane [deg]
WIDE=${WIDE:-0}                      # 1: substrate 2 mm wide on either side and behind
OUT=results/pinning_${PSI}_${RES}_${ACCEL}_wide${WIDE}
VENV=${VENV:-$HOME/parsph/.venv}
# -----------------------------------------------------------------------------

set -uo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 NUMBA_NUM_THREADS=1

SETS=(--set resolution="$RES" --set accel="$ACCEL" --set psi="$PSI"
      --set output_every=0.002 --set checkpoint_wall=1800)
if [[ "$WIDE" == 1 ]]; then
    SETS+=(--set side=2e-3 --set behind=2e-3)
fi

RESTART=()
if [[ -f "$OUT/checkpoints/latest.h5" ]]; then
    RESTART=(--restart "$OUT/checkpoints/latest.h5")
    echo "pinning.slurm: restarting from $OUT/checkpoints/latest.h5"
fi

echo "pinning.slurm: job ${SLURM_JOB_ID:-?}, ${SLURM_NTASKS:-?} ranks, psi = $PSI at" \
     "r0/dx = $RES, $ACCEL m/s^2, results $OUT, started $(date -Is)"

rc=0
# no -ppe_pc_refresh: in this case a reused hierarchy is rebuilt at 136 of 150 steps and
# costs more than it saves (docs/performance.md)
srun "$VENV/bin/python" -m parsph "$CASE" --out "$OUT" "${SETS[@]}" \
    ${RESTART[@]+"${RESTART[@]}"} "$@" || rc=$?

echo "pinning.slurm: parsph exited with status $rc at $(date -Is)"
if [[ $rc -eq 143 && "${REQUEUE:-0}" == 1 && -n "${SLURM_JOB_ID:-}" ]]; then
    scontrol requeue "$SLURM_JOB_ID"
fi
exit "$rc"
