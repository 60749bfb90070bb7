# A one-node SLURM for the tests labelled "slurm" (source it): Debian's slurm-wlm and
# munge (cluster-scripts/setup-debian.sh slurm), run as root from a folder of their own,
# with the Debian defaults a user meets (MpiDefault=none, TaskPlugin=task/none), so the
# batch scripts are tried as on a cluster that has not been set up for them.
#   slurm_cluster_start DIR   writes DIR/slurm.conf and a munge key, starts munged,
#                             slurmctld and slurmd, waits for the node to be idle, and
#                             exports SLURM_CONF; stops them on exit (also on failure).
#                             Where SLURM cannot start (not installed, not root, a daemon
#                             that does not come up) it prints why and exits with
#                             status 77, which ctest reports as skipped.
#   slurm_wait_job JOB SECONDS   waits until JOB has ended; prints its final state.
#   slurm_job_state JOB          the job's state now (PENDING, RUNNING, COMPLETED, …).
slurm_skip=77

slurm_cluster_start() {
  local dir=$1 missing=()
  for d in munged slurmctld slurmd; do command -v "$d" > /dev/null || [ -x "/usr/sbin/$d" ] || missing+=("$d"); done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "SKIPPED: no ${missing[*]} on this machine (install them: cluster-scripts/setup-debian.sh slurm)"
    exit $slurm_skip
  fi
  if [ "$(id -u)" -ne 0 ]; then
    echo "SKIPPED: the one-node SLURM runs its daemons as root, and this is user $(id -un)"
    exit $slurm_skip
  fi
  PATH=$PATH:/usr/sbin
  slurm_dir=$(mkdir -p "$dir" && cd "$dir" && pwd)
  mkdir -p "$slurm_dir"/{munge,state,spool}
  chmod 700 "$slurm_dir/munge"
  trap slurm_cluster_stop EXIT

  # Its own munge key and socket, so that it neither needs nor disturbs a machine's munged.
  dd if=/dev/urandom of="$slurm_dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$slurm_dir/munge/munge.key"
  local socket=$slurm_dir/munge/munge.socket
  munged --force --socket="$socket" --key-file="$slurm_dir/munge/munge.key" \
    --pid-file="$slurm_dir/munge/munged.pid" --log-file="$slurm_dir/munge/munged.log" \
    --seed-file="$slurm_dir/munge/munged.seed" ||
    slurm_cannot_start "munged did not start" "$slurm_dir/munge/munged.log"

  # Ports of their own, free now (two clusters of two tests run side by side).
  local ports
  ports=$(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(" ".join(str(x.getsockname()[1]) for x in s))')
  read -r ctld_port slurmd_port <<< "$ports"
  local node cpus
  node=$(hostname -s)
  cpus=$((2 * $(nproc)))
  # A cluster of one node, its files in DIR. The node counts twice this machine's cores
  # (config_overrides: slurmd does not refuse it), so that a job a test holds stopped
  # does not keep the others waiting.
  # Debian's defaults for MPI and tasks (none); processes tracked by their parent (no
  # cgroups in a container); KillWait 5 s between a time limit's SIGTERM and SIGKILL.
  cat > "$slurm_dir/slurm.conf" << EOF
ClusterName=geospar-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$slurm_dir/state
SlurmdSpoolDir=$slurm_dir/spool/%n
SlurmctldPidFile=$slurm_dir/slurmctld.pid
SlurmdPidFile=$slurm_dir/slurmd.pid
SlurmctldLogFile=$slurm_dir/slurmctld.log
SlurmdLogFile=$slurm_dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MpiDefault=none
TaskPlugin=task/none
ProctrackType=proctrack/linuxproc
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmdParameters=config_overrides
KillWait=5
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$slurm_dir/slurm.conf
  slurmctld -i || slurm_cannot_start "slurmctld did not start" "$slurm_dir/slurmctld.log"
  slurmd || slurm_cannot_start "slurmd did not start" "$slurm_dir/slurmd.log"
  local deadline=$((SECONDS + 30)) state=""
  until [ "$state" = idle ]; do
    [ $SECONDS -lt $deadline ] || slurm_cannot_start "the node is '$state', not idle, 30 s after the start" \
      "$slurm_dir/slurmd.log"
    sleep 0.5
    state=$(sinfo -h -n "$node" -o %t 2> /dev/null || true)
  done
  echo "slurm: one-node cluster up in $slurm_dir (node $node, $cpus CPUs; srun --mpi=list:" \
    "$(srun --mpi=list 2>&1 | sed -n 's/^\s*\([a-z0-9_]*\)$/\1/p' | tr '\n' ' '))"
}

slurm_cannot_start() {  # why, log: print both and skip
  echo "SKIPPED: SLURM cannot start here: $1"
  [ -f "$2" ] && tail -n 20 "$2"
  exit $slurm_skip
}

# Cancels what is left of the jobs, then ends the daemons this helper started (by their
# pid files), the node's first so that no job step outlives it.
slurm_cluster_stop() {
  [ -n "${slurm_dir:-}" ] || return 0
  if [ -f "$slurm_dir/slurmctld.pid" ]; then
    scancel --full --quiet --user=root 2> /dev/null || true
    local deadline=$((SECONDS + 15))
    while [ -n "$(squeue -h -o %i 2> /dev/null)" ] && [ $SECONDS -lt $deadline ]; do sleep 0.5; done
  fi
  local pidfile pid
  for pidfile in "$slurm_dir/slurmd.pid" "$slurm_dir/slurmctld.pid" "$slurm_dir/munge/munged.pid"; do
    [ -f "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    kill "$pid" 2> /dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2> /dev/null || true
  done
  slurm_dir=""
}

slurm_job_state() {
  scontrol show job "$1" 2> /dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'
}

slurm_wait_job() {  # job, seconds
  local deadline=$((SECONDS + $2)) state
  while :; do
    state=$(slurm_job_state "$1")
    case $state in
      COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE | PREEMPTED)
        echo "$state"
        return 0
        ;;
    esac
    if [ $SECONDS -ge $deadline ]; then
      echo "${state:-UNKNOWN}"
      return 1
    fi
    sleep 0.5
  done
}
