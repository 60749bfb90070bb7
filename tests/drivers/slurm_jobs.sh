#!/usr/bin/env bash
# The batch scripts on a real one-node SLURM (slurm_cluster.sh: slurmctld, slurmd and
# munged of Debian's slurm-wlm, MpiDefault=none, TaskPlugin=task/none), on the smallest
# pull-out (the tiny study's case: a 0.2 m run-out under 5 cm of cover, 0.5 mm of pull),
# each output compared bitwise (geospar diff) with the same deck run directly:
#   signal:     cluster-scripts/slurm-run.sbatch on 1 rank; once it has a checkpoint,
#               SIGUSR1 to its ranks as SLURM's --signal sends it (scancel --signal=USR1:
#               the job steps, not the batch shell); the job writes a checkpoint, exits
#               75 and requeues itself; SLURM runs it again, it goes on from the
#               checkpoint and completes. The log holds both attempts.
#   time limit: the same job with --time=1 and no checkpoint yet (its ranks stopped
#               with SIGSTOP once its output exists, so that the minute costs no CPU):
#               SLURM ends it at the limit (TIMEOUT; the warning, due at once under
#               a 1-minute limit, and the limit's SIGTERM reach the ranks together as
#               SLURM resumes them, so they write a checkpoint or not); submitted
#               again, it goes on or starts over, and ends whole.
#   no PMI:     SLURM_MPI_TYPE=none (srun as Debian's default starts it): the ranks cannot
#               start MPI and the log says why.
#   study:      `geospar study --slurm` of the tiny study: the array and its afterany
#               collecting job run by SLURM; case 0's task scancelled mid-run, so that
#               the collecting job finds 3 of 4 cases; `--slurm` again runs case 0 alone
#               and study.csv is the local study's (study_runs, LOCAL_STUDY_CSV), but
#               the run times.
# A requeued job waits 2 minutes before SLURM starts it again (slurmctld's fixed hold);
# the test lifts the hold (scontrol update StartTime=now) as an administrator can. Jobs
# that must not be signalled but by the test ask 10 minutes: under a limit of 5 or less
# the script's --signal=USR1@300 comes at slurmctld's first check (within 30 s).
# Usage: slurm_jobs.sh GEOSPAR WORKDIR TEST_DECKS CLUSTER_SCRIPTS LOCAL_STUDY_CSV
set -euo pipefail
geospar=$1
work=$2
decks=$3
scripts=$4
local_csv=$5
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
cd "$work"
source "$here/slurm_cluster.sh"
slurm_cluster_start "$work/cluster"
export GEOSPAR=$geospar OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
status=0
fail() {
  echo "FAILED: $*"
  status=1
}
wait_for() {  # a file pattern, seconds: true when a file matches within them
  local pattern=$1 deadline=$((SECONDS + $2))
  until compgen -G "$pattern" > /dev/null; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.2
  done
}
compare() {  # label, output
  if "$geospar" diff reference.h5 "$2" > "$1.diff"; then
    echo "$1: bitwise identical to the direct run"
  else
    grep -v "max_abs_diff=0 " "$1.diff" | head -n 20 || true
    fail "$1: differs from the direct run"
  fi
}
# The waits are generous: a signal in the preparation is answered when the sample being
# prepared is done, and a busy machine makes that minutes.
# Waits for the job to be requeued (pending again) and for its first attempt's step
# daemons to be gone (a new step of the same id cannot open its PMIx socket before),
# then lets it start, a second later: slurmd refuses a job credential issued in the
# second its previous one was revoked.
lift_requeue_hold() {  # job
  local deadline=$((SECONDS + 240))
  until [ "$(slurm_job_state "$1")" = PENDING ] && ! pgrep -f "^slurmstepd: \\[$1\\." > /dev/null; do
    [ $SECONDS -lt $deadline ] || { fail "job $1 was not requeued: $(slurm_job_state "$1")"; return; }
    sleep 0.2
  done
  sleep 1
  scontrol update JobId="$1" StartTime=now
}
deck=$decks/pullout-runout-coarse.toml
tiny=(--set anchorage.runout_length=0.2 --set anchorage.cover_height=0.05 --set box.base_depth=0.06
  --set box.back_length=0.05 --set soil.layer_thickness=0.06 --set pull.max_displacement=0.0005
  --set 'pull.profile_displacements=[0.00025]' --set pull.peak_window=0.0001)
submit() {  # log, sbatch options..., --, script arguments...: the job id
  local log=$1 options=()
  shift
  while [ "$1" != -- ]; do options+=("$1"); shift; done
  shift
  sbatch --parsable --output="$log" "${options[@]}" "$scripts/slurm-run.sbatch" "$deck" "$@"
}

# The job cut by its time limit goes first: it waits out its minute while the others run.
start=$SECONDS
limited=$(submit limit.log --ntasks=1 --time=1 -- limit.h5 "${tiny[@]}")
"$geospar" run "$deck" "${tiny[@]}" -o reference.h5 --quiet > reference.log 2>&1 || fail "the direct run: $(cat reference.log)"
echo "the direct run on 1 rank: $((SECONDS - start)) s"
wait_for limit.h5 120 || fail "time limit: the job wrote no output"
ranks=$(pgrep -f "drivers/geospar run .* -o limit.h5" || true)
if [ -n "$ranks" ]; then kill -STOP $ranks; else fail "time limit: no ranks to stop"; fi
compgen -G "limit.ckpt-*.h5" > /dev/null && fail "time limit: a checkpoint before the limit"

# ---- signal ----
start=$SECONDS
job=$(submit signal.log --ntasks=1 --time=10 -- signal.h5 "${tiny[@]}" --checkpoint-every 2000)
wait_for "signal.ckpt-*.h5" 300 || fail "signal: no checkpoint"
scancel --signal=USR1 "$job"
lift_requeue_hold "$job"
state=$(slurm_wait_job "$job" 300) || true
echo "signal: job $job $state after $((SECONDS - start)) s, restarts: $(scontrol show job "$job" | sed -n 's/.*Restarts=\([0-9]*\).*/\1/p')"
[ "$state" = COMPLETED ] || { cat signal.log; fail "signal: the job ended $state"; }
grep -q "requeueing job $job" signal.log || fail "signal: the first attempt did not requeue the job"
grep -q "going on from signal.ckpt-" signal.log || fail "signal: the second attempt did not restart"
grep -q -- "srun --kill-on-bad-exit=1 --mpi=pmix (--mpi=pmix" signal.log || fail "signal: srun not given PMIx"
grep -q "cpu binding" signal.log && fail "signal: CPU binding asked of a cluster without it"
compare "signal: two attempts of one job" signal.h5

# ---- no PMI ----
code=0
SLURM_MPI_TYPE=none submit none.log --ntasks=2 --wait -- none.h5 "${tiny[@]}" > /dev/null || code=$?
[ $code -ne 0 ] || fail "no PMI: the job succeeded"
grep -q "error: the ranks could not start MPI under srun (SLURM_MPI_TYPE=none)" none.log ||
  { cat none.log; fail "no PMI: no message naming the cause"; }
echo "no PMI: the job failed (status $code) with: $(grep -o 'the ranks could not start MPI[^:]*' none.log)"

# ---- time limit ----
state=$(slurm_wait_job "$limited" 150) || true
[ "$state" = TIMEOUT ] || fail "time limit: the job ended $state, not TIMEOUT"
grep -q "DUE TO TIME LIMIT" limit.log || fail "time limit: the log does not say so"
compgen -G "limit.ckpt-*.h5" > /dev/null && echo "time limit: its SIGTERM left $(ls limit.ckpt-*.h5)"
start=$SECONDS
again=$(submit limit.log --ntasks=1 --time=10 -- limit.h5 "${tiny[@]}")
state=$(slurm_wait_job "$again" 300) || true
echo "time limit: submitted again, job $again $state after $((SECONDS - start)) s"
[ "$state" = COMPLETED ] || { cat limit.log; fail "time limit: the second job ended $state"; }
compare "time limit: a job cut at its limit, then submitted again" limit.h5

# ---- study ----
start=$SECONDS
study=$decks/study-tiny.toml
"$geospar" study "$study" -o study --slurm > submit-1.log 2>&1 || { cat submit-1.log; fail "study: --slurm"; }
collect=$(sed -n 's/^Submitted batch job \([0-9]*\)$/\1/p' submit-1.log)
wait_for "study/case-0*.h5" 120 || fail "study: case 0 did not start"
scancel "$(sed -n 's/.*--dependency=afterany:\([0-9]*\) .*/\1/p' submit-1.log)_0"
state=$(slurm_wait_job "$collect" 180) || true
grep -q "study: 3 of 4 case(s) done" geospar-study-"$collect"_*.log ||
  fail "study: the first collecting job ($state) did not find 3 of 4 cases done"
"$geospar" study "$study" -o study --slurm > submit-2.log 2>&1 || { cat submit-2.log; fail "study: --slurm again"; }
collect=$(sed -n 's/^Submitted batch job \([0-9]*\)$/\1/p' submit-2.log)
state=$(slurm_wait_job "$collect" 180) || true
grep -q "study: 4 of 4 case(s) done" geospar-study-"$collect"_*.log ||
  fail "study: the second collecting job ($state) did not find 4 of 4 cases done"
echo "study: 4 cases through SLURM, case 0 cancelled and submitted again: $((SECONDS - start)) s"
without_times() {  # study.csv without its run-time column (wall_s), which no two runs share
  /usr/bin/python3 -c '
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
drop = rows[0].index("wall_s")
for r in rows:
    print(",".join(v for k, v in enumerate(r) if k != drop))' "$1"
}
if diff <(without_times "$local_csv") <(without_times study/study.csv) > csv.diff; then
  echo "study: study.csv the same as the local study's (but the run times)"
else
  cat csv.diff
  fail "study: study.csv differs from the local study's"
fi
[ $status -eq 0 ] || tail -n 30 ./*.log
exit $status
