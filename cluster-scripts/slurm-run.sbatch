#!/usr/bin/env bash
# SLURM batch script: one geospar deck on N ranks × T threads, that goes on where it
# stopped when it is resubmitted or requeued.
#   sbatch --nodes=1 --ntasks=4 --cpus-per-task=2 cluster-scripts/slurm-run.sbatch DECK [OUT.h5] [extra geospar args]
# Build first (cmake -S . -B build && cmake --build build -j) on the cluster's Open MPI.
#
# Long runs: SLURM sends SIGUSR1 to the ranks 5 minutes before the time limit (--signal);
# geospar finishes its step, writes a checkpoint beside OUT (OUT stem.ckpt-<step>.h5)
# and exits with status 75, and this script requeues the job (--requeue; a resubmitted
# job does the same). A job that finds a checkpoint of OUT restarts from the newest
# one, so the run goes on where it stopped and its output file is whole. A checkpoint
# is also written every GEOSPAR_CHECKPOINT_MINUTES (default 30) minutes of wall time,
# so a node failure or a kill loses at most that much.
#
# Without srun (a workstation, the tests) the ranks are started by mpirun, GEOSPAR_RANKS
# of them (default 2); GEOSPAR (default build/drivers/geospar) is the executable.
#SBATCH --job-name=geospar
#SBATCH --output=geospar-%j.log
#SBATCH --open-mode=append
#SBATCH --time=04:00:00
#SBATCH --signal=USR1@300
#SBATCH --requeue
set -euo pipefail
deck=${1:?usage: sbatch slurm-run.sbatch DECK [OUT.h5] [args...]}
out=${2:-out/$(basename "${deck%.toml}")-${SLURM_JOB_ID:-local}.h5}
shift $(( $# >= 2 ? 2 : 1 ))
geospar=${GEOSPAR:-build/drivers/geospar}
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_PLACES=cores OMP_PROC_BIND=close
mkdir -p "$(dirname "$out")"

# The newest checkpoint of this output, by step.
restart=()
newest=$(ls "${out%.h5}".ckpt-*.h5 2>/dev/null | sed 's/.*\.ckpt-\([0-9]*\)\.h5$/\1 &/' | sort -n | tail -n 1 | cut -d' ' -f2- || true)
if [ -n "$newest" ]; then
  echo "slurm-run: going on from $newest"
  restart=(--restart "$newest")
fi

if command -v srun > /dev/null; then
  launch=(srun --cpu-bind=cores --kill-on-bad-exit=1)  # a rank that dies ends the others
else
  launch=(mpirun --oversubscribe -np "${GEOSPAR_RANKS:-2}")
fi
status=0
"${launch[@]}" "$geospar" run "$deck" -o "$out" --quiet \
  --checkpoint-minutes "${GEOSPAR_CHECKPOINT_MINUTES:-30}" "${restart[@]}" "$@" || status=$?
if [ "$status" -eq 75 ] && [ -n "${SLURM_JOB_ID:-}" ] && command -v scontrol > /dev/null; then
  echo "slurm-run: checkpointed before the time limit; requeueing job $SLURM_JOB_ID"
  scontrol requeue "$SLURM_JOB_ID"
fi
exit "$status"
