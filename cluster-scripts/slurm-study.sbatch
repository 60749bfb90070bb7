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
# Without srun (a workstation, the tests) the ranks are started by mpirun, GEOSPAR_RANKS
# of them (default 2); GEOSPAR (default build/drivers/geospar) is the executable; the
# array is run by setting SLURM_ARRAY_TASK_ID by hand, one case after the other.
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
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_PLACES=cores OMP_PROC_BIND=close

if [ -n "${GEOSPAR_STUDY_COLLECT:-}" ]; then
  "$geospar" study "$deck" -o "$folder" --collect "$@"
  if /usr/bin/python3 -c "import matplotlib, h5py" 2> /dev/null; then
    /usr/bin/python3 "$here/io/scripts/plot_study.py" "$folder"
  else
    echo "slurm-study: no matplotlib/h5py for /usr/bin/python3: plot later with io/scripts/plot_study.py $folder"
  fi
  exit 0
fi

task=${SLURM_ARRAY_TASK_ID:?slurm-study: no SLURM_ARRAY_TASK_ID: submit with --array (or set it by hand)}
if command -v srun > /dev/null; then
  launch=(srun --cpu-bind=cores --kill-on-bad-exit=1)  # a rank that dies ends the others
else
  launch=(mpirun --oversubscribe -np "${GEOSPAR_RANKS:-2}")
fi
status=0
"${launch[@]}" "$geospar" study "$deck" -o "$folder" --case "$task" --quiet \
  --checkpoint-minutes "${GEOSPAR_CHECKPOINT_MINUTES:-30}" "$@" || status=$?
if [ "$status" -eq 75 ] && [ -n "${SLURM_JOB_ID:-}" ] && command -v scontrol > /dev/null; then
  echo "slurm-study: case $task checkpointed before the time limit; requeueing job $SLURM_JOB_ID"
  scontrol requeue "$SLURM_JOB_ID"
fi
exit "$status"
