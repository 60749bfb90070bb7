#!/usr/bin/env bash
# Restart identity (issue R1): a run restarted from a checkpoint, on another number of
# ranks, gives the output of the run never interrupted, bitwise (geospar diff, every
# dataset, the time series from step 0 included). For each case: the run on 2 ranks
# writing checkpoints is the reference; restarts from its oldest kept checkpoint on 2
# ranks, then on 1 rank writing checkpoints of its own, then from the newest of those
# on 3 ranks.
# Cases: a simulation; a biaxial test interrupted during its shear; a pull-out in a
# cohesive soil weak enough (Cn = 5 kPa) that bonds break during the pull, restarted in
# its preparation (the checkpoint written when its cover is deposited, before the
# equilibrium: 2 -> 2 and 2 -> 1), then in its pull (1 -> 3), so that intact and broken
# bonds cross the restart.
# GEOSPAR_RESTART_CASES (environment) lists the cases run, default all of them.
# Usage: restart_identity.sh GEOSPAR WORKDIR TEST_DECKS
set -euo pipefail
geospar=$1
work=$2
test_decks=$3
cases=${GEOSPAR_RESTART_CASES:-simulation biaxial pullout-cohesive}
rm -rf "$work"
mkdir -p "$work"
status=0

launch() {  # ranks, then the geospar arguments
  local ranks=$1
  shift
  OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive \
    mpirun --allow-run-as-root --oversubscribe --bind-to none --mca mpi_yield_when_idle 1 -np "$ranks" \
    -x OMP_NUM_THREADS -x OMP_WAIT_POLICY "$geospar" "$@" --quiet > /dev/null
}

checkpoints_by_step() {  # output path
  ls "${1%.h5}".ckpt-*.h5 | sed 's/.*\.ckpt-\([0-9]*\)\.h5$/\1 &/' | sort -n | cut -d' ' -f2-
}

written_on() {  # checkpoint: the number of ranks that wrote it
  h5dump -a ranks "$1" | sed -n 's/^ *(0): *\([0-9]*\).*/\1/p'
}

stage_of() {  # checkpoint: "preparation" or "run"
  h5dump -a stage "$1" | sed -n 's/^ *(0): *"\([a-z]*\)".*/\1/p'
}

expect_stage() {  # case, checkpoint, stage
  if [ "$(stage_of "$2")" != "$3" ]; then
    echo "$1: $(basename "$2") is of stage '$(stage_of "$2")', not '$3' (the case's step counts changed?)"
    status=1
  fi
}

compare() {  # case, label, reference, output
  if "$geospar" diff "$3" "$4" > "$work/$1-$2.diff"; then
    echo "$1: $2: bitwise identical to the run never interrupted"
  else
    echo "$1: $2: DIFFERS from the run never interrupted:"
    grep -v "max_abs_diff=0 " "$work/$1-$2.diff" | head -n 20
    status=1
  fi
}

# name, checkpoint interval, the stages of the oldest checkpoint the run on 2 ranks
# keeps and of the newest the run on 1 rank writes, then the geospar arguments
# (command, deck, options)
check_case() {
  local name=$1 every=$2 first_stage=$3 second_stage=$4
  shift 4
  [[ " $cases " == *" $name "* ]] || return 0
  local dir="$work/$name"
  mkdir -p "$dir"
  launch 2 "$@" -o "$dir/run.h5" --checkpoint-every "$every"
  cp "$dir/run.h5" "$dir/reference.h5"
  local checkpoint
  checkpoint=$(checkpoints_by_step "$dir/run.h5" | head -n 1)
  expect_stage "$name" "$checkpoint" "$first_stage"
  launch 2 "$@" --restart "$checkpoint"
  compare "$name" "2 -> 2 ranks from $(basename "$checkpoint")" "$dir/reference.h5" "$dir/run.h5"
  launch 1 "$@" --restart "$checkpoint" --checkpoint-every "$every"
  compare "$name" "2 -> 1 rank from $(basename "$checkpoint")" "$dir/reference.h5" "$dir/run.h5"
  checkpoint=$(checkpoints_by_step "$dir/run.h5" | tail -n 1)
  if [ "$(written_on "$checkpoint")" != 1 ]; then
    echo "$name: the run on 1 rank wrote no checkpoint"
    status=1
    return 0
  fi
  expect_stage "$name" "$checkpoint" "$second_stage"
  launch 3 "$@" --restart "$checkpoint"
  compare "$name" "1 -> 3 ranks from $(basename "$checkpoint")" "$dir/reference.h5" "$dir/run.h5"
}

check_case simulation 500 run run run "$test_decks/deposition-servo.toml"
check_case biaxial 600 run run biaxial "$test_decks/biaxial-small.toml" --steps 3000
# Its foundation is prepared at step 78600, its cover at 144200; the pull runs from step
# 151000 to 152600: every 1520 steps keeps the checkpoints of steps 144200 and 152000.
small_pullout=(--steps 1600 --set anchorage.runout_length=0.2 --set anchorage.cover_height=0.08)
check_case pullout-cohesive 1520 preparation run pullout "$test_decks/pullout-runout-coarse.toml" "${small_pullout[@]}" \
  --set 'contacts[0].cohesion_normal_kPa=5' --set 'contacts[0].cohesion_shear_kPa=2.5'
exit $status
