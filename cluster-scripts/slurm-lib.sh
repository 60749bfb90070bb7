# Shared by slurm-run.sbatch and slurm-study.sbatch (source it): how a job starts its
# ranks, and what it does when they stop.
#   geospar_launch NAME GEOSPAR ARGS...   runs `GEOSPAR ARGS...` on the job's ranks and
#       returns their status; NAME prefixes its messages. Status 75 (a checkpoint written
#       on a stop signal) requeues the job; ranks that could not start MPI are explained.
# In a SLURM job the ranks are started by srun, given
#   - the PMI: SLURM_MPI_TYPE when it is set (the user's or the site's choice), else PMIx
#     when this srun has it (`srun --mpi=list`): Open MPI starts under srun through PMIx,
#     and Debian's and many sites' default (MpiDefault=none) starts no MPI at all; else
#     the cluster's MpiDefault;
#   - CPU binding (--cpu-bind=cores) only where the cluster binds tasks (TaskPlugin
#     task/affinity or task/cgroup; with task/none srun warns and binds nothing).
# Outside a job (a workstation, the tests) mpirun starts GEOSPAR_RANKS (default 2) ranks.

geospar_launch() {
  local name=$1 launch=() why=""
  shift
  if [ -n "${SLURM_JOB_ID:-}" ] && command -v srun > /dev/null; then
    launch=(srun --kill-on-bad-exit=1)  # a rank that dies ends the others
    local plugins
    plugins=$(srun --mpi=list 2>&1 | sed -n 's/^\s\+\([a-z0-9_]\+\)$/\1/p' | tr '\n' ' ')
    if [ -n "${SLURM_MPI_TYPE:-}" ]; then
      why="SLURM_MPI_TYPE=$SLURM_MPI_TYPE"
    elif [[ " $plugins " == *" pmix "* ]]; then
      launch+=(--mpi=pmix)
      why="--mpi=pmix"
    else
      why="the cluster's MpiDefault (this srun has no PMIx)"
    fi
    # (grep without -q: scontrol must not write into a pipe closed early, under pipefail)
    if scontrol show config 2> /dev/null | grep '^TaskPlugin .*task/\(affinity\|cgroup\)' > /dev/null; then
      launch+=(--cpu-bind=cores)
    fi
    echo "$name: ${launch[*]} ($why; srun --mpi=list: $plugins)"
  else
    launch=(mpirun --oversubscribe -np "${GEOSPAR_RANKS:-2}")
  fi

  # The ranks' messages go to the log as they come (stdout by fd 3, stderr through
  # tee), and to a file read if they fail; the status is the ranks' (pipefail).
  local errors status=0
  errors=$(mktemp)
  { "${launch[@]}" "$@" 2>&1 1>&3 3>&- | tee "$errors" >&2 3>&-; } 3>&1 || status=$?
  # srun may return 0 when it could not launch the step: nothing ran, the job is not done.
  if [ "$status" -eq 0 ] && grep -q 'launch failed\|aborted before step completely launched' "$errors"; then
    echo "$name: error: srun did not start the ranks (above); status 1" >&2
    status=1
  fi
  if [ "$status" -eq 75 ] && [ -n "${SLURM_JOB_ID:-}" ]; then
    echo "$name: checkpointed on a stop signal; requeueing job $SLURM_JOB_ID"
    scontrol requeue "$SLURM_JOB_ID"
  elif [ "$status" -ne 0 ] && [ -n "$why" ] && grep -q 'PMI\|MPI_Init' "$errors"; then
    echo "$name: error: the ranks could not start MPI under srun ($why): their MPI and this srun share no" \
      "process-management interface. Give srun the one both have: Open MPI needs PMIx (SLURM_MPI_TYPE=pmix," \
      "where \`srun --mpi=list\` shows pmix; else ask the site for SLURM's PMIx plugin)" >&2
  fi
  rm -f "$errors"
  return "$status"
}
