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
# The ranks are started by srun with the PMI and CPU binding the cluster offers
# (slurm-lib.sh); without SLURM (a workstation, the tests) by mpirun, GEOSPAR_RANKS of
# them (default 2); GEOSPAR (default build/drivers/geospar) is the executable.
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
# This script's folder: SLURM runs a copy of it, and `scontrol show job` names the original
# (its Command, before the arguments; an array job shows one per task left).
here=$(dirname "${BASH_SOURCE[0]}")
[ -z "${SLURM_JOB_ID:-}" ] || here=$(dirname "$(scontrol show job "$SLURM_JOB_ID" | sed -n 's/^ *Command=\([^ ]*\).*/\1/p' | head -n 1)")
source "$here/slurm-lib.sh"

# The newest checkpoint of this output, by step.
restart=()
newest=$(ls "${out%.h5}".ckpt-*.h5 2>/dev/null | sed 's/.*\.ckpt-\([0-9]*\)\.h5$/\1 &/' | sort -n | tail -n 1 | cut -d' ' -f2- || true)
if [ -n "$newest" ]; then
  echo "slurm-run: going on from $newest"
  restart=(--restart "$newest")
fi

geospar_launch slurm-run "$geospar" run "$deck" -o "$out" --quiet \
  --checkpoint-minutes "${GEOSPAR_CHECKPOINT_MINUTES:-30}" "${restart[@]}" "$@"
