#!/usr/bin/env bash
# Quick start, main job: install what is missing, build, run the demo deck (one rank, a
# thread per core), plot it, and say where the results are.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"

bash cluster-scripts/setup-debian.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGEOSPAR_BUILD_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)"

mkdir -p out
# The pull-out demo: an L-shaped anchorage in sand, coarse grains (drivers/decks/demo.toml),
# 2 655 discs: one rank with a thread per core (a deck this small spends half of a 2-rank
# step in messages; README, Usage). Its samples, once prepared, are kept in the store of
# prepared states (~/.cache/geospar/prepared): run again, it restores them.
OMP_NUM_THREADS=$(nproc) mpirun --allow-run-as-root --bind-to none -np 1 -x OMP_NUM_THREADS \
  build/drivers/geospar run drivers/decks/demo.toml -o out/demo.h5 | tee out/demo.log
/usr/bin/python3 io/scripts/plot_pullout.py out/demo.h5 out/demo

cat <<MSG

Results of the pull-out demo (the T_peak_kN_per_m= line above is the result):
  out/demo.h5            time series and snapshots (h5ls -r out/demo.h5)
  out/demo.xdmf          open in ParaView (Point Gaussian representation, radius column; the sheet as lines)
  out/demo.csv           time series for spreadsheets (sheet.pull_tension, sheet.head_x, ...)
  out/demo-tension.png   pull-out tension against head displacement, with the analytic estimates
  out/demo-profile.png   tension along the sheet at several head displacements
  out/demo-columns.png   coloured soil columns before and after the pull-out (the paper's Fig. 8/9)
  out/demo-mechanisms.png the mechanisms at T_peak (face shears, lip tension ratio, legs' K) against their estimates
  out/demo.log           the run's log
MSG
