#!/usr/bin/env bash
# SLURM batch script of a study (geospar study, deck kind "study"): one array task per
# case, and a collecting job that writes the table once the array is over.
#   geospar study DECK -o FOLDER --slurm          submits both (the array, then the
#                                                  collecting job with afterany)
#   sbatch --array=0-<cases-1> --ntasks=2 cluster-scripts/slurm-study.sbatch DECK FOLDER [extra geospar args]
#   sbatch --dependency=afterany:<array job> --export=ALL,GEOSPAR_STUDY_COLLECT=1 \
#       cluster-scripts/slurm-study.sbatch DECK FOLDER       (the same by hand)
# Each task runs `geospar study DECK -o FOLDER --case $SLURM_ARRAY_TASK_ID` on its ranks,
# as slurm-run.sbatch runs one deck: SIGUSR1 five minutes before the time limit, a
# checkpoint every GEOSPAR_CHECKPOINT_MINUTES (default 30), status 75 requeues the task,
# and a task that finds its case's checkpoint goes on from it (a case recorded done is
# not run again). The collecting job (GEOSPAR_STUDY_COLLECT=1) runs `--collect`: study.csv
# and study.h5 in FOLDER, then the plots (io/scripts/plot_study.py) when /usr/bin/python3
# has matplotlib.
#
# The ranks are started by srun with the PMI and CPU binding the cluster offers
# (slurm-lib.sh); without SLURM (a workstation) by mpirun, GEOSPAR_RANKS of them
# (default 2), and the array is run by setting SLURM_ARRAY_TASK_ID by hand, one case
# after the other; GEOSPAR (default build/drivers/geospar) is the executable.
#SBATCH --job-name=geospar-study
#SBATCH --output=geospar-study-%A_%a.log
#SBATCH --open-mode=append
#SBATCH --time=04:00:00
#SBATCH --signal=USR1@300
#SBATCH --requeue
set -euo pipefail
deck=${1:?usage: sbatch slurm-study.sbatch DECK FOLDER [args...]}
folder=${2:?usage: sbatch slurm-study.sbatch DECK FOLDER [args...]}
shift 2
geospar=${GEOSPAR:-build/drivers/geospar}
# This script's folder: SLURM runs a copy of it, and `scontrol show job` names the original
# (its Command, before the arguments; an array job shows one per task left).
here=$(dirname "${BASH_SOURCE[0]}")
[ -z "${SLURM_JOB_ID:-}" ] || here=$(dirname "$(scontrol show job "$SLURM_JOB_ID" | sed -n 's/^ *Command=\([^ ]*\).*/\1/p' | head -n 1)")
source "$here/slurm-lib.sh"
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_PLACES=cores OMP_PROC_BIND=close

if [ -n "${GEOSPAR_STUDY_COLLECT:-}" ]; then
  "$geospar" study "$deck" -o "$folder" --collect "$@"
  if /usr/bin/python3 -c "import matplotlib, h5py" 2> /dev/null; then
    /usr/bin/python3 "$here/../io/scripts/plot_study.py" "$folder"
  else
    echo "slurm-study: no matplotlib/h5py for /usr/bin/python3: plot later with io/scripts/plot_study.py $folder"
  fi
  exit 0
fi

task=${SLURM_ARRAY_TASK_ID:?slurm-study: no SLURM_ARRAY_TASK_ID: submit with --array (or set it by hand)}
geospar_launch "slurm-study: case $task" "$geospar" study "$deck" -o "$folder" --case "$task" --quiet \
  --checkpoint-minutes "${GEOSPAR_CHECKPOINT_MINUTES:-30}" "$@"
