#!/usr/bin/env bash
# Quick start, main job: install what is missing, build, run the demo deck on 2 ranks
# (or fewer when the machine has fewer cores), plot it, and say where the results are.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"

bash cluster-scripts/setup-debian.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGEOSPAR_BUILD_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)"

mkdir -p out
ranks=$(( $(nproc) < 2 ? 1 : 2 ))
mpirun --allow-run-as-root --oversubscribe -np "$ranks" build/drivers/geospar run drivers/decks/demo.toml -o out/demo.h5
/usr/bin/python3 io/scripts/plot_run.py out/demo.h5 out/demo.png

cat <<MSG

Results of the demo run:
  out/demo.h5     time series and snapshots (h5ls -r out/demo.h5)
  out/demo.xdmf   open in ParaView (Point Gaussian representation, radius column)
  out/demo.csv    time series for spreadsheets
  out/demo.png    final state and kinetic energy
MSG
