# Shared by the benchmark scripts (source it): one timed `geospar bench disc-bed` run
# and the fields of its performance line.
#   geospar_bench_run GEOSPAR LOG RANKS THREADS NX NY SETTLE STEPS
#   geospar_bench_field KEY LOG       the value of KEY=… on LOG's "disc bed:" line
#   geospar_bench_row LABEL LOG       LABEL, particle-steps/s, contacts/disc, KE/disc
# OpenMP runs with its defaults, as a user's run does (threads spin briefly at the end
# of a loop, then sleep); the configurations never exceed the cores.
geospar_bench_run() {
  local bin=$1 log=$2 np=$3 threads=$4 nx=$5 ny=$6 settle=$7 steps=$8
  OMP_NUM_THREADS=$threads mpirun --oversubscribe --bind-to none -np "$np" \
    -x OMP_NUM_THREADS "$bin" bench disc-bed --nx "$nx" --ny "$ny" \
    --settle "$settle" --steps "$steps" > "$log"
}
geospar_bench_field() {
  grep '^disc bed: particle_steps_per_s' "$2" | tr ' ' '\n' | sed -n "s/^$1=//p"
}
geospar_bench_row() {
  printf '%s %16s %14s %10s\n' "$1" "$(geospar_bench_field particle_steps_per_s "$2")" \
    "$(geospar_bench_field contacts_per_disc "$2")" "$(geospar_bench_field kinetic_energy_per_disc "$2")"
}
