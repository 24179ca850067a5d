#!/bin/bash
# A sessile drop under gravity (cases/validation/sessile_drop.py, thesis Sec. 6.2.3.4) at a
# resolution that resolves the gravity-dominated puddle: Bo = 100, Theta_inf = 50 degrees
# (Theta^s = 55), where H_inf = 2 sqrt(sigma/(rho g)) sin(Theta/2) (Eq. 6.69) is 0.085 r0, i.e.
# 2.1 dx at r0/dx = 25 and 3.4 dx at 40 (at the VM's r0/dx = 8 it is 0.68 dx and the film
# runs off the substrate: docs/wetting.md).  Modelled on jobscripts/parsph.slurm (see it and
# jobscripts/README.md for checkpoints, SIGTERM, requeueing).
#
#     BO=100 RES=30 sbatch jobscripts/sessile_bond.slurm
#     BO=10 RES=20 END=0.1 sbatch jobscripts/sessile_bond.slurm
#
# Without gravity it is Table 6.1's sessile drop (Sec. 6.2.3.3) at the thesis's r0/dx = 20 and
# 1 s: 16,776 liquid particles (the thesis's count) on 10,640 (120 degrees) to 39,300 (15
# degrees) wall particles, by `parsph info`.  With the surface-tension step limit of r0/dx = 12
# (9.5e-5 s) scaled by dx^1.5, about 4.4e-5 s, 23,000 steps to 1 s (an estimate, not run).
# NORMALS=all sets nonwetting_normals (the non-wetting branch's normals from all neighbours,
# docs/wetting.md), GUARD=True the concave guard of thin films:
#
#     BO=0 RES=20 END=1.0 ANGLE=120 NORMALS=all sbatch jobscripts/sessile_bond.slurm
#     BO=0 RES=20 END=1.0 ANGLE=15 GUARD=True sbatch jobscripts/sessile_bond.slurm
#
# Size and cost (`python -m parsph info` for the sizes; the times are estimates, not measured
# at this size): the case sizes its substrate (r_max = 5 dx thick) for the puddle's base
# radius, about sqrt(2 r0^3 / (3 H_inf)) = 2.8 r0: at Bo = 100 and r0/dx = 30 that is
# 186,592 particles (56,552 liquid, 130,040 wall), 430 MiB, and the initial step estimate
# 1.7e-5 s, about 2,900 steps to 50 ms.  On the VM a step cost about 70 us per particle on
# one core; on 32 ranks about 0.5 s per step, about 25 min to 50 ms.  The thesis (about
# r0/dx = 20): H above H_inf for 5 <= Bo <= 100.
#
#SBATCH --job-name=sessile_bond
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=06:00:00
#SBATCH --signal=TERM@300
#SBATCH --output=%x-%j.out
#SBATCH --open-mode=append
#SBATCH --requeue

# ---- edit these ------------------------------------------------------------
CASE=cases/validation/sessile_drop.py
BO=${BO:-100}                        # Bond number rho g r0^2 / sigma (Eq. 6.68)
RES=${RES:-30}                       # r0 / dx
ANGLE=${ANGLE:-50}                   # Theta_inf [deg]
END=${END:-0.05}                     # simulated time [s]
NORMALS=${NORMALS:-liquid}           # nonwetting_normals: liquid (the thesis) or all
GUARD=${GUARD:-False}                # concave_guard (CSF, thin films)
OUT=results/sessile_bond_${BO}_${RES}_${ANGLE}_${NORMALS}
VENV=${VENV:-$HOME/parsph/.venv}
# -----------------------------------------------------------------------------

set -uo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 NUMBA_NUM_THREADS=1

SETS=(--set bond="$BO" --set r0_over_dx="$RES" --set contact_angle="$ANGLE"
      --set end_time="$END" --set nonwetting_normals="$NORMALS" --set concave_guard="$GUARD"
      --set checkpoint_wall=3600)

RESTART=()
if [[ -f "$OUT/checkpoints/latest.h5" ]]; then
    RESTART=(--restart "$OUT/checkpoints/latest.h5")
    echo "sessile_bond.slurm: restarting from $OUT/checkpoints/latest.h5"
fi

echo "sessile_bond.slurm: job ${SLURM_JOB_ID:-?}, ${SLURM_NTASKS:-?} ranks, Bo = $BO at" \
     "r0/dx = $RES, results $OUT, started $(date -Is)"

rc=0
srun "$VENV/bin/python" -m parsph "$CASE" --out "$OUT" "${SETS[@]}" -ppe_pc_refresh 10 \
    ${RESTART[@]+"${RESTART[@]}"} "$@" || rc=$?

echo "sessile_bond.slurm: parsph exited with status $rc at $(date -Is)"
if [[ $rc -eq 143 && "${REQUEUE:-0}" == 1 && -n "${SLURM_JOB_ID:-}" ]]; then
    scontrol requeue "$SLURM_JOB_ID"
fi
exit "$rc"
