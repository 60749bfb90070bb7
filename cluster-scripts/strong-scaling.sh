#!/usr/bin/env bash
# A short strong-scaling benchmark of the disc bed (shared/peers' geometry, geospar
# alone): the same bed at 1 rank × 1 thread, 1 rank × 2 threads and 2 ranks × 1
# thread, then the efficiencies rate(2-way) / (2 × rate(1 × 1)). Prints figures only:
# nothing is asserted (a loaded machine gives lower ones). .ci/run calls it.
#   bash cluster-scripts/strong-scaling.sh GEOSPAR [WORKDIR]
# Environment: NX, NY (60, 100), SETTLE (20000), STEPS (5000).
set -euo pipefail
geospar=$(realpath "$1")
work=${2:-out/strong-scaling}
here=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=cluster-scripts/bench-lib.sh
source "$here/cluster-scripts/bench-lib.sh"
nx=${NX:-60} ny=${NY:-100} settle=${SETTLE:-20000} steps=${STEPS:-5000}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$work"
printf '%-14s %16s %14s %10s\n' ranks×threads particle-steps/s contacts/disc KE/disc
for config in 1x1 1x2 2x1; do
  geospar_bench_run "$geospar" "$work/$config.log" "${config%x*}" "${config#*x}" "$nx" "$ny" "$settle" "$steps"
  geospar_bench_row "$(printf '%-14s' "$config")" "$work/$config.log"
done
rate() { geospar_bench_field particle_steps_per_s "$work/$1.log"; }
awk -v r11="$(rate 1x1)" -v r12="$(rate 1x2)" -v r21="$(rate 2x1)" -v nx="$nx" -v ny="$ny" -v steps="$steps" \
  'BEGIN { printf "strong scaling (%d × %d bed, %d timed steps): efficiency 2 ranks %.2f, 2 threads %.2f\n",
           nx, ny, steps, r21 / (2 * r11), r12 / (2 * r11) }'
