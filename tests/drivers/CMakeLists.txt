# drivers/ tests: the geospar executable run as a user runs it.
#
#   geospar_add_driver_test(NAME)   NAME.cpp, which runs geospar (GEOSPAR_EXE, under
#       GEOSPAR_MPIEXEC for several ranks) on decks of drivers/decks (GEOSPAR_DECKS)
#       and tests/drivers/decks (GEOSPAR_TEST_DECKS); it uses 2 processors.
function(geospar_add_driver_test name)
  geospar_add_test(${name} SOURCES ${name}.cpp LIBS geospar::io)
  target_compile_definitions(${name} PRIVATE GEOSPAR_EXE="$<TARGET_FILE:geospar>"
                                             GEOSPAR_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                                             GEOSPAR_DECKS="${PROJECT_SOURCE_DIR}/drivers/decks"
                                             GEOSPAR_TEST_DECKS="${CMAKE_CURRENT_SOURCE_DIR}/decks")
  add_dependencies(${name} geospar)
  set_tests_properties(${name} PROPERTIES PROCESSORS 2
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endfunction()

geospar_add_driver_test(test_run_deck)
geospar_add_driver_test(test_diff_command)
geospar_add_driver_test(test_bench)
geospar_add_driver_test(test_restart_refusals)
geospar_add_driver_test(test_bad_input)
# The physics runs and the long tests run in the optimised build only (their code runs
# under the sanitizers in the short tests): the sanitizer build does not compile them,
# and cluster-scripts/run-tests.sh's sanitizer pass skips the labels "physics" and "long".
if(NOT GEOSPAR_SANITIZE)
  geospar_add_driver_test(test_sample_preparation)
  geospar_add_driver_test(test_biaxial)
  geospar_add_driver_test(test_calibrate)
  geospar_add_driver_test(test_soil_calibration)
  geospar_add_driver_test(test_sheet_pullout)
  geospar_add_driver_test(test_pullout)
  geospar_add_driver_test(test_pullout_ranks)
  # Physics runs long enough to need the optimised build (the biaxial driver runs under
  # the sanitizers in test_bench and restart_identity's decks, its deck errors in
  # test_bad_input).
  set_tests_properties(test_sheet_pullout test_pullout test_soil_calibration test_biaxial PROPERTIES LABELS physics)
  # One run of one thread: one processor, beside the other tests.
  set_tests_properties(test_sheet_pullout PROPERTIES PROCESSORS 1
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  # Long, and its code paths run in shorter tests under the sanitizers too
  # (test_preparation_procedures, the invariance decks).
  set_tests_properties(test_sample_preparation PROPERTIES LABELS long)
  # Its L-shaped pull-out runs under the sanitizers on two ranks in test_bench, the
  # ghost sheet nodes across ranks in the invariance deck sheet-trampoline too.
  set_tests_properties(test_pullout_ranks PROPERTIES LABELS long)
  # The inverse search's path through its passes depends on the build's last bits (the
  # generic, instrumented build takes another path to the same kind of result), and under
  # the sanitizers the test takes minutes.
  set_tests_properties(test_calibrate PROPERTIES LABELS long)
endif()

# Bitwise identical output at 1 × 1, 1 × 2, 2 × 1, 2 × 2 and 4 × 1 ranks × threads (runs
# them itself per deck): single discs under a servo wall; clusters grown in a trench with bonds;
# clusters deposited in layers whose bonds break as the column slumps; discs falling
# on a pulled sheet (guided head) that crosses every rank boundary.
add_test(NAME decomposition_invariance
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/decomposition_invariance.sh $<TARGET_FILE:geospar>
                 ${CMAKE_CURRENT_BINARY_DIR}/invariance
                 ${CMAKE_CURRENT_SOURCE_DIR}/decks/deposition-servo.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/decks/growth-trench.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/decks/cohesive-collapse.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/decks/sheet-trampoline.toml)
set_tests_properties(decomposition_invariance PROPERTIES TIMEOUT 900 PROCESSORS 2
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# Restarts from checkpoints give the output of the run never interrupted, bitwise, at
# 2 -> 2, 2 -> 1 and 1 -> 3 ranks: a simulation, a biaxial shear, a pull-out in a cohesive
# soil (the sanitizer pass runs the simulation only: GEOSPAR_RESTART_CASES).
add_test(NAME restart_identity
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_identity.sh $<TARGET_FILE:geospar>
                 ${CMAKE_CURRENT_BINARY_DIR}/restart-identity ${CMAKE_CURRENT_SOURCE_DIR}/decks)
set_tests_properties(restart_identity PROPERTIES TIMEOUT 900 PROCESSORS 2
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# Runs interrupted by a signal through mpirun, by SIGKILL, and as a SLURM job before its
# time limit (cluster-scripts/slurm-run.sbatch with mpirun for srun), then gone on with:
# bitwise the run never interrupted. Timing-dependent (signals while the run steps): the
# sanitizer pass skips it.
add_test(NAME interruptions
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interruptions.sh $<TARGET_FILE:geospar>
                 ${CMAKE_CURRENT_BINARY_DIR}/interruptions ${CMAKE_CURRENT_SOURCE_DIR}/decks
                 ${PROJECT_SOURCE_DIR}/cluster-scripts/slurm-run.sbatch)
set_tests_properties(interruptions PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS long
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# Studies (geospar study) on the tiny study: locally on 2 ranks, again (nothing runs),
# each case alone (bitwise its study output and T_max), a failing case, two tasks at
# once in one folder. Its local study is slurm_jobs' reference (fixture local_study),
# which runs cluster-scripts/slurm-study.sbatch through SLURM. The sanitizer pass skips
# it (the study deck's expansion runs there in test_deck_reader).
add_test(NAME study_runs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_runs.sh $<TARGET_FILE:geospar> ${CMAKE_CURRENT_BINARY_DIR}/study-runs
                 ${CMAKE_CURRENT_SOURCE_DIR}/decks ${PROJECT_SOURCE_DIR}/io/scripts)
set_tests_properties(study_runs PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS long FIXTURES_SETUP local_study
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# The batch scripts on a real one-node SLURM that the test starts and stops
# (slurm_cluster.sh; cluster-scripts/setup-debian.sh slurm installs it): a job signalled,
# requeued and gone on with, a job cut by its time limit and submitted again (both
# bitwise the direct run), ranks that cannot start MPI, and `geospar study --slurm` with
# a task cancelled (its study.csv compared with study_runs' local study). Skipped, with
# the reason, where SLURM cannot start. Not in the sanitizer build: it tests the scripts.
# One processor: of its two minutes it spends most waiting for a job's time limit (a
# minute at least, checked by slurmctld every 30 s), its jobs using a core at most
# beside the other tests (two study tasks for some 30 s).
if(NOT GEOSPAR_SANITIZE)
  add_test(NAME slurm_jobs
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_jobs.sh $<TARGET_FILE:geospar> ${CMAKE_CURRENT_BINARY_DIR}/slurm-jobs
                   ${CMAKE_CURRENT_SOURCE_DIR}/decks ${PROJECT_SOURCE_DIR}/cluster-scripts
                   ${CMAKE_CURRENT_BINARY_DIR}/study-runs/local/study.csv)
  set_tests_properties(slurm_jobs PROPERTIES TIMEOUT 900 PROCESSORS 1 LABELS slurm SKIP_RETURN_CODE 77
                       FIXTURES_REQUIRED local_study)
endif()

# The generated pass of bad input: every numeric key of the shipped decks set to nan,
# inf, -inf, 0, -1 and 1e300, the decks cut short, random bytes; each `--check` must exit
# 0 or 2 with a message, in time, without a crash (about 1200 runs, under a minute). The
# sanitizer build runs every 25th.
if(GEOSPAR_SANITIZE)
  set(GEOSPAR_BAD_VALUES_EVERY 25)
else()
  set(GEOSPAR_BAD_VALUES_EVERY 1)
endif()
add_test(NAME deck_bad_values
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deck_bad_values.py $<TARGET_FILE:geospar>
                 ${PROJECT_SOURCE_DIR}/drivers/decks ${CMAKE_CURRENT_BINARY_DIR}/deck-bad-values
                 --every ${GEOSPAR_BAD_VALUES_EVERY})
set_tests_properties(deck_bad_values PROPERTIES TIMEOUT 600 PROCESSORS 2
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# The search of a deposit's preparation friction, on porosity curves of its own.
geospar_add_test(test_preparation_friction SOURCES test_preparation_friction.cpp LIBS geospar::scenarios)

# The preparation procedures called through the scenarios library, on one rank and two.
geospar_add_mpi_test(test_preparation_procedures SOURCES test_preparation_procedures.cpp LIBS geospar::scenarios
                     RANKS 1 2 THREADS 1)

# The shared run loop (run_stage, run_loop) on a small disc bed, on one rank and two.
geospar_add_mpi_test(test_run_loop SOURCES test_run_loop.cpp LIBS geospar::scenarios RANKS 1 2 THREADS 1)

# The store of prepared states: stored and restored bitwise on 1 and 2 ranks, a key the
# preparation does not read, one it does, a damaged entry, two runs sharing a store at
# once, `geospar prepared list|clean` (on two layers grown under a servo lid). The
# sanitizer pass skips it (label long: 33 s there, both cores; the checkpoint reading and
# writing it stands on runs there in restart_identity and test_restart_refusals).
add_test(NAME prepared_store
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/prepared_store.sh $<TARGET_FILE:geospar>
                 ${CMAKE_CURRENT_BINARY_DIR}/prepared-store ${CMAKE_CURRENT_SOURCE_DIR}/decks)
set_tests_properties(prepared_store PROPERTIES TIMEOUT 300 PROCESSORS 2 LABELS long
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

geospar_tests_without_prepared_store()
