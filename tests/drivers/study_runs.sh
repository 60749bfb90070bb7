#!/usr/bin/env bash
# Studies (issue T1) on the tiny study (decks/study-tiny.toml: 2 cover heights × 2 seeds
# of a coarse run-out pull-out):
#   local:     geospar study on 2 ranks (two cases side by side); every case done.
#   re-run:    the same command again finds every case done and runs none.
#   (SLURM:    cluster-scripts/slurm-study.sbatch through a real SLURM, its study.csv
#              compared with this one's: slurm_jobs.sh, which takes local/ as a fixture.)
#   alone:     each case run alone by `geospar pullout --set …` gives the study's case
#              output bitwise (geospar diff), and its largest pull tension is the
#              study's T_max exactly, its output's T_peak attribute the study's T_peak; the study's soil displacement ratio is the one
#              io/scripts/plot_pullout.py computes from the case's file (within 1e-12;
#              skipped when /usr/bin/python3 has no matplotlib, which the script imports).
#   failing:   a case with a value the deck refuses is a row "failed" with the message,
#              and the other case is done.
#   shared:    two tasks (--case 0, --case 1) started at once in a fresh folder, six
#              times: both claim it and record their case (each writer renames a whole
#              file of its own), and --collect finds both.
#   --slurm:   with no sbatch, status 2 and how to run the cases by hand; with a stand-in
#              sbatch on PATH (it logs its arguments and prints a job id), the array of
#              the 4 cases and the collecting job that depends on it are submitted.
# Usage: study_runs.sh GEOSPAR WORKDIR TEST_DECKS IO_SCRIPTS (io/scripts: plot_pullout.py)
set -euo pipefail
geospar=$1
work=$2
decks=$3
scripts=$4
study=$decks/study-tiny.toml
rm -rf "$work"
mkdir -p "$work"
cd "$work"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
mpi=(mpirun --allow-run-as-root --oversubscribe --bind-to none --mca mpi_yield_when_idle 1)
status=0
fail() {
  echo "FAILED: $*"
  status=1
}

# ---- local, then again ----
"${mpi[@]}" -np 2 "$geospar" study "$study" -o local --quiet > local.log 2>&1 || { cat local.log; fail "local: status"; }
[ "$(grep -c ',done,' local/study.csv)" = 4 ] || fail "local: not 4 cases done: $(cat local/study.csv)"
before=$(stat -c %Y local/case-*.h5 | sort | tr '\n' ' ')
"${mpi[@]}" -np 2 "$geospar" study "$study" -o local > again.log 2>&1 || fail "re-run: status"
[ "$(stat -c %Y local/case-*.h5 | sort | tr '\n' ' ')" = "$before" ] || fail "re-run: a case ran again"
grep -q "study: 4 of 4 case(s) done" again.log || fail "re-run: $(tail -n 1 again.log)"
grep -q "case-.*on .* rank" again.log && fail "re-run: it ran a case: $(grep 'case-' again.log)"
echo "local: 4 cases done; the re-run ran none"

# ---- each case alone ----
base=$decks/pullout-runout-coarse.toml
sets=(--set anchorage.runout_length=0.2 --set box.base_depth=0.06 --set box.back_length=0.05
      --set soil.layer_thickness=0.06 --set pull.max_displacement=0.0005 --set 'pull.profile_displacements=[0.00025]'
      --set pull.peak_window=0.0001)
case_sets() {  # case index → its --set of the cover height and the seed (the study's order: seeds innermost)
  local heights=(0.05 0.05 0.06 0.06) seeds=(1 2 1 2)
  echo "--set anchorage.cover_height=${heights[$1]} --set soil.clusters.seed=${seeds[$1]}"
}
for task in 0 1 2 3; do
  # shellcheck disable=SC2046
  "${mpi[@]}" -np 1 "$geospar" pullout "$base" "${sets[@]}" $(case_sets $task) -o "alone-$task.h5" --quiet \
    > "alone-$task.log" 2>&1 &
  if [ $((task % 2)) = 1 ]; then wait; fi
done
for task in 0 1 2 3; do
  if "$geospar" diff "local/case-$task.h5" "alone-$task.h5" > "alone-$task.diff"; then
    echo "alone: case-$task bitwise the study's"
  else
    fail "alone: case-$task differs from the study's"
  fi
  /usr/bin/python3 -c '
import csv, sys
import h5py
import numpy as np
row = [r for r in csv.DictReader(open("local/study.csv")) if r["case"] == sys.argv[1]][0]
with h5py.File(sys.argv[2], "r") as f:
    alone = np.max(f["timeseries"]["sheet.pull_tension"][...]) / 1e3
    alone_peak = float(f.attrs["pullout.T_peak_N_per_m"].decode()) / 1e3
study, study_peak = row["T_max_kN_per_m"], row["T_peak_kN_per_m"]
if float(study_peak) != alone_peak:
    sys.exit(f"T_peak {study_peak} in the study, {alone_peak!r} alone")
sys.exit(0 if float(study) == alone else f"T_max {study} in the study, {alone!r} alone")' \
    "case-$task" "alone-$task.h5" || fail "alone: case-$task T_max and T_peak"
  /usr/bin/python3 - "case-$task" "local/case-$task.h5" "$scripts" << 'PY' || fail "case-$task: soil displacement ratio"
import csv, importlib.util, sys
if importlib.util.find_spec("matplotlib") is None:
    sys.exit(print("no matplotlib for /usr/bin/python3: the ratio is not compared with plot_pullout.py"))
sys.path.insert(0, sys.argv[3])
import h5py
import numpy as np
import plot_pullout as plot
row = [r for r in csv.DictReader(open("local/study.csv")) if r["case"] == sys.argv[1]][0]
with h5py.File(sys.argv[2], "r") as f:
    discs, nodes = plot.snapshot_groups(f, "discs"), plot.snapshot_groups(f, "sheet_nodes")
    head = np.linalg.norm(plot.sheet_nodes(nodes[-1])[0] - plot.sheet_nodes(nodes[0])[0])
    script = plot.zone_ratio(f, discs[0], discs[-1], head)
study = float(row["soil_displacement_ratio"])
if not abs(study - script) <= 1e-12 * abs(script):
    sys.exit(f"soil displacement ratio {study!r} in the study, {script!r} by plot_pullout.py")
print(f"{sys.argv[1]}: soil displacement ratio {study:.9g}, plot_pullout.py's")
PY
done

# ---- a failing case ----
cat > failing.toml << EOF
kind = "study"
[study]
base_deck = "$base"
set = ["anchorage.runout_length=0.2", "box.base_depth=0.06", "box.back_length=0.05", "soil.layer_thickness=0.06",
       "pull.max_displacement=0.0005", "pull.profile_displacements=[0.00025]", "pull.peak_window=0.0001"]
[study.vary]
"anchorage.cover_height" = [-1.0, 0.05]
EOF
code=0
"${mpi[@]}" -np 2 "$geospar" study failing.toml -o failing --quiet > failing.log 2>&1 || code=$?
[ $code = 1 ] || fail "failing: status $code, not 1"
grep -q '^case-0,-1.0,,failed,.*cover_height' failing/study.csv || fail "failing: case-0's row: $(cat failing/study.csv)"
grep -q '^case-1,0.05,,done,' failing/study.csv || fail "failing: case-1 not done: $(cat failing/study.csv)"
echo "failing: case-0 failed with its message, case-1 done"

# ---- a shared folder ----
# Two array tasks started at once in a fresh folder both claim it (its record) and each
# records its case; here cases that fail at once (a cover the deck refuses), six times.
cat > shared.toml << EOF
kind = "study"
[study]
base_deck = "$base"
[study.vary]
"anchorage.cover_height" = [-1.0, -2.0]
EOF
for round in 1 2 3 4 5 6; do
  tasks=()
  for task in 0 1; do
    "$geospar" study shared.toml -o "shared-$round" --case $task --quiet > "shared-$round-$task.log" 2>&1 &
    tasks+=($!)
  done
  for pid in "${tasks[@]}"; do
    wait "$pid" || fail "a shared folder: round $round, a task failed: $(cat "shared-$round"-*.log)"
  done
  "$geospar" study shared.toml -o "shared-$round" --collect > "shared-$round.log" 2>&1 || true
  [ "$(grep -c ',failed,.*cover_height' "shared-$round/study.csv")" = 2 ] ||
    fail "a shared folder: round $round: $(cat "shared-$round.log" "shared-$round/study.csv")"
done
echo "a shared folder: two tasks at once in a fresh folder, six times: both cases recorded"

# ---- --slurm ----
code=0
# A rank whose PATH has no sbatch, also where SLURM is installed (the slurm tests);
# mpirun starts it, as a process alone would need Open MPI's daemon on its PATH.
mkdir -p no-sbatch
"${mpi[@]}" -np 1 env PATH="$PWD/no-sbatch" "$geospar" study "$study" -o local --slurm > slurm-none.log 2>&1 || code=$?
[ $code = 2 ] && grep -q "no sbatch" slurm-none.log || fail "--slurm without sbatch: status $code: $(cat slurm-none.log)"
mkdir -p bin
printf '#!/usr/bin/env bash\necho "$*" >> "$SBATCH_LOG"\necho "4242;cluster"\n' > bin/sbatch
chmod +x bin/sbatch
SBATCH_LOG=$PWD/sbatch.log PATH=$PWD/bin:$PATH "$geospar" study "$study" -o local --slurm > slurm.log 2>&1 ||
  fail "--slurm: status: $(cat slurm.log)"
grep -q -- "^--parsable --array=0-3 .*slurm-study.sbatch .*study-tiny.toml .*/local$" sbatch.log ||
  fail "--slurm: the array: $(cat sbatch.log)"
grep -q -- "^--dependency=afterany:4242 --export=ALL,GEOSPAR_STUDY_COLLECT=1 .*slurm-study.sbatch" sbatch.log ||
  fail "--slurm: the collecting job: $(cat sbatch.log)"
echo "--slurm: the array of 4 tasks and the collecting job after it submitted"
exit $status
