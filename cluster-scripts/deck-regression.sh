#!/usr/bin/env bash
# Refactor check: every shipped deck (drivers/decks) and every CI deck (tests/drivers/decks)
# run short by two geospar executables, and `geospar diff` (bitwise) of each pair of outputs.
#   bash cluster-scripts/deck-regression.sh OLD_GEOSPAR NEW_GEOSPAR WORKDIR [RANKS_NEW] [RANKS_OLD]
# Short means: simulations --steps 3000; shipped pull-outs --steps 1000 (after their full
# preparation); shipped biaxial decks to 0.2 % axial strain; the CI pull-out, biaxial and
# calibration decks whole (the shipped calibrations are skipped: tens of minutes).
# The old runs are kept in WORKDIR/old-r<RANKS_OLD> and reused when their status file
# exists. Prints one line per output file; exits 1 when any differs or a run's exit
# status changed. Runs one deck at a time (ranks may exceed the cores: --oversubscribe).
# DECKS (environment): a pattern of deck names to run (default: all), e.g. DECKS='sheet-*';
# SKIP: patterns of deck names not to run, separated by spaces, e.g. SKIP='pullout-* calibrate-*'.
set -uo pipefail
old=$(realpath "$1"); new=$(realpath "$2"); work=$3; np_new=${4:-1}; np_old=${5:-1}
here=$(cd "$(dirname "$0")/.." && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
export GEOSPAR_PREPARED=none  # every run prepares: the preparation is what is compared

run_deck() {  # geospar ranks outdir deck
  local bin=$1 np=$2 out=$3 deck=$4 name kind where args
  name=$(basename "$deck" .toml)
  # shellcheck disable=SC2254
  case $name in ${DECKS:-*}) ;; *) return 0;; esac
  local pattern
  set -f  # the patterns are matched against names, not expanded as files
  for pattern in ${SKIP:-}; do
    # shellcheck disable=SC2254
    case $name in $pattern) set +f; return 0;; esac
  done
  set +f
  case $deck in */tests/*) where=ci;; *) where=shipped;; esac
  kind=$(grep -m1 '^kind' "$deck" | sed 's/.*"\(.*\)".*/\1/')
  case $where-$kind in
    *-simulation) args="run $deck -q --steps 3000 -o $out/$where-$name.h5";;
    shipped-pullout) args="pullout $deck -q --steps 1000 -o $out/$where-$name.h5";;
    ci-pullout) args="pullout $deck -q -o $out/$where-$name.h5";;
    shipped-biaxial) args="biaxial $deck -q --set biaxial.axial_strain_limit=0.002 --set biaxial.peak_window_strain=0.001 -o $out/$where-$name.h5";;
    ci-biaxial) args="biaxial $deck -q -o $out/$where-$name.h5";;
    ci-calibration) args="calibrate $deck -q -o $out/$where-$name";;
    *) return 0;;
  esac
  [ -f "$out/$where-$name.status" ] && return 0
  (cd /tmp && mpirun --oversubscribe -np "$np" "$bin" $args > "$out/$where-$name.log" 2>&1)
  echo $? > "$out/$where-$name.status"
}

mkdir -p "$work/old-r$np_old" "$work/new-r$np_new"
rm -f "$work/new-r$np_new"/*.status
status=0
for deck in "$here"/drivers/decks/*.toml "$here"/tests/drivers/decks/*.toml; do
  run_deck "$old" "$np_old" "$work/old-r$np_old" "$deck"
  run_deck "$new" "$np_new" "$work/new-r$np_new" "$deck"
done
for s in "$work/new-r$np_new"/*.status; do
  base=$(basename "$s" .status)
  if [ "$(cat "$s")" != "$(cat "$work/old-r$np_old/$base.status")" ]; then
    echo "STATUS $base: old $(cat "$work/old-r$np_old/$base.status"), new $(cat "$s")"
    status=1
  fi
done
cd "$work/new-r$np_new"
# The outputs: not the records and checkpoints a run writes beside them.
for f in $(find . -name '*.h5' ! -name '*.result.h5' ! -name '*.ckpt.h5' ! -name '*.ckpt-*.h5' | sort); do
  if result=$("$new" diff "$work/old-r$np_old/$f" "$f" 2>&1); then
    echo "same    $f: $(echo "$result" | tail -n 1)"
  else
    echo "DIFFERS $f: $(echo "$result" | tail -n 1)"
    status=1
  fi
done
exit $status
