#!/usr/bin/env bash
# Decomposition invariance (DESIGN §4): the same deck on 1, 2 and 4 ranks with 1 or 2
# threads per rank must give bitwise identical output (geospar diff, tolerance 0).
# Usage: decomposition_invariance.sh GEOSPAR DECK WORKDIR
set -euo pipefail
geospar=$1
deck=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
run() {  # ranks threads
  OMP_NUM_THREADS=$2 mpirun --allow-run-as-root --oversubscribe --bind-to none -np "$1" -x OMP_NUM_THREADS \
    "$geospar" run "$deck" -o "$work/r$1t$2.h5" --quiet
}
run 1 1
status=0
for ranks in 1 2 4; do
  for threads in 1 2; do
    [ "$ranks$threads" = "11" ] && continue
    run "$ranks" "$threads"
    if "$geospar" diff "$work/r1t1.h5" "$work/r${ranks}t${threads}.h5" > "$work/diff-r${ranks}t${threads}.txt"; then
      echo "ranks=$ranks threads=$threads: bitwise identical to 1 rank × 1 thread"
    else
      echo "ranks=$ranks threads=$threads: DIFFERS from 1 rank × 1 thread:"
      cat "$work/diff-r${ranks}t${threads}.txt"
      status=1
    fi
  done
done
exit $status
