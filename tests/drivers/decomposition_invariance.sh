#!/usr/bin/env bash
# Decomposition invariance (DESIGN §4): each deck on 1, 2 and 4 ranks with 1 or 2
# threads per rank must give bitwise identical output (geospar diff, tolerance 0).
# Usage: decomposition_invariance.sh GEOSPAR WORKDIR DECK...
# GEOSPAR_INVARIANCE_CONFIGS (environment) lists the RANKSxTHREADS compared with
# 1x1, default "1x2 2x1 2x2 4x1" (threads alone, ranks alone, both, four ranks).
set -euo pipefail
geospar=$1
work=$2
shift 2
configs=${GEOSPAR_INVARIANCE_CONFIGS:-1x2 2x1 2x2 4x1}
rm -rf "$work"
mkdir -p "$work"
status=0
for deck in "$@"; do
  name=$(basename "$deck" .toml)
  run() {  # ranks threads
    # GEOSPAR_MIN_PARALLEL_ITEMS=1: every threaded loop runs on the team, small as the
    # decks are; OMP_WAIT_POLICY=passive and mpi_yield_when_idle: more threads and ranks
    # than cores (and the tests beside) wait without spinning.
    OMP_NUM_THREADS=$2 GEOSPAR_MIN_PARALLEL_ITEMS=1 OMP_WAIT_POLICY=passive \
      mpirun --allow-run-as-root --oversubscribe --bind-to none --mca mpi_yield_when_idle 1 -np "$1" \
      -x OMP_NUM_THREADS -x GEOSPAR_MIN_PARALLEL_ITEMS -x OMP_WAIT_POLICY \
      "$geospar" run "$deck" -o "$work/$name-r$1t$2.h5" --quiet
  }
  run 1 1
  for config in $configs; do
    ranks=${config%x*}
    threads=${config#*x}
    run "$ranks" "$threads"
    if "$geospar" diff "$work/$name-r1t1.h5" "$work/$name-r${ranks}t${threads}.h5" > "$work/$name-diff-r${ranks}t${threads}.txt"; then
      echo "$name: ranks=$ranks threads=$threads: bitwise identical to 1 rank × 1 thread"
    else
      echo "$name: ranks=$ranks threads=$threads: DIFFERS from 1 rank × 1 thread:"
      cat "$work/$name-diff-r${ranks}t${threads}.txt"
      status=1
    fi
  done
done
exit $status
