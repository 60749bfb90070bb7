#!/usr/bin/env bash
# SLURM batch script: one geospar deck on N ranks × T threads.
#   sbatch --nodes=1 --ntasks=4 --cpus-per-task=2 cluster-scripts/slurm-run.sbatch DECK [OUT.h5] [extra geospar args]
# Build first (cmake -S . -B build && cmake --build build -j) on the cluster's Open MPI.
#SBATCH --job-name=geospar
#SBATCH --output=geospar-%j.log
#SBATCH --time=04:00:00
set -euo pipefail
deck=${1:?usage: sbatch slurm-run.sbatch DECK [OUT.h5] [args...]}
out=${2:-out/$(basename "${deck%.toml}")-${SLURM_JOB_ID:-local}.h5}
shift $(( $# >= 2 ? 2 : 1 ))
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_PLACES=cores OMP_PROC_BIND=close
mkdir -p "$(dirname "$out")"
srun --cpu-bind=cores build/drivers/geospar run "$deck" -o "$out" --quiet "$@"
