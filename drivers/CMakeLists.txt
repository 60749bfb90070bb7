# geospar_scenarios: the run loop, sample preparation and the biaxial, pull-out,
# calibration and benchmark drivers, as a library that tests link; the geospar
# executable is main.cpp (the command line) over it.
add_library(geospar_scenarios)
add_library(geospar::scenarios ALIAS geospar_scenarios)
target_sources(geospar_scenarios PRIVATE
  run_loop.cpp stop_signals.cpp run_support.cpp run_deck.cpp sample_preparation.cpp preparation_friction.cpp
  biaxial_test.cpp calibrate.cpp calibration_runs.cpp grouped_runs.cpp pullout.cpp pullout_mechanisms.cpp study.cpp study_table.cpp
  performance_report.cpp bench_disc_bed.cpp bench_scenarios.cpp diff_command.cpp prepared_store.cpp
  prepared_command.cpp)
target_link_libraries(geospar_scenarios PUBLIC geospar::io geospar_flags)
target_include_directories(geospar_scenarios PUBLIC ${PROJECT_SOURCE_DIR})
target_precompile_headers(geospar_scenarios REUSE_FROM geospar_core)  # core/CMakeLists.txt
# `geospar study --slurm` submits this script (GEOSPAR_SLURM_STUDY in the environment overrides it).
set_source_files_properties(study.cpp PROPERTIES COMPILE_DEFINITIONS
                            GEOSPAR_SLURM_STUDY_SCRIPT="${PROJECT_SOURCE_DIR}/cluster-scripts/slurm-study.sbatch")
add_dependencies(geospar_scenarios geospar_git_sha)  # geospar/git_sha.hpp, before its sources compile

add_executable(geospar main.cpp)
target_link_libraries(geospar PRIVATE geospar::scenarios CLI11::CLI11 geospar_flags)
target_precompile_headers(geospar REUSE_FROM geospar_core)
