#!/usr/bin/env bash
# The disc bed of shared/peers timed with geospar and with LAMMPS, alternately, in one
# run of this script (absolute rates drift between machines and minutes; the ratios
# measured side by side do not): ROUNDS rounds of, each,
#   geospar bench disc-bed   1 rank × 1 thread, 1 rank × 2 threads, 2 ranks × 1 thread
#   LAMMPS (lmp)             1 rank (lammps-disc-bed.in), 2 ranks (lammps-disc-bed-balanced.in:
#                            its best decomposition, a manual `balance` after settling)
# and a table of particle-steps per second, contacts per disc and kinetic energy per
# disc, the ratio geospar / LAMMPS and the efficiencies (2-way rate / (2 × 1-way rate)).
#   bash cluster-scripts/bench-vs-lammps.sh GEOSPAR PEER_DIR [WORKDIR]
# Environment: NX, NY (100, 200), SETTLE (80000), STEPS (10000), ROUNDS (3).
# Installs LAMMPS (Debian package lammps) when lmp is missing.
set -euo pipefail
geospar=$(realpath "$1")
peers=$(realpath "$2")
work=${3:-out/bench-vs-lammps}
here=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=cluster-scripts/bench-lib.sh
source "$here/cluster-scripts/bench-lib.sh"
nx=${NX:-100} ny=${NY:-200} settle=${SETTLE:-80000} steps=${STEPS:-10000} rounds=${ROUNDS:-3}
command -v lmp >/dev/null || bash "$here/cluster-scripts/setup-debian.sh" lammps
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$work"
table="$work/table.txt"
printf '%-6s %-8s %-14s %16s %14s %10s\n' round code ranks×threads particle-steps/s contacts/disc KE/disc | tee "$table"

run_geospar() {  # round ranks threads
  local log="$work/geospar-r$1-np$2-t$3.log"
  geospar_bench_run "$geospar" "$log" "$2" "$3" "$nx" "$ny" "$settle" "$steps"
  geospar_bench_row "$(printf '%-6s %-8s %-14s' "$1" geospar "${2}x$3")" "$log" | tee -a "$table"
}
run_lammps() {  # round ranks deck
  local log="$work/lammps-r$1-np$2.log"
  mpirun --oversubscribe -np "$2" lmp -in "$peers/$3" -var NX "$nx" -var NY "$ny" -var SETTLE "$settle" \
    -var BENCH "$steps" -log none > "$log"
  # The second "Loop time of T on P procs for K steps with N atoms" is the timed run;
  # the thermo line before it carries step, atoms, ke and contacts per atom.
  local loop rate last
  loop=$(grep '^Loop time' "$log" | tail -n 1)
  rate=$(echo "$loop" | awk '{printf "%.4g", $(NF-1) * $(NF-4) / $4}')
  last=$(grep -B 1 '^Loop time' "$log" | tail -n 2 | head -n 1)
  printf '%-6s %-8s %-14s %16s %14s %10s\n' "$1" lammps "${2}x1" "$rate" "$(echo "$last" | awk '{print $4}')" \
    "$(echo "$last" | awk '{print $3}')" | tee -a "$table"
}
for round in $(seq 1 "$rounds"); do
  run_geospar "$round" 1 1
  run_lammps "$round" 1 lammps-disc-bed.in
  run_geospar "$round" 1 2
  run_geospar "$round" 2 1
  run_lammps "$round" 2 lammps-disc-bed-balanced.in
done

# Medians over the rounds, the ratios and the efficiencies.
awk '
  NR > 1 && NF == 6 { rate[$2 " " $3] = rate[$2 " " $3] " " $4 }
  function median(list,   n, v, i, j, t) {
    n = split(list, v, " ")
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (v[j] + 0 < v[i] + 0) { t = v[i]; v[i] = v[j]; v[j] = t }
    return v[int((n + 1) / 2)]
  }
  END {
    g1 = median(rate["geospar 1x1"]); g1t2 = median(rate["geospar 1x2"]); g2 = median(rate["geospar 2x1"])
    l1 = median(rate["lammps 1x1"]); l2 = median(rate["lammps 2x1"])
    printf "medians: geospar 1x1 %.4g, 1x2 %.4g, 2x1 %.4g; lammps 1 %.4g, 2 %.4g\n", g1, g1t2, g2, l1, l2
    printf "geospar / lammps per core: 1 rank %.2f, 2 ranks %.2f\n", g1 / l1, g2 / l2
    printf "efficiency: geospar 2 ranks %.2f, 2 threads %.2f; lammps 2 ranks %.2f\n", g2 / (2 * g1), g1t2 / (2 * g1), l2 / (2 * l1)
  }' "$table" | tee -a "$table"
