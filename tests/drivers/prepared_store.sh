#!/usr/bin/env bash
# The store of prepared states (drivers/prepared_store.hpp), on two layers of clusters
# grown under a servo lid, then run 400 steps: a run that finds its preparation stored
# restores it and gives the output of the run that prepared, bitwise (geospar diff),
# on 1 and 2 ranks; a key the preparation does not read (run.steps) restores too, the
# same as preparing; a key it reads (physics.local_damping) prepares again; a damaged
# entry is refused with a message and prepared again, nothing lost; two runs sharing a
# store at once both prepare and leave one whole entry; `geospar prepared list|clean`.
# Usage: prepared_store.sh GEOSPAR WORKDIR TEST_DECKS
set -euo pipefail
geospar=$1
work=$2
deck=$3/layers-under-servo.toml
store=$work/store
rm -rf "$work"
mkdir -p "$work"
status=0

launch() {  # ranks, log, then the geospar arguments
  local ranks=$1 log=$2
  shift 2
  OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive \
    mpirun --allow-run-as-root --oversubscribe --bind-to none --mca mpi_yield_when_idle 1 -np "$ranks" \
    -x OMP_NUM_THREADS -x OMP_WAIT_POLICY "$geospar" run "$deck" "$@" > "$work/$log.log"
}

fail() {
  echo "prepared_store: $*"
  status=1
}

expect_line() {  # log, what its line says
  grep -q "$2" "$work/$1.log" || fail "$1: no line '$2' in its log"
}

same() {  # label, reference, output
  if "$geospar" diff "$work/$2.h5" "$work/$3.h5" > "$work/$3.diff"; then
    echo "prepared_store: $1: bitwise the run that prepared"
  else
    fail "$1: DIFFERS from $2:"
    grep -v "max_abs_diff=0 " "$work/$3.diff" | head -n 20
  fi
}

entries() {  # store folder: its whole entries
  "$geospar" prepared list --prepared "$1" | grep -c '^  [0-9a-f]\{16\}\.h5 .*step' || true
}

run_400=(--set run.steps=400)
launch 2 reference --prepared none "${run_400[@]}" -o "$work/reference.h5"
launch 2 first --prepared "$store" "${run_400[@]}" -o "$work/first.h5"
expect_line first "prepared state stored as"
same "prepared on 2 ranks, stored" reference first

launch 1 restored-1 --prepared "$store" "${run_400[@]}" -o "$work/restored-1.h5"
expect_line restored-1 "restored from"
same "restored on 1 rank" reference restored-1
launch 2 restored-2 --prepared "$store" "${run_400[@]}" -o "$work/restored-2.h5"
expect_line restored-2 "restored from"
same "restored on 2 ranks" reference restored-2

launch 1 reference-600 --prepared none --set run.steps=600 -o "$work/reference-600.h5"
launch 2 restored-600 --prepared "$store" --set run.steps=600 -o "$work/restored-600.h5"
expect_line restored-600 "restored from"
same "another run.steps, restored" reference-600 restored-600

launch 1 other-damping --prepared "$store" "${run_400[@]}" --set physics.local_damping=0.25 -o "$work/other.h5"
expect_line other-damping "prepared state stored as"
[ "$(entries "$store")" = 2 ] || fail "two keys should make two entries: $(entries "$store")"

entry=$(sed -n 's/.*prepared state stored as \(.*\)$/\1/p' "$work/first.log")
truncate -s $(($(stat -c %s "$entry") / 2)) "$entry"
launch 1 damaged --prepared "$store" "${run_400[@]}" -o "$work/damaged.h5"
expect_line damaged "is not used"
expect_line damaged "prepared state stored as"
same "a damaged entry refused, prepared again" reference damaged

shared=$work/shared-store
launch 1 together-a --prepared "$shared" "${run_400[@]}" -o "$work/together-a.h5" &
launch 1 together-b --prepared "$shared" "${run_400[@]}" -o "$work/together-b.h5" &
wait
same "two runs at once, the first" reference together-a
same "two runs at once, the second" reference together-b
[ "$(entries "$shared")" = 1 ] || fail "two runs at once should leave one whole entry: $(entries "$shared")"
launch 1 after-together --prepared "$shared" "${run_400[@]}" -o "$work/after-together.h5"
expect_line after-together "restored from"
same "restored from the store the two runs shared" reference after-together

"$geospar" prepared clean --prepared "$store" > "$work/clean.log"
[ "$(entries "$store")" = 0 ] || fail "clean left entries: $(entries "$store")"
[ -z "$(ls -A "$store")" ] || fail "clean left files: $(ls -A "$store")"
exit $status
