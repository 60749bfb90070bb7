#!/usr/bin/env bash
# Runs interrupted as a cluster interrupts them (issue R1), each compared bitwise with
# the run never interrupted (geospar diff) after it went on:
#   kill:   SIGKILL to both ranks after their second checkpoint: the output is still
#           readable (h5ls); a restart from the newest checkpoint completes.
#   signal, through the SLURM script: cluster-scripts/slurm-run.sbatch with no srun
#           (mpirun stands in) on two ranks, SIGUSR1 to its mpirun as SLURM sends before a
#           time limit: the ranks write a checkpoint and the job exits with status 75
#           within a few seconds; the same script again, on one rank, goes on from it.
#   a rank dies: SIGKILL to one rank of two; the other must not hang (mpirun ends the
#           job within 30 s, with a non-zero status).
#   calibration: SIGUSR1 during its two biaxial tests (side by side, a rank each): both
#           checkpoint, status 75; a restart on one rank completes them, each test's
#           output bitwise and states.csv the same as the calibration never interrupted;
#           a restart of the finished calibration runs no test again (their records).
#   inverse calibration: SIGUSR1 during its second pass: status 75; a restart on one
#           rank goes on with that pass (the search's state in calibration.ckpt.h5),
#           its tests' outputs bitwise and its result line the same.
# Each signal is sent on a step, not at a time after the output appears (a faster build
# could finish before a signal sent 0.5 s later lands): the simulations at their
# checkpoint of step 4000 of 24 000 (--checkpoint-every), the calibrations once both
# tests have written their output, which each does as its preparation ends and its shear
# to 20 % of axial strain (tens of thousands of steps) begins. The SIGKILL to both ranks
# waits for a checkpoint too.
# Usage: interruptions.sh GEOSPAR WORKDIR TEST_DECKS SLURM_SCRIPT
set -euo pipefail
geospar=$1
work=$2
deck=$3/deposition-servo.toml
calibration=$3/calibrate-small.toml
inverse=$3/calibrate-inverse-small.toml
sbatch_script=$4
rm -rf "$work"
mkdir -p "$work"
cd "$work"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
mpi=(mpirun --allow-run-as-root --oversubscribe --bind-to none --mca mpi_yield_when_idle 1)
long=(--set run.steps=24000 --quiet)
status=0
fail() {
  echo "FAILED: $*"
  status=1
}

wait_for() {  # a file pattern, seconds: true when a file matches within them
  local pattern=$1 deadline=$((SECONDS + $2))
  until compgen -G "$pattern" > /dev/null; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.1
  done
}

compare() {  # label, output
  if "$geospar" diff reference.h5 "$2" > "$1.diff"; then
    echo "$1: bitwise identical to the run never interrupted"
  else
    grep -v "max_abs_diff=0 " "$1.diff" | head -n 20
    fail "$1: differs from the run never interrupted"
  fi
}

"${mpi[@]}" -np 2 "$geospar" run "$deck" "${long[@]}" -o reference.h5

# ---- kill ----
"${mpi[@]}" -np 2 "$geospar" run "$deck" "${long[@]}" -o kill.h5 --checkpoint-every 4000 > kill.log 2>&1 &
runner=$!
wait_for "kill.ckpt-8000.h5" 60 || fail "kill: no second checkpoint"
pkill -KILL -P $runner -f "$geospar" || true
wait $runner || true
h5ls -r kill.h5 > /dev/null || fail "kill: the killed run's output is not readable"
newest=$(ls kill.ckpt-*.h5 | sed 's/.*\.ckpt-\([0-9]*\)\.h5$/\1 &/' | sort -n | tail -n 1 | cut -d' ' -f2-)
"${mpi[@]}" -np 2 "$geospar" run "$deck" "${long[@]}" --restart "$newest"
compare "kill: restart from $newest" kill.h5

# ---- signal, through the SLURM script (mpirun stands in for srun) ----
stand_in() {  # ranks, extra geospar arguments; run in a subshell, which becomes the script (mpirun its child)
  exec env PATH="$(dirname "$(command -v mpirun)"):/usr/bin:/bin" GEOSPAR="$geospar" GEOSPAR_RANKS="$1" \
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 bash "$sbatch_script" "$deck" slurm.h5 \
    --set run.steps=24000 "${@:2}"
}
# Signalled at its checkpoint of step 4000: 20 000 of its 24 000 steps still to run.
(stand_in 2 --checkpoint-every 4000) > slurm-1.log 2>&1 &
job=$!
wait_for slurm.ckpt-4000.h5 60 || fail "slurm: no checkpoint at step 4000"
pkill -USR1 -P $job -x mpirun || fail "slurm: no mpirun to signal"
sent=$SECONDS
code=0
wait $job || code=$?
echo "slurm: the first job's status $code, $((SECONDS - sent)) s after SIGUSR1"
[ $code -eq 75 ] || { cat slurm-1.log; fail "slurm: the first job's status $code, not 75"; }
[ $((SECONDS - sent)) -le 10 ] || fail "slurm: the run took more than 10 s to stop"
grep -q "stopped by signal" slurm-1.log || fail "slurm: no checkpoint written on the signal"
code=0
(stand_in 1) > slurm-2.log 2>&1 || code=$?
[ $code -eq 0 ] || { cat slurm-2.log; fail "slurm: the second job's status $code"; }
grep -q "going on from" slurm-2.log || fail "slurm: the second job did not restart"
compare "slurm: a second job on 1 rank going on from the first's checkpoint" slurm.h5

# ---- a rank dies ----
"${mpi[@]}" -np 2 "$geospar" run "$deck" "${long[@]}" -o dies.h5 --checkpoint-every 4000 > dies.log 2>&1 &
runner=$!
wait_for dies.ckpt-4000.h5 60 || fail "a rank dies: no checkpoint at step 4000"
victim=$(pgrep -P $runner -f "$geospar" | head -n 1)
[ -n "$victim" ] || fail "a rank dies: no rank left to kill"
kill -KILL "$victim" || true
killed=$SECONDS
code=0
wait $runner || code=$?
echo "a rank dies: mpirun ended $((SECONDS - killed)) s after, status $code"
[ $code -ne 0 ] || fail "a rank dies: status 0"
[ $((SECONDS - killed)) -le 30 ] || fail "a rank dies: the other rank hung for more than 30 s"

# ---- calibration ----
strain=(--set 'calibration.set=["biaxial.axial_strain_limit=0.2"]' --quiet)
result=$("${mpi[@]}" -np 2 "$geospar" calibrate "$calibration" "${strain[@]}" -o calibration-reference | tail -n 1)
"${mpi[@]}" -np 2 "$geospar" calibrate "$calibration" "${strain[@]}" -o calibration --checkpoint-every 3000 \
  > calibration.log 2>&1 &
runner=$!
wait_for calibration/sigma3-25-seed-1.h5 60 && wait_for calibration/sigma3-50-seed-1.h5 60 ||
  fail "calibration: the tests did not start"
kill -USR1 $runner
code=0
wait $runner || code=$?
[ $code -eq 75 ] || { cat calibration.log; fail "calibration: status $code, not 75"; }
"${mpi[@]}" -np 1 "$geospar" calibrate "$calibration" "${strain[@]}" --restart calibration/calibration.ckpt.h5 \
  > /dev/null
for test in calibration-reference/sigma3-*[0-9].h5; do
  compare_with() {  # label, reference, output
    if "$geospar" diff "$2" "$3" > "$1.diff"; then echo "$1: bitwise identical"; else fail "$1: differs"; fi
  }
  compare_with "calibration: $(basename "$test") after the restart" "$test" "calibration/$(basename "$test")"
done
cmp calibration-reference/states.csv calibration/states.csv || fail "calibration: states.csv differs"
before=$(stat -c %Y calibration/sigma3-25-seed-1.h5)
again=$("${mpi[@]}" -np 2 "$geospar" calibrate "$calibration" "${strain[@]}" --restart \
  calibration/calibration.ckpt.h5 --checkpoint-every 3000)
[ "$(stat -c %Y calibration/sigma3-25-seed-1.h5)" = "$before" ] || fail "calibration: a finished test ran again"
[ "$(echo "$again" | tail -n 1)" = "$result" ] || fail "calibration: the recorded results give another result line"

# ---- inverse calibration ----
passes=(--set calibration.inverse.max_iterations=2 --set 'calibration.set=["biaxial.axial_strain_limit=0.2"]' --quiet)
# Its target lies out of reach in two passes: each run ends with status 1 ("NOT reached").
result=$("${mpi[@]}" -np 2 "$geospar" calibrate "$inverse" "${passes[@]}" -o inverse-reference 2> /dev/null |
  tail -n 1) || true
"${mpi[@]}" -np 2 "$geospar" calibrate "$inverse" "${passes[@]}" -o inverse > inverse.log 2>&1 &
runner=$!
wait_for inverse/iteration-2/sigma3-25-seed-1.h5 90 && wait_for inverse/iteration-2/sigma3-50-seed-1.h5 60 ||
  fail "inverse calibration: the second pass did not start"
kill -USR1 $runner
code=0
wait $runner || code=$?
[ $code -eq 75 ] || { cat inverse.log; fail "inverse calibration: status $code, not 75"; }
again=$("${mpi[@]}" -np 1 "$geospar" calibrate "$inverse" "${passes[@]}" --restart inverse/calibration.ckpt.h5 \
  2> /dev/null | tail -n 1) || true
for test in inverse-reference/iteration-2/sigma3-*[0-9].h5; do
  if "$geospar" diff "$test" "inverse/iteration-2/$(basename "$test")" > inverse.diff; then
    echo "inverse calibration: $(basename "$test") of the second pass after the restart: bitwise identical"
  else
    fail "inverse calibration: $(basename "$test") of the second pass differs after the restart"
  fi
done
[[ "$result" == c_kPa=* ]] || fail "inverse calibration: no result line from the run never interrupted"
[ "$again" = "$result" ] || fail "inverse calibration: the restart's result line '$again' is not '$result'"
exit $status
